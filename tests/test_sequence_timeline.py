"""Section 2.6's timeline of each sequence (bopreport.report.sequence_plots): a bar per
step over time and, on the same time axis, the bank's pressure over the steps' runs.

Checked against the sequence as run (its SequenceResult), never against numbers copied
from a figure: each bar spans its step's start_s..end_s (read back from the Axes'
patches); the closing and seal marks sit at the step's start plus its closing and seal
times; the bank's line starts at the first step's bank pressure before and ends at the
last step's after, in the report's unit (1 psi = 0.45359237 kg x 9.80665 m/s^2 per
(0.0254 m)^2 = 6894.757 Pa; 1 bar = 1e5 Pa by definition); a FAIL step is drawn apart and
the legend says so. A one-function workbook has no timeline, and its figures keep their
numbers; with sequences the timelines are figures 1..k and the rest follow in order.
"""

from __future__ import annotations

import dataclasses
import itertools
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from types import SimpleNamespace

import openpyxl
import pytest

from bopreport import pipeline
from bopreport.outcome.stack import (
    TRACE_POINTS,
    BankResult,
    SequenceResult,
    SequenceStepResult,
    bank_trace,
)
from bopreport.report.figures import bank_lines, timeline_key
from bopreport.report.format import prefs_for, user_units
from bopreport.report.sequence_plots import FAIL_BAR, PASS_BAR, sequence_figures
from tests.conftest import make_edited
from tests.test_stack_sequence import BOTTLES, DRY, EDS, SET_POINT, stack_folder

INCH = 0.0254
PSI = 0.45359237 * 9.80665 / INCH**2  # [Pa], 6894.757...
BAR = 1.0e5  # [Pa]
UNITS = {"oilfield": (PSI, "psi"), "SI": (BAR, "bar")}

# a second sequence that runs (one close) and a third the simulation does not build
# (a step "at" 1 s, while the first still moves: not "with" it, so refused): two
# timelines, none for the third
SINGLE = [["single", "1", "csr", "close", "at", None, 0.5, None, None, ""]]
OVERLAP = [
    ["overlap", "1", "bsr", "close", "at", None, 0, None, None, ""],
    ["overlap", "2", "csr", "close", "at", None, 1.0, None, None, ""],
]


def _sequences(path: Path) -> tuple[SequenceResult, ...]:
    return pipeline.simulate_run(path)[4]


def _figure(seq: SequenceResult, system: str = "oilfield"):
    with user_units(prefs_for(system)):
        (fig,) = sequence_figures((seq,)).values()
    steps_ax, bank_ax = fig.axes
    return fig, steps_ax, bank_ax


def _bars(ax) -> list:
    from matplotlib.patches import Rectangle

    return [p for p in ax.patches if isinstance(p, Rectangle)]


def _bank_line(ax, bank: str):
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == f"bank {bank}"]
    return line


# ------------------------------------------------------------------ the sequences run


@pytest.fixture(scope="module")
def stack(tmp_path_factory) -> SimpleNamespace:
    """The three-step sequence on 12 bottles (every step seals or opens, step 3 is
    commanded as step 2 seals), a one-close sequence and one not built, built as the
    command line builds a report; and on 3 bottles, the second close fails."""
    folder = tmp_path_factory.mktemp("timeline")
    path = stack_folder(folder, BOTTLES, EDS + SINGLE + OVERLAP)
    build = pipeline.build(path)
    dry = _sequences(stack_folder(tmp_path_factory.mktemp("dry"), DRY, EDS[:2]))
    return SimpleNamespace(path=path, build=build, eds=build.sequences[0], dry=dry[0])


def test_each_run_step_records_its_bank_over_its_run(stack):
    for step in (*stack.eds.steps, *stack.dry.steps):
        t, p = step.trace_t_s, step.trace_bank_pa
        assert 2 <= len(t) == len(p) <= TRACE_POINTS
        # from the step's command, in time order, to the end of its run (at or past
        # the step's end: the settling tail)
        assert t[0] == step.start_s and all(b >= a for a, b in itertools.pairwise(t))
        assert t[-1] >= step.end_s - 1e-9
        # the run's bank is the step's before and after (the state handed on)
        assert p[0] + 101325.0 == pytest.approx(step.bank_pressure_before_pa + 101325.0, rel=1e-9)
        assert p[-1] == pytest.approx(step.bank_pressure_after_pa, rel=1e-12)


