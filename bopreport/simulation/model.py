"""State vector and right-hand side of the ram-closing ODE (docs/model.md section 2). No I/O.

Circuit of an operation (closing shown; opening swaps the two function lines)::

    source -> [supply line a] -> U -> [close line b] -> close chamber C | piston |
    open chamber O -> [open line c] -> D -> [vent line d] -> vent

``U`` and ``D`` are the nodes at the SPM valves; they exist only when the supply or
vent line is not empty (an empty line has no state: the source or the vent then
connects directly to the function line). Every non-empty line is one rigid fluid
column with one flow state; every node is a compressible volume.

States (present ones only, in this order)::

    x, v, p_C, p_O, Q_a, Q_b, Q_c, Q_d, p_U, p_D, V_src, V_in, T_gas, z

x [m] ram travel from fully open (0) to rams meeting (S); v [m/s]; p [Pa] gauge;
Q [m^3/s] in the direction of the operation's flow (source -> vent); V_src [m^3] fluid
delivered by the source (for an accumulator it sets the bank pressure); V_in [m^3]
fluid delivered into the pressurised chamber (the close volume); T_gas [K] the bank's
gas temperature (the ``thermal`` gas law only: dT/dt = (T_wall - T)/tau - (gamma - 1) T
Q_src / V_gas, :func:`~bopreport.hydraulics.gas.gas_temperature_rate`; the bank pressure
then depends on V_src and T_gas); z [m] LuGre bristle deflection.

Equations (I inertance, beta bulk modulus, dz rise in flow direction)::

    I dQ/dt = p_up - p_down - rho g dz - dp_loss(Q)
    dp_loss = sum_seg phi(Re) mu L Q / (2 D^2 A) + (sum K/(A^2) + s(t)^-2 sum K_spm/A^2) rho Q|Q|/2
    dp_N/dt = beta_eff(p_N) / V_N (Q_in - Q_out)
    dp_C/dt = beta_eff(p_C) / V_C (Q_into_C - N A_c v),  V_C = N (V_dead,c + A_c x) + V_b/2
    dp_O/dt = beta_eff(p_O) / V_O (Q_into_O + N A_o v),  V_O = N (V_dead,o + A_o (S - x)) + V_c/2
    m dv/dt = p_C A_c - p_O A_o - p_well A_rod + p_amb A_tail - F_fric - F_drag - F_shear - F_stop

N = ``Cylinder.operator_count`` identical operators in parallel on the same lines (the
force balance is per operator); beta_eff is the entrained-air mixture modulus of
:mod:`bopreport.hydraulics.aeration`, which keeps absolute pressures above zero.

phi = f Re (see :mod:`bopreport.hydraulics.friction`). Forces with the ``F_`` prefix in
the last line resist closing when positive. The line equations (first two lines) are
:mod:`bopreport.simulation.lines`; docs/model.md derives each term.
"""

from __future__ import annotations

import math

import numpy as np

from bopreport.constants import G
from bopreport.hydraulics.aeration import MERRITT, effective_bulk_modulus
from bopreport.hydraulics.correlation import Correlation, Range
from bopreport.hydraulics.drag import HAIDER_LEVENSPIEL, drag_force, equivalent_length
from bopreport.hydraulics.fittings import MINOR_LOSS, REGULATOR_ORIFICE, regulator_orifice
from bopreport.hydraulics.friction import COLEBROOK, HAGEN_POISEUILLE, smoothstep
from bopreport.hydraulics.gas import GAS_LAWS, BankCurve, bank_curve_from_supply
from bopreport.hydraulics.scalar import (  # the laws, written once (the kernel compiles them)
    add_chamber_partials,
    coulomb_friction,
    end_stops,
    lugre_friction,
    regulator_outlet,
    stribeck_friction,
)
from bopreport.hydraulics.shear import ShearProfile
from bopreport.hydraulics.shear_methods import SHEAR, peak_shear_force
from bopreport.parameters import Parameters
from bopreport.simulation.lines import LINE_IMPEDANCE, Lines, face_impedance
from bopreport.simulation.requirement import ambient_pressures, break_away_force
from bopreport.simulation.scenarios import Scenario, get_scenario
from bopreport.simulation.state import State, mixed_pressure

# End stop: penetration under the largest force the circuit can produce, as a fraction
# of the stroke. 1e-4 x 0.5 m = 50 um: stiff enough that the closed position is exact
# to well within the closing tolerance, soft enough that the stiff mode (~4e4 rad/s for
# the thesis ram) stays far from the float limit. Critically damped.
STOP_PENETRATION = 1.0e-4  # [-] x stroke
STOP_SMOOTHING = 0.2  # quadratic onset over this fraction of the reference penetration [-]
CLOSE_TOLERANCE = 1.0e-4  # closed when x >= S (1 - this) [-]
REGULATOR_SMOOTHING = 0.01  # width of the smooth min(set point, bank - drop), x set point [-]
MIN_VALVE_RAMP = 1.0e-3  # shortest SPM opening ramp used [s]
ABS_SMOOTHING = 1.0  # LuGre |v| smoothed as sqrt(v^2 + (k v_s)^2) - k v_s, k = this x smoothing
# LuGre describes micro-scale bristles (thesis: 0-40 um); a break-away deflection
# F_s / sigma0 above this is reported as outside the model.
LUGRE_DEFLECTION_MAX = 1.0e-3  # [m]

