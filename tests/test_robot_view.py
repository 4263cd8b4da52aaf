"""A closed-loop machine as a robot (constrained/robot_view): the five-bar through simulate, checked by hand.

The five-bar's hand derivation (tests/test_five_bar.py: Lagrange on closed-form kinematics written
from the issue's numbers) judges what simulate integrates; the tree-level constrained dynamics
(closed_loop=True) is a second route; the Coriolis matrix is held to Ṁ − 2C skew and C q̇ = h − g.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings

import hybrid5dof
from hybrid5dof import control, dynamics, manipulability, numerical_ik, resolved_rate, simulate, trajectory
from hybrid5dof.constrained import ClosedLoopMachine
from hybrid5dof.constrained.robot_view import MachineRobot
from hybrid5dof.control import Controller
from hybrid5dof.errors import InfeasibleTrajectory, ModelError, SimulationDiverged
from hybrid5dof.viz import RobotScene, export_html
from tests.test_five_bar import _JP, HAND_ENERGY, HAND_P, hand_tau, near_reference, small

START, GOAL = np.radians([120.0, 60.0]), np.radians([100.0, 85.0])


@pytest.fixture(scope="module")
def bar():
    return hybrid5dof.load_closed_loop("five_bar")


@pytest.fixture(scope="module")
def view(bar):
    return bar.as_robot()


@pytest.fixture(scope="module")
def tracked(view):
    move = trajectory.quintic(START, GOAL, 0.6)
    return move, simulate(view, move, control.ComputedTorque(view), 1e-3)


def test_the_view_has_the_independent_joints_and_their_limits(bar, view):
    assert bar.as_robot() is view and view.nq == view.nv == 2
    assert view.joint_names == ["theta1", "theta2"] and view.model.nq == 2
    np.testing.assert_array_equal(view.q_lower, [-2 * math.pi] * 2)  # the URDF's ±2π
    np.testing.assert_array_equal(view.q_upper, [2 * math.pi] * 2)


def test_simulate_integrates_the_hand_dynamics_and_tracks(tracked):
    _, history = tracked
    assert np.abs(history.error).max() < 1e-9  # computed torque on the exact model
    for k in range(0, history.t.size, 60):  # every recorded q̈ solves the hand equations under the recorded τ
        np.testing.assert_allclose(hand_tau(history.q[k], history.qd[k], history.qdd[k]), history.tau[k],
                                   rtol=1e-8, atol=1e-9)
    # the History's tool point is P of the hand kinematics ((x, z) in the vertical plane, y = 0)
    tip = np.array([HAND_P(*q).ravel() for q in history.q[::50]])
    np.testing.assert_allclose(history.tool_pose[::50, :3, 3][:, [0, 2]], tip, atol=1e-12)
    np.testing.assert_allclose(history.tool_pose[::50, 1, 3], 0.0, atol=1e-12)


def test_the_tree_route_agrees_with_the_reduced_one(view, tracked):
    move, reduced = tracked
    tree = simulate(view, move, control.ComputedTorque(view), 1e-3, closed_loop=True)
    assert np.abs(tree.q - reduced.q).max() < 1e-9  # Pinocchio's constraintDynamics vs Gᵀ M G
    assert tree.metadata["closed_loop"] is True


class _Free(Controller):
    """No effort at all: the motion of the unactuated linkage."""

    nv = 2

    def compute(self, t, q, v, reference, x):
        return np.zeros(2), x


def test_an_unactuated_motion_through_simulate_conserves_the_hand_energy(view):
    hold = trajectory.quintic(START, START, 0.25)  # the reference only sets the start; the linkage falls freely
    history = simulate(view, hold, _Free(), 1e-3)
    energy = np.array([HAND_ENERGY(*q, *v) for q, v in zip(history.q, history.qd, strict=True)])
    assert np.ptp(history.q[:, 0]) > 0.1  # it falls: the check is not vacuous
    assert np.ptp(energy) < 1e-8 * np.abs(energy).max()


@settings(max_examples=25)
@given(near_reference(), small())
def test_coriolis_matrix_identities(view, q, v):
    C = view.coriolis_matrix(q, v)
    h, g = view.nonlinear_effects(q, v), view.gravity(q)
    np.testing.assert_allclose(C @ v, h - g, atol=1e-10 * (1.0 + np.abs(h).max()))
    eps = 1e-6
    M_dot = (view.mass_matrix(q + eps * v) - view.mass_matrix(q - eps * v)) / (2 * eps)
    skew = M_dot - 2 * C
    np.testing.assert_allclose(skew + skew.T, 0.0, atol=1e-7)


@settings(max_examples=25)
@given(near_reference())
def test_the_tool_jacobian_is_the_hand_derivative_of_p(view, q):
    J = view.jacobian(q)
    np.testing.assert_allclose(J[[0, 2]], np.asarray(_JP(*q), dtype=float), atol=1e-12)  # ∂(x, z)/∂θ by sympy
    np.testing.assert_allclose(J[1], 0.0, atol=1e-14)  # planar: nothing along y
    assert np.isfinite(manipulability.manipulability(view, q, part="linear"))
    rates = resolved_rate.resolved_rates(view, q, np.array([0.01, 0.0, 0.02, 0.0, 0.0, 0.0]),
                                         weights=[1, 1, 1, 1e-6, 1e-6, 1e-6])
    np.testing.assert_allclose(np.asarray(_JP(*q), dtype=float) @ rates.qdot, [0.01, 0.02], atol=1e-9)


def test_pd_gravity_holds_and_sliding_mode_tracks_on_the_view(view):
    hold = trajectory.quintic(START, START, 0.3)
    still = simulate(view, hold, control.PDGravity(view, kp=100.0, kd=20.0), 1e-3)
    assert np.abs(still.error).max() < 1e-12  # gravity compensated exactly, nothing moves
    move = trajectory.quintic(START, GOAL, 0.6)
    sliding = simulate(view, move, control.SlidingMode(view), 1e-3)
    assert np.abs(sliding.error).max() < 1e-6


def test_the_animation_draws_the_closed_tree(view, tracked, tmp_path):
    """The History's own page (no viewer robot by hand): the drawn tree's tip sits at the hand model's P."""
    _, history = tracked
    page = export_html(history, tmp_path / "five_bar.html", title="five-bar run")
    assert "five-bar run" in page.read_text()
    scene = RobotScene(view)
    for q in history.q[::150]:
        placements = scene.placements(q)
        tip = HAND_P(*q).ravel()
        np.testing.assert_allclose(placements["tool_frame"][[0, 2], 3], tip, atol=1e-12)
        np.testing.assert_allclose(placements["robot/visuals/p_1_0"][[0, 2], 3], tip, atol=1e-12)  # the drawn tip
        for leg, x in ((1, -0.1), (2, 0.1)):  # each distal rod drawn at its midpoint, between B_i and P
            b = np.array([x + 0.25 * math.cos(q[leg - 1]), 0.25 * math.sin(q[leg - 1])])
            np.testing.assert_allclose(placements[f"robot/visuals/distal_{leg}_0"][[0, 2], 3], (b + tip) / 2,
                                       atol=1e-12)


