"""How sure is a sequence's total time? The Uncertainty sheet's inputs on the stack's
sequences (docs/uncertainty.md, "A sequence's total time").

For each sequence that ran (PASS or FAIL), the Latin hypercube of the Uncertainty rows
(:func:`~bopreport.studies.sampling.design`, the study's seed) is applied to the
functions the rows describe and the whole sequence is run again per sample
(:func:`~bopreport.studies.sequences.run_sequence`, from its banks at charge). Which
function a row describes: the Uncertainty sheet is the stack workbook's, and its rows
name that workbook's Parameters, so

- the stack workbook's own function (the ``simulated`` Functions row, no workbook of its
  own) and the stack workbook as the site (how a subsea bank is read: its sea, its deck
  temperature) take every row, except the Supply keys the stack's Banks and Regulators
  rows give the sequence (:data:`FED`): a sequence does not run on the Supply sheet's
  bank and regulator, so those rows are not applied and say so;
- a function with its own workbook takes a Fluid row only, and only where its workbook
  has the stack workbook's value (the same control fluid, the same sea water): its
  cylinder, friction, well, pipe and lines are its own workbook's, which the stack
  workbook's Uncertainty sheet does not describe.

A sample whose every step reached its end gives a total time; one with a step that did
not is counted (by its first failed step) and never given a time; one the solver could
not finish (or that the stack refused) is counted apart. No limit names a sequence, so
the spread is information, never a verdict.

The worst corner is the scenario study's rule on the rows applied to the sequence: every
low/high combination up to three of them, else the one corner where each stands at the
end its one-at-a-time run shows later.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time
from collections import Counter
from collections.abc import Sequence
from concurrent.futures import Executor

import numpy as np

from bopreport.errors import SimulationError, SolverFault
from bopreport.outcome import SequenceCorner, SequenceInput, SequenceResult, SequenceSpread
from bopreport.outcome.studies import ALL_CORNERS_MAX_INPUTS, BOUNDED
from bopreport.parameters import (
    Parameters,
    StackFunction,
    StackSpec,
    UncertainInput,
    UncertaintyStudy,
)
from bopreport.studies import Progress, quiet
from bopreport.studies.sampling import design, with_sample
from bopreport.studies.sequences import FunctionLoader, run_sequence
from bopreport.studies.uncertainty import QUANTILE_METHOD, InlineExecutor, _spread, run_chunked

# Blank Study.sequence_samples: the study's samples, at most this many. One sample is a
# whole sequence (0.25-0.9 s each for the stack example's three sequences on this 2-core
# machine, measured 2026-12), so 16 samples and the worst corners of three inputs cost
# about 3 x 24 sequence runs, some 20-40 s of CPU; the scenario study's 32 or 64 would
# double it for little: the quantile of 16 samples is a rough one, said as such
SEQUENCE_SAMPLES_CAP = 16
CHUNK = 2  # samples per task: a sequence run is several solves
KEEP_FAILURES = 3
PROGRESS_EVERY = 2.0  # [s]

# Supply keys (Parameters paths) a sequence's step takes from the stack's Banks and
# Regulators rows instead of the workbook's Supply sheet (studies.sequences.fed_parameters)
FED = frozenset(
    f"supply.{k}"
    for k in (
        "mode",
        "regulator_pressure",
        "regulator_cv",
        "minimum_operating_pressure",
        "polytropic_exponent",
        "accumulator_charge_pressure",
        "accumulator_precharge_pressure",
        "precharge_temperature",
        "bottle_volume",
        "bottle_count",
        "gas_model",
        "gas_time_constant",
    )
)
SHARED = "fluid."  # the rows a function with its own workbook may share: the fluids

# One sample of a sequence: (total time [s] or None, outcome, first failed step, message)
# outcome: "PASS", "FAIL" (a step did not reach its end), "NOT RUN" (the stack refused
# the varied sequence), "failed" (not simulated)
Outcome = tuple[float | None, str, str | None, str]


def _value(params: Parameters, path: str) -> object:
    obj: object = params
    for name in path.split("."):
        obj = getattr(obj, name)
    return obj


def _own(function: StackFunction) -> bool:
    """The stack workbook's own function (its Parameters are the stack workbook's)."""
    return not function.workbook


def use(
    inp: UncertainInput, function: StackFunction, own: Parameters, site: Parameters
) -> tuple[bool, str]:
    """Is the row applied to this function of a sequence, and why (or why not)."""
    paths = [p for p in inp.paths if p not in FED]
    if not inp.is_factor and not paths:
        return False, (
            "not applied: a sequence takes the supply from the stack's Banks and Regulators "
            "rows, not the Supply sheet"
        )
    if _own(function):
        return True, "the stack workbook's own function"
    if inp.is_factor or not all(p.startswith(SHARED) for p in paths):
        return False, (
            "not applied to functions with their own workbook: the stack workbook's "
            "Uncertainty sheet describes its own function"
        )
    if any(_value(own, p) != _value(site, p) for p in paths):
        return False, "not applied where the function's workbook gives another value"
    return True, "the same fluid in the function's workbook"


def site_inputs(inputs: Sequence[UncertainInput]) -> tuple[int, ...]:
    """The rows applied to the stack workbook's Parameters (the site, the own function)."""
    return tuple(
        j for j, i in enumerate(inputs) if i.is_factor or any(p not in FED for p in i.paths)
    )


