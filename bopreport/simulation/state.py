"""The physical state of one function and its circuit between steps (docs/model.md,
"Steps and start states").

:class:`State` is what one step hands to the next: the ram, both chambers, the flow
and the SPM-valve-end pressure of each line, named by the physical line (the close
line stays the close line in an opening), the fluid the source has delivered, and the
bank's gas state. It is the one place that knows how those names map onto an
operation's state vector, where the function lines swap places (:mod:`.model`: in a
close the pressurised line *b* is the close line and the return line *c* the open
line; in an opening the other way round, with flows in the operation's direction):

==================  ============================  ============================
record              close (model slot)            open (model slot)
==================  ============================  ============================
Q_supply            Q_a                           Q_a
Q_close             Q_b                           -Q_c
Q_open              Q_c                           -Q_b
Q_vent              Q_d                           Q_d
p_spm_supply        p_U                           p_U
p_spm_close         p_U (no supply line: p_src)   p_D (no vent line: p_vent)
p_spm_open          p_D (no vent line: p_vent)    p_U (no supply line: p_src)
p_spm_vent          p_D                           p_D
==================  ============================  ============================

Flows are the inertial flows of the line columns, positive in the lines' nominal
directions (supply -> close chamber, open chamber -> vent: those of the ``Q_`` output
series). Pressures are gauge [Pa].

The SPM valve switches at a step's command. The lumped node on each side of the valve
holds half of each line that meets there (``U``: supply and pressurised line, ``D``:
return and vent line), and the halves that meet change with the operation; the node's
pressure at the switch is the one that holds the fluid the halves held
(:func:`mixed_pressure`), so the switch neither creates nor loses fluid and what the
source delivers afterwards is counted by ``V_src``, the bank's account. Nothing here imports the
model: the mapping reads its slots through :class:`StateSlots`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from bopreport.hydraulics.aeration import compliance_integral
from bopreport.hydraulics.gas import BankCurve


@dataclass(frozen=True)
class BankState:
    """Gas side of an accumulator bank after it has delivered ``fluid_drawn``.

    fluid_drawn : fluid delivered since the bank was charged [m^3]
    gas_pressure : gauge gas pressure [Pa] (the bank curve: the gas law, and the
        collapse of an emptied bank)
    gas_temperature : gas temperature [K] by the bank's gas law (the charge
        temperature for the isothermal laws); for the thermal law a state of the ODE,
        which relaxes toward the wall's temperature between steps
        (:meth:`BankCurve.relaxed <bopreport.hydraulics.gas.BankCurve.relaxed>`; the
        other laws exchange no heat between steps)
    """

    fluid_drawn: float
    gas_pressure: float
    gas_temperature: float


@dataclass(frozen=True)
class State:
    """State of a function and its circuit at the end of a step, in physical names.

    x, v : ram travel from fully open [m] and velocity [m/s]
    p_close_chamber, p_open_chamber : chamber pressures [Pa]
    Q_supply, Q_close, Q_open, Q_vent : inertial line flows [m^3/s], positive supply ->
        close chamber and open chamber -> vent; None for an empty supply or vent line
    p_spm_supply, p_spm_close, p_spm_open, p_spm_vent : pressure at the SPM-valve end of
        each line [Pa]; None for an empty supply or vent line
    delivered : fluid the source has delivered since the first step's start [m^3]
    bank : the accumulator bank's state; None for a regulated supply
    z : LuGre bristle deflection [m]; None for the other friction laws
    """

    x: float
    v: float
    p_close_chamber: float
    p_open_chamber: float
    Q_supply: float | None
    Q_close: float
    Q_open: float
    Q_vent: float | None
    p_spm_supply: float | None
    p_spm_close: float
    p_spm_open: float
    p_spm_vent: float | None
    delivered: float
    bank: BankState | None = None
    z: float | None = None

    @classmethod
    def from_model(cls, model: StateSlots, y: np.ndarray) -> State:
        """The state an operation's model reaches at state vector ``y``."""
        s = [float(u) for u in y]
        a, d = model.la is not None, model.ld is not None
        Vs = s[model.iVs]
        T = s[model.iT] if model.iT >= 0 else None  # the thermal gas law's temperature
        p_src = model.source_pressure(Vs, s[model.iQsrc], T)[0]  # at the flow out of it
        p_pressurised = s[model.ipU] if a else p_src  # the pressurised line's SPM end
        p_return = s[model.ipD] if d else model.p_vent
        Qb, Qc = s[model.iQb], s[model.iQc]
        if model.closing:
            Q_close, Q_open, p_close, p_open = Qb, Qc, p_pressurised, p_return
        else:
            Q_close, Q_open, p_close, p_open = -Qc, -Qb, p_return, p_pressurised
        return cls(
            x=s[0],
            v=s[1],
            p_close_chamber=s[2],
            p_open_chamber=s[3],
            Q_supply=s[model.iQa] if a else None,
            Q_close=Q_close,
            Q_open=Q_open,
            Q_vent=s[model.iQd] if d else None,
            p_spm_supply=s[model.ipU] if a else None,
            p_spm_close=p_close,
            p_spm_open=p_open,
            p_spm_vent=s[model.ipD] if d else None,
            delivered=Vs,
            bank=None if model.bank is None else bank_state(model.bank, Vs, T),
            z=s[model.iz] if model.iz >= 0 else None,
        )

    @classmethod
    def at_rest(
        cls, model: RestSlots, delivered: float = 0.0, gas_temperature: float | None = None
    ) -> State:
        """Rest of ``model``'s function before its command, on a source that has
        already delivered ``delivered`` [m^3]: the ram at its start stop, both function
        lines vented, the supply line at the regulator's outlet pressure for that bank
        state, and the bank's gas state after that draw. A sequence's function that no
        earlier step moved starts here, on the bank the earlier steps left
        (``delivered = 0`` is the model's own rest, the one-function start).
        ``gas_temperature`` [K]: the thermal gas law's (None: the charge temperature)."""
        if not delivered >= 0.0:
            raise ValueError(f"fluid delivered must be >= 0 m^3, got {delivered!r}")
        return cls.from_model(model, model.rest_vector(delivered, gas_temperature))

    def to_vector(self, model: StateSlots) -> np.ndarray:
        """This state as the initial state vector of ``model``'s operation.

        Raises ValueError when the state does not fit the model's circuit (a supply or
        vent line, a bank, a LuGre state present in one and not the other).
        """
        self._check_fits(model)
        y = np.zeros(model.n)
        y[0], y[1] = self.x, self.v
        y[2], y[3] = self.p_close_chamber, self.p_open_chamber
        if model.closing:
            y[model.iQb], y[model.iQc] = self.Q_close, self.Q_open
            p_b, p_c = self.p_spm_close, self.p_spm_open
        else:
            y[model.iQb], y[model.iQc] = -self.Q_open, -self.Q_close
            p_b, p_c = self.p_spm_open, self.p_spm_close
        beta, air = model.beta, model.air
        if model.la is not None:
            assert self.Q_supply is not None and self.p_spm_supply is not None
            y[model.iQa] = self.Q_supply
            parts = ((model.la.volume, self.p_spm_supply), (model.lb.volume, p_b))
            y[model.ipU] = mixed_pressure(parts, beta, air)
        if model.ld is not None:
            assert self.Q_vent is not None and self.p_spm_vent is not None
            y[model.iQd] = self.Q_vent
            parts = ((model.lc.volume, p_c), (model.ld.volume, self.p_spm_vent))
            y[model.ipD] = mixed_pressure(parts, beta, air)
        y[model.iVs] = self.delivered
        y[model.iVin] = 0.0  # the fluid into this step's pressurised chamber
        if model.iz >= 0:
            y[model.iz] = self.z
        if model.iT >= 0:
            assert self.bank is not None  # _check_fits
            y[model.iT] = self.bank.gas_temperature
        return y

    def _check_fits(self, model: StateSlots) -> None:
        for what, here, there in (
            ("a supply line", self.Q_supply is not None, model.la is not None),
            ("a vent line", self.Q_vent is not None, model.ld is not None),
            ("an accumulator bank", self.bank is not None, model.bank is not None),
            ("a LuGre friction state", self.z is not None, model.iz >= 0),
        ):
            if here != there:
                state, model_has = ("has", "lacks") if here else ("lacks", "has")
                raise ValueError(f"the start state {state} {what}, the model {model_has} it")
        if self.bank is not None and model.bank is not None:
            T = self.bank.gas_temperature if model.iT >= 0 else None
            p = model.bank.pressure_at(self.delivered, T)[0]
            if not math.isclose(p, self.bank.gas_pressure, rel_tol=1e-9, abs_tol=1.0):
                raise ValueError(
                    f"the start state's bank pressure {self.bank.gas_pressure:.6g} Pa is not"
                    f" this bank's {p:.6g} Pa after {self.delivered:.6g} m^3: another bank"
                )


