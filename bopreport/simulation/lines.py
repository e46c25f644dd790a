"""The hydraulic lines of one operation: losses, inertance, wave impedance, flows.

An operation's circuit, in flow order (closing shown; opening swaps the two function
lines)::

    source -> [a supply] -> U -> [b pressurised] -> chamber | piston | chamber ->
    [c return] -> D -> [d vent] -> vent

Every non-empty line is one rigid fluid column with one inertial flow state Q (in the
operation's flow direction) and, in parallel with its inertance, its wave impedance
Z = I c / L, so that the flow through it, Q_t, solves

    Z (Q_t - Q) + loss(Q_t) = p_up - p_down - rho g dz,    I dQ/dt = Z (Q_t - Q)

with loss = sum_seg phi(Re) mu L Q / (2 D^2 A) + (sum K / A^2 + s(t)^-2 sum K_spm / A^2)
rho Q|Q| / 2 (phi = f Re, :mod:`bopreport.hydraulics.friction`): the laws
:func:`~bopreport.hydraulics.scalar.line_loss` and
:func:`~bopreport.hydraulics.scalar.line_flow`, which this module re-exports. An empty
supply or vent line has no state: the source or the vent connects to the function line.
docs/model.md derives each term.
"""

from __future__ import annotations

import math

from bopreport.constants import G
from bopreport.hydraulics.friction import pipe_loss_coefficient
from bopreport.hydraulics.scalar import (  # the laws, written once
    line_flow,
    line_loss,
    source_line_flow,
)
from bopreport.parameters import Circuit, Line

__all__ = [
    "FACE_IMPEDANCE",
    "LINE_IMPEDANCE",
    "LineModel",
    "Lines",
    "face_impedance",
    "line_flow",
    "line_loss",
    "source_line_flow",
]

FACE_IMPEDANCE = 1.0  # x rho c L / V of the adjoining line, at each chamber face [-]
LINE_IMPEDANCE = 1.0  # x the line's characteristic impedance I c / L [-]


def face_impedance(line: Line, rho: float, wave_speed: float) -> float:
    """Impedance Z_f = rho c L / V [Pa s/m^3] of a line at the chamber face it feeds.

    The chamber sees ``p + Z_f q``, q the net inflow that compresses it.
    """
    return FACE_IMPEDANCE * rho * wave_speed * line.length / line.volume


class LineModel:
    """Constants of one non-empty line for the right-hand side.

    Segments of equal bore and roughness are merged (their losses add linearly in L).
    ``sign`` is +1 when the operation's flow runs in the line's nominal direction
    (supply -> close chamber, open chamber -> vent), -1 otherwise (opening).
    """

    def __init__(
        self, line: Line, sign: int, ramped: bool, rho: float, mu: float, wave_speed: float
    ):
        self.name = line.name
        self.sign = sign
        self.volume = line.volume
        self.inertance = sum(rho * s.length / s.area for s in line.segments)
        self.dz = sign * line.elevation_change
        merged: dict[tuple[float, float], float] = {}
        names: dict[tuple[float, float], list[str]] = {}
        for s in line.segments:
            key = (s.inner_diameter, s.roughness)
            merged[key] = merged.get(key, 0.0) + s.length
            names.setdefault(key, []).append(s.name)
        groups = []
        self.segment_groups = []  # (names, D, eD, c_re) for the range warnings
        nu = mu / rho
        for (D, eps), L in merged.items():
            A = math.pi / 4.0 * D * D
            c_re = D / (A * nu)  # Re per unit flow [s/m^3]
            groups.append((c_re, pipe_loss_coefficient(L, D, mu), eps / D / 3.7))
            self.segment_groups.append((tuple(names[(D, eps)]), D, eps / D, c_re))
        self.groups = tuple(groups)
        kq_fixed = 0.0
        kq_spm = 0.0
        for c in line.components:
            kq = c.count * c.loss_coefficient * rho / (2.0 * c.area * c.area)
            if c.role == "spm_valve" and ramped:
                kq_spm += kq
            else:
                kq_fixed += kq
        self.kq_fixed = kq_fixed
        self.kq_spm = kq_spm
        # Wave impedance in parallel with the inertance: Z = I c / L, c = sqrt(beta/rho).
        # Below the line's acoustic frequency c/L the column is rigid (inertance);
        # above it the line behaves as its characteristic impedance rho c / A, the
        # correct high-frequency limit of a transmission line, which damps the ram on
        # its fluid springs as wave radiation does in the real line.
        self.Z = LINE_IMPEDANCE * self.inertance * wave_speed / line.length
        self.ZI = self.Z / self.inertance