def _subset(
    params: Parameters, inputs: Sequence[UncertainInput], which: Sequence[int], row: Sequence[float]
) -> Parameters:
    return with_sample(params, [inputs[j] for j in which], [row[j] for j in which])


def _loader(
    varied_site: Parameters,
    others: dict[str, Parameters],
    targets: dict[str, tuple[int, ...]],
    inputs: Sequence[UncertainInput],
    row: Sequence[float],
) -> FunctionLoader:
    """A sample's functions: the stack workbook's own one is the varied site, another
    its own workbook's with the rows applied to it."""

    def load(f: StackFunction) -> Parameters:
        if _own(f):
            return varied_site
        return _subset(others[f.function], inputs, targets.get(f.function, ()), row)

    return load


def run_rows(
    stack: StackSpec,
    sequence: str,
    site: Parameters,
    others: dict[str, Parameters],
    targets: dict[str, tuple[int, ...]],
    inputs: Sequence[UncertainInput],
    rows: Sequence[Sequence[float]],
) -> list[Outcome]:
    """The worker: the sequence run once per row. ``others``: the Parameters of each
    function with its own workbook, by function; ``targets``: the rows applied to each
    (and, under "", to the stack workbook's own Parameters)."""
    out: list[Outcome] = []
    for row in rows:
        varied_site = _subset(site, inputs, targets[""], row)
        load = _loader(varied_site, others, targets, inputs, row)
        try:
            seq = run_sequence(stack, sequence, load, varied_site)
            out.append((seq.total_time_s, seq.outcome, seq.first_failed_step, seq.message))
        except SolverFault:
            raise  # the solver's code failed, not this sample: stop the study
        except SimulationError as exc:
            out.append((None, "failed", None, exc.message))
    return out


def _run(
    executor: Executor,
    args: tuple,
    rows: np.ndarray,
    progress: Progress,
    label: str,
) -> list[Outcome]:
    chunks = [rows[i : i + CHUNK].tolist() for i in range(0, len(rows), CHUNK)]
    return run_chunked(executor, run_rows, args, (), chunks, progress, label, "runs")


def _later(a: Outcome, b: Outcome) -> bool:
    """Sample a later than b: a sequence that did not reach its end is the latest."""
    if a[0] is None or a[1] != "PASS":
        return b[0] is not None and b[1] == "PASS"
    return b[0] is not None and b[1] == "PASS" and a[0] > b[0]


def corner_rows(
    inputs: Sequence[UncertainInput], applied: Sequence[int], oat: list[Outcome]
) -> tuple[np.ndarray, str]:
    """The corners of the applied rows (the others at the workbook values): every
    combination up to ALL_CORNERS_MAX_INPUTS, else the one-at-a-time later end of each
    (``oat``: low then high of each applied row)."""
    nominal = np.array([i.nominal for i in inputs], dtype=float)
    ends = [(inputs[j].low, inputs[j].high) for j in applied]
    if len(applied) <= ALL_CORNERS_MAX_INPUTS:
        combos = list(itertools.product(*ends))
        how = "all corners"
    else:
        combos = [
            tuple(hi if not _later(oat[2 * k], oat[2 * k + 1]) else lo for k, (lo, hi) in
                  enumerate(ends))
        ]  # fmt: skip
        how = "one-at-a-time"
    rows = np.tile(nominal, (len(combos), 1))
    for r, combo in enumerate(combos):
        rows[r, list(applied)] = combo
    return rows, how


