"""Validated parameters of one BOP function, in SI units, as frozen dataclasses.

They are built only by :func:`bopreport.workbook.load_parameters` from a validated
workbook (or directly in tests). Every field is SI: m, m^2, m^3, kg, s, Pa, N, K,
m^2/s, kg/m^3, each float field's unit recorded as its metadata (:func:`si`). Pressures
are gauge pressures relative to the atmosphere at the surface; hydrostatic heads are
added explicitly by the model.

Sign conventions: the ram position ``x`` runs from 0 (fully open) to ``Cylinder.stroke``
(rams meet at the bore centre). An elevation change ``dz`` is positive when a line
rises in its flow direction (supply -> close chamber for the close side,
open chamber -> vent for the open side).
"""

from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field
from typing import Any, Literal, get_args

# Choice lists: the schema offers them (typing.get_args), the dataclasses below are typed
# with them. Where code gives each choice its meaning, that code holds the registry
# (parameters imports no layer above it) and tests/test_registries.py ties the pair:
# ShearMethod = hydraulics.shear_methods.SHEAR, GasModel = hydraulics.gas.GAS_LAWS,
# StackType / Preventer / LimitQuantity = the limits' STACK_TYPES / PREVENTERS /
# QUANTITIES, LimitSet = compliance.limits.LIMIT_SETS.
StackType = Literal["surface", "subsea"]
Preventer = Literal["ram", "annular"]
RamType = Literal["shear", "blind_shear", "blind", "pipe", "vbr"]
SupplyMode = Literal["regulated", "accumulator"]
GasModel = Literal["isothermal", "adiabatic", "real", "real_adiabatic", "thermal"]
VentLocation = Literal["reservoir", "sea"]
# what the Supply sheet's pressures are measured from (workbook.references)
PressureReference = Literal["surface_gauge", "above_ambient_at_bop"]
FrictionModel = Literal["coulomb", "stribeck", "lugre"]
DragModel = Literal["haider_levenspiel", "none"]
ShearMethod = Literal[
    "distortion_energy", "tau_a", "oem_nominal_weight", "oem_dimensional", "given", "cameron_eb702d"
]
SolverMethod = Literal["BDF", "Radau", "LSODA"]
LineName = Literal["supply", "close", "open", "vent"]
ComponentRole = Literal["fitting", "spm_valve"]
LimitQuantity = Literal["response_time", "closing_time"]
LimitStackType = Literal[StackType, "any"]
LimitPreventer = Literal[Preventer, "any"]
# which shipped limit rows a build checks (bopreport.compliance.limits.LIMIT_SETS)
LimitSet = Literal["all", "us_ocs", "norsok", "api_latest"]
# the report's one unit system (bopreport.report.format.prefs_for)
UnitSystem = Literal["as_entered", "oilfield", "SI"]
FunctionKind = Literal["annular", "ram", "valve", "connector", "other"]
# the stack (Banks, Regulators, Sequences sheets): docs/contract.md section 5
BankKind = Literal["accumulator", "regulated"]
BankLocation = Literal["surface", "subsea"]
StepAction = Literal["close", "open"]
StepStart = Literal["at", "after", "with"]
StepUntil = Literal["sealed", "closed", "opened", "time"]


def si(unit: str, default: Any = MISSING) -> Any:
    """A dataclass field whose SI unit is recorded as metadata (``fields(cls)[i].metadata``).

    ``unit`` is written as bopreport.units reads it (``Pa``, ``m^2/s``, ``-``); a test checks
    it has the dimension of the workbook key that feeds the field.
    """
    return field(default=default, metadata={"unit": unit})


@dataclass(frozen=True)
class Project:
    project_name: str
    bop_id: str
    stack_type: StackType
    preventer: Preventer
    ram_type: RamType
    bore_size: float = si("m")  # nominal bore
    rated_working_pressure: float = si("Pa")
    water_depth: float = si("m")  # 0 for a surface stack
    revision: str = ""
    document_number: str = ""  # the company's document-control number of the note
    prepared_by: str = ""
    checked_by: str = ""
    function: str = ""  # e.g. "Upper shear ram close"
    date: str = ""
    # the shipped limit rows checked (bopreport.compliance.limits.LIMIT_SETS)
    limit_set: LimitSet = "all"
    # earlier revisions, "A 2026-11-02 first issue; B ..." (report table)
    revision_history: str = ""
    # the unit system of the report and the terminal; as_entered: the pressure unit's
    units: UnitSystem = "as_entered"


