"""The regulator's flow capacity (Supply.regulator_cv, the Regulators sheet's cv; docs/model.md,
"The regulator"): a fully open pressure-reducing valve passes liquid as an orifice,
q = Cv sqrt(dp / SG) in US units (ISA-75.01.01 / IEC 60534-2-1, incompressible, turbulent,
non-choked), so the outlet is min(set point, bank - drop - SG (q / Cv)^2).

Expected values are derived here: the orifice law by hand in US units with the conversions
written out (1 gpm = 6.309e-5 m^3/s, 1 psi = 6894.757 Pa) and by CalebBell's fluids (its
Cv -> Av conversion and its ISA liquid sizing, which gives the Cv back from the flow and
the drop); the run's regulator outlet from the run's own flow and bank series; limits (a
huge cv is no cv; a small cv can only slow the close); central differences for the
Jacobian; the Python model for the compiled kernel.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from fluids.control_valve import convert_flow_coefficient, size_control_valve_l
from fluids.fittings import Kv_to_Cv

from bopreport.hydraulics import scalar
from bopreport.hydraulics.fittings import regulator_orifice
from bopreport.parameters import Bank, Regulator, SequenceStep, StackFunction, StackSpec
from bopreport.simulation.model import Model
from bopreport.simulation.segmented import SegmentedModel
from bopreport.simulation.solver import _integrate, simulate
from bopreport.studies.sequences import run_sequence
from bopreport.workbook.validate import load_parameters, load_workbook
from tests.conftest import make_edited
from tests.simcases import accumulator_supply, simple_case, thesis_case
from tests.test_model import fd_jacobian, random_states

GPM = 6.309e-5  # [m^3/s] one US gallon per minute (231 in^3 / 60 s, rounded)
PSI = 6894.757  # [Pa] one pound-force per square inch (rounded)
RHO_WATER = 999.1  # [kg/m^3] the specific gravity's reference: water at 15 C (IEC 60534-2-1)
RHO = 854.0  # [kg/m^3] OB200 control fluid (tests/simcases.ob200)
SMOOTHING = 0.01  # the smooth minimum's width, x set point (docs/model.md, the regulator)


def orifice_dp_by_hand(q: float, cv: float, rho: float) -> float:
    """dp [Pa] of q [m^3/s] through a valve of flow coefficient cv [US gpm/psi^0.5]:
    dp [psi] = SG (q [gpm] / Cv)^2, SG = rho / rho_water (ISA-75.01.01 eq. 1 solved for dp)."""
    sg = rho / RHO_WATER
    return sg * (q / GPM / cv) ** 2 * PSI


def on_bank(cv: float | None, params=None):
    """The thesis ram on the thesis section 4 bank (3000 psi, 10 x 50 L) through its 1500 psi
    regulator, with the regulator's cv (None: holds its set point at any flow)."""
    params = params or thesis_case(supply=accumulator_supply())
    return dataclasses.replace(params, supply=dataclasses.replace(params.supply, regulator_cv=cv))


# ------------------------------------------------------------------------- (a) the law
@pytest.mark.parametrize("cv", [0.5, 3.0, 25.0])
def test_the_orifice_law_is_isa_in_us_units_and_fluids_conversion(cv):
    av, k = regulator_orifice(cv, RHO)
    assert av == convert_flow_coefficient(cv, "Cv", "Av")  # fluids' conversion, as is
    for dp_psi in (1.0, 100.0, 1000.0):  # drops well inside the non-choked range
        q = cv * GPM * math.sqrt(dp_psi / (RHO / RHO_WATER))  # [m^3/s], by hand
        assert k * q * q == pytest.approx(orifice_dp_by_hand(q, cv, RHO), rel=2e-5)
        assert k * q * q == pytest.approx(RHO * (q / av) ** 2, rel=1e-12)
        # fluids' ISA-75.01.01 liquid sizing gives this Cv back for the flow and the drop
        # the law gives (OB200's viscosity; 20 MPa inlet, so 1000 psi is not choked: below
        # F_L^2 (p1 - F_F p_v) with fluids' F_L 0.9)
        p1 = 2.0e7
        out = size_control_valve_l(
            RHO, 2.3e3, 22.1e6, 0.0151, p1, p1 - k * q * q, q, full_output=True
        )
        assert not out["choked"] and not out["laminar"]
        assert Kv_to_Cv(out["Kv"]) == pytest.approx(cv, rel=1e-9)


