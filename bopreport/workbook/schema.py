"""The workbook format as data: every sheet, key and column with its type, dimension,
valid range, usual range, default and description.

The template (template.py), reading and validation (reader.py, cells.py, sheets.py,
rules.py) and the reference page docs/workbook.md (``bopreport schema --markdown``) are
all generated from the tables below, so they cannot drift apart. docs/contract.md
section 1 fixes the names; keys beyond it are what the model (docs/model.md) needs.

Ranges are in SI. ``valid`` bounds are hard (outside: an error); ``usual`` bounds are
what BOP control circuits normally show (outside: a warning that the value is unusual).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import get_args

from bopreport import parameters as P
from bopreport.constants import INCH, LB_PER_FT, PSI, US_GAL
from bopreport.hydraulics.shear_methods import required_by
from bopreport.units import SI_DISPLAY, is_unit_of, quantity_text

REQUIRED = object()  # sentinel: no default, the value must be given


def shown(value: object) -> str:
    if value is None:
        return "blank"
    if isinstance(value, bool):
        return "yes" if value else "no"
    return str(value)


@dataclass(frozen=True)
class When:
    """A condition on other keys of the same sheet: each named key has one of its values.

    A key with ``required_when`` must be given when its condition holds; the rule that
    checks it is ``workbook.rules.required_when``, and the docs and the template's notes
    print :attr:`text`, so the condition is written once.
    """

    conditions: tuple[tuple[str, tuple[object, ...]], ...]
    hint: str = ""  # what to enter, when the key's description does not say it

    def holds(self, values: Mapping[str, object]) -> bool:
        return all(values.get(key) in allowed for key, allowed in self.conditions)

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(key for key, _ in self.conditions)

    @property
    def text(self) -> str:
        """The condition for people, e.g. 'present = yes and shear_method = given'."""
        return " and ".join(
            f"{key} is blank"
            if allowed == (None,)
            else f"{key} = {' / '.join(shown(v) for v in allowed)}"
            for key, allowed in self.conditions
        )


def when(hint: str = "", **conditions: object) -> When:
    """``when(present=True, shear_method=("a", "b"))``: a tuple lists the values allowed."""
    return When(
        tuple((k, v if isinstance(v, tuple) else (v,)) for k, v in conditions.items()),
        hint,
    )


# Conditions shared by several keys.
ACCUMULATOR = when(supply_mode="accumulator")  # the bank: Supply.missing_bank_inputs
PIPE = when(present=True)


def method_needs(key: str) -> When | None:
    """DrillPipe ``key`` is required when a shear method whose record needs it is chosen
    (``ShearMethod.required`` in hydraulics.shear_methods); None when no method needs it."""
    methods = required_by(key)
    return when(present=True, shear_method=methods) if methods else None


@dataclass(frozen=True)
class Key:
    """One row of a parameter sheet."""

    name: str
    kind: str  # "float" | "int" | "str" | "choice" | "bool"
    description: str
    dimension: str = "dimensionless"
    unit: str = "-"  # unit the template offers first
    default: object = REQUIRED  # SI value, None (optional, no value) or REQUIRED
    valid: tuple[float | None, float | None] = (None, None)  # SI, inclusive unless open
    open_low: bool = False  # lower bound exclusive (e.g. lengths > 0)
    usual: tuple[float | None, float | None] = (None, None)
    choices: tuple[str, ...] = ()
    source: str = ""
    required_when: When | None = None  # required when this holds (rules.required_when)

    @property
    def required(self) -> bool:
        return self.default is REQUIRED


@dataclass(frozen=True)
class Column:
    """One column of a table sheet (header ``name [unit]``)."""

    name: str
    kind: str
    description: str
    dimension: str = "dimensionless"
    unit: str = "-"
    default: object = REQUIRED
    valid: tuple[float | None, float | None] = (None, None)
    open_low: bool = False
    usual: tuple[float | None, float | None] = (None, None)
    choices: tuple[str, ...] = ()


@dataclass(frozen=True)
class ParameterSheet:
    name: str
    description: str
    keys: tuple[Key, ...]
    required: bool = True

    def key(self, name: str) -> Key:
        for k in self.keys:
            if k.name == name:
                return k
        raise KeyError(name)


@dataclass(frozen=True)
class TableSheet:
    name: str
    description: str
    columns: tuple[Column, ...]
    required: bool = True
    max_rows: int = 500

    def column(self, name: str) -> Column:
        for c in self.columns:
            if c.name == name:
                return c
        raise KeyError(name)


# Other names data sheets give a choice, read as the choice they name (only in a cell
# whose choices hold it). Keys are written as cells.py compares them: lower case, words
# joined by '_' ("Blind Shear Ram" -> blind_shear_ram). A shearing blind ram (SBR) shears
# and seals: blind_shear; a casing shear ram (CSR) shears and does not seal: shear.
CHOICE_SYNONYMS: dict[str, str] = {
    # RamType
    "blind_shear_ram": "blind_shear",
    "bsr": "blind_shear",
    "shear_blind": "blind_shear",
    "shear_blind_ram": "blind_shear",
    "shearing_blind_ram": "blind_shear",
    "sbr": "blind_shear",
    "shear_ram": "shear",
    "casing_shear_ram": "shear",
    "casing_shear": "shear",
    "csr": "shear",
    "blind_ram": "blind",
    "pipe_ram": "pipe",
    "variable_bore": "vbr",
    "variable_bore_ram": "vbr",
    "variable_ram": "vbr",
    # Preventer / FunctionKind
    "ram_preventer": "ram",
    "ram_type": "ram",
    "ram_bop": "ram",
    "annular_preventer": "annular",
    "annular_bop": "annular",
    # StackType
    "surface_bop": "surface",
    "surface_stack": "surface",
    "subsea_bop": "subsea",
    "subsea_stack": "subsea",
    # GasModel
    "real_gas": "real",
    "real_gas_isothermal": "real",
    "real_isothermal": "real",
    "real_gas_adiabatic": "real_adiabatic",
    "real_gas_isentropic": "real_adiabatic",
    "real_isentropic": "real_adiabatic",
    "ideal_gas_isothermal": "isothermal",
    "ideal_isothermal": "isothermal",
    "boyle": "isothermal",
    "ideal_gas_adiabatic": "adiabatic",
    "ideal_adiabatic": "adiabatic",
    "isentropic": "adiabatic",
    # SupplyMode
    "regulator": "regulated",
    "regulated_supply": "regulated",
    "accumulators": "accumulator",
    "accumulator_bank": "accumulator",
    # lines
    "closing": "close",
    "opening": "open",
    # ComponentRole
    "spm": "spm_valve",
    "sub_plate_mounted_valve": "spm_valve",
    # Distribution
    "gaussian": "normal",
    "log_normal": "lognormal",
}

PARAMETER_HEADER = ("Parameter", "Value", "Unit", "Note", "Source")
# Note is the template's help, Source the user's provenance (what the report
# prints). A workbook without a Source column (the older four-column format) is read too.
NOTE_COLUMN, SOURCE_COLUMN = 4, 5
POS = (0.0, None)
# An operator's diameters and stroke are below 1 m in every BOP built; 10 m is far past
# any of them and keeps areas and volumes finite (1e308 m squared overflows a float).
CYLINDER_SIZE = (0.0, 10.0)

# Physical bounds: a value outside them is not a slip of the unit but something no BOP
# control circuit can hold, so it is an error, not an "unusual value" warning.
# API 16A's highest rating is 20,000 psi and its hydrostatic shell test 1.5 x that; no
# part of a BOP or its control system is built to hold more.
MAX_PRESSURE = 30_000 * PSI
MAX_WALL_TIME = 600.0  # s, one simulation (Solver.max_wall_time)
MAX_BUILD_TIME = 3600.0  # s, one build (Solver.max_build_time)
PRESSURE_SOURCE = "valid up to 30,000 psi: 1.5 x API 16A's highest rating (20K), its shell test"

PROJECT = ParameterSheet(
    "Project",
    "Identification of the BOP function, printed in the report's title block.",
    (
        Key("project_name", "str", "Project or rig name."),
        Key("bop_id", "str", "BOP stack / preventer identifier (tag, serial number)."),
        Key("function", "str", "The function simulated, e.g. 'Upper shear ram close'.", default=""),
        Key(
            "stack_type",
            "choice",
            "Surface or subsea stack: selects the applicable limits.",
            choices=get_args(P.StackType),
            source="API 16D / API Std 53",
        ),
        Key(
            "preventer",
            "choice",
            "Preventer type; bopreport models ram preventers.",
            choices=get_args(P.Preventer),
            default="ram",
        ),
        Key(
            "ram_type",
            "choice",
            "Ram type.",
            choices=get_args(P.RamType),
        ),
        Key(
            "bore_size",
            "float",
            "Nominal bore of the preventer.",
            "length",
            "in",
            valid=POS,
            open_low=True,
            usual=(7.0 * INCH, 21.25 * INCH),
            source="API 16A bore sizes 7-1/16 in to 21-1/4 in",
        ),
        Key(
            "rated_working_pressure",
            "float",
            "Rated working pressure of the preventer.",
            "pressure",
            "psi",
            valid=POS,
            open_low=True,
            usual=(2000 * PSI, 20000 * PSI),
            source="API 16A pressure ratings 2K-20K",
        ),
        Key(
            "water_depth",
            "float",
            "Water depth at the BOP (0 for a surface stack).",
            "length",
            "m",
            default=0.0,
            valid=(0.0, 4000.0),
        ),
        Key(
            "document_number",
            "str",
            "Document number of this calculation note in the company's document control "
            "(printed on page 1, in every page header and in the PDF's metadata).",
            default="",
        ),
        Key("revision", "str", "Document revision of this calculation.", default=""),
        Key("prepared_by", "str", "Name of the preparer.", default=""),
        Key("checked_by", "str", "Name of the checker.", default=""),
        Key("date", "str", "Date of the calculation (text or a date cell).", default=""),
        # the report's revision-history table
        Key(
            "revision_history",
            "str",
            "Earlier revisions for the report's revision table, one per ';': revision, date "
            "and what changed, e.g. 'A 2026-11-02 first issue; B 2026-12-17 regulator 1500 psi'. "
            "The current revision (revision, date, prepared_by, checked_by) is added last.",
            default="",
        ),
        # which shipped limits apply
        Key(
            "limit_set",
            "choice",
            "Shipped limits to check: us_ocs (the editions 30 CFR 250.198 incorporates: API "
            "Std 53 4th ed. + Add. 1, API Spec 16D 2nd ed.), norsok (NORSOK D-001 Rev. 3), "
            "api_latest (API Std 53 5th ed., API 16D 3rd ed.) or all. Default all: without a "
            "jurisdiction, every set is checked so that no set would have failed a PASS.",
            choices=get_args(P.LimitSet),
            default="all",
            source="docs/standards.md",
        ),
        # the report's one unit system
        Key(
            "units",
            "choice",
            "Units of the report and the terminal, in the text, the tables and the figure "
            "axes alike: oilfield (psi, in, ft, US gal, gpm, lbf) or SI (bar, mm, m, L, "
            "L/min, kN). Default as_entered: the system of the unit "
            "Supply.regulator_pressure is entered in (psi: oilfield, else SI). "
            "results.json stays SI.",
            choices=get_args(P.UnitSystem),
            default="as_entered",
            source="docs/report.md",
        ),
    ),
)

FLUID = ParameterSheet(
    "Fluid",
    "Control fluid (Newtonian, slightly compressible) and sea water.",
    (
        Key(
            "density",
            "float",
            "Control fluid density at operating temperature.",
            "density",
            "kg/m^3",
            valid=(100.0, 3000.0),
            usual=(800.0, 1200.0),
        ),
        Key(
            "kinematic_viscosity",
            "float",
            "Control fluid kinematic viscosity.",
            "kinematic_viscosity",
            "cSt",
            valid=(1e-7, 0.1),
            usual=(0.5e-6, 150e-6),
            source="fluid data sheet (viscosity at operating temperature); valid 0.1 cSt "
            "(below every liquid between -50 and 150 degC: water at 150 degC is 0.2 cSt) to "
            "100,000 cSt (a paste that does not flow in a control line)",
        ),
        Key(
            "bulk_modulus",
            "float",
            "Effective bulk modulus of the fluid.",
            "pressure",
            "Pa",
            default=1.5e9,
            valid=(1e7, 5e10),
            usual=(0.5e9, 3.0e9),
            source="default: typical mineral hydraulic oil with some entrained air; valid "
            "10 MPa (as soft as nitrogen gas at 100 bar: a liquid with hose compliance and "
            "air is still 30 x stiffer) to 50 GPa (above every liquid: water 2.2 GPa, "
            "mercury 28.5 GPa; walls and air only lower the effective value)",
        ),
        Key(
            "temperature",
            "float",
            "Fluid and gas temperature.",
            "temperature",
            "degC",
            default=293.15,
            valid=(223.15, 423.15),
            usual=(263.15, 343.15),
        ),
        Key(
            "seawater_density",
            "float",
            "Sea water density (subsea vent, hydrostatics).",
            "density",
            "kg/m^3",
            default=1025.0,
            valid=(900.0, 1100.0),
        ),
        Key(
            "entrained_air_fraction",
            "float",
            "Free air per volume of liquid at atmospheric pressure; softens the fluid at low "
            "pressure so no chamber falls below vacuum (0: no air).",
            default=1.0e-3,
            valid=(0.0, 0.1),
            usual=(0.0, 0.01),
            source="Merritt 1967 sec. 2.6; default: a well-bled system (Simscape uses 5e-3)",
        ),
    ),
)

# A bank's precharge and minimum operating pressure: the surface example's 1000 / 1200 psi
# to the subsea example's 3690 / 3890 psi at depth; up to the charge's usual 7500 psi.
BANK_PRESSURE_USUAL = (500 * PSI, 7500 * PSI)
# a regulator's Cv [US gpm/psi^0.5] outside this is no BOP control regulator: at 0.1 it
# passes about 3 gpm of control fluid at 1000 psi across it, above 100 it is a valve of
# about 3 in bore or more (an order-of-magnitude bound of valve Cv per bore, no standard)
CV_USUAL = (0.1, 100.0)

SUPPLY = ParameterSheet(
    "Supply",
    "Pressure source: a regulated manifold, or an accumulator bank and its regulator; "
    "the SPM valve timing; the vent.",
    (
        Key(
            "supply_mode",
            "choice",
            "regulated: constant pressure after the regulator; accumulator: nitrogen bank "
            "feeding the regulator.",
            choices=get_args(P.SupplyMode),
            default="regulated",
        ),
        Key(
            "regulator_pressure",
            "float",
            "Master regulator set point (manifold pressure).",
            "pressure",
            "psi",
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=(500 * PSI, 5000 * PSI),
            source=PRESSURE_SOURCE,
        ),
        Key(
            "signal_delay",
            "float",
            "Time from the close command to the SPM valve starting to open (pilot, MUX).",
            "time",
            "s",
            default=0.0,
            valid=(0.0, 60.0),
            usual=(0.0, 5.0),
        ),
        Key(
            "spm_opening_time",
            "float",
            "SPM valve travel from shut to fully open.",
            "time",
            "s",
            default=0.5,
            valid=POS,
            open_low=True,
            usual=(0.05, 3.0),
            source="thesis section 5: about 0.5 s",
        ),
        Key(
            "spm_min_opening",
            "float",
            "Residual flow-area fraction of the shut SPM valve (numerical, keeps K finite).",
            default=1e-3,
            valid=(1e-6, 0.1),
        ),
        Key(
            "accumulator_charge_pressure",
            "float",
            "Bank pressure at the start (charged).",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            source=PRESSURE_SOURCE,
            usual=(1500 * PSI, 7500 * PSI),
            required_when=ACCUMULATOR,
        ),
        Key(
            "accumulator_precharge_pressure",
            "float",
            "Nitrogen precharge pressure.",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=BANK_PRESSURE_USUAL,
            source=PRESSURE_SOURCE,
            required_when=ACCUMULATOR,
        ),
        Key(
            "precharge_temperature",
            "float",
            "Gas temperature at precharge (blank: the fluid temperature).",
            "temperature",
            "degC",
            default=None,
            valid=(223.15, 423.15),
        ),
        Key(
            "bottle_volume",
            "float",
            "Gas volume of one accumulator bottle: the nitrogen volume at precharge (the "
            "data sheet's gas volume, which Boyle's law and API 16D sizing use). A bottle's "
            "nominal size can be larger than its gas volume: record the nominal size in "
            "Source.",
            "volume",
            "gal",
            default=None,
            valid=POS,
            open_low=True,
            usual=(1 * US_GAL, 100 * US_GAL),
            required_when=ACCUMULATOR,
        ),
        Key(
            "bottle_count",
            "int",
            "Number of bottles in the bank serving this function.",
            default=0,
            valid=(0, 1000),
            required_when=when(supply_mode="accumulator", hint="at least 1"),
        ),
        Key(
            "gas_model",
            "choice",
            "Nitrogen state: isothermal (n = 1), adiabatic (n = 1.4), real gas isothermal "
            "or real gas isentropic (CoolProp), or thermal: ideal gas whose temperature "
            "exchanges heat with the bottle wall through the thermal time constant "
            "gas_time_constant (Pourmovahed and Otis 1990; between the isothermal and the "
            "adiabatic law; the accumulator check sizes it adiabatic).",
            choices=get_args(P.GasModel),
            default="isothermal",
        ),
        Key(
            "polytropic_exponent",
            "float",
            "Overrides the gas model's exponent n (thermal: the ratio of specific heats).",
            default=None,
            valid=(1.0, 1.67),
        ),
        Key(
            "gas_time_constant",
            "float",
            "Thermal time constant tau of the nitrogen in the bottles (gas_model = thermal): "
            "the time the gas takes to come 63 % of the way back to the bottle wall's "
            "temperature after a fast draw. From the bottle's data sheet or a test "
            "(Pourmovahed and Otis 1990 correlate it with the bottle's size and pressure); "
            "no default.",
            "time",
            "s",
            default=None,
            valid=POS,
            open_low=True,
            usual=(1.0, 1000.0),
            required_when=when(supply_mode="accumulator", gas_model="thermal"),
        ),
        Key(
            "minimum_operating_pressure",
            "float",
            "Minimum bank pressure at which the function must still operate.",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=BANK_PRESSURE_USUAL,
            source=PRESSURE_SOURCE,
        ),
        Key(
            "regulator_drop",
            "float",
            "Pressure the regulator needs above its set point to hold it.",
            "pressure",
            "psi",
            default=0.0,
            valid=(0.0, None),
            usual=(0.0, 500 * PSI),
        ),
        Key(
            "regulator_cv",
            "float",
            "Flow coefficient Cv of the regulator in US gpm/psi^0.5 (data sheet): its outlet "
            "is the set point, or less once the bank less regulator_drop and the valve's "
            "orifice loss SG (q / Cv)^2 at the flow q is below it (accumulator supply only); "
            "blank: holds its set point at any flow.",
            default=None,
            valid=POS,
            open_low=True,
            usual=CV_USUAL,
            source="regulator data sheet",
        ),
        Key(
            "vent_location",
            "choice",
            "Where the open side vents: surface reservoir, or the sea at the BOP depth.",
            choices=get_args(P.VentLocation),
            default="reservoir",
        ),
        Key(
            "seal_pressure",
            "float",
            "Close-chamber pressure that marks seal-off (blank: from mopflps, else "
            "seal_pressure_fraction of the static close-chamber pressure at a reference set "
            "point of 1500 psi above the vent, the same for every set point).",
            "pressure",
            "psi",
            default=None,
            valid=POS,
            open_low=True,
            usual=(100 * PSI, 7500 * PSI),
        ),
        Key(
            "seal_pressure_fraction",
            "float",
            "With no seal_pressure and no mopflps: the fraction of the static close-chamber "
            "pressure at a reference set point of 1500 psi above the vent (the manifold "
            "pressure rams are specified to operate at) that marks seal-off; one pressure "
            "for every regulator set point, never a fraction of a falling bank.",
            default=0.9,
            valid=(0.0, 1.0),
            open_low=True,
        ),
        # the temperature range of the API 16D 3rd ed. Annex C sizing
        Key(
            "sizing_temperature_low",
            "float",
            "Lowest bank temperature for the API 16D 3rd ed. Annex C sizing (Functions sheet).",
            "temperature",
            "degC",
            default=None,
            valid=(173.15, 373.15),
        ),
        Key(
            "sizing_temperature_high",
            "float",
            "Highest bank temperature for the API 16D 3rd ed. Annex C sizing.",
            "temperature",
            "degC",
            default=None,
            valid=(173.15, 423.15),
        ),
        # the OEM's seal criterion
        Key(
            "mopflps",
            "float",
            "Minimum operating pressure for a low-pressure seal (MOPFLPS), from the OEM: "
            "with no seal_pressure, seal-off is at MOPFLPS + well_pressure / closing ratio "
            "at the close chamber (blank: an assumed seal pressure, seal_pressure_fraction of "
            "the static close-chamber pressure at a 1500 psi reference set point above the "
            "vent; the build asks for MOPFLPS).",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=(100 * PSI, 5000 * PSI),
            source="OEM data sheet of the ram; the rule MOPFLPS + P_well / closing ratio is "
            "the practitioners' (secondary sources; docs/model.md section 3)",
        ),
        # the pump recharge check of the stack sizing (API Std 53 5th ed. 6.3.5)
        Key(
            "pump_flow_all",
            "float",
            "Combined output of all accumulator pump systems (constant delivery), for the "
            "recharge check: precharge to charge pressure in 15 min (Functions sheet).",
            "volume_flow",
            "gal/min",
            default=None,
            valid=POS,
            open_low=True,
            source="pump data sheet (electric and air pumps)",
        ),
        Key(
            "pump_flow_one_lost",
            "float",
            "Pump output left with the largest pump system lost, for the recharge check: "
            "precharge to charge pressure in 30 min.",
            "volume_flow",
            "gal/min",
            default=None,
            valid=POS,
            open_low=True,
            source="pump data sheet",
        ),
        Key(
            "deck_temperature",
            "float",
            "Subsea bottles: temperature on deck where they are precharged; the sizing "
            "gives the deck precharge that reads accumulator_precharge_pressure (entered at "
            "depth) at precharge_temperature (the seabed's).",
            "temperature",
            "degC",
            default=None,
            valid=(223.15, 373.15),
        ),
        # what the sheet's pressures are measured from (workbook.references)
        Key(
            "pressure_reference",
            "choice",
            "What regulator_pressure, accumulator_charge_pressure, "
            "accumulator_precharge_pressure and minimum_operating_pressure are measured "
            "from: surface_gauge (gauge to the atmosphere at the surface, what the model "
            "uses) or above_ambient_at_bop (above the sea at the BOP, as a subsea pod's "
            "panel shows them: the sea head rho_sw g water_depth is added). Blank on a "
            "subsea stack: surface_gauge is assumed, with a warning.",
            choices=get_args(P.PressureReference),
            default=None,
            source="docs/model.md section 1 (pressures gauge to the surface atmosphere)",
        ),
    ),
)

# Keys whose usual range a rule checks instead of the cell reader: a set point's usual
# range is above the ambient it works in, so on a subsea stack the value less the sea
# head is compared (workbook.references.usual_above_ambient).
USUAL_BY_RULE = frozenset(
    {("Supply", "regulator_pressure"), ("Supply", "accumulator_charge_pressure")}
)

CYLINDER = ParameterSheet(
    "Cylinder",
    "Ram operator: piston, operating rod, tail rod, stroke and moving mass.",
    (
        Key(
            "piston_diameter",
            "float",
            "Operator piston diameter.",
            "length",
            "m",
            valid=CYLINDER_SIZE,
            open_low=True,
            usual=(0.1, 0.6),
        ),
        Key(
            "rod_diameter",
            "float",
            "Operating (ram) rod diameter, open side.",
            "length",
            "m",
            valid=CYLINDER_SIZE,
            open_low=True,
            usual=(0.02, 0.2),
        ),
        Key(
            "tail_rod_diameter",
            "float",
            "Tail rod diameter, close side (0: none).",
            "length",
            "m",
            default=0.0,
            valid=(0.0, CYLINDER_SIZE[1]),
        ),
        Key(
            "stroke",
            "float",
            "Ram travel from fully open to rams meeting.",
            "length",
            "m",
            valid=CYLINDER_SIZE,
            open_low=True,
            usual=(0.05, 0.8),
        ),
        Key(
            "moving_mass",
            "float",
            "Mass of piston, rods and ram block of one operator.",
            "mass",
            "kg",
            valid=POS,
            open_low=True,
            usual=(5.0, 2000.0),
        ),
        Key(
            "operator_count",
            "int",
            "Identical operators on this circuit (2 for a pair of rams, each with its own "
            "cylinder, fed by the same close and open lines). Diameters, mass, friction and "
            "dead volumes are per operator.",
            default=1,
            valid=(1, 4),
        ),
        Key(
            "dead_volume_close",
            "float",
            "Close-chamber volume with the ram fully open.",
            "volume",
            "L",
            default=0.0,
            valid=(0.0, None),
        ),
        Key(
            "dead_volume_open",
            "float",
            "Open-chamber volume with the ram fully closed.",
            "volume",
            "L",
            default=0.0,
            valid=(0.0, None),
        ),
        # the OEM's figures, checked against the geometry above (not used by
        # the model, which takes the geometry): workbook.oem.geometry_matches_oem
        Key(
            "closing_ratio",
            "float",
            "OEM closing ratio (well pressure over the closing pressure that balances it), "
            "checked against the geometry's close area / rod area; a warning beyond "
            "5 %.",
            default=None,
            valid=POS,
            open_low=True,
            usual=(1.0, 30.0),
            source="OEM data sheet ('operating data'); 5 %: catalog ratios are printed to "
            "0.1 and dimensions rounded, a larger gap is a wrong diameter or data sheet",
        ),
        Key(
            "close_volume",
            "float",
            "OEM fluid to close (gallons to close) of the preventer: checked against close "
            "area x stroke x operator_count; a warning beyond 5 %.",
            "volume",
            "gal",
            default=None,
            valid=POS,
            open_low=True,
            source="OEM data sheet ('fluid requirements')",
        ),
        Key(
            "open_volume",
            "float",
            "OEM fluid to open (gallons to open) of the preventer: checked against open "
            "area x stroke x operator_count; a warning beyond 5 %.",
            "volume",
            "gal",
            default=None,
            valid=POS,
            open_low=True,
            source="OEM data sheet ('fluid requirements')",
        ),
        # the peak chamber pressure is checked against it
        Key(
            "operator_rated_pressure",
            "float",
            "Rated (maximum) working pressure of the ram operator's chambers, from the OEM "
            "data sheet (blank: the peak chamber pressure is not checked, and the report "
            "says so; no standard gives a rating to assume).",
            "pressure",
            "psi",
            default=None,
            valid=POS,
            open_low=True,
            usual=(1500 * PSI, 10000 * PSI),
        ),
    ),
)

# Seal friction of one operator: the thesis's 5 kN, the examples' 20-30 kN a side; a
# tenth of the force a 22 in piston gives at 3000 psi (7.3 MN) is 730 kN. A value a
# factor 3 below 1 kN (5 N for 5 kN) is taken for a slip of the unit.
FRICTION_FORCE_USUAL = (1e3, 750e3)
FRICTION_FORCE_SOURCE = (
    "usual 1-750 kN: the thesis's 5 kN and the examples' 20-30 kN a side, up to a tenth of "
    "the force of a 22 in piston at 3000 psi"
)

FRICTION = ParameterSheet(
    "Friction",
    "Seal friction of the piston and rods (thesis 3.3.1).",
    (
        Key(
            "model",
            "choice",
            "Friction law.",
            choices=get_args(P.FrictionModel),
            default="stribeck",
            source="thesis eq. 31-34",
        ),
        Key(
            "coulomb_force",
            "float",
            "Kinetic (Coulomb) friction force F_c.",
            "force",
            "kN",
            default=0.0,
            valid=(0.0, None),
            usual=FRICTION_FORCE_USUAL,
            source=FRICTION_FORCE_SOURCE,
        ),
        Key(
            "static_force",
            "float",
            "Break-away (static) force F_s >= F_c (blank: F_c).",
            "force",
            "kN",
            default=None,
            valid=(0.0, None),
            usual=FRICTION_FORCE_USUAL,
            source=FRICTION_FORCE_SOURCE,
        ),
        Key(
            "stribeck_velocity",
            "float",
            "Stribeck velocity v_s.",
            "velocity",
            "m/s",
            default=0.01,
            valid=POS,
            open_low=True,
            usual=(1e-4, 0.1),
        ),
        Key(
            "viscous_coefficient",
            "float",
            "Viscous friction coefficient sigma_2.",
            "damping",
            "N s/m",
            default=0.0,
            valid=(0.0, None),
            usual=(0.0, 1e4),
            source="thesis 3.3.1: 0.1-0.7 N s/m; usual up to 1e4 N s/m, which at a ram's "
            "0.1 m/s is 1 kN, the order of the seal friction itself",
        ),
        Key(
            "lugre_sigma0",
            "float",
            "LuGre bristle stiffness sigma_0.",
            "stiffness",
            "N/m",
            default=1e5,
            valid=(0.0, 1e10),
            open_low=True,
            usual=(1e4, 1e8),
            source="thesis 3.3.1: 1e4-1e6 N/m; valid up to 1e10 N/m: stiffer bristles "
            "deflect less than F_c / sigma_0 = 1 um under a 10 kN seal friction, finer than "
            "a seal surface's roughness, and from about 1e15 N/m the bristle state freezes "
            "the ram in the integration (it never moves)",
        ),
        Key(
            "lugre_sigma1",
            "float",
            "LuGre bristle damping sigma_1.",
            "damping",
            "N s/m",
            default=300.0,
            valid=(0.0, None),
            usual=(0.0, 1e6),
            source="thesis 3.3.1: 200-1000 N s/m; usual up to 1e6 N s/m, twice the critical "
            "damping sqrt(sigma_0 m) at the largest usual sigma_0 (1e8 N/m) and mass (2000 kg)",
        ),
        Key(
            "smoothing_velocity",
            "float",
            "Velocity scale of the smoothed sign function (numerical).",
            "velocity",
            "m/s",
            default=1e-4,
            valid=POS,
            open_low=True,
        ),
    ),
)

WELL = ParameterSheet(
    "Well",
    "Wellbore side of the ram: pressure on the rod and mud drag on the ram.",
    (
        Key(
            "well_pressure",
            "float",
            "Bore pressure at the ram (blank: mud_density x g x well_depth).",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            required_when=when(
                well_depth=None,
                hint="give well_pressure, or mud_density with well_depth "
                "(0 is a valid well pressure)",
            ),
            source=PRESSURE_SOURCE,
        ),
        Key(
            "masp",
            "float",
            "Maximum anticipated surface pressure (MASP) of the well, taken as the bore "
            "pressure at the ram for the regulator settings that seal under MASP (30 CFR "
            "250.731(a)(5)). Blank: the well pressure stands in, and the report says so.",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            source="30 CFR 250.731(a)(5); API Std 53 (MASP)",
        ),
        Key(
            "mud_density",
            "float",
            "Drilling mud density.",
            "density",
            "ppg",
            default=1200.0,
            valid=(500.0, 3000.0),
            usual=(1000.0, 2300.0),
        ),
        Key(
            "well_depth",
            "float",
            "Mud column height above the ram (rig floor to ram).",
            "length",
            "m",
            default=None,
            valid=(0.0, 15000.0),
        ),
        Key(
            "mud_viscosity",
            "float",
            "Mud dynamic (plastic) viscosity, for the drag.",
            "dynamic_viscosity",
            "cP",
            default=0.03,
            valid=POS,
            open_low=True,
        ),
        Key(
            "ram_frontal_area",
            "float",
            "Ram face area pushing through the mud.",
            "area",
            "m^2",
            default=0.0,
            valid=(0.0, None),
        ),
        Key(
            "ram_width",
            "float",
            "Ram width, the length scale of the drag Reynolds number.",
            "length",
            "m",
            default=0.0,
            valid=(0.0, None),
        ),
        Key(
            "drag_model",
            "choice",
            "Mud drag on the ram.",
            choices=get_args(P.DragModel),
            default="haider_levenspiel",
            source="thesis eq. 35-36",
        ),
    ),
)

DRILL_PIPE = ParameterSheet(
    "DrillPipe",
    "Tubular in the bore for scenario 2 and the shear force it takes.",
    (
        Key(
            "present",
            "bool",
            "Is a drill pipe in the bore (scenario 2 is run)?",
            choices=("yes", "no"),
            default=False,
        ),
        Key(
            "outer_diameter",
            "float",
            "Tube body outer diameter.",
            "length",
            "in",
            default=None,
            valid=POS,
            open_low=True,
            usual=(2.375 * INCH, 6.625 * INCH),
            required_when=PIPE,
        ),
        Key(
            "inner_diameter",
            "float",
            "Tube body inner diameter.",
            "length",
            "in",
            default=None,
            valid=(0.0, None),
            # API 5DP tube bodies: 1.815 in (2-3/8 in 6.65 ppf) to 5.965 in (6-5/8 in 25.2)
            usual=(1.0 * INCH, 6.2 * INCH),
            required_when=PIPE,
        ),
        Key(
            "nominal_weight",
            "float",
            "Nominal weight per length (cameron_eb702d: blank uses the dimensional "
            "w' = 2.92 (OD^2 - ID^2) lb/ft).",
            "linear_density",
            "ppf",
            default=None,
            valid=POS,
            open_low=True,
            # API 5DP 2-3/8 in 4.85 ppf to 6-5/8 in 27.7 ppf; heavy-weight pipe and casing
            # to about 70 ppf
            usual=(4.0 * LB_PER_FT, 80.0 * LB_PER_FT),
            required_when=method_needs("nominal_weight"),
        ),
        Key("grade", "str", "Steel grade (E-75, X-95, G-105, S-135 ...).", default=""),
        Key(
            "yield_strength",
            "float",
            "Minimum yield strength.",
            "pressure",
            "ksi",
            default=None,
            valid=POS,
            open_low=True,
            usual=(55e3 * PSI, 165e3 * PSI),
            required_when=PIPE,
            source="API 5DP grade",
        ),
        Key(
            "tensile_strength",
            "float",
            "Minimum tensile (ultimate) strength.",
            "pressure",
            "ksi",
            default=None,
            valid=POS,
            open_low=True,
            # API 5CT H-40 60 ksi, API 5DP E-75 100 ksi to V-150 160 ksi, 165 ksi grades
            usual=(60e3 * PSI, 180e3 * PSI),
            source="API 5DP grade",
        ),
        Key(
            "shear_method",
            "choice",
            "Peak shear force method.",
            choices=get_args(P.ShearMethod),
            default="distortion_energy",
            source="docs/model.md section 2; thesis eq. 50-54",
        ),
        Key(
            "shear_force",
            "float",
            "Peak shear force per ram, from a shear test or the OEM (shear_method given).",
            "force",
            "kN",
            default=None,
            valid=POS,
            open_low=True,
            # sigma A / sqrt(3): 2-3/8 in E-75 tubing about 330 kN, 5-1/2 in S-135 2,200 kN,
            # heavy casing above 10,000 kN; a wireline or a small coiled tubing tens of kN
            usual=(20e3, 15e6),
            required_when=method_needs("shear_force"),
        ),
        Key(
            "shear_strength_factor",
            "float",
            "Shear strength over yield strength for tau_a (von Mises: 0.577).",
            default=1.0 / math.sqrt(3.0),
            valid=(0.3, 1.0),
            usual=(0.5, 0.8),  # Tresca 0.5, von Mises 0.577; shear tests to about 0.8
        ),
        Key(
            "oem_c1",
            "float",
            "OEM constant C1 (from the OEM bulletin).",
            default=None,
            valid=POS,
            open_low=True,
            required_when=method_needs("oem_c1"),
        ),
        Key(
            "oem_c2",
            "float",
            "OEM constant C2 (wellbore pressure term).",
            default=None,
            valid=(0.0, None),
            required_when=method_needs("oem_c2"),
        ),
        Key(
            "oem_c3",
            "float",
            "OEM constant C3 (ram type / pipe grade). With shear_method cameron_eb702d: blank "
            "takes it from the C3 table by oem_ram_type and grade; entered, it overrides the "
            "table (give shear_bulletin_revision).",
            default=None,
            valid=POS,
            open_low=True,
            required_when=method_needs("oem_c3"),
        ),
        Key(
            "contact_offset",
            "float",
            "Blade ahead of the ram face: contact comes earlier by this much.",
            "length",
            "mm",
            default=0.0,
            valid=(0.0, None),
            usual=(0.0, 0.1),  # a blade's lead is millimetres to centimetres
        ),
        # Cameron EB 702 D (shear_method cameron_eb702d): C3 by ram type and grade
        Key(
            "oem_ram_type",
            "str",
            "OEM ram designation for the C3 table of shear_method cameron_eb702d (ISR, SBR "
            "...; hydraulics.shear.C3_TABLE).",
            default="",
        ),
        Key(
            "shear_bulletin_revision",
            "str",
            "Bulletin and revision the shear constants come from (e.g. 'EB 702 D'); with "
            "shear_method cameron_eb702d and an entered oem_c3 it is required (C3 differs "
            "between revisions), and it picks the table row where revisions differ.",
            default="",
        ),
        Key(
            "shear_rise_fraction",
            "float",
            "Penetration at which the shear force peaks, as a fraction of OD.",
            default=0.15,
            valid=(0.0, 0.5),
            open_low=True,
        ),
        Key(
            "shear_sever_fraction",
            "float",
            "Penetration at which the pipe is severed, as a fraction of OD.",
            default=0.35,
            valid=(0.0, 0.5),
            open_low=True,
        ),
    ),
)

SOLVER = ParameterSheet(
    "Solver",
    "Numerical settings (optional sheet; the defaults suit most cases).",
    (
        Key(
            "method",
            "choice",
            "scipy solve_ivp stiff method.",
            choices=get_args(P.SolverMethod),
            default="LSODA",
        ),
        Key("rtol", "float", "Relative tolerance.", default=1e-4, valid=(1e-12, 1e-2)),
        Key(
            "atol_scale",
            "float",
            "Absolute tolerance relative to each state's scale.",
            default=1e-6,
            valid=(1e-14, 1e-2),
        ),
        Key(
            "time_horizon",
            "float",
            "Longest simulated time (blank: 3 x the strictest applicable limit).",
            "time",
            "s",
            default=None,
            valid=POS,
            open_low=True,
        ),
        Key(
            "max_wall_time",
            "float",
            "Computer time allowed for one simulation.",
            "time",
            "s",
            default=60.0,
            valid=(0.0, MAX_WALL_TIME),
            open_low=True,
            source="at most 10 min: a build runs up to about 50 simulations",
        ),
        Key(
            "max_rhs_evaluations",
            "int",
            "Right-hand-side evaluations allowed.",
            default=2_000_000,
            valid=(1000, 100_000_000),
        ),
        # the whole build's budget
        Key(
            "max_build_time",
            "float",
            "Computer time allowed for the whole build (simulations, studies, plots, PDF); "
            "past it the build stops with exit 3, naming the stage that ran out.",
            "time",
            "s",
            default=600.0,
            valid=(0.0, MAX_BUILD_TIME),
            open_low=True,
            source="default 10 min (the thesis case builds in about 20 s); at most 1 h",
        ),
        # research option, off by default
        Key(
            "credit_dynamic_shear",
            "bool",
            "Count a shear that only a transient surge completes (the quasi-static chamber "
            "pressure cannot hold the peak shear force) as closed. Research only: no OEM or "
            "regulator credits a surge; the report says so on page 1 when yes.",
            choices=("yes", "no"),
            default=False,
        ),
        # the segmented (wave-carrying) line model, off by default
        Key(
            "line_segments",
            "int",
            "Cells per line: 1 is the lumped model (one rigid column per line); N > 1 "
            "splits every line into N cells that carry pressure waves, with the Piping "
            "sheet's wall compliance (docs/model.md, lines as wave-carrying conduits).",
            default=1,
            valid=(1, 256),
            source="1: the lumped model; the convergence rule (closing time within 0.1 % "
            "on doubling N) gives 4 on the shipped surface and subsea examples (2-3 x the "
            "lumped cost) and 32 on the thesis case with its 500 m lines (300-430 x)",
        ),
    ),
    required=False,
)

LINE_CHOICES = P.LINE_NAMES

PIPING = TableSheet(
    "Piping",
    "Pipe and hose runs of each line, in flow order. supply: regulator to SPM close valve; "
    "close: SPM valve to close chamber; open: open chamber to SPM open valve; vent: SPM "
    "valve to vent. close and open need at least one row.",
    (
        Column("line", "choice", "Line the run belongs to.", choices=LINE_CHOICES),
        Column("segment", "str", "Name of the run (from - to)."),
        Column("length", "float", "Length of one run.", "length", "m", valid=POS, open_low=True),
        Column(
            "inner_diameter",
            "float",
            "Inner diameter.",
            "length",
            "mm",
            valid=POS,
            open_low=True,
            usual=(3e-3, 0.2),
        ),
        Column(
            "roughness",
            "float",
            "Absolute wall roughness.",
            "length",
            "mm",
            default=0.0,
            valid=(0.0, None),
            usual=(0.0, 0.5e-3),
        ),
        Column(
            "elevation_change",
            "float",
            "Rise of one run in flow direction.",
            "length",
            "m",
            default=0.0,
        ),
        Column("count", "int", "Number of identical runs in series.", default=1, valid=(1, 10000)),
        # wall compliance, used by the segmented line model
        # (Solver.line_segments > 1); blank: a rigid wall, its compliance taken as part
        # of Fluid.bulk_modulus
        Column(
            "wall_thickness",
            "float",
            "Steel pipe wall thickness (Korteweg wave speed, E = 207 GPa); blank: rigid wall. "
            "Used only with Solver.line_segments > 1.",
            "length",
            "mm",
            default=None,
            valid=POS,
            open_low=True,
            usual=(0.5e-3, 50e-3),
        ),
        Column(
            "volumetric_expansion",
            "float",
            "Hose volumetric expansion per unit pressure and length (data sheet); blank: "
            "rigid wall. Used only with Solver.line_segments > 1.",
            "volume_expansion",
            "cm^3/(m MPa)",
            default=None,
            valid=(0.0, None),
            usual=(0.0, 20e-12),
        ),
    ),
)

COMPONENTS = TableSheet(
    "Components",
    "Fittings and valves with their loss coefficients (K referred to inner_diameter, or "
    "Cv in US gpm/psi^0.5). The sheet may be empty.",
    (
        Column("line", "choice", "Line the component sits in.", choices=LINE_CHOICES),
        Column("component", "str", "Name (tee, elbow, SPM valve ...)."),
        Column("count", "int", "Number of identical components.", default=1, valid=(1, 10000)),
        Column(
            "loss_coefficient",
            "float",
            "Loss coefficient K per component.",
            default=None,
            valid=(0.0, None),
        ),
        Column(
            "cv",
            "float",
            "Flow coefficient Cv per component (instead of K).",
            default=None,
            valid=POS,
            open_low=True,
        ),
        Column(
            "inner_diameter",
            "float",
            "Bore the K refers to.",
            "length",
            "mm",
            valid=POS,
            open_low=True,
            usual=(3e-3, 0.2),  # the bores of the lines they sit in (Piping.inner_diameter)
        ),
        Column(
            "role",
            "choice",
            "spm_valve: the directional valve whose loss ramps as it opens.",
            default="fitting",
            choices=get_args(P.ComponentRole),
        ),
    ),
    required=False,
)

# The shipped limits (compliance/data/limits.csv) are 30-60 s with band edges at 18-3/4
# and 20 in; a band edge is a bore (API 16A 7-1/16 to 21-1/4 in; 0 is the open start).
LIMIT_TIME_USUAL = (5.0, 180.0)
LIMIT_BORE_USUAL = (0.0, 30.0 * INCH)

LIMITS = TableSheet(
    "Limits",
    "Optional extra or overriding limits (same standard, edition, stack type, preventer "
    "and quantity replace a shipped row).",
    (
        Column("standard", "str", "Standard (API 16D, API Std 53, NORSOK D-001, company)."),
        Column("edition", "str", "Edition or revision."),
        Column("clause", "str", "Clause or section.", default=""),
        Column(
            "stack_type",
            "choice",
            "Stack type.",
            default="any",
            choices=get_args(P.LimitStackType),
        ),
        Column(
            "preventer", "choice", "Preventer.", default="any", choices=get_args(P.LimitPreventer)
        ),
        Column(
            "bore_min",
            "float",
            "Smallest bore the limit applies to (inclusive).",
            "length",
            "in",
            default=0.0,
            valid=(0.0, None),
            usual=LIMIT_BORE_USUAL,
        ),
        Column(
            "bore_max",
            "float",
            "Bore from which the limit no longer applies.",
            "length",
            "in",
            default=None,
            valid=(0.0, None),
            usual=LIMIT_BORE_USUAL,
        ),
        Column(
            "quantity",
            "choice",
            "What is limited.",
            default="response_time",
            choices=get_args(P.LimitQuantity),
        ),
        Column(
            "limit",
            "float",
            "Limit value.",
            "time",
            "s",
            valid=POS,
            open_low=True,
            usual=LIMIT_TIME_USUAL,
        ),
        Column("source", "str", "Where the value was taken from.", default=""),
        # the engineer's confirmation against the standard's own text: a row with the
        # standard, edition, stack type, preventer, quantity and limit of a shipped row
        # confirms it (compliance.limits.merge_limits) instead of replacing it
        Column(
            "quoted_text",
            "str",
            "The requirement's wording as read in the standard (quote it), for a confirmed row.",
            default="",
        ),
        Column(
            "confirmed_by",
            "str",
            "Name of the engineer who read the clause and wording in the standard; with the "
            "values of a shipped row it confirms that row (the report's sign-off names them).",
            default="",
        ),
    ),
    required=False,
)


# ------------------------------------------------------ uncertainty and study
# Optional: with an Uncertainty row, build also runs bopreport.studies.uncertainty (a
# one-at-a-time sensitivity and a Latin-hypercube sample of all rows together).

STUDY = ParameterSheet(
    "Study",
    "Settings of the uncertainty study (optional sheet; used when the Uncertainty sheet has rows).",
    (
        Key(
            "samples",
            "int",
            "Latin-hypercube samples (each one simulation per closing scenario); "
            "bopreport build --samples N overrides.",
            default=200,
            valid=(2, 100_000),
        ),
        Key(
            "seed",
            "int",
            "Seed of the sampling: the same seed gives the same samples, so a report is "
            "reproducible.",
            default=1,
            valid=(0, 2**32 - 1),
        ),
        Key(
            "confidence",
            "float",
            "Quantile of the seal time compared with the limits, and the level of the "
            "exceedance-probability intervals.",
            default=0.95,
            valid=(0.5, 0.999),
        ),
        Key(
            "verdict_on",
            "choice",
            "deterministic: the verdict is the workbook values' check (the study is "
            "information); quantile: the seal time at the confidence quantile must meet "
            "every limit.",
            choices=get_args(P.VerdictOn),
            default="deterministic",
        ),
        Key(
            "sequence_samples",
            "int",
            "Samples of each stack sequence's total time (each one run of the whole "
            "sequence); blank: samples, at most 16; 0: not run. Information only: no limit "
            "names a sequence.",
            default=None,
            valid=(0, 100_000),
        ),
    ),
    required=False,
)

UNCERTAINTY = TableSheet(
    "Uncertainty",
    "Uncertain inputs, one per row: a parameter key as Sheet.key (Friction.coulomb_force, "
    "Fluid.kinematic_viscosity, ...) or a table factor (Components.loss_factor multiplies "
    "every K, Piping.length_factor every length, Piping.roughness_factor every roughness; "
    "unit -). low and high are in the row's unit and within the parameter's valid range. "
    "uniform: between low and high; triangular: the workbook value is the mode; normal: "
    "low/high = mean -/+ 2 sigma; lognormal: likewise on the log (low > 0).",
    (
        Column("parameter", "str", "Sheet.key of a number on a parameter sheet, or a factor."),
        Column(
            "distribution",
            "choice",
            "Distribution of the input.",
            default="uniform",
            choices=get_args(P.Distribution),
        ),
        Column("low", "float", "Lower bound (mean - 2 sigma for normal), in the row's unit."),
        Column("high", "float", "Upper bound (mean + 2 sigma for normal), in the row's unit."),
        Column("unit", "str", "Unit of low and high (- or blank for a factor).", default=""),
        Column("source", "str", "Why this range: data sheet, test, judgement.", default=""),
    ),
    required=False,
)

# ------------------------------------------------ measurements and calibration
# Optional: a Measurements row is one acceptance-test run (FAT/SAT); build compares the
# model with it, `bopreport calibrate` fits the Calibration rows' parameters to it
# (bopreport.studies.calibration). The fit's weights are keys of the Study sheet.

FIT_KEYS = (
    Key(
        "fit_time_uncertainty",
        "float",
        "Calibration: standard uncertainty of a measured closing or seal time (stopwatch, "
        "logger resolution); a time residual is divided by it (its weight is 1 / this).",
        "time",
        "s",
        default=0.1,
        valid=(1e-4, 60.0),
    ),
    Key(
        "fit_pressure_uncertainty",
        "float",
        "Calibration: standard uncertainty of a traced pressure (transducer accuracy); "
        "each trace sample's pressure residual is divided by it.",
        "pressure",
        "psi",
        default=50 * PSI,
        valid=(1.0, MAX_PRESSURE),
    ),
    Key(
        "fit_position_uncertainty",
        "float",
        "Calibration: standard uncertainty of a traced ram position.",
        "length",
        "in",
        default=0.1 * INCH,
        valid=(1e-6, 1.0),
    ),
    Key(
        "fit_trace_points",
        "int",
        "Calibration: samples taken from each trace channel (evenly in time) for the fit, "
        "so a long trace does not outweigh the measured times by its length alone.",
        default=20,
        valid=(2, 1000),
    ),
    Key(
        "fit_starts",
        "int",
        "Calibration: starting points of the fit when at most three parameters are "
        "fitted (the Calibration initial values, then a Latin hypercube of the bounds).",
        default=3,
        valid=(1, 20),
    ),
    Key(
        "calibration",
        "str",
        "Written by bopreport calibrate into calibrated.xlsx ('fitted to <runs> on <date>'): "
        "says that the Calibration rows' values in this workbook are fitted ones.",
        default="",
    ),
    Key(
        "calibration_fit",
        "str",
        "Written by bopreport calibrate: each fitted parameter with its value and standard "
        "error in the unit entered ('Friction.coulomb_force = 20.1 kN +/- 0.3'); page 1 of "
        "a build prints it.",
        default="",
    ),
    Key(
        "calibration_not_fitted",
        "str",
        "Written by bopreport calibrate: the Calibration rows the runs did not inform, left "
        "at the workbook value (space-separated names); they are not calibrated.",
        default="",
    ),
)
STUDY = ParameterSheet(STUDY.name, STUDY.description, STUDY.keys + FIT_KEYS, STUDY.required)

# Usual ranges of a measured run: the set point as the Supply's (500 psi) up to the
# bank's (7500 psi: a regulator is below its bank, and on a subsea stack includes the sea
# head); the well up to API 16A's highest rating (20K); the fluid temperature as the
# Fluid sheet's; times from a small ram's second to an annular's minutes (the limits are
# 30-60 s); a close volume as the Functions sheet's (up to 100 gal).
MEASURED_TIME_USUAL = (0.5, 180.0)

MEASUREMENTS = TableSheet(
    "Measurements",
    "Acceptance-test runs (FAT/SAT), one per row: the regulator set point and the measured "
    "closing time, with the seal time, close volume, well pressure, fluid temperature and a "
    "trace file when recorded (blank: the workbook's value). A trace is a CSV file beside "
    "the workbook: a time column and one or more of close_pressure, regulator_pressure, "
    "position, each with its unit in brackets (time [s], close_pressure [psi]).",
    (
        Column("reference", "str", "Test reference (procedure, run number)."),
        Column("date", "str", "Date of the run.", default=""),
        Column(
            "regulator_pressure",
            "float",
            "Regulator set point of the run.",
            "pressure",
            "psi",
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=(500 * PSI, 7500 * PSI),
        ),
        Column(
            "well_pressure",
            "float",
            "Well (bore) pressure during the run (blank: the Well sheet's).",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            usual=(0.0, 20000 * PSI),
        ),
        Column(
            "fluid_temperature",
            "float",
            "Fluid temperature (blank: the Fluid sheet's); it sets the bank gas temperature, "
            "the viscosity stays the Fluid sheet's value.",
            "temperature",
            "degC",
            default=None,
            valid=(223.15, 423.15),
            usual=(263.15, 343.15),
        ),
        Column(
            "closing_time",
            "float",
            "Measured time from the command to full stroke.",
            "time",
            "s",
            valid=POS,
            open_low=True,
            usual=MEASURED_TIME_USUAL,
        ),
        Column(
            "seal_time",
            "float",
            "Measured time from the command to the seal (blank: not measured).",
            "time",
            "s",
            default=None,
            valid=POS,
            open_low=True,
            usual=MEASURED_TIME_USUAL,
        ),
        Column(
            "close_volume",
            "float",
            "Measured fluid volume to close (blank: not measured).",
            "volume",
            "gal",
            default=None,
            valid=POS,
            open_low=True,
            usual=(0.0, 100 * US_GAL),
        ),
        Column(
            "trace_file", "str", "CSV file of the run's trace, beside the workbook.", default=""
        ),
        Column("note", "str", "Remarks (synthetic data say so here).", default=""),
    ),
    required=False,
)

CALIBRATION = TableSheet(
    "Calibration",
    "Parameters bopreport calibrate fits to the Measurements runs, one per row, named as on "
    "the Uncertainty sheet (Sheet.key, or a table factor such as Components.loss_factor); "
    "low, high and initial in the row's unit, within the parameter's valid range.",
    (
        Column("parameter", "str", "Sheet.key of a number on a parameter sheet, or a factor."),
        Column("low", "float", "Lower bound of the fit, in the row's unit."),
        Column("high", "float", "Upper bound of the fit, in the row's unit."),
        Column(
            "initial",
            "float",
            "Starting value of the fit (blank: the workbook value, or 1 for a factor).",
            default=None,
        ),
        Column(
            "unit", "str", "Unit of low, high and initial (- or blank for a factor).", default=""
        ),
    ),
    required=False,
)

PARAMETER_SHEETS: tuple[ParameterSheet, ...] = (
    PROJECT,
    FLUID,
    SUPPLY,
    CYLINDER,
    FRICTION,
    WELL,
    DRILL_PIPE,
    SOLVER,
    STUDY,
)
# ---------------------------------------------------------------- Functions
FUNCTIONS = TableSheet(
    "Functions",
    "Optional: every function on the same accumulator bank (annulars, rams, valves, "
    "connectors), for the stack's accumulator sizing by API 16D and the API RP 53 rule. "
    "Mark the simulated function with simulated = yes (its blank volumes and closing "
    "ratio come from the simulation); without such a row it is added from the simulation.",
    (
        Column("function", "str", "Name (upper annular, blind shear ram, HCR valve ...)."),
        Column(
            "kind", "choice", "Kind of function.", default="ram", choices=get_args(P.FunctionKind)
        ),
        Column("count", "int", "Number of identical functions.", default=1, valid=(1, 100)),
        Column(
            "close_volume",
            "float",
            "Control fluid to close one (OEM data). Required unless simulated = yes.",
            "volume",
            "gal",
            default=None,
            valid=(0.0, None),
            usual=(0.0, 100 * US_GAL),
        ),
        Column(
            "open_volume",
            "float",
            "Control fluid to open one (OEM data).",
            "volume",
            "gal",
            default=None,
            valid=(0.0, None),
        ),
        Column(
            "closing_ratio",
            "float",
            "Closing ratio (well pressure / closing pressure that balance), OEM data.",
            default=None,
            valid=POS,
            open_low=True,
            usual=(1.0, 30.0),
        ),
        Column(
            "mopflps",
            "float",
            "Minimum operating pressure for a low-pressure seal (OEM data).",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
        ),
        Column(
            "well_control",
            "bool",
            "In the well-control sequence (16D 3rd ed. Annex C Method C).",
            default=True,
        ),
        Column("simulated", "bool", "This row is the simulated function.", default=False),
        Column("source", "str", "Where the row's data come from.", default=""),
        Column(
            "rated_pressure",
            "float",
            "The function's own rated working pressure (blank: the stack's RWP), for its "
            "RWP / closing ratio (a 5K annular on a 10K stack).",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
        ),
        # the stack (contract section 5): what feeds the function and its operator data
        Column(
            "supply",
            "str",
            "The Regulators or Banks row that feeds the function (blank: a sizing-only row; "
            "with a Banks sheet every row needs one).",
            default="",
        ),
        Column(
            "piston_diameter",
            "float",
            "Ram: operator piston diameter (OEM data; not needed with a workbook).",
            "length",
            "in",
            default=None,
            valid=CYLINDER_SIZE,
            open_low=True,
            usual=(0.05, 0.8),
        ),
        Column(
            "rod_diameter",
            "float",
            "Ram: operating (ram) rod diameter, open side (as on the Cylinder sheet).",
            "length",
            "in",
            default=None,
            valid=CYLINDER_SIZE,
            open_low=True,
            usual=(0.01, 0.3),
        ),
        Column(
            "stroke",
            "float",
            "Ram: operator stroke, fully open to closed.",
            "length",
            "in",
            default=None,
            valid=CYLINDER_SIZE,
            open_low=True,
            usual=(0.02, 0.6),
        ),
        Column(
            "closing_pressure",
            "float",
            "Pressure the function needs to close (OEM data): an annular's from the OEM "
            "chart at the pipe size (e.g. 1,500 psi), a valve's or connector's to operate; "
            "the stack sizing's bank must still supply it.",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=(300 * PSI, 5000 * PSI),
        ),
        Column(
            "workbook",
            "str",
            "A one-function workbook (.xlsx, in this workbook's folder or below) that "
            "describes the function in full; its operator data then need not be inline.",
            default="",
        ),
        Column(
            "closing_time",
            "float",
            "Closing time from the command (OEM data or a test record) of a function the "
            "tool does not simulate: a choke or kill valve's is checked against the "
            "fastest ram's (not slower than it).",
            "time",
            "s",
            default=None,
            valid=(0.0, None),
            open_low=True,
            usual=(0.5, 120.0),
        ),
    ),
    required=False,
)

# ------------------------------------------------------- the stack (contract section 5)
BANKS = TableSheet(
    "Banks",
    "Optional: the stack's banks, one per row: accumulator banks (nitrogen bottles, at the "
    "surface or stack-mounted subsea) and regulated sources. Functions rows name a bank or "
    "a regulator as their supply. A subsea bank's charge and minimum are read above the "
    "sea at the bank, its precharge as set on deck; a regulator on it is set above the sea "
    "too.",
    (
        Column("bank", "str", "Name of the bank (surface unit, subsea bottles, EDS bank ...)."),
        Column(
            "kind",
            "choice",
            "accumulator: nitrogen bottles; regulated: a source that holds its charge "
            "pressure at any flow.",
            default="accumulator",
            choices=get_args(P.BankKind),
        ),
        Column(
            "location",
            "choice",
            "Where the bank sits: at the surface or on the stack (subsea: at the sea head "
            "and the seabed temperature).",
            default="surface",
            choices=get_args(P.BankLocation),
        ),
        Column(
            "bottle_count",
            "int",
            "Number of bottles (accumulator).",
            default=None,
            valid=(1, 1000),
        ),
        Column(
            "bottle_volume",
            "float",
            "Gas volume of one bottle at precharge (the data sheet's gas volume).",
            "volume",
            "gal",
            default=None,
            valid=POS,
            open_low=True,
            usual=(1 * US_GAL, 100 * US_GAL),
        ),
        Column(
            "precharge",
            "float",
            "Nitrogen precharge pressure (accumulator); subsea: as set on deck, at the surface.",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=BANK_PRESSURE_USUAL,
        ),
        Column(
            "charge",
            "float",
            "Bank pressure at the start (charged); a regulated source: its pressure; subsea: "
            "above the sea at the bank.",
            "pressure",
            "psi",
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=(1500 * PSI, 7500 * PSI),
        ),
        Column(
            "minimum_operating_pressure",
            "float",
            "Lowest bank pressure at which the functions it feeds must still operate; "
            "subsea: above the sea at the bank.",
            "pressure",
            "psi",
            default=None,
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=BANK_PRESSURE_USUAL,
        ),
        Column(
            "gas_model",
            "choice",
            "Nitrogen state (blank: the Supply sheet's gas_model); thermal: the gas "
            "exchanges heat with the bottle wall through time_constant (Pourmovahed and "
            "Otis 1990), in the sequences; the sizing takes it adiabatic.",
            default=None,
            choices=get_args(P.GasModel),
        ),
        Column(
            "time_constant",
            "float",
            "Thermal time constant tau of the bank's nitrogen (accumulator, gas_model "
            "thermal, its own or the Supply sheet's: required; blank otherwise): the time "
            "the gas takes to come 63 % of the way back to the bottle wall's temperature "
            "after a fast draw, from the bottle's data sheet or a test (Pourmovahed and "
            "Otis 1990).",
            "time",
            "s",
            default=None,
            valid=POS,
            open_low=True,
            usual=(1.0, 1000.0),
        ),
        Column(
            "temperature",
            "float",
            "Gas temperature where the bank sits (blank: the Fluid sheet's temperature; "
            "subsea: required, the seabed temperature).",
            "temperature",
            "degC",
            default=None,
            valid=(223.15, 423.15),
        ),
        Column("source", "str", "Where the row's data come from.", default=""),
    ),
    required=False,
)

REGULATORS = TableSheet(
    "Regulators",
    "Optional: pressure-reducing valves on the banks (manifold, annular regulators), one "
    "per row. A regulator with a cv (flow capacity) passes its set point while the bank "
    "less the orifice loss at the flow is above it, and less after (a cv on a regulated "
    "bank, or one regulator with a cv feeding two steps that move together, is not built "
    "yet: that sequence is not run).",
    (
        Column("regulator", "str", "Name of the regulator (manifold, annular ...)."),
        Column("bank", "str", "The Banks row it draws from."),
        Column(
            "set_point",
            "float",
            "Regulator set point; on a subsea bank: above the sea at the bank, as its bank's "
            "charge.",
            "pressure",
            "psi",
            valid=(0.0, MAX_PRESSURE),
            open_low=True,
            usual=(500 * PSI, 5000 * PSI),
        ),
        Column(
            "cv",
            "float",
            "Flow coefficient Cv in US gpm/psi^0.5 (data sheet), the fully open valve as an "
            "orifice, dp = SG (q / Cv)^2; blank: holds its set point at any flow.",
            default=None,
            valid=POS,
            open_low=True,
            usual=CV_USUAL,
        ),
        Column("source", "str", "Where the row's data come from.", default=""),
    ),
    required=False,
)

SEQUENCES = TableSheet(
    "Sequences",
    "Optional: sequences (eds, autoshear, deadman, close_open_close or your own), one step "
    "per row. A step starts at a time (at: delay after the sequence's start), after "
    "another step ends, or with another step (plus delay); blank reference: the step on "
    "the row above. Steps on rams with their own workbook are simulated, one after "
    "another or, with start = with, together as one coupled run on their banks; an at "
    "or after step that would start while earlier steps still move, and other kinds, "
    "are not built yet: such a sequence is not run, and the build says why.",
    (
        Column("sequence", "str", "Name of the sequence."),
        Column("step", "str", "Name or number of the step, unique in its sequence."),
        Column("function", "str", "The Functions row the step commands."),
        Column("action", "choice", "Close or open.", choices=get_args(P.StepAction)),
        Column(
            "start",
            "choice",
            "at: delay after the sequence's start; after: delay after the reference step "
            "ends; with: delay after the reference step starts.",
            default="after",
            choices=get_args(P.StepStart),
        ),
        Column(
            "reference",
            "str",
            "The step it follows (after) or joins (with); blank: the step on the row above. "
            "Not used with start = at.",
            default="",
        ),
        Column(
            "delay",
            "float",
            "Wait before the step starts, from its start reference.",
            "time",
            "s",
            default=0.0,
            valid=(0.0, MAX_BUILD_TIME),
        ),
        Column(
            "until",
            "choice",
            "When the step ends (blank: sealed for close, opened for open).",
            default=None,
            choices=get_args(P.StepUntil),
        ),
        Column(
            "duration",
            "float",
            "How long the step lasts; required when until = time.",
            "time",
            "s",
            default=None,
            valid=(0.0, MAX_BUILD_TIME),
            open_low=True,
        ),
        Column("source", "str", "Where the step comes from (procedure, OEM manual).", default=""),
    ),
    required=False,
)

TABLE_SHEETS: tuple[TableSheet, ...] = (PIPING, COMPONENTS, LIMITS, FUNCTIONS, UNCERTAINTY)
TABLE_SHEETS += (MEASUREMENTS, CALIBRATION)
TABLE_SHEETS += (BANKS, REGULATORS, SEQUENCES)  # the stack, contract section 5
STACK_SHEETS = ("Banks", "Regulators", "Sequences")
ALL_SHEET_NAMES = tuple(s.name for s in PARAMETER_SHEETS + TABLE_SHEETS)


def parameter_sheet(name: str) -> ParameterSheet:
    for s in PARAMETER_SHEETS:
        if s.name == name:
            return s
    raise KeyError(name)


def table_sheet(name: str) -> TableSheet:
    for s in TABLE_SHEETS:
        if s.name == name:
            return s
    raise KeyError(name)


def _shown_unit(item: Key | Column, unit: str | None) -> str | None:
    """The unit a range or default is shown in: ``unit``, else SI."""
    if item.dimension == "dimensionless" or not unit or unit == "-":
        return None
    return unit if is_unit_of(unit, item.dimension) else None


def _fmt_bound(value: float | None, item: Key | Column, unit: str | None) -> str:
    """A bound as a number (no unit): six figures, never in exponent form."""
    if value is None:
        return ""
    return quantity_text(value, unit, item.dimension, 6).split(" ")[0]


def describe_range(item: Key | Column, unit: str | None = None) -> str:
    """Human-readable valid range, e.g. '> 0 m' or '0 <= x <= 30000 psi': in ``unit``
    when given (the row's unit), else in SI."""
    lo, hi = item.valid
    shown = _shown_unit(item, unit)
    label = shown or SI_DISPLAY.get(item.dimension, "")
    label = "" if label == "-" else f" {label}"
    if lo is None and hi is None:
        return ""
    if hi is None:
        return f"{'>' if item.open_low else '>='} {_fmt_bound(lo, item, shown)}{label}"
    if lo is None:
        return f"<= {_fmt_bound(hi, item, shown)}{label}"
    lo_op = "<" if item.open_low else "<="
    return f"{_fmt_bound(lo, item, shown)} {lo_op} x <= {_fmt_bound(hi, item, shown)}{label}"


def describe_default(item: Key | Column, unit: str | None = None) -> str:
    """The default as text, in ``unit`` when given (the row's unit), else in SI."""
    if item.default is REQUIRED:
        return "required"
    if item.default is None or item.default == "":
        return "optional (blank)"
    if isinstance(item.default, bool):
        return "yes" if item.default else "no"
    if isinstance(item.default, float):
        return quantity_text(item.default, _shown_unit(item, unit), item.dimension, 6)
    if isinstance(item.default, str) and item.default == "":
        return "blank"
    return str(item.default)


def markdown() -> str:
    """The workbook reference page, generated from the schema (docs/workbook.md)."""
    out = [
        "# Workbook reference",
        "",
        "Generated from `bopreport/workbook/schema.py` by `bopreport schema --markdown`;",
        "do not edit by hand. Ranges and defaults are in SI; the Unit cell may hold any",
        "unit of the right dimension (`psi`, `bar`, `MPa`; `in`, `mm`; `cSt`; `gal`, `L`;",
        "`degC`, `K`; `ppg`; `ppf` ...), which the reader converts to SI.",
        "",
        "Parameter sheets: header row `Parameter | Value | Unit | Note | Source`, one key per",
        "row. Note is the template's help; Source is where the value comes from, which the",
        "report prints (a workbook without a Source column is read too: its Note is then the",
        "source unless it is the template's help).",
        "Table sheets: a header row whose units sit in brackets, `length [m]`, and optional",
        "free-text `note` and `source` columns, echoed in the report.",
        "",
    ]
    for sheet in PARAMETER_SHEETS:
        req = "" if sheet.required else " (optional sheet)"
        out += [f"## {sheet.name}{req}", "", sheet.description, ""]
        out += [
            "| key | type | unit (SI) | default | valid range | description |",
            "|---|---|---|---|---|---|",
        ]
        for k in sheet.keys:
            kind = k.kind if k.kind != "choice" else " / ".join(k.choices)
            if k.kind == "bool":
                kind = "yes / no"
            desc = k.description
            if k.required_when:
                desc += f" Required when {k.required_when.text}."
            if k.source:
                desc += f" Source: {k.source}."
            out.append(
                f"| `{k.name}` | {kind} | {SI_DISPLAY[k.dimension]} | {describe_default(k)} "
                f"| {describe_range(k)} | {desc} |"
            )
        out.append("")
    for table in TABLE_SHEETS:
        req = "" if table.required else " (optional sheet)"
        out += [
            f"## {table.name}{req}",
            "",
            table.description,
            f"At most {table.max_rows} rows.",
            "",
        ]
        out += [
            "| column | type | unit (SI) | default | valid range | description |",
            "|---|---|---|---|---|---|",
        ]
        for c in table.columns:
            kind = c.kind if c.kind != "choice" else " / ".join(c.choices)
            out.append(
                f"| `{c.name}` | {kind} | {SI_DISPLAY[c.dimension]} | {describe_default(c)} "
                f"| {describe_range(c)} | {c.description} |"
            )
        out.append("")
    return "\n".join(out)