@dataclass(frozen=True)
class Fluid:
    """Control fluid (Newtonian, slightly compressible)."""

    density: float = si("kg/m^3")
    kinematic_viscosity: float = si("m^2/s")
    bulk_modulus: float = si("Pa")
    temperature: float = si("K")
    seawater_density: float = si("kg/m^3", 1025.0)
    # free (entrained) air per unit liquid volume at atmospheric pressure [-]: sets
    # the low-pressure bulk modulus and keeps pressures above vacuum
    # (bopreport.hydraulics.aeration); 0 disables it
    entrained_air_fraction: float = si("-", 1.0e-3)

    @property
    def dynamic_viscosity(self) -> float:
        """Dynamic viscosity [Pa s]."""
        return self.density * self.kinematic_viscosity


@dataclass(frozen=True)
class Supply:
    """Pressure source: a regulated manifold, or an accumulator bank feeding a regulator."""

    mode: SupplyMode
    regulator_pressure: float = si("Pa")  # set point of the master regulator
    signal_delay: float = si("s", 0.0)  # from the close command to the SPM valve starting to open
    spm_opening_time: float = si("s", 0.5)  # SPM valve travel from shut to fully open
    spm_min_opening: float = si("-", 1.0e-3)  # residual opening fraction of the shut SPM valve
    accumulator_charge_pressure: float | None = si("Pa", None)  # bank pressure at the start
    accumulator_precharge_pressure: float | None = si("Pa", None)  # nitrogen precharge
    precharge_temperature: float | None = si("K", None)  # gas temperature at precharge
    bottle_volume: float | None = si("m^3", None)  # nominal gas volume of one bottle
    bottle_count: int = 0
    gas_model: GasModel = "isothermal"
    polytropic_exponent: float | None = si("-", None)  # overrides the gas model's n when given
    # the gas's thermal time constant tau (gas_model "thermal": Pourmovahed and Otis 1990;
    # from the bottle's data sheet or a test, no default)
    gas_time_constant: float | None = si("s", None)
    minimum_operating_pressure: float | None = si("Pa", None)
    regulator_drop: float = si("Pa", 0.0)  # pressure the regulator needs above its set point
    # the regulator's flow coefficient Cv, US gpm/psi^0.5 as on its data sheet (the model
    # takes it to SI, Av [m^2], once: hydraulics.fittings.regulator_orifice); None: it
    # holds its set point at any flow
    regulator_cv: float | None = si("-", None)
    vent_location: VentLocation = "reservoir"  # reservoir: surface tank; sea: at the BOP depth
    seal_pressure: float | None = si("Pa", None)  # close-chamber pressure that means "sealed"
    seal_pressure_fraction: float = si("-", 0.9)  # used when seal_pressure is None
    # the low and high temperatures of the API 16D 3rd ed. Annex C sizing (the
    # normal one is precharge_temperature)
    sizing_temperature_low: float | None = si("K", None)
    sizing_temperature_high: float | None = si("K", None)
    # minimum operating pressure for a low-pressure seal (OEM); seal pressure
    # MOPFLPS + p_well / closing ratio when given and seal_pressure is not
    mopflps: float | None = si("Pa", None)
    # the pump recharge check (API Std 53 5th ed. 6.3.5): the pumps' combined output, and
    # the output left with the largest pump system lost (constant-delivery pumps)
    pump_flow_all: float | None = si("m^3/s", None)
    pump_flow_one_lost: float | None = si("m^3/s", None)
    # subsea bottles: the deck temperature they are precharged at (the sizing's note of
    # the precharge to set on deck)
    deck_temperature: float | None = si("K", None)

    def missing_bank_inputs(self) -> list[str]:
        """Names of the bank inputs not given (empty: the bank is fully described)."""
        missing = [
            name
            for name in (
                "accumulator_charge_pressure",
                "accumulator_precharge_pressure",
                "bottle_volume",
            )
            if getattr(self, name) is None
        ]
        if self.bottle_count < 1:
            missing.append("bottle_count")
        if self.gas_model == "thermal" and self.gas_time_constant is None:
            missing.append("gas_time_constant")  # its law needs it (hydraulics.gas)
        return missing

    @property
    def bank_volume(self) -> float:
        """Total nominal gas volume of the bank [m^3] (0 when no bank is modelled)."""
        if self.bottle_volume is None:
            return 0.0
        return self.bottle_volume * self.bottle_count


