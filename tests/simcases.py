"""Parameters objects built in code for the simulation tests and the benchmark.

``thesis_case()`` is the thesis's base model (tables 4-1 to 4-6, 1500 psi at the master
regulator) in SI, with the unit errors of its tables corrected (docs/model.md section 8):
the "ID [mm]" values 1 and 2 are inches, the roughness 0.03 / 0.05 is in mm. Where the
thesis gives no value, the choice is stated beside it.

``simple_case()`` is a bare cylinder with one close line and a negligible open line,
for the closed-form limits.
"""

from __future__ import annotations

import math
from dataclasses import replace

from bopreport.parameters import (
    Circuit,
    Component,
    Cylinder,
    DrillPipe,
    Fluid,
    Friction,
    Line,
    Parameters,
    Project,
    Segment,
    SolverSettings,
    Supply,
    Well,
)

PSI = 6894.757293168361  # [Pa]
INCH = 0.0254  # [m]
KSI = 1000.0 * PSI
LB_FT = 0.45359237 / 0.3048  # [kg/m]


def _project(water_depth: float = 0.0) -> Project:
    return Project(
        project_name="test",
        bop_id="T-1",
        stack_type="subsea" if water_depth > 0 else "surface",
        preventer="ram",
        ram_type="shear",
        bore_size=13.625 * INCH,
        rated_working_pressure=15000 * PSI,
        water_depth=water_depth,
    )


def ob200() -> Fluid:
    """OB200 control fluid at 20 C (thesis table 4-3 and appendix)."""
    return Fluid(
        density=854.0, kinematic_viscosity=17.7e-6, bulk_modulus=1.83e9, temperature=293.15
    )


def drill_pipe_5_5_s135(**kw) -> DrillPipe:
    """5-1/2 in 21.9 ppf S-135 drill pipe (thesis table 4-6, appendix 9.1)."""
    base = dict(
        present=True,
        outer_diameter=5.5 * INCH,
        inner_diameter=4.778 * INCH,
        nominal_weight=21.9 * LB_FT,
        grade="S-135",
        yield_strength=135.0 * KSI,
        shear_method="distortion_energy",
    )
    base.update(kw)
    return DrillPipe(**base)


def drill_pipe_2_375_e75(**kw) -> DrillPipe:
    """2-3/8 in 6.65 ppf E-75 tubing-size pipe: shearable by the thesis cylinder.

    Area pi/4 (2.375^2 - 1.815^2) = 1.843 in^2, distortion energy
    75 ksi x 1.843 in^2 / sqrt(3) = 79.8 klbf = 355 kN, below the 731 kN that
    1500 psi gives on the 0.3 m piston.
    """
    base = dict(
        present=True,
        outer_diameter=2.375 * INCH,
        inner_diameter=1.815 * INCH,
        nominal_weight=6.65 * LB_FT,
        grade="E-75",
        yield_strength=75.0 * KSI,
        shear_method="distortion_energy",
    )
    base.update(kw)
    return DrillPipe(**base)


def thesis_circuit(hose_length: float = 31.0, hose_diameter: float = 1.0 * INCH) -> Circuit:
    """Lines of thesis tables 4-1, 4-4 and 4-5.

    Table 4-1 sections A-D are conduits (docs/model.md section 8): A supply 500 m x 0.05 m,
    B close 50 m x 0.1 m, C open 500 m x 0.05 m, D vent 50 m x 0.1 m, all level
    (the thesis: "zero inclination"). Their roughness is not given: 0.03 mm, the value
    of the thesis's steel pipe. Table 4-5 piping (1 in, 0.03 mm) and the 31 m hose
    (1 in, 0.05 mm): items 1-5 (tee to SPM valve, 4.76 m) on the supply side, items
    6-8 (1.65 + 0.34 + 0.526 m) and the hose on the close side.
    """
    one_in = 1.0 * INCH
    two_in = 2.0 * INCH
    r_pipe = 0.03e-3
    supply = Line(
        "supply",
        segments=(
            Segment("section A", 500.0, 0.05, r_pipe),
            Segment("manifold piping (table 4-5 items 1-5)", 4.76, one_in, r_pipe),
        ),
        components=(
            Component("tee", 3, 0.9, one_in),
            Component("elbow", 6, 1.5, one_in),
            Component("union", 2, 0.08, one_in),
        ),
    )
    close = Line(
        "close",
        segments=(
            Segment("section B", 50.0, 0.1, r_pipe),
            Segment("SPM - shuttle valve", 1.65, one_in, r_pipe),
            Segment("shuttle valve - actuator", 0.34, one_in, r_pipe),
            Segment("additional bend", 0.526, one_in, r_pipe),
            Segment("hydraulic hose", hose_length, hose_diameter, 0.05e-3),
        ),
        components=(
            Component("SPM valve", 1, 17.0, two_in, role="spm_valve"),
            Component("shuttle valve", 1, 2.0, two_in),
        ),
    )
    open_ = Line(
        "open",
        segments=(Segment("section C", 500.0, 0.05, r_pipe),),
        components=(
            Component("SPM valve", 1, 17.0, two_in, role="spm_valve"),
            Component("shuttle valve", 1, 2.0, two_in),
        ),
    )
    vent = Line("vent", segments=(Segment("section D", 50.0, 0.1, r_pipe),))
    return Circuit(supply, close, open_, vent)


