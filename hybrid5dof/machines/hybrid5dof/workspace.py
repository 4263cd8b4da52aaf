"""The hybrid machine's workspace: the report's grid, sampling by parameter set, exact volume, membership.

The generic sampling (any robot, closed form through the machine hooks or Pinocchio) is
:func:`hybrid5dof.workspace.sample_workspace`; :func:`sample_workspace` here also takes a
:class:`~hybrid5dof.Params` or ``None`` (the reference machine).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..._checks import as_batch, as_finite_float
from ...errors import InvalidInput
from ...robot import Robot
from ...workspace import WorkspaceCloud
from ...workspace import sample_workspace as sample_robot_workspace
from ._resolve import resolve_params
from .kinematics import inverse_position
from .params import Params

__all__ = ["REPORT_GRID", "contains", "exact_volume", "sample_workspace"]

#: The report's joint grid (φ1, φ2, φ3, φ4, φ5): 7.5 M samples.
REPORT_GRID = (100, 30, 25, 10, 10)


def sample_workspace(robot: Robot | Params | None = None, **options: Any) -> WorkspaceCloud:
    """:func:`hybrid5dof.workspace.sample_workspace` of the hybrid robot given as a Robot, Params or ``None``.

    Args:
        robot: a :class:`~hybrid5dof.Robot` (any: passed on), a :class:`~hybrid5dof.Params` (its
            hybrid robot) or ``None`` (the reference machine).
        **options: ``samples``, ``grid``, ``seed``, ``method``, ``lower``, ``upper``, ``chunk``,
            ``progress`` of the generic function.

    Raises:
        InvalidInput: ``robot`` is none of these; the generic function's errors.
    """
    if robot is None or isinstance(robot, Params):
        from .serial import load

        robot = load(robot)
    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be a hybrid5dof.Robot, a hybrid5dof.Params or None, got {type(robot).__name__}")
    return sample_robot_workspace(robot, **options)


def exact_volume(params: Params | None = None) -> float:
    """Exact tool-point workspace volume of the hybrid robot [m³].

    In the (x, y) plane the tool point runs on an arc of radius L1 about (0, −φ1); the arc is a
    graph over x ∈ [−L1 sin φ2max, −L1 sin φ2min], and φ1 translates it along y, so the swept
    area is that x-width × (φ1 range); φ3 extrudes it along z:
    ``V = L1 (sin φ2max − sin φ2min) · Δφ1 · Δφ3``.
    """
    p = resolve_params(params)
    lo, hi = p.lower, p.upper
    return float(p.L1 * (math.sin(hi[1]) - math.sin(lo[1])) * (hi[0] - lo[0]) * (hi[2] - lo[2]))


def contains(points: Any, params: Params | None = None, *, tol: float = 1e-9) -> Any:
    """Whether the hybrid robot's tool point can reach ``points`` within the joint limits (exact IK).

    The tool point fixes φ1, φ2, φ3 (φ4, φ5 only turn the tool), so membership is decided by
    :func:`hybrid5dof.kinematics.inverse_position` and the φ1..φ3 limits widened by ``tol``
    (absorbs rounding of points computed on the boundary).

    Args:
        points: points in the base frame [m], shape (3,) or (N, 3).
        params: parameter set (reference when ``None``).
        tol: slack on the joint limits [m or rad], ≥ 0.

    Returns:
        A bool, or a bool array of shape (N,).
    """
    p = resolve_params(params)
    slack = as_finite_float(tol, "tol")
    if slack < 0.0:
        raise InvalidInput(f"tol must be ≥ 0, got {tol!r}")
    pts, batched = as_batch(points, 3, "points")
    q, solvable = inverse_position(pts, 0.0, 0.0, p, within_limits=False)
    with np.errstate(invalid="ignore"):
        inside = np.all((q[:, :3] >= p.lower[:3] - slack) & (q[:, :3] <= p.upper[:3] + slack), axis=1)
    result = np.asarray(solvable) & inside
    return result if batched else bool(result[0])
