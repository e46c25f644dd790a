"""A warning when a passing check is closer to its limit than the lumped line model's
error (the lines as rigid columns against the wave-carrying segmented model).

The lumped lines (``Solver.line_segments = 1``, the default) ignore the pressure waves
and the wall compliance of the segmented model. Converged segmented runs of the shipped
examples (docs/model.md, "Segmented lines") moved the times by up to +7.2 % (the thesis
case's opening; its closing +2.8 %, the short-line examples <= 0.24 %). The segmented
model costs 350-430 x a lumped solve on the thesis lines, too much to run in every
build, so a time that passes by less than that error is flagged rather than trusted.
"""

from __future__ import annotations

from collections.abc import Iterable

from bopreport.outcome import Check
from bopreport.parameters import Parameters

# The largest move of a time from the lumped to the converged segmented model measured on
# the shipped examples (+7.2 %), rounded up: a time within it of its limit may fail.
LUMPED_LINE_ERROR = 0.10
SEGMENTS_TO_CONFIRM = 32  # the N at which the thesis case converged to 0.1 %


def lumped_line_warning(params: Parameters, checks: Iterable[Check]) -> str | None:
    """A build warning naming the passing checks whose time, made 10 % longer, would
    exceed the limit, when the lines are lumped; None otherwise."""
    if params.solver.line_segments > 1:
        return None
    close = [
        c
        for c in checks
        if c.passed and c.value is not None and c.value * (1.0 + LUMPED_LINE_ERROR) > c.limit
    ]
    if not close:
        return None
    names = "; ".join(
        f"{c.scenario} {c.standard} {c.clause}: {c.value:.2f} s against {c.limit:g} s"
        for c in close
    )
    return (
        f"line model: {names} passes by less than the lumped lines' error "
        f"(up to {LUMPED_LINE_ERROR:.0%} on the shipped examples); confirm with "
        f"Solver.line_segments = {SEGMENTS_TO_CONFIRM}"
    )
