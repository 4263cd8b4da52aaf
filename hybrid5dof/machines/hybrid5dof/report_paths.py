"""The source report's two reference paths (SPEC §5), converted from mm to m.

Both hold the tool orientation (ψ = 0, φ5 = 0) and are formula paths: outside
``[0, duration]`` they evaluate their formula (they do not stop).

* Lissajous, t ∈ [0, 10] s: x = 0.4 sin 5t, y = 0.4 cos 5t − 1.5, z = 0.4 sin 6t − 1.8.
  Infeasible for the reference robot (|φ2| reaches ≈ 62.7° > 53°).
* Saddle, t ∈ [0, 12] s: x = 0.35 sin(10πt/3), y = −0.1 t − 0.4,
  z = −(x²/0.15 − (y + 1)²/0.2)/4 − 2 (the report's mm formula with x, y, z in m).
"""

from __future__ import annotations

import math

import numpy as np

from ...trajectory.base import Array, TaskSample
from .cartesian import CartesianTrajectory
from .params import Params

__all__ = ["LISSAJOUS_DURATION", "SADDLE_DURATION", "Lissajous", "Saddle", "lissajous", "saddle"]

#: Durations of SPEC §5 [s].
SADDLE_DURATION = 12.0
LISSAJOUS_DURATION = 10.0

_SADDLE_OMEGA = 10.0 * math.pi / 3.0  # rad/s


class Saddle(CartesianTrajectory):
    """The report's saddle-surface path (SPEC §5), SI units."""

    def __init__(self, params: Params | None = None) -> None:
        super().__init__("saddle", SADDLE_DURATION, psi=0.0, phi5=0.0, params=params)
        self.check_reachable()

    def _task(self, times: Array) -> TaskSample:
        w = _SADDLE_OMEGA
        s, c = np.sin(w * times), np.cos(w * times)  # once each: a simulation asks for ~2·10⁴ rows per call
        x, xd, xdd = 0.35 * s, 0.35 * w * c, -0.35 * w * w * s
        y, yd, ydd = -0.1 * times - 0.4, np.full_like(times, -0.1), np.zeros_like(times)
        e = y + 1.0
        z = -(x * x / 0.15 - e * e / 0.2) / 4.0 - 2.0
        zd = -(2.0 * x * xd / 0.15 - 2.0 * e * yd / 0.2) / 4.0
        zdd = -(2.0 * (xd * xd + x * xdd) / 0.15 - 2.0 * (yd * yd + e * ydd) / 0.2) / 4.0
        return TaskSample(np.column_stack([x, y, z]), np.column_stack([xd, yd, zd]), np.column_stack([xdd, ydd, zdd]))


class Lissajous(CartesianTrajectory):
    """The report's Lissajous path (SPEC §5), SI units."""

    def __init__(self, params: Params | None = None) -> None:
        super().__init__("lissajous", LISSAJOUS_DURATION, psi=0.0, phi5=0.0, params=params)
        self.check_reachable()

    def _task(self, times: Array) -> TaskSample:
        s5, c5, s6, c6 = np.sin(5.0 * times), np.cos(5.0 * times), np.sin(6.0 * times), np.cos(6.0 * times)
        p = np.column_stack([0.4 * s5, 0.4 * c5 - 1.5, 0.4 * s6 - 1.8])
        v = np.column_stack([2.0 * c5, -2.0 * s5, 2.4 * c6])
        a = np.column_stack([-10.0 * s5, -10.0 * c5, -14.4 * s6])
        return TaskSample(p, v, a)


def saddle(params: Params | None = None) -> Saddle:
    """The saddle path of SPEC §5 (t ∈ [0, 12] s), feasible for the reference robot.

    Args:
        params: robot parameters for the inverse kinematics (reference when ``None``).
    """
    return Saddle(params)


def lissajous(params: Params | None = None) -> Lissajous:
    """The Lissajous path of SPEC §5 (t ∈ [0, 10] s); it exceeds the φ2 limit (see
    ``hybrid5dof.feasibility.check``) but can still be evaluated and simulated.

    Args:
        params: robot parameters for the inverse kinematics (reference when ``None``).
    """
    return Lissajous(params)