@dataclass(frozen=True)
class Cylinder:
    """Ram operator: piston, operating rod toward the bore, optional tail rod."""

    piston_diameter: float = si("m")
    rod_diameter: float = si("m")  # operating rod, passes from the open chamber into the bore
    stroke: float = si("m")  # ram travel from fully open to rams meeting
    moving_mass: float = si("kg")  # piston, rods and ram
    tail_rod_diameter: float = si("m", 0.0)  # passes from the close chamber to ambient
    dead_volume_close: float = si("m^3", 0.0)  # close chamber volume at x = 0
    dead_volume_open: float = si("m^3", 0.0)  # open chamber volume at x = stroke
    operator_count: int = 1  # identical operators in parallel on the same lines [-]
    # rated pressure of the operator's chambers; None: assumed from the class
    operator_rated_pressure: float | None = si("Pa", None)

    @property
    def piston_area(self) -> float:
        return math.pi / 4.0 * self.piston_diameter**2

    @property
    def rod_area(self) -> float:
        return math.pi / 4.0 * self.rod_diameter**2

    @property
    def tail_rod_area(self) -> float:
        return math.pi / 4.0 * self.tail_rod_diameter**2

    @property
    def close_area(self) -> float:
        """Area the close-chamber pressure acts on [m^2]."""
        return self.piston_area - self.tail_rod_area

    @property
    def open_area(self) -> float:
        """Annulus area the open-chamber pressure acts on [m^2]."""
        return self.piston_area - self.rod_area

    @property
    def closing_ratio(self) -> float:
        """Closing ratio A_close / A_rod: well pressure over closing pressure that balances."""
        return self.close_area / self.rod_area


@dataclass(frozen=True)
class Friction:
    """Seal friction of piston and rods (thesis 3.3.1)."""

    model: FrictionModel = "stribeck"
    coulomb_force: float = si("N", 0.0)  # kinetic (Coulomb) friction force F_c
    static_force: float = si("N", 0.0)  # break-away force F_s >= F_c
    stribeck_velocity: float = si("m/s", 0.01)
    viscous_coefficient: float = si("N s/m", 0.0)  # sigma_2
    lugre_sigma0: float = si("N/m", 1.0e5)  # bristle stiffness
    lugre_sigma1: float = si("N s/m", 300.0)  # bristle damping
    smoothing_velocity: float = si("m/s", 1.0e-4)  # tanh velocity scale of the smoothed sign


@dataclass(frozen=True)
class Well:
    """Wellbore side of the ram: pressure on the rod and mud drag on the ram."""

    well_pressure: float = si("Pa")  # bore pressure at the ram, gauge
    # maximum anticipated surface pressure (30 CFR 250.731(a)(5)); None: the well
    # pressure stands in for it (compliance.regulatory)
    masp: float | None = si("Pa", None)
    mud_density: float = si("kg/m^3", 1200.0)
    mud_viscosity: float = si("Pa s", 0.03)  # dynamic viscosity of the mud
    well_depth: float | None = si("m", None)  # depth of the ram below the rig floor, for the record
    ram_frontal_area: float = si("m^2", 0.0)  # ram face area pushing through the mud
    ram_width: float = si("m", 0.0)  # characteristic length for the drag Reynolds number
    drag_model: DragModel = "haider_levenspiel"


