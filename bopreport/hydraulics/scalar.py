"""The scalar laws of the lumped model, written once, in the subset of Python numba compiles.

Each function here is one law of docs/model.md on floats (and, for the line groups and
the bank's fit, on a sequence of rows or coefficients), with its derivative alongside
for the Jacobian. Two evaluators run the same text:

- plain Python: :mod:`~bopreport.hydraulics.friction`, :mod:`~bopreport.hydraulics.aeration`,
  :mod:`~bopreport.hydraulics.drag`, :mod:`~bopreport.hydraulics.gas` (``BankCurve``),
  :mod:`~bopreport.hydraulics.shear` (``ShearProfile``), :mod:`~bopreport.simulation.lines`
  and :mod:`~bopreport.simulation.model` call these functions as they are;
- machine code: :mod:`~bopreport.simulation.kernel` compiles them with numba
  (:func:`compiled`) and calls the compiled variants from its own compiled assembly.

:func:`jcompile` (pvlib's ``spa.py`` pattern) marks a law for the kernel and returns it
unchanged, so that importing this module never imports numba and the Python model runs
the plain functions; :func:`compiled` gives every marked law compiled by numba, each
calling the compiled variants of the others (a copy of this module's namespace: the
module itself stays plain Python). numba compiles the float operations as written (no
fastmath), so both evaluators give the same bits (tests/test_kernel_laws.py runs one
suite of derived values on each).

The subset: floats, ints, tuples, for/if/while, :mod:`math`, indexing of sequences, and
exceptions raised with a constant message. Products, not ``** 2`` (libm's pow(x, 2) is
not always the rounded x * x). Module constants are read at compile time.
"""

from __future__ import annotations

import math
import types
from collections.abc import Callable, Sequence
from typing import Any

from bopreport.constants import P_ATM

# --------------------------------------------------------------------------- constants
LAMINAR_RE = 2000.0  # below: Darcy f = 64/Re exactly [-]
TURBULENT_RE = 4000.0  # above: Colebrook [-]
_K = 2.0 / math.log(10.0)  # d(2 log10 u)/du = _K / u
REGULARISATION = 1.0e3  # eps [Pa] of the smooth positive part of the absolute pressure
# Haider and Levenspiel (1989), smooth sphere (sphericity 1):
# C_D = 24/Re (1 + HL_A Re^HL_B) + HL_C / (1 + HL_D / Re)
HL_A = 0.1806  # [-]
HL_B = 0.6459  # [-]
HL_B1 = 1.6459  # 1 + HL_B as written in the thesis (the float 1.0 + 0.6459 is an ulp off)
HL_C = 0.4251  # [-]
HL_D = 6880.95  # [-]

LAWS: dict[str, Callable] = {}  # every law the kernel compiles, by name, in definition order


def jcompile(fn: Callable) -> Callable:
    """Mark ``fn`` as a law the kernel compiles; return it unchanged (plain Python)."""
    LAWS[fn.__name__] = fn
    return fn


def compiled(njit: Callable | None = None) -> dict[str, Any]:
    """Every law of :data:`LAWS` compiled by ``njit`` (default ``numba.njit``, no disk
    cache: the kernel's entry points cache the machine code they link these into).

    Each compiled law resolves the others in a copy of this module's namespace in
    which they are compiled too, so that compiled calls compiled; this module's own
    functions stay plain Python. Raises ImportError without numba.
    """
    if njit is None:
        import numba

        njit = numba.njit(nogil=True)
    ns = dict(globals())
    for name, fn in LAWS.items():
        copy = types.FunctionType(fn.__code__, ns, name, fn.__defaults__, fn.__closure__)
        copy.__doc__, copy.__qualname__ = fn.__doc__, fn.__qualname__
        ns[name] = njit(copy)  # lazy: compiled at first call, after every name is bound
    return {name: ns[name] for name in LAWS}