def test_a_reference_through_the_singularity_is_refused_up_front(view):
    # past θ = (180°, 0°) |B1B2| exceeds 2 l_d = 0.7 m: the distal links align, then no configuration closes
    move = trajectory.quintic(START, np.radians([190.0, -10.0]), 0.5)
    with pytest.raises(InfeasibleTrajectory, match=r"theta1/theta2\) \|angle\| reaches .* < singular at 0\.0573°"):
        simulate(view, move, control.ComputedTorque(view), 1e-3)


@pytest.mark.parametrize("closed_loop", [False, True])
def test_a_motion_that_falls_into_the_singularity_ends_with_its_partial_history(view, closed_loop):
    """Unactuated, thrown at θ̇2 = 6 rad/s: the linkage reaches the singularity at ≈ 0.53 s (the reference holds)."""
    hold = trajectory.quintic(START, START, 0.8)
    with pytest.raises(SimulationDiverged) as caught:
        simulate(view, hold, _Free(), 1e-3, v0=[0.0, 6.0], closed_loop=closed_loop)
    message, partial = str(caught.value), caught.value.history
    assert "valid region" in message or "assembly mode" in message
    assert partial is not None and 0.4 < partial.t[-1] < 0.6 and np.all(np.isfinite(partial.q))
    tip = np.array([HAND_P(*q).ravel() for q in partial.q[::25]])  # the History's tool is the hand model's P
    np.testing.assert_allclose(partial.tool_pose[::25, :3, 3][:, [0, 2]], tip, atol=1e-7)


