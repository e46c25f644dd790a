"""Compiled right-hand side and Jacobian of the lumped model (numba), for the studies.

:class:`~bopreport.simulation.model.Model` is the reference: scalar :mod:`math` code
that documents each term. This module packs one model's constants into arrays and
evaluates the same equations, in the same order, in machine code (numba, cached on
disk): about 3 us a call instead of 23 us (RHS) and 44 us (Jacobian) in Python.
tests/test_kernel.py holds both to the same derivatives and to the same closing time
within 1e-9.

It covers the default lumped model (one rigid column per line) with Coulomb or
Stribeck friction, entrained air, drag, the shear profile and a regulated or bank-fed
supply. Anything else (LuGre friction, a subclass of Model such as the segmented lines)
gets None from :func:`compiled_functions`, and the solver runs the Python reference.
numba is optional (``pip install 'bopreport[fast]'``): without it, None as well.

The leaf correlations are the hydraulics functions themselves, compiled
(``numba.njit(smoothstep)``...); only the loops that call them are written here again.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from bopreport.constants import P_ATM
from bopreport.hydraulics.aeration import REGULARISATION
from bopreport.hydraulics.friction import _K, LAMINAR_RE, TURBULENT_RE
from bopreport.simulation import _scipy_fast
from bopreport.simulation.model import Model

# Float constants of one model, by position in the packed array F.
(
    RHOG, BETA, AIR, P_VENT, P_SET, REG_DROP, REG_EPS, T_SIGNAL, T_RAMP, S_MIN,
    NAC, NAO, VC0, VO0, VU, VD, ZFC, ZFO, AC, AO, AR, AT, P_WELL, P_AMB, MASS,
    FC, FS, VS, SIG2, V_EPS, DRAG_AREA, MUD_RHO, MUD_MU, DRAG_LENGTH,
    SH_PEAK, SH_X, SH_RISE, SH_SEVER, K_STOP, C_STOP, STOP_DELTA, STROKE,
    B_V1, B_V0, B_P1, B_N, B_DVX, B_ATM, B_U0, B_H,
    # the event margins' constants (solver._Run): the model's, then the solver's
    T_OPEN, X_CLOSED, X_OPENED, X_SEVERED, F_STATIC, DZ_P, DZ_R,
    V_STALL, Q_STALL, P_SEAL, SETTLE_TOL,
    NF,
) = range(62)  # fmt: skip
# Integer constants, by position in Ix.
(
    CLOSING, STRIBECK, HAS_BANK, BANK_REAL, B_NINT, HAS_SHEAR,
    IVS, IVIN, IPU, IPD, IP, IR, N,
    NI,
) = range(14)  # fmt: skip
# Per line position (a, b, c, d): row of L.
L_PRESENT, L_IQ, L_Z, L_ZI, L_KQF, L_KQS, L_DZ, L_NG, NL = range(9)
# The event margins (solver._Run's event functions), by kind.
REACH_CLOSED, REACH_OPENED, STALLED, SEALED, SETTLED, CONTACT, SEVERED = range(7)
# The budget counters of rhs_counted, by position in S.
S_CALLS, S_T_LAST, S_MAX_CALLS, S_SOFT_LIMIT, NS = range(5)


class BudgetExceeded(Exception):
    """rhs_counted: more right-hand sides than S[S_MAX_CALLS]."""


class SoftLimitExceeded(Exception):
    """rhs_counted: more right-hand sides than S[S_SOFT_LIMIT] (solver.FALLBACK_RHS)."""


_compiled: dict[str, Any] = {}


def available() -> bool:
    """numba is installed (the kernel can be compiled)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def cached() -> bool:
    """numba is installed and its disk cache holds every compiled entry point (rhs, jac,
    and the lean solve's rhs_counted, jac_counted, margin, event_step) for this source and
    this CPU, so that the first use loads them (about 0.5 s) instead of
    compiling (15-90 s and 250 MB). Reads numba's cache index without compiling (numba's
    internals, fenced in _scipy_fast); any surprise in them counts as not cached."""
    return _scipy_fast.numba_cached([globals()[name] for name in ENTRY_POINTS])


def supports(model: Model) -> bool:
    """Whether the kernel evaluates this model's equations (else the Python reference)."""
    return type(model) is Model and model.fr_model in ("coulomb", "stribeck")