@pytest.mark.parametrize("evaluator", ["python", "numba"])
def test_the_outlet_is_the_smooth_min_of_set_point_and_bank_less_the_orifice(evaluator):
    if evaluator == "numba":
        pytest.importorskip("numba")
        reg = scalar.compiled()["regulator_outlet"]
    else:
        reg = scalar.regulator_outlet
    cv, q, drop = 3.0, 6e-3, 2e5
    _, k = regulator_orifice(cv, RHO)
    dp = orifice_dp_by_hand(q, cv, RHO)
    eps = 1.0  # [Pa]: the min itself, to far below the hand conversion's rounding
    p_set, p_bank = 3.0e7, 2.0e7  # the bank less the orifice below the set point
    p, dpv, dpq = reg(p_set, p_bank, -1e8, drop, eps, q, k)
    assert p == pytest.approx(p_bank - drop - dp, rel=2e-5)
    assert dpv == pytest.approx(-1e8, rel=1e-9)  # the bank's slope passes through
    assert dpq == pytest.approx(-2.0 * dp / q, rel=2e-5)  # d(k q^2)/dq = 2 dp / q
    # reverse flow (into the regulator) raises it alike: q|q|
    assert reg(p_set, p_bank, -1e8, drop, eps, -q, k)[0] == pytest.approx(
        p_bank - drop + dp, rel=2e-5
    )
    # the bank far above: the set point, whatever the flow
    assert reg(p_set, 5e7, -1e8, drop, eps, q, k)[0] == pytest.approx(p_set, abs=1.0)
    # k = 0 (no cv): today's regulator, bit for bit at any flow
    no_cv = reg(p_set, p_bank, -1e8, drop, eps, 0.0, 0.0)
    assert reg(p_set, p_bank, -1e8, drop, eps, q, 0.0) == no_cv
    # its derivatives by central differences, through the crossover (eps of 1 % there)
    eps = 0.01 * p_set
    for pb in np.linspace(2.5e7, 3.6e7, 12):
        for qq in (-8e-3, 1e-3, 6e-3):
            h = 1e-7
            f = [reg(p_set, pb, -1e8, drop, eps, qq + s * h, k)[0] for s in (1, -1)]
            assert reg(p_set, pb, -1e8, drop, eps, qq, k)[2] == pytest.approx(
                (f[0] - f[1]) / (2 * h), rel=1e-5, abs=1e-6 * k * 1e-2
            )


def test_a_cv_that_is_not_positive_is_refused():
    for bad in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(ValueError, match="cv"):
            regulator_orifice(bad, RHO)
    assert regulator_orifice(None, RHO) == (math.inf, 0.0)
    with pytest.raises(ValueError, match="accumulator"):
        Model(on_bank(3.0, thesis_case()), "scenario_1")  # a regulated source: no bank


# ------------------------------------------------------------------ (b) - (d) in a run
@pytest.fixture(scope="module")
def runs():
    return {cv: simulate(on_bank(cv), "scenario_1") for cv in (None, 1e6, 3.0)}


def test_the_runs_outlet_is_the_law_at_its_own_flow_and_bank(runs):
    """At every output point of the cv 3 close (the bank less the orifice below the set
    point from about a third of the stroke on), the regulator's outlet is
    min(set point, bank - SG (q / Cv)^2) of the run's own series, to the smoothing:
    (a + b - sqrt((a - b)^2 + eps^2)) / 2 is below min(a, b) by eps^2 / (4 |a - b|) at
    most (|a - b| >> eps; never more than eps / 2), plus the hand conversion's 2e-5."""
    r = runs[3.0]
    p_set = thesis_case().supply.regulator_pressure
    eps = SMOOTHING * p_set
    q, p_bank, p_reg = (r.series[k] for k in ("Q_supply", "p_bank", "p_regulator"))
    b = p_bank - orifice_dp_by_hand(1.0, 3.0, RHO) * q * np.abs(q)
    law = np.minimum(p_set, b)
    gap = np.abs(p_set - b)
    smooth = np.minimum(eps * eps / (4.0 * np.maximum(gap, 1.0)), 0.5 * eps)
    tol = smooth + 2e-5 * np.abs(p_bank - b)
    assert np.all(np.abs(p_reg - law) <= tol + 1.0)
    # mid-stroke (near steady flow, the outlet set by the bank and the orifice)
    mid = np.argmin(np.abs(r.series["x"] - 0.25))
    assert b[mid] < p_set - 5 * eps  # the orifice, not the set point, holds it there
    assert abs(p_reg[mid] - b[mid]) <= tol[mid] + 1.0
    assert tol[mid] < 5e-4 * p_set  # and that is a tight test there


