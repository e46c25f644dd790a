"""Limits with closed-form answers, each derived beside its test."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from fluids.friction import Colebrook

from bopreport.constants import P_ATM
from bopreport.simulation.model import Model
from bopreport.simulation.scenarios import SCENARIO_1
from bopreport.simulation.solver import simulate
from bopreport.text.outcome import message as run_message
from bopreport.text.warnings import result_warnings
from tests.simcases import accumulator_supply, simple_case, thesis_case


def test_laminar_quasi_steady_close_is_hagen_poiseuille():
    # Oil of 0.9 Pa s (900 kg/m^3, 1000 cSt) through one close line, 20 m x 10 mm,
    # from a 10 MPa source; no fittings, friction, well pressure or drag; the open line
    # is 0.1 m x 0.2 m (its loss is ~1e-6 of the close line's); ram mass 1 kg.
    # The chamber pressures stay ~0, so the whole 10 MPa drives the line:
    #   Q = pi D^4 dp / (128 mu L) = pi 1e-8 * 1e7 / (128 * 0.9 * 20) = 1.3635e-4 m^3/s
    #   (Re = 4 rho Q / (pi D mu) = 17: laminar)
    #   t = S A_c / Q = 0.1 * pi/4 * 0.1^2 / Q = 5.760 s
    # The line's time constant I / R = (rho L / A) / (128 mu L / (pi D^4)) = 3 ms and
    # the chamber's compression are negligible. Requirement: within 2 %.
    r = simulate(simple_case())
    Q = math.pi * 0.01**4 * 10e6 / (128 * 0.9 * 20.0)
    t_expected = 0.1 * math.pi / 4 * 0.1**2 / Q
    assert t_expected == pytest.approx(5.760, rel=1e-3)
    assert r.closed
    assert r.closing_time == pytest.approx(t_expected, rel=0.02)


def test_turbulent_quasi_steady_close_is_darcy_colebrook():
    # Water (1000 kg/m^3, 1 cSt), close line 50 m x 20 mm, roughness 0.05 mm, 2 MPa;
    # piston 0.4 m, stroke 0.5 m: V = pi/4 0.4^2 0.5 = 0.06283 m^3.
    # Steady flow: dp = f(Re) L/D rho v^2 / 2 with fluids' Colebrook, solved by
    # fixed-point iteration: v = 8.87 m/s, Re = 1.8e5, Q = 2.79e-3 m^3/s.
    # The column starts from rest; with a quadratic loss I dQ/dt = dp (1 - (Q/Qs)^2)
    # gives Q = Qs tanh(t/tau), tau = I Qs / dp, I = rho L / A, so the swept volume
    # is Qs tau ln cosh(t/tau) -> Qs (t - tau ln 2): t = V/Qs + tau ln 2.
    # Requirement: within 3 %.
    p = simple_case(
        density=1000.0,
        kinematic_viscosity=1e-6,
        close_length=50.0,
        close_diameter=0.02,
        close_roughness=0.05e-3,
        piston_diameter=0.4,
        stroke=0.5,
        pressure=2e6,
    )
    rho, nu, D, L, dp = 1000.0, 1e-6, 0.02, 50.0, 2e6
    A = math.pi / 4 * D**2
    v = 5.0
    for _ in range(100):
        v = math.sqrt(2 * dp * D / (Colebrook(v * D / nu, 0.05e-3 / D) * L * rho))
    Qs = v * A
    tau = rho * L / A * Qs / dp
    V = math.pi / 4 * 0.4**2 * 0.5
    t_expected = V / Qs + tau * math.log(2.0)
    r = simulate(p)
    assert r.closed
    assert r.closing_time == pytest.approx(t_expected, rel=0.03)
    # and the steady flow itself, mid-stroke
    i = np.searchsorted(r.t, 0.5 * r.closing_time)
    assert r.series["Q_close"][i] == pytest.approx(Qs, rel=0.01)


def test_inertia_limited_close_is_constant_force_motion():
    # A 10 t ram (piston 0.2 m, rod 20 mm, stroke 0.5 m) driven by 1 MPa through a
    # 1 m x 0.2 m close line; open line 1 m x 0.2 m; nearly inviscid water (1e-9 m^2/s):
    # losses ~80 Pa against 1 MPa. Constant force F = p A_c on an effective mass that
    # counts the fluid columns moving with the piston: Q_close = A_c v, Q_open = A_o v
    # with inertances I = rho L / A_line, so m_eff = m + I_c A_c^2 + I_o A_o^2
    # (= 10000 + 31.4 + 30.8 kg). x = F t^2 / (2 m_eff), t_close = sqrt(2 S m_eff / F).
    # The hydraulic spring (k = beta A^2 / V ~ 1e8 N/m) rings with amplitude F/k ~ 0.3 mm.
    p = simple_case(
        density=1000.0,
        kinematic_viscosity=1e-9,
        close_length=1.0,
        close_diameter=0.2,
        piston_diameter=0.2,
        rod_diameter=0.02,
        stroke=0.5,
        mass=1e4,
        pressure=1e6,
        open_length=1.0,
        open_diameter=0.2,
    )
    Ac = math.pi / 4 * 0.2**2
    Ao = Ac - math.pi / 4 * 0.02**2
    A_line = math.pi / 4 * 0.2**2
    inertance = 1000.0 * 1.0 / A_line
    m_eff = 1e4 + inertance * Ac**2 + inertance * Ao**2
    F = 1e6 * Ac
    r = simulate(p)
    assert r.closing_time == pytest.approx(math.sqrt(2 * 0.5 * m_eff / F), rel=0.01)
    for frac in (0.3, 0.6, 0.9):
        i = np.searchsorted(r.t, frac * r.closing_time)
        t = r.t[i]
        assert r.series["x"][i] == pytest.approx(F * t**2 / (2 * m_eff), rel=0.02)


def test_isothermal_accumulator_follows_boyle():
    # Thesis circuit fed by 10 x 50 L bottles, precharge 1000 psi, charge 3000 psi,
    # regulator 1500 psi, isothermal nitrogen. After the close and the seal the bank
    # has delivered V_d, and p_abs = p1_abs V1 / (V1 + V_d), V1 = V0 p0_abs / p1_abs.
    # V_d is predicted independently of the solver: the swept volume A_c S plus the
    # compression of the fluid it pressurised, sum V dp / beta for the close line, the
    # close chamber and the supply line (each from its initial to its final pressure),
    # plus the free air those volumes held (alpha V at atmospheric pressure, isothermal:
    # alpha P_a V (1/P_0 - 1/P_1), P absolute; Merritt 1967, section 2.6).
    psi = 6894.757293168361
    params = thesis_case(supply=accumulator_supply(gas_model="isothermal"))
    r = simulate(params)
    assert r.closed and r.seal_time is not None
    m = Model(params, SCENARIO_1)
    beta = params.fluid.bulk_modulus
    circ = params.circuit
    p_end = {k: r.series[k][-1] for k in ("p_close_chamber", "p_spm_close")}
    V_chamber_end = m.VC0 + m.Ac * r.series["x"][-1]
    c = params.fluid.entrained_air_fraction * P_ATM

    def squeeze(V, key):
        p0, p1 = r.series[key][0] + P_ATM, p_end[key] + P_ATM
        return V * ((p1 - p0) / beta + c * (1 / p0 - 1 / p1))

    compression = squeeze(V_chamber_end, "p_close_chamber") + squeeze(
        0.5 * circ.close.volume + 0.5 * circ.supply.volume, "p_spm_close"
    )
    V_d = m.Ac * params.cylinder.stroke + compression
    assert r.series["V_delivered"][-1] == pytest.approx(V_d, rel=0.01)
    p0a, p1a = 1000 * psi + P_ATM, 3000 * psi + P_ATM
    V0 = 10 * 0.05
    V1 = V0 * p0a / p1a
    p_boyle = p1a * V1 / (V1 + V_d) - P_ATM
    assert r.series["p_bank"][-1] == pytest.approx(p_boyle, rel=0.01)
    assert r.min_supply_pressure == pytest.approx(p_boyle, rel=0.01)


def test_close_volume_is_swept_volume_plus_compression():
    # Conservation: fluid into the close chamber up to the closing time equals the
    # swept volume A_c (x_close - x_0) plus the compression of the chamber's fluid,
    # integral of V / beta_eff dp (V = V_dead + A_c x + half the close line). beta_eff
    # of liquid with free air alpha (per liquid volume at P_a = 101325 Pa, isothermal):
    # V_gas/V_liq = alpha P_a / P, 1/beta_eff = (1/beta + alpha P_a/P^2) / (1 + alpha P_a/P)
    # (Merritt 1967, section 2.6), P absolute.
    params = thesis_case()
    r = simulate(params)
    m = Model(params, SCENARIO_1)
    i = int(np.searchsorted(r.t, r.closing_time))
    x = r.series["x"][: i + 1]
    p = r.series["p_close_chamber"][: i + 1]
    V = m.VC0 + m.Ac * x
    c = params.fluid.entrained_air_fraction * P_ATM
    P = p + P_ATM
    inv_beta = (1 / params.fluid.bulk_modulus + c / P**2) / (1 + c / P)
    expected = m.Ac * (x[-1] - x[0]) + np.trapezoid(V * inv_beta, p)
    assert r.close_volume == pytest.approx(expected, rel=2e-3)
    # and the compression is a small share: close volume within 5 % of A_c S
    assert r.close_volume == pytest.approx(m.Ac * params.cylinder.stroke, rel=0.05)
    assert not any("volume check" in w for w in result_warnings(r))


def test_opening_volume_is_the_open_side_swept_volume():
    # The opening fills the annulus side: A_o S = pi/4 (0.3^2 - 0.05^2) 0.5 = 0.03436 m^3,
    # plus compression (within 5 %).
    r = simulate(thesis_case(), "opening")
    assert r.closed
    Ao = math.pi / 4 * (0.3**2 - 0.05**2)
    assert r.close_volume == pytest.approx(Ao * 0.5, rel=0.05)
    assert r.series["x"][-1] == pytest.approx(0.0, abs=1e-3)


def test_subsea_hydrostatics_shift_the_static_pressures():
    # A surface unit 500 m above the BOP: the supply line falls 500 m (dz = -500 m),
    # so the static pressure at the close chamber is p_reg + rho g 500 m
    # = 10.342 MPa + 854 * 9.80665 * 500 Pa = 10.342 + 4.187 MPa; the seal pressure
    # (0.9 of it) follows. Before the command the SPM valve node joins the supply line's
    # half at that pressure with the vented close line's half (docs/model.md section 1):
    # it holds their fluid, between the two pressures.
    p = thesis_case()
    sup = p.circuit.supply
    seg = replace(sup.segments[0], elevation_change=-500.0)
    circ = replace(p.circuit, supply=replace(sup, segments=(seg, *sup.segments[1:])))
    r = simulate(replace(p, circuit=circ))
    p_static = 1500 * 6894.757293168361 + 854.0 * 9.80665 * 500.0
    assert r.seal_pressure == pytest.approx(0.9 * p_static, rel=1e-9)
    from bopreport.hydraulics.aeration import compliance_integral

    def half(line) -> float:
        return 0.5 * sum(math.pi / 4 * s.inner_diameter**2 * s.length for s in line.segments)

    fl = p.fluid
    p_vented = 0.0  # the thesis vent line has no rise: the vent's gauge 0 at the valve
    V_a, V_b = half(circ.supply), half(circ.close)

    def G(q: float) -> float:
        return float(compliance_integral(q, fl.bulk_modulus, fl.entrained_air_fraction))

    p_U = r.series["p_spm_close"][0]
    assert p_vented < p_U < p_static
    held = V_a * G(p_static) + V_b * G(p_vented)
    assert (V_a + V_b) * G(p_U) == pytest.approx(held, rel=1e-9)


# --------------------------------------------------------------------------- N operators


def test_two_operators_on_one_laminar_line_take_twice_as_long():
    # N identical operators fed in parallel by one close line (operator_count = 2):
    # the line carries N A_c v. In the laminar quasi-steady limit the flow is fixed by
    # the pressure across the line (Hagen-Poiseuille, as in the single-operator test
    # above: Q = pi D^4 dp / (128 mu L), the chambers staying near 0 while the line
    # takes the whole 10 MPa), so filling N chambers takes t = N S A_c / Q:
    # 2 x 5.760 s = 11.52 s. Requirement: within 2 %, and the ratio to one operator
    # within 2 % of 2.
    Q = math.pi * 0.01**4 * 10e6 / (128 * 0.9 * 20.0)
    t1_expected = 0.1 * math.pi / 4 * 0.1**2 / Q
    r1 = simulate(simple_case())
    r2 = simulate(simple_case(operators=2))
    assert r2.closed, run_message(r2)
    assert r2.closing_time == pytest.approx(2 * t1_expected, rel=0.02)
    assert r2.closing_time / r1.closing_time == pytest.approx(2.0, rel=0.02)
    # the line flow is the same (pressure-fixed); the ram moves at half the speed
    i1 = np.searchsorted(r1.t, 0.5 * r1.closing_time)
    i2 = np.searchsorted(r2.t, 0.5 * r2.closing_time)
    assert r2.series["Q_close"][i2] == pytest.approx(r1.series["Q_close"][i1], rel=0.01)
    assert r2.series["v"][i2] == pytest.approx(0.5 * r1.series["v"][i1], rel=0.02)


def test_two_operators_close_volume_is_twice_the_swept_volume():
    # Conservation with N operators: the fluid into the (N-fold) close-chamber node
    # is N A_c S plus compression; the built-in check (N A_c S reference) stays quiet.
    r = simulate(thesis_case(operators=2))
    assert r.closed, run_message(r)
    assert r.close_volume == pytest.approx(2 * math.pi / 4 * 0.3**2 * 0.5, rel=0.05)
    assert not any("volume check" in w for w in result_warnings(r))


def test_shear_stall_force_is_per_operator():
    # Each ram of a pair exerts the full shear force on the pipe (the two blades are
    # action and reaction), so the per-operator balance of the single-operator stall
    # (2020.7 kN + 9.3 kN needed, 10.34 MPa x A_c = 731.0 kN available; see
    # test_solver.test_pipe_it_cannot_shear) holds unchanged with two operators: the
    # static pressures do not depend on N, and neither do the forces per operator.
    from tests.simcases import drill_pipe_5_5_s135

    one = simulate(thesis_case(drill_pipe=drill_pipe_5_5_s135()), "scenario_2")
    two = simulate(thesis_case(drill_pipe=drill_pipe_5_5_s135(), operators=2), "scenario_2")
    assert two.stalled and not two.closed
    assert run_message(two).startswith("cannot shear: needs 2029.")
    assert "per operator (2 operators)" in run_message(two)
    assert "can give 731.0 kN at the regulator pressure 10.34 MPa" in run_message(two)
    for key in ("available_force", "resisting_force", "required_regulator_pressure_shear"):
        assert two.quasi_static[key] == pytest.approx(one.quasi_static[key], rel=1e-9)
    x_contact = 0.5 - 5.5 * 0.0254 / 2
    assert x_contact < two.series["x"][-1] < x_contact + 0.15 * 5.5 * 0.0254
