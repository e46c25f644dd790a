"""The fence around scipy's and numba's internals (simulation._scipy_fast): its check,
its fallback to the public solve_ivp, and an unexpected exception inside a solve.

The fallback's expected times are the fast path's own, bit for bit (tolerance 0), for a
derived reason, not a measured one: both run the same LSODA routine with the same
tolerances, from the same state, on right-hand sides and Jacobians that return the same
floats (the compiled counter and the plain compiled RHS are equal bit for bit,
tests/test_kernel_events.py), and both find the events with the same function
(scipy's handle_events: brentq on the same step interpolant, xtol = rtol = 4 eps).
What differs is only the Python that calls them (solve_ivp's loop, or stepper's with
LSODA's step inlined), which does no arithmetic on the state. Any difference at all
would mean the fast path is not solve_ivp's, which tests/test_fast_solve.py forbids too.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from scipy.integrate import LSODA
from scipy.integrate._ivp import ivp

from bopreport.errors import EXIT_SIMULATION, SimulationError, SolverFault
from bopreport.simulation import _scipy_fast, solver
from bopreport.simulation.scenarios import SCENARIOS
from bopreport.simulation.solver import simulate, simulate_times
from bopreport.workbook.validate import load_parameters
from tests.simcases import thesis_case, times_summary

EXAMPLES = Path(__file__).resolve().parents[1] / "input_sheets"
BOOKS = ("thesis_case", "subsea_18_3_4_15k", "surface_13_5_8_10k")
PATH_KEYS = ("path", "fast_path_unavailable")


@pytest.fixture
def fresh_check(monkeypatch):
    """_scipy_fast's once-per-process check run again (and its verdict restored)."""
    monkeypatch.setattr(_scipy_fast, "_checked", [])


def _cases(books=BOOKS):
    for book in books:
        params = load_parameters(EXAMPLES / f"{book}.xlsx").parameters
        for sid, sc in SCENARIOS.items():
            if not sc.drill_pipe or params.drill_pipe.present:
                yield book, params, sid


def _without_path(times) -> tuple:
    summary = times_summary(times)
    record = {k: v for k, v in summary[-1].items() if k not in PATH_KEYS}
    return (*summary[:-1], record)


# ------------------------------------------------------------------ the check


def test_the_checked_scipy_passes_the_check(fresh_check) -> None:
    # constraints/test.txt pins the scipy the fast path was written against: on it the
    # check must pass (else the lean solve would silently lose its speed)
    assert _scipy_fast.unavailable() is None


def test_a_changed_event_handler_signature_is_refused(fresh_check, monkeypatch) -> None:
    def handle_events(sol, events, active_events, is_terminal, t_old, t):  # scipy < 1.11
        raise AssertionError("never called")

    monkeypatch.setattr(ivp, "handle_events", handle_events)
    reason = _scipy_fast.unavailable()
    assert reason is not None and "handle_events" in reason


def test_a_missing_private_attribute_is_refused(fresh_check, monkeypatch) -> None:
    real_init = LSODA.__init__

    def init(self, *args, **kwargs):
        real_init(self, *args, **kwargs)
        del self._lsoda_solver  # as a scipy that renamed it

    monkeypatch.setattr(LSODA, "__init__", init)
    reason = _scipy_fast.unavailable()
    assert reason is not None and "_lsoda_solver" in reason


def test_a_step_that_no_longer_matches_scipys_is_refused(fresh_check, monkeypatch) -> None:
    # a scipy whose own step does one thing more than the inlined copy: the attributes
    # all exist, only the probe's bit-for-bit comparison can tell
    real = LSODA._step_impl

    def step_impl(self):
        ok, message = real(self)
        self.njev += 1
        return ok, message

    monkeypatch.setattr(LSODA, "_step_impl", step_impl)
    reason = _scipy_fast.unavailable()
    assert reason is not None and "inlined step differs" in reason


