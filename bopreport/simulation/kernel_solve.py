"""The compiled kernel's side of the studies' lean solve.

:mod:`bopreport.simulation.kernel` evaluates the model's right-hand side and Jacobian in
machine code; in the lean solve most of the remaining time was Python around them: the
event functions at every step, the sign test, and three wrappers around each RHS call
(scipy's ``OdeSolver.fun``, its ``np.asarray``, the budget's ``_Counter``). Here:

- :class:`KernelRun`: one model's packed arrays with the event margins of
  ``solver._Run`` compiled (the same operations in the same order, bit for bit), as
  callables for scipy's root finding and as one compiled call per step that evaluates
  every margin and does the sign test (:func:`kernel.event_step`);
- :class:`LsodaBudget`: ``solver._Counter`` for LSODA, counted in machine code
  (:func:`kernel.rhs_counted`: the same count, the same limits, checked before each
  evaluation, so a run stops or restarts with Radau at the same call as the reference
  does), handed to LSODA's Fortran callback directly with its arrays as extra
  arguments (no Python frame per call); the wall clock is read once a step.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from bopreport.simulation import _scipy_fast, kernel
from bopreport.simulation.model import Model

# solver._Run's event names -> the compiled margin of that kind
KINDS = {
    "closed": kernel.REACH_CLOSED,
    "opened": kernel.REACH_OPENED,
    "stalled": kernel.STALLED,
    "sealed": kernel.SEALED,
    "settled": kernel.SETTLED,
    "contact": kernel.CONTACT,
    "severed": kernel.SEVERED,
}


def _entry(fn: Any, args: tuple) -> Callable:
    """The machine-code entry of the compiled ``fn`` for these arguments' types (numba's
    internals, fenced in _scipy_fast). The arrays passed later must have these types,
    which holds here: every array is this module's own, and y is float64, 1-d,
    contiguous (scipy's state and LSODA's callback both give that)."""
    return _scipy_fast.entry_point(fn, args)


class KernelRun:
    """One model on the compiled kernel: its packed arrays, with the event constants of
    ``solver._Run`` (the seal pressure, the stall velocity and flow, the settled
    tolerance) in their slots of F."""

    def __init__(
        self,
        model: Model,
        functions: tuple[Callable, Callable],
        *,
        seal_pressure: float | None,
        v_stall: float,
        q_stall: float,
        settle_tolerance: float,
    ):
        fns = kernel._functions()
        F, Ix, L, G, B = kernel.pack(model)
        F[kernel.P_SEAL] = np.nan if seal_pressure is None else seal_pressure
        F[kernel.V_STALL] = v_stall
        F[kernel.Q_STALL] = q_stall
        F[kernel.SETTLE_TOL] = settle_tolerance
        self.arrays = (F, Ix, L, G, B)
        self.n = model.n
        y, K, g = model.y0.astype(float), np.zeros((2, 1), dtype=np.int64), np.zeros(1)
        self._margin = _entry(fns["margin"], (0, 0.0, y, F, Ix, L, B))
        self._event_step = _entry(fns["event_step"], (0.0, y, F, Ix, L, B, K, g))
        # every entry point now (LsodaBudget's two too), so that a worker that compiled
        # the kernel leaves all of them in numba's cache and kernel.cached() says so;
        # rhs and jac serve a restart with Radau
        for name in ("rhs", "jac"):
            _entry(fns[name], (0.0, y, F, Ix, L, G, B))
        out, J, S = np.zeros(model.n), np.zeros((model.n, model.n)), np.zeros(kernel.NS)
        for name in ("rhs_counted", "jac_counted"):
            _entry(fns[name], (0.0, y, F, Ix, L, G, B, out, J, S))
        self._fns = fns
        self.rhs, self.jac = functions  # kernel.compiled_functions(model)

    def event(self, name: str, terminal: bool, direction: float) -> Callable:
        """The event function ``name`` (solver._Run's), compiled, as solve_ivp takes it."""
        F, Ix, L, _, B = self.arrays
        fn, kind = self._margin, KINDS[name]

        def event(t: float, y: np.ndarray) -> float:
            return fn(kind, t, y, F, Ix, L, B)

        event.terminal = terminal  # type: ignore[attr-defined]
        event.direction = direction  # type: ignore[attr-defined]
        event.kind = kind  # type: ignore[attr-defined]
        return event

    def event_step(self, events: Sequence[Any]) -> Callable[[float, np.ndarray, np.ndarray], int]:
        """``step(t, y, g)``: every event's margin at (t, y) into g, and the bit mask of
        the events whose sign changed in their direction since g's previous values."""
        F, Ix, L, _, B = self.arrays
        K = np.array(
            [[ev.kind for ev in events], [int(np.sign(ev.direction)) for ev in events]],
            dtype=np.int64,
        )
        fn = self._event_step
        return lambda t, y, g: fn(t, y, F, Ix, L, B, K, g)


class LsodaBudget:
    """``solver._Counter`` for LSODA on the kernel (same ``n``, ``t_last``, limits)."""

    def __init__(self, run: KernelRun, max_calls: int, max_wall: float, soft_limit: int | None):
        self.run = run
        self.max_calls = max_calls
        self.max_wall = max_wall
        self.deadline = time.perf_counter() + max_wall
        self.S = np.zeros(kernel.NS)
        self.S[kernel.S_MAX_CALLS] = max_calls
        self.S[kernel.S_SOFT_LIMIT] = np.inf if soft_limit is None else soft_limit
        self._out = np.zeros(run.n)
        self._J = np.zeros((run.n, run.n))
        self._args = (*run.arrays, self._out, self._J, self.S)
        y = np.zeros(run.n)
        self._rhs = _entry(run._fns["rhs_counted"], (0.0, y, *self._args))
        self._jac = _entry(run._fns["jac_counted"], (0.0, y, *self._args))

    @property
    def n(self) -> int:
        return int(self.S[kernel.S_CALLS])

    @property
    def t_last(self) -> float:
        return float(self.S[kernel.S_T_LAST])

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        """The counted RHS as a Python callable (a new array each call: BDF and Radau
        keep the values they are given)."""
        F, Ix, L, G, B = self.run.arrays
        out = np.empty(self.run.n)
        return self._rhs(t, y, F, Ix, L, G, B, out, self._J, self.S)

    def install(self, solver: Any) -> None:
        """Give an LSODA solver the compiled RHS (counted) and Jacobian directly, with
        their arrays as the callback's extra arguments. LSODA's C wrapper copies what
        they return, so one output array each serves every call."""
        _scipy_fast.install_lsoda(solver, self._rhs, self._jac, self._args)

    def check_clock(self) -> None:
        """The wall-time budget, once a step (``_Counter`` reads it every 64 calls)."""
        if time.perf_counter() > self.deadline:
            raise kernel.BudgetExceeded(f"more than {self.max_wall:g} s of computing time")
