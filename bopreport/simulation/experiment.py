"""Experiments: steps of the functions of a stack run one after another, each from the
state the last one left (docs/model.md, "Steps and start states").

The shape is PyBaMM's ``pybamm.Experiment`` (a list of steps, each with its own end
condition; the solver goes on from the last solution's state, as
``BaseSolver.step`` with ``set_initial_conditions_from``, which maps the old
solution onto the new model by variable name). Here the names are the physical ones
of :class:`~bopreport.simulation.state.State`: the close line stays the close line in
an opening, so one step's end state is the next step's start state, the accumulator
bank's included.

A :class:`Stack` is functions on banks: each function's :class:`Parameters` (its
supply as the bank and regulator that feed it) and the bank it draws on. Functions on
one bank share its account: what one step draws, the next step on that bank starts
from (:meth:`State.at_rest <bopreport.simulation.state.State.at_rest>` for a function
no earlier step moved; a function moved before starts from the state its last step
left, on the bank as it is now). A one-function workbook is a stack of one function
on its own supply (:meth:`Stack.single`); today's scenarios are one-step experiments
(:func:`scenario_experiment`), a close-open-close is ``Experiment([Step(f, "close"),
Step(f, "open"), Step(f, "close")])``, and the workbook's sequences
(:mod:`bopreport.studies.sequences`) are experiments on the stack's banks.

A step is the operation :func:`~bopreport.simulation.solver.simulate` runs: it ends
where that run ends (after its ``until`` event, the settling tail or the settled
event; or at the stall or the horizon). Its time on the timeline ends when it reached
its ``until`` (sealed, opened; else where it stopped): the next step ``after`` it is
commanded then, from the state the whole run left (the fluid the settling tail drew is
already out of the bank, which can only slow the next step). Steps do not overlap (a
step commanded before the earlier ones have reached their end is refused,
:class:`StepsOverlap`), and between them nothing changes (no leak; no heat exchange of
the bank's gas, except for the ``thermal`` gas law: its gas temperature, handed on
with the fluid drawn, relaxes toward the wall's temperature at fixed volume over the
wait from the end of the bank's last run to the next command,
``T_wall + (T - T_wall) exp(-wait / tau)``, :meth:`BankCurve.relaxed
<bopreport.hydraulics.gas.BankCurve.relaxed>`; steps that move together on such a bank
are not built).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

from bopreport.errors import SimulationError, SolverFault
from bopreport.hydraulics.gas import GAS_LAWS, BankCurve, bank_curve_from_supply
from bopreport.parameters import Parameters
from bopreport.simulation.model import Model
from bopreport.simulation.network import Member, run_together
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import (
    OPENING,
    SCENARIO_1,
    SCENARIO_2,
    SCENARIOS,
    Operation,
    Scenario,
)
from bopreport.simulation.solver import DEFAULT_HORIZON, simulate
from bopreport.simulation.state import State, bank_state

Until = Literal["sealed", "opened"]
UNTIL: dict[Operation, Until] = {"close": "sealed", "open": "opened"}  # by action
Start = Literal["after", "at", "with"]
# [s]: a step commanded at the previous step's end does not overlap it
TIME_TOLERANCE = 1.0e-9
SUPPLY = "supply"  # the bank of a one-function stack: its own Supply sheet


@dataclass(frozen=True)
class Step:
    """One operation of a function of the stack.

    function : the function's name in the :class:`Stack`
    action : ``"close"`` or ``"open"``
    until : the end condition, ``"sealed"`` for a close and ``"opened"`` for an
        opening (the only ones built; None: the action's)
    drill_pipe : a close shears the function's ``Parameters.drill_pipe`` (scenario 2)
    horizon : longest time of the step [s]; None: the solver's horizon
    name : the step's name, for ``reference`` ("": its position, "1", "2", ...)
    start : ``"after"`` the ``reference`` step reached its end (blank: the step
        before), ``"with"`` it (commanded at its command; the steps that move together
        are one coupled run, :mod:`~bopreport.simulation.network`), or ``"at"`` a time
        from the first command; ``delay`` [s] is added
    """

    function: str
    action: Operation = "close"
    until: Until | None = None
    drill_pipe: bool = False
    horizon: float | None = None
    name: str = ""
    start: Start = "after"
    reference: str = ""
    delay: float = 0.0

    def __post_init__(self) -> None:
        if self.action not in UNTIL:
            raise ValueError(f"step action must be 'close' or 'open', got {self.action!r}")
        if self.until is None:
            object.__setattr__(self, "until", UNTIL[self.action])
        if self.until != UNTIL[self.action]:
            raise ValueError(
                f"a {self.action} step ends when {UNTIL[self.action]!r};"
                f" until={self.until!r} is not built"
            )
        if self.drill_pipe and self.action != "close":
            raise ValueError("only a close step can shear a pipe")
        if self.horizon is not None and not self.horizon > 0.0:
            raise ValueError(f"step horizon must be positive, got {self.horizon!r}")
        if self.start not in ("after", "at", "with"):
            raise ValueError(f"step start must be 'after', 'at' or 'with', got {self.start!r}")
        if self.start == "at" and self.reference:
            raise ValueError("a step that starts 'at' a time follows no step")
        if not self.delay >= 0.0:
            raise ValueError(f"step delay must be >= 0 s, got {self.delay!r}")

    @property
    def scenario(self) -> Scenario:
        """The operation the solver runs for this step (scenario 1, 2 or the opening)."""
        if self.action == "open":
            return SCENARIOS[OPENING]
        return SCENARIOS[SCENARIO_2 if self.drill_pipe else SCENARIO_1]


@dataclass(frozen=True)
class Experiment:
    """Steps of the stack's functions, run one after another with the state handed on."""

    steps: tuple[Step, ...]
    name: str = ""

    def __init__(self, steps: Sequence[Step], name: str = ""):
        object.__setattr__(self, "steps", tuple(steps))
        object.__setattr__(self, "name", name)
        if not self.steps:
            raise ValueError("an experiment needs at least one step")
        seen: list[str] = []
        for i, step in enumerate(self.steps):
            key = step_name(step, i)
            if key in seen:
                raise ValueError(f"two steps are named {key!r}")
            if step.reference and step.reference not in seen:
                raise ValueError(
                    f"step {key!r} follows {step.reference!r}, which is not a step before it"
                )
            seen.append(key)

    @property
    def functions(self) -> tuple[str, ...]:
        """The functions the steps name, in the order first named."""
        return tuple(dict.fromkeys(s.function for s in self.steps))


def step_name(step: Step, index: int) -> str:
    """The step's name, or its position from 1."""
    return step.name or str(index + 1)


def scenario_experiment(
    scenario: str, function: str = "ram", horizon: float | None = None
) -> Experiment:
    """Today's scenario as a one-step experiment (``scenario_1``, ``scenario_2``,
    ``opening``), ``horizon`` [s] its longest time (None: the solver's)."""
    sc = SCENARIOS[scenario]
    step = Step(function, sc.operation, drill_pipe=sc.drill_pipe, horizon=horizon)
    return Experiment([step], name=sc.id)


@dataclass(frozen=True)
class Stack:
    """Functions on banks: each function's Parameters, with its supply as the bank (and
    regulator) that feed it, and the bank it draws on (function name -> bank name).

    Functions on one bank share its account of the fluid drawn, so their Parameters
    must describe the same bank (the same gas, bottles and pressures; the regulator may
    differ): a stack that gives one bank two descriptions is refused.
    """

    functions: Mapping[str, Parameters]
    banks: Mapping[str, str]

    def __post_init__(self) -> None:
        missing = sorted(set(self.functions) - set(self.banks))
        if missing:
            raise ValueError("no bank for function(s) " + ", ".join(missing))
        described: dict[str, tuple] = {}
        for name, params in self.functions.items():
            bank = self.banks[name]
            gas = _bank_description(params)
            if described.setdefault(bank, gas) != gas:
                raise ValueError(f"bank {bank!r} is described two ways by its functions")

    @classmethod
    def single(cls, params: Parameters, function: str = "ram") -> Stack:
        """A one-function workbook: its function on its own supply."""
        return cls({function: params}, {function: SUPPLY})


def _bank_description(params: Parameters) -> tuple:
    """What makes a bank one bank: its mode, gas, bottles and pressures."""
    s = params.supply
    return (
        s.mode,
        s.accumulator_charge_pressure,
        s.accumulator_precharge_pressure,
        s.precharge_temperature,
        s.bottle_volume,
        s.bottle_count,
        s.gas_model,
        s.polytropic_exponent,
        s.gas_time_constant,
    )


@dataclass(frozen=True)
class StackState:
    """The state a stack is left in: each moved function's last state, and the fluid
    each bank has delivered since charge [m^3] (a bank not named: at charge).

    ``gas``: for a bank on the thermal gas law, its gas temperature [K] and when on the
    experiment's timeline the bank was left so [s] (the end of its last run; a start
    state's: the first command, 0); a bank not named: at its charge temperature.
    """

    functions: Mapping[str, State] = field(default_factory=dict)
    drawn: Mapping[str, float] = field(default_factory=dict)
    gas: Mapping[str, tuple[float, float]] = field(default_factory=dict)


class StepFailed(SimulationError):
    """The solver could not run step ``index`` (the SimulationError it raised is the
    cause, and its message this one's)."""

    def __init__(self, index: int, cause: SimulationError):
        self.index = index
        super().__init__(str(cause))


class StepsOverlap(ValueError):
    """A step commanded before the steps before it have reached their end."""

    def __init__(self, index: int, start: float, busy: float):
        self.index, self.start, self.busy = index, start, busy
        super().__init__(
            f"step {index + 1} starts at {start:.3g} s, before the steps above it have "
            f"ended ({busy:.3g} s); steps that overlap in time are not built yet"
        )


@dataclass(frozen=True)
class StepResult:
    """One step as run: its start state (None: the function's model's own rest), its
    result and end state, the bank it drew on and what that bank had delivered before.

    ``command_time`` [s] is when the step was commanded, from the experiment's first
    command; the result's own times count from it.
    """

    index: int
    step: Step
    start: State | None
    result: Result
    command_time: float
    bank: str = SUPPLY
    drawn_before: float = 0.0  # fluid the bank had delivered before the step [m^3]
    # with steps that moved together: the fluid this step alone drew (its own supply
    # flow; the bank's account, end.delivered, holds them all); None: it moved alone
    own_drawn: float | None = None

    @property
    def end(self) -> State:
        assert self.result.end_state is not None  # simulate() always sets it
        return self.result.end_state

    @property
    def duration(self) -> float:
        """Time from the step's command to the end of its run [s]."""
        return float(self.result.t[-1])

    @property
    def reached_at(self) -> float | None:
        """Time from the command to the step's ``until`` [s]: the seal time of a close,
        the time to fully open of an opening; None: not reached."""
        r = self.result
        if self.step.until == "sealed":
            return r.seal_time
        return r.closing_time if r.termination == "opened" else None

    @property
    def reached(self) -> bool:
        """The step reached its ``until`` (sealed, or opened)."""
        return self.reached_at is not None

    @property
    def end_time(self) -> float:
        """When the step reached its end on the experiment's timeline [s]: its ``until``,
        or where its run stopped."""
        at = self.reached_at
        return self.command_time + (self.duration if at is None else at)

    @property
    def fluid_drawn(self) -> float:
        """Fluid the step drew from its bank [m^3] (moving alone: what the bank delivered
        during the step)."""
        if self.own_drawn is not None:
            return self.own_drawn
        return self.end.delivered - self.drawn_before


@dataclass(frozen=True)
class ExperimentResult:
    """The steps of an experiment as run, and the state the stack is left in."""

    experiment: Experiment
    start: StackState
    steps: tuple[StepResult, ...]
    end_state: StackState

    @property
    def end(self) -> State:
        """The last step's end state."""
        return self.steps[-1].end

    @property
    def duration(self) -> float:
        """From the first command to the last step's end on the timeline [s]."""
        return max(s.end_time for s in self.steps)

    @property
    def fluid_drawn(self) -> float:
        """Fluid the banks delivered over the experiment [m^3]."""
        return sum(s.fluid_drawn for s in self.steps)

    @property
    def first_unmet(self) -> int | None:
        """Index of the first step that did not reach its ``until``; None: all did."""
        return next((s.index for s in self.steps if not s.reached), None)


def run_experiment(
    stack: Stack | Parameters,
    experiment: Experiment,
    start: StackState | State | None = None,
) -> ExperimentResult:
    """Run the steps one after another, each from the state the previous ones left.

    ``stack`` may be one function's Parameters (:meth:`Stack.single`, named after the
    steps' function). ``start`` is the stack's state before the first step (None: every
    function at rest, every bank at charge; a :class:`State` is the one function's).
    Every step runs, also after one that did not reach its ``until``: the commands are
    the operator's, and :attr:`ExperimentResult.first_unmet` says which step fell
    short. Raises :class:`StepsOverlap` before a step that would overlap the earlier
    ones, and :class:`StepFailed` (a SimulationError naming the step's index) where
    :func:`simulate` raises.
    """
    if isinstance(stack, Parameters):
        names = experiment.functions
        if len(names) > 1:
            raise ValueError(
                "the steps name several functions (" + ", ".join(sorted(names)) + "); a"
                " Parameters holds one function: give a Stack"
            )
        stack = Stack.single(stack, names[0])
    if isinstance(start, State):
        (only,) = stack.functions
        start = StackState({only: start}, {stack.banks[only]: start.delivered})
    first = start if start is not None else StackState()
    last = dict(first.functions)
    drawn = dict(first.drawn)
    gas = dict(first.gas)
    ends: dict[str, float] = {}
    commands: dict[str, float] = {}
    out: list[StepResult] = []
    steps = experiment.steps
    i = 0
    while i < len(steps):
        group = [i]  # this step and the steps "with" it (or with one of them)
        names = {step_name(steps[i], i)}
        while i + len(group) < len(steps):
            j = i + len(group)
            ref = steps[j].reference or step_name(steps[j - 1], j - 1)
            if steps[j].start != "with" or ref not in names:
                break
            group.append(j)
            names.add(step_name(steps[j], j))
        if steps[i].start == "with":
            raise ValueError(
                f"step {step_name(steps[i], i)!r} moves with a step that has already ended"
            )
        lead = _command_time(steps[i], i, ends, steps)
        commands[step_name(steps[i], i)] = lead
        for j in group[1:]:
            ref = steps[j].reference or step_name(steps[j - 1], j - 1)
            commands[step_name(steps[j], j)] = commands[ref] + steps[j].delay
        done = _run_group(stack, steps, group, commands, last, drawn, gas)
        for r in done:
            out.append(r)
            last[r.step.function] = r.end
            drawn[r.bank] = r.end.delivered
            ends[step_name(r.step, r.index)] = r.end_time
            if r.end.bank is not None and _thermal_bank(stack.functions[r.step.function]):
                # the gas as the run left it, at the end of the run (its settling tail)
                gas[r.bank] = (r.end.bank.gas_temperature, r.command_time + r.duration)
        i += len(group)
    return ExperimentResult(experiment, first, tuple(out), StackState(last, drawn, gas))


def _thermal_bank(params: Parameters) -> BankCurve | None:
    """The bank curve of a function fed from a bank on the thermal gas law, else None."""
    sup = params.supply
    if sup.mode != "accumulator" or not GAS_LAWS[sup.gas_model].heat_exchange:
        return None
    return bank_curve_from_supply(sup, params.fluid.temperature)


def _gas_at(
    params: Parameters, bank: str, command: float, gas: Mapping[str, tuple[float, float]]
) -> float | None:
    """The thermal bank's gas temperature at a step's command [K]: as its last run left
    it, relaxed at fixed volume over the wait since (none when the run's settling tail
    outlasts the command); the charge temperature for a bank no step drew on. None for
    the other gas laws (their temperature follows from the fluid drawn)."""
    curve = _thermal_bank(params)
    if curve is None:
        return None
    if bank not in gas:
        return curve.T_wall
    T, left_at = gas[bank]
    return curve.relaxed(T, max(command - left_at, 0.0))


def _run_group(
    stack: Stack,
    steps: Sequence[Step],
    group: list[int],
    commands: dict[str, float],
    last: dict[str, State],
    drawn: dict[str, float],
    gas: Mapping[str, tuple[float, float]],
) -> list[StepResult]:
    """A step alone (its function's own simulate), or the steps that move together as
    one coupled run on their banks (:func:`~bopreport.simulation.network.run_together`)."""
    if len(group) == 1:
        (i,) = group
        step = steps[i]
        params, bank = stack.functions[step.function], stack.banks[step.function]
        before = drawn.get(bank, 0.0)
        T_gas = _gas_at(params, bank, commands[step_name(step, i)], gas)
        state = _start_state(params, step, last.get(step.function), before, T_gas)
        try:
            result = simulate(params, step.scenario, t_end=step.horizon, start=state)
        except SolverFault:
            raise  # a fault of the integrator's code path, not of a step: as it is
        except SimulationError as exc:
            raise StepFailed(i, exc) from exc
        return [StepResult(i, step, state, result, commands[step_name(step, i)], bank, before)]
    functions = [steps[i].function for i in group]
    if len(set(functions)) < len(functions):
        raise ValueError("a function cannot move twice at once: " + ", ".join(functions))
    for i in group:
        if _thermal_bank(stack.functions[steps[i].function]) is not None:
            raise ValueError(
                f"step {step_name(steps[i], i)!r} moves with other steps on a bank with the"
                " thermal gas law; steps that move together on it are not built yet"
            )
    members, starts = [], []
    for i in group:
        step = steps[i]
        params, bank = stack.functions[step.function], stack.banks[step.function]
        state = _start_state(params, step, last.get(step.function), drawn.get(bank, 0.0))
        starts.append(state)
        members.append(
            Member(step_name(step, i), params, step.scenario, state, bank,
                   commands[step_name(step, i)])
        )  # fmt: skip
    lead = members[0].command
    horizons = [
        (steps[i].horizon or stack.functions[steps[i].function].solver.time_horizon or 0.0)
        + commands[step_name(steps[i], i)]
        - lead
        for i in group
    ]
    horizon = max(horizons) if all(h > 0.0 for h in horizons) else DEFAULT_HORIZON
    try:
        ran = run_together(members, horizon)
    except SolverFault:
        raise
    except SimulationError as exc:
        raise StepFailed(group[0], exc) from exc
    out = []
    for i, state, member, (result, own) in zip(group, starts, members, ran, strict=True):
        before = float(result.series["V_delivered"][0])
        out.append(StepResult(i, steps[i], state, result, member.command, member.bank, before, own))
    return out


def _command_time(step: Step, i: int, ends: dict[str, float], steps: Sequence[Step]) -> float:
    """When the step is commanded [s]; StepsOverlap when that is before the steps
    before it have reached their end."""
    if step.start == "at":
        command = step.delay
    else:
        ref = step.reference or (step_name(steps[i - 1], i - 1) if i else "")
        command = (ends[ref] if ref else 0.0) + step.delay
    busy = max(ends.values(), default=0.0)
    if command < busy - TIME_TOLERANCE:
        raise StepsOverlap(i, command, busy)
    return command


def _start_state(
    params: Parameters, step: Step, previous: State | None, drawn: float,
    gas_temperature: float | None = None,
) -> State | None:  # fmt: skip
    """The step's start: the state the function's last step left on its bank as it is
    now, or rest on that bank (None: the model's own rest, on a bank at charge).
    ``gas_temperature`` [K]: the thermal gas law's, as the bank is now (None: the other
    laws, whose temperature follows from ``drawn``)."""
    T = gas_temperature
    if previous is None:
        if drawn == 0.0 and (T is None or _charge_temperature(params) == T):
            return None
        return State.at_rest(Model(params, step.scenario.id), drawn, T)
    same_gas = T is None or (previous.bank is not None and previous.bank.gas_temperature == T)
    if previous.delivered == drawn and same_gas:  # the bank as the function's last step left it
        return previous
    model = Model(params, step.scenario.id)
    bank = None if model.bank is None else bank_state(model.bank, drawn, T)
    return dataclasses.replace(previous, delivered=drawn, bank=bank)


def _charge_temperature(params: Parameters) -> float:
    """The gas temperature of a thermal bank at charge [K] (its wall's)."""
    curve = _thermal_bank(params)
    assert curve is not None
    return curve.T_wall
