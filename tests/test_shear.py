"""Shear force methods, with hand calculations for 5-1/2 in 21.9 ppf S-135 drill pipe.

Tube data from the thesis appendix 9.1: OD 5.500 in, ID 4.778 in, cross-section
5.828 in^2, tensile yield of the tube 786,800 lbf; S-135 minimum yield 135 ksi.
"""

from __future__ import annotations

import math

import pytest

from bopreport.constants import INCH, LBF, PSI
from bopreport.hydraulics.shear import (
    ShearProfile,
    oem_dimensional_pressure,
    oem_dimensional_psi,
    oem_nominal_weight_pressure,
    oem_nominal_weight_psi,
    shear_force_distortion_energy,
    shear_force_tau_a,
)
from bopreport.hydraulics.shear_methods import peak_shear_force
from bopreport.parameters import DrillPipe

OD, ID = 5.5, 4.778  # [in]
W = 21.9  # [lb/ft]
YIELD = 135_000.0  # [psi]
LB_FT = 0.45359237 / 0.3048


def pipe(**kw) -> DrillPipe:
    base = dict(
        present=True,
        outer_diameter=OD * INCH,
        inner_diameter=ID * INCH,
        nominal_weight=W * LB_FT,
        grade="S-135",
        yield_strength=YIELD * PSI,
    )
    base.update(kw)
    return DrillPipe(**base)


def test_cross_section_and_tensile_yield_match_the_data_sheet():
    # pi/4 (5.5^2 - 4.778^2) = pi/4 * 7.420716 = 5.8283 in^2 (sheet: 5.828)
    area_in2 = math.pi / 4 * (OD**2 - ID**2)
    assert area_in2 == pytest.approx(5.828, abs=5e-4)
    assert pipe().area == pytest.approx(area_in2 * INCH**2, rel=1e-12)
    # 135,000 psi * 5.8283 in^2 = 786,800 lbf: the sheet's tensile yield of the tube
    # (thesis table 4-6 prints 91,280 lbf-ft there, the torsional yield).
    assert YIELD * area_in2 == pytest.approx(786_800, rel=1e-3)


def test_distortion_energy_hand_calculation():
    # F = sigma_y A / sqrt(3) = 786,800 lbf / 1.73205 = 454,260 lbf = 2.0206 MN
    F = shear_force_distortion_energy(pipe().area, YIELD * PSI)
    assert pytest.approx(786_800 / math.sqrt(3), rel=1e-3) == F / LBF
    assert pytest.approx(2.0206e6, rel=1e-3) == F
    assert peak_shear_force(pipe(), 0.07) == pytest.approx(F, rel=1e-12)


def test_distortion_energy_uses_tensile_strength_when_given():
    # S-135 minimum tensile 145 ksi: 145,000 * 5.8283 / sqrt(3) = 487,930 lbf
    p = pipe(tensile_strength=145_000.0 * PSI)
    expected = 145_000.0 * (math.pi / 4 * (OD**2 - ID**2)) / math.sqrt(3)
    assert peak_shear_force(p, 0.07) / LBF == pytest.approx(expected, rel=1e-9)
    assert expected == pytest.approx(487_930, rel=1e-4)


def test_tau_a_hand_calculation():
    # tau = 0.6 sigma_y: 0.6 * 786,800 lbf = 472,080 lbf (sheet area, so 0.1 %)
    F = shear_force_tau_a(pipe().area, YIELD * PSI, 0.6)
    assert pytest.approx(0.6 * 786_800, rel=1e-3) == F / LBF
    p = pipe(shear_method="tau_a", shear_strength_factor=0.6)
    assert peak_shear_force(p, 0.07) == pytest.approx(F, rel=1e-12)


# OEM constants for the test only (not from a bulletin): C1 = 7.0, C2 = 1.0, C3 = 0.01.
C1, C2, C3 = 7.0, 1.0, 0.01


