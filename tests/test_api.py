"""The stable core interface of SPEC §7, exercised by name exactly as written there."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

import hybrid5dof


def test_spec_section_7_interface():
    robot = hybrid5dof.load()
    assert isinstance(robot.model, pin.Model) and isinstance(robot.data, pin.Data)
    assert robot.model.nq == robot.model.nv == 5
    assert dataclasses.is_dataclass(robot.params)
    for field in ("L0", "L1", "L3", "nut_block_mass", "q_lower", "q_upper"):
        assert hasattr(robot.params, field)
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.params.L0 = 2.0  # type: ignore[misc]
    assert robot.tool_frame == "tool"
    q = np.array([0.5, 0.2, 0.4, -0.1, 0.3])
    v = np.array([0.1, -0.2, 0.3, 0.4, -0.5])
    assert isinstance(robot.fk(q), pin.SE3)
    for reference in ("local_world_aligned", "local", "world"):
        assert robot.jacobian(q, reference=reference).shape == (6, 5)
    assert robot.mass_matrix(q).shape == (5, 5)
    assert robot.coriolis_matrix(q, v).shape == (5, 5)
    assert robot.gravity(q).shape == (5,)
    tau = robot.inverse_dynamics(q, v, v)
    assert np.allclose(robot.forward_dynamics(q, v, tau), v, atol=1e-9)

    assert hybrid5dof.kinematics.forward(q).shape == (4, 4)
    assert hybrid5dof.kinematics.forward(np.tile(q, (3, 1))).shape == (3, 4, 4)
    solutions = hybrid5dof.kinematics.inverse(hybrid5dof.kinematics.forward(q), params=None)
    assert isinstance(solutions, list) and np.allclose(solutions[0], q, atol=1e-9)
    X1, X2 = hybrid5dof.parallel.to_actuators(0.5, 0.2, params=None)
    assert np.allclose(hybrid5dof.parallel.from_actuators(X1, X2, params=None), (0.5, 0.2))

    loop = hybrid5dof.load_closed_loop(params=None)
    efforts = loop.inverse_dynamics(q, v, v)
    assert np.shape(efforts) == (5,)

    saddle, lissajous = hybrid5dof.trajectory.saddle(), hybrid5dof.trajectory.lissajous()
    assert saddle.duration == 12.0 and lissajous.duration == 10.0
    controller = hybrid5dof.control.ComputedTorque(robot, kp=25.0, kd=10.0)
    history = hybrid5dof.simulate(robot, saddle, controller, dt=1e-3, duration=0.05)
    assert isinstance(history, hybrid5dof.History) and history.q.shape == (51, 5)


def test_errors_derive_from_the_package_base_and_value_error():
    for name in ("InvalidInput", "InvalidParameters", "UnreachablePose", "JointLimitViolation",
                 "SingularConfiguration", "InfeasibleTrajectory", "ModelError"):
        error = getattr(hybrid5dof, name)
        assert issubclass(error, hybrid5dof.Hybrid5dofError) and issubclass(error, ValueError)
    with pytest.raises(hybrid5dof.Hybrid5dofError):
        hybrid5dof.kinematics.inverse(np.eye(4))


def test_public_names_resolve():
    for name in hybrid5dof.__all__:
        assert getattr(hybrid5dof, name) is not None, name
    assert isinstance(hybrid5dof.__version__, str)
