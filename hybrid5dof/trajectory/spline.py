"""Joint-space splines through waypoints (any robot), C² or smoother, resting at both ends."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInput
from .base import JointSample, Trajectory, as_finite_array

__all__ = ["SPLINE_KINDS", "WaypointSpline", "waypoint_spline"]

Array = NDArray[np.float64]

#: ``kind=`` choices: clamped cubic (C², zero end velocity) and quintic (C⁴, zero end velocity
#: and acceleration).
SPLINE_KINDS = ("cubic", "quintic")


class WaypointSpline(Trajectory):
    """A piecewise-polynomial joint trajectory through ``waypoints`` at ``knot_times``.

    Before the first knot it rests at the first waypoint, after the last at the last one.
    ``duration`` is the last knot time (the motion runs on ``[knot_times[0], duration]``).

    Attributes:
        knot_times: waypoint times, shape (M,) [s], strictly increasing, first ≥ 0.
        waypoints: joint configurations, shape (M, nq).
        kind: ``"cubic"`` or ``"quintic"``.
    """

    def __init__(self, knot_times: Array, waypoints: Array, kind: str) -> None:
        self.knot_times, self.waypoints, self.kind = knot_times, waypoints, kind
        super().__init__(f"{kind} waypoint spline", float(knot_times[-1]), waypoints.shape[1])
        # scipy.interpolate here, not at import: it costs ≈ 0.3 s and `import hybrid5dof` loads this module
        from scipy.interpolate import CubicSpline, make_interp_spline

        self._spline: Any
        if kind == "cubic":
            self._spline = CubicSpline(knot_times, waypoints, axis=0, bc_type="clamped")
        else:
            ends = [(1, np.zeros(self.nq)), (2, np.zeros(self.nq))]
            self._spline = make_interp_spline(knot_times, waypoints, k=5, axis=0, bc_type=(ends, ends))

    def _joint(self, times: Array) -> JointSample:
        t = np.clip(times, self.knot_times[0], self.knot_times[-1])
        q = np.asarray(self._spline(t))
        qd = np.asarray(self._spline(t, 1))
        qdd = np.asarray(self._spline(t, 2))
        resting = (times < self.knot_times[0]) | (times > self.knot_times[-1])
        qd[resting] = 0.0
        qdd[resting] = 0.0
        return JointSample(q, qd, qdd)


def waypoint_spline(times: Any, waypoints: Any, kind: str = "cubic") -> WaypointSpline:
    """Interpolating spline through joint-space waypoints, at rest at the first and last one.

    Args:
        times: waypoint times, shape (M,) [s], M ≥ 2, strictly increasing, ``times[0] ≥ 0``.
        waypoints: configurations, shape (M, nq) (a 1-D array of M values is one joint).
        kind: ``"cubic"`` (clamped cubic: C², zero end velocities) or ``"quintic"``
            (C⁴, zero end velocities and accelerations).

    Returns:
        A :class:`WaypointSpline`.

    Raises:
        InvalidInput: bad shapes, NaN/inf, non-increasing or negative times, unknown ``kind``.
    """
    if kind not in SPLINE_KINDS:
        raise InvalidInput(f"unknown spline kind {kind!r}; choose one of {list(SPLINE_KINDS)}")
    t = as_finite_array(times, "times")
    if t.ndim != 1 or t.size < 2:
        raise InvalidInput(f"times must have shape (M,) with M ≥ 2, got shape {t.shape}")
    points = as_finite_array(waypoints, "waypoints")
    points = points[:, None] if points.ndim == 1 else points
    if points.ndim != 2 or points.shape[0] != t.size:
        raise InvalidInput(f"waypoints must have shape ({t.size}, nq) to match times, got shape {points.shape}")
    steps = np.diff(t)
    if np.any(steps <= 0.0):
        i = int(np.argmax(steps <= 0.0))
        raise InvalidInput(
            f"times must be strictly increasing; times[{i + 1}] = {float(t[i + 1])!r} ≤ times[{i}] = {float(t[i])!r}"
        )
    if t[0] < 0.0:
        raise InvalidInput(f"times[0] must be ≥ 0 s, got {float(t[0])!r}")
    return WaypointSpline(t, points, kind)
