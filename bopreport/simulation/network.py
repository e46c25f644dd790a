"""Functions that move at the same time on shared banks: one coupled ODE (docs/model.md,
"Steps that move together").

Each moving function is its own lumped model (:class:`~bopreport.simulation.model.Model`:
ram, chambers, its own lines from its regulator to its SPM valve and on to the
chambers, its regulator's outlet); the functions on one bank share that bank's
account of the fluid delivered, ``V_src``, and so its pressure. The coupled state is
the members' state vectors side by side; every member on a bank carries the bank's
whole account in its ``V_src`` slot, whose derivative is the sum of the supply flows
of all members on that bank (each member's regulator then sees the bank as all of them
draw it down). Nothing else couples them: the stack workbook names no shared conduit,
so each function's circuit is its own workbook's (a shared conduit's loss at the
summed flow is not modelled; docs/model.md says so). A bank on the thermal gas law
(its gas temperature a state) is refused: its temperature would be one more shared
state, which is not built. A member's regulator with a flow
capacity (Supply.regulator_cv) throttles that member's own flow: one physical regulator
feeding two members would pass their summed flow, which this run does not model (the
stack's sequences refuse it, studies.sequences). Members on a regulated bank (an ideal
source) do not interact at all.

A member is commanded at its own time: it joins the coupled state then, from its start
state on the bank as it is at that moment, and its model's clock runs from its
command. The events are each member's own (the solver's: closed, sealed, settled,
stalled, opened, contact, severed) on its slice of the state; the run ends when every
member has reached its end (sealed, opened, stalled, or settled without a seal) or at
the horizon. Each member's :class:`~bopreport.simulation.results.Result` is then made
by the solver's own post-processing (:meth:`solver._Run.result`: the output series,
the diagnostics, the shear's quasi-static credit, the end state) on its slice of the
coupled solution, so a coupled close is judged exactly as a close alone.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from bopreport.errors import SimulationError
from bopreport.hydraulics.gas import GAS_LAWS
from bopreport.parameters import Parameters
from bopreport.simulation.diagnostics import EVENT_TEXT
from bopreport.simulation.model import Model
from bopreport.simulation.results import Event, Result
from bopreport.simulation.scenarios import Scenario
from bopreport.simulation.solver import (
    FALLBACK_METHOD,
    FULL,
    SETTLE_FRACTION,
    BudgetExceeded,
    Run,
    RunCounter,
    seal_criterion,
)
from bopreport.simulation.state import State, bank_state


@dataclass(frozen=True)
class Member:
    """One function's step in a coupled run: its Parameters (fed from its bank), the
    operation, its start state (None: rest on a bank at charge), the bank it draws on
    and when it is commanded [s, from the run's start]."""

    name: str
    params: Parameters
    scenario: Scenario
    start: State | None
    bank: str
    command: float = 0.0


class _Slice:
    """A member's part of a coupled dense solution, on the member's own clock."""

    def __init__(self, sol: Callable, sl: slice, offset: float):
        self.sol, self.sl, self.offset = sol, sl, offset

    def __call__(self, t: float) -> np.ndarray:
        return np.asarray(self.sol(t + self.offset))[self.sl]


class _Active:
    """A member in the coupled state: its model, its run record (events, segments),
    where its slots are, and which of its events are still live."""

    def __init__(self, member: Member, model: Model, run: Run, at: int):
        self.member, self.m, self.run = member, model, run
        self.sl = slice(at, at + model.n)
        self.iVs = at + model.iVs
        self.own = at + model.n  # the fluid this member alone has drawn since its command
        self.iQa = at + model.iQa if model.la is not None else None
        evs, names = run.travel_events()
        self.events = dict(zip(names, evs, strict=True))
        self.found: dict[str, float] = {}
        self.done = False

    @property
    def t0(self) -> float:
        return self.member.command


def run_together(members: Sequence[Member], horizon: float) -> list[tuple[Result, float]]:
    """Integrate the members as one coupled ODE from their commands until each has
    reached its end (or ``horizon`` [s] from the first command); per member, in the
    order given, its Result on its own clock (times from its command; its ``V_src``
    series and end state are the bank's account, all members' draws) and the fluid it
    alone drew from its bank [m^3] (its own supply flow, integrated with the rest).

    Raises SimulationError when a model cannot be built, the integrator fails or the
    first member's evaluation or wall-time budget is spent.
    """
    if not members:
        raise ValueError("a coupled run needs at least one member")
    given = list(members)
    if len({m.name for m in given}) < len(given):
        raise ValueError("the members of a coupled run need distinct names")
    for m in given:  # its gas temperature would be one state of the members on the bank
        sup = m.params.supply
        if sup.mode == "accumulator" and GAS_LAWS[sup.gas_model].heat_exchange:
            raise ValueError(
                f"{m.name}: a coupled run on a bank with the thermal gas law is not built yet"
            )
    members = sorted(given, key=lambda m: m.command)  # joined in command order
    settings = members[0].params.solver
    wall0 = time.perf_counter()
    active: list[_Active] = []
    y = np.zeros(0)
    t = members[0].command
    t_end = t + horizon
    pending = list(members)

    def fun(tt: float, yy: np.ndarray) -> np.ndarray:
        out = np.empty_like(yy)
        drawn: dict[str, float] = {}
        for a in active:
            f = a.m.rhs(tt - a.t0, yy[a.sl])
            out[a.sl] = f
            out[a.own] = f[a.m.iVs]
            drawn[a.member.bank] = drawn.get(a.member.bank, 0.0) + f[a.m.iVs]
        for a in active:  # every member's account is its bank's: the summed draw
            out[a.iVs] = drawn[a.member.bank]
        return out

    def jac(tt: float, yy: np.ndarray) -> np.ndarray:
        n = len(yy)
        J = np.zeros((n, n))
        rows: dict[str, np.ndarray] = {}
        for a in active:
            Ja = a.m.jac(tt - a.t0, yy[a.sl])
            J[a.sl, a.sl] = Ja
            J[a.own, a.sl] = Ja[a.m.iVs]
            row = rows.setdefault(a.member.bank, np.zeros(n))
            row[a.sl] += Ja[a.m.iVs]
        for a in active:
            J[a.iVs, :] = rows[a.member.bank]
        return J

    counter = RunCounter(fun, settings.max_rhs_evaluations, settings.max_wall_time, None)
    method = settings.method
    segments: list[tuple[float, float, Callable]] = []
    try:
        while True:
            while pending and pending[0].command <= t:
                y = _join(active, pending.pop(0), y, counter, method)
            if all(a.done for a in active) and not pending:
                break
            stop = min(pending[0].command if pending else t_end, t_end)
            if stop <= t:
                break
            t, y, method = _segment(active, counter, jac, t, stop, y, method, segments)
            if t >= t_end:
                break
        # the settling tail, as a run alone has after its last event (solver.SETTLE_FRACTION
        # of the time): the state handed on has the pressures built up after the seals
        lead = members[0].command
        if t < t_end and any(_reached(a) for a in active):
            tail = min(lead + (t - lead) * (1.0 + SETTLE_FRACTION), t_end)
            if tail > t:
                t, y, method = _segment(active, counter, jac, t, tail, y, method, segments,
                                        events=False)  # fmt: skip
    except BudgetExceeded as exc:
        raise SimulationError(
            f"coupled run of {', '.join(m.name for m in members)}: abandoned at t = "
            f"{counter.t_last:.4g} s after {exc} ({counter.n} right-hand-side evaluations)"
        ) from None
    out = []
    for a in active:
        r = a.run
        r.segments = [
            (max(t0, a.t0) - a.t0, t1 - a.t0, _Slice(sol, a.sl, a.t0))
            for t0, t1, sol in segments
            if t1 > a.t0
        ]
        r.t_final = t - a.t0
        r.y_final = y[a.sl].copy()
        r.horizon = t_end - a.t0
        for nm, tt in a.found.items():
            if nm != "settled":
                r.events.append(Event(nm, tt - a.t0, EVENT_TEXT[nm]))
        closed = a.found.get("closed", a.found.get("opened"))
        r.closing_time = None if closed is None else closed - a.t0
        r.stalled_at = None if "stalled" not in a.found else a.found["stalled"] - a.t0
        r.settled_at = None if "settled" not in a.found else a.found["settled"] - a.t0
        if a.m.closing and r.closing_time is not None and "sealed" in a.found:
            r.seal_time = a.found["sealed"] - a.t0
        r.method = method
        out.append((a.member.name, (r.result(wall0), float(y[a.own]))))
    by_name = dict(out)
    return [by_name[m.name] for m in given]


def _join(
    active: list[_Active], member: Member, y: np.ndarray, counter: RunCounter, method: str
) -> np.ndarray:
    """Add a member to the coupled state at its command: its start state on its bank as
    the members already on it have left it."""
    drawn = next((float(y[a.iVs]) for a in active if a.member.bank == member.bank), None)
    start = member.start
    try:
        if drawn is not None:  # the bank as the members already on it have left it
            probe = Model(member.params, member.scenario)
            if start is None:
                start = State.at_rest(probe, drawn)
            else:
                bank = None if probe.bank is None else bank_state(probe.bank, drawn)
                start = dataclasses.replace(start, delivered=drawn, bank=bank)
        model = Model(member.params, member.scenario, start)
    except ValueError as exc:
        raise SimulationError(f"cannot build the {member.name} model: {exc}") from None
    settings = member.params.solver
    atol = settings.atol_scale * model.scales()
    seal = seal_criterion(model.params) if model.closing else None
    run = Run(model, member.scenario, counter, settings.rtol, atol, method, model.jac, FULL, seal)
    run.events.append(Event("spm_open", model.t_valve_open, "SPM valve fully open"))
    if model.t_signal > 0.0:
        run.events.insert(0, Event("signal", model.t_signal, "SPM valve starts to open"))
    active.append(_Active(member, model, run, len(y)))
    return np.concatenate([y, model.y0, [0.0]])


# events that end a member: its "until", or a stop short of it
_ENDS = {"sealed", "opened", "stalled", "settled"}


def _segment(
    active: list[_Active],
    fun: Callable,
    jac: Callable,
    t: float,
    stop: float,
    y: np.ndarray,
    method: str,
    segments: list,
    events: bool = True,
) -> tuple[float, np.ndarray, str]:
    """Integrate from t to the first live terminal event or ``stop``; record it."""
    evs, owners = [], []
    for a in active:
        if a.done or not events:
            continue
        for nm, ev in a.events.items():
            if nm in a.found:
                continue
            evs.append(_on_slice(ev, a))
            owners.append((a, nm))
    atol = np.concatenate([np.append(a.run.atol, a.run.atol[a.m.iVs]) for a in active])
    rtol = min(a.run.rtol for a in active)
    sol, why = None, ""
    for attempt in dict.fromkeys((method, FALLBACK_METHOD)):
        try:
            sol = solve_ivp(
                fun, (t, stop), y, method=attempt, jac=jac, rtol=rtol, atol=atol,
                events=evs or None, dense_output=True,
            )  # fmt: skip
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            sol, why = None, str(exc)
            continue
        if sol.status != -1:
            method = attempt
            break
        why = sol.message
    if sol is None or sol.status == -1:
        raise SimulationError(f"the coupled run failed near t = {t:.4g} s: {why}")
    for (a, nm), te in zip(owners, sol.t_events or [], strict=True):
        if len(te) and nm not in a.found:
            a.found[nm] = float(te[0])
    for a in active:
        if not a.done and _ENDS & set(a.found):
            a.done = True
    segments.append((t, float(sol.t[-1]), sol.sol))
    return float(sol.t[-1]), sol.y[:, -1].copy(), method


def _reached(a: _Active) -> bool:
    """The member reached its until (sealed, opened) and did not settle short of it."""
    return ("sealed" in a.found or "opened" in a.found) and "settled" not in a.found


def _on_slice(ev: Callable, a: _Active) -> Callable:
    t0, sl = a.t0, a.sl

    def event(t: float, y: np.ndarray) -> float:
        return ev(t - t0, y[sl])

    event.terminal = getattr(ev, "terminal", False) or False  # type: ignore[attr-defined]
    event.direction = getattr(ev, "direction", 0.0)  # type: ignore[attr-defined]
    return event
