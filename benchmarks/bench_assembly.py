"""Python RHS and Jacobian: the model's own (simulation.model) against the kernel's
assembly run uncompiled (simulation.kernel before numba), on the thesis case.

Run: ``.venv/bin/python -m benchmarks.bench_assembly [--repeat 7] [--calls 2000]``

Prints the median over ``--repeat`` runs of ``--calls`` calls (us a call) of each, on
the same states in the same process, and the ratio of the kernel assembly to the model
(the baseline measured in the same run). The figures are in simulation/kernel.py's
docstring: why the Python model keeps its own assembly.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from bopreport.simulation import kernel
from bopreport.simulation.model import Model
from bopreport.workbook.validate import load_parameters

WORKBOOK = Path(__file__).resolve().parents[1] / "input_sheets" / "thesis_case.xlsx"


def _per_call(fn, states, calls: int) -> float:
    t0 = time.perf_counter()
    for i in range(calls):
        t, y = states[i % len(states)]
        fn(t, y)
    return (time.perf_counter() - t0) / calls * 1e6


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--calls", type=int, default=2000)
    a = ap.parse_args()
    m = Model(load_parameters(WORKBOOK).parameters, "scenario_1")
    args = kernel.pack(m)
    rng = np.random.default_rng(1)
    states = []
    for _ in range(50):
        y = m.y0 + 0.3 * rng.normal(size=m.n) * m.scales()
        y[0] = rng.uniform(0.0, m.S)
        states.append((rng.uniform(0.0, 2.0), y))
    pairs = {
        "rhs": (m.rhs, lambda t, y: kernel.rhs(t, y, *args)),
        "jac": (m.jac, lambda t, y: kernel.jac(t, y, *args)),
    }
    for name, (model_fn, kernel_fn) in pairs.items():
        base, asm = [], []
        for _ in range(a.repeat):  # alternated, so that a load on the machine hits both
            base.append(_per_call(model_fn, states, a.calls))
            asm.append(_per_call(kernel_fn, states, a.calls))
        b, k = statistics.median(base), statistics.median(asm)
        print(f"{name}: Model {b:7.1f} us, kernel assembly uncompiled {k:7.1f} us, x{k / b:.2f}")


if __name__ == "__main__":
    main()
