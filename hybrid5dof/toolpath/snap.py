"""Tool axes near a singular direction led through it: :func:`snap_to_direction` (a pole tolerance).

A machine whose wrist is singular about one direction (the hybrid robot's pole, the tool axis
vertical) must turn fast to follow an axis that passes *near* it: a CAM program that meant to go
through the pole, printed with six decimals, misses it by ~1e-6 rad and asks the wrist for
ω / 1e-6. CNC controls offer a pole tolerance for that; this is it, for any direction ``d``:

* a programmed axis within ``tolerance`` of ``d`` becomes ``d`` exactly (on every move that uses it);
* a linear move whose axis great circle passes within ``tolerance`` of ``d`` between its ends is
  split at the closest point u* (the tip at p(u*), still on the segment): the axis turns from a0 to
  ``d``, then from ``d`` to a1.

Every axis of the result lies within ``tolerance`` of the programmed one at the same u (the turn
a0 → ``d`` stays within the miss of the arc a0 → a(u*)); the tip path is unchanged. A split adds
a stop (the time law stops at every programmed point) where a machine may spin its wrist at the
pole. ``tolerance = 0`` returns the path unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from .._checks import as_finite_float
from ..errors import InvalidInput
from .geometry import SAME_AXIS, ArcMove, LinearMove, angle_between, unit
from .path import Move, ToolPath

__all__ = ["MAX_TOLERANCE", "Snapped", "snap_to_direction"]

Array = NDArray[np.float64]

#: Largest pole tolerance accepted [rad] (≈ 5.7°): beyond it the path is no longer the program's.
MAX_TOLERANCE = 0.1


@dataclass(frozen=True)
class Snapped:
    """The path led through the direction, and what changed.

    Attributes:
        path: the new :class:`ToolPath` (part frame). snapped: programmed axes moved onto the direction.
        splits: linear moves split at their closest approach (each gains one programmed point).
        largest_change: the largest angle [rad] between a moved axis and the programmed one.
    """

    path: ToolPath
    snapped: int
    splits: int
    largest_change: float


def _closest(move: LinearMove, d: Array) -> tuple[float, float] | None:
    """(u*, angle) of the interior point of the move's axis arc nearest ``d``, or ``None``."""
    theta = move.turn
    if theta < SAME_AXIS:
        return None
    b = move.axis_end - math.cos(theta) * move.axis_start
    b /= np.linalg.norm(b)
    along = math.atan2(float(d @ b), float(d @ move.axis_start))  # d·a(u) = R cos(uΘ − along)
    if not 0.0 < along < theta:
        return None
    u = along / theta
    return u, angle_between(move.at(np.array([u])).axis[0], d)


def snap_to_direction(path: ToolPath, direction: Array, tolerance: float) -> Snapped:
    """Lead the tool axes of ``path`` through ``direction`` where they pass within ``tolerance`` of it.

    Args:
        path: the programmed path (part frame).
        direction: the singular direction in the part frame (3,), normalized here.
        tolerance: the pole tolerance [rad], 0 ≤ tolerance ≤ :data:`MAX_TOLERANCE`.

    Raises:
        InvalidInput: a tolerance outside that range, NaN, or a zero direction.
    """
    tolerance = as_finite_float(tolerance, "the pole tolerance")
    if not 0.0 <= tolerance <= MAX_TOLERANCE:
        raise InvalidInput(f"the pole tolerance must lie in [0, {MAX_TOLERANCE}] rad "
                           f"(0 to {math.degrees(MAX_TOLERANCE):.3g}°), got {tolerance!r}")
    d = unit(direction, "the pole direction")
    if tolerance == 0.0:
        return Snapped(path, 0, 0, 0.0)
    moves: list[Move] = []
    misses: list[float] = []
    dropped: list[int] = []
    for move in path.moves:
        if isinstance(move, ArcMove):
            moves.append(replace(move, axis=_snapped(move.axis, d, tolerance)))
            continue
        snapped = replace(move, axis_start=_snapped(move.axis_start, d, tolerance),
                          axis_end=_snapped(move.axis_end, d, tolerance))
        if snapped.length == 0.0 and snapped.turn < SAME_AXIS:  # a reorientation between two snapped axes
            dropped.append(move.line)
            continue
        near = _closest(snapped, d)
        if near is None or not SAME_AXIS < near[1] <= tolerance or min(near[0], 1.0 - near[0]) < 1e-9:
            moves.append(snapped)
            continue
        u, miss = near
        middle = snapped.at(np.array([u])).p[0]
        moves += [replace(snapped, end=middle, axis_end=d.copy()), replace(snapped, start=middle, axis_start=d.copy())]
        misses.append(miss)
    if not moves:
        raise InvalidInput(f"with the pole tolerance {tolerance:.3g} rad nothing of {path.name!r} moves: every "
                           "move only turned the tool axis between axes led onto the pole")
    moved = [angle_between(a, _snapped(a, d, tolerance)) for a in path.axes]
    snapped_points = sum(angle > 0.0 for angle in moved)
    notes = [f"pole tolerance {tolerance:.3g} rad: {snapped_points} programmed axes led onto the pole direction, "
             f"{len(misses)} moves split at their closest approach"]
    notes += [f"line {line}: no motion left once its axes were led onto the pole (dropped)" for line in dropped]
    new = replace(path, moves=tuple(moves), notes=(*path.notes, *notes))
    return Snapped(new, int(snapped_points), len(misses), max(moved + misses, default=0.0))


def _snapped(axis: Array, d: Array, tolerance: float) -> Array:
    """``d`` when ``axis`` lies within ``tolerance`` of it, else ``axis``."""
    return d.copy() if angle_between(axis, d) <= tolerance else axis
