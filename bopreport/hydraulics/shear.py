"""Peak force to shear a tubular by each law, and the force-penetration profile the ram meets.

The laws: distortion energy (von Mises), tau A (thesis eq. 50), the OEM nominal-weight
and dimensional forms (thesis eq. 51-54), Cameron EB 702 D with its C3 table, and the
West 2004 regression (an estimate, not a method). Which of them a pipe uses, with the
label, equation, inputs and constants the tool shows, is the method's record in
:mod:`bopreport.hydraulics.shear_methods` (``SHEAR``); the OEM forms' pressure-to-force
step (C2 p_w left out) is explained there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bopreport.constants import INCH, LB_PER_FT, LBF, PSI
from bopreport.hydraulics.correlation import Correlation
from bopreport.hydraulics.scalar import shear_force, shear_max_ahead


def shear_force_distortion_energy(area: float, strength: float) -> float:
    r"""Shear force from the distortion-energy (von Mises) criterion [N].

    .. math::
        F = \frac{\sigma A}{\sqrt 3}

    Parameters
    ----------
    area : float
        Steel cross-section of the tube [m^2]
    strength : float
        Tensile strength if known, else minimum yield strength [Pa]
    """
    return strength * area / math.sqrt(3.0)


def shear_force_tau_a(area: float, yield_strength: float, factor: float) -> float:
    r"""Shear force F = tau A with tau = factor x yield strength [N] (thesis eq. 50).

    Parameters
    ----------
    area : float
        Steel cross-section [m^2]
    yield_strength : float
        [Pa]
    factor : float
        tau / sigma_y, 1/sqrt(3) = 0.577 for von Mises [-]
    """
    return factor * yield_strength * area


def oem_nominal_weight_psi(
    weight_lb_ft: float, yield_psi: float, well_psi: float, C1: float, C2: float, C3: float
) -> float:
    r"""OEM nominal-weight shear pressure [psi], imperial inputs (thesis eq. 51-52).

    .. math::
        P = \frac{C_3\,w\,\sigma_y + C_2\,p_w}{C_1}

    Parameters
    ----------
    weight_lb_ft : float
        Nominal weight w [lb/ft]
    yield_psi : float
        Minimum yield strength [psi]
    well_psi : float
        Wellbore pressure [psi]
    C1, C2, C3 : float
        OEM constants (closing-ratio, wellbore and ram/grade constants) [-]
    """
    return (C3 * weight_lb_ft * yield_psi + C2 * well_psi) / C1


def oem_dimensional_psi(
    od_in: float, id_in: float, yield_psi: float, well_psi: float, C1: float, C2: float, C3: float
) -> float:
    r"""OEM dimensional shear pressure [psi], imperial inputs (thesis eq. 53-54).

    .. math::
        P = \frac{C_3\,\sigma_y\,2.92\,(OD^2 - ID^2) + C_2\,p_w}{C_1}

    2.92 (OD^2 - ID^2) stands for the weight per foot in lb/ft of the tube.

    Parameters
    ----------
    od_in, id_in : float
        Tube outer and inner diameters [in]
    yield_psi : float
        [psi]
    well_psi : float
        [psi]
    C1, C2, C3 : float
        OEM constants [-]
    """
    return (C3 * yield_psi * 2.92 * (od_in**2 - id_in**2) + C2 * well_psi) / C1


def oem_nominal_weight_pressure(
    weight: float, yield_strength: float, well_pressure: float, C1: float, C2: float, C3: float
) -> float:
    """:func:`oem_nominal_weight_psi` with SI in and out: w [kg/m], pressures [Pa] -> [Pa]."""
    return PSI * oem_nominal_weight_psi(
        weight / LB_PER_FT, yield_strength / PSI, well_pressure / PSI, C1, C2, C3
    )


def oem_dimensional_pressure(
    od: float,
    id_: float,
    yield_strength: float,
    well_pressure: float,
    C1: float,
    C2: float,
    C3: float,
) -> float:
    """:func:`oem_dimensional_psi` with SI in and out: OD, ID [m], pressures [Pa] -> [Pa]."""
    return PSI * oem_dimensional_psi(
        od / INCH, id_ / INCH, yield_strength / PSI, well_pressure / PSI, C1, C2, C3
    )


class ShearProfile:
    r"""Force the pipe opposes to the ram as a function of ram position x.

    Contact at :math:`x_c = S - OD/2 - \text{offset}`; with penetration
    :math:`u = x - x_c`, the force rises to the peak at :math:`u_r` = rise fraction x OD
    and falls to zero at :math:`u_s` = sever fraction x OD, both with the C1 cubic
    smoothstep:

    .. math::
        F(u) = F_{peak}\begin{cases} 0 & u \le 0\\
        \mathrm{s}(u/u_r) & 0 < u \le u_r\\
        1 - \mathrm{s}\left(\frac{u-u_r}{u_s-u_r}\right) & u_r < u < u_s\\
        0 & u \ge u_s\end{cases}

    It is a function of position only (an elastic-plastic resistance that does not
    model unloading), so a ram that cannot reach the peak comes to rest at a definite
    penetration, which is what the stall detection looks for.
    """

    def __init__(self, peak: float, x_contact: float, rise: float, sever: float):
        if not 0.0 < rise < sever:
            raise ValueError("shear profile needs 0 < rise < sever penetration")
        self.peak = peak
        self.x_contact = x_contact
        self.rise = rise
        self.sever = sever

    def force(self, x: float) -> tuple[float, float]:
        """Resisting force [N] at ram position x [m], and dF/dx [N/m]."""
        return shear_force(x, self.x_contact, self.peak, self.rise, self.sever)

    def max_ahead(self, x: float) -> float:
        """Largest resisting force between x and the end of the profile [N]."""
        return shear_max_ahead(x, self.x_contact, self.peak, self.rise, self.sever)


# --------------------------------------------------------------------------- EB 702 D
# Cameron's nominal-weight method as its engineering bulletin EB 702 D states it, with the
# C3 constant looked up by ram type and grade and the bulletin revision recorded.
#
#     P_close = C3 w sigma_y / A_close + p_w / CR       [psi; lb/ft, psi, in^2, -]
#
# i.e. the thesis form (C3 w sigma_y + C2 p_w) / C1 with C1 = A_close [in^2] and
# C2 = A_close / CR (the rod area): the shear force is C3 w sigma_y [lbf] and the well
# pressure adds p_w / CR. The public verification package for a Cameron U 13-5/8 ISR
# (closing area 224.5 in^2, CR 17.9, p_w 6,800 psi, C3 0.18) is reproduced by
# tests/test_standards_validation.py. As shear_method "cameron_eb702d" the simulation
# takes the force C3 w sigma_y and applies p_w on the rod itself (the p_w / CR term).
#
# The West Engineering Services regression (Shear Ram Capabilities Study for MMS, 2004) is
# offered as a secondary estimate, :func:`west_2004_shear_force`, in the one yield band
# whose constants a public source gives; not as a shear_method (docs/standards.md says why).

CAMERON_EB702D = Correlation(
    "Cameron_EB702D",
    "Shear closing pressure by Cameron's nominal-weight method: "
    "P = C3 w sigma_y / A_close + p_w / CR",
    "Cameron Engineering Bulletin EB 702 D (nominal-weight method), as applied in a public "
    "shear verification package for a Cameron U 13-5/8 in ISR (secondary)",
    note="C3 depends on the ram group (shearing blind rams; ISR, DS, DSI, DVS, Super Shear), "
    "the pipe grade and the bulletin revision (ISR S-135 reads 0.18 in a 2018 verification "
    "package and 0.19 in a public lookup); sigma_y is the grade's minimum yield or, where "
    "the package says so, the actual yield (135 or 165 ksi for S-135). Without a nominal "
    "weight, w' = 2.92 (OD^2 - ID^2) lb/ft (OD, ID in inches).",
)


@dataclass(frozen=True)
class C3Entry:
    """One C3 constant: ram type, pipe grade, value, the bulletin and its revision, source."""

    ram_type: str  # Cameron's name: "ISR", "SBR" (shearing blind ram) ...
    grade: str  # "S-135" ...
    c3: float
    bulletin: str  # "EB 702 D"
    revision: str  # the bulletin's revision, "" when the source does not state it
    source: str

    @property
    def edition(self) -> str:
        """Bulletin and revision as the report prints them."""
        return f"{self.bulletin}, revision {self.revision or 'not stated by the source'}"


_PACKAGE = "public shear verification package (2018), Cameron U 13-5/8 in ISR (secondary)"
_LOOKUP = (
    "public C3 lookup of an open-source shear tool (OTC Solutions shear tools, as the audit "
    "of the standards data read it; secondary, not checked against the bulletin)"
)
_UNKNOWN_REVISION = "not identified (secondary sources disagree)"
# EB 702 D groups the rams in two: shearing blind rams (SBR) and the others (ISR, DS, DSI,
# DVS, Super Shear), each with one C3 per grade E-75, L-80, X-95, G-105, P-110, Q-125,
# S-135 as the public lookup gives them.
_GRADES = ("E-75", "L-80", "X-95", "G-105", "P-110", "Q-125", "S-135")
_SBR_C3 = (0.33, 0.31, 0.30, 0.24, 0.24, 0.24, 0.23)
_TYPE_B_C3 = (0.28, 0.26, 0.25, 0.22, 0.22, 0.22, 0.19)
TYPE_B_RAMS = ("ISR", "DS", "DSI", "DVS", "Super Shear")
C3_TABLE: tuple[C3Entry, ...] = (
    tuple(
        C3Entry("SBR", g, c3, "EB 702 D", "", _LOOKUP)
        for g, c3 in zip(_GRADES, _SBR_C3, strict=True)
    )
    + tuple(
        C3Entry(
            ram,
            g,
            c3,
            "EB 702 D",
            _UNKNOWN_REVISION if (ram, g) == ("ISR", "S-135") else "",
            _LOOKUP,
        )
        for ram in TYPE_B_RAMS
        for g, c3 in zip(_GRADES, _TYPE_B_C3, strict=True)
    )
    # ISR S-135 reads 0.18 in the 2018 verification package and 0.19 in the lookup; which
    # revision of the bulletin gives which was not identified, so neither row can be
    # picked: the lookup refuses and asks for the value of the user's bulletin revision.
    + (C3Entry("ISR", "S-135", 0.18, "EB 702 D", _UNKNOWN_REVISION, _PACKAGE),)
)


def _norm(text: str) -> str:
    return "".join(text.lower().split()).replace("-", "")


def _revision_matches(e: C3Entry, revision: str) -> bool:
    if e.revision == _UNKNOWN_REVISION:
        return False  # a row whose revision is unknown cannot be chosen by its revision
    names = {e.bulletin, f"{e.bulletin} {e.revision}", f"{e.bulletin} rev {e.revision}"}
    return _norm(revision) in {_norm(n) for n in names if n.strip()}


def cameron_c3(ram_type: str, grade: str, revision: str | None = None) -> C3Entry:
    """The C3 entry for a ram type and grade (and revision, when several differ).

    Raises KeyError when the table has none, ValueError when revisions disagree and none
    was named (or the one named is not known): the caller must then enter the
    bulletin's C3 itself.
    """
    rows = [e for e in C3_TABLE if _norm(e.ram_type) == _norm(ram_type)]
    rows = [e for e in rows if _norm(e.grade) == _norm(grade)]
    if not rows:
        known = ", ".join(dict.fromkeys(f"{e.ram_type} {e.grade}" for e in C3_TABLE))
        raise KeyError(
            f"no C3 for ram type {ram_type or '(blank)'} and grade {grade or '(blank)'} in "
            f"the table (it holds {known}); enter it from the bulletin"
        )
    if len({e.c3 for e in rows}) > 1:
        picked = [e for e in rows if revision and _revision_matches(e, revision)]
        if len({e.c3 for e in picked}) == 1:
            return picked[0]
        values = " vs ".join(f"{e.c3:g} ({e.source.split(' (')[0]})" for e in rows)
        bulletins = ", ".join(sorted({e.bulletin for e in rows}))
        raise ValueError(
            f"C3 for {ram_type} {grade} differs between revisions of {bulletins} ({values}) "
            "and which revision gives which is not known, so bopreport does not guess: "
            "enter oem_c3 from your copy of the bulletin, with shear_bulletin_revision "
            "naming its revision"
        )
    return rows[0]


def eb702d_c3(pipe) -> C3Entry:
    """The C3 that shear_method cameron_eb702d uses: the entered ``oem_c3`` (with its
    ``shear_bulletin_revision``), else the table row of ``oem_ram_type`` and ``grade``.

    Raises KeyError or ValueError as :func:`cameron_c3` does.
    """
    if pipe.oem_c3 is not None:
        return C3Entry(
            pipe.oem_ram_type,
            pipe.grade,
            pipe.oem_c3,
            pipe.shear_bulletin_revision or "bulletin not named",
            "",
            "entered (DrillPipe.oem_c3)",
        )
    return cameron_c3(pipe.oem_ram_type, pipe.grade, pipe.shear_bulletin_revision or None)


# The bulletin's dimensional form of the weight for pipe without a nominal weight (casing,
# tubing): w' = 2.92 (OD^2 - ID^2) lb/ft, OD and ID in inches (thesis eq. 53-54). Plain-end
# steel (0.2836 lb/in^3) weighs 2.67 (OD^2 - ID^2) lb/ft (API 5C3's 10.68 (D - t) t); the
# 2.92 is about 9 % more, the ratio of a drill pipe's nominal to its plain-end weight
# (5 in 19.5 lb/ft: 19.5 / 17.95), so it errs on the side of a larger force.
DIMENSIONAL_WEIGHT_FACTOR = 2.92  # [lb/ft per in^2]


def dimensional_weight(od: float, id_: float) -> float:
    """w' = 2.92 (OD^2 - ID^2) lb/ft, SI in (OD, ID [m]) and out [kg/m]."""
    if not od > id_ >= 0.0:
        raise ValueError("the dimensional weight needs OD > ID >= 0")
    return DIMENSIONAL_WEIGHT_FACTOR * ((od / INCH) ** 2 - (id_ / INCH) ** 2) * LB_PER_FT


