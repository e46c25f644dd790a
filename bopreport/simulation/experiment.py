"""Experiments: operations of a function run one after another, each from the state the
last one left (docs/model.md, "Steps and start states").

The shape is PyBaMM's ``pybamm.Experiment`` (a list of steps, each with its own end
condition; the solver goes on from the last solution's state, as
``BaseSolver.step`` with ``set_initial_conditions_from``, which maps the old
solution onto the new model by variable name). Here the names are the physical ones
of :class:`~bopreport.simulation.state.State`: the close line stays the close line in
an opening, so one step's end state is the next step's start state, the accumulator
bank's included.

Today's scenarios are one-step experiments (:func:`scenario_experiment`); a
close-open-close is ``Experiment([Step(f, "close"), Step(f, "open"), Step(f, "close")])``.
A step is the operation :func:`~bopreport.simulation.solver.simulate` runs: it ends
where that run ends (after its ``until`` event, the settling tail or the settled
event; or at the stall or the horizon), and the next step is commanded there. Steps do
not overlap, and between them no time passes (no heat exchange of the bank's gas).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from bopreport.parameters import Parameters
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import (
    OPENING,
    SCENARIO_1,
    SCENARIO_2,
    SCENARIOS,
    Operation,
    Scenario,
)
from bopreport.simulation.solver import simulate
from bopreport.simulation.state import State

Until = Literal["sealed", "opened"]
UNTIL: dict[Operation, Until] = {"close": "sealed", "open": "opened"}  # by action


@dataclass(frozen=True)
class Step:
    """One operation of a function.

    function : the function's name (a :class:`~bopreport.parameters.Parameters` holds
        one function: every step of an experiment names the same one)
    action : ``"close"`` or ``"open"``
    until : the end condition, ``"sealed"`` for a close and ``"opened"`` for an
        opening (the only ones built; None: the action's)
    drill_pipe : a close shears ``Parameters.drill_pipe`` (scenario 2)
    horizon : longest time of the step [s]; None: the solver's horizon
    """

    function: str
    action: Operation = "close"
    until: Until | None = None
    drill_pipe: bool = False
    horizon: float | None = None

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

    @property
    def scenario(self) -> Scenario:
        """The operation the solver runs for this step (scenario 1, 2 or the opening)."""
        if self.action == "open":
            return SCENARIOS[OPENING]
        return SCENARIOS[SCENARIO_2 if self.drill_pipe else SCENARIO_1]


@dataclass(frozen=True)
class Experiment:
    """Steps of one function, run one after another with the state handed on."""

    steps: tuple[Step, ...]
    name: str = ""

    def __init__(self, steps: Sequence[Step], name: str = ""):
        object.__setattr__(self, "steps", tuple(steps))
        object.__setattr__(self, "name", name)
        if not self.steps:
            raise ValueError("an experiment needs at least one step")
        names = {s.function for s in self.steps}
        if len(names) > 1:
            raise ValueError(
                "the steps name several functions (" + ", ".join(sorted(names)) + "); a"
                " Parameters holds one function"
            )


def scenario_experiment(scenario: str, function: str = "ram") -> Experiment:
    """Today's scenario as a one-step experiment (``scenario_1``, ``scenario_2``,
    ``opening``)."""
    sc = SCENARIOS[scenario]
    step = Step(function, sc.operation, drill_pipe=sc.drill_pipe)
    return Experiment([step], name=sc.id)


@dataclass(frozen=True)
class StepResult:
    """One step as run: its start state (None: rest), its result and end state.

    ``command_time`` [s] is when the step was commanded, from the experiment's start
    (the sum of the earlier steps' durations); the result's own times count from it.
    """

    index: int
    step: Step
    start: State | None
    result: Result
    command_time: float

    @property
    def end(self) -> State:
        assert self.result.end_state is not None  # simulate() always sets it
        return self.result.end_state

    @property
    def duration(self) -> float:
        """Time from the step's command to its end [s]."""
        return float(self.result.t[-1])

    @property
    def reached(self) -> bool:
        """The step reached its ``until`` (sealed, or opened)."""
        if self.step.until == "sealed":
            return self.result.seal_time is not None
        return self.result.termination == "opened"

    @property
    def fluid_drawn(self) -> float:
        """Fluid the source delivered during the step [m^3]."""
        return self.end.delivered - (0.0 if self.start is None else self.start.delivered)


@dataclass(frozen=True)
class ExperimentResult:
    """The steps of an experiment as run, and the state it ends in."""

    experiment: Experiment
    start: State | None
    steps: tuple[StepResult, ...]

    @property
    def end(self) -> State:
        return self.steps[-1].end

    @property
    def duration(self) -> float:
        """From the first command to the end of the last step [s]."""
        last = self.steps[-1]
        return last.command_time + last.duration

    @property
    def fluid_drawn(self) -> float:
        """Fluid the source delivered over the experiment [m^3]."""
        return self.end.delivered - (0.0 if self.start is None else self.start.delivered)

    @property
    def first_unmet(self) -> int | None:
        """Index of the first step that did not reach its ``until``; None: all did."""
        return next((s.index for s in self.steps if not s.reached), None)


def run_experiment(
    params: Parameters, experiment: Experiment, start: State | None = None
) -> ExperimentResult:
    """Run the steps one after another, each from the state the previous one left.

    ``start`` is the state before the first step (None: rest). Every step runs, also
    after one that did not reach its ``until``: the commands are the operator's, and
    :attr:`ExperimentResult.first_unmet` says which step fell short. Raises
    :class:`~bopreport.errors.SimulationError` as :func:`simulate` does.
    """
    out: list[StepResult] = []
    state, t0 = start, 0.0
    for i, step in enumerate(experiment.steps):
        result = simulate(params, step.scenario, t_end=step.horizon, start=state)
        done = StepResult(i, step, state, result, t0)
        out.append(done)
        state, t0 = done.end, t0 + done.duration
    return ExperimentResult(experiment, start, tuple(out))
