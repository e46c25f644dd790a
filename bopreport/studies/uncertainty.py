"""How sure is the seal time? A one-at-a-time sensitivity and a Latin-hypercube sample of
the Uncertainty sheet's inputs, run on any :class:`concurrent.futures.Executor`.

Every sample is one full simulation per closing scenario (the same ``simulate`` as the
deterministic run, at the same horizon), with the inputs varied by path
(:mod:`bopreport.studies.sampling`). The design is drawn here, from the seed, before any
work is sent out; a worker only simulates the rows it is given and returns the times, so
the numbers do not depend on the executor or the number of workers.

A sample that stalls or reaches the horizon is a result, counted in ``not_closed``; one
whose simulation cannot run is counted in ``failed`` and, like a stall, as exceeding
every limit (no false PASS from a dropped sample).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
import signal
import threading
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, as_completed
from typing import Any, Literal

import numpy as np

from bopreport.compliance.checks import check_time, verdict_parts
from bopreport.errors import SimulationError, SolverFault
from bopreport.outcome import (
    AccumulatorCheck,
    Exceedance,
    ScenarioSpread,
    Sensitivity,
    Spread,
    UncertaintyResult,
    Verdict,
    WorstCase,
)
from bopreport.outcome.studies import ALL_CORNERS_MAX_INPUTS, BOUNDED
from bopreport.parameters import Limit, Parameters, UncertainInput, UncertaintyStudy
from bopreport.simulation import kernel as compiled
from bopreport.simulation.findings import Reason
from bopreport.simulation.results import Result
from bopreport.simulation.solver import simulate_times
from bopreport.studies import Count, Progress, quiet
from bopreport.studies.sampling import design, one_at_a_time, with_sample

CHUNK = 4  # samples per task: few enough to balance two workers, enough to amortise a send
PROGRESS_EVERY = 2.0  # [s] between progress lines
KEEP_FAILURES = 3  # failure messages kept per scenario
QUANTILE_METHOD = "inverted_cdf"
# The compiled kernel (simulation.kernel) from this many simulations in a study: a worker
# loads it from numba's disk cache in 0.3-1.7 s (compiling it the first time takes
# 30-90 s and 250 MB) and then saves about 40 ms a sample, so a small study (the shipped
# examples' 32 samples) stays on the Python reference, which gives the same bits
KERNEL_MIN_SIMULATIONS = 200  # the empirical CDF's own quantile: always a sample value
# from this many, the kernel when numba's disk cache already holds it (each
# worker checks; a cold cache leaves the worker on the Python reference, same bits):
# loading costs a worker about 0.6 s and saves about 40 ms a simulation, so it pays
# from about 16 simulations a worker (the shipped thesis case's 76 on two processes)
KERNEL_CACHED_MIN_SIMULATIONS = 60

# One sample's outcome in one scenario: (closing time, seal time, termination, message).
Outcome = tuple[float | None, float | None, str, str]


PARENT_POLL = 1.0  # [s] how often a pool worker checks that its parent lives


def worker_init() -> None:
    """Process-pool initializer: Ctrl-C goes to the parent only, which cancels what is
    queued and lets the running samples finish; a worker killed mid-sample would break
    the pool instead. A worker whose parent died (killed by a timeout or SIGKILL, which
    no handler sees) ends itself within a second instead of running on orphaned."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os._exit(1)  # no cleanup: the parent that would read the results is gone

    threading.Thread(target=watch, name="bopreport-parent-watch", daemon=True).start()


