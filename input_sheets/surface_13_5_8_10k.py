"""Writes input_sheets/surface_13_5_8_10k.xlsx: a 13-5/8 in 10,000 psi pipe ram (5 in pipe
rams in a Cameron Type U) closed from a land-rig accumulator (closing) unit.

The BOP data are the Cameron Type U & UM BOP replacement parts catalog (Cameron
International Corp., PDF dated 2014-12-08, p.7 "Operating Data and Fluid Requirements",
13-5/8 in except 15,000 psi row): 5.8 gal to close and 5.5 gal to open one set of rams,
closing ratio 7.0:1, opening ratio 2.3:1. The catalog gives no piston, rod or stroke
dimensions, so one dimension (the stroke) is assumed and the others follow from the
catalog volumes and ratio (see CYLINDER below). Every other value carries its source or
'Assumed: ... because ...' in the Source column, which the report prints.

One set of rams has two operators fed by one close and one open line (catalog p.8: two
1 in NPT connections per set): the workbook gives one operator's data and
operator_count = 2, so flows and volumes are those of the pair and each ram pushes with
its own piston. See input_sheets/README.md.

Run: python input_sheets/surface_13_5_8_10k.py
"""

from __future__ import annotations

import math
from pathlib import Path

from bopreport.workbook.template import Entry, build_workbook, save_atomic

GAL_IN3 = 231.0  # US gallon [in^3]
CAT = "Cameron Type U & UM BOP parts catalog (2014) p.7"
MUNSON = "Munson, Young & Okiishi, Fundamentals of Fluid Mechanics, table 8.2"
THESIS = "thesis appendix 9.3 / table 4-4"
API53_CFR = (
    "200 psi above precharge, pumps off: the usual Koomey worked example (3000/1000/1200 psi) "
    "and the former 30 CFR 250.735(a), whose sentence was removed in May 2019 (84 FR 21981)"
)

# --- cylinder: one dimension assumed, the rest from the catalog (per set = two operators)
STROKE_IN = 7.5  # assumed, see the note on 'stroke'
CLOSE_GAL, OPEN_GAL, CLOSING_RATIO = 5.8, 5.5, 7.0  # catalog p.7, one set of rams
A_CLOSE = CLOSE_GAL * GAL_IN3 / STROKE_IN  # pair, piston minus tail rod [in^2]
A_OPEN = OPEN_GAL * GAL_IN3 / STROKE_IN  # pair, piston minus operating rod [in^2]
A_ROD = A_CLOSE / CLOSING_RATIO  # closing ratio = close area / rod area
A_PISTON = A_OPEN + A_ROD
A_TAIL = A_PISTON - A_CLOSE


def _dia(area_in2: float) -> float:
    return round(math.sqrt(4.0 * area_in2 / math.pi), 3)


# one operator of the pair: half of each area of the set
D_PISTON_1, D_ROD_1, D_TAIL_1 = _dia(A_PISTON / 2), _dia(A_ROD / 2), _dia(A_TAIL / 2)

PAIR = "Per operator; the set has two (operator_count 2)."

