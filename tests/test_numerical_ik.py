"""Tests of hybrid5dof.numerical_ik against the closed-form IK/FK of the hybrid robot and on
a generic arm (UR5 of example-robot-data)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from hybrid5dof import numerical_ik
from hybrid5dof.errors import ConvergenceError, Hybrid5dofError, InvalidInput
from hybrid5dof.machines.hybrid5dof import kinematics
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

rng = np.random.default_rng(11)


def random_in_limit_q(n: int) -> np.ndarray:
    lo = np.where(np.isfinite(REFERENCE.lower), REFERENCE.lower, -math.pi)
    hi = np.where(np.isfinite(REFERENCE.upper), REFERENCE.upper, math.pi)
    # keep away from the φ1, φ3 bounds so that nearby seeds stay inside them
    margin = np.array([0.1, 0.1, 0.1, 0.0, 0.0])
    return rng.uniform(lo + margin, hi - margin, size=(n, 5))


def angle_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(np.angle(np.exp(1j * (a - b))))


def test_converges_to_the_closed_form_answer_from_nearby_seeds(robot) -> None:
    for q in random_in_limit_q(30):
        T = kinematics.forward(q)
        (closed_form,) = kinematics.inverse(T)
        result = numerical_ik.solve(robot, T, q + rng.normal(scale=0.1, size=5))
        assert result.converged and result.residual <= 1e-10
        assert result.iterations <= 20
        np.testing.assert_allclose(result.q[:3], closed_form[:3], atol=1e-9)
        assert np.all(angle_difference(result.q[3:], closed_form[3:]) < 1e-9)
        np.testing.assert_allclose(kinematics.forward(result.q), T, atol=1e-9)


def test_accepts_se3_target_and_default_seed(robot) -> None:
    q = np.array([0.6, -0.3, 0.5, 1.0, 2.0])
    result = numerical_ik.solve(robot, robot.fk(q))
    np.testing.assert_allclose(kinematics.forward(result.q), kinematics.forward(q), atol=1e-9)


def test_position_only_weights_reach_point_with_unreachable_orientation(robot) -> None:
    T = np.eye(4)
    T[:3, 3] = [0.1, -1.0, -1.6]
    result = numerical_ik.solve(robot, T, np.zeros(5), weights=[1, 1, 1, 0, 0, 0])
    assert result.converged
    np.testing.assert_allclose(kinematics.forward(result.q)[:3, 3], T[:3, 3], atol=1e-9)
    # hand formulas of the position (SPEC §4)
    assert result.q[1] == pytest.approx(-math.asin(0.1 / REFERENCE.L1), abs=1e-9)


def test_unreachable_orientation_raises_and_least_squares_matches_closed_form(robot) -> None:
    q = np.array([0.5, 0.2, 0.5, 0.4, -0.8])
    T = kinematics.forward(q)
    T[:3, :3] = T[:3, :3] @ pin.exp3(np.array([0.15, -0.1, 0.05]))
    with pytest.raises(ConvergenceError, match=r"did not converge after \d+ iterations.*residual [0-9.e-]+ > tol"):
        numerical_ik.solve(robot, T, q)
    result = numerical_ik.solve(robot, T, q, raise_on_failure=False, max_iter=500)
    assert not result.converged
    # the least-squares optimum: exact position, orientation at the nearest reachable one
    approximate = kinematics.inverse(T, approximate=True)
    assert result.residual == pytest.approx(approximate.residual_angle, abs=1e-6)
    np.testing.assert_allclose(kinematics.forward(result.q), approximate.reachable_T, atol=1e-5)


def test_joint_limits_are_respected_by_clamping(robot) -> None:
    q = np.array([0.5, 0.2, 1.5, 0.4, -0.8])  # φ3 = 1.5 m > 1.2 m
    T = kinematics.forward(q)
    result = numerical_ik.solve(robot, T, q - [0, 0, 0.5, 0, 0], raise_on_failure=False)
    assert not result.converged and result.q[2] <= REFERENCE.q_upper[2]
    free = numerical_ik.solve(robot, T, q - [0, 0, 0.5, 0, 0], respect_limits=False)
    assert free.q[2] == pytest.approx(1.5, abs=1e-9)


def test_max_iter_exhaustion_raises(robot) -> None:
    T = kinematics.forward([1.5, 0.8, 1.0, 3.0, 2.0])
    with pytest.raises(ConvergenceError, match=r"after 1 iterations \(max_iter=1\)") as caught:
        numerical_ik.solve(robot, T, np.zeros(5), max_iter=1)
    assert caught.value.result.iterations == 1 and not caught.value.result.converged


def test_bad_inputs(robot) -> None:
    T = kinematics.forward([0.5, 0.2, 0.5, 0.4, -0.8])
    with pytest.raises(InvalidInput, match=r"weights must be ≥ 0 with at least one > 0"):
        numerical_ik.solve(robot, T, weights=[0, 0, 0, 0, 0, 0])
    with pytest.raises(InvalidInput, match=r"weights must have shape \(6,\)"):
        numerical_ik.solve(robot, T, weights=[1, 1, 1])
    with pytest.raises(InvalidInput, match=r"unknown frame 'nope'"):
        numerical_ik.solve(robot, T, frame="nope")
    with pytest.raises(InvalidInput, match=r"q0 must have shape \(5,\)"):
        numerical_ik.solve(robot, T, q0=[0.0, 0.0])
    bad = T.copy()
    bad[:3, :3] *= 2.0
    with pytest.raises(InvalidInput, match=r"target's rotation block is not orthonormal: max \|RᵀR − I\| = 3 "):
        numerical_ik.solve(robot, bad)
    # a pinocchio.SE3 is not validated by pinocchio: NaN and a scaled rotation must be refused too
    with pytest.raises(InvalidInput, match=r"target must be finite; entry \(0, 3\) is nan"):
        numerical_ik.solve(robot, pin.SE3(np.eye(3), np.array([np.nan, 0.0, 0.0])))
    with pytest.raises(InvalidInput, match=r"target's rotation block is not orthonormal"):
        numerical_ik.solve(robot, pin.SE3(2.0 * np.eye(3), np.zeros(3)))
    with pytest.raises(InvalidInput, match=r"target's rotation block has det = -1"):
        numerical_ik.solve(robot, np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(InvalidInput, match=r"tol and damping must be > 0"):
        numerical_ik.solve(robot, T, tol=-1.0)
    for bad_count in (0, True, 2.0):
        with pytest.raises(InvalidInput, match=r"max_iter must be a positive integer, got"):
            numerical_ik.solve(robot, T, max_iter=bad_count)
    # a numpy integer is an integer
    assert numerical_ik.solve(robot, T, [0.45, 0.15, 0.45, 0.35, -0.75], max_iter=np.int64(50)).converged


def test_generic_arm_ur5() -> None:
    """No hybrid-specific code: a 6-DOF arm reaches full poses, also for another frame."""
    example_robots = pytest.importorskip("hybrid5dof.example_robots")
    try:
        ur5 = example_robots.load_example("ur5", with_geometry=False)
    except Hybrid5dofError as exc:  # example-robot-data not installed
        pytest.skip(str(exc))
    for _ in range(10):
        q = rng.uniform(-2.5, 2.5, ur5.nq)
        target = ur5.fk(q)
        result = numerical_ik.solve(ur5, target, q + rng.normal(scale=0.1, size=ur5.nq))
        assert result.converged
        assert pin.log6(ur5.fk(result.q).actInv(target)).vector == pytest.approx(np.zeros(6), abs=1e-9)
    frame = ur5.model.frames[ur5.tool_frame_id - 2].name
    q = rng.uniform(-2.0, 2.0, ur5.nq)
    target = ur5.frame_placement(frame, q)
    result = numerical_ik.solve(ur5, target, q + 0.05, frame=frame, weights=[1, 1, 1, 0, 0, 0])
    np.testing.assert_allclose(ur5.frame_placement(frame, result.q).translation, target.translation, atol=1e-9)
