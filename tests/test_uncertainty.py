"""The uncertainty study (issue 15): its machinery against exact properties, its
determinism across executors, stalls counted, and the Uncertainty sheet's validation.

Expected values come from derivations stated in each test (the Latin-hypercube strata,
a monotone map of order statistics, the static force balance) or from invariants (same
seed, same numbers), never from the study's own earlier output.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import math

import numpy as np
import pytest
from click.testing import CliRunner

from bopreport.cli import main
from bopreport.parameters import Friction, Parameters, UncertainInput, UncertaintyStudy
from bopreport.simulation.solver import simulate
from bopreport.studies import sampling
from bopreport.studies.uncertainty import (
    InlineExecutor,
    quantile,
    uncertainty_study,
    worker_init,
)
from tests.simcases import simple_case

T_END = 20.0  # [s]: the simple case closes in 3-9 s at these viscosities
NU = (0.5e-3, 1.5e-3)  # [m^2/s] viscosity range of the monotone case


def _viscosity(low: float = NU[0], high: float = NU[1]) -> UncertainInput:
    return UncertainInput(
        parameter="Fluid.kinematic_viscosity",
        distribution="uniform",
        low=low,
        high=high,
        nominal=1.0e-3,
        unit="",
        si_unit="m^2/s",
        entered_low=str(low),
        entered_high=str(high),
        paths=("fluid.kinematic_viscosity",),
        support=(0.0, None),
    )


def _run(params: Parameters, study: UncertaintyStudy, executor=None):
    return uncertainty_study(params, study, ["scenario_1"], [], T_END, {}, executor)


def _numbers(result) -> dict:
    doc = result.to_dict()
    del doc["wall_time_s"], doc["executor"]
    return doc


@pytest.fixture(scope="module")
def laminar() -> Parameters:
    # 20 m of 10 mm line at 500-1500 cSt: Re = v d / nu < 10, laminar throughout, so the
    # line loss (and the seal time) rises with viscosity (Hagen-Poiseuille).
    return simple_case()


def test_quantiles_of_a_monotone_output_are_the_output_at_the_input_quantiles(laminar):
    """One uniform input x, seal time g(x) increasing. A 1-D Latin hypercube of n samples
    has exactly one u in each stratum [i/n, (i+1)/n), so the k-th smallest u lies in
    [(k-1)/n, k/n). The empirical p-quantile (inverted CDF) is the k-th smallest sample,
    k = ceil(n p), and as g is increasing it is g of the k-th smallest x. Hence
    g(F^-1((k-1)/n)) <= q_p <= g(F^-1(k/n)): the sampling error is the change of g over
    one stratum, and g(F^-1(p)) itself lies in the same bracket."""
    n = 20
    inp = _viscosity()
    study = UncertaintyStudy(inputs=(inp,), samples=n, seed=7)
    res = _run(laminar, study).scenarios[0]
    assert res.seal.count == n and res.not_closed == 0

    def g(u: float) -> float:
        x = float(sampling.ppf(inp, np.array([u]))[0])
        return simulate(sampling.apply(laminar, inp, x), "scenario_1", t_end=T_END).seal_time

    for p, q in ((0.05, res.seal.p05), (0.5, res.seal.p50), (0.95, res.seal.p95)):
        k = math.ceil(n * p)
        lo, hi = g((k - 1) / n), g(k / n)
        assert lo <= q <= hi, (p, lo, q, hi)
        assert lo <= g(p) <= hi
    # a strictly increasing map keeps the ranks: Spearman's rho is exactly 1
    assert res.sensitivity[0].rank_correlation == pytest.approx(1.0, abs=1e-12)
    # one at a time: the bounds give the extremes of a monotone output
    assert res.sensitivity[0].low < res.seal.p05 and res.sensitivity[0].high > res.seal.p95


def test_latin_hypercube_has_one_sample_per_stratum():
    u = sampling.unit_design(3, 16, seed=11)
    for j in range(3):
        assert sorted(np.floor(u[:, j] * 16).astype(int)) == list(range(16))


def test_distributions_have_the_stated_bounds():
    """normal: low/high are mean -/+ 2 sigma, so F(high) = Phi(2) = 0.97725; lognormal the
    same on the log; triangular peaks at the workbook value; uniform spans low..high."""
    base = _viscosity(1.0, 3.0)
    for dist in ("normal", "lognormal"):
        inp = dataclasses.replace(base, distribution=dist, support=(None, None))
        assert float(sampling.distribution(inp).cdf(3.0)) == pytest.approx(0.97725, abs=1e-5)
        assert float(sampling.distribution(inp).cdf(1.0)) == pytest.approx(0.02275, abs=1e-5)
    tri = dataclasses.replace(base, distribution="triangular", nominal=1.5)
    d = sampling.distribution(tri)
    assert d.pdf(1.5) > d.pdf(1.4) and d.pdf(1.5) > d.pdf(1.6)
    # truncation to the valid range: no sample below it
    wide = dataclasses.replace(base, distribution="normal", low=-1.0, high=3.0, support=(0.0, None))
    assert float(sampling.ppf(wide, np.array([1e-9]))[0]) >= 0.0


def test_same_seed_same_numbers_and_another_seed_other_samples(laminar):
    study = UncertaintyStudy(inputs=(_viscosity(),), samples=6, seed=3)
    assert _numbers(_run(laminar, study)) == _numbers(_run(laminar, study))
    a = sampling.design(study.inputs, 6, 3)
    b = sampling.design(study.inputs, 6, 4)
    assert not np.array_equal(a, b)


def test_process_pool_and_dask_give_the_numbers_of_one_process(laminar):
    distributed = pytest.importorskip("distributed")
    study = UncertaintyStudy(inputs=(_viscosity(),), samples=6, seed=5)
    inline = _numbers(_run(laminar, study, InlineExecutor()))
    with concurrent.futures.ProcessPoolExecutor(2, initializer=worker_init) as pool:
        assert _numbers(_run(laminar, study, pool)) == inline
    with (
        distributed.LocalCluster(n_workers=2, processes=False, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        assert _numbers(_run(laminar, study, client.get_executor())) == inline


def test_a_stall_is_counted_not_dropped():
    """Coulomb friction above the static drive p A_close cannot be overcome: those samples
    must stall (static balance); a sample a little below it may creep past the horizon,
    which is also 'not closed'. Both count, and each exceeds every limit."""
    params = simple_case()
    drive = params.supply.regulator_pressure * params.cylinder.close_area  # [N]
    inp = UncertainInput(
        parameter="Friction.coulomb_force",
        distribution="uniform",
        low=0.2 * drive,
        high=1.6 * drive,
        nominal=0.0,
        unit="",
        si_unit="N",
        entered_low="",
        entered_high="",
        paths=("friction.coulomb_force", "friction.static_force"),
        support=(0.0, None),
    )
    params = dataclasses.replace(params, friction=Friction(model="coulomb"))
    study = UncertaintyStudy(inputs=(inp,), samples=12, seed=2)
    from bopreport.parameters import Limit

    limit = Limit("test", "1", "", "any", "any", 0.0, math.inf, "response_time", 1e3)
    res = uncertainty_study(params, study, ["scenario_1"], [limit], T_END, {}).scenarios[0]
    values = sampling.design(study.inputs, 12, 2)[:, 0]
    assert res.samples == 12
    assert np.sum(values > drive) <= res.not_closed <= np.sum(values > 0.5 * drive)
    assert res.not_closed > 0
    assert res.seal.count + res.not_closed + res.failed == 12
    assert res.exceedance[0].exceeded == res.not_closed  # the limit is far beyond any seal
    assert sum(t is None for t in res.seal_times) == res.not_closed


def test_quantile_counts_a_sample_that_did_not_seal_as_latest():
    times = np.array([1.0, 2.0, np.nan, 3.0])
    assert quantile(times, 0.5) == 2.0
    assert quantile(times, 0.75) == 3.0
    assert quantile(times, 0.95) is None  # the p95 sample did not seal


def test_loss_factor_multiplies_every_k():
    params = simple_case()
    circuit = sampling.loss_factor(
        sampling.roughness_factor(sampling.length_factor(params.circuit, 2.0), 3.0), 1.5
    )
    for name in ("supply", "close", "open", "vent"):
        old, new = params.circuit.line(name), circuit.line(name)
        for a, b in zip(old.segments, new.segments, strict=True):
            assert b.length == 2.0 * a.length and b.roughness == 3.0 * a.roughness
            assert b.elevation_change == a.elevation_change
        for a, b in zip(old.components, new.components, strict=True):
            assert b.loss_coefficient == 1.5 * a.loss_coefficient


# ------------------------------------------------------------------------ the workbook


def _workbook(path, rows, study=None, drop=(), rise=None):
    import importlib.util

    from bopreport.workbook.template import Entry, build_workbook, save_atomic
    from tests.conftest import ROOT

    spec = importlib.util.spec_from_file_location("tc", ROOT / "input_sheets/thesis_case.py")
    tc = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tc)
    values = {k: dict(v) for k, v in tc.VALUES.items()}
    for sheet, key in drop:
        values[sheet].pop(key)
    values["Study"] = {k: Entry(v, None, "") for k, v in (study or {}).items()}
    piping = [list(r) for r in tc.PIPING]
    if rise is not None:  # the first run rises by `rise` x its length
        piping[0][5] = rise * piping[0][2]
    tables = {"Piping": piping, "Components": tc.COMPONENTS, "Uncertainty": rows}
    save_atomic(build_workbook(values, tables=tables), path)
    return path


def test_invalid_uncertainty_rows_are_exit_2_with_their_cells(tmp_path):
    rows = [
        ("Fluid.colour", "uniform", 1, 2, "-", ""),  # A2: not a parameter
        ("Fluid.kinematic_viscosity", "uniform", 30, 20, "cSt", ""),  # D3: low > high
        ("Fluid.bulk_modulus", "uniform", -1, 2, "GPa", ""),  # C4: below the valid range
        ("Fluid.density", "uniform", 800, 900, "psi", ""),  # E5: a pressure unit
        ("Friction.coulomb_force", "uniform", 1, 9, "kN", ""),  # A6: above the 7.5 kN static
        ("Fluid.kinematic_viscosity", "uniform", 10, 20, "cSt", ""),  # A7: repeated
    ]
    path = _workbook(tmp_path / "bad.xlsx", rows)
    result = CliRunner().invoke(main, ["validate", "--json", str(path)])
    assert result.exit_code == 2
    import json

    cells = {(i["cell"], i["severity"]) for i in json.loads(result.output)["issues"]}
    for cell in ("A2", "D3", "C4", "E5", "A6", "A7"):
        assert (cell, "error") in cells, (cell, result.output)
    built = CliRunner().invoke(main, ["build", str(path), "-o", str(tmp_path / "out")])
    assert built.exit_code == 2 and "Uncertainty!A2" in built.output
    # the -o folder may be made before validation (an output fault is found before any
    # work, exit 4); no build folder is
    assert not (tmp_path / "out" / path.stem).exists()


def test_a_blank_partner_follows_the_varied_key(tmp_path):
    """Blank static friction is the Coulomb friction (build._friction): varying Coulomb
    friction must move both, or a sample would have break-away below the kinetic force."""
    from bopreport.workbook.validate import load_parameters

    rows = [("Friction.coulomb_force", "uniform", 2, 9, "kN", "")]
    path = _workbook(
        tmp_path / "ok.xlsx", rows, {"samples": 8}, drop=[("Friction", "static_force")]
    )
    study = load_parameters(path).parameters.study
    assert study.samples == 8 and study.seed == 1 and study.verdict_on == "deterministic"
    assert study.inputs[0].paths == ("friction.coulomb_force", "friction.static_force")
    assert study.inputs[0].low == 2000.0 and study.inputs[0].high == 9000.0


def test_build_writes_the_uncertainty_object_of_the_contract(tmp_path):
    """docs/contract.md section 4's keys, from a process-pool build and the same from a build
    on a Dask scheduler (--scheduler): the same numbers."""
    distributed = pytest.importorskip("distributed")
    import json

    rows = [("Fluid.kinematic_viscosity", "lognormal", 12, 26, "cSt", "test")]
    path = _workbook(tmp_path / "u.xlsx", rows, {"samples": 50})
    docs = {}
    with distributed.LocalCluster(n_workers=2, processes=False, dashboard_address=None) as lc:
        for how, extra in (
            ("pool", ["--jobs", "2"]),
            ("dask", ["--scheduler", lc.scheduler_address]),
        ):
            out = tmp_path / how
            args = ["build", str(path), "-o", str(out), "--samples", "4", *extra]
            result = CliRunner().invoke(main, args)
            assert result.exit_code == 0, result.output  # a FAIL exits 0 without the flag
            docs[how] = json.loads((out / "u" / "results.json").read_text())["uncertainty"]
            assert (out / "u" / "plots" / "uncertainty_tornado.svg").exists()
    doc = docs["pool"]
    assert "Dask" in docs["dask"]["executor"] and "ProcessPool" in doc["executor"]
    for d in docs.values():
        del d["executor"], d["wall_time_s"]
    assert docs["pool"] == docs["dask"]
    assert {"samples", "seed", "method", "inputs", "scenarios"} <= set(doc)
    assert doc["samples"] == 4 and doc["inputs"][0]["low"] == "12"
    for s in doc["scenarios"]:
        assert set(s["seal_time_s"]) >= {"mean", "std", "p05", "p50", "p95"}
        assert set(s["closing_time_s"]) >= {"mean", "std", "p05", "p50", "p95"}
        assert 0.0 <= s["not_closed_fraction"] <= 1.0
        for e in s["exceedance"]:
            assert {"standard", "limit_s", "probability", "ci_low", "ci_high"} <= set(e)
            assert e["ci_low"] <= e["probability"] <= e["ci_high"]
        assert [x["parameter"] for x in s["sensitivity"]] == ["Fluid.kinematic_viscosity"]


def test_ctrl_c_during_the_study_stops_the_workers_and_writes_nothing(tmp_path):
    """SIGINT once the study reports progress: exit 130, nothing written, and the command
    returns (the queued samples are cancelled; a hang would hit the timeout)."""
    import signal
    import subprocess

    from tests.conftest import cli_command

    rows = [("Fluid.kinematic_viscosity", "lognormal", 12, 26, "cSt", "")]
    path = _workbook(tmp_path / "long.xlsx", rows, {"samples": 5000})
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [*cli_command(), "build", str(path), "-o", str(out), "--jobs", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        for line in proc.stderr:
            if "uncertainty:" in line:
                break
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=300)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert "nothing was written" in err and "Traceback" not in err
    assert not (out / "long").exists()


def test_quantile_verdict_is_never_more_optimistic_than_the_deterministic_one():
    """verdict_on = quantile: the quantile checks decide, and a deterministic FAIL stays."""
    from bopreport.compliance.checks import check_time
    from bopreport.outcome import ScenarioSpread, Spread, UncertaintyResult
    from bopreport.parameters import Limit
    from bopreport.studies.uncertainty import quantile_verdict
    from bopreport.text.findings import reason_text

    limit = Limit("test", "1", "", "any", "any", 0.0, math.inf, "response_time", 10.0)

    def spread(q: float) -> UncertaintyResult:
        checks = check_time(
            [limit], "scenario_1", q, q, stack_type="surface", preventer="ram", bore_size=0.3
        )
        empty = Spread(0, None, None, None, None, None)
        s = ScenarioSpread("scenario_1", 5.0, empty, empty, 0, 0, 1, (q,), (), (), tuple(checks), q)
        return UncertaintyResult(1, 1, "", 0.95, "quantile", (), (s,), 1, 0.0, "")

    assert quantile_verdict(("PASS", ("ok",)), spread(12.0), [], "isothermal")[0] == "FAIL"
    assert quantile_verdict(("PASS", ("ok",)), spread(8.0), [], "isothermal")[0] == "PASS"
    verdict, parts = quantile_verdict(("FAIL", ("det fails",)), spread(8.0), [], "isothermal")
    reason = reason_text(parts)
    assert verdict == "FAIL" and "det fails" in reason and "quantile" in reason


def test_a_length_factor_may_not_shorten_a_run_below_its_rise(tmp_path):
    from bopreport.workbook.validate import load_workbook

    rows = [("Piping.length_factor", "uniform", 0.5, 1.5, "-", "")]
    path = _workbook(tmp_path / "ok.xlsx", rows)
    assert load_workbook(path).errors == []  # the thesis lines are level
    # a run rising 0.8 x its length: factor 0.5 would make it shorter than its rise
    steep = load_workbook(_workbook(tmp_path / "bad.xlsx", rows, rise=0.8)).errors
    assert [(i.sheet, i.cell) for i in steep] == [("Uncertainty", "C2")]


def test_a_sampled_regulator_keeps_the_workbook_seal_pressure():
    # Invariant (issue 11.1): the seal pressure is the ram's, not the regulator's; a
    # sample at half the set point must still have to reach the workbook's seal pressure.
    import dataclasses

    from bopreport.parameters import UncertainInput
    from bopreport.simulation.requirement import seal_criterion
    from bopreport.studies.sampling import apply
    from bopreport.workbook.validate import load_parameters
    from tests.conftest import THESIS

    params = load_parameters(THESIS).parameters
    p_set = params.supply.regulator_pressure
    row = UncertainInput(
        "Supply.regulator_pressure", "uniform", 0.5 * p_set, p_set, p_set, "Pa", "Pa", "", "",
        paths=("supply.regulator_pressure",),
    )  # fmt: skip
    sampled = apply(params, row, 0.5 * p_set)
    assert sampled.supply.regulator_pressure == 0.5 * p_set
    assert seal_criterion(sampled).pressure == seal_criterion(params).pressure
    assert dataclasses.replace(params.supply, regulator_pressure=p_set) == dataclasses.replace(
        sampled.supply, regulator_pressure=p_set, seal_pressure=None
    )