VALUES = {
    "Project": {
        "project_name": Entry(
            "bopreport example: land rig, 13-5/8 in 10K stack", None, "Example workbook."
        ),
        "bop_id": Entry(
            "Cameron Type U 13-5/8 in 10,000 psi, 5 in pipe rams",
            None,
            f"Public data: {CAT}; Cameron U is the usual land-rig ram BOP.",
        ),
        "function": Entry("Pipe ram close (5 in)", None, "One set of pipe rams (two bonnets)."),
        "stack_type": Entry("surface", None, "Land rig: surface stack on the wellhead."),
        "preventer": Entry("ram", None, "Ram preventer."),
        "ram_type": Entry("pipe", None, "5 in pipe rams (catalog p.43 lists 5 in pipe rams)."),
        "bore_size": Entry(13.625, "in", "13-5/8 in nominal bore (API 16A size)."),
        "rated_working_pressure": Entry(10000, "psi", "10,000 psi rating of this BOP."),
        "water_depth": Entry(0, "m", "Surface stack."),
        "revision": Entry("A", None, "First issue of this example."),
        "prepared_by": Entry("bopreport example", None, "Example workbook, no named preparer."),
        "checked_by": Entry("", None, "Blank: to be filled by the checker."),
        "date": Entry("2026-12-12", None, "Date of this example issue."),
        "limit_set": Entry(
            "us_ocs",
            None,
            "The API editions US regulation adopts (30 CFR 250.198: API Std 53 4th ed. + Add. 1, "
            "API 16D 2nd ed.); a land rig is not under 30 CFR 250, but these are the editions "
            "with the best public evidence for their numbers (docs/standards.md).",
        ),
    },
    "Fluid": {
        "density": Entry(
            0.854,
            "SG",
            "Assumed: mineral hydraulic oil (the LWS BOP manual, Shaffer, says 'hydraulic oil is "
            "preferred'); the thesis's OB200 data (thesis table 4-3: SG 0.854 at 20 degC) are used "
            "because no rig-specific fluid sheet is public.",
        ),
        "kinematic_viscosity": Entry(17.7, "cSt", "Thesis table 4-3: OB200, 17.7 cSt at 20 degC."),
        "bulk_modulus": Entry(1.83e9, "Pa", "Thesis table 4-3: OB200, 1.83e9 N/m2."),
        "temperature": Entry(20, "degC", "Assumed: unit and lines at 20 degC."),
        "seawater_density": Entry(1025, "kg/m^3", "Not used (surface stack)."),
    },
    "Supply": {
        "supply_mode": Entry(
            "accumulator", None, "Accumulator (closing) unit: nitrogen bottles and a regulator."
        ),
        "regulator_pressure": Entry(
            1500,
            "psi",
            "Manifold regulator at 1500 psi: the hydraulic operating pressure on the rental data "
            "sheets for this BOP (Patterson and Quail Tools, 13-5/8 in 10K Cameron U, 1500 psi, "
            "max 3000 psi).",
        ),
        "signal_delay": Entry(
            0.5,
            "s",
            "Assumed: driller's remote panel, air pilot to the unit's 4-way valve operator; "
            "no public figure found.",
        ),
        "spm_opening_time": Entry(
            0.5,
            "s",
            "Thesis section 5: the valve opens over about 0.5 s; used for the 4-way valve.",
        ),
        "accumulator_charge_pressure": Entry(
            3000,
            "psi",
            "3000 psi surface accumulator system (worked example 'Calculate bottles required "
            "for Koomey unit', oilandgasdrilling blog 2011; Lapeyrouse, Formulas and "
            "Calculations for Drilling, Production and Workover).",
        ),
        "accumulator_precharge_pressure": Entry(
            1000, "psi", "1000 psi nitrogen precharge of a 3000 psi unit (same sources)."
        ),
        "precharge_temperature": Entry(20, "degC", "Assumed: precharged at 20 degC."),
        "bottle_volume": Entry(
            10,
            "gal",
            "Assumed: 10 gal of gas per bottle, as the worked examples use (oilandgasdrilling "
            "blog; Lapeyrouse); Koomey-type bottles are sold as 10 or 11 gal nominal.",
        ),
        "bottle_count": Entry(
            27,
            None,
            "Assumed: 27 bottles (270 gal of gas), the count the stack sizing of the Functions "
            "sheet needs by its governing method (API 16D 3rd ed. Annex C Method C at the low "
            "temperature, report 2.5); 12 bottles (60 gal usable between 3000 and 1200 psi) "
            "would meet the RP 53 rule only, and the verdict would be FAIL.",
        ),
        "gas_model": Entry(
            "adiabatic",
            None,
            "Assumed: a ram closes in seconds, too fast for heat exchange (rapid discharge, "
            "Fatigati et al. 2018, doi:10.1002/ese3.203); adiabatic is the conservative choice.",
        ),
        "minimum_operating_pressure": Entry(1200, "psi", f"{API53_CFR}: 1000 + 200 psi."),
        "sizing_temperature_low": Entry(
            0,
            "degC",
            "Assumed: 0 degC, a land rig's cold morning, because API 16D 3rd ed. Annex C sizes at "
            "the lowest and highest temperature the unit sees and no site data are public.",
        ),
        "sizing_temperature_high": Entry(
            40, "degC", "Assumed: 40 degC, a hot afternoon on the unit, for the same reason."
        ),
        "regulator_drop": Entry(0, "psi", "Assumed: ideal regulator."),
        "vent_location": Entry(
            "reservoir", None, "The 4-way valve vents the open side to the unit's reservoir."
        ),
        "seal_pressure_fraction": Entry(
            0.9,
            None,
            "Assumed: seal-off when the close chamber holds 90 % of the static supply pressure.",
        ),
    },
    "Cylinder": {
        "piston_diameter": Entry(
            D_PISTON_1,
            "in",
            f"Derived from {CAT} ({CLOSE_GAL} gal close, {OPEN_GAL} gal open per set, closing "
            f"ratio {CLOSING_RATIO}:1) and the assumed stroke: A_piston = A_open + A_rod. "
            f"{PAIR}",
        ),
        "rod_diameter": Entry(
            D_ROD_1,
            "in",
            f"Derived: A_rod = A_close / closing ratio {CLOSING_RATIO} ({CAT}). {PAIR}",
        ),
        "tail_rod_diameter": Entry(
            D_TAIL_1,
            "in",
            "Derived: A_tail = A_piston - A_close. The U operating piston carries a tail rod "
            "(catalog p.9/p.12: 'Seal Ring, Tail Rod'); the larger close than open volume "
            f"(5.8 vs 5.5 gal) gives its size. {PAIR}",
        ),
        "stroke": Entry(
            STROKE_IN,
            "in",
            "Assumed: the catalog gives no stroke. Half the 13-5/8 in bore (6.81 in) plus about "
            "0.7 in of ram recess when open.",
        ),
        "moving_mass": Entry(
            160,
            "kg",
            "Assumed: 160 kg per side (5 in pipe ram block about 100 kg, piston and rods about "
            "60 kg); no public weights of the parts.",
        ),
        "operator_count": Entry(
            2,
            None,
            "Two bonnets (operators) per set of rams, fed by one "
            "close and one open line (catalog p.8).",
        ),
        "dead_volume_close": Entry(
            0.3, "L", "Assumed: 0.3 L per operator (piston clearance and ports)."
        ),
        "dead_volume_open": Entry(0.3, "L", "Assumed, as dead_volume_close."),
        "closing_ratio": Entry(CLOSING_RATIO, None, f"{CAT}: closing ratio 7.0:1."),
        "close_volume": Entry(CLOSE_GAL, "gal", f"{CAT}: 5.8 gal to close one set of rams."),
        "open_volume": Entry(OPEN_GAL, "gal", f"{CAT}: 5.5 gal to open one set of rams."),
    },
    "Friction": {
        "model": Entry("stribeck", None, "Thesis 3.3.1: Coulomb + static (Stribeck) + viscous."),
        "coulomb_force": Entry(
            20,
            "kN",
            "Assumed: 20 kN per side (piston lip seal, rod seals, ram packer and top seal "
            "dragging on the body), about 3.4 % of the 0.60 MN one operator gives at 1500 psi; "
            "no public figure.",
        ),
        "static_force": Entry(30, "kN", "Assumed: break-away 50 % above Coulomb (thesis 3.3.1)."),
        "stribeck_velocity": Entry(
            0.01, "m/s", "Assumed: typical of lubricated hydraulic seals (Tran & Yanada 2013)."
        ),
        "viscous_coefficient": Entry(0.5, "N s/m", "Thesis 3.3.1: sigma_2 0.1-0.7 N s/m."),
    },
    "Well": {
        "mud_density": Entry(10, "ppg", "Assumed: 10 ppg water-based mud."),
        "well_depth": Entry(
            7,
            "m",
            "Assumed: rig floor to ram about 7 m (land-rig substructure); the closing-time test "
            "is done without well pressure, so only the mud column acts.",
        ),
        "mud_viscosity": Entry(25, "cP", "Assumed: plastic viscosity of a 10 ppg mud."),
        "ram_frontal_area": Entry(
            0.38 * 0.18,
            "m^2",
            "Assumed: ram face 0.38 m wide x 0.18 m high per side (fits the cavity).",
        ),
        "ram_width": Entry(0.38, "m", "Assumed: ram block width (one ram)."),
        "drag_model": Entry("haider_levenspiel", None, "Thesis eq. 36."),
    },
    "DrillPipe": {
        "present": Entry(
            "no",
            None,
            "A pipe ram closes on the pipe and seals; it does not shear. bopreport's scenario 2 "
            "is a shear, so it is not run for this pipe ram (the report says so). The 5 in pipe "
            "below is recorded only: it is the pipe these rams are sized for.",
        ),
        "outer_diameter": Entry(5.0, "in", "API 5DP 5 in 19.50 lb/ft: tube OD 5.000 in. Not used."),
        "inner_diameter": Entry(
            4.276, "in", "API 5DP 5 in 19.50 lb/ft: wall 0.362 in, ID 4.276 in."
        ),
        "nominal_weight": Entry(19.5, "ppf", "API 5DP nominal weight 19.50 lb/ft."),
        "grade": Entry("G-105", None, "Recorded only."),
        "yield_strength": Entry(105, "ksi", "API 5DP G-105 minimum yield 105,000 psi."),
        "tensile_strength": Entry(115, "ksi", "API 5DP G-105 minimum tensile 115,000 psi."),
    },
}

