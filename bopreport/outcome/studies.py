"""The Uncertainty sheet's study as typed objects: spreads, exceedance
probabilities, sensitivities per closing scenario. SI throughout.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from bopreport.outcome.checks import Check

if TYPE_CHECKING:  # imported for types only, to keep this module light
    from bopreport.parameters import UncertainInput


@dataclass(frozen=True)
class Spread:
    """Mean, standard deviation and quantiles of one time over the samples that got there.

    ``count`` samples reached the time; all statistics are None when none did. The
    quantiles are the empirical ones (numpy ``inverted_cdf``: a sample value, the step of
    the empirical CDF the report draws).
    """

    count: int
    mean: float | None  # [s]
    std: float | None  # [s], ddof = 1
    p05: float | None
    p50: float | None
    p95: float | None

    def to_dict(self) -> dict[str, Any]:
        return {"mean": self.mean, "std": self.std, "p05": self.p05, "p50": self.p50,
                "p95": self.p95, "count": self.count}  # fmt: skip


@dataclass(frozen=True)
class Exceedance:
    """P(time > limit) over all samples; a sample that did not get there exceeds.

    ``ci_low``/``ci_high``: the Clopper-Pearson (exact binomial) interval at the study's
    confidence (scipy.stats.binomtest(...).proportion_ci).
    """

    standard: str
    edition: str
    quantity: str  # "response_time" (seal time) | "closing_time"
    limit: float  # [s]
    exceeded: int
    samples: int
    ci_low: float
    ci_high: float

    @property
    def probability(self) -> float:
        return self.exceeded / self.samples

    def to_dict(self) -> dict[str, Any]:
        return {
            "standard": self.standard,
            "edition": self.edition,
            "quantity": self.quantity,
            "limit_s": self.limit,
            "probability": self.probability,
            "ci_low": self.ci_low,
            "ci_high": self.ci_high,
            "exceeded": self.exceeded,
            "samples": self.samples,
            "interval": "clopper-pearson",
        }


@dataclass(frozen=True)
class Sensitivity:
    """One input's effect on the seal time: one at a time at its low and high bound (the
    others at the workbook values), and Spearman's rank correlation over the sample."""

    parameter: str
    low: float | None  # [s] seal time with the input at its low bound; None: not sealed
    high: float | None
    rank_correlation: float | None  # None: undefined (a constant output)

    def to_dict(self) -> dict[str, Any]:
        return {
            "parameter": self.parameter,
            "low_s": self.low,
            "high_s": self.high,
            "rank_correlation": self.rank_correlation,
        }


BOUNDED = ("uniform", "triangular")  # distributions whose low .. high is the whole range
# The worst corner: every low/high combination (one run each) up to this many inputs
# (8 runs a scenario); beyond, the one corner the one-at-a-time sensitivity points to
ALL_CORNERS_MAX_INPUTS = 3


@dataclass(frozen=True)
class WorstCase:
    """The seal time with every input at an end of its range: the worst of the corners run.

    ``corner``: (parameter, "low" | "high", value [SI]) of the worst corner. ``how``:
    "all corners" (every low/high combination, one run each) or "one-at-a-time" (each
    input at the end the one-at-a-time sensitivity shows later, one run). ``bounded``:
    every input is uniform or triangular, so the corner is the end of what the inputs
    can be (a bound where the seal time is monotone in each input); otherwise the normal
    and lognormal inputs, named in ``unbounded``, stand at their entered low/high (their
    2-sigma points), which they exceed with 2.3 % probability each.
    """

    corner: tuple[tuple[str, str, float], ...]
    how: str
    runs: int
    closing_time: float | None  # [s] None: not closed
    seal_time: float | None  # [s] None: not sealed
    bounded: bool
    unbounded: tuple[str, ...] = ()
    not_sealed: int = 0  # corners that did not seal

    def to_dict(self) -> dict[str, Any]:
        return {
            "corner": [{"parameter": p, "end": e, "value_si": v} for p, e, v in self.corner],
            "how": self.how,
            "runs": self.runs,
            "closing_time_s": self.closing_time,
            "seal_time_s": self.seal_time,
            "bounded": self.bounded,
            "unbounded": list(self.unbounded),
            "not_sealed": self.not_sealed,
        }


@dataclass(frozen=True)
class ScenarioSpread:
    """The study's result for one closing scenario."""

    scenario: str
    nominal_seal_time: float | None  # [s] the deterministic run's
    closing: Spread
    seal: Spread
    not_closed: int  # samples that stalled or reached the horizon short of closing
    failed: int  # samples whose simulation could not run (counted as exceeding)
    samples: int
    seal_times: tuple[float | None, ...]  # per sample, for the empirical CDF
    exceedance: tuple[Exceedance, ...]
    sensitivity: tuple[Sensitivity, ...]
    quantile_checks: tuple[Check, ...]  # the seal time at the confidence quantile vs limits
    quantile_seal_time: float | None  # [s]; None: that quantile did not seal
    failures: tuple[str, ...] = ()  # the first few failure messages
    worst: WorstCase | None = None  # the inputs at their worst corner

    @property
    def latest_seal_time(self) -> float | None:
        """The largest seal time of the sample; None when a sample did not seal."""
        if not self.seal_times or any(t is None for t in self.seal_times):
            return None
        return max(t for t in self.seal_times if t is not None)

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.scenario,
            "closing_time_s": self.closing.to_dict(),
            "seal_time_s": self.seal.to_dict(),
            "not_closed_fraction": self.not_closed / self.samples,
            "failed_fraction": self.failed / self.samples,
            "nominal_seal_time_s": self.nominal_seal_time,
            "quantile_seal_time_s": self.quantile_seal_time,
            "exceedance": [e.to_dict() for e in self.exceedance],
            "sensitivity": [s.to_dict() for s in self.sensitivity],
            "quantile_checks": [c.to_dict() for c in self.quantile_checks],
            "failures": list(self.failures),
            "latest_seal_time_s": self.latest_seal_time,
            "worst_case": None if self.worst is None else self.worst.to_dict(),
        }