def one_at_a_time_rows(inputs: Sequence[UncertainInput], applied: Sequence[int]) -> np.ndarray:
    nominal = np.array([i.nominal for i in inputs], dtype=float)
    rows = []
    for j in applied:
        for end in (inputs[j].low, inputs[j].high):
            row = nominal.copy()
            row[j] = end
            rows.append(row)
    return np.array(rows).reshape(-1, len(inputs))


def worst_corner(
    inputs: Sequence[UncertainInput],
    applied: Sequence[int],
    rows: np.ndarray,
    how: str,
    ran: list[Outcome],
    oat_runs: int = 0,
) -> SequenceCorner:
    best = 0
    for i in range(1, len(ran)):
        if _later(ran[i], ran[best]):
            best = i
    corner = tuple(
        (inputs[j].parameter, "low" if rows[best, j] == inputs[j].low and
         inputs[j].low != inputs[j].high else "high", float(rows[best, j]))
        for j in applied
    )  # fmt: skip
    unbounded = tuple(inputs[j].parameter for j in applied if inputs[j].distribution not in BOUNDED)
    worst = ran[best]
    reached = worst[1] == "PASS"
    return SequenceCorner(
        corner,
        how,
        len(ran) + oat_runs,
        worst[0] if reached else None,
        sum(o[1] != "PASS" for o in ran),
        worst[2],
        not unbounded,
        unbounded,
    )


def summarise(
    sequence: SequenceResult, outcomes: list[Outcome], confidence: float
) -> dict[str, object]:
    """The samples' fields of a SequenceSpread: statistics over the samples whose every
    step reached its end only; a FAIL counted by its first failed step, never a time."""
    times = np.array([o[0] if o[1] == "PASS" and o[0] is not None else np.nan for o in outcomes])
    reached = times[np.isfinite(times)]
    q = float(np.quantile(reached, confidence, method=QUANTILE_METHOD)) if reached.size else None
    failed = Counter(o[2] or "?" for o in outcomes if o[1] == "FAIL")
    order = [s.step for s in sequence.steps]

    def place(step: str) -> int:
        return order.index(step) if step in order else len(order)

    apart = [o for o in outcomes if o[1] not in ("PASS", "FAIL")]
    return {
        "total": _spread(times),
        "quantile_total_time": q,
        "reached": int(reached.size),
        "failed": sum(failed.values()),
        "failed_steps": tuple(sorted(failed.items(), key=lambda kv: place(kv[0]))),
        "not_simulated": len(apart),
        "total_times": tuple(None if not math.isfinite(t) else float(t) for t in times),
        "failures": tuple(dict.fromkeys(o[3] for o in apart))[:KEEP_FAILURES],
    }


def method_text(n: int, inputs: int, seed: int, same: bool) -> str:
    how = "the scenario study's samples" if same else f"a Latin hypercube of {n} samples"
    return (
        f"{how} (scipy.stats.qmc.LatinHypercube, seed {seed}) of the {inputs} Uncertainty "
        "rows, each sample one run of the whole sequence from its banks at charge"
    )


def sequence_count(samples: int, sequence_samples: int | None) -> int:
    """Samples of each sequence: Study.sequence_samples, blank the study's samples up to
    SEQUENCE_SAMPLES_CAP."""
    if sequence_samples is not None:
        return sequence_samples
    return min(samples, SEQUENCE_SAMPLES_CAP)


