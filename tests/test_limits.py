"""Limits as data (bopreport.compliance.limits): the shipped rows, applicability, user rows.

Expected limits come from issue 13's list of public facts (docs/standards.md: API Std 53
4th ed. surface values from a public compilation, 16D values from two checklists, the
subsea ram value from a 2018 book, NORSOK D-001 from the thesis section 2.3); the merge
rule from its docstring.
"""

from __future__ import annotations

import math

import pytest

from bopreport.compliance import limits
from bopreport.compliance.limits import (
    LimitDataError,
    applicable_limits,
    governing_limits,
    limit_problems,
    limits_in_set,
    merge_limits,
    parse_limits_csv,
    set_reason,
    shipped_limits,
    strictest_limit,
)
from bopreport.constants import INCH
from bopreport.parameters import Limit
from bopreport.workbook.validate import load_parameters
from tests.conftest import ROOT, THESIS

BORE_13_58 = 13.625 * INCH
BORE_18_34 = 18.75 * INCH
BORE_21_14 = 21.25 * INCH


ED53_4 = "4th ed., Nov 2012, with Addendum 1, Jul 2016"
ED53_5 = "5th ed., Dec 2018"
ED16D_2 = "2nd ed., Jul 2004 (reaffirmed 2013)"
ED16D_3 = "3rd ed., Nov 2018"
NORSOK = "Rev. 3, Dec 2012"


def limits_by_edition(
    stack: str, preventer: str, bore: float, limit_set: str = "all"
) -> dict[tuple[str, str], float]:
    rows = applicable_limits(limits_in_set(shipped_limits(), limit_set), stack, preventer, bore)
    found: dict[tuple[str, str], float] = {}
    for row in rows:
        key = (row.standard, row.edition)
        assert key not in found, f"two {key} rows apply to {stack} {preventer}"
        found[key] = row.limit
    return found


# ----------------------------------------------------------------- the shipped data
# Expected values: issue 13's list of facts from public sources (docs/standards.md).


def test_shipped_rows_are_complete_and_marked():
    rows = shipped_limits()
    assert {r.standard for r in rows} == {"API Spec 16D", "API Std 53", "NORSOK D-001"}
    for r in rows:
        assert r.edition and r.clause and r.source and r.note
        assert not limit_problems(r)
        assert r.wording in limits.WORDINGS and r.evidence in limits.EVIDENCE
        # No number was read in a standard's own text: none is primary.
        assert r.evidence != "primary" and r.secondary_source
        assert r.quantity == "response_time"
        # the tool is never its own source (issue 13)
        assert "bopreport" not in r.source.lower()


def test_shipped_editions_per_set():
    editions = {
        s: {(r.standard, r.edition) for r in limits_in_set(shipped_limits(), s)}
        for s in ("us_ocs", "api_latest", "norsok")
    }
    # 30 CFR 250.198 incorporates Std 53 4th ed. + Add. 1 and Spec 16D 2nd ed.
    assert editions["us_ocs"] == {("API Std 53", ED53_4), ("API Spec 16D", ED16D_2)}
    assert editions["api_latest"] == {("API Std 53", ED53_5), ("API Spec 16D", ED16D_3)}
    assert editions["norsok"] == {("NORSOK D-001", NORSOK)}
    assert set(limits_in_set(shipped_limits(), "all")) == set(shipped_limits())


def test_wording_follows_the_sources():
    for r in shipped_limits():
        if r.standard == "API Std 53" and r.edition == ED53_4 and r.stack_type == "surface":
            assert r.wording == "shall"  # the compilation's quote of the 4th edition
        if r.standard == "API Spec 16D" and r.edition == ED16D_2:
            assert r.wording == "should"  # the checklists' wording
        if r.edition in (ED53_5, ED16D_3):
            # no public text of the 5th / 3rd edition found: the earlier edition's number,
            # assumed unchanged, is marked alike (docs/standards.md, evidence "none")
            assert r.evidence == "none"