def test_oem_nominal_weight_hand_calculation():
    # P = (C3 w sigma_y + C2 p_w) / C1 = (0.01 * 21.9 * 135,000 + 1.0 * 2000) / 7
    #   = (29,565 + 2,000) / 7 = 4,509.29 psi; without p_w: 29,565 / 7 = 4,223.57 psi
    assert oem_nominal_weight_psi(W, YIELD, 2000.0, C1, C2, C3) == pytest.approx(
        4509.2857, rel=1e-7
    )
    assert oem_nominal_weight_psi(W, YIELD, 0.0, C1, C2, C3) == pytest.approx(4223.5714, rel=1e-7)
    # SI in and out: the same pressure
    p_si = oem_nominal_weight_pressure(W * LB_FT, YIELD * PSI, 2000.0 * PSI, C1, C2, C3)
    assert p_si / PSI == pytest.approx(4509.2857, rel=1e-7)


def test_oem_dimensional_hand_calculation():
    # 2.92 (5.5^2 - 4.778^2) = 2.92 * 7.420716 = 21.668491 (about the 21.9 lb/ft)
    # P = (0.01 * 135,000 * 21.668491 + 2000) / 7 = (29,252.46 + 2000) / 7 = 4,464.64 psi
    assert oem_dimensional_psi(OD, ID, YIELD, 2000.0, C1, C2, C3) == pytest.approx(
        4464.637, rel=1e-6
    )
    p_si = oem_dimensional_pressure(OD * INCH, ID * INCH, YIELD * PSI, 2000 * PSI, C1, C2, C3)
    assert p_si / PSI == pytest.approx(4464.637, rel=1e-6)


def test_oem_force_excludes_the_wellbore_term():
    # Force on the ram = (C3 w sigma_y / C1) x A_close: the model applies p_well A_rod
    # itself. A_close = pi/4 (0.3 m)^2 = 0.0706858 m^2 = 109.563 in^2;
    # F = 4,223.5714 psi * 109.563 in^2 = 462,747 lbf, whatever the well pressure.
    A = math.pi / 4 * 0.3**2
    p = pipe(shear_method="oem_nominal_weight", oem_c1=C1, oem_c2=C2, oem_c3=C3)
    F = peak_shear_force(p, A, well_pressure=5000 * PSI)
    assert pytest.approx(4223.5714 * A / INCH**2, rel=1e-7) == F / LBF
    assert pytest.approx(462_747, rel=1e-5) == F / LBF
    p = pipe(shear_method="oem_dimensional", oem_c1=C1, oem_c2=C2, oem_c3=C3)
    assert peak_shear_force(p, A) / LBF == pytest.approx(29_252.4628 / 7 * A / INCH**2, rel=1e-6)


def test_given_force_and_errors():
    assert peak_shear_force(pipe(shear_method="given", shear_force=406e3), 0.07) == 406e3
    with pytest.raises(ValueError):
        peak_shear_force(pipe(shear_method="given"), 0.07)
    with pytest.raises(ValueError):
        peak_shear_force(pipe(shear_method="oem_dimensional"), 0.07)
    with pytest.raises(ValueError):
        peak_shear_force(pipe(shear_method="guess"), 0.07)


def test_profile_shape():
    # contact at x_c; peak at x_c + rise; zero from x_c + sever on; C1 in between.
    prof = ShearProfile(peak=1e6, x_contact=0.4, rise=0.02, sever=0.05)
    assert prof.force(0.4) == (0.0, 0.0)
    assert prof.force(0.42)[0] == pytest.approx(1e6)
    assert prof.force(0.42)[1] == pytest.approx(0.0, abs=1e-3)
    assert prof.force(0.4501) == (0.0, 0.0)
    assert prof.max_ahead(0.3) == 1e6
    assert prof.max_ahead(0.46) == 0.0
    for x in (0.401, 0.41, 0.419, 0.425, 0.44, 0.449):
        h = 1e-7
        fd = (prof.force(x + h)[0] - prof.force(x - h)[0]) / (2 * h)
        assert prof.force(x)[1] == pytest.approx(fd, rel=1e-5, abs=1e-3)
