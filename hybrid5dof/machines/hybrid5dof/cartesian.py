"""Tool-point paths of the hybrid machine with the tool orientation held: :class:`CartesianTrajectory`."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..._checks import as_finite_float
from ...trajectory.base import Array, JointSample, TaskSample, Trajectory, _unbatch, as_times
from ._resolve import resolve_params
from .params import Params
from .task_ik import joint_from_task

__all__ = ["CartesianTrajectory"]


class CartesianTrajectory(Trajectory):
    """A tool-point path of the hybrid robot with the tool orientation held fixed.

    Subclasses implement :meth:`_task`; joint space follows from the closed-form inverse
    kinematics (``hybrid5dof.trajectory.joint_from_task``), exact to rounding.

    Attributes:
        psi: held ψ = φ2 + φ4, the tool's heading angle [rad].
        phi5: held φ5 [rad].
        params: parameter set used for the inverse kinematics.
    """

    psi: float
    phi5: float

    def __init__(self, name: str, duration: float, *, psi: float = 0.0, phi5: float = 0.0,
                 params: Params | None = None) -> None:
        super().__init__(name, duration, 5)
        self.psi = as_finite_float(psi, "psi")
        self.phi5 = as_finite_float(phi5, "phi5")
        self.params = resolve_params(params)

    def task(self, t: Any) -> TaskSample:
        """Tool-point position, velocity and acceleration in the base frame at ``t`` [s].

        Returns:
            A :class:`TaskSample` of shape (3,) or (N, 3) per field (m, m/s, m/s²).
        """
        times, batched = as_times(t)
        return _unbatch(self._task(times), batched)

    def _task(self, times: Array) -> TaskSample:
        raise NotImplementedError

    def _joint(self, times: Array) -> JointSample:
        return joint_from_task(self._task(times), times, self.psi, self.phi5, self.params)

    def check_reachable(self, samples: int = 2001) -> None:
        """Raise :class:`UnreachablePose` if the path leaves the workspace on a dense grid.

        Called by the constructors so that an impossible path fails where it is built.
        """
        self._joint(np.linspace(0.0, self.duration, samples))
