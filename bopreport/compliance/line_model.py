"""Which line model a build may trust: the line number, and a coarse segmented check.

The lumped lines (``Solver.line_segments = 1``, the default) treat each line as a rigid
column: they carry no pressure wave. The error that makes depends on how long a wave takes
to cross the circuit and come back against how long the operation lasts, the *line
number*

    Lambda = 2 T / t,   T = max(T_supply + T_pressurised, T_return + T_vent),
    T_line = sum over its segments of L_i / c_i,   c_i = sqrt(K_eff,i / rho)

(K_eff the liquid's bulk modulus in series with the wall's, as the segmented model has it;
t the lumped closing or opening time). docs/model.md, "Which line model a build trusts",
gives the measured error against Lambda: on the thesis circuit with its 500 m lines scaled
from 50 to 2,000 m, the lumped time is early by at most ``ERROR_PER_LINE_NUMBER`` x
Lambda, and the short-line examples (Lambda < 0.02) move by 0.25 % or less.

So where Lambda <= ``LINE_NUMBER_THRESHOLD`` the lumped error is below ``TOLERANCE`` and
the lumped result stands. Above it the build runs each timed scenario once more with
``CHECK_SEGMENTS`` cells per line (about 1 s a solve on 2,000 m lines) and compares: a
lumped closing, seal or opening time earlier than the segmented one by more than
``TOLERANCE`` is a plain warning (terminal, page 1, results.json), with both figures, and
a check that passes on the lumped time but not on the segmented one is named as failing.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from bopreport.errors import SimulationError
from bopreport.hydraulics.compliance import wave_speed
from bopreport.outcome import Check
from bopreport.parameters import Line, Parameters
from bopreport.simulation.line_cells import wall_modulus
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import OPENING

# How early the lumped time may be against the segmented one before the build says so:
# more than three times the N = 16 check's own discretisation error (16 -> 32 moved the
# thesis and 2,000 m times by 0.1-0.5 %, docs/model.md), and small against the margins a
# verdict rests on.
TOLERANCE = 0.02
# Measured: lumped error / Lambda, largest over the thesis circuit with its 500 m lines at
# 50-2,000 m and the shipped examples (0.58, the 50 m close), rounded up (docs/model.md,
# "Which line model a build trusts").
ERROR_PER_LINE_NUMBER = 0.6
# At or below this the measured bound ERROR_PER_LINE_NUMBER x Lambda is within TOLERANCE.
LINE_NUMBER_THRESHOLD = TOLERANCE / ERROR_PER_LINE_NUMBER
CHECK_SEGMENTS = 16  # 16 -> 32 moved the thesis and 2,000 m times by <= 0.5 % (docs/model.md)


def travel_time(line: Line, bulk_modulus: float, density: float) -> float:
    """One-way wave travel time [s] through a line: sum of L_i / c_i over its segments."""
    # a segment's length already holds its row's count
    return sum(
        seg.length / wave_speed(bulk_modulus, density, wall_modulus(seg)) for seg in line.segments
    )


def round_trip(params: Parameters, scenario: str) -> float:
    """2 T [s]: there and back over the longer of the pressurised and the return path."""
    circ, fl = params.circuit, params.fluid

    def t(line: Line) -> float:
        return 0.0 if line.is_empty else travel_time(line, fl.bulk_modulus, fl.density)

    pressed, ret = (circ.open, circ.close) if scenario == OPENING else (circ.close, circ.open)
    return 2.0 * max(t(circ.supply) + t(pressed), t(ret) + t(circ.vent))


def line_number(params: Parameters, scenario: str, time: float) -> float:
    """Lambda = 2 T / t of one operation that took ``time`` seconds."""
    return round_trip(params, scenario) / time


@dataclass(frozen=True)
class LineCheck:
    """One scenario's lumped times against the coarse segmented run."""

    scenario: str
    line_number: float
    segments: int | None  # None: Lambda at or below the threshold, no segmented run
    lumped: dict[str, float]  # quantity (closing_time, seal_time) -> s
    segmented: dict[str, float | None]
    message: str | None = None  # why the segmented run gave nothing

    def early(self) -> dict[str, float]:
        """quantity -> how much earlier the lumped time is (a fraction), where > TOLERANCE."""
        out = {}
        for q, lum in self.lumped.items():
            seg = self.segmented.get(q)
            if seg is not None and lum > 0 and (seg - lum) / lum > TOLERANCE:
                out[q] = (seg - lum) / lum
        return out


def line_checks(
    params: Parameters, results: dict[str, Result], simulate_times: Callable[..., Any]
) -> list[LineCheck]:
    """Lambda of each scenario that has a time; the segmented check where it is above the
    threshold. Nothing when the build already runs segmented lines. ``simulate_times`` is
    :func:`bopreport.simulation.solver.simulate_times`, passed in by the pipeline (the
    solver's module imports compliance, so compliance may not import it back)."""
    if params.solver.line_segments > 1:
        return []
    seg_params = dataclasses.replace(
        params, solver=dataclasses.replace(params.solver, line_segments=CHECK_SEGMENTS)
    )
    out = []
    for sid, r in results.items():
        if r.closing_time is None or not r.closing_time > 0.0:
            continue  # stalled: no time to be early
        lam = line_number(params, sid, r.closing_time)
        lumped = {"closing_time": r.closing_time}
        if r.seal_time is not None:
            lumped["seal_time"] = r.seal_time
        if lam <= LINE_NUMBER_THRESHOLD:
            out.append(LineCheck(sid, lam, None, lumped, {}))
            continue
        try:
            s = simulate_times(seg_params, sid)
        except SimulationError as exc:
            out.append(LineCheck(sid, lam, CHECK_SEGMENTS, lumped, {}, str(exc)))
            continue
        seg = {"closing_time": s.closing_time, "seal_time": s.seal_time}
        out.append(LineCheck(sid, lam, CHECK_SEGMENTS, lumped, seg))
    return out


