"""What a reviewer read on the PDF pages of the shipped examples, held by the report's own
text (the HTML of build_context/render_html and the figures' SVG text, as
tests/test_report_units.py reads them):

- the opening is an opening: section 1.2 gives the pressurised chamber's fluid and peak
  (the open chamber's when opening: the close chamber then vents), its figures name the
  open valve, the open command, the force toward opening and mark "opened";
- the minimum set point search states its tolerance as section 5.2 states its stop;
- page 1's assumed seal-off quotes figures that reproduce the seal pressure it prints;
- section 2's numbers follow one another; the bank check names the control system's
  RWP as its charge pressure; the simulated function is marked once;
- one unit system: the verdict's reason, the defaults list, the sizing tables' degrees;
- the closing-curve and response figures keep every vertical line inside the axes.
"""

from __future__ import annotations

import dataclasses
import html as htmllib
import re
from pathlib import Path

import numpy as np
import pytest

from bopreport import pipeline
from bopreport.constants import PSI
from bopreport.report import build_context, plots
from bopreport.report.format import report_prefs, user_units
from bopreport.report.render import render_html
from tests.test_report_units import _svg_texts

ROOT = Path(__file__).resolve().parents[1]


def _text(markup: str) -> str:
    """The page text: tags dropped, entities read, whitespace and soft breaks folded."""
    text = htmllib.unescape(re.sub(r"<[^>]+>", " ", markup)).replace("\u200b", "")
    return re.sub(r"\s+", " ", text)


@dataclasses.dataclass
class Report:
    build: object
    html: str
    text: str
    figures: dict[str, list[str]]  # key -> the SVG's texts


def _report(stem: str) -> Report:
    build = pipeline.build(ROOT / "input_sheets" / f"{stem}.xlsx", samples=4)
    svgs = {k: plots.to_svg(f) for k, f in plots.build_figures(build).items()}
    markup = render_html(build_context(build), svgs)
    return Report(build, markup, _text(markup), {k: _svg_texts(v) for k, v in svgs.items()})


@pytest.fixture(scope="module")
def surface() -> Report:
    # oilfield (psi, gal), seal-off assumed (no MOPFLPS), a Functions sheet, no sequence
    return _report("surface_13_5_8_10k")


@pytest.fixture(scope="module")
def thesis() -> Report:
    # a shear ram that stalls (scenario 2), an opening, a minimum at the seal floor
    return _report("thesis_case")


def _fmt(build, fn, *args) -> str:
    with user_units(report_prefs(build.loaded)):
        return fn(*args)


# ------------------------------------------------------------------ A: the opening


def _scenario_rows(markup: str) -> dict[str, list[str]]:
    """Section 1.2's rows, by the scenario's title, as cell texts."""
    table = markup.split("Closing and seal times</h3>", 1)[1].split("</table>", 1)[0]
    rows = {}
    for tr in re.findall(r"<tr>(.*?)</tr>", table, flags=re.S):
        cells = [_text(c).strip() for c in re.findall(r"<t[dh][^>]*>(.*?)</t[dh]>", tr, re.S)]
        rows[cells[0]] = cells
    return rows


def test_the_opening_row_gives_the_open_chamber(surface: Report) -> None:
    """The opening pressurises the open chamber, the close chamber vents: its row's peak
    is the open chamber's (the p_open_chamber series' maximum), above the vented close
    chamber's, under headers that say 'pressurised chamber'."""
    from bopreport.report.format import fmt_pressure

    rows = _scenario_rows(surface.html)
    header = next(cells for title, cells in rows.items() if title == "Scenario")
    assert "Fluid into the pressurised chamber" in header
    assert "Peak pressurised-chamber pressure" in header
    opening = next(cells for title, cells in rows.items() if title.startswith("Opening"))
    run = surface.build.scenarios["opening"]
    p_open = float(np.max(run.series["p_open_chamber"]))
    p_close = float(np.max(run.series["p_close_chamber"]))
    assert p_open > p_close  # the pressurised side peaks higher than the vented one
    assert opening[-1] == _fmt(surface.build, fmt_pressure, p_open)
    assert opening[-1] != _fmt(surface.build, fmt_pressure, p_close)
    assert "pressurised: open chamber" in opening[0]
    close = next(cells for title, cells in rows.items() if title.startswith("Scenario 1"))
    closing = surface.build.scenarios["scenario_1"]
    peak = float(np.max(closing.series["p_close_chamber"]))
    assert close[-1] == _fmt(surface.build, fmt_pressure, peak)