def eb702d_weight(pipe) -> float:
    """The weight per length [kg/m] shear_method cameron_eb702d multiplies C3 by: the
    nominal weight, else the dimensional w' = 2.92 (OD^2 - ID^2) lb/ft."""
    if pipe.nominal_weight and pipe.nominal_weight > 0.0:
        return pipe.nominal_weight
    return dimensional_weight(pipe.outer_diameter, pipe.inner_diameter)


def cameron_eb702d_force(weight: float, yield_strength: float, c3: float) -> float:
    """Peak shear force C3 w sigma_y [N] of :data:`CAMERON_EB702D`, SI in (w [kg/m],
    sigma_y [Pa]); the bulletin's product is in lbf for w in lb/ft and sigma_y in psi."""
    return c3 * (weight / LB_PER_FT) * (yield_strength / PSI) * LBF


def cameron_eb702d_psi(
    weight_lb_ft: float,
    yield_psi: float,
    well_psi: float,
    close_area_in2: float,
    closing_ratio: float,
    c3: float,
) -> float:
    """Closing pressure to shear [psi] by :data:`CAMERON_EB702D` (imperial inputs)."""
    if not (close_area_in2 > 0.0 and closing_ratio > 0.0):
        raise ValueError("closing area and closing ratio must be positive")
    return c3 * weight_lb_ft * yield_psi / close_area_in2 + well_psi / closing_ratio


