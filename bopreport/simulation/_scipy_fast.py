"""The only module that touches scipy's or numba's private internals (the lean solve's
fast path). Importing it touches none of them (it imports public scipy only, as the
package's rule of no imports inside functions asks); every private name is looked up
on first use, so a scipy or numba that changed one cannot break ``import bopreport``.

What it uses, and why (docs/model.md, "What is fenced"):

- scipy's own event handling, ``scipy.integrate._ivp.ivp.prepare_events`` and
  ``handle_events`` (brentq on the step's interpolant, terminal events sorted by root),
  so that :func:`bopreport.simulation.stepper.integrate` finds the event times
  ``solve_ivp`` finds, bit for bit;
- LSODA's step inlined (:func:`lsoda_step`): ``OdeSolver.step``, ``LSODA._step_impl``
  and ``scipy.integrate._ode.lsoda.run`` in one Python frame, through
  ``LSODA._lsoda_solver`` (an ``ode``), its ``_integrator`` (``runner``, ``call_args``,
  ``state_doubles``, ``state_ints``, ``iwork``), and the compiled kernel handed to the C
  callback directly (:func:`install_lsoda`, ``ode.f``/``ode.f_params`` swapped);
- numba: a dispatcher's machine-code entry point (:func:`entry_point`) and its disk
  cache index (:func:`numba_cached`).

:func:`unavailable` checks the scipy part once per process, on first use: the two
functions with the parameters this code passes, and a probe solve in which the inlined
step must give scipy's own steps bit for bit, with the callbacks swapped. If anything
is missing or differs, the lean solve runs public ``scipy.integrate.solve_ivp`` instead
(the same method, tolerances, events and budgets) and its solver record says so
(``path``, ``fast_path_unavailable``). The numba part degrades on its own: an entry
point it cannot get is the dispatcher (slower, the same values), a cache index it cannot
read counts as not cached (the study then runs the Python reference).

Checked against scipy 1.17.1 and numba 0.68.1 (constraints/test.txt); pyproject.toml
declares that range.
"""

from __future__ import annotations

import inspect
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from scipy.integrate import LSODA, OdeSolution

# handle_events(sol, events, active_events, event_count, max_events, t_old, t)
_HANDLE_EVENTS = ("sol", "events", "active_events", "event_count", "max_events", "t_old", "t")

_checked: list[str | None] = []  # [] before the check; then [None] (usable) or [reason]


def unavailable() -> str | None:
    """None when the fast path works with this scipy, else why not (checked once)."""
    if not _checked:
        _checked.append(_check())
    return _checked[0]


def _check() -> str | None:
    try:
        from scipy.integrate._ivp import ivp

        params = tuple(inspect.signature(ivp.handle_events).parameters)
        if params != _HANDLE_EVENTS:
            return f"scipy's handle_events takes {params}, not {_HANDLE_EVENTS}"
        if tuple(inspect.signature(ivp.prepare_events).parameters) != ("events",):
            return "scipy's prepare_events takes other parameters than (events)"
        if "alt_segment" not in inspect.signature(OdeSolution).parameters:
            return "scipy's OdeSolution has no alt_segment parameter"
        return _probe(ivp)
    except Exception as exc:  # a renamed module or attribute: the public solve runs
        return f"{type(exc).__name__}: {exc}"


def _probe(ivp: Any) -> str | None:
    """A small stiff solve, stepped by scipy and by :func:`lsoda_step` with the callbacks
    swapped: every step's time, state and counters must agree bit for bit; and one
    event found by scipy's event handling on the result."""

    def f(t: float, y: np.ndarray) -> np.ndarray:
        return np.array([y[1], -100.0 * y[0] - 2.0 * y[1]])

    def jac(t: float, y: np.ndarray) -> np.ndarray:
        return np.array([[0.0, 1.0], [-100.0, -2.0]])

    calls = [0]

    def f_args(t: float, y: np.ndarray, k: float, c: float) -> np.ndarray:
        calls[0] += 1
        return np.array([y[1], -k * y[0] - c * y[1]])

    def jac_args(t: float, y: np.ndarray, k: float, c: float) -> np.ndarray:
        return np.array([[0.0, 1.0], [-k, -c]])

    y0 = np.array([1.0, 0.0])
    kw = {"vectorized": False, "rtol": 1e-6, "atol": 1e-9}
    ref = LSODA(f, 0.0, y0, 1.0, jac=jac, **kw)
    got = LSODA(f, 0.0, y0, 1.0, jac=jac, **kw)
    install_lsoda(got, f_args, jac_args, (100.0, 2.0))
    step = lsoda_step(got, lambda: None)
    for _ in range(100_000):
        ref.step()
        step()
        same = (ref.t, ref.t_old, ref.status, ref.njev, ref.nlu) == (
            got.t,
            got.t_old,
            got.status,
            got.njev,
            got.nlu,
        )
        if not (same and np.array_equal(ref.y, got.y)):
            return f"LSODA's inlined step differs from scipy's at t = {ref.t:g}"
        if ref.status != "running":
            break
    if ref.status != "finished" or calls[0] == 0:
        return "LSODA's probe solve did not finish through the swapped callbacks"
    return _event_probe(ivp, ref)


