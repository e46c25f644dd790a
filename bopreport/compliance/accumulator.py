"""Accumulator sizing: usable volume, pressure left after the function, precharge at temperature.

A bank of bottles holds nitrogen above hydraulic fluid. It is precharged with gas alone
(pressure ``p0`` filling the whole nominal gas volume ``V0``), then pumped up with fluid
to the charge pressure, which compresses the gas; the fluid it can give back before the
bank falls to the minimum operating pressure is the *usable* volume. API 16D sizes banks
this way; which of its lettered methods (A, B, C) corresponds to which gas model below
was not confirmed from public material (docs/standards.md), so the models are named by
their physics:

=================  ===========================================================  =========
``gas_model``      state change                                                 gas
=================  ===========================================================  =========
``isothermal``     p V = const throughout (Boyle)                               ideal
``adiabatic``      precharge -> charge isothermal (the gas cools back while      ideal
                   the pumps run); charge -> discharge p V^n = const, n = 1.4
``real``           isothermal at the bank temperature; volume from the          nitrogen
                   density of real nitrogen, V = m / rho(p, T)                  (CoolProp)
``real_adiabatic`` precharge -> charge isothermal; discharge isentropic,        nitrogen
                   V = m / rho(p, s_charge)                                     (CoolProp)
=================  ===========================================================  =========

Pressures
---------
Every pressure passed in or returned is **gauge**, relative to one standard atmosphere
(the convention of the whole tool, see ``bopreport.parameters``). Gas laws need absolute
pressure, so each function converts explicitly, ``p_abs = p_gauge + 101325 Pa``
(:data:`~bopreport.constants.P_ATM`; a ``Bank`` may carry another
``atmospheric_pressure`` to reproduce a published example that used 15 psi). Volumes in
m^3, temperatures in K. The gas state of the bank (precharge, gas mass, charge, the
discharge law) is :class:`bopreport.hydraulics.gas.Bank`, the one the ODE's bank curve
is built from.

The gas volume can never exceed ``V0``: once the separator (bladder or piston) is back
at its precharge position the bottle holds no more fluid, whatever the pressure.
"""

from __future__ import annotations

import dataclasses

from bopreport.compliance.requirement import break_away_requirement
from bopreport.constants import P_ATM, PSI
from bopreport.hydraulics.gas import (
    GAS_LAWS,
    Bank,
    bank_from_supply,
    nitrogen_property,
    to_absolute,
    to_gauge,
)
from bopreport.outcome import AccumulatorCheck, ShearCheck
from bopreport.parameters import Parameters
from bopreport.simulation.requirement import seal_criterion, static_balance
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import CLOSING, OPENING
from bopreport.text.findings import sentence

# 200 psi above precharge after the functions, pumps off: the rule of the former 30 CFR
# 250.735(a), whose sentence was removed in May 2019 (84 FR 21981; the current text defers
# to API Std 53), and industry practice of the API RP 53 era (the close-all + 50 % rule
# with the bank left 200 psi above precharge, as drilling handbooks restate it). Kept as a
# conservative default criterion, not as a current requirement.
PRECHARGE_MARGIN_BSEE = 200.0 * PSI  # [Pa]
PRECHARGE_MARGIN_SOURCE = (
    "200 psi above precharge: former 30 CFR 250.735(a), removed May 2019 (84 FR 21981), and "
    "industry practice of the API RP 53 era (drilling handbooks, secondary); kept as a "
    "conservative default, not a current regulatory requirement"
)

SEQUENCES = ("close", "close_open_close")


# --------------------------------------------------------------------------- state


def gas_volume(bank: Bank, pressure: float) -> float:
    """Gas volume [m^3] of the bank discharged from charge down to gauge ``pressure`` [Pa].

    Valid for ``pressure`` at or below the charge pressure; capped at the nominal gas
    volume (the bottles are then empty of fluid).
    """
    if pressure > bank.charge_pressure:
        raise ValueError("gas_volume is defined on the discharge, at or below charge pressure")
    p = bank.absolute(pressure)
    if not p > 0.0:
        raise ValueError(f"pressure {pressure!r} Pa gauge is below absolute vacuum")
    return min(bank.volume_at(p), bank.gas_volume)


