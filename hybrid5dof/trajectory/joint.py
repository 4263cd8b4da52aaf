"""Point-to-point joint moves for any robot: quintic and synchronised trapezoidal profiles."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import as_vector
from ..errors import InvalidInput
from .base import JointSample, Trajectory, as_finite_array
from .timescaling import MIN_DURATION, TimeScaling, named_scaling, trapezoidal_scaling

__all__ = ["JointMove", "quintic", "trapezoidal"]

Array = NDArray[np.float64]


def _endpoints(q0: Any, q1: Any) -> tuple[Array, Array]:
    """Start and end as finite vectors of one size; scalars are one-joint moves."""
    start, end = (np.atleast_1d(as_finite_array(q, name)) for q, name in ((q0, "q0"), (q1, "q1")))
    if start.ndim != 1 or start.size == 0:
        raise InvalidInput(f"q0 must be a non-empty 1-D joint vector, got shape {start.shape}")
    return start, as_vector(end, start.size, "q1")


class JointMove(Trajectory):
    """A straight joint-space move ``q(t) = q0 + s(t)·(q1 − q0)`` under a time scaling.

    Every joint follows the same normalised profile, so all start and stop together and
    the path in joint space is the straight segment. Outside ``[0, duration]`` it rests
    at ``q0`` / ``q1``.

    Attributes:
        q0: start configuration, shape (nq,).
        q1: end configuration, shape (nq,).
        scaling: the :class:`TimeScaling`.
    """

    def __init__(self, q0: Any, q1: Any, scaling: TimeScaling, name: str | None = None) -> None:
        self.q0, self.q1 = _endpoints(q0, q1)
        self.scaling = scaling
        super().__init__(name or f"{scaling.name} joint move", scaling.duration, self.q0.size)

    def _joint(self, times: Array) -> JointSample:
        s, sd, sdd = self.scaling(times)
        delta = self.q1 - self.q0
        return JointSample(self.q0 + s[:, None] * delta, sd[:, None] * delta, sdd[:, None] * delta)


def quintic(q0: Any, q1: Any, duration: float) -> JointMove:
    """Rest-to-rest quintic move (zero velocity and acceleration at both ends).

    Args:
        q0: start configuration, shape (nq,), any nq.
        q1: end configuration, shape (nq,).
        duration: move time T > 0 [s].

    Returns:
        A :class:`JointMove`; its peak speed is 15/8·|Δq|/T and peak acceleration
        10/√3·|Δq|/T² per joint.
    """
    return JointMove(q0, q1, named_scaling("quintic", duration), name="quintic joint move")


def _positive_limits(value: Any, size: int, name: str) -> Array:
    limits = as_finite_array(value, name)
    limits = as_vector(np.broadcast_to(limits, (size,)) if limits.ndim == 0 else limits, size, name)
    if np.any(limits <= 0.0):
        i = int(np.argmax(limits <= 0.0))
        raise InvalidInput(f"{name}[{i}] must be > 0, got {float(limits[i])!r}")
    return np.array(limits)


def trapezoidal(q0: Any, q1: Any, v_max: Any, a_max: Any) -> JointMove:
    """Shortest synchronised trapezoidal-velocity move within per-joint speed and acceleration limits.

    All joints share one ramp time ``tb`` and one total time ``T``. Joint i moves
    ``D_i = |q1_i − q0_i|`` with peak speed ``D_i/(T − tb)`` and acceleration
    ``D_i/(tb (T − tb))``; the shortest ``T`` meeting every limit is
    ``c = max(max_i D_i/v_i, √k)``, ``tb = k/c``, ``T = c + tb`` with ``k = max_i D_i/a_i``.
    When ``c = √k`` the profile is triangular (the distance is too short to cruise).

    Args:
        q0: start configuration, shape (nq,).
        q1: end configuration, shape (nq,).
        v_max: speed limit(s) > 0, a scalar or shape (nq,) (m/s or rad/s).
        a_max: acceleration limit(s) > 0, a scalar or shape (nq,) (m/s², rad/s²).

    Returns:
        A :class:`JointMove` (duration 0 when q0 = q1).
    """
    start, end = _endpoints(q0, q1)
    speed = _positive_limits(v_max, start.size, "v_max")
    accel = _positive_limits(a_max, start.size, "a_max")
    distance = np.abs(end - start)
    k = float(np.max(distance / accel))
    if k == 0.0:
        return JointMove(start, end, trapezoidal_scaling(0.0, 0.0), name="trapezoidal joint move")
    cruise_end = max(float(np.max(distance / speed)), np.sqrt(k))
    blend = k / cruise_end
    duration = cruise_end + blend
    if duration < MIN_DURATION:
        # A move of ~1e-19 m or less: stretch the time axis (speeds and accelerations only drop).
        blend, duration = blend * MIN_DURATION / duration, MIN_DURATION
    # Rounding can put the triangular blend a hair above T/2; clamp to the exact triangle.
    return JointMove(start, end, trapezoidal_scaling(duration, min(blend, 0.5 * duration)),
                     name="trapezoidal joint move")
