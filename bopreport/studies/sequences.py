"""The stack's sequences whose steps run one after another on shared banks (docs/model.md,
"Sequences on a shared bank").

A sequence is an experiment on a stack (:mod:`bopreport.simulation.experiment`, the
one runner of steps with start states): each row a step of its function, with the
function's Parameters (its one-function workbook, or the stack workbook's own function
for the ``simulated`` row) and its supply replaced by the stack's: the Banks row,
through the Regulators row the function names (its set point), or the bank directly.
The bank is shared: the fluid the earlier steps drew from it is where the next step's
bank starts. Every sequence starts from its banks at charge.

Built: steps that do not overlap in time (``after`` a step, or ``at`` a time after the
steps before have ended), ram functions, banks at the surface or subsea (accumulator or
regulated; a subsea bank read at depth, :func:`feed`; on any gas law, the thermal one
with the Banks row's time constant: its gas warms back toward the wall between steps),
regulators that hold their set point at any flow and, on an accumulator bank, regulators
with a flow capacity (cv: the outlet droops once the bank less the orifice loss at the
flow falls below the set point, docs/model.md). Everything else is refused with the row
named and the words "not built yet" (a cv on a regulated bank; one regulator with a cv
feeding two functions that move together), never simulated as something it is not.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from bopreport.compliance.accumulator import pressure_after_delivery
from bopreport.compliance.limits import governing_limits, horizon
from bopreport.compliance.sizing import BankReading, bank_reading, bank_usable
from bopreport.errors import SimulationError
from bopreport.hydraulics.gas import GAS_LAWS, BankCurve, bank_from_supply
from bopreport.hydraulics.gas import Bank as GasBank
from bopreport.outcome.stack import (
    BankResult,
    MinimumBank,
    SequenceResult,
    SequenceStepResult,
    bank_trace,
)
from bopreport.parameters import (
    Bank,
    Parameters,
    Regulator,
    SequenceStep,
    StackFunction,
    StackSpec,
    Supply,
)
from bopreport.simulation.experiment import (
    Experiment,
    Stack,
    Step,
    StepFailed,
    StepResult,
    StepsOverlap,
    run_experiment,
)
from bopreport.simulation.findings import Finding, FindingCode
from bopreport.simulation.model import Model
from bopreport.simulation.requirement import ambient_pressures
from bopreport.simulation.state import State, bank_state
from bopreport.text.findings import sentence, step_failure
from bopreport.units import quantity_text

NOT_BUILT = "not built yet"
FunctionLoader = Callable[[StackFunction], Parameters]


class NotBuilt(Exception):
    """A part of a sequence the stack simulation does not build yet (the message says
    which row and what)."""


def _psi(value: float) -> str:
    return quantity_text(value, "psi", "pressure", 5)


def _a(word: str) -> str:
    return f"{'an' if word[:1] in 'aeiou' else 'a'} {word}"


def _row(step: SequenceStep) -> str:
    return f"Sequences row '{step.sequence}' step '{step.step}'"


@dataclass(frozen=True)
class Feed:
    """What feeds a function on the stack: its bank, how its pressures are read (at
    depth for a subsea bank) and, when it names one, its regulator."""

    bank: Bank
    reading: BankReading
    regulator: Regulator | None

    @property
    def set_point(self) -> float:
        """The regulator's set point at the bank, gauge from one atmosphere [Pa]: a
        regulator on a subsea bank is read like its bank, above the sea there; no
        regulator: the bank's charge (the bank feeds the function directly)."""
        charge = self.reading.charge
        if self.regulator is None:
            return charge
        return min(self.regulator.set_point + self.reading.sea, charge)