def thesis_case(
    regulator_pressure: float = 1500.0 * PSI,
    drill_pipe: DrillPipe | None = None,
    friction: Friction | None = None,
    circuit: Circuit | None = None,
    supply: Supply | None = None,
    solver: SolverSettings | None = None,
    operators: int = 1,
) -> Parameters:
    """The thesis base model at 1500 psi (defaults), or a variant.

    ``operators``: identical operators on the same lines (``Cylinder.operator_count``).

    Choices where the thesis is silent: dead volumes 0 (the chambers then hold half
    the volume of their lines); SPM opening ramp 0.5 s with no signal delay
    (thesis section 5.1, "opened gradually"); well pressure 0.9 MPa; ram face
    0.30 m x 0.15 m pushing through 1200 kg/m^3 mud of 30 mPa s (drag is a minor term).
    """
    return Parameters(
        project=_project(),
        fluid=ob200(),
        supply=supply
        or Supply(mode="regulated", regulator_pressure=regulator_pressure, spm_opening_time=0.5),
        cylinder=Cylinder(
            piston_diameter=0.3,
            rod_diameter=0.05,
            stroke=0.5,
            moving_mass=10.0,
            operator_count=operators,
        ),
        friction=friction
        or Friction(
            model="stribeck", coulomb_force=5.0e3, static_force=7.5e3, stribeck_velocity=0.01
        ),
        well=Well(well_pressure=0.9e6, ram_frontal_area=0.30 * 0.15, ram_width=0.30),
        drill_pipe=drill_pipe or drill_pipe_5_5_s135(),
        circuit=circuit or thesis_circuit(),
        solver=solver or SolverSettings(),
    )


def accumulator_supply(
    bottles: int = 10,
    bottle_volume: float = 0.05,
    precharge: float = 1000.0 * PSI,
    charge: float = 3000.0 * PSI,
    regulator: float = 1500.0 * PSI,
    gas_model: str = "isothermal",
) -> Supply:
    """An accumulator bank feeding the master regulator (thesis section 4: 3000 psi)."""
    return Supply(
        mode="accumulator",
        regulator_pressure=regulator,
        spm_opening_time=0.5,
        accumulator_charge_pressure=charge,
        accumulator_precharge_pressure=precharge,
        bottle_volume=bottle_volume,
        bottle_count=bottles,
        gas_model=gas_model,
    )


def simple_case(
    *,
    density: float = 900.0,
    kinematic_viscosity: float = 1.0e-3,
    bulk_modulus: float = 1.5e9,
    close_length: float = 20.0,
    close_diameter: float = 0.010,
    close_roughness: float = 0.0,
    piston_diameter: float = 0.1,
    rod_diameter: float = 0.02,
    stroke: float = 0.1,
    mass: float = 1.0,
    pressure: float = 10.0e6,
    open_length: float = 0.1,
    open_diameter: float = 0.2,
    well_pressure: float = 0.0,
    friction: Friction | None = None,
    dead_volume: float = 0.0,
    method: str | None = None,
    operators: int = 1,
    air: float | None = None,
) -> Parameters:
    """One close line, a short wide open line, no supply or vent line, no fittings,
    no friction and no drag unless given: the closed-form limits (docs/model.md section 7).

    The short wide open line and the open chamber form a lightly damped Helmholtz
    resonator (a few kHz): BDF of order 3-5 and LSODA are not stable near the
    imaginary axis and crawl here; the solver then restarts with Radau (L-stable),
    see bopreport.simulation.solver.FALLBACK_RHS. ``method`` forces one integrator.
    """
    circuit = Circuit(
        supply=Line("supply"),
        close=Line(
            "close", segments=(Segment("line", close_length, close_diameter, close_roughness),)
        ),
        open=Line("open", segments=(Segment("line", open_length, open_diameter, 0.0),)),
        vent=Line("vent"),
    )
    return Parameters(
        project=_project(),
        fluid=Fluid(density, kinematic_viscosity, bulk_modulus, 293.15)
        if air is None
        else Fluid(density, kinematic_viscosity, bulk_modulus, 293.15, entrained_air_fraction=air),
        supply=Supply(mode="regulated", regulator_pressure=pressure, spm_opening_time=0.01),
        cylinder=Cylinder(
            piston_diameter,
            rod_diameter,
            stroke,
            mass,
            dead_volume_close=dead_volume,
            dead_volume_open=dead_volume,
            operator_count=operators,
        ),
        friction=friction or Friction(model="coulomb", coulomb_force=0.0, static_force=0.0),
        well=Well(well_pressure=well_pressure),
        drill_pipe=DrillPipe(present=False),
        circuit=circuit,
        solver=SolverSettings(method=method) if method else SolverSettings(),
    )


def with_(params: Parameters, **kw) -> Parameters:
    """``dataclasses.replace`` shorthand."""
    return replace(params, **kw)


def piston_area(d: float) -> float:
    return math.pi / 4.0 * d * d


def times_summary(times) -> tuple:
    """What two solves of one case must agree in, bit for bit: the times, termination,
    shear credit, events and solver counters (not the wall time)."""
    return (
        times.closing_time,
        times.seal_time,
        times.termination,
        times.shear_credit,
        [(e.name, e.time) for e in times.events],
        {k: v for k, v in times.solver.items() if k != "wall_time_s"},
    )
