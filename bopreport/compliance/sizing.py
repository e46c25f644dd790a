"""The stack's accumulator sizing by every method, side by side.

Methods (all pressures gauge in and out, absolute inside; volumes m^3; nitrogen from
CoolProp through :class:`bopreport.hydraulics.gas.Bank` or :func:`nitrogen_property`):

==========  =================================================================  ==========
``rp53``    legacy API RP 53 rule: usable fluid, pumps off, from charge to the   secondary
            minimum pressure, to close every function on the bank + 50 %
            (ideal gas, isothermal at the bank temperature)
``16d2_a``  API Spec 16D 2nd ed. Method A: ideal gas (Boyle), isothermal; per     secondary
            unit of gas volume min(pressure-limited, volume-limited / 1.5), for
            max(total close, total open)
``16d2_b``  API Spec 16D 2nd ed. Method B: real nitrogen, isothermal; per unit   secondary
            of gas volume min(pressure-limited, volume-limited / 1.4)
``16d3_b``  API Spec 16D 3rd ed. Annex C Method B, drawdown: charged at pump      secondary
            stop (= the control system's RWP), isothermal; per unit of gas
            volume min(rho0 (1/rho2 - 1/rho1), (1 - rho0/rho1) / 1.4)
``16d3_c``  Annex C Method C, well-control sequence: charged at pump start        secondary
            (0.9 RWP), isentropic discharge; min(rho0 (1/rho2 - 1/rho1),
            1 - rho0/rho1) / 1.1, functional volume of the well-control functions
==========  =================================================================  ==========

Pressure-limited: the fluid between charge and the minimum pressure (all the stored
fluid when the bottle empties first); volume-limited: the fluid stored at charge,
1 - V_charge / V_precharge. Each row records which branch governed (``limited_by``).

The 3rd-edition methods run at the low, normal and high temperature: the bottles are
precharged at the normal temperature (gas density rho0 fixed thereafter), rho1 is the
charged and rho2 the discharged density at each temperature. The pairing of the factors
1.5 / 1.4 with 2nd-edition Methods A / B and the Annex C formulas are those of public
ports of the standard's workbooks (secondary; docs/standards.md); none was checked
against the standard's text. A method whose input is missing is listed with the missing
inputs and no number.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

from bopreport.compliance.accumulator import precharge_at_temperature, usable_volume
from bopreport.constants import P_ATM, PSI, US_GAL
from bopreport.hydraulics.gas import Bank, nitrogen_property
from bopreport.hydraulics.hydrostatics import hydrostatic_pressure, sea_pressure
from bopreport.outcome import (
    AccumulatorSizing,
    BankCheck,
    PrechargeOptimum,
    ShearCheck,
    SizingFunction,
    SizingRow,
)
from bopreport.parameters import Bank as BankRow
from bopreport.parameters import Parameters, StackFunction, Supply
from bopreport.simulation.findings import Quantity, Reason
from bopreport.simulation.requirement import ambient_pressures
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import CLOSING, OPENING
from bopreport.text.findings import reason_text

PUMP_START_FRACTION = 0.9  # Annex C Method C: charged at pump start, 0.9 x RWP
FACTOR_16D2_A, FACTOR_16D2_B = 1.5, 1.4
FACTOR_16D3_B, FACTOR_16D3_C = 1.4, 1.1
RP53_RESERVE = 1.5  # close every BOP + 50 %
PRECHARGE_FLOOR = 0.25  # precharge at the minimum temperature above 25 % of the charge
_PORTS = "public ports of the API 16D workbooks (secondary)"
SOURCES = {
    "rp53": "API RP 53 (3rd ed.) rule as restated by drilling handbooks (secondary)",
    "16d2_a": f"API Spec 16D 2nd ed. (2004) Method A, {_PORTS}",
    "16d2_b": f"API Spec 16D 2nd ed. (2004) Method B, {_PORTS}",
    "16d3_b": f"API Spec 16D 3rd ed. (2018) Annex C Method B, {_PORTS}",
    "16d3_c": f"API Spec 16D 3rd ed. (2018) Annex C Method C, {_PORTS}",
}
LABELS = {
    "rp53": "API RP 53 rule: close all + 50 %",
    "16d2_a": "16D 2nd ed. Method A (ideal gas)",
    "16d2_b": "16D 2nd ed. Method B (real N2)",
    "16d3_b": "16D 3rd ed. Annex C Method B (drawdown)",
    "16d3_c": "16D 3rd ed. Annex C Method C (well-control sequence)",
}


@dataclass(frozen=True)
class Bottles:
    """The bank as the sizing sees it (gauge pressures [Pa], K, m^3); None: not given."""

    charge_pressure: float | None  # the control system's RWP (pump stop)
    precharge_pressure: float | None  # at the normal temperature
    bottle_volume: float | None  # nominal gas volume of one bottle
    installed: int | None
    temperatures: tuple[float | None, float | None, float | None]  # low, normal, high
    atmospheric_pressure: float = P_ATM
    pump_flow_all: float | None = None  # [m^3/s] all pump systems
    pump_flow_one_lost: float | None = None  # [m^3/s] the largest pump system lost

    # where the inputs come from: "" the Supply sheet, else a Banks row's name (the
    # missing inputs are then named by its columns)
    bank: str = ""
    # the part of the charge the pumps do not make (a subsea bank's sea head): the pump
    # start (Annex C Method C) is 0.9 x the rest, plus it
    charge_offset: float = 0.0

    def pump_start(self) -> float | None:
        """The charge at pump start, 0.9 x the pumps' pressure [Pa gauge]."""
        if self.charge_pressure is None:
            return None
        pumped = self.charge_pressure - self.charge_offset
        return PUMP_START_FRACTION * pumped + self.charge_offset

    def _name(self, supply_key: str, bank_column: str) -> str:
        if not self.bank:
            return f"Supply.{supply_key}"
        if bank_column.startswith("Supply."):
            return bank_column
        return f"Banks '{self.bank}' {bank_column}"

    def missing(self, *, three_temperatures: bool = False) -> list[str]:
        names = {
            self._name("accumulator_charge_pressure", "charge"): self.charge_pressure,
            self._name("accumulator_precharge_pressure", "precharge"): self.precharge_pressure,
            self._name("bottle_volume", "bottle_volume"): self.bottle_volume,
            self._name("precharge_temperature", "temperature"): self.temperatures[1],
        }
        if three_temperatures:
            low = self._name("sizing_temperature_low", "Supply.sizing_temperature_low")
            high = self._name("sizing_temperature_high", "Supply.sizing_temperature_high")
            names[low] = self.temperatures[0]
            names[high] = self.temperatures[2]
        return [n for n, v in names.items() if v is None]

    def count_name(self) -> str:
        return self._name("bottle_count", "bottle_count")