# --------------------------------------------------------------------------- blends
@jcompile
def smoothstep(t: float) -> tuple[float, float]:
    """C1 cubic step ``3 t^2 - 2 t^3`` clipped to [0, 1] [-], and its derivative d/dt [-].

    Zero slope at both ends, so a quantity blended with it is C1 if both branches are.
    Range: any t (constant 0 below 0, 1 above 1).
    """
    if t <= 0.0:
        return 0.0, 0.0
    if t >= 1.0:
        return 1.0, 0.0
    return t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t)


# --------------------------------------------------------------------------- pipe friction
@jcompile
def colebrook_y(a: float, b: float, Re: float) -> tuple[float, float]:
    r"""Colebrook's :math:`y = 1/\sqrt{f}` [-] and :math:`dy/dRe` [-], with
    ``a`` = eD / 3.7 and ``b`` = 2.51 / Re.

    Two Newton steps on :math:`F(y) = y + 2\log_{10}(a + b y)` from the Swamee-Jain
    (1976) start :math:`y_0 = -2\log_{10}(a + 5.74 Re^{-0.9})`; the derivative is the
    implicit-function one, :math:`dy/dRe = -F_{Re}/F_y`. Range and sources: see
    :func:`colebrook_explicit` (Colebrook 1939; Swamee and Jain 1976).
    """
    y = -2.0 * math.log10(a + 5.74 * Re**-0.9)
    for _ in range(2):
        u = a + b * y
        y -= (y + 2.0 * math.log10(u)) / (1.0 + _K * b / u)
    u = a + b * y
    return y, _K * b * y / (Re * u) / (1.0 + _K * b / u)


@jcompile
def colebrook_explicit(Re: float, eD: float = 0.0) -> tuple[float, float]:
    r"""Darcy friction factor of the Colebrook equation [-], explicit, and df/dRe [-].

    .. math::
        \frac{1}{\sqrt{f}} = -2\log_{10}\left(\frac{\epsilon/D}{3.7}
        + \frac{2.51}{Re\sqrt{f}}\right)

    solved by :func:`colebrook_y`, within about 1e-8 of the implicit solution.
    Range: 4e3 <= Re <= 1e8, 0 <= eD <= 0.05 (Moody chart); outside it an extrapolation.
    Sources: Colebrook, C. F. (1939), J. ICE 11(4) 133-156; Swamee, P. K., Jain, A. K.
    (1976), J. Hydraulics Div. ASCE 102(5) 657-664.
    """
    y, dy = colebrook_y(eD / 3.7, 2.51 / Re, Re)
    f = 1.0 / (y * y)
    return f, -2.0 * f / y * dy


@jcompile
def friction_factor_Re(Re: float, eD: float = 0.0) -> tuple[float, float]:
    r"""Product :math:`\phi = f\,Re` [-] of the Darcy factor and Re, and :math:`d\phi/dRe` [-].

    .. math::
        \phi(Re) = (1 - w)\,64 + w\,Re\,f_{Colebrook}(Re),\quad
        w = \mathrm{smoothstep}\left(\frac{Re - 2000}{4000 - 2000}\right)

    64 (Hagen-Poiseuille) for Re <= 2000, Colebrook (:func:`colebrook_explicit`) from 4000, a C1
    blend between (not a correlation of transitional flow: an interpolation between the
    two valid laws). Range: Re >= 0, 0 <= eD <= 0.05.
    """
    if Re <= LAMINAR_RE:
        return 64.0, 0.0
    fT, dfT = colebrook_explicit(Re, eD)
    phiT = Re * fT
    dphiT = fT + Re * dfT
    if Re >= TURBULENT_RE:
        return phiT, dphiT
    w, dw = smoothstep((Re - LAMINAR_RE) / (TURBULENT_RE - LAMINAR_RE))
    dw /= TURBULENT_RE - LAMINAR_RE
    return (1.0 - w) * 64.0 + w * phiT, dw * (phiT - 64.0) + w * dphiT


