"""The simulator's per-stage law: a user's Controller runs through ``compute`` alone, checked once.

Every simulated run here is held against an RK4 (or Euler) loop written in the test, on
Pinocchio's ABA directly, so the integrators' bookkeeping (reference rows at RK4's half steps,
controller states, friction, disturbances) is checked against an independent integration.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from helpers import rk4_step_t

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.errors import InvalidInput, SimulationDiverged
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.simulation import simulate
from hybrid5dof.stage_law import stage_law
from hybrid5dof.trajectory import JointSample

Q_START = np.array([0.3, 0.2, 0.5, 0.1, -0.2])
Q_END = np.array([0.6, -0.3, 0.8, 0.7, 0.4])


class UserPD(control.Controller):
    """What a user writes: PD + gravity from Pinocchio, implementing ``compute`` only."""

    name = "user PD"

    def __init__(self, robot: hybrid5dof.Robot, kp: np.ndarray, kd: np.ndarray) -> None:
        self.model, self.data, self.nv = robot.model, robot.model.createData(), robot.nv
        self.kp, self.kd = kp, kd

    def compute(self, t, q, v, reference, x):
        gravity = pin.computeGeneralizedGravity(self.model, self.data, q)
        return self.kp * (reference.q - q) + self.kd * (reference.qd - v) + gravity, np.zeros(0)


class UserPID(UserPD):
    """A dynamic user controller: integral action, x_dot = e, one state per joint."""

    name = "user PID"

    def __init__(self, robot, kp, kd, ki) -> None:
        super().__init__(robot, kp, kd)
        self.ki, self.n_states = ki, robot.nv

    def compute(self, t, q, v, reference, x):
        tau, _ = super().compute(t, q, v, reference, x)
        return tau + self.ki * x, reference.q - q


class Checked(control.Controller):
    """A user controller delegating to another's checked ``output`` (which refuses a NaN state)."""

    def __init__(self, inner: control.Controller) -> None:
        self.inner, self.nv, self.n_states, self.name = inner, inner.nv, inner.n_states, "checked " + inner.name

    def initial_state(self, q, v, reference):
        return self.inner.initial_state(q, v, reference)

    def compute(self, t, q, v, reference, x):
        return self.inner.output(t, q, v, reference, x)


def _gains(robot: hybrid5dof.Robot, wn: float = 8.0) -> tuple[np.ndarray, np.ndarray]:
    inertia = np.diag(robot.mass_matrix(Q_START))
    return wn**2 * inertia, 1.4 * wn * inertia


@pytest.fixture(scope="module")
def rough_robot() -> hybrid5dof.Robot:
    """The reference robot with viscous and Coulomb joint friction in its model."""
    return hybrid5dof.load(
        REFERENCE.replace(viscous_friction=(50.0, 5.0, 50.0, 1.0, 1.0), coulomb_friction=(20.0, 2.0, 20.0, 0.5, 0.5))
    )