def compiled_functions(model: Model) -> tuple[Callable, Callable] | None:
    """``(rhs(t, y), jac(t, y))`` compiled for ``model``, or None (numba missing, or a
    model the kernel does not cover): the caller then uses ``model.rhs``/``model.jac``."""
    if not supports(model) or not available():
        return None
    fns = _functions()
    F, Ix, L, G, B = pack(model)
    rhs, jac = fns["rhs"], fns["jac"]
    return (lambda t, y: rhs(t, y, F, Ix, L, G, B)), (lambda t, y: jac(t, y, F, Ix, L, G, B))


def pack(model: Model) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The model's constants as arrays: floats F, integers Ix, lines L (4 x NL),
    friction groups G (4 x groups x 3) and the bank's PCHIP coefficients B (4 x n)."""
    m = model
    F = np.zeros(NF)
    Ix = np.zeros(NI, dtype=np.int64)
    vals = {
        RHOG: m.rhog, BETA: m.beta, AIR: m.air, P_VENT: m.p_vent, P_SET: m.p_set,
        REG_DROP: m.reg_drop, REG_EPS: m.reg_eps, T_SIGNAL: m.t_signal, T_RAMP: m.t_ramp,
        S_MIN: m.s_min, NAC: m.NAc, NAO: m.NAo, VC0: m.VC0, VO0: m.VO0, VU: m.VU, VD: m.VD,
        ZFC: m.ZfC, ZFO: m.ZfO, AC: m.Ac, AO: m.Ao, AR: m.Ar, AT: m.At, P_WELL: m.p_well,
        P_AMB: m.p_amb, MASS: m.m, FC: m.Fc, FS: m.Fs, VS: m.vs, SIG2: m.sig2,
        V_EPS: m.v_eps, DRAG_AREA: m.drag_area, MUD_RHO: m.mud_rho, MUD_MU: m.mud_mu,
        DRAG_LENGTH: m.drag_length, K_STOP: m.k_stop, C_STOP: m.c_stop,
        STOP_DELTA: m.stop_delta, STROKE: m.S,
        T_OPEN: m.t_valve_open, X_CLOSED: m.x_closed, X_OPENED: m.x_opened,
        F_STATIC: m.F_static, DZ_P: m.dz_a + m.lb.dz, DZ_R: m.lc.dz + m.dz_d,
    }  # fmt: skip
    for k, v in vals.items():
        F[k] = v
    if m.shear is not None:
        Ix[HAS_SHEAR] = 1
        sh = m.shear
        F[SH_PEAK], F[SH_X], F[SH_RISE], F[SH_SEVER] = sh.peak, sh.x_contact, sh.rise, sh.sever
        F[X_SEVERED] = sh.x_contact + sh.sever  # as solver._Run's severed event
    B = np.zeros((4, 1))
    if m.bank is not None:
        bk = m.bank
        Ix[HAS_BANK] = 1
        F[B_V1], F[B_V0], F[B_P1], F[B_N] = bk.V1, bk.V0, bk.p1_abs, bk.n
        F[B_DVX], F[B_ATM] = bk._dv_exhaust, bk.bank.atmospheric_pressure
        if bk.real:
            Ix[BANK_REAL], Ix[B_NINT] = 1, bk._nint
            F[B_U0], F[B_H] = bk._u0, bk._h
            B = np.array([bk._c3, bk._c2, bk._c1, bk._c0], dtype=float)
    Ix[CLOSING] = int(m.closing)
    Ix[STRIBECK] = int(m.fr_model == "stribeck")
    Ix[IVS], Ix[IVIN], Ix[IPU], Ix[IPD], Ix[N] = m.iVs, m.iVin, m.ipU, m.ipD, m.n
    Ix[IP], Ix[IR] = (2, 3) if m.closing else (3, 2)
    lines = (m.la, m.lb, m.lc, m.ld)
    iqs = (m.iQa, m.iQb, m.iQc, m.iQd)
    ng = max(len(ln.groups) for ln in m.lines)
    L = np.zeros((4, NL))
    G = np.zeros((4, ng, 3))
    for k, (ln, iq) in enumerate(zip(lines, iqs, strict=True)):
        L[k, L_IQ] = iq
        if ln is None:
            continue
        L[k, L_PRESENT] = 1.0
        L[k, L_Z], L[k, L_ZI], L[k, L_DZ] = ln.Z, ln.ZI, ln.dz
        L[k, L_KQF], L[k, L_KQS], L[k, L_NG] = ln.kq_fixed, ln.kq_spm, len(ln.groups)
        for j, grp in enumerate(ln.groups):
            G[k, j] = grp
    return F, Ix, L, G, B