@jcompile
def line_loss(Q: float, groups: Sequence, kq: float) -> tuple[float, float]:
    r"""Pressure loss of a line [Pa] at flow Q [m^3/s], and d loss / dQ [Pa s/m^3].

    .. math::
        \Delta p = \sum_{groups} \phi(Re)\,c_{lam}\,Q + k_q\,Q|Q|,\quad Re = c_{Re}|Q|

    ``groups``: rows ``(c_re [s/m^3], c_lam [Pa s/m^3], a = eD/3.7 [-])`` of the line's
    segments merged by bore and roughness (:class:`~bopreport.simulation.lines.LineModel`);
    ``kq`` [Pa s^2/m^6] the minor losses (Idelchik K rho / (2 A^2), summed). phi is
    :func:`friction_factor_Re`, its turbulent branch evaluated from :func:`colebrook_y`
    directly (this is the innermost loop of the right-hand side). Range: that of
    :func:`colebrook_explicit` per segment group.
    """
    aQ = abs(Q)
    dp = 0.0
    d = 0.0
    for c_re, c_lam, a in groups:
        Re = c_re * aQ
        if Re <= LAMINAR_RE:
            dp += 64.0 * c_lam * Q
            d += 64.0 * c_lam
            continue
        if Re < TURBULENT_RE:
            phi, dphi = friction_factor_Re(Re, 3.7 * a)
        else:
            y, dy = colebrook_y(a, 2.51 / Re, Re)
            f = 1.0 / (y * y)
            phi = Re * f
            dphi = f - 2.0 * Re * f / y * dy
        dp += c_lam * phi * Q
        d += c_lam * (phi + Re * dphi)
    dp += kq * Q * aQ
    d += 2.0 * kq * aQ
    return dp, d


@jcompile
def line_flow(Q: float, dp0: float, groups: Sequence, kq: float, Z: float) -> tuple[float, float]:
    """Flow Q_t [m^3/s] through a line of wave impedance Z [Pa s/m^3] from its inertial
    flow Q [m^3/s] and driving pressure dp0 [Pa], and loss'(Q_t) [Pa s/m^3].

    Solves ``Z (Q_t - Q) + loss(Q_t) = dp0`` (:func:`line_loss`) by Newton from
    Q_t = Q (the residual is monotone in Q_t, so the root is unique). Newton's error
    after a step of relative size e is about e^2 / 2 for this residual, so a step below
    1e-5 |Q_t| leaves an error below about 1e-10 (four decades under the integrator's
    tolerances) and ends the iteration. Range: any finite state; raises
    ArithmeticError after 60 steps (not seen: monotone residual).
    """
    Qt = Q
    for _ in range(60):
        loss, dloss = line_loss(Qt, groups, kq)
        step = (Z * (Qt - Q) + loss - dp0) / (Z + dloss)
        Qt -= step
        if abs(step) <= 1.0e-5 * abs(Qt) + 1.0e-15:
            return Qt, dloss
    raise ArithmeticError("line flow did not converge")  # pragma: no cover (monotone)


# --------------------------------------------------------------------------- fluid
@jcompile
def effective_bulk_modulus(p_gauge: float, beta: float, air_fraction: float) -> tuple[float, float]:
    """Mixture bulk modulus [Pa] at gauge pressure p_gauge [Pa], and d beta_eff / dp [-].

    ``beta_eff = beta P (P + c) / (P^2 + c beta)``, c = alpha P_atm, P the absolute
    pressure made positive as ``(P + sqrt(P^2 + eps^2)) / 2`` (eps = REGULARISATION,
    1 kPa); ``beta`` [Pa] the liquid's modulus, ``air_fraction`` alpha [-] the free air
    per unit liquid volume at atmospheric pressure (0: the constant beta). Source:
    Merritt, H. E. (1967), Hydraulic Control Systems, section 2.6 (isothermal mixture).
    Range: 0 <= alpha < 1; a fixed amount of air (no release or absorption).
    """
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


# --------------------------------------------------------------------------- ram forces
@jcompile
def Haider_Levenspiel(Re: float) -> float:
    r"""Drag coefficient of a smooth sphere [-] at Reynolds number Re > 0 [-].

    .. math::
        C_D = \frac{24}{Re}\left(1 + 0.1806\,Re^{0.6459}\right)
        + \frac{0.4251}{1 + 6880.95/Re}

    Source: Haider, A., Levenspiel, O. (1989), Powder Technology 58(1) 63-70; thesis
    eq. 36. Range: Re <= 2e5, sphericity 1.
    """
    return 24.0 / Re * (1.0 + HL_A * Re**HL_B) + HL_C / (1.0 + HL_D / Re)


