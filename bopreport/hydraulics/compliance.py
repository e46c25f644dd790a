"""Wall compliance of the lines: the effective bulk modulus and wave speed of a liquid
in an elastic pipe or a hose.

A liquid column in a wall that stretches under pressure is softer than the liquid
alone: the volume held per unit length grows with the pressure, so that

    1 / K_eff = 1 / K + 1 / K_wall,   K_wall = A dp / d(A) = A / (dV/dp / L)

(Wylie & Streeter 1993 section 2.3). For a thin-walled elastic pipe of inner diameter D,
wall thickness e and Young's modulus E (free to stretch axially: c1 = 1)
``K_wall = E e / D``, and the wave speed ``c = sqrt(K_eff / rho)`` is Korteweg's (1878)

    c = sqrt( (K / rho) / (1 + K D / (E e)) ).

A hose's wall is given by its data sheet as a volumetric expansion per unit pressure
and unit length ``eps = dV / dp / L`` [m^3 / (Pa m) = m^2 / Pa]; then ``K_wall = A / eps``.

Units SI; pure functions of floats.
"""

from __future__ import annotations

import math

from bopreport.hydraulics.correlation import Correlation, Range

# Young's modulus of carbon and low-alloy steel (line pipe, tubing): 200-210 GPa at room
# temperature; 207 GPa (30e6 psi) is the value API and ASME design tables use.
STEEL_MODULUS = 207.0e9  # [Pa]
# Korteweg's thin-wall form needs D/e above about 25 (Wylie & Streeter 1993 sec. 2.3):
# for thicker walls the factor c1 departs from 1 by up to ~40 %, which moves a steel
# pipe's (already small, 1-3 %) wave-speed correction by that fraction.
THIN_WALL_D_OVER_E = 25.0  # [-]

KORTEWEG = Correlation(
    "Korteweg_1878",
    "Wave speed of a liquid in a thin-walled elastic pipe: c = sqrt(K/rho / (1 + K D/(E e))), "
    f"steel E = {STEEL_MODULUS / 1e9:.0f} GPa, wall free to stretch axially (c1 = 1)",
    "Korteweg, D. J. (1878), Ann. Phys. Chem. 241(12) 525-542; Wylie, E. B., Streeter, V. L. "
    "(1993), Fluid Transients in Systems, Prentice Hall, section 2.3",
    (Range("D/e", THIN_WALL_D_OVER_E, None),),
    "thin wall; for thicker walls the wall term is overstated by up to about 40 % (c1 < 1)",
)
HOSE_EXPANSION = Correlation(
    "Hose_volumetric_expansion",
    "Hose wall compliance from its volumetric expansion per unit pressure and length: "
    "K_wall = A / (dV/dp / L), 1/K_eff = 1/K + 1/K_wall",
    "Hose manufacturer's data sheet (volumetric expansion); Wylie, E. B., Streeter, V. L. "
    "(1993), Fluid Transients in Systems, section 2.3 (effective modulus)",
    (Range("volumetric expansion dV/dp/L", 0.0, None, "m^2/Pa"),),
    "linear in pressure over the working range (the data sheet's secant value)",
)


def pipe_wall_modulus(inner_diameter: float, wall_thickness: float, modulus: float) -> float:
    """Volumetric stiffness ``K_wall = E e / D`` [Pa] of a thin-walled elastic pipe.

    Parameters
    ----------
    inner_diameter, wall_thickness : float
        D and e [m], both > 0
    modulus : float
        Young's modulus E of the wall [Pa]
    """
    return modulus * wall_thickness / inner_diameter


def hose_wall_modulus(inner_diameter: float, expansion: float) -> float:
    """Volumetric stiffness ``K_wall = A / eps`` [Pa] of a hose (``inf`` for eps = 0).

    ``expansion`` eps is the data sheet's volume increase per unit pressure and unit
    length [m^2/Pa] (1 cm^3/(m MPa) = 1e-12 m^2/Pa).
    """
    if expansion <= 0.0:
        return math.inf
    return math.pi / 4.0 * inner_diameter * inner_diameter / expansion


def effective_modulus(bulk_modulus: float, wall_modulus: float) -> float:
    """``K_eff = 1 / (1/K + 1/K_wall)`` [Pa]: liquid and wall compliances in series."""
    if math.isinf(wall_modulus):
        return bulk_modulus
    return 1.0 / (1.0 / bulk_modulus + 1.0 / wall_modulus)


def korteweg_wave_speed(
    bulk_modulus: float,
    density: float,
    inner_diameter: float,
    wall_thickness: float,
    modulus: float = STEEL_MODULUS,
) -> float:
    """Korteweg's wave speed ``sqrt(K/rho / (1 + K D/(E e)))`` [m/s] (thin wall, c1 = 1)."""
    return math.sqrt(
        bulk_modulus / density / (1.0 + bulk_modulus * inner_diameter / (modulus * wall_thickness))
    )


def wave_speed(bulk_modulus: float, density: float, wall_modulus: float = math.inf) -> float:
    """Wave speed ``sqrt(K_eff / rho)`` [m/s] of a liquid in a wall of stiffness K_wall."""
    return math.sqrt(effective_modulus(bulk_modulus, wall_modulus) / density)
