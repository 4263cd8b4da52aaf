"""Loop kinematics: closure of the marker frames, velocity maps vs finite differences, rejections."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import any_v, in_limit_q
from hypothesis import given, settings

from hybrid5dof import InvalidInput, JointLimitViolation
from hybrid5dof.machines.hybrid5dof.closed_loop import load_closed_loop
from hybrid5dof.machines.hybrid5dof.loop_kinematics import TREE_JOINTS, tree_configuration
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

ACTUATED = [TREE_JOINTS.index(n) for n in ("X1", "X2", "phi3", "phi4", "phi5")]


@pytest.fixture(scope="module")
def loop():
    return load_closed_loop()


def _serial_from_actuators(u: np.ndarray) -> np.ndarray:
    """Hand inverse of the screw map (SPEC §4): φ1 = (X1+X2)/2, tan φ2 = (X2−X1)/L3."""
    return np.array([(u[0] + u[1]) / 2, math.atan((u[1] - u[0]) / REFERENCE.L3), *u[2:]])


def _tree(q: np.ndarray) -> np.ndarray:
    """Tree configuration without limit checks (finite differences step past the limits)."""
    return tree_configuration(q, check_limits=False)


@given(q=in_limit_q())
@settings(max_examples=40)
def test_tree_configuration_closes_both_loops(loop, q):
    residual = loop.closure_residual(tree_configuration(q))
    assert np.all(residual.position < 1e-12) and np.all(residual.angle < 1e-12)


def test_closure_residual_detects_an_open_loop(loop):
    q_tree = tree_configuration([0.4, 0.3, 0.5, 0.0, 0.0])
    q_tree[TREE_JOINTS.index("s1")] += 1e-3  # slide leg 1 by 1 mm
    q_tree[TREE_JOINTS.index("beta2")] += 2e-3  # turn block 2 by 2 mrad
    residual = loop.closure_residual(q_tree)
    assert residual.position[0] == pytest.approx(1e-3, rel=1e-9)
    assert residual.angle[0] < 1e-12
    assert residual.angle[1] == pytest.approx(2e-3, rel=1e-9)
    # turning block 2 about its pivot swings the slider end by s2 · 2 mrad
    s2 = REFERENCE.L3 / (2 * math.cos(0.3))
    assert residual.position[1] == pytest.approx(2 * s2 * math.sin(1e-3), rel=1e-6)


def test_tree_configuration_hand_values_and_batch():
    q = np.array([[0.4, 0.3, 0.5, 1.0, -2.0], [0.0, -0.2, 0.1, 0.0, 3.0]])
    batch = tree_configuration(q)
    assert batch.shape == (2, 11)
    for row, qi in zip(batch, q, strict=True):
        np.testing.assert_array_equal(row, tree_configuration(qi))
        half, t = REFERENCE.L3 / 2, math.tan(qi[1])
        expected = [qi[0] - half * t, -qi[1], half / math.cos(qi[1]), qi[0] + half * t, -qi[1],
                    half / math.cos(qi[1]), *qi]
        np.testing.assert_allclose(row, expected, atol=1e-15)


@given(q=in_limit_q(), v=any_v())
@settings(max_examples=25)
def test_constraint_jacobian_annihilates_the_velocity_map(loop, q, v):
    """Jc S = 0: every actuator motion keeps both loops closed (Pinocchio's Jacobian, not ours)."""
    Jc = loop.constraint_jacobian(tree_configuration(q))
    S = loop.velocity_map(q)
    assert np.abs(Jc @ S).max() < 1e-12
    assert np.linalg.matrix_rank(Jc, tol=1e-9) == 6  # 12 equations, 6 independent (planar loop)


@given(q=in_limit_q(), u_dot=any_v(1.0))
@settings(max_examples=25)
def test_velocity_map_equals_finite_differences(loop, q, u_dot):
    q[1] = np.clip(q[1], -0.9, 0.9)
    q[0] = np.clip(q[0], -0.1, 1.7)
    u0 = tree_configuration(q)[ACTUATED]
    h = 1e-6
    fd = (_tree(_serial_from_actuators(u0 + h * u_dot)) - _tree(_serial_from_actuators(u0 - h * u_dot))) / (2 * h)
    np.testing.assert_allclose(loop.velocity_map(q) @ u_dot, fd, atol=1e-8)
    state = loop.from_actuators(*u0, u_dot=u_dot, check_limits=False)
    np.testing.assert_allclose(state.v_tree, fd, atol=1e-8)


@given(q=in_limit_q(), u_dot=any_v(1.0), u_ddot=any_v(1.0))
@settings(max_examples=25)
def test_actuator_acceleration_equals_second_differences(loop, q, u_dot, u_ddot):
    q[1] = np.clip(q[1], -0.9, 0.9)
    q[0] = np.clip(q[0], -0.1, 1.7)
    u0 = tree_configuration(q)[ACTUATED]
    h = 1e-4

    def path(t: float) -> np.ndarray:
        return _tree(_serial_from_actuators(u0 + t * u_dot + 0.5 * t * t * u_ddot))

    fd = (path(h) - 2 * path(0.0) + path(-h)) / (h * h)
    state = loop.from_actuators(*u0, u_dot=u_dot, u_ddot=u_ddot, check_limits=False)
    np.testing.assert_allclose(state.a_tree, fd, atol=2e-5)
    np.testing.assert_allclose(state.q_tree, path(0.0), atol=1e-14)
    assert state.joint("beta1") == pytest.approx((state.q_tree[1], state.v_tree[1], state.a_tree[1]))


@given(q=in_limit_q(), v=any_v(1.0), a=any_v(1.0))
@settings(max_examples=25)
def test_tree_state_equals_differences_of_a_serial_path(loop, q, v, a):
    q[1] = np.clip(q[1], -0.9, 0.9)
    q[0] = np.clip(q[0], -0.1, 1.7)
    h = 1e-4

    def path(t: float) -> np.ndarray:
        return _tree(q + t * v + 0.5 * t * t * a)

    q_tree, v_tree, a_tree = loop.tree_state(q, v, a)
    np.testing.assert_allclose(q_tree, path(0.0), atol=1e-15)
    np.testing.assert_allclose(v_tree, (path(h) - path(-h)) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(a_tree, (path(h) - 2 * path(0.0) + path(-h)) / (h * h), atol=2e-5)


@given(q=in_limit_q(), v=any_v(1.0))
@settings(max_examples=25)
def test_serial_velocity_map_and_its_rate_equal_finite_differences(q, v):
    """G q̇ = d(q_tree)/dt and Ġ = dG/dt along q + t q̇ (central differences), Ġ q̇ = the bias."""
    from hybrid5dof.machines.hybrid5dof.loop_kinematics import (
        serial_efforts,
        serial_tree_motion,
        serial_velocity_bias,
        serial_velocity_map,
        serial_velocity_map_rate,
    )

    q[1] = np.clip(q[1], -0.9, 0.9)
    h = 1e-6
    G = serial_velocity_map(q, REFERENCE)
    np.testing.assert_allclose(G @ v, (_tree(q + h * v) - _tree(q - h * v)) / (2 * h), atol=1e-8)
    G_dot = serial_velocity_map_rate(q, v, REFERENCE)
    fd = (serial_velocity_map(q + h * v, REFERENCE) - serial_velocity_map(q - h * v, REFERENCE)) / (2 * h)
    np.testing.assert_allclose(G_dot, fd, atol=1e-7)
    np.testing.assert_allclose(G_dot @ v, serial_velocity_bias(q, v, REFERENCE), atol=1e-12)
    # the scalar hot-path forms agree with the matrices
    a = v[::-1].copy()
    q_tree, v_tree, a_tree = serial_tree_motion(q, v, a, REFERENCE)
    np.testing.assert_allclose(q_tree, _tree(q), atol=1e-15)
    np.testing.assert_allclose(v_tree, G @ v, atol=1e-13)
    np.testing.assert_allclose(a_tree, G @ a + G_dot @ v, atol=1e-12)
    tau_tree = np.arange(1.0, 12.0) * (1 + v[0])
    np.testing.assert_allclose(serial_efforts(q, tau_tree, REFERENCE), G.T @ tau_tree, atol=1e-12)


def test_actuator_rates_and_to_serial(loop):
    q, v = np.array([0.4, 0.3, 0.5, 1.0, -2.0]), np.array([0.2, -0.5, 0.1, 1.0, 2.0])
    c2 = math.cos(q[1]) ** 2
    x_dot = np.array([[1, -REFERENCE.L3 / (2 * c2)], [1, REFERENCE.L3 / (2 * c2)]]) @ v[:2]
    np.testing.assert_allclose(loop.actuator_rates(q, v), [*x_dot, *v[2:]], atol=1e-14)
    q_tree, v_tree, _ = loop.tree_state(q, v, np.zeros(5))
    q_back, v_back = loop.to_serial(q_tree, v_tree)
    np.testing.assert_allclose(q_back, q, atol=1e-15)
    np.testing.assert_allclose(v_back, v, atol=1e-15)


# -- rejections -------------------------------------------------------------------------
def test_rejects_out_of_limit_configurations(loop):
    with pytest.raises(JointLimitViolation, match=r"phi2 = 1\.0 rad .*outside its range \[-0\.925025, 0\.925025\]"):
        tree_configuration([0.4, 1.0, 0.5, 0, 0])
    with pytest.raises(JointLimitViolation, match=r"phi1 = 2\.5 m \(sample 1\)"):
        tree_configuration([[0.4, 0.0, 0.5, 0, 0], [2.5, 0.0, 0.5, 0, 0]])
    with pytest.raises(JointLimitViolation, match=r"phi3 = -0\.1 m"):
        loop.tree_state([0.4, 0.0, -0.1, 0, 0], np.zeros(5), np.zeros(5))
    assert tree_configuration([0.4, 1.0, 0.5, 0, 0], check_limits=False)[1] == -1.0
    stroke = r"X2 = 2\.5 m \(sample 0\) is outside the screw stroke \[-0\.48, 2\.08\]"
    with pytest.raises(JointLimitViolation, match=stroke):
        loop.from_actuators(1.7, 2.5, 0.5, 0.0, 0.0)
    with pytest.raises(JointLimitViolation, match=r"phi2 = .* outside its range"):
        loop.from_actuators(0.0, 1.0, 0.5, 0.0, 0.0)  # both in stroke, but tan φ2 = 2.38
    assert loop.from_actuators(0.0, 1.0, 0.5, 0.0, 0.0, check_limits=False).q[1] == pytest.approx(
        math.atan(1.0 / REFERENCE.L3))
    with pytest.raises(JointLimitViolation, match="phi1"):
        loop.velocity_map([3.0, 0, 0.5, 0, 0])


def test_rejects_bad_shapes_and_non_finite(loop):
    with pytest.raises(InvalidInput, match=r"q_serial must have shape \(5,\) or \(N, 5\), got shape \(4,\)"):
        tree_configuration([0, 0, 0, 0])
    with pytest.raises(InvalidInput, match=r"q_serial must be finite; entry \(2,\) is nan"):
        tree_configuration([0, 0, np.nan, 0, 0])
    with pytest.raises(InvalidInput, match=r"v must have shape \(5,\)"):
        loop.tree_state(np.zeros(5), np.zeros(6), np.zeros(5))
    with pytest.raises(InvalidInput, match=r"X1 must be finite"):
        loop.from_actuators(np.inf, 0.0, 0.5, 0.0, 0.0)
    with pytest.raises(InvalidInput, match=r"u_dot must have shape \(5,\)"):
        loop.from_actuators(0.0, 0.0, 0.5, 0.0, 0.0, u_dot=[1, 2])
    with pytest.raises(InvalidInput, match=r"q_tree must have shape \(11,\)"):
        loop.closure_residual(np.zeros(5))
    with pytest.raises(InvalidInput, match=r"unknown tree joint 'beta3'; valid joints: \['X1'"):
        loop.from_actuators(0.0, 0.0, 0.5, 0.0, 0.0).joint("beta3")


@given(q=in_limit_q())
@settings(max_examples=20)
def test_screw_positions_agree_with_the_parallel_module(q):
    """Two independent implementations of SPEC §4 (hybrid5dof.parallel, written separately)."""
    from hybrid5dof.machines.hybrid5dof import parallel

    x1, x2 = parallel.to_actuators(q[0], q[1])
    q_tree = tree_configuration(q)
    assert q_tree[TREE_JOINTS.index("X1")] == pytest.approx(float(x1), abs=1e-14)
    assert q_tree[TREE_JOINTS.index("X2")] == pytest.approx(float(x2), abs=1e-14)