# -- a user's controller ----------------------------------------------------------------------
def test_a_user_controller_implementing_compute_only_matches_a_hand_rk4(robot):
    move = trajectory.quintic(Q_START, Q_END, 0.2)
    kp, kd = _gains(robot)
    controller = UserPD(robot, kp, kd)
    dt, q0 = 2e-3, Q_START + 0.02
    history = simulate(robot, move, controller, dt, q0=q0)
    model, data = robot.model, robot.model.createData()

    def f(t, q, v):
        ref = move.joint(t)  # the reference at RK4's own stage times, half steps included
        tau = kp * (ref.q - q) + kd * (ref.qd - v) + pin.computeGeneralizedGravity(model, data, q)
        return v, pin.aba(model, data, q, v, tau)

    q, v = q0, move.joint(0.0).qd
    for k in range(history.t.size - 1):
        q, v = rk4_step_t(f, k * dt, q, v, dt)
    np.testing.assert_allclose(history.q[-1], q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(history.qd[-1], v, rtol=0, atol=1e-10)
    assert np.max(np.abs(history.q[-1] - move.joint(0.2).q)) > 1e-5  # a PD lags: the comparison is not trivial
    assert history.metadata["controller"] == "user PD"


@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit-euler"])
def test_a_user_controllers_states_are_integrated_with_the_robot(robot, integrator):
    move = trajectory.quintic(Q_START, Q_END, 0.1)
    kp, kd = _gains(robot)
    ki = 5.0 * kp
    controller = UserPID(robot, kp, kd, ki)
    dt, q0 = 1e-3, Q_START - 0.01
    history = simulate(robot, move, controller, dt, q0=q0, integrator=integrator)
    model, data = robot.model, robot.model.createData()

    def rates(t, y):  # y = [q, v, x]: the augmented closed loop written out
        q, v, x = y[:5], y[5:10], y[10:]
        ref = move.joint(t)
        tau = kp * (ref.q - q) + kd * (ref.qd - v) + pin.computeGeneralizedGravity(model, data, q) + ki * x
        return np.concatenate([v, pin.aba(model, data, q, v, tau), ref.q - q])

    y = np.concatenate([q0, move.joint(0.0).qd, np.zeros(5)])
    for k in range(history.t.size - 1):
        t = k * dt
        if integrator == "rk4":
            k1 = rates(t, y)
            k2 = rates(t + dt / 2, y + dt / 2 * k1)
            k3 = rates(t + dt / 2, y + dt / 2 * k2)
            k4 = rates(t + dt, y + dt * k3)
            y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        else:  # v and x first, then q with the new v
            r = rates(t, y)
            y = y.copy()
            y[5:] += dt * r[5:]
            y[:5] += dt * y[5:10]
    np.testing.assert_allclose(history.q[-1], y[:5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(history.qd[-1], y[5:10], rtol=0, atol=1e-10)
    tau_end = history.tau[-1] - kp * (move.joint(0.1).q - history.q[-1]) - kd * (move.joint(0.1).qd - history.qd[-1])
    tau_end -= robot.gravity(history.q[-1])
    np.testing.assert_allclose(tau_end, ki * y[10:], rtol=1e-9, atol=1e-9)  # the recorded τ holds x(t_end)
    assert np.max(np.abs(y[10:])) > 1e-6  # the integrator did integrate


def test_compute_receives_a_joint_sample_of_float_rows_at_the_stage_time(robot):
    seen = []

    class Spy(UserPD):
        def compute(self, t, q, v, reference, x):
            seen.append((t, reference))
            return super().compute(t, q, v, reference, x)

    move = trajectory.quintic(Q_START, Q_END, 0.01)
    simulate(robot, move, Spy(robot, *_gains(robot)), 1e-3)
    assert len(seen) == 1 + 4 * 10 + 1  # the check at t0, four RK4 stages per step, the last instant
    for t, reference in seen:
        assert isinstance(reference, JointSample)
        expected = move.joint(t)
        for field in ("q", "qd", "qdd"):
            value = getattr(reference, field)
            assert value.dtype == np.float64 and value.shape == (5,)
            np.testing.assert_allclose(value, getattr(expected, field), rtol=1e-12, atol=1e-14)


# -- what the base class refuses ---------------------------------------------------------------
def test_a_controller_without_compute_cannot_be_instantiated(robot):
    class Forgot(control.Controller):
        name = "forgot"

    with pytest.raises(TypeError, match=r"Can't instantiate abstract class Forgot .*compute"):
        Forgot()


def test_overriding_output_instead_of_compute_is_refused_at_class_creation():
    with pytest.raises(TypeError, match=r"Old overrides Controller.output; implement compute\(t, q, v, reference, x\)"):
        class Old(control.Controller):  # the class statement itself raises
            def output(self, t, q, v, reference, x):
                return np.zeros(5), np.zeros(0)


@pytest.mark.parametrize(
    ("returned", "message"),
    [
        ((np.ones(3), np.zeros(0)), r"tau returned by the bad PD's compute\(t, q, v, reference, x\) \(one effort "
                                    r"per joint\) must have shape \(5,\), got shape \(3,\)"),
        ((np.ones(5), np.zeros(2)), r"x_dot returned by the bad PD's compute.*\(n_states = 0\) must have shape "
                                    r"\(0,\), got shape \(2,\)"),
        (np.ones(5), r"the bad PD's compute\(t, q, v, reference, x\) must return a pair \(tau, x_dot\)"),
    ],
)
def test_a_user_controllers_bad_shapes_are_refused_naming_it_and_the_shape(robot, returned, message):
    class BadPD(UserPD):
        name = "bad PD"

        def compute(self, t, q, v, reference, x):
            return returned

    hold = trajectory.quintic(Q_START, Q_START, 0.01)
    for period in (None, 2e-3):  # lean and general loops
        with pytest.raises(InvalidInput, match=r"at t = 0 s: " + message):
            simulate(robot, hold, BadPD(robot, *_gains(robot)), 1e-3, control_period=period)
    with pytest.raises(InvalidInput, match=message):  # the checked entry says the same
        BadPD(robot, *_gains(robot)).output(0.0, Q_START, np.zeros(5), hold.joint(0.0), np.zeros(0))


def test_an_object_that_is_not_a_controller_is_refused_with_the_way_out(robot):
    class Duck:
        name, n_states = "duck", 0

        def output(self, t, q, v, reference, x):
            return np.zeros(5), np.zeros(0)

    hold = trajectory.quintic(Q_START, Q_START, 0.01)
    with pytest.raises(InvalidInput, match=r"controller must be a hybrid5dof.control.Controller \(subclass it and "
                                           r"implement compute\(t, q, v, reference, x\).*got Duck"):
        simulate(robot, hold, Duck(), 1e-3)
    rows = np.tile(Q_START, (3, 1))
    with pytest.raises(InvalidInput, match=r"controller must be a hybrid5dof.control.Controller"):
        stage_law(Duck(), rows, rows, rows, q0=Q_START, v0=np.zeros(5), x0=np.zeros(0))  # type: ignore[arg-type]


def test_a_controller_for_another_robot_size_is_refused(robot):
    two = hybrid5dof.Robot(pin.buildSampleModelManipulator(), "effector_body")
    hold = trajectory.quintic(Q_START, Q_START, 0.01)
    with pytest.raises(InvalidInput, match=r"the computed torque drives nv = 6 joints, the robot has 5$"):
        simulate(robot, hold, control.ComputedTorque(two), 1e-3)

    class NoSize(control.Controller):
        name = "sizeless"

        def compute(self, t, q, v, reference, x):
            return np.zeros(5), np.zeros(0)

    with pytest.raises(InvalidInput, match=r"the sizeless drives nv = 0 joints, the robot has 5 \(a subclass sets "
                                           r"self.nv, its number of joints, in __init__\)"):
        simulate(robot, hold, NoSize(), 1e-3)


# -- the built-in controllers in the loops ------------------------------------------------------
@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit-euler"])
def test_the_stage_law_and_the_checked_output_simulate_the_same_bits(robot, rough_robot, integrator):
    move = trajectory.quintic(Q_START, Q_END, 0.1)
    for controller in (control.ComputedTorque(rough_robot), control.SlidingMode(robot),
                       control.PDGravity(robot, kp=[4e4, 2e3, 4e4, 300.0, 30.0], kd=[3e3, 200.0, 3e3, 30.0, 3.0])):
        plant = rough_robot if controller.robot is rough_robot else robot
        direct = simulate(plant, move, controller, 1e-3, integrator=integrator, q0=Q_START + 0.01)
        checked = simulate(plant, move, Checked(controller), 1e-3, integrator=integrator, q0=Q_START + 0.01)
        for field in ("q", "qd", "qdd", "tau"):
            np.testing.assert_array_equal(getattr(direct, field), getattr(checked, field), err_msg=field)


def test_computed_torque_on_a_generic_robot_is_rnea_of_the_textbook_law():
    model = pin.buildSampleModelManipulator()
    arm = hybrid5dof.Robot(model, "effector_body")
    controller = control.ComputedTorque(arm, kp=16.0, kd=8.0)
    rng = np.random.default_rng(3)
    qd, qd_dot, qd_ddot, q, v = rng.normal(size=(5, 6))
    tau, x_dot = controller.compute(0.0, q, v, JointSample(qd, qd_dot, qd_ddot), np.zeros(0))
    a = qd_ddot + 8.0 * (qd_dot - v) + 16.0 * (qd - q)
    np.testing.assert_allclose(tau, pin.rnea(model, model.createData(), q, v, a), rtol=1e-12, atol=1e-10)
    assert x_dot.shape == (0,)


def test_a_robot_overriding_inverse_dynamics_is_honoured_by_computed_torque():
    class Loaded(hybrid5dof.Robot):
        def inverse_dynamics(self, q, v, a):
            return super().inverse_dynamics(q, v, a) + 2.0

    robot = hybrid5dof.load()
    loaded = Loaded(robot.model, "tool")
    at_rest = JointSample(Q_START, np.zeros(5), np.zeros(5))
    tau, _ = control.ComputedTorque(loaded).compute(0.0, Q_START, np.zeros(5), at_rest, np.zeros(0))
    np.testing.assert_allclose(tau, robot.gravity(Q_START) + 2.0, rtol=1e-12, atol=1e-9)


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
        q, v = rk4_step_t(f, k * dt, q, v, dt)
    np.testing.assert_allclose(history.q[-1], q, rtol=0, atol=1e-11)
    np.testing.assert_allclose(history.qd[-1], v, rtol=0, atol=1e-10)
    assert np.max(np.abs(history.q[-1] - move.joint(0.2).q)) > 1e-6  # the disturbance left an error


def test_block_divergence_check_reports_the_first_bad_state(robot):
    move = trajectory.quintic(Q_START, Q_END, 1.0)
    absurd = control.ComputedTorque(robot, kp=1e7, kd=1e4)
    messages = []
    # lean loop (checks every CHECK_EVERY steps), lean loop on the checked output (which raises on
    # a NaN state), general loop (checks every step; control_period = dt is the same Euler scheme)
    for controller, period in ((absurd, None), (Checked(absurd), None), (absurd, 0.01)):
        with pytest.raises(SimulationDiverged, match=r"t = [0-9.e+-]+ s: phi\d (position|velocity)") as caught:
            simulate(robot, move, controller, 0.01, integrator="semi-implicit-euler", q0=Q_START + 0.01,
                     control_period=period)
        messages.append(str(caught.value))
    assert messages[0] == messages[1] == messages[2]
