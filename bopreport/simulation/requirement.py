"""The quasi-static pressure requirement (thesis eq. 48/49): the one implementation.

Used by the stall diagnosis of the solver (:func:`static_balance`) and by the
pressure-margin table of the compliance stage (:func:`quasi_static_requirement`), so
both quote the same figure; the model takes its ambient pressures and break-away force
from here too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from bopreport.constants import SEAL_REFERENCE_PRESSURE
from bopreport.hydraulics.drag import drag_force, equivalent_length
from bopreport.hydraulics.fittings import minor_loss
from bopreport.hydraulics.friction import darcy_pressure_drop
from bopreport.hydraulics.hydrostatics import hydrostatic_pressure, sea_pressure
from bopreport.parameters import Fluid, Friction, Line, Parameters, Supply
from bopreport.simulation.scenarios import Operation


@dataclass(frozen=True)
class PressureTerm:
    """One term of the quasi-static pressure requirement (thesis eq. 48/49) [Pa]."""

    name: str  # e.g. "well pressure on the rod"
    pressure: float  # [Pa], referred to the regulator
    equation: str  # e.g. "p_well A_rod / A_close"


# ------------------------------------------------------------- quasi-static pressure
#
# Thesis eq. 48 (free ram) and 49 (shearing): the regulator pressure must cover the well
# pressure on the rod, the open side's back pressure, the friction and shear forces,
# all referred to the close area, plus the line losses on the way in. The thesis leaves
# open at which flow the losses count; here they are taken at the flow that fills the
# close chamber within the governing limit (close volume / limit), so the requirement
# reads "the quasi-static pressure needed to close in time". With ``flow = 0`` it is the
# break-away requirement (static friction instead of Coulomb friction).


def line_pressure_drop(line: Line, fluid: Fluid, flow: float) -> float:
    """Steady pressure loss of a line at ``flow`` [Pa]: Darcy segments + minor losses.

    Every component is taken fully open (the SPM valve's opening ramp is over).
    """
    mu = fluid.dynamic_viscosity
    dp = sum(
        darcy_pressure_drop(flow, s.length, s.inner_diameter, fluid.density, mu, s.roughness)
        for s in line.segments
    )
    dp += sum(
        c.count * minor_loss(c.loss_coefficient, c.inner_diameter, fluid.density, flow)
        for c in line.components
    )
    return dp


def ambient_pressures(params: Parameters) -> tuple[float, float]:
    """(vent pressure, ambient pressure at the BOP) [Pa gauge]: sea or atmosphere.

    The sea acts on a subsea stack only: a surface stack's ``water_depth`` (the rig's)
    puts no sea pressure on the BOP, whatever was entered.
    """
    depth = params.project.water_depth if params.project.stack_type == "subsea" else 0.0
    p_sea = sea_pressure(depth, params.fluid.seawater_density)
    p_vent = p_sea if params.supply.vent_location == "sea" else 0.0
    return p_vent, p_sea


def break_away_force(friction: Friction) -> float:
    """Friction to overcome from rest [N]: max(F_s, F_c); the Coulomb law has no F_s."""
    fs = friction.coulomb_force if friction.model == "coulomb" else friction.static_force
    return max(fs, friction.coulomb_force)


def _loads(
    params: Parameters, operation: Operation, shear_force: float, flow: float
) -> tuple[float, list[tuple[str, float, str]], list[PressureTerm]]:
    """The pressurised area [m^2], the loads on one operator as (name, force [N],
    equation of the referred pressure), and the inlet terms (line losses, head) [Pa].

    For an opening the function lines swap (the open line is pressurised and its
    elevation change, given toward the vent, counts against the flow); well and
    tail-rod pressures then act the other way.
    """
    cyl, fl, fr, well, circ = (
        params.cylinder,
        params.fluid,
        params.friction,
        params.well,
        params.circuit,
    )
    closing = operation == "close"
    A, A_ret = (cyl.close_area, cyl.open_area) if closing else (cyl.open_area, cyl.close_area)
    r_line = circ.open if closing else circ.close
    a_name, r_name = ("close", "open") if closing else ("open", "close")
    sign = 1.0 if closing else -1.0  # function lines: +1 in their nominal direction
    v = flow / (cyl.operator_count * A)
    q_ret = flow * A_ret / A
    p_vent, p_amb = ambient_pressures(params)
    back = (
        p_vent
        + hydrostatic_pressure(
            fl.density, sign * r_line.elevation_change + circ.vent.elevation_change
        )
        + line_pressure_drop(r_line, fl, q_ret)
        + line_pressure_drop(circ.vent, fl, q_ret)
    )
    friction = (break_away_force(fr) if flow == 0.0 else fr.coulomb_force) + (
        fr.viscous_coefficient * v
    )
    drag = 0.0
    if well.drag_model != "none" and well.ram_frontal_area > 0.0 and v > 0.0:
        length = equivalent_length(well.ram_frontal_area, well.ram_width)
        drag = drag_force(v, well.mud_density, well.mud_viscosity, well.ram_frontal_area, length)[0]
    over = f" / A_{a_name}"
    minus = "" if closing else "-"
    loads = [
        (
            "well pressure on the rod",
            sign * well.well_pressure * cyl.rod_area,
            f"{minus}p_well A_rod",
        ),
        (
            f"{r_name}-side back pressure",
            back * A_ret,
            f"(p_vent + rho g dz + dp_{r_name} + dp_vent) A_{r_name}",
        ),
        (
            "seal friction" + (" (break-away)" if flow == 0.0 else ""),
            friction,
            "F_s" if flow == 0.0 else "(F_c + sigma_2 v)",
        ),
    ]
    if cyl.tail_rod_area > 0.0:
        tail = "-p_amb A_tail" if closing else "p_amb A_tail"
        loads.append(("ambient pressure on the tail rod", -sign * p_amb * cyl.tail_rod_area, tail))
    if drag > 0.0:
        loads.append(("mud drag on the ram", drag, "F_drag(v)"))
    if shear_force > 0.0:
        loads.append(("peak shear force", shear_force, "F_shear"))
    loads = [(name, force, eq + over) for name, force, eq in loads]
    return A, loads, _inlet_terms(params, operation, flow)


def _inlet_terms(params: Parameters, operation: Operation, flow: float) -> list[PressureTerm]:
    """Losses and hydrostatic head from the regulator to the pressurised chamber [Pa]."""
    fl, circ = params.fluid, params.circuit
    closing = operation == "close"
    p_line, a_name = (circ.close, "close") if closing else (circ.open, "open")
    sign = 1.0 if closing else -1.0
    inlet = [
        PressureTerm(
            f"supply and {a_name} line losses",
            line_pressure_drop(circ.supply, fl, flow) + line_pressure_drop(p_line, fl, flow),
            f"dp_supply(Q) + dp_{a_name}(Q)",
        )
    ]
    dz_in = circ.supply.elevation_change + sign * p_line.elevation_change
    if dz_in != 0.0:
        inlet.append(
            PressureTerm(
                f"hydrostatic head, supply and {a_name} lines",
                hydrostatic_pressure(fl.density, dz_in),
                "rho g dz_in",
            )
        )
    return inlet


def quasi_static_requirement(
    params: Parameters, shear_force: float, flow: float, operation: Operation = "close"
) -> tuple[float, tuple[PressureTerm, ...]]:
    """Regulator pressure that holds the ram moving at ``flow`` against its loads [Pa].

    Thesis eq. 48/49, with the open side, the tail rod, drag and the hydrostatic heads
    of this model. ``flow`` [m^3/s] is the pressurised line's flow of all operators
    together (N = ``Cylinder.operator_count`` operators in parallel, each at
    v = flow / (N A)); the return side carries flow x A_return / A. Loads are per
    operator, referred to one operator's pressurised area. ``flow = 0`` gives the
    break-away requirement. ``operation = "open"`` is the same balance for the opening.
    """
    A, loads, inlet = _loads(params, operation, shear_force, flow)
    terms = [PressureTerm(name, force / A, eq) for name, force, eq in loads] + inlet
    return sum(t.pressure for t in terms), tuple(terms)


@dataclass(frozen=True)
class StaticBalance:
    """Force balance of one operator at rest with no flow, at a source pressure.

    ``available_force`` is the pressurised chamber's static pressure on its area;
    ``resisting_force`` the break-away friction, well and back-pressure forces net of
    the ambient pressure on a tail rod; the required regulator pressures (thesis eq.
    48, and 49 with the pipe's peak shear force) make the two equal.
    """

    source_pressure: float  # regulator outlet [Pa]
    chamber_pressure: float  # static pressure of the pressurised chamber [Pa]
    available_force: float  # [N]
    resisting_force: float  # [N]
    required_pressure: float  # regulator pressure for break-away [Pa]
    shear_force: float = 0.0  # peak shear force [N], 0 without a pipe
    required_pressure_shear: float | None = None  # [Pa], with the shear force


def static_balance(
    params: Parameters, operation: Operation, source_pressure: float, shear_force: float = 0.0
) -> StaticBalance:
    """The :class:`StaticBalance` of ``operation`` at ``source_pressure`` [Pa]."""
    A, loads, inlet = _loads(params, operation, 0.0, 0.0)
    head = sum(t.pressure for t in inlet)  # the line losses vanish at rest
    required, _ = quasi_static_requirement(params, 0.0, 0.0, operation)
    with_shear = None
    if shear_force > 0.0:
        with_shear, _ = quasi_static_requirement(params, shear_force, 0.0, operation)
    chamber = source_pressure - head
    return StaticBalance(
        source_pressure,
        chamber,
        chamber * A,
        sum(force for _, force, _ in loads),
        required,
        shear_force,
        with_shear,
    )


def chamber_pressures(
    params: Parameters, shear_force: float, flow: float, source_pressure: float
) -> tuple[float, float]:
    """(pressure the source holds at the close chamber, pressure its loads need there) [Pa].

    Quasi-static at ``flow`` [m^3/s]: the first is ``source_pressure`` less the supply
    and close line losses and head, the second the loads of :func:`quasi_static_requirement`
    on the close area; their difference is the regulator shortfall of eq. 49.
    """
    A, loads, inlet = _loads(params, "close", shear_force, flow)
    return source_pressure - sum(t.pressure for t in inlet), sum(f for _, f, _ in loads) / A


# ------------------------------------------------------------------ seal-off
#
# The seal pressure is a fixed close-chamber pressure, a property of the ram and the
# well, not of the regulator: given, or the OEM's MOPFLPS plus the well pressure over the
# closing ratio, or (no OEM figure) a fraction of the static chamber pressure at a
# reference set point of 1,500 psi above the open side's vent, the regulated manifold
# pressure ram BOPs are specified to operate at (API 16D; the examples' data sheets give
# 1,500 psi hydraulic operating pressure). Never a fraction of the set point itself, or a
# higher regulator would ask a higher seal of the same ram (a 3,000 psi bank that cannot
# hold 2,700 psi turned a sealing ram into "no seal-off"), and never a fraction of the
# pressure of the moment: a bank that runs dry would then "seal" at zero.

SealBasis = Literal["given", "mopflps", "reference_fraction"]
REFERENCE_OPERATING_PRESSURE = SEAL_REFERENCE_PRESSURE  # [Pa] above the vent, see above


def start_pressure(supply: Supply) -> float:
    """Regulator outlet before any fluid is drawn [Pa]: the set point, or the charged bank
    less the regulator's drop when that is lower (the most the supply ever gives)."""
    if supply.mode == "accumulator" and supply.accumulator_charge_pressure is not None:
        return min(
            supply.regulator_pressure,
            supply.accumulator_charge_pressure - supply.regulator_drop,
        )
    return supply.regulator_pressure


@dataclass(frozen=True)
class SealCriterion:
    """The close-chamber pressure that marks seal-off, and where it comes from [Pa]."""

    pressure: float
    basis: SealBasis
    static_at_set_point: float  # static close-chamber pressure at start_pressure
    mopflps: float | None = None
    well_term: float = 0.0  # p_well / closing ratio (basis mopflps)
    # basis reference_fraction: the reference set point (gauge) and its static chamber
    # pressure, of which the seal pressure is seal_pressure_fraction
    reference: float | None = None
    static_at_reference: float | None = None


def reference_set_point(params: Parameters) -> float:
    """The reference set point of the default seal pressure [Pa gauge]: 1,500 psi above
    the pressure the open side vents to (the sea at the BOP when vented there)."""
    p_vent, _ = ambient_pressures(params)
    return p_vent + REFERENCE_OPERATING_PRESSURE


def seal_criterion(params: Parameters) -> SealCriterion:
    """Seal pressure of a close: ``seal_pressure``, else MOPFLPS + p_well / closing ratio,
    else the vent pressure plus ``seal_pressure_fraction`` x the static close-chamber
    pressure above the vent at the reference set point (:func:`reference_set_point`),
    whatever the regulator is set to."""
    sup = params.supply
    static = static_balance(params, "close", start_pressure(sup)).chamber_pressure
    if sup.seal_pressure is not None:
        return SealCriterion(sup.seal_pressure, "given", static)
    if sup.mopflps is not None:
        well = params.well.well_pressure / params.cylinder.closing_ratio
        return SealCriterion(sup.mopflps + well, "mopflps", static, sup.mopflps, well)
    ref = reference_set_point(params)
    at_ref = static_balance(params, "close", ref).chamber_pressure
    p_vent = ref - REFERENCE_OPERATING_PRESSURE
    seal = p_vent + sup.seal_pressure_fraction * (at_ref - p_vent)
    return SealCriterion(seal, "reference_fraction", static, None, 0.0, ref, at_ref)