IN = 25.4  # mm per inch
SCH80_1IN = 0.957 * IN  # 1 in schedule 80 pipe ID (ASME B36.10M)
SCH80_125 = 1.278 * IN  # 1-1/4 in schedule 80 pipe ID
HOSE_1IN = 1.0 * IN

# line, segment, length [m], inner_diameter [mm], roughness [mm], elevation_change [m], count
PIPING = [
    ("supply", "Unit: regulator to 4-way valve (1 in sch 80)", 2.0, SCH80_1IN, 0.045, 0, 1),
    ("close", "4-way valve to unit close outlet (1 in sch 80)", 1.5, SCH80_1IN, 0.045, 0, 1),
    ("close", "Hose, unit to BOP close port (1 in)", 45.0, HOSE_1IN, 0.05, 1.0, 1),
    ("close", "BOP close port and body passages to both bonnets", 1.0, HOSE_1IN, 0.045, 0, 1),
    ("open", "BOP open passages and port", 1.0, HOSE_1IN, 0.045, 0, 1),
    ("open", "Hose, BOP open port to unit (1 in)", 45.0, HOSE_1IN, 0.05, -1.0, 1),
    ("open", "Unit open inlet to 4-way valve (1 in sch 80)", 1.5, SCH80_1IN, 0.045, 0, 1),
    ("vent", "4-way valve to reservoir (1-1/4 in sch 80)", 2.0, SCH80_125, 0.045, 0, 1),
]
PIPING_NOTES = [
    "Assumed: 2 m of 1 in sch 80 pipe (ID 0.957 in, ASME B36.10M) in the unit; roughness "
    "0.045 mm commercial steel (Munson table 8.1).",
    "Assumed: 1.5 m in the unit, as above.",
    "Assumed: unit 45 m from the BOP (brief range 30-60 m); 1 in ID hose to the 1 in NPT close "
    "port (catalog p.8); roughness 0.05 mm as the thesis hose (table 4-5); BOP ports about 1 m "
    "above the unit.",
    "Assumed: 1 m of 1 in passage; the body routes the flow to both bonnets (catalog p.6).",
    "Assumed: as the close side.",
    "Assumed: as the close hose; back down 1 m to the unit.",
    "Assumed: 1.5 m in the unit.",
    "Assumed: 2 m of 1-1/4 in sch 80 (ID 1.278 in) return to the reservoir.",
]

