"""Segmented lines on the three shipped examples, and the energy budget
of the lumped model's face-impedance term.

Run: ``.venv/bin/python benchmarks/bench_segmented.py [--repeat 3] [--examples thesis_case]``

For each example: N by the convergence rule (double N from 2 until scenario 1's closing
time moves < 0.1 %, :func:`bopreport.simulation.segmented.converged_segments`), the
closing and seal times of every scenario the example runs, lumped against segmented at
that N, and the cost of one solve: the median CPU time (``time.process_time``: the
machine is shared) of ``--repeat`` solves of scenario 1 each (the other scenarios once,
the lumped ones at least 3 times), and their ratio. Then, for the thesis
close, the work the face-impedance term does on the piston (positive and negative parts),
of the lumped model and of the segmented model at the converged N.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bopreport.simulation import solver as S  # noqa: E402
from bopreport.simulation.model import Model  # noqa: E402
from bopreport.simulation.segmented import SegmentedModel, converged_segments  # noqa: E402
from bopreport.workbook.validate import load_parameters  # noqa: E402

EXAMPLES = ("thesis_case", "subsea_18_3_4_15k", "surface_13_5_8_10k")


def with_n(params, n: int, wall: float = 1200.0):
    return replace(params, solver=replace(params.solver, line_segments=n, max_wall_time=wall))


def scenarios(params) -> list[str]:
    out = ["scenario_1"]
    if params.drill_pipe.present:
        out.append("scenario_2")
    return [*out, "opening"]


def cpu(fn, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.process_time()
        out = fn()
        times.append(time.process_time() - t0)
    return statistics.median(times), out


def face_work(model, t: np.ndarray, Y: np.ndarray) -> tuple[float, float, float]:
    """Work [J] on the pistons (N operators) of the face term, + and - parts, and of the
    whole pressure force, from the states Y at times t (trapezoid)."""
    p_face, p_all = [], []
    for i, ti in enumerate(t):
        y = Y[:, i]
        s = y.tolist()
        _, Qb, Qc, _ = model._flows(float(ti), s)
        F = model.face_force(s[1], s[2], s[3], Qb, Qc)
        F0 = s[2] * model.Ac - s[3] * model.Ao + model.p_amb * model.At
        p_face.append((F - F0) * s[1] * model.N)  # F toward closing, v closing speed
        p_all.append(F * s[1] * model.N)
    pf = np.array(p_face)
    pos = float(np.trapezoid(np.clip(pf, 0.0, None), t))
    neg = float(np.trapezoid(np.clip(pf, None, 0.0), t))
    return pos, neg, float(np.trapezoid(np.array(p_all), t))


def energy(params, n: int | None, face: bool = True) -> tuple[float, float, float, float]:
    """(closing time, face work +, face work -, pressure work to the close) of scenario 1."""
    sc = "scenario_1"
    model = Model(params, sc) if n is None else SegmentedModel(params, sc, n, face)
    settings = params.solver
    atol = settings.atol_scale * model.scales()
    counter = S._Counter(model.rhs, settings.max_rhs_evaluations, 1200.0, None)
    run = S._Run(model, S.get_scenario("scenario_1"), counter, settings.rtol, atol, "LSODA")
    run.integrate(30.0)
    tc = run.closing_time
    t = np.linspace(0.0, tc, 20001)
    Y = run._evaluate(t)
    return (tc, *face_work(model, t, Y))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--examples", nargs="*", default=list(EXAMPLES))
    ap.add_argument("--n-max", type=int, default=64)
    args = ap.parse_args()
    for name in args.examples:
        params = load_parameters(ROOT / "input_sheets" / f"{name}.xlsx").parameters

        def closing(n: int, params=params) -> float | None:
            return S.simulate(with_n(params, n), "scenario_1").closing_time

        n, tried = converged_segments(closing, n_max=args.n_max)
        print(f"## {name}: N = {n}; tried " + ", ".join(f"{k}: {t:.4f} s" for k, t in tried))
        refined = with_n(params, n)
        for sc in scenarios(params):
            # the cost on scenario 1 (median of --repeat); the other scenarios once
            k = args.repeat if sc == "scenario_1" else 1
            c0, r0 = cpu(lambda sc=sc, p=params: S.simulate(p, sc), max(k, 3))
            c1, r1 = cpu(lambda sc=sc, p=refined: S.simulate(p, sc), k)
            print(
                f"{name} {sc}: lumped close {r0.closing_time} seal {r0.seal_time}"
                f" ({r0.termination}); N={n} close {r1.closing_time} seal {r1.seal_time}"
                f" ({r1.termination}); cpu {c0:.3f} s vs {c1:.3f} s, ratio {c1 / c0:.1f}"
                f" (nfev {r0.solver['nfev']} vs {r1.solver['nfev']}, {r1.solver['method']})",
                flush=True,
            )
        if name == "thesis_case":
            for label, nn, face in (("lumped", None, True), (f"N={n}", n, True)):
                tc, pos, neg, W = energy(params, nn, face)
                print(
                    f"face work {label}: close {tc:.4f} s, +{pos / 1e3:.3f} kJ,"
                    f" {neg / 1e3:.3f} kJ, pressure work {W / 1e3:.3f} kJ",
                    flush=True,
                )


if __name__ == "__main__":
    main()
