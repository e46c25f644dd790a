"""Writes input_sheets/subsea_stack_15k.xlsx: an 18-3/4 in 15,000 psi deepwater stack at
1500 m (two annulars, five rams, choke and kill valves, the LMRP connector) on three
banks, and the one-function workbooks its sequences step, in input_sheets/subsea_stack_15k/.

The stack workbook's own function (its Cylinder, Friction, Well, DrillPipe, Piping sheets)
is the blind shear ram of the shipped one-function example input_sheets/subsea_18_3_4_15k.py,
closed from the stack-mounted bottles through the pod regulator; its Banks, Regulators,
Functions and Sequences sheets describe the stack (docs/contract.md, "The stack's sheets"):

- banks: the surface unit (HPU accumulators, 5000 psi), with the manifold and annular
  regulators on it; the stack-mounted bottles, charged through the rigid conduit, with the
  pod regulator on them (3000 psi above ambient for the rams); a dedicated emergency bank
  (EDS / autoshear) on the lower stack that feeds the two shear rams at its own pressure.
- sequences: the EDS (blind shear ram, then the casing shear ram), the autoshear (blind
  shear ram from the emergency bank), a close-open-close of the upper pipe ram from the
  stack-mounted bottles, and an EDS that ends with the LMRP connector's unlatch, which the
  tool refuses (a connector step is not built yet) and says so.

No OEM publishes the operator dimensions, fluid volumes or shear constants of an 18-3/4 in
15K stack's rams, annulars, valves and connector in a form read here, so those are
assumed (each row's source says 'Assumed: ...' and why); the figures taken from public
data are the ones the subsea example already cites (Cameron U catalog closing ratios,
API 5DP / 5CT tube data, the API 16D depth correction). Pressures of the Banks and
Regulators rows of a subsea bank are above the sea at the bank, a subsea bank's precharge
as set on deck (docs/workbook.md, Banks); the one-function workbooks' Supply sheets stay
gauge to the surface atmosphere, as the subsea example's (`pressure_reference`).

Run: python input_sheets/subsea_stack_15k.py
"""

from __future__ import annotations

import copy
import importlib.util
import math
from pathlib import Path

from bopreport.compliance.accumulator import precharge_at_temperature
from bopreport.workbook.template import Entry, build_workbook, save_atomic

HERE = Path(__file__).resolve().parent
FOLDER = "subsea_stack_15k"  # the function workbooks, beside the stack workbook