@dataclass(frozen=True)
class DrillPipe:
    """Tubular in the bore for scenario 2 and its shear properties."""

    present: bool
    outer_diameter: float = si("m", 0.0)
    inner_diameter: float = si("m", 0.0)
    nominal_weight: float = si("kg/m", 0.0)
    grade: str = ""
    yield_strength: float = si("Pa", 0.0)  # minimum yield
    tensile_strength: float | None = si("Pa", None)  # ultimate
    shear_method: ShearMethod = "distortion_energy"  # hydraulics.shear_methods.SHEAR
    shear_strength_factor: float = si("-", 1.0 / math.sqrt(3.0))  # tau/sigma for "tau_a"
    oem_c1: float | None = si("-", None)
    oem_c2: float | None = si("-", None)
    oem_c3: float | None = si("-", None)
    contact_offset: float = si("m", 0.0)  # blade ahead of the ram face: contact earlier by this
    shear_rise_fraction: float = si("-", 0.15)  # penetration (x OD) at which the force peaks
    shear_sever_fraction: float = si("-", 0.35)  # penetration (x OD) at which the pipe is severed
    shear_force: float | None = si("N", None)  # peak shear force for shear_method "given"
    # the C3 row of shear_method "cameron_eb702d" (hydraulics.shear.eb702d_c3)
    oem_ram_type: str = ""  # the OEM's ram designation (ISR, SBR ...)
    shear_bulletin_revision: str = ""  # bulletin and revision of the constants

    @property
    def area(self) -> float:
        """Steel cross-section of the tube [m^2]."""
        return math.pi / 4.0 * (self.outer_diameter**2 - self.inner_diameter**2)


@dataclass(frozen=True)
class Segment:
    """A run of pipe or hose of one diameter (one row of the Piping sheet)."""

    name: str
    length: float = si("m")  # already multiplied by the row's count
    inner_diameter: float = si("m")
    roughness: float = si("m", 0.0)  # absolute roughness
    elevation_change: float = si("m", 0.0)  # rise in flow direction, already times count
    # wall compliance for the segmented line model (None: rigid wall, its
    # compliance taken as part of Fluid.bulk_modulus); steel pipe, or a hose's data sheet
    wall_thickness: float | None = si("m", None)
    volumetric_expansion: float | None = si("m^2/Pa", None)  # dV/dp per unit length

    @property
    def area(self) -> float:
        return math.pi / 4.0 * self.inner_diameter**2


@dataclass(frozen=True)
class Component:
    """A fitting or valve with a loss coefficient referred to its own bore."""

    name: str
    count: int
    loss_coefficient: float = si("-")  # K per unit, referred to inner_diameter
    inner_diameter: float = si("m")
    role: ComponentRole = "fitting"  # spm_valve: its loss ramps with the valve opening

    @property
    def area(self) -> float:
        return math.pi / 4.0 * self.inner_diameter**2


LINE_NAMES: tuple[LineName, ...] = get_args(LineName)


@dataclass(frozen=True)
class Line:
    """A conduit of the circuit: its segments in series and its minor-loss components.

    ``supply``: regulator -> SPM close valve; ``close``: SPM valve -> close chamber;
    ``open``: open chamber -> SPM open valve; ``vent``: SPM valve -> vent.
    The supply and vent lines may be empty (no loss, no inertance).
    """

    name: str
    segments: tuple[Segment, ...] = ()
    components: tuple[Component, ...] = ()

    @property
    def is_empty(self) -> bool:
        return not self.segments

    @property
    def volume(self) -> float:
        """Internal volume [m^3]."""
        return sum(s.area * s.length for s in self.segments)

    @property
    def length(self) -> float:
        return sum(s.length for s in self.segments)

    @property
    def elevation_change(self) -> float:
        return sum(s.elevation_change for s in self.segments)


@dataclass(frozen=True)
class Circuit:
    supply: Line
    close: Line
    open: Line
    vent: Line

    def line(self, name: str) -> Line:
        return getattr(self, name)


