"""The shipped thesis workbook, scenario 1, as point values against an independent model.

The expected closing and seal times come from a simplified model written here and
integrated with scipy, sharing no code with bopreport.simulation or bopreport.hydraulics:
the circuit of docs/model.md section 2 as plain rigid fluid columns between lumped
compressible nodes (half of each line's volume at each end), with

- Darcy-Weisbach losses, f from fluids' Colebrook above Re 4000, 64/Re below 2000 and a
  straight line in f between; minor losses K rho Q|Q| / (2 A^2), the close SPM valve's
  K divided by s(t)^2 while it opens (smoothstep from s_min = 1e-3 over 0.5 s);
- the liquid's bulk modulus with entrained air, Merritt (1967) section 2.6:
  V_gas / V_liq = alpha P_a / P, 1/beta_eff = (1/beta + alpha P_a / P^2) / (1 + alpha P_a / P);
- the ram held on its open stop until the pressure force exceeds the break-away force
  F_s, then m dv/dt = p_C A_c - p_O A_o - p_well A_rod - F(v) with the Stribeck law
  F(v) = F_c + (F_s - F_c) exp(-(v/v_s)^2) + sigma_2 v (v > 0 throughout);
- closed at x = S (1 - 1e-4); after that the ram is held at S and the close chamber fills
  until it reaches the seal pressure 0.9 p_reg (every line level: the static pressure
  at the chamber is p_reg).

What it leaves out, and so the tolerance of each figure:
- the lines' wave-impedance terms (the chamber-face term and the impedance in parallel
  with each inertance). Issue 10's independent check measured the face term alone at
  0.5 % of the closing time (4.803 s with it, 4.777 s without, 4.809 s as a plain rigid
  column);
- the mud drag on the ram face: Cd 0.5 rho A v^2 with v < 0.15 m/s, A = 0.09 m^2,
  rho = 1200 kg/m^3 is about 1 N for Cd ~ 1, against a drive of ~10 kN: < 1e-3;
- the smoothing of the friction's sign (tanh(v / 1e-4 m/s)), the C1 (instead of linear)
  blend of the friction factor over Re 2000-4000 and the stiff end stop (50 um):
  they act only during the first ~0.1 s and the last 0.1 mm.
Closing time: within 1.5 % (three times the impedance effect). Seal time after closing:
the chamber pressure rises through the line surge that follows the stop, where the
impedance terms act most, so the seal delay (seal time - closing time, ~0.2 s) is asked
within 30 % and the seal time within 2 %.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fluids.friction import Colebrook
from scipy.integrate import solve_ivp

from bopreport.simulation.solver import simulate
from bopreport.workbook.validate import load_parameters
from tests.conftest import THESIS

P_A = 101325.0
TAU = 1.0e-3  # [s] decay of the ram's force-balance residual (see speed())


def _friction_factor(Re: float, eD: float) -> float:
    if Re <= 2000.0:
        return 64.0 / max(Re, 1e-12)
    if Re >= 4000.0:
        return Colebrook(Re, eD)
    w = (Re - 2000.0) / 2000.0
    return (1 - w) * 64.0 / 2000.0 + w * Colebrook(4000.0, eD)


class _Line:
    """Loss and inertance of one line, from the parameters' segments and components."""

    def __init__(self, line, rho, nu, ramped):
        self.segs = [(s.length, s.inner_diameter, s.roughness) for s in line.segments]
        self.volume = sum(math.pi / 4 * D * D * L for L, D, _ in self.segs)
        self.inertance = sum(rho * L / (math.pi / 4 * D * D) for L, D, _ in self.segs)
        self.k_fixed = 0.0
        self.k_spm = 0.0
        for c in line.components:
            k = c.count * c.loss_coefficient * rho / (2 * (math.pi / 4 * c.inner_diameter**2) ** 2)
            if c.role == "spm_valve" and ramped:
                self.k_spm += k
            else:
                self.k_fixed += k
        self.rho, self.nu = rho, nu

    def loss(self, Q: float, ramp: float) -> float:
        dp = (self.k_fixed + self.k_spm * ramp) * Q * abs(Q)
        for L, D, eps in self.segs:
            A = math.pi / 4 * D * D
            Re = abs(Q) / A * D / self.nu
            if Re > 0.0:
                dp += _friction_factor(Re, eps / D) * L / D * self.rho * Q * abs(Q) / (2 * A * A)
        return dp


