"""The scalar laws (bopreport.hydraulics.scalar) on every evaluator: plain Python, as the
model calls them, and compiled by numba, as the kernel calls them (pvlib's test_spa.py
pattern: one suite, one fixture per evaluator).

Expected values are derived: closed forms (smoothstep, Hagen-Poiseuille, Merritt's
mixture, the end stop's quadratic onset, the shear profile, Boyle), the independent
implementations of CalebBell's fluids (Colebrook, Haider-Levenspiel), limits and
invariants (a C1 blend, a steady line flow, a polytropic law that a PCHIP fit of ln p
in ln V reproduces exactly), and central finite differences for the derivatives.
The last tests hold the evaluators to each other bit for bit: the kernel's results
equal the Python model's only if numba compiles the float operations as written.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fluids.drag import Haider_Levenspiel as fl_Haider_Levenspiel
from fluids.friction import Colebrook

from bopreport.constants import P_ATM
from bopreport.hydraulics import scalar

EVALUATORS = ["python", "numba"]


@pytest.fixture(scope="module")
def compiled_laws() -> dict:
    pytest.importorskip("numba")
    return scalar.compiled()


@pytest.fixture(params=EVALUATORS)
def law(request) -> dict:
    """The laws by name, on one evaluator."""
    if request.param == "python":
        return dict(scalar.LAWS)
    return request.getfixturevalue("compiled_laws")


def fd(fn, x: float, h: float) -> float:
    return (fn(x + h) - fn(x - h)) / (2.0 * h)


def test_smoothstep_is_the_cubic_3t2_minus_2t3(law):
    s = law["smoothstep"]
    assert s(0.5) == (0.5, 1.5)
    assert s(0.25) == (0.15625, 1.125)  # 3/16 - 2/64; 6 (1/4)(3/4)
    assert s(-1.0) == (0.0, 0.0) and s(0.0) == (0.0, 0.0)
    assert s(1.0) == (1.0, 0.0) and s(7.0) == (1.0, 0.0)
    for t in np.linspace(0.01, 0.99, 25):
        assert s(t)[0] + s(1.0 - t)[0] == pytest.approx(1.0, abs=1e-15)  # odd about 1/2


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")  # inside fluids
@pytest.mark.parametrize("eD", [0.0, 1e-4, 0.01, 0.05])
def test_colebrook_is_the_implicit_equation_and_its_derivative(law, eD):
    for Re in np.geomspace(4e3, 1e8, 15):
        f, df = law["colebrook_explicit"](Re, eD)
        assert f == pytest.approx(Colebrook(Re, eD), rel=1e-6)
        h = Re * 1e-6
        assert df == pytest.approx(
            fd(lambda r: law["colebrook_explicit"](r, eD)[0], Re, h), rel=1e-5
        )


@pytest.mark.parametrize("eD", [0.0, 1e-3, 0.05])
def test_the_laminar_turbulent_blend(law, eD):
    phi = law["friction_factor_Re"]
    assert phi(0.0, eD) == (64.0, 0.0)  # Hagen-Poiseuille: f Re = 64, regular at Q = 0
    assert phi(1500.0, eD) == (64.0, 0.0)
    f, df = law["colebrook_explicit"](5e4, eD)
    assert phi(5e4, eD) == pytest.approx((5e4 * f, f + 5e4 * df), rel=1e-12)
    for Re0 in (2000.0, 4000.0):  # C1 at both ends of the band
        lo, hi = phi(Re0 * (1 - 1e-9), eD), phi(Re0 * (1 + 1e-9), eD)
        assert lo[0] == pytest.approx(hi[0], rel=1e-7)
        assert lo[1] == pytest.approx(hi[1], rel=1e-4, abs=1e-9)
    for Re in (2100.0, 3000.0, 3900.0):  # between the laws, with the analytic slope
        assert 64.0 <= phi(Re, eD)[0] <= Re * Colebrook(Re, eD) * (1 + 1e-6)
        assert phi(Re, eD)[1] == pytest.approx(fd(lambda r: phi(r, eD)[0], Re, 1e-3), rel=1e-5)


def _group(L: float, D: float, eps: float, rho: float, mu: float) -> tuple[float, float, float]:
    """One segment group (c_re, c_lam, eD / 3.7), as LineModel builds it."""
    A = math.pi / 4.0 * D * D
    return D / (A * mu / rho), mu * L / (2.0 * D * D * A), eps / D / 3.7


def test_line_loss_is_darcy_weisbach_plus_minor_losses(law):
    rho, mu = 854.0, 0.025
    groups = np.array([_group(20.0, 0.0254, 4.6e-5, rho, mu), _group(5.0, 0.05, 0.0, rho, mu)])
    loss = law["line_loss"]
    # laminar: Hagen-Poiseuille 128 mu L Q / (pi D^4) per segment
    Q = 1e-5
    hp = sum(128.0 * mu * L * Q / (math.pi * D**4) for L, D in ((20.0, 0.0254), (5.0, 0.05)))
    assert loss(Q, groups, 0.0)[0] == pytest.approx(hp, rel=1e-12)
    # turbulent in both bores: f L / D rho v|v| / 2 with fluids' Colebrook
    Q = 6e-3
    expected = 0.0
    for L, D, eps in ((20.0, 0.0254, 4.6e-5), (5.0, 0.05, 0.0)):
        A = math.pi / 4.0 * D * D
        v = Q / A
        Re = rho * v * D / mu
        f = 64.0 / Re if Re <= 2000.0 else Colebrook(Re, eps / D)
        if Re > 2000.0:
            assert Re >= 4000.0  # out of the blend, where the law is Colebrook
        expected += f * L / D * rho * v * v / 2.0
    kq = 3.0 * rho / (2.0 * 1e-3 * 1e-3)  # K = 3 through 1e-3 m^2
    dp, _ = loss(Q, groups, kq)
    assert dp == pytest.approx(expected + kq * Q * Q, rel=1e-6)
    assert loss(-Q, groups, kq)[0] == -dp  # odd in Q
    for q in (1e-5, 1e-3, 3e-3, 1e-2):  # laminar, transition, turbulent
        assert loss(q, groups, kq)[1] == pytest.approx(
            fd(lambda x: loss(x, groups, kq)[0], q, q * 1e-6), rel=1e-5
        )


def test_line_flow_solves_the_impedance_balance(law):
    rho, mu = 854.0, 0.025
    groups = np.array([_group(30.0, 0.0254, 4.6e-5, rho, mu)])
    kq, Z = 1e9, 2e8
    q = 4e-3
    steady = law["line_loss"](q, groups, kq)[0]
    Qt, dloss = law["line_flow"](q, steady, groups, kq, Z)
    assert Qt == pytest.approx(q, rel=1e-9)  # at Q_t = Q the impedance carries nothing
    assert dloss == pytest.approx(law["line_loss"](Qt, groups, kq)[1], rel=1e-9)
    Qt, _ = law["line_flow"](0.0, 5e5, groups, kq, Z)  # Z (Q_t - Q) + loss(Q_t) = dp0
    assert Z * Qt + law["line_loss"](Qt, groups, kq)[0] == pytest.approx(5e5, rel=1e-9)


def test_effective_bulk_modulus_is_merritts_mixture(law):
    beta, alpha = 1.8e9, 1e-3
    c = alpha * P_ATM
    for p in (-5e4, 0.0, 1e6, 2e7):
        P = p + P_ATM
        be, dbe = law["effective_bulk_modulus"](p, beta, alpha)
        assert be == pytest.approx(beta * P * (P + c) / (P * P + c * beta), rel=1e-3)
        h = 1.0
        assert dbe == pytest.approx(
            fd(lambda x: law["effective_bulk_modulus"](x, beta, alpha)[0], p, h), rel=1e-5
        )
    assert law["effective_bulk_modulus"](3e7, beta, alpha)[0] == pytest.approx(beta, rel=3e-4)
    assert law["effective_bulk_modulus"](-2e5, beta, alpha)[0] > 0.0  # regularised
    assert law["effective_bulk_modulus"](1e6, beta, 0.0) == (beta, 0.0)


def test_drag_is_haider_levenspiel(law):
    for Re in (0.1, 10.0, 1e3, 1e5, 2e5):
        assert law["Haider_Levenspiel"](Re) == pytest.approx(fl_Haider_Levenspiel(Re), rel=1e-12)
    rho, mu, A, L = 1200.0, 0.03, 0.045, 0.3
    for v in (-0.3, 1e-4, 0.2, 2.0):
        Re = rho * abs(v) * L / mu
        force, dF = law["drag_force"](v, rho, mu, A, L)
        assert force == pytest.approx(
            0.5 * rho * fl_Haider_Levenspiel(Re) * A * v * abs(v), rel=1e-10
        )
        h = abs(v) * 1e-6
        assert dF == pytest.approx(
            fd(lambda x: law["drag_force"](x, rho, mu, A, L)[0], v, h), rel=1e-5
        )
    assert law["drag_force"](0.0, rho, mu, A, L) == (0.0, 12.0 * mu * A / L)  # Stokes-like
    assert law["drag_force"](0.3, rho, mu, 0.0, L) == (0.0, 0.0)
    assert pytest.approx(1.0 + scalar.HL_B, rel=1e-15) == scalar.HL_B1


def test_seal_friction_coulomb_stribeck_lugre(law):
    Fc, Fs, vs, sig2, ve = 5e3, 8e3, 0.01, 2e3, 1e-4
    # Coulomb: F_c sign(v) + sigma_2 v away from v = 0; slope F_c / v_eps + sigma_2 at 0
    assert law["coulomb_friction"](0.1, Fc, sig2, ve)[0] == pytest.approx(Fc + sig2 * 0.1)
    assert law["coulomb_friction"](-0.1, Fc, sig2, ve)[0] == pytest.approx(-Fc - sig2 * 0.1)
    assert law["coulomb_friction"](0.0, Fc, sig2, ve) == (0.0, Fc / ve + sig2)
    # Stribeck: the static force near rest, the Coulomb force well above v_s
    g = Fc + (Fs - Fc) * math.exp(-((1e-3 / vs) ** 2))  # tanh(10) = 1 to 1e-8
    assert law["stribeck_friction"](1e-3, Fc, Fs, vs, sig2, ve)[0] == pytest.approx(
        g + sig2 * 1e-3, rel=1e-8
    )
    assert law["stribeck_friction"](0.1, Fc, Fs, vs, sig2, ve)[0] == pytest.approx(Fc + sig2 * 0.1)
    for v in (-3e-3, 5e-5, 0.02):
        assert law["stribeck_friction"](v, Fc, Fs, vs, sig2, ve)[1] == pytest.approx(
            fd(lambda x: law["stribeck_friction"](x, Fc, Fs, vs, sig2, ve)[0], v, 1e-9), rel=1e-5
        )
    # LuGre at its steady deflection z = v g / (sigma_0 |v|): dz/dt = 0, F = g sign + s2 v
    sig0, sig1, k = 1e8, 1e4, 1e-4
    v = 0.05
    av = math.sqrt(v * v + k * k) - k
    g = Fc + (Fs - Fc) * math.exp(-((v / vs) ** 2))
    z = v * g / (sig0 * av)
    force, _, dFz, zdot, dzv, dzz = law["lugre_friction"](v, z, Fc, Fs, vs, sig0, sig1, sig2, k)
    assert zdot == pytest.approx(0.0, abs=1e-12)
    assert force == pytest.approx(g * v / av + sig2 * v, rel=1e-9)
    assert dFz == pytest.approx(sig0 + sig1 * dzz) and dzz == pytest.approx(-sig0 * av / g)
    zd = lambda x: law["lugre_friction"](x, z, Fc, Fs, vs, sig0, sig1, sig2, k)[3]  # noqa: E731
    assert dzv == pytest.approx(fd(zd, v, 1e-7), rel=1e-5)
    assert law["lugre_friction"](v, z, 0.0, 0.0, vs, sig0, sig1, sig2, k)[:2] == (sig2 * v, sig2)


def test_end_stops_quadratic_onset_then_linear(law):
    k, c, delta = 1e9, 1e5, 1e-5
    stop = law["stop_force"]
    assert stop(0.0, k, c, delta, 1.0) == (0.0, 0.0, 0.0)
    F, dd, dv = stop(0.5 * delta, k, c, delta, 0.0)  # q = d^2 / (2 delta), w = 1/2
    assert (F, dd, dv) == pytest.approx((k * delta / 8.0, k * 0.5, c * 0.5), rel=1e-12)
    F, dd, dv = stop(2.0 * delta, k, c, delta, 0.1)  # q = d - delta/2, w = 1
    assert (F, dd, dv) == pytest.approx((k * 1.5 * delta + c * 0.1, k, c), rel=1e-12)
    lo, hi = stop(delta * (1 - 1e-9), k, c, delta, 0.0), stop(delta * (1 + 1e-9), k, c, delta, 0.0)
    assert lo[0] == pytest.approx(hi[0], rel=1e-8) and lo[1] == pytest.approx(hi[1], rel=1e-8)
    S = 0.5
    ends = law["end_stops"]
    assert ends(0.25, 0.3, S, k, c, delta) == (0.0, 0.0, 0.0)  # free between the stops
    assert ends(S + 2 * delta, 0.1, S, k, c, delta) == pytest.approx(
        stop(2 * delta, k, c, delta, 0.1), rel=1e-9
    )
    F, dx, dv = ends(-2 * delta, -0.1, S, k, c, delta)  # the open stop pushes toward closing
    assert (F, dx, dv) == pytest.approx((-(k * 1.5 * delta + c * 0.1), k, c), rel=1e-12)


def test_shear_profile(law):
    xc, peak, rise, sever = 0.3, 2e6, 0.01, 0.05
    sh = law["shear_force"]
    assert sh(xc, xc, peak, rise, sever) == (0.0, 0.0)
    assert sh(xc + rise, xc, peak, rise, sever)[0] == peak
    assert sh(xc + 0.5 * rise, xc, peak, rise, sever) == pytest.approx(
        (0.5 * peak, 1.5 * peak / rise)
    )
    mid = xc + rise + 0.5 * (sever - rise)
    assert sh(mid, xc, peak, rise, sever) == pytest.approx(
        (0.5 * peak, -1.5 * peak / (sever - rise))
    )
    assert sh(xc + 1.01 * sever, xc, peak, rise, sever) == (0.0, 0.0)
    ahead = law["shear_max_ahead"]
    assert ahead(xc - 0.1, xc, peak, rise, sever) == peak  # the peak is still to come
    assert ahead(mid, xc, peak, rise, sever) == pytest.approx(0.5 * peak)
    assert ahead(xc + 1.01 * sever, xc, peak, rise, sever) == 0.0


def _ideal(V1=0.1, V0=0.2, p1=3.5e7, n=1.0, dvx=0.002):
    return (V1, V0, p1, n, dvx, P_ATM, False, 0.0, 1.0, 0) + (np.zeros(1),) * 4


def test_bank_pressure_boyle_and_exhaustion(law):
    bank = law["bank_pressure"]
    V1, V0, p1, _, dvx, *_ = _ideal()
    for Vd in (0.0, 0.03, 0.09):
        p, dp = bank(Vd, *_ideal())
        assert p == pytest.approx(p1 * V1 / (V1 + Vd) - P_ATM, rel=1e-14)  # Boyle, gauge
        assert dp == pytest.approx(-p1 * V1 / (V1 + Vd) ** 2, rel=1e-14)
    p, _ = bank(0.05, *_ideal(n=1.4))
    assert p == pytest.approx(p1 * (V1 / 0.15) ** 1.4 - P_ATM, rel=1e-14)
    # emptied (gas at V0): the pressure falls to zero gauge over dvx, C1
    p_v0 = p1 * V1 / V0 - P_ATM
    assert bank(V0 - V1, *_ideal())[0] == pytest.approx(p_v0, rel=1e-14)
    assert bank(V0 - V1 + 0.5 * dvx, *_ideal())[0] == pytest.approx(
        0.5 * p1 * V1 / (V0 + 0.5 * dvx) - 0.5 * P_ATM, rel=1e-12
    )
    assert bank(V0 - V1 + dvx, *_ideal()) == (0.0, 0.0)
    # a back-flow beyond 95 % of the gas volume is floored (the log stays finite)
    assert bank(-V1, *_ideal()) == bank(-0.99 * V1, *_ideal())


def test_bank_fit_reproduces_a_polytropic_law_exactly(law):
    # ln p linear in ln V (a polytropic law): a PCHIP fit of it is that line exactly
    from scipy.interpolate import PchipInterpolator

    V1, p1, n = 0.1, 3.5e7, 1.3
    u = np.linspace(math.log(0.05), math.log(0.21), 40)
    pp = PchipInterpolator(u, math.log(p1) + n * (math.log(V1) - u), extrapolate=True)
    c = pp.c
    fit = (True, float(u[0]), float(u[1] - u[0]), len(u) - 1, c[0], c[1], c[2], c[3])
    gas = law["bank_gas_pressure_abs"]
    for V in (0.06, 0.1, 0.1777, 0.3):  # inside the grid, and beyond it (extrapolated)
        p, dp = gas(V, V1, p1, n, *fit)
        assert p == pytest.approx(p1 * (V1 / V) ** n, rel=1e-12)
        assert dp == pytest.approx(-n * p / V, rel=1e-10)
    with pytest.raises(ValueError, match="cannot convert float NaN to integer"):
        gas(math.nan, V1, p1, n, *fit)  # as Python's int() raises, compiled too
    hot = (True, float(u[0]), float(u[1] - u[0]), len(u) - 1, c[0], c[1], c[2], c[3] + 800.0)
    with pytest.raises(OverflowError, match="math range error"):
        gas(0.1, V1, p1, n, *hot)  # exp overflows: math.exp's error, compiled too


def test_regulator_outlet_is_a_smooth_minimum(law):
    reg = law["regulator_outlet"]
    eps = 1e5
    p, dp, dq = reg(2e7, 3.5e7, -1e8, 1e6, eps, 0.01, 0.0)  # the bank well above: the set point
    assert p == pytest.approx(2e7, rel=1e-4) and abs(dp) < 1e-4 * 1e8 and dq == 0.0
    p, dp, dq = reg(2e7, 1.2e7, -1e8, 1e6, eps, 0.01, 0.0)  # the bank below: bank less the drop
    assert p == pytest.approx(1.1e7, rel=1e-4) and dp == pytest.approx(-1e8, rel=1e-4)
    a_eq_b = reg(2e7, 2.1e7, 1.0, 1e6, eps, 0.0, 0.0)
    assert a_eq_b == pytest.approx((2e7 - 0.5 * eps, 0.5, 0.0))  # a == b
    # the orifice loss k q|q| (tests/test_regulator_cv.py holds it to ISA-75.01.01)
    k, q = 2e10, 0.01
    p, dp, dq = reg(2e7, 1.2e7, -1e8, 1e6, eps, q, k)  # the bank below: less the orifice
    assert p == pytest.approx(1.1e7 - k * q * q, rel=1e-4)
    assert dq == pytest.approx(-2.0 * k * q, rel=1e-4)
    assert reg(2e7, 1.2e7, -1e8, 1e6, eps, -q, k)[0] == pytest.approx(1.1e7 + k * q * q, rel=1e-4)


def test_source_line_flow_solves_the_line_with_the_outlet_at_its_flow(law):
    """The regulator passes the line's flow: Z (Q_t - Q) + loss(Q_t) = p_src(Q_t) - p_down,
    p_src the regulator_outlet at Q_t; steady (Q_t = Q) where Q makes both sides equal."""
    rho, mu = 854.0, 0.025
    groups = np.array([_group(30.0, 0.0254, 4.6e-5, rho, mu)])
    kq, Z, k = 1e9, 2e8, 1.6e11
    reg = (1.0e7, 1.9e7, -1e8, 0.0, 1e5)
    flow, out = law["source_line_flow"], law["regulator_outlet"]
    q = 7e-3
    p_down = out(*reg, q, k)[0] - law["line_loss"](q, groups, kq)[0]  # steady at q
    Qt, slope, p, dpv = flow(q, p_down, groups, kq, Z, *reg, k)
    assert Qt == pytest.approx(q, rel=1e-9)
    assert p == out(*reg, Qt, k)[0] and dpv == out(*reg, Qt, k)[1]  # the outlet at Q_t
    # the slope: loss' less the outlet's slope in the flow (both at the root)
    assert slope == pytest.approx(
        law["line_loss"](Qt, groups, kq)[1] - out(*reg, Qt, k)[2], rel=1e-6
    )
    for Q in (-5e-3, 0.0, 3e-3, 2e-2):  # off steady: the balance holds at the root
        Qt, _, p, _ = flow(Q, p_down, groups, kq, Z, *reg, k)
        resid = Z * (Qt - Q) + law["line_loss"](Qt, groups, kq)[0] - (p - p_down)
        assert abs(resid) <= 1e-7 * (abs(p) + abs(p_down))
    # no orifice (k = 0): line_flow at the outlet's pressure, the same flow
    Qt0 = flow(3e-3, p_down, groups, kq, Z, *reg, 0.0)[0]
    p0 = out(*reg, 0.0, 0.0)[0]
    assert Qt0 == pytest.approx(law["line_flow"](3e-3, p0 - p_down, groups, kq, Z)[0], rel=1e-9)


def test_the_end_of_step_criteria(law):
    """The solver's event margins from their definitions (docs/model.md section 4): the
    sign is the criterion, and each margin is the smallest of its parts (Python's min,
    which returns the first of equal values)."""
    sealed = law["margin_sealed"]
    # at the stop, the chamber and the supply's static pressure above the seal: sealed
    assert sealed(0.5, 0.5, 2.1e7, 2.2e7, 2.0e7) == 0.0  # the stop itself: min(0, 1e6, 2e6)
    assert sealed(0.5001, 0.5, 2.1e7, 2.2e7, 2.0e7) == pytest.approx(1e-4)
    # a surge above the seal pressure that the supply cannot hold is no seal
    assert sealed(0.5001, 0.5, 2.5e7, 1.9e7, 2.0e7) == -1e6
    assert sealed(0.4, 0.5, 2.5e7, 2.2e7, 2.0e7) == pytest.approx(-0.1)  # not closed
    settled = law["margin_settled"]
    assert settled(0.4, 0.5, 0.0, 1e-4, 2e7, 2e7, 1e-3) == -1.0  # not closed: never
    # flows at half the stall flow, pressure 10 % of the tolerance off: min(0.5, 0.9)
    assert settled(0.5, 0.5, 5e-5, 1e-4, 2e7 * (1 + 1e-4), 2e7, 1e-3) == pytest.approx(0.5)
    # a small static pressure is measured against 1 bar: 50 Pa of 1e-3 x 1e5 Pa
    assert settled(0.5, 0.5, 0.0, 1e-4, 1050.0, 1000.0, 1e-3) == pytest.approx(0.5)
    speed, force = law["margin_stall_speed"], law["margin_stall_force"]
    assert speed(0.1, 0.5, 0.2, True, 0.5, 0.0, 0.0, 1e-3) == -1.0  # valve not open yet
    assert speed(1.0, 0.5, 0.5, True, 0.5, 0.0, 0.0, 1e-3) == -1.0  # at its closed stop
    assert speed(1.0, 0.5, 0.0, False, 0.5, 0.0, 0.0, 1e-3) == -1.0  # opened
    assert speed(1.0, 0.5, 0.2, True, 0.5, 0.0, 2.5e-4, 1e-3) == pytest.approx(0.75)
    assert speed(1.0, 0.5, 0.2, False, 0.5, 0.0, -2e-3, 1e-3) == pytest.approx(-1.0)
    # at rest, drive 80 kN short of a 100 kN need: (100 - 20) / 100 = 0.8 > 0.75
    assert force(0.75, 1e5, 2e4) == pytest.approx(0.75)
    assert force(0.9, 1e5, 2e4) == pytest.approx(0.8)
    assert force(0.9, 1e5, 2e5) == pytest.approx(-1.0)  # the drive wins: not stalled
    assert force(0.9, 0.5, 1.0) == pytest.approx(-0.5)  # a need under 1 N: over 1 N


def test_the_chambers_partials_are_the_derivatives_of_dp_dt(law):
    """dp/dt = beta(p) / V(x) q(v) with V = V0 + N A x (close chamber) and V0 - N A x
    (open): the terms added to J are its partial derivatives, checked here against
    central differences of that expression (beta(p) = b0 + b1 p, q = Qin -/+ N A v)."""
    b0, b1, V0c, V0o, NAc, NAo, Qc, Qo = 1.4e9, 11.0, 0.02, 0.03, 0.07, 0.06, 2e-3, -1e-3
    x, v, pC, pO = 0.1, 0.3, 1e7, 2e5

    def dpdt(x, v, pC, pO):
        qC, qO = Qc - NAc * v, Qo + NAo * v
        return (b0 + b1 * pC) / (V0c + NAc * x) * qC, (b0 + b1 * pO) / (V0o - NAo * x) * qO

    J = np.zeros((4, 4))
    VC, VO = V0c + NAc * x, V0o - NAo * x
    law["add_chamber_partials"](
        J, b0 + b1 * pC, b1, VC, NAc, Qc - NAc * v, b0 + b1 * pO, b1, VO, NAo, Qo + NAo * v
    )
    args = [x, v, pC, pO]
    for col, h in ((0, 1e-6), (1, 1e-6), (2, 1.0), (3, 1.0)):
        up, dn = list(args), list(args)
        up[col] += h
        dn[col] -= h
        for row, k in ((2, 0), (3, 1)):
            fd_value = (dpdt(*up)[k] - dpdt(*dn)[k]) / (2 * h)
            assert J[row, col] == pytest.approx(fd_value, rel=1e-6, abs=1e-3), (row, col)
    assert J[0].tolist() == [0.0] * 4 and J[1].tolist() == [0.0] * 4  # rows 2, 3 only


# ------------------------------------------------------------- the evaluators agree


def _bits(value) -> bytes:
    return np.asarray(value, dtype=float).tobytes()


def _sweeps():
    """Arguments spanning each law's branches (the values themselves are not checked here)."""
    rng = np.random.default_rng(22)
    groups = np.array([_group(20.0, 0.0254, 4.6e-5, 854.0, 0.025), _group(5, 0.05, 0, 854, 0.025)])
    u = np.linspace(math.log(0.05), math.log(0.21), 12)
    c = np.array([rng.normal(size=11) * 1e-3 for _ in range(3)] + [17.0 - 1.2 * u[:-1]])
    fit = (True, float(u[0]), float(u[1] - u[0]), 11, c[0], c[1], c[2], c[3])
    for x in rng.uniform(-0.5, 1.5, 40):
        yield "smoothstep", (x,)
    for Re in np.geomspace(1e3, 1e8, 30):
        for eD in (0.0, 1e-4, 0.03):
            yield "colebrook_explicit", (max(Re, 4e3), eD)
            yield "colebrook_y", (eD / 3.7, 2.51 / max(Re, 4e3), max(Re, 4e3))
            yield "friction_factor_Re", (Re, eD)
    for q in np.concatenate([-np.geomspace(1e-6, 2e-2, 15), np.geomspace(1e-6, 2e-2, 15)]):
        yield "line_loss", (q, groups, 1e9)
        yield "line_flow", (q, 3e5 * math.copysign(1.0, q), groups, 1e9, 2e8)
    for p in np.linspace(-2e5, 5e7, 30):
        for air in (0.0, 1e-3, 0.05):
            yield "effective_bulk_modulus", (p, 1.5e9, air)
    for v in np.linspace(-2.0, 2.0, 41):
        yield "Haider_Levenspiel", (1e5 * abs(v) + 0.01,)
        yield "drag_force", (v, 1200.0, 0.03, 0.05, 0.3)
        yield "sign_smoothing", (v * 1e-3, 1e-4)
        yield "stribeck_curve", (v * 1e-2, 5e3, 8e3, 0.01)
        yield "stop_force", (v * 1e-5, 1e9, 1e5, 1e-5, v)
        yield "coulomb_friction", (v * 1e-3, 5e3, 2e3, 1e-4)
        yield "stribeck_friction", (v * 1e-2, 5e3, 8e3, 0.01, 2e3, 1e-4)
        yield "lugre_friction", (v * 1e-2, 1e-5 * v, 5e3, 8e3, 0.01, 1e8, 1e4, 2e3, 1e-4)
        yield "end_stops", (0.5 + v * 1e-5, v, 0.5, 1e9, 1e5, 1e-5)
        yield "end_stops", (v * 1e-5, v, 0.5, 1e9, 1e5, 1e-5)
        yield "shear_force", (0.3 + v * 0.03, 0.3, 2e6, 0.01, 0.05)
        yield "shear_max_ahead", (0.3 + v * 0.03, 0.3, 2e6, 0.01, 0.05)
        yield "regulator_outlet", (2e7, 2e7 + v * 1e6, -1e8, 1e6, 1e5, 0.0, 0.0)
        yield "regulator_outlet", (2e7, 2e7 + v * 1e6, -1e8, 1e6, 1e5, v * 1e-2, 2e10)
        yield "source_line_flow", (
            v * 1e-2, 1.5e7, groups, 1e9, 2e8, 2e7, 2e7 + v * 1e6, -1e8, 1e6, 1e5, 2e10,
        )  # fmt: skip
        yield "margin_sealed", (0.5 + v * 1e-3, 0.5, 2e7 + v * 1e6, 2e7 - v * 5e5, 2e7)
        yield "margin_settled", (0.5 + v * 1e-3, 0.5, abs(v) * 1e-4, 1e-4, 2e7 + v * 1e4, 2e7, 1e-3)
        yield "margin_stall_speed", (v, 0.5, 0.25 + v * 0.2, v > 0, 0.5, 0.0, v * 1e-3, 1e-3)
        yield "margin_stall_force", (abs(v) / 2, 1e5 * (1 + v), 1e5 * (1 - v))
        yield "add_chamber_partials", (
            np.full((4, 4), 0.5), 1.5e9 + v * 1e8, 1.0 + v, 0.03 + 0.01 * v, 0.07, v * 1e-3,
            1.4e9, 0.5 - v, 0.03, 0.06, -v * 2e-3,
        )  # fmt: skip
    for Vd in np.linspace(-0.11, 0.13, 40):
        yield "bank_pressure", (Vd, *_ideal(n=1.4))
        yield "bank_pressure", (Vd, 0.1, 0.2, 3.5e7, 1.0, 0.002, P_ATM, *fit)
        yield "bank_gas_pressure_abs", (0.12 + Vd, 0.1, 3.5e7, 1.4, *_ideal()[6:])


