"""Numerical inverse kinematics for any :class:`~hybrid5dof.robot.Robot` (Pinocchio).

Damped least squares (Levenberg–Marquardt) on the SE3 error e = log6(oMf⁻¹·target),
expressed in the frame's LOCAL axes, with the frame Jacobian in LOCAL:

    J_e = −Jlog6((oMf⁻¹·target)⁻¹) · J_local     (d e / d q, as in Pinocchio's IK example)
    Δq  = −(J_wᵀ J_w + λ I)⁻¹ J_wᵀ e_w,   e_w = W e, J_w = W J_e

with a backtracking line search on ‖e_w‖ (full Gauss–Newton steps near the answer, so it
converges quadratically) and clamping to finite joint limits. Nothing here is specific to
the hybrid robot.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ._checks import as_finite_float, as_vector, check_rigid_transform, positive_int
from .errors import ConvergenceError, InvalidInput
from .robot import Robot, require_robot

__all__ = ["IKResult", "solve"]

Array = NDArray[np.float64]

_MAX_HALVINGS = 12
# a step this small with the error still above tol means a (local) least-squares minimum
_STALL_STEP = 1e-14


@dataclass(frozen=True)
class IKResult:
    """Outcome of :func:`solve`.

    Attributes:
        q: the configuration found, shape (nq,).
        iterations: number of Gauss–Newton iterations made.
        residual: weighted error norm ‖W·log6(oMf⁻¹·target)‖ at ``q`` (m and rad mixed, as weighted).
        converged: whether ``residual ≤ tol``.
    """

    q: Array
    iterations: int
    residual: float
    converged: bool


def _target_se3(target: Any) -> pin.SE3:
    # an SE3 is checked too: pinocchio stores NaN or a non-orthonormal rotation without complaint
    T = check_rigid_transform(target, 1e-9, "target")
    return pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())


def _weights(weights: Any) -> Array:
    if weights is None:
        return np.ones(6)
    w = as_vector(weights, 6, "weights")
    if np.any(w < 0.0) or not np.any(w > 0.0):
        raise InvalidInput(f"weights must be ≥ 0 with at least one > 0 (order: vx vy vz wx wy wz), got {w.tolist()}")
    return w


def _error(robot: Robot, q: Array, frame_id: int, target: pin.SE3, w: Array) -> tuple[Array, pin.SE3]:
    pin.forwardKinematics(robot.model, robot.data, q)
    current_to_target = pin.updateFramePlacement(robot.model, robot.data, frame_id).actInv(target)
    return w * pin.log6(current_to_target).vector, current_to_target


def solve(
    robot: Robot,
    target: Any,
    q0: Any = None,
    *,
    frame: str | None = None,
    weights: Any = None,
    tol: float = 1e-10,
    max_iter: int = 200,
    damping: float = 1e-6,
    respect_limits: bool = True,
    raise_on_failure: bool = True,
) -> IKResult:
    """Find q with the frame's pose at ``target`` by damped least squares.

    Args:
        robot: any fixed-base :class:`Robot`.
        target: desired pose in the base frame, ``pinocchio.SE3`` or 4×4 transform [m].
        q0: initial configuration (nq,); the model's neutral configuration if ``None``.
        frame: frame name; the robot's tool frame if ``None``.
        weights: 6 non-negative weights on the LOCAL error (vx, vy, vz [1/m], wx, wy, wz [1/rad]);
            e.g. ``[1, 1, 1, 0, 0, 0]`` for position only. All ones if ``None``.
        tol: convergence threshold on the weighted error norm.
        max_iter: maximum number of iterations.
        damping: Levenberg–Marquardt damping λ (> 0) [dimensionless, as J is weighted].
        respect_limits: clamp q to the finite joint limits after each step.
        raise_on_failure: raise :class:`ConvergenceError` if not converged (else return the result).

    Returns:
        :class:`IKResult`.

    Raises:
        InvalidInput: bad target (NaN/inf, not orthonormal to 1e-9, det ≠ 1, last row ≠ [0, 0, 0, 1];
            a ``pinocchio.SE3`` too), q0, weights, frame name, tol, damping or max_iter.
        ConvergenceError: no convergence within ``max_iter`` (or a stall); the message gives the
            iterations and residual, and its ``result`` attribute holds the :class:`IKResult`.
    """
    model = require_robot(robot, "numerical_ik.solve").model
    frame_id = robot.tool_frame_id if frame is None else robot.frame_id(frame)
    goal = _target_se3(target)
    w = _weights(weights)
    tol, damping = as_finite_float(tol, "tol"), as_finite_float(damping, "damping")
    if tol <= 0.0 or damping <= 0.0:
        raise InvalidInput(f"tol and damping must be > 0, got tol={tol!r}, damping={damping!r}")
    max_iter = positive_int(max_iter, "max_iter")
    q = robot.neutral() if q0 is None else robot.check_q(q0, "q0").copy()
    lower, upper = robot.q_lower, robot.q_upper  # the hybrid robot: SPEC's limits, ±inf for φ4, φ5
    bounded_lower, bounded_upper = np.isfinite(lower), np.isfinite(upper)

    def clamp(x: Array) -> Array:
        if respect_limits:
            x = np.where(bounded_lower, np.maximum(x, lower), x)
            x = np.where(bounded_upper, np.minimum(x, upper), x)
        return x

    q = clamp(q)
    error, current_to_target = _error(robot, q, frame_id, goal, w)
    residual = float(np.linalg.norm(error))
    iterations = 0
    while residual > tol and iterations < max_iter:
        iterations += 1
        J_local = pin.computeFrameJacobian(model, robot.data, q, frame_id, pin.ReferenceFrame.LOCAL)
        J = -w[:, None] * (pin.Jlog6(current_to_target.inverse()) @ J_local)
        step = -np.linalg.solve(J.T @ J + damping * np.eye(model.nv), J.T @ error)
        alpha, accepted = 1.0, False
        for _ in range(_MAX_HALVINGS):
            trial = clamp(np.array(pin.integrate(model, q, alpha * step)))
            trial_error, trial_transform = _error(robot, trial, frame_id, goal, w)
            trial_residual = float(np.linalg.norm(trial_error))
            if trial_residual < residual:
                accepted = True
                break
            alpha *= 0.5
        if not accepted or float(np.linalg.norm(trial - q)) < _STALL_STEP:
            if accepted:
                q, error, current_to_target, residual = trial, trial_error, trial_transform, trial_residual
            break
        q, error, current_to_target, residual = trial, trial_error, trial_transform, trial_residual
    result = IKResult(q=q, iterations=iterations, residual=residual, converged=residual <= tol)
    if not result.converged and raise_on_failure:
        failure = ConvergenceError(
            f"numerical IK did not converge after {iterations} iterations (max_iter={max_iter}): "
            f"residual {residual:.3g} > tol {tol:.3g}; the target may be unreachable, outside the joint "
            f"limits, or q0 too far (pass raise_on_failure=False to get the best q found)"
        )
        failure.result = result  # type: ignore[attr-defined]  # the best q found, for callers that catch
        raise failure
    return result
