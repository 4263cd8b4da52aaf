"""The simulator's unchecked fast path: same bits as the checked ``output``, same runs as the general loop."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin
import pytest
from conftest import any_q, any_v, in_limit_q
from helpers import rk4_step_t
from hypothesis import given, settings
from hypothesis import strategies as st

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.control.base import simulation_law
from hybrid5dof.errors import SimulationDiverged
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.simulation import simulate

Q_START = np.array([0.3, 0.2, 0.5, 0.1, -0.2])
Q_END = np.array([0.6, -0.3, 0.8, 0.7, 0.4])
ROWS = 4  # reference rows handed to the simulation law; the law must read row i


class Sample(NamedTuple):
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


class CheckedOnly:
    """Duck-typed wrapper: the simulator can only call its checked ``output``."""

    def __init__(self, inner: control.Controller) -> None:
        self.inner, self.n_states, self.name = inner, inner.n_states, "checked " + inner.name

    def reset(self) -> None:
        self.inner.reset()

    def initial_state(self, q, v, reference):
        return self.inner.initial_state(q, v, reference)

    def output(self, t, q, v, reference, x):
        return self.inner.output(t, q, v, reference, x)


@pytest.fixture(scope="module")
def rough_robot() -> hybrid5dof.Robot:
    """The reference robot with viscous and Coulomb joint friction in its model."""
    return hybrid5dof.load(
        REFERENCE.replace(viscous_friction=(50.0, 5.0, 50.0, 1.0, 1.0), coulomb_friction=(20.0, 2.0, 20.0, 0.5, 0.5))
    )


def _controllers(robot: hybrid5dof.Robot, rough: hybrid5dof.Robot) -> list[control.Controller]:
    return [
        control.ComputedTorque(robot),
        control.ComputedTorque(rough, kp=[25.0, 100.0, 16.0, 4.0, 1.0], kd=[10.0, 20.0, 8.0, 4.0, 2.0]),
        control.PDGravity(robot, kp=[4e4, 2e3, 4e4, 300.0, 30.0], kd=[3e3, 200.0, 3e3, 30.0, 3.0]),
        control.SlidingMode(robot),
        control.SlidingMode(rough, model_error=0.0),
        control.IndependentJointPID(robot),
        control.IndependentJointPID(robot, prefilter=False, preload_gravity=False),
    ]


@settings(max_examples=30, deadline=None)
@given(q=in_limit_q(), v=any_v(), q_ref=st.lists(any_q(), min_size=ROWS, max_size=ROWS),
       qd_ref=st.lists(any_v(), min_size=ROWS, max_size=ROWS), qdd_ref=st.lists(any_v(10.0), min_size=ROWS,
                                                                                max_size=ROWS),
       row=st.integers(0, ROWS - 1), t=st.floats(0.0, 10.0), x_scale=st.floats(-5.0, 5.0))
def test_fast_path_gives_the_bits_of_the_checked_output(robot, rough_robot, q, v, q_ref, qd_ref, qdd_ref, row, t,
                                                       x_scale):
    Q, QD, QDD = (np.array(rows, dtype=float) for rows in (q_ref, qd_ref, qdd_ref))
    qv = np.concatenate([q, v])
    for controller in _controllers(robot, rough_robot):
        x = x_scale * np.linspace(-1.0, 1.0, controller.n_states)
        checked_tau, checked_x_dot = controller.output(t, q, v, Sample(Q[row], QD[row], QDD[row]), x)
        tau, x_dot = controller._output_unchecked(t, q, v, Q[row], QD[row], QDD[row], x)
        law = simulation_law(controller, Q, QD, QDD)
        assert law is not None, controller
        law_tau, law_x_dot = law(t, row, qv[:5], qv[5:], qv, x)
        for got in (tau, law_tau):
            np.testing.assert_array_equal(got, checked_tau, err_msg=repr(controller))
        for got in (x_dot, law_x_dot):
            np.testing.assert_array_equal(got, checked_x_dot, err_msg=repr(controller))
        assert checked_tau.shape == (5,) and checked_x_dot.shape == (controller.n_states,)


def test_computed_torque_law_on_a_generic_robot_matches_output_and_rnea():
    model = pin.buildSampleModelManipulator()
    arm = hybrid5dof.Robot(model, "effector_body")
    controller = control.ComputedTorque(arm, kp=16.0, kd=8.0)
    rng = np.random.default_rng(3)
    Q, QD, QDD = rng.normal(size=(3, 2, 6))
    q, v = rng.normal(size=(2, 6))
    law = simulation_law(controller, Q, QD, QDD)
    tau, _ = law(0.0, 1, q, v, np.concatenate([q, v]), np.zeros(0))
    np.testing.assert_array_equal(tau, controller.output(0.0, q, v, Sample(Q[1], QD[1], QDD[1]), np.zeros(0))[0])
    a = QDD[1] + 8.0 * (QD[1] - v) + 16.0 * (Q[1] - q)  # the textbook law, grouped differently
    np.testing.assert_allclose(tau, pin.rnea(model, model.createData(), q, v, a), rtol=1e-12, atol=1e-10)


def test_overridden_output_or_model_is_honoured():
    class Biased(control.ComputedTorque):
        def output(self, t, q, v, reference, x):
            tau, x_dot = super().output(t, q, v, reference, x)
            return tau + 1.0, x_dot

    class Loaded(hybrid5dof.Robot):
        def inverse_dynamics(self, q, v, a):
            return super().inverse_dynamics(q, v, a) + 2.0

    robot = hybrid5dof.load()
    Q, QD, QDD = Q_START[None].copy(), np.zeros((1, 5)), np.zeros((1, 5))  # at rest on the reference: a = 0
    assert simulation_law(Biased(robot), Q, QD, QDD) is None  # output overridden alone: checked path
    loaded = Loaded(robot.model, "tool", params=robot.params)
    law = simulation_law(control.ComputedTorque(loaded), Q, QD, QDD)
    tau, _ = law(0.0, 0, Q_START, np.zeros(5), np.concatenate([Q_START, np.zeros(5)]), np.zeros(0))
    np.testing.assert_array_equal(tau, robot.inverse_dynamics(Q_START, np.zeros(5), np.zeros(5)) + 2.0)


@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit-euler"])
def test_fast_and_checked_paths_simulate_the_same_bits(robot, integrator):
    move = trajectory.quintic(Q_START, Q_END, 0.3)
    for controller in (control.ComputedTorque(robot), control.SlidingMode(robot)):
        fast = simulate(robot, move, controller, 1e-3, integrator=integrator, q0=Q_START + 0.01)
        checked = simulate(robot, move, CheckedOnly(controller), 1e-3, integrator=integrator, q0=Q_START + 0.01)
        for field in ("q", "qd", "qdd", "tau"):
            np.testing.assert_array_equal(getattr(fast, field), getattr(checked, field), err_msg=field)


def test_lean_euler_loop_equals_the_general_loop_with_states(params):
    # control_period = dt runs the general (sampled) loop, which for Euler is the same scheme
    pid = control.IndependentJointPID(hybrid5dof.load())
    plant = hybrid5dof.load(pid.plant_params(params))
    move = trajectory.quintic(Q_START, Q_END, 0.05)
    options = {"integrator": "semi-implicit-euler", "plant": plant}
    lean = simulate(plant, move, control.IndependentJointPID(plant), 1e-4, **options)
    general = simulate(plant, move, control.IndependentJointPID(plant), 1e-4, control_period=1e-4, **options)
    for field in ("q", "qd", "qdd", "tau"):
        np.testing.assert_array_equal(getattr(lean, field), getattr(general, field), err_msg=field)
    assert np.max(np.abs(lean.tau)) > 1.0  # the motors did work


def test_lean_rk4_with_friction_and_disturbance_matches_a_hand_rk4(rough_robot):
    move = trajectory.quintic(Q_START, Q_END, 0.2)
    controller = control.ComputedTorque(rough_robot)
    push = np.array([30.0, -5.0, 40.0, 1.0, 0.5])

    def disturbance(t, q, v):
        return push * np.cos(7.0 * t) - 3.0 * v

    dt = 2e-3
    history = simulate(rough_robot, move, controller, dt, q0=Q_START + 0.02, disturbance=disturbance)

    def f(t, q, v):
        tau, _ = controller.output(t, q, v, move.joint(t), np.zeros(0))
        return v, rough_robot.forward_dynamics(q, v, tau + disturbance(t, q, v))

    q, v = Q_START + 0.02, move.joint(0.0).qd
    for k in range(history.t.size - 1):
        t = k * dt
        q, v = rk4_step_t(f, t, q, v, dt)
    np.testing.assert_allclose(history.q[-1], q, rtol=0, atol=1e-11)
    np.testing.assert_allclose(history.qd[-1], v, rtol=0, atol=1e-10)
    assert np.max(np.abs(history.q[-1] - move.joint(0.2).q)) > 1e-6  # the disturbance left an error


def test_block_divergence_check_reports_the_first_bad_state(robot):
    move = trajectory.quintic(Q_START, Q_END, 1.0)
    absurd = control.ComputedTorque(robot, kp=1e7, kd=1e4)
    messages = []
    # lean loop (checks every CHECK_EVERY steps), lean loop on the checked output (which raises on
    # a NaN state), general loop (checks every step; control_period = dt is the same Euler scheme)
    for controller, period in ((absurd, None), (CheckedOnly(absurd), None), (absurd, 0.01)):
        with pytest.raises(SimulationDiverged, match=r"t = [0-9.e+-]+ s: phi\d (position|velocity)") as caught:
            simulate(robot, move, controller, 0.01, integrator="semi-implicit-euler", q0=Q_START + 0.01,
                     control_period=period)
        messages.append(str(caught.value))
    assert messages[0] == messages[1] == messages[2]
