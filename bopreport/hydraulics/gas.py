"""Nitrogen in an accumulator bank: the one gas model of the bank, and its curve for the ODE.

A bank of ``N`` bottles of nominal gas volume ``V_b`` is precharged with nitrogen
alone to ``p0`` (filling ``V0 = N V_b``), then pumped up with fluid to the charge
pressure ``p1`` at the same temperature (slow, isothermal), leaving the gas volume
``V1``. During a function the gas expands as fluid ``V_d`` leaves the bank,
``V = V1 + V_d``, according to the gas law ``Supply.gas_model``, one :class:`GasLaw`
record each in :data:`GAS_LAWS` (ideal or real nitrogen; isothermal or adiabatic
discharge): ideal isothermal p V = const (Boyle); ideal adiabatic p V^n = const,
n = 1.4 (or ``polytropic_exponent``); real isothermal p = p(rho, T), rho = m / V; real
isentropic p = p(rho, s1), s1 = s(p1, T); ``thermal``: the ideal gas whose temperature
is a state that exchanges heat with the bottle wall through a thermal time constant tau
(Pourmovahed and Otis 1990; :func:`thermal_pressure`, :func:`gas_temperature_rate`).

:class:`Bank` defines that state once (precharge, gas mass, charge, the discharge law)
with exact CoolProp calls; the accumulator sizing (``bopreport.compliance.accumulator``)
uses it directly, and the ODE's :class:`BankCurve` is built from the same :class:`Bank`.
Gas laws use absolute pressure; inputs and outputs here are gauge
(``p_abs = p_gauge + atmospheric_pressure``, 101325 Pa unless a published example needs
another) unless a name says ``_abs``. Volumes in m^3, temperatures in K.

The real-gas models call CoolProp (HEOS, Span et al. 2000) only while building a
:class:`BankCurve`: the right-hand side evaluates a monotone cubic (PCHIP) fit of
ln p against ln V on a uniform grid, which is exact for a polytropic law and within
about 1e-6 of CoolProp for nitrogen (tests/test_gas.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np

from bopreport.constants import P_ATM
from bopreport.hydraulics.correlation import Correlation
from bopreport.hydraulics.scalar import bank_gas_pressure_abs, bank_pressure, smoothstep

NITROGEN_GAMMA = 1.4  # ratio of specific heats of nitrogen as an ideal diatomic gas [-]
_FLUID = "Nitrogen"  # CoolProp name; HEOS equation of state (Span et al. 2000)


@dataclass(frozen=True)
class GasLaw:
    """One gas law of the bank (a ``Supply.gas_model`` choice): what it is and where from.

    The two flags and the fluid are the whole of its behaviour: :class:`Bank` evaluates
    an ideal (polytropic) or a real-nitrogen (CoolProp ``fluid``) state, and an
    isothermal or an adiabatic (polytropic n > 1 for the ideal gas, isentropic for the
    real one) discharge; the ODE's :class:`BankCurve` follows the bank (closed form or a
    fit through its exact points).
    """

    name: str  # the Supply.gas_model choice
    label: str  # short words for tables ("ideal gas, isothermal")
    record: str  # the correlation's name (Author_Year style where there is one)
    description: str
    source: str
    real_gas: bool  # real nitrogen (CoolProp, ``fluid``), else ideal gas
    adiabatic: bool  # discharge without heat exchange, else at the bank temperature
    # the accumulator check sizes the bank with this law in every report, beside the
    # workbook's own gas_model
    always_sized: bool = True
    # the CoolProp fluid of a real-gas law ("backend::name"; the bare name is HEOS)
    fluid: str = _FLUID
    # the gas temperature is a state of the ODE that exchanges heat with the bottle wall
    # through Supply.gas_time_constant (the ``thermal`` law); the static curve of such a
    # law (Bank.pressure_abs_at, the sizing) is its no-heat limit, ``adiabatic``
    heat_exchange: bool = False

    @property
    def correlation(self) -> Correlation:
        """The record the model lists in ``Result.correlations`` when the law is used."""
        return Correlation(self.record, self.description, self.source)


_SPAN = "Span, R. et al. (2000), J. Phys. Chem. Ref. Data 29(6) 1361-1433"
GAS_LAWS: dict[str, GasLaw] = {
    g.name: g
    for g in (
        GasLaw(
            "isothermal",
            "ideal gas, isothermal",
            "Boyle",
            "Nitrogen, ideal gas, isothermal: p V = const (Boyle)",
            "Thesis eq. 46",
            real_gas=False,
            adiabatic=False,
        ),
        GasLaw(
            "adiabatic",
            "ideal gas, adiabatic",
            "polytropic",
            "Nitrogen, ideal gas, polytropic: p V^n = const (n: Supply.polytropic_exponent, 1.4)",
            "Thesis eq. 46",
            real_gas=False,
            adiabatic=True,
        ),
        GasLaw(
            "real",
            "real N2, isothermal",
            "Span_2000_isothermal",
            "Nitrogen, real gas, isothermal, CoolProp HEOS",
            _SPAN,
            real_gas=True,
            adiabatic=False,
        ),
        GasLaw(
            "real_adiabatic",
            "real N2, isentropic",
            "Span_2000_isentropic",
            "Nitrogen, real gas, isentropic, CoolProp HEOS",
            _SPAN,
            real_gas=True,
            adiabatic=True,
            always_sized=False,  # sized only when the workbook chooses it
        ),
        GasLaw(
            "thermal",
            "ideal gas, thermal time constant",
            "Pourmovahed_Otis_1990",
            "Nitrogen, ideal gas, temperature a state: dT/dt = (T_wall - T)/tau"
            " - (gamma - 1) T q / V (tau: Supply.gas_time_constant; sized by its"
            " adiabatic limit)",
            "Pourmovahed, A., Otis, D. R. (1990), ASME J. Dyn. Sys. Meas. Control 112(1) 116-121",
            real_gas=False,
            adiabatic=True,  # its static curve (sizing): the no-heat limit
            always_sized=False,
            heat_exchange=True,
        ),
    )
}
EXHAUST_WIDTH = 0.01  # fraction of V0 over which an emptied bank's pressure collapses [-]


def polytropic_pressure(V: float, p1_abs: float, V1: float, n: float) -> float:
    r"""Absolute pressure after a polytropic change, :math:`p = p_1 (V_1/V)^n` [Pa].

    Parameters
    ----------
    V : float
        Gas volume [m^3]
    p1_abs : float
        Absolute pressure at volume V1 [Pa]
    V1 : float
        Reference gas volume [m^3]
    n : float
        Polytropic exponent: 1 isothermal, 1.4 adiabatic nitrogen (ideal) [-]

    References
    ----------
    Thesis eq. 46 (Boyle-Mariotte, polytropic form).
    """
    return p1_abs * (V1 / V) ** n


def to_absolute(p_gauge: float, atmospheric_pressure: float = P_ATM) -> float:
    """Absolute pressure [Pa] from gauge pressure [Pa] relative to ``atmospheric_pressure``."""
    return p_gauge + atmospheric_pressure


def to_gauge(p_abs: float, atmospheric_pressure: float = P_ATM) -> float:
    """Gauge pressure [Pa] from absolute pressure [Pa]."""
    return p_abs - atmospheric_pressure


def nitrogen_property(
    output: str, name1: str, value1: float, name2: str, value2: float, fluid: str = _FLUID
) -> float:
    """One real-nitrogen property from two others, CoolProp HEOS unless ``fluid`` names
    another equation of state (SI units, absolute p).

    Raises ValueError naming the state when CoolProp has no finite answer.
    """
    # Imported here so that the ideal-gas paths work without CoolProp's start-up cost.
    from CoolProp.CoolProp import PropsSI

    try:
        result = PropsSI(output, name1, value1, name2, value2, fluid)
    except ValueError as exc:  # CoolProp reports out-of-range states as ValueError
        raise ValueError(
            f"nitrogen properties unavailable at {name1}={value1:.6g}, {name2}={value2:.6g}: {exc}"
        ) from None
    if not math.isfinite(result):
        raise ValueError(
            f"nitrogen {output} not finite at {name1}={value1:.6g}, {name2}={value2:.6g}"
        )
    return float(result)


@dataclass(frozen=True)
class Bank:
    """Gas side of an accumulator bank as precharged and charged, and its discharge law.

    precharge_pressure : gauge nitrogen pressure with no fluid in the bottles [Pa],
        at ``temperature``
    charge_pressure : gauge bank pressure when pumped up, gas back at ``temperature`` [Pa]
    gas_volume : total nominal gas volume at precharge, bottle volume x count [m^3]
        (an "11 gal" bladder bottle holds 10 gal of gas)
    temperature : gas temperature at precharge and at charge [K]
    gas_model : a :data:`GAS_LAWS` name
    polytropic_exponent : n for ``adiabatic`` [-] (gamma of ``thermal``); default
        :data:`NITROGEN_GAMMA`
    atmospheric_pressure : gauge reference [Pa]
    time_constant : thermal time constant tau of the gas [s] (``thermal``; its static
        curve, here, does not use it: the ODE's :class:`BankCurve` needs it)
    """

    precharge_pressure: float
    charge_pressure: float
    gas_volume: float
    temperature: float = 288.15
    gas_model: str = "isothermal"
    polytropic_exponent: float | None = None
    atmospheric_pressure: float = P_ATM
    time_constant: float | None = None

    def __post_init__(self) -> None:
        if self.gas_model not in GAS_LAWS:
            raise ValueError(f"gas_model {self.gas_model!r} must be one of {', '.join(GAS_LAWS)}")
        if not (self.gas_volume > 0.0 and math.isfinite(self.gas_volume)):
            raise ValueError(f"gas_volume {self.gas_volume!r} m^3 must be positive")
        if not self.temperature > 0.0:
            raise ValueError(f"temperature {self.temperature!r} K must be positive (kelvin)")
        if not self.absolute(self.precharge_pressure) > 0.0:
            raise ValueError("precharge pressure must be above absolute vacuum")
        if not self.charge_pressure > self.precharge_pressure:
            raise ValueError(
                f"charge pressure {self.charge_pressure:.6g} Pa must exceed precharge "
                f"{self.precharge_pressure:.6g} Pa"
            )
        n = self.exponent
        if not (n >= 1.0 and math.isfinite(n)):
            raise ValueError(f"polytropic exponent {n!r} must be >= 1")
        tau = self.time_constant
        if tau is not None and not (tau > 0.0 and math.isfinite(tau)):
            raise ValueError(f"gas time constant {tau!r} s must be positive")

    def absolute(self, p_gauge: float) -> float:
        """Absolute pressure [Pa] of a gauge pressure [Pa] at this bank's atmosphere."""
        return to_absolute(p_gauge, self.atmospheric_pressure)

    def gauge(self, p_abs: float) -> float:
        """Gauge pressure [Pa] of an absolute pressure [Pa] at this bank's atmosphere."""
        return to_gauge(p_abs, self.atmospheric_pressure)

    @property
    def law(self) -> GasLaw:
        """The :class:`GasLaw` record of ``gas_model``."""
        return GAS_LAWS[self.gas_model]

    def gas_property(
        self, output: str, name1: str, value1: float, name2: str, value2: float
    ) -> float:
        """One property of this law's real gas (:func:`nitrogen_property` with its fluid)."""
        return nitrogen_property(output, name1, value1, name2, value2, self.law.fluid)

    @property
    def exponent(self) -> float:
        """Polytropic exponent of the discharge for the ideal-gas models [-] (1 for the
        isothermal ideal gas; the real-gas laws do not use it)."""
        if not (self.law.adiabatic or self.law.real_gas):
            return 1.0
        return NITROGEN_GAMMA if self.polytropic_exponent is None else self.polytropic_exponent

    @property
    def is_real_gas(self) -> bool:
        return self.law.real_gas

    @property
    def charge_pressure_abs(self) -> float:
        return self.absolute(self.charge_pressure)

    # --- the state: precharge -> charge, both at ``temperature`` -------------------
    @cached_property
    def gas_mass(self) -> float:
        """Nitrogen mass [kg], real-gas density at the precharge state (real-gas models)."""
        return self.gas_volume * self.gas_property(
            "Dmass", "P", self.absolute(self.precharge_pressure), "T", self.temperature
        )

    @cached_property
    def charge_gas_volume(self) -> float:
        """Gas volume at charge pressure, V1 [m^3] (the precharge -> charge step is isothermal)."""
        if self.is_real_gas:
            rho = self.gas_property("Dmass", "P", self.charge_pressure_abs, "T", self.temperature)
            return self.gas_mass / rho
        return self.gas_volume * self.absolute(self.precharge_pressure) / self.charge_pressure_abs

    @cached_property
    def charge_entropy(self) -> float:
        """Specific entropy of the charged gas [J/kg/K] (the real_adiabatic discharge keeps it)."""
        return self.gas_property("Smass", "P", self.charge_pressure_abs, "T", self.temperature)

    @property
    def stored_volume(self) -> float:
        """All fluid in the bank at charge pressure [m^3]: V0 - V1."""
        return self.gas_volume - self.charge_gas_volume

    # --- the discharge from charge, exact ------------------------------------------
    def pressure_abs_at(self, V: float) -> float:
        """Absolute gas pressure [Pa] at gas volume ``V`` [m^3] on the discharge."""
        if not self.is_real_gas:
            return polytropic_pressure(
                V, self.charge_pressure_abs, self.charge_gas_volume, self.exponent
            )
        rho = self.gas_mass / V
        if not self.law.adiabatic:
            return self.gas_property("P", "Dmass", rho, "T", self.temperature)
        return self.gas_property("P", "Dmass", rho, "Smass", self.charge_entropy)

    def volume_at(self, p_abs: float) -> float:
        """Gas volume [m^3] at absolute pressure ``p_abs`` [Pa] on the discharge (uncapped)."""
        if not self.law.real_gas:
            if not self.law.adiabatic:
                return self.gas_volume * self.absolute(self.precharge_pressure) / p_abs
            ratio = self.charge_pressure_abs / p_abs
            return self.charge_gas_volume * ratio ** (1.0 / self.exponent)
        if not self.law.adiabatic:
            return self.gas_mass / self.gas_property("Dmass", "P", p_abs, "T", self.temperature)
        return self.gas_mass / self.gas_property("Dmass", "P", p_abs, "Smass", self.charge_entropy)


class BankSupply(Protocol):
    """The bank inputs of ``bopreport.parameters.Supply`` (hydraulics cannot import it)."""

    accumulator_precharge_pressure: float | None
    accumulator_charge_pressure: float | None
    precharge_temperature: float | None
    gas_model: str
    polytropic_exponent: float | None
    gas_time_constant: float | None

    @property
    def bank_volume(self) -> float: ...

    def missing_bank_inputs(self) -> list[str]: ...


def bank_from_supply(supply: BankSupply, temperature: float | None = None) -> Bank:
    """The :class:`Bank` of an ``accumulator`` supply.

    ``temperature`` [K] is used when the supply gives no ``precharge_temperature``.
    Raises ValueError naming the missing accumulator inputs.
    """
    missing = supply.missing_bank_inputs()
    gas_temperature = supply.precharge_temperature or temperature
    if gas_temperature is None:
        missing.append("precharge_temperature")
    if missing:
        raise ValueError("the accumulator bank needs " + ", ".join(missing))
    assert supply.accumulator_precharge_pressure is not None  # for the type checker
    assert supply.accumulator_charge_pressure is not None
    assert gas_temperature is not None
    return Bank(
        precharge_pressure=supply.accumulator_precharge_pressure,
        charge_pressure=supply.accumulator_charge_pressure,
        gas_volume=supply.bank_volume,
        temperature=gas_temperature,
        gas_model=supply.gas_model,
        polytropic_exponent=supply.polytropic_exponent,
        time_constant=supply.gas_time_constant,
    )


# --------------------------------------------------------------- the thermal law
# Pourmovahed, A., Otis, D. R. (1990), "An experimental thermal time-constant correlation
# for hydraulic accumulators", ASME J. Dyn. Sys. Meas. Control 112(1) 116-121: the gas
# exchanges heat with the bottle wall (at the charge temperature T_wall) as
# m c_v dT/dt = (m c_v / tau)(T_wall - T) - p dV/dt. For the ideal gas (p V = m R T,
# R / c_v = gamma - 1) that is dT/dt = (T_wall - T)/tau - (gamma - 1) T (dV/dt) / V, with
# dV/dt = q the flow the bank delivers. tau -> 0 is the isothermal law, tau -> infinity
# the adiabatic one (T V^(gamma - 1) constant). The real-gas form is not built.


def thermal_pressure(
    V_d: float, T: float, V1: float, V0: float, p1_abs: float, T1: float,
    dv_exhaust: float, p_atm: float,
) -> tuple[float, float, float]:  # fmt: skip
    """Gauge pressure [Pa] of the ideal gas at temperature T [K] after the bank delivered
    V_d [m^3], and its derivatives in V_d [Pa/m^3] and in T [Pa/K].

    ``p = m R T / V = p1 (V1 / V) (T / T1)``: the gas mass from the charge state (p1_abs
    [Pa] at V1 [m^3] and T1 [K]), V = V1 + V_d floored at 0.05 V1 as
    :func:`~bopreport.hydraulics.scalar.bank_pressure`, whose collapse of an emptied bank
    (beyond V0, over dv_exhaust) it shares.
    """
    V = V1 + V_d
    floored = V < 0.05 * V1
    if floored:
        V = 0.05 * V1
    p_abs = p1_abs * (V1 / V) * (T / T1)
    dpV = 0.0 if floored else -p_abs / V
    dpT = p_abs / T
    p = p_abs - p_atm
    if V <= V0:
        return p, dpV, dpT
    w, dw = smoothstep((V - V0) / dv_exhaust)
    dw /= dv_exhaust
    return p * (1.0 - w), dpV * (1.0 - w) - p * dw, dpT * (1.0 - w)


def gas_temperature_rate(
    T: float, V_d: float, q: float, V1: float, T_wall: float, tau: float, gamma: float
) -> tuple[float, float, float, float]:
    """dT/dt [K/s] of the bank's gas (the thermal time-constant law above) at temperature T
    [K], fluid delivered V_d [m^3] and flow out of the bank q [m^3/s], and its
    derivatives in T [1/s], V_d [K/(m^3 s)] and q [K/m^3].

    ``dT/dt = (T_wall - T)/tau - (gamma - 1) T q / V``, V = V1 + V_d (floored at 0.05 V1
    as the pressure is). Range: tau > 0 [s], gamma >= 1 [-].
    """
    V = V1 + V_d
    floored = V < 0.05 * V1
    if floored:
        V = 0.05 * V1
    k = (gamma - 1.0) / V
    rate = (T_wall - T) / tau - k * T * q
    dV = 0.0 if floored else k * T * q / V
    return rate, -1.0 / tau - k * q, dV, -k * T


def relaxed_temperature(T: float, T_wall: float, tau: float, dt: float) -> float:
    """Gas temperature [K] after ``dt`` [s] at a fixed gas volume from T [K]: the exact
    solution of dT/dt = (T_wall - T)/tau, ``T_wall + (T - T_wall) exp(-dt / tau)``."""
    return T_wall + (T - T_wall) * math.exp(-dt / tau)


class BankCurve:
    """Gauge bank pressure as a function of the fluid volume delivered, p(V_d), for the ODE.

    Built once per simulation from a :class:`Bank`; :meth:`pressure` is the scalar law
    :func:`~bopreport.hydraulics.scalar.bank_pressure` (which the compiled kernel
    compiles) on this bank's constants, and returns the derivative too. The ideal
    models evaluate the bank's polytropic law in closed form; the real-gas models a PCHIP
    fit through ``grid`` exact points of :meth:`Bank.pressure_abs_at`.
    """

    def __init__(self, bank: Bank, grid: int = 160):
        self.bank = bank
        self.V0 = bank.gas_volume
        self.V1 = bank.charge_gas_volume
        self.p1_abs = bank.charge_pressure_abs
        self.n = bank.exponent
        self.real = bank.is_real_gas
        self.stored_volume = bank.stored_volume  # fluid in the bank at charge [m^3]
        self._dv_exhaust = EXHAUST_WIDTH * self.V0
        # the thermal law: the gas temperature is a state (T_wall the charge temperature,
        # gamma the law's exponent, tau the data's)
        self.thermal = bank.law.heat_exchange
        self.T_wall = bank.temperature
        self.tau = bank.time_constant  # None: the static (adiabatic) curve only
        # the fit's grid and coefficients (none for the ideal gas, whose law is closed-form)
        self._u0, self._h, self._nint = 0.0, 1.0, 0
        self._c3 = self._c2 = self._c1 = self._c0 = []
        if self.real:
            self._build_interpolant(grid)
        # the arguments of the scalar laws after the volume, in their order
        self._fit = (self.real, self._u0, self._h, self._nint)
        self._fit += (self._c3, self._c2, self._c1, self._c0)
        self._law = (self.V1, self.V0, self.p1_abs, self.n, self._dv_exhaust)
        self._law += (bank.atmospheric_pressure, *self._fit)

    def _build_interpolant(self, grid: int) -> None:
        # From half the charged gas volume (back-flow into the bank in a transient)
        # to beyond V0 (the exhaustion ramp sits there).
        from scipy.interpolate import PchipInterpolator  # the real-gas banks only

        u = np.linspace(math.log(0.5 * self.V1), math.log(self.V0 * 1.05), grid)
        lnp = np.array([math.log(self.bank.pressure_abs_at(math.exp(ui))) for ui in u])
        pp = PchipInterpolator(u, lnp, extrapolate=True)
        self._u0 = float(u[0])
        self._h = float(u[1] - u[0])
        self._nint = grid - 1
        c = pp.c  # shape (4, grid-1), highest power first, local variable u - u_i
        self._c3, self._c2, self._c1, self._c0 = (c[k].tolist() for k in range(4))

    def gas_pressure_abs(self, V: float) -> tuple[float, float]:
        """Absolute gas pressure [Pa] at gas volume V [m^3], and dp/dV [Pa/m^3]
        (:func:`~bopreport.hydraulics.scalar.bank_gas_pressure_abs`)."""
        return bank_gas_pressure_abs(V, self.V1, self.p1_abs, self.n, *self._fit)

    def pressure_at(self, V_d: float, T: float | None = None) -> tuple[float, float, float]:
        """Gauge bank pressure [Pa] after delivering V_d [m^3] with the gas at T [K], and
        its derivatives in V_d [Pa/m^3] and in T [Pa/K]: :func:`thermal_pressure` for the
        thermal law (T required), else :meth:`pressure` (T not used, 0 for d/dT)."""
        if not self.thermal:
            return (*bank_pressure(V_d, *self._law), 0.0)
        if T is None:
            raise ValueError("the thermal gas law's pressure needs the gas temperature")
        return thermal_pressure(
            V_d, T, self.V1, self.V0, self.p1_abs, self.T_wall, self._dv_exhaust,
            self.bank.atmospheric_pressure,
        )  # fmt: skip

    def temperature_rate(self, T: float, V_d: float, q: float) -> tuple[float, float, float, float]:
        """:func:`gas_temperature_rate` of this bank (the thermal law only)."""
        assert self.tau is not None
        return gas_temperature_rate(T, V_d, q, self.V1, self.T_wall, self.tau, self.n)

    def relaxed(self, T: float, dt: float) -> float:
        """:func:`relaxed_temperature` of this bank's gas after ``dt`` [s] at rest."""
        assert self.tau is not None
        return relaxed_temperature(T, self.T_wall, self.tau, dt)

    def pressure(self, V_d: float) -> tuple[float, float]:
        """Gauge bank pressure [Pa] after delivering V_d [m^3], and its derivative
        (:func:`~bopreport.hydraulics.scalar.bank_pressure`; for the thermal law its
        no-heat limit, the adiabatic curve: the model reads :meth:`pressure_at`).

        Once the gas has expanded to V0 the bottles hold no fluid; the pressure then
        collapses to zero gauge over :data:`EXHAUST_WIDTH` x V0 (C1), so that the
        regulator output and the flow stop instead of the gas law running on.
        """
        return bank_pressure(V_d, *self._law)


def bank_curve_from_supply(supply: BankSupply, temperature: float) -> BankCurve:
    """The :class:`BankCurve` of an ``accumulator`` supply (see :func:`bank_from_supply`)."""
    return BankCurve(bank_from_supply(supply, temperature))
