"""Lines as wave-carrying conduits: each line split into N cells on a staggered grid.

The option ``SolverSettings.line_segments = N > 1``. Every non-empty
line of the circuit (:mod:`bopreport.simulation.lines` names them a supply, b pressurised,
c return, d vent) is cut into N cells of equal length. Each cell carries one flow state
(its inertance and loss); each joint between two cells is a pressure node holding half of
each neighbour's volume, so a line is a ladder of lumped R-L-C sections::

    p_0 -[I_1, R_1]- p_1 -[I_2, R_2]- p_2 ... p_{N-1} -[I_N, R_N]- p_N

    Z_k (Q_t,k - Q_k) + loss_k(Q_t,k) = p_{k-1} - p_k - rho g dz_k
    I_k dQ_k/dt = Z_k (Q_t,k - Q_k)
    C_j dp_j/dt = Q_t,j - Q_t,j+1,   C_j = V_j / beta_eff(p_j) + sum A dx / K_wall

I_k = sum rho dx / A is the cell's inertance, Q_t,k the flow through it. The end nodes
p_0 and p_N are the circuit's own: the source, the SPM nodes U and D, the chambers and
the vent, each holding its half cell as the lumped model holds half a line. The wave
speed of a cell is c = sqrt(K_eff / rho) with ``1/K_eff = 1/beta + 1/K_wall``
(:mod:`bopreport.hydraulics.compliance`: Korteweg for a steel pipe with a wall
thickness, the data sheet's volumetric expansion for a hose; a rigid wall otherwise).
The losses are the lumped model's correlations (:func:`bopreport.simulation.lines.line_loss`)
over each cell's share of the segments; the fittings' K is spread evenly over the cells
(their places along the line are not known), the SPM valve sits in the cell at the SPM
node.

Z_k = I_k c / dx_k (rho c / A for a uniform cell) in parallel with each cell's inertance
is the lumped model's line impedance applied per cell: below the cell's frequency c/dx
the cell is its inertance; above it (where an N-cell ladder no longer carries waves: its
cut-off is 2 c / dx) the cell is the line's characteristic impedance, so waves the grid
cannot resolve are absorbed, not reflected. It dissipates (Z (Q_t - Q)^2 >= 0) and its
effect on resolved waves vanishes as 1/N. The face-impedance term of the lumped model
(``face=True``, its default) is kept, with rho c dx / V of the cell at each chamber:
docs/model.md section "Lines as wave-carrying conduits" says what it does. With N = 1
the equations are the lumped model's.

The state layout differs from the lumped one (``Q_b1 .. Q_bN``, ``p_b1 .. p_b(N-1)`` ...),
so :class:`SegmentedModel` has its own right-hand side and Jacobian and reuses the rest of
:class:`~bopreport.simulation.model.Model` (ram forces, source, outputs, quasi-statics).
"""

from __future__ import annotations

import math

import numpy as np

from bopreport.hydraulics.compliance import HOSE_EXPANSION, KORTEWEG
from bopreport.hydraulics.correlation import Correlation
from bopreport.parameters import Line, Parameters
from bopreport.simulation.line_cells import Cell, split_line
from bopreport.simulation.lines import FACE_IMPEDANCE, line_flow, source_line_flow
from bopreport.simulation.model import Model
from bopreport.simulation.scenarios import Scenario

# Convergence rule for N: double N until the closing time moves less than
# this fraction (docs/model.md "Lines as wave-carrying conduits").
CONVERGENCE = 1.0e-3
MAX_SEGMENTS = 256


def _add(J: np.ndarray, row: int, coef: float, d: list[tuple[int, float]]) -> None:
    """J[row, j] += coef d_j for the partials d of one cell's flow."""
    for j, val in d:
        J[row, j] += coef * val


