"""Jacobians: Pinocchio = closed forms (SPEC §4) = finite differences of the FK; J̇ likewise;
frame identities; the report's printed Jee (typo, units); task-space acceleration solve."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import any_q, any_v, in_limit_q
from hypothesis import given
from report_jacobian import report_jee

from hybrid5dof import InvalidInput, UnreachablePose
from hybrid5dof.machines.hybrid5dof.kinematics import (
    forward,
    jacobian_base,
    jacobian_base_derivative,
    jacobian_tool,
    jacobian_tool_derivative,
    joint_accelerations_from_task,
)

H = 1e-6


def _skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _fd_jacobian_base(q):
    """Columns from central differences of the closed-form FK: [ṗ; ω] (base axes) per joint."""
    J = np.zeros((6, 5))
    for i in range(5):
        e = np.zeros(5)
        e[i] = H
        Tp, Tm = forward(q + e), forward(q - e)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * H)
        A = Tp[:3, :3] @ Tm[:3, :3].T  # ≈ exp([ω]× 2H)
        S = (A - A.T) / 2
        J[3:, i] = np.array([S[2, 1], S[0, 2], S[1, 0]]) / (2 * H)
    return J


def _blkdiag_t(R):
    Z = np.zeros((3, 3))
    return np.block([[R.T, Z], [Z, R.T]])


@given(any_q())
def test_base_jacobian_pinocchio_closed_form_and_fd_agree(robot, q):
    J_pin = robot.jacobian(q, "local_world_aligned")
    assert np.allclose(jacobian_base(q), J_pin, rtol=0, atol=1e-12)
    assert np.allclose(_fd_jacobian_base(q), J_pin, rtol=0, atol=1e-7)


@given(any_q())
def test_tool_jacobian_pinocchio_closed_form_and_fd_agree(robot, q):
    J_pin = robot.jacobian(q, "local")
    assert np.allclose(jacobian_tool(q), J_pin, rtol=0, atol=1e-12)
    assert np.allclose(_blkdiag_t(forward(q)[:3, :3]) @ _fd_jacobian_base(q), J_pin, rtol=0, atol=1e-7)


@given(any_q())
def test_frame_identities(robot, q):
    """True: local = diag(Rᵀ,Rᵀ)·local_world_aligned and local = Ad(oMf⁻¹)·world, with
    Ad(M⁻¹) = [[Rᵀ, −Rᵀ[p]×], [0, Rᵀ]]; world = [[I, [p]×], [0, I]]·local_world_aligned
    (Pinocchio's world twist is taken at the world origin: v_0 = v_p + p × ω)."""
    T = forward(q)
    R, p = T[:3, :3], T[:3, 3]
    J_lwa, J_local, J_world = (robot.jacobian(q, ref) for ref in ("local_world_aligned", "local", "world"))
    Ad_inv = np.block([[R.T, -R.T @ _skew(p)], [np.zeros((3, 3)), R.T]])
    shift = np.block([[np.eye(3), _skew(p)], [np.zeros((3, 3)), np.eye(3)]])
    assert np.allclose(J_local, _blkdiag_t(R) @ J_lwa, atol=1e-12)
    assert np.allclose(J_local, Ad_inv @ J_world, atol=1e-12)
    assert np.allclose(J_world, shift @ J_lwa, atol=1e-12)


def test_local_is_not_rotated_world(robot):
    """The tempting local = diag(Rᵀ,Rᵀ)·world is false: the tool point is not the world origin."""
    q = np.array([0.3, 0.4, 0.5, 0.2, 0.7])
    R = forward(q)[:3, :3]
    wrong = _blkdiag_t(R) @ robot.jacobian(q, "world")
    assert np.abs(wrong - robot.jacobian(q, "local")).max() > 0.1


def test_batched_shapes_match_single_evaluations():
    qs = np.random.default_rng(3).uniform(-2, 2, (7, 5))
    vs = np.random.default_rng(4).uniform(-2, 2, (7, 5))
    for fn in (jacobian_base, jacobian_tool):
        batch = fn(qs)
        assert batch.shape == (7, 6, 5) and fn(qs[0]).shape == (6, 5)
        assert np.array_equal(batch[5], fn(qs[5]))
    for fn in (jacobian_base_derivative, jacobian_tool_derivative):
        batch = fn(qs, vs)
        assert batch.shape == (7, 6, 5)
        assert np.allclose(batch[2], fn(qs[2], vs[2]), atol=1e-15)


@given(in_limit_q(), any_v())
def test_jacobian_derivatives_equal_finite_differences(robot, q, v):
    for ref in ("local_world_aligned", "local", "world"):
        fd = (robot.jacobian(q + H * v, ref) - robot.jacobian(q - H * v, ref)) / (2 * H)
        assert np.allclose(robot.jacobian_derivative(q, v, ref), fd, rtol=0, atol=1e-7), ref
    fd_base = (jacobian_base(q + H * v) - jacobian_base(q - H * v)) / (2 * H)
    fd_tool = (jacobian_tool(q + H * v) - jacobian_tool(q - H * v)) / (2 * H)
    assert np.allclose(jacobian_base_derivative(q, v), fd_base, rtol=0, atol=1e-7)
    assert np.allclose(jacobian_tool_derivative(q, v), fd_tool, rtol=0, atol=1e-7)


# -- the report's Jee ------------------------------------------------------------------
@given(any_q())
def test_report_jee_with_typo_fixed_equals_pinocchio_in_si(robot, q):
    assert np.allclose(report_jee(q, fix_typo=True), robot.jacobian(q, "local"), rtol=0, atol=1e-12)


def test_report_jee_as_printed_differs_only_in_entry_11(robot):
    q = np.array([0.3, 0.4, 0.9, 0.6, 0.1])  # cos φ3 ≠ cos φ5, sin φ2 sin φ4 ≠ 0
    diff = report_jee(q) - robot.jacobian(q, "local")
    expected = (np.cos(q[4]) - np.cos(q[2])) * np.sin(q[1]) * np.sin(q[3])
    assert abs(diff[0, 0] - expected) < 1e-12 and abs(expected) > 0.05
    diff[0, 0] = 0.0
    assert np.abs(diff).max() < 1e-12


def test_report_jee_mixes_units(robot):
    """In the report's mm, the φ2 column's linear rows must be 1000× the SI ones; 9/20 = 0.45 is not."""
    q = np.array([0.3, 0.4, 0.9, 0.6, 0.1])
    q_mm = q * np.array([1e3, 1, 1e3, 1, 1])
    column_mm = 1e3 * robot.jacobian(q, "local")[:3, 1]
    assert np.allclose(report_jee(q_mm, fix_typo=True, l1=450.0)[:3, 1], column_mm, rtol=1e-12)
    assert np.allclose(report_jee(q_mm, fix_typo=True)[:3, 1], column_mm * 1e-3, rtol=1e-12)


# -- task-space acceleration ------------------------------------------------------------
@given(in_limit_q(), any_v(), any_v())
def test_task_acceleration_round_trip(robot, q, v, qdd):
    """An achievable [p̈; ω̇] = J0 q̈ + J̇0 q̇ (closed forms) gives back q̈ (J0 has full column rank)."""
    task = jacobian_base(q) @ qdd + jacobian_base_derivative(q, v) @ v
    assert np.allclose(joint_accelerations_from_task(robot, q, v, task, tol=1e-9), qdd, atol=1e-8)


def test_linear_task_matches_fd_tool_point_acceleration(robot):
    q, v = np.array([0.5, 0.3, 0.6, 0.1, 0.2]), np.array([0.4, -0.8, 0.3, 1.0, -0.5])
    qdd = np.array([1.0, 2.0, -1.0, 0.0, 0.0])
    h = 1e-4
    p = [forward(q + v * t + 0.5 * qdd * t * t)[:3, 3] for t in (-h, 0.0, h)]
    p_ddot = (p[0] - 2 * p[1] + p[2]) / h**2
    solved = joint_accelerations_from_task(robot, q, v, p_ddot, rows="linear")
    achieved = jacobian_base(q)[:3] @ solved + jacobian_base_derivative(q, v)[:3] @ v
    assert np.allclose(achieved, p_ddot, atol=1e-5)


def test_unachievable_6d_acceleration_is_least_squares_or_rejected(robot):
    q, v = np.array([0.5, 0.3, 0.6, 0.1, 0.2]), np.zeros(5)
    J = robot.jacobian(q)
    left_null = np.linalg.svd(J)[0][:, -1]  # the one task direction a 5-DOF arm cannot produce
    qdd = joint_accelerations_from_task(robot, q, v, left_null)
    assert np.allclose(qdd, 0.0, atol=1e-12)  # least squares: its projection on range(J) is zero
    with pytest.raises(UnreachablePose, match=r"residual 1 exceeds tol = 0\.001.*rank 5 of 6"):
        joint_accelerations_from_task(robot, q, v, left_null, tol=1e-3)


# -- rejection paths ----------------------------------------------------------------------
def test_rejections(robot):
    with pytest.raises(InvalidInput, match=r"q must have shape \(5,\) or \(N, 5\), got shape \(4,\)"):
        jacobian_base(np.zeros(4))
    with pytest.raises(InvalidInput, match=r"q must be finite"):
        jacobian_tool([0, np.nan, 0, 0, 0])
    with pytest.raises(InvalidInput, match=r"q and qdot must have the same shape, got \(5,\) and \(2, 5\)"):
        jacobian_base_derivative(np.zeros(5), np.zeros((2, 5)))
    with pytest.raises(InvalidInput, match=r"qdot must be finite"):
        jacobian_tool_derivative(np.zeros(5), [0, 0, np.inf, 0, 0])
    with pytest.raises(InvalidInput, match=r"reference must be one of .*got 'base'"):
        robot.jacobian_derivative(np.zeros(5), np.zeros(5), "base")
    with pytest.raises(InvalidInput, match=r"v must have shape \(5,\)"):
        robot.jacobian_derivative(np.zeros(5), np.zeros(3))
    with pytest.raises(InvalidInput, match=r"rows must be one of \['angular', 'full', 'linear'\], got 'xyz'"):
        joint_accelerations_from_task(robot, np.zeros(5), np.zeros(5), np.zeros(6), rows="xyz")
    with pytest.raises(InvalidInput, match=r"task_acc must have shape \(3,\), got shape \(6,\)"):
        joint_accelerations_from_task(robot, np.zeros(5), np.zeros(5), np.zeros(6), rows="angular")
    with pytest.raises(InvalidInput, match=r"tol must be ≥ 0, got -1"):
        joint_accelerations_from_task(robot, np.zeros(5), np.zeros(5), np.zeros(6), tol=-1)
