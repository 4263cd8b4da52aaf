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

#: Largest query (rows) whose result a trajectory remembers (≈ 5 MB of joint rows).
_MEMO_ROWS = 50_000
#: Attribute types a remembered query may depend on (they cannot change in place).
_IMMUTABLE = (bool, int, float, str, tuple, frozenset, type(None), Params)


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
        return _unbatch(self._remembered("task", times, self._task), batched)

    def shared_task(self, times: Array) -> TaskSample:
        """:meth:`task` at ``times`` (N,) [s] for a caller that only reads it: remembered arrays are not copied."""
        if type(self).task is not CartesianTrajectory.task:  # a subclass answers task() its own way
            return self.task(times)
        times, batched = as_times(times)
        return _unbatch(self._remembered("task", times, self._task, share=True), batched)

    def shared_joint(self, times: Array) -> JointSample:
        """:meth:`joint` at ``times`` (N,) [s] for a caller that only reads it: remembered arrays are not copied."""
        if type(self)._joint is not CartesianTrajectory._joint or type(self).joint is not Trajectory.joint:
            # a subclass answers joint() its own way
            return self.joint(times)
        times, batched = as_times(times)
        return _unbatch(self._remembered("joint", times, self._joint_rows, share=True), batched)

    def _task(self, times: Array) -> TaskSample:
        raise NotImplementedError

    def _joint(self, times: Array) -> JointSample:
        return self._remembered("joint", times, self._joint_rows)

    def _joint_rows(self, times: Array) -> JointSample:
        return joint_from_task(self._task(times), times, self.psi, self.phi5, self.params)

    def _remembered(self, kind: str, times: Array, compute: Any, share: bool = False) -> Any:
        """``compute(times)``, or copies of the last result of ``kind`` for equal times and attributes (with
        ``share``, the remembered arrays themselves, which the caller must not change).

        A simulation asks for the same rows at every call (the reference at every stage time: ~10⁴ IK
        rows); repeated runs (gain tuning, studies, benchmarks) reuse them. One entry per kind, only
        for queries up to :data:`_MEMO_ROWS` rows and trajectories whose attributes are all immutable
        (numbers, strings, tuples, Params: the saddle, the Lissajous); any change of them is a miss.
        """
        state = {k: v for k, v in self.__dict__.items() if k != "_memo"}
        if not all(isinstance(v, _IMMUTABLE) for v in state.values()):
            return compute(times)  # e.g. a line's end points (arrays): they could change in place
        memo = self.__dict__.setdefault("_memo", {})
        entry = memo.get(kind)
        if entry is not None and entry[0].shape == times.shape and np.array_equal(entry[0], times) \
                and entry[1] == state:
            return entry[2] if share else type(entry[2])(*(field.copy() for field in entry[2]))
        result = compute(times)
        if times.size <= _MEMO_ROWS:
            memo[kind] = (times.copy(), state, type(result)(*(field.copy() for field in result)))
        return result

    def __getstate__(self) -> dict[str, Any]:
        """Pickled without the remembered rows."""
        return {k: v for k, v in self.__dict__.items() if k != "_memo"}

    def check_reachable(self, samples: int = 2001) -> None:
        """Raise :class:`UnreachablePose` if the path leaves the workspace on a dense grid.

        Called by the constructors so that an impossible path fails where it is built.
        """
        self._joint(np.linspace(0.0, self.duration, samples))
