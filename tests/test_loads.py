"""Cutting loads: τ_ext = Jᵀ w by hand (SPEC §4 J0), frames, spindle rotation, static deflection under PD + g."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hybrid5dof
from hybrid5dof import control
from hybrid5dof.errors import InvalidInput
from hybrid5dof.loads import ToolWrench
from hybrid5dof.trajectory import quintic


@pytest.fixture(scope="module")
def robot():
    return hybrid5dof.load()


def _hand_efforts(q, force, L1):
    """SPEC §4: the linear rows of J0 give τ = J0ᵀ f for a force f (base axes) at the tool point."""
    phi2 = q[1]
    return np.array([-force[1], -L1 * math.cos(phi2) * force[0] + L1 * math.sin(phi2) * force[1], -force[2], 0, 0])


def test_force_in_base_axes_by_hand(robot):
    q = np.array([0.5, 0.3, 0.6, -1.1, 0.7])
    force = np.array([120.0, -40.0, 250.0])
    load = ToolWrench(robot, force, frame="base")
    np.testing.assert_allclose(load(0.0, q, np.zeros(5)), _hand_efforts(q, force, robot.params.L1), atol=1e-9)


def test_tool_frame_equals_base_frame_through_the_rotation(robot):
    q = np.array([0.2, -0.4, 0.9, 0.8, 2.1])
    rotation = robot.fk(q).rotation
    wrench_tool = np.array([30.0, -10.0, 400.0, 1.5, -2.0, 0.5])
    in_tool = ToolWrench(robot, wrench_tool[:3], wrench_tool[3:], frame="tool")
    in_base = ToolWrench(robot, rotation @ wrench_tool[:3], rotation @ wrench_tool[3:], frame="base")
    np.testing.assert_allclose(in_tool(0.0, q, np.zeros(5)), in_base(0.0, q, np.zeros(5)), atol=1e-9)
    # a pure moment does no work on the slides φ1, φ3; about the tool axis it loads φ2 by its vertical part
    spin = ToolWrench(robot, np.zeros(3), (0.0, 0.0, 3.0))(0.0, q, np.zeros(5))
    np.testing.assert_allclose(spin[[0, 2]], 0.0, atol=1e-12)
    assert spin[1] == pytest.approx(-(rotation @ [0.0, 0.0, 3.0])[2])  # J0's φ2 column: angular (0, 0, −1)


def test_spindle_periodic_force_turns_about_the_tool_axis(robot):
    load = ToolWrench(robot, (100.0, 0.0, -50.0), spindle_hz=10.0, teeth=4, ripple=0.5)
    quarter = load.wrench(1.0 / 40.0)  # a quarter turn: x → y; 4 teeth: cos(4·π/2) = 1
    np.testing.assert_allclose(quarter[:3], np.array([0.0, 100.0, -50.0]) * 1.5, atol=1e-9)
    eighth = load.wrench(1.0 / 80.0)  # cos(4·π/4) = −1
    np.testing.assert_allclose(eighth[:3], np.array([100 / math.sqrt(2), 100 / math.sqrt(2), -50.0]) * 0.5,
                               atol=1e-9)


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"frame": "world"}, "frame"), ({"spindle_hz": -1.0}, "spindle_hz"), ({"teeth": 0}, "teeth"),
    ({"ripple": 2.0}, "ripple"), ({"frame": "base", "spindle_hz": 5.0}, "tool axis"),
])
def test_bad_loads_are_refused(robot, kwargs, words):
    with pytest.raises(InvalidInput, match=words):
        ToolWrench(robot, (1.0, 0.0, 0.0), **kwargs)


def test_static_deflection_is_the_controller_stiffness(robot):
    """PD + gravity holding a pose against a constant tool force settles at Δq = Kp⁻¹ Jᵀ w."""
    q0 = np.array([0.6, 0.2, 0.7, 0.3, 0.5])
    hold = quintic(q0, q0 + 1e-12, 1.5)
    inertia = np.diag(robot.mass_matrix(q0))
    omega = 40.0  # rad/s, critically damped per joint
    kp, kd = omega**2 * inertia, 2.0 * omega * inertia
    force = np.array([80.0, -150.0, 300.0])
    load = ToolWrench(robot, force, frame="base")
    history = hybrid5dof.simulate(robot, hold, control.PDGravity(robot, kp=kp, kd=kd), 1e-3, disturbance=load)
    deflection = history.q[-1] - history.q_ref[-1]
    # equilibrium Kp Δq = Jᵀ(q) w, with J where the robot settled (Δφ2 ≈ 4 mrad moves J by ~0.4 %)
    expected = _hand_efforts(history.q[-1], force, robot.params.L1) / kp
    assert np.abs(expected[:3]).min() > 1e-5  # a visible deflection: tens of µm to mm
    np.testing.assert_allclose(deflection, expected, rtol=1e-5, atol=1e-12)
    # and the tip moved by J Δq (small deflection)
    tip_shift = history.tool_pose[-1][:3, 3] - robot.fk(history.q_ref[-1]).translation
    np.testing.assert_allclose(tip_shift, robot.jacobian(q0)[:3] @ expected, rtol=5e-3, atol=1e-9)