# ---------------------------------------------------------------------------------------
# The kernel: plain Python until _functions() compiles it (each name below is replaced by
# its numba dispatcher, callees first, so that the compiled functions call each other).
# The leaf correlations are copies of the hydraulics functions named in each docstring
# (numba's disk cache is invalidated by this file only: a compiled function imported
# from another module would go stale when that module changes); tests/test_kernel.py
# holds each equal to its original.


def smoothstep(t):
    """hydraulics.friction.smoothstep"""
    if t <= 0.0:
        return 0.0, 0.0
    if t >= 1.0:
        return 1.0, 0.0
    return t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t)


def colebrook(Re, eD):
    """hydraulics.friction.colebrook_explicit"""
    a = eD / 3.7
    b = 2.51 / Re
    y = -2.0 * math.log10(a + 5.74 * Re**-0.9)
    for _ in range(2):
        u = a + b * y
        Fv = y + 2.0 * math.log10(u)
        Fy = 1.0 + _K * b / u
        y -= Fv / Fy
    u = a + b * y
    Fy = 1.0 + _K * b / u
    FRe = -_K * b * y / (Re * u)
    dy = -FRe / Fy
    f = 1.0 / (y * y)
    return f, -2.0 * f / y * dy


def bulk(p_gauge, beta, air_fraction):
    """hydraulics.aeration.effective_bulk_modulus"""
    if air_fraction <= 0.0:
        return beta, 0.0
    P = p_gauge + P_ATM
    r = math.sqrt(P * P + REGULARISATION * REGULARISATION)
    Pt = 0.5 * (P + r)
    dPt = 0.5 * (1.0 + P / r)
    c = air_fraction * P_ATM
    num = Pt * (Pt + c)
    den = Pt * Pt + c * beta
    be = beta * num / den
    dbe = beta * ((2.0 * Pt + c) * den - num * 2.0 * Pt) / (den * den) * dPt
    return be, dbe


def drag_force(v, density, viscosity, area, length):
    """hydraulics.drag.drag_force"""
    if area <= 0.0:
        return 0.0, 0.0
    av = abs(v)
    c_lin = 12.0 * viscosity * area / length
    if av == 0.0:
        return 0.0, c_lin
    kRe = density * length / viscosity
    Re = kRe * av
    p = Re**0.6459
    F1 = c_lin * v * (1.0 + 0.1806 * p)
    dF1 = c_lin * (1.0 + 0.1806 * 1.6459 * p)
    r = Re / (Re + 6880.95)
    dr = 6880.95 / ((Re + 6880.95) * (Re + 6880.95)) * kRe
    c_q = 0.5 * 0.4251 * density * area
    F2 = c_q * v * av * r
    dF2 = c_q * (2.0 * av * r + av * av * dr)
    return F1 + F2, dF1 + dF2


def phi_Re(Re, eD):
    """hydraulics.friction.friction_factor_Re, turbulent and transition branches"""
    fT, dfT = colebrook(Re, eD)
    phiT = Re * fT
    dphiT = fT + Re * dfT
    w, dw = smoothstep((Re - LAMINAR_RE) / (TURBULENT_RE - LAMINAR_RE))
    dw /= TURBULENT_RE - LAMINAR_RE
    return (1.0 - w) * 64.0 + w * phiT, dw * (phiT - 64.0) + w * dphiT


def line_loss(Q, G, k, ng, kq):
    """lines.line_loss, the groups of position k from G"""
    aQ = abs(Q)
    dp = 0.0
    d = 0.0
    for j in range(ng):
        c_re, c_lam, a = G[k, j, 0], G[k, j, 1], G[k, j, 2]
        Re = c_re * aQ
        if Re <= LAMINAR_RE:
            dp += 64.0 * c_lam * Q
            d += 64.0 * c_lam
            continue
        if Re < TURBULENT_RE:
            phi, dphi = phi_Re(Re, 3.7 * a)
        else:
            b = 2.51 / Re
            y = -2.0 * math.log10(a + 5.74 * Re**-0.9)
            u = a + b * y
            y -= (y + 2.0 * math.log10(u)) / (1.0 + _K * b / u)
            u = a + b * y
            y -= (y + 2.0 * math.log10(u)) / (1.0 + _K * b / u)
            u = a + b * y
            dy = _K * b * y / (Re * u) / (1.0 + _K * b / u)
            f = 1.0 / (y * y)
            phi = Re * f
            dphi = f - 2.0 * Re * f / y * dy
        dp += c_lam * phi * Q
        d += c_lam * (phi + Re * dphi)
    dp += kq * Q * aQ
    d += 2.0 * kq * aQ
    return dp, d


