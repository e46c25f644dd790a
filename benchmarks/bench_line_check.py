"""The build's line-model check (compliance/line_model.py): what it costs and what it finds.

Run: ``.venv/bin/python benchmarks/bench_line_check.py [--repeat 3] [--lengths 500 2000]``

For the thesis case with its two 500 m lines (Piping rows 2 and 13) set to each length:
the line number 2T/t of scenario 1 and the opening, the lumped and segmented (N = 8, 16,
32) times, and the median CPU time (``time.process_time``: the machine is shared) of
``--repeat`` solves of each; then the median CPU time of the whole check
(``line_checks``: the N = 16 solves the build adds) over ``--repeat`` calls.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_segmented import cpu as _cpu  # noqa: E402
from bopreport.compliance.line_model import line_checks, line_number  # noqa: E402
from bopreport.simulation.solver import simulate, simulate_times  # noqa: E402
from bopreport.workbook.validate import load_parameters  # noqa: E402
from tests.conftest import make_edited  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--lengths", nargs="*", type=float, default=[500.0, 2000.0])
    ap.add_argument("--segments", nargs="*", type=int, default=[1, 8, 16, 32])
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    for length in args.lengths:
        path = make_edited(
            tmp, cells={"Piping": {"C2": length, "C13": length}}, name=f"L{int(length)}.xlsx"
        )
        params = load_parameters(path).parameters
        for sid in ("scenario_1", "opening"):
            lumped = None
            for n in args.segments:
                p = replace(params, solver=replace(params.solver, line_segments=n))
                cpu, r = _cpu(lambda p=p, sid=sid: simulate_times(p, sid), args.repeat)
                lumped = lumped or r.closing_time
                lam = line_number(params, sid, lumped)
                print(
                    f"{length:6.0f} m {sid:10s} N = {n:2d}: close {r.closing_time:.3f} s, "
                    f"seal {r.seal_time}, 2T/t {lam:.3f}, "
                    f"+{r.closing_time / lumped - 1:.2%}, CPU median {cpu:.2f} s",
                    flush=True,
                )
        results = {sid: simulate(params, sid) for sid in ("scenario_1", "scenario_2", "opening")}
        cpu, _ = _cpu(lambda p=params, r=results: line_checks(p, r, simulate_times), args.repeat)
        print(f"{length:6.0f} m the build's check (line_checks): CPU median {cpu:.2f} s")


if __name__ == "__main__":
    main()