class SegmentedModel(Model):
    """The ram-closing ODE with every line as N cells (see the module docstring).

    States: ``x, v, p_C, p_O``, the cells' flows per line (``Q_a1 .. Q_dN``), ``p_U``,
    ``p_D``, the lines' inner nodes (``p_a1 .. p_d(N-1)``), ``V_src, V_in`` and ``z``.
    """

    def __init__(
        self,
        params: Parameters,
        scenario: str | Scenario,
        segments: int | None = None,
        face: bool = True,
    ):
        self.face = face  # keep the lumped model's face-impedance term (docs/model.md)
        self.n_cells = int(segments if segments is not None else params.solver.line_segments)
        if not 1 <= self.n_cells <= MAX_SEGMENTS:
            raise ValueError(f"line_segments must be 1 to {MAX_SEGMENTS}, got {self.n_cells}")
        super().__init__(params, scenario)

    # ------------------------------------------------------------------ constants
    def _init_volumes(self, params: Parameters) -> None:
        super()._init_volumes(params)  # the lumped volumes and their checks
        circ, n, closing = params.circuit, self.n_cells, self.closing
        b_line, c_line = (circ.close, circ.open) if closing else (circ.open, circ.close)
        sign = 1 if closing else -1
        mu = params.fluid.dynamic_viscosity
        spec = {
            "a": (circ.supply, 1, -1, True),
            "b": (b_line, sign, 0, True),
            "c": (c_line, sign, -1, False),
            "d": (circ.vent, 1, 0, False),
        }
        self.cells: dict[str, tuple[Cell, ...]] = {}
        for pos, (line, sg, spm_end, ramped) in spec.items():
            if not line.is_empty:
                self.cells[pos] = split_line(line, sg, spm_end, n, ramped, self.rho, mu, self.beta)
        a, b, c, d = (self.cells.get(k) for k in "abcd")
        cyl, N = params.cylinder, self.N
        # the chambers and the SPM nodes hold half of their neighbouring cells
        P_half, R_half = 0.5 * b[-1].volume, 0.5 * c[0].volume
        self.W_P, self.W_R = 0.5 * b[-1].wall, 0.5 * c[0].wall
        C_half, O_half = (P_half, R_half) if closing else (R_half, P_half)
        self.VC0 = N * cyl.dead_volume_close + C_half
        self.VO0 = N * (cyl.dead_volume_open + self.Ao * self.S) + O_half
        self.WC, self.WO = (self.W_P, self.W_R) if closing else (self.W_R, self.W_P)
        self.VU_b = 0.5 * b[0].volume if a else 0.0  # the pressurised line's part of U
        self.VU = 0.5 * a[-1].volume + 0.5 * b[0].volume if a else 0.0
        self.WU = 0.5 * a[-1].wall + 0.5 * b[0].wall if a else 0.0
        self.VD = 0.5 * c[-1].volume + 0.5 * d[0].volume if d else 0.0
        self.WD = 0.5 * c[-1].wall + 0.5 * d[0].wall if d else 0.0
        # the lumped model's face impedance rho c L / V, of the cell at each chamber
        # (the whole line when N = 1); model.Model scales it with sqrt(beta_eff / beta)
        c_liq = math.sqrt(self.beta / self.rho)
        ZP, ZR = (
            FACE_IMPEDANCE * self.rho * c_liq * cell.length / cell.volume if self.face else 0.0
            for cell in (b[-1], c[0])
        )
        self.ZfC, self.ZfO = (ZP, ZR) if closing else (ZR, ZP)

    def numerics(self) -> dict[str, float]:
        out = super().numerics()
        out["line_segments"] = self.n_cells
        return out

    def correlations(self) -> tuple[Correlation, ...]:
        segs = [s for ln in self._lines_used() for s in ln.segments]
        extra = []
        if any(s.volumetric_expansion for s in segs):
            extra.append(HOSE_EXPANSION)
        if any(s.wall_thickness and not s.volumetric_expansion for s in segs):
            extra.append(KORTEWEG)
        return super().correlations() + tuple(extra)

    def _lines_used(self) -> list[Line]:
        circ = self.params.circuit
        return [ln for ln in (circ.supply, circ.close, circ.open, circ.vent) if not ln.is_empty]

    # ------------------------------------------------------------------ layout
    def _layout(self) -> None:
        n = self.n_cells
        names = ["x", "v", "p_C", "p_O"]
        first: dict[str, int] = {}
        for pos in self.cells:
            first[pos] = len(names)
            names += [f"Q_{pos}{k + 1}" for k in range(n)]
        self.ipU = self.ipD = self.iz = -1
        if "a" in self.cells:
            self.ipU = len(names)
            names.append("p_U")
        if "d" in self.cells:
            self.ipD = len(names)
            names.append("p_D")
        inner: dict[str, int] = {}
        for pos in self.cells:
            inner[pos] = len(names)
            names += [f"p_{pos}{k + 1}" for k in range(n - 1)]
        self._append_tail_states(names)
        self.iP, self.iR = (2, 3) if self.closing else (3, 2)
        self.q_first = first
        self.p_inner = inner
        # the lumped indices name the cell next to each chamber / node
        self.iQa = first["a"] + n - 1 if "a" in first else -1
        self.iQb = first["b"] + n - 1
        self.iQc = first["c"]
        self.iQd = first.get("d", -1)
        self.iQsrc = first["a"] if "a" in first else first["b"]
        self.iQvent = self.iQd if self.iQd >= 0 else first["c"] + n - 1
        self._build_graph()

    def _node(self, pos: str, j: int) -> int:
        """State index of node j (0..N) of line pos; -1 for the source or the vent."""
        n = self.n_cells
        if 0 < j < n:
            return self.p_inner[pos] + j - 1
        ends = {
            ("a", 0): -1,
            ("a", n): self.ipU,
            ("b", 0): self.ipU,
            ("b", n): self.iP,
            ("c", 0): self.iR,
            ("c", n): self.ipD,
            ("d", 0): self.ipD,
            ("d", n): -1,
        }
        return ends[(pos, j)]

    def _build_graph(self) -> None:
        """Flat tuples of the cells (branches) and the inner and SPM nodes for rhs/jac."""
        rhog = self.rhog
        branches = []
        for pos, cells in self.cells.items():
            for k, cell in enumerate(cells):
                branches.append(
                    (
                        self.q_first[pos] + k,
                        self._node(pos, k),
                        self._node(pos, k + 1),
                        1.0 / cell.inertance,
                        cell.groups,
                        cell.kq_fixed,
                        cell.kq_spm,
                        rhog * cell.dz,
                        cell.impedance,
                        cell.impedance / cell.inertance,
                    )
                )
        self.branches = tuple(branches)
        self.k0 = branches[0][0]  # the cells' flows are consecutive states from here
        nodes = []  # (state, liquid volume, wall compliance, inflow cell, outflow cell)
        for pos, cells in self.cells.items():
            q0 = self.q_first[pos]
            for j in range(1, self.n_cells):
                V = 0.5 * (cells[j - 1].volume + cells[j].volume)
                W = 0.5 * (cells[j - 1].wall + cells[j].wall)
                nodes.append((self.p_inner[pos] + j - 1, V, W, q0 + j - 1, q0 + j))
        if self.ipU >= 0:
            nodes.append((self.ipU, self.VU, self.WU, self.iQa, self.q_first["b"]))
        if self.ipD >= 0:
            nodes.append((self.ipD, self.VD, self.WD, self.q_first["c"] + self.n_cells - 1,
                          self.q_first["d"]))  # fmt: skip
        self.nodes = tuple(nodes)

    def _initial_state(self) -> None:
        super()._initial_state()
        y, s = self.y0, self.y0.tolist()
        p_src0 = self.source_pressure(0.0, 0.0, self.gas_temperature(y))[0]
        rhog, n = self.rhog, self.n_cells
        for pos, cells in self.cells.items():
            # hydrostatic from the end the line is held at: a from the source, b, c
            # and d from their downstream ends (b vented from its chamber side, as the
            # lumped model holds both chambers at the vent's static pressure)
            if pos == "a":
                p = p_src0
                for j in range(1, n):
                    p -= rhog * cells[j - 1].dz
                    y[self._node(pos, j)] = p
            else:
                end = self._node(pos, n)
                p = s[end] if end >= 0 else self.p_vent
                for j in range(n - 1, 0, -1):
                    p += rhog * cells[j].dz
                    y[self._node(pos, j)] = p

    # ------------------------------------------------------------------ rhs
    def _cell_flows(self, t: float, s: list[float], partials: bool = False) -> tuple[list, list]:
        """Through-flows Q_t of every cell (state order) and, with ``partials``, for each
        the pairs (state index, dQ_t/d state)."""
        ramp = self._ramp(t)
        p_src, dpsrc, reg = self._supply(s)
        p_vent = self.p_vent
        flows, parts = [], []
        for iQ, up, dn, _, groups, kqf, kqs, hz, Z, _ in self.branches:
            pu = s[up] if up >= 0 else p_src
            pd = s[dn] if dn >= 0 else p_vent
            if up < 0 and reg is not None:  # the first cell, fed by a regulator with a cv
                Qt, dloss, _, dpsrc = source_line_flow(
                    s[iQ], pd + hz, groups, kqf + kqs * ramp, Z, *reg
                )
            else:
                Qt, dloss = line_flow(s[iQ], pu - pd - hz, groups, kqf + kqs * ramp, Z)
            flows.append(Qt)
            if partials:
                g = 1.0 / (Z + dloss)
                d = [(iQ, Z * g)]
                if up >= 0:
                    d.append((up, g))
                elif dpsrc != 0.0:  # upstream end at a bank-fed source
                    d.append((self.iVs, g * dpsrc))
                if dn >= 0:
                    d.append((dn, -g))
                parts.append(d)
        return flows, parts

    def _flows(self, t: float, s: list[float]) -> tuple[float, float, float, float]:
        """Flows out of the source, into the pressurised chamber, out of the return
        chamber and into the vent [m^3/s] (the lumped model's Q_a, Q_b, Q_c, Q_d)."""
        Qt, _ = self._cell_flows(t, s)
        return self._ends(Qt)

    def _ends(self, Qt: list[float]) -> tuple[float, float, float, float]:
        k0 = self.k0
        return Qt[self.iQsrc - k0], Qt[self.iQb - k0], Qt[self.iQc - k0], Qt[self.iQvent - k0]

    def _chambers(
        self, s: list[float], QP: float, QR: float
    ) -> tuple[float, float, float, float, float, float]:
        """Net inflows qC, qO compressing the chambers, their volumes and capacitances,
        from the flows QP into the pressurised and QR out of the return chamber."""
        x, v = s[0], s[1]
        QinC, QinO = (QP, -QR) if self.closing else (-QR, QP)
        qC = QinC - self.NAc * v
        qO = QinO + self.NAo * v
        VC = self.VC0 + self.NAc * x
        VO = self.VO0 - self.NAo * x
        CC = VC / self._bulk(s[2])[0] + self.WC
        CO = VO / self._bulk(s[3])[0] + self.WO
        return qC, qO, VC, VO, CC, CO

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt at (t, y)."""
        s = y.tolist()
        Qt, _ = self._cell_flows(t, s)
        k0 = self.k0
        out = [0.0] * self.n
        for (iQ, *_, ZI), q in zip(self.branches, Qt, strict=True):
            out[iQ] = ZI * (q - s[iQ])
        bulk = self._bulk
        for ip, V, W, i_in, i_out in self.nodes:
            out[ip] = (Qt[i_in - k0] - Qt[i_out - k0]) / (V / bulk(s[ip])[0] + W)
        Qs, QP, QR, _ = self._ends(Qt)
        out[self.iVs] = Qs
        out[self.iVin] = QP
        if self.iT >= 0:
            assert self.bank is not None
            out[self.iT] = self.bank.temperature_rate(s[self.iT], s[self.iVs], Qs)[0]
        qC, qO, _, _, CC, CO = self._chambers(s, QP, QR)
        out[2] = qC / CC
        out[3] = qO / CO
        x, v = s[0], s[1]
        Ff, Fd, Fsh, Fst, zdot = self.resisting_forces(x, v, s)
        if self.iz >= 0:
            out[self.iz] = zdot
        Fp = self.face_force(v, s[2], s[3], QP, QR) - self.p_well * self.Ar
        out[0] = v
        out[1] = (Fp - Ff - Fd - Fsh - Fst) / self.m
        return np.array(out)

    def jac(self, t: float, y: np.ndarray) -> np.ndarray:
        """Analytic Jacobian d(dy/dt)/dy at (t, y), dense."""
        s = y.tolist()
        J = np.zeros((self.n, self.n))
        Qt, parts = self._cell_flows(t, s, partials=True)
        k0 = self.k0
        if self.iT >= 0:
            self._temperature_partials(s, parts)
            self._jac_gas(J, s, Qt[self.iQsrc - k0], parts[self.iQsrc - k0])
        for (iQ, *_, ZI), d in zip(self.branches, parts, strict=True):
            for j, val in d:
                J[iQ, j] += ZI * val
            J[iQ, iQ] -= ZI
        for ip, V, W, i_in, i_out in self.nodes:
            b, db = self._bulk(s[ip])
            C = V / b + W
            q = Qt[i_in - k0] - Qt[i_out - k0]
            _add(J, ip, 1.0 / C, parts[i_in - k0])
            _add(J, ip, -1.0 / C, parts[i_out - k0])
            J[ip, ip] += q * V * db / (b * b * C * C)
        dP, dR = parts[self.iQb - k0], parts[self.iQc - k0]
        _add(J, self.iVs, 1.0, parts[self.iQsrc - k0])
        _add(J, self.iVin, 1.0, dP)
        _, QP, QR, _ = self._ends(Qt)
        qC, qO, VC, VO, CC, CO = self._chambers(s, QP, QR)
        if self.closing:
            _add(J, 2, 1.0 / CC, dP)
            _add(J, 3, -1.0 / CO, dR)
        else:
            _add(J, 2, -1.0 / CC, dR)
            _add(J, 3, 1.0 / CO, dP)
        bC, dbC = self._bulk(s[2])
        bO, dbO = self._bulk(s[3])
        J[2, 1] += -self.NAc / CC
        J[2, 0] += -qC * self.NAc / (bC * CC * CC)
        J[2, 2] += qC * VC * dbC / (bC * bC * CC * CC)
        J[3, 1] += self.NAo / CO
        J[3, 0] += qO * self.NAo / (bO * CO * CO)
        J[3, 3] += qO * VO * dbO / (bO * bO * CO * CO)
        ZfC, ZfO = self.ZfC * math.sqrt(bC / self.beta), self.ZfO * math.sqrt(bO / self.beta)
        faces = (qC, qO, ZfC, ZfO, 0.5 * ZfC * dbC / bC, 0.5 * ZfO * dbO / bO)
        self._jac_ram(J, s, dict(dP), dict(dR), faces)
        return J

    # ------------------------------------------------------------------ quasi-statics
    def drive_force_bound(self, y: np.ndarray) -> float:
        """Upper bound of the force the fluid can still exert in the travel direction [N].

        As :meth:`Model.drive_force_bound`, over every node of each side (a wave in the
        line can stand above the chamber) and with each line's Joukowsky surge Z |Q| of
        its fastest cell (Z = rho c / A of that cell).
        """
        pPs, pRs = self.static_pressures(float(y[self.iVs]), self.gas_temperature(y))
        side_p, side_r = ("a", "b"), ("c", "d")
        pP = max([float(y[self.iP]), pPs] + [float(y[i]) for i in self._side_nodes(side_p)])
        pR = min([float(y[self.iR]), pRs] + [float(y[i]) for i in self._side_nodes(side_r)])
        pP += sum(self._surge(pos, y) for pos in side_p if pos in self.cells)
        pR -= sum(self._surge(pos, y) for pos in side_r if pos in self.cells)
        if self.closing:
            return pP * self.Ac - pR * self.Ao - self.p_well * self.Ar + self.p_amb * self.At
        return pP * self.Ao - pR * self.Ac + self.p_well * self.Ar - self.p_amb * self.At

    def _side_nodes(self, positions: tuple[str, ...]) -> list[int]:
        out = []
        for pos in positions:
            if pos in self.cells:
                out += [self._node(pos, j) for j in range(self.n_cells + 1)]
        return [i for i in out if i >= 0]

    def _surge(self, pos: str, y: np.ndarray) -> float:
        q0 = self.q_first[pos]
        return max(c.impedance * abs(float(y[q0 + k])) for k, c in enumerate(self.cells[pos]))


def converged_segments(
    closing_time, n_start: int = 2, tolerance: float = CONVERGENCE, n_max: int = 64
) -> tuple[int, list[tuple[int, float | None]]]:
    """The convergence rule: double N from ``n_start`` until ``closing_time(N)`` moves less
    than ``tolerance`` (relative) from ``closing_time(N / 2)``; returns the N reached and
    every (N, time) tried. ``closing_time`` is a callable N -> seconds (None: no close)."""
    tried: list[tuple[int, float | None]] = []
    n = n_start
    prev = closing_time(n)
    tried.append((n, prev))
    while n * 2 <= n_max:
        n *= 2
        t = closing_time(n)
        tried.append((n, t))
        if prev is not None and t is not None and abs(t - prev) <= tolerance * abs(t):
            return n, tried
        prev = t
    return n, tried