def simulate_rows(
    params: Parameters,
    inputs: Sequence[UncertainInput],
    rows: Sequence[Sequence[float]],
    scenarios: Sequence[str],
    t_end: float,
    kernel: bool | Literal["cached"] = False,
) -> list[list[Outcome]]:
    """The worker: each row's times in each scenario (the lean solve: no series).
    ``kernel``: True compiles the kernel if need be, "cached" uses it only when numba's
    disk cache holds it."""
    if kernel == "cached":
        kernel = compiled.cached()
    out = []
    for values in rows:
        sample = with_sample(params, inputs, values)
        per = []
        for sid in scenarios:
            try:
                r = simulate_times(sample, sid, t_end=t_end, kernel=kernel)
                per.append((r.closing_time, r.seal_time, r.termination, ""))
            except SolverFault:
                raise  # the solver's code failed, not this sample: stop the study
            except SimulationError as exc:
                per.append((None, None, "failed", exc.message))
        out.append(per)
    return out


class InlineExecutor(Executor):
    """Runs each task when submitted, in this process (no executor given)."""

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            if isinstance(exc, KeyboardInterrupt):
                raise
            future.set_exception(exc)
        return future


def _run_rows(
    executor: Executor,
    params: Parameters,
    inputs: Sequence[UncertainInput],
    rows: np.ndarray,
    scenarios: Sequence[str],
    t_end: float,
    progress: Progress,
) -> list[list[Outcome]]:
    """All rows through the executor, in order; Ctrl-C cancels what has not started."""
    chunks = [rows[i : i + CHUNK].tolist() for i in range(0, len(rows), CHUNK)]
    runs = len(rows) * len(scenarios)
    kernel: bool | Literal["cached"] = runs >= KERNEL_MIN_SIMULATIONS or (
        "cached" if runs >= KERNEL_CACHED_MIN_SIMULATIONS else False
    )
    return run_chunked(
        executor,
        simulate_rows,
        (params, inputs),
        (scenarios, t_end, kernel),
        chunks,
        progress,
        "uncertainty",
        "samples",
    )


def run_chunked(
    executor: Executor,
    fn: Callable[..., list[Any]],
    before: tuple,
    after: tuple,
    chunks: Sequence[list],
    progress: Progress,
    label: str,
    unit: str,
) -> list[Any]:
    """``fn(*before, chunk, *after)`` for every chunk of rows through the executor, the
    results in the chunks' order, flattened; a progress line as chunks end (at most every
    PROGRESS_EVERY s); Ctrl-C (or any error) cancels what has not started. ``fn`` is a
    module-level function, so a process pool can pickle it."""
    total = sum(len(c) for c in chunks)
    futures: dict[Future, int] = {}
    results: list[list[Any] | None] = [None] * len(chunks)
    try:
        for i, chunk in enumerate(chunks):
            futures[executor.submit(fn, *before, chunk, *after)] = i
        done, last = 0, 0.0
        for fut in as_completed(futures):
            results[futures[fut]] = fut.result()
            done += len(chunks[futures[fut]])
            now = time.monotonic()
            if now - last >= PROGRESS_EVERY or done == total:
                progress(Count(f"{label}: {done} of {total} {unit}", done, total))
                last = now
    except BaseException:
        for fut in futures:
            fut.cancel()
        raise
    return [row for chunk in results if chunk is not None for row in chunk]


def _spread(values: np.ndarray) -> Spread:
    """Statistics over the finite values (the samples that got there)."""
    got = values[np.isfinite(values)]
    if got.size == 0:
        return Spread(0, None, None, None, None, None)
    q = np.quantile(got, [0.05, 0.5, 0.95], method=QUANTILE_METHOD)
    std = float(np.std(got, ddof=1)) if got.size > 1 else 0.0
    return Spread(int(got.size), float(np.mean(got)), std, *(float(v) for v in q))


def quantile(values: np.ndarray, p: float) -> float | None:
    """The empirical p-quantile over all samples, a sample that did not get there counting
    as later than any that did; None when that quantile is such a sample."""
    v = np.where(np.isfinite(values), values, np.inf)
    q = float(np.quantile(v, p, method=QUANTILE_METHOD))
    return q if math.isfinite(q) else None


