"""Darcy friction factor of a circular pipe, laminar to fully rough, smooth across the
transition, with its analytic derivative.

The simulation evaluates these functions from a scalar Python right-hand side many
thousand times per run, so they use the :mod:`math` module on floats only (no NumPy
call overhead) and return the derivative alongside the value for the Jacobian. The laws
themselves (:func:`smoothstep`, :func:`colebrook_explicit`, :func:`friction_factor_Re`
and the Re band) are written once in :mod:`bopreport.hydraulics.scalar`, which the
compiled kernel compiles; this module re-exports them with the correlation records.

Why a blend instead of a switch: the Darcy factor jumps from 64/Re = 0.032 to about
0.05 at Re = 2000 when the laminar and turbulent laws are switched. The pressure loss
then has a step in the flow rate, the Newton iteration of an implicit integrator
(BDF, Radau) cannot converge across it and the step size collapses. A C1 blend over
Re 2000..4000 (the band where pipe flow is intermittent anyway) keeps the loss
continuously differentiable in Q, which is what these integrators assume.
"""

from __future__ import annotations

import math

from bopreport.hydraulics.correlation import Correlation, Range
from bopreport.hydraulics.scalar import (  # the laws, written once (scalar.py)
    LAMINAR_RE,
    TURBULENT_RE,
    colebrook_explicit,
    friction_factor_Re,
    smoothstep,
)

__all__ = [
    "COLEBROOK",
    "HAGEN_POISEUILLE",
    "LAMINAR_RE",
    "TURBULENT_RE",
    "colebrook_explicit",
    "darcy_pressure_drop",
    "friction_factor",
    "friction_factor_Re",
    "friction_factor_derivative",
    "pipe_loss_coefficient",
    "smoothstep",
]

COLEBROOK_RE_RANGE = (4.0e3, 1.0e8)  # validity of Colebrook (Moody chart range) [-]
COLEBROOK_ED_RANGE = (0.0, 0.05)  # relative roughness range of the Moody chart [-]

HAGEN_POISEUILLE = Correlation(
    "Hagen_Poiseuille",
    "Darcy friction factor, laminar: f = 64/Re",
    "Hagen-Poiseuille flow; any fluid mechanics text",
    (Range("Re", 0.0, LAMINAR_RE),),
)
COLEBROOK = Correlation(
    "Colebrook_1939",
    "Darcy friction factor, turbulent: Colebrook equation, solved by Newton steps from the "
    "Swamee-Jain start; C1 cubic blend with 64/Re between Re "
    f"{LAMINAR_RE:.0f} and {TURBULENT_RE:.0f}",
    "Colebrook, C. F. (1939), J. ICE 11(4) 133-156; Swamee, P. K., Jain, A. K. (1976), "
    "J. Hydraulics Div. ASCE 102(5) 657-664",
    (Range("Re", *COLEBROOK_RE_RANGE), Range("relative roughness", *COLEBROOK_ED_RANGE)),
)


def friction_factor(Re: float, eD: float = 0.0) -> float:
    r"""Darcy friction factor, laminar 64/Re, Colebrook turbulent, C1 blend between.

    .. math::
        f = \begin{cases} 64/Re & Re \le 2000 \\
        \text{blend} & 2000 < Re < 4000 \\
        f_{Colebrook}(Re, \epsilon/D) & Re \ge 4000 \end{cases}

    Parameters
    ----------
    Re : float
        Reynolds number, Re > 0 [-]
    eD : float
        Relative roughness epsilon/D [-]

    Returns
    -------
    f : float
        Darcy friction factor [-]

    Notes
    -----
    The blend band is not a correlation of transitional flow (none is reliable); it is
    a smooth interpolation between the two valid laws. See :func:`friction_factor_Re`.

    Examples
    --------
    >>> round(friction_factor(1000.0), 6)
    0.064
    """
    phi, _ = friction_factor_Re(Re, eD)
    return phi / Re


def friction_factor_derivative(Re: float, eD: float = 0.0) -> float:
    """d f / d Re of :func:`friction_factor` [-] (analytic)."""
    phi, dphi = friction_factor_Re(Re, eD)
    return (dphi * Re - phi) / (Re * Re)


def pipe_loss_coefficient(length: float, diameter: float, viscosity: float) -> float:
    r"""Laminar pipe-loss constant :math:`c = \mu L / (2 D^2 A)` [Pa s/m^3].

    The Darcy-Weisbach loss of a segment is :math:`\Delta p = \phi(Re)\,c\,Q` with
    :math:`\phi = f Re` from :func:`friction_factor_Re`; for laminar flow
    (:math:`\phi = 64`) this is Hagen-Poiseuille, :math:`128 \mu L Q / (\pi D^4)`.

    Parameters
    ----------
    length : float
        Segment length [m]
    diameter : float
        Inner diameter [m]
    viscosity : float
        Dynamic viscosity [Pa s]
    """
    # written as the simulation's line model evaluates it (D * D, not D**2), so that
    # both give the same float
    area = math.pi / 4.0 * diameter * diameter
    return viscosity * length / (2.0 * diameter * diameter * area)


def darcy_pressure_drop(
    Q: float, length: float, diameter: float, density: float, viscosity: float, roughness: float
) -> float:
    r"""Darcy-Weisbach pressure drop of a straight pipe, signed with the flow [Pa].

    .. math::
        \Delta p = f(Re, \epsilon/D)\,\frac{L}{D}\,\frac{\rho\,Q|Q|}{2A^2}

    Parameters
    ----------
    Q : float
        Volume flow [m^3/s]
    length, diameter, roughness : float
        Pipe length, inner diameter and absolute roughness [m]
    density : float
        [kg/m^3]
    viscosity : float
        Dynamic viscosity [Pa s]
    """
    area = math.pi / 4.0 * diameter**2
    Re = density * abs(Q) / area * diameter / viscosity
    phi, _ = friction_factor_Re(Re, roughness / diameter)
    return phi * pipe_loss_coefficient(length, diameter, viscosity) * Q