def line_flow(Q, dp0, G, k, ng, kq, Z):
    """lines.line_flow"""
    Qt = Q
    for _ in range(60):
        loss, dloss = line_loss(Qt, G, k, ng, kq)
        step = (Z * (Qt - Q) + loss - dp0) / (Z + dloss)
        Qt -= step
        if abs(step) <= 1.0e-5 * abs(Qt) + 1.0e-15:
            return Qt, dloss
    raise ArithmeticError("line flow did not converge")


def source(F, Ix, B, Vd):
    """Model.source_pressure with BankCurve.pressure"""
    if Ix[HAS_BANK] == 0:
        return F[P_SET], 0.0
    V1 = F[B_V1]
    V = V1 + Vd
    if V < 0.05 * V1:
        V = 0.05 * V1
    if Ix[BANK_REAL] == 0:
        pa = F[B_P1] * (V1 / V) ** F[B_N]
        dpa = -F[B_N] * pa / V
    else:
        u = math.log(V)
        k = (u - F[B_U0]) / F[B_H]
        # Python's int() and math.exp raise where machine code would go on with garbage
        # (a NaN or runaway state): raise as BankCurve does, so both runs restart alike
        if k != k:
            raise ValueError("cannot convert float NaN to integer")
        if math.isinf(k):
            raise OverflowError("cannot convert float infinity to integer")
        i = int(k)
        nint = Ix[B_NINT]
        i = 0 if i < 0 else (nint - 1 if i >= nint else i)
        s = u - (F[B_U0] + i * F[B_H])
        c3, c2, c1, c0 = B[0, i], B[1, i], B[2, i], B[3, i]
        lnp = ((c3 * s + c2) * s + c1) * s + c0
        dlnp = (3.0 * c3 * s + 2.0 * c2) * s + c1
        pa = math.exp(lnp)
        if math.isinf(pa) and not math.isinf(lnp):
            raise OverflowError("math range error")
        dpa = pa * dlnp / V
    pb = pa - F[B_ATM]
    dpb = dpa
    if F[B_V0] < V:
        w, dw = smoothstep((V - F[B_V0]) / F[B_DVX])
        dw /= F[B_DVX]
        pb, dpb = pb * (1.0 - w), dpa * (1.0 - w) - pb * dw
    a = F[P_SET]
    b = pb - F[REG_DROP]
    r = math.sqrt((a - b) * (a - b) + F[REG_EPS] * F[REG_EPS])
    return 0.5 * (a + b - r), 0.5 * (1.0 + (a - b) / r) * dpb


def flows(t, s, F, Ix, L, G, B, D, Qt):
    """Qt[k] of the positions a, b, c, d and their partials D[k, :] (Lines.partials)."""
    w, _ = smoothstep((t - F[T_SIGNAL]) / F[T_RAMP])
    sv = F[S_MIN] + (1.0 - F[S_MIN]) * w
    ramp = 1.0 / (sv * sv)
    p_src, dpsrc = source(F, Ix, B, s[Ix[IVS]])
    ipU, ipD = Ix[IPU], Ix[IPD]
    for k in range(4):
        if L[k, L_PRESENT] == 0.0:
            continue
        if k == 0:
            up, p_up, dn, p_dn = -1, p_src, ipU, s[ipU]
        elif k == 1:
            up, dn, p_dn = ipU, Ix[IP], s[Ix[IP]]
            p_up = s[ipU] if ipU >= 0 else p_src
        elif k == 2:
            up, p_up, dn = Ix[IR], s[Ix[IR]], ipD
            p_dn = s[ipD] if ipD >= 0 else F[P_VENT]
        else:
            up, p_up, dn, p_dn = ipD, s[ipD], -1, F[P_VENT]
        Z = L[k, L_Z]
        iQ = int(L[k, L_IQ])
        kq = L[k, L_KQF] + L[k, L_KQS] * ramp
        dp0 = p_up - p_dn - F[RHOG] * L[k, L_DZ]
        Qt[k], dloss = line_flow(s[iQ], dp0, G, k, int(L[k, L_NG]), kq, Z)
        g = 1.0 / (Z + dloss)
        D[k, iQ] += Z * g
        if up >= 0:
            D[k, up] += g
        elif dpsrc != 0.0:
            D[k, Ix[IVS]] += g * dpsrc
        if dn >= 0:
            D[k, dn] -= g
    for k, nb in ((0, 1), (3, 2)):  # an empty supply (vent) line: its neighbour's flow
        if L[k, L_PRESENT] == 0.0:
            Qt[k] = Qt[nb]
            D[k, :] = D[nb, :]