class Lines:
    """The four line positions of an operation: a supply, b pressurised, c return, d vent.

    ``a`` and ``d`` are None for an empty supply or vent line. :meth:`bind` gives the
    state indices once the model has laid out its state vector; :meth:`flows` and
    :meth:`partials` then read the states they need from it.
    """

    def __init__(
        self, circ: Circuit, closing: bool, rho: float, mu: float, wave_speed: float, p_vent: float
    ):
        if closing:
            b_line, c_line, sign = circ.close, circ.open, 1
        else:
            b_line, c_line, sign = circ.open, circ.close, -1
        if b_line.is_empty or c_line.is_empty:
            raise ValueError("the close and open lines need at least one segment each")
        c = wave_speed
        self.a = None if circ.supply.is_empty else LineModel(circ.supply, 1, True, rho, mu, c)
        self.b = LineModel(b_line, sign, True, rho, mu, c)
        self.c = LineModel(c_line, sign, False, rho, mu, c)
        self.d = None if circ.vent.is_empty else LineModel(circ.vent, 1, False, rho, mu, c)
        self.present = [ln for ln in (self.a, self.b, self.c, self.d) if ln is not None]
        self.rhog = rho * G
        self.p_vent = p_vent
        self.iQa = self.iQb = self.iQc = self.iQd = self.ipU = self.ipD = -1
        self.iP = self.iR = self.iVs = -1

    def bind(
        self, iQa: int, iQb: int, iQc: int, iQd: int, ipU: int, ipD: int, iP: int, iR: int, iVs: int
    ) -> None:
        """State indices of the flows, the SPM nodes, the chambers (pressurised P,
        return R) and the source volume; -1 for an absent state."""
        self.iQa, self.iQb, self.iQc, self.iQd = iQa, iQb, iQc, iQd
        self.ipU, self.ipD, self.iP, self.iR, self.iVs = ipU, ipD, iP, iR, iVs

    def flows(
        self, s: list[float], p_src: float, ramp: float, reg: tuple | None = None
    ) -> tuple[float, float, float, float]:
        """Line flows Q_t of the positions a, b, c, d at state s [m^3/s].

        ``ramp`` = s(t)^-2 multiplies the SPM valves' loss. An empty supply (vent) line
        carries the flow of the function line next to it. ``reg``: a regulator whose
        outlet falls with its flow (:meth:`Model.regulator
        <bopreport.simulation.model.Model.regulator>`), which the first line's flow
        then solves with (:func:`~bopreport.hydraulics.scalar.source_line_flow`).
        """
        rhog = self.rhog
        a, b, c, d = self.a, self.b, self.c, self.d
        if a is not None:
            pU = s[self.ipU]
            kq = a.kq_fixed + a.kq_spm * ramp
            if reg is None:
                dp0 = p_src - pU - rhog * a.dz
                Qa, _ = line_flow(s[self.iQa], dp0, a.groups, kq, a.Z)
            else:
                Qa = source_line_flow(s[self.iQa], pU + rhog * a.dz, a.groups, kq, a.Z, *reg)[0]
            p_up = pU
        else:
            p_up = p_src
        kq = b.kq_fixed + b.kq_spm * ramp
        if a is None and reg is not None:
            Qb = source_line_flow(s[self.iQb], s[self.iP] + rhog * b.dz, b.groups, kq, b.Z, *reg)[0]
        else:
            dp0 = p_up - s[self.iP] - rhog * b.dz
            Qb, _ = line_flow(s[self.iQb], dp0, b.groups, kq, b.Z)
        if a is None:
            Qa = Qb
        if d is not None:
            pD = s[self.ipD]
            dp0 = pD - self.p_vent - rhog * d.dz
            Qd, _ = line_flow(s[self.iQd], dp0, d.groups, d.kq_fixed, d.Z)
            p_dn = pD
        else:
            p_dn = self.p_vent
        Qc, _ = line_flow(s[self.iQc], s[self.iR] - p_dn - rhog * c.dz, c.groups, c.kq_fixed, c.Z)
        if d is None:
            Qd = Qc
        return Qa, Qb, Qc, Qd

    def _partial(
        self, ln: LineModel, iQ: int, up: int, dn: int, p_up: float, p_dn: float, kq: float,
        s: list[float], dpsrc: float, reg: tuple | None = None,
    ) -> tuple[int, dict[int, float], float]:  # fmt: skip
        if up < 0 and reg is not None:  # fed by a regulator whose outlet falls with flow
            Qt, dloss, _, dpsrc = source_line_flow(
                s[iQ], p_dn + self.rhog * ln.dz, ln.groups, kq, ln.Z, *reg
            )
        else:
            Qt, dloss = line_flow(s[iQ], p_up - p_dn - self.rhog * ln.dz, ln.groups, kq, ln.Z)
        g = 1.0 / (ln.Z + dloss)
        d = {iQ: ln.Z * g}
        if up >= 0:
            d[up] = d.get(up, 0.0) + g
        elif dpsrc != 0.0:  # upstream end at the source: depends on V_src
            d[self.iVs] = d.get(self.iVs, 0.0) + g * dpsrc
        if dn >= 0:
            d[dn] = d.get(dn, 0.0) - g
        return iQ, d, Qt

    def partials(
        self, s: list[float], p_src: float, dpsrc: float, ramp: float, reg: tuple | None = None
    ) -> list[tuple[int, dict[int, float], float]]:
        """For each position a, b, c, d: (index of its Q state or -1, dQ_t/d state, Q_t).

        ``dpsrc`` is d p_src / d V_src (a bank-fed source); ``reg`` as in :meth:`flows`
        (the first line's flow and its partials then solve with the regulator's outlet
        at that flow); an empty line repeats its neighbour's entry with index -1.
        """
        a, b, c, d = self.a, self.b, self.c, self.d
        iP, iR = self.iP, self.iR
        one = self._partial
        res: list[tuple[int, dict[int, float], float]] = []
        if a is not None:
            pU = s[self.ipU]
            kq = a.kq_fixed + a.kq_spm * ramp
            res.append(one(a, self.iQa, -1, self.ipU, p_src, pU, kq, s, dpsrc, reg))
            ub, pub = self.ipU, pU
        else:
            ub, pub = -1, p_src
        kqb = b.kq_fixed + b.kq_spm * ramp
        rb = one(b, self.iQb, ub, iP, pub, s[iP], kqb, s, dpsrc, reg)
        if a is None:
            res.append((-1, rb[1], rb[2]))
        res.append(rb)
        if d is not None:
            pD = s[self.ipD]
            rc = one(c, self.iQc, iR, self.ipD, s[iR], pD, c.kq_fixed, s, dpsrc)
            rd = one(d, self.iQd, self.ipD, -1, pD, self.p_vent, d.kq_fixed, s, dpsrc)
            res += [rc, rd]
        else:
            rc = one(c, self.iQc, iR, -1, s[iR], self.p_vent, c.kq_fixed, s, dpsrc)
            res += [rc, (-1, rc[1], rc[2])]
        return res

    def surges(self, y) -> tuple[float, float]:
        """Joukowsky surges sum Z |Q| [Pa] of the pressurised (a, b) and return (c, d) sides.

        Stopping a column at once raises (lowers) its end pressure by Z Q.
        """
        surge_p = self.b.Z * abs(y[self.iQb])
        if self.a is not None:
            surge_p += self.a.Z * abs(y[self.iQa])
        surge_r = self.c.Z * abs(y[self.iQc])
        if self.d is not None:
            surge_r += self.d.Z * abs(y[self.iQd])
        return surge_p, surge_r