# line, component, count, loss_coefficient, cv, inner_diameter [mm], role
COMPONENTS = [
    ("supply", "Ball valve, isolation (fully open)", 1, 0.05, None, SCH80_1IN, "fitting"),
    ("supply", "Elbow (regular 90, threaded)", 2, 1.5, None, SCH80_1IN, "fitting"),
    ("supply", "Tee (line flow, threaded)", 1, 0.9, None, SCH80_1IN, "fitting"),
    ("close", "4-way valve, pressure to close port", 1, 10, None, SCH80_1IN, "spm_valve"),
    ("close", "Elbow (regular 90, threaded)", 2, 1.5, None, SCH80_1IN, "fitting"),
    ("close", "Union / hose end (threaded)", 2, 0.08, None, HOSE_1IN, "fitting"),
    ("close", "Exit into the close chamber", 1, 1.0, None, HOSE_1IN, "fitting"),
    ("open", "Entrance from the open chamber (square edged)", 1, 0.5, None, HOSE_1IN, "fitting"),
    ("open", "Union / hose end (threaded)", 2, 0.08, None, HOSE_1IN, "fitting"),
    ("open", "Elbow (regular 90, threaded)", 2, 1.5, None, SCH80_1IN, "fitting"),
    ("open", "4-way valve, open port to vent", 1, 10, None, SCH80_1IN, "spm_valve"),
    ("vent", "Elbow (regular 90, threaded)", 1, 1.5, None, SCH80_125, "fitting"),
    ("vent", "Exit into the reservoir", 1, 1.0, None, SCH80_125, "fitting"),
]
COMPONENT_NOTES = [
    f"{MUNSON}: ball valve fully open K 0.05.",
    f"{MUNSON} (also {THESIS}): regular 90 elbow, threaded, K 1.5.",
    f"{MUNSON} (also {THESIS}): tee, line flow, threaded, K 0.9.",
    "Assumed: the rotary 4-way (selector) valve turns the flow twice, taken as a fully open "
    f"globe valve, K 10 ({MUNSON}); no manufacturer Cv is public. Its loss ramps while it opens.",
    f"{MUNSON}: regular 90 elbow, threaded, K 1.5 (unit piping).",
    f"{MUNSON} (also {THESIS}): union, threaded, K 0.08; one at each hose end.",
    "Munson et al. fig. 8.25: exit into a large volume, K 1.0.",
    "Munson et al. fig. 8.22: square-edged entrance, K 0.5.",
    f"{MUNSON}: union, threaded, K 0.08.",
    f"{MUNSON}: regular 90 elbow, threaded, K 1.5.",
    "Assumed: return path through the same 4-way valve, K 10 as the pressure path, fully open.",
    f"{MUNSON}: regular 90 elbow, threaded, K 1.5.",
    "Munson et al. fig. 8.25: exit, K 1.0.",
]


