"""Result of one simulated operation: times, named SI series, events, peaks, warnings.

Series names (all SI, units in :attr:`Result.units`):

==================  =====================================================================
x, v                ram travel from fully open [m] and velocity [m/s]
p_close_chamber     close-chamber pressure (gauge) [Pa]; likewise p_open_chamber
p_spm_close         node at the SPM close valve (only when the supply line is not empty
                    in a close, or the vent line in an opening); likewise p_spm_open
p_regulator         pressure at the regulator outlet (the source) [Pa]
p_vent              pressure at the vent [Pa]
Q_supply ... Q_vent flow in each line, positive supply -> close chamber and open chamber
                    -> vent (so negative in the function lines during an opening)
                    [m^3/s]; an empty supply or vent line carries its neighbour's flow
spm_signal          opening fraction of the SPM valve [-]
F_pressure          hydraulic force on the piston toward closing, with the wave-impedance
                    term at the chamber faces, and sea pressure on the tail rod [N]
                    (all F_ series are per operator when Cylinder.operator_count > 1)
F_well              well pressure on the operating rod (opposes closing) [N]
F_friction, F_drag, F_shear, F_stop
                    resisting forces, positive when they oppose closing [N]
F_net               m dv/dt [N]
V_delivered         fluid delivered by the source since t = 0 [m^3]; a run from a start
                    state counts on from the state's (State.delivered: the bank's)
V_chamber_in        fluid delivered into the pressurised chamber(s) since t = 0, total
                    over the operators [m^3]; line flows are totals too
p_bank              accumulator bank pressure (accumulator supply only) [Pa]
z                   LuGre bristle deflection (LuGre friction only) [m]
T_gas               the bank's gas temperature (gas_model thermal only; the last
                    column, after p_close_face) [K]
==================  =====================================================================
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from bopreport.hydraulics.correlation import Correlation
from bopreport.simulation.findings import Finding
from bopreport.simulation.state import State

# Why a run ended: the operation reached its end of travel (closed / opened), the ram
# came to rest short of it with too little force to go on (stalled), or the time
# horizon came first (horizon); not_credited: the simulated ram sheared the pipe and
# closed, but only through a transient surge the quasi-static pressure cannot hold
# , so the close is not counted (ShearCredit says by how much).
Termination = Literal["closed", "opened", "stalled", "horizon", "not_credited"]


@dataclass(frozen=True)
class ShearCredit:
    """Whether a simulated shear is credited: the quasi-static balance during the shear.

    From pipe contact to severing, the supply pressure at the regulator (the bank state at
    that moment) must hold the peak shear force with well and back pressure, friction and
    the steady line losses at the shearing speed, at the close chamber (thesis eq. 49, the
    one implementation in :mod:`bopreport.simulation.requirement`). The losses grow with
    the speed, so the balance holds at some speed if and only if it holds at rest (with
    break-away friction, the conservative side): the chamber pressures here are at rest,
    and ``quasi_static_speed`` is the fastest steady shearing speed the supply holds.
    Pressures [Pa], gauge.
    """

    credited: bool  # the close counts (quasi-statically held, or credited by the option)
    quasi_static: bool  # the quasi-static chamber pressure holds the peak shear force
    dynamic_credit: bool  # credited only because SolverSettings.credit_dynamic_shear
    supply_pressure: float  # lowest regulator outlet pressure during the shear
    chamber_available: float  # static close-chamber pressure at that supply
    chamber_needed: float  # chamber pressure the peak shear force and the loads need at rest
    peak_chamber_pressure: float  # highest simulated close-chamber pressure in the shear
    required_regulator_pressure: float  # regulator pressure that shears quasi-statically
    quasi_static_speed: float | None  # [m/s] steady shearing speed held; None: none
    simulated_speed: float  # [m/s] mean simulated speed from contact to severing
    dynamic_closing_time: float  # [s] as simulated
    dynamic_seal_time: float | None  # [s] as simulated

    @property
    def shortfall(self) -> float:
        """chamber_needed - chamber_available [Pa]; > 0: the static pressure falls short."""
        return self.chamber_needed - self.chamber_available

    @property
    def surge(self) -> float:
        """Simulated peak chamber pressure in the shear above the static one [Pa]."""
        return self.peak_chamber_pressure - self.chamber_available

    def to_dict(self) -> dict[str, Any]:
        return {
            "credited": self.credited,
            "quasi_static": self.quasi_static,
            "dynamic_credit": self.dynamic_credit,
            "supply_pressure_pa": self.supply_pressure,
            "chamber_available_pa": self.chamber_available,
            "chamber_needed_pa": self.chamber_needed,
            "shortfall_pa": self.shortfall,
            "peak_chamber_pressure_pa": self.peak_chamber_pressure,
            "surge_pa": self.surge,
            "required_regulator_pressure_pa": self.required_regulator_pressure,
            "quasi_static_speed_m_s": self.quasi_static_speed,
            "simulated_speed_m_s": self.simulated_speed,
            "dynamic_closing_time_s": self.dynamic_closing_time,
            "dynamic_seal_time_s": self.dynamic_seal_time,
        }


@dataclass(frozen=True)
class Event:
    """Something that happened at a time found by the solver (or set by the input)."""

    name: str  # "signal", "spm_open", "contact", "severed", "closed", "opened", "sealed", ...
    time: float  # [s]
    description: str = ""


@dataclass(frozen=True)
class Times:
    """What a study needs of one run (``solver.simulate_times``, the lean solve): the
    event times and why it ended, with no output series.

    ``closing_time`` and ``seal_time`` are those :class:`Result` gives for the same run
    (None when not reached, or when the shear is not credited).
    """

    scenario: str
    closing_time: float | None  # [s]
    seal_time: float | None  # [s]
    termination: Termination
    events: tuple[Event, ...] = ()
    shear_credit: ShearCredit | None = None
    solver: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Result:
    """One simulated operation.

    ``closing_time`` is the time from the command (t = 0) to full stroke (for the
    ``opening`` scenario: to fully open), ``seal_time`` the time until the close-chamber
    pressure then reaches ``seal_pressure`` (closing only). Both are ``None`` when not
    reached; nothing is ever extrapolated. ``termination`` says why the run ended,
    ``correlations`` which correlations its equations used (name, source, range).
    """

    scenario: str
    operation: str  # "close" | "open"
    drill_pipe: bool
    closed: bool  # the operation reached its end of travel
    stalled: bool
    closing_time: float | None  # [s]
    seal_time: float | None  # [s]
    # how the run ended (closed and sealed, or why not), typed; text.outcome words it
    # (results.json "message", the report, the terminal)
    outcome: Finding
    t: np.ndarray  # [s]
    series: dict[str, np.ndarray]
    units: dict[str, str]
    events: tuple[Event, ...] = ()
    peaks: dict[str, float] = field(default_factory=dict)
    close_volume: float | None = None  # fluid into the pressurised chamber up to closing [m^3]
    min_supply_pressure: float = float("nan")  # bank (accumulator) or regulator pressure [Pa]
    seal_pressure: float | None = None  # [Pa]
    quasi_static: dict[str, float] = field(default_factory=dict)
    solver: dict[str, Any] = field(default_factory=dict)
    # what the run found (cavitation, a correlation out of range, ...), typed; the text
    # package says each in words (results.json "warnings", the report, the terminal)
    findings: tuple[Finding, ...] = ()
    termination: Termination = "horizon"
    correlations: tuple[Correlation, ...] = ()
    # the model's fixed numerical constants (closing tolerance, end-stop penetration, ...)
    # as used by this run, so the report states them without importing the model
    numerics: dict[str, float] = field(default_factory=dict)
    # which seal criterion gave seal_pressure (requirement.SealBasis); "" for an opening
    seal_basis: str = ""
    # basis reference_fraction: the reference set point [Pa gauge] the seal pressure is a
    # fraction of the static chamber pressure at (requirement.reference_set_point)
    seal_reference: float | None = None
    # the shear's quasi-static verdict (scenario 2 runs that reached full stroke)
    shear_credit: ShearCredit | None = None
    # the state at the end of the run, in physical names: a next step starts from it
    # (simulation.experiment); not in results.json
    end_state: State | None = None

    def event_time(self, name: str) -> float | None:
        """Time of the first event called ``name`` [s], or None."""
        for e in self.events:
            if e.name == name:
                return e.time
        return None

    def table(self) -> tuple[list[str], Any]:
        """The time series as a CSV table: header ``name [unit]`` and rows from ``t``."""
        names = list(self.series)
        header = ["t [s]"] + [f"{n} [{self.units.get(n, '')}]" for n in names]
        return header, zip(self.t, *(self.series[n] for n in names), strict=True)

    def to_dict(self, *, message: str, warnings: Sequence[str]) -> dict[str, Any]:
        """The scenario fields of results.json (docs/contract.md section 3), with the
        run's outcome and findings in words (``message``, ``warnings``, made by the text
        package: the simulation makes no sentences)."""
        return {
            "id": self.scenario,
            "drill_pipe": self.drill_pipe,
            "operation": self.operation,
            "closed": self.closed,
            "closing_time_s": self.closing_time,
            "seal_time_s": self.seal_time,
            "stalled": self.stalled,
            "close_volume_m3": self.close_volume,
            "peak_close_pressure_pa": _finite(self.peaks.get("peak_close_pressure")),
            "min_supply_pressure_pa": _finite(self.min_supply_pressure),
            "seal_pressure_pa": self.seal_pressure,
            "message": message,
            "events": [{"name": e.name, "time_s": e.time} for e in self.events],
            "solver": {
                "method": self.solver.get("method"),
                "rhs_evaluations": self.solver.get("nfev"),
                "wall_time_s": self.solver.get("wall_time_s"),
                "jacobian_evaluations": self.solver.get("njev"),
                "lu_decompositions": self.solver.get("nlu"),
                "steps": self.solver.get("steps"),
                "rtol": self.solver.get("rtol"),
            },
            "warnings": list(warnings),
            "termination": self.termination,
            "correlations": [c.to_dict() for c in self.correlations],
            "numerics": dict(self.numerics),
            "seal_basis": self.seal_basis or None,
            "shear_credit": None if self.shear_credit is None else self.shear_credit.to_dict(),
        }


def _finite(value: float | None) -> float | None:
    if value is None or not np.isfinite(value):
        return None
    return float(value)