class StateSlots(Protocol):
    """What :class:`State` reads of an operation's model (``simulation.model.Model``)."""

    closing: bool
    n: int
    la: _Line | None
    lb: _Line
    lc: _Line
    ld: _Line | None
    iQa: int
    iQb: int
    iQc: int
    iQd: int
    iQsrc: int  # the flow state of the line leaving the regulator
    ipU: int
    ipD: int
    iVs: int
    iVin: int
    iz: int
    iT: int  # the thermal gas law's temperature state; -1 for the other laws
    p_vent: float
    beta: float
    air: float
    bank: BankCurve | None

    def source_pressure(
        self, V_src: float, q: float = 0.0, T_gas: float | None = None
    ) -> tuple[float, float]: ...


class RestSlots(StateSlots, Protocol):
    """A model that can give its rest state vector on a source that has delivered some
    fluid already (``simulation.model.Model.rest_vector``)."""

    def rest_vector(self, delivered: float, T_gas: float | None = None) -> np.ndarray: ...


class _Line(Protocol):
    volume: float


def bank_state(
    curve: BankCurve, fluid_drawn: float, gas_temperature: float | None = None
) -> BankState:
    """The bank's gas state after delivering ``fluid_drawn`` [m^3] from charge.

    Pressure from the bank curve the ODE uses; temperature by the bank's gas law from
    the charge state (V1, T): polytropic ``T (V1 / V)^(n - 1)`` (n = 1 isothermal),
    real gas isothermal ``T``, real gas isentropic ``T(rho, s1)`` (CoolProp), at the gas
    volume ``V = V1 + fluid_drawn`` (at most the bottles' V0). The thermal law's
    temperature is a state, ``gas_temperature`` [K] (required for it, unused otherwise).
    """
    if curve.thermal:
        if gas_temperature is None:
            raise ValueError("the thermal gas law's bank state needs its gas temperature")
        p = curve.pressure_at(fluid_drawn, gas_temperature)[0]
        return BankState(fluid_drawn, p, gas_temperature)
    bank = curve.bank
    V = min(max(curve.V1 + fluid_drawn, 0.05 * curve.V1), curve.V0)
    if bank.law.real_gas and bank.law.adiabatic:
        T = bank.gas_property("T", "Dmass", bank.gas_mass / V, "Smass", bank.charge_entropy)
    elif bank.is_real_gas:
        T = bank.temperature
    else:
        T = bank.temperature * (curve.V1 / V) ** (curve.n - 1.0)
    return BankState(fluid_drawn, curve.pressure(fluid_drawn)[0], T)


