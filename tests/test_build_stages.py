"""benchmarks/build_stages.py names a stage for every progress line a build announces.

The benchmark reads the build's CPU by stage off those lines; a line it did not know
(a new stage, a reworded message) would silently fold that stage's time into "other",
which the benchmark drops. Expected: every line of a real thesis build maps to one of
the stages the docstring lists.
"""

from __future__ import annotations

import pytest

from benchmarks.build_stages import STAGES, stage_of
from bopreport import pipeline
from tests.conftest import THESIS

KNOWN = {stage for _, stage in STAGES} | {"regulator studies"}


@pytest.mark.slow  # a whole thesis build (about 12 s)
def test_every_line_of_a_thesis_build_has_a_stage():
    lines: list[str] = []
    pipeline.build(THESIS, lines.append)
    assert lines, "the build announced no stage"
    unknown = [line for line in lines if stage_of(line) not in KNOWN]
    assert not unknown, unknown
    seen = {stage_of(line) for line in lines}
    assert {"scenarios", "regulator studies", "uncertainty study"} <= seen, seen


def test_lines_map_to_their_stage():
    assert stage_of("scenario_1: pressure margin") == "regulator studies"
    assert stage_of("scenario_2: closing time at 1500 psi") == "regulator studies"
    assert stage_of("rendering the PDF report") == "PDF"
    assert stage_of("uncertainty: 3 of 32 samples") == "uncertainty study"
    assert stage_of("something new") == "other"