# --------------------------------------------------------------------------- demand


def total_close(functions: tuple[SizingFunction, ...], well_control_only: bool = False) -> float:
    """Sum of count x close volume [m^3] (of the well-control functions when asked)."""
    return sum(
        f.count * f.close_volume for f in functions if f.well_control or not well_control_only
    )


def total_open(functions: tuple[SizingFunction, ...]) -> float | None:
    """Sum of count x open volume [m^3]; None when a function lacks its open volume."""
    if any(f.open_volume is None for f in functions):
        return None
    return sum(f.count * (f.open_volume or 0.0) for f in functions)


def rp53_required_volume(functions: tuple[SizingFunction, ...]) -> float:
    """Usable fluid the legacy RP 53 rule asks for: close every function, + 50 % [m^3]."""
    return RP53_RESERVE * total_close(functions)


def bottles_for(required: float, usable_per_bottle: float) -> int | None:
    """Whole bottles that hold ``required`` [m^3]; None when a bottle delivers nothing."""
    if not usable_per_bottle > 0.0:
        return None
    return math.ceil(required / usable_per_bottle * (1.0 - 1e-12))


def function_mop(f: SizingFunction, rwp: float, with_seal: bool) -> float | None:
    """A function's minimum operating pressure [Pa]: RWP / CR, plus MOPFLPS when
    ``with_seal`` (Method C's 'MOPFLPS + P_well / CR'); None without the data. RWP is
    the function's own rated pressure when given, else the stack's ``rwp``."""
    if f.closing_ratio is None:
        return f.mopflps if with_seal else None
    rated = f.rated_pressure if f.rated_pressure is not None else rwp
    return rated / f.closing_ratio + ((f.mopflps or 0.0) if with_seal else 0.0)


# --------------------------------------------------------------------------- per method


def _row(method: str, **kw) -> SizingRow:
    base = {
        "method": method,
        "label": LABELS[method],
        "source": SOURCES[method],
        "evidence": "secondary",
        "temperature": None,
        "temperature_label": "",
        "gas_law": "",
        "charged_pressure": None,
        "minimum_pressure": None,
        "functional_volume": None,
        "design_factor": "",
        "usable_per_bottle": None,
        "required_gas_volume": None,
        "bottles_needed": None,
        "bottles_installed": None,
    }
    base.update(kw)
    return SizingRow(**base)


def _boyle_rows(
    functions: tuple[SizingFunction, ...],
    b: Bottles,
    p_min: float | None,
    methods: tuple[str, ...] = ("rp53", "16d2_a", "16d2_b"),
) -> list[SizingRow]:
    """The rules that size from usable fluid per bottle: RP 53, 16D 2nd ed. A and B."""
    close, opened = total_close(functions), total_open(functions)
    rows = []
    for method, model, factor in (
        ("rp53", "isothermal", RP53_RESERVE),
        ("16d2_a", "isothermal", FACTOR_16D2_A),
        ("16d2_b", "real", FACTOR_16D2_B),
    ):
        if method not in methods:
            continue
        fvr = close if method == "rp53" or opened is None else max(close, opened)
        law = "ideal gas, isothermal" if model == "isothermal" else "real N2, isothermal"
        common = {
            "gas_law": law,
            "design_factor": f"{factor:g} on the demand"
            if method == "rp53"
            else f"1.0 pressure / {factor:g} volume",
            "functional_volume": fvr,
            "temperature": b.temperatures[1],
            "temperature_label": "normal",
            "bottles_installed": b.installed,
            "charged_pressure": b.charge_pressure,
            "minimum_pressure": p_min,
        }
        missing = b.missing() + ([] if p_min is not None else ["a minimum operating pressure"])
        if method != "rp53" and opened is None:
            common["message"] = "open volumes not all given: sized on the close volumes"
        if missing:
            rows.append(_row(method, missing=tuple(missing), **common))
            continue
        bank = Bank(
            b.precharge_pressure,  # type: ignore[arg-type]
            b.charge_pressure,  # type: ignore[arg-type]
            b.bottle_volume,  # type: ignore[arg-type]
            b.temperatures[1],  # type: ignore[arg-type]
            model,
            atmospheric_pressure=b.atmospheric_pressure,
        )
        pressure_limited = usable_volume(bank, p_min)  # type: ignore[arg-type]
        if method == "rp53":
            # close all + 50 %: the reserve multiplies the demand, i.e. divides the
            # pressure-limited fluid
            usable, limited, applied = pressure_limited / factor, "pressure", factor
        else:
            # 16D 2nd ed. (public ports of its workbook): usable fraction
            # min(pressure-limited / 1.0, volume-limited / factor), volume-limited the
            # fluid stored at charge, 1 - V_charge / V_precharge (the gas law between
            # precharge and charge)
            volume_limited = bank.stored_volume / factor
            limited = "pressure" if pressure_limited <= volume_limited else "volume"
            usable = min(pressure_limited, volume_limited)
            applied = 1.0 if limited == "pressure" else factor
        n = bottles_for(fvr, usable)
        rows.append(
            _row(
                method,
                usable_per_bottle=usable,
                required_gas_volume=None if n is None else fvr / usable * b.bottle_volume,
                bottles_needed=n,
                limited_by=limited if n is not None else "",
                factor_applied=applied if n is not None else None,
                **common,
            )
        )
    return rows


