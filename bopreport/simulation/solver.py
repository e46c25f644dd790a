"""simulate(): integrate one operation with events, and build its :class:`Result`.

Phases, each one ``scipy.integrate.solve_ivp`` call with the analytic Jacobian:

1. ``[0, signal_delay]`` before the SPM valve starts to move (skipped when 0), so that
   the integrator does not stride over the valve ramp;
2. travel: terminal events *closed* (x = S (1 - 1e-4); *opened* for an opening) and
   *stalled*; non-terminal *contact* / *severed* for a pipe;
3. seal (closing only): terminal events *sealed* (close-chamber pressure reaches the
   seal pressure) and *settled* (the pressure came to rest below it);
4. a settling tail of 15 % of the elapsed time, so that plots show the pressures settle.

The times are event roots on the integrator's dense output, never read off samples.
Budgets: ``SolverSettings.max_rhs_evaluations`` and ``max_wall_time`` are checked inside
the right-hand side, which raises to abort; that and any integrator failure become
:class:`~bopreport.errors.SimulationError`. A ram that stalls is a valid result;
:mod:`bopreport.simulation.diagnostics` writes what the run says about itself.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, overload

import numpy as np
from scipy.integrate import solve_ivp

from bopreport.errors import SimulationError, SolverFault
from bopreport.hydraulics.scalar import (
    margin_sealed,
    margin_settled,
    margin_stall_force,
    margin_stall_speed,
)
from bopreport.parameters import Parameters
from bopreport.simulation import _scipy_fast, credit, diagnostics, kernel_solve, stepper
from bopreport.simulation.diagnostics import EVENT_TEXT, RunEnd
from bopreport.simulation.findings import Finding
from bopreport.simulation.kernel import BudgetExceeded, SoftLimitExceeded, compiled_functions
from bopreport.simulation.model import Model
from bopreport.simulation.requirement import SealCriterion, seal_criterion
from bopreport.simulation.results import Event, Result, ShearCredit, Termination, Times
from bopreport.simulation.scenarios import SCENARIO_1, Scenario, get_scenario
from bopreport.simulation.segmented import SegmentedModel
from bopreport.simulation.state import State

DEFAULT_HORIZON = 3.0 * 45.0  # [s]: 3 x the longest response-time limit in use
METHODS = ("BDF", "Radau", "LSODA")
SETTLE_FRACTION = 0.15  # tail after the last event, x its time [-]
TAIL_RTOL = 1.0e-4  # the tail only feeds plots: this rtol at most
OUTPUT_POINTS = 400  # output grid (denser during the stroke), plus the event times
STALL_VELOCITY_FACTOR = 10.0  # "at rest": |v| below this x Friction.smoothing_velocity
SETTLED_PRESSURE_TOLERANCE = 0.002  # after closing: within 0.2 % of static = settled
# A multistep method (LSODA, BDF) that needs more right-hand sides than this is
# following a lightly damped fast mode (short wide lines: a kHz Helmholtz resonator,
# which BDF of order 3-5 and LSODA's Adams phase cannot step over): the run restarts
# with Radau (L-stable), which steps over it. The thesis-like cases need 900-1700.
FALLBACK_RHS = 6000
FALLBACK_METHOD = "Radau"


# One pair of control exceptions, the compiled kernel's (its machine code raises them,
# so they are defined there): SoftLimitExceeded restarts the run with Radau (a multistep
# method crawled past FALLBACK_RHS, or failed), BudgetExceeded abandons it
# (SimulationError). _Counter raises the same two.


@dataclass(frozen=True)
class _Stepping:
    """How one run integrates, chosen once by :func:`_integrate` from :func:`solve`'s
    options: the mode as data that _Run reads, not flags it combines."""

    lean: bool = False  # no settling tail; interpolants kept only for the shear credit
    fast: bool = False  # stepper on scipy internals (_scipy_fast), else solve_ivp
    compiled: kernel_solve.KernelRun | None = None  # compiled event margins (lean only)
    unavailable: str | None = None  # why not fast, when lean

    @property
    def path(self) -> str:
        """The code that steps the integrator, as the solver record names it."""
        return _path(self.fast)


FULL = _Stepping()  # simulate(): solve_ivp, every interpolant, the settling tail


class _Counter:
    """Right-hand side wrapper that counts calls and enforces the budgets."""

    def __init__(
        self, fun: Callable, max_calls: int, max_wall: float, soft_limit: int | None = None
    ):
        self.fun = fun
        self.n = 0
        self.soft_limit = soft_limit
        self.max_calls = max_calls
        self.deadline = time.perf_counter() + max_wall
        self.max_wall = max_wall
        self.t_last = 0.0

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        self.n += 1
        self.t_last = t
        if self.n > self.max_calls:
            raise BudgetExceeded(f"more than {self.max_calls} right-hand-side evaluations")
        if self.soft_limit is not None and self.n > self.soft_limit:
            raise SoftLimitExceeded
        if not self.n & 63 and time.perf_counter() > self.deadline:
            raise BudgetExceeded(f"more than {self.max_wall:g} s of computing time")
        return self.fun(t, y)


def _event(fun: Callable, terminal: bool, direction: float) -> Callable:
    """An event function for solve_ivp with its ``terminal`` and ``direction``."""

    def event(t: float, y: np.ndarray) -> float:
        return fun(t, y)

    event.terminal = terminal  # type: ignore[attr-defined]
    event.direction = direction  # type: ignore[attr-defined]
    return event


@overload
def solve(
    params: Parameters,
    scenario: str | Scenario = ...,
    *,
    t_end: float | None = ...,
    lean: Literal[False] = ...,
    kernel: Literal[False] = ...,
    start: State | None = ...,
) -> Result: ...
@overload
def solve(
    params: Parameters,
    scenario: str | Scenario = ...,
    *,
    t_end: float | None = ...,
    lean: Literal[True],
    kernel: bool = ...,
    start: State | None = ...,
) -> Times: ...
def solve(
    params: Parameters,
    scenario: str | Scenario = SCENARIO_1,
    *,
    t_end: float | None = None,
    lean: bool = False,
    kernel: bool = False,
    start: State | None = None,
) -> Result | Times:
    """Simulate one operation of the function: the one solve, its modes as options.

    Parameters
    ----------
    params : Parameters
        Validated SI parameters.
    scenario : str or Scenario
        ``"scenario_1"`` (close, no pipe), ``"scenario_2"`` (close on the drill pipe;
        needs ``DrillPipe.present``), ``"opening"``, or a :class:`Scenario`.
    t_end : float, optional
        Time horizon [s]. Default ``SolverSettings.time_horizon``, else 135 s
        (3 x 45 s). A ram not closed by then is reported stalled.
    lean : bool
        False: the :class:`Result` with its output series, diagnostics and settling
        tail (the build). True: the studies' solve, the same integration up to the last
        event returning only the event times and the verdict (:class:`Times`): the
        closing and seal times, the termination and the shear credit are those of the
        full solve, bit for bit (tests/test_solver.py). It steps on scipy internals
        (:mod:`bopreport.simulation._scipy_fast`) when their check passes, else with
        ``solve_ivp``; ``solver["path"]`` says which.
    kernel : bool
        With ``lean``: the compiled right-hand side, Jacobian and event margins
        (:mod:`bopreport.simulation.kernel`) where the model allows it and numba is
        installed; otherwise the Python reference runs.
    start : State, optional
        The state the operation starts from (the end state of a previous step,
        :mod:`bopreport.simulation.experiment`); None: rest, as the scenarios start.
        The run's own end state is ``Result.end_state``. The full solve only.

    Raises
    ------
    SimulationError
        The model cannot be built from the parameters (or from ``start``), the
        integrator failed, or the evaluation or wall-time budget was spent;
        :class:`~bopreport.errors.SolverFault` for an unexpected exception inside the
        solve.
    """
    if kernel and not lean:
        raise ValueError("the compiled kernel runs the lean solve only (lean=True)")
    if start is not None and lean:  # not yet checked against the full solve from a start
        raise ValueError("a start state runs the full solve only (lean=False)")
    wall0 = time.perf_counter()
    run = _integrate(params, scenario, t_end, lean=lean, kernel=kernel, start=start)
    return run.times(wall0) if lean else run.result(wall0)


def simulate(
    params: Parameters,
    scenario: str | Scenario = SCENARIO_1,
    *,
    t_end: float | None = None,
    start: State | None = None,
) -> Result:
    """:func:`solve` with its output series (the build's run): a :class:`Result`."""
    return solve(params, scenario, t_end=t_end, start=start)


def simulate_times(
    params: Parameters,
    scenario: str | Scenario = SCENARIO_1,
    *,
    t_end: float | None = None,
    kernel: bool = False,
) -> Times:
    """:func:`solve` lean (the studies' run): the event times and verdict, :class:`Times`."""
    return solve(params, scenario, t_end=t_end, lean=True, kernel=kernel)


def _integrate(
    params: Parameters,
    scenario: str | Scenario,
    t_end: float | None,
    lean: bool,
    kernel: bool,
    start: State | None = None,
) -> _Run:
    """Build the model and integrate it (restarting with Radau when the method crawls)."""
    sc = get_scenario(scenario)
    if sc.drill_pipe and not params.drill_pipe.present:
        raise SimulationError(f"{sc.id} simulates shearing a drill pipe, but none is defined")
    settings = params.solver
    method = settings.method
    if method not in METHODS:
        raise SimulationError(f"solver method {method!r} must be one of {', '.join(METHODS)}")
    if start is not None and settings.line_segments > 1:
        raise SimulationError(
            f"{sc.id}: a start state needs the lumped line model (line_segments = 1)"
        )
    try:
        # N > 1 cells per line is the segmented (wave-carrying) model
        if settings.line_segments <= 1:
            model = Model(params, sc, start)
        else:
            model = SegmentedModel(params, sc)
    except ValueError as exc:
        raise SimulationError(f"cannot build the {sc.id} model: {exc}") from None
    horizon = float(t_end or settings.time_horizon or DEFAULT_HORIZON)
    if not horizon > 0.0:
        raise SimulationError(f"time horizon must be positive, got {horizon}")
    atol = settings.atol_scale * model.scales()
    soft = FALLBACK_RHS if method != FALLBACK_METHOD else None
    # a fixed close-chamber pressure, never one that follows the supply
    seal = seal_criterion(model.params) if model.closing else None
    # the lean solve steps on scipy internals (fenced in _scipy_fast) when they are as
    # checked, else with the public solve_ivp: the same steps and events either way
    unfit = _fast_path_unavailable() if lean else None
    # what ran, for a fault's message: the kernel while it compiles, then what it gave
    path = "compiled kernel (numba), compiling" if kernel else _path(lean and unfit is None)
    run: _Run | None = None
    try:
        compiled = _kernel_run(model, seal, kernel)
        wall0 = time.perf_counter()  # the budgets start after the kernel's first compile
        rhs, jac = (model.rhs, model.jac) if compiled is None else (compiled.rhs, compiled.jac)
        stepping = (
            _Stepping(lean=True, fast=unfit is None, compiled=compiled, unavailable=unfit)
            if lean
            else FULL
        )
        where = "compiled kernel (numba)" if compiled is not None else "Python model"
        path = f"{stepping.path}, {where}"
        counter: _Counter | kernel_solve.LsodaBudget
        if compiled is not None and method == "LSODA" and stepping.fast:
            counter = kernel_solve.LsodaBudget(
                compiled, settings.max_rhs_evaluations, settings.max_wall_time, soft
            )
        else:
            counter = _Counter(rhs, settings.max_rhs_evaluations, settings.max_wall_time, soft)
        run = _Run(model, sc, counter, settings.rtol, atol, method, jac, stepping, seal)
        try:
            try:
                run.integrate(horizon)
            except SoftLimitExceeded:
                spent = counter.n
                counter = _Counter(
                    rhs,
                    max(settings.max_rhs_evaluations - spent, 1),
                    settings.max_wall_time - (time.perf_counter() - wall0),
                )
                run = _Run(
                    model, sc, counter, settings.rtol, atol, FALLBACK_METHOD, jac, stepping, seal
                )
                run.fallback = (method, spent)
                run.integrate(horizon)
        except BudgetExceeded as exc:
            # the compiled counter raises without a text: its only reason is the call count
            reason = str(exc) or f"more than {counter.max_calls} right-hand-side evaluations"
            raise SimulationError(
                f"{sc.id}: simulation abandoned at t = {counter.t_last:.4g} s after {reason}"
                f" ({counter.n} right-hand-side evaluations)"
            ) from None
    except SimulationError:
        raise
    except Exception as exc:
        # not the model's or the input's doing: a fault in the integrator's code path
        # (a changed scipy or numba internal, a numba compile error), said as such
        raise SolverFault(_fault(sc.id, run.method if run else method, path, exc)) from exc
    return run


def _fast_path_unavailable() -> str | None:
    """Why the lean solve's fast path (scipy internals) cannot run, or None."""
    return _scipy_fast.unavailable()


def _path(fast: bool) -> str:
    """The code that steps the integrator, as the solver record names it."""
    return "stepper on scipy internals (_scipy_fast)" if fast else "scipy solve_ivp"


def _fault(scenario: str, method: str, path: str, exc: Exception) -> str:
    """The message of an unexpected exception inside a solve."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        versions = f"scipy {version('scipy')}, numba {version('numba')}"
    except PackageNotFoundError:
        versions = f"scipy {version('scipy')}, no numba"
    return (
        f"{scenario}: the {method} solver ({path}; {versions}) stopped on an unexpected "
        f"{type(exc).__name__}: {exc}. This is a fault of the solver's code or of the "
        "installed libraries, not of the input: rerun with --debug for the traceback "
        "and report it"
    )


def _kernel_run(
    model: Model, seal: SealCriterion | None, kernel: bool
) -> kernel_solve.KernelRun | None:
    """The model on the compiled kernel (its RHS, Jacobian and event margins) when asked
    for and available for this model, else None: the Python reference runs."""
    fns = compiled_functions(model) if kernel else None
    if fns is None:
        return None
    v_stall, q_stall = _stall_limits(model)
    return kernel_solve.KernelRun(
        model,
        fns,
        seal_pressure=seal.pressure if seal else None,
        v_stall=v_stall,
        q_stall=q_stall,
        settle_tolerance=SETTLED_PRESSURE_TOLERANCE,
    )


def _stall_limits(model: Model) -> tuple[float, float]:
    """'At rest' for the stall and settled events: |v| [m/s] and |Q| [m^3/s] below these."""
    v_stall = STALL_VELOCITY_FACTOR * model.v_eps
    return v_stall, 2.0 * max(model.NAc, model.NAo) * v_stall


class _Run:
    """State of one simulation: phases, events, then post-processing."""

    def __init__(
        self,
        model: Model,
        scenario: Scenario,
        fun: _Counter | kernel_solve.LsodaBudget,
        rtol: float,
        atol: np.ndarray,
        method: str,
        jac: Callable | None = None,
        stepping: _Stepping = FULL,
        seal: SealCriterion | None = None,
    ):
        self.m = model
        self.stepping = stepping
        # the compiled kernel's event margins (bit for bit these methods' own), and its
        # RHS handed to LSODA directly when fun is the compiled budget counter
        self.compiled = stepping.compiled
        self.lsoda = fun if isinstance(fun, kernel_solve.LsodaBudget) else None
        self.jac = jac or model.jac
        self.sc = scenario
        self.fun = fun
        self.rtol = rtol
        self.atol = atol
        self.method = method
        self.fallback: tuple[str, int] | None = None  # (first method, its RHS calls)
        self.segments: list[tuple[float, float, object]] = []  # (t0, t1, OdeSolution)
        self.events: list[Event] = []
        self.njev = 0
        self.nlu = 0
        self.steps = 0
        self.closing_time: float | None = None
        self.seal_time: float | None = None
        # a fixed close-chamber pressure, never one that follows the supply
        # (_integrate passes it: a closing's is never None)
        if seal is None and model.closing:
            seal = seal_criterion(model.params)
        self.seal = seal
        self.seal_pressure = self.seal.pressure if self.seal else None
        self.stalled_at: float | None = None
        self.settled_at: float | None = None
        self.t_final = 0.0
        self.y_final = model.y0.copy()
        self.horizon = 0.0
        closing = model.closing
        self.iP = 2 if closing else 3
        self.q_idx = [i for i, nm in enumerate(model.state_names) if nm.startswith("Q_")]
        self.v_stall, self.q_stall = _stall_limits(model)

    # ------------------------------------------------------------------ phases
    def _solve(
        self, t0: float, t1: float, y0: np.ndarray, events: list, tail: bool = False
    ) -> object:
        scale = max(1.0, TAIL_RTOL / self.rtol) if tail else 1.0
        # the lean solve steps with stepper.integrate (solve_ivp's loop, the
        # same steps and events bit for bit, without its per-step numpy bookkeeping)
        kw = {}
        if self.stepping.fast:
            ivp: Callable = stepper.integrate
            if self.compiled is not None and events:
                kw["event_step"] = self.compiled.event_step(events)
            if self.lsoda is not None:
                kw["lsoda"] = self.lsoda
        else:
            ivp = solve_ivp
        try:
            sol = ivp(
                self.fun,
                (t0, t1),
                y0,
                method=self.method,
                jac=self.jac,
                rtol=self.rtol * scale,
                atol=self.atol * scale,
                events=events or None,
                # the lean solve keeps the interpolants only where the shear credit
                # reads them (contact to severing); event roots need none kept
                dense_output=not self.stepping.lean or self.m.shear is not None,
                **kw,
            )
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            if self.method != FALLBACK_METHOD:
                raise SoftLimitExceeded(str(exc)) from None
            raise SimulationError(
                f"{self.sc.id}: the solver failed near t = {self.fun.t_last:.4g} s: {exc}"
            ) from None
        if sol.status == -1:
            if self.method != FALLBACK_METHOD:
                # LSODA/BDF can fail where the fully implicit Radau still converges
                # (e.g. "Unexpected istate in LSODA"): restart with Radau, as for a
                # step-count blow-up, before reporting a failure.
                raise SoftLimitExceeded(sol.message)
            raise SimulationError(
                f"{self.sc.id}: the {self.method} solver failed at t = {sol.t[-1]:.4g} s:"
                f" {sol.message}"
            )
        self.njev += int(sol.njev)
        self.nlu += int(sol.nlu)
        self.steps += len(sol.t) - 1
        t_stop = float(sol.t[-1])
        self.segments.append((t0, t_stop, sol.sol))
        self.t_final = t_stop
        self.y_final = sol.y[:, -1].copy()
        return sol

    def travel_events(self) -> tuple[list, list[str]]:
        """Events of the travel (and, closing, the seal) phase, with their names."""
        m = self.m
        closing = m.closing
        names = ["closed" if closing else "opened", "stalled"]
        if closing:
            names += ["sealed", "settled"]
        if m.shear is not None:
            # contact is terminal: the integration restarts there with a small first
            # step, so that a slow ram's long steps cannot stride over the pipe's
            # force profile (50 mm of stroke) without seeing it
            names += ["contact", "severed"]
        terminal = {"closed": False, "opened": True, "severed": False}
        if self.compiled is not None:  # the same functions, compiled (kernel_solve)
            make = self.compiled.event
            return [make(nm, terminal.get(nm, True), 1.0) for nm in names], names
        funs = {
            "closed": lambda t, y: y[0] - m.x_closed,
            "opened": lambda t, y: m.x_opened - y[0],
            "stalled": self._stall_margin,
            "sealed": self._seal_margin,
            "settled": self._settled_margin,
        }
        if m.shear is not None:
            xc = m.shear.x_contact
            xs = xc + m.shear.sever
            funs["contact"] = lambda t, y: y[0] - xc
            funs["severed"] = lambda t, y: y[0] - xs
        return [_event(funs[nm], terminal.get(nm, True), 1.0) for nm in names], names

    def integrate(self, horizon: float) -> None:
        m = self.m
        self.horizon = horizon
        y = m.y0
        t = 0.0
        if m.t_signal > 0.0:
            self.events.append(Event("signal", m.t_signal, "SPM valve starts to open"))
            t1 = min(m.t_signal, horizon)
            self._solve(0.0, t1, y, [])
            t, y = self.t_final, self.y_final
        self.events.append(Event("spm_open", m.t_valve_open, "SPM valve fully open"))
        if t >= horizon:
            return
        # --- travel, and for a close the seal, in one call (no restart at the impact)
        closing = m.closing
        evs, names = self.travel_events()
        found: dict[str, float] = {}
        while True:
            sol = self._solve(t, horizon, y, evs)
            for nm, te in zip(names, sol.t_events, strict=True):
                if len(te) and nm not in found:
                    found[nm] = float(te[0])
            t, y = self.t_final, self.y_final
            if "contact" in names and "contact" in found and t < horizon and sol.status == 1:
                k = names.index("contact")
                if len(sol.t_events[k]) and float(sol.t_events[k][0]) == t:
                    del evs[k], names[k]  # go on past the contact
                    continue
            break
        for nm, tt in found.items():
            if nm != "settled":
                self.events.append(Event(nm, tt, EVENT_TEXT[nm]))
        self.closing_time = found.get("closed", found.get("opened"))
        self.stalled_at = found.get("stalled")
        self.settled_at = found.get("settled")
        if closing and self.closing_time is not None:
            self.seal_time = found.get("sealed")
        t, y = self.t_final, self.y_final
        # --- settling tail, for the plots only: looser tolerance
        if (
            not self.stepping.lean
            and self.closing_time is not None
            and self.settled_at is None
            and t < horizon
            and (self.seal_time is not None or not closing)
        ):
            self._solve(t, min(t * (1.0 + SETTLE_FRACTION), horizon), y, [], tail=True)

    # ------------------------------------------------------------------ event functions
    def _stall_margin(self, t: float, y: np.ndarray) -> float:
        """Positive when the ram is at rest short of its end and cannot go on.

        At rest: |v| below 10 v_e. Cannot go on: an upper bound of the drive force is
        below the largest resistance ahead (break-away friction plus the pipe's peak).
        The bound takes, on the pressurised side, the highest of the chamber, its SPM
        node and the static pressure, plus the Joukowsky surge ``Z |Q|`` the moving
        columns could still add if stopped at once (Z the line's wave impedance); on
        the return side the lowest of chamber, node and static pressure minus its
        columns' surge. Nothing in the model can push harder, so the ram stays where
        it is: the run stops at the first rest on the pipe instead of following the
        slow line oscillations (which made the held ram creep to and fro and the
        smoothed friction flip between +F_s and -F_s).
        """
        m = self.m
        x = float(y[0])
        mv = margin_stall_speed(
            t, m.t_valve_open, x, m.closing, m.x_closed, m.x_opened, float(y[1]), self.v_stall
        )
        if mv <= 0.0:
            return mv
        return margin_stall_force(mv, m.resist_force_static(x), m.drive_force_bound(y))

    def _seal_margin(self, t: float, y: np.ndarray) -> float:
        """Positive once the ram is closed and the close-chamber pressure >= seal pressure,
        with the supply's static chamber pressure there too: a surge at the impact that
        overshoots a pressure the supply cannot hold is no seal."""
        held, _ = self.m.static_pressures(float(y[self.m.iVs]), self.m.gas_temperature(y))
        return margin_sealed(
            float(y[0]), self.m.x_closed, float(y[self.iP]), held, self.seal_pressure
        )

    def _settled_margin(self, t: float, y: np.ndarray) -> float:
        """Positive when, after closing, flows have stopped below the seal pressure."""
        m = self.m
        if y[0] < m.x_closed:
            return -1.0
        q = max(abs(y[i]) for i in self.q_idx)
        pP_static, _ = m.static_pressures(float(y[m.iVs]), m.gas_temperature(y))
        return margin_settled(
            float(y[0]), m.x_closed, float(q), self.q_stall, float(y[self.iP]), pP_static,
            SETTLED_PRESSURE_TOLERANCE,
        )  # fmt: skip

    # ------------------------------------------------------------------ output
    def _evaluate(self, times: np.ndarray) -> np.ndarray:
        Y = np.empty((self.m.n, len(times)))
        k = 0
        for i, t in enumerate(times):
            while k < len(self.segments) - 1 and t > self.segments[k][1]:
                k += 1
            Y[:, i] = self.segments[k][2](t)
        return Y

    def _grid(self) -> np.ndarray:
        """Output times: the grid, the event times and the ends of the phases [s]."""
        t_end = self.t_final
        # The motion gets most of the points even when the seal takes far longer than
        # the stroke (a soft fluid, a long line): 3/4 of them up to the end of travel.
        t_move = next((e.time for e in self.events if e.name in ("closed", "opened")), None)
        if t_move is not None and 0.0 < t_move < 0.75 * t_end:
            n_move = (3 * OUTPUT_POINTS) // 4
            grid = np.concatenate(
                [
                    np.linspace(0.0, t_move, n_move),
                    np.linspace(t_move, t_end, OUTPUT_POINTS - n_move + 1)[1:],
                ]
            )
        else:
            grid = np.linspace(0.0, t_end, OUTPUT_POINTS)
        extra = [e.time for e in self.events if 0.0 <= e.time <= t_end]
        extra += [s[1] for s in self.segments]
        return np.unique(np.concatenate([grid, np.array(extra, dtype=float)]))

    def _termination(self, shear: ShearCredit | None) -> Termination:
        if shear is not None and not shear.credited:
            return "not_credited"
        if self.closing_time is not None:
            return "closed" if self.m.closing else "opened"
        return "stalled" if self.stalled_at is not None else "horizon"

    def _solver_record(self, wall0: float) -> dict:
        return {
            "method": self.method,
            "nfev": self.fun.n,
            "njev": self.njev,
            "nlu": self.nlu,
            "steps": self.steps,
            "rtol": self.rtol,
            "atol_scale": float(self.atol[0] / self.m.scales()[0]),
            # the first method, when it crawled and the run restarted with Radau
            "fallback_from": self.fallback[0] if self.fallback else None,
            "fallback_rhs": self.fallback[1] if self.fallback else 0,
            # the code that integrated (the lean solve's fast path, or solve_ivp), and
            # why not the fast path when the lean solve could not take it
            "path": self.stepping.path,
            "fast_path_unavailable": self.stepping.unavailable,
            "wall_time_s": time.perf_counter() - wall0,
        }

    def _credited(self) -> tuple[ShearCredit | None, float | None, float | None]:
        """The shear credit, and the closing and seal times that count with it."""
        self.events.sort(key=lambda e: e.time)
        shear = credit.assess_run(
            self.m, self._evaluate, self.events, self.closing_time, self.seal_time
        )
        if shear is not None and not shear.quasi_static and not shear.credited:
            return shear, None, None  # the surge's close is not counted
        return shear, self.closing_time, self.seal_time

    def times(self, wall0: float) -> Times:
        """The lean summary of the run (:func:`simulate_times`)."""
        shear, closing_time, seal_time = self._credited()
        return Times(
            scenario=self.sc.id,
            closing_time=closing_time,
            seal_time=seal_time,
            termination=self._termination(shear),
            events=tuple(self.events),
            shear_credit=shear,
            solver=self._solver_record(wall0),
        )

    def result(self, wall0: float) -> Result:
        m = self.m
        t = self._grid()
        Y = self._evaluate(t)
        names = m.output_names()
        rows = np.array([m.outputs(float(ti), Y[:, i]) for i, ti in enumerate(t)])
        series = {nm: rows[:, j].copy() for j, (nm, _) in enumerate(names)}
        findings: list[Finding] = []
        close_volume = None
        i_reach = None
        if self.closing_time is not None:
            i_reach = int(np.searchsorted(t, self.closing_time))
            close_volume = float(series["V_chamber_in"][i_reach])
            w = diagnostics.conservation_warning(m, series, i_reach, close_volume)
            findings += [w] if w else []
        peaks = diagnostics.peaks(series, i_reach)
        min_supply = peaks.get("min_bank_pressure", peaks["min_regulator_pressure"])
        findings += diagnostics.range_warnings(m, series)
        findings += diagnostics.cavitation_warnings(m, t, series)
        qs = diagnostics.quasi_static(
            m, float(self.y_final[m.iVs]), m.gas_temperature(self.y_final)
        )
        bank = series.get("p_bank")
        end = RunEnd(
            self.y_final,
            self.closing_time,
            self.seal_time,
            self.seal_pressure,
            self.stalled_at,
            self.horizon,
            None if bank is None or i_reach is None else float(bank[i_reach]),
            None if self.seal is None else self.seal.static_at_set_point,
        )
        outcome = diagnostics.outcome(m, end, qs)
        shear, closing_time, seal_time = self._credited()
        if shear is not None and not shear.quasi_static:
            outcome = credit.finding(shear)
            if closing_time is None:
                close_volume = None
        closed = closing_time is not None
        return Result(
            scenario=self.sc.id,
            operation=self.sc.operation,
            drill_pipe=self.sc.drill_pipe,
            closed=closed,
            stalled=not closed,
            closing_time=closing_time,
            seal_time=seal_time,
            outcome=outcome,
            t=t,
            series=series,
            units=dict(names),
            events=tuple(self.events),
            peaks=peaks,
            close_volume=close_volume,
            min_supply_pressure=min_supply,
            seal_pressure=self.seal_pressure,
            quasi_static=qs,
            solver=self._solver_record(wall0),
            findings=tuple(dict.fromkeys(findings)),
            termination=self._termination(shear),
            correlations=m.correlations(),
            numerics=m.numerics(),
            seal_basis=self.seal.basis if self.seal else "",
            seal_reference=self.seal.reference if self.seal else None,
            shear_credit=shear,
            end_state=State.from_model(m, self.y_final),
        )


# The run record and its budget counter, for the coupled run of functions that move
# together (simulation.network), which makes each member's Result with the same
# post-processing as a run alone
Run = _Run
RunCounter = _Counter