def independent_thesis(p) -> dict[str, float]:
    fl, cyl, fr, sup = p.fluid, p.cylinder, p.friction, p.supply
    rho, nu, beta, alpha = (
        fl.density,
        fl.kinematic_viscosity,
        fl.bulk_modulus,
        fl.entrained_air_fraction,
    )
    Ac = math.pi / 4 * cyl.piston_diameter**2
    Ar = math.pi / 4 * cyl.rod_diameter**2
    Ao = Ac - Ar
    S = cyl.stroke
    la = _Line(p.circuit.supply, rho, nu, True)
    lb = _Line(p.circuit.close, rho, nu, True)
    lc = _Line(p.circuit.open, rho, nu, False)
    ld = _Line(p.circuit.vent, rho, nu, False)
    VU = (la.volume + lb.volume) / 2
    VD = (lc.volume + ld.volume) / 2
    p_reg, p_well = sup.regulator_pressure, p.well.well_pressure
    Fc, Fs, s2 = fr.coulomb_force, fr.static_force, fr.viscous_coefficient
    c_air = alpha * P_A

    def beta_eff(pg):
        P = max(pg + P_A, 1.0)
        return (1 + c_air / P) / (1 / beta + c_air / P**2)

    def ramp(t):
        u = min(max(t / sup.spm_opening_time, 0.0), 1.0)
        s = sup.spm_min_opening + (1 - sup.spm_min_opening) * u * u * (3 - 2 * u)
        return 1 / (s * s)

    def speed(y, phase):
        """The ram speed, algebraic: the ram's 10 kg would ring on the chamber springs
        at ~2 kHz, undamped without the impedance terms, so the ram is taken massless
        (m dv/dt ~ 2 N against a drive of ~10 kN) and its speed keeps the force balance
        p_C A_c - p_O A_o - p_well A_rod = F_c + sigma_2 v, any residual R decaying as
        dR/dt = -R / TAU (TAU = 1 ms, a stabilised constraint)."""
        if phase != 1:
            return 0.0
        x, pC, pO, Qb, Qc = y[0], y[2], y[3], y[6], y[7]
        kC = beta_eff(pC) / (cyl.dead_volume_close + Ac * x + lb.volume / 2)
        kO = beta_eff(pO) / (cyl.dead_volume_open + Ao * (S - x) + lc.volume / 2)
        drive = pC * Ac - pO * Ao - p_well * Ar - Fc
        num = Ac * kC * Qb + Ao * kO * Qc + drive / TAU
        return num / (Ac * Ac * kC + Ao * Ao * kO + s2 / TAU)

    def rhs(t, y, phase):
        x, pU, pC, pO, pD, Qa, Qb, Qc, Qd = y
        v = speed(y, phase)
        r = ramp(t)
        VC = cyl.dead_volume_close + Ac * x + lb.volume / 2
        VO = cyl.dead_volume_open + Ao * (S - x) + lc.volume / 2
        return [
            v,
            beta_eff(pU) / VU * (Qa - Qb),
            beta_eff(pC) / VC * (Qb - Ac * v),
            beta_eff(pO) / VO * (Ao * v - Qc),
            beta_eff(pD) / VD * (Qc - Qd),
            (p_reg - pU - la.loss(Qa, r)) / la.inertance,
            (pU - pC - lb.loss(Qb, r)) / lb.inertance,
            (pO - pD - lc.loss(Qc, 1.0)) / lc.inertance,
            (pD - 0.0 - ld.loss(Qd, 1.0)) / ld.inertance,
        ]

    def breakaway(t, y, phase):
        return y[2] * Ac - y[3] * Ao - p_well * Ar - Fs

    def closed(t, y, phase):
        return y[0] - S * (1 - 1e-4)

    def sealed(t, y, phase):
        return y[2] - 0.9 * p_reg

    for ev in (breakaway, closed, sealed):
        ev.terminal, ev.direction = True, 1
    # tolerances: 1 um, 1 Pa, 1e-8 m^3/s absolute
    atol = [1e-6] + [1.0] * 4 + [1e-8] * 4
    opts = dict(method="Radau", rtol=1e-6, atol=atol)
    # before the command: chambers and return lines vented, the supply line at p_reg
    y = [0.0, p_reg, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    r0 = solve_ivp(rhs, (0, 5), y, events=breakaway, args=(0,), **opts)
    r1 = solve_ivp(rhs, (r0.t[-1], 30), r0.y[:, -1], events=closed, args=(1,), **opts)
    t_close = float(r1.t_events[0][0])
    r2 = solve_ivp(rhs, (t_close, t_close + 5), r1.y[:, -1], events=sealed, args=(2,), **opts)
    v = [speed(r1.y[:, i], 1) for i in range(r1.y.shape[1])]
    assert min(v) > -1e-6  # the ram never moves back: the friction law's sign holds
    return {
        "closing_time": t_close,
        "seal_time": float(r2.t_events[0][0]),
        # mid-stroke speed: the loss-limited running speed
        "v_mid": float(np.interp(S / 2, r1.y[0], v)),
    }


@pytest.fixture(scope="module")
def both():
    p = load_parameters(THESIS).parameters
    assert all(s.elevation_change == 0.0 for ln in ("supply", "close", "open", "vent")
               for s in getattr(p.circuit, ln).segments)  # fmt: skip
    assert p.supply.mode == "regulated" and p.supply.signal_delay == 0.0
    return simulate(p, "scenario_1"), independent_thesis(p)


def test_closing_time_against_the_independent_model(both):
    r, ind = both
    assert r.closing_time == pytest.approx(ind["closing_time"], rel=0.015)


def test_seal_time_against_the_independent_model(both):
    r, ind = both
    assert r.seal_time == pytest.approx(ind["seal_time"], rel=0.02)
    delay = r.seal_time - r.closing_time
    assert delay == pytest.approx(ind["seal_time"] - ind["closing_time"], rel=0.30)


def test_mid_stroke_speed_against_the_independent_model(both):
    # the loss-limited running speed at x = S / 2, 1.5 % (as the closing time)
    r, ind = both
    x, v = r.series["x"], r.series["v"]
    i = int(np.searchsorted(x, 0.25))
    assert float(v[i]) == pytest.approx(ind["v_mid"], rel=0.015)
