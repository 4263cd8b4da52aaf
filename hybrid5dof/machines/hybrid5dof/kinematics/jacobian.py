"""Hand-derived Jacobians of SPEC §4 and their time derivatives (independent of Pinocchio).

Conventions (the same as :meth:`hybrid5dof.Robot.jacobian`): rows ``[linear; angular]``,
columns ``[φ1, φ2, φ3, φ4, φ5]``. The linear rows of the base Jacobian ``J0`` give the
velocity of the tool point (m/s) and its angular rows the tool's angular velocity (rad/s),
both in base-frame axes: Pinocchio's ``LOCAL_WORLD_ALIGNED``. The tool Jacobian
``Jee = diag(Rᵀ, Rᵀ)·J0`` gives the same twist in tool-frame axes (``LOCAL``).

:func:`joint_accelerations_from_task` is generic: it works for any :class:`~hybrid5dof.Robot`
through Pinocchio.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...._checks import as_batch, as_finite_float, as_vector
from ....errors import InvalidInput, UnreachablePose
from ....manipulability import JACOBIAN_PARTS
from .._resolve import resolve_params
from ..params import Params
from .forward import _R, forward

if TYPE_CHECKING:  # pragma: no cover - typing only (robot.py imports Pinocchio)
    from ....robot import Robot

__all__ = [
    "TASK_ROWS",
    "jacobian_base",
    "jacobian_base_derivative",
    "jacobian_tool",
    "jacobian_tool_derivative",
    "joint_accelerations_from_task",
]

Array = NDArray[np.float64]

#: Row selections accepted by ``rows=`` of :func:`joint_accelerations_from_task` (the generic Jacobian parts).
TASK_ROWS = JACOBIAN_PARTS


def _base(qs: Array, params: Params) -> Array:
    phi2, psi = qs[:, 1], qs[:, 1] + qs[:, 3]
    J = np.zeros((qs.shape[0], 6, 5))
    J[:, 0, 1] = -params.L1 * np.cos(phi2)
    J[:, 1, 0] = -1.0
    J[:, 1, 1] = params.L1 * np.sin(phi2)
    J[:, 2, 2] = -1.0
    J[:, 3, 4] = _R * np.cos(psi)
    J[:, 4, 4] = -_R * np.sin(psi)
    J[:, 5, 1] = -1.0
    J[:, 5, 3] = -1.0
    J[:, 5, 4] = -_R
    return J


def _base_dot(qs: Array, qdots: Array, params: Params) -> Array:
    phi2, psi = qs[:, 1], qs[:, 1] + qs[:, 3]
    phi2_dot, psi_dot = qdots[:, 1], qdots[:, 1] + qdots[:, 3]
    Jd = np.zeros((qs.shape[0], 6, 5))
    Jd[:, 0, 1] = params.L1 * np.sin(phi2) * phi2_dot
    Jd[:, 1, 1] = params.L1 * np.cos(phi2) * phi2_dot
    Jd[:, 3, 4] = -_R * np.sin(psi) * psi_dot
    Jd[:, 4, 4] = -_R * np.cos(psi) * psi_dot
    return Jd


def _rotate_rows(Rt: Array, J: Array) -> Array:
    """``diag(Rᵀ, Rᵀ)·J`` for batches: ``Rt`` (N, 3, 3), ``J`` (N, 6, 5)."""
    return np.concatenate([Rt @ J[:, :3], Rt @ J[:, 3:]], axis=1)


def _batch_pair(q: Any, qdot: Any) -> tuple[Array, Array, bool]:
    qs, batched = as_batch(q, 5, "q")
    qdots, batched_v = as_batch(qdot, 5, "qdot")
    if batched != batched_v or qs.shape != qdots.shape:
        raise InvalidInput(f"q and qdot must have the same shape, got {np.shape(q)} and {np.shape(qdot)}")
    return qs, qdots, batched


def jacobian_base(q: Any, params: Params | None = None) -> Array:
    """Base-frame geometric Jacobian ``J0`` of SPEC §4 (Pinocchio's ``LOCAL_WORLD_ALIGNED``).

    Args:
        q: joint vector [φ1 m, φ2 rad, φ3 m, φ4 rad, φ5 rad], shape (5,) or (N, 5).
        params: parameter set (reference when ``None``); only L1 is used.

    Returns:
        Shape (6, 5) or (N, 6, 5); linear rows in m/s per joint rate, angular rows in rad/s.

    Raises:
        InvalidInput: wrong shape, non-numeric, NaN or inf.
    """
    qs, batched = as_batch(q, 5, "q")
    J = _base(qs, resolve_params(params))
    return J if batched else J[0]


def jacobian_tool(q: Any, params: Params | None = None) -> Array:
    """Tool-frame Jacobian ``Jee = diag(Rᵀ, Rᵀ)·J0`` (Pinocchio's ``LOCAL``).

    Args:
        q: joint vector, shape (5,) or (N, 5) (SI).
        params: parameter set (reference when ``None``).

    Returns:
        Shape (6, 5) or (N, 6, 5), rows [linear; angular] in tool-frame axes.
    """
    p = resolve_params(params)
    qs, batched = as_batch(q, 5, "q")
    Rt = np.swapaxes(forward(qs, p)[:, :3, :3], 1, 2)
    J = _rotate_rows(Rt, _base(qs, p))
    return J if batched else J[0]


def jacobian_base_derivative(q: Any, qdot: Any, params: Params | None = None) -> Array:
    """Time derivative ``dJ0/dt`` along the joint velocity ``qdot`` (closed form).

    With it the tool-point acceleration and the angular acceleration (base axes) are
    ``[p̈; ω̇] = J0·q̈ + J̇0·q̇``.

    Args:
        q: joint vector, shape (5,) or (N, 5) (SI).
        qdot: joint velocity [m/s, rad/s, m/s, rad/s, rad/s], same shape as ``q``.
        params: parameter set (reference when ``None``).

    Returns:
        Shape (6, 5) or (N, 6, 5), units of ``J0`` per second.
    """
    qs, qdots, batched = _batch_pair(q, qdot)
    Jd = _base_dot(qs, qdots, resolve_params(params))
    return Jd if batched else Jd[0]


def jacobian_tool_derivative(q: Any, qdot: Any, params: Params | None = None) -> Array:
    """Time derivative ``dJee/dt`` (closed form).

    From ``Jee = diag(Rᵀ, Rᵀ)·J0`` and ``Ṙ = [ω]×R`` (ω in base axes):
    ``J̇ee = diag(Rᵀ, Rᵀ)·(J̇0 − diag([ω]×, [ω]×)·J0)``.

    Args:
        q: joint vector, shape (5,) or (N, 5) (SI).
        qdot: joint velocity, same shape as ``q``.
        params: parameter set (reference when ``None``).

    Returns:
        Shape (6, 5) or (N, 6, 5).
    """
    p = resolve_params(params)
    qs, qdots, batched = _batch_pair(q, qdot)
    J0 = _base(qs, p)
    omega = np.einsum("nij,nj->ni", J0[:, 3:], qdots)
    wx = np.zeros((qs.shape[0], 3, 3))
    wx[:, 0, 1], wx[:, 0, 2], wx[:, 1, 2] = -omega[:, 2], omega[:, 1], -omega[:, 0]
    wx -= np.swapaxes(wx, 1, 2)
    inner = _base_dot(qs, qdots, p) - _rotate_rows(wx, J0)
    Rt = np.swapaxes(forward(qs, p)[:, :3, :3], 1, 2)
    Jd = _rotate_rows(Rt, inner)
    return Jd if batched else Jd[0]


def joint_accelerations_from_task(
    robot: Robot,
    q: Any,
    v: Any,
    task_acc: Any,
    *,
    rows: str = "full",
    reference: str = "local_world_aligned",
    tol: float | None = None,
) -> Array:
    """Joint accelerations that best produce a task-space acceleration (least squares).

    Solves ``J·q̈ = a − J̇·q̇`` for ``q̈`` with the minimum-norm least-squares solution
    (``numpy.linalg.lstsq``). With ``reference="local_world_aligned"`` the task acceleration
    is ``[p̈; ω̇]``: the classical acceleration of the tool point and the angular
    acceleration, base axes.

    A 5-DOF arm cannot follow an arbitrary 6-D acceleration: the 6×5 Jacobian has a
    one-dimensional left null space, so the result is the closest achievable acceleration
    (in the Euclidean norm of mixed units m/s² and rad/s²). Pass ``rows="linear"`` to ask only
    for the tool-point acceleration (exact for this robot away from φ2 = ±90°), or ``tol`` to
    raise instead of silently returning a compromise.

    Args:
        robot: any :class:`~hybrid5dof.Robot`.
        q: configuration, shape (nq,).
        v: joint velocity, shape (nv,).
        task_acc: desired task acceleration, shape (6,) for ``rows="full"`` and (3,) for
            ``"linear"``/``"angular"``.
        rows: ``"full"``, ``"linear"`` or ``"angular"``.
        reference: Jacobian frame, as in :meth:`~hybrid5dof.Robot.jacobian`.
        tol: if given, the largest accepted residual ``‖J·q̈ − (a − J̇·q̇)‖``.

    Returns:
        Joint accelerations ``q̈``, shape (nv,).

    Raises:
        InvalidInput: wrong shapes, NaN/inf, unknown ``rows`` or ``reference``, negative ``tol``.
        UnreachablePose: ``tol`` was given and the residual exceeds it.
    """
    if rows not in TASK_ROWS:
        raise InvalidInput(f"rows must be one of {sorted(TASK_ROWS)}, got {rows!r}")
    selection = TASK_ROWS[rows]
    size = 6 if rows == "full" else 3
    target = as_vector(task_acc, size, "task_acc")
    q = robot.check_q(q)
    v = robot.check_v(v)
    if tol is not None and as_finite_float(tol, "tol") < 0.0:
        raise InvalidInput(f"tol must be ≥ 0, got {tol!r}")
    J = robot.jacobian(q, reference)[selection]
    Jdot = robot.jacobian_derivative(q, v, reference)[selection]
    rhs = target - Jdot @ v
    qdd, *_ = np.linalg.lstsq(J, rhs, rcond=None)
    residual = float(np.linalg.norm(J @ qdd - rhs))
    if tol is not None and residual > tol:
        raise UnreachablePose(
            f"task acceleration {target.tolist()} ({rows} rows) is not achievable at q = {q.tolist()}: "
            f"least-squares residual {residual:.3g} exceeds tol = {tol:.3g} "
            f"(the {robot.nv}-DOF robot spans only rank {np.linalg.matrix_rank(J)} of {size} task directions)"
        )
    return np.asarray(qdd, dtype=float)
