"""The generic closed-loop core: a machine given as data (tree + closures + coordinates + actuators).

Checked against finite differences of closed-form loop closures, the hybrid machine's SPEC closed
forms (G, Ġq̇ of SPEC §4), and a machine built from nothing but its URDF and a closure list.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from hybrid5dof import ConvergenceError, InvalidInput, ModelError
from hybrid5dof.constrained import (
    ClosedLoopMachine,
    JacobianClosureMap,
    LoopClosure,
    build_constrained_tree,
    closure_kinematics,
)
from hybrid5dof.machines.five_bar import FiveBarParams, build_tree, load_five_bar
from hybrid5dof.machines.hybrid5dof import loop_kinematics as lk
from hybrid5dof.machines.hybrid5dof.loop_dynamics import LOOP_CLOSURES, build_loop_model
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

POINT_AT_P = LoopClosure("P", "p_1", "p_2", "point")


def _five_bar_tip_angles(q):
    """[θ1, β1, θ2, β2] written out here: circle intersection above B1B2 (issue 11 numbers)."""
    b1 = np.array([-0.1 + 0.25 * math.cos(q[0]), 0.25 * math.sin(q[0])])
    b2 = np.array([0.1 + 0.25 * math.cos(q[1]), 0.25 * math.sin(q[1])])
    d = b2 - b1
    h = math.sqrt(0.35**2 - d @ d / 4)
    p = (b1 + b2) / 2 + h * np.array([-d[1], d[0]]) / np.linalg.norm(d)
    psi = [math.atan2(*(p - b)[::-1]) for b in (b1, b2)]
    return np.array([q[0], psi[0] - q[0], q[1], psi[1] - q[1]])


@pytest.fixture(scope="module")
def generic_five_bar():
    """The five-bar from data only: its URDF tree, one point closure, θ1 and θ2 independent (Newton)."""
    model = build_tree()
    guess = _five_bar_tip_angles(np.radians([120.0, 60.0]))
    closure_map = JacobianClosureMap(model, (POINT_AT_P,), ("theta1", "theta2"), guess=guess)
    tree = build_constrained_tree(model, (POINT_AT_P,), closure_map.independent, kp=100.0, kd=20.0,
                                  accuracy=1e-12, mu=1e-8, max_iter=5, probe=guess)
    return ClosedLoopMachine(tree, closure_map, closure_map.independent, name="five bar from data")


def test_newton_closes_the_loop_on_the_hand_assembly_mode(generic_five_bar):
    for q in (np.radians([120.0, 60.0]), np.radians([105.0, 75.0]), np.radians([130.0, 40.0])):
        np.testing.assert_allclose(generic_five_bar.tree_configuration(q), _five_bar_tip_angles(q), atol=1e-11)


def test_velocity_map_and_bias_against_finite_differences_of_the_closed_form(generic_five_bar):
    q, v, h = np.radians([115.0, 70.0]), np.array([0.7, -0.4]), 1e-6
    G = generic_five_bar.velocity_map(q)
    G_fd = np.column_stack([(_five_bar_tip_angles(q + h * e) - _five_bar_tip_angles(q - h * e)) / (2 * h)
                            for e in np.eye(2)])
    np.testing.assert_allclose(G, G_fd, atol=1e-8)
    # Ġq̇ = d²/dt² q_tree along q(t) = q + t v (q̈ = 0): a central second difference
    second = (_five_bar_tip_angles(q + h * 100 * v) - 2 * _five_bar_tip_angles(q)
              + _five_bar_tip_angles(q - h * 100 * v)) / (h * 100) ** 2
    _, _, a_tree = generic_five_bar.tree_state(q, v, np.zeros(2))
    np.testing.assert_allclose(a_tree, second, atol=1e-5)


def test_a_machine_given_as_data_has_the_five_bar_dynamics(generic_five_bar):
    """The generic map (Newton + Jacobians) and the five-bar's closed-form map give the same τ and q̈."""
    bar = load_five_bar()
    q, v, a = np.radians([110.0, 65.0]), np.array([0.5, -1.0]), np.array([2.0, 1.0])
    np.testing.assert_allclose(generic_five_bar.inverse_dynamics(q, v, a), bar.inverse_dynamics(q, v, a), rtol=1e-10)
    tau = np.array([1.0, -3.0])
    np.testing.assert_allclose(generic_five_bar.forward_dynamics(q, v, tau), bar.forward_dynamics(q, v, tau),
                               rtol=1e-10)


