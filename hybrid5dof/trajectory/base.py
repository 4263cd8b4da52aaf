"""Trajectory base classes: samples and the joint-space interface.

A trajectory is analytic: :meth:`Trajectory.joint` returns position, velocity and
acceleration at any time ``t`` (a scalar or an array of shape (N,)), so controllers and
the simulator can query it at their own step without interpolation error.
"""

from __future__ import annotations

from typing import Any, NamedTuple, TypeVar

import numpy as np
from numpy.typing import NDArray

from .._checks import as_duration, as_finite_array, as_finite_float, as_times
from .._memory import check_memory
from ..errors import InvalidInput

__all__ = [
    "JointSample", "TaskSample", "Trajectory", "as_duration", "as_finite_array", "as_times",
]

Array = NDArray[np.float64]


class JointSample(NamedTuple):
    """Joint-space sample: shape (nq,) for a scalar time, (N, nq) for N times.

    Attributes:
        q: positions (m for prismatic, rad for revolute joints).
        qd: velocities (m/s, rad/s).
        qdd: accelerations (m/s², rad/s²).
    """

    q: Array
    qd: Array
    qdd: Array


class TaskSample(NamedTuple):
    """Tool-point sample in the base frame: shape (3,) for a scalar time, (N, 3) for N times.

    Attributes:
        p: position [m].
        v: velocity [m/s].
        a: acceleration [m/s²].
    """

    p: Array
    v: Array
    a: Array


_Sample = TypeVar("_Sample", JointSample, TaskSample)


def _unbatch(sample: _Sample, batched: bool) -> _Sample:
    """Drop the leading axis of every field when the query was a scalar time."""
    return sample if batched else type(sample)(*(field[0] for field in sample))


class Trajectory:
    """A reference motion in joint space, defined for every time.

    Subclasses implement :meth:`_joint` on a 1-D time array. For ``t`` outside
    ``[0, duration]`` a point-to-point move holds its end state (zero velocity and
    acceleration); a formula path (e.g. the Lissajous) evaluates its formula.

    Attributes:
        name: a short human-readable name.
        duration: length of the motion [s] (≥ 0).
        nq: number of joint coordinates.
    """

    name: str
    duration: float
    nq: int

    def __init__(self, name: str, duration: float, nq: int) -> None:
        self.name = name
        self.duration = as_duration(duration)
        self.nq = int(nq)

    def joint(self, t: Any) -> JointSample:
        """Joint positions, velocities and accelerations at time(s) ``t`` [s].

        Args:
            t: a scalar or an array of shape (N,).

        Returns:
            A :class:`JointSample` of shape (nq,) or (N, nq) per field.
        """
        times, batched = as_times(t)
        return _unbatch(self._joint(times), batched)

    def shared_joint(self, times: Array) -> JointSample:
        """:meth:`joint` at the times ``times`` (N,) [s] for a caller that only reads the result and never
        changes it: its arrays may be shared with the trajectory (e.g. a remembered query, not copied)."""
        return self.joint(times)

    def _joint(self, times: Array) -> JointSample:
        raise NotImplementedError

    def times(self, dt: float) -> Array:
        """Sample times 0, dt, 2·dt, …, duration [s] (the last one is exactly ``duration``).

        Raises:
            InvalidInput: ``dt`` is not a positive finite number.
        """
        step = as_finite_float(dt, "dt")
        if step <= 0.0:
            raise InvalidInput(f"dt must be > 0 s, got {step!r}")
        count = int(np.floor(self.duration / step + 1e-9))
        # the callers sample q, q̇, q̈ and more at every time: refuse a grid that cannot fit first
        check_memory(self._bytes_per_sample() * (count + 2), f"sampling {self.name!r} ({self.duration:g} s) every "
                     f"dt = {step:g} s ({count + 1:,} samples)", "use a larger dt")
        grid = np.arange(count + 1, dtype=float) * step
        # the end is within rounding of the last multiple of dt, or added; t = 0 is always kept (a dt
        # beyond the duration gives [0, duration])
        if count > 0 and self.duration - grid[-1] <= 1e-9 * max(step, self.duration):
            grid[-1] = self.duration
        elif self.duration > 0.0:
            grid = np.append(grid, self.duration)
        return grid

    def _bytes_per_sample(self) -> float:
        """Memory [B] the callers of :meth:`times` use per sample: the time, q, q̇, q̈ and more."""
        return 8.0 * (1 + 8 * self.nq)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, duration={self.duration:g} s, nq={self.nq})"