def test_the_trace_is_not_in_results_json(stack):
    from bopreport.results_json import results_json

    doc = results_json(stack.build)
    for entry in doc["sequences"]:
        for step in entry["steps"]:
            assert not any(k.startswith("trace") for k in step)
    step = stack.eds.steps[0]
    # every field is in results.json but the figure's trace and the typed finding
    # (results.json carries its words, "message")
    assert set(step.to_dict()) == {f.name for f in dataclasses.fields(step)} - {
        "trace_t_s",
        "trace_bank_pa",
        "finding",
    }


def test_a_trace_is_thinned_keeping_its_ends():
    t = [i * 0.01 for i in range(1001)]
    p = [3.0e7 - 1.0e4 * i for i in range(1001)]
    tt, pp = bank_trace(t, p, 2.0, points=300)
    assert len(tt) == 300 and tt[0] == 2.0 and tt[-1] == pytest.approx(12.0, rel=1e-15)
    assert pp[0] == p[0] and pp[-1] == p[-1]
    # every kept sample is one of the series' own, shifted by the start
    kept = {round((x - 2.0) / 0.01) for x in tt}
    assert all(p[i] in pp for i in kept)
    assert bank_trace(t[:5], p[:5], 0.0) == (tuple(t[:5]), tuple(p[:5]))  # short: as is


# ------------------------------------------------------------------ the figure


@pytest.mark.parametrize("system", UNITS)
def test_the_bars_span_each_step_and_the_line_its_bank(stack, system):
    seq = stack.eds
    unit_pa, unit = UNITS[system]
    _, steps_ax, bank_ax = _figure(seq, system)
    bars = _bars(steps_ax)
    assert len(bars) == len(seq.steps)
    for bar, step in zip(bars, seq.steps, strict=True):
        assert bar.get_x() == pytest.approx(step.start_s, rel=1e-12, abs=1e-12)
        assert bar.get_x() + bar.get_width() == pytest.approx(step.end_s, rel=1e-12)
    labels = [t.get_text() for t in steps_ax.get_yticklabels()]
    assert labels == [f"{s.step} ({s.function}, {s.action})" for s in seq.steps]
    # the first step on top
    assert bars[0].get_y() < bars[-1].get_y() and steps_ax.yaxis_inverted()
    # the bank: from the first step's before to the last step's after, in the unit
    line = _bank_line(bank_ax, seq.steps[0].bank)
    y = line.get_ydata()
    assert y[0] == pytest.approx(seq.steps[0].bank_pressure_before_pa / unit_pa, rel=1e-9)
    assert y[-1] == pytest.approx(seq.steps[-1].bank_pressure_after_pa / unit_pa, rel=1e-9)
    assert f"[{unit}]" in bank_ax.get_ylabel() and "[s]" in bank_ax.get_xlabel()
    # one time axis: the bars' and the line's
    assert bank_ax.get_shared_x_axes().joined(steps_ax, bank_ax)
    assert steps_ax.get_xlim() == bank_ax.get_xlim()
    x = line.get_xdata()
    assert list(x) == sorted(x)  # time runs forward: a cut tail is not drawn back over
    # at each step's command the line passes through the bank as handed to the step
    for s in seq.steps:
        at = [v for t, v in zip(x, y, strict=True) if t == s.start_s]
        assert at[-1] == pytest.approx(s.bank_pressure_before_pa / unit_pa, rel=1e-9)


def test_the_closing_and_seal_instants_are_marked(stack):
    seq = stack.eds
    _, steps_ax, _ = _figure(seq)
    marks = {"|": [], "D": []}
    for ln in steps_ax.get_lines():
        if ln.get_marker() in marks:
            marks[ln.get_marker()] += [(float(ln.get_xdata()[0]), float(ln.get_ydata()[0]))]
    closed = [(s.start_s + s.closing_time_s, i) for i, s in enumerate(seq.steps)]
    sealed = [(s.start_s + s.seal_time_s, i) for i, s in enumerate(seq.steps) if s.seal_time_s]
    assert marks["|"] == closed and marks["D"] == sealed
    assert len(sealed) == 2  # the two closes; the open has no seal