# Functions on the same bank (issue 13): function, kind, count, close [gal], open [gal],
# closing ratio, MOPFLPS [psi], well_control, simulated, source
HANDBOOK = (
    "textbook value from the drilling-handbook sizing example (Lapeyrouse), not this rig's "
    "equipment: replace it with the OEM figure"
)
FUNCTIONS = [
    [
        "Pipe rams 5 in (simulated)",
        "ram",
        1,
        None,
        None,
        None,
        None,
        True,
        True,
        f"simulation; {CAT}: 5.8 / 5.5 gal",
    ],
    ["Blind rams", "ram", 1, CLOSE_GAL, OPEN_GAL, CLOSING_RATIO, None, True, False, CAT],
    ["Annular 13-5/8 in", "annular", 1, 24.1, None, None, None, True, False, HANDBOOK],
    ["HCR valves (choke, kill)", "valve", 2, 0.46, 0.46, None, None, False, False, HANDBOOK],
]
FUNCTION_NOTES = [
    "The function this workbook simulates: volumes and closing ratio from the simulation.",
    "Second Cameron U ram set, same operators as the pipe rams (catalog p.7).",
    "Assumed: the handbook example's annular, because no annular of this stack is public.",
    "Assumed: the handbook example's valves (open volume taken equal to close).",
]
# Uncertainty sheet (issue 15): parameter, distribution, low, high, unit, source. Three
# inputs and 32 samples keep the build of this example fast.
UNCERTAINTY = [
    (
        "Fluid.kinematic_viscosity",
        "lognormal",
        12,
        26,
        "cSt",
        "17.7 cSt at the assumed 20 degC; a land rig's unit sees about 10-30 degC, x/÷ 1.5 "
        "on a mineral hydraulic oil (viscosity roughly halves per 20 degC, ASTM D341 chart); "
        "taken as the 2-sigma band.",
    ),
    (
        "Friction.coulomb_force",
        "triangular",
        10,
        30,
        "kN",
        "The 20 kN is assumed (no public figure): +/-50 % for seal wear and lubrication, "
        "capped at the 30 kN break-away force.",
    ),
    (
        "Supply.spm_opening_time",
        "uniform",
        0.3,
        0.8,
        "s",
        "The 4-way valve's opening is taken from the thesis's 'about 0.5 s'; air-operated "
        "valves take a few tenths of a second to most of one.",
    ),
]
STUDY = {
    "samples": Entry(32, None, "Small, so the example builds fast; use 200 or more for a design."),
    "seed": Entry(1, None, "Fixed: the report is reproducible."),
    "confidence": Entry(0.95, None, "The p95 seal time is compared with the limits."),
    "verdict_on": Entry("deterministic", None, "The verdict stays on the workbook values."),
}


