"""The PDF calculation note (bopreport.report): content, evidence, PDF/A, safe rendering.

The BuildResult is real: the thesis workbook through the pipeline (or, while the
pipeline is not there, through the solver and the checks). It is rendered once per
session; each test reads that PDF. Expected strings are built from the BuildResult's own
values with the report's documented formatting (time to 3 significant figures), so a
test fails when the PDF shows another number than the results carry.
"""

from __future__ import annotations

import dataclasses
import io
import json
import re
import zlib
from pathlib import Path
from typing import Any

import jinja2
import pypdf
import pytest

from bopreport.outcome import BuildResult
from bopreport.report.answers import stall_statement, unit_prefs
from bopreport.report.context import ReportContext, build_context
from bopreport.report.format import (
    DASH,
    UnitPrefs,
    fmt_percent,
    fmt_pressure,
    fmt_sig,
    fmt_time,
    user_units,
)
from bopreport.report.render import (
    RefusedURLError,
    ReportAttachment,
    ReportError,
    data_only_url_fetcher,
    environment,
    render_html,
    render_pdf,
)

ROOT = Path(__file__).resolve().parents[1]
THESIS = ROOT / "input_sheets" / "thesis_case.xlsx"
HOSTILE = '<img src="file:///etc/passwd">'
PASSWD_LINE = b"root:x:0:0"


# =========================================================================== fixtures


def thesis_build() -> BuildResult:
    """The thesis case, built for real by the pipeline (no report-specific stand-in); the
    same build as tests/test_golden.py's, made once per worker."""
    from tests.golden import example_build

    return example_build(THESIS.stem)


def results_json(build: BuildResult) -> bytes:
    """results.json as the build writes it."""
    from bopreport.results_json import dumps
    from bopreport.results_json import results_json as make

    return dumps(make(build)).encode()


def svg_figures(build: BuildResult) -> dict[str, bytes]:
    from bopreport.report.plots import build_figures, to_svg

    return {k: to_svg(f) for k, f in build_figures(build).items()}


def render(build: BuildResult, out: Path, figures: dict[str, bytes] | None = None) -> Path:
    figures = svg_figures(build) if figures is None else figures
    attachments = [
        ReportAttachment(THESIS.name, THESIS.read_bytes(), "input workbook", "Source"),
        ReportAttachment("results.json", results_json(build), "results", "Data"),
    ]
    return render_pdf(build_context(build), figures, attachments, out)


@pytest.fixture(scope="session")
def build() -> BuildResult:
    return thesis_build()


@pytest.fixture(scope="session")
def figures(build: BuildResult) -> dict[str, bytes]:
    return svg_figures(build)


@pytest.fixture(scope="session")
def pdf_path(
    build: BuildResult, figures: dict[str, bytes], tmp_path_factory: pytest.TempPathFactory
) -> Path:
    return render(build, tmp_path_factory.mktemp("report") / "report.pdf", figures)


@pytest.fixture(scope="session")
def reader(pdf_path: Path) -> pypdf.PdfReader:
    return pypdf.PdfReader(pdf_path)


def _normal(text: str) -> str:
    return re.sub(r"\s+", " ", text)


@pytest.fixture(scope="session")
def text(reader: pypdf.PdfReader) -> str:
    return _normal("\n".join(page.extract_text() for page in reader.pages))


def _all_stream_bytes(path: Path) -> bytes:
    """The file's raw bytes plus every stream decoded, so compressed text is searched too."""
    raw = path.read_bytes()
    chunks = [raw]
    for m in re.finditer(rb"stream\r?\n(.*?)\r?\nendstream", raw, re.S):
        try:
            chunks.append(zlib.decompress(m.group(1)))
        except zlib.error:
            chunks.append(m.group(1))
    return b"\n".join(chunks)


# =========================================================================== formatting
# Expected strings from the unit definitions: 1 psi = 6894.757 Pa, 1 bar = 1e5 Pa.


