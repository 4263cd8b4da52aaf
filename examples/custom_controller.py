"""Add a controller: subclass ``hybrid5dof.control.Controller``, implement ``compute``, register it.

Run: ``.venv/bin/python examples/custom_controller.py`` (≈ 2 s). It simulates 2 s of the saddle
with a hand-written PD + gravity, built once directly and once by name through the registry
(as ``hybrid5dof simulate --controller my-pd`` would), and prints both runs' tracking errors.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.control.registry import build_controller, register_controller


class MyPD(control.Controller):
    """τ = Kp (qd − q) + Kd (q̇d − q̇) + g(q), with gravity from the controller's own model.

    Args:
        robot: the controller's model (a :class:`hybrid5dof.Robot`).
        kp: stiffness per joint [N/m or N·m/rad], shape (nv,).
        kd: damping per joint [N·s/m or N·m·s/rad], shape (nv,).
    """

    name = "my PD"

    def __init__(self, robot: hybrid5dof.Robot, kp: np.ndarray, kd: np.ndarray) -> None:
        self.model, self.data, self.nv = robot.model, robot.model.createData(), robot.nv
        self.kp, self.kd = control.as_gain(kp, robot.nv, "kp"), control.as_gain(kd, robot.nv, "kd")

    def compute(self, t, q, v, reference, x):
        """Efforts (nv,) [N or N·m] and no internal state."""
        gravity = pin.computeGeneralizedGravity(self.model, self.data, q)
        return self.kp * (reference.q - q) + self.kd * (reference.qd - v) + gravity, np.zeros(0)

    def describe(self):
        """Name and gains, for the History's metadata."""
        return {"name": self.name, "kp": self.kp.tolist(), "kd": self.kd.tolist()}


def my_pd(robot: hybrid5dof.Robot, q0: np.ndarray | None, kp: float = 400.0, kd: float = 40.0) -> MyPD:
    """Registry factory: ``kp`` [1/s²], ``kd`` [1/s] per unit of each joint's inertia at ``q0``."""
    inertia = np.diag(robot.mass_matrix(q0 if q0 is not None else np.zeros(robot.nq)))
    return MyPD(robot, kp * inertia, kd * inertia)


def main() -> None:
    robot = hybrid5dof.load()
    saddle = trajectory.saddle()
    q0 = saddle.joint(0.0).q
    if "my-pd" not in control.controller_names():
        register_controller("my-pd", my_pd, description="my PD with gravity compensation",
                            gain_policy="kp [1/s²], kd [1/s] scaled by each joint's inertia at the start; "
                                        "default 400, 40", options=("kp", "kd"))
    for label, controller in (("direct", my_pd(robot, q0)), ("by name", build_controller("my-pd", robot, q0, kp=900.0,
                                                                                          kd=60.0))):
        history = hybrid5dof.simulate(robot, saddle, controller, 1e-3, duration=2.0)
        print(f"{label:>8}: {controller.name}, max joint error {np.max(np.abs(history.error)):.3e} (SI), "
              f"max tool error {1e3 * history.summary()['max_tool_error_m']:.3f} mm")


if __name__ == "__main__":
    main()