def _exceedance(lim: Limit, values: np.ndarray, confidence: float) -> Exceedance:
    from scipy import stats  # imported by a study only (scipy.stats takes ~0.5 s)

    exceeded = int(np.sum(~np.isfinite(values) | (values > lim.limit)))
    n = int(values.size)
    ci = stats.binomtest(exceeded, n).proportion_ci(confidence_level=confidence, method="exact")
    return Exceedance(
        lim.standard,
        lim.edition,
        lim.quantity,
        lim.limit,
        exceeded,
        n,
        float(ci.low),
        float(ci.high),
    )


def _rank_correlation(x: np.ndarray, y: np.ndarray) -> float | None:
    """Spearman's rho of an input and the seal time (not sealed = latest); None if undefined."""
    from scipy import stats

    y = np.where(np.isfinite(y), y, np.inf)
    if np.ptp(x) == 0.0 or np.all(y == y[0]):
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rho = float(stats.spearmanr(x, y).statistic)
    return rho if math.isfinite(rho) else None


def _times(outcomes: list[list[Outcome]], k: int, which: int) -> np.ndarray:
    return np.array([np.nan if o[k][which] is None else o[k][which] for o in outcomes])


def _scenario_spread(
    params: Parameters,
    study: UncertaintyStudy,
    sid: str,
    k: int,
    sample: tuple[np.ndarray, list[list[Outcome]]],
    oat: list[list[Outcome]],
    applicable: list[Limit],
    nominal: Result | None,
) -> ScenarioSpread:
    values, outcomes = sample
    closing, seal = _times(outcomes, k, 0), _times(outcomes, k, 1)
    terms = [o[k][2] for o in outcomes]
    compared = {"closing_time": closing, "response_time": seal}
    q_seal, q_closing = quantile(seal, study.confidence), quantile(closing, study.confidence)
    p = params.project
    checks = check_time(
        applicable,
        sid,
        q_seal,
        q_closing,
        stack_type=p.stack_type,
        preventer=p.preventer,
        bore_size=p.bore_size,
    )
    sensitivity = tuple(
        Sensitivity(
            inp.parameter,
            oat[2 * j][k][1],
            oat[2 * j + 1][k][1],
            _rank_correlation(values[:, j], seal),
        )
        for j, inp in enumerate(study.inputs)
    )
    return ScenarioSpread(
        scenario=sid,
        nominal_seal_time=nominal.seal_time if nominal else None,
        closing=_spread(closing),
        seal=_spread(seal),
        not_closed=sum(t in ("stalled", "horizon") for t in terms),
        failed=sum(t == "failed" for t in terms),
        samples=len(outcomes),
        seal_times=tuple(None if not math.isfinite(v) else float(v) for v in seal),
        exceedance=tuple(
            _exceedance(lim, compared[lim.quantity], study.confidence) for lim in applicable
        ),
        sensitivity=sensitivity,
        quantile_checks=tuple(checks),
        quantile_seal_time=q_seal,
        failures=tuple(dict.fromkeys(o[k][3] for o in outcomes if o[k][2] == "failed"))[
            :KEEP_FAILURES
        ],
    )


def _later(a: float | None, b: float | None) -> bool:
    """Seal time a later than b (None: not sealed, later than any)."""
    if a is None:
        return b is not None
    return b is not None and a > b


def corner_rows(
    inputs: Sequence[UncertainInput], oat: list[list[Outcome]], k: int
) -> tuple[np.ndarray, str]:
    """The corners to run for scenario ``k``: each row an input vector at its low/high
    ends; every combination for few inputs, else the one-at-a-time worse end of each."""
    ends = [(inp.low, inp.high) for inp in inputs]
    if len(inputs) <= ALL_CORNERS_MAX_INPUTS:
        return np.array(list(itertools.product(*ends)), dtype=float), "all corners"
    row = [
        hi if not _later(oat[2 * j][k][1], oat[2 * j + 1][k][1]) else lo
        for j, (lo, hi) in enumerate(ends)
    ]
    return np.array([row], dtype=float), "one-at-a-time"


