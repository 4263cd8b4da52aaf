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

from .base import Array, Controller, Law, as_gain, check_reference, plain_gain, robot_size

__all__ = ["ComputedTorque"]


class ComputedTorque(Controller):
    """Computed-torque controller on the controller's own robot model.

    The outer loop is evaluated as ``a = (q̈d + Kd q̇d + Kp qd) − (Kp q + Kd q̇)`` (the same
    law, grouped so that the simulator can precompute the reference part once per run).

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

    def commanded_acceleration(self, q: Array, v: Array, reference: Any) -> Array:
        """The outer-loop acceleration ``a`` [m/s² or rad/s²], shape (nv,)."""
        q, v = self.check_measurement(q, v)
        qd, qd_dot, qd_ddot = check_reference(reference, self.nv)
        return self._acceleration(q, v, qd, qd_dot, qd_ddot)

    def _acceleration(self, q: Array, v: Array, qd: Array, qd_dot: Array, qd_ddot: Array) -> Array:
        # the grouping of _simulation_law, so that both give the same bits
        return (qd_ddot + self.kd * qd_dot + self.kp * qd) - (self.kp * q + self.kd * v)

    def _output_unchecked(
        self, t: float, q: Array, v: Array, q_ref: Array, qd_ref: Array, qdd_ref: Array, x: Array
    ) -> tuple[Array, Array]:
        """Efforts ``τ = M a + C q̇ + g + τ_f(q̇)`` (one RNEA pass; ``τ_f``: model friction)."""
        a = self._acceleration(q, v, q_ref, qd_ref, qdd_ref)
        return self.robot.inverse_dynamics(q, v, a), np.zeros(0)

    def _simulation_law(self, q_ref: Array, qd_ref: Array, qdd_ref: Array) -> Law:
        """One RNEA on the controller's own ``Data`` per call; the reference part precomputed.

        Bit-identical to :meth:`output`: the same elementwise operations in the same order.
        Robots whose ``inverse_dynamics`` is not :class:`hybrid5dof.Robot`'s go through it.
        """
        from ..robot import Robot

        reference_part = qdd_ref + self.kd * qd_ref + self.kp * q_ref  # (M, nv), the rows of output's
        gains = np.concatenate([self.kp, self.kd])
        weighted = np.empty(2 * self.nv)
        weighted_q, weighted_v = weighted[: self.nv], weighted[self.nv :]
        feedback, accel = np.empty(self.nv), np.empty(self.nv)
        empty = np.zeros(0)
        robot = self.robot
        direct = isinstance(robot, Robot) and type(robot).inverse_dynamics is Robot.inverse_dynamics
        model = robot.model if direct else None
        data = robot.model.createData() if direct else None  # own Data: the plant and robot.data stay untouched
        friction = robot.friction if direct else None
        friction_torque = None if friction is None or friction.is_zero else friction.torque
        inverse_dynamics = robot.inverse_dynamics
        multiply, add, subtract, rnea = np.multiply, np.add, np.subtract, pin.rnea

        def law(t: float, i: int, q: Array, v: Array, qv: Array, x: Array) -> tuple[Array, Array]:
            multiply(gains, qv, out=weighted)  # [Kp q, Kd v]
            add(weighted_q, weighted_v, out=feedback)
            a = subtract(reference_part[i], feedback, out=accel)
            if model is None:
                return inverse_dynamics(q, v, a), empty
            tau = rnea(model, data, q, v, a)
            if friction_torque is not None:
                tau += friction_torque(v)
            return tau, empty

        return law

    def describe(self) -> dict[str, Any]:
        """Name and gains."""
        return {"name": self.name, "kp": plain_gain(self.kp), "kd": plain_gain(self.kd)}