@pytest.mark.parametrize(
    ("value", "sig", "expected"),
    [
        (7.1, 3, "7.10"),
        (7.149, 3, "7.15"),
        (20.46, 3, "20.5"),
        (9.996, 3, "10.0"),
        (1234.0, 3, "1230"),
        (0.0123, 3, "0.0123"),
        (0.0, 3, "0.00"),
        (-3.14159, 3, "-3.14"),
        (1.5e-7, 3, "1.50e-07"),
    ],
)
def test_fmt_sig(value: float, sig: int, expected: str) -> None:
    assert fmt_sig(value, sig) == expected


def test_pressures_in_bar_and_psi() -> None:
    # the report: one unit system (SI here, the default); 1 psi = 6894.757 Pa
    assert fmt_pressure(1500 * 6894.757293168361) == "103.4 bar"
    # the command line: the other field unit beside it (docs/contract.md Part B)
    with user_units(UnitPrefs(beside=True)):
        assert fmt_pressure(1500 * 6894.757293168361) == "103.4 bar (1500 psi)"
        assert fmt_pressure(3000 * 6894.757293168361) == "206.8 bar (3000 psi)"
        assert (
            fmt_pressure(15000 * 6894.757293168361) == "1034 bar (15,000 psi)"
        )  # thousands grouped (issue 12.3)


def test_times_and_margins() -> None:
    assert fmt_time(7.1834) == "7.18 s"
    assert fmt_percent(0.75) == "75.0 %"
    assert fmt_percent(-0.125) == "-12.5 %"
    with pytest.raises(ValueError):
        fmt_time(float("nan"))


# =========================================================================== the PDF


def test_pdf_has_every_section(text: str) -> None:
    for heading in (
        "Ram BOP closing-time calculation note",
        "1 Summary",
        "Compliance checks",
        "Closing and seal times",
        "2 Pressure margins, shear and accumulator checks",
        "3 Simulation results",
        "4 Inputs",
        "5 Method",
        "6 Sign-off (FAT / SAT)",
    ):
        assert heading in text, heading


def test_title_block(text: str, build: BuildResult) -> None:
    proj = build.parameters.project
    for value in (proj.project_name, proj.bop_id, proj.function, build.loaded.sha256):
        assert value in text
    assert f"bopreport {build.tool_version}" in text
    assert THESIS.name in text


def test_verdict_and_every_check(text: str, build: BuildResult) -> None:
    assert f"OVERALL VERDICT: {build.verdict}" in text
    assert build.checks, "the thesis case has applicable limits"
    summary = text[: text.index("2 Pressure margins")]
    for c in build.checks:
        assert c.standard in summary
        if c.value is not None:
            assert fmt_time(c.value) in summary
    n_pass = sum(c.passed for c in build.checks)
    assert summary.count("PASS") >= n_pass
    assert summary.count("FAIL") >= len(build.checks) - n_pass


def test_closing_times_match_results(text: str, build: BuildResult) -> None:
    summary = text[: text.index("2 Pressure margins")]
    for sid, result in build.scenarios.items():
        d = result.to_dict(message="", warnings=())
        if d["closing_time_s"] is None:
            assert "not reached" in summary
        else:
            assert fmt_time(d["closing_time_s"]) in summary, sid
        if d["seal_time_s"] is not None:
            assert fmt_time(d["seal_time_s"]) in summary, sid


def test_embeds_workbook_and_results(reader: pypdf.PdfReader, build: BuildResult) -> None:
    attachments = reader.attachments
    assert set(attachments) == {THESIS.name, "results.json"}
    assert attachments[THESIS.name][0] == THESIS.read_bytes()
    data = json.loads(attachments["results.json"][0])
    assert data["verdict"] == build.verdict
    assert data["input"]["sha256"] == build.loaded.sha256


def test_pdfa_flagged_with_metadata(reader: pypdf.PdfReader, build: BuildResult) -> None:
    xmp = reader.trailer["/Root"]["/Metadata"].get_object().get_data().decode()
    assert re.search(r"pdfaid:part(>|=\")3", xmp), xmp[:400]
    assert re.search(r"pdfaid:conformance(>|=\")B", xmp)
    # PDF/A-3 associated files: the catalog lists them in /AF
    assert len(reader.trailer["/Root"]["/AF"]) == 2
    meta = reader.metadata
    assert meta is not None
    assert build.parameters.project.bop_id in (meta.title or "")
    assert meta.author == build.parameters.project.prepared_by
    # the keywords name the standards the checks applied (the thesis case: API Std 53 and
    # NORSOK D-001; no API Spec 16D row applies to it)
    for c in build.checks:
        assert c.standard in (meta.get("/Keywords") or "")


