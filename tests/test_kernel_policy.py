"""When a study uses the compiled kernel (issue 14): always from KERNEL_MIN_SIMULATIONS,
and from KERNEL_CACHED_MIN_SIMULATIONS only when numba's disk cache already holds it.

Invariants: the cache check says True after the kernel was compiled (it read the index
numba wrote) and never compiles; a worker told "cached" with a cold cache runs the Python
reference and gives the reference's outcomes; the study passes the mode by its size.
"""

from __future__ import annotations

from concurrent.futures import Future

import numpy as np
import pytest

from bopreport.parameters import UncertainInput
from bopreport.simulation import kernel, solver
from bopreport.studies import uncertainty
from bopreport.studies.uncertainty import simulate_rows
from tests.simcases import thesis_case

INPUT = UncertainInput(
    parameter="Fluid.bulk_modulus",
    distribution="uniform",
    low=1.3e9,
    high=1.7e9,
    nominal=1.5e9,
    unit="",
    si_unit="Pa",
    entered_low="1.3e9",
    entered_high="1.7e9",
    paths=("fluid.bulk_modulus",),
    support=(0.0, None),
)


def test_cache_check_is_true_once_compiled() -> None:
    pytest.importorskip("numba")
    # one kernel solve compiles (or loads) every entry point: numba's index holds them
    solver.simulate_times(thesis_case(), "scenario_1", kernel=True)
    assert kernel.cached()


def test_cached_mode_with_a_cold_cache_runs_the_reference(monkeypatch) -> None:
    params = thesis_case()
    rows = [[1.4e9], [1.6e9]]
    reference = simulate_rows(params, [INPUT], rows, ["scenario_1"], 90.0, kernel=False)
    monkeypatch.setattr(kernel, "cached", lambda: False)

    def no_kernel(model):
        raise AssertionError("the kernel was asked for with a cold cache")

    monkeypatch.setattr(solver, "compiled_functions", no_kernel)
    got = simulate_rows(params, [INPUT], rows, ["scenario_1"], 90.0, kernel="cached")
    assert got == reference
    assert all(o[0] is not None for row in got for o in row)  # they closed


class _Recorder:
    """An executor that records each task's kernel mode and returns empty outcomes."""

    def __init__(self) -> None:
        self.modes: list[object] = []

    def submit(self, fn, params, inputs, chunk, scenarios, t_end, mode):
        self.modes.append(mode)
        fut: Future = Future()
        fut.set_result([[(1.0, 1.0, "closed", "")] * len(scenarios) for _ in chunk])
        return fut


@pytest.mark.parametrize(
    ("samples", "scenarios", "mode"),
    [
        (10, 2, False),  # 20 runs: the kernel's load would not pay
        (uncertainty.KERNEL_CACHED_MIN_SIMULATIONS // 2, 2, "cached"),
        (uncertainty.KERNEL_MIN_SIMULATIONS, 1, True),
    ],
)
def test_the_study_chooses_the_kernel_by_its_size(samples, scenarios, mode) -> None:
    ex = _Recorder()
    rows = np.full((samples, 1), 1.5e9)
    sids = ["scenario_1", "opening"][:scenarios]
    uncertainty._run_rows(ex, thesis_case(), [INPUT], rows, sids, 90.0, uncertainty.quiet)
    assert ex.modes and all(m == mode for m in ex.modes)
