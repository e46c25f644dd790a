"""Cross-key rules on the OEM's figures: its closing ratio and fluid volumes against the
geometry, and the Cameron EB 702 D constants of the shear method.

Split from rules.py by concern, in its style: each rule is a small function of the
:class:`~bopreport.workbook.context.Context`, naming both values with their cells.
"""

from __future__ import annotations

import math

from bopreport import parameters as P
from bopreport.errors import Issue
from bopreport.hydraulics.shear import eb702d_c3
from bopreport.workbook.context import Context

# A catalog prints ratios to 0.1 and volumes to 0.1 gal, and a workbook's diameters are
# rounded too: 5 % is well above that (a 13-5/8 in Type U's 7.0:1 read from 3 mm-rounded
# diameters is within 1 %), and well below what a wrong diameter or data sheet gives (a
# 14 in piston entered for a 14.5 in one is 7 % in area).
OEM_TOLERANCE = 0.05


def _geometry(c: Context) -> P.Cylinder | None:
    """The cylinder as entered, None when a dimension did not convert or is impossible."""
    v = c.values("Cylinder")
    needed = ("piston_diameter", "rod_diameter", "stroke")
    if any(not isinstance(v.get(k), float) or not v[k] > 0.0 for k in needed):
        return None
    cyl = P.Cylinder(
        v["piston_diameter"],
        v["rod_diameter"],
        v["stroke"],
        1.0,
        tail_rod_diameter=v.get("tail_rod_diameter") or 0.0,
        operator_count=v.get("operator_count") or 1,
    )
    try:
        fits = cyl.rod_diameter < cyl.piston_diameter and cyl.close_area > 0.0
    except OverflowError:  # an absurd size (1e308 m): its range error is the message
        return None
    if not fits:
        return None  # reported by rod_inside_piston / tail_rod_inside_piston
    return cyl


def _cylinder_cells(c: Context, *keys: str) -> str:
    return ", ".join(f"{k} {c.show('Cylinder', k)} ({c.at('Cylinder', k)})" for k in keys)


def geometry_matches_oem(c: Context) -> list[Issue]:
    """The OEM's closing ratio and gallons to close / open against the geometry: a
    warning beyond :data:`OEM_TOLERANCE`, naming both. The model uses the geometry."""
    cyl = _geometry(c)
    if cyl is None:
        return []
    n = cyl.operator_count
    tail = ("tail_rod_diameter",) if cyl.tail_rod_diameter > 0.0 else ()
    checks = (
        ("closing_ratio", cyl.closing_ratio, "close area / rod area", ("rod_diameter", *tail)),
        (
            "close_volume",
            cyl.close_area * cyl.stroke * n,
            f"close area x stroke x operator_count {n}",
            (*tail, "stroke"),
        ),
        (
            "open_volume",
            cyl.open_area * cyl.stroke * n,
            f"open area x stroke x operator_count {n}",
            ("rod_diameter", "stroke"),
        ),
    )
    out = []
    for key, geometric, how, also in checks:
        oem = c.get("Cylinder", key)
        if oem is None or not math.isfinite(geometric) or geometric <= 0.0:
            continue
        gap = oem / geometric - 1.0
        if abs(gap) <= OEM_TOLERANCE:
            continue
        shown = _shown_like(c, key, geometric)
        cells = _cylinder_cells(c, "piston_diameter", *also)
        out.append(
            c.issue(
                "warning",
                "Cylinder",
                key,
                f"{c.named('Cylinder', key)} (OEM) differs by {gap:+.1%} from the geometry's "
                f"{shown} ({how}; {cells}): more than {OEM_TOLERANCE:.0%}; check the "
                "diameters, the stroke and the data sheet (the model uses the geometry)",
            )
        )
    return out


def _shown_like(c: Context, key: str, value: float) -> str:
    """``value`` [SI] in the unit the user gave ``key`` in (the OEM figure's own unit)."""
    original = c.params["Cylinder"].values[key]
    c.params["Cylinder"].values[key] = value
    try:
        return c.show("Cylinder", key)
    finally:
        c.params["Cylinder"].values[key] = original


# ------------------------------------------------------------------------------ shear


def eb702d_constants(c: Context) -> list[Issue]:
    """shear_method cameron_eb702d has a C3 it can stand behind: the table's row for the
    ram type and grade, or an entered oem_c3 with the bulletin revision it comes from."""
    v = c.values("DrillPipe")
    if not v.get("present") or v.get("shear_method") != "cameron_eb702d":
        return []
    if v.get("oem_c3") is not None:
        if (v.get("shear_bulletin_revision") or "").strip():
            return []
        return c.error(
            "DrillPipe",
            "shear_bulletin_revision",
            f"shear_bulletin_revision is required with an entered "
            f"{c.other('DrillPipe', 'oem_c3')} for shear_method cameron_eb702d: C3 differs "
            "between revisions of the bulletin (ISR S-135: 0.18 vs 0.19), so the report must "
            "say which one the value is from",
        )
    if c.reported("DrillPipe", "oem_ram_type", "grade", "shear_bulletin_revision"):
        return []
    pipe = _c3_inputs(v)
    try:
        eb702d_c3(pipe)
    except (KeyError, ValueError) as exc:
        return c.error(
            "DrillPipe",
            "oem_ram_type",
            f"shear_method cameron_eb702d with oem_c3 blank: {exc.args[0]} (grade at "
            f"{c.at('DrillPipe', 'grade')})",
        )
    return []


def _c3_inputs(v: dict) -> P.DrillPipe:
    return P.DrillPipe(
        True,
        grade=v.get("grade") or "",
        oem_ram_type=v.get("oem_ram_type") or "",
        shear_bulletin_revision=v.get("shear_bulletin_revision") or "",
    )


RULES = (geometry_matches_oem, eb702d_constants)