def test_a_huge_cv_is_no_cv(runs):
    # 125 gpm through Cv 1e6: SG (1.25e-4)^2 psi, 1e-8 psi, nothing the close can see
    assert runs[1e6].closing_time == pytest.approx(runs[None].closing_time, rel=1e-6)
    assert runs[1e6].seal_time == pytest.approx(runs[None].seal_time, rel=1e-6)


def test_a_choked_orifice_is_a_warning(runs):
    """Where the orifice sets the outlet and its loss passes F_L^2 of the bank's absolute
    pressure (ISA-75.01.01's choked limit, F_L 0.9), the run says so; cv 3 stays below."""
    assert not [f for f in runs[3.0].findings if f.code == "regulator_choked"]
    (f,) = [
        f for f in simulate(on_bank(1.0), "scenario_1").findings if f.code == "regulator_choked"
    ]
    assert f.values["drop"] > 0.81 * (f.values["inlet"] + 101325.0)


def test_a_small_cv_closes_later(runs):
    assert runs[3.0].closing_time > runs[None].closing_time * 1.01
    # and the close it gives is one the bank less the orifice at its flow can drive:
    # its lowest outlet is below the set point by the orifice's loss at its flow
    assert runs[3.0].series["p_regulator"].min() < 0.95 * thesis_case().supply.regulator_pressure


def test_without_a_cv_the_run_is_todays_bit_for_bit():
    """regulator_cv None takes the k = 0 branch everywhere: the same floats as a Supply
    that never heard of the field (the default) - the golden examples hold the rest."""
    base = thesis_case(supply=accumulator_supply())
    a, b = simulate(base, "scenario_1"), simulate(on_bank(None, base), "scenario_1")
    assert a.closing_time == b.closing_time and a.seal_time == b.seal_time
    assert a.series["p_regulator"].tobytes() == b.series["p_regulator"].tobytes()


# ------------------------------------------------------------------------ (e) Jacobian
JAC_CASES = {
    # the supply line feeds U: the regulator's flow is the supply line's
    "supply line, close": (on_bank(3.0), "scenario_1"),
    "supply line, open": (on_bank(3.0), "opening"),
    "supply line, bank-limited": (on_bank(1.0), "scenario_1"),
}


def _assert_jacobian(model: Model, states, times=(0.05, 5.0)) -> None:
    for y in states:
        for t in times:
            Ja = model.jac(t, y)
            Jf = fd_jacobian(model, t, y)
            tol = 1e-4 * np.abs(Jf) + 1e-7 * np.max(np.abs(Jf), axis=1, keepdims=True)
            bad = np.abs(Ja - Jf) > tol
            assert not bad.any(), (
                f"J[{np.argwhere(bad)[0]}] analytic {Ja[bad][0]:.6g} vs fd {Jf[bad][0]:.6g}"
            )


@pytest.mark.parametrize("name", list(JAC_CASES))
@pytest.mark.parametrize("segments", [0, 3])
def test_jacobian_matches_central_differences(name, segments):
    params, scenario = JAC_CASES[name]
    model = SegmentedModel(params, scenario, segments) if segments else Model(params, scenario)
    assert model.reg_k > 0.0
    _assert_jacobian(model, random_states(model, np.random.default_rng(12345), 12))


def test_jacobian_without_a_supply_line_along_a_run():
    """No supply line: the regulator feeds the pressurised line. States along the run
    (random states there put 0.2 m^3/s backwards through the shut valve, where the
    outlet's slope in the bank, 1e-10 of today's, is below what differences resolve)."""
    params = on_bank(3.0, dataclasses.replace(simple_case(), supply=accumulator_supply()))
    model = Model(params, "scenario_1")
    assert model.la is None
    run = _integrate(params, "scenario_1", None, False, False)  # its dense solution
    t = np.linspace(0.02, 0.95 * run.closing_time, 9)
    Y = run._evaluate(t)
    for i, ti in enumerate(t):
        _assert_jacobian(model, [Y[:, i]], times=(ti,))


# --------------------------------------------------------------- (f) both evaluators
# The compiled kernel against the Python model with a cv (derivatives to 1e-12, closing
# times to 1e-9): tests/test_kernel.py's cases "bank, regulator cv" (close and opening),
# in that kernel-marked module, which compiles the kernel once for all its cases.