def annex_c_efficiency(
    rho0: float, p_charged_abs: float, p_min_abs: float, temperature: float, isentropic: bool
) -> tuple[float, float]:
    """(pressure-limited, volume-limited) usable fluid per unit gas volume [-], no factor.

    Pressure-limited: rho0 (1/rho2 - 1/rho1), the fluid between charge and the minimum
    pressure (all stored fluid when the bottle empties first); volume-limited:
    1 - rho0/rho1, the fluid stored at charge.
    """
    rho1 = nitrogen_property("Dmass", "P", p_charged_abs, "T", temperature)
    if isentropic:
        s1 = nitrogen_property("Smass", "P", p_charged_abs, "T", temperature)
        rho2 = nitrogen_property("Dmass", "P", p_min_abs, "Smass", s1)
    else:
        rho2 = nitrogen_property("Dmass", "P", p_min_abs, "T", temperature)
    stored = 1.0 - rho0 / rho1
    return (stored if rho0 >= rho2 else rho0 * (1.0 / rho2 - 1.0 / rho1)), stored


def _annex_c_rows(
    functions: tuple[SizingFunction, ...],
    b: Bottles,
    p_min: dict[str, float | None],
    methods: tuple[str, ...] = ("16d3_b", "16d3_c"),
) -> list[SizingRow]:
    rows = []
    for method in ("16d3_b", "16d3_c"):
        if method not in methods:
            continue
        drawdown = method == "16d3_b"
        fvr = total_close(functions, well_control_only=not drawdown)
        pc = b.charge_pressure if drawdown else b.pump_start()
        common = {
            "gas_law": "real N2, isothermal" if drawdown else "real N2, isentropic",
            "design_factor": "1.0 pressure / 1.4 volume" if drawdown else "1.1",
            "functional_volume": fvr,
            "bottles_installed": b.installed,
            "charged_pressure": pc,
            "minimum_pressure": p_min[method],
        }
        missing = b.missing(three_temperatures=True)
        if p_min[method] is None:
            missing.append("a minimum operating pressure")
        labels = ("low", "normal", "high")
        if missing:
            rows.append(_row(method, missing=tuple(missing), **common))
            continue
        rho0 = nitrogen_property(
            "Dmass", "P", b.precharge_pressure + b.atmospheric_pressure, "T", b.temperatures[1]
        )  # type: ignore[operator]
        pairs = list(zip(labels, b.temperatures, strict=True))
        if len(set(b.temperatures)) == 1:  # one temperature (a subsea bank): one row
            pairs = [pairs[1]]
        for label, temp in pairs:
            pl, vl = annex_c_efficiency(
                rho0,
                pc + b.atmospheric_pressure,  # type: ignore[operator]
                p_min[method] + b.atmospheric_pressure,  # type: ignore[operator]
                temp,  # type: ignore[arg-type]
                isentropic=not drawdown,
            )
            eff = min(pl, vl / FACTOR_16D3_B) if drawdown else min(pl, vl) / FACTOR_16D3_C
            usable = eff * b.bottle_volume if eff > 0.0 else 0.0  # type: ignore[operator]
            n = bottles_for(fvr, usable)
            limited = "pressure" if pl <= (vl / FACTOR_16D3_B if drawdown else vl) else "volume"
            applied = (
                (1.0 if limited == "pressure" else FACTOR_16D3_B) if drawdown else FACTOR_16D3_C
            )
            rows.append(
                _row(
                    method,
                    temperature=temp,
                    temperature_label=label,
                    usable_per_bottle=usable,
                    required_gas_volume=None if n is None else fvr / eff,
                    bottles_needed=n,
                    limited_by=limited if n is not None else "",
                    factor_applied=applied if n is not None else None,
                    message=f"{limited}-limited"
                    if n is not None
                    else "the bank delivers nothing at these pressures",
                    **common,
                )
            )
    return rows


# --------------------------------------------------------------------------- the table


def minimum_pressures(
    functions: tuple[SizingFunction, ...],
    rwp: float,
    candidates: dict[str, float | None],
    ambient: float = 0.0,
    head_label: str = "sea head",
) -> tuple[dict[str, float | None], str]:
    """The minimum pressure each method discharges to, and which candidate governs 16d3_c.

    ``candidates``: named pressures the bank must still supply (the workbook's minimum
    operating pressure, the shear requirement ...). Every floor adds each function's
    pressure to close (Method C: of the well-control functions); the Annex C Method B
    floor adds every function's RWP / CR, Method C's every well-control function's
    MOPFLPS + RWP / CR, RWP the function's own rated pressure when given.

    ``ambient``: the sea's pressure at a subsea stack [Pa gauge]. A subsea bank's
    pressures are entered at depth (gauge from one atmosphere, like every pressure), so
    each function's own requirement, which is above the ambient it works in, is raised
    by it; the named ``candidates`` are taken as entered (at depth).
    """
    sea = f" + {head_label} {ambient / PSI:.0f} psi" if ambient else ""
    base = {k: v for k, v in candidates.items() if v is not None}
    b = dict(base)
    c = dict(base)
    for f in functions:
        if f.closing_pressure is not None:
            name = f"{f.name}: pressure to close{sea}"
            base[name] = b[name] = f.closing_pressure + ambient
            if f.well_control:
                c[name] = f.closing_pressure + ambient
    for f in functions:
        own = "own RWP" if f.rated_pressure is not None else "RWP"
        mop_b = function_mop(f, rwp, with_seal=False)
        if mop_b is not None:
            b[f"{f.name}: {own} / CR{sea}"] = mop_b + ambient
        mop_c = function_mop(f, rwp, with_seal=True) if f.well_control else None
        if mop_c is not None:
            what = (
                f"MOPFLPS + {own} / CR"
                if f.mopflps is not None
                else f"{own} / CR (no MOPFLPS given)"
            )
            c[f"{f.name}: {what}{sea}"] = mop_c + ambient
    floors: dict[str, float | None] = {
        "rp53": max(base.values(), default=None),
        "16d3_b": max(b.values(), default=None),
        "16d3_c": max(c.values(), default=None),
    }
    basis = max(c, key=lambda k: c[k]) if c else "no minimum operating pressure given"
    return floors, basis