def cameron_eb702d_pressure(
    weight: float,
    yield_strength: float,
    well_pressure: float,
    close_area: float,
    closing_ratio: float,
    c3: float,
) -> float:
    """:func:`cameron_eb702d_psi` in SI: w [kg/m], pressures [Pa], area [m^2] -> [Pa]."""
    return PSI * cameron_eb702d_psi(
        weight / LB_PER_FT,
        yield_strength / PSI,
        well_pressure / PSI,
        close_area / INCH**2,
        closing_ratio,
        c3,
    )


# --------------------------------------------------------------------------- West 2004
# The regression of the West Engineering Services Shear Ram Capabilities Study (for the
# MMS, 2004) as an open-source shear calculator publishes it (secondary; the study's own
# table was not seen):
#
#     F [kip] = C + A 0.577 sigma_eval [ksi] Area [in^2] + B elongation [%] + 2 SD
#
# with the band chosen by the pipe's minimum yield strength and sigma_eval the tensile
# strength, else yield / 0.85, else the grade's maximum yield. Only the 135-200 ksi band's
# constants were found; the others are refused, not guessed. R^2 0.30: the fit explains a
# third of the scatter, so the 2 SD term (153 kip) is most of the margin, and the report
# must show it. The elongation is read as percent (the source does not state it; as a
# fraction the B term would be below 1 kip, which a regression would not keep).


