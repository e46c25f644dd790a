"""Small pure functions of the hydraulic circuit and the ram, SI in and out.

``friction``      Darcy factor: 64/Re, Colebrook (explicit, Newton-refined), C1 blend
``fittings``      minor losses
``drag``          Haider-Levenspiel drag coefficient and a drag force smooth at v = 0
``gas``           nitrogen: the gas laws (``GAS_LAWS``) and the bank pressure curve
``shear``         peak shear force laws (distortion energy, tau A, OEM) and the profile
``shear_methods`` the shear methods, one record each (``SHEAR``), and their dispatch
``hydrostatics``  hydrostatic heads
``aeration``      bulk modulus of a liquid with entrained air
``correlation``   the record (name, source, validity range) each module declares

Each function states its equation, units, validity range and reference; the records
of :mod:`~bopreport.hydraulics.correlation` hold the ranges and references as data.
"""

from bopreport.hydraulics.drag import Haider_Levenspiel, drag_force
from bopreport.hydraulics.fittings import minor_loss
from bopreport.hydraulics.friction import (
    colebrook_explicit,
    darcy_pressure_drop,
    friction_factor,
    friction_factor_derivative,
    friction_factor_Re,
)
from bopreport.hydraulics.gas import BankCurve, polytropic_pressure
from bopreport.hydraulics.hydrostatics import hydrostatic_pressure, sea_pressure
from bopreport.hydraulics.shear import ShearProfile
from bopreport.hydraulics.shear_methods import SHEAR, peak_shear_force

__all__ = [
    "SHEAR",
    "BankCurve",
    "Haider_Levenspiel",
    "ShearProfile",
    "colebrook_explicit",
    "darcy_pressure_drop",
    "drag_force",
    "friction_factor",
    "friction_factor_Re",
    "friction_factor_derivative",
    "hydrostatic_pressure",
    "minor_loss",
    "peak_shear_force",
    "polytropic_pressure",
    "sea_pressure",
]