@jcompile
def drag_force(
    v: float, density: float, viscosity: float, area: float, length: float
) -> tuple[float, float]:
    r"""Drag on the ram face [N], signed with the velocity v [m/s], and dF/dv [N s/m].

    :math:`F = \tfrac12 \rho C_D(Re) A v|v|`, :math:`Re = \rho |v| L / \mu`, with
    :func:`Haider_Levenspiel` expanded so that nothing divides by Re:

    .. math::
        F = \frac{12 \mu A}{L} v \left(1 + 0.1806 Re^{0.6459}\right)
        + 0.21255\,\rho A\,v|v|\,\frac{Re}{Re + 6880.95}

    (finite and smooth at v = 0, where it tends to 12 mu A v / L). density [kg/m^3] and
    viscosity [Pa s] of the mud, area [m^2] the ram's frontal area, length [m] the
    length in Re (ram width). Range: that of :func:`Haider_Levenspiel`.
    """
    if area <= 0.0:
        return 0.0, 0.0
    av = abs(v)
    c_lin = 12.0 * viscosity * area / length
    if av == 0.0:
        return 0.0, c_lin
    kRe = density * length / viscosity
    Re = kRe * av
    p = Re**HL_B
    F1 = c_lin * v * (1.0 + HL_A * p)
    dF1 = c_lin * (1.0 + HL_A * HL_B1 * p)
    r = Re / (Re + HL_D)
    dr = HL_D / ((Re + HL_D) * (Re + HL_D)) * kRe  # d r / d|v|
    c_q = 0.5 * HL_C * density * area
    F2 = c_q * v * av * r
    dF2 = c_q * (2.0 * av * r + av * av * dr)
    return F1 + F2, dF1 + dF2


@jcompile
def sign_smoothing(v: float, v_eps: float) -> tuple[float, float]:
    """tanh(v / v_eps) [-], the smoothed sign of the velocity v [m/s], and d/dv [s/m]."""
    th = math.tanh(v / v_eps)
    return th, (1.0 - th * th) / v_eps


@jcompile
def coulomb_friction(v: float, Fc: float, sig2: float, v_eps: float) -> tuple[float, float]:
    """Seal friction, Coulomb + viscous [N], and dF/dv [N s/m].

    ``F = F_c tanh(v / v_eps) + sigma_2 v``: F_c [N] the Coulomb force, sigma_2 [N s/m]
    the viscous coefficient, v_eps [m/s] the sign's smoothing. Source: thesis section
    3.3.1 (Tran and Yanada 2013 as cited there). Range: any v.
    """
    th, dth = sign_smoothing(v, v_eps)
    return Fc * th + sig2 * v, Fc * dth + sig2


@jcompile
def stribeck_curve(v: float, Fc: float, Fs: float, vs: float) -> tuple[float, float]:
    """Stribeck curve ``g(v) = F_c + (F_s - F_c) exp(-(v / v_s)^2)`` [N], and dg/dv [N s/m].

    F_c [N] Coulomb, F_s [N] static (break-away) force, v_s [m/s] Stribeck velocity.
    """
    u = v / vs
    e = math.exp(-(u * u))
    return Fc + (Fs - Fc) * e, (Fs - Fc) * e * (-2.0 * v / (vs * vs))


@jcompile
def stribeck_friction(
    v: float, Fc: float, Fs: float, vs: float, sig2: float, v_eps: float
) -> tuple[float, float]:
    """Seal friction, Stribeck + viscous [N], and dF/dv [N s/m].

    ``F = g(v) tanh(v / v_eps) + sigma_2 v`` with g the :func:`stribeck_curve`. Source:
    thesis section 3.3.1 (Tran and Yanada 2013 as cited there). Range: any v.
    """
    g, dg = stribeck_curve(v, Fc, Fs, vs)
    th, dth = sign_smoothing(v, v_eps)
    return g * th + sig2 * v, dg * th + g * dth + sig2