def empty_pressure(bank: Bank) -> float:
    """Gauge pressure [Pa] at which the discharging gas refills the whole bottle volume.

    The precharge pressure for the isothermal models; lower for the adiabatic ones,
    whose gas has cooled on the way down.
    """
    if not bank.law.adiabatic:
        return bank.precharge_pressure
    return bank.gauge(bank.pressure_abs_at(bank.gas_volume))


def usable_volume(bank: Bank, minimum_pressure: float) -> float:
    """Fluid the bank delivers between charge and gauge ``minimum_pressure`` [m^3].

    Isothermal ideal gas (Boyle), per bottle set of nominal gas volume V0:
    ``V_usable = V0 p0 (1/p_min - 1/p_charge)`` with absolute pressures. A minimum
    below the pressure at which the bottles run empty gives all the stored fluid.
    """
    if minimum_pressure >= bank.charge_pressure:
        return 0.0
    floor = max(minimum_pressure, empty_pressure(bank))
    return gas_volume(bank, floor) - bank.charge_gas_volume


def pressure_after_delivery(bank: Bank, volume: float) -> float | None:
    """Gauge bank pressure [Pa] after delivering ``volume`` [m^3] from charge.

    ``None`` when the bank holds less fluid than that (it empties first).
    """
    if volume < 0.0:
        raise ValueError(f"volume {volume!r} m^3 must not be negative")
    v = bank.charge_gas_volume + volume
    if v > bank.gas_volume * (1.0 + 1e-12):  # relative slack: delivering exactly all is fine
        return None
    return bank.gauge(bank.pressure_abs_at(min(v, bank.gas_volume)))


# --------------------------------------------------------------------------- demand


def required_volume(
    close_volume: float,
    open_volume: float | None = None,
    sequence: str = "close",
    safety_factor: float = 1.0,
) -> float:
    """Fluid volume the function needs from the bank [m^3].

    ``sequence``: ``"close"`` (one close) or ``"close_open_close"`` (close, open, close
    again: 2 x close + open, which needs ``open_volume``). ``safety_factor`` >= 1
    multiplies the result (a margin for leaks, hoses and regulator losses).
    """
    if close_volume < 0.0 or (open_volume is not None and open_volume < 0.0):
        raise ValueError("close and open volumes must not be negative")
    if not safety_factor >= 1.0:
        raise ValueError(f"safety_factor {safety_factor!r} must be >= 1")
    if sequence == "close":
        volume = close_volume
    elif sequence == "close_open_close":
        if open_volume is None:
            raise ValueError("the close-open-close sequence needs open_volume")
        volume = 2.0 * close_volume + open_volume
    else:
        raise ValueError(f"sequence {sequence!r} must be one of {', '.join(SEQUENCES)}")
    return volume * safety_factor


# --------------------------------------------------------------------------- the check


def check_accumulator(
    bank: Bank,
    required: float,
    minimum_operating_pressure: float,
    precharge_margin: float = PRECHARGE_MARGIN_BSEE,
    function_pressure: tuple[float, str] = (0.0, ""),
) -> AccumulatorCheck:
    """Deliver ``required`` [m^3] from the charged bank and compare what pressure is left.

    Fails when the bank empties, or when the pressure left is below the minimum
    operating pressure, below precharge + ``precharge_margin`` (default 200 psi, the
    removed rule of :data:`PRECHARGE_MARGIN_SOURCE`; pass 0 to drop it), or below
    ``function_pressure`` (the pressure the function itself needs, and what it is: a
    bank above its minimum operating pressure that cannot shear has not passed). All
    gauge [Pa].
    """
    if required < 0.0:
        raise ValueError("required volume must not be negative")
    if precharge_margin < 0.0:
        raise ValueError("precharge_margin must not be negative")
    p_fn, fn_basis = function_pressure
    p_req = max(minimum_operating_pressure, bank.precharge_pressure + precharge_margin, p_fn)
    usable = usable_volume(bank, p_req)
    p_after = pressure_after_delivery(bank, required)
    passed = p_after is not None and p_after >= p_req
    check = AccumulatorCheck(
        gas_model=bank.gas_model,
        required_volume=required,
        usable_volume=usable,
        stored_volume=bank.stored_volume,
        pressure_after=p_after,
        minimum_operating_pressure=minimum_operating_pressure,
        precharge_pressure=bank.precharge_pressure,
        precharge_margin=precharge_margin,
        charge_pressure=bank.charge_pressure,
        passed=passed,
        function_pressure=p_fn,
        function_basis=fn_basis,
    )
    # results.json's words, from the formatter the report uses in the reader's units
    return dataclasses.replace(check, message=sentence(check.finding()))