def size_stack(
    functions: tuple[SizingFunction, ...],
    bottles: Bottles,
    rwp: float,
    candidates: dict[str, float | None],
    ambient: float = 0.0,
    deck_temperature: float | None = None,
    head_label: str = "sea head",
) -> AccumulatorSizing:
    """Every method side by side; the governing one needs the most bottles.

    ``ambient``: the sea at a subsea stack [Pa] (see :func:`minimum_pressures`);
    ``deck_temperature`` [K]: where the subsea bottles are precharged, for the note of
    the precharge to set on deck.
    """
    floors, basis = minimum_pressures(functions, rwp, candidates, ambient, head_label)
    rows = _all_rows(functions, bottles, floors)
    counted = [r for r in rows if r.bottles_needed is not None]
    top = max(counted, key=lambda r: r.bottles_needed or 0, default=None)
    rows = [r if r is not top else SizingRow(**{**r.__dict__, "governs": True}) for r in rows]
    governing = (
        ""
        if top is None
        else f"{top.label}"
        + (f" at the {top.temperature_label} temperature" if top.temperature_label else "")
    )
    notes = _precharge_notes(bottles)
    if not bottles.bank:  # a Banks row's notes are the caller's (bank_sizing)
        notes += _deck_notes(bottles, ambient, deck_temperature)
    return AccumulatorSizing(
        functions,
        tuple(rows),
        floors["16d3_c"],
        basis,
        governing,
        tuple(notes),
        precharge_optima(functions, bottles, floors),
        (high_temperature_precharge(bottles), *pump_recharge(bottles)),
    )


def _all_rows(
    functions: tuple[SizingFunction, ...],
    b: Bottles,
    floors: dict[str, float | None],
    methods: tuple[str, ...] = tuple(LABELS),
) -> list[SizingRow]:
    boyle = _boyle_rows(functions, b, floors["rp53"], methods)
    return boyle + _annex_c_rows(functions, b, floors, methods)


# --------------------------------------------------------------------------- precharge

# The floor each method discharges to (the key of minimum_pressures' floors).
_FLOOR_OF = {
    "rp53": "rp53",
    "16d2_a": "rp53",
    "16d2_b": "rp53",
    "16d3_b": "16d3_b",
    "16d3_c": "16d3_c",
}
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def _per_bottle(rows: list[SizingRow], methods: tuple[str, ...]) -> float:
    """The worst row's usable fluid per bottle over its demand [1/bottle] (0: none)."""
    ratios = [
        (r.usable_per_bottle or 0.0) / r.functional_volume
        for r in rows
        if r.method in methods and r.functional_volume
    ]
    return min(ratios, default=0.0)


def _maximise(f: Callable[[float], float], lo: float, hi: float, iterations: int = 32) -> float:
    """Golden-section search of a unimodal f on [lo, hi] (to 2e-7 of the span). Each
    method's usable fraction is min(pressure-limited, volume-limited / factor): the first
    rises with the
    precharge, the second falls, so the minimum of them (and of several such) has one
    peak."""
    a, b = lo, hi
    c, d = b - _GOLDEN * (b - a), a + _GOLDEN * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iterations):
        if fc >= fd:
            b, d, fd = d, c, fc
            c = b - _GOLDEN * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + _GOLDEN * (b - a)
            fd = f(d)
    best = (a + b) / 2.0
    return hi if f(hi) >= f(best) else best


def precharge_optima(
    functions: tuple[SizingFunction, ...], b: Bottles, floors: dict[str, float | None]
) -> tuple[PrechargeOptimum, ...]:
    """The precharge needing the fewest bottles, per method and for all together.

    Precharge gauge at the normal temperature, searched between 1 % of the charge and
    the method's minimum pressure (a precharge above it leaves fluid in the bottles that
    the functions cannot use): the cap. ``capped`` says the optimum sits at the cap.
    The combined optimum is capped at the lowest of the methods' caps.
    """
    if b.missing() or b.charge_pressure is None:
        return ()
    groups: dict[str, tuple[str, ...]] = {}
    caps: dict[str, float] = {}
    for method, key in _FLOOR_OF.items():
        floor = floors[key]
        if floor is None:
            continue
        if method.startswith("16d3") and b.missing(three_temperatures=True):
            continue
        groups[method] = (method,)
        charged = b.pump_start() if method == "16d3_c" else b.charge_pressure
        assert charged is not None
        caps[method] = min(floor, (1.0 - 1e-6) * charged)
    if not groups:
        return ()
    groups["combined"] = tuple(m for m in groups)
    caps["combined"] = min(caps.values())
    out = []
    for name, methods in groups.items():
        cap = caps[name]

        def value(p0: float, methods: tuple[str, ...] = methods) -> float:
            trial = replace(b, precharge_pressure=p0)
            return _per_bottle(_all_rows(functions, trial, floors, methods), methods)

        lo = 0.01 * b.charge_pressure
        if not cap > lo:
            continue
        best = _maximise(value, lo, cap)
        rows = _all_rows(functions, replace(b, precharge_pressure=best), floors, methods)
        counts = [r.bottles_needed for r in rows if r.method in methods]
        needed = None if None in counts or not counts else max(counts)  # type: ignore[type-var]
        out.append(
            PrechargeOptimum(
                name,
                "all methods together" if name == "combined" else LABELS[name],
                best,
                cap,
                best >= cap * (1.0 - 1e-6),
                needed,
            )
        )
    return tuple(out)