@jcompile
def lugre_friction(
    v: float, z: float, Fc: float, Fs: float, vs: float, sig0: float, sig1: float,
    sig2: float, k_abs: float,
) -> tuple[float, float, float, float, float, float]:  # fmt: skip
    """Seal friction of the LuGre model [N], dF/dv [N s/m], dF/dz [N/m], dz/dt [m/s],
    and the partials of dz/dt in v [-] and z [1/s].

    ``dz/dt = v - sigma_0 |v| z / g(v)``, ``F = sigma_0 z + sigma_1 dz/dt + sigma_2 v``,
    g the :func:`stribeck_curve`, |v| smoothed as ``sqrt(v^2 + k^2) - k`` (k = k_abs
    [m/s]); z [m] the bristle deflection, sigma_0 [N/m], sigma_1 [N s/m]. No friction at
    all (g <= 0): the viscous term only. Source: Canudas de Wit, C., Olsson, H.,
    Astrom, K. J., Lischinsky, P. (1995), IEEE Trans. Automatic Control 40(3) 419-425;
    thesis eq. 33-34. Range: lubricated contacts, break-away deflection F_s / sigma_0
    below about 1 mm.
    """
    g, dg = stribeck_curve(v, Fc, Fs, vs)
    if g <= 0.0:
        return sig2 * v, sig2, 0.0, 0.0, 0.0, 0.0
    r = math.sqrt(v * v + k_abs * k_abs)
    av = r - k_abs
    dav = v / r
    zdot = v - sig0 * av * z / g
    dzdot_dv = 1.0 - sig0 * z * (dav * g - av * dg) / (g * g)
    dzdot_dz = -sig0 * av / g
    F = sig0 * z + sig1 * zdot + sig2 * v
    return F, sig1 * dzdot_dv + sig2, sig0 + sig1 * dzdot_dz, zdot, dzdot_dv, dzdot_dz


@jcompile
def stop_force(d: float, k: float, c: float, delta: float, v: float) -> tuple[float, float, float]:
    """Contact force [N] of an end stop penetrated by d [m] at velocity v [m/s], with
    dF/dd [N/m] and dF/dv [N s/m].

    ``F = k q(d) + c w(d) v``: q is C1, 0 for d <= 0, d^2 / (2 delta) up to delta, then
    d - delta/2; w the :func:`smoothstep` of d / delta, so the damper engages smoothly
    too. k [N/m] stiffness, c [N s/m] damping, delta [m] the onset width. docs/model.md
    (end stops). Range: any d.
    """
    if d <= 0.0:
        return 0.0, 0.0, 0.0
    if d < delta:
        q, dq = 0.5 * d * d / delta, d / delta
    else:
        q, dq = d - 0.5 * delta, 1.0
    w, dw = smoothstep(d / delta)
    return k * q + c * w * v, k * dq + c * dw / delta * v, c * w


@jcompile
def end_stops(
    x: float, v: float, stroke: float, k: float, c: float, delta: float
) -> tuple[float, float, float]:
    """Force of both end stops resisting closing [N] at ram position x [m] (0 open,
    ``stroke`` closed) and velocity v [m/s], with dF/dx [N/m] and dF/dv [N s/m]
    (:func:`stop_force` at the closed end, minus it at the open end)."""
    F1, dF1, dv1 = stop_force(x - stroke, k, c, delta, v)
    F0, dF0, dv0 = stop_force(-x, k, c, delta, -v)
    return F1 - F0, dF1 + dF0, dv1 + dv0


@jcompile
def shear_force(
    x: float, x_contact: float, peak: float, rise: float, sever: float
) -> tuple[float, float]:
    """Force the pipe opposes to the ram [N] at position x [m], and dF/dx [N/m].

    With the penetration u = x - x_contact: the peak [N] times :func:`smoothstep` of
    u / rise up to ``rise`` [m], then one minus the smoothstep of the rest down to zero
    at ``sever`` [m]; 0 outside (0, sever). A function of position only
    (:class:`~bopreport.hydraulics.shear.ShearProfile`). Range: 0 < rise < sever.
    """
    u = x - x_contact
    if u <= 0.0 or u >= sever:
        return 0.0, 0.0
    if u <= rise:
        s, ds = smoothstep(u / rise)
        return peak * s, peak * ds / rise
    span = sever - rise
    s, ds = smoothstep((u - rise) / span)
    return peak * (1.0 - s), -peak * ds / span