def test_generic_map_on_the_hybrid_tree_reproduces_the_spec_closed_forms():
    """6D closures, φ1..φ5 independent: G and Ġq̇ from the world-frame closure Jacobian equal SPEC §4's."""
    tree = build_loop_model(REFERENCE, kp=0.0, kd=0.0, accuracy=1e-12, mu=1e-5, max_iter=5, refinements=None)
    q, v = np.array([0.6, 0.4, 0.5, 0.3, -0.2]), np.array([0.3, -0.7, 0.2, 1.0, 0.5])
    generic = JacobianClosureMap(tree.model, LOOP_CLOSURES, lk.JOINT_NAMES, guess=lk.tree_configuration(q * 0.9))
    np.testing.assert_allclose(generic.tree_configuration(q), lk.tree_configuration(q), atol=1e-11)
    np.testing.assert_allclose(generic.velocity_map(q), lk.serial_velocity_map(q, REFERENCE), atol=1e-10)
    np.testing.assert_allclose(generic.velocity_bias(q, v), lk.serial_velocity_bias(q, v, REFERENCE), atol=1e-10)


def test_closure_drift_is_the_classical_acceleration_difference():
    """J a + γ at a loop-consistent motion is 0 to rounding (five-bar, hand angles and FD velocities)."""
    model = build_tree()
    q, v, a, h = np.radians([118.0, 62.0]), np.array([0.3, 0.9]), np.array([-1.0, 0.5]), 1e-5
    q_tree = _five_bar_tip_angles(q)
    traj = [_five_bar_tip_angles(q + t * v + 0.5 * t * t * a) for t in (-h, 0.0, h)]
    v_tree, a_tree = (traj[2] - traj[0]) / (2 * h), (traj[2] - 2 * traj[1] + traj[0]) / h**2
    jac, drift = closure_kinematics(model, model.createData(), (POINT_AT_P,), q_tree, v_tree)
    np.testing.assert_allclose(jac @ v_tree, 0.0, atol=1e-9)
    np.testing.assert_allclose(jac @ a_tree + drift, 0.0, atol=1e-4)
    assert np.abs(drift).max() > 0.05  # not trivially zero (|γ| ~ |v|² × lengths)


def test_bad_machine_data_is_refused():
    model = build_tree()
    with pytest.raises(InvalidInput, match=r"closure 'P': kind must be one of \['6d', 'point'\], got 'hinge'"):
        LoopClosure("P", "p_1", "p_2", "hinge")
    with pytest.raises(ModelError, match=r"loop closure 'Q': frame 'p_9' is missing from the model"):
        build_constrained_tree(model, (LoopClosure("Q", "p_1", "p_9"),), (0, 2), kp=0, kd=0, accuracy=1e-12,
                               mu=1e-8, max_iter=5)
    with pytest.raises(ModelError, match=r"independent joints \['theta3'\] are not tree joints"):
        JacobianClosureMap(model, (POINT_AT_P,), ("theta1", "theta3"))
    closure_map = JacobianClosureMap(model, (POINT_AT_P,), ("theta1", "theta2"))
    tree = build_constrained_tree(model, (POINT_AT_P,), (0, 2), kp=0, kd=0, accuracy=1e-12, mu=1e-8, max_iter=5,
                                  probe=pin.neutral(model) + 0.3)
    with pytest.raises(ModelError, match=r"1 actuated joints for 2 independent coordinates"):
        ClosedLoopMachine(tree, closure_map, (0,), name="under-actuated")


def test_newton_reports_a_loop_that_cannot_close():
    """Distal links 0.3 m: at θ = (180°, 0°) the bases of the two triangles are 0.7 m apart > 0.6 m."""
    model = build_tree(FiveBarParams(distal_length=0.3))
    closure_map = JacobianClosureMap(model, (POINT_AT_P,), ("theta1", "theta2"))
    with pytest.raises(ConvergenceError, match=r"did not close at q=\[3\.14159.*residual .* after 50 Newton steps"):
        closure_map.tree_configuration(np.array([math.pi, 0.0]))