def sequence_spread(
    stack: StackSpec,
    sequence: SequenceResult,
    site: Parameters,
    load: FunctionLoader,
    inputs: Sequence[UncertainInput],
    samples: int,
    seed: int,
    confidence: float,
    executor: Executor | None = None,
    progress: Progress = quiet,
    *,
    study_samples: int | None = None,
) -> SequenceSpread:
    """One sequence's total-time spread (see the module text). ``load`` gives a Functions
    row's own Parameters, as for :func:`run_sequence`; ``study_samples`` is the scenario
    study's count (its design is the one reused when the counts agree)."""
    wall0 = time.perf_counter()
    ex = executor or InlineExecutor()
    rows_of = [s for s in stack.sequences if s.sequence == sequence.id]
    functions = {f.function: f for f in stack.functions}
    stepped = [functions[n] for n in dict.fromkeys(r.function for r in rows_of)]
    others = {f.function: load(f) for f in stepped if not _own(f)}
    use_of = {
        f.function: [use(i, f, others.get(f.function, site), site) for i in inputs] for f in stepped
    }
    targets: dict[str, tuple[int, ...]] = {"": site_inputs(inputs)}
    for f in stepped:
        if not _own(f):
            targets[f.function] = tuple(j for j, (ok, _) in enumerate(use_of[f.function]) if ok)
    used = []
    for j, inp in enumerate(inputs):
        to = tuple(f.function for f in stepped if use_of[f.function][j][0])
        notes = dict.fromkeys(u[j][1] for u in use_of.values() if not u[j][0])
        note = "; ".join(notes) if to and notes else ("" if to else next(iter(notes), ""))
        used.append(SequenceInput(inp.parameter, to, note))
    applied = [j for j, u in enumerate(used) if u.applied_to]
    same = study_samples == samples
    base = SequenceSpread(
        sequence=sequence.id,
        samples=0,
        seed=seed,
        confidence=confidence,
        method=method_text(samples, len(inputs), seed, same),
        nominal_total_time=sequence.total_time_s,
        nominal_outcome=sequence.outcome,
        total=_spread(np.array([])),
        quantile_total_time=None,
        reached=0,
        failed=0,
        failed_steps=(),
        not_simulated=0,
        total_times=(),
        inputs=tuple(used),
        worst=None,
        simulations=0,
        wall_time=0.0,
    )
    if samples <= 0:
        return _replace(base, note="not run: Study.sequence_samples is 0")
    if not applied:
        return _replace(
            base,
            note=(
                "not run: no Uncertainty row applies to this sequence's functions (the sheet "
                "describes the stack workbook's own function, which the sequence does not "
                "step, and its Fluid rows apply only where a function's workbook has the same "
                "fluid)"
            ),
        )
    args = (stack, sequence.id, site, others, targets, tuple(inputs))
    label = f"sequence {sequence.id}: uncertainty"
    progress(f"{label}: {samples} samples")
    values = design(inputs, samples, seed)
    outcomes = _run(ex, args, values, progress, label)
    oat: list[Outcome] = []
    if len(applied) > ALL_CORNERS_MAX_INPUTS:
        oat = _run(ex, args, one_at_a_time_rows(inputs, applied), quiet, label)
    corners, how = corner_rows(inputs, applied, oat)
    progress(f"{label}: {len(corners)} worst-corner runs")
    ran = _run(ex, args, corners, quiet, label)
    worst = worst_corner(inputs, applied, corners, how, ran, len(oat))
    return _replace(
        base,
        samples=samples,
        worst=worst,
        simulations=len(outcomes) + len(oat) + len(ran),
        wall_time=time.perf_counter() - wall0,
        **summarise(sequence, outcomes, confidence),
    )


def _replace(s: SequenceSpread, **changes: object) -> SequenceSpread:
    return dataclasses.replace(s, **changes)  # type: ignore[arg-type]


def sequence_spreads(
    stack: StackSpec,
    sequences: Sequence[SequenceResult],
    site: Parameters,
    load: FunctionLoader,
    study: UncertaintyStudy | None,
    executor: Executor | None = None,
    progress: Progress = quiet,
    samples: int | None = None,
) -> tuple[SequenceResult, ...]:
    """Every sequence that ran with its spread (``uncertainty``); a sequence not run, or
    a workbook without Uncertainty rows (``study`` None), unchanged. ``samples``
    overrides the Study sheet's count (``--samples``), which a blank
    Study.sequence_samples follows up to the cap."""
    if study is None or not sequences:
        return tuple(sequences)
    n_study = samples if samples is not None else study.samples
    n = sequence_count(n_study, study.sequence_samples)
    out = []
    for seq in sequences:
        if seq.outcome == "NOT RUN":
            out.append(seq)
            continue
        spread = sequence_spread(
            stack,
            seq,
            site,
            load,
            study.inputs,
            n,
            study.seed,
            study.confidence,
            executor,
            progress,
            study_samples=n_study,
        )
        out.append(dataclasses.replace(seq, uncertainty=spread))
    return tuple(out)
