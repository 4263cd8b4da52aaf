"""Forward kinematics: closed form (SPEC §4) = DH chain product = Pinocchio, to 1e-12."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import any_q, in_limit_q
from hypothesis import given

from hybrid5dof import InvalidInput
from hybrid5dof.dh import chain_transforms
from hybrid5dof.machines.hybrid5dof import kinematics
from hybrid5dof.machines.hybrid5dof.dh_table import hybrid_dh_table
from hybrid5dof.machines.hybrid5dof.params import REFERENCE


def _pinocchio_fk(robot, q):
    return robot.fk(q).homogeneous


@given(any_q())
def test_closed_form_equals_pinocchio_anywhere(robot, q):
    assert np.allclose(kinematics.forward(q), _pinocchio_fk(robot, q), rtol=0, atol=1e-12)


@given(in_limit_q())
def test_dh_product_equals_closed_form_and_pinocchio(robot, q):
    T_dh = chain_transforms(hybrid_dh_table(), q)[-1]
    assert np.allclose(T_dh, kinematics.forward(q), rtol=0, atol=1e-12)
    assert np.allclose(T_dh, _pinocchio_fk(robot, q), rtol=0, atol=1e-12)


def test_every_dh_frame_matches_the_pinocchio_body_frames(robot):
    rng = np.random.default_rng(7)
    names = ("carriage", "turntable", "ram", "wrist_4", "wrist_5", "tool")
    for q in rng.uniform(-2, 2, size=(20, 5)):
        frames = chain_transforms(hybrid_dh_table(), q)
        for k, name in enumerate(names):
            assert np.allclose(frames[k], robot.frame_placement(name, q).homogeneous, atol=1e-12)


def test_vectorised_forward_equals_loop():
    rng = np.random.default_rng(3)
    Q = rng.uniform(-3, 3, size=(200, 5))
    batch = kinematics.forward(Q)
    assert batch.shape == (200, 4, 4)
    for q, T in zip(Q, batch, strict=True):
        assert np.array_equal(kinematics.forward(q), T)


def test_known_poses_by_hand():
    # q = 0: tool at (0, −L1, −L0); rotation from SPEC §4 with ψ = 0, φ5 = 0
    T = kinematics.forward(np.zeros(5))
    assert np.allclose(T[:3, 3], [0.0, -0.45, -1.085])
    assert np.allclose(T[:3, :3], [[0, -1, 0], [-1, 0, 0], [0, 0, -1]])
    # φ1 moves the tool along −y0, the ram along −z0, φ2 swings the arm: x = −L1 sin φ2
    T = kinematics.forward([0.3, math.pi / 6, 0.2, 0.0, 0.0])
    assert np.allclose(T[:3, 3], [-0.45 * 0.5, -0.3 - 0.45 * math.cos(math.pi / 6), -1.285])
    # φ4, φ5 change only the orientation (the tool point is where their axes meet)
    T2 = kinematics.forward([0.3, math.pi / 6, 0.2, 1.0, -2.0])
    assert np.allclose(T2[:3, 3], T[:3, 3])
    assert not np.allclose(T2[:3, :3], T[:3, :3])


@given(any_q())
def test_rotation_is_proper_and_in_the_reachable_family(q):
    R = kinematics.forward(q)[:3, :3]
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    # the θ5 axis stays at 45° to the vertical: R32 − R33 = 1 (SPEC §4)
    assert R[2, 1] - R[2, 2] == pytest.approx(1.0, abs=1e-12)


def test_params_are_used():
    p = REFERENCE.replace(L0=2.0, L1=0.3)
    T = kinematics.forward(np.zeros(5), p)
    assert np.allclose(T[:3, 3], [0.0, -0.3, -2.0])


@pytest.mark.parametrize(
    ("q", "match"),
    [
        (np.zeros(4), r"q must have shape \(5,\) or \(N, 5\), got shape \(4,\)"),
        (np.zeros((2, 3)), r"got shape \(2, 3\)"),
        ([0, 0, float("nan"), 0, 0], r"q must be finite; entry \(2,\) is nan"),
        ([0, 0, 0, float("inf"), 0], "NaN and inf are refused"),
        (["a", 0, 0, 0, 0], "q must be numeric"),
        (None, "q must"),
    ],
)
def test_bad_input_is_refused(q, match):
    with pytest.raises(InvalidInput, match=match):
        kinematics.forward(q)


def test_params_must_be_a_parameter_set(robot):
    """A Robot or a dict passed as params gets the toolkit's error, not an AttributeError."""
    from hybrid5dof.machines.hybrid5dof import parallel, workspace

    q, T = np.zeros(5), kinematics.forward(np.zeros(5))
    calls = [
        lambda bad: kinematics.forward(q, bad),
        lambda bad: kinematics.inverse(T, bad),
        lambda bad: kinematics.inverse_position([0.0, -1.0, -1.5], params=bad),
        lambda bad: kinematics.jacobian_base(q, bad),
        lambda bad: kinematics.jacobian_tool_derivative(q, q, bad),
        lambda bad: parallel.to_actuators(0.5, 0.1, bad),
        lambda bad: workspace.contains([0.0, -1.0, -1.5], bad),
    ]
    for call in calls:
        with pytest.raises(InvalidInput, match=r"params must be a hybrid5dof.Params or None .*got dict"):
            call({"L1": 0.45})
        with pytest.raises(InvalidInput, match=r"got Robot \(pass robot.params\)"):
            call(robot)