def forces(x, v, F, Ix):
    """Friction, drag, shear and stop forces resisting closing [N], with derivatives."""
    ve = F[V_EPS]
    th = math.tanh(v / ve)
    dth = (1.0 - th * th) / ve
    if Ix[STRIBECK] == 0:
        Ff, dFf = F[FC] * th + F[SIG2] * v, F[FC] * dth + F[SIG2]
    else:
        vs = F[VS]
        u = v / vs
        e = math.exp(-(u * u))
        g = F[FC] + (F[FS] - F[FC]) * e
        dg = (F[FS] - F[FC]) * e * (-2.0 * v / (vs * vs))
        Ff, dFf = g * th + F[SIG2] * v, dg * th + g * dth + F[SIG2]
    Fd, dFd = 0.0, 0.0
    if F[DRAG_AREA] > 0.0:
        Fd, dFd = drag_force(v, F[MUD_RHO], F[MUD_MU], F[DRAG_AREA], F[DRAG_LENGTH])
    Fsh, dFsh = 0.0, 0.0
    if Ix[HAS_SHEAR] == 1:  # ShearProfile.force
        u = x - F[SH_X]
        peak, rise, sever = F[SH_PEAK], F[SH_RISE], F[SH_SEVER]
        if 0.0 < u < sever:
            if u <= rise:
                sm, dsm = smoothstep(u / rise)
                Fsh, dFsh = peak * sm, peak * dsm / rise
            else:
                span = sever - rise
                sm, dsm = smoothstep((u - rise) / span)
                Fsh, dFsh = peak * (1.0 - sm), -peak * dsm / span
    Fst, dFst_dx, dFst_dv = 0.0, 0.0, 0.0  # Model.stop: both end stops
    k, c, delta = F[K_STOP], F[C_STOP], F[STOP_DELTA]
    for sign, d, vv in ((1.0, x - F[STROKE], v), (-1.0, -x, -v)):
        if d > 0.0:
            if d < delta:
                q, dq = 0.5 * d * d / delta, d / delta
            else:
                q, dq = d - 0.5 * delta, 1.0
            w, dw = smoothstep(d / delta)
            Fst += sign * (k * q + c * w * vv)
            dFst_dx += k * dq + c * dw / delta * vv
            dFst_dv += c * w
    return Ff, dFf, Fd, dFd, Fsh, dFsh, Fst, dFst_dx, dFst_dv


def chambers(s, F, Ix, Qt):
    """Net inflows, volumes, moduli and face impedances of the two chambers."""
    x, v = s[0], s[1]
    beta, air = F[BETA], F[AIR]
    VC = F[VC0] + F[NAC] * x
    VO = F[VO0] - F[NAO] * x
    if Ix[CLOSING] == 1:
        QinC, QinO = Qt[1], -Qt[2]
    else:
        QinC, QinO = -Qt[2], Qt[1]
    qC = QinC - F[NAC] * v
    qO = QinO + F[NAO] * v
    bC, dbC = bulk(s[2], beta, air)
    bO, dbO = bulk(s[3], beta, air)
    ZfC = F[ZFC] * math.sqrt(bC / beta)
    ZfO = F[ZFO] * math.sqrt(bO / beta)
    return VC, VO, qC, qO, bC, dbC, bO, dbO, ZfC, ZfO


def rhs(t, y, F, Ix, L, G, B):
    """Model.rhs"""
    out = np.empty(Ix[N])
    rhs_into(t, y, F, Ix, L, G, B, out)
    return out


