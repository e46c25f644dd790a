"""Where a cold build's CPU goes: the thesis build in one new process, by stage.

Run: ``MPLBACKEND=Agg .venv/bin/python -m benchmarks.build_stages [--json]``

The stages are read off the build's own progress lines (``pipeline.build`` and
``pipeline.write_outputs`` announce each stage as it starts), timed with the process's
CPU clock, and grouped: imports, reading and validating, the scenarios' simulations, the
regulator studies (margins and closing-time curves), the uncertainty study, the
measurements (acceptance runs and calibration), the assessment, the figures, the PDF
(WeasyPrint; the outputs' writing is in it too). Everything runs in this one process
(no pool), so the sum is the build's CPU without the pool's overhead; ``python -m
benchmarks`` prints it under the build figure as "what limits it".
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

T0 = time.process_time()

from bopreport import pipeline  # noqa: E402  (its import is the first stage)

WORKBOOK = Path(__file__).resolve().parents[1] / "input_sheets" / "thesis_case.xlsx"

# the build's progress lines (their prefixes) -> stage
STAGES = (
    ("reading and validating", "read and validate"),
    ("simulating", "scenarios"),
    ("assessing", "assess"),
    ("line model", "line model check"),
    ("uncertainty", "uncertainty study"),
    ("comparing with", "measurements"),
    ("calibration", "measurements"),
    ("drawing the plots", "figures"),
    ("rendering the PDF", "PDF"),
)
REGULATOR = (
    "pressure margin",
    "minimum regulator pressure",
    "closing time at",
    "closing-time curve",
)


def stage_of(line: str) -> str:
    text = str(line)
    if any(word in text for word in REGULATOR):
        return "regulator studies"
    for prefix, stage in STAGES:
        if text.startswith(prefix):
            return stage
    return "other"


def profile(workbook: Path = WORKBOOK) -> dict[str, float]:
    """CPU seconds by stage of one build of ``workbook`` in this process."""
    spent: dict[str, float] = {"imports": time.process_time() - T0}
    current = ["imports"]
    mark = [time.process_time()]

    def progress(line: str) -> None:
        now = time.process_time()
        spent[current[0]] = spent.get(current[0], 0.0) + now - mark[0]
        current[0], mark[0] = stage_of(line), now

    build = pipeline.build(workbook, progress)
    with tempfile.TemporaryDirectory() as out:
        pipeline.write_outputs(build, Path(out) / "thesis_case", progress)
    progress("done")
    spent.pop("other", None)
    return spent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print the stages as JSON")
    args = ap.parse_args()
    spent = profile()
    if args.json:
        print(json.dumps(spent))
        return 0
    total = sum(spent.values())
    for stage, seconds in spent.items():
        print(f"  {stage:20s} {seconds:7.2f} s CPU  {100 * seconds / total:5.1f} %")
    print(f"  {'all':20s} {total:7.2f} s CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
