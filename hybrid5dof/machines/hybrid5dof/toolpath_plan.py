"""Branch and unwrapping plan of a tool motion for the hybrid robot: continuous (ψ, φ5) on a grid.

For every piece of a :class:`~hybrid5dof.toolpath.ToolMotionPath` the tool axis is sampled on a
grid of the piece's parameter u, refined until neighbouring samples differ by less than
:data:`MAX_STEP` in ψ and in φ5. Walking the grid, each sample takes the branch (sign of φ5, turns
of 2π) nearest its predecessor, so the motion never flips branch. At the pole (axis vertical,
φ5 = 0) ψ is undetermined:

* crossing the pole while moving, the grid is refined until a sample lands on the pole; there the
  nearest branch is the one whose φ5 changes sign: the crossing is carried by φ5 and ψ stays
  continuous (where the grid's spacing reaches the rounding of u before a sample lands within
  :data:`POLE`, the sample after the unresolved jump may change branch too). Off the pole the branch
  never changes, so a near miss keeps it and swings ψ fast but continuously (the feasibility check
  reports that φ4 speed);
* sitting at the pole, ψ keeps its value;
* leaving the pole from rest, ψ must equal the departure direction's limit s·π/2 − atan2(d_y, d_x)
  (d: the axis' initial direction of motion, s = sign φ5); when that differs from the value held,
  the caller inserts a dwell in which φ4 alone turns (the tool spins about its own axis, nothing
  else moves) — the plan reports the turn needed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...toolpath.motion import Hold, Piece
from .tool_axis import angle_from_pole, branch_angles

__all__ = ["MAX_STEP", "POLE", "PiecePlan", "departure_limit", "entry_at_pole", "plan_piece", "unwrap_near"]

Array = NDArray[np.float64]

#: Axis angle from the pole [rad] below which ψ counts as undetermined (a programmed axis printed to
#: 12 decimals can sit 1e-12 off a vertical one; 1e-10 stays well inside the 1e-9 rad FK check).
POLE = 1e-10
#: Largest change of ψ or φ5 [rad] between neighbouring grid samples.
MAX_STEP = 0.2
_TWO_PI = 2.0 * math.pi
_MAX_ROUNDS = 60


def unwrap_near(angle: Array | float, reference: Array | float) -> Array:
    """``angle`` shifted by whole turns to lie within π of ``reference``."""
    return np.asarray(angle + _TWO_PI * np.round((np.asarray(reference) - angle) / _TWO_PI), dtype=float)


@dataclass
class PiecePlan:
    """The (ψ, φ5) plan of one piece.

    Attributes:
        kind: ``"path"`` (closed form along the grid), ``"hold"`` (ψ, φ5 constant: an axis held at
            the pole, or a still piece) or ``"spin"`` (a dwell at the pole turning ψ by ``turn``).
        u, psi, phi5: the grid (M,) and the continuous angles on it [rad] (``"path"`` only).
        psi_start, psi_end, phi5_start, phi5_end: the angles at the piece's ends [rad].
        turn: ψ change of a ``"spin"`` piece [rad].
        phi4: for a ``"hold"`` piece moving the tip with the axis at the pole, the φ4 held [rad]
            (ψ = φ2 + φ4 follows φ2 there: φ4 does not move); ``None`` holds ψ.
        crossings: ``(u, |da/du|, a_x, a_y, a'_x, a'_y)`` of each grid sample on the pole inside a
            ``"path"`` piece: the axis' horizontal part there (below POLE) and its u-derivative.
    """

    kind: str
    psi_start: float
    psi_end: float
    phi5_start: float
    phi5_end: float
    u: Array | None = None
    psi: Array | None = None
    phi5: Array | None = None
    turn: float = 0.0
    phi4: float | None = None
    crossings: tuple[tuple[float, ...], ...] = ()


def _axes(piece: Piece, u: Array) -> tuple[Array, Array]:
    point = piece.geometry.at(u)
    return point.axis, point.daxis


def _parameter_range(piece: Piece) -> tuple[float, float]:
    u = piece.parameter(np.array([0.0, piece.duration]))[0]
    return float(u[0]), float(u[1])


def departure_limit(direction: Array, sign: float) -> float:
    """ψ [rad] at the pole when the axis leaves it along ``direction`` (3,) with sign(φ5) = ``sign``."""
    return sign * 0.5 * math.pi - math.atan2(float(direction[1]), float(direction[0]))


def _walk(axis: Array, psi_prev: float, phi5_prev: float,
          crossing: NDArray[np.bool_] | None = None) -> tuple[Array, Array]:
    """Continuous (ψ, φ5) along the samples, from the predecessor values; ψ is NaN at the pole.

    The sign of φ5 (the branch) changes only through a sample at the pole: between two samples off
    it, φ5 is continuous and never zero, so a near miss keeps its branch (its fast ψ swing is then
    resolved by the caller's refinement), and a true crossing is refined until a sample lands on
    the pole, after which the nearest branch (the one carrying the crossing on φ5) is taken.
    ``crossing`` (bool, per sample) marks samples that follow a crossing the grid cannot resolve
    (its spacing reached the rounding of u): they may take either branch too.
    """
    at_pole = angle_from_pole(axis) < POLE
    may_switch = np.zeros(len(axis), dtype=bool) if crossing is None else crossing
    branches = {s: branch_angles(axis, s) for s in (1.0, -1.0)}
    wrapped = float(unwrap_near(phi5_prev, 0.0))
    free, sign = abs(wrapped) < 2.0 * POLE, math.copysign(1.0, wrapped)
    psi, phi5 = np.empty(len(axis)), np.empty(len(axis))
    for i in range(len(axis)):
        if at_pole[i]:
            psi[i], phi5[i] = np.nan, float(unwrap_near(0.0, phi5_prev))
            phi5_prev, free = phi5[i], True
            continue
        best = None
        for s in (1.0, -1.0) if free or may_switch[i] else (sign,):
            c_psi = float(unwrap_near(branches[s][0][i], psi_prev))
            c_phi5 = float(unwrap_near(branches[s][1][i], phi5_prev))
            cost = abs(c_psi - psi_prev) + abs(c_phi5 - phi5_prev)
            if best is None or cost < best[0]:
                best = (cost, c_psi, c_phi5, s)
        assert best is not None
        psi[i], phi5[i], sign, free = best[1], best[2], best[3], False
        psi_prev, phi5_prev = psi[i], phi5[i]
    return psi, phi5


def _fill_pole(piece: Piece, u: Array, psi: Array, phi5: Array, psi_entry: float) -> None:
    """Give the pole samples a ψ: the entry value before the first, the arrival limit after the last."""
    known = np.flatnonzero(~np.isnan(psi))
    if known.size == 0:
        psi[:] = psi_entry
        return
    psi[: known[0]] = psi_entry
    last = known[-1]
    if last < len(psi) - 1:
        direction = -_axes(piece, u[-1:])[1][0]  # looking back from the pole along the arrival
        if math.hypot(direction[0], direction[1]) > 1e-12:
            limit = departure_limit(direction, math.copysign(1.0, phi5[last]))
            psi[last + 1:] = unwrap_near(limit, psi[last])
        else:
            psi[last + 1:] = psi[last]
    gaps = np.isnan(psi)
    if np.any(gaps):  # crossings inside the piece: ψ there does not move the axis
        psi[gaps] = np.interp(u[gaps], u[~gaps], psi[~gaps])


def plan_piece(piece: Piece, psi_prev: float, phi5_prev: float, samples: int = 33) -> PiecePlan:
    """The plan of a piece entered with ψ = ``psi_prev`` and φ5 = ``phi5_prev`` (already consistent).

    The caller has settled the entry: at a pole departure ``psi_prev`` is the departure limit.
    """
    if isinstance(piece.geometry, Hold):
        return PiecePlan("hold", psi_prev, psi_prev, phi5_prev, phi5_prev)
    u0, u1 = _parameter_range(piece)
    u = np.linspace(u0, u1, samples)
    crossed: list[float] = []  # u of the samples after a crossing too close to resolve
    for _ in range(_MAX_ROUNDS):
        axis, _ = _axes(piece, u)
        after_crossing = np.isin(u, crossed)
        psi, phi5 = _walk(axis, psi_prev, phi5_prev, after_crossing)
        if np.all(np.isnan(psi)):
            return PiecePlan("hold", psi_prev, psi_prev, phi5[0], phi5[-1])
        filled = psi.copy()
        _fill_pole(piece, u, filled, phi5, psi_prev)
        jumps = (np.abs(np.diff(filled)) > MAX_STEP) | (np.abs(np.diff(phi5)) > MAX_STEP)
        spacing = np.diff(u) > 1e-13 * (1.0 + np.abs(u[1:]))
        stuck = jumps & ~spacing & ~after_crossing[1:]
        if np.any(stuck):  # only the pole makes ψ jump: it is crossed within the rounding of u
            crossed += u[1:][stuck].tolist()
            continue
        split = jumps & spacing
        if not np.any(split):
            return PiecePlan("path", float(filled[0]), float(filled[-1]), float(phi5[0]), float(phi5[-1]),
                             u, filled, phi5, crossings=_crossings(piece, u, psi))
        u = np.sort(np.concatenate([u, 0.5 * (u[:-1][split] + u[1:][split])]))
    return PiecePlan("path", float(filled[0]), float(filled[-1]), float(phi5[0]), float(phi5[-1]), u, filled, phi5,
                     crossings=_crossings(piece, u, psi))


def _crossings(piece: Piece, u: Array, psi: Array) -> tuple[tuple[float, ...], ...]:
    """``(u, |da/du|, a_x, a_y, a'_x, a'_y)`` of the grid samples on the pole (ψ NaN in the walk)."""
    at = u[np.isnan(psi)]
    if at.size == 0:
        return ()
    axis, daxis = _axes(piece, at)
    speed = np.linalg.norm(daxis, axis=1)
    return tuple(zip(at.tolist(), speed.tolist(), axis[:, 0].tolist(), axis[:, 1].tolist(), daxis[:, 0].tolist(),
                     daxis[:, 1].tolist(), strict=True))


def entry_at_pole(piece: Piece) -> tuple[bool, Array | None]:
    """Whether the piece starts at the pole, and the axis' initial direction of motion there (or None)."""
    if isinstance(piece.geometry, Hold):
        return bool(angle_from_pole(piece.geometry.axis[None, :])[0] < POLE), None
    u0, u1 = _parameter_range(piece)
    axis, daxis = _axes(piece, np.array([u0]))
    if angle_from_pole(axis)[0] >= POLE:
        return False, None
    direction = daxis[0] * math.copysign(1.0, u1 - u0)
    if math.hypot(direction[0], direction[1]) > 1e-12:
        return True, direction
    # no first-order motion at u0 (e.g. a curve at rest there): the first sample off the pole
    grid = np.linspace(u0, u1, 257)[1:]
    axes, _ = _axes(piece, grid)
    off = np.flatnonzero(angle_from_pole(axes) >= POLE)
    return True, (axes[off[0]] if off.size else None)
