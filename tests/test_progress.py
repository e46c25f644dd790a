"""The build's progress where nobody watches a terminal: a log (stdout and stderr sent to
a file) gets one line per stage with the time since the build started, a study's count
now and then, and the whole time at the end; a terminal gets rich's bar with counts.

Expected stages: the ones bopreport.pipeline.build and write_outputs announce for the
surface example (one closing scenario, the opening, its regulator study, an Uncertainty
and a Measurements sheet), in the order the pipeline runs them.
"""

from __future__ import annotations

import io
import re
import subprocess
from pathlib import Path

from bopreport.cli.progress import _StudyProgress
from bopreport.studies import Count
from tests.conftest import cli_command

ROOT = Path(__file__).resolve().parents[1]
LINE = re.compile(r"^  +(?P<t>\d+\.\d) s  (?P<what>.+)$")
STAGES = (
    "reading and validating the workbook",
    "simulating scenario_1",
    "simulating opening",
    "scenario_1: pressure margin",
    "uncertainty: ",
    "comparing with 3 measured run(s)",
    "assessing the results",
    "drawing the plots",
    "rendering the PDF report",
    "surface_13_5_8_10k.xlsx built",
)


def test_a_build_into_a_file_shows_every_stage_with_its_time(tmp_path: Path) -> None:
    log = tmp_path / "build.log"
    with log.open("w") as out:
        run = subprocess.run(
            [
                *cli_command(),
                "build",
                str(ROOT / "input_sheets" / "surface_13_5_8_10k.xlsx"),
                "-o",
                str(tmp_path / "out"),
                "--samples",
                "4",
            ],
            stdout=out,
            stderr=subprocess.STDOUT,
            timeout=1200,
        )
    text = log.read_text(encoding="utf-8")
    assert run.returncode == 0, text
    timed = [m for line in text.splitlines() if (m := LINE.match(line))]
    said = [m["what"] for m in timed]
    where = []
    for stage in STAGES:
        hits = [i for i, what in enumerate(said) if what.startswith(stage) or what.endswith(stage)]
        assert hits, (stage, said)
        where.append(hits[0])
    assert where == sorted(where), said  # in the pipeline's order
    times = [float(m["t"]) for m in timed]
    assert times == sorted(times) and times[0] < 60.0, times
    # the stage lines come before the results the build prints
    assert text.index("rendering the PDF report") < text.index("PASS ->")


def test_a_study_prints_its_count_now_and_then_off_a_terminal(monkeypatch) -> None:
    """40 samples, one each 0.5 s: the first, one per LINE_EVERY (5 s) and the last."""
    clock = iter(float(t) / 2 for t in range(1000))
    monkeypatch.setattr("bopreport.cli.progress.time.monotonic", lambda: next(clock))
    log = io.StringIO()
    p = _StudyProgress(terminal=False, quiet=False, log=log)
    p("simulating scenario_1")
    for done in range(1, 41):
        p(Count(f"uncertainty: {done} of 40 samples", done, 40))
    p.finish()
    lines = log.getvalue().splitlines()
    counts = [line for line in lines if "samples" in line]
    # t = 1.0 s (first), then every 5 s: 6.0, 11.0, 16.0 s, and the 40th at 20.5 s
    assert [c.split(" s  ")[0].strip() for c in counts] == ["1.0", "6.0", "11.0", "16.0", "20.5"]
    assert lines[0] == "     0.5 s  simulating scenario_1"
    assert lines[-1] == "    21.0 s  done"


def test_quiet_prints_nothing() -> None:
    log = io.StringIO()
    p = _StudyProgress(terminal=False, quiet=True, log=log)
    p("simulating scenario_1")
    p(Count("uncertainty: 1 of 2 samples", 1, 2))
    p.finish()
    assert log.getvalue() == ""


def test_a_terminal_gets_a_bar_with_counts() -> None:
    """On a terminal the Count's done/total goes to rich's task (the bar and 'n/N')."""
    p = _StudyProgress(terminal=True, quiet=False, log=io.StringIO())
    try:
        p("simulating scenario_1")
        p(Count("uncertainty: 3 of 8 samples", 3, 8))
        task = p.bar.tasks[0]
        assert (task.completed, task.total, task.fields["count"]) == (3, 8, "3/8")
        p("assessing the results")
        task = p.bar.tasks[0]
        assert task.total is None and task.fields["count"] == ""
    finally:
        p.stop()
