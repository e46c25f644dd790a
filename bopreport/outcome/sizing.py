"""The accumulator as typed objects: the bank check of one function, the stack's sizing by
every method, and the 30 CFR 250.731(a)(4)/(5) quantities. SI throughout.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from bopreport.simulation.findings import Finding, Reason


@dataclass(frozen=True)
class AccumulatorCheck:
    """Whether a bank can deliver the function's volume and keep its pressure.

    Pressures gauge [Pa], volumes [m^3]. ``required_pressure`` is the higher of the
    minimum operating pressure and precharge + ``precharge_margin``; the check passes
    when the pressure left after delivering ``required_volume`` is at or above it.
    """

    gas_model: str
    required_volume: float
    usable_volume: float  # down to required_pressure
    stored_volume: float  # all control fluid (liquid, not gas) in the bank at charge
    pressure_after: float | None  # None: the bank empties first
    minimum_operating_pressure: float
    precharge_pressure: float
    precharge_margin: float
    charge_pressure: float
    passed: bool
    message: str = ""
    # the bank pressure the simulated function itself needs (its shear or break-away
    # requirement at the regulator, plus the regulator's drop), and what it is
    function_pressure: float = 0.0
    function_basis: str = ""

    @property
    def required_pressure(self) -> float:
        return max(
            self.minimum_operating_pressure,
            self.precharge_pressure + self.precharge_margin,
            self.function_pressure,
        )

    def finding(self) -> Finding:
        """The check as a typed record (its words: text.findings "accumulator_check")."""
        values = {
            "required": self.required_volume,
            "usable": self.usable_volume,
            "stored": self.stored_volume,
            "required_pressure": self.required_pressure,
            "passed": 1.0 if self.passed else 0.0,
        }
        if self.pressure_after is not None:
            values["after"] = self.pressure_after
        # the function's own need is named when it governs the required pressure
        basis = self.function_basis and self.function_pressure >= self.required_pressure
        parts = (self.function_basis,) if basis else ()
        return Finding("accumulator_check", where=self.gas_model, parts=parts, values=values)

    @property
    def volume_margin(self) -> float | None:
        """(usable - required) / usable [-], like the time margin; None if nothing is usable."""
        if self.usable_volume <= 0.0:
            return None
        return (self.usable_volume - self.required_volume) / self.usable_volume

    def to_dict(self) -> dict[str, Any]:
        return {
            "gas_model": self.gas_model,
            "required_volume_m3": self.required_volume,
            "usable_volume_m3": self.usable_volume,
            "stored_volume_m3": self.stored_volume,
            "pressure_after_pa": self.pressure_after,
            "required_pressure_pa": self.required_pressure,
            "minimum_operating_pressure_pa": self.minimum_operating_pressure,
            "precharge_pressure_pa": self.precharge_pressure,
            "precharge_margin_pa": self.precharge_margin,
            "charge_pressure_pa": self.charge_pressure,
            "function_pressure_pa": self.function_pressure,
            "function_basis": self.function_basis,
            "volume_margin": self.volume_margin,
            "pass": self.passed,
            "message": self.message,
        }


@dataclass(frozen=True)
class RegulatoryRow:
    """30 CFR 250.731(a)(4)/(5) for one closing scenario: fluid volumes to close, seal
    and open [m^3] and the regulator settings found for a seal [Pa]; None: not reached."""

    scenario: str
    close_volume: float | None  # into the close chamber, command to rams meeting
    seal_volume: float | None  # into the close chamber, command to seal-off
    open_volume: float | None  # into the open chamber, the opening scenario
    seal_pressure: float | None  # close-chamber pressure counted as sealed
    minimum_regulator_pressure: float | None  # lowest set point sealing within the limit
    quasi_static_pressure: float | None  # eq. 48/49 requirement at the operating flow
    governing_limit: float | None  # [s]

    def to_dict(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            "close_volume_m3": self.close_volume,
            "seal_volume_m3": self.seal_volume,
            "open_volume_m3": self.open_volume,
            "seal_pressure_pa": self.seal_pressure,
            "minimum_regulator_pressure_pa": self.minimum_regulator_pressure,
            "quasi_static_pressure_pa": self.quasi_static_pressure,
            "governing_limit_s": self.governing_limit,
        }


@dataclass(frozen=True)
class RegulatoryQuantities:
    """The quantities 30 CFR 250.731(a)(4)/(5) asks a BOP's documentation to state."""

    # [Pa] the bore pressure at the ram the rows were simulated at: Well.masp when given,
    # else the workbook's well pressure, standing in for the MASP (``masp`` None)
    well_pressure: float
    rows: tuple[RegulatoryRow, ...]
    note: str = ""
    masp: float | None = None  # [Pa] Well.masp; None: blank on the workbook

    def to_dict(self) -> dict[str, Any]:
        return {
            "well_pressure_pa": self.well_pressure,
            "rows": [r.to_dict() for r in self.rows],
            "note": self.note,
            "masp_pa": self.masp,
            "pressure_basis": "Well.well_pressure" if self.masp is None else "Well.masp",
        }