SEAL_FRICTION = {
    "coulomb": Correlation(
        "Coulomb_viscous",
        "Seal friction: Coulomb + viscous, sign smoothed by tanh(v / v_eps)",
        "Thesis section 3.3.1; Tran, X. B., Yanada, H. (2013) as cited there",
    ),
    "stribeck": Correlation(
        "Stribeck",
        "Seal friction: Coulomb + static (Stribeck) + viscous, sign smoothed by tanh(v / v_eps)",
        "Thesis section 3.3.1; Tran, X. B., Yanada, H. (2013) as cited there",
    ),
    "lugre": Correlation(
        "Canudas_de_Wit_1995",
        "Seal friction: LuGre model (bristle state z)",
        "Canudas de Wit, C., Olsson, H., Astrom, K. J., Lischinsky, P. (1995), IEEE Trans. "
        "Automatic Control 40(3) 419-425; thesis eq. 33-34",
        (Range("bristle deflection at break-away F_s / sigma0", 0.0, LUGRE_DEFLECTION_MAX, "m"),),
        "lubricated contacts",
    ),
}


def _add(J: np.ndarray, row: int, coef: float, d: dict[int, float]) -> None:
    """J[row, j] += coef d[j] for the partials d of one line flow."""
    for j, val in d.items():
        J[row, j] += coef * val


