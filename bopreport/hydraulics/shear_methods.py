"""The shear methods (``DrillPipe.shear_method``), one :class:`ShearMethod` record each.

A record holds everything the tool says about a method, once: its label and the
equation the report's shear table shows, the correlation the model lists (what it
gives, its reference, its ranges), the workbook keys it needs (the schema's
``required_when`` is read from them), the constants the shear table prints, and the
force. :data:`SHEAR` is the registry (name -> record, in the order the shear table
lists them); ``parameters.ShearMethod`` is tied to it by tests/test_registries.py.
The laws themselves are in :mod:`bopreport.hydraulics.shear`.

The OEM forms (the Cameron-type formula quoted by Tulimilli et al. 2014) give a
*closing pressure* in psi from w in lb/ft, sigma_y in psi, OD/ID in inches and the
wellbore pressure p_w in psi, with C1, C2, C3 from the OEM bulletin. The force they
imply on the ram is the pressure times the closing area *without* the C2 p_w term:
the simulation applies the wellbore pressure on the operating rod itself
(p_well A_rod), so keeping C2 p_w in the shear force would count it twice.

Adding a method: write its force (and, if it needs one, its law in ``shear.py``), add
one record to :data:`SHEAR` and its name to ``parameters.ShearMethod``, test its force
by hand, and regenerate docs/workbook.md (``bopreport schema --markdown``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from bopreport.constants import INCH, LB_PER_FT, PSI
from bopreport.hydraulics.correlation import Correlation, Range
from bopreport.hydraulics.shear import (
    cameron_eb702d_force,
    eb702d_c3,
    eb702d_weight,
    oem_dimensional_pressure,
    oem_nominal_weight_pressure,
    shear_force_distortion_energy,
    shear_force_tau_a,
)

# (pipe, close_area [m^2]) -> peak shear force [N]; ValueError when the pipe lacks an input
ForceLaw = Callable[[Any, float], float]
# (pipe, cylinder) -> the constants the method used, as the shear table prints them
ConstantsText = Callable[[Any, Any], str]


@dataclass(frozen=True)
class ShearMethod:
    """One way to obtain the peak shear force of a tubular.

    ``pipe`` arguments are ``bopreport.parameters.DrillPipe`` and ``cylinder`` a
    ``Cylinder`` (``close_area``, ``closing_ratio``); hydraulics does not import
    parameters, so they are duck-typed.
    """

    name: str  # the DrillPipe.shear_method choice
    label: str  # the shear table's method column
    # the equation as the report shows it; {strength} (tensile or yield strength, the one
    # used) and {factor} (DrillPipe.shear_strength_factor) are filled from the pipe
    equation: str
    summary: str  # the law in one line and where it comes from (the table's source column)
    reference: str  # the correlation's source
    force: ForceLaw
    constants: ConstantsText
    # DrillPipe keys the workbook must give when this method is selected (beyond the
    # geometry and yield every present pipe needs): the schema's required_when
    required: tuple[str, ...] = ()
    ranges: tuple[Range, ...] = ()

    @property
    def correlation(self) -> Correlation:
        """The record the model lists in ``Result.correlations`` when the method is used."""
        return Correlation(
            f"shear_{self.name}", "Peak shear force: " + self.summary, self.reference, self.ranges
        )

    def equation_for(self, pipe: Any) -> str:
        """The equation with the pipe's own choices written in."""
        strength = "tensile strength" if pipe.tensile_strength else "yield strength"
        return self.equation.format(strength=strength, factor=f"{pipe.shear_strength_factor:.3g}")


# --------------------------------------------------------------------------- the forces


def _distortion_energy(pipe: Any, close_area: float) -> float:
    sigma = pipe.tensile_strength if pipe.tensile_strength else pipe.yield_strength
    return shear_force_distortion_energy(pipe.area, sigma)


def _tau_a(pipe: Any, close_area: float) -> float:
    return shear_force_tau_a(pipe.area, pipe.yield_strength, pipe.shear_strength_factor)


def _oem_constants_given(pipe: Any, method: str) -> None:
    if pipe.oem_c1 is None or pipe.oem_c3 is None:
        raise ValueError(f"shear_method {method} needs oem_c1 and oem_c3")


def _oem_nominal_weight(pipe: Any, close_area: float) -> float:
    # the OEM pressure at p_w = 0 (C2 p_w left out: the model puts p_w on the rod)
    _oem_constants_given(pipe, "oem_nominal_weight")
    if not pipe.nominal_weight > 0.0:
        raise ValueError("shear_method oem_nominal_weight needs nominal_weight")
    p = oem_nominal_weight_pressure(
        pipe.nominal_weight, pipe.yield_strength, 0.0, pipe.oem_c1, 0.0, pipe.oem_c3
    )
    return p * close_area


def _oem_dimensional(pipe: Any, close_area: float) -> float:
    _oem_constants_given(pipe, "oem_dimensional")
    p = oem_dimensional_pressure(
        pipe.outer_diameter,
        pipe.inner_diameter,
        pipe.yield_strength,
        0.0,
        pipe.oem_c1,
        0.0,
        pipe.oem_c3,
    )
    return p * close_area


def _given(pipe: Any, close_area: float) -> float:
    if pipe.shear_force is None or not pipe.shear_force > 0.0:
        raise ValueError("shear_method given needs a positive shear_force")
    return float(pipe.shear_force)


def _cameron_eb702d(pipe: Any, close_area: float) -> float:
    try:
        entry = eb702d_c3(pipe)
    except KeyError as exc:
        raise ValueError(exc.args[0]) from None
    return cameron_eb702d_force(eb702d_weight(pipe), pipe.yield_strength, entry.c3)


# --------------------------------------------------------------------------- the constants


