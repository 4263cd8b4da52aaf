"""Computed-torque (inverse-dynamics) control, SPEC §6.

``a = q̈d + Kd (q̇d − q̇) + Kp (qd − q)``, ``τ = M(q) a + C(q, q̇) q̇ + g(q)`` (+ the model's
joint friction ``τ_f(q̇)``, which :meth:`Robot.inverse_dynamics` includes). With an exact
model the joint errors obey ``ë + Kd ė + Kp e = 0`` decoupled per joint; the defaults
Kp = 25, Kd = 10 give a double pole at −5 rad/s (an offset decays as ``(1 + 5t) e^(−5t)``,
≈1.2 s to 2 %). With a wrong model the
mismatch enters as an acceleration disturbance ``M̂⁻¹ Δ`` filtered by that soft second-order
loop, so e.g. a 20 % mass error leaves ≈ (0.2/1.2)·(a + M̂⁻¹ĥ)/Kp of error
(≈ 8 cm of sag on the ram).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from ..robot import Robot
from .base import Array, Controller, as_gain, check_reference, plain_gain, robot_size

__all__ = ["ComputedTorque"]

_NO_STATE = np.zeros(0)
_NO_STATE.flags.writeable = False


class ComputedTorque(Controller):
    """Computed-torque controller on the controller's own robot model.

    Args:
        robot: the controller's model (a :class:`hybrid5dof.Robot`; it may differ from the plant).
        kp: proportional gain [1/s²], scalar or shape (nv,), > 0.
        kd: derivative gain [1/s], scalar or shape (nv,), > 0.

    Raises:
        InvalidInput: a gain is non-finite, non-positive or of the wrong shape.
    """

    n_states = 0

    def __init__(self, robot: Any, kp: Any = 25.0, kd: Any = 10.0) -> None:
        self.robot = robot
        self.nv = robot_size(robot, "ComputedTorque")
        self.kp = as_gain(kp, self.nv, "kp")
        self.kd = as_gain(kd, self.nv, "kd")
        self.name = "computed torque"
        # Robot's own inverse dynamics is called without its input checks (compute's are the
        # caller's), on an own Data; a robot type that overrides it is called as is
        self._direct = isinstance(robot, Robot) and type(robot).inverse_dynamics is Robot.inverse_dynamics
        self._data = robot.model.createData() if self._direct else None

    def commanded_acceleration(self, q: Array, v: Array, reference: Any) -> Array:
        """The outer-loop acceleration ``a`` [m/s² or rad/s²], shape (nv,) (inputs checked)."""
        q, v = self.check_measurement(q, v)
        qd, qd_dot, qd_ddot = check_reference(reference, self.nv)
        return qd_ddot + self.kd * (qd_dot - v) + self.kp * (qd - q)

    def compute(self, t: float, q: Array, v: Array, reference: Any, x: Array) -> tuple[Array, Array]:
        """Efforts ``τ = M a + C q̇ + g + τ_f(q̇)`` (one RNEA pass; ``τ_f``: the model's friction), shape (nv,)."""
        a = reference.qdd + self.kd * (reference.qd - v) + self.kp * (reference.q - q)
        robot = self.robot
        if not self._direct:
            return np.asarray(robot.inverse_dynamics(q, v, a), dtype=float), _NO_STATE
        tau = pin.rnea(robot.model, self._data, q, v, a)  # = robot.inverse_dynamics without its input checks
        friction = robot.friction
        if not friction.is_zero:
            tau += friction.torque(v)
        return tau, _NO_STATE

    def describe(self) -> dict[str, Any]:
        """Name and gains."""
        return {"name": self.name, "kp": plain_gain(self.kp), "kd": plain_gain(self.kd)}
