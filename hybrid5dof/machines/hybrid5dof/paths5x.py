"""Analytic 5-axis tool motions of the hybrid robot: the report's saddle machined with the tool
normal to the surface, and a raster over a spherical dome.

Both are time-parametrized curves on a surface with the tool axis along the inward surface normal
(pointing into the workpiece), exact to rounding with their first and second time derivatives.
Both pass exactly through the pole once (at the saddle point, and at the dome's top), where the
crossing is carried by φ5. Returned as :class:`~hybrid5dof.toolpath.ToolMotionPath` objects;
``ToolPathTrajectory(saddle_normal())`` gives the joint motion.

* Saddle (SPEC §5, m): x = 0.35 sin(ωτ), y = −0.1τ − 0.4, z = −(x²/0.15 − (y + 1)²/0.2)/4 − 2,
  τ = 12 t / duration ∈ [0, 12] (ω = 10π/3 rad/s). In the report's 12 s the tool normal needs φ4 at
  14× its 12 rad/s rating: the sweeps next to the one through the saddle point pass 0.075 rad from
  the pole, where the axis' azimuth (so ψ) turns fast. The default 180 s keeps every joint within
  its speed rating (peak φ4 0.95 of it); see docs/toolpaths.md for the figures.
* Dome: a sphere of radius R about ``centre``; the tip sweeps x = cx + A sin(2π n t / T) while
  y advances steadily from cy − B to cy + B (a smooth raster of n passes), z on the sphere.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..._checks import as_finite_float, as_vector
from ...errors import InvalidInput
from ...toolpath.geometry import PathPoint
from ...toolpath.motion import Piece, ToolMotionPath, identity_law

__all__ = ["DomeRaster", "SaddleNormal", "dome_raster", "saddle_normal"]

Array = NDArray[np.float64]

_SADDLE_OMEGA = 10.0 * math.pi / 3.0
_SADDLE_TIME = 12.0


def _normalized(g: Array, gd: Array, gdd: Array) -> tuple[Array, Array, Array]:
    """a = g/|g| and its first two derivatives from those of g (N, 3)."""
    n = np.linalg.norm(g, axis=1)[:, None]
    a = g / n
    nd = (a * gd).sum(1, keepdims=True)
    ad = (gd - a * nd) / n
    ndd = ((gd * gd).sum(1, keepdims=True) + (g * gdd).sum(1, keepdims=True) - nd * nd) / n
    add = (gdd - 2.0 * ad * nd - a * ndd) / n
    return a, ad, add


@dataclass(frozen=True)
class SaddleNormal:
    """Geometry of the saddle path with the tool normal to the saddle, parametrized by time [s]."""

    duration: float

    def at(self, t: Array) -> PathPoint:
        """Tip and axis with their time derivatives at times ``t`` (N,) [s]."""
        k = _SADDLE_TIME / self.duration
        tau = np.asarray(t, dtype=float).reshape(-1) * k
        w = _SADDLE_OMEGA
        x, xd, xdd = 0.35 * np.sin(w * tau), 0.35 * w * k * np.cos(w * tau), -0.35 * (w * k) ** 2 * np.sin(w * tau)
        y, yd, ydd = -0.1 * tau - 0.4, np.full_like(tau, -0.1 * k), np.zeros_like(tau)
        e = y + 1.0
        z = -(x * x / 0.15 - e * e / 0.2) / 4.0 - 2.0
        zd = -(2.0 * x * xd / 0.15 - 2.0 * e * yd / 0.2) / 4.0
        zdd = -(2.0 * (xd * xd + x * xdd) / 0.15 - 2.0 * (yd * yd + e * ydd) / 0.2) / 4.0
        # inward normal (f_x, f_y, −1)/|·| with f_x = −x/0.3, f_y = (y + 1)/0.4 (f is quadratic)
        zero = np.zeros_like(tau)
        g = np.column_stack([-x / 0.3, e / 0.4, -np.ones_like(tau)])
        gd = np.column_stack([-xd / 0.3, yd / 0.4, zero])
        gdd = np.column_stack([-xdd / 0.3, ydd / 0.4, zero])
        axis, daxis, ddaxis = _normalized(g, gd, gdd)
        return PathPoint(np.column_stack([x, y, z]), np.column_stack([xd, yd, zd]), np.column_stack([xdd, ydd, zdd]),
                         axis, daxis, ddaxis)


@dataclass(frozen=True)
class DomeRaster:
    """Geometry of a smooth raster over a sphere with the tool along the inward normal, by time [s].

    Attributes:
        centre: sphere centre (3,) [m]. radius R [m]. sweep A, advance B: half-widths in x and y [m].
        passes: number of half-periods of the x sweep. duration: [s].
    """

    centre: Array
    radius: float
    sweep: float
    advance: float
    passes: int
    duration: float

    def at(self, t: Array) -> PathPoint:
        """Tip and axis with their time derivatives at times ``t`` (N,) [s]."""
        t = np.asarray(t, dtype=float).reshape(-1)
        w = math.pi * self.passes / self.duration
        dx, dxd, dxdd = self.sweep * np.sin(w * t), self.sweep * w * np.cos(w * t), -self.sweep * w * w * np.sin(w * t)
        rate = 2.0 * self.advance / self.duration
        dy, dyd, dydd = -self.advance + rate * t, np.full_like(t, rate), np.zeros_like(t)
        h = np.sqrt(self.radius**2 - dx * dx - dy * dy)  # height above the centre
        hd = -(dx * dxd + dy * dyd) / h
        hdd = -(dxd * dxd + dx * dxdd + dyd * dyd + dy * dydd + hd * hd) / h
        rel = np.column_stack([dx, dy, h])
        p = self.centre + rel
        v = np.column_stack([dxd, dyd, hd])
        a = np.column_stack([dxdd, dydd, hdd])
        return PathPoint(p, v, a, -rel / self.radius, -v / self.radius, -a / self.radius)


def saddle_normal(duration: float = 180.0) -> ToolMotionPath:
    """The report's saddle (SPEC §5) with the tool normal to the surface, run over ``duration`` s.

    Raises:
        InvalidInput: duration not > 0.
    """
    duration = as_finite_float(duration, "duration")
    if duration <= 0.0:
        raise InvalidInput(f"duration must be > 0 s, got {duration!r}")
    return ToolMotionPath("saddle (tool normal)", [Piece(0.0, duration, SaddleNormal(duration), identity_law, "curve")])


def dome_raster(centre: tuple[float, float, float] = (0.0, -1.0, -2.2), radius: float = 0.25, sweep: float = 0.15,
                advance: float = 0.15, passes: int = 6, duration: float = 30.0) -> ToolMotionPath:
    """A raster of ``passes`` sweeps over a sphere (the default crosses the top, i.e. the pole, at T/2).

    Args:
        centre: sphere centre in the base frame (3,) [m]; the default top is at z = −1.95 m.
        radius: sphere radius [m], > sweep and advance so the tool stays on the upper half.
        sweep, advance: half-widths of the raster in x and y [m].
        passes: number of sweeps (an even count crosses the top at T/2).
        duration: [s].

    Raises:
        InvalidInput: non-positive sizes, a raster reaching the sphere's equator, or passes < 1.
    """
    c = as_vector(centre, 3, "centre")
    values = [as_finite_float(v, name) for v, name in ((radius, "radius"), (sweep, "sweep"),
                                                       (advance, "advance"), (duration, "duration"))]
    if min(values) <= 0.0 or int(passes) < 1:
        raise InvalidInput(f"radius, sweep, advance and duration must be > 0 and passes ≥ 1, got {values}, {passes}")
    radius, sweep, advance, duration = values
    if math.hypot(sweep, advance) >= 0.95 * radius:
        raise InvalidInput(f"the raster ±{sweep:g} × ±{advance:g} m reaches too far down a sphere of radius "
                           f"{radius:g} m: keep √(sweep² + advance²) < 0.95 R")
    geometry = DomeRaster(c, radius, sweep, advance, int(passes), duration)
    return ToolMotionPath("dome raster", [Piece(0.0, duration, geometry, identity_law, "curve")])