@dataclass(frozen=True)
class Limit:
    """One response-time limit row (from the shipped data file or the Limits sheet)."""

    standard: str
    edition: str
    clause: str
    stack_type: LimitStackType
    preventer: LimitPreventer
    bore_min: float = si("m")  # inclusive
    bore_max: float = si("m")  # exclusive; math.inf for no upper bound
    quantity: LimitQuantity
    limit: float = si("s")
    source: str = ""
    secondary_source: bool = False  # True: value not checked against the standard's own text
    note: str = ""  # provenance and confidence, shown in the report beside the check
    # shipped rows only (a Limits sheet row leaves them blank):
    wording: str = ""  # "shall" | "should" | "not known"
    evidence: str = ""  # "primary" | "secondary" | "none" (no public source found)
    limit_sets: tuple[str, ...] = ()  # the LIMIT_SETS the row belongs to
    # a Limits sheet row only: where it was read ("Limits!I3" for its limit, and the cell
    # of its source), so that an override of a shipped row is named by its cell
    cell: str = ""
    source_cell: str = ""
    # the engineer's confirmation against the standard's own text (Limits sheet: clause,
    # quoted_text, confirmed_by): who read it, the wording read and the confirming cell.
    # A Limits row that confirms a shipped row passes these to it (compliance.limits).
    quoted_text: str = ""
    confirmed_by: str = ""
    confirmed_cell: str = ""

    @property
    def confirmed(self) -> bool:
        """Whether an engineer confirmed this row against the standard's own text."""
        return bool(self.confirmed_by.strip())


@dataclass(frozen=True)
class StackFunction:
    """one function on the same accumulator bank (a row of the Functions sheet).

    A row marked ``simulated`` is the function this workbook simulates: blank volumes and
    closing ratio are then taken from the simulation and the Cylinder sheet.
    """

    function: str
    kind: FunctionKind = "ram"
    count: int = 1
    close_volume: float | None = si("m^3", None)  # per unit
    open_volume: float | None = si("m^3", None)  # per unit
    closing_ratio: float | None = si("-", None)
    mopflps: float | None = si("Pa", None)  # minimum operating pressure for a low-pressure seal
    well_control: bool = True  # in the well-control sequence (16D 3rd ed. Annex C Method C)
    simulated: bool = False
    source: str = ""
    # the function's own rated working pressure (blank: the stack's), which its RWP / CR
    # floor uses
    rated_pressure: float | None = si("Pa", None)
    # the stack: what feeds the function and the operator data its kind needs
    # (docs/contract.md section 5); blank on a sizing-only row
    supply: str = ""  # a Regulators or Banks row
    piston_diameter: float | None = si("m", None)  # ram
    rod_diameter: float | None = si("m", None)  # ram
    stroke: float | None = si("m", None)  # ram
    closing_pressure: float | None = si("Pa", None)  # annular (OEM chart), valve, connector
    workbook: str = ""  # a one-function workbook, relative to this one
    # a closing time the tool does not simulate (OEM data, a test record): the relative
    # limit of a choke or kill valve against the fastest ram (compliance.regulatory)
    closing_time: float | None = si("s", None)


@dataclass(frozen=True)
class Bank:
    """A row of the Banks sheet: an accumulator bank (nitrogen bottles) or a regulated
    source that holds its charge pressure whatever the flow."""

    name: str
    charge: float = si("Pa")  # bank pressure at the start (a regulated source: its pressure)
    kind: BankKind = "accumulator"
    location: BankLocation = "surface"
    bottle_count: int | None = None
    bottle_volume: float | None = si("m^3", None)  # gas volume of one bottle at precharge
    precharge: float | None = si("Pa", None)  # subsea: as set on deck, at the surface
    minimum_operating_pressure: float | None = si("Pa", None)
    gas_model: GasModel = "isothermal"  # blank on the sheet: the Supply sheet's
    temperature: float = si("K", 293.15)  # gas where the bank sits (subsea: the seabed)
    # the gas's thermal time constant tau (gas_model "thermal", Pourmovahed and Otis 1990)
    time_constant: float | None = si("s", None)
    source: str = ""


@dataclass(frozen=True)
class Regulator:
    """A row of the Regulators sheet: a pressure-reducing valve on a bank."""

    name: str
    bank: str
    set_point: float = si("Pa")
    cv: float | None = si("-", None)  # US gpm/psi^0.5; None: holds the set point at any flow
    source: str = ""


@dataclass(frozen=True)
class SequenceStep:
    """A row of the Sequences sheet: one function commanded to close or open."""

    sequence: str
    step: str
    function: str
    action: StepAction = "close"
    start: StepStart = "after"  # at: delay after t = 0; after / with: the reference step
    reference: str = ""  # the step it follows or joins ("" for start = at)
    delay: float = si("s", 0.0)
    until: StepUntil = "sealed"  # blank on the sheet: sealed for close, opened for open
    duration: float | None = si("s", None)  # until = time: how long the step lasts
    source: str = ""


