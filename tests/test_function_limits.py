"""Each ram and annular of a stack against the response-time limits for its kind.

Expected values: the shipped limit rows themselves (compliance/data/limits.csv: API Std
53 4th ed., 45 s for a subsea ram, and no subsea annular row; the example stack is
subsea and its limit set is the one 30 CFR 250.198 incorporates) and the times put in
the rows here; a check passes when the compared time is at or below the limit
(compliance.checks.check_time).
"""

from __future__ import annotations

import dataclasses

import pytest

from bopreport.compliance.limits import applicable_limits, limits_in_set, shipped_limits
from bopreport.compliance.regulatory import kind_limits
from bopreport.outcome.stack import FunctionRow
from bopreport.workbook.validate import load_parameters

EXAMPLE = "input_sheets/subsea_stack_15k.xlsx"


@pytest.fixture(scope="module")
def params():
    return load_parameters(EXAMPLE).parameters


def _row(kind: str, **times) -> FunctionRow:
    base = dict(closing_time_s=None, seal_time_s=None, opening_time_s=None, scenario="")
    base.update(times)
    return FunctionRow(
        id=f"a {kind}",
        kind=kind,
        count=1,
        bank="",
        supply="",
        simulated=False,
        close_volume_m3=None,
        seal_volume_m3=None,
        open_volume_m3=None,
        volumes_basis="",
        regulator_setting_to_seal_pa=None,
        regulator_setting_basis="",
        masp_pa=0.0,
        masp_basis="",
        times_basis="simulated in the stack's sequences",
        **base,
    )


def _limits(params, kind: str) -> list:
    p = params.project
    pool = limits_in_set(shipped_limits(), p.limit_set)
    return [
        lim
        for lim in applicable_limits(pool, p.stack_type, kind, p.bore_size)
        if lim.quantity == "response_time"
    ]


def test_a_stepped_function_is_checked_against_its_kinds_limit(params):
    kind = "ram"
    (limit,) = [lim.limit for lim in _limits(params, kind)]
    assert limit == 45.0  # API Std 53 4th ed., a subsea ram
    inside = _row(kind, closing_time_s=limit - 2.0, seal_time_s=limit - 1.0)
    outside = _row(kind, closing_time_s=limit - 2.0, seal_time_s=limit + 1.0)
    (ok,) = kind_limits((inside,), params)[0].checks
    (late,) = kind_limits((outside,), params)[0].checks
    assert ok.passed is True and ok.value_s == limit - 1.0 and ok.limit_s == limit
    # the seal time, not the closing time, is the response time compared
    assert late.passed is False and late.value_s == limit + 1.0
    assert "exceeds" in late.message


def test_a_kind_no_limit_names_is_said_not_checked(params):
    """No subsea annular row ships (limits.csv: no public source gives a number)."""
    assert _limits(params, "annular") == []
    (check,) = kind_limits((_row("annular", closing_time_s=20.0, seal_time_s=21.0),), params)[
        0
    ].checks
    assert check.passed is None and check.limit_s is None
    assert "no limit row applies to a subsea annular" in check.message


def test_a_given_closing_time_is_not_read_as_a_response_time(params):
    given = dataclasses.replace(
        _row("ram", closing_time_s=5.0),
        times_basis="given: Functions closing_time (OEM data or a test record)",
    )
    (check,) = kind_limits((given,), params)[0].checks
    assert check.passed is None and check.value_s is None and "not applied" in check.message


def test_no_time_no_check_and_the_simulated_row_keeps_its_scenarios(params):
    none = _row("ram")
    own = dataclasses.replace(_row("ram", closing_time_s=1.0, seal_time_s=1.0), simulated=True)
    valve = _row("valve", closing_time_s=1.0, seal_time_s=1.0)
    assert [r.checks for r in kind_limits((none, own, valve), params)] == [(), (), ()]


@pytest.mark.slow
def test_a_failing_function_fails_the_stack(params):
    from bopreport import pipeline

    late = _row("ram", closing_time_s=40.0, seal_time_s=46.0)
    (row,) = kind_limits((late,), params)
    verdict, parts = pipeline.function_verdict(("PASS", ("PASS: all checks pass",)), (row,))
    assert verdict == "FAIL" and "function 'a ram'" in "".join(parts)
