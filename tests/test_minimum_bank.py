"""The minimum-bank study of a sequence (bopreport.studies.sequences.minimum_bottles): the
fewest bottles of a bank for which every step still reaches its end.

The search's logic is checked on a stand-in for the sequence whose threshold is known
(every threshold and entered count in a range: the search returns the threshold); the
physics on the thesis rams: the count found passes and one fewer fails when the
sequence is run directly, the same count is found from a bank that is short and from
one with bottles to spare, and it is at least Boyle's bound for the fluid two closes
must draw above the seal pressure (derived here)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from bopreport.constants import PSI
from bopreport.errors import SimulationError
from bopreport.outcome.stack import SequenceResult
from bopreport.parameters import Bank, StackSpec
from bopreport.studies import sequences as S
from bopreport.workbook.validate import load_parameters
from tests.test_stack_sequence import GAL, PRECHARGE, SET_POINT, SWEPT_CLOSE, boyle, stack_folder

BANK = Bank("b", charge=2e7, bottle_count=10, bottle_volume=0.04, precharge=7e6)


def _fake(threshold: int, raising: frozenset[int] = frozenset()):
    calls: list[int] = []

    def run(spec: StackSpec, sequence: str, load, site=None) -> SequenceResult:
        (bank,) = spec.banks
        n = int(bank.bottle_count)
        calls.append(n)
        if n in raising:
            raise SimulationError("budget spent")
        outcome = "PASS" if n >= threshold else "FAIL"
        return SequenceResult(sequence, (), (), 1.0, outcome, None, "")

    return run, calls


def _search(monkeypatch, spec: StackSpec, bank: Bank, threshold: int):
    """The search on a stand-in with this threshold: its result and the counts it ran
    (the entered count's run is given, not counted)."""
    run, calls = _fake(threshold)
    monkeypatch.setattr(S, "run_sequence", run)
    first = run(spec, "s", None)
    calls.clear()
    return S.minimum_bottles(spec, first, bank, lambda f: None), calls


@pytest.mark.parametrize("entered", [1, 2, 7, 10, 31])
def test_the_search_returns_the_threshold(monkeypatch, entered):
    bank = dataclasses.replace(BANK, bottle_count=entered)
    spec = StackSpec(banks=(bank,))
    ceiling = min(max(S.CEILING_FACTOR * entered, entered + 1), S.CEILING_BOTTLES)
    for threshold in range(1, ceiling + 3):
        found, calls = _search(monkeypatch, spec, bank, threshold)
        assert found.entered == entered and found.ceiling == ceiling
        if threshold <= ceiling:
            assert found.minimum == threshold, (entered, threshold)
        else:
            assert found.minimum is None, (entered, threshold)
        assert entered not in calls  # the entered run is not run again
        assert len(calls) == len(set(calls)) == found.runs  # no count run twice
        # galloping then bisection: about 2 log2(distance) runs at most
        assert found.runs <= 2 * math.ceil(math.log2(ceiling + 1)) + 2


def test_a_trial_the_solver_cannot_finish_counts_as_failing(monkeypatch):
    # 6 bottles raise (a spent budget): not shown to seal, so the minimum is 7, not 6
    run, _ = _fake(5, raising=frozenset({5, 6}))
    monkeypatch.setattr(S, "run_sequence", run)
    spec = StackSpec(banks=(BANK,))
    found = S.minimum_bottles(spec, run(spec, "s", None), BANK, lambda f: None)
    assert found.minimum == 7


@pytest.fixture(scope="module")
def studied(tmp_path_factory):
    """The test stack's EDS (two thesis rams closing, then the first opening) with 12
    bottles, which seals every step, and with 3, which does not."""
    out = {}
    for n in (12, 3):
        folder = tmp_path_factory.mktemp(f"b{n}")
        path = stack_folder(folder, n)
        params = load_parameters(path).parameters

        def load(f, folder=folder):
            return load_parameters(folder / f.workbook).parameters

        seq = S.run_sequence(params.stack, "eds", load, params)
        (found,) = (S.minimum_bottles(params.stack, seq, params.stack.banks[0], load, params),)
        out[n] = (params, load, seq, found)
    return out


def test_the_count_found_passes_and_one_fewer_fails(studied):
    params, load, _, found = studied[12]
    m = found.minimum
    assert m is not None and 1 < m < 12

    def outcome(n: int) -> str:
        (bank,) = params.stack.banks
        spec = dataclasses.replace(params.stack, banks=(dataclasses.replace(bank, bottle_count=n),))
        return S.run_sequence(spec, "eds", load, params).outcome

    assert outcome(m) == "PASS" and outcome(m - 1) == "FAIL"
    # the step that fails with one bottle fewer is named, with its pressures
    assert found.failing_step is not None and found.failing_needed_pa is not None


def test_the_same_count_from_a_short_bank_and_from_a_full_one(studied):
    assert studied[3][2].outcome == "FAIL"
    assert studied[3][3].minimum == studied[12][3].minimum


def test_the_count_is_at_least_boyles_bound(studied):
    """By the end of the second close's seal the bank has delivered at least both close
    chambers' swept volumes, and the close chamber is at the seal pressure, which the
    bank can only hold if its own (Boyle) pressure is at least that (the regulator only
    reduces it)."""
    _, _, seq, found = studied[12]
    p_seal = seq.steps[1].seal_pressure_pa
    assert p_seal > PRECHARGE
    bound = next(n for n in range(1, 100) if boyle(n, 2 * SWEPT_CLOSE) >= p_seal)
    assert found.minimum >= bound
    assert 10 * GAL * bound > 2 * SWEPT_CLOSE  # the bound is a real one (gas > draw)


def test_results_json_and_the_sentence(studied):
    from bopreport.report.stack import minimum_bank_line

    _, _, seq, found = studied[12]
    seq = dataclasses.replace(seq, minimum_banks=(found,))
    (d,) = seq.to_dict()["minimum_banks"]
    assert d["minimum_bottle_count"] == found.minimum and d["bottle_count_entered"] == 12
    from bopreport.report.format import UnitPrefs, prefs, user_units
    from bopreport.text.findings import sentence

    with user_units(UnitPrefs(pressure="psi")):
        line = minimum_bank_line(found)
        said = sentence(found.failing_finding, prefs())
    assert f"{found.minimum} bottles for every step" in line
    assert f"{12 - found.minimum} to spare" in line
    assert f"with {found.minimum - 1}, step {found.failing_step}: " in line
    # the failing step's outcome, in the report's unit (results.json keeps its words)
    assert found.failing_message == sentence(found.failing_finding)
    assert said.startswith("closed but did not seal") and said in line
    assert f"{SET_POINT / PSI:.0f} psi" in said  # the Regulators row's set point


@pytest.mark.parametrize("entered", [7, 31])
def test_the_search_from_a_guess_above_returns_the_threshold(monkeypatch, entered):
    """The same stand-in, the search started from the ceiling (a static guess with
    bottles to spare): it gallops down (1, 2, 4 ... bottles) to a failing count, then
    bisects; the threshold, in about 2 log2(distance) runs."""
    bank = dataclasses.replace(BANK, bottle_count=entered)
    spec = StackSpec(banks=(bank,))
    ceiling = min(max(S.CEILING_FACTOR * entered, entered + 1), S.CEILING_BOTTLES)
    monkeypatch.setattr(S, "_static_guess", lambda bank, entered, site, ceiling: ceiling)
    for threshold in range(1, ceiling + 1):
        found, calls = _search(monkeypatch, spec, bank, threshold)
        assert found.minimum == threshold, (entered, threshold)
        assert len(calls) == len(set(calls)) == found.runs
        assert found.runs <= 2 * math.ceil(math.log2(ceiling + 1)) + 2


def _step(name: str, bank: str, drawn: float, seal: float | None):
    from bopreport.outcome.stack import SequenceStepResult

    action = "open" if seal is None else "close"
    return SequenceStepResult(
        name, "ram", action, bank, 0.0, None, None, 0.0, drawn, 0.0, 0.0, seal, "PASS", ""
    )


def test_the_static_guess_is_boyles_fewest_bottles():
    """Isothermal nitrogen (Boyle): n bottles of gas volume Vb precharged to P0 and
    charged to P1 (absolute) hold V1 = n Vb P0 / P1 of gas at charge, and after
    delivering D are at P1 V1 / (V1 + D). The guess is the fewest n for which that is at
    least each close step's seal pressure with the fluid the bank delivered by the end
    of that step (the opening's draw counts; a step on another bank does not):
    n >= Ps D P1 / ((P1 - Ps) P0 Vb), the strictest over the closes."""
    p_atm = 101325.0
    bank = Bank("b", charge=2e7, bottle_count=10, bottle_volume=0.04, precharge=7e6,
                gas_model="isothermal")  # fmt: skip
    steps = (
        _step("1", "b", 0.02, 1.2e7),
        _step("2", "other", 1.0, 1.9e7),  # another bank: not this one's
        _step("3", "b", 0.03, None),  # an opening: draws, needs no seal
        _step("4", "b", 0.05, 1.0e7),  # by its end the bank delivered 0.10
    )
    entered = SequenceResult("s", steps, (), 1.0, "PASS", None, "")
    P0, P1 = 7e6 + p_atm, 2e7 + p_atm

    def fewest(D: float, seal: float) -> int:
        Ps = seal + p_atm
        return math.ceil(Ps * D * P1 / ((P1 - Ps) * P0 * 0.04))

    expected = max(fewest(0.02, 1.2e7), fewest(0.10, 1.0e7))
    assert expected == fewest(0.10, 1.0e7) > fewest(0.02, 1.2e7)  # the last close decides
    assert S._static_guess(bank, entered, None, 200) == expected
    # the ceiling when even it does not hold
    assert S._static_guess(bank, entered, None, expected - 1) == expected - 1