def _subsea_example():
    """The shipped one-function subsea example's script (its values, piping and notes)."""
    spec = importlib.util.spec_from_file_location(
        "_subsea_18_3_4_15k_for_stack", HERE / "subsea_18_3_4_15k.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


SS = _subsea_example()
P_SEA = SS.P_SEA  # sea at the stack, gauge to the surface, ~2187 psi
GAL_IN3 = 231.0  # in^3 per US gallon

# --------------------------------------------------------------------- the banks (psi)
# Stack-mounted bottles: the subsea example's own bank, entered as a subsea engineer gives
# it (charge and minimum above the sea at the bank, the precharge as set on deck).
STACK_CHARGE = round(SS.CHARGE - P_SEA)  # 5000 + control-fluid column - sea, ~5032
STACK_MOP = round(SS.MOP - P_SEA)  # 200 psi above the at-depth precharge, ~1703 above sea
# the deck precharge at 20 degC that the sealed bottle reads as the subsea example's at-depth
# 3690 psi at the seabed's 4 degC, real nitrogen at constant density (as the tool reads a
# Banks row's deck precharge), ~4021 psi; the example's ideal-gas note gives ~3904
DECK_PRECHARGE = round(
    precharge_at_temperature(
        SS.PRECHARGE * SS.PSI, SS.T_SEABED_C + 273.15, SS.T_SURFACE_C + 273.15, real_gas=True
    )
    / SS.PSI
)
STACK_BOTTLES = 80  # 15 gal each; see the Banks row's source
POD_SET = SS.REG_ABOVE_SEA  # 3000 psi above ambient
# Dedicated emergency bank (EDS / autoshear): same bottles, pressures and precharge.
EDS_BOTTLES = 40  # as entered: every EDS step seals
# the fewest bottles with which the EDS's casing shear (its later step) still seals, found
# by trying counts (input_sheets/README.md); one bottle fewer, it is not credited
EDS_FEWEST = 33
EDS_MOP = 3100  # above the sea: the casing shear's need (the Banks row's source)
# Surface unit (HPU accumulators on the rig)
SURFACE_CHARGE, SURFACE_PRECHARGE, SURFACE_MOP = 5000, 2000, 2200
SURFACE_BOTTLES = 56
MANIFOLD_SET, ANNULAR_SET = 1500, 1500

# --------------------------------------------------------------------- the operators
BSR_PISTON, BSR_ROD, BSR_STROKE = SS.D_PISTON_1, SS.D_ROD_1, SS.STROKE_IN  # in
CSR_PISTON, CSR_STROKE = 22.0, 10.5  # in, assumed: the BSR's bonnet
CSR_RATIO = SS.CLOSING_RATIO  # 10.8, Cameron U large-bore shear bonnet (by analogy)
CSR_ROD = round(CSR_PISTON / math.sqrt(CSR_RATIO), 3)
PIPE_PISTON, PIPE_STROKE, PIPE_RATIO = 14.0, 10.0, 7.0  # in, in, Cameron U catalog ratio
PIPE_ROD = round(PIPE_PISTON / math.sqrt(PIPE_RATIO), 3)


def swept_gal(piston: float, rod: float, stroke: float, operators: int = 2) -> tuple:
    """Gallons to close (piston area) and to open (annulus) a set of two operators."""
    a_close = math.pi / 4 * piston**2
    a_open = a_close - math.pi / 4 * rod**2
    return (
        round(operators * a_close * stroke / GAL_IN3, 1),
        round(operators * a_open * stroke / GAL_IN3, 1),
    )


BSR_GAL = swept_gal(BSR_PISTON, BSR_ROD, BSR_STROKE)
CSR_GAL = swept_gal(CSR_PISTON, CSR_ROD, CSR_STROKE)
PIPE_GAL = swept_gal(PIPE_PISTON, PIPE_ROD, PIPE_STROKE)

DEPTH_NOTE = (
    f"Subsea stack at {SS.WATER_DEPTH:.0f} m, sea water {SS.RHO_SW:.0f} kg/m3: the same "
    "depth and sea as the stack workbook (a function on a subsea bank is simulated at the "
    "bank's depth)."
)


# ------------------------------------------------------------ the function workbooks
# Every function's Supply sheet: the stack-mounted bottles it is fed from in normal
# operation (the Banks row); on the stack a sequence feeds it from the Banks row its
# Functions row names instead (its SPM valve, signal delay, vent and seal criterion stay).
BOTTLES_ROWS = {
    "bottle_count": Entry(
        STACK_BOTTLES, None,
        f"The stack-mounted bottles ({STACK_BOTTLES} x 15 gal, the stack workbook's Banks row "
        "'stack bottles'); the stack's sequences feed the function from the Banks row its "
        "Functions row names.",
    ),
    "deck_temperature": Entry(
        SS.T_SURFACE_C, "degC",
        "Assumed: subsea bottles precharged on deck at 20 degC (read at the seabed's 4 degC).",
    ),
}  # fmt: skip


def _function_values(
    project: dict,
    cylinder: dict,
    drill_pipe: dict,
    supply: dict | None = None,
    friction: dict | None = None,
) -> dict:
    """The subsea example's sheets with this function's Project, Cylinder and DrillPipe
    rows replaced (its fluid, well, supply and friction stay unless given)."""
    values = copy.deepcopy(SS.VALUES)
    values["Project"].update(project)
    values["Project"]["water_depth"] = Entry(SS.WATER_DEPTH, "m", DEPTH_NOTE)
    values["Cylinder"].update(cylinder)
    values["DrillPipe"] = drill_pipe
    values["Supply"].update(BOTTLES_ROWS)
    for sheet, rows in (("Supply", supply), ("Friction", friction)):
        if rows:
            values[sheet].update(rows)
    return values


def _piping(ram: str) -> tuple[list, list]:
    """The subsea example's pod and stack piping (assumed there), to this ram's ports."""
    rows = [(line, seg.replace("BSR", ram), *rest) for line, seg, *rest in SS.PIPING]
    return rows, [note.replace("BSR", ram) for note in SS.PIPING_NOTES]


BSR_VALUES = _function_values(
    {
        "project_name": Entry(
            "bopreport example: deepwater stack 18-3/4 in 15K, blind shear ram", None,
            "Function workbook of the stack example (input_sheets/subsea_stack_15k.py).",
        ),
        "function": Entry(
            "Blind shear ram close", None,
            "Both bonnets of the BSR cavity; the stack's EDS and autoshear step it from the "
            "emergency bank.",
        ),
    },
    {},
    SS.VALUES["DrillPipe"],
)  # fmt: skip

CSR_SHEAR = {
    "present": Entry(
        "yes", None,
        "The casing shear ram shears the casing across the stack (scenario 2); "
        "the DrillPipe sheet takes any tube by OD, ID, weight and strengths.",
    ),
    "outer_diameter": Entry(
        9.625, "in",
        "API 5CT 9-5/8 in 53.5 lb/ft casing: OD 9.625 in (a casing, larger than the "
        "drill-pipe sizes the template's usual range covers).",
    ),
    "inner_diameter": Entry(
        8.535, "in", "API 5CT 9-5/8 in 53.5 lb/ft: wall 0.545 in, ID 8.535 in."
    ),
    "nominal_weight": Entry(53.5, "ppf", "API 5CT nominal weight 53.5 lb/ft."),
    "grade": Entry("P-110", None, "API 5CT grade P-110."),
    "yield_strength": Entry(110, "ksi", "API 5CT P-110 minimum yield 110,000 psi."),
    "tensile_strength": Entry(125, "ksi", "API 5CT P-110 minimum tensile 125,000 psi."),
    "shear_method": Entry(
        "distortion_energy", None,
        "No OEM constant for casing is public (Cameron EB702D covers drill pipe), so "
        "distortion energy with the tensile strength (MODEL.md 2), as for the BSR.",
    ),
    "contact_offset": Entry(0, "mm", "Assumed: no blade offset."),
    "shear_rise_fraction": Entry(
        0.15, None, "Assumed, as the BSR: force peaks after 15 % of OD."
    ),
    "shear_sever_fraction": Entry(
        0.35, None, "Assumed, as the BSR: severed after 35 % of OD, 3.4 in past contact "
        "(the blades meet the casing 5.7 in into the 10.5 in stroke, severed at 9.1 in)."
    ),
}  # fmt: skip

CSR_VALUES = _function_values(
    {
        "project_name": Entry(
            "bopreport example: deepwater stack 18-3/4 in 15K, casing shear ram", None,
            "Function workbook of the stack example (input_sheets/subsea_stack_15k.py).",
        ),
        "bop_id": Entry(
            "18-3/4 in 15,000 psi ram BOP, casing shear rams", None,
            "Generic: no OEM publishes the casing-shear bonnet data used here.",
        ),
        "function": Entry(
            "Casing shear ram close", None,
            "Both bonnets of the CSR cavity; the stack's EDS steps it from the emergency "
            "bank.",
        ),
        "ram_type": Entry(
            "shear", None,
            "Casing shear rams: shear the casing (or pipe) across the stack, no seal "
            "(the tool's 'sealed' is the close chamber at its seal pressure).",
        ),
    },
    {
        "piston_diameter": Entry(
            CSR_PISTON, "in",
            f"Assumed: the BSR's {CSR_PISTON} in shear bonnet (no OEM publishes 18-3/4 in "
            "15K casing-shear bonnet dimensions). " + SS.PAIR,
        ),
        "rod_diameter": Entry(
            CSR_ROD, "in",
            f"From closing ratio {CSR_RATIO}:1 of the Cameron Type U large-bore shear bonnet "
            "(parts catalog 2014 p.7), by analogy as for the BSR. " + SS.PAIR,
        ),
        "stroke": Entry(
            CSR_STROKE, "in",
            f"Assumed: as the BSR. Gives {CSR_GAL[0]} gal to close the pair.",
        ),
    },
    CSR_SHEAR,
    supply={
        "regulator_pressure": Entry(
            SS.CHARGE, "psi",
            "The casing shear ram is fed at its bank's own pressure (a high-pressure shear "
            f"circuit, assumed): the model's regulator set at the charge, {SS.CHARGE} psi "
            f"gauge = {STACK_CHARGE} psi above the sea; the stack's sequences set it from "
            "the Banks row instead.",
        ),
    },
)  # fmt: skip

PIPE_VALUES = _function_values(
    {
        "project_name": Entry(
            "bopreport example: deepwater stack 18-3/4 in 15K, upper pipe ram", None,
            "Function workbook of the stack example (input_sheets/subsea_stack_15k.py).",
        ),
        "bop_id": Entry(
            "18-3/4 in 15,000 psi ram BOP, 5-1/2 in pipe rams", None,
            "Generic: no OEM publishes the 18-3/4 in 15K bonnet data used here.",
        ),
        "function": Entry(
            "Upper pipe ram close", None,
            "Both bonnets of the upper pipe ram cavity, on 5-1/2 in drill pipe; the stack's "
            "close-open-close steps it from the stack-mounted bottles.",
        ),
        "ram_type": Entry("pipe", None, "Fixed-bore pipe rams for the 5-1/2 in drill pipe."),
    },
    {
        "piston_diameter": Entry(
            PIPE_PISTON, "in",
            f"Assumed: a {PIPE_PISTON:.0f} in standard bonnet (no OEM publishes 18-3/4 in 15K "
            "bonnet dimensions). " + SS.PAIR,
        ),
        "rod_diameter": Entry(
            PIPE_ROD, "in",
            f"From closing ratio {PIPE_RATIO}:1, the Cameron Type U standard bonnet "
            "(parts catalog 2014 p.7, 13-5/8 in), by analogy. " + SS.PAIR,
        ),
        "stroke": Entry(
            PIPE_STROKE, "in",
            "Assumed: half the 18-3/4 in bore (9.4 in) plus 0.6 in of recess; the pipe ram's "
            f"face is cut for the pipe, so its rams meet at the bore's centre. Gives "
            f"{PIPE_GAL[0]} gal to close the pair.",
        ),
        "moving_mass": Entry(
            300, "kg", "Assumed: 300 kg per side (ram block about 200 kg, piston and rod 100)."
        ),
    },
    {
        "present": Entry(
            "no", None,
            "A pipe ram closes on the pipe and seals; it does not shear. bopreport's scenario "
            "2 is a shear, so it is not run (as the surface example); the free-ram close over "
            "the stroke stands for the close on the pipe.",
        ),
    },
    friction={
        "coulomb_force": Entry(
            20, "kN", "Assumed: 20 kN per side (seals and ram drag), as the surface example."
        ),
        "static_force": Entry(30, "kN", "Assumed: break-away 50 % above Coulomb."),
    },
)  # fmt: skip


def _function_workbook(values: dict, ram: str, title: str):
    piping, notes = _piping(ram)
    return build_workbook(
        values,
        tables={"Piping": piping, "Components": SS.COMPONENTS},
        table_sources={"Piping": notes, "Components": SS.COMPONENT_NOTES},
        title=title,
    )


WORKBOOKS = {
    "bsr.xlsx": (BSR_VALUES, "BSR", "bopreport example: stack 18-3/4 in 15K, blind shear ram"),
    "csr.xlsx": (CSR_VALUES, "CSR", "bopreport example: stack 18-3/4 in 15K, casing shear ram"),
    "upr.xlsx": (PIPE_VALUES, "UPR", "bopreport example: stack 18-3/4 in 15K, upper pipe ram"),
}


# --------------------------------------------------------------- the stack workbook
def _stack_values() -> dict:
    """The stack workbook's own sheets: the BSR as the subsea example, on the stack-mounted
    bottles (the Supply sheet is the Banks row of those bottles, gauge to the surface)."""
    values = copy.deepcopy(SS.VALUES)
    values["Project"].update(
        {
            "project_name": Entry(
                "bopreport example: deepwater stack 18-3/4 in 15K at 1500 m", None,
                "Example workbook of a stack (input_sheets/subsea_stack_15k.py).",
            ),
            "bop_id": Entry(
                "18-3/4 in 15,000 psi subsea stack: 2 annulars, 5 rams", None,
                "Generic: no OEM data used beyond the catalog ratios the sources name.",
            ),
            "function": Entry(
                "Blind shear ram close (pod)", None,
                "The stack's own simulated function: the BSR from the stack-mounted bottles "
                "through the pod regulator, as the subsea example.",
            ),
            "water_depth": Entry(
                SS.WATER_DEPTH, "m",
                "Assumed: 1500 m, as the subsea example. Every function workbook is a subsea "
                "stack at the same depth and sea water.",
            ),
        }
    )  # fmt: skip
    values["Supply"].update(BOTTLES_ROWS)
    values["Supply"].update(
        {
            "sizing_temperature_low": Entry(
                5, "degC",
                "Assumed: the surface unit's coldest hydraulic room, 5 degC (API 16D 3rd ed. "
                "Annex C low temperature); the subsea banks use the seabed's 4 degC.",
            ),
            "sizing_temperature_high": Entry(
                40, "degC", "Assumed: the surface unit's hottest, 40 degC (Annex C high)."
            ),
        }
    )  # fmt: skip
    return values


LAP = SS.LAP
BANKS = [
    # bank, kind, location, bottles, bottle [gal], precharge [psi], charge [psi],
    # minimum [psi], gas_model, time_constant [s] (the thermal law's only), temperature
    # [degC], source
    ["surface unit", "accumulator", "surface", SURFACE_BOTTLES, 15, SURFACE_PRECHARGE,
     SURFACE_CHARGE, SURFACE_MOP, "real", None, SS.T_SURFACE_C,
     f"Assumed: the rig's HPU accumulator bank, {SURFACE_BOTTLES} x 15 gal, charged to 5000 "
     "psi (the HPU of the subsea example), precharge 2000 psi (40 % of the charge), minimum "
     "200 psi above the precharge (the former 30 CFR 250.735(a) rule, kept as a margin), "
     "at 20 degC on the rig. It feeds the annulars, valves and connector through the "
     "conduit (sized only: steps on them are not built)."],
    ["stack bottles", "accumulator", "subsea", STACK_BOTTLES, 15, DECK_PRECHARGE,
     STACK_CHARGE, STACK_MOP, "real", None, SS.T_SEABED_C,
     f"The subsea example's bank read above the sea: charge {SS.CHARGE} psi gauge "
     f"(5000 psi HPU + control-fluid column) less the {P_SEA:.0f} psi sea = {STACK_CHARGE}; "
     f"minimum {SS.MOP} - {P_SEA:.0f} = {STACK_MOP} psi above the sea; precharge "
     f"{DECK_PRECHARGE} psi on deck at 20 degC, which real nitrogen in the sealed bottle reads "
     f"as the example's {SS.PRECHARGE} psi at 4 degC (1500 psi above ambient, {LAP}). "
     f"Assumed: {STACK_BOTTLES} x 15 gal stack-mounted bottles, so that the bank alone passes "
     "every sizing method on the five rams it feeds (API 16D 3rd ed. Annex C Method C, "
     "limited by the pipe rams' 15,000 psi / 7.0 + the sea, needs 75); the conduit's "
     "recharge is not counted."],
    ["emergency bank", "accumulator", "subsea", EDS_BOTTLES, 15, DECK_PRECHARGE,
     STACK_CHARGE, EDS_MOP, "real", None, SS.T_SEABED_C,
     f"Assumed: a dedicated EDS / autoshear bank on the lower stack (API Std 53), "
     f"{EDS_BOTTLES} x 15 gal, charged and precharged as the stack bottles (isolated from "
     f"them by a check valve). Minimum {EDS_MOP} psi above the sea: the pressure the casing "
     "shear needs (bopreport's quasi-static estimate for csr.xlsx, 5273 psi gauge at the "
     f"regulator, less the {P_SEA:.0f} psi sea: 3086 psi, rounded up), so that the sizing "
     f"counts the shear. {EDS_BOTTLES} bottles pass every sizing method (the API RP 53 rule "
     "needs 38) and every EDS step seals; input_sheets/README.md gives the count below which "
     "the casing shear cannot."],
]  # fmt: skip
REGULATORS = [
    # regulator, bank, set_point [psi], cv, source
    ["manifold regulator", "surface unit", MANIFOLD_SET, None,
     "Assumed: 1500 psi manifold pressure (the usual ram and valve operating pressure, "
     "API 16D); no flow capacity given (holds its set point)."],
    ["annular regulator", "surface unit", ANNULAR_SET, None,
     "Assumed: 1500 psi, the annulars' closing pressure at 5-1/2 in pipe (below); the "
     "control-fluid column adds more than the sea takes at the stack."],
    ["pod regulator", "stack bottles", POD_SET, None,
     f"The subsea example's pod regulator: {POD_SET} psi above ambient (assumed there), "
     "entered above the sea as a pod's panel reads it."],
]  # fmt: skip

ANNULAR = (
    "Assumed: an 18-3/4 in 10,000 psi annular (usual on a 15K stack), {close} gal to close, "
    "{open} gal to open (the order of published 18-3/4 in 10K figures; no data sheet read), "
    "1500 psi to close on 5-1/2 in pipe (an OEM chart's figure by pipe size)."
)
VALVE = (
    "Assumed: {n} fail-safe-close hydraulic gate valves, 3-1/16 in 15K, 0.6 gal to open and "
    "0.6 gal to close each, 1500 psi to operate (no public data sheet read); not in the "
    "well-control set; no closing time known."
)
FUNCTIONS = [
    # function, kind, count, close [gal], open [gal], CR, MOPFLPS [psi], well_control,
    # simulated, source, rated [psi], supply, piston [in], rod [in], stroke [in],
    # closing_pressure [psi], workbook, closing_time [s]
    ["upper annular", "annular", 1, 58.0, 45.0, None, None, True, False,
     ANNULAR.format(close=58.0, open=45.0), 10000, "annular regulator", None, None, None,
     1500, None, None],
    ["lower annular", "annular", 1, 58.0, 45.0, None, None, True, False,
     ANNULAR.format(close=58.0, open=45.0), 10000, "annular regulator", None, None, None,
     1500, None, None],
    ["blind shear ram", "ram", 1, None, None, None, None, True, True,
     "This workbook's own function (Cylinder sheet: the subsea example's BSR); volumes and "
     "ratio from its simulation.", None, "pod regulator", None, None, None, None, None, None],
    ["casing shear ram", "ram", 1, CSR_GAL[0], CSR_GAL[1], CSR_RATIO, None, True, False,
     f"The CSR of {FOLDER}/csr.xlsx: {CSR_PISTON} in piston, {CSR_ROD} in rod, "
     f"{CSR_STROKE} in stroke, two operators (assumed; ratio {CSR_RATIO}:1 of the Cameron U "
     "large-bore shear bonnet); fed at the bank's own pressure (a high-pressure shear "
     "circuit, assumed).", None, "stack bottles", None, None, None, None,
     f"{FOLDER}/csr.xlsx", None],
    ["upper pipe ram", "ram", 1, PIPE_GAL[0], PIPE_GAL[1], PIPE_RATIO, None, True, False,
     f"The pipe ram of {FOLDER}/upr.xlsx: {PIPE_PISTON} in piston, {PIPE_ROD} in rod, "
     f"{PIPE_STROKE} in stroke, two operators (assumed; ratio {PIPE_RATIO}:1 of the Cameron "
     "U standard bonnet).", None, "pod regulator", None, None, None, None,
     f"{FOLDER}/upr.xlsx", None],
    ["middle pipe ram", "ram", 1, PIPE_GAL[0], PIPE_GAL[1], PIPE_RATIO, None, True, False,
     "Assumed: the upper pipe ram's bonnet (a variable-bore ram in it); sized only.", None,
     "pod regulator", PIPE_PISTON, PIPE_ROD, PIPE_STROKE, None, None, None],
    ["lower pipe ram", "ram", 1, PIPE_GAL[0], PIPE_GAL[1], PIPE_RATIO, None, True, False,
     "Assumed: the upper pipe ram's bonnet; sized only.", None, "pod regulator",
     PIPE_PISTON, PIPE_ROD, PIPE_STROKE, None, None, None],
    ["choke valves", "valve", 4, 0.6, 0.6, None, None, False, False, VALVE.format(n=4),
     None, "manifold regulator", None, None, None, 1500, None, None],
    ["kill valves", "valve", 4, 0.6, 0.6, None, None, False, False, VALVE.format(n=4),
     None, "manifold regulator", None, None, None, 1500, None, None],
    ["LMRP connector", "connector", 1, 10.0, 12.0, None, None, False, False,
     "Assumed: an 18-3/4 in 15K hydraulic riser connector, 10 gal to lock and 12 gal to "
     "unlock, 1500 psi to operate (no public data sheet read); open = unlatch.", None,
     "manifold regulator", None, None, None, 1500, None, None],
    ["emergency BSR", "ram", 1, BSR_GAL[0], BSR_GAL[1], SS.CLOSING_RATIO,
     None, False, False,
     f"The BSR of {FOLDER}/bsr.xlsx (the subsea example's ram) on the emergency bank's "
     "own pressure: the EDS / autoshear circuit, not a second ram; not in the well-control "
     "set (the pod row is).", None, "emergency bank", None, None, None, None,
     f"{FOLDER}/bsr.xlsx", None],
    ["emergency CSR", "ram", 1, CSR_GAL[0], CSR_GAL[1], CSR_RATIO, None,
     False, False,
     f"The CSR of {FOLDER}/csr.xlsx on the emergency bank: the EDS circuit, not a second "
     "ram.", None, "emergency bank", None, None, None, None, f"{FOLDER}/csr.xlsx", None],
]  # fmt: skip

EDS_DELAY = 2.0
SEQ_TIMER = (
    f"Assumed: the EDS sequencer starts the next function {EDS_DELAY:.0f} s after the "
    "previous one has sealed (no public timing figure)."
)
SEQUENCES = [
    # sequence, step, function, action, start, reference, delay [s], until, duration, source
    ["eds", "1", "emergency BSR", "close", "at", None, 0, None, None,
     "Assumed EDS: the BSR shears the 5-1/2 in drill pipe and seals, from the emergency "
     "bank (API Std 53 emergency disconnect; the order is this example's)."],
    ["eds", "2", "emergency CSR", "close", "after", "1", EDS_DELAY, None,
     None, SEQ_TIMER + " The CSR's workbook shears 9-5/8 in casing."],
    ["autoshear", "1", "emergency BSR", "close", "at", None, 0, None, None,
     "Autoshear: an unplanned LMRP separation fires the BSR from the emergency bank "
     "(API Std 53); one step."],
    ["close_open_close", "1", "upper pipe ram", "close", "at", None, 0, None, None,
     "Close-open-close of the upper pipe ram on the stack-mounted bottles (the function "
     "test API 16D sizes a bank for)."],
    ["close_open_close", "2", "upper pipe ram", "open", "after", "1", 5.0, None, None,
     "Assumed: opened 5 s after it sealed."],
    ["close_open_close", "3", "upper pipe ram", "close", "after", "2", 5.0, None, None,
     "Assumed: closed again 5 s after it opened."],
    ["eds_unlatch", "1", "emergency BSR", "close", "at", None, 0, None, None,
     "The EDS above with the LMRP connector's unlatch at its end: shown to be refused "
     "(a connector step is not built yet; the build says so and runs nothing of it)."],
    ["eds_unlatch", "2", "emergency CSR", "close", "after", "1", EDS_DELAY,
     None, None, SEQ_TIMER],
    ["eds_unlatch", "3", "LMRP connector", "open", "after", "2", EDS_DELAY, None, None,
     SEQ_TIMER + " Open = unlatch."],
]  # fmt: skip
# the sequence included to show a refusal (a connector step is not built yet)
REFUSED = ("eds_unlatch",)


def stack_workbook():
    return build_workbook(
        _stack_values(),
        tables={
            "Piping": SS.PIPING,
            "Components": SS.COMPONENTS,
            "Functions": FUNCTIONS,
            "Banks": BANKS,
            "Regulators": REGULATORS,
            "Sequences": SEQUENCES,
        },
        table_sources={"Piping": SS.PIPING_NOTES, "Components": SS.COMPONENT_NOTES},
        title="bopreport example: 18-3/4 in 15K subsea stack at 1500 m, three banks",
    )


def main(path: Path | None = None) -> Path:
    """Write the stack workbook at ``path`` (default: beside this script) and its function
    workbooks in the folder FOLDER beside it."""
    path = path or HERE / "subsea_stack_15k.xlsx"
    for name, (values, ram, title) in WORKBOOKS.items():
        save_atomic(_function_workbook(values, ram, title), path.parent / FOLDER / name)
    return save_atomic(stack_workbook(), path)


if __name__ == "__main__":
    print(main())