@dataclass(frozen=True)
class SizingFunction:
    """One function on the bank, as the sizing used it (SI)."""

    name: str
    kind: str
    count: int
    close_volume: float  # per unit [m^3]
    open_volume: float | None
    closing_ratio: float | None
    mopflps: float | None  # [Pa]
    well_control: bool
    simulated: bool
    source: str
    rated_pressure: float | None = None  # [Pa] the function's own; None: the stack's
    closing_pressure: float | None = None  # [Pa]

    def to_dict(self) -> dict[str, Any]:
        return {
            "function": self.name,
            "kind": self.kind,
            "count": self.count,
            "close_volume_m3": self.close_volume,
            "open_volume_m3": self.open_volume,
            "closing_ratio": self.closing_ratio,
            "mopflps_pa": self.mopflps,
            "well_control": self.well_control,
            "simulated": self.simulated,
            "source": self.source,
            "rated_pressure_pa": self.rated_pressure,
            "closing_pressure_pa": self.closing_pressure,
        }


@dataclass(frozen=True)
class SizingRow:
    """One method (at one temperature) of the stack's accumulator sizing.

    ``bottles_needed`` is None when an input is missing (``missing`` names it) or the
    method cannot deliver at all at these pressures (``message`` says why).
    """

    method: str  # "rp53" | "16d2_a" | "16d2_b" | "16d3_b" | "16d3_c"
    label: str
    source: str
    evidence: str  # "primary" | "secondary" | "none"
    temperature: float | None  # [K]
    temperature_label: str  # "low" | "normal" | "high" | ""
    gas_law: str
    charged_pressure: float | None  # [Pa] gauge
    minimum_pressure: float | None  # [Pa] gauge
    functional_volume: float | None  # [m^3] the volume the method starts from
    design_factor: str
    usable_per_bottle: float | None  # [m^3] after the design factor
    required_gas_volume: float | None  # [m^3] nominal gas volume the method needs
    bottles_needed: int | None
    bottles_installed: int | None
    governs: bool = False
    missing: tuple[str, ...] = ()
    message: str = ""
    limited_by: str = ""  # "pressure" | "volume": the branch of the usable fraction that governed
    factor_applied: float | None = None  # the design factor on that branch

    @property
    def passed(self) -> bool | None:
        if self.bottles_needed is None or self.bottles_installed is None:
            return None
        return self.bottles_installed >= self.bottles_needed

    def to_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "label": self.label,
            "source": self.source,
            "evidence": self.evidence,
            "temperature_k": self.temperature,
            "temperature_label": self.temperature_label,
            "gas_law": self.gas_law,
            "charged_pressure_pa": self.charged_pressure,
            "minimum_pressure_pa": self.minimum_pressure,
            "functional_volume_m3": self.functional_volume,
            "design_factor": self.design_factor,
            "limited_by": self.limited_by,
            "factor_applied": self.factor_applied,
            "usable_per_bottle_m3": self.usable_per_bottle,
            "required_gas_volume_m3": self.required_gas_volume,
            "bottles_needed": self.bottles_needed,
            "bottles_installed": self.bottles_installed,
            "pass": self.passed,
            "governs": self.governs,
            "missing": list(self.missing),
            "message": self.message,
        }