# ------------------------------------------------------------------- (g) the sequences
SET_POINT, CHARGE, PRECHARGE = 1500 * PSI, 3000 * PSI, 1000 * PSI
BOTTLE = 0.0378541  # 10 US gal [m^3]


def _stack(regulators, functions, steps, bank_kind="accumulator") -> StackSpec:
    bank = Bank("surface", kind=bank_kind, charge=CHARGE, bottle_count=12,
                bottle_volume=BOTTLE, precharge=PRECHARGE)  # fmt: skip
    return StackSpec(
        banks=(bank,),
        regulators=tuple(regulators),
        functions=tuple(
            StackFunction(function=f, supply=s, workbook=f"{f}.xlsx") for f, s in functions
        ),
        sequences=tuple(steps),
    )


@pytest.fixture(scope="module")
def ram(tmp_path_factory):
    path = make_edited(tmp_path_factory.mktemp("cv"), {"DrillPipe": {"present": "no"}})
    return load_parameters(path).parameters


CLOSE = SequenceStep("s", "1", "bsr", "close", "at")


@pytest.mark.slow  # runs several simulations or reads workbooks
def test_a_sequence_on_a_regulator_with_a_cv_runs_and_droops(ram):
    steps = [CLOSE]
    held = run_sequence(
        _stack([Regulator("manifold", "surface", SET_POINT)], [("bsr", "manifold")], steps),
        "s", lambda f: ram,
    )  # fmt: skip
    droop = run_sequence(
        _stack([Regulator("manifold", "surface", SET_POINT, cv=2.0)], [("bsr", "manifold")], steps),
        "s", lambda f: ram,
    )  # fmt: skip
    assert held.outcome != "NOT RUN" and droop.outcome != "NOT RUN", droop.message
    (h,), (d,) = held.steps, droop.steps
    assert d.closing_time_s is not None and h.closing_time_s is not None
    assert d.closing_time_s > h.closing_time_s  # the orifice can only slow it
    assert "cv 2" in d.message or d.outcome == "PASS"


def test_a_cv_on_a_regulated_bank_is_not_built(ram):
    spec = _stack([Regulator("manifold", "surface", SET_POINT, cv=2.0)], [("bsr", "manifold")],
                  [CLOSE], bank_kind="regulated")  # fmt: skip
    seq = run_sequence(spec, "s", lambda f: ram)
    assert seq.outcome == "NOT RUN" and "not built yet" in seq.message
    assert "regulator 'manifold'" in seq.message and "regulated bank" in seq.message


def test_one_regulator_with_a_cv_for_two_steps_that_move_together_is_not_built(ram):
    together = [CLOSE, SequenceStep("s", "2", "csr", "close", "with", "1")]
    shared = [Regulator("manifold", "surface", SET_POINT, cv=2.0)]
    spec = _stack(shared, [("bsr", "manifold"), ("csr", "manifold")], together)
    seq = run_sequence(spec, "s", lambda f: ram)
    assert seq.outcome == "NOT RUN" and "not built yet" in seq.message
    assert "step '2'" in seq.message and "same regulator 'manifold'" in seq.message
    # each on its own Regulators row: built
    own = [*shared, Regulator("second", "surface", SET_POINT, cv=2.0)]
    spec = _stack(own, [("bsr", "manifold"), ("csr", "second")], together)
    assert run_sequence(spec, "s", lambda f: ram).outcome != "NOT RUN"


# ------------------------------------------------------------ the one-function workbook
@pytest.mark.slow  # runs several simulations or reads workbooks
def test_the_supply_sheets_regulator_cv_is_read_and_needs_a_bank(tmp_path):
    def add(value):
        def fn(wb):
            wb["Supply"].append(["regulator_cv", value, "-", ""])

        return fn

    loaded = load_workbook(make_edited(tmp_path, fn=add(3.0), name="regulated.xlsx"))
    assert any("regulator_cv" in i.message and "accumulator" in i.message for i in loaded.errors)
    bank = {"supply_mode": "accumulator", "bottle_volume": (10, "gal"), "bottle_count": 12}
    path = make_edited(tmp_path, {"Supply": bank}, fn=add(3.0), name="bank.xlsx")
    assert load_parameters(path).parameters.supply.regulator_cv == 3.0
    # a cv no BOP control regulator has (a 10 in valve's): read, with a usual-range warning
    path = make_edited(tmp_path, {"Supply": bank}, fn=add(500.0), name="huge.xlsx")
    loaded = load_parameters(path)
    assert loaded.parameters.supply.regulator_cv == 500.0
    assert any("regulator_cv" in i.message for i in loaded.warnings)