def test_no_partial_history_is_promised_when_none_exists(view):
    hold = trajectory.quintic(START, START, 0.2)
    with pytest.raises(SimulationDiverged, match="no partial History could be kept") as caught:
        simulate(view, hold, _Free(), 1e-3, q0=np.radians([180.0, 0.0]), allow_limit_violations=True)
    assert caught.value.history is None


def test_what_the_view_cannot_be_is_refused_clearly(view):
    move = trajectory.quintic(START, GOAL, 0.6)
    with pytest.raises(hybrid5dof.InvalidInput, match="no compiled backend"):
        simulate(view, move, control.ComputedTorque(view), 1e-3, backend="compiled")
    with pytest.raises(hybrid5dof.InvalidInput, match="adds motor rotors to a hybrid5dof.Robot's model"):
        simulate(view, move, control.IndependentJointPID(view), 1e-4)
    with pytest.raises(hybrid5dof.InvalidParameters, match="must be finite"):  # the joints-only model has no dynamics
        hybrid5dof.Robot(view.model, "p_1")
    assert np.all(np.isnan(pin.rnea(view.model, view.model.createData(), START, np.zeros(2), np.zeros(2))))
    for call in (lambda: numerical_ik.solve(view, np.eye(4)), lambda: dynamics.check_mass_matrix(view),
                 lambda: dynamics.inverse_dynamics_batch(view, START, np.zeros(2), np.zeros(2))):
        with pytest.raises(hybrid5dof.InvalidInput, match="needs a hybrid5dof.Robot .*MachineRobot 'five_bar'"):
            call()
    auto = simulate(view, move, control.ComputedTorque(view), 1e-3, backend="auto")
    assert "no compiled backend" in auto.metadata["backend"]


def test_no_view_without_a_tool_frame_or_tree_joints(bar):
    plain = ClosedLoopMachine(bar.tree, bar.closure_map, bar.actuated, name="no tool")
    with pytest.raises(ModelError, match="no tool_frame"):
        plain.as_robot()
    with pytest.raises(ModelError, match="unknown tool frame 'nowhere'"):
        MachineRobot(bar, "nowhere")
    passive = ClosedLoopMachine(bar.tree, bar.closure_map, (1, 3), name="motors on the passive joints",
                                tool_frame="p_1")
    with pytest.raises(ModelError, match=r"actuators at the independent coordinates .*\[0, 2\].*actuated \[1, 3\]"):
        passive.as_robot()


def test_the_five_bar_example_runs_both_routes(tmp_path, capsys):
    path = Path(__file__).parents[1] / "examples" / "five_bar.py"
    spec = importlib.util.spec_from_file_location("five_bar_example", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    page = example.main(str(tmp_path / "bar.html"))
    out = capsys.readouterr().out
    assert page.stat().st_size > 0 and "reduced vs tree-level integration" in out
    assert float(out.split("max |Δθ| = ")[1].split(" rad")[0]) < 1e-9
