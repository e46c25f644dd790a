"""The cells of a segmented line: each line cut into N cells of equal
length, with each cell's inertance, losses, head, volume, wall compliance and impedance.

:mod:`bopreport.simulation.segmented` assembles them into the staggered grid; its
docstring gives the equations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bopreport.hydraulics.compliance import STEEL_MODULUS, hose_wall_modulus, pipe_wall_modulus
from bopreport.hydraulics.friction import pipe_loss_coefficient
from bopreport.parameters import Line, Segment
from bopreport.simulation.lines import LINE_IMPEDANCE


def wall_modulus(seg: Segment) -> float:
    """Volumetric stiffness K_wall [Pa] of a segment's wall (inf: rigid)."""
    if seg.volumetric_expansion is not None and seg.volumetric_expansion > 0.0:
        return hose_wall_modulus(seg.inner_diameter, seg.volumetric_expansion)
    if seg.wall_thickness is not None and seg.wall_thickness > 0.0:
        return pipe_wall_modulus(seg.inner_diameter, seg.wall_thickness, STEEL_MODULUS)
    return math.inf


@dataclass(frozen=True)
class Cell:
    """One cell of a line: inertance, losses, head, liquid volume and wall compliance."""

    inertance: float  # sum rho dx / A [kg/m^4]
    groups: tuple  # (c_re, c_lam, eD/3.7) per bore and roughness, as lines.LineModel
    kq_fixed: float  # fittings' share, rho K / (2 A^2) [kg/m^7]
    kq_spm: float  # the SPM valve's, times s(t)^-2
    dz: float  # rise in the operation's flow direction [m]
    volume: float  # [m^3]
    wall: float  # sum A dx / K_wall [m^3/Pa]
    length: float  # [m]
    impedance: float  # I c / dx, c the cell's wave speed: rho c / A of a uniform cell [Pa s/m^3]


def _pieces(segments: tuple[Segment, ...], n: int) -> list[list[tuple[Segment, float]]]:
    """The line's segments cut into n cells of equal length: (segment, length) per cell."""
    total = sum(s.length for s in segments)
    cells: list[list[tuple[Segment, float]]] = [[] for _ in range(n)]
    pos = 0.0
    for seg in segments:
        start, end = pos, pos + seg.length
        pos = end
        k0 = min(int(start / total * n), n - 1)
        for k in range(k0, n):
            lo = max(start, total * k / n)
            hi = min(end, total * (k + 1) / n) if k < n - 1 else end
            if hi > lo:
                cells[k].append((seg, hi - lo))
            if hi >= end:
                break
    return cells


def split_line(
    line: Line, sign: int, spm_end: int, n: int, ramped: bool, rho: float, mu: float, beta: float
) -> tuple[Cell, ...]:
    """The n cells of ``line`` in the operation's flow order (``sign`` -1 reverses it).

    ``spm_end`` is 0 or -1: the cell that holds the SPM valve. With n = 1 the cell's
    inertance, losses and volume are those of :class:`~bopreport.simulation.lines.LineModel`.
    """
    segs = line.segments if sign > 0 else tuple(reversed(line.segments))
    kq_fixed = kq_spm = kq_valve = 0.0  # fittings; SPM valve ramped; SPM valve fixed
    for c in line.components:
        kq = c.count * c.loss_coefficient * rho / (2.0 * c.area * c.area)
        if c.role != "spm_valve":
            kq_fixed += kq
        elif ramped:
            kq_spm += kq
        else:
            kq_valve += kq
    nu = mu / rho
    pieces = _pieces(segs, n)
    out = []
    for k, cell in enumerate(pieces):
        merged: dict[tuple[float, float], float] = {}
        inertance = volume = wall = dz = length = 0.0
        for seg, dx in cell:
            key = (seg.inner_diameter, seg.roughness)
            merged[key] = merged.get(key, 0.0) + dx
            inertance += rho * dx / seg.area
            volume += seg.area * dx
            wall += seg.area * dx / wall_modulus(seg)
            dz += sign * seg.elevation_change * (dx / seg.length)
            length += dx
        groups = []
        for (D, eps), L in merged.items():
            A = math.pi / 4.0 * D * D
            groups.append((D / (A * nu), pipe_loss_coefficient(L, D, mu), eps / D / 3.7))
        at_valve = k == (spm_end % n)
        c_eff = math.sqrt(1.0 / (rho * (1.0 / beta + wall / volume)))
        out.append(
            Cell(
                inertance,
                tuple(groups),
                kq_fixed / n + (kq_valve if at_valve else 0.0),
                kq_spm if at_valve else 0.0,
                dz,
                volume,
                wall,
                length,
                LINE_IMPEDANCE * inertance * c_eff / length,
            )
        )
    return tuple(out)
