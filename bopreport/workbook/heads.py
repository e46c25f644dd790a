"""Rules on the elevation changes of the Piping sheet: the hydrostatic heads they put on
the chambers must be ones a real circuit can have.

Sign convention (parameters.py): ``elevation_change`` is the rise of a run in its line's
flow direction (supply -> SPM valve -> close chamber; open chamber -> SPM valve -> vent).
Static pressures at the chambers with no flow, gauge, as the model sets them up
(simulation/requirement.py uses the same terms):

- closing: close chamber ``p_reg - rho g (dz_supply + dz_close)``, open chamber
  ``p_vent + rho g (dz_open + dz_vent)``;
- opening: open chamber ``p_reg - rho g (dz_supply - dz_open)``, close chamber
  ``p_vent + rho g (dz_vent - dz_close)``.

Three physical facts bound them:

1. a run cannot rise more than it is long (``|dz| <= length``);
2. a liquid column cannot pull a chamber below vacuum (``p >= -P_ATM`` gauge), and no BOP
   part holds more than ``schema.MAX_PRESSURE``;
3. the lines form a loop from the regulator back to the vent, so with no supply pressure
   the heads cannot drive the ram: the net push of the heads across the piston,
   ``-rho g (dz_supply + dz_close + dz_open + dz_vent) - p_vent``, is near zero in a
   consistent circuit (close and open lines join the same valve and operator, so
   ``dz_close = -dz_open``; the vent returns to the unit that holds the regulator, or to
   the sea, whose pressure ``p_vent`` balances the control fluid's column). A net push as
   large as the set point itself closes the ram on the heads alone (an error: it is how
   a -3,000 m close section turned a FAIL into a PASS); one over a tenth of it is said
   (a warning), since it makes the close easier than the supply alone.
"""

from __future__ import annotations

from dataclasses import dataclass

from bopreport.constants import P_ATM, PSI, G
from bopreport.errors import Issue
from bopreport.workbook.cells import fmt
from bopreport.workbook.context import Context
from bopreport.workbook.schema import MAX_PRESSURE

HEAD_WARNING_FRACTION = 0.1  # a net head above this fraction of the set point is said


def rise_within_length(c: Context) -> list[Issue]:
    """Each Piping row rises at most its own length."""
    piping = c.tables["Piping"]
    out = []
    for row, refs in zip(piping.rows, piping.cells, strict=True):
        dz, length = row.get("elevation_change") or 0.0, row.get("length")
        if length is None or abs(dz) <= length:
            continue
        out.append(
            Issue(
                "error",
                f"elevation_change {fmt(dz)} m of '{row.get('segment')}' is more than its "
                f"length {fmt(length)} m (Piping!{refs['length']}): a run cannot rise or "
                "fall more than it is long",
                "Piping",
                refs["elevation_change"],
                "elevation_change",
            )
        )
    return out


@dataclass(frozen=True)
class _Heads:
    rho_g: float
    p_reg: float
    p_vent: float
    dz: dict[str, float]  # line -> total rise (times count)
    cell: dict[str, str]  # line -> the elevation_change cell of its largest rise

    def chambers(self) -> list[tuple[str, str, float, tuple[str, str]]]:
        """(operation, chamber, static pressure [Pa gauge], the lines that set it)."""
        dz, rg = self.dz, self.rho_g
        return [
            ("close", "close", self.p_reg - rg * (dz["supply"] + dz["close"]), ("supply", "close")),
            ("close", "open", self.p_vent + rg * (dz["open"] + dz["vent"]), ("open", "vent")),
            ("open", "open", self.p_reg - rg * (dz["supply"] - dz["open"]), ("supply", "open")),
            ("open", "close", self.p_vent + rg * (dz["vent"] - dz["close"]), ("close", "vent")),
        ]

    def where(self, lines: tuple[str, ...]) -> str | None:
        """The elevation_change cell of the largest rise among ``lines``."""
        line = max(lines, key=lambda n: abs(self.dz[n]))
        return self.cell.get(line)

    def net_push(self, operation: str) -> float:
        """What the heads push across the piston with no supply pressure [Pa]."""
        sign = 1.0 if operation == "close" else -1.0
        dz = self.dz
        loop = dz["supply"] + sign * (dz["close"] + dz["open"]) + dz["vent"]
        return -self.rho_g * loop - self.p_vent

    def rises(self) -> str:
        return ", ".join(f"{line} {fmt(v)} m" for line, v in self.dz.items())