@dataclass(frozen=True)
class UncertaintyResult:
    """The Uncertainty sheet's study: inputs, per-scenario spreads, and what the verdict used."""

    samples: int
    seed: int
    method: str
    confidence: float
    verdict_on: str  # "deterministic" | "quantile"
    inputs: tuple[UncertainInput, ...]
    scenarios: tuple[ScenarioSpread, ...]
    simulations: int
    wall_time: float  # [s]
    executor: str  # what ran the samples, e.g. "ProcessPoolExecutor"

    def to_dict(self) -> dict[str, Any]:
        return {
            "samples": self.samples,
            "seed": self.seed,
            "method": self.method,
            "confidence": self.confidence,
            "verdict_on": self.verdict_on,
            "inputs": [
                {
                    "parameter": i.parameter,
                    "distribution": i.distribution,
                    "low": i.entered_low,
                    "high": i.entered_high,
                    "unit": i.unit,
                    "low_si": i.low,
                    "high_si": i.high,
                    "nominal_si": i.nominal,
                    "si_unit": i.si_unit,
                    "source": i.source,
                    "paths": list(i.paths),
                }
                for i in self.inputs
            ],
            "scenarios": [s.to_dict() for s in self.scenarios],
            "simulations": self.simulations,
            "wall_time_s": self.wall_time,
            "executor": self.executor,
        }


# ------------------------------------------------------- the sequences' total time


@dataclass(frozen=True)
class SequenceInput:
    """How one Uncertainty row was used for one sequence: the sequence's functions it was
    applied to (empty: not applied) and why (docs/uncertainty.md, "A sequence's total
    time")."""

    parameter: str
    applied_to: tuple[str, ...]
    note: str

    def to_dict(self) -> dict[str, Any]:
        return {"parameter": self.parameter, "applied_to": list(self.applied_to),
                "note": self.note}  # fmt: skip


@dataclass(frozen=True)
class SequenceCorner:
    """The sequence's total time with every applied input at an end of its range, the
    latest of the corners run (a corner with a failed step is the latest)."""

    corner: tuple[tuple[str, str, float], ...]  # (parameter, "low" | "high", value [SI])
    how: str  # "all corners" | "one-at-a-time"
    runs: int
    total_time: float | None  # [s] None: a step failed at that corner
    failed: int  # corners with a step that did not reach its end (or not simulated)
    first_failed_step: str | None  # at the worst corner
    bounded: bool  # every applied input uniform or triangular
    unbounded: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "corner": [{"parameter": p, "end": e, "value_si": v} for p, e, v in self.corner],
            "how": self.how,
            "runs": self.runs,
            "total_time_s": self.total_time,
            "failed": self.failed,
            "first_failed_step": self.first_failed_step,
            "bounded": self.bounded,
            "unbounded": list(self.unbounded),
        }


@dataclass(frozen=True)
class SequenceSpread:
    """The Uncertainty sheet's inputs applied to one sequence: the spread of its total
    time [s] over the samples whose every step reached its end. A sample with a step
    that did not is counted in ``failed`` (by its first failed step), never given a
    time; one that could not be simulated, or that the stack refused (not run), in
    ``not_simulated``. Information, not a verdict: no limit names a sequence."""

    sequence: str
    samples: int  # 0: not run (``note`` says why)
    seed: int
    confidence: float
    method: str
    nominal_total_time: float | None  # [s] the deterministic sequence's
    nominal_outcome: str
    total: Spread  # over the samples that reached the end
    quantile_total_time: float | None  # [s] the confidence quantile of those; None: none
    reached: int
    failed: int
    failed_steps: tuple[tuple[str, int], ...]  # (first failed step, samples)
    not_simulated: int
    total_times: tuple[float | None, ...]  # per sample; None: failed or not simulated
    inputs: tuple[SequenceInput, ...]
    worst: SequenceCorner | None
    simulations: int
    wall_time: float  # [s]
    note: str = ""
    failures: tuple[str, ...] = ()  # the first few messages of samples not simulated

    @property
    def ran(self) -> bool:
        return self.samples > 0

    def to_dict(self) -> dict[str, Any]:
        return {
            "samples": self.samples,
            "seed": self.seed,
            "confidence": self.confidence,
            "method": self.method,
            "basis": "information: no limit names a sequence, so the spread is no verdict",
            "note": self.note,
            "nominal_total_time_s": self.nominal_total_time,
            "nominal_outcome": self.nominal_outcome,
            "total_time_s": self.total.to_dict(),
            "quantile_total_time_s": self.quantile_total_time,
            "reached_end": self.reached,
            "failed_step": self.failed,
            "failed_steps": [{"step": s, "samples": n} for s, n in self.failed_steps],
            "not_simulated": self.not_simulated,
            "total_times_s": list(self.total_times),
            "inputs": [i.to_dict() for i in self.inputs],
            "worst_case": None if self.worst is None else self.worst.to_dict(),
            "simulations": self.simulations,
            "wall_time_s": self.wall_time,
            "failures": list(self.failures),
        }