# =========================================================================== safe rendering


def _hostile(build: BuildResult) -> BuildResult:
    """The same build with the project name a hostile workbook could carry."""
    params = build.parameters
    params = dataclasses.replace(
        params, project=dataclasses.replace(params.project, project_name=HOSTILE)
    )
    echo = tuple(
        dataclasses.replace(
            sheet,
            rows=tuple(
                dataclasses.replace(r, entered=HOSTILE, si=HOSTILE)
                if r.key == "project_name"
                else r
                for r in sheet.rows
            ),
        )
        for sheet in build.loaded.echo
    )
    loaded = dataclasses.replace(build.loaded, echo=echo)
    return dataclasses.replace(build, parameters=params, loaded=loaded)


def test_hostile_project_name_is_text(
    build: BuildResult, figures: dict[str, bytes], tmp_path: Path
) -> None:
    hostile = _hostile(build)
    html = render_html(build_context(hostile), _figures(hostile))
    assert HOSTILE not in html  # escaped in every place it appears
    assert "&lt;img src=&#34;file:///etc/passwd&#34;&gt;" in html
    pdf = render(hostile, tmp_path / "hostile.pdf", figures)
    reader = pypdf.PdfReader(pdf)
    text = _normal("\n".join(p.extract_text() for p in reader.pages))
    assert HOSTILE in text  # printed as the characters it is
    assert "root:x:0:0" not in text
    assert PASSWD_LINE not in _all_stream_bytes(pdf)
    assert len(reader.pages) == len(pypdf.PdfReader(io.BytesIO(pdf.read_bytes())).pages)


def _figures(build: BuildResult) -> dict[str, bytes]:
    # the template only needs a valid image per key; a 1-pixel SVG keeps this fast
    svg = b'<svg xmlns="http://www.w3.org/2000/svg" width="1" height="1"/>'
    return dict.fromkeys(build_context(build).figure_keys, svg)


@pytest.mark.parametrize(
    "url",
    [
        "file:///etc/passwd",
        "FILE:///etc/passwd",
        "http://127.0.0.1/x.png",
        "https://example.invalid/x.png",
        "ftp://example.invalid/x",
        "/etc/passwd",
    ],
)
def test_url_fetcher_refuses_everything_but_data(url: str) -> None:
    with pytest.raises(RefusedURLError):
        data_only_url_fetcher()(url)


def test_url_fetcher_serves_data_urls() -> None:
    response = data_only_url_fetcher()("data:text/plain;base64,aGVsbG8=")
    assert response.read() == b"hello"


def test_a_non_data_resource_fails_the_render() -> None:
    import weasyprint
    from weasyprint.urls import FatalURLFetchingError

    page = weasyprint.HTML(
        string='<p>x</p><img src="file:///etc/passwd">',
        base_url=None,
        url_fetcher=data_only_url_fetcher(),
    )
    with pytest.raises(FatalURLFetchingError):
        page.write_pdf()


class _Without:
    """A ReportContext with one attribute taken away."""

    def __init__(self, context: ReportContext, missing: str):
        self._context = context
        self._missing = missing

    def __getattr__(self, name: str) -> Any:
        if name == self._missing:
            raise AttributeError(name)
        return getattr(self._context, name)


@pytest.mark.parametrize("missing", ["verdict", "doc", "checks", "input_sha256"])
def test_missing_context_value_fails_the_render(build: BuildResult, missing: str) -> None:
    context = build_context(build)
    template = environment().get_template("report.html.j2")
    with pytest.raises(jinja2.UndefinedError):
        template.render(c=_Without(context, missing), figure_uri=_figures(build))


def test_missing_figure_fails_the_render(build: BuildResult) -> None:
    figures = _figures(build)
    figures.pop(next(iter(figures)))
    with pytest.raises(ReportError, match="figures missing"):
        render_html(build_context(build), figures)


