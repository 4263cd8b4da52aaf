"""Checks of a robot model before use: physical inertias, a positive-definite mass matrix.

Pinocchio validates neither; a negative mass, an indefinite inertia tensor or a joint that moves
no inertia gives garbage (or NaN) accelerations. The machines call these when they build a robot.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .errors import InvalidParameters
from .inertia import check_model_inertias
from .robot import Robot, require_robot

__all__ = ["check_mass_matrix", "check_model_inertias", "singular_pivot", "spread_configurations"]

Array = NDArray[np.float64]


def spread_configurations(lower: Array, upper: Array) -> list[Array]:
    """Three fixed configurations spread over the joint ranges ``[lower, upper]``, each shape (n,).

    An infinite bound (an unlimited joint) counts as ±π. Used to probe a model's mass matrix.
    """
    low = np.where(np.isfinite(lower), lower, -math.pi)
    high = np.where(np.isfinite(upper), upper, math.pi)
    pattern = np.array([0.29, 0.71, 0.43, 0.87, 0.13, 0.61, 0.37])
    return [low + np.resize(np.roll(pattern, k), low.size) * (high - low) for k in range(3)]


def _probe_configurations(robot: Robot) -> list[Array]:
    """Neutral and, for nq = nv, :func:`spread_configurations` over the robot's joint ranges."""
    neutral = robot.neutral()
    if robot.nq != robot.nv:
        return [neutral]
    return [neutral] + spread_configurations(robot.q_lower, robot.q_upper)


def check_mass_matrix(robot: Robot, configurations: list[Array] | None = None) -> None:
    """Raise :class:`InvalidParameters` naming the joint if M(q) is not positive definite.

    The check factors M = L D Lᵀ at a few configurations (neutral and three fixed points
    spread over the joint ranges, unless given). The first joint ``k`` whose pivot
    ``D_k`` is ≤ 1e-10·max(diag M) cannot be accelerated independently of the joints
    before it: e.g. all links beyond a prismatic joint massless, or a revolute joint whose
    subtree has no rotational inertia about its axis (and no rotor inertia). Forward
    dynamics is then undefined (Pinocchio returns NaN). A model singular only at isolated
    configurations would pass; such parameter sets are not physical machines.
    """
    require_robot(robot, "check_mass_matrix")
    probes = _probe_configurations(robot) if configurations is None else [robot.check_q(q) for q in configurations]
    for q in probes:
        M = np.array(pin.crba(robot.model, robot.data, q))
        failure = singular_pivot(M)
        if failure is not None:
            k, pivot, tolerance = failure
            raise InvalidParameters(
                f"joint {robot.joint_names[min(k, len(robot.joint_names) - 1)]!r} (velocity index {k}) "
                f"gives a singular mass matrix (pivot {pivot:.3g} ≤ {tolerance:.3g} "
                f"at q={np.round(q, 6).tolist()}): "
                "the bodies it moves carry no inertia along its axis; give them mass/inertia or a rotor inertia"
            )


def singular_pivot(M: Array) -> tuple[int, float, float] | None:
    """First pivot of the L D Lᵀ factorisation of ``M`` (n, n) that is ≤ 1e-10·max(diag M).

    Returns:
        ``(k, pivot, tolerance)`` for the first such index ``k`` (NaN counts as singular), or
        ``None`` when every pivot is above the tolerance (M positive definite).
    """
    tolerance = 1e-10 * max(float(np.max(np.diag(M))), 1e-300)
    work = np.array(M, dtype=float)
    for k in range(work.shape[0]):
        pivot = float(work[k, k])
        if not pivot > tolerance:  # also catches NaN
            return k, pivot, tolerance
        work[k + 1 :, k + 1 :] -= np.outer(work[k + 1 :, k], work[k, k + 1 :]) / pivot
    return None