def _distortion_energy_constants(pipe: Any, cylinder: Any) -> str:
    sigma = pipe.tensile_strength or pipe.yield_strength
    return f"1 / sqrt(3) = 0.577, sigma = {sigma / PSI / 1e3:.4g} ksi"


def _tau_a_constants(pipe: Any, cylinder: Any) -> str:
    return f"tau / sigma_y = {pipe.shear_strength_factor:.3g}"


def _oem_constants(pipe: Any, cylinder: Any) -> str:
    c = ", ".join(
        f"{n} = {v:g}"
        for n, v in (("C1", pipe.oem_c1), ("C2", pipe.oem_c2), ("C3", pipe.oem_c3))
        if v is not None
    )
    return f"{c} (entered; {pipe.shear_bulletin_revision or 'bulletin not named'})"


def _no_constants(pipe: Any, cylinder: Any) -> str:
    return ""


def _cameron_eb702d_constants(pipe: Any, cylinder: Any) -> str:
    # what a reviewer checks against the OEM's sheet: C3 with its bulletin and revision
    e = eb702d_c3(pipe)
    w = eb702d_weight(pipe) / LB_PER_FT
    weight = (
        f"w = {w:.4g} lb/ft"
        if pipe.nominal_weight
        else f"w' = 2.92 (OD^2 - ID^2) = {w:.4g} lb/ft (no nominal weight given)"
    )
    return (
        f"C3 = {e.c3:g} ({e.ram_type or 'ram type not named'} {e.grade}; {e.edition}; "
        f"{e.source}); {weight}, sigma_y = "
        f"{pipe.yield_strength / PSI / 1e3:.4g} ksi, A_close = "
        f"{cylinder.close_area / INCH**2:.4g} in^2, CR = {cylinder.closing_ratio:.3g}"
    )


# --------------------------------------------------------------------------- the registry

_OEM_KEYS = ("oem_c1", "oem_c2", "oem_c3")
_TULIMILLI = "Tulimilli, B. R. et al. (2014)"

SHEAR: dict[str, ShearMethod] = {
    m.name: m
    for m in (
        ShearMethod(
            "distortion_energy",
            "Distortion energy",
            "F = sigma A / sqrt(3), sigma = {strength}",
            "distortion energy (von Mises): F = sigma A / sqrt(3)",
            "von Mises shear yield (distortion-energy criterion); docs/model.md section 2",
            _distortion_energy,
            _distortion_energy_constants,
        ),
        ShearMethod(
            "tau_a",
            "Shear stress x area",
            "F = tau A, tau = {factor} x yield",
            "shear stress times area: F = tau A (thesis eq. 50)",
            "Thesis eq. 50",
            _tau_a,
            _tau_a_constants,
        ),
        ShearMethod(
            "oem_nominal_weight",
            "OEM nominal-weight method",
            "P = (C3 w sigma_y + C2 p_w) / C1; F = P(p_w = 0) A_close",
            "OEM nominal-weight method: P = (C3 w sigma_y + C2 p_w) / C1 "
            "(thesis eq. 51-52; Tulimilli et al. 2014)",
            f"Thesis eq. 51-52; {_TULIMILLI}",
            _oem_nominal_weight,
            _oem_constants,
            required=("nominal_weight", *_OEM_KEYS),
        ),
        ShearMethod(
            "oem_dimensional",
            "OEM dimensional method",
            "P = (C3 sigma_y 2.92 (OD^2 - ID^2) + C2 p_w) / C1; F = P(p_w = 0) A_close",
            "OEM dimensional method: P = (C3 sigma_y 2.92 (OD^2 - ID^2) + C2 p_w) "
            "/ C1 (thesis eq. 53-54; Tulimilli et al. 2014)",
            f"Thesis eq. 53-54; {_TULIMILLI}",
            _oem_dimensional,
            _oem_constants,
            required=_OEM_KEYS,
        ),
        ShearMethod(
            "given",
            "Given shear force",
            "F as entered",
            "peak shear force given as input",
            "input (DrillPipe.shear_force)",
            _given,
            _no_constants,
            required=("shear_force",),
        ),
        ShearMethod(
            "cameron_eb702d",
            "Cameron EB 702 D (nominal weight)",
            "F = C3 w sigma_y; P_close = F / A_close + p_w / CR",
            "Cameron Engineering Bulletin EB 702 D, nominal-weight method",
            "Cameron Engineering Bulletin EB 702 D, as a public shear verification "
            "package for a Cameron U 13-5/8 in ISR applies it (secondary)",
            _cameron_eb702d,
            _cameron_eb702d_constants,
            # oem_c3 and nominal_weight may stay blank (the C3 table, the dimensional
            # weight); workbook/oem.py checks the C3 the table gives
        ),
    )
}


def required_by(key: str) -> tuple[str, ...]:
    """The methods that need DrillPipe ``key`` entered, in registry order."""
    return tuple(name for name, m in SHEAR.items() if key in m.required)


def peak_shear_force(pipe: Any, close_area: float, well_pressure: float = 0.0) -> float:
    """Peak force the ram must exert on the pipe [N], by ``pipe.shear_method``.

    Parameters
    ----------
    pipe : bopreport.parameters.DrillPipe
    close_area : float
        Area the close-chamber pressure acts on [m^2]; converts the OEM pressures to a
        force on the ram
    well_pressure : float
        Bore pressure [Pa]; enters the OEM formulas only through C2 p_w, which is
        excluded from the force (see the module docstring), so it does not change F

    Raises
    ------
    ValueError
        Unknown method or missing inputs.
    """
    method = SHEAR.get(pipe.shear_method)
    if method is None:
        raise ValueError(f"unknown shear_method {pipe.shear_method!r}; one of {', '.join(SHEAR)}")
    return method.force(pipe, close_area)