def feed(stack: StackSpec, supply: str, where: str, site: Parameters | None = None) -> Feed:
    """The bank (and regulator) a Functions row's ``supply`` names; NotBuilt for what the
    simulation does not build yet. ``site`` is the stack workbook's Parameters (its
    water depth, sea water and deck temperature: how a subsea bank is read); without
    it only surface banks are read."""
    banks = {b.name: b for b in stack.banks}
    regulators = {r.name: r for r in stack.regulators}
    regulator = regulators.get(supply)
    bank = banks.get(regulator.bank if regulator is not None else supply)
    if bank is None:  # the workbook rules make this an error; kept for direct callers
        raise NotBuilt(f"{where}: supply '{supply}' names no Banks or Regulators row")
    if regulator is not None and regulator.cv is not None and bank.kind == "regulated":
        raise NotBuilt(
            f"{where}: regulator '{regulator.name}' has a flow capacity (cv "
            f"{regulator.cv:g}) on the regulated bank '{bank.name}', whose source names no "
            f"pressure upstream of the regulator; a cv on a regulated bank is {NOT_BUILT} "
            "(leave cv blank, or feed it from an accumulator bank)"
        )
    if site is None:
        if bank.location != "surface":
            raise ValueError(f"{where}: bank '{bank.name}' is subsea: give the stack's site")
        reading = BankReading(bank.charge, bank.precharge, bank.minimum_operating_pressure,
                              0.0, 0.0, "", (None, None, None), ())  # fmt: skip
    else:
        reading = bank_reading(bank, site)
    return Feed(bank, reading, regulator)


def fed_parameters(params: Parameters, fed: Feed) -> Parameters:
    """The function's Parameters with its supply replaced by the stack's bank and
    regulator. What is the function's own stays (its SPM valve, signal delay, the
    regulator's drop, the vent, its seal criterion); the bank's gas, bottles,
    pressures and temperature are the Banks row's (a subsea bank's at depth: its charge
    and minimum above the sea plus the sea head, its deck precharge at the seabed
    temperature, :func:`~bopreport.compliance.sizing.bank_reading`), the set point and
    the flow capacity (cv; blank: none) the Regulators row's (fed by the bank directly:
    no cv). A function fed from an accumulator bank directly sees the bank's
    pressure (the model's regulator at a set point of the charge: its smoothing, 1 % of
    the set point, takes at most half of that off the bank's pressure near charge)."""
    bank, reading = fed.bank, fed.reading
    sup = params.supply
    common = {
        "regulator_pressure": fed.set_point,
        "minimum_operating_pressure": reading.minimum,
        "polytropic_exponent": None,
        "deck_temperature": None,
        "regulator_cv": None if fed.regulator is None else fed.regulator.cv,
    }
    if bank.kind == "regulated":
        supply = dataclasses.replace(
            sup,
            mode="regulated",
            accumulator_charge_pressure=None,
            accumulator_precharge_pressure=None,
            precharge_temperature=None,
            bottle_volume=None,
            bottle_count=0,
            gas_time_constant=None,
            **common,
        )
    else:
        supply = dataclasses.replace(
            sup,
            mode="accumulator",
            accumulator_charge_pressure=reading.charge,
            accumulator_precharge_pressure=reading.precharge,
            precharge_temperature=bank.temperature,
            bottle_volume=bank.bottle_volume,
            bottle_count=int(bank.bottle_count or 0),
            gas_model=bank.gas_model,
            gas_time_constant=bank.time_constant,  # the thermal law's tau (None: others)
            **common,
        )
    return dataclasses.replace(params, supply=supply)


def bank_pressure(
    supply: Supply, drawn: float, model: Model | None = None, gas_temperature: float | None = None
) -> float:
    """Gauge gas pressure [Pa] of the bank after ``drawn`` [m^3] (a regulated source:
    its pressure). ``gas_temperature`` [K]: the thermal gas law's, a state of the run
    (None: its wall's, the charge temperature); the other laws' follows from ``drawn``."""
    if supply.mode != "accumulator":
        return supply.regulator_pressure
    curve = model.bank if model is not None and model.bank is not None else None
    if curve is None:
        curve = BankCurve(bank_from_supply(supply))
    if curve.thermal:
        T = curve.T_wall if gas_temperature is None else gas_temperature
        return curve.pressure_at(drawn, T)[0]
    if model is not None and model.bank is not None:
        return bank_state(model.bank, drawn).gas_pressure
    return curve.pressure(drawn)[0]