def rhs_into(t, y, F, Ix, L, G, B, out):
    """Model.rhs, written into out"""
    n = Ix[N]
    D = np.zeros((4, n))
    Qt = np.zeros(4)
    flows(t, y, F, Ix, L, G, B, D, Qt)
    out[:] = 0.0
    for k in range(4):
        if L[k, L_PRESENT] != 0.0:
            iQ = int(L[k, L_IQ])
            out[iQ] = L[k, L_ZI] * (Qt[k] - y[iQ])
    beta, air = F[BETA], F[AIR]
    if Ix[IPU] >= 0:
        out[Ix[IPU]] = bulk(y[Ix[IPU]], beta, air)[0] / F[VU] * (Qt[0] - Qt[1])
    if Ix[IPD] >= 0:
        out[Ix[IPD]] = bulk(y[Ix[IPD]], beta, air)[0] / F[VD] * (Qt[2] - Qt[3])
    out[Ix[IVS]] = Qt[0]
    out[Ix[IVIN]] = Qt[1]
    VC, VO, qC, qO, bC, _, bO, _, ZfC, ZfO = chambers(y, F, Ix, Qt)
    out[2] = bC / VC * qC
    out[3] = bO / VO * qO
    x, v = y[0], y[1]
    Ff, _, Fd, _, Fsh, _, Fst, _, _ = forces(x, v, F, Ix)
    Fp = (
        (y[2] + ZfC * qC) * F[AC] - (y[3] + ZfO * qO) * F[AO] - F[P_WELL] * F[AR] + F[P_AMB] * F[AT]
    )
    out[0] = v
    out[1] = (Fp - Ff - Fd - Fsh - Fst) / F[MASS]


def jac(t, y, F, Ix, L, G, B):
    """Model.jac"""
    n = Ix[N]
    J = np.empty((n, n))
    return jac_into(t, y, F, Ix, L, G, B, J)


def jac_into(t, y, F, Ix, L, G, B, J):
    """Model.jac, written into J (and returned)"""
    n = Ix[N]
    D = np.zeros((4, n))
    Qt = np.zeros(4)
    flows(t, y, F, Ix, L, G, B, D, Qt)
    J[:, :] = 0.0
    for k in range(4):
        if L[k, L_PRESENT] != 0.0:
            iQ = int(L[k, L_IQ])
            J[iQ, :] += L[k, L_ZI] * D[k, :]
            J[iQ, iQ] -= L[k, L_ZI]
    beta, air = F[BETA], F[AIR]
    ipU, ipD = Ix[IPU], Ix[IPD]
    if ipU >= 0:
        bU, dbU = bulk(y[ipU], beta, air)
        kU = bU / F[VU]
        J[ipU, :] += kU * D[0, :] - kU * D[1, :]
        J[ipU, ipU] += dbU / F[VU] * (Qt[0] - Qt[1])
    if ipD >= 0:
        bD, dbD = bulk(y[ipD], beta, air)
        kD = bD / F[VD]
        J[ipD, :] += kD * D[2, :] - kD * D[3, :]
        J[ipD, ipD] += dbD / F[VD] * (Qt[2] - Qt[3])
    J[Ix[IVS], :] += D[0, :]
    J[Ix[IVIN], :] += D[1, :]
    VC, VO, qC, qO, bC, dbC, bO, dbO, ZfC, ZfO = chambers(y, F, Ix, Qt)
    NAc, NAo, Ac, Ao, m = F[NAC], F[NAO], F[AC], F[AO], F[MASS]
    if Ix[CLOSING] == 1:
        J[2, :] += bC / VC * D[1, :]
        J[3, :] += -bO / VO * D[2, :]
    else:
        J[2, :] += -bC / VC * D[2, :]
        J[3, :] += bO / VO * D[1, :]
    J[2, 0] += -bC * NAc / (VC * VC) * qC
    J[2, 1] += -bC * NAc / VC
    J[2, 2] += dbC / VC * qC
    J[3, 0] += bO * NAo / (VO * VO) * qO
    J[3, 1] += bO * NAo / VO
    J[3, 3] += dbO / VO * qO
    dZfC = 0.5 * ZfC * dbC / bC
    dZfO = 0.5 * ZfO * dbO / bO
    _, dFf, _, dFd, _, dFsh, _, dFst_dx, dFst_dv = forces(y[0], y[1], F, Ix)
    J[0, 1] = 1.0
    J[1, 0] = -(dFsh + dFst_dx) / m
    J[1, 1] = -(dFf + dFd + dFst_dv + ZfC * Ac * NAc + ZfO * Ao * NAo) / m
    J[1, 2] = Ac * (1.0 + dZfC * qC) / m
    J[1, 3] = -Ao * (1.0 + dZfO * qO) / m
    if Ix[CLOSING] == 1:
        J[1, :] += ZfC * Ac / m * D[1, :]
        J[1, :] += ZfO * Ao / m * D[2, :]
    else:
        J[1, :] += -ZfC * Ac / m * D[2, :]
        J[1, :] += -ZfO * Ao / m * D[1, :]
    return J