HIGH_TEMPERATURE_SOURCE = (
    "the precharge at the highest temperature must stay below the rated working pressure "
    "(public ports of the API 16D workbooks check it; secondary)"
)


def high_temperature_precharge(b: Bottles) -> BankCheck:
    """The sealed precharge heated to the high temperature (real nitrogen, constant
    density) against the control system's RWP (the charge pressure). Named as the
    control system's, not the stack's: a 3000 psi control system serves a 10K stack."""
    name = "precharge at the high temperature below the control system's RWP"
    if b.missing(three_temperatures=True):
        missing = ", ".join(b.missing(three_temperatures=True))
        return BankCheck(
            name,
            None,
            b.charge_pressure,
            None,
            "secondary",
            HIGH_TEMPERATURE_SOURCE,
            f"not checked: {missing} not given",
        )
    hot = precharge_at_temperature(
        b.precharge_pressure,  # type: ignore[arg-type]
        b.temperatures[1],  # type: ignore[arg-type]
        b.temperatures[2],  # type: ignore[arg-type]
        real_gas=True,
        atmospheric_pressure=b.atmospheric_pressure,
    )
    rwp = b.charge_pressure
    ok = hot < rwp  # type: ignore[operator]
    parts: Reason = (
        "precharge ",
        Quantity(b.precharge_pressure, "psig"),  # type: ignore[arg-type]
        " at ",
        Quantity(b.temperatures[1], "degC"),  # type: ignore[arg-type]
        " reads ",
        Quantity(hot, "psig"),
        " at ",
        Quantity(b.temperatures[2], "degC"),  # type: ignore[arg-type]
        f", {'below' if ok else 'NOT below'} the control system's RWP, its charge pressure ",
        Quantity(rwp, "psig"),  # type: ignore[arg-type]
        " (real N2, sealed bottle)",
    )
    return BankCheck(
        name, hot, rwp, ok, "secondary", HIGH_TEMPERATURE_SOURCE, reason_text(parts), parts
    )


PUMP_LIMITS = (("pump_flow_all", 15.0 * 60.0, "all pumps"),)
PUMP_LIMITS += (("pump_flow_one_lost", 30.0 * 60.0, "the largest pump system lost"),)
PUMP_SOURCE = (
    "API Std 53 5th ed. 6.3.5 as public sources restate it: precharge to RWP in 15 min "
    "with all pumps, 30 min with one pump system lost (secondary; not confirmed in the "
    "standard's text)"
)


def recharge_volume(b: Bottles) -> float:
    """Fluid [m^3] the pumps put into the installed bank from precharge to charge: real
    nitrogen, isothermal at the normal temperature (the most fluid, so the longest time:
    a gas warmed by the compression reaches the charge pressure with less)."""
    bank = Bank(
        b.precharge_pressure,  # type: ignore[arg-type]
        b.charge_pressure,  # type: ignore[arg-type]
        b.bottle_volume,  # type: ignore[arg-type]
        b.temperatures[1],  # type: ignore[arg-type]
        "real",
        atmospheric_pressure=b.atmospheric_pressure,
    )
    return bank.stored_volume * (b.installed or 0)


def pump_checks(
    flows: Bottles | Supply, volume: float, missing: list[str], suffix: str = ""
) -> tuple[BankCheck, ...]:
    """The time to pump ``volume`` [m^3] at each pump case's flow (``flows``: the Supply
    bank or the Supply sheet), against its limit; "not checked" naming what is missing."""
    out = []
    for key, limit, what in PUMP_LIMITS:
        flow = getattr(flows, key)
        name = f"pump recharge, {what}{suffix}"
        if flow is None or missing:
            gaps = ", ".join(missing + ([f"Supply.{key}"] if flow is None else []))
            out.append(
                BankCheck(
                    name,
                    None,
                    limit,
                    None,
                    "secondary",
                    PUMP_SOURCE,
                    f"not checked: {gaps} not given",
                )
            )
            continue
        t = volume / flow
        ok = t <= limit
        out.append(
            BankCheck(
                name,
                t,
                limit,
                ok,
                "secondary",
                PUMP_SOURCE,
                f"{volume / US_GAL:.1f} gal at {flow / US_GAL * 60.0:.1f} gal/min: "
                f"{t / 60.0:.1f} min, {'within' if ok else 'OVER'} {limit / 60.0:.0f} min",
            )
        )
    return tuple(out)


def pump_recharge(b: Bottles) -> tuple[BankCheck, ...]:
    """Time to pump the installed bank from precharge to charge, per pump case."""
    missing = b.missing() + ([] if b.installed else [b.count_name()])
    return pump_checks(b, 0.0 if missing else recharge_volume(b), missing)