@dataclass(frozen=True)
class StackSpec:
    """The stack a workbook describes: its banks, regulators, the Functions rows that
    name a supply, and the sequences' steps in sheet order. ``files`` holds each
    one-function workbook a Functions row points to, as (name entered, SHA-256)."""

    banks: tuple[Bank, ...] = ()
    regulators: tuple[Regulator, ...] = ()
    functions: tuple[StackFunction, ...] = ()
    sequences: tuple[SequenceStep, ...] = ()
    files: tuple[tuple[str, str], ...] = ()

    @property
    def sequence_names(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(s.sequence for s in self.sequences))


@dataclass(frozen=True)
class SolverSettings:
    # LSODA at rtol 1e-4: closing times within 4e-5 of a Radau rtol-1e-8 reference on
    # the test cases, 0.04-0.1 s a run; Radau takes over when LSODA crawls
    # (bopreport.simulation.solver.FALLBACK_RHS). docs/model.md section 10 has the figures.
    rtol: float = si("-", 1.0e-4)
    atol_scale: float = si("-", 1.0e-6)  # absolute tolerance relative to each state's scale
    time_horizon: float | None = si("s", None)  # None: 3 x the strictest applicable limit
    max_wall_time: float = si("s", 60.0)  # of computer time before the run is abandoned
    max_rhs_evaluations: int = 2_000_000
    method: SolverMethod = "LSODA"
    # wall-clock budget of a whole build (every simulation, the studies,
    # the plots and the PDF), checked at each stage by bopreport.pipeline.Budget
    max_build_time: float = si("s", 600.0)
    # count a shear the quasi-static pressure cannot hold (completed by a
    # transient surge) as closed; research only, stated on page 1 of the report
    credit_dynamic_shear: bool = False
    # cells per line of the segmented (wave-carrying) line model; 1 is the
    # lumped model (one rigid column per line, bopreport.simulation.model)
    line_segments: int = 1


@dataclass(frozen=True)
class Parameters:
    """Everything one simulation needs, validated, in SI."""

    project: Project
    fluid: Fluid
    supply: Supply
    cylinder: Cylinder
    friction: Friction
    well: Well
    drill_pipe: DrillPipe
    circuit: Circuit
    limits: tuple[Limit, ...] = ()
    solver: SolverSettings = field(default_factory=SolverSettings)
    defaults_used: tuple[str, ...] = ()  # "Sheet.key" of every blank value that took a default
    functions: tuple[StackFunction, ...] = ()  # the Functions sheet
    study: UncertaintyStudy | None = None  # the Uncertainty and Study sheets
    acceptance: AcceptanceTest | None = None  # Measurements and Calibration sheets
    stack: StackSpec | None = None  # Banks, Regulators, Sequences sheets (contract section 5)


# ---------------------------------------------------------------- uncertainty
# The Uncertainty and Study sheets: which inputs are uncertain and how the study samples
# them. The study (bopreport.studies.uncertainty) varies them by path, never by hand.

Distribution = Literal["uniform", "triangular", "normal", "lognormal"]
VerdictOn = Literal["deterministic", "quantile"]
# Table-wide factors: not a field of one dataclass but a multiplier on every row
TableFactor = Literal["Components.loss_factor", "Piping.length_factor", "Piping.roughness_factor"]
TABLE_FACTORS: tuple[TableFactor, ...] = get_args(TableFactor)


@dataclass(frozen=True)
class UncertainInput:
    """One row of the Uncertainty sheet, in SI.

    ``paths`` are the attribute paths of :class:`Parameters` the value is written to
    (more than one when the workbook derived another field from this one, e.g. a blank
    static friction that equals the Coulomb friction); empty for a table factor.
    ``support`` is the parameter's valid range [SI]: the distribution is truncated to it,
    so no sample is a value the workbook itself would refuse.
    """

    parameter: str  # "Sheet.key" or a TableFactor
    distribution: Distribution
    low: float  # SI; for normal / lognormal: mean - 2 sigma (of the log)
    high: float  # SI; mean + 2 sigma
    nominal: float  # the workbook value (SI); the triangular mode; 1 for a factor
    unit: str  # unit as entered ("" for SI / dimensionless)
    si_unit: str
    entered_low: str  # as entered
    entered_high: str
    shown_nominal: str = ""  # the workbook value in the row's unit, e.g. "17.7 cSt"
    source: str = ""
    paths: tuple[str, ...] = ()
    support: tuple[float | None, float | None] = (None, None)
    cell: str = field(default="", compare=False)  # Uncertainty!A<row>: where, not what

    @property
    def is_factor(self) -> bool:
        return self.parameter in TABLE_FACTORS