def _event_probe(ivp: Any, solver: LSODA) -> str | None:
    """scipy's event handling on the probe's last step: a terminal event at the middle of
    the step must be found there, as one terminal root."""
    sol = solver.dense_output()
    t_mid = 0.5 * (solver.t_old + solver.t)

    def event(t: float, y: np.ndarray) -> float:
        return t - t_mid

    event.terminal = True  # type: ignore[attr-defined]
    evs, max_events, _ = ivp.prepare_events([event])
    idx, roots, terminate = ivp.handle_events(
        sol, evs, np.array([0]), np.ones(1), max_events, solver.t_old, solver.t
    )
    if not (terminate and list(idx) == [0] and abs(roots[0] - t_mid) <= 1e-12 * solver.t):
        return "scipy's handle_events gave another root than the probe's"
    return None


def prepare_events(events: Sequence[Callable]) -> tuple[Sequence[Callable], Any, np.ndarray]:
    """scipy's ``prepare_events``: ``(events, max_events, direction)``."""
    from scipy.integrate._ivp.ivp import prepare_events as prepare

    return prepare(events)


def handle_events(
    sol: Any,
    events: Sequence[Callable],
    active: np.ndarray,
    event_count: np.ndarray,
    max_events: Any,
    t_old: float,
    t: float,
) -> tuple[np.ndarray, np.ndarray, bool]:
    """scipy's ``handle_events``: the roots of the active events in ``[t_old, t]``."""
    from scipy.integrate._ivp.ivp import handle_events as handle

    return handle(sol, events, active, event_count, max_events, t_old, t)


def install_lsoda(solver: LSODA, f: Callable, jac: Callable, args: tuple) -> None:
    """Give an LSODA solver ``f(t, y, *args)`` and ``jac(t, y, *args)`` (the compiled
    kernel) directly, with ``args`` as the C callback's extra arguments. The C wrapper
    copies what they return, so one output array each may serve every call."""
    ode = solver._lsoda_solver
    # the C wrapper passes f_params to both (scipy 1.17); jac_params the same, in case
    # another version passes those
    ode.f, ode.jac = f, jac
    ode.f_params = ode.jac_params = args


def lsoda_step(solver: LSODA, check_clock: Callable[[], None]) -> Callable[[], str | None]:
    """``solver.step`` for scipy's LSODA in one Python frame: ``OdeSolver.step``,
    ``LSODA._step_impl`` and ``ode``'s ``lsoda.run`` inlined, i.e. the same call of the
    C routine with the same arguments and the same attributes set after it (checked by
    :func:`unavailable`, pinned by tests/test_fast_solve.py, bit for bit). The first
    step, a step at the end and a failed call go through scipy's own code.
    ``check_clock`` after each step."""
    ode = solver._lsoda_solver
    integ = ode._integrator
    runner, call_args = integ.runner, integ.call_args
    rtol, atol, _, _, rwork, iwork, jt = call_args
    f, jac, f_params, jac_params = ode.f, ode.jac, ode.f_params, ode.jac_params
    sd, si = integ.state_doubles, integ.state_ints
    t_bound, direction, n = solver.t_bound, solver.direction, solver.n

    started = []

    def step() -> str | None:
        if not started or solver.status != "running" or solver.t == t_bound or not n:
            started.append(True)
            message = solver.step()
            check_clock()
            return message
        t = solver.t
        y1, t1, istate = runner(
            f, ode._y, ode.t, t_bound, rtol, atol, 5, call_args[3], rwork, iwork,
            jac, jt, f_params, 1, jac_params, sd, si,
        )  # fmt: skip
        integ.istate = istate
        if istate < 0:  # as lsoda.run and LSODA._step_impl report it
            msg = integ.messages.get(istate, f"Unexpected istate={istate:d}")
            warnings.warn(f"lsoda: {msg}", stacklevel=2)
            integ.success = 0
            ode._y, ode.t = y1, t1
            solver.status = "failed"
            return "Unexpected istate in LSODA."
        call_args[3] = 2
        integ.istate = 2
        integ.success = 1
        ode._y, ode.t = y1, t1
        solver.t = t1
        solver.y = y1.copy()
        solver.njev = solver.nlu = iwork[12]
        solver.t_old = t
        if direction * (t1 - t_bound) >= 0:
            solver.status = "finished"
        check_clock()
        return None

    return step


def entry_point(fn: Any, args: tuple) -> Callable:
    """The machine-code entry of the numba-compiled ``fn`` for these arguments' types
    (compiled, or loaded from numba's cache, if need be). Calling it skips the
    dispatcher's type resolution, about 0.5 us a call; the arrays passed later must have
    these types. A numba that gives no callable entry: the dispatcher itself."""
    import numba

    try:
        entry = fn.compile(tuple(numba.typeof(a) for a in args))
    except AttributeError:  # a numba without Dispatcher.compile: the dispatcher
        return fn
    return entry if callable(entry) else fn


def numba_cached(functions: Sequence[Any]) -> bool:
    """numba is installed and its disk cache holds every one of these (njit-decorated
    or plain) functions compiled for this CPU. Reads numba's cache index without
    compiling; any surprise in numba's internals counts as not cached."""
    try:
        from numba.core.caching import FunctionCache
        from numba.core.registry import cpu_target
    except ImportError:
        return False
    try:
        magic = cpu_target.target_context.codegen().magic_tuple()
        for fn in functions:
            py_func = getattr(fn, "py_func", fn)  # a dispatcher once compiled
            index = FunctionCache(py_func)._cache_file._load_index()
            if not any(key[1] == magic for key in index):
                return False
    except Exception:  # private API: a numba that changed it loses the shortcut only
        return False
    return True