@dataclass(frozen=True)
class WestBand:
    yield_min_ksi: float  # the band by minimum yield strength, lower bound inclusive
    yield_max_ksi: float  # upper bound exclusive
    c_kip: float
    a: float
    b_kip_per_pct: float
    sd_kip: float
    r_squared: float


WEST_2004_BANDS: tuple[WestBand, ...] = (WestBand(135.0, 200.0, -35.11, 0.630, 4.489, 76.69, 0.30),)
WEST_2004_SOURCE = (
    "West Engineering Services, Shear Ram Capabilities Study (MMS, 2004), regression as an "
    "open-source shear calculator publishes it (secondary; the study's table not seen)"
)


@dataclass(frozen=True)
class WestEstimate:
    """The West 2004 regression's shear force and its parts [N]."""

    force: float  # mean fit + 2 SD
    mean_fit: float  # C + A 0.577 sigma_eval Area + B elongation
    two_sd: float
    r_squared: float
    sigma_eval: float  # [Pa]
    sigma_basis: str  # "tensile strength" | "yield / 0.85"
    band: WestBand


def west_2004_shear_force(
    area: float,
    yield_strength: float,
    elongation_pct: float,
    tensile_strength: float | None = None,
) -> WestEstimate:
    """The West 2004 regression (see above), SI in (area [m^2], strengths [Pa]) and out.

    ``sigma_eval``: the tensile strength when given, else minimum yield / 0.85 (the
    source's third choice, the grade's maximum yield, is never reached: the band needs
    the minimum yield). Raises ValueError outside the bands whose constants are known.
    """
    if not (area > 0.0 and yield_strength > 0.0 and elongation_pct >= 0.0):
        raise ValueError("West 2004 needs a positive area and yield, elongation >= 0")
    ys_ksi = yield_strength / PSI / 1e3
    band = next((b for b in WEST_2004_BANDS if b.yield_min_ksi <= ys_ksi < b.yield_max_ksi), None)
    if band is None:
        known = ", ".join(f"{b.yield_min_ksi:g}-{b.yield_max_ksi:g} ksi" for b in WEST_2004_BANDS)
        raise ValueError(
            f"West 2004: no constants for minimum yield {ys_ksi:.4g} ksi (known band: {known}); "
            "the other bands were not found in a public source and are not guessed"
        )
    if tensile_strength:
        sigma, basis = tensile_strength, "tensile strength"
    else:
        sigma, basis = yield_strength / 0.85, "yield / 0.85"
    kip = 1e3 * LBF
    mean = (
        band.c_kip
        + band.a * 0.577 * (sigma / PSI / 1e3) * (area / INCH**2)
        + band.b_kip_per_pct * elongation_pct
    ) * kip
    two_sd = 2.0 * band.sd_kip * kip
    return WestEstimate(mean + two_sd, mean, two_sd, band.r_squared, sigma, basis, band)
