"""Machine hooks: what the hybrid machine adds to the generic layers, checked against SPEC §4 by hand.

And the second bug of issue 11: a closed-loop plant given as ``plant=`` integrates the closed loop
(it used to integrate the plain serial chain while the History said "closed loop").
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.errors import InvalidInput
from hybrid5dof.machine import NO_HOOKS, MachineHooks, hooks_of
from hybrid5dof.machines.hybrid5dof.hooks import HybridHooks
from hybrid5dof.machines.hybrid5dof.parallel import SINGULAR_PHI2
from hybrid5dof.simulation import simulate
from tests.conftest import in_limit_q
from tests.helpers import one_joint_robot

REF = hybrid5dof.REFERENCE


def test_load_attaches_the_hybrid_hooks_and_a_plain_robot_has_none(robot):
    assert isinstance(robot.machine, HybridHooks) and hooks_of(robot).name == "hybrid5dof"
    plain = one_joint_robot(0.0)
    assert plain.machine is None and hooks_of(plain) is NO_HOOKS
    q = np.zeros((3, 1))
    assert NO_HOOKS.history_channels(q, q, q) == {} and NO_HOOKS.tool_poses(q) is None
    assert NO_HOOKS.display() is None and NO_HOOKS.closed_loop_model() is None
    assert NO_HOOKS.limit_violations(q, np.arange(3.0), ["j"]) == [] and NO_HOOKS.leaves_valid_region(q[0]) is None


@given(q=in_limit_q())
def test_tool_poses_and_points_are_pinocchio_s(robot, q):
    hooks = robot.machine
    pose = robot.fk(q).homogeneous
    np.testing.assert_allclose(hooks.tool_poses(q[None])[0], pose, atol=1e-12)
    np.testing.assert_allclose(hooks.tool_points(q[None])[0], pose[:3, 3], atol=1e-12)
    moved = q.copy()
    moved[3:] += 0.7  # φ4, φ5 turn the tool about the tool point: tool_point_joints = 3
    np.testing.assert_allclose(hooks.tool_points(moved[None])[0], pose[:3, 3], atol=1e-12)
    assert hooks.tool_point_joints == 3


@given(q=in_limit_q(), tau=st.lists(st.floats(-1e3, 1e3), min_size=5, max_size=5))
def test_history_channels_are_the_nut_positions_and_virtual_work_forces(robot, q, tau):
    tau = np.array(tau)
    channels = robot.machine.history_channels(q[None], np.zeros((1, 5)), tau[None])
    x, f = channels["X"], channels["F"]
    assert (x.labels, x.unit, x.kind) == (("X1", "X2"), "m", "position")
    assert (f.labels, f.unit, f.kind, f.summary_key) == (("F1", "F2"), "N", "effort", "peak_screw_force_N")
    half = REF.L3 / 2 * math.tan(q[1])  # SPEC §4: X1,2 = φ1 ∓ (L3/2) tan φ2
    np.testing.assert_allclose(x.values[0], [q[0] - half, q[0] + half], atol=1e-12)
    # virtual work by hand: τ1 = F1 + F2, τ2 = (L3 / (2 cos²φ2)) (F2 − F1)
    F1, F2 = f.values[0]
    assert pytest.approx(tau[0], abs=1e-9) == F1 + F2
    assert REF.L3 / (2 * math.cos(q[1]) ** 2) * (F2 - F1) == pytest.approx(tau[1], abs=1e-9)


def test_one_singularity_threshold_for_every_caller(robot):
    hooks = robot.machine
    below, at = np.array([0.5, SINGULAR_PHI2 * (1 - 1e-9), 0.5, 0, 0]), np.array([0.5, -SINGULAR_PHI2, 0.5, 0, 0])
    assert hooks.leaves_valid_region(below) is None
    assert "89.9°" in hooks.leaves_valid_region(at)
    with pytest.raises(InvalidInput, match="89.9°"):
        hooks.display().configuration(at)
    # the task-space IK shares it: a tool point that needs |φ2| ≥ 89.9° is refused as singular
    from hybrid5dof.errors import SingularConfiguration

    px = REF.L1 * math.sin(0.5 * (SINGULAR_PHI2 + math.pi / 2))  # between 89.9° and 90°
    with pytest.raises(SingularConfiguration, match="89.9°"):
        trajectory.line([px, -1.0, -1.5], [px, -1.2, -1.5], 1.0)


def test_limit_violations_name_the_screw_stroke_and_the_singularity(robot):
    times = np.array([0.0, 0.1, 0.2])
    q = np.zeros((3, 5))
    q[1, 0] = 2.5  # X1 = X2 = 2.5 m > the 2.08 m stroke end
    q[2, 1] = math.radians(89.95)
    found = robot.machine.limit_violations(q, times, robot.joint_names)
    kinds = {(v.kind, v.joint): v for v in found}
    assert kinds[("stroke", "X1")].value == pytest.approx(2.5) and kinds[("stroke", "X1")].first_time == 0.1
    assert kinds[("stroke", "X2")].limit == REF.screw_stroke[1]
    assert kinds[("singularity", "phi2")].first_time == 0.2


def test_simulate_checks_the_simulated_window_only(robot):
    """The Lissajous first leaves the φ2 limit at asin(0.8985…)/5 ≈ 0.223 s: a 0.2 s run never reaches it."""
    early = simulate(robot, trajectory.lissajous(), control.ComputedTorque(robot), 1e-3, duration=0.2)
    assert early.metadata["limit_violations"] == []
    with pytest.raises(hybrid5dof.InfeasibleTrajectory, match=r"within the simulated 0.3 s:\n  joint 2 \(phi2\)"):
        simulate(robot, trajectory.lissajous(), control.ComputedTorque(robot), 1e-3, duration=0.3)


def test_window_violations_add_the_machine_s_own_limits(robot):
    from hybrid5dof.run_history import window_violations

    times = np.array([0.0, 0.1])
    q = np.array([[0.5, 0.0, 0.5, 0, 0], [2.5, 0.0, 0.5, 0, 0]])  # φ1 past 1.8 m, the nuts past the 2.08 m stroke
    found = [(v.kind, v.joint) for v in window_violations(robot, q, times)]
    assert found == [("position", "phi1"), ("stroke", "X1"), ("stroke", "X2")]
    assert [(v.kind, v.joint) for v in window_violations(one_joint_robot(0.0), q[:, :1], times)] == []


# -- the closed-loop plant given as plant= (bug 2 of issue 11) ---------------------------------
@pytest.fixture(scope="module")
def runs():
    robot = hybrid5dof.load()
    loop = hybrid5dof.load_closed_loop()
    saddle = trajectory.saddle()
    run = dict(dt=2e-3, duration=0.4)
    return {
        "serial": simulate(robot, saddle, control.ComputedTorque(robot), **run),
        "closed": simulate(robot, saddle, control.ComputedTorque(robot), closed_loop=True, **run),
        "given": simulate(robot, saddle, control.ComputedTorque(robot), plant=loop.serial_model(), **run),
    }


def test_a_closed_loop_plant_given_as_plant_integrates_the_closed_loop(runs):
    serial, closed, given = runs["serial"], runs["closed"], runs["given"]
    gap = np.max(np.abs(serial.q - closed.q))
    assert gap > 1e-4  # the nuts and blocks make the closed loop a different plant
    assert np.max(np.abs(given.q - closed.q)) < 1e-3 * gap  # the same physics, two coordinate sets
    assert given.metadata["plant_dynamics"] == "SerialLoopDynamics.forward_dynamics"
    assert closed.metadata["plant_dynamics"].startswith("closed-loop tree")
    assert serial.metadata["plant_dynamics"] == "Pinocchio ABA of the plant's model"
    assert given.metadata["closed_loop"] is False  # it integrated the serial coordinates of the loop


def test_closed_loop_true_needs_a_plant_whose_machine_has_loops(robot):
    loop = hybrid5dof.load_closed_loop()
    saddle = trajectory.saddle()
    with pytest.raises(InvalidInput, match=r"closed_loop=True needs a plant whose machine has loops to close"):
        simulate(robot, saddle, control.ComputedTorque(robot), 1e-3, duration=0.01, plant=loop.serial_model(),
                 closed_loop=True)
    disc = one_joint_robot(1e-3)
    with pytest.raises(InvalidInput, match="has none"):
        simulate(disc, trajectory.quintic([0.0], [1.0], 1.0), control.ComputedTorque(disc), 1e-3, duration=0.01,
                 closed_loop=True)


def test_a_plant_without_forward_dynamics_is_refused(robot):
    class Bare:
        model, nv, joint_names, name = robot.model, 5, robot.joint_names, "bare"

    with pytest.raises(InvalidInput, match=r"plant must be a hybrid5dof.Robot or have forward_dynamics"):
        simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 1e-3, duration=0.01, plant=Bare())


def test_a_custom_machine_plugs_in_through_its_hooks(tmp_path):
    """The worked example of CONTRIBUTING.md: a machine adds a channel, no generic module is edited."""
    import csv

    import pinocchio as pin

    from hybrid5dof.machine import Channel

    class DiscHooks(MachineHooks):
        name = "disc"

        def history_channels(self, q, v, tau):
            return {"P": Channel(tau * v, ("P1",), "W", "other", "joint power", summary_key="peak_power_W")}

    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "turn")
    model.appendBodyToJoint(joint, pin.Inertia(1.0, np.zeros(3), np.diag([0.003, 0.003, 0.005])), pin.SE3.Identity())
    model.addFrame(pin.Frame("tool", joint, pin.SE3(np.eye(3), np.array([0.1, 0, 0])), pin.FrameType.OP_FRAME))
    disc = hybrid5dof.Robot(model, "tool", lower=[-7.0], upper=[7.0], machine=DiscHooks(), name="disc")
    history = simulate(disc, trajectory.quintic([0.0], [3.0], 1.0), control.ComputedTorque(disc), 1e-3)
    # power by hand: the quintic's q̇ and the exact inertia 0.005 kg·m² of the disc (no gravity about z)
    np.testing.assert_allclose(history.channel("P")[:, 0], 0.005 * history.qdd[:, 0] * history.qd[:, 0], atol=1e-9)
    assert history.summary()["peak_power_W"] == [pytest.approx(np.max(np.abs(history.tau * history.qd)))]
    assert history.metadata["machine"] == "disc"
    with history.to_csv(tmp_path / "h.csv").open() as handle:
        assert "P1 [W]" in next(csv.reader(handle))


def test_the_joint_pid_plant_carries_the_machine_with_its_rotors(robot):
    pid = control.IndependentJointPID(robot)
    plant = pid.plant_for(robot)
    assert isinstance(plant.machine, HybridHooks) and plant.machine is not robot.machine
    added = np.asarray(plant.params.rotor_inertia) - np.asarray(REF.rotor_inertia)
    np.testing.assert_allclose(added, pid.armature, rtol=1e-12)  # G²J per joint, by the PID's own numbers
    assert plant.params == pid.plant_params(REF) and plant.machine.params == plant.params
    np.testing.assert_allclose(plant.model.armature, np.asarray(plant.params.rotor_inertia), rtol=1e-12)
    assert NO_HOOKS.with_rotors(pid.armature, pid.viscous_friction) == (None, None)