_WORDS = {"closing_time": "close", "seal_time": "seal"}


def _pc(fraction: float, digits: int = 1) -> str:
    return f"{100.0 * fraction:.{digits}f} %"


PREFIX = "lines"  # the warnings' group on the terminal; page 1 has page_one_line


def _failed(checks: Iterable[Check], scenario: str, quantity: str, seg: float) -> list[Check]:
    """The checks of ``scenario`` on ``quantity`` that pass but that ``seg`` would fail."""
    return [
        c
        for c in checks
        if c.scenario == scenario
        and ("closing_time" if c.quantity == "closing_time" else "seal_time") == quantity
        and c.passed
        and seg > c.limit
    ]


def lumped_line_warnings(
    params: Parameters, checks: Iterable[Check], lines: Iterable[LineCheck] = ()
) -> tuple[str, ...]:
    """One build warning per lumped time earlier than the segmented check's by more than
    TOLERANCE (naming a check it passes that the segmented time fails), and per scenario
    whose segmented check could not run; none when the build runs segmented lines."""
    if params.solver.line_segments > 1:
        return ()
    checks = list(checks)
    out = []
    for lc in lines:
        why = f"line number 2T/t {lc.line_number:.2f} > {LINE_NUMBER_THRESHOLD:.3f}"
        if lc.message is not None:
            out.append(
                f"{PREFIX}: {lc.scenario}: the lumped times are unchecked ({why}): the "
                f"segmented check (N = {lc.segments}) did not run: {lc.message}"
            )
            continue
        for q, frac in lc.early().items():
            what = "time" if lc.scenario == OPENING else _WORDS[q]
            seg = lc.segmented[q]
            assert seg is not None
            failed = _failed(checks, lc.scenario, q, seg)
            fails = (
                " and FAILS "
                + ", ".join(f"{c.standard} {c.clause} ({c.limit:g} s)" for c in failed)
                if failed
                else ""
            )
            out.append(
                f"{PREFIX}: {lc.scenario} {what} {lc.lumped[q]:.2f} s is OPTIMISTIC: segmented "
                f"lines (N = {lc.segments}) give {seg:.2f} s, at least {_pc(frac, 2)} later{fails} "
                f"(tolerance {_pc(TOLERANCE, 0)}; {why}); the lumped time is reported, "
                f"Solver.line_segments = {2 * CHECK_SEGMENTS} gives the converged one"
            )
    return tuple(out)


def page_one_line(
    params: Parameters, checks: Iterable[Check], lines: Iterable[LineCheck]
) -> str | None:
    """The verdict box's line, where the segmented check changes a check's outcome or
    could not run: each optimistic time with the segmented one and the check it fails;
    None otherwise (then :func:`cell_notes` marks the times in page 1's tables, which
    costs no line on a full page)."""
    if params.solver.line_segments > 1:
        return None
    checks = list(checks)
    items, unchecked = [], []
    for lc in lines:
        if lc.message is not None:
            unchecked.append(lc.scenario)
        for q, frac in lc.early().items():
            what = "time" if lc.scenario == OPENING else _WORDS[q]
            seg = lc.segmented[q]
            assert seg is not None
            fails = "".join(
                f", FAILS {c.standard} {c.clause} ({c.limit:g} s)"
                for c in _failed(checks, lc.scenario, q, seg)
            )
            items.append(
                f"{lc.scenario} {what} {lc.lumped[q]:.2f} s (segmented {seg:.2f} s, "
                f"+{_pc(frac)}{fails})"
            )
    if unchecked:
        items.append(f"{', '.join(unchecked)} unchecked (the segmented run failed)")
    if not unchecked and not any("FAILS" in i for i in items):
        return None
    return (
        f"lumped times optimistic beyond {_pc(TOLERANCE, 0)}: "
        + "; ".join(items)
        + f"; Solver.line_segments = {2 * CHECK_SEGMENTS} for the converged times."
    )


def cell_notes(params: Parameters, lines: Iterable[LineCheck]) -> dict[tuple[str, str], str]:
    """(scenario, "closing_time" | "seal_time") -> the note beside a lumped time in the
    report's tables where the segmented check found it early beyond the tolerance:
    ``OPTIMISTIC: 4.93 s with segmented lines, +2.0 %``."""
    if params.solver.line_segments > 1:
        return {}
    return {
        (lc.scenario, q): (
            f"OPTIMISTIC: {lc.segmented[q]:.2f} s with segmented lines, +{_pc(frac)}"
        )
        for lc in lines
        for q, frac in lc.early().items()
    }