def function_requirement(params: Parameters, shear: ShearCheck | None = None) -> tuple[float, str]:
    """(bank pressure [Pa gauge], what it is) the simulated function itself needs: the
    selected shear method's regulator requirement when the ram shears a pipe, else the
    free ram's break-away requirement against the well (zero flow, thesis eq. 48), and
    the seal pressure at the regulator when the OEM gives it (Supply.seal_pressure or
    MOPFLPS; an assumed seal pressure is not made a floor), each plus the regulator's
    drop. It enters the floor whether or not a Functions sheet is given."""
    sup = params.supply
    drop = sup.regulator_drop
    needs: list[tuple[float, str]] = []
    selected = [r for r in shear.rows if r.selected] if shear is not None else []
    if selected and selected[0].regulator_pressure_needed is not None:
        needs.append((selected[0].regulator_pressure_needed, f"the shear ({selected[0].label})"))
    needs.append((break_away_requirement(params, 0.0), "the ram's break-away against the well"))
    crit = seal_criterion(params)
    if crit.basis in ("given", "mopflps"):
        head = (
            sup.regulator_pressure
            - static_balance(params, "close", sup.regulator_pressure).chamber_pressure
        )
        needs.append((crit.pressure + head, "the seal-off pressure"))
    pressure, what = max(needs, key=lambda n: n[0])
    extra = f" + regulator drop {drop / PSI:.0f} psi" if drop else ""
    return pressure + drop, f"what {what} needs ({pressure / PSI:.0f} psi at the regulator{extra})"


def accumulator_checks(
    params: Parameters, results: dict[str, Result], shear: ShearCheck | None = None
) -> tuple[AccumulatorCheck, ...]:
    """Usable bank volume against the close volume, per gas model, when a bank is given."""
    sup = params.supply
    if sup.missing_bank_inputs() or sup.minimum_operating_pressure is None:
        return ()
    closes = [
        r.close_volume
        for sid, r in results.items()
        if sid in CLOSING and r.close_volume is not None
    ]
    if not closes:
        return ()
    opening = results.get(OPENING)
    open_volume = opening.close_volume if opening is not None else None
    sequence = "close_open_close" if open_volume else "close"
    need = required_volume(max(closes), open_volume, sequence)
    # the laws every report sizes the bank with (GasLaw.always_sized), and the workbook's
    models = [name for name, law in GAS_LAWS.items() if law.always_sized]
    if sup.gas_model not in models:
        models.append(sup.gas_model)
    temperature = sup.precharge_temperature or params.fluid.temperature
    own = function_requirement(params, shear)
    return tuple(
        check_accumulator(
            bank_from_supply(dataclasses.replace(sup, gas_model=model), temperature),
            need,
            sup.minimum_operating_pressure,
            function_pressure=own,
        )
        for model in models
    )


# --------------------------------------------------------------------------- temperature


def precharge_at_temperature(
    pressure: float,
    temperature: float,
    new_temperature: float,
    *,
    real_gas: bool = False,
    atmospheric_pressure: float = P_ATM,
) -> float:
    """Gauge precharge [Pa] of a sealed, fluid-free bottle moved from one temperature to another.

    Constant gas volume and mass: Gay-Lussac's (Amontons's) law, p_abs / T = const, or
    with ``real_gas`` the real-nitrogen pressure at the same density. Temperatures in K.
    To precharge at the surface (T_fill) so that a bottle reads p0 at its working
    temperature T_work, call ``precharge_at_temperature(p0, T_work, T_fill)``.

    The thesis (eq. 45) writes ``P_filled = P0 (T_filled + 273) / (T_working + 273)``:
    its direction is right, but the law acts on *absolute* pressure (the thesis applies
    it to gauge values) and 0 degC is 273.15 K. It also names Charles's law, which is
    V ~ T at constant pressure.
    """
    if not (temperature > 0.0 and new_temperature > 0.0):
        raise ValueError("temperatures must be in kelvin, above 0 K")
    p = to_absolute(pressure, atmospheric_pressure)
    if real_gas:
        rho = nitrogen_property("Dmass", "P", p, "T", temperature)
        p_new = nitrogen_property("P", "Dmass", rho, "T", new_temperature)
    else:
        p_new = p * new_temperature / temperature
    return to_gauge(p_new, atmospheric_pressure)