@jcompile
def shear_max_ahead(x: float, x_contact: float, peak: float, rise: float, sever: float) -> float:
    """Largest force of :func:`shear_force` between x [m] and the end of the profile [N]."""
    if x - x_contact >= sever:
        return 0.0
    if x - x_contact <= rise:
        return peak
    return shear_force(x, x_contact, peak, rise, sever)[0]


# --------------------------------------------------------------------------- supply
@jcompile
def bank_gas_pressure_abs(
    V: float, V1: float, p1_abs: float, n: float, real: bool, u0: float, h: float,
    nint: int, c3: Sequence, c2: Sequence, c1: Sequence, c0: Sequence,
) -> tuple[float, float]:  # fmt: skip
    """Absolute gas pressure of the bank [Pa] at gas volume V [m^3], and dp/dV [Pa/m^3].

    Ideal gas (``real`` false): the polytropic law ``p1 (V1 / V)^n`` (thesis eq. 46;
    n = 1 Boyle, 1.4 adiabatic nitrogen). Real nitrogen: exp of the PCHIP fit of ln p
    against u = ln V on the uniform grid u0 + i h (``nint`` intervals, coefficients
    c3..c0 per interval, local variable u - u_i; built by
    :class:`~bopreport.hydraulics.gas.BankCurve` from CoolProp's HEOS, Span et al. 2000),
    extrapolated by the end intervals. Range: V > 0; a NaN or infinite V raises as
    Python's int() does, an overflow of exp as math.exp does.
    """
    if not real:
        p = p1_abs * (V1 / V) ** n
        return p, -n * p / V
    u = math.log(V)
    k = (u - u0) / h
    # machine code would go on with garbage where Python's int() and math.exp raise:
    # raise alike in both, so that a run restarts (or fails) alike
    if k != k:
        raise ValueError("cannot convert float NaN to integer")
    if math.isinf(k):
        raise OverflowError("cannot convert float infinity to integer")
    i = int(k)
    i = 0 if i < 0 else (nint - 1 if i >= nint else i)
    s = u - (u0 + i * h)
    a3, a2, a1, a0 = c3[i], c2[i], c1[i], c0[i]
    lnp = ((a3 * s + a2) * s + a1) * s + a0
    dlnp = (3.0 * a3 * s + 2.0 * a2) * s + a1
    p = math.exp(lnp)  # Python raises on overflow; machine code gives inf: raise alike
    if math.isinf(p) and not math.isinf(lnp):
        raise OverflowError("math range error")
    return p, p * dlnp / V


@jcompile
def bank_pressure(
    V_d: float, V1: float, V0: float, p1_abs: float, n: float, dv_exhaust: float,
    p_atm: float, real: bool, u0: float, h: float, nint: int, c3: Sequence, c2: Sequence,
    c1: Sequence, c0: Sequence,
) -> tuple[float, float]:  # fmt: skip
    """Gauge bank pressure [Pa] after delivering V_d [m^3], and its derivative [Pa/m^3].

    Gas volume V = V1 + V_d (V1 [m^3] at charge, floored at 0.05 V1 to keep the log
    finite), absolute pressure :func:`bank_gas_pressure_abs`, gauge to ``p_atm`` [Pa].
    Once the gas has expanded to V0 [m^3] (the bottles hold no fluid) the pressure
    collapses to zero gauge over ``dv_exhaust`` [m^3] with :func:`smoothstep` (C1), so
    that the regulator output and the flow stop instead of the gas law running on.
    """
    V = V1 + V_d
    if V < 0.05 * V1:  # never reached physically; keeps the log finite
        V = 0.05 * V1
    p_abs, dp = bank_gas_pressure_abs(V, V1, p1_abs, n, real, u0, h, nint, c3, c2, c1, c0)
    p = p_abs - p_atm
    if V <= V0:
        return p, dp
    w, dw = smoothstep((V - V0) / dv_exhaust)
    dw /= dv_exhaust
    return p * (1.0 - w), dp * (1.0 - w) - p * dw


