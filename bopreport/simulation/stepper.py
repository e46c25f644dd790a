"""The studies' integration loop: scipy's ``solve_ivp`` loop without its per-step numpy.

Issue 14: on the compiled kernel the lean solve spent a quarter of its time in
``solve_ivp``'s bookkeeping around the Fortran LSODA, most of it in
``find_active_events`` (ten small-array numpy operations a step to compare the event
functions' signs) and in keeping every step's state. :func:`integrate` drives the same
:class:`scipy.integrate.OdeSolver` (LSODA, BDF or Radau) step by step and does what
``solve_ivp`` does with events and no ``t_eval``: the same event values at each step,
the same sign test (in scalars), the same root finding and terminal handling (scipy's
own ``handle_events``, brentq on the step's interpolant) and the same interpolants, so
the steps, the event times and the end state are those of ``solve_ivp`` bit for bit
(tests/test_fast_solve.py, on the three shipped examples). Only the intermediate states
are not kept: the studies read the event times, the end state and, for the shear
credit, the interpolants.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import BDF, LSODA, OdeSolution, Radau

# scipy's own event handling (root by brentq on the step's interpolant; terminal events
# sorted by root), so that the event times are solve_ivp's; pinned by the bit-for-bit test
from scipy.integrate._ivp.ivp import handle_events, prepare_events

_METHODS = {"LSODA": LSODA, "BDF": BDF, "Radau": Radau}
_MESSAGES = {
    0: "The solver successfully reached the end of the integration interval.",
    1: "A termination event occurred.",
}


@dataclass
class Solution:
    """What the solver reads of ``solve_ivp``'s result; ``y`` holds the end state only."""

    t: list[float]  # every step's time (the count and the last are read)
    y: np.ndarray  # shape (n, 1): the state at t[-1]
    sol: OdeSolution | None
    t_events: list[np.ndarray]
    status: int
    message: str
    nfev: int
    njev: int
    nlu: int


def _active(g: Sequence[float], g_new: Sequence[float], direction: Sequence[float]) -> list[int]:
    """``solve_ivp``'s ``find_active_events`` in scalars (the same comparisons: NaN is
    never active)."""
    return [
        i
        for i, (a, b, d) in enumerate(zip(g, g_new, direction, strict=True))
        if (d > 0 and a <= 0 and b >= 0)
        or (d < 0 and a >= 0 and b <= 0)
        or (d == 0 and ((a <= 0 and b >= 0) or (a >= 0 and b <= 0)))
    ]


def _lsoda_step(solver: LSODA, check_clock: Callable[[], None]) -> Callable[[], str | None]:
    """``solver.step`` for scipy's LSODA in one Python frame: ``OdeSolver.step``,
    ``LSODA._step_impl`` and ``ode``'s ``lsoda.run`` inlined, i.e. the same call of the
    C routine with the same arguments and the same attributes set after it (pinned by
    tests/test_fast_solve.py, bit for bit). The first step, a step at the end and a
    failed call go through scipy's own code. ``check_clock`` after each step."""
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


def integrate(
    fun: Callable,
    t_span: tuple[float, float],
    y0: np.ndarray,
    *,
    method: str,
    jac: Callable | None,
    rtol: float,
    atol: np.ndarray,
    events: Sequence[Callable] | None,
    dense_output: bool,
    event_step: Callable[[float, np.ndarray, np.ndarray], int] | None = None,
    lsoda: Any = None,
) -> Solution:
    """``solve_ivp(fun, t_span, y0, method, events=events, dense_output=dense_output,
    jac=jac, rtol=rtol, atol=atol)``, the same steps, events and end state.

    On the compiled kernel (kernel_solve): ``event_step(t, y, g)`` evaluates every
    event into the array g and returns the bit mask of the active ones (one call a step
    instead of the event functions and the sign test); ``lsoda`` (a LsodaBudget, with
    method LSODA) gives the solver the compiled RHS and Jacobian directly and checks
    the wall clock once a step.
    """
    t0, tf = map(float, t_span)
    solver = _METHODS[method](fun, t0, y0, tf, vectorized=False, jac=jac, rtol=rtol, atol=atol)
    step = solver.step
    if lsoda is not None:
        lsoda.install(solver)
        nfev0 = lsoda.n
        step = _lsoda_step(solver, lsoda.check_clock)
    ts: list[float] = [t0]
    y_last: Any = y0
    interpolants: list[Any] = []
    evs, max_events, direction = prepare_events(events) if events else ((), None, np.zeros(0))
    dirs = direction.tolist()
    event_count = np.zeros(len(evs))
    if event_step is not None:
        g: Any = np.zeros(len(evs))
        event_step(t0, y0, g)
    else:
        g = [event(t0, y0) for event in evs]
    t_events: list[list[float]] = [[] for _ in evs]
    status = None
    message = ""
    while status is None:
        message = step()
        if solver.status == "finished":
            status = 0
        elif solver.status == "failed":
            status = -1
            break
        t_old, t, y = solver.t_old, solver.t, solver.y
        sol = solver.dense_output() if dense_output else None
        if dense_output:
            interpolants.append(sol)
        if evs:
            if event_step is not None:
                mask = event_step(t, y, g)
                found = [i for i in range(len(evs)) if mask >> i & 1] if mask else []
                g_new = g
            else:
                g_new = [event(t, y) for event in evs]
                found = _active(g, g_new, dirs)
            if found:
                active = np.asarray(found, dtype=np.intp)
                if sol is None:
                    sol = solver.dense_output()
                event_count[active] += 1
                root_indices, roots, terminate = handle_events(
                    sol, evs, active, event_count, max_events, t_old, t
                )
                for e, te in zip(root_indices, roots, strict=True):
                    t_events[e].append(te)
                if terminate:
                    status = 1
                    t = roots[-1]
                    y = sol(t)
            g = g_new
        if len(ts) > 1 and ts[-1] == t and dense_output:
            if interpolants:
                interpolants.pop()
        else:
            ts.append(t)
            y_last = y
    dense = None
    if dense_output:
        dense = OdeSolution(ts, interpolants, alt_segment=method in ("LSODA", "BDF"))
    return Solution(
        t=ts,
        y=np.asarray(y_last, dtype=float).reshape(-1, 1),
        sol=dense,
        t_events=[np.asarray(te) for te in t_events],
        status=status,
        message=_MESSAGES.get(status, message),
        nfev=solver.nfev if lsoda is None else lsoda.n - nfev0,
        njev=solver.njev,
        nlu=solver.nlu,
    )
