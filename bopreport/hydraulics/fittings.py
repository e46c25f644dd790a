"""Minor losses of fittings and valves.

A loss coefficient K is always referred to the velocity in a stated bore:
:math:`\\Delta p = K \\rho v^2 / 2 = K \\rho Q|Q| / (2 A^2)`.
"""

from __future__ import annotations

import math

from bopreport.hydraulics.correlation import Correlation

MINOR_LOSS = Correlation(
    "minor_loss_K",
    "Minor losses: dp = K rho Q|Q| / (2 A^2), K referred to the component bore; the SPM "
    "valve's K divided by s(t)^2 while it opens",
    "K values as entered; Cv converted to K by ISA-75.01.01-2007",
    (),
    "turbulent flow (K constant)",
)


def minor_loss(K: float, diameter: float, density: float, Q: float) -> float:
    r"""Pressure drop of a minor loss, signed with the flow [Pa].

    .. math::
        \Delta p = K\,\frac{\rho\,Q|Q|}{2A^2}

    Parameters
    ----------
    K : float
        Loss coefficient referred to ``diameter`` [-]
    diameter : float
        Reference bore [m]
    density : float
        [kg/m^3]
    Q : float
        Volume flow [m^3/s]
    """
    area = math.pi / 4.0 * diameter**2
    return K * density * Q * abs(Q) / (2.0 * area * area)


# The regulator's flow capacity (docs/model.md, the regulator): a fully open
# pressure-reducing valve passes liquid as an orifice, q = Cv sqrt(dp / SG) (US gpm,
# psi; SG = rho / rho0, rho0 = fluids.control_valve.rho0, water at 288.15 K), which in
# SI is q = Av sqrt(dp / rho), Av = Cv gpm sqrt(rho0 / psi) [m^2].
REGULATOR_ORIFICE = Correlation(
    "valve_sizing_incompressible",
    "Regulator flow capacity: outlet = smooth min(set point, bank - drop - rho q|q| / Av^2), "
    "Av from the regulator's Cv (US gpm/psi^0.5)",
    "ISA-75.01.01-2007 (IEC 60534-2-1) valve sizing equation for incompressible flow, "
    "without the choked (F_L) and laminar (F_R) corrections; Cv to Av by CalebBell's fluids",
    (),
    "turbulent, non-choked liquid flow through the fully open valve",
)
# the liquid pressure recovery factor of the choked-flow limit F_L^2 (p_1 - F_F p_v)
# (ISA-75.01.01 / IEC 60534-2-1): 0.9, fluids' default (a globe valve's order; the
# regulator's own is on no sheet); F_F p_v of a control fluid (kPa) is left out
CHOKE_FL = 0.9


def regulator_orifice(cv: float | None, density: float) -> tuple[float, float]:
    """The SI flow coefficient Av [m^2] of a regulator of flow coefficient ``cv`` [US
    gpm/psi^0.5] and the orifice law's coefficient k = rho / Av^2 [kg/m^7] of
    dp = k q|q|, for a fluid of ``density`` [kg/m^3]; (inf, 0.0) for None (a
    regulator that holds its set point at any flow).

    The conversion is fluids' ``convert_flow_coefficient(cv, "Cv", "Av")``
    (ISA-75.01.01 / IEC 60534-2-1: Cv of water at 1 psi, Kv = Cv / 1.1561 of water at
    1 bar, Av = Cv gpm sqrt(rho0 / psi), rho0 = 999.1 kg/m^3, water at 288.15 K), so
    that dp = SG (q / Cv)^2 in US units with SG = rho / rho0. Raises ValueError for a
    cv that is not finite and positive, or a density that is not positive.
    """
    if cv is None:
        return math.inf, 0.0
    if not (math.isfinite(cv) and cv > 0.0):
        raise ValueError(f"the regulator's cv must be finite and positive, got {cv!r}")
    if not density > 0.0:
        raise ValueError(f"the fluid density must be positive, got {density!r}")
    from fluids.control_valve import convert_flow_coefficient  # about 0.2 s: only with a cv

    av = float(convert_flow_coefficient(cv, "Cv", "Av"))
    return av, density / (av * av)
