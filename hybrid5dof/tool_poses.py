"""Tool poses of a batch of configurations: the machine's closed form when it has one, else Pinocchio."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .machine import hooks_of

__all__ = ["tool_poses"]

Array = NDArray[np.float64]


def tool_poses(robot: Any, q: Array) -> Array:
    """Tool poses (N, 4, 4) in the base frame at configurations ``q`` (N, nq), SI.

    The robot's machine hooks (:meth:`hybrid5dof.machine.MachineHooks.tool_poses`) answer when they
    can (the hybrid's closed form of SPEC §4); otherwise Pinocchio's forward kinematics of the tool frame.
    """
    q = np.asarray(q, dtype=float)
    poses = hooks_of(robot).tool_poses(q)
    if poses is not None:
        return np.asarray(poses, dtype=float)
    model = robot.model
    data = model.createData()
    out = np.empty((q.shape[0], 4, 4))
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(model, data, qi)
        out[i] = data.oMf[robot.tool_frame_id].homogeneous
    return out