def mixed_pressure(parts: tuple[tuple[float, float], ...], beta: float, air: float) -> float:
    """Pressure [Pa] of one node made of volumes ``(V_i, p_i)`` joined at once, that holds
    the fluid they held.

    A node of volume V takes in ``V dG`` of fluid as its pressure rises by dp, G =
    integral dp / beta_eff (:func:`~bopreport.hydraulics.aeration.compliance_integral`,
    the law of the model's nodes, which count fluid by volume as the source does), so
    ``G(p) sum V_i = sum V_i G(p_i)``: with a constant modulus the volume-weighted mean
    pressure. G increases with p: the root lies between the smallest and largest p_i.
    """
    ps = [p for _, p in parts]
    lo, hi = min(ps), max(ps)
    if lo == hi:
        return lo

    def G(p: float) -> float:
        return float(compliance_integral(p, beta, air))

    from scipy.optimize import brentq  # here: the report imports this module, not scipy

    volume = sum(V for V, _ in parts)
    target = sum(V * G(p) for V, p in parts) / volume
    # G is monotone, so the root is bracketed by the extreme pressures: Brent's method to
    # 1e-12 of the pressure scale
    tol = 1.0e-12 * max(abs(lo), abs(hi), 1.0e5)
    return float(brentq(lambda p: G(p) - target, lo, hi, xtol=tol))