def _gas_temperature(state: State | None) -> float | None:
    """The bank's gas temperature [K] in a step's start or end state (None: a start at
    the model's own rest, the bank at charge; or no bank)."""
    if state is None or state.bank is None:
        return None
    return state.bank.gas_temperature


@dataclass(frozen=True)
class _Planned:
    step: SequenceStep
    function: StackFunction
    params: Parameters  # fed from the stack's supply
    bank: Bank
    reading: BankReading
    regulator: Regulator | None = None


def _plan(
    stack: StackSpec, rows: list[SequenceStep], load: FunctionLoader, site: Parameters | None
) -> list[_Planned]:
    """Each row's function and supply, or NotBuilt naming the first row not built (every
    row is checked before any workbook is read)."""
    functions = {f.function: f for f in stack.functions}
    checked = []
    for row in rows:
        where = _row(row)
        if row.until in ("closed", "time"):
            raise NotBuilt(f"{where}: until = {row.until} is {NOT_BUILT} (sealed, opened are)")
        function = functions.get(row.function)
        if function is None:
            raise NotBuilt(f"{where}: function '{row.function}' names no supply")
        if function.kind != "ram":
            raise NotBuilt(
                f"{where}: function '{row.function}' is {_a(function.kind)}; only rams are "
                f"simulated on the stack, the {function.kind} is {NOT_BUILT}"
            )
        if not function.workbook and not function.simulated:
            raise NotBuilt(
                f"{where}: ram '{row.function}' is described inline on the Functions sheet; "
                f"a ram simulated from inline data is {NOT_BUILT}: give it a one-function "
                "workbook (the workbook column)"
            )
        checked.append((row, function, feed(stack, function.supply, where, site)))
    _in_order(rows)
    _one_flow_per_regulator(rows, [fed for _, _, fed in checked])
    planned = []
    for row, function, fed in checked:
        own = load(function)
        _same_site(row, own, fed)
        params = fed_parameters(own, fed)
        if params.solver.line_segments > 1:
            raise NotBuilt(
                f"{_row(row)}: the workbook of '{row.function}' uses the segmented line model "
                f"(Solver.line_segments > 1); steps on it are {NOT_BUILT}"
            )
        planned.append(_Planned(row, function, params, fed.bank, fed.reading, fed.regulator))
    return planned


# [Pa]: the sea at the BOP by the function's workbook and by the stack's agree to the
# head of 1 mm of sea water (depths entered in ft or m round to far less than that)
SEA_TOLERANCE = 10.0


def _same_site(row: SequenceStep, own: Parameters, fed: Feed) -> None:
    """A function on a subsea bank sits at that bank's depth: its workbook must describe
    a subsea stack with the same sea at the BOP as the stack workbook (its vent, chambers
    and well pressures are at that depth); NotBuilt naming both otherwise."""
    if fed.bank.location != "subsea":
        return
    _, sea = ambient_pressures(own)
    if own.project.stack_type != "subsea" or abs(sea - fed.reading.sea) > SEA_TOLERANCE:
        where = (
            "a surface stack"
            if own.project.stack_type != "subsea"
            else (f"a subsea stack with {_psi(sea)} of sea at the BOP")
        )
        raise NotBuilt(
            f"{_row(row)}: bank '{fed.bank.name}' is subsea, at {_psi(fed.reading.sea)} of "
            f"sea (this workbook's Project.water_depth and Fluid.seawater_density), but the "
            f"workbook of '{row.function}' describes {where}; a function on a subsea bank "
            "is simulated at the bank's depth: give both workbooks the same depth and sea water"
        )