def test_the_check_runs_on_first_use_once_and_not_at_import(monkeypatch) -> None:
    import subprocess
    import sys

    # a fresh process: importing the package and the solver runs no check, imports no
    # numba, and leaves scipy's private event handler untouched until a lean solve
    code = (
        "import sys; import bopreport.cli, bopreport.pipeline, bopreport.simulation.solver;"
        "from bopreport.simulation import _scipy_fast as f;"
        "print(f._checked == [], 'numba' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.split() == ["True", "False"], out.stderr
    calls = []
    monkeypatch.setattr(_scipy_fast, "_checked", [])
    monkeypatch.setattr(_scipy_fast, "_check", lambda: calls.append(1))
    simulate(thesis_case(), "opening")  # the full solve is public scipy: no check
    assert calls == []
    simulate_times(thesis_case(), "opening")
    simulate_times(thesis_case(), "opening")
    assert calls == [1]


# ------------------------------------------------------------------ the fallback


def _forced(monkeypatch) -> None:
    monkeypatch.setattr(_scipy_fast, "_checked", [])
    monkeypatch.setattr(_scipy_fast, "_check", lambda: "forced by the test")


@pytest.mark.parametrize(("book", "params", "sid"), list(_cases()), ids=lambda v: str(v))
def test_the_fallback_gives_the_fast_paths_times(book, params, sid, monkeypatch) -> None:
    fast = simulate_times(params, sid, t_end=90.0)
    assert fast.solver["path"] == "stepper on scipy internals (_scipy_fast)"
    assert fast.solver["fast_path_unavailable"] is None
    _forced(monkeypatch)
    public = simulate_times(params, sid, t_end=90.0)
    assert public.solver["path"] == "scipy solve_ivp"
    assert public.solver["fast_path_unavailable"] == "forced by the test"
    # tolerance 0 (module docstring): the same routine on the same floats
    assert public.closing_time == fast.closing_time
    assert public.seal_time == fast.seal_time
    assert _without_path(public) == _without_path(fast)


@pytest.mark.kernel  # compiles the kernel the first time (1-2 min)
def test_the_fallback_on_the_compiled_kernel_gives_the_fast_paths_times(monkeypatch) -> None:
    pytest.importorskip("numba")
    for _, params, sid in _cases(("thesis_case", "subsea_18_3_4_15k")):
        fast = simulate_times(params, sid, t_end=90.0, kernel=True)
        with monkeypatch.context() as m:
            _forced(m)
            public = simulate_times(params, sid, t_end=90.0, kernel=True)
        assert public.solver["path"] == "scipy solve_ivp"
        assert _without_path(public) == _without_path(fast), sid


def test_the_full_solve_records_the_public_path() -> None:
    r = simulate(thesis_case(), "opening")
    assert r.solver["path"] == "scipy solve_ivp"
    assert r.solver["fast_path_unavailable"] is None
    # results.json's solver fields are unchanged (docs/contract.md)
    assert "path" not in r.to_dict(message="", warnings=())["solver"]


# ------------------------------------------------------------------ faults inside a solve


def _renamed(*args, **kwargs):
    raise AttributeError("'LSODA' object has no attribute '_lsoda_solver'")


def test_a_fault_on_the_fast_path_is_a_solver_fault(monkeypatch) -> None:
    monkeypatch.setattr(_scipy_fast, "handle_events", _renamed)
    with pytest.raises(SolverFault) as exc:
        simulate_times(thesis_case(), "scenario_1")
    msg = exc.value.message
    assert msg.startswith("scenario_1: the LSODA solver (stepper on scipy internals")
    assert "Python model; scipy " in msg
    assert "unexpected AttributeError: 'LSODA' object has no attribute" in msg
    assert "not of the input" in msg
    assert exc.value.exit_code == EXIT_SIMULATION
    assert isinstance(exc.value.__cause__, AttributeError)  # --debug shows the origin


def test_a_numba_fault_names_the_kernel(monkeypatch) -> None:
    pytest.importorskip("numba")

    def broken(*args, **kwargs):
        raise TypeError("numba could not type this")  # as numba's TypingError is one

    monkeypatch.setattr(solver, "compiled_functions", broken)
    with pytest.raises(SolverFault, match=r"compiled kernel \(numba\), compiling; scipy"):
        simulate_times(thesis_case(), "opening", kernel=True)


def test_the_uncertainty_study_does_not_count_a_fault_as_a_failed_sample(monkeypatch) -> None:
    from bopreport.studies.uncertainty import simulate_rows

    params = load_parameters(EXAMPLES / "thesis_case.xlsx").parameters
    inputs = params.study.inputs
    row = [[(i.low + i.high) / 2 for i in inputs]]
    assert simulate_rows(params, inputs, row, ["scenario_1"], 90.0, kernel=False)[0][0][0]
    monkeypatch.setattr(_scipy_fast, "handle_events", _renamed)
    with pytest.raises(SolverFault):
        simulate_rows(params, inputs, row, ["scenario_1"], 90.0, kernel=False)


def test_an_integrator_failure_is_still_a_plain_simulation_error() -> None:
    # the budget is the input's (Solver sheet): not a fault
    from dataclasses import replace

    from bopreport.parameters import SolverSettings

    p = replace(thesis_case(), solver=SolverSettings(max_rhs_evaluations=50))
    with pytest.raises(SimulationError) as exc:
        simulate_times(p)
    assert not isinstance(exc.value, SolverFault)


def test_the_cli_says_which_solver_failed_with_exit_3(monkeypatch) -> None:
    from tests.cli_inprocess import invoke

    monkeypatch.setattr(solver, "solve_ivp", _renamed)
    out = invoke(["simulate", EXAMPLES / "thesis_case.xlsx"])
    assert out.returncode == EXIT_SIMULATION == 3
    assert "error: scenario_1: the LSODA solver (scipy solve_ivp, Python model; scipy " in (
        out.stderr
    )
    assert "unexpected AttributeError" in out.stderr
    assert "internal error" not in out.stderr
    assert "Traceback" not in out.stderr


def test_every_touch_of_a_library_internal_is_in_the_fence() -> None:
    root = Path(solver.__file__).resolve().parents[1]
    names = ("_ivp.", "_lsoda_solver", "_cache_file", "_integrator")
    touching = sorted(
        str(p.relative_to(root))
        for p in root.rglob("*.py")
        if any(n in p.read_text(encoding="utf-8") for n in names)
    )
    assert touching == ["simulation/_scipy_fast.py"]
