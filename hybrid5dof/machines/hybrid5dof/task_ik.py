"""Joint-space motion of the hybrid robot from a tool-point motion, in closed form.

With the tool orientation held (ψ = φ2 + φ4 and φ5 fixed), the position part of SPEC §4,

    px = −L1 sin φ2,   py = −φ1 − L1 cos φ2,   pz = −φ3 − L0,

differentiated once and twice gives the exact joint rates (the position rows of J0⁻¹):

    φ̇2 = −ṗx / (L1 cos φ2),            φ̈2 = (L1 sin φ2 φ̇2² − p̈x) / (L1 cos φ2),
    φ̇1 = −ṗy + L1 sin φ2 φ̇2,           φ̈1 = −p̈y + L1 cos φ2 φ̇2² + L1 sin φ2 φ̈2,
    φ̇3 = −ṗz,                          φ̈3 = −p̈z,
    φ̇4 = −φ̇2, φ̈4 = −φ̈2,               φ̇5 = φ̈5 = 0.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ...errors import SingularConfiguration, UnreachablePose
from ...trajectory.base import JointSample, TaskSample
from .kinematics import inverse_position
from .parallel import SINGULAR_PHI2
from .params import Params

__all__ = ["joint_from_task"]

Array = NDArray[np.float64]

#: cos φ2 at or below this is the parallel pair's singularity |φ2| ≥ SINGULAR_PHI2 (89.9°), one rule for
#: every caller; J0 itself is singular at φ2 = ±90°, and the joint rates grow like 1 / cos φ2 towards it.
_SINGULAR_COS = math.cos(SINGULAR_PHI2)


def _first(mask: NDArray[np.bool_]) -> int:
    return int(np.argmax(mask))


def _point(p: Array) -> str:
    return "(" + ", ".join(f"{c:.6g}" for c in p) + ") m"


def joint_from_task(task: TaskSample, times: Array, psi: float, phi5: float, params: Params) -> JointSample:
    """Joint positions, velocities and accelerations along a tool-point motion.

    Args:
        task: tool-point samples, each field of shape (N, 3) (m, m/s, m/s²).
        times: the sample times (N,) [s], used only to name the failing time.
        psi: held ψ = φ2 + φ4 [rad].
        phi5: held φ5 [rad].
        params: parameter set (L0, L1).

    Returns:
        A :class:`JointSample` with fields of shape (N, 5); joint limits are not applied
        (``hybrid5dof.feasibility.check`` reports them).

    Raises:
        UnreachablePose: a point has |px| > L1; the message names the first such time.
        SingularConfiguration: a point has |px| = L1 (φ2 = ±90°, where J0 is singular).
    """
    p, v, a = (np.asarray(field, dtype=float).reshape(-1, 3) for field in task)
    L1 = params.L1
    outside = np.abs(p[:, 0]) > L1
    if np.any(outside):
        i = _first(outside)
        raise UnreachablePose(
            f"tool point {_point(p[i])} at t = {times[i]:.6g} s is out of reach: |px| = {abs(p[i, 0]):.6g} m "
            f"> L1 = {L1:g} m"
        )
    # every point has |px| ≤ L1 here, so each is solvable (limits are not applied)
    q, _ = inverse_position(p, psi, phi5, params, within_limits=False)
    sin2, cos2 = np.sin(q[:, 1]), np.cos(q[:, 1])
    if np.any(cos2 <= _SINGULAR_COS):
        i = _first(cos2 <= _SINGULAR_COS)
        raise SingularConfiguration(
            f"tool point {_point(p[i])} at t = {times[i]:.6g} s needs |φ2| = {math.degrees(math.acos(cos2[i])):.4g}° "
            f"≥ 89.9° (|px| = {abs(p[i, 0]):.6g} m, L1 = {L1:g} m): the parallel pair's singularity, next to "
            "φ2 = ±90° where J0 is singular and the joint rates are unbounded"
        )
    qd = np.zeros_like(q)
    qdd = np.zeros_like(q)
    qd[:, 1] = -v[:, 0] / (L1 * cos2)
    qd[:, 0] = -v[:, 1] + L1 * sin2 * qd[:, 1]
    qd[:, 2] = -v[:, 2]
    qd[:, 3] = -qd[:, 1]
    qdd[:, 1] = (L1 * sin2 * qd[:, 1] ** 2 - a[:, 0]) / (L1 * cos2)
    qdd[:, 0] = -a[:, 1] + L1 * cos2 * qd[:, 1] ** 2 + L1 * sin2 * qdd[:, 1]
    qdd[:, 2] = -a[:, 2]
    qdd[:, 3] = -qdd[:, 1]
    return JointSample(q, qd, qdd)