def test_the_opening_figures_name_the_opening(thesis: Report) -> None:
    texts = " ".join(thesis.figures["opening_response"])
    assert "SPM open valve opening (the close valve stays open to vent)" in texts
    assert "time since the open command [s]" in texts
    assert "close command" not in texts
    opened = thesis.build.scenarios["opening"].event_time("opened")
    assert opened is not None
    assert f"opened {opened:#.3g}".rstrip(".") in texts  # the event key names it
    forces = " ".join(thesis.figures["opening_forces"])
    assert "time since the open command [s]" in forces
    closing = " ".join(thesis.figures["scenario_1_response"])
    assert "SPM close valve opening (the open valve stays open to vent)" in closing
    assert "time since the close command [s]" in closing


def test_the_opening_captions_say_opening(thesis: Report) -> None:
    section = thesis.text.split("Opening: open the closed ram", 2)[-1]
    assert "pressure force toward opening" in section
    assert "positive when it opposes opening" in section
    assert "(opened, stalled)" in section


def test_the_opening_force_is_drawn_toward_opening(thesis: Report) -> None:
    """The F_ series are signed toward closing (simulation.results): an opening's pressure
    force is negative there, and the figure draws it negated, positive toward opening."""
    run = thesis.build.scenarios["opening"]
    fig = plots.plot_forces(run)
    line = next(ln for ln in fig.axes[0].get_lines() if ln.get_label() == "pressure force")
    moving = run.series["v"] < 0.0  # opening: the ram travels back toward x = 0
    assert np.median(run.series["F_pressure"][moving]) < 0.0
    assert np.median(np.asarray(line.get_ydata())) > 0.0


# ------------------------------------------------------------------ B: the search


def test_the_search_row_states_its_tolerance_as_section_5_2(thesis: Report) -> None:
    from bopreport.report.format import fmt_pressure
    from bopreport.report.pressure import SEARCH_STOP_FLOOR_PSI, SEARCH_STOP_FRACTION
    from bopreport.studies import regulator

    # the report's words of the stop are the search's own constants
    assert SEARCH_STOP_FRACTION == regulator.SEARCH_REL_TOL
    assert SEARCH_STOP_FLOOR_PSI == 1.0  # studies.regulator narrow(): max(REL_TOL * hi, PSI)
    margin = next(m for m in thesis.build.pressure_margins if m.scenario == "scenario_1")
    width = _fmt(thesis.build, fmt_pressure, margin.search_tolerance)
    assert f"Search tolerance reached: {width}" in thesis.text
    assert "bracket" not in thesis.text.split("Search tolerance", 1)[0][-300:]
    stop = "within 1 % of the answer or 1 psi, whichever is wider"
    assert thesis.text.count(stop) >= 2  # section 2.1 and section 5.2
    assert "to 1 % of the answer" not in thesis.text
    assert f"at most {regulator.SEARCH_MAX_SIMULATIONS} simulations" in thesis.text


# ------------------------------------------------------------------ C: seal-off


def test_the_assumed_seal_off_figures_reproduce_the_seal_pressure(surface: Report) -> None:
    """seal = vent + fraction x (static chamber pressure above the vent): the figures
    page 1 quotes give the seal pressure it prints, to the psi they are rounded to."""
    row = re.search(r"Seal-off ASSUMED (\d[\d,]*) psi at the close chamber(.{0,400})", surface.text)
    assert row, surface.text[:2000]
    seal = float(row.group(1).replace(",", ""))
    terms = re.search(
        r"vent pressure (\d[\d,.]*) psi.*? plus (\d+\.\d) % of the static close-chamber "
        r"pressure above the vent, (\d[\d,]*) psi, at a reference set point of (\d+) psi",
        row.group(2),
    )
    assert terms, row.group(2)
    vent, pct, above, ref = (float(g.replace(",", "")) for g in terms.groups())
    assert vent + pct / 100.0 * above == pytest.approx(seal, abs=1.0)
    assert ref == 1500.0  # constants.SEAL_REFERENCE_PRESSURE, API 16D's manifold 1500 psi
    # no longer "vent + 90.0 % of 1500 psi", which gives 1350, not the printed 1349
    assert "% of 1500 psi)" not in surface.text


# ------------------------------------------------------------------ D: the stack pages


def test_section_two_numbers_follow_one_another(surface: Report, thesis: Report) -> None:
    for r in (surface, thesis):
        numbers = [int(n) for n in re.findall(r"<h3>2\.(\d+)&nbsp;", r.html)]
        assert numbers == list(range(1, len(numbers) + 1)), numbers
    # the surface example has functions but no sequence: 2.6 says so, 2.7 follows
    assert "2.6 Sequences on the stack's banks No sequence run" in surface.text
    assert "2.7 The stack's functions" in surface.text


def test_the_bank_check_names_the_control_systems_rwp(surface: Report) -> None:
    assert "below the RWP 3000" not in surface.text
    assert "control system's RWP, its charge pressure 3000 psig" in surface.text