def test_surface_ram_30_s():
    assert limits_by_edition("surface", "ram", BORE_13_58, "us_ocs") == {
        ("API Std 53", ED53_4): 30.0,
        ("API Spec 16D", ED16D_2): 30.0,
    }
    assert limits_by_edition("surface", "ram", BORE_13_58, "norsok") == {
        ("NORSOK D-001", NORSOK): 30.0
    }


def test_subsea_ram_45_s_and_norsok_30_s():
    # us_ocs: 45 s (a 2018 book attributing it to API RP 53); no 16D subsea row has a source.
    assert limits_by_edition("subsea", "ram", BORE_18_34, "us_ocs") == {
        ("API Std 53", ED53_4): 45.0
    }
    # NORSOK's ram value is stored for any stack type (the thesis does not say which), so
    # under "all" it is the strictest.
    strictest = strictest_limit(limits_in_set(shipped_limits(), "all"), "subsea", "ram", BORE_18_34)
    assert strictest is not None and strictest.limit == 30.0
    assert strictest.standard == "NORSOK D-001"


def test_surface_annular_bore_bands():
    small = limits_by_edition("surface", "annular", BORE_13_58, "us_ocs")
    large = limits_by_edition("surface", "annular", BORE_18_34, "us_ocs")
    assert set(small.values()) == {30.0}
    # 18-3/4 in is "and larger": the 45 s band starts there (bore_min inclusive).
    assert set(large.values()) == {45.0} and len(large) == 2


def test_bore_bound_survives_another_unit_path():
    # 18-3/4 in typed as 476.25 mm differs from 18.75 * 0.0254 in the last bits.
    key = ("API Std 53", ED53_4)
    as_mm = 476.25 * 1e-3
    assert limits_by_edition("surface", "annular", as_mm)[key] == 45.0
    just_below = BORE_18_34 - 1e-4  # 0.1 mm smaller is a smaller bore
    assert limits_by_edition("surface", "annular", just_below)[key] == 30.0


def test_norsok_annular_only_from_20_in():
    key = ("NORSOK D-001", NORSOK)
    assert limits_by_edition("surface", "annular", BORE_21_14)[key] == 45.0
    # the unsourced "below 20 in, 30 s" row was removed (issue 13)
    assert key not in limits_by_edition("subsea", "annular", BORE_18_34)


def test_no_subsea_annular_row_without_a_source():
    # Subsea annular 60 s: no citable public source found (issue 13), so none ships and a
    # subsea annular under us_ocs has no limit (its verdict says so and fails).
    assert limits_by_edition("subsea", "annular", BORE_18_34, "us_ocs") == {}


def test_limit_set_choice_is_checked():
    with pytest.raises(ValueError, match="limit_set"):
        limits_in_set(shipped_limits(), "gom")
    assert "30 CFR 250.198" in set_reason("us_ocs", chosen=True)
    assert "default" in set_reason("all", chosen=False)


def test_unknown_case_is_refused():
    with pytest.raises(ValueError, match="stack_type"):
        applicable_limits(shipped_limits(), "land", "ram", BORE_13_58)
    with pytest.raises(ValueError, match="preventer"):
        applicable_limits(shipped_limits(), "surface", "any", BORE_13_58)
    with pytest.raises(ValueError, match="bore_size"):
        applicable_limits(shipped_limits(), "surface", "ram", 0.0)


def test_parse_reports_the_bad_line():
    header = ",".join(limits._CSV_COLUMNS)
    good = "X,1st,c1,surface,ram,,,response_time,30,shall,secondary,us_ocs,src,"
    bad = "X,1st,c1,surface,ram,20,10,response_time,30,shall,secondary,us_ocs,src,"
    rows = parse_limits_csv(f"{header}\n{good}\n", origin="t.csv")
    assert rows[0].bore_min == 0.0 and math.isinf(rows[0].bore_max)
    with pytest.raises(LimitDataError, match=r"t\.csv line 3: bore_max"):
        parse_limits_csv(f"{header}\n{good}\n{bad}\n", origin="t.csv")


