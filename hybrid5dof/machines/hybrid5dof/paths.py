"""Cartesian tool-point paths of the hybrid robot: straight lines and circular arcs.

A geometric path ``f(s)``, s ∈ [0, 1], is composed with a rest-to-rest time scaling:
``p = f(s)``, ``v = f'(s) ṡ``, ``a = f''(s) ṡ² + f'(s) s̈`` — all exact.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..._checks import as_finite_float, as_vector
from ...errors import InvalidInput
from ...trajectory.base import Array, TaskSample
from ...trajectory.timescaling import TimeScaling, named_scaling
from .cartesian import CartesianTrajectory
from .params import Params

__all__ = ["ArcPath", "LinePath", "circle", "line"]


class _ScaledPath(CartesianTrajectory):
    """A geometric path under a time scaling; subclasses give f, f', f'' of s (N,) → (N, 3)."""

    def __init__(self, name: str, scaling: TimeScaling, psi: float, phi5: float, params: Params | None) -> None:
        self.scaling = scaling
        super().__init__(name, scaling.duration, psi=psi, phi5=phi5, params=params)
        self.check_reachable()

    def _geometry(self, s: Array) -> tuple[Array, Array, Array]:
        raise NotImplementedError

    def _task(self, times: Array) -> TaskSample:
        s, sd, sdd = self.scaling(times)
        f, df, ddf = self._geometry(s)
        return TaskSample(f, df * sd[:, None], ddf * (sd**2)[:, None] + df * sdd[:, None])


class LinePath(_ScaledPath):
    """Straight segment from ``p0`` to ``p1`` (m, base frame)."""

    def __init__(self, p0: Array, p1: Array, scaling: TimeScaling, psi: float, phi5: float,
                 params: Params | None) -> None:
        self.p0, self.p1 = p0, p1
        super().__init__("line", scaling, psi, phi5, params)

    def _geometry(self, s: Array) -> tuple[Array, Array, Array]:
        delta = self.p1 - self.p0
        return self.p0 + s[:, None] * delta, np.broadcast_to(delta, (s.size, 3)), np.zeros((s.size, 3))


class ArcPath(_ScaledPath):
    """Circular arc ``c + r (cos θ u + sin θ w)``, θ = θ0 + s·sweep, turning about ``normal``."""

    def __init__(self, centre: Array, radius: float, axes: tuple[Array, Array, Array], start_angle: float,
                 sweep: float, scaling: TimeScaling, psi: float, phi5: float, params: Params | None) -> None:
        self.centre, self.radius = centre, radius
        self.u, self.w, self.normal = axes
        self.start_angle, self.sweep = start_angle, sweep
        super().__init__("circle", scaling, psi, phi5, params)

    def _geometry(self, s: Array) -> tuple[Array, Array, Array]:
        theta = self.start_angle + self.sweep * s
        radial = np.cos(theta)[:, None] * self.u + np.sin(theta)[:, None] * self.w
        tangent = -np.sin(theta)[:, None] * self.u + np.cos(theta)[:, None] * self.w
        r, k = self.radius, self.sweep
        return self.centre + r * radial, r * k * tangent, -r * k * k * radial


def line(p0: Any, p1: Any, duration: float, profile: Any = "quintic", *, psi: float = 0.0, phi5: float = 0.0,
         params: Params | None = None) -> LinePath:
    """Straight tool-point move from ``p0`` to ``p1`` with the tool orientation held.

    Args:
        p0: start point, shape (3,) [m], base frame.
        p1: end point, shape (3,) [m].
        duration: move time > 0 [s].
        profile: ``"quintic"``, ``"cubic"``, ``"septic"``, ``"trapezoidal"`` or a ``TimeScaling``.
        psi: held ψ = φ2 + φ4 [rad].
        phi5: held φ5 [rad].
        params: robot parameters for the inverse kinematics (reference when ``None``).

    Raises:
        UnreachablePose: the segment leaves the workspace (|px| > L1).
    """
    start, end = as_vector(p0, 3, "p0"), as_vector(p1, 3, "p1")
    return LinePath(start, end, named_scaling(profile, as_finite_float(duration, "duration")), psi, phi5, params)


def _plane_axes(normal: Array, start_direction: Array | None) -> tuple[Array, Array, Array]:
    """Orthonormal (u, w, n) with u the in-plane start direction and w = n × u."""
    size = float(np.linalg.norm(normal))
    if size < 1e-12:
        raise InvalidInput(f"normal must be a non-zero vector, got {normal.tolist()}")
    n = normal / size
    candidates = [start_direction] if start_direction is not None else [np.eye(3)[0], np.eye(3)[1]]
    for candidate in candidates:
        u = candidate - (candidate @ n) * n
        if np.linalg.norm(u) > 1e-9:
            u = u / np.linalg.norm(u)
            return u, np.cross(n, u), n
    raise InvalidInput(f"start_direction {start_direction.tolist()} is parallel to normal {n.tolist()}")  # type: ignore[union-attr]


def circle(centre: Any, radius: float, duration: float, normal: Any = (0.0, 0.0, 1.0), *,
           start_direction: Any = None, start_angle: float = 0.0, sweep: float = 2.0 * math.pi,
           profile: Any = "quintic", psi: float = 0.0, phi5: float = 0.0,
           params: Params | None = None) -> ArcPath:
    """Circular tool-point path (a full circle by default) with the tool orientation held.

    The point is ``centre + radius (cos θ u + sin θ w)`` with ``u`` the in-plane projection
    of ``start_direction`` (base x, or y when x ∥ normal), ``w = n × u`` (counter-clockwise
    about ``normal``) and ``θ = start_angle + s(t)·sweep``.

    Args:
        centre: circle centre, shape (3,) [m].
        radius: radius > 0 [m].
        duration: time for the sweep > 0 [s].
        normal: plane normal, shape (3,), any length > 0.
        start_direction: direction (3,) from which θ is measured; not parallel to ``normal``.
        start_angle: θ at t = 0 [rad].
        sweep: angle travelled [rad] (negative turns clockwise).
        profile: time scaling, as for :func:`line`.
        psi, phi5, params: as for :func:`line`.

    Raises:
        UnreachablePose: the arc leaves the workspace (|px| > L1).
    """
    c = as_vector(centre, 3, "centre")
    r = as_finite_float(radius, "radius")
    if r <= 0.0:
        raise InvalidInput(f"radius must be > 0 m, got {r!r}")
    start = None if start_direction is None else as_vector(start_direction, 3, "start_direction")
    axes = _plane_axes(as_vector(normal, 3, "normal"), start)
    angle0, turn = as_finite_float(start_angle, "start_angle"), as_finite_float(sweep, "sweep")
    if turn == 0.0:
        raise InvalidInput("sweep must be non-zero rad")
    scaling = named_scaling(profile, as_finite_float(duration, "duration"))
    return ArcPath(c, r, axes, angle0, turn, scaling, psi, phi5, params)