@dataclass(frozen=True)
class UncertaintyStudy:
    """The Study sheet's settings with the Uncertainty rows."""

    inputs: tuple[UncertainInput, ...]
    samples: int = 200
    seed: int = 1
    confidence: float = si("-", 0.95)
    verdict_on: VerdictOn = "deterministic"
    # samples of each stack sequence's total time (docs/uncertainty.md); None (blank): the
    # samples above, at most SEQUENCE_SAMPLES_CAP (studies.sequence_spread); 0: not run
    sequence_samples: int | None = None


# ------------------------------------------------- measurements and calibration
# The Measurements sheet: acceptance-test runs the model is compared with; the
# Calibration sheet: the parameters `bopreport calibrate` fits to them
# (bopreport.studies.calibration), named and applied as the Uncertainty sheet's inputs.

TraceChannel = Literal["close_pressure", "regulator_pressure", "position"]
TRACE_CHANNELS: tuple[TraceChannel, ...] = get_args(TraceChannel)


@dataclass(frozen=True)
class Trace:
    """A measured time series of one run (a CSV beside the workbook), in SI."""

    file: str  # as named in the Measurements row
    time: tuple[float, ...] = si("s", ())
    channels: tuple[tuple[TraceChannel, tuple[float, ...]], ...] = ()  # Pa, Pa, m

    def channel(self, name: str) -> tuple[float, ...] | None:
        for key, values in self.channels:
            if key == name:
                return values
        return None


@dataclass(frozen=True)
class MeasuredRun:
    """One row of the Measurements sheet, in SI; None: not measured / the workbook's."""

    reference: str
    regulator_pressure: float = si("Pa")
    closing_time: float = si("s")
    date: str = ""
    well_pressure: float | None = si("Pa", None)
    fluid_temperature: float | None = si("K", None)
    seal_time: float | None = si("s", None)
    close_volume: float | None = si("m^3", None)
    trace: Trace | None = None
    note: str = ""
    cell: str = field(default="", compare=False)  # Measurements!A<row>


@dataclass(frozen=True)
class FitParameter:
    """One row of the Calibration sheet, in SI (``paths`` as for an UncertainInput)."""

    parameter: str  # "Sheet.key" or a TableFactor
    low: float
    high: float
    initial: float
    unit: str = ""  # as entered ("" for SI / dimensionless)
    si_unit: str = "-"
    nominal: float = 1.0  # the workbook value (SI); 1 for a factor
    paths: tuple[str, ...] = ()
    cell: str = field(default="", compare=False)  # Calibration!A<row>

    @property
    def is_factor(self) -> bool:
        return self.parameter in TABLE_FACTORS


@dataclass(frozen=True)
class CalibrationSpec:
    """The Calibration rows with the Study sheet's fit settings."""

    parameters: tuple[FitParameter, ...]
    # the Study sheet's fit_* keys (their defaults are the schema's)
    time_uncertainty: float = si("s")
    pressure_uncertainty: float = si("Pa")
    position_uncertainty: float = si("m")
    trace_points: int = 20
    starts: int = 1
    calibrated: str = ""  # Study.calibration: what bopreport calibrate wrote, or ""
    fit_record: str = ""  # Study.calibration_fit: each fitted value +/- its standard error
    not_fitted: tuple[str, ...] = ()  # Study.calibration_not_fitted: rows left as entered


@dataclass(frozen=True)
class AcceptanceTest:
    """The Measurements and Calibration sheets of a workbook (Parameters.acceptance)."""

    runs: tuple[MeasuredRun, ...]
    calibration: CalibrationSpec | None = None
