"""The serial Pinocchio model of load(): structure, frames, parameters, input checks."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import any_q
from hypothesis import given

import hybrid5dof
from hybrid5dof import InvalidInput, ModelError
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.machines.hybrid5dof.serial import build_full_model
from hybrid5dof.robot import Robot


def test_structure(robot):
    assert robot.model.nq == 5 and robot.model.nv == 5
    assert robot.joint_names == ["phi1", "phi2", "phi3", "phi4", "phi5"]
    assert robot.tool_frame == "tool"
    kinds = [j.shortname() for j in robot.model.joints[1:]]
    assert kinds == ["JointModelPZ", "JointModelRZ", "JointModelPZ", "JointModelRZ", "JointModelRZ"]
    assert robot.params is REFERENCE
    assert robot.visual_model is not None and robot.visual_model.ngeoms > 10


@given(any_q())
def test_moving_mass_is_121_5_kg_everywhere(robot, q):
    assert robot.mass_matrix(q)[0, 0] == pytest.approx(121.5, abs=1e-9)


def test_parallel_bodies_do_not_change_serial_dynamics():
    light = hybrid5dof.load(REFERENCE.replace(nut_block_mass=0.0))
    heavy = hybrid5dof.load(REFERENCE.replace(nut_block_mass=50.0))
    rng = np.random.default_rng(1)
    for q, v, a in rng.uniform(-1, 1, size=(10, 3, 5)):
        assert np.allclose(light.inverse_dynamics(q, v, a), heavy.inverse_dynamics(q, v, a), atol=1e-10)


def test_gravity_and_loaded_parameters():
    robot = hybrid5dof.load(REFERENCE.replace(gravity=0.0))
    assert np.allclose(robot.gravity(np.zeros(5)), 0.0)
    full, *_ = build_full_model()
    assert full.nq == 11


def test_frame_placement_is_a_copy(robot):
    a = robot.frame_placement("tool", np.zeros(5))
    robot.fk(np.ones(5))
    assert np.allclose(a.translation, [0.0, -0.45, -1.085])


def test_bad_input(robot):
    with pytest.raises(InvalidInput, match=r"q must have shape \(5,\), got shape \(6,\)"):
        robot.fk(np.zeros(6))
    with pytest.raises(InvalidInput, match="q must be finite"):
        robot.fk([0, np.nan, 0, 0, 0])
    with pytest.raises(InvalidInput, match="unknown frame 'elbow'; valid frames"):
        robot.frame_placement("elbow", np.zeros(5))
    with pytest.raises(InvalidInput, match="reference must be one of"):
        robot.jacobian(np.zeros(5), reference="body")
    with pytest.raises(InvalidInput, match="v must have shape"):
        robot.inverse_dynamics(np.zeros(5), np.zeros(4), np.zeros(5))
    with pytest.raises(InvalidInput, match="params must be a hybrid5dof.Params"):
        hybrid5dof.load({"L0": 1.0})  # type: ignore[arg-type]


def test_generic_robot_wrapper():
    model = pin.buildSampleModelManipulator()
    robot = Robot(model, model.frames[-1].name)
    assert robot.params is None and robot.nq == model.nq
    assert np.array_equal(robot.q_lower, model.lowerPositionLimit)
    with pytest.raises(ModelError, match="tool frame 'nope' is not in the model"):
        Robot(model, "nope")
    with pytest.raises(ModelError, match="model must be a pinocchio.Model, got NoneType"):
        Robot(None, "tool")  # type: ignore[arg-type]


@pytest.mark.parametrize(("mass", "inertia", "words"), [
    (-1.0, np.eye(3) * 0.1, "mass must be ≥ 0 kg, got -1.0"),
    (float("nan"), np.eye(3) * 0.1, "must be finite"),
    (1.0, np.diag([0.1, 0.1, 0.5]), "triangle inequality"),
])
def test_robot_refuses_a_model_with_an_unphysical_body(robot, mass, inertia, words):
    """Pinocchio takes any inertia (a negative mass corrupts every algorithm silently); Robot does not."""
    model = robot.model.copy()
    model.inertias[3] = pin.Inertia(mass if np.isfinite(mass) else 1.0, np.zeros(3), inertia)
    if not np.isfinite(mass):
        model.inertias[3].mass = mass
    with pytest.raises(hybrid5dof.InvalidParameters, match=words) as caught:
        Robot(model, "tool")
    assert "phi3" in str(caught.value)  # the body is named by its joint