class Model:
    """Right-hand side, Jacobian and derived outputs of one operation.

    Built once per simulation from :class:`~bopreport.parameters.Parameters` and a
    :class:`~bopreport.simulation.scenarios.Scenario` (or its id); :meth:`rhs` and
    :meth:`jac` are scalar :mod:`math` code on floats over constants stored on the
    instance. The initial state ``y0`` is rest (:meth:`_initial_state`), or ``start``,
    the state a previous step left (:meth:`State.to_vector
    <bopreport.simulation.state.State.to_vector>` maps its physical names onto this
    operation's slots).
    """

    def __init__(self, params: Parameters, scenario: str | Scenario, start: State | None = None):
        scenario = get_scenario(scenario)
        self.params = params
        self.scenario = scenario
        self.closing = scenario.operation == "close"
        self._init_ram(params)
        self._init_lines(params)
        self._init_source(params)
        self._init_friction(params)
        self._init_well(params, scenario)
        self._init_stops(params)
        self._init_volumes(params)
        self._layout()
        self._initial_state()
        if start is not None:
            self.y0 = start.to_vector(self)

    # ------------------------------------------------------------------ constants
    def _init_ram(self, params: Parameters) -> None:
        fl, cyl = params.fluid, params.cylinder
        self.rho = fl.density
        self.rhog = fl.density * G
        self.beta = fl.bulk_modulus
        self.air = fl.entrained_air_fraction
        if not 0.0 <= self.air < 1.0:
            raise ValueError("entrained_air_fraction must be in [0, 1)")
        self.S = cyl.stroke
        self.m = cyl.moving_mass
        self.Ac = cyl.close_area  # per operator
        self.Ao = cyl.open_area
        # N identical operators on the same lines: the chamber nodes are the N
        # chambers in parallel (volumes and swept flows x N); forces are per operator.
        self.N = int(cyl.operator_count)
        if self.N < 1:
            raise ValueError("operator_count must be at least 1")
        self.NAc = self.N * self.Ac
        self.NAo = self.N * self.Ao
        self.Ar = cyl.rod_area
        self.At = cyl.tail_rod_area
        self.p_well = params.well.well_pressure
        self.p_vent, self.p_amb = ambient_pressures(params)

    def _init_lines(self, params: Parameters) -> None:
        fl, circ = params.fluid, params.circuit
        c = math.sqrt(self.beta / self.rho)  # wave speed of the liquid [m/s]
        self.circuit = Lines(circ, self.closing, self.rho, fl.dynamic_viscosity, c, self.p_vent)
        self.la, self.lb, self.lc, self.ld = (
            self.circuit.a,
            self.circuit.b,
            self.circuit.c,
            self.circuit.d,
        )
        self.lines = self.circuit.present
        self.ZfC = face_impedance(circ.close, self.rho, c)
        self.ZfO = face_impedance(circ.open, self.rho, c)
        self.dz_a = self.la.dz if self.la else 0.0
        self.dz_d = self.ld.dz if self.ld else 0.0

    def _init_source(self, params: Parameters) -> None:
        sup = params.supply
        self.p_set = sup.regulator_pressure
        self.bank: BankCurve | None = None
        if sup.mode == "accumulator":
            self.bank = bank_curve_from_supply(sup, params.fluid.temperature)
        elif sup.mode != "regulated":
            raise ValueError(f"supply mode must be 'regulated' or 'accumulator', got {sup.mode!r}")
        # the thermal gas law: the gas temperature is a state (T_gas)
        self.thermal = self.bank is not None and self.bank.thermal
        if self.thermal and self.bank.tau is None:
            raise ValueError(
                "the thermal gas law needs the gas's thermal time constant "
                "(Supply.gas_time_constant)"
            )
        self.reg_drop = sup.regulator_drop
        self.reg_eps = REGULATOR_SMOOTHING * max(self.p_set, 1.0e5)
        self.reg_av, self.reg_k = regulator_orifice(sup.regulator_cv, self.rho)
        if self.reg_k and self.bank is None:
            raise ValueError(
                "Supply.regulator_cv needs an accumulator supply (supply_mode = "
                "accumulator): a regulated source names no pressure upstream of its regulator"
            )
        # SPM valve opening s(t)
        self.t_signal = sup.signal_delay
        self.t_ramp = max(sup.spm_opening_time, MIN_VALVE_RAMP)
        self.s_min = sup.spm_min_opening
        if not 0.0 < self.s_min <= 1.0:
            raise ValueError("spm_min_opening must be in (0, 1]")

    def _init_friction(self, params: Parameters) -> None:
        fr = params.friction
        self.fr_model = fr.model
        if fr.model not in ("coulomb", "stribeck", "lugre"):
            raise ValueError(f"friction model must be coulomb, stribeck or lugre, got {fr.model!r}")
        self.Fc = fr.coulomb_force
        self.Fs = fr.static_force if fr.model != "coulomb" else fr.coulomb_force
        self.vs = fr.stribeck_velocity
        self.sig0 = fr.lugre_sigma0
        self.sig1 = fr.lugre_sigma1
        self.sig2 = fr.viscous_coefficient
        self.v_eps = fr.smoothing_velocity
        self.F_static = break_away_force(fr)  # resistance to break away [N]

    def _init_well(self, params: Parameters, scenario: Scenario) -> None:
        well = params.well
        self.drag_area = well.ram_frontal_area if well.drag_model != "none" else 0.0
        self.drag_length = equivalent_length(well.ram_frontal_area, well.ram_width)
        self.mud_rho = well.mud_density
        self.mud_mu = well.mud_viscosity
        self.shear: ShearProfile | None = None
        if scenario.drill_pipe:
            pipe = params.drill_pipe
            if not pipe.present or not pipe.outer_diameter > 0.0:
                raise ValueError(f"{scenario.id} needs a drill pipe (DrillPipe.present, OD > 0)")
            peak = peak_shear_force(pipe, self.Ac, self.p_well)
            od = pipe.outer_diameter
            self.shear = ShearProfile(
                peak,
                self.S - 0.5 * od - pipe.contact_offset,
                pipe.shear_rise_fraction * od,
                pipe.shear_sever_fraction * od,
            )

    def _init_stops(self, params: Parameters) -> None:
        sup = params.supply
        p_max = max(self.p_set, sup.accumulator_charge_pressure or 0.0, 1.0e5)
        heads = sum(abs(ln.dz) for ln in self.lines) * self.rhog
        F_ref = (
            (p_max + heads + self.p_amb) * max(self.Ac, self.Ao)
            + self.p_well * self.Ar
            + self.F_static
            + (self.shear.peak if self.shear else 0.0)
        )
        self.stop_delta_ref = STOP_PENETRATION * self.S
        self.k_stop = F_ref / self.stop_delta_ref
        self.c_stop = 2.0 * math.sqrt(self.k_stop * self.m)
        self.stop_delta = STOP_SMOOTHING * self.stop_delta_ref
        self.x_closed = self.S * (1.0 - CLOSE_TOLERANCE)
        self.x_opened = self.S * CLOSE_TOLERANCE

    def _init_volumes(self, params: Parameters) -> None:
        cyl = params.cylinder
        Vb2 = 0.5 * self.lb.volume
        Vc2 = 0.5 * self.lc.volume
        Vclose_line2, Vopen_line2 = (Vb2, Vc2) if self.closing else (Vc2, Vb2)
        N = self.N
        self.VC0 = N * cyl.dead_volume_close + Vclose_line2  # V_C = VC0 + N Ac x
        # V_O = VO0 - N Ao x
        self.VO0 = N * (cyl.dead_volume_open + self.Ao * self.S) + Vopen_line2
        # U holds half the supply line and half the pressurised line (VU_b), which is
        # vented at rest: _initial_state starts U at the pressure that holds both halves'
        # fluid, so filling that half is drawn from the source like the rest of the line
        self.VU_b = Vb2 if self.la else 0.0
        self.VU = 0.5 * self.la.volume + Vb2 if self.la else 0.0
        self.VD = 0.5 * self.ld.volume + Vc2 if self.ld else 0.0
        for name, V_end, A in (
            ("close", self.VC0, self.NAc),
            ("open", N * cyl.dead_volume_open + Vopen_line2, self.NAo),
        ):
            if V_end < 20.0 * A * self.stop_delta_ref:
                raise ValueError(
                    f"the {name} chamber volume at end of stroke ({V_end:.3g} m^3) is too small"
                    " for the model; give its dead volume"
                )

    def numerics(self) -> dict[str, float]:
        """The fixed numerical constants of the model, by name (the report lists them)."""
        return {
            "close_tolerance": CLOSE_TOLERANCE,
            "stop_penetration": STOP_PENETRATION,
            "regulator_smoothing": REGULATOR_SMOOTHING,
            "min_valve_ramp_s": MIN_VALVE_RAMP,
            "line_impedance": LINE_IMPEDANCE,
        }

    def correlations(self) -> tuple[Correlation, ...]:
        """The correlations this operation's equations use, each with source and range."""
        out = [HAGEN_POISEUILLE, COLEBROOK]
        if any(ln.kq_fixed or ln.kq_spm for ln in self.lines):
            out.append(MINOR_LOSS)
        out.append(SEAL_FRICTION[self.fr_model])
        if self.drag_area > 0.0:
            out.append(HAIDER_LEVENSPIEL)
        if self.air > 0.0:
            out.append(MERRITT)
        if self.shear is not None:
            out.append(SHEAR[self.params.drill_pipe.shear_method].correlation)
        if self.bank is not None:
            out.append(GAS_LAWS[self.params.supply.gas_model].correlation)
        if self.reg_k:
            out.append(REGULATOR_ORIFICE)
        return tuple(out)

    # ------------------------------------------------------------------ layout
    def _layout(self) -> None:
        names = ["x", "v", "p_C", "p_O"]
        self.iQa = self.iQd = self.ipU = self.ipD = self.iz = -1
        if self.la:
            self.iQa = len(names)
            names.append("Q_a")
        self.iQb = len(names)
        names.append("Q_b")
        self.iQc = len(names)
        names.append("Q_c")
        if self.ld:
            self.iQd = len(names)
            names.append("Q_d")
        if self.la:
            self.ipU = len(names)
            names.append("p_U")
        if self.ld:
            self.ipD = len(names)
            names.append("p_D")
        self._append_tail_states(names)
        # the flow out of the regulator: the first line's (supply, else pressurised)
        self.iQsrc = self.iQa if self.la else self.iQb
        iP, iR = (2, 3) if self.closing else (3, 2)
        self.circuit.bind(
            self.iQa, self.iQb, self.iQc, self.iQd, self.ipU, self.ipD, iP, iR, self.iVs
        )

    @property
    def t_valve_open(self) -> float:
        """Time the SPM valve is fully open [s]."""
        return self.t_signal + self.t_ramp

    def _append_tail_states(self, names: list[str]) -> None:
        """The states after the lines' (the bank's and the inlet's volumes, LuGre's
        bristle state), and the final layout; the segmented model shares it."""
        self.iVs = len(names)
        names.append("V_src")
        self.iVin = len(names)
        names.append("V_in")
        self.iT = -1
        if self.thermal:  # only then: the other gas laws keep their layout
            self.iT = len(names)
            names.append("T_gas")
        if self.fr_model == "lugre":
            self.iz = len(names)
            names.append("z")
        self.state_names = tuple(names)
        self.n = len(names)

    def gas_temperature(self, y) -> float | None:
        """The bank's gas temperature [K] in state ``y`` (the thermal law), else None."""
        return float(y[self.iT]) if self.iT >= 0 else None

    def bank_pressure(self, V_src: float, T_gas: float | None = None) -> tuple[float, float, float]:
        """Gauge bank pressure [Pa] at the account V_src [m^3] (and, for the thermal law,
        the gas temperature T_gas [K]) and its derivatives in V_src and T_gas
        (:meth:`BankCurve.pressure_at <bopreport.hydraulics.gas.BankCurve.pressure_at>`)."""
        assert self.bank is not None
        return self.bank.pressure_at(V_src, T_gas)

    def source_pressure(
        self, V_src: float, q: float = 0.0, T_gas: float | None = None
    ) -> tuple[float, float]:
        """Pressure at the regulator outlet [Pa] and d/dV_src (bank-fed regulator) with
        the flow q [m^3/s] out of it (0: at rest, the static pressure); T_gas [K] the
        bank's gas temperature (the thermal law)."""
        return self.source_outlet(V_src, q, T_gas)[:2]

    def source_outlet(
        self, V_src: float, q: float, T_gas: float | None = None
    ) -> tuple[float, float, float]:
        """Pressure at the regulator outlet [Pa] and its derivatives in V_src [Pa/m^3]
        and in the flow q out of the regulator [Pa s/m^3]
        (:func:`~bopreport.hydraulics.scalar.regulator_outlet`)."""
        if self.bank is None:
            return self.p_set, 0.0, 0.0
        pb, dpb, _ = self.bank.pressure_at(V_src, T_gas)
        return regulator_outlet(self.p_set, pb, dpb, self.reg_drop, self.reg_eps, q, self.reg_k)

    def regulator(
        self, V_src: float, T_gas: float | None = None
    ) -> tuple[float, float, float, float, float, float] | None:
        """The arguments of :func:`~bopreport.hydraulics.scalar.source_line_flow` after
        the line's own: ``(p_set, p_bank, dp_bank/dV, drop, eps, k)`` at the bank's
        account V_src (and gas temperature T_gas, the thermal law), for a regulator whose
        outlet falls with its flow (a cv); None for one that holds its set point at any
        flow (the line then sees :meth:`source_pressure`)."""
        if not self.reg_k or self.bank is None:
            return None
        pb, dpb, _ = self.bank.pressure_at(V_src, T_gas)
        return self.p_set, pb, dpb, self.reg_drop, self.reg_eps, self.reg_k

    def _supply(self, s: list[float]) -> tuple[float, float, tuple | None]:
        """What the first line sees at state s: the source pressure and its derivative in
        V_src (at no flow), and :meth:`regulator` (the outlet at the line's flow)."""
        T = s[self.iT] if self.iT >= 0 else None
        reg = self.regulator(s[self.iVs], T)
        if reg is not None:  # the first line solves with the outlet at its flow (this
            # static outlet is what the lines read for nothing else: for the record)
            return regulator_outlet(*reg[:5], 0.0, reg[5])[0], 0.0, reg
        if self.bank is None:
            return self.p_set, 0.0, None
        p, dp = self.source_pressure(s[self.iVs], 0.0, T)
        return p, dp, None

    def _temperature_partials(self, s: list[float], parts) -> None:
        """Add d/dT_gas to the line partials (``(index, dict)`` entries) that depend on
        V_src: the source pressure depends on the bank's state only through the bank
        pressure, so dQ/dT = dQ/dV_src (dp_bank/dT) / (dp_bank/dV_src) (both 0 where an
        emptied bank has collapsed)."""
        _, dpV, dpT = self.bank_pressure(s[self.iVs], s[self.iT])
        r = dpT / dpV if dpV != 0.0 else 0.0
        for d in parts:
            if isinstance(d, dict):
                if self.iVs in d:
                    d[self.iT] = d[self.iVs] * r
            else:  # the segmented model's list of (index, value)
                extra = [(self.iT, val * r) for j, val in d if j == self.iVs]
                d.extend(extra)

    def _jac_gas(self, J: np.ndarray, s: list[float], q: float, dq) -> None:
        """Row of T_gas: d/dT, d/dV_src and the flow out of the bank's partials ``dq``
        (a dict or (index, value) pairs)."""
        assert self.bank is not None
        iT = self.iT
        _, dTT, dTV, dTq = self.bank.temperature_rate(s[iT], s[self.iVs], q)
        J[iT, iT] += dTT
        J[iT, self.iVs] += dTV
        for j, val in dq.items() if isinstance(dq, dict) else dq:
            J[iT, j] += dTq * val

    def static_pressures(self, V_src: float, T_gas: float | None = None) -> tuple[float, float]:
        """Static pressures at the pressurised and the return chamber [Pa] (no flow)."""
        p_src, _ = self.source_pressure(V_src, 0.0, T_gas)
        pP = p_src - self.rhog * (self.dz_a + self.lb.dz)
        pR = self.p_vent + self.rhog * (self.lc.dz + self.dz_d)
        return pP, pR

    def spm_opening(self, t: float) -> float:
        """SPM valve opening fraction s(t) [-]: s_min, then a C1 ramp to 1."""
        w, _ = smoothstep((t - self.t_signal) / self.t_ramp)
        return self.s_min + (1.0 - self.s_min) * w

    def _initial_state(self) -> None:
        self.y0 = self.rest_vector(0.0)

    def rest_vector(self, delivered: float, T_gas: float | None = None) -> np.ndarray:
        """The state vector at rest before the command, the source having delivered
        ``delivered`` [m^3] already (0: a fresh bank; a shared bank that earlier steps
        of a sequence drew on: their total, so the supply line holds the regulator's
        outlet pressure at that bank state). T_gas [K]: the thermal law's gas
        temperature (None: the charge temperature, a bank at rest since charge)."""
        y = np.zeros(self.n)
        y[self.iVs] = delivered
        if self.iT >= 0:
            assert self.bank is not None
            T_gas = self.bank.T_wall if T_gas is None else T_gas
            y[self.iT] = T_gas
        _, pR0 = self.static_pressures(delivered, T_gas)
        # Before the command both function lines are vented: both chambers at the
        # vent's static pressure; the supply line holds the source pressure up to the
        # closed SPM valve.
        p_chamber = pR0
        y[2] = y[3] = p_chamber
        p_src0, _ = self.source_pressure(delivered, 0.0, T_gas)
        p_vented = self.p_vent + self.rhog * self.dz_d  # at the SPM valve, vented through it
        if self.ipU >= 0:
            # the supply's half of U at the source pressure, the pressurised line's half
            # vented (docs/model.md, "Rest as a start state")
            supply = (self.VU - self.VU_b, p_src0 - self.rhog * self.dz_a)
            y[self.ipU] = mixed_pressure((supply, (self.VU_b, p_vented)), self.beta, self.air)
        if self.ipD >= 0:
            y[self.ipD] = p_vented
        # Ram at its start stop, in force equilibrium on it when pushed into it.
        F = self.pressure_force(p_chamber, p_chamber) - self.p_well * self.Ar
        k, d = self.k_stop, self.stop_delta
        x0 = 0.0 if self.closing else self.S
        if (self.closing and F < 0.0) or (not self.closing and F > 0.0):
            q = abs(F) / k
            pen = math.sqrt(2.0 * d * q) if q <= 0.5 * d else q + 0.5 * d
            x0 = -pen if self.closing else self.S + pen
        y[0] = x0
        return y

    def pressure_force(self, pC: float, pO: float) -> float:
        """Hydraulic and ambient force on piston and tail rod toward closing [N]."""
        return pC * self.Ac - pO * self.Ao + self.p_amb * self.At

    def face_pressures(
        self, v: float, pC: float, pO: float, Qb: float, Qc: float
    ) -> tuple[float, float]:
        """Close- and open-chamber pressures at the piston faces [Pa]: ``p + Z_f q`` (as
        in :meth:`rhs`), q the net inflow compressing each (N-fold) chamber node. At the
        end stop the line's flow is stopped at the face: the water hammer of the lumped
        face impedance (rho c / A, Joukowsky), which the chamber node does not show."""
        QinC, QinO = (Qb, -Qc) if self.closing else (-Qc, Qb)
        qC = QinC - self.NAc * v
        qO = QinO + self.NAo * v
        ZfC, ZfO = self.ZfC, self.ZfO
        if self.air:
            ZfC *= math.sqrt(effective_bulk_modulus(pC, self.beta, self.air)[0] / self.beta)
            ZfO *= math.sqrt(effective_bulk_modulus(pO, self.beta, self.air)[0] / self.beta)
        return pC + ZfC * qC, pO + ZfO * qO

    def face_force(self, v: float, pC: float, pO: float, Qb: float, Qc: float) -> float:
        """Pressure force on one operator toward closing with the face-impedance terms [N]:
        ``(p_C + Z_fC q_C) A_c - (p_O + Z_fO q_O) A_o + p_amb A_tail``."""
        pCf, pOf = self.face_pressures(v, pC, pO, Qb, Qc)
        return pCf * self.Ac - pOf * self.Ao + self.p_amb * self.At

    def scales(self) -> np.ndarray:
        """Magnitude of each state, for absolute tolerances."""
        p_ref = max(self.p_set, self.bank.p1_abs if self.bank else 0.0, 1.0e5)
        V_ref = self.NAc * self.S
        Q_ref = V_ref / 1.0
        sc = np.empty(self.n)
        for i, name in enumerate(self.state_names):
            if name == "x":
                sc[i] = self.S
            elif name == "v":
                sc[i] = self.S / 1.0
            elif name.startswith("p_"):
                sc[i] = p_ref
            elif name.startswith("Q_"):
                sc[i] = Q_ref
            elif name.startswith("V_"):
                sc[i] = V_ref
            elif name == "T_gas":
                assert self.bank is not None
                sc[i] = self.bank.T_wall
            else:  # z
                sc[i] = max(self.F_static, 1.0) / self.sig0
        return sc

    # ------------------------------------------------------------------ forces
    def friction(self, v: float, z: float) -> tuple[float, float, float, float]:
        """Seal friction F [N], dF/dv, dF/dz, and dz/dt (LuGre; 0 otherwise)."""
        if self.fr_model == "coulomb":
            return *coulomb_friction(v, self.Fc, self.sig2, self.v_eps), 0.0, 0.0
        if self.fr_model == "stribeck":
            return *stribeck_friction(v, self.Fc, self.Fs, self.vs, self.sig2, self.v_eps), 0.0, 0.0
        return self._lugre(v, z)[:4]

    def _lugre(self, v: float, z: float) -> tuple[float, float, float, float, float, float]:
        """LuGre (Canudas de Wit et al. 1995) with the standard g(v) = Fc + (Fs - Fc) e^..
        (:func:`~bopreport.hydraulics.scalar.lugre_friction`)."""
        return lugre_friction(
            v, z, self.Fc, self.Fs, self.vs, self.sig0, self.sig1, self.sig2,
            ABS_SMOOTHING * self.v_eps,
        )  # fmt: skip

    def stop(self, x: float, v: float) -> tuple[float, float, float]:
        """End-stop force resisting closing [N] and dF/dx, dF/dv (both stops)."""
        return end_stops(x, v, self.S, self.k_stop, self.c_stop, self.stop_delta)

    # ------------------------------------------------------------------ rhs
    def _ramp(self, t: float) -> float:
        """Loss factor s(t)^-2 of the SPM valves while they open [-]."""
        w, _ = smoothstep((t - self.t_signal) / self.t_ramp)
        sv = self.s_min + (1.0 - self.s_min) * w
        return 1.0 / (sv * sv)

    def _flows(self, t: float, s: list[float]) -> tuple[float, float, float, float]:
        """Line flows Q_t of the four line positions (a, b, c, d) [m^3/s]."""
        p_src, _, reg = self._supply(s)
        return self.circuit.flows(s, p_src, self._ramp(t), reg)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt at (t, y)."""
        s = y.tolist()
        x, v, pC, pO = s[0], s[1], s[2], s[3]
        Qa, Qb, Qc, Qd = self._flows(t, s)
        beta, air = self.beta, self.air
        out = [0.0] * self.n
        if self.la is not None:
            out[self.iQa] = self.la.ZI * (Qa - s[self.iQa])
            bU = effective_bulk_modulus(s[self.ipU], beta, air)[0] if air else beta
            out[self.ipU] = bU / self.VU * (Qa - Qb)
        out[self.iQb] = self.lb.ZI * (Qb - s[self.iQb])
        out[self.iQc] = self.lc.ZI * (Qc - s[self.iQc])
        if self.ld is not None:
            out[self.iQd] = self.ld.ZI * (Qd - s[self.iQd])
            bD = effective_bulk_modulus(s[self.ipD], beta, air)[0] if air else beta
            out[self.ipD] = bD / self.VD * (Qc - Qd)
        out[self.iVs] = Qa
        out[self.iVin] = Qb
        if self.iT >= 0:
            assert self.bank is not None
            out[self.iT] = self.bank.temperature_rate(s[self.iT], s[self.iVs], Qa)[0]
        # chambers (N in parallel)
        NAc, NAo = self.NAc, self.NAo
        VC = self.VC0 + NAc * x
        VO = self.VO0 - NAo * x
        if self.closing:
            QinC, QinO = Qb, -Qc
        else:
            QinC, QinO = -Qc, Qb
        qC = QinC - NAc * v
        qO = QinO + NAo * v
        if air:
            bC = effective_bulk_modulus(pC, beta, air)[0]
            bO = effective_bulk_modulus(pO, beta, air)[0]
            # face impedance rho c L / V scales with the mixture's wave speed
            ZfC = self.ZfC * math.sqrt(bC / beta)
            ZfO = self.ZfO * math.sqrt(bO / beta)
        else:
            bC = bO = beta
            ZfC, ZfO = self.ZfC, self.ZfO
        out[2] = bC / VC * qC
        out[3] = bO / VO * qO
        # ram
        Ff, Fd, Fsh, Fst, zdot = self.resisting_forces(x, v, s)
        if self.iz >= 0:
            out[self.iz] = zdot
        Fp = (
            (pC + ZfC * qC) * self.Ac
            - (pO + ZfO * qO) * self.Ao
            - self.p_well * self.Ar
            + self.p_amb * self.At
        )
        out[0] = v
        out[1] = (Fp - Ff - Fd - Fsh - Fst) / self.m
        return np.array(out)

    def resisting_forces(
        self, x: float, v: float, s: list[float]
    ) -> tuple[float, float, float, float, float]:
        """Friction, mud drag, shear and end-stop forces on the ram [N], and the friction
        state's rate (0 without one); shared by the lumped and the segmented RHS."""
        z = s[self.iz] if self.iz >= 0 else 0.0
        Ff, _, _, zdot = self.friction(v, z)
        if self.drag_area > 0.0:
            Fd = drag_force(v, self.mud_rho, self.mud_mu, self.drag_area, self.drag_length)[0]
        else:
            Fd = 0.0
        Fsh = self.shear.force(x)[0] if self.shear is not None else 0.0
        Fst = self.stop(x, v)[0]
        return Ff, Fd, Fsh, Fst, zdot

    def _line_partials(self, t: float, s: list[float]) -> list[tuple[int, dict[int, float], float]]:
        """For each line position a, b, c, d: (index of its Q state or -1, dQ_t/d state, Q_t)."""
        p_src, dpsrc, reg = self._supply(s)
        return self.circuit.partials(s, p_src, dpsrc, self._ramp(t), reg)

    def _bulk(self, p: float) -> tuple[float, float]:
        """beta_eff(p) [Pa] and its pressure derivative (the liquid's beta without air)."""
        return effective_bulk_modulus(p, self.beta, self.air) if self.air else (self.beta, 0.0)

    def jac(self, t: float, y: np.ndarray) -> np.ndarray:
        """Analytic Jacobian d(dy/dt)/dy at (t, y), dense."""
        s = y.tolist()
        J = np.zeros((self.n, self.n))
        parts = self._line_partials(t, s)
        (_, da, Qa), (_, db, Qb), (_, dc, Qc), (_, dd, Qd) = parts
        if self.iT >= 0:
            self._temperature_partials(s, [d for _, d, _ in parts])
            self._jac_gas(J, s, Qa, da)
        # inertial flows: dQ/dt = Z/I (Q_t - Q)
        for ln, (iQ, d, _) in zip((self.la, self.lb, self.lc, self.ld), parts, strict=True):
            if ln is not None and iQ >= 0:
                _add(J, iQ, ln.ZI, d)
                J[iQ, iQ] -= ln.ZI
        # nodes: dp/dt = beta_eff(p) / V (Q_in - Q_out)
        if self.la is not None:
            bU, dbU = self._bulk(s[self.ipU])
            kU = bU / self.VU
            _add(J, self.ipU, kU, da)
            _add(J, self.ipU, -kU, db)
            J[self.ipU, self.ipU] += dbU / self.VU * (Qa - Qb)
        if self.ld is not None:
            bD, dbD = self._bulk(s[self.ipD])
            kD = bD / self.VD
            _add(J, self.ipD, kD, dc)
            _add(J, self.ipD, -kD, dd)
            J[self.ipD, self.ipD] += dbD / self.VD * (Qc - Qd)
        _add(J, self.iVs, 1.0, da)
        _add(J, self.iVin, 1.0, db)
        faces = self._jac_chambers(J, s, db, dc, Qb, Qc)
        self._jac_ram(J, s, db, dc, faces)
        return J

    def _jac_chambers(
        self, J: np.ndarray, s: list[float], db: dict, dc: dict, Qb: float, Qc: float
    ) -> tuple[float, float, float, float, float, float]:
        """Rows of the chamber pressures (N operators in parallel); returns the net
        inflows qC, qO, the face impedances and their pressure derivatives for the ram."""
        x, v = s[0], s[1]
        beta = self.beta
        NAc, NAo = self.NAc, self.NAo
        VC = self.VC0 + NAc * x
        VO = self.VO0 - NAo * x
        bC, dbC = self._bulk(s[2])
        bO, dbO = self._bulk(s[3])
        if self.closing:
            QinC, QinO = Qb, -Qc
            _add(J, 2, bC / VC, db)
            _add(J, 3, -bO / VO, dc)
        else:
            QinC, QinO = -Qc, Qb
            _add(J, 2, -bC / VC, dc)
            _add(J, 3, bO / VO, db)
        qC = QinC - NAc * v
        qO = QinO + NAo * v
        # face impedances Z_f sqrt(beta_eff / beta) and their pressure derivatives
        ZfC = self.ZfC * math.sqrt(bC / beta)
        ZfO = self.ZfO * math.sqrt(bO / beta)
        dZfC = 0.5 * ZfC * dbC / bC
        dZfO = 0.5 * ZfO * dbO / bO
        add_chamber_partials(J, bC, dbC, VC, NAc, qC, bO, dbO, VO, NAo, qO)
        return qC, qO, ZfC, ZfO, dZfC, dZfO

    def _jac_ram(self, J: np.ndarray, s: list[float], db: dict, dc: dict, faces: tuple) -> None:
        """Rows of x, v (per operator) and of the LuGre state."""
        qC, qO, ZfC, ZfO, dZfC, dZfO = faces
        x, v = s[0], s[1]
        Ac, Ao = self.Ac, self.Ao
        m = self.m
        z = s[self.iz] if self.iz >= 0 else 0.0
        _, dFf_dv, dFf_dz, _ = self.friction(v, z)
        dFd = (
            drag_force(v, self.mud_rho, self.mud_mu, self.drag_area, self.drag_length)[1]
            if self.drag_area > 0.0
            else 0.0
        )
        dFsh = self.shear.force(x)[1] if self.shear is not None else 0.0
        _, dFst_dx, dFst_dv = self.stop(x, v)
        J[0, 1] = 1.0
        J[1, 0] = -(dFsh + dFst_dx) / m
        J[1, 1] = -(dFf_dv + dFd + dFst_dv + ZfC * Ac * self.NAc + ZfO * Ao * self.NAo) / m
        J[1, 2] = Ac * (1.0 + dZfC * qC) / m
        J[1, 3] = -Ao * (1.0 + dZfO * qO) / m
        if self.closing:
            _add(J, 1, ZfC * Ac / m, db)
            _add(J, 1, ZfO * Ao / m, dc)
        else:
            _add(J, 1, -ZfC * Ac / m, dc)
            _add(J, 1, -ZfO * Ao / m, db)
        if self.iz >= 0:
            iz = self.iz
            J[1, iz] = -dFf_dz / m
            h = self._lugre(v, z)
            J[iz, 1] = h[4]
            J[iz, iz] = h[5]

    # ------------------------------------------------------------------ outputs
    def output_names(self) -> list[tuple[str, str]]:
        """Names and units of the series :meth:`outputs` returns, in order."""
        closing = self.closing
        names = [
            ("x", "m"),
            ("v", "m/s"),
            ("p_close_chamber", "Pa"),
            ("p_open_chamber", "Pa"),
        ]
        if self.la is not None:
            names.append(("p_spm_close" if closing else "p_spm_open", "Pa"))
        if self.ld is not None:
            names.append(("p_spm_open" if closing else "p_spm_close", "Pa"))
        names += [
            ("p_regulator", "Pa"),
            ("p_vent", "Pa"),
            ("Q_supply", "m^3/s"),
            ("Q_close", "m^3/s"),
            ("Q_open", "m^3/s"),
            ("Q_vent", "m^3/s"),
            ("spm_signal", "-"),
            ("F_pressure", "N"),
            ("F_well", "N"),
            ("F_friction", "N"),
            ("F_drag", "N"),
            ("F_shear", "N"),
            ("F_stop", "N"),
            ("F_net", "N"),
            ("V_delivered", "m^3"),
            ("V_chamber_in", "m^3"),
        ]
        if self.bank is not None:
            names.append(("p_bank", "Pa"))
        if self.iz >= 0:
            names.append(("z", "m"))
        # last, so that the columns before it keep their places in the CSV
        names.append(("p_close_face", "Pa"))
        if self.iT >= 0:  # the thermal gas law only
            names.append(("T_gas", "K"))
        return names

    def outputs(self, t: float, y: np.ndarray) -> list[float]:
        """Values of :meth:`output_names` at (t, y), SI."""
        s = y.tolist()
        x, v, pC, pO = s[0], s[1], s[2], s[3]
        Vs = s[self.iVs]
        Qa, Qb, Qc, Qd = self._flows(t, s)
        T = self.gas_temperature(s)
        p_src = self.source_outlet(Vs, Qa, T)[0]  # at the flow out of the regulator
        row = [x, v, pC, pO]
        if self.la is not None:
            row.append(s[self.ipU])
        if self.ld is not None:
            row.append(s[self.ipD])
        # nominal directions: supply -> close chamber, open chamber -> vent
        if self.closing:
            Qs, Qcl, Qop, Qv = Qa, Qb, Qc, Qd
        else:
            Qs, Qcl, Qop, Qv = Qa, -Qc, -Qb, Qd
        z = s[self.iz] if self.iz >= 0 else 0.0
        Ff = self.friction(v, z)[0]
        Fd = (
            drag_force(v, self.mud_rho, self.mud_mu, self.drag_area, self.drag_length)[0]
            if self.drag_area > 0.0
            else 0.0
        )
        Fsh = self.shear.force(x)[0] if self.shear is not None else 0.0
        Fst = self.stop(x, v)[0]
        Fp = self.face_force(v, pC, pO, Qb, Qc)
        Fw = self.p_well * self.Ar
        row += [
            p_src,
            self.p_vent,
            Qs,
            Qcl,
            Qop,
            Qv,
            self.spm_opening(t),
            Fp,
            Fw,
            Ff,
            Fd,
            Fsh,
            Fst,
            Fp - Fw - Ff - Fd - Fsh - Fst,
            Vs,
            s[self.iVin],
        ]
        if self.bank is not None:
            row.append(self.bank_pressure(Vs, T)[0])
        if self.iz >= 0:
            row.append(z)
        row.append(self.face_pressures(v, pC, pO, Qb, Qc)[0])
        if T is not None:
            row.append(T)
        return row

    # ------------------------------------------------------------------ quasi-statics
    def drive_force_bound(self, y: np.ndarray) -> float:
        """Upper bound of the force the fluid can still exert in the travel direction [N].

        Per operator. Pressurised side: max(chamber, SPM node, static) + sum Z |Q| of
        its lines (Joukowsky: stopping a column at once raises its end by Z Q); return
        side: min(chamber, node, static) - sum Z |Q| (lines.Lines.surges). See
        solver._Run._stall_margin.
        """
        pPs, pRs = self.static_pressures(float(y[self.iVs]), self.gas_temperature(y))
        iP, iR = (2, 3) if self.closing else (3, 2)
        pP = max(float(y[iP]), pPs)
        pR = min(float(y[iR]), pRs)
        if self.ipU >= 0:
            pP = max(pP, float(y[self.ipU]))
        if self.ipD >= 0:
            pR = min(pR, float(y[self.ipD]))
        surge_P, surge_R = self.circuit.surges(y)
        pP += surge_P
        pR -= surge_R
        if self.closing:
            return pP * self.Ac - pR * self.Ao - self.p_well * self.Ar + self.p_amb * self.At
        return pP * self.Ao - pR * self.Ac + self.p_well * self.Ar - self.p_amb * self.At

    def resist_force_static(self, x: float) -> float:
        """Largest resistance to the ram at rest at x [N]: break-away + shear (in contact)."""
        F = self.F_static
        # the pipe counts once the blade touches it: a slow ram short of the pipe
        # still travels on to it (and stalls there if it cannot shear)
        if self.shear is not None and self.closing and x >= self.shear.x_contact:
            F += self.shear.max_ahead(x)
        return F
