"""PD control with gravity compensation: ``τ = Kp (qd − q) + Kd (q̇d − q̇) + g(q)``.

For a constant reference it is globally asymptotically stable for any positive gains
(Takegaki–Arimoto) with an exact gravity model; it does not cancel inertia or Coriolis
effects, so tracking a moving reference leaves an error that shrinks as the gains grow.
Gains are in effort units (N/m, N·s/m for prismatic joints; N·m/rad, N·m·s/rad for
revolute ones), so they must be chosen per joint for this robot (φ1 carries 121.5 kg,
φ5 ≈ 0.4 kg·m²).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import Array, Controller, as_gain, plain_gain, robot_size

__all__ = ["PDGravity"]


class PDGravity(Controller):
    """Joint PD with model-based gravity compensation.

    Args:
        robot: the controller's model (its :meth:`gravity` is used).
        kp: stiffness per joint [N/m or N·m/rad], scalar or shape (nv,), > 0.
        kd: damping per joint [N·s/m or N·m·s/rad], scalar or shape (nv,), > 0.

    Raises:
        InvalidInput: a gain is non-finite, non-positive or of the wrong shape.
    """

    n_states = 0

    def __init__(self, robot: Any, kp: Any, kd: Any) -> None:
        self.robot = robot
        self.nv = robot_size(robot, "PDGravity")
        self.kp = as_gain(kp, self.nv, "kp")
        self.kd = as_gain(kd, self.nv, "kd")
        self.name = "PD + gravity"

    def compute(self, t: float, q: Array, v: Array, reference: Any, x: Array) -> tuple[Array, Array]:
        """Efforts ``Kp e + Kd ė + g(q)``, shape (nv,)."""
        tau = self.kp * (reference.q - q) + self.kd * (reference.qd - v) + self.robot.gravity(q)
        return tau, np.zeros(0)

    def describe(self) -> dict[str, Any]:
        """Name and gains."""
        return {"name": self.name, "kp": plain_gain(self.kp), "kd": plain_gain(self.kd)}