def _heads(c: Context) -> _Heads | None:
    """The heads, or None when a value they need is missing or Piping has an error."""
    piping = c.tables["Piping"]
    rho, p_reg = c.get("Fluid", "density"), c.get("Supply", "regulator_pressure")
    if rho is None or p_reg is None or not piping.present or piping.echo is None:
        return None
    if any(i.sheet == "Piping" and i.severity == "error" for i in c.issues):
        return None  # one root cause, one error: the row at fault is reported already
    dz = {"supply": 0.0, "close": 0.0, "open": 0.0, "vent": 0.0}
    cell: dict[str, str] = {}
    biggest: dict[str, float] = {}
    for row, refs in zip(piping.rows, piping.cells, strict=True):
        rise = (row.get("elevation_change") or 0.0) * row["count"]
        dz[row["line"]] += rise
        if abs(rise) >= biggest.get(row["line"], -1.0):
            biggest[row["line"]] = abs(rise)
            cell[row["line"]] = refs["elevation_change"]
    depth = c.get("Project", "water_depth") or 0.0
    subsea = c.get("Project", "stack_type") == "subsea"
    sea = subsea and c.get("Supply", "vent_location") == "sea"
    p_vent = (c.get("Fluid", "seawater_density") or 0.0) * G * depth if sea else 0.0
    return _Heads(rho * G, p_reg, p_vent, dz, cell)


def chamber_pressures_physical(c: Context) -> list[Issue]:
    """No chamber below vacuum or above what a BOP holds; a close or open that the
    supply cannot lift to its chamber is said."""
    h = _heads(c)
    if h is None:
        return []
    out = []
    for operation, chamber, p, lines in h.chambers():
        where = h.where(lines)
        what = (
            f"during the {operation}, the {chamber} chamber's static pressure would be "
            f"{p / PSI:.0f} psi gauge (regulator_pressure {c.show('Supply', 'regulator_pressure')}"
            f"; rises: {h.rises()})"
        )
        if p < -P_ATM:
            message = (
                f"{what}: below vacuum ({-P_ATM / PSI:.1f} psi gauge), which a liquid column "
                "cannot pull; check the elevation changes and their sign (positive: the run "
                "rises in its line's flow direction)"
            )
        elif p > MAX_PRESSURE:
            message = f"{what}: more than {MAX_PRESSURE / PSI:,.0f} psi, which no BOP part holds"
        elif p <= 0.0 and chamber == operation:
            out.append(
                Issue(
                    "warning",
                    f"{what}: the supply cannot lift the fluid to the chamber, so the ram "
                    f"will not {operation}",
                    "Piping",
                    where,
                    "elevation_change",
                )
            )
            continue
        else:
            continue
        if all(i.cell != where or i.severity != "error" for i in out):  # one cause, one error
            out.append(Issue("error", message, "Piping", where, "elevation_change"))
    return out


def heads_do_not_drive_the_ram(c: Context) -> list[Issue]:
    """With no supply pressure the heads must not close (or open) the ram."""
    h = _heads(c)
    if h is None or any(i.sheet == "Piping" and i.severity == "error" for i in c.issues):
        return []
    for operation in ("close", "open"):
        push = h.net_push(operation)
        if push <= HEAD_WARNING_FRACTION * h.p_reg:
            continue
        what = (
            f"the hydrostatic heads alone push the ram to {operation} with {push / PSI:.0f} "
            f"psi (rises: {h.rises()}"
            + (f"; vent at the sea, {h.p_vent / PSI:.0f} psi" if h.p_vent else "")
            + ")"
        )
        where = h.where(("supply", "close", "open", "vent"))
        if push >= h.p_reg:
            return [
                Issue(
                    "error",
                    f"{what}, as much as regulator_pressure "
                    f"{c.show('Supply', 'regulator_pressure')}: the ram would {operation} with "
                    "no supply at all. The lines run from the regulator to the vent, so their "
                    "rises nearly cancel (close and open lines join the same valve and "
                    "operator); check the elevation changes and their sign",
                    "Piping",
                    where,
                    "elevation_change",
                )
            ]
        return [
            Issue(
                "warning",
                f"{what}: {push / h.p_reg:.0%} of the regulator pressure, which the result "
                "includes; check the elevations if the lines do not really fall that much "
                "more than they rise",
                "Piping",
                where,
                "elevation_change",
            )
        ]
    return []
