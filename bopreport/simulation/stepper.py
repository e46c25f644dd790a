"""The studies' integration loop: scipy's ``solve_ivp`` loop without its per-step numpy.

on the compiled kernel the lean solve spent a quarter of its time in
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
credit, the interpolants. The scipy internals this needs (the event handling, LSODA's
inlined step) are fenced in :mod:`bopreport.simulation._scipy_fast`; the solver calls
:func:`integrate` only when that module's check passed, and ``solve_ivp`` otherwise.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import BDF, LSODA, OdeSolution, Radau

from bopreport.simulation import _scipy_fast as fast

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
    # scipy's own event handling (root by brentq on the step's interpolant; terminal
    # events sorted by root) and LSODA's step: private, fenced in _scipy_fast, which
    # the caller has checked (_scipy_fast.unavailable() is None)
    t0, tf = map(float, t_span)
    solver = _METHODS[method](fun, t0, y0, tf, vectorized=False, jac=jac, rtol=rtol, atol=atol)
    step = solver.step
    if lsoda is not None:
        lsoda.install(solver)
        nfev0 = lsoda.n
        step = fast.lsoda_step(solver, lsoda.check_clock)
    ts: list[float] = [t0]
    y_last: Any = y0
    interpolants: list[Any] = []
    evs, max_events, direction = fast.prepare_events(events) if events else ((), None, np.zeros(0))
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
                root_indices, roots, terminate = fast.handle_events(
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