def test_a_tail_cut_by_the_next_command_drops_there(stack):
    seq = stack.eds
    two, three = seq.steps[1:]
    assert two.trace_t_s[-1] > three.start_s  # step 3 is commanded during step 2's tail
    (line,) = bank_lines(seq)
    assert line.steps_down
    at = [p for t, p in zip(line.t, line.p, strict=True) if t == three.start_s]
    # the line reaches step 3's command on step 2's run, then drops to what was handed on
    assert len(at) == 2 and at[0] > at[1]
    assert at[1] == pytest.approx(three.bank_pressure_before_pa, rel=1e-9)
    assert "drops to the pressure handed on" in _caption(stack, 1)


def test_a_fail_step_is_drawn_apart_and_the_legend_says_so(stack):
    seq = stack.dry
    assert [s.outcome for s in seq.steps] == ["PASS", "FAIL"]
    _, steps_ax, _ = _figure(seq)
    ok, failed = _bars(steps_ax)
    assert ok.get_hatch() is None and failed.get_hatch() == FAIL_BAR["hatch"]
    assert ok.get_facecolor() != failed.get_facecolor()
    assert ok.get_edgecolor() != failed.get_edgecolor()
    legend = {t.get_text() for t in steps_ax.get_legend().get_texts()}
    assert any(t.startswith("FAIL") for t in legend)
    words = [t.get_text() for t in steps_ax.texts]
    assert words == ["sealed", "FAIL"]
    # a sequence with no FAIL has no FAIL key
    _, steps_ax, _ = _figure(stack.eds)
    assert not any("FAIL" in t.get_text() for t in steps_ax.get_legend().get_texts())
    assert all(b.get_hatch() is None for b in _bars(steps_ax))
    assert PASS_BAR.get("hatch") is None


def test_without_a_recorded_run_only_the_before_and_after_are_drawn(stack):
    # steps as an earlier tool recorded them: the bank before and after, no trace
    steps = tuple(dataclasses.replace(s, trace_t_s=(), trace_bank_pa=()) for s in stack.eds.steps)
    seq = dataclasses.replace(stack.eds, steps=steps)
    _, _, bank_ax = _figure(seq)
    (drawn,) = bank_ax.get_lines()
    assert drawn.get_linestyle() == "None" and drawn.get_marker() == "o"
    expect = [v for s in steps for v in (s.bank_pressure_before_pa, s.bank_pressure_after_pa)]
    assert list(drawn.get_ydata()) == pytest.approx([v / PSI for v in expect], rel=1e-12)
    assert list(drawn.get_xdata()) == [v for s in steps for v in (s.start_s, s.end_s)]


def test_a_regulated_source_is_drawn_at_its_pressure(tmp_path):
    path = stack_folder(tmp_path, BOTTLES, EDS[:2])
    wb = openpyxl.load_workbook(path)
    ws = wb["Banks"]
    ws["B2"] = "regulated"
    for col in "DEFH":
        ws[f"{col}2"] = None
    wb.save(path)
    (seq,) = _sequences(path)
    _, _, bank_ax = _figure(seq)
    y = _bank_line(bank_ax, "surface").get_ydata()
    assert list(y) == pytest.approx([SET_POINT / PSI] * len(y), rel=1e-12)
    assert "regulated source holds its pressure" in _caption_of(seq)


# ------------------------------------------------------------------ the report


def _caption_of(seq: SequenceResult) -> str:
    from bopreport.report.figures import timeline_caption

    return timeline_caption(seq)


def _caption(stack, number: int) -> str:
    from bopreport.report.context import build_context

    refs = [t.figure for t in build_context(stack.build).sequences if t.figure]
    return refs[number - 1].caption


def _numbers(context) -> list[str]:
    """The figure numbers in the order the template prints them."""
    out = [t.figure.number for t in context.sequences if t.figure is not None]
    out += [f.number for f in context.curve_figures]
    out += [f.number for s in context.plot_sections for f in s.figures]
    if context.uncertainty is not None:
        out += [str(context.uncertainty.tornado_number), str(context.uncertainty.cdf_number)]
    if context.measurements is not None:
        out += [str(context.measurements.times_number)]
    return out


