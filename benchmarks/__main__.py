"""The four speed figures (the build, one solve, the study, the search), as medians and as
ratios to a naive solve.

Run: ``.venv/bin/python -m benchmarks [--repeat 3] [--samples 1000] [--jobs 2]``

1. ``bopreport build input_sheets/thesis_case.xlsx``: wall and CPU seconds of the
   command (its pool workers included), cold: a new process, a new output folder;
   then where a build's CPU goes, by stage, in one new process without the pool
   (``benchmarks.build_stages``), which says what limits the figure.
2. One scenario solve (thesis case, scenario 1, LSODA rtol 1e-4): the full
   ``simulate()`` (Python reference, output series), the studies' lean
   ``simulate_times()``, and the lean solve on the compiled kernel.
3. The uncertainty study with ``--samples`` samples of scenario 1 on ``--jobs``
   processes (the study's own executor and kernel), wall seconds.
4. The minimum-regulator-pressure search of scenario 1: alone (no curve to reuse) and
   with the closing-time curve it reuses (the build's ``regulator_study``), seconds and
   simulations.

The yardstick, measured in the same run: a naive scalar-Python ``solve_ivp`` of the same
case (``Model.rhs`` and ``Model.jac``, LSODA at the same tolerances, one terminal event at
full stroke, no output series). Each figure is also printed as a multiple of it, which
carries across a loaded or a faster machine better than seconds do.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from scipy.integrate import solve_ivp

from bopreport.compliance.limits import governing_limits, horizon
from bopreport.compliance.requirement import break_away_requirement, shear_force
from bopreport.simulation import kernel
from bopreport.simulation.model import Model
from bopreport.simulation.solver import simulate, simulate_times
from bopreport.studies.regulator import minimum_regulator_pressure, regulator_study
from bopreport.studies.uncertainty import uncertainty_study, worker_init
from bopreport.workbook.validate import load_parameters

ROOT = Path(__file__).resolve().parents[1]
WORKBOOK = ROOT / "input_sheets" / "thesis_case.xlsx"
# [s], the goals set for the speed work (docs/history/2026-12-benchmarks.md)
GOALS = {"build": 4.0, "solve": 0.010, "study": 10.0, "search": 0.3}


_FIRST_KERNEL_SOLVE = """
import sys, time
from bopreport.simulation.solver import simulate_times
from bopreport.workbook.validate import load_parameters
params = load_parameters(sys.argv[1]).parameters
t0 = time.perf_counter()
simulate_times(params, kernel=True)
print(time.perf_counter() - t0)
"""


def median_of(fn: Callable[[], object], repeat: int, clock=time.perf_counter) -> float:
    times = []
    for _ in range(repeat):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return statistics.median(times)


def naive_solve(params, t_end: float) -> None:
    """Plain solve_ivp of scenario 1 on the Python model: the yardstick."""
    m = Model(params, "scenario_1")
    s = params.solver

    def closed(t, y):
        return y[0] - m.x_closed

    closed.terminal = True  # type: ignore[attr-defined]
    solve_ivp(
        m.rhs,
        (0.0, t_end),
        m.y0,
        method="LSODA",
        jac=m.jac,
        rtol=s.rtol,
        atol=s.atol_scale * m.scales(),
        events=[closed],
    )


def build_once() -> tuple[float, float]:
    """Wall and CPU seconds of one cold ``bopreport build`` (CPU of its workers too)."""
    with tempfile.TemporaryDirectory() as out:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "bopreport", "build", str(WORKBOOK), "-o", out, "--quiet"],
            check=False,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            env={**os.environ, "MPLBACKEND": "Agg"},
        )
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def line(name: str, seconds: float, naive: float, goal: float | None, extra: str = "") -> None:
    verdict = "" if goal is None else ("  goal met" if seconds <= goal else "  goal NOT met")
    goal_text = "" if goal is None else f" (goal {goal:g} s)"
    ratio = f"{seconds / naive:7.1f}" if seconds >= naive else f"{seconds / naive:7.2f}"
    print(f"  {name:44s} {seconds:9.4f} s = {ratio} x naive{goal_text}{verdict}")
    if extra:
        print(f"  {'':44s} {extra}")


def print_build_stages() -> None:
    """What limits the build: its CPU by stage in one new process (benchmarks.build_stages)."""
    out = subprocess.run(
        [sys.executable, "-m", "benchmarks.build_stages", "--json"],
        check=True,
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    spent = json.loads(out.stdout.strip().splitlines()[-1])
    total = sum(spent.values())
    print(f"  where a build's CPU goes (one process, no pool: {total:.1f} s CPU):")
    for stage, seconds in spent.items():
        print(f"  {'':4s}{stage:40s} {seconds:9.2f} s  {100 * seconds / total:5.1f} %")


def print_solve_split(params, t_end: float, solve: float) -> None:
    """What limits the kernel's solve: its steps and calls, and what a call of the compiled
    RHS and Jacobian costs from Python through numba's dispatcher (an upper bound of
    LSODA's callbacks, which skip the dispatch: docs/model.md section 10, session 5)."""
    times = simulate_times(params, t_end=t_end, kernel=True)
    rec = times.solver
    model = Model(params, "scenario_1")
    rhs, jac = kernel._functions()["rhs"], kernel._functions()["jac"]
    args = kernel.pack(model)
    y = model.y0.copy()
    n = 2000
    per_rhs = median_of(lambda: [rhs(0.0, y, *args) for _ in range(n)], 3, time.process_time)
    per_jac = median_of(lambda: [jac(0.0, y, *args) for _ in range(n)], 3, time.process_time)
    calls = rec["nfev"] * per_rhs / n + rec["njev"] * per_jac / n
    print(f"  {'':4s}{rec['steps']} steps, {rec['nfev']} RHS and {rec['njev']} Jacobian calls; "
          f"a call from Python costs {per_rhs / n * 1e6:.1f} / {per_jac / n * 1e6:.1f} us, "
          f"so the calls are at most {calls * 1e3:.1f} ms of the {solve * 1e3:.1f} ms "
          "(the rest: LSODA's Fortran, its C wrapper and the Python step loop)")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--skip-build", action="store_true")
    args = ap.parse_args()

    params = load_parameters(WORKBOOK).parameters
    applicable, strictest = governing_limits(params)
    t_end = horizon(params, strictest)
    simulate(params, t_end=t_end)  # imports and first calls out of the way
    if kernel.available():
        kernel._functions()  # load (or compile) once, as a worker does
    r = 5 * args.repeat
    naive = median_of(lambda: naive_solve(params, t_end), r, time.process_time)
    print(f"machine: {platform.machine()}, {os.cpu_count()} CPUs, Python "
          f"{platform.python_version()}, load average {os.getloadavg()[0]:.1f}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")  # fmt: skip
    print(f"naive solve_ivp of thesis scenario 1: median {naive * 1e3:.1f} ms CPU of {r}")
    print("figure (median)")

    if not args.skip_build:
        builds = [build_once() for _ in range(args.repeat)]
        wall = statistics.median(b[0] for b in builds)
        cpu = statistics.median(b[1] for b in builds)
        line("build thesis_case (CPU, with workers)", cpu, naive, GOALS["build"])
        line("build thesis_case (wall)", wall, naive, None)
        print_build_stages()
        # the load can change in the minutes the builds take: the solves' ratios use a
        # yardstick measured again just before them
        naive = median_of(lambda: naive_solve(params, t_end), r, time.process_time)
        print(f"naive solve_ivp again, before the solves: median {naive * 1e3:.1f} ms CPU")

    full = median_of(lambda: simulate(params, t_end=t_end), r, time.process_time)
    lean = median_of(lambda: simulate_times(params, t_end=t_end), r, time.process_time)
    line("one solve: simulate() (Python, series)", full, naive, None)
    line("one solve: lean simulate_times() (Python)", lean, naive, None)
    if kernel.available():
        fast = median_of(
            lambda: simulate_times(params, t_end=t_end, kernel=True), r, time.process_time
        )
        line("one solve: lean, compiled kernel", fast, naive, GOALS["solve"])
        print_solve_split(params, t_end, fast)
        # the first kernel solve in a new process loads every entry point from numba's
        # cache (compiles them, 60-120 s, when the cache is cold)
        t0 = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", _FIRST_KERNEL_SOLVE, str(WORKBOOK)],
            check=True,
            capture_output=True,
            text=True,
        )
        print(f"  {'kernel load in a new process (cached)':44s} "
              f"{float(out.stdout):9.3f} s (first kernel solve; "
              f"{time.perf_counter() - t0:.1f} s with the interpreter start)")  # fmt: skip

    study = dataclasses.replace(params.study, samples=args.samples)
    walls, cpus = [], []
    for _ in range(args.repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        with ProcessPoolExecutor(args.jobs, initializer=worker_init) as pool:
            res = uncertainty_study(params, study, ["scenario_1"], applicable, t_end, {}, pool)
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    goal = GOALS["study"] * args.samples / 1000
    name = f"uncertainty: {res.simulations} runs, {args.jobs} processes"
    line(f"{name} (wall)", statistics.median(walls), naive, goal)
    # on a shared machine the workers get less than two cores: their CPU over the jobs
    # is the wall time two free cores would take
    line(f"{name} (CPU / {args.jobs})", statistics.median(cpus) / args.jobs, naive, goal)

    floor = break_away_requirement(params, shear_force(params, "scenario_1"))
    limit = strictest.limit
    made = []

    def search_alone() -> None:
        made.append(minimum_regulator_pressure(params, "scenario_1", limit, floor, t_end)[2])

    alone = median_of(search_alone, args.repeat, time.process_time)
    line("regulator search alone", alone, naive, GOALS["search"], f"{made[-1]} simulations")
    runs: list[int] = []

    def with_curve() -> None:
        m, _ = regulator_study(params, "scenario_1", strictest, t_end)
        runs.append(m.search_simulations + m.search_reused)

    both = median_of(with_curve, args.repeat, time.process_time)
    line(
        "regulator search + closing-time curve",
        both,
        naive,
        None,
        f"{runs[-1]} simulations in all (was 7 + 9 = 16, the top one twice)",
    )


if __name__ == "__main__":
    main()
