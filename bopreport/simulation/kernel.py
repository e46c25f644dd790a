"""Compiled right-hand side and Jacobian of the lumped model (numba), for the studies.

:class:`~bopreport.simulation.model.Model` is the reference: scalar :mod:`math` code
that documents each term. This module packs one model's constants into arrays and
evaluates the same equations, in the same order, in machine code (numba, cached on
disk): about 3 us a call instead of 23 us (RHS) and 44 us (Jacobian) in Python.

The leaf laws are not here: they are :mod:`bopreport.hydraulics.scalar`, written once,
which the Python model calls as they are and this module compiles
(:func:`~bopreport.hydraulics.scalar.compiled`); what is written here is the assembly
over the packed arrays (the flows of the four line positions, the chambers, the force
balance, the Jacobian's rows) and the event margins of the lean solve, whose criteria
(sealed, settled, stalled) are the laws' too. One suite of
derived values runs on both evaluators of the laws (tests/test_kernel_laws.py);
tests/test_kernel.py holds the compiled assembly to the Python one (derivatives to
1e-12, closing times to 1e-9), tests/test_kernel_events.py the margins and whole solves
bit for bit.

Why the Python RHS and Jacobian are not this assembly run uncompiled (one code): on the
thesis case, scenario 1, the same 50 states, ``benchmarks/bench_assembly.py`` (median
of 5-7 alternated runs of 2000 calls, the model's own code the baseline of the same
run; four runs on a loaded 2-core machine) puts the uncompiled assembly at 2.6-3.6 x
the time of ``Model.rhs`` and 2.6-3.0 x that of ``Model.jac``: scalar indexing of the
packed NumPy arrays (F[BETA]) and the per-call arrays (np.zeros((4, n))) cost Python far
more than attribute reads and lists do, and ``simulate`` (the build's every solve) runs
that code thousands of times a solve. So the assembly stays twice, in the form each
evaluator runs fast, and tests/test_kernel.py holds the two together; the laws are once.

It covers the default lumped model (one rigid column per line) with Coulomb or
Stribeck friction, entrained air, drag, the shear profile and a regulated or bank-fed
supply. Anything else (LuGre friction, the thermal gas law's temperature state, a
subclass of Model such as the segmented lines)
gets None from :func:`compiled_functions`, and the solver runs the Python reference.
numba is optional (``pip install 'bopreport[fast]'``): without it, None as well.

numba's disk cache is invalidated by a change of the file that defines a cached
function, not by a change of the functions it calls (their machine code is linked into
the caller's cache entry). So the cached entry points carry :data:`SOURCE_KEY`, a hash
of every source file this module compiles (:data:`SOURCES`), in their qualified names,
by which numba names their cache entries: an edit of any of those files gives new
entries (compiled afresh) and leaves the old ones unread (tests/test_kernel_cache.py).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from bopreport.hydraulics import scalar
from bopreport.hydraulics.scalar import (  # compiled by _functions(), then bound here
    add_chamber_partials,
    bank_pressure,
    coulomb_friction,
    drag_force,
    effective_bulk_modulus,
    end_stops,
    line_flow,
    margin_sealed,
    margin_settled,
    margin_stall_force,
    margin_stall_speed,
    regulator_outlet,
    shear_force,
    shear_max_ahead,
    smoothstep,
    source_line_flow,
    stribeck_friction,
)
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
    REG_K,
    NF,
) = range(63)  # fmt: skip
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
    """Whether the kernel evaluates this model's equations (else the Python reference).

    The thermal gas law (its gas-temperature state, hydraulics.gas) is not compiled: a
    model on it runs on the Python evaluator."""
    return type(model) is Model and model.fr_model in ("coulomb", "stribeck") and model.iT < 0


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
        REG_K: m.reg_k,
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
# The kernel: plain Python until _functions() compiles it (each name below, and each law
# imported from scalar, is replaced by its numba dispatcher, so that the compiled
# functions call each other).


def bank(F, Ix, B, Vd):
    """BankCurve.pressure"""
    return bank_pressure(
        Vd, F[B_V1], F[B_V0], F[B_P1], F[B_N], F[B_DVX], F[B_ATM], Ix[BANK_REAL] == 1,
        F[B_U0], F[B_H], Ix[B_NINT], B[0], B[1], B[2], B[3],
    )  # fmt: skip


def source(F, Ix, B, Vd):
    """Model.source_pressure (BankCurve.pressure through the regulator, at no flow)"""
    if Ix[HAS_BANK] == 0:
        return F[P_SET], 0.0
    pb, dpb = bank(F, Ix, B, Vd)
    p, dp, _ = regulator_outlet(F[P_SET], pb, dpb, F[REG_DROP], F[REG_EPS], 0.0, 0.0)
    return p, dp


def flows(t, s, F, Ix, L, G, B, D, Qt):
    """Qt[k] of the positions a, b, c, d and their partials D[k, :] (Lines.partials)."""
    w, _ = smoothstep((t - F[T_SIGNAL]) / F[T_RAMP])
    sv = F[S_MIN] + (1.0 - F[S_MIN]) * w
    ramp = 1.0 / (sv * sv)
    # a regulator with a cv (Model.regulator): the first line solves with its outlet
    cv = Ix[HAS_BANK] == 1 and F[REG_K] != 0.0
    if cv:
        p_src, dpsrc = 0.0, 0.0
        pb, dpb = bank(F, Ix, B, s[Ix[IVS]])
    else:
        p_src, dpsrc = source(F, Ix, B, s[Ix[IVS]])
        pb, dpb = 0.0, 0.0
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
        grp = G[k, : int(L[k, L_NG])]
        if cv and up < 0:  # Lines._partial with the regulator: source_line_flow
            hz = p_dn + F[RHOG] * L[k, L_DZ]
            Qt[k], dloss, _, dpsrc = source_line_flow(
                s[iQ], hz, grp, kq, Z, F[P_SET], pb, dpb, F[REG_DROP], F[REG_EPS], F[REG_K]
            )  # fmt: skip
        else:
            dp0 = p_up - p_dn - F[RHOG] * L[k, L_DZ]
            Qt[k], dloss = line_flow(s[iQ], dp0, grp, kq, Z)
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
    if Ix[STRIBECK] == 0:
        Ff, dFf = coulomb_friction(v, F[FC], F[SIG2], F[V_EPS])
    else:
        Ff, dFf = stribeck_friction(v, F[FC], F[FS], F[VS], F[SIG2], F[V_EPS])
    Fd, dFd = 0.0, 0.0
    if F[DRAG_AREA] > 0.0:
        Fd, dFd = drag_force(v, F[MUD_RHO], F[MUD_MU], F[DRAG_AREA], F[DRAG_LENGTH])
    Fsh, dFsh = 0.0, 0.0
    if Ix[HAS_SHEAR] == 1:
        Fsh, dFsh = shear_force(x, F[SH_X], F[SH_PEAK], F[SH_RISE], F[SH_SEVER])
    Fst, dFst_dx, dFst_dv = end_stops(x, v, F[STROKE], F[K_STOP], F[C_STOP], F[STOP_DELTA])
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
    bC, dbC = effective_bulk_modulus(s[2], beta, air)
    bO, dbO = effective_bulk_modulus(s[3], beta, air)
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
        out[Ix[IPU]] = effective_bulk_modulus(y[Ix[IPU]], beta, air)[0] / F[VU] * (Qt[0] - Qt[1])
    if Ix[IPD] >= 0:
        out[Ix[IPD]] = effective_bulk_modulus(y[Ix[IPD]], beta, air)[0] / F[VD] * (Qt[2] - Qt[3])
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
        bU, dbU = effective_bulk_modulus(y[ipU], beta, air)
        kU = bU / F[VU]
        J[ipU, :] += kU * D[0, :] - kU * D[1, :]
        J[ipU, ipU] += dbU / F[VU] * (Qt[0] - Qt[1])
    if ipD >= 0:
        bD, dbD = effective_bulk_modulus(y[ipD], beta, air)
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
    add_chamber_partials(J, bC, dbC, VC, NAc, qC, bO, dbO, VO, NAo, qO)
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
        f += shear_max_ahead(x, F[SH_X], F[SH_PEAK], F[SH_RISE], F[SH_SEVER])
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
    x = y[0]
    closing = Ix[CLOSING] == 1
    mv = margin_stall_speed(t, F[T_OPEN], x, closing, F[X_CLOSED], F[X_OPENED], y[1], F[V_STALL])
    if mv <= 0.0:
        return mv
    return margin_stall_force(mv, resist_force_static(x, F, Ix), drive_force_bound(y, F, Ix, L, B))


def seal_margin(y, F, Ix, B):
    """solver._Run._seal_margin"""
    held = static_pressures(F, Ix, B, y[Ix[IVS]])[0]
    return margin_sealed(y[0], F[X_CLOSED], y[Ix[IP]], held, F[P_SEAL])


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
    pPs = static_pressures(F, Ix, B, y[Ix[IVS]])[0]
    return margin_settled(y[0], F[X_CLOSED], q, F[Q_STALL], y[Ix[IP]], pPs, F[SETTLE_TOL])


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


# The assembly, compiled after the laws (scalar.compiled()) in this order
_ORDER = (
    "bank", "source", "flows", "forces", "chambers", "rhs_into", "rhs", "jac_into", "jac",
    "rhs_counted", "jac_counted", "static_pressures", "resist_force_static", "drive_force_bound",
    "stall_margin", "seal_margin", "settled_margin", "margin", "event_step",
)  # fmt: skip
# What Python calls: each has its own entry in numba's disk cache (its callees, laws
# included, are linked into it); the rest is compiled in memory when these are.
ENTRY_POINTS = ("rhs", "jac", "rhs_counted", "jac_counted", "margin", "event_step")
# Every source file whose functions _functions() compiles (a test holds the list whole)
SOURCES = (Path(scalar.__file__), Path(__file__))


def source_key(paths: tuple[Path, ...] = SOURCES) -> str:
    """Hash of the text of the files ``paths`` (16 hex digits): the compiled kernel's
    cache key."""
    h = hashlib.sha256()
    for path in paths:
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


SOURCE_KEY = source_key()


def keyed(fn: Callable, key: str) -> Callable:
    """``fn`` with ``key`` appended to its qualified name, under which numba's
    ``cache=True`` files its disk cache entry (and cached() finds it): a new key is a
    new entry, compiled afresh. Returns fn (not a copy)."""
    fn.__qualname__ = f"{fn.__name__}_{key}"
    return fn


for _name in ENTRY_POINTS:  # at import, so that cached() reads the entries of this source
    _fn = keyed(globals()[_name], SOURCE_KEY)
    globals()[_fn.__qualname__] = _fn  # where pickle looks a function up by its name


def _functions() -> dict[str, Any]:
    """The compiled entry points, built (or loaded from numba's disk cache) on first use."""
    if not _compiled:
        import numba

        g = globals()
        g.update(scalar.compiled())  # the laws, compiled: the assembly calls these
        for name in _ORDER:  # callees first: each compiled caller sees compiled callees
            g[name] = numba.njit(cache=name in ENTRY_POINTS, nogil=True)(g[name])
        _compiled.update({name: g[name] for name in ENTRY_POINTS})
    return _compiled