def _precharge_notes(b: Bottles) -> list[Reason]:
    """Annex C: the precharge at the minimum temperature above 25 % of the charge."""
    if b.missing(three_temperatures=True):
        return []
    p0 = b.precharge_pressure + b.atmospheric_pressure  # type: ignore[operator]
    rho0 = nitrogen_property("Dmass", "P", p0, "T", b.temperatures[1])  # type: ignore[arg-type]
    p_low = nitrogen_property("P", "Dmass", rho0, "T", b.temperatures[0])  # type: ignore[arg-type]
    p1 = b.charge_pressure + b.atmospheric_pressure  # type: ignore[operator]
    ok = p_low > PRECHARGE_FLOOR * p1
    word = "above" if ok else "NOT above"
    low = Quantity(p_low - b.atmospheric_pressure, "psig")
    return [
        (
            "Precharge at the low temperature ",
            low,
            f" is {word} 25 % of the charged pressure (Annex C, secondary).",
        )
    ]


def deck_precharge(b: Bottles, deck_temperature: float) -> float:
    """The precharge [Pa gauge] to set on deck so that the sealed bottle reads the entered
    (at-depth) precharge at the normal (seabed) temperature: real nitrogen at constant
    density. The sea head is already in the at-depth value; the deck gauge reads against
    the same one atmosphere."""
    return precharge_at_temperature(
        b.precharge_pressure,  # type: ignore[arg-type]
        b.temperatures[1],  # type: ignore[arg-type]
        deck_temperature,
        real_gas=True,
        atmospheric_pressure=b.atmospheric_pressure,
    )


def _deck_notes(b: Bottles, ambient: float, deck_temperature: float | None) -> list[Reason]:
    """A subsea bank: the floors' sea head, and the precharge to set on deck."""
    if not ambient:
        return []
    out: list[Reason] = [
        (
            "Subsea bank: pressures at depth; every function's own floor includes the sea "
            "head at the stack, ",
            Quantity(ambient, "psi"),
            " (the simulation's hydrostatics).",
        )
    ]
    if deck_temperature is None or b.missing():
        out.append(("Precharge to set on deck: not computed (Supply.deck_temperature not given).",))
        return out
    deck = deck_precharge(b, deck_temperature)
    out.append(
        (
            "Precharge to set on deck at ",
            Quantity(deck_temperature, "degC"),
            ": ",
            Quantity(deck, "psig"),
            ", which reads the entered ",
            Quantity(b.precharge_pressure, "psig"),  # type: ignore[arg-type]
            " at ",
            Quantity(b.temperatures[1], "degC"),  # type: ignore[arg-type]
            " (real N2, sealed bottle; the sea head is in the at-depth value).",
        )
    )
    return out


# --------------------------------------------------------------------------- a build


def _functions(params: Parameters, results: dict[str, Result]) -> tuple[SizingFunction, ...]:
    """The Functions sheet rows in SI, the simulated one completed from the simulation."""
    closes = [results[s].close_volume for s in CLOSING if s in results]
    sim_close = max((v for v in closes if v is not None), default=None)
    opening = results.get(OPENING)
    sim_open = opening.close_volume if opening is not None else None
    sim_ratio = params.cylinder.closing_ratio
    rows = list(params.functions)
    if not any(f.simulated for f in rows):
        name = params.project.function or "simulated function"
        rows.append(
            StackFunction(name, params.project.preventer, simulated=True, source="simulation")
        )
    out = []
    for f in rows:
        close = (
            f.close_volume if f.close_volume is not None else (sim_close if f.simulated else None)
        )
        if close is None:
            continue  # the simulated ram did not close: no volume to size with
        out.append(
            SizingFunction(
                name=f.function,
                kind=f.kind,
                count=f.count,
                close_volume=close,
                open_volume=f.open_volume
                if f.open_volume is not None or not f.simulated
                else sim_open,
                closing_ratio=f.closing_ratio
                if f.closing_ratio is not None or not f.simulated
                else sim_ratio,
                mopflps=f.mopflps,
                well_control=f.well_control,
                simulated=f.simulated,
                source=f.source or ("simulation" if f.simulated else ""),
                rated_pressure=f.rated_pressure,
                closing_pressure=f.closing_pressure,
            )
        )
    return tuple(out)


def sizing_warning(sizing: AccumulatorSizing | None) -> str | None:
    """A build warning when the governing method needs more bottles than installed."""
    out = []
    for s in sizing.sized if sizing else ():
        top = next((r for r in s.rows if r.governs), None)
        if top is None or top.passed is not False:
            continue
        where = f"bank '{s.bank}': " if s.bank else ""
        out.append(
            f"stack accumulator sizing: {where}{top.label} ({top.temperature_label or 'bank'} "
            f"temperature) needs {top.bottles_needed} bottles, {top.bottles_installed} "
            "installed (report 2.5)"
        )
    return "; ".join(out) or None


# --------------------------------------------------------------------------- Banks sheet


@dataclass(frozen=True)
class BankReading:
    """A Banks row's pressures as the sizing uses them: gauge from one atmosphere at the
    bank (subsea: at depth), and what each function's own floor gains there [Pa]."""

    charge: float
    precharge: float | None
    minimum: float | None
    sea: float  # the sea at the bank; 0 at the surface
    floor_head: float
    head_label: str
    temperatures: tuple[float | None, float | None, float | None]  # low, normal, high
    notes: tuple[Reason, ...]
    warnings: tuple[str, ...] = ()


def _p(value: float) -> str:
    return f"{value / PSI:.0f} psi"


def _q(value: float) -> Quantity:
    """A pressure of a Banks row's note, said as results.json's ``_p`` says it."""
    return Quantity(value, "psi")