def test_the_simulated_function_is_marked_once(surface: Report) -> None:
    from bopreport.report.stack import function_lines

    assert "(simulated) (simulated)" not in surface.text
    assert "Pipe rams 5 in (simulated)" in surface.text
    with user_units(report_prefs(surface.build.loaded)):
        lines = function_lines(surface.build.functions)
    assert not any("(simulated) (simulated)" in line for line in lines)


# ------------------------------------------------------------------ E: one unit system


def test_the_verdict_reason_is_in_the_reports_units(surface: Report) -> None:
    """A failing accumulator check's results.json message (SI litres) is said in the
    report's gallons in the verdict box (compliance.checks.verdict_parts puts the check
    in the reason as a record, not as its SI sentence)."""
    from bopreport.report.sections import verdict_words

    bank = surface.build.accumulator[0]
    head = "FAIL: the response times pass, but the accumulator check: "
    failing = dataclasses.replace(
        surface.build,
        verdict="FAIL",
        verdict_reason=head + bank.message,
        verdict_parts=(head, bank.finding()),
    )
    assert " L" in bank.message  # results.json keeps its SI litres
    with user_units(report_prefs(surface.build.loaded)):
        words = verdict_words(failing)
    assert " L" not in words and " gal" in words
    assert words.startswith("FAIL: the response times pass, but the accumulator check: ")


def test_the_defaults_are_in_oilfield_units(surface: Report, thesis: Report) -> None:
    for r in (surface, thesis):
        defaults = r.text.split("Defaults used", 1)[1].split("Validation warnings", 1)[0]
        for si in ("kN/m", "N s/m", "mPa s", "kg/m^3", "kg/m³", " K;", "mm/s"):
            assert si not in defaults, (si, defaults)
        assert "Friction.lugre_sigma0 = " in defaults and "lbf/in" in defaults


def test_shown_text_converts_density_viscosity_and_stiffness() -> None:
    """1025 kg/m^3 = 8.554 ppg (1 ppg = 119.826 kg/m^3), 0.03 Pa s = 30 cP, 1e5 N/m =
    571.0 lbf/in (1 lbf/in = 175.127 N/m), 293.15 K = 20 degrees Celsius."""
    from bopreport.report.echo import shown_text
    from bopreport.report.format import prefs_for

    with user_units(prefs_for("oilfield")):
        assert shown_text("1025", "kg/m^3") == ("8.55404", "ppg")
        assert shown_text("0.03", "Pa s") == ("30", "cP")
        assert shown_text("100000", "N/m") == ("571.015", "lbf/in")
        assert shown_text("293.15", "K") == ("20", "\u00b0C")
    with user_units(prefs_for("SI")):
        assert shown_text("100000", "N/m") == ("100", "kN/m")
        assert shown_text("293.15", "K") == ("20", "\u00b0C")


def test_one_spelling_of_degrees_celsius(surface: Report) -> None:
    sizing = surface.html.split("2.5&nbsp;&nbsp;Stack accumulator sizing", 1)[1]
    sizing = sizing.split("<h3>2.6", 1)[0]
    assert "degC" not in sizing
    assert "\u00b0C" in sizing


# ------------------------------------------------------------------ F: figure edges


def test_a_minimum_just_below_the_curve_stays_inside_the_axes() -> None:
    """A minimum below the first simulated set point (the subsea shear's 3579 psi below
    3700 psi) is drawn inside the x range, away from the spine."""
    from bopreport.outcome.checks import ClosingCurve

    pressures = tuple(p * PSI for p in (3700, 4300, 4900, 5500))
    curve = ClosingCurve(
        "scenario_2", pressures, (10.0, 8.0, 7.0, 6.5), (10.1, 8.1, 7.1, 6.6), 45.0, "45 s"
    )
    from bopreport.report.format import prefs_for

    with user_units(prefs_for("oilfield")):
        fig = plots.plot_closing_curve(curve, set_point=5200 * PSI, minimum=3579 * PSI)
    lo, hi = fig.axes[0].get_xlim()
    assert lo < 3579 - 0.02 * (hi - lo)  # the line stands clear of the left spine
    assert hi > 5500


def test_a_stall_at_the_end_of_the_run_is_inside_the_axes(thesis: Report) -> None:
    """The stalled run ends at its stall: the x range is padded past that line."""
    run = thesis.build.scenarios["scenario_2"]
    stalled = run.event_time("stalled")
    assert stalled is not None and stalled >= float(run.t[-1]) - 1e-9 * max(1.0, stalled)
    fig = plots.plot_response(run)
    assert fig.axes[0].get_xlim()[1] > stalled + 0.01 * float(run.t[-1] - run.t[0])