def worst_case(
    inputs: Sequence[UncertainInput], rows: np.ndarray, how: str, outcomes: list[list[Outcome]]
) -> WorstCase:
    """The corner with the latest seal time (not sealed: the latest)."""
    best = 0
    for i in range(1, len(rows)):
        if _later(outcomes[i][0][1], outcomes[best][0][1]):
            best = i
    corner = tuple(
        (inp.parameter, "low" if v == inp.low and v != inp.high else "high", float(v))
        for inp, v in zip(inputs, rows[best], strict=True)
    )
    unbounded = tuple(i.parameter for i in inputs if i.distribution not in BOUNDED)
    closing, seal = outcomes[best][0][0], outcomes[best][0][1]
    not_sealed = sum(o[0][1] is None for o in outcomes)
    return WorstCase(corner, how, len(rows), closing, seal, not unbounded, unbounded, not_sealed)


def method_text(study: UncertaintyStudy) -> str:
    return (
        f"Latin hypercube (scipy.stats.qmc.LatinHypercube) of {len(study.inputs)} inputs "
        f"together, {study.samples} samples, seed {study.seed}; one-at-a-time sensitivity "
        "at each input's low and high with the others at the workbook values"
    )


def uncertainty_study(
    params: Parameters,
    study: UncertaintyStudy,
    scenarios: Sequence[str],
    applicable: list[Limit],
    t_end: float,
    nominal: dict[str, Result],
    executor: Executor | None = None,
    progress: Progress = quiet,
) -> UncertaintyResult:
    """Run the study for the closing ``scenarios`` and summarise it (see the module text)."""
    wall0 = time.perf_counter()
    ex = executor or InlineExecutor()
    values = design(study.inputs, study.samples, study.seed)
    oat_rows = one_at_a_time(study.inputs)
    progress(f"uncertainty: {study.samples} samples x {len(scenarios)} scenarios")
    rows = np.vstack([oat_rows, values])
    outcomes = _run_rows(ex, params, study.inputs, rows, scenarios, t_end, progress)
    oat, sample = outcomes[: len(oat_rows)], outcomes[len(oat_rows) :]
    spreads = []
    simulations = len(rows) * len(scenarios)
    for k, sid in enumerate(scenarios):
        spread = _scenario_spread(
            params, study, sid, k, (values, sample), oat, applicable, nominal.get(sid)
        )
        corners, how = corner_rows(study.inputs, oat, k)
        progress(f"uncertainty: {sid}: {len(corners)} worst-corner runs")
        ran = _run_rows(ex, params, study.inputs, corners, [sid], t_end, quiet)
        simulations += len(corners)
        worst = worst_case(study.inputs, corners, how, ran)
        spreads.append(dataclasses.replace(spread, worst=worst))
    return UncertaintyResult(
        samples=study.samples,
        seed=study.seed,
        method=method_text(study),
        confidence=study.confidence,
        verdict_on=study.verdict_on,
        inputs=study.inputs,
        scenarios=tuple(spreads),
        simulations=simulations,
        wall_time=time.perf_counter() - wall0,
        executor=getattr(ex, "name", type(ex).__name__),
    )


def quantile_verdict(
    deterministic: tuple[Verdict, Reason],
    spread: UncertaintyResult,
    accumulator: Sequence[AccumulatorCheck],
    gas_model: str,
) -> tuple[Verdict, Reason]:
    """Study.verdict_on = quantile: the seal time at the confidence quantile must meet every
    limit, and the workbook values' own checks must pass too (the quantile never makes a
    verdict more optimistic than the deterministic one)."""
    checks = [c for s in spread.scenarios for c in s.quantile_checks]
    verdict, parts = verdict_parts(checks, accumulator, gas_model)
    level = f"{spread.confidence:.0%}"
    head = f"verdict on the {level} quantile of the seal time (Study.verdict_on = quantile): "
    reason: Reason = (head, *parts)
    if deterministic[0] != "PASS":
        return "FAIL", (*reason, "; and at the workbook values: ", *deterministic[1])
    return verdict, reason