@dataclass(frozen=True)
class PrechargeOptimum:
    """The precharge (gauge [Pa], at the normal temperature) that needs the fewest bottles
    by one method, or by all together (``method`` "combined"), capped at the minimum
    pressure the method discharges to."""

    method: str
    label: str
    precharge: float
    cap: float
    capped: bool
    bottles_needed: int | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "label": self.label,
            "precharge_pa": self.precharge,
            "cap_pa": self.cap,
            "capped": self.capped,
            "bottles_needed": self.bottles_needed,
        }


@dataclass(frozen=True)
class BankCheck:
    """A check on the bank itself (precharge at the high temperature, pump recharge)."""

    name: str
    value: float | None  # the quantity checked [SI]
    limit: float | None  # [SI]
    passed: bool | None  # None: not checked (``message`` says which input is missing)
    evidence: str
    source: str
    message: str  # results.json's words for ``parts`` where it has them
    # the message as composed, with its pressures and temperatures typed (the report
    # says them in its units); () for a message with none
    parts: Reason = ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "value": self.value,
            "limit": self.limit,
            "pass": self.passed,
            "evidence": self.evidence,
            "source": self.source,
            "message": self.message,
        }


@dataclass(frozen=True)
class AccumulatorSizing:
    """The stack's accumulator sizing by every method, side by side."""

    functions: tuple[SizingFunction, ...]
    rows: tuple[SizingRow, ...]
    minimum_pressure: float | None  # [Pa] the governing minimum operating pressure
    minimum_pressure_basis: str  # which candidate governed it
    governing: str  # label of the governing row, "" when none could be computed
    # words and typed quantities (text.findings.reason_text says them)
    notes: tuple[Reason, ...] = ()
    precharge_optima: tuple[PrechargeOptimum, ...] = ()
    bank_checks: tuple[BankCheck, ...] = ()
    # sized on a Banks row (docs/compliance.md, "Sizing on the Banks sheet"): its name,
    # location, the pressures used (gauge from one atmosphere at the bank), what each
    # function's own floor gained (the sea head, or for a surface bank of a subsea
    # stack the sea head less the control-fluid column), and the fluid the bank
    # delivers from charge to its minimum by its own gas law; "" / None on the Supply
    # sheet's sizing
    bank: str = ""
    location: str = ""
    charge_pressure: float | None = None
    precharge_pressure: float | None = None  # at the bank (subsea: at depth)
    bank_minimum_pressure: float | None = None
    sea_pressure: float = 0.0  # [Pa] the sea at the bank (0 at the surface)
    floor_head: float = 0.0  # [Pa]
    usable_volume: float | None = None  # [m^3] the bank's gas law, charge to its minimum
    # with a Banks sheet: one sizing per accumulator bank (this object then summarises)
    banks: tuple[AccumulatorSizing, ...] = ()
    warnings: tuple[str, ...] = ()  # build warnings (results.json warnings[], page 1)

    def to_dict(self, *, say: Callable[[Reason], str]) -> dict[str, Any]:
        """results.json ``accumulator_sizing``; ``say`` the notes' words in SI (the text
        package's reason_text: this layer makes no sentences of its quantities)."""
        out = {
            "functions": [f.to_dict() for f in self.functions],
            "methods": [r.to_dict() for r in self.rows],
            "minimum_pressure_pa": self.minimum_pressure,
            "minimum_pressure_basis": self.minimum_pressure_basis,
            "governing": self.governing,
            "notes": [say(n) for n in self.notes],
            "precharge_optima": [o.to_dict() for o in self.precharge_optima],
            "bank_checks": [c.to_dict() for c in self.bank_checks],
        }
        if self.bank:
            out |= {
                "bank": self.bank,
                "location": self.location,
                "charge_pressure_pa": self.charge_pressure,
                "precharge_pressure_pa": self.precharge_pressure,
                "bank_minimum_pressure_pa": self.bank_minimum_pressure,
                "sea_pressure_pa": self.sea_pressure,
                "floor_head_pa": self.floor_head,
                "usable_m3": self.usable_volume,
            }
        if self.banks:
            out["banks"] = [b.to_dict(say=say) for b in self.banks]
        return out

    @property
    def sized(self) -> tuple[AccumulatorSizing, ...]:
        """The sizings that carry methods: the banks' with a Banks sheet, else this one."""
        return self.banks or (self,)
