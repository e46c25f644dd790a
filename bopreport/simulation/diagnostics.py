"""What a finished run says about itself: its outcome, its warnings, its static balance.

Pure functions of the :class:`~bopreport.simulation.model.Model` and the sampled
series: the run's outcome as a typed record (text.outcome words it), with the
quasi-static balance of :mod:`bopreport.simulation.requirement` (the one thesis eq.
48/49), the close-volume conservation check, cavitation warnings, and the inputs that
left the validity range of a correlation (each range taken from the correlation's
record).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bopreport.constants import P_ATM
from bopreport.hydraulics.aeration import CAVITATION_PRESSURE, compliance_integral
from bopreport.hydraulics.drag import HAIDER_LEVENSPIEL, drag_reynolds
from bopreport.hydraulics.fittings import CHOKE_FL
from bopreport.hydraulics.friction import COLEBROOK, LAMINAR_RE
from bopreport.simulation.findings import Finding
from bopreport.simulation.model import SEAL_FRICTION, Model
from bopreport.simulation.requirement import static_balance

CONSERVATION_TOLERANCE = 0.005  # of A S, for the close-volume check

EVENT_TEXT = {
    "closed": "ram at full stroke (rams meet)",
    "opened": "ram fully open",
    "stalled": "ram at rest short of its end of travel, static force insufficient",
    "sealed": "close-chamber pressure reached the seal pressure",
    "contact": "ram blade meets the pipe",
    "severed": "pipe severed",
}


@dataclass(frozen=True)
class RunEnd:
    """How a run ended, as the message needs it (times [s], pressures [Pa])."""

    y_final: np.ndarray
    closing_time: float | None
    seal_time: float | None
    seal_pressure: float | None
    stalled_at: float | None
    horizon: float
    bank_at_close: float | None = None  # accumulator bank pressure at full stroke [Pa]
    static_at_set_point: float | None = None  # close chamber, at the set point [Pa]


# ------------------------------------------------------------------ quasi-statics
def quasi_static(m: Model, V_src: float, T_gas: float | None = None) -> dict[str, float]:
    """Static force balance with no flow at the bank state V_src (thesis eq. 48/49;
    T_gas [K] the thermal gas law's gas temperature).

    Per operator: with ``operator_count`` N > 1 each operator carries these forces
    (the static pressures, and so the required regulator pressures, do not depend on
    N). Keys: regulator_pressure, chamber_static_pressure, available_force,
    resisting_force, required_regulator_pressure, and for a pipe peak_shear_force and
    required_regulator_pressure_shear.
    """
    p_src, _ = m.source_pressure(V_src, 0.0, T_gas)
    shear = m.shear.peak if m.shear is not None else 0.0
    b = static_balance(m.params, m.scenario.operation, p_src, shear)
    qs = {
        "regulator_pressure": b.source_pressure,
        "chamber_static_pressure": b.chamber_pressure,
        "available_force": b.available_force,
        "resisting_force": b.resisting_force,
        "required_regulator_pressure": b.required_pressure,
    }
    if m.shear is not None:
        qs["peak_shear_force"] = b.shear_force
        qs["required_regulator_pressure_shear"] = b.required_pressure_shear
    return qs


# ------------------------------------------------------------------ the outcome
def outcome(m: Model, end: RunEnd, qs: dict[str, float]) -> Finding:
    """How the run ended, as a typed record (text.outcome says it in words): the times,
    or why the ram did not get there, with the numbers in SI."""
    if end.closing_time is not None:
        return _done(m, end)
    return _stall(m, end, qs)


def _done(m: Model, end: RunEnd) -> Finding:
    if not m.closing:
        return Finding("run_opened", t0=end.closing_time)
    if end.seal_time is not None:
        values = {"seal_pressure": end.seal_pressure or 0.0}
        return Finding("run_sealed", t0=end.closing_time, t1=end.seal_time, values=values)
    values = {"reached": float(end.y_final[2]), "needed": end.seal_pressure or 0.0}
    if end.bank_at_close is not None:
        values["bank_at_close"] = end.bank_at_close
    if end.static_at_set_point is not None:
        values["static_at_set_point"] = end.static_at_set_point
    return Finding("run_no_seal", t0=end.closing_time, values=values)


def _stall(m: Model, end: RunEnd, qs: dict[str, float]) -> Finding:
    x_end = float(end.y_final[0])
    v_end = float(end.y_final[1])
    travel = x_end if m.closing else m.S - x_end
    where = "close" if m.closing else "open"
    values = {
        "travel": max(travel, 0.0),
        "stroke": m.S,
        "available": qs["available_force"],
        "resisting": qs["resisting_force"],
        "supply": qs["regulator_pressure"],
        "operators": float(m.N),
    }
    if m.shear is not None and x_end > m.shear.x_contact and m.shear.max_ahead(x_end) > 0:
        values["peak_shear"] = m.shear.peak
        values["required"] = qs["required_regulator_pressure_shear"]
        return Finding("run_cannot_shear", where=where, values=values)
    p_req = qs["required_regulator_pressure"]
    if end.stalled_at is not None or p_req > values["supply"]:
        values["required"] = p_req
        if m.bank is not None:
            drawn = float(end.y_final[m.iVs])
            p_bank = m.bank_pressure(drawn, m.gas_temperature(end.y_final))[0]
            if p_bank - m.reg_drop < p_req:  # the bank, not the set point, stopped it
                values["bank"] = p_bank
                values["drawn"] = drawn
                values["usable"] = m.bank.V0 - m.bank.V1  # liquid above its precharge
        return Finding("run_does_not_move", where=where, values=values)
    values["speed"] = abs(v_end)
    return Finding("run_too_slow", where=where, t1=end.horizon, values=values)


# ------------------------------------------------------------------ checks
def conservation_warning(m: Model, series: dict, i: int, delivered: float) -> Finding | None:
    """Fluid into the pressurised chamber = swept volume + compression (docs/model.md section 6).

    ``i`` is the sample of the end of travel; a warning when the balance misses by
    more than :data:`CONSERVATION_TOLERANCE` of A S.
    """
    x = series["x"][: i + 1]
    if m.closing:
        p = series["p_close_chamber"][: i + 1]
        V = m.VC0 + m.NAc * x
        swept = m.NAc * (x[-1] - x[0])
        ref = m.NAc * m.S
    else:
        p = series["p_open_chamber"][: i + 1]
        V = m.VO0 - m.NAo * x
        swept = m.NAo * (x[0] - x[-1])
        ref = m.NAo * m.S
    # sum of V dG, G = integral dp / beta_eff (exact per interval at constant V)
    G = compliance_integral(p, m.beta, m.air)
    compression = float(np.sum(0.5 * (V[1:] + V[:-1]) * np.diff(G)))
    expected = swept + compression
    err = (delivered - expected) / ref
    if abs(err) <= CONSERVATION_TOLERANCE:
        return None
    values = {"delivered": delivered, "expected": expected, "error": err}
    return Finding("volume_check", values=values)


_NODES = {
    "p_close_chamber": "close chamber",
    "p_open_chamber": "open chamber",
    "p_spm_close": "SPM close valve node",
    "p_spm_open": "SPM open valve node",
}


def cavitation_warnings(m: Model, t: np.ndarray, series: dict) -> list[Finding]:
    """One finding per node whose absolute pressure fell below CAVITATION_PRESSURE."""
    limit = CAVITATION_PRESSURE - P_ATM  # gauge
    out = []
    for key, node in _NODES.items():
        p = series.get(key)
        if p is None:
            continue
        low = p < limit
        if not low.any():
            continue
        i = int(np.argmin(p))
        idx = np.nonzero(low)[0]
        values = {
            "limit_absolute": CAVITATION_PRESSURE,
            "lowest": float(p[i]),  # gauge [Pa]
            "t_lowest": float(t[i]),
            "air": m.air,  # free air at atmospheric pressure, of the liquid volume
        }
        t0, t1 = float(t[idx[0]]), float(t[idx[-1]])
        out.append(Finding("cavitation", where=node, t0=t0, t1=t1, values=values))
    return out


# ------------------------------------------------------------------ correlation ranges
def range_warnings(m: Model, series: dict) -> list[Finding]:
    """Inputs of the run outside a correlation's range, and other limits of the model."""
    lines = _line_ranges(m, series)
    bank = _bank_limits(m, series) + _regulator_range(m, series)
    return lines + _drag_range(m, series) + bank + _lugre_range(m)


def _line_ranges(m: Model, series: dict) -> list[Finding]:
    re_range = COLEBROOK.range("Re")
    ed_high = COLEBROOK.range("relative roughness").high
    out = []
    for ln in m.lines:
        Qmax = float(np.max(np.abs(series[f"Q_{ln.name}"])))
        for seg_names, D, eD, c_re in ln.segment_groups:
            Re = c_re * Qmax
            line = {"where": f"{ln.name} line", "parts": tuple(seg_names)}
            if eD > ed_high:
                values = {"relative_roughness": eD, "range_high": ed_high, "diameter": D}
                out.append(Finding("friction_roughness", **line, values=values))
            if Re > re_range.high:
                values = {
                    "reynolds": Re,
                    "range_low": re_range.low,
                    "range_high": re_range.high,
                    "diameter": D,
                }
                out.append(Finding("friction_reynolds_high", **line, values=values))
            elif LAMINAR_RE < Re < re_range.low:
                values = {"reynolds": Re, "diameter": D}
                out.append(Finding("friction_transitional", **line, values=values))
    return out


def _drag_range(m: Model, series: dict) -> list[Finding]:
    if not m.drag_area > 0.0:
        return []
    vmax = float(np.max(np.abs(series["v"])))
    Re = drag_reynolds(vmax, m.mud_rho, m.mud_mu, m.drag_length)
    re_max = HAIDER_LEVENSPIEL.range("Re").high
    if Re <= re_max:
        return []
    return [Finding("drag_reynolds", where="ram", values={"reynolds": Re, "range_high": re_max})]


def _bank_limits(m: Model, series: dict) -> list[Finding]:
    if m.bank is None:
        return []
    out = []
    V = float(np.max(series["V_delivered"]))
    if m.bank.stored_volume <= V:
        values = {"asked": V, "stored": m.bank.stored_volume}
        out.append(Finding("bank_emptied", where="accumulator bank", values=values))
    mop = m.params.supply.minimum_operating_pressure
    pmin = float(np.min(series["p_bank"]))
    if mop is not None and pmin < mop:
        values = {"lowest": pmin, "minimum_operating": mop}
        out.append(Finding("bank_below_mop", where="accumulator bank", values=values))
    return out


def _regulator_range(m: Model, series: dict) -> list[Finding]:
    """The regulator's orifice law beyond its non-choked range: where the bank less the
    drop and the orifice loss set the outlet (below the set point), a loss k q^2 above
    F_L^2 of the bank's absolute pressure is choked, cavitating flow (ISA-75.01.01), which
    the law passes more of than the valve does."""
    if not m.reg_k or m.bank is None:
        return []
    q, p_bank = series["Q_supply"], series["p_bank"]
    dp = m.reg_k * q * np.abs(q)
    open_ = p_bank - m.reg_drop - dp < m.p_set
    ratio = np.where(open_, dp / (CHOKE_FL * CHOKE_FL * (p_bank + P_ATM)), 0.0)
    i = int(np.argmax(ratio))
    if not ratio[i] > 1.0:
        return []
    values = {"drop": float(dp[i]), "inlet": float(p_bank[i]), "fl": CHOKE_FL}
    return [Finding("regulator_choked", where="regulator", values=values)]


def _lugre_range(m: Model) -> list[Finding]:
    if m.fr_model != "lugre":
        return []
    deflection = m.F_static / m.sig0
    if SEAL_FRICTION["lugre"].ranges[0].contains(deflection):
        return []
    return [Finding("lugre_deflection", where="seal friction", values={"deflection": deflection})]


def peaks(series: dict[str, np.ndarray], i_reach: int | None) -> dict[str, float]:
    """Extremes of the series; the impact velocity at sample ``i_reach`` (end of travel)."""
    peaks: dict[str, float] = {
        "peak_close_pressure": float(np.max(series["p_close_chamber"])),
        "peak_open_pressure": float(np.max(series["p_open_chamber"])),
        "peak_velocity": float(np.max(np.abs(series["v"]))),
        "peak_shear_force": float(np.max(series["F_shear"])),
        "peak_stop_force": float(np.max(np.abs(series["F_stop"]))),
        "min_regulator_pressure": float(np.min(series["p_regulator"])),
    }
    for ln in ("supply", "close", "open", "vent"):
        peaks[f"peak_flow_{ln}"] = float(np.max(np.abs(series[f"Q_{ln}"])))
    if i_reach is not None:
        peaks["impact_velocity"] = float(abs(series["v"][i_reach]))
    if "p_bank" in series:
        peaks["min_bank_pressure"] = float(np.min(series["p_bank"]))
    return peaks