# Measurements and Calibration sheets (issue 16). No FAT record of this BOP is public: the
# runs are SYNTHETIC, printed by input_sheets/synthetic_runs.py (this workbook's own model
# with every K x 1.25, all else as entered, plus 0.05 s of Gaussian noise, seed 16).
# `bopreport calibrate` should find a loss factor near 1.25 again; `build` compares.
SYNTHETIC = (
    "SYNTHETIC, not measured: bopreport 0.1.0 model of this workbook with every K x 1.25, "
    "+ 0.05 s noise (input_sheets/synthetic_runs.py)"
)
MEASUREMENTS = [
    ("SYNTHETIC-1", "2026-12-17", 1200, None, None, 4.66, None, None, "", SYNTHETIC),
    ("SYNTHETIC-2", "2026-12-17", 1500, None, None, 4.26, 4.29, None, "", SYNTHETIC),
    ("SYNTHETIC-3", "2026-12-17", 2000, None, None, 3.76, 3.8, None, "", SYNTHETIC),
]
CALIBRATION = [
    ("Components.loss_factor", 0.5, 3.0, 1.0, "-"),
]
FIT = {
    "fit_time_uncertainty": Entry(
        0.05, "s", "The synthetic runs' noise (a logged closing time is good to about that)."
    ),
}


def main(path: Path | None = None) -> Path:
    path = path or Path(__file__).with_name("surface_13_5_8_10k.xlsx")
    wb = build_workbook(
        {**VALUES, "Study": {**STUDY, **FIT}},
        tables={
            "Piping": PIPING,
            "Components": COMPONENTS,
            "Functions": FUNCTIONS,
            "Uncertainty": UNCERTAINTY,
            "Measurements": MEASUREMENTS,
            "Calibration": CALIBRATION,
        },
        table_sources={"Piping": PIPING_NOTES, "Components": COMPONENT_NOTES},
        table_notes={"Functions": FUNCTION_NOTES},  # the rows hold their source
        title="bopreport example: 13-5/8 in 10K pipe ram on a land-rig accumulator unit",
    )
    return save_atomic(wb, path)


if __name__ == "__main__":
    print(main())