@jcompile
def regulator_outlet(
    p_set: float, p_bank: float, dp_bank: float, drop: float, eps: float, q: float, k: float
) -> tuple[float, float, float]:
    """Pressure at a bank-fed regulator's outlet [Pa], and its derivatives in the bank's
    delivered volume [Pa/m^3] (``dp_bank`` that of the bank pressure p_bank [Pa]) and in
    the flow out of the regulator q [m^3/s] [Pa s/m^3].

    The smooth minimum of the set point p_set [Pa] and what the fully open valve passes
    on: the bank pressure less the regulator's drop [Pa] and less its orifice loss at q,
    ``b = p_bank - drop - k q|q|``: ``(a + b - sqrt((a - b)^2 + eps^2)) / 2``, eps [Pa]
    the smoothing width (Model.reg_eps). k = rho / Av^2 [kg/m^7] is the orifice law of
    the valve's flow coefficient Av [m^2] (q = Av sqrt(dp / rho): ISA-75.01.01 /
    IEC 60534-2-1 for incompressible, turbulent, non-choked flow; Av from the data
    sheet's Cv, docs/model.md); k = 0: no orifice loss, a regulator that holds its set
    point at any flow (the same bits as without the term). q|q| makes a reverse flow
    (into the regulator) raise the outlet alike. Range: any pressures, k >= 0.
    """
    a = p_set
    b = p_bank - drop
    db_dq = 0.0
    if k != 0.0:
        aq = abs(q)
        b -= k * q * aq
        db_dq = -2.0 * k * aq
    r = math.sqrt((a - b) * (a - b) + eps * eps)
    w = 0.5 * (1.0 + (a - b) / r)  # d(smooth min)/db
    return 0.5 * (a + b - r), w * dp_bank, w * db_dq


@jcompile
def source_line_flow(
    Q: float, p_down: float, groups: Sequence, kq: float, Z: float, p_set: float,
    p_bank: float, dp_bank: float, drop: float, eps: float, k: float,
) -> tuple[float, float, float, float]:  # fmt: skip
    """Flow Q_t [m^3/s] through the line a regulator with an orifice law (k > 0,
    :func:`regulator_outlet`) feeds, its slope, the regulator's outlet pressure and
    that pressure's derivative in the bank's delivered volume.

    The regulator passes the line's flow, so its outlet depends on Q_t:
    ``Z (Q_t - Q) + loss(Q_t) = p_src(Q_t) - p_down`` (:func:`line_flow` with the
    source's pressure p_src at the flow; p_down [Pa] the pressure at the line's far end
    plus its head), solved by Newton from Q_t = Q. The residual's slope
    Z + loss'(Q_t) - dp_src/dQ_t is at least Z (the outlet falls as the flow rises), so
    the root is unique. The outlet's smooth minimum bends the residual more than the
    line's loss does, so Newton ends at a step of 1e-8 |Q_t| (one step more than
    :func:`line_flow`'s 1e-5: the error left is then far below the integrator's and the
    finite differences' resolution). Returns Q_t, the slope
    less Z, ``loss'(Q_t) - dp_src/dQ_t`` [Pa s/m^3] (the Jacobian's dQ_t/d(state) are
    :func:`line_flow`'s with it for loss'), p_src [Pa] at Q_t and dp_src/dV [Pa/m^3].
    Range: as :func:`line_flow` and :func:`regulator_outlet`.
    """
    Qt = Q
    for _ in range(60):
        p, dpv, dpq = regulator_outlet(p_set, p_bank, dp_bank, drop, eps, Qt, k)
        loss, dloss = line_loss(Qt, groups, kq)
        slope = dloss - dpq
        step = (Z * (Qt - Q) + loss - (p - p_down)) / (Z + slope)
        Qt -= step
        if abs(step) <= 1.0e-8 * abs(Qt) + 1.0e-15:
            p, dpv, _ = regulator_outlet(p_set, p_bank, dp_bank, drop, eps, Qt, k)
            return Qt, slope, p, dpv
    raise ArithmeticError("line flow did not converge")  # pragma: no cover (monotone)