def bank_reading(bank: BankRow, params: Parameters) -> BankReading:
    """How a Banks row is read (docs/compliance.md, "Sizing on the Banks sheet").

    Surface bank: its pressures as entered. If the stack is subsea, each function's
    floor gains the sea head at the stack less the control-fluid column down to it
    (the fluid column carries the surface pressure down; never below 0: a denser fluid
    is not credited).

    Subsea bank (at the stack, at the sea head S = rho_sw g h): ``charge`` and
    ``minimum_operating_pressure`` are read as pressures above the sea at the bank (a
    subsea engineer's figures: the HPU's, and the minimum above ambient), so at the bank
    they are the entered values + S; the precharge is the value set on deck (docs/
    contract.md): the sealed gas keeps its mass, so at depth it is the deck value at the
    seabed temperature (Gay-Lussac, or real nitrogen at constant density, from
    ``Supply.deck_temperature``), absolute, with no sea head: above the sea it reads the
    deck value less S (the precharge corrected by the sea head). Every function's own
    floor (above the ambient it works in) gains S. The seabed's temperature is stable:
    low = normal = high = the bank's temperature for the Annex C methods.
    """
    sup, fl, pr = params.supply, params.fluid, params.project
    if bank.location != "subsea":
        _, stack_sea = ambient_pressures(params)
        column = hydrostatic_pressure(fl.density, pr.water_depth) if stack_sea else 0.0
        head = max(stack_sea - column, 0.0)
        note: Reason = (f"Bank '{bank.name}' is at the surface: its pressures as entered (gauge).",)
        if stack_sea:
            note += (
                " The stack is subsea: each function's floor gains the sea head at the stack, ",
                _q(stack_sea),
                ", less the control-fluid column down to it, ",
                _q(column),
                ": ",
                _q(head),
                " (a denser fluid's surplus is not credited).",
            )
        notes = (note,)
        temps = (sup.sizing_temperature_low, bank.temperature, sup.sizing_temperature_high)
        return BankReading(
            bank.charge,
            bank.precharge,
            bank.minimum_operating_pressure,
            0.0,
            head,
            "sea head less the fluid column",
            temps,
            notes,
        )
    sea = sea_pressure(pr.water_depth, fl.seawater_density)
    real = bank.gas_model.startswith("real")
    deck = sup.deck_temperature
    warnings: tuple[str, ...] = ()
    precharge = None
    notes: list[Reason] = [
        (
            f"Bank '{bank.name}' is subsea, at the sea head ",
            _q(sea),
            f" ({pr.water_depth:.0f} m of sea water): its charge and minimum operating "
            "pressure are read as above the sea and used at depth + ",
            _q(sea),
            "; every function's own floor gains ",
            _q(sea),
            ".",
        )
    ]
    if bank.precharge is not None:
        if deck is None:
            precharge = bank.precharge
            how: Reason = (
                "Supply.deck_temperature is blank: taken at the seabed temperature, with no "
                "cooling from the deck (a warmer deck leaves less precharge at depth, and "
                "less usable fluid)",
            )
            warnings = (
                f"stack accumulator sizing: subsea bank '{bank.name}': {how[0]}; give "
                "Supply.deck_temperature (report 2.5)",
            )
        else:
            precharge = precharge_at_temperature(
                bank.precharge, deck, bank.temperature, real_gas=real
            )
            how = (
                "set at ",
                Quantity(deck, "degC"),
                " on deck, ",
                _q(precharge),
                " at ",
                Quantity(bank.temperature, "degC"),
                f" ({'real N2' if real else 'ideal gas'}, sealed bottle)",
            )
        notes.append(
            (
                "Precharge ",
                _q(bank.precharge),
                " as set on deck (",
                *how,
                "); the gas is sealed, so at depth it is ",
                _q(precharge),
                " gauge from one atmosphere, ",
                _q(precharge - sea),
                " above the sea (the precharge corrected by the sea head).",
            )
        )
    minimum = bank.minimum_operating_pressure
    t = bank.temperature
    return BankReading(
        bank.charge + sea,
        precharge,
        None if minimum is None else minimum + sea,
        sea,
        sea,
        "sea head",
        (t, t, t),
        tuple(notes),
        warnings,
    )


def bank_usable(bank: BankRow, reading: BankReading) -> float | None:
    """Fluid the bank delivers from charge to its minimum operating pressure (the
    precharge when none is given) by its own gas law [m^3]; None without the bottles."""
    if reading.precharge is None or bank.bottle_volume is None or not bank.bottle_count:
        return None
    gas = Bank(
        reading.precharge,
        reading.charge,
        bank.bottle_volume * bank.bottle_count,
        bank.temperature,
        bank.gas_model,
    )
    floor = reading.minimum if reading.minimum is not None else reading.precharge
    return usable_volume(gas, floor)


def _feeds(params: Parameters) -> dict[str, str]:
    """Function name -> the Banks row its supply names (through its regulator)."""
    stack = params.stack
    if stack is None:
        return {}
    regulators = {r.name: r.bank for r in stack.regulators}
    out = {}
    for f in params.functions:
        supply = f.supply.strip()
        if supply:
            out[f.function.strip()] = regulators.get(supply, supply)
    return out


def bank_bottles(bank: BankRow, reading: BankReading, charge_offset: float = 0.0) -> Bottles:
    """A Banks row's bottles at the pressures and temperatures its reading gives
    (:func:`bank_reading`); ``charge_offset`` the part of the charge the pumps do not make."""
    return Bottles(
        reading.charge,
        reading.precharge,
        bank.bottle_volume,
        bank.bottle_count,
        reading.temperatures,
        bank=bank.name,
        charge_offset=charge_offset,
    )


