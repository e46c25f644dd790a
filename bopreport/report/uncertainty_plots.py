"""Figures of the uncertainty study: the tornado of seal time and its empirical CDF."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from bopreport.outcome import ScenarioSpread, UncertaintyResult
from bopreport.report.format import scenario_title
from bopreport.report.style import _LINES, _new_figure, _style, measured_layout
from bopreport.report.uncertainty import SEAL_CDF, TORNADO

if TYPE_CHECKING:
    from matplotlib.figure import Figure

_LOW, _HIGH = "#1f4e9c", "#c0392b"


def _tornado_axis(ax: Any, s: ScenarioSpread, names: list[str]) -> None:
    nominal = s.nominal_seal_time
    finite = [v for r in s.sensitivity for v in (r.low, r.high) if v is not None]
    ax.set_title(scenario_title(s.scenario))
    if not finite:
        ax.set_axis_off()
        ax.text(0.5, 0.5, "did not seal at any bound", ha="center", va="center",
                transform=ax.transAxes)  # fmt: skip
        return
    ref = nominal if nominal is not None else (np.median(finite) if finite else 0.0)
    span = [*finite, ref]
    lo, hi = min(span), max(span)
    pad = 0.08 * (hi - lo) if hi > lo else 0.05 * max(abs(ref), 1.0)
    right = hi + 2 * pad
    order = sorted(
        range(len(s.sensitivity)),
        key=lambda j: abs((s.sensitivity[j].high or right) - (s.sensitivity[j].low or right)),
    )
    for y, j in enumerate(order):
        r = s.sensitivity[j]
        for value, colour, label in ((r.low, _LOW, "input at low"), (r.high, _HIGH, "at high")):
            end = right if value is None else value
            ax.barh(
                y,
                end - ref,
                left=ref,
                height=0.6,
                color=colour,
                alpha=0.85,
                hatch="//" if value is None else None,
                label=label if y == 0 else "_",
            )
    rho = {
        j: "" if r.rank_correlation is None else f" (\u03c1 {r.rank_correlation:+.2f})"
        for j, r in enumerate(s.sensitivity)
    }
    ax.set_yticks(range(len(order)), [names[j] + rho[j] for j in order])
    ax.axvline(ref, color="#000000", linewidth=1.0)
    ax.set_xlim(lo - pad, right)
    ax.set_xlabel("seal time [s]")
    ax.legend(loc="lower right")


def plot_tornado(u: UncertaintyResult) -> Figure:
    """Seal time with each input at its low and high bound, one panel per scenario."""
    names = [i.parameter for i in u.inputs]
    with _style():
        height = 0.9 + 0.32 * len(names) * len(u.scenarios) + 0.5 * len(u.scenarios)
        fig = _new_figure(height, layout=None)
        axes = fig.subplots(len(u.scenarios), 1, squeeze=False)[:, 0]
        for ax, s in zip(axes, u.scenarios, strict=True):
            _tornado_axis(ax, s, names)
        measured_layout(fig, axes)
    return fig


def plot_seal_cdf(u: UncertaintyResult) -> Figure:
    """Empirical CDF of the seal time per scenario, with every applicable limit."""
    with _style():
        fig = _new_figure(3.2, layout=None)
        ax = fig.subplots(1, 1)
        lo, hi = math.inf, 0.0
        for i, s in enumerate(u.scenarios):
            sealed = np.sort([t for t in s.seal_times if t is not None])
            n = len(s.seal_times)
            colour, dash = _LINES[i % len(_LINES)]
            if sealed.size:
                y = np.arange(1, sealed.size + 1) / n
                ax.step(
                    np.r_[sealed[0], sealed],
                    np.r_[0.0, y],
                    where="post",
                    color=colour,
                    linestyle=dash,
                    label=f"{scenario_title(s.scenario)} ({sealed.size} of {n} sealed)",
                )
                lo, hi = min(lo, float(sealed[0])), max(hi, float(sealed[-1]))
        if not math.isfinite(lo):
            lo, hi = 0.0, 1.0
        pad = 0.1 * (hi - lo) if hi > lo else 0.05 * max(hi, 1.0)
        left, right = max(lo - pad, 0.0), hi + pad
        limits = sorted({e.limit for s in u.scenarios for e in s.exceedance})
        # the limits are often far beyond the spread: the axis shows the spread, and a
        # limit only when it is near enough not to squash it
        shown = [lim for lim in limits if lim <= right + 2.0 * (right - left)]
        right = max([right, *(1.03 * lim for lim in shown)])
        for lim in shown:
            ax.axvline(lim, color="#000000", linewidth=1.2)
            ax.annotate(
                f"limit {lim:g} s",
                xy=(lim, 0.5),
                xycoords=("data", "axes fraction"),
                xytext=(-2, 0),
                textcoords="offset points",
                rotation=90,
                ha="right",
                va="center",
                fontsize=6.8,
            )
        beyond = [f"{lim:g} s" for lim in limits if lim not in shown]
        if beyond:
            ax.annotate(
                f"limits {', '.join(beyond)}: beyond the right edge \u2192",
                xy=(0.99, 0.04),
                xycoords="axes fraction",
                ha="right",
                fontsize=7,
            )
        ax.axhline(u.confidence, color="#555555", linewidth=0.8, linestyle=(0, (1, 1.5)))
        ax.set_xlim(left, right)
        ax.set_ylim(0.0, 1.02)
        ax.set_xlabel("seal time [s]")
        ax.set_ylabel("fraction of samples sealed by then")
        ax.legend(loc="upper left")
        measured_layout(fig, [ax])
    return fig


def uncertainty_figures(u: UncertaintyResult | None) -> dict[str, Figure]:
    if u is None:
        return {}
    return {TORNADO: plot_tornado(u), SEAL_CDF: plot_seal_cdf(u)}