def test_limit_problems_lists_every_fault():
    row = Limit("", "e", "c", "land", "gate", 0.2, 0.1, "speed", -1.0)
    problems = " | ".join(limit_problems(row))
    for word in ("standard", "stack_type", "preventer", "quantity", "limit", "bore_max"):
        assert word in problems


# ----------------------------------------------------------------- user rows


def user_row(**changes) -> Limit:
    base = {
        "standard": "API Spec 16D",
        "edition": ED16D_3,
        "clause": "user clause",
        "stack_type": "surface",
        "preventer": "ram",
        "bore_min": 0.0,
        "bore_max": math.inf,
        "quantity": "response_time",
        "limit": 25.0,
    }
    base.update(changes)
    return Limit(**base)


def test_user_row_replaces_shipped_row_of_same_key():
    # case and spaces do not matter
    merged = merge_limits([user_row(standard="api  spec 16d", edition="3rd ED., nov 2018")])
    found = applicable_limits(merged, "surface", "ram", BORE_13_58)
    third = [r for r in found if r.edition.lower().startswith("3rd")]
    assert [r.limit for r in third] == [25.0]
    assert len(merged) == len(shipped_limits())  # one replaced, one added
    # The shipped set itself is untouched: API 16D 3rd ed. still says 30 s there.
    assert limits_by_edition("surface", "ram", BORE_13_58)[("API Spec 16D", ED16D_3)] == 30.0


def test_user_row_with_new_key_is_added():
    extra = user_row(standard="Operator spec", edition="rev 2", limit=20.0)
    merged = merge_limits([extra])
    assert len(merged) == len(shipped_limits()) + 1
    assert strictest_limit(merged, "surface", "ram", BORE_13_58) == extra


def test_user_row_replaces_every_bore_band_of_its_key():
    # The documented rule: the key has no bore range, so both shipped bands go.
    big_only = user_row(preventer="annular", bore_min=BORE_18_34, limit=40.0)
    merged = merge_limits([big_only])
    small = [r.limit for r in applicable_limits(merged, "surface", "annular", BORE_13_58)]
    large = [r.limit for r in applicable_limits(merged, "surface", "annular", BORE_18_34)]
    # Std 53 4th and 5th, 16D 2nd remain; 16D 3rd has no small band; NORSOK none below 20 in
    assert small == [30.0, 30.0, 30.0]
    assert 40.0 in large and 45.0 in large  # 16D 3rd user value; the other shipped values


def test_merge_with_explicit_shipped_set():
    assert merge_limits([], shipped=[]) == ()
    row = user_row()
    assert merge_limits([row], shipped=[user_row(limit=30.0)]) == (row,)


def test_governing_limits_of_a_workbook_is_the_strictest_applicable():
    # The thesis case: subsea ram, 18-3/4 in, no Limits rows: API 16D and API Std 53
    # 45 s, NORSOK D-001 30 s (docs/standards.md), so NORSOK governs.
    params = load_parameters(THESIS).parameters
    applicable, strictest = governing_limits(params)
    p = params.project
    assert applicable == applicable_limits(shipped_limits(), p.stack_type, p.preventer, p.bore_size)
    assert strictest == strictest_limit(shipped_limits(), p.stack_type, p.preventer, p.bore_size)
    assert strictest is not None and strictest.standard == "NORSOK D-001"
    assert strictest.limit == 30.0


def test_workbook_limit_set_selects_the_rows():
    """The surface example names us_ocs: only the editions 30 CFR 250.198 incorporates."""
    params = load_parameters(ROOT / "input_sheets" / "surface_13_5_8_10k.xlsx").parameters
    assert params is not None and params.project.limit_set == "us_ocs"
    applicable, strictest = governing_limits(params)
    assert {(r.standard, r.edition) for r in applicable} == {
        ("API Std 53", ED53_4),
        ("API Spec 16D", ED16D_2),
    }
    assert strictest is not None and strictest.limit == 30.0
