"""Move geometry as a function of a path parameter u: tool tip p(u) and tool axis a(u) with derivatives.

* :class:`LinearMove`: the tip on the straight segment p0 → p1, p(u) = p0 + u (p1 − p0), and the
  axis turned on the great circle from a0 to a1 (spherical linear interpolation), at the angle
  u·Θ, u ∈ [0, 1]. Both are exact; the formulas extend analytically beyond [0, 1].
* :class:`ArcMove`: the tip on a circular (or helical) arc about an axis through a centre, the
  tool axis fixed (3-axis G2/G3).

Lengths in m, angles in rad. The tool axis is a unit vector (robot convention: from the spindle
into the workpiece).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .._checks import as_float_array
from ..errors import InvalidInput

__all__ = ["ArcMove", "LinearMove", "PathPoint", "angle_between", "unit"]

Array = NDArray[np.float64]

#: Axes closer than this [rad] count as the same direction (no turn).
SAME_AXIS = 1e-12


class PathPoint(NamedTuple):
    """Geometry at parameters u (N,): each field (N, 3).

    Attributes:
        p, dp, ddp: tip position [m] and its first/second derivatives with respect to u.
        axis, daxis, ddaxis: unit tool axis and its derivatives with respect to u.
    """

    p: Array
    dp: Array
    ddp: Array
    axis: Array
    daxis: Array
    ddaxis: Array


def unit(vector: Array, name: str) -> Array:
    """``vector`` (3,) scaled to length 1.

    Raises:
        InvalidInput: a (nearly) zero vector.
    """
    v = as_float_array(vector, name)
    if v.shape != (3,):
        raise InvalidInput(f"{name} must be a 3-vector, got shape {v.shape}: {np.asarray(vector).tolist()!r}")
    norm = float(np.linalg.norm(v))
    if not math.isfinite(norm) or norm < 1e-12:
        raise InvalidInput(f"{name} must be a non-zero finite vector, got {v.tolist()}")
    return v / norm


def angle_between(a: Array, b: Array) -> float:
    """Angle [rad] in [0, π] between unit vectors ``a`` and ``b`` (3,), by atan2 (accurate near 0 and π)."""
    return math.atan2(float(np.linalg.norm(np.cross(a, b))), float(np.clip(a @ b, -1.0, 1.0)))


def _constant(u: Array, value: Array) -> Array:
    return np.broadcast_to(value, (u.size, 3)).copy()


@dataclass(frozen=True)
class LinearMove:
    """Straight tip motion with the tool axis slerped, u ∈ [0, 1].

    Attributes:
        start, end: tip positions (3,) [m]. axis_start, axis_end: unit axes (3,).
        rapid: a positioning move (RAPID / G0) rather than a cutting feed.
        feed: programmed tip speed [m/s] (the rapid speed for a rapid move).
        line: source line number (0 when built in code).
    """

    start: Array
    end: Array
    axis_start: Array
    axis_end: Array
    feed: float
    rapid: bool = False
    line: int = 0

    @property
    def length(self) -> float:
        """Tip travel [m]."""
        return float(np.linalg.norm(self.end - self.start))

    @property
    def turn(self) -> float:
        """Tool-axis turn Θ [rad], in [0, π)."""
        return angle_between(self.axis_start, self.axis_end)

    def _frame(self) -> tuple[Array, float]:
        """Unit vector b ⟂ a0 in the plane of the turn (a(u) = cos(uΘ) a0 + sin(uΘ) b) and Θ."""
        theta = self.turn
        if theta < SAME_AXIS:
            return np.zeros(3), 0.0
        if theta > math.pi - 1e-9:
            raise InvalidInput(f"line {self.line}: the tool axis turns by 180° between two points; the great "
                               "circle is undefined (add an intermediate point)")
        b = self.axis_end - math.cos(theta) * self.axis_start
        return b / np.linalg.norm(b), theta

    def at(self, u: Array) -> PathPoint:
        """Geometry at parameters ``u`` (N,)."""
        u = np.asarray(u, dtype=float).reshape(-1)
        delta = self.end - self.start
        p = self.start + u[:, None] * delta
        b, theta = self._frame()
        angle = theta * u[:, None]
        c, s = np.cos(angle), np.sin(angle)
        axis = c * self.axis_start + s * b
        daxis = theta * (-s * self.axis_start + c * b)
        return PathPoint(p, _constant(u, delta), np.zeros((u.size, 3)), axis, daxis, -(theta**2) * axis)


@dataclass(frozen=True)
class ArcMove:
    """Circular/helical tip motion about ``normal`` through ``centre``, tool axis fixed, u ∈ [0, 1].

    p(u) = centre + R (cos(φ0 + uΔ) e1 + sin(φ0 + uΔ) e2) + u·rise·normal, with (e1, e2, normal)
    right-handed; Δ > 0 turns counter-clockwise seen from +normal.

    Attributes:
        centre (3,) [m], normal (3,) unit, e1 (3,) unit ⟂ normal, radius R [m], start_angle φ0 [rad],
        sweep Δ [rad] (signed), rise along the normal [m], axis (3,) unit tool axis, feed [m/s], line,
        radius_change [m]: r(u) = R + u·radius_change, so that an arc whose programmed end lies a
        little off the start radius still ends exactly there (a slight spiral, as CNC controls do).
    """

    centre: Array
    normal: Array
    e1: Array
    radius: float
    start_angle: float
    sweep: float
    rise: float
    axis: Array
    feed: float
    rapid: bool = False
    line: int = 0
    radius_change: float = 0.0

    @property
    def length(self) -> float:
        """Largest |dp/du| [m]: the helix length at the larger end radius (the tip speed is ≤ length·u̇)."""
        r = max(self.radius, self.radius + self.radius_change)
        return math.sqrt(self.radius_change**2 + (r * self.sweep) ** 2 + self.rise**2)

    @property
    def smallest_radius(self) -> float:
        """min(R, R + radius_change) [m]."""
        return min(self.radius, self.radius + self.radius_change)

    @property
    def turn(self) -> float:
        """Tool-axis turn: 0 (fixed axis)."""
        return 0.0

    @property
    def axis_start(self) -> Array:
        """Tool axis (fixed)."""
        return self.axis

    @property
    def axis_end(self) -> Array:
        """Tool axis (fixed)."""
        return self.axis

    def at(self, u: Array) -> PathPoint:
        """Geometry at parameters ``u`` (N,)."""
        u = np.asarray(u, dtype=float).reshape(-1)
        e2 = np.cross(self.normal, self.e1)
        phi = (self.start_angle + u * self.sweep)[:, None]
        c, s = np.cos(phi), np.sin(phi)
        radial = c * self.e1 + s * e2
        tangent = -s * self.e1 + c * e2
        r = (self.radius + u * self.radius_change)[:, None]
        dr, w = self.radius_change, self.sweep
        p = self.centre + r * radial + u[:, None] * self.rise * self.normal
        dp = dr * radial + r * w * tangent + self.rise * self.normal
        ddp = 2.0 * dr * w * tangent - r * w**2 * radial
        zero = np.zeros((u.size, 3))
        return PathPoint(p, dp, ddp, _constant(u, self.axis), zero, zero.copy())