def test_every_law_has_a_sweep():
    assert {name for name, _ in _sweeps()} == set(scalar.LAWS)


def test_compiled_laws_give_the_python_bits(compiled_laws):
    n = 0
    for name, args in _sweeps():
        if name == "add_chamber_partials":  # it adds into its first argument: compare that
            J_ref, J_got = args[0].copy(), args[0].copy()
            scalar.LAWS[name](J_ref, *args[1:])
            compiled_laws[name](J_got, *args[1:])
            assert J_ref.tobytes() == J_got.tobytes(), (name, args)
            n += 1
            continue
        ref = scalar.LAWS[name](*args)
        got = compiled_laws[name](*args)
        assert _bits(got) == _bits(ref), (name, args, got, ref)
        n += 1
    assert n > 1000


def test_the_end_of_step_criteria_each_part_decides(law):
    """Each part of a margin decides alone when it is the one short (min of the parts),
    and the boundaries are as docs/model.md section 4 words them."""
    sealed = law["margin_sealed"]
    # closed and the supply holds, but the chamber 1 MPa short of the seal: min(1e-4, -1e6, 2e6)
    assert sealed(0.5001, 0.5, 1.9e7, 2.2e7, 2.0e7) == -1e6
    settled = law["margin_settled"]
    # the chamber 2e-3 *below* its static pressure is twice the tolerance off, as above:
    # 1 - 2 = -1 (the distance is |p - p_static|)
    assert settled(0.5, 0.5, 0.0, 1e-4, 2e7 * (1 - 2e-3), 2e7, 1e-3) == pytest.approx(-1.0)
    assert settled(0.5, 0.5, 0.0, 1e-4, 2e7 * (1 + 2e-3), 2e7, 1e-3) == pytest.approx(-1.0)
    speed = law["margin_stall_speed"]
    # at t_open the valve is open (the margin is -1 only *before* it): 1 - 2.5e-4 / 1e-3
    assert speed(0.5, 0.5, 0.2, True, 0.5, 0.0, 2.5e-4, 1e-3) == pytest.approx(0.75)


def test_the_chambers_partials_take_each_chambers_own_modulus_slope(law):
    """As test_the_chambers_partials_are_the_derivatives_of_dp_dt, with a different
    beta(p) slope in each chamber (their air and pressures differ): d(dp/dt)/dp of a
    chamber is its own dbeta/dp q / V (the derivative of beta(p) / V q in p)."""
    b0, b1c, b1o, VC, VO, NAc, NAo, qC, qO = 1.4e9, 11.0, 3.0, 0.027, 0.024, 0.07, 0.06, 2e-3, -1e-3
    pC, pO = 1e7, 2e5
    J = np.zeros((4, 4))
    law["add_chamber_partials"](
        J, b0 + b1c * pC, b1c, VC, NAc, qC, b0 + b1o * pO, b1o, VO, NAo, qO
    )  # fmt: skip
    # d/dp [(b0 + b1 p) / V q] = b1 q / V, each chamber with its own b1
    assert J[2, 2] == pytest.approx(b1c * qC / VC, rel=1e-12)
    assert J[3, 3] == pytest.approx(b1o * qO / VO, rel=1e-12)
