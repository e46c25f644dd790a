"""Unit constants and physical constants, each exact (by definition) and defined once.

Imports nothing, so every layer may use it (the layers of the README's Layout). Sources: NIST SP 811
(2008) appendix B for the customary units, CGPM 1901 for standard gravity, ISO 2533
for the standard atmosphere.
"""

from __future__ import annotations

G = 9.80665  # standard gravity [m/s^2], exact (CGPM 1901)
P_ATM = 101325.0  # standard atmosphere [Pa], exact: gauge -> absolute offset
BAR = 1.0e5  # [Pa], exact
INCH = 0.0254  # [m], exact
FOOT = 0.3048  # [m], exact
POUND = 0.45359237  # pound mass [kg], exact
LBF = POUND * G  # pound force [N] = 4.4482216152605, exact
PSI = LBF / INCH**2  # [Pa] = 6894.757293168361, exact
# The default seal criterion's reference (simulation.requirement.seal_criterion): the
# regulated manifold pressure ram BOPs are specified to operate at, above the vent
SEAL_REFERENCE_PRESSURE = 1500.0 * PSI  # [Pa]
LB_PER_FT = POUND / FOOT  # pipe nominal weight [kg/m]
US_GAL = 3.785411784e-3  # [m^3], exact (231 in^3)
US_GPM = US_GAL / 60.0  # [m^3/s]
LPM = 6.0e4  # (m^3/s) -> L/min