# ------------------------------------------------------------------- the lean solve
# The budget (solver._Counter) and the event margins (solver._Run's event functions) in
# machine code: the same operations in the same order, and Python's min/max spelt out
# (min(a, b) is b only if b < a), so that the margins, and hence the event roots, are
# those of the reference bit for bit (tests/test_kernel_events.py).


def rhs_counted(t, y, F, Ix, L, G, B, out, J, S):
    """solver._Counter around rhs: count the call, check the budget, then evaluate into
    out. (LSODA's callback gives the RHS and the Jacobian the same extra arguments.)"""
    S[S_CALLS] += 1.0
    S[S_T_LAST] = t
    if S[S_CALLS] > S[S_MAX_CALLS]:
        raise BudgetExceeded
    if S[S_CALLS] > S[S_SOFT_LIMIT]:
        raise SoftLimitExceeded
    rhs_into(t, y, F, Ix, L, G, B, out)
    return out


def jac_counted(t, y, F, Ix, L, G, B, out, J, S):
    """jac into J, with rhs_counted's arguments (not counted: solver._Counter neither)."""
    return jac_into(t, y, F, Ix, L, G, B, J)


def static_pressures(F, Ix, B, V):
    """Model.static_pressures"""
    p_src, _ = source(F, Ix, B, V)
    return p_src - F[RHOG] * F[DZ_P], F[P_VENT] + F[RHOG] * F[DZ_R]


def resist_force_static(x, F, Ix):
    """Model.resist_force_static with ShearProfile.max_ahead"""
    f = F[F_STATIC]
    if Ix[HAS_SHEAR] == 1 and Ix[CLOSING] == 1 and x >= F[SH_X]:
        xc, rise, sever, peak = F[SH_X], F[SH_RISE], F[SH_SEVER], F[SH_PEAK]
        if x - xc >= sever:
            f += 0.0
        elif x - xc <= rise:
            f += peak
        else:  # ShearProfile.force
            u = x - xc
            if u <= 0.0 or u >= sever:
                f += 0.0
            elif u <= rise:
                f += peak * smoothstep(u / rise)[0]
            else:
                f += peak * (1.0 - smoothstep((u - rise) / (sever - rise))[0])
    return f


def drive_force_bound(y, F, Ix, L, B):
    """Model.drive_force_bound with Lines.surges"""
    pPs, pRs = static_pressures(F, Ix, B, y[Ix[IVS]])
    pP, pR = y[Ix[IP]], y[Ix[IR]]
    pP = pPs if pPs > pP else pP
    pR = pRs if pRs < pR else pR
    if Ix[IPU] >= 0:
        pP = y[Ix[IPU]] if y[Ix[IPU]] > pP else pP
    if Ix[IPD] >= 0:
        pR = y[Ix[IPD]] if y[Ix[IPD]] < pR else pR
    surge_p = L[1, L_Z] * abs(y[int(L[1, L_IQ])])
    if L[0, L_PRESENT] != 0.0:
        surge_p += L[0, L_Z] * abs(y[int(L[0, L_IQ])])
    surge_r = L[2, L_Z] * abs(y[int(L[2, L_IQ])])
    if L[3, L_PRESENT] != 0.0:
        surge_r += L[3, L_Z] * abs(y[int(L[3, L_IQ])])
    pP += surge_p
    pR -= surge_r
    if Ix[CLOSING] == 1:
        return pP * F[AC] - pR * F[AO] - F[P_WELL] * F[AR] + F[P_AMB] * F[AT]
    return pP * F[AO] - pR * F[AC] + F[P_WELL] * F[AR] - F[P_AMB] * F[AT]