def test_autoescape_is_on_for_every_template() -> None:
    env = environment()
    for name in ("report.html.j2", "method.html.j2"):
        assert env.autoescape(name) if callable(env.autoescape) else env.autoescape
    assert env.from_string("{{ x }}").render(x="<b>") == "&lt;b&gt;"


def test_failed_render_leaves_earlier_report(build: BuildResult, tmp_path: Path) -> None:
    out = tmp_path / "report.pdf"
    out.write_bytes(b"%PDF earlier report")
    with pytest.raises(ReportError):
        render_pdf(build_context(build), {}, [], out)  # no figures: refused
    assert out.read_bytes() == b"%PDF earlier report"


# =========================================================================== not run, stalls


def test_stall_is_stated_plainly(text: str, build: BuildResult) -> None:
    stalled = [r for r in build.scenarios.values() if not r.closed]
    if not stalled:
        pytest.skip("no scenario of this build stalls")
    summary = text[: text.index("2 Pressure margins")]
    answers = {a.scenario: a for a in build.answers}
    with user_units(unit_prefs(build.loaded)):
        for r in stalled:
            assert "STALLED" in summary
            # the reason in the workbook's units (issue 12.1), ending with the one answer:
            # the same quasi-static requirement as the pressure margin of section 2.1
            statement = stall_statement(r, build.parameters, answers.get(r.scenario))
            assert _normal(statement) in summary
            margin = next(m for m in build.pressure_margins if m.scenario == r.scenario)
            assert fmt_pressure(margin.required_pressure) in statement
    # a time never reached is never printed as one: the stalled rows show "not reached"
    context = build_context(build)
    for row in context.scenarios:
        if row.stalled:
            assert row.closing_time == row.seal_time == "not reached"


def test_margin_and_curve_are_reported(text: str, build: BuildResult) -> None:
    with user_units(unit_prefs(build.loaded)):  # the report prints in the workbook's units
        for m in build.pressure_margins:
            assert fmt_pressure(m.required_pressure) in text
            assert fmt_pressure(m.available_pressure) in text
            if m.minimum_regulator_pressure is not None:
                assert fmt_pressure(m.minimum_regulator_pressure) in text
    for curve in build.curves:
        assert "Closing and seal time against the regulator set point" in text
        n = len(curve.pressures)
        assert f"{n} simulation{'s' if n != 1 else ''}" in text


def test_scenario_not_run_is_stated(build: BuildResult) -> None:
    reason = "no drill pipe is defined (DrillPipe sheet, present = no)"
    scenarios = {k: v for k, v in build.scenarios.items() if k != "scenario_2"}
    skipped = dataclasses.replace(
        build,
        scenarios=scenarios,
        skipped={"scenario_2": reason},
        checks=tuple(c for c in build.checks if c.scenario != "scenario_2"),
        curves=tuple(c for c in build.curves if c.scenario != "scenario_2"),
        pressure_margins=tuple(m for m in build.pressure_margins if m.scenario != "scenario_2"),
    )
    context = build_context(skipped)
    row = next(s for s in context.scenarios if s.id == "scenario_2")
    assert not row.run and row.status == "not run"
    assert row.closing_time == row.seal_time == DASH
    html = _normal(render_html(context, _figures(skipped)))
    assert f"Scenario 2: close, shearing the drill pipe: not run: {reason}" in html
    assert "not run. not run" not in html and "not run: not run" not in html  # said once
    assert "Not run: " + reason in html


def test_pdf_subject_names_only_the_standards_checked(build: BuildResult) -> None:
    """The PDF's subject and keywords name the standards whose limits the checks applied,
    and no other (a report checked against one standard must not claim three)."""
    ctx = build_context(build)
    checked = {c.standard for c in build.checks}
    assert checked, "the thesis case is checked against at least one standard"
    for name in ("API Spec 16D", "API Std 53", "NORSOK D-001"):  # limits.csv standards
        assert (name in ctx.doc.subject) == (name in checked), name
        assert (name in ctx.doc.keywords) == (name in checked), name
