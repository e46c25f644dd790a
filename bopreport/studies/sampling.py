"""Uncertain inputs: their distributions, a Latin-hypercube design, and a sample applied to
the parameters (by path, :func:`~bopreport.studies.paths.replace_path`, or, for a table
factor, by rebuilding the circuit).

Distributions (scipy.stats), from a row's low and high [SI]:

- ``uniform``: between low and high;
- ``triangular``: low .. high with the workbook value as the mode;
- ``normal``: mean (low + high) / 2, sigma (high - low) / 4, so low/high = mean -/+ 2 sigma;
- ``lognormal``: the same on ln(value): median sqrt(low high), sigma_ln ln(high/low) / 4.

Each is truncated to the parameter's valid range (``UncertainInput.support``), so no sample
is a value the workbook would refuse; for uniform and triangular this changes nothing
(low and high were checked to lie inside it).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from bopreport.parameters import (
    LINE_NAMES,
    Circuit,
    FitParameter,
    Line,
    Parameters,
    UncertainInput,
)
from bopreport.studies.paths import replace_path
from bopreport.studies.regulator import REGULATOR, with_regulator

if TYPE_CHECKING:  # scipy.stats (~0.5 s) is imported by a study only, not by simulate
    from scipy import stats


def distribution(inp: UncertainInput) -> stats.rv_continuous:
    """The frozen scipy.stats distribution of one input (before truncation)."""
    from scipy import stats

    lo, hi = inp.low, inp.high
    if inp.distribution == "uniform":
        return stats.uniform(loc=lo, scale=hi - lo)
    if inp.distribution == "triangular":
        return stats.triang(c=(inp.nominal - lo) / (hi - lo), loc=lo, scale=hi - lo)
    if inp.distribution == "normal":
        return stats.norm(loc=0.5 * (lo + hi), scale=0.25 * (hi - lo))
    if inp.distribution == "lognormal":
        mu = 0.5 * (math.log(lo) + math.log(hi))
        return stats.lognorm(s=0.25 * (math.log(hi) - math.log(lo)), scale=math.exp(mu))
    raise ValueError(f"unknown distribution {inp.distribution!r}")


def ppf(inp: UncertainInput, u: np.ndarray) -> np.ndarray:
    """Values [SI] at the probabilities ``u`` of the input's distribution truncated to its
    valid range: F^-1(F(a) + u (F(b) - F(a))). A degenerate row (low = high, which the
    workbook refuses but a caller may build) is that value at every probability."""
    if inp.low == inp.high:
        return np.full(np.shape(u), float(inp.low))
    dist = distribution(inp)
    a, b = inp.support
    fa = float(dist.cdf(a)) if a is not None else 0.0
    fb = float(dist.cdf(b)) if b is not None else 1.0
    return np.asarray(dist.ppf(fa + np.asarray(u, dtype=float) * (fb - fa)), dtype=float)


def unit_design(dimensions: int, samples: int, seed: int) -> np.ndarray:
    """(samples, dimensions) Latin-hypercube probabilities in (0, 1): each column has one
    value in each of the ``samples`` strata [i/n, (i+1)/n)."""
    from scipy.stats import qmc

    return qmc.LatinHypercube(d=dimensions, rng=np.random.default_rng(seed)).random(samples)


def design(inputs: Sequence[UncertainInput], samples: int, seed: int) -> np.ndarray:
    """(samples, inputs) values [SI] of the Latin-hypercube sample of all inputs together."""
    u = unit_design(len(inputs), samples, seed)
    return np.column_stack([ppf(inp, u[:, j]) for j, inp in enumerate(inputs)])


def one_at_a_time(inputs: Sequence[UncertainInput]) -> np.ndarray:
    """(2 x inputs, inputs) rows: each input at its low then its high, the others nominal."""
    nominal = np.array([inp.nominal for inp in inputs], dtype=float)
    rows = []
    for j, inp in enumerate(inputs):
        for end in (inp.low, inp.high):
            row = nominal.copy()
            row[j] = end
            rows.append(row)
    return np.array(rows).reshape(-1, len(inputs))


# --------------------------------------------------------------------- table factors


def _lines(circuit: Circuit, change: Callable[[Line], Line]) -> Circuit:
    return Circuit(*(change(circuit.line(n)) for n in LINE_NAMES))


def loss_factor(circuit: Circuit, f: float) -> Circuit:
    """Every component's K times ``f`` (the SPM valve's too)."""
    return _lines(
        circuit,
        lambda line: dataclasses.replace(
            line,
            components=tuple(
                dataclasses.replace(c, loss_coefficient=c.loss_coefficient * f)
                for c in line.components
            ),
        ),
    )


def length_factor(circuit: Circuit, f: float) -> Circuit:
    """Every run's length times ``f``; the elevation changes stay (the depths are known)."""
    return _lines(
        circuit,
        lambda line: dataclasses.replace(
            line,
            segments=tuple(dataclasses.replace(s, length=s.length * f) for s in line.segments),
        ),
    )


def roughness_factor(circuit: Circuit, f: float) -> Circuit:
    """Every run's wall roughness times ``f``."""
    return _lines(
        circuit,
        lambda line: dataclasses.replace(
            line,
            segments=tuple(
                dataclasses.replace(s, roughness=s.roughness * f) for s in line.segments
            ),
        ),
    )


FACTORS: dict[str, Callable[[Circuit, float], Circuit]] = {
    "Components.loss_factor": loss_factor,
    "Piping.length_factor": length_factor,
    "Piping.roughness_factor": roughness_factor,
}


def apply(params: Parameters, inp: UncertainInput | FitParameter, value: float) -> Parameters:
    """The parameters with one input (an Uncertainty or a Calibration row) set to ``value`` [SI]."""
    if inp.is_factor:
        return replace_path(params, "circuit", FACTORS[inp.parameter](params.circuit, value))
    for path in inp.paths:
        if path == REGULATOR:
            # the seal pressure belongs to the ram: it stays at the workbook's while the
            # set point varies (else a lower set point would "seal" at a lower pressure)
            params = with_regulator(params, float(value))
        else:
            params = replace_path(params, path, float(value))
    return params


def with_sample(
    params: Parameters, inputs: Sequence[UncertainInput], values: Sequence[float]
) -> Parameters:
    """The parameters of one sample: every input set to its value."""
    for inp, v in zip(inputs, values, strict=True):
        params = apply(params, inp, v)
    return params