def _one_flow_per_regulator(rows: list[SequenceStep], fed: list[Feed]) -> None:
    """Steps that move together (start = with, grouped as the experiment groups them)
    each draw through their own regulator's cv at their own flow: two of them on one
    Regulators row with a cv would pass their summed flow through it, which the coupled
    run does not model, so that is NotBuilt naming the row."""
    group: dict[str, int] = {}  # step -> index of the first step of its group
    for i, row in enumerate(rows):
        ref = row.reference or (rows[i - 1].step if i else "")
        group[row.step] = group.get(ref, i) if row.start == "with" and i else i
    seen: dict[tuple[int, str], SequenceStep] = {}
    for row, f in zip(rows, fed, strict=True):
        reg = f.regulator
        if reg is None or reg.cv is None:
            continue
        other = seen.setdefault((group[row.step], reg.name), row)
        if other is not row:
            raise NotBuilt(
                f"{_row(row)}: it moves with step '{other.step}' through the same regulator "
                f"'{reg.name}' (Regulators row, cv {reg.cv:g}); one regulator with a cv "
                f"passing the flow of two functions that move together is {NOT_BUILT} (give "
                "each function its own Regulators row, or leave cv blank)"
            )


def _in_order(rows: list[SequenceStep]) -> None:
    """Steps run in sheet order: one that follows a step further down is NotBuilt."""
    names = [r.step for r in rows]
    for i, row in enumerate(rows):
        if row.start == "after" and row.reference not in names[:i]:
            raise NotBuilt(
                f"{_row(row)}: it follows step '{row.reference}', which comes later on the "
                f"sheet; steps run in sheet order, a step after a later one is {NOT_BUILT}"
            )


def _experiment(sequence: str, planned: list[_Planned]) -> tuple[Stack, Experiment]:
    """The sequence as an experiment on a stack: each row a step of its function (fed
    from its bank), bounded by that function's horizon (3 x its strictest limit)."""
    functions = {p.step.function: p.params for p in planned}
    banks = {p.step.function: p.bank.name for p in planned}
    steps = []
    for p in planned:
        _, strictest = governing_limits(p.params)
        steps.append(
            Step(
                p.step.function,
                p.step.action,
                drill_pipe=p.step.action == "close" and p.params.drill_pipe.present,
                horizon=horizon(p.params, strictest),
                name=p.step.step,
                start=p.step.start,
                reference=p.step.reference,
                delay=p.step.delay or 0.0,
            )
        )
    return Stack(functions, banks), Experiment(steps, name=sequence)


def run_sequence(
    stack: StackSpec, sequence: str, load: FunctionLoader, site: Parameters | None = None
) -> SequenceResult:
    """The sequence's steps in sheet order, each from the banks the earlier ones left.

    ``load(function)`` gives a Functions row's own Parameters (from its workbook);
    ``site`` is the stack workbook's (how a subsea bank is read, :func:`feed`). A
    sequence with a part that is not built is returned NOT RUN with the reason, none of
    it simulated. A step that does not reach its end is a FAIL and the later steps still
    run (the commands are the operator's); each run is bounded by its function's
    horizon (3 x its strictest limit) and wall-time budget, so a bank that runs dry ends
    in a stall or at the horizon, never a hang.
    """
    rows = [s for s in stack.sequences if s.sequence == sequence]
    try:
        planned = _plan(stack, rows, load, site)
        return _run(sequence, planned)
    except NotBuilt as exc:  # nothing of it is reported as run
        return SequenceResult(sequence, (), (), None, "NOT RUN", None, str(exc))