# ------------------------------------------------------------- the end-of-step criteria
# The solver's event margins (docs/model.md section 4): positive once the criterion
# holds. ``b if b < a else a`` is Python's min(a, b) to the bit (min returns its first
# argument unless a later one is smaller), so both evaluators find the same roots.


@jcompile
def margin_sealed(
    x: float, x_closed: float, p_chamber: float, p_held: float, p_seal: float
) -> float:
    """Margin of the seal [m or Pa; its sign is the criterion]: the ram at its closed
    stop x_closed [m], the close chamber p_chamber [Pa] at the seal pressure p_seal [Pa],
    and the supply's static close-chamber pressure p_held [Pa] there too (a surge at the
    impact that overshoots a pressure the supply cannot hold is no seal). The one
    definition of "sealed" (docs/model.md, the seal criterion)."""
    m = x - x_closed
    b = p_chamber - p_seal
    m = b if b < m else m
    c = p_held - p_seal
    return c if c < m else m


@jcompile
def margin_settled(
    x: float, x_closed: float, q_max: float, q_stall: float, p: float, p_static: float, tol: float
) -> float:
    """Margin of "settled" after the close [-]: the ram at x_closed [m], every line's
    flow (largest |Q|, q_max [m^3/s]) below q_stall, and the pressurised chamber p [Pa]
    within the fraction tol of its static pressure p_static [Pa] (of 1 bar at least)."""
    if x < x_closed:
        return -1.0
    mq = 1.0 - q_max / q_stall
    ap = abs(p_static)
    mp = 1.0 - abs(p - p_static) / (tol * (1.0e5 if ap < 1.0e5 else ap))
    return mp if mp < mq else mq


@jcompile
def margin_stall_speed(
    t: float, t_open: float, x: float, closing: bool, x_closed: float, x_opened: float,
    v: float, v_stall: float,
) -> float:  # fmt: skip
    """The first half of the stall margin [-]: -1 before the SPM valve is open (t_open
    [s]) or at the operation's end stop; else 1 - |v| / v_stall, at rest when positive
    (then :func:`margin_stall_force` decides)."""
    if t < t_open:
        return -1.0
    if (closing and x >= x_closed) or (not closing and x <= x_opened):
        return -1.0
    return 1.0 - abs(v) / v_stall


@jcompile
def margin_stall_force(speed_margin: float, f_need: float, f_drive: float) -> float:
    """The stall margin [-] of a ram at rest (speed_margin > 0): positive when an upper
    bound of the drive force f_drive [N] is below the resistance ahead f_need [N]."""
    mf = (f_need - f_drive) / (1.0 if f_need < 1.0 else f_need)
    return mf if mf < speed_margin else speed_margin


@jcompile
def add_chamber_partials(
    J: Any, bC: float, dbC: float, VC: float, NAc: float, qC: float,
    bO: float, dbO: float, VO: float, NAo: float, qO: float,
) -> None:  # fmt: skip
    """Add the chambers' own terms to the Jacobian J (rows 2 and 3: dp/dt of the close and
    open chamber; columns x, v and the chamber's pressure) of
    ``dp/dt = beta_eff / V (q)``, ``V = V0 + N A x`` (close) or ``V0 - N A x`` (open):
    bC, bO the effective bulk moduli [Pa] and dbC, dbO their pressure derivatives [-],
    VC, VO the volumes [m^3], NAc, NAo the pistons' areas times the count [m^2], qC, qO
    the net inflows [m^3/s] (docs/model.md section 2)."""
    J[2, 0] += -bC * NAc / (VC * VC) * qC
    J[2, 1] += -bC * NAc / VC
    J[2, 2] += dbC / VC * qC
    J[3, 0] += bO * NAo / (VO * VO) * qO
    J[3, 1] += bO * NAo / VO
    J[3, 3] += dbO / VO * qO
