"""Figures of the report (bopreport.report.plots): units on every axis, values scaled as stated,
events and limits drawn, stalls shown as stalls.

The Result here is built by hand from a closed-form motion (constant-velocity close of
a 0.5 m stroke in 5 s, so x(t) = 0.1 m/s t), so every expected number follows from the
unit conversions in the plots module's docstring: 0.5 m -> 500 mm, 0.1 m/s -> 100 mm/s,
1e-3 m^3/s -> 60 L/min, 1e7 Pa -> 100 bar.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bopreport.outcome import ClosingCurve
from bopreport.report import plots
from bopreport.report.figures import figure_plan
from bopreport.report.format import prefs_for, user_units
from bopreport.simulation.findings import Finding
from bopreport.simulation.results import Event, Result

STROKE = 0.5  # [m]
T_CLOSE = 5.0  # [s]
T_SEAL = 5.4  # [s]
P_SET = 1.0e7  # [Pa]


# a ram at rest at 0.2 m of its 0.5 m stroke, 90 kN against the 30 kN the supply gives
STALL = Finding(
    "run_does_not_move",
    where="close",
    values={
        "travel": 0.2,
        "stroke": 0.5,
        "available": 30e3,
        "resisting": 90e3,
        "supply": 10e6,
        "required": 30e6,
        "operators": 1.0,
    },
)


def _result(bank: bool = False, closed: bool = True) -> Result:
    t = np.linspace(0.0, 10.0, 1001)
    x = np.minimum(t / T_CLOSE, 1.0) * STROKE if closed else np.minimum(t, 2.0) * 0.1
    v = np.gradient(x, t)
    q = v * 0.01  # A_p = 0.01 m^2 -> Q = 1e-3 m^3/s while moving
    series = {
        "x": x,
        "v": v,
        "p_close_chamber": np.where(t < T_CLOSE, 0.3, 1.0) * P_SET,
        "p_open_chamber": np.where(t < T_CLOSE, 2e5, 0.0),
        "p_regulator": np.full_like(t, P_SET),
        "p_vent": np.zeros_like(t),
        "Q_supply": q,
        "Q_close": q,
        "Q_open": q * 0.97,
        "Q_vent": q * 0.97,
        "spm_signal": np.clip(t / 0.5, 0.0, 1.0),
        "F_pressure": np.full_like(t, 3.0e4),
        "F_well": np.full_like(t, 5.0e3),
        "F_friction": np.full_like(t, 2.0e3),
        "F_drag": 0.5 * 1200 * v**2 * 0.09,
        "F_shear": np.zeros_like(t),
        "F_stop": np.where(t >= T_CLOSE, 2.3e4, 0.0),
        "F_net": np.zeros_like(t),
        "V_delivered": x * 0.01,
        "V_chamber_in": x * 0.01,
    }
    if bank:
        series["p_bank"] = np.linspace(2.07e7, 1.8e7, t.size)
    units = dict.fromkeys(series, "")
    events = (Event("closed", T_CLOSE), Event("sealed", T_SEAL)) if closed else ()
    return Result(
        scenario="scenario_1",
        operation="close",
        drill_pipe=False,
        closed=closed,
        stalled=not closed,
        closing_time=T_CLOSE if closed else None,
        seal_time=T_SEAL if closed else None,
        outcome=Finding("run_sealed", t0=T_CLOSE, t1=T_SEAL, values={"seal_pressure": 1e7})
        if closed
        else STALL,
        t=t,
        series=series,
        units=units,
        events=events,
    )


def _line_max(ax, label: str) -> float:
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == label]
    return float(np.nanmax(line.get_ydata()))


def test_response_panels_units_and_scaling() -> None:
    fig = plots.plot_response(_result())
    axes = [ax for ax in fig.axes if ax.get_ylabel() and ax.get_ylabel() != "psi"]
    labels = [ax.get_ylabel() for ax in axes]
    assert labels == [
        "flow [L/min]",
        "pressure [bar]",
        "position [mm]",
        "velocity [mm/s]",
        "opening [%]",
    ]
    assert axes[-1].get_xlabel().endswith("[s]")
    assert _line_max(axes[2], "ram position") == pytest.approx(500.0)  # 0.5 m
    assert _line_max(axes[3], "ram velocity") == pytest.approx(100.0, rel=1e-6)  # 0.1 m/s
    flow = _line_max(axes[0], "close line")
    assert flow == pytest.approx(60.0, rel=1e-6)  # 1e-3 m^3/s
    assert _line_max(axes[1], "close chamber") == pytest.approx(100.0)  # 1e7 Pa
    assert _line_max(axes[4], "SPM close valve") == pytest.approx(100.0)
    # one unit system: no second axis in the other one
    assert not [c for ax in axes for c in ax.child_axes]


def test_response_in_oilfield_units() -> None:
    """A report in oilfield units draws its axes in them: 0.5 m = 19.685 in (0.0254 m
    an inch), 0.1 m/s = 3.937 in/s, 1e-3 m^3/s = 15.850 gpm (3.785411784e-3 m^3 a US gal),
    1e7 Pa = 1450.38 psi (6894.757 Pa a psi)."""
    with user_units(prefs_for("oilfield")):
        fig = plots.plot_response(_result())
    axes = [ax for ax in fig.axes if ax.get_ylabel()]
    assert [ax.get_ylabel() for ax in axes] == [
        "flow [gpm]",
        "pressure [psi]",
        "position [in]",
        "velocity [in/s]",
        "opening [%]",
    ]
    assert _line_max(axes[0], "close line") == pytest.approx(15.850323, rel=1e-6)
    assert _line_max(axes[1], "close chamber") == pytest.approx(1450.3774, rel=1e-6)
    assert _line_max(axes[2], "ram position") == pytest.approx(19.685039, rel=1e-6)
    assert _line_max(axes[3], "ram velocity") == pytest.approx(3.9370079, rel=1e-6)


def test_events_marked_on_every_panel() -> None:
    fig = plots.plot_response(_result())
    panels = [ax for ax in fig.axes if ax.get_ylabel() not in ("", "psi")]
    for ax in panels:
        verticals = {
            float(ln.get_xdata()[0])
            for ln in ax.get_lines()
            if len(set(np.atleast_1d(ln.get_xdata()))) == 1
        }
        assert {T_CLOSE, T_SEAL} <= verticals
    key = panels[0].get_title(loc="left").split("\n")[0]
    # 3 significant figures, as the report prints times (5.00 s, 5.40 s)
    assert "closed 5.00 s" in key and "sealed 5.40 s" in key


def test_stalled_response_says_so_and_marks_no_closing() -> None:
    fig = plots.plot_response(_result(closed=False))
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any(t.startswith("STALLED") for t in texts)
    (caption,) = [c for k, c, _ in figure_plan(_result(closed=False)) if k == "response"]
    # the stall's own words in the report's units (mm): 0.2 m of a 0.5 m stroke
    assert "STALLED: does not close: the ram stopped at 200 mm of 500 mm." in caption
    panels = [ax for ax in fig.axes if ax.get_ylabel() not in ("", "psi")]
    assert "closed" not in panels[0].get_title(loc="left")  # no closing time to mark


def test_stalled_shear_draws_the_peak_it_did_not_reach() -> None:
    """A ram stopped in the pipe: the F_shear curve is the resistance up to where it
    stopped (here 60 kN of a 200 kN profile peak), so the peak is drawn as its own line."""
    r = _result(closed=False)
    r.series["F_shear"] = np.minimum(r.t, 2.0) * 3.0e4  # rises to 60 kN, then held
    r = dataclasses.replace(r, quasi_static={"peak_shear_force": 2.0e5})
    assert plots.unreached_shear_peak(r) == 2.0e5
    top = plots.plot_forces(r).axes[0]
    peaks = [ln for ln in top.get_lines() if list(np.atleast_1d(ln.get_ydata())) == [200.0] * 2]
    assert peaks, "the 200 kN peak is drawn"
    assert any("peak shear force needed 200 kN" in t.get_text() for t in top.texts)
    reached = dataclasses.replace(r, quasi_static={"peak_shear_force": 6.0e4})
    assert plots.unreached_shear_peak(reached) is None  # reached: nothing to add


def test_forces_in_kN() -> None:
    fig = plots.plot_forces(_result())
    top = fig.axes[0]
    assert top.get_ylabel() == "force [kN]"
    assert _line_max(top, "pressure force") == pytest.approx(30.0)  # 3e4 N
    labels = {ln.get_label() for ln in top.get_lines()}
    assert {
        "seal friction",
        "mud drag",
        "shear (pipe)",
        "end stop",
        "well on rod",
    } <= labels


def test_accumulator_figure_only_with_a_bank() -> None:
    assert [k for k, _, _ in figure_plan(_result())] == ["response", "forces"]
    assert [k for k, _, _ in figure_plan(_result(bank=True))] == [
        "response",
        "forces",
        "supply",
    ]
    fig = plots.plot_supply(_result(bank=True))
    assert fig.axes[0].get_ylabel() == "pressure [bar]"
    assert _line_max(fig.axes[0], "accumulator bank") == pytest.approx(207.0)
    vol = [ax for ax in fig.axes if ax.get_ylabel() == "volume [L]"][0]
    assert _line_max(vol, "delivered by the source") == pytest.approx(5.0)  # 0.5 m x 0.01 m^2


def test_closing_curve_limit_and_stalls() -> None:
    pressures = tuple(p * 1e5 for p in (20.0, 40.0, 60.0, 80.0, 100.0))
    closing = (None, None, 12.0, 9.0, 7.0)
    curve = ClosingCurve(
        "scenario_1",
        pressures,
        closing,
        tuple(None if c is None else c + 0.4 for c in closing),
        30.0,
        "API 16D surface ram 30 s",
    )
    fig = plots.plot_closing_curve(curve, set_point=100e5, minimum=55e5)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "regulator set point [bar]"
    assert ax.get_ylabel() == "time [s]"
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    horizontal = [
        ln
        for ln in ax.get_lines()
        if len(set(np.atleast_1d(ln.get_ydata()))) == 1 and ln.get_ydata()[0] == 30.0
    ]
    assert horizontal, "the governing limit is drawn at 30 s"
    y = np.asarray(lines["closing time"].get_ydata(), dtype=float)
    assert np.isnan(y[:2]).all()  # no time is drawn where the ram stalls
    assert y[2:].tolist() == [12.0, 9.0, 7.0]
    stall = [k for k in lines if k.startswith("stall")]
    assert stall == ["stall: does not close (2 of 5)"]
    assert len(lines[stall[0]].get_xdata()) == 2
    annotations = " ".join(t.get_text() for t in ax.texts)
    assert "governing limit: API 16D surface ram 30 s" in annotations
    assert "set point 100.0 bar" in annotations  # the text's 4 figures (fmt_p)


def test_thin_keeps_extremes() -> None:
    t = np.linspace(0.0, 1.0, 100_001)
    y = np.sin(40 * t)
    y[54_321] = 5.0  # a one-sample spike must survive
    tt, yy = plots.thin(t, y, 2000)
    assert len(tt) <= 2100
    assert yy.max() == 5.0 and yy.min() == y.min()
    assert tt[0] == t[0] and tt[-1] == t[-1]
    short_t, short_y = plots.thin(t[:10], y[:10], 2000)
    assert short_t is t[:10].base or np.array_equal(short_t, t[:10])
    assert np.array_equal(short_y, y[:10])


def test_svg_is_self_contained_and_deterministic() -> None:
    fig = plots.plot_forces(_result())
    svg = plots.to_svg(fig)
    assert svg.lstrip().startswith(b"<?xml") and b"<svg" in svg
    assert b"<image" not in svg and b"file:" not in svg  # nothing to fetch
    assert plots.to_svg(fig) == svg  # deterministic: no date, stable ids