def _run(sequence: str, planned: list[_Planned]) -> SequenceResult:
    on_stack, experiment = _experiment(sequence, planned)
    try:
        ran = run_experiment(on_stack, experiment)
    except StepsOverlap as exc:
        raise NotBuilt(f"{_row(planned[exc.index].step)}: {_overlap(exc)}") from None
    except ValueError as exc:  # steps the experiment refuses (a function twice at once)
        raise NotBuilt(f"Sequences row '{sequence}': {exc}") from None
    except StepFailed as exc:
        where = _row(planned[exc.index].step)
        raise SimulationError(f"sequence '{sequence}', {where}: {exc}") from None
    steps = [_step_result(planned[s.index], s, on_stack) for s in ran.steps]
    failed = next((s for s in steps if s.outcome != "PASS"), None)
    total = max(s.end_s for s in steps) if steps else 0.0
    if failed is None:
        message = f"every step reached its end; {total:.2f} s from the first command"
    else:
        message = step_failure(failed)
    gas = {b: T for b, (T, _) in ran.end_state.gas.items()}
    banks = _banks(planned, dict(ran.end_state.drawn), gas)
    outcome = "PASS" if failed is None else "FAIL"
    return SequenceResult(
        sequence,
        tuple(steps),
        banks,
        total,
        outcome,
        None if failed is None else failed.step,
        message,
    )


def _overlap(exc: StepsOverlap) -> str:
    return (
        f"it starts at {exc.start:.3g} s, before the steps above it have "
        f"ended ({exc.busy:.3g} s); steps that overlap in time are {NOT_BUILT}"
    )


def _step_result(p: _Planned, ran: StepResult, on_stack: Stack) -> SequenceStepResult:
    result = ran.result
    params = on_stack.functions[p.step.function]
    model = Model(params, ran.step.scenario.id)
    # the thermal law's gas as the step found it (relaxed over the wait before it) and
    # left it (experiment.StackState.gas); the other laws' from the fluid drawn alone
    p_before = bank_pressure(params.supply, ran.drawn_before, model, _gas_temperature(ran.start))
    p_after = bank_pressure(params.supply, ran.end.delivered, model, _gas_temperature(ran.end))
    start_s, fluid = ran.command_time, ran.fluid_drawn
    closing = result.closing_time
    reached = ran.reached
    finding = _step_finding(p, ran, p_before, p_after)
    # the bank over the run, for the report's figure; a regulated source holds its pressure
    p_bank = result.series.get("p_bank")
    if p_bank is not None:
        trace = bank_trace(result.t, p_bank, start_s)
    else:
        trace = ((start_s, start_s + float(result.t[-1])), (p_before, p_after))
    return SequenceStepResult(
        step=p.step.step,
        function=p.step.function,
        action=p.step.action,
        bank=p.bank.name,
        start_s=start_s,
        closing_time_s=closing,
        seal_time_s=result.seal_time,
        end_s=ran.end_time,
        fluid_drawn_m3=fluid,
        bank_pressure_before_pa=p_before,
        bank_pressure_after_pa=p_after,
        seal_pressure_pa=result.seal_pressure if p.step.action == "close" else None,
        outcome="PASS" if reached else "FAIL",
        message=sentence(finding),  # results.json's words (text.findings)
        finding=finding,
        trace_t_s=trace[0],
        trace_bank_pa=trace[1],
    )


def _step_finding(p: _Planned, ran: StepResult, before: float, after: float) -> Finding:
    """How a step ended, as a typed record (text.findings "step_*" words it): the bank
    before and after it, and for a close that did not seal what it needed."""
    result = ran.result
    values = {"duration": ran.end_time - ran.command_time, "before": before, "after": after}
    parts = (p.bank.name, "" if p.regulator is None else p.regulator.name)
    if ran.reached:
        return Finding("step_reached", where=p.step.action, parts=parts, values=values)
    if p.step.action != "close":
        return Finding("step_not_opened", where=p.step.action, parts=parts, values=values)
    if p.regulator is not None:
        values["set_point"] = p.params.supply.regulator_pressure
        if p.regulator.cv is not None:
            values["cv"] = p.regulator.cv  # US gpm/psi^0.5, as the Regulators row gives it
    if result.seal_pressure is not None:
        values["seal"] = result.seal_pressure
    credit = result.shear_credit
    if result.termination == "not_credited" and credit is not None:
        code: FindingCode = "step_surge"
        values["needed"] = credit.chamber_needed
        values["held"] = credit.chamber_available
    elif result.closed:
        code = "step_no_seal"
    elif result.termination == "stalled":
        code = "step_stalled"
    else:
        code = "step_timeout"
    return Finding(code, where=p.step.action, parts=parts, values=values)