def _bank_sizing(
    bank: BankRow,
    functions: tuple[SizingFunction, ...],
    params: Parameters,
    shear: tuple[str, float] | None,
) -> AccumulatorSizing:
    reading = bank_reading(bank, params)
    bottles = bank_bottles(bank, reading, charge_offset=reading.sea)
    minimum = f"Banks '{bank.name}' minimum_operating_pressure" + (
        " + sea head" if reading.sea else ""
    )
    candidates: dict[str, float | None] = {minimum: reading.minimum}
    if shear is not None:
        candidates[shear[0]] = shear[1]
    sized = size_stack(
        functions,
        bottles,
        params.project.rated_working_pressure,
        candidates,
        reading.floor_head,
        head_label=reading.head_label,
    )
    notes = reading.notes
    usable = bank_usable(bank, reading)
    if usable is not None:
        floor = reading.minimum if reading.minimum is not None else reading.precharge
        law = " = V0 P0 (1/P1 - 1/P2), absolute pressures" if bank.gas_model == "isothermal" else ""
        notes += (
            (
                f"By its own gas law ({bank.gas_model}) the bank delivers ",
                Quantity(usable, "gal"),
                " from ",
                _q(reading.charge),
                " down to ",
                _q(floor),
                f" (gauge at the bank){law}.",
            ),
        )
    if bank.location == "subsea":
        notes += (("Seabed temperature: the Annex C methods run at the one temperature.",),)
    checks = tuple(c for c in sized.bank_checks if not c.name.startswith("pump recharge"))
    return replace(
        sized,
        notes=notes + sized.notes,
        bank_checks=checks,
        bank=bank.name,
        location=bank.location,
        charge_pressure=reading.charge,
        precharge_pressure=reading.precharge,
        bank_minimum_pressure=reading.minimum,
        sea_pressure=reading.sea,
        floor_head=reading.floor_head,
        usable_volume=usable,
        warnings=reading.warnings,
    )


def _pump_checks_total(params: Parameters, banks: list[BankRow]) -> tuple[BankCheck, ...]:
    """The pump recharge of every accumulator bank together (the pumps charge them all):
    the Supply sheet's pump flows against the sum of the banks' recharge volumes."""
    sup = params.supply
    volume, missing = 0.0, []
    for b in banks:
        bottles = bank_bottles(b, bank_reading(b, params))
        gaps = bottles.missing() + ([] if b.bottle_count else [bottles.count_name()])
        if gaps:
            missing += gaps
            continue
        volume += recharge_volume(bottles)
    return pump_checks(sup, volume, missing, " (every accumulator bank)")


def _shear_candidate(shear: ShearCheck | None) -> tuple[str, float] | None:
    selected = [r for r in shear.rows if r.selected] if shear is not None else []
    if not selected or selected[0].regulator_pressure_needed is None:
        return None
    return f"shear requirement ({selected[0].label})", selected[0].regulator_pressure_needed


def sizing_by_bank(
    params: Parameters, results: dict[str, Result], shear: ShearCheck | None
) -> AccumulatorSizing:
    """One sizing per accumulator bank of the Banks sheet, each on the functions its
    Functions rows assign to it (their supply, through a regulator or directly); the
    simulated function's bank also carries the shear requirement. The returned object
    lists every function and names each bank's governing method; its ``banks`` hold the
    tables."""
    assert params.stack is not None
    functions = _functions(params, results)
    feeds = _feeds(params)
    accumulators = [b for b in params.stack.banks if b.kind == "accumulator"]
    sized = []
    for bank in accumulators:
        on_it = tuple(f for f in functions if feeds.get(f.name.strip()) == bank.name)
        own = any(f.simulated for f in on_it)
        sized.append(_bank_sizing(bank, on_it, params, _shear_candidate(shear) if own else None))
    notes: list[Reason] = []
    regulated = [b.name for b in params.stack.banks if b.kind != "accumulator"]
    if regulated:
        notes.append(
            (
                "Regulated sources hold their pressure at any flow, so they are not sized: "
                + ", ".join(f"'{n}'" for n in regulated)
                + ".",
            )
        )
    names = {b.name for b in accumulators}
    off = [f.name for f in functions if feeds.get(f.name.strip()) not in names]
    if off:
        notes.append(
            (
                "Not sized on an accumulator bank (no supply, or a regulated one): "
                + ", ".join(off)
                + ".",
            )
        )
    governing = "; ".join(f"bank '{b.bank}': {b.governing or 'none computed'}" for b in sized)
    return AccumulatorSizing(
        functions,
        (),
        None,
        "per bank (Banks sheet)",
        governing,
        tuple(notes),
        (),
        _pump_checks_total(params, accumulators),
        banks=tuple(sized),
        warnings=tuple(w for b in sized for w in b.warnings),
    )


def stack_sizing(
    params: Parameters, results: dict[str, Result], shear: ShearCheck | None
) -> AccumulatorSizing | None:
    """The sizing table of a build; None without a Functions sheet (nothing to size).
    With an accumulator bank on the Banks sheet, each bank is sized on its own functions
    (:func:`sizing_by_bank`); the Supply sheet's bank is then not the stack's."""
    if not params.functions:
        return None
    stack = params.stack
    if stack is not None and any(b.kind == "accumulator" for b in stack.banks):
        return sizing_by_bank(params, results, shear)
    sup = params.supply
    bottles = Bottles(
        sup.accumulator_charge_pressure,
        sup.accumulator_precharge_pressure,
        sup.bottle_volume,
        sup.bottle_count or None,
        (sup.sizing_temperature_low, sup.precharge_temperature, sup.sizing_temperature_high),
        pump_flow_all=sup.pump_flow_all,
        pump_flow_one_lost=sup.pump_flow_one_lost,
    )
    candidates: dict[str, float | None] = {
        "Supply.minimum_operating_pressure": sup.minimum_operating_pressure
    }
    selected = [r for r in shear.rows if r.selected] if shear is not None else []
    if selected:
        candidates[f"shear requirement ({selected[0].label})"] = selected[
            0
        ].regulator_pressure_needed
    _, ambient = ambient_pressures(params)  # the sea at a subsea stack, else 0
    return size_stack(
        _functions(params, results),
        bottles,
        params.project.rated_working_pressure,
        candidates,
        ambient,
        sup.deck_temperature,
    )
