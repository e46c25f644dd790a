"""Effective bulk modulus of a liquid carrying a small fraction of free (entrained) air.

Why: a lumped hydraulic volume with a constant bulk modulus has no lower bound on its
pressure. When a fast-moving column pulls on a closed or slowing chamber (the open
chamber after the ram stops, the open line still draining it), the constant-modulus
model drives the pressure tens of bar below vacuum, which no liquid can do. A real
liquid releases air and vapour instead: the gas grows and the pressure stays above
zero absolute. The classic entrained-air mixture model reproduces that smoothly.

Model (Merritt 1967 section 2.6; the "mixture" model of the Simscape hydraulic
chambers and of MapleSim's hydraulics library; compared with measurements and other
low-pressure models by Gholizadeh, Burton and Schoenau 2012). Per unit volume of liquid
at atmospheric pressure the mixture holds ``alpha`` of free air, which follows the
isothermal gas law (polytropic index 1: small bubbles exchange heat quickly; the
Simscape default), and liquid of bulk modulus ``beta``. With P the absolute pressure,
P_a = 101 325 Pa and c = alpha P_a::

    V_gas / V_liq = alpha P_a / P = c / P
    1/beta_eff = (V_liq / beta + V_gas / P) / (V_liq + V_gas)
    beta_eff   = beta P (P + c) / (P^2 + c beta)

(the change of the liquid volume itself in the gas/liquid ratio, below 1 % at 10 MPa,
is left out, as in the Simscape form with the exponential set to one.) Limits: at
high pressure beta_eff -> beta (1 - c beta / P^2), within 0.2 % of beta above 10 MPa
for alpha = 1e-3 and beta = 1.8 GPa; below sqrt(c beta) (0.43 MPa absolute for those
values) the air's compliance dominates, beta_eff ~ P (P + c) / c, which vanishes with P
(as P^2 / c, and as P once P << c), so ``dp/dt = beta_eff / V q`` slows the pressure
ever more as it approaches zero absolute: it cannot cross it. The air does not
dissolve or come out of solution (no release/absorption dynamics): its amount is
fixed, the usual engineering assumption over one stroke.

Regularisation: P is replaced by ``(P + sqrt(P^2 + eps^2)) / 2`` with eps = 1 kPa, so
that the function stays smooth and positive if an implicit solver's Newton iterate
probes a negative absolute pressure. It changes beta_eff only below a few kPa absolute,
under the vapour pressure of water-glycol control fluids (2.3 kPa at 20 C).

References
----------
Merritt, H. E. (1967). Hydraulic Control Systems. Wiley, section 2.6 (effective bulk
modulus; entrained air).
Gholizadeh, H., Burton, R., Schoenau, G. (2012). Fluid bulk modulus: comparison of low
pressure models. International Journal of Fluid Power 13(1), 7-16.
MathWorks, Simscape: Constant Volume Hydraulic Chamber / Hydraulic Fluid block,
mixture bulk modulus with relative amount of trapped air (polytropic index n; n = 1
here).
"""

from __future__ import annotations

from bopreport.constants import P_ATM
from bopreport.hydraulics.correlation import Correlation, Range
from bopreport.hydraulics.scalar import (  # the law, written once (scalar.py)
    REGULARISATION,
    effective_bulk_modulus,
)

__all__ = [
    "CAVITATION_PRESSURE",
    "MERRITT",
    "P_ATM",
    "REGULARISATION",
    "compliance_integral",
    "effective_bulk_modulus",
]
CAVITATION_PRESSURE = 0.3e5  # [Pa absolute]: below this a node is reported as cavitating
MERRITT = Correlation(
    "Merritt_1967",
    "Effective bulk modulus of the control fluid with entrained free air (isothermal "
    "mixture): beta_eff = beta P (P + c) / (P^2 + c beta)",
    "Merritt, H. E. (1967), Hydraulic Control Systems, Wiley, section 2.6; Gholizadeh, H., "
    "Burton, R., Schoenau, G. (2012), International Journal of Fluid Power 13(1) 7-16",
    (Range("entrained air fraction", 0.0, 1.0),),
    "a fixed amount of free air: no release or absorption over the stroke",
)


def compliance_integral(p_gauge, beta: float, air_fraction: float):
    """G(p) = integral dp / beta_eff [-], so that the fluid a volume V takes in is V dG.

    With 1/beta_eff = (1/beta + c/P^2) / (1 + c/P) = 1/beta + 1/P - (1 + c/beta)/(P + c):
    ``G = P/beta + ln P - (1 + c/beta) ln(P + c)`` (P absolute, the regularisation
    applied to P). Accepts floats or NumPy arrays. Used for the close-volume check:
    integrating ``V / beta_eff dp`` on an output grid misses the steep low-pressure
    part, while ``sum V dG`` is exact for each interval at constant V.
    """
    import numpy as np

    p = np.asarray(p_gauge, dtype=float)
    if air_fraction <= 0.0:
        return p / beta
    P = p + P_ATM
    Pt = 0.5 * (P + np.sqrt(P * P + REGULARISATION * REGULARISATION))
    c = air_fraction * P_ATM
    return Pt / beta + np.log(Pt) - (1.0 + c / beta) * np.log(Pt + c)