def _banks(
    planned: list[_Planned], drawn: dict[str, float], gas: dict[str, float]
) -> tuple[BankResult, ...]:
    """Each bank at charge and as the sequence left it (``gas``: a thermal bank's gas
    temperature [K] at the end of its last run, not relaxed after it)."""
    out = []
    seen: dict[str, _Planned] = {}
    for p in planned:
        seen.setdefault(p.bank.name, p)
    for name, p in seen.items():
        fluid = drawn.get(name, 0.0)
        out.append(
            BankResult(
                id=name,
                sequence=p.step.sequence,
                initial_pressure_pa=bank_pressure(p.params.supply, 0.0),
                final_pressure_pa=bank_pressure(p.params.supply, fluid, None, gas.get(name)),
                fluid_drawn_m3=fluid,
                usable_m3=bank_usable(p.bank, p.reading),
            )
        )
    return tuple(out)


def run_sequences(
    stack: StackSpec,
    load: FunctionLoader,
    site: Parameters | None = None,
    *,
    minimum_banks: bool = True,
) -> tuple[SequenceResult, ...]:
    """Every sequence of the workbook, each from its banks at charge, with the
    minimum-bank study of each accumulator bank it drew on (:func:`minimum_bottles`)
    unless ``minimum_banks`` is False."""
    out = []
    for name in stack.sequence_names:
        seq = run_sequence(stack, name, load, site)
        if minimum_banks and seq.outcome != "NOT RUN":
            found = tuple(
                minimum_bottles(stack, seq, bank, load, site) for bank in _drawn_banks(stack, seq)
            )
            seq = dataclasses.replace(seq, minimum_banks=found)
        out.append(seq)
    return tuple(out)


# The minimum-bank search: at most this many times the entered count (and this many
# bottles) is tried above a bank that is short; a stack-mounted bank rarely holds more
# than a few dozen bottles
CEILING_FACTOR = 4
CEILING_BOTTLES = 200


def _drawn_banks(stack: StackSpec, seq: SequenceResult) -> list[Bank]:
    """The accumulator banks the sequence's steps drew on, in the order first used."""
    names = dict.fromkeys(s.bank for s in seq.steps)
    banks = {b.name: b for b in stack.banks}
    return [banks[n] for n in names if banks[n].kind == "accumulator" and banks[n].bottle_count]


def _static_guess(
    bank: Bank, entered: SequenceResult, site: Parameters | None, ceiling: int
) -> int:
    """Where the search starts: the fewest bottles for which the bank, by its gas law,
    is still at each close step's seal pressure when that step ends, with the fluid
    the entered run drew (a bank of n bottles that has delivered D is at the pressure
    of one bottle that has delivered D / n). The seal pressure is what the close
    chamber needs; the regulator and the lines need more, so this is an estimate the
    dynamic runs correct, never the answer."""
    reading = bank_reading(bank, site) if site is not None else None
    charge = reading.charge if reading else bank.charge
    precharge = reading.precharge if reading else bank.precharge
    if precharge is None or bank.bottle_volume is None:
        return int(bank.bottle_count or 1)
    needs: list[tuple[float, float]] = []  # (fluid drawn from the bank by then, seal)
    drawn = 0.0
    for step in entered.steps:
        if step.bank != bank.name:
            continue
        drawn += step.fluid_drawn_m3
        if step.seal_pressure_pa is not None:
            needs.append((drawn, step.seal_pressure_pa))

    # the thermal law by its no-heat limit, adiabatic: the gas coldest, the bank lowest
    # at every draw (the conservative limit, as the sizing takes it)
    law = "adiabatic" if GAS_LAWS[bank.gas_model].heat_exchange else bank.gas_model

    def holds(n: int) -> bool:
        gas = GasBank(precharge, charge, bank.bottle_volume * n, bank.temperature, law)
        for d, p_seal in needs:
            p = pressure_after_delivery(gas, d)
            if p is None or p < p_seal:
                return False
        return True

    lo, hi = 0, ceiling  # holds(hi) assumed; bisection on the monotone static test
    if not holds(hi):
        return ceiling
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if holds(mid) else (mid, hi)
    return hi