def test_a_timeline_for_each_sequence_run_numbered_first(stack):
    from bopreport.report import plots
    from bopreport.report.context import build_context

    context = build_context(stack.build)
    run, single, overlap = context.sequences
    assert overlap.figure is None and stack.build.sequences[2].outcome == "NOT RUN"
    assert [run.figure.key, single.figure.key] == [timeline_key(1), timeline_key(2)]
    figures = plots.build_figures(stack.build)
    assert set(context.figure_keys) == set(figures)
    assert {k for k in figures if k.startswith("sequence_")} == {timeline_key(1), timeline_key(2)}
    numbers = _numbers(context)
    assert numbers == [str(i) for i in range(1, len(numbers) + 1)]
    assert run.figure.caption.startswith("Sequence eds,")


def test_a_one_function_workbook_has_no_timeline(tmp_path):
    from bopreport.report import plots
    from bopreport.report.context import build_context

    path = make_edited(tmp_path, drop=("Uncertainty", "Measurements", "Calibration"))
    build = pipeline.build(path)
    assert build.sequences == ()
    context = build_context(build)
    figures = plots.build_figures(build)
    assert not any(k.startswith("sequence_") for k in figures)
    assert set(context.figure_keys) == set(figures)
    assert context.sequences == ()
    # numbered from 1 in print order, as before the timelines
    numbers = _numbers(context)
    assert numbers == [str(i) for i in range(1, len(numbers) + 1)]
    assert context.curve_figures[0].number == "1"


def test_the_timeline_svg_keeps_what_it_refers_to(stack):
    """The PDF's lean copy keeps the hatch's pattern and the clip paths (ids referred
    to by url(#...)), so the FAIL bar is drawn hatched in the PDF."""
    from bopreport.report.plots import to_svg
    from bopreport.report.svg_lean import lean_svg

    fig, _, _ = _figure(stack.dry)
    lean = lean_svg(to_svg(fig))
    root = ET.fromstring(lean)
    ids = {el.get("id") for el in root.iter() if el.get("id")}
    wanted = set(re.findall(rb"url\(#([^)]+)\)", lean))
    assert wanted and {w.decode() for w in wanted} <= ids
    assert any(el.tag.endswith("pattern") for el in root.iter())  # the hatch


def test_the_page_holds_the_figure(stack):
    """Rendered as the PDF is (WeasyPrint, the real SVG): each timeline lies within the
    page's content box, and section 2.6's tables still hold their text."""
    from weasyprint.formatting_structure import boxes

    from bopreport import report
    from bopreport.report import plots
    from bopreport.report.render import render_html
    from tests.test_report_tables import _render, _walk, table_problems

    figures = {k: plots.to_svg(f) for k, f in plots.build_figures(stack.build).items()}
    context = report.build_context(stack.build)
    document = _render(render_html(context, figures))
    found = []
    for page in document.pages:
        box = page._page_box
        x0, y0 = box.content_box_x(), box.content_box_y()
        for b in _walk(box):
            if isinstance(b, boxes.ReplacedBox) and str(b.element.get("alt", "")).startswith(
                "Sequence "
            ):
                found.append(b.element.get("alt")[:20])
                assert b.position_x >= x0 - 0.5 and b.position_y >= y0 - 0.5
                assert b.position_x + b.margin_width() <= x0 + box.width + 0.5
                assert b.position_y + b.margin_height() <= y0 + box.height + 0.5
    assert found == ["Sequence eds, times ", "Sequence single, tim"]
    assert not table_problems(document)


def test_nothing_is_drawn_for_a_sequence_not_run():
    assert sequence_figures(()) == {}
    refused = SequenceResult("s", (), (), None, "NOT RUN", None, "not built yet")
    assert sequence_figures((refused,)) == {}
    # a step with no bank result (a direct caller) is still drawn, as an accumulator
    step = SequenceStepResult(
        "1", "bsr", "close", "surface", 0.0, 4.0, 4.5, 4.5, 0.01, 2.0e7, 1.8e7, 9e6, "PASS", "",
        trace_t_s=(0.0, 5.0), trace_bank_pa=(2.0e7, 1.8e7),
    )  # fmt: skip
    seq = SequenceResult("s", (step,), (BankResult("other", "s", 1, 1, 0, None),), 4.5, "PASS",
                         None, "")  # fmt: skip
    (line,) = bank_lines(seq)
    assert not line.regulated and line.t == (0.0, 5.0)
