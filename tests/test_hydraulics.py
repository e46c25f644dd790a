"""Correlations of bopreport.hydraulics against fluids (CalebBell) and hand calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fluids.drag import Haider_Levenspiel as fl_Haider_Levenspiel
from fluids.friction import Colebrook
from fluids.friction import friction_factor as fl_friction_factor
from hypothesis import given, settings
from hypothesis import strategies as st

from bopreport.hydraulics.drag import Haider_Levenspiel, drag_force, drag_reynolds
from bopreport.hydraulics.fittings import minor_loss
from bopreport.hydraulics.friction import (
    colebrook_explicit,
    darcy_pressure_drop,
    friction_factor,
    friction_factor_derivative,
    friction_factor_Re,
)
from bopreport.hydraulics.hydrostatics import hydrostatic_pressure, sea_pressure

ED_VALUES = [0.0, 1e-6, 1e-5, 1e-4, 1e-3, 5e-3, 0.01, 0.02, 0.05]


# --------------------------------------------------------------------------- friction


@pytest.mark.parametrize("Re", [1.0, 10.0, 100.0, 500.0, 1000.0, 1999.0])
def test_laminar_is_64_over_Re_as_fluids(Re):
    # fluids.friction_factor is 64/Re below its transition (Re 2040).
    assert friction_factor(Re) == pytest.approx(fl_friction_factor(Re, 0.0), rel=1e-12)
    assert friction_factor(Re, 0.01) == pytest.approx(64.0 / Re, rel=1e-12)


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")  # inside fluids
@pytest.mark.parametrize("eD", ED_VALUES)
def test_turbulent_matches_fluids_colebrook(eD):
    # Requirement: within 0.5 % of the implicit Colebrook over Re 4e3..1e8, eD 0..0.05.
    # Two Newton steps from Swamee-Jain converge far tighter; check 1e-6.
    for Re in np.logspace(math.log10(4e3), 8, 60):
        assert friction_factor(Re, eD) == pytest.approx(Colebrook(Re, eD), rel=1e-6)


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
@settings(max_examples=200, deadline=None)
@given(
    Re=st.floats(min_value=4e3, max_value=1e8),
    eD=st.floats(min_value=0.0, max_value=0.05),
)
def test_turbulent_matches_colebrook_anywhere(Re, eD):
    assert friction_factor(Re, eD) == pytest.approx(Colebrook(Re, eD), rel=5e-3)


@pytest.mark.parametrize("eD", [0.0, 1e-3, 0.05])
def test_turbulent_near_fluids_default_clamond(eD):
    # fluids' default turbulent method is Clamond (an exact Colebrook solution).
    for Re in (5e3, 1e5, 1e7):
        assert friction_factor(Re, eD) == pytest.approx(fl_friction_factor(Re, eD), rel=1e-6)


@pytest.mark.parametrize("eD", [0.0, 1e-4, 1e-2, 0.05])
def test_colebrook_derivative_against_finite_difference(eD):
    for Re in (4e3, 3e4, 1e6, 5e7):
        _, df = colebrook_explicit(Re, eD)
        h = Re * 1e-6
        fd = (colebrook_explicit(Re + h, eD)[0] - colebrook_explicit(Re - h, eD)[0]) / (2 * h)
        assert df == pytest.approx(fd, rel=1e-5)


@pytest.mark.parametrize("eD", [0.0, 1e-3, 0.05])
def test_blend_is_C1_at_both_ends(eD):
    # Continuity of f and df/dRe at Re = 2000 and 4000: values from either side agree.
    for Re0 in (2000.0, 4000.0):
        lo, hi = Re0 * (1 - 1e-9), Re0 * (1 + 1e-9)
        assert friction_factor(lo, eD) == pytest.approx(friction_factor(hi, eD), rel=1e-7)
        dlo = friction_factor_derivative(lo, eD)
        dhi = friction_factor_derivative(hi, eD)
        assert dlo == pytest.approx(dhi, rel=1e-5, abs=1e-12)


@pytest.mark.parametrize("eD", [0.0, 1e-3, 0.05])
def test_blend_derivative_and_bounds(eD):
    # Across 1000..6000 the analytic derivative matches central differences, and in the
    # band the blend stays between the laminar and the turbulent law.
    for Re in np.linspace(1000.0, 6000.0, 101):
        h = 1e-3
        fd = (friction_factor(Re + h, eD) - friction_factor(Re - h, eD)) / (2 * h)
        assert friction_factor_derivative(Re, eD) == pytest.approx(fd, rel=1e-4, abs=1e-12)
        if 2000.0 < Re < 4000.0:
            lam, turb = 64.0 / Re, Colebrook(Re, eD)
            assert min(lam, turb) - 1e-12 <= friction_factor(Re, eD) <= max(lam, turb) + 1e-12


def test_fRe_is_regular_at_zero_flow():
    # f Re = 64 for Re -> 0: the pipe loss is linear (Hagen-Poiseuille), no 1/Re.
    assert friction_factor_Re(0.0) == (64.0, 0.0)


def test_darcy_drop_laminar_is_hagen_poiseuille():
    # dp = 128 mu L Q / (pi D^4) for laminar flow.
    mu, rho, L, D, Q = 0.9, 900.0, 20.0, 0.01, 1e-4
    Re = rho * Q / (math.pi / 4 * D**2) * D / mu
    assert Re < 2000
    hp = 128 * mu * L * Q / (math.pi * D**4)
    assert darcy_pressure_drop(Q, L, D, rho, mu, 0.0) == pytest.approx(hp, rel=1e-12)
    assert darcy_pressure_drop(-Q, L, D, rho, mu, 0.0) == pytest.approx(-hp, rel=1e-12)


def test_darcy_drop_turbulent_against_fluids():
    # Water in a 20 mm pipe at 3 m/s: Darcy-Weisbach with fluids' Colebrook.
    rho, mu, L, D, eps, v = 1000.0, 1e-3, 10.0, 0.02, 0.05e-3, 3.0
    Q = v * math.pi / 4 * D**2
    f = Colebrook(rho * v * D / mu, eps / D)
    expected = f * L / D * rho * v**2 / 2
    assert darcy_pressure_drop(Q, L, D, rho, mu, eps) == pytest.approx(expected, rel=1e-6)


# --------------------------------------------------------------------------- fittings


def test_minor_loss_sign_follows_flow():
    assert minor_loss(2.0, 0.05, 854.0, -1e-3) == pytest.approx(-minor_loss(2.0, 0.05, 854.0, 1e-3))


# --------------------------------------------------------------------------- drag


@pytest.mark.parametrize("Re", [0.1, 1.0, 10.0, 200.0, 1e3, 1e4, 1e5, 2e5])
def test_haider_levenspiel_against_fluids(Re):
    assert Haider_Levenspiel(Re) == pytest.approx(fl_Haider_Levenspiel(Re), rel=1e-12)


def test_drag_force_is_the_drag_equation():
    # F = 1/2 rho Cd A v|v| with Cd from the fluids correlation at Re = rho |v| L / mu.
    rho, mu, A, L = 1200.0, 0.03, 0.045, 0.3
    for v in (-0.3, -1e-3, 1e-4, 0.05, 0.2, 2.0):
        Re = rho * abs(v) * L / mu
        expected = 0.5 * rho * fl_Haider_Levenspiel(Re) * A * v * abs(v)
        assert drag_force(v, rho, mu, A, L)[0] == pytest.approx(expected, rel=1e-10)


def test_drag_force_smooth_at_rest():
    # Stokes-like limit: F / v -> 12 mu A / L as v -> 0, and F(0) = 0.
    rho, mu, A, L = 1200.0, 0.03, 0.045, 0.3
    c0 = 12 * mu * A / L
    F0, d0 = drag_force(0.0, rho, mu, A, L)
    assert F0 == 0.0
    assert d0 == pytest.approx(c0)
    v = 1e-9
    assert drag_force(v, rho, mu, A, L)[0] / v == pytest.approx(c0, rel=1e-3)
    for v in (-0.2, -1e-5, 1e-5, 0.01, 0.3):
        h = max(abs(v) * 1e-6, 1e-12)
        fd = (drag_force(v + h, rho, mu, A, L)[0] - drag_force(v - h, rho, mu, A, L)[0]) / (2 * h)
        assert drag_force(v, rho, mu, A, L)[1] == pytest.approx(fd, rel=1e-5)


def test_drag_reynolds_is_the_one_inside_drag_force():
    # Re = rho |v| L / mu; drag_force's Cd at that Re (the Haider-Levenspiel form).
    rho, mu, A, L, v = 1200.0, 0.03, 0.045, 0.3, -0.2
    Re = drag_reynolds(v, rho, mu, L)
    assert Re == pytest.approx(2400.0, rel=1e-12)
    expected = 0.5 * rho * Haider_Levenspiel(Re) * A * v * abs(v)
    assert drag_force(v, rho, mu, A, L)[0] == pytest.approx(expected, rel=1e-10)


def test_no_area_no_drag():
    assert drag_force(0.3, 1200.0, 0.03, 0.0, 0.3) == (0.0, 0.0)


# --------------------------------------------------------------------------- hydrostatics


def test_thesis_fifty_metres_is_not_fifty_bar():
    # docs/model.md section 8: 50 m of 854 kg/m^3 oil is 854 * 9.80665 * 50 Pa = 4.19 bar.
    assert hydrostatic_pressure(854.0, 50.0) / 1e5 == pytest.approx(4.1874, rel=1e-4)


def test_sea_pressure_is_the_hydrostatic_column():
    assert sea_pressure(300.0, 1030.0) == hydrostatic_pressure(1030.0, 300.0)


def test_sea_pressure_at_1000_m():
    # 1025 kg/m^3 * 9.80665 m/s^2 * 1000 m = 10.052 MPa
    assert sea_pressure(1000.0) == pytest.approx(10.0518e6, rel=1e-4)


# --------------------------------------------------------------------------- entrained air


def test_entrained_air_bulk_modulus_limits_and_derivative():
    # Mixture of liquid (beta) and isothermal free air alpha V_liq at P_a (Merritt 1967,
    # 2.6): 1/beta_eff = (1/beta + c/P^2) / (1 + c/P), c = alpha P_a, P absolute.
    from bopreport.hydraulics.aeration import (
        P_ATM,
        compliance_integral,
        effective_bulk_modulus,
    )

    beta, alpha = 1.8e9, 1e-3
    c = alpha * P_ATM
    for p in (-9.0e4, -5.0e4, 0.0, 1.0e6, 2.0e7):
        P = p + P_ATM
        expected = 1.0 / ((1.0 / beta + c / P**2) / (1.0 + c / P))
        be, dbe = effective_bulk_modulus(p, beta, alpha)
        # the eps = 1 kPa regularisation shifts P by ~eps^2/(4P): 0.2 % at 11 kPa abs
        assert be == pytest.approx(expected, rel=5e-3)
        h = 1.0
        fd = (
            effective_bulk_modulus(p + h, beta, alpha)[0]
            - effective_bulk_modulus(p - h, beta, alpha)[0]
        ) / (2 * h)
        assert dbe == pytest.approx(fd, rel=1e-5)
        dG = (compliance_integral(p + h, beta, alpha) - compliance_integral(p - h, beta, alpha)) / (
            2 * h
        )
        assert dG * be == pytest.approx(1.0, rel=3e-3)
    # high pressure: the liquid's modulus; near vacuum (P^2 << c beta) the air's
    # compliance dominates, beta_eff -> P (P + c) / c, which vanishes with P
    assert effective_bulk_modulus(3e7, beta, alpha)[0] == pytest.approx(beta, rel=3e-4)
    P = 2e4  # above the 1 kPa regularisation, P^2 = 0.002 c beta
    assert effective_bulk_modulus(P - P_ATM, beta, alpha)[0] == pytest.approx(
        P * (P + c) / c, rel=0.01
    )
    # below zero absolute it stays positive (regularised), and no air means constant beta
    assert effective_bulk_modulus(-2e5, beta, alpha)[0] > 0.0
    assert effective_bulk_modulus(-2e5, beta, 0.0) == (beta, 0.0)