def minimum_bottles(
    stack: StackSpec,
    entered: SequenceResult,
    bank: Bank,
    load: FunctionLoader,
    site: Parameters | None = None,
) -> MinimumBank:
    """The fewest bottles of ``bank`` for which every step of the sequence still reaches
    its end (seals, opens), the other banks and everything else as entered.

    More bottles of the same precharge and charge hold more gas, so at every fluid drawn
    the bank's pressure is higher (the gas law at a larger volume, whatever the
    exponent) and a step that reached its end with n bottles reaches it with n + 1: the
    outcome is monotone in the count, and a bisection between a failing and a passing
    count finds the threshold. The search starts at a static estimate
    (:func:`_static_guess`) and gallops from it (1, 2, 4 ... bottles) to a failing and a
    passing count, at most ``CEILING_FACTOR`` x the entered count and
    ``CEILING_BOTTLES``; the entered count's run (``entered``) is not run again. Each
    trial is the whole sequence from its banks at charge.
    """
    n0 = int(bank.bottle_count or 0)
    ceiling = min(max(CEILING_FACTOR * n0, n0 + 1), CEILING_BOTTLES)
    seen: dict[int, SequenceResult] = {n0: entered}

    def passes(n: int) -> bool:
        if n not in seen:
            spec = dataclasses.replace(
                stack,
                banks=tuple(
                    dataclasses.replace(b, bottle_count=n) if b.name == bank.name else b
                    for b in stack.banks
                ),
            )
            try:
                seen[n] = run_sequence(spec, entered.id, load, site)
            except SimulationError as exc:  # not shown to seal: counted as failing
                seen[n] = SequenceResult(
                    entered.id, (), (), None, "FAIL", None, f"not simulated: {exc}"
                )
        return seen[n].outcome == "PASS"

    # bracket: bad fails (0: none tried), good passes (None: none up to the ceiling),
    # galloping from the static guess (1, 2, 4 ... bottles away), then bisection
    guess = min(max(_static_guess(bank, entered, site, ceiling), 1), ceiling)
    good: int | None
    if passes(guess):
        good, bad, step = guess, 0, 1
        while good - step >= 1:
            if passes(good - step):
                good, step = good - step, 2 * step
            else:
                bad = good - step
                break
    else:
        good, bad, step = None, guess, 1
        while bad < ceiling:
            trial = min(bad + step, ceiling)
            if passes(trial):
                good = trial
                break
            bad, step = trial, 2 * step
    runs = len(seen) - 1
    basis = (
        f"the sequence run again with bank '{bank.name}' at other bottle counts (same "
        "bottle volume, precharge and charge), the other banks as entered; the outcome "
        "rises with the count (more gas at every draw), so bisection"
    )
    if good is None:
        return MinimumBank(bank.name, n0, None, ceiling, runs, None, None, None, None, basis)
    while good - bad > 1:
        mid = (good + bad) // 2
        if passes(mid):
            good = mid
        else:
            bad = mid
    below = seen.get(good - 1)
    fail = None
    if below is not None and below.first_failed_step is not None:
        fail = next(s for s in below.steps if s.step == below.first_failed_step)
    return MinimumBank(
        bank.name,
        n0,
        good,
        ceiling,
        len(seen) - 1,
        None if fail is None else fail.step,
        None if fail is None else fail.bank_pressure_before_pa,
        None if fail is None else fail.bank_pressure_after_pa,
        None if fail is None else fail.seal_pressure_pa,
        basis,
        "" if fail is None else fail.message,
        None if fail is None else fail.finding,
    )
