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

from .base import Array, Controller, as_gain, check_reference, plain_gain

__all__ = ["ComputedTorque"]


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
        self.nv = int(robot.nv)
        self.kp = as_gain(kp, self.nv, "kp")
        self.kd = as_gain(kd, self.nv, "kd")
        self.name = "computed torque"

    def commanded_acceleration(self, q: Array, v: Array, reference: Any) -> Array:
        """The outer-loop acceleration ``a`` [m/s² or rad/s²], shape (nv,)."""
        qd, qdd_v, qdd_a = check_reference(reference, self.nv)
        return qdd_a + self.kd * (qdd_v - v) + self.kp * (qd - q)

    def output(self, t: float, q: Any, v: Any, reference: Any, x: Any) -> tuple[Array, Array]:
        """Efforts ``τ = M a + C q̇ + g + τ_f(q̇)`` (one RNEA pass; ``τ_f`` is the model's friction)."""
        q, v = self.check_measurement(q, v)
        a = self.commanded_acceleration(q, v, reference)
        tau = self.robot.inverse_dynamics(q, v, a)
        return tau, np.zeros(0)

    def describe(self) -> dict[str, Any]:
        """Name and gains."""
        return {"name": self.name, "kp": plain_gain(self.kp), "kd": plain_gain(self.kd)}
