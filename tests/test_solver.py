"""simulate(): results, events, monotonic trends, stalls, budgets, the thesis case."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from bopreport.errors import SimulationError
from bopreport.parameters import Friction, SolverSettings
from bopreport.simulation.results import Result
from bopreport.simulation.solver import simulate
from bopreport.text.outcome import message as run_message
from bopreport.text.warnings import result_warnings
from tests.simcases import (
    PSI,
    drill_pipe_2_375_e75,
    drill_pipe_5_5_s135,
    simple_case,
    thesis_case,
    thesis_circuit,
)

CONTRACT_FIELDS = {
    "id",
    "drill_pipe",
    "closed",
    "closing_time_s",
    "seal_time_s",
    "stalled",
    "close_volume_m3",
    "peak_close_pressure_pa",
    "min_supply_pressure_pa",
    "message",
    "solver",
}


@pytest.fixture(scope="module")
def s1() -> Result:
    return simulate(thesis_case(), "scenario_1")


def closing_time(params) -> float:
    r = simulate(params, "scenario_1")
    assert r.closed, run_message(r)
    return r.closing_time


# --------------------------------------------------------------------------- result


def test_result_fields_and_series(s1):
    assert s1.scenario == "scenario_1" and not s1.drill_pipe and s1.operation == "close"
    assert s1.closed and not s1.stalled
    assert s1.seal_time > s1.closing_time > 0
    for name in (
        "x", "v", "p_close_chamber", "p_open_chamber", "p_spm_close", "p_spm_open",
        "p_regulator", "Q_supply", "Q_close", "Q_open", "Q_vent", "spm_signal",
        "F_pressure", "F_friction", "F_well", "F_drag", "F_shear", "F_stop", "V_delivered",
    ):  # fmt: skip
        assert name in s1.series and s1.series[name].shape == s1.t.shape
        assert name in s1.units
    assert s1.units["p_close_chamber"] == "Pa" and s1.units["Q_close"] == "m^3/s"
    assert np.all(np.diff(s1.t) > 0)
    assert len(s1.t) >= 400
    # the event times are on the output grid and equal the reported times
    assert s1.event_time("closed") == s1.closing_time
    assert s1.event_time("sealed") == s1.seal_time
    assert s1.closing_time in s1.t
    assert [e.time for e in s1.events] == sorted(e.time for e in s1.events)
    # the close-chamber pressure at the seal time is the seal pressure (0.9 x 1500 psi)
    i = int(np.searchsorted(s1.t, s1.seal_time))
    assert s1.series["p_close_chamber"][i] == pytest.approx(0.9 * 1500 * PSI, rel=1e-6)
    assert s1.seal_pressure == pytest.approx(0.9 * 1500 * PSI, rel=1e-12)
    # the simulation runs on about 15 % past the seal, for the plots
    assert s1.t[-1] == pytest.approx(1.15 * s1.seal_time, rel=1e-9)


def test_to_dict_has_the_contract_fields(s1):
    d = s1.to_dict(message="", warnings=())
    assert set(d) >= CONTRACT_FIELDS
    assert {"method", "rhs_evaluations", "wall_time_s"} <= set(d["solver"])
    assert d["closing_time_s"] == s1.closing_time
    assert d["peak_close_pressure_pa"] == s1.peaks["peak_close_pressure"]
    assert d["solver"]["rhs_evaluations"] > 0
    assert isinstance(d["warnings"], list)
    json.dumps(d)  # serialisable as is


def test_termination_and_correlations(s1):
    # Why each run ended (the README's Layout style item 4) and what it used (item 1).
    assert s1.termination == "closed"
    names = [c.name for c in s1.correlations]
    assert names[:2] == ["Hagen_Poiseuille", "Colebrook_1939"]
    assert "Stribeck" in names and "Haider_Levenspiel_1989" in names
    assert "shear_distortion_energy" not in names  # scenario 1: no pipe
    colebrook = s1.to_dict(message="", warnings=())["correlations"][1]
    assert colebrook["ranges"][0] == {"quantity": "Re", "low": 4e3, "high": 1e8, "unit": "-"}
    assert s1.to_dict(message="", warnings=())["termination"] == "closed"
    assert simulate(thesis_case(), "opening").termination == "opened"
    assert simulate(thesis_case(regulator_pressure=0.1e6)).termination == "stalled"
    short = simulate(thesis_case(), t_end=1.0)
    assert short.termination == "horizon" and not short.closed
    r2 = simulate(thesis_case(drill_pipe=drill_pipe_2_375_e75()), "scenario_2")
    assert "shear_distortion_energy" in [c.name for c in r2.correlations]


def test_peaks_and_supply(s1):
    assert s1.peaks["peak_close_pressure"] >= np.max(s1.series["p_close_chamber"]) - 1e-6
    assert s1.peaks["peak_velocity"] > 0.05
    assert s1.min_supply_pressure == pytest.approx(1500 * PSI)  # regulated supply
    # forces: after the seal the close-chamber force holds the ram in the stop
    assert s1.series["F_stop"][-1] > 0.5 * s1.series["F_pressure"][-1]


# --------------------------------------------------------------------------- trends


def test_higher_regulator_pressure_closes_faster():
    times = [closing_time(thesis_case(regulator_pressure=p * PSI)) for p in (1000, 1500, 3000)]
    assert times[0] > times[1] > times[2]


def test_larger_hose_and_shorter_hose_close_faster():
    base = closing_time(thesis_case())
    wide = closing_time(thesis_case(circuit=thesis_circuit(hose_diameter=1.25 * 0.0254)))
    short = closing_time(thesis_case(circuit=thesis_circuit(hose_length=10.0)))
    assert wide < base
    assert short < base


def test_lower_friction_closes_faster():
    high = Friction(model="stribeck", coulomb_force=20e3, static_force=30e3)
    low = Friction(model="stribeck", coulomb_force=1e3, static_force=1.5e3)
    assert closing_time(thesis_case(friction=low)) < closing_time(thesis_case(friction=high))


def test_a_pipe_to_shear_makes_the_close_slower():
    p = thesis_case(drill_pipe=drill_pipe_2_375_e75())
    r1 = simulate(p, "scenario_1")
    r2 = simulate(p, "scenario_2")
    assert r2.closed, run_message(r2)
    assert r2.closing_time > r1.closing_time
    assert r2.drill_pipe and r2.scenario == "scenario_2"
    # the pipe's resistance peaks at its distortion-energy force, 355 kN (simcases); the
    # peak is read off the sampled series, which lies at or below the profile's true peak
    # (by about 0.1 % at the output grid's spacing)
    peak = 75e3 * PSI * math.pi / 4 * (2.375**2 - 1.815**2) * 0.0254**2 / math.sqrt(3)
    assert peak * (1 - 3e-3) <= r2.peaks["peak_shear_force"] <= peak * (1 + 1e-9)
    names = [e.name for e in r2.events]
    assert names.index("contact") < names.index("severed") < names.index("closed")


# --------------------------------------------------------------------------- stalls


def test_regulator_below_the_quasi_static_requirement_stalls():
    # Quasi-static requirement (thesis eq. 48 with no flow): break-away friction 7.5 kN
    # plus well pressure on the rod 0.9 MPa x pi/4 0.05^2 = 1.767 kN, over
    # A_c = pi/4 0.3^2 = 0.0707 m^2: 131 kPa. At 100 kPa the ram cannot move.
    r = simulate(thesis_case(regulator_pressure=0.1e6))
    assert not r.closed and r.stalled
    assert r.closing_time is None and r.seal_time is None
    assert run_message(r).startswith("does not close")
    assert "short by 0.031 MPa" in run_message(r)
    assert r.quasi_static["required_regulator_pressure"] == pytest.approx(
        (7.5e3 + 0.9e6 * math.pi / 4 * 0.05**2) / (math.pi / 4 * 0.3**2), rel=1e-3
    )
    # detected at rest, long before the 135 s horizon
    assert r.t[-1] < 20.0
    assert r.event_time("stalled") is not None


def test_pipe_it_cannot_shear():
    # 5-1/2 in S-135, distortion energy: 786,800 lbf / sqrt(3) = 2.02 MN; 1500 psi on
    # the 0.3 m piston gives 10.34 MPa x 0.0707 m^2 = 731 kN.
    r = simulate(thesis_case(drill_pipe=drill_pipe_5_5_s135()), "scenario_2")
    assert not r.closed and r.stalled and r.closing_time is None
    assert run_message(r).startswith("cannot shear: needs 2029.")
    assert "can give 731.0 kN at the regulator pressure 10.34 MPa" in run_message(r)
    assert r.t[-1] < 30.0
    # it stopped against the pipe, between contact and the peak
    x_contact = 0.5 - 5.5 * 0.0254 / 2
    assert x_contact < r.series["x"][-1] < x_contact + 0.15 * 5.5 * 0.0254


def test_not_closed_within_the_horizon():
    r = simulate(thesis_case(), t_end=2.0)
    assert not r.closed and r.stalled and r.closing_time is None
    assert run_message(r).startswith("not closed within 2 s")
    assert r.t[-1] == pytest.approx(2.0)


def test_scenario_2_needs_a_pipe():
    p = thesis_case()
    with pytest.raises(SimulationError, match="drill pipe"):
        simulate(replace(p, drill_pipe=replace(p.drill_pipe, present=False)), "scenario_2")


# --------------------------------------------------------------------------- budgets


def test_rhs_budget_raises_simulation_error():
    p = replace(thesis_case(), solver=SolverSettings(max_rhs_evaluations=50))
    with pytest.raises(SimulationError, match="right-hand-side evaluations"):
        simulate(p)


def test_wall_time_budget_raises_simulation_error():
    p = replace(thesis_case(), solver=SolverSettings(max_wall_time=1e-6))
    with pytest.raises(SimulationError, match="computing time"):
        simulate(p)


def test_unknown_method_raises():
    with pytest.raises(SimulationError, match="method"):
        simulate(replace(thesis_case(), solver=SolverSettings(method="RK45")))


@pytest.mark.parametrize("method", ["Radau", "LSODA"])
def test_methods_agree(method, s1):
    r = simulate(replace(thesis_case(), solver=SolverSettings(method=method)))
    assert r.closing_time == pytest.approx(s1.closing_time, rel=1e-4)
    assert r.seal_time == pytest.approx(s1.seal_time, rel=1e-3)


# --------------------------------------------------------------------------- warnings


def test_correlation_range_warnings_are_recorded_once():
    # Relative roughness 2 mm / 25.4 mm = 0.079 > 0.05: outside the Moody chart.
    circ = thesis_circuit()
    rough = replace(circ.close.segments[-1], roughness=2e-3)
    close = replace(circ.close, segments=(*circ.close.segments[:-1], rough))
    r = simulate(thesis_case(circuit=replace(circ, close=close)))
    hits = [w for w in result_warnings(r) if "relative roughness" in w]
    assert len(hits) == 1 and "hydraulic hose" in hits[0]
    assert len(set(result_warnings(r))) == len(result_warnings(r))


# --------------------------------------------------------------------------- thesis case


def test_thesis_case_scenario_1_in_the_thesis_range(s1):
    # The thesis reports about 7.2 s at 1500 psi (its section 6.1). Same model family,
    # different numerics and corrected equations (docs/model.md): the same range,
    # 3..12 s, is what is asserted, not the number.
    assert 3.0 < s1.closing_time < 12.0
    assert s1.close_volume == pytest.approx(math.pi / 4 * 0.3**2 * 0.5, rel=0.05)


def test_thesis_shear_force_reading_closes_slower():
    # The thesis's 20.5 s for scenario 2 fits a shear force of 91,280 lbf = 406 kN (the
    # torsional-yield figure of its table 4-6 read as a force): given that force, the
    # close with the contact profile is slower than scenario 1.
    pipe = drill_pipe_5_5_s135(shear_method="given", shear_force=91_280 * 4.4482216152605)
    r = simulate(thesis_case(drill_pipe=pipe), "scenario_2")
    assert r.closed
    assert r.closing_time > closing_time(thesis_case())


# --------------------------------------------------------------------------- cavitation

VACUUM_GAUGE = -101325.0  # [Pa]: zero absolute, gauge to the surface atmosphere
NODE_SERIES = ("p_close_chamber", "p_open_chamber", "p_spm_close", "p_spm_open")


def _lowest(r: Result) -> float:
    return min(float(np.min(r.series[k])) for k in NODE_SERIES if k in r.series)


@pytest.mark.parametrize("scenario", ["scenario_1", "scenario_2", "opening"])
def test_thesis_case_pressures_stay_above_vacuum(scenario):
    # After the ram stops, the 500 m return line keeps draining the return chamber;
    # a constant bulk modulus let that chamber fall to about -3 MPa gauge. With the
    # entrained-air mixture (docs/model.md) the pressure cannot cross zero absolute.
    r = simulate(thesis_case(drill_pipe=drill_pipe_5_5_s135()), scenario)
    assert _lowest(r) >= VACUUM_GAUGE
    hits = [w for w in result_warnings(r) if w.startswith("cavitation")]
    assert hits, "the return chamber empties below 30 kPa absolute after the stroke"
    return_chamber = "close chamber" if scenario == "opening" else "open chamber"
    assert any(f"the {return_chamber} fell below 30 kPa absolute" in w for w in hits)


def test_thesis_case_cavitation_is_after_the_impact(s1):
    hit = next(w for w in result_warnings(s1) if w.startswith("cavitation: the open chamber"))
    t_from = float(hit.split("between t = ")[1].split(" s")[0])
    assert t_from >= s1.closing_time - 0.01


def _fast_light_ram(air: float | None = None):
    # A 2 kg ram on a 0.1 m piston at 20 MPa through a 2 m x 50 mm close line: it
    # reaches about 1.5 m/s and stops in the stop at 0.17 s, while 50 m of 20 mm
    # open line is still draining the open chamber (0.5 l of it at 1.5 m/s).
    return simple_case(
        density=1000.0,
        kinematic_viscosity=1e-6,
        close_length=2.0,
        close_diameter=0.05,
        piston_diameter=0.1,
        rod_diameter=0.03,
        stroke=0.2,
        mass=2.0,
        pressure=20e6,
        open_length=50.0,
        open_diameter=0.02,
        dead_volume=1e-4,
        air=air,
    )


def test_fast_light_ram_stays_above_vacuum_and_warns():
    bare = simulate(_fast_light_ram(air=0.0))  # constant bulk modulus: no floor
    assert _lowest(bare) < -1e6  # the case really pulls hard on the open chamber
    r = simulate(_fast_light_ram())
    assert r.closed
    assert _lowest(r) >= VACUUM_GAUGE
    hit = [w for w in result_warnings(r) if w.startswith("cavitation: the open chamber")]
    assert len(hit) == 1 and "kPa absolute" in hit[0]
    # the mean motion barely notices: the closing time within 2 % of the bare model's
    assert r.closing_time == pytest.approx(bare.closing_time, rel=0.02)


# --------------------------------------------------------------------------- held stall


@pytest.mark.parametrize(("shear_force", "psi"), [(None, 1500), (None, 2500), (1000e3, 1500)])
def test_stalled_ram_friction_does_not_chatter(shear_force, psi):
    # A ram held against a pipe it cannot shear is at rest: the pipe takes the net
    # force and the friction settles. The smoothed friction F_s tanh(v/v_e) follows
    # the sign of v, so a held ram that kept creeping to and fro with the slow line
    # oscillations showed F_friction flipping between +F_s and -F_s. The stall is now
    # declared at the first rest on the pipe (drive bound below the resistance), so
    # from contact to the end F_friction changes sign at most twice (one rebound).
    pipe = (
        drill_pipe_5_5_s135(shear_method="given", shear_force=shear_force)
        if shear_force
        else drill_pipe_5_5_s135()
    )
    r = simulate(thesis_case(drill_pipe=pipe, regulator_pressure=psi * PSI), "scenario_2")
    assert r.stalled and not r.closed, run_message(r)
    t_contact = r.event_time("contact")
    t_stall = r.event_time("stalled")
    assert t_contact < t_stall < t_contact + 3.0  # found soon after the ram stops
    F = r.series["F_friction"][r.t >= t_contact]
    flips = np.count_nonzero(np.diff(np.sign(F)) != 0)
    assert flips <= 2
    # at the stall the ram is at rest: |v| at most the stall threshold 10 v_e (the
    # event is the root where it drops to it)
    assert abs(r.series["v"][-1]) <= 10 * 1e-4 * (1 + 1e-6)


def test_face_pressure_is_the_chamber_s_in_steady_motion_and_above_it_at_the_stop(s1):
    """docs/model.md: the face sees p + Z_f q, q the flow compressing the chamber: in
    steady mid-stroke motion q ~ 0 (the face within 2 % of the node), and at the end stop
    the line's flow is stopped at the face, which rises above the node (Joukowsky)."""
    t, x = s1.t, s1.series["x"]
    node, face = s1.series["p_close_chamber"], s1.series["p_close_face"]
    mid = (x > 0.4 * x.max()) & (x < 0.6 * x.max())
    assert mid.any()
    assert np.all(np.abs(face[mid] - node[mid]) <= 0.02 * np.abs(node[mid]) + 1e3)
    after = t >= s1.closing_time
    assert np.max(face[after]) >= np.max(node[t < s1.closing_time])