def stall_margin(t, y, F, Ix, L, B):
    """solver._Run._stall_margin"""
    if t < F[T_OPEN]:
        return -1.0
    x = y[0]
    if (Ix[CLOSING] == 1 and x >= F[X_CLOSED]) or (Ix[CLOSING] == 0 and x <= F[X_OPENED]):
        return -1.0
    mv = 1.0 - abs(y[1]) / F[V_STALL]
    if mv <= 0.0:
        return mv
    f_need = resist_force_static(x, F, Ix)
    f_drive = drive_force_bound(y, F, Ix, L, B)
    mf = (f_need - f_drive) / (1.0 if f_need < 1.0 else f_need)
    return mf if mf < mv else mv


def seal_margin(y, F, Ix, B):
    """solver._Run._seal_margin"""
    held = static_pressures(F, Ix, B, y[Ix[IVS]])[0]
    p_seal = F[P_SEAL]
    m = y[0] - F[X_CLOSED]
    b = y[Ix[IP]] - p_seal
    c = held - p_seal
    m = b if b < m else m
    return c if c < m else m


def settled_margin(y, F, Ix, L, B):
    """solver._Run._settled_margin (its q_idx: the present lines' flows, in state order)"""
    if y[0] < F[X_CLOSED]:
        return -1.0
    q, first = 0.0, True
    for k in range(4):
        if L[k, L_PRESENT] != 0.0:
            a = abs(y[int(L[k, L_IQ])])
            q = a if (first or a > q) else q
            first = False
    mq = 1.0 - q / F[Q_STALL]
    pPs = static_pressures(F, Ix, B, y[Ix[IVS]])[0]
    ap = abs(pPs)
    mp = 1.0 - abs(y[Ix[IP]] - pPs) / (F[SETTLE_TOL] * (1.0e5 if ap < 1.0e5 else ap))
    return mp if mp < mq else mq


def margin(kind, t, y, F, Ix, L, B):
    """The event function of this kind (REACH_CLOSED ... SEVERED) at (t, y)."""
    if kind == REACH_CLOSED:
        return y[0] - F[X_CLOSED]
    if kind == REACH_OPENED:
        return F[X_OPENED] - y[0]
    if kind == STALLED:
        return stall_margin(t, y, F, Ix, L, B)
    if kind == SEALED:
        return seal_margin(y, F, Ix, B)
    if kind == SETTLED:
        return settled_margin(y, F, Ix, L, B)
    if kind == CONTACT:
        return y[0] - F[SH_X]
    return y[0] - F[X_SEVERED]


def event_step(t, y, F, Ix, L, B, K, g):
    """Every event's margin at (t, y) (kinds K[0], directions K[1]) into g, and the
    bit mask of those whose sign changed from g's previous values in their direction
    (stepper._active, i.e. solve_ivp's find_active_events)."""
    mask = 0
    for i in range(K.shape[1]):
        b = margin(K[0, i], t, y, F, Ix, L, B)
        a = g[i]
        d = K[1, i]
        up = a <= 0.0 and b >= 0.0
        down = a >= 0.0 and b <= 0.0
        if (d > 0 and up) or (d < 0 and down) or (d == 0 and (up or down)):
            mask |= 1 << i
        g[i] = b
    return mask


_ORDER = (
    "smoothstep", "colebrook", "bulk", "drag_force", "phi_Re", "line_loss", "line_flow",
    "source", "flows", "forces", "chambers", "rhs_into", "rhs", "jac_into", "jac",
    "rhs_counted", "jac_counted", "static_pressures", "resist_force_static", "drive_force_bound",
    "stall_margin", "seal_margin", "settled_margin", "margin", "event_step",
)  # fmt: skip
# What Python calls (each has its own entry in numba's cache; its callees are linked in)
ENTRY_POINTS = ("rhs", "jac", "rhs_counted", "jac_counted", "margin", "event_step")


def _functions() -> dict[str, Any]:
    """The compiled entry points, built (or loaded from numba's disk cache) on first use."""
    if not _compiled:
        import numba

        g = globals()
        for name in _ORDER:  # callees first: each compiled caller sees compiled callees
            g[name] = numba.njit(cache=True, nogil=True)(g[name])
        _compiled.update({name: g[name] for name in ENTRY_POINTS})
    return _compiled
