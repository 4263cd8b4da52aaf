"""Joint-space controllers (SPEC §6): error dynamics, robustness to model error, rejections."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pytest
import scipy.integrate
from conftest import any_v, in_limit_q
from helpers import one_joint_robot, rk4_step_t
from hypothesis import given
from hypothesis import strategies as st

import hybrid5dof
from hybrid5dof.control import ComputedTorque, IndependentJointPID, PDGravity, SlidingMode, pid_step_scenario
from hybrid5dof.control.dc_motor import REPORT_MOTOR, DCMotor
from hybrid5dof.errors import InvalidInput
from hybrid5dof.machines.hybrid5dof.params import REFERENCE


class Sample(NamedTuple):
    """Local stand-in for hybrid5dof.trajectory.JointSample (same fields)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


Q_CENTRE = np.array([0.8, 0.1, 0.6, 0.0, 0.0])
# SPEC §6 PID, parallel form P + I/s + D·N/(1 + N/s)
P, I, D, N = 2873.62283256097, 18485.7039211383, 95.6806561043878, 11196.5093281835


def rk4(plant: hybrid5dof.Robot, controller, reference: Callable[[float], Sample], q0, v0, t_end: float, dt: float):
    """Fixed-step RK4 of a static-controller closed loop; returns times and q, v histories."""
    def f(t: float, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tau, _ = controller.output(t, q, v, reference(t), np.zeros(0))
        return v, plant.forward_dynamics(q, v, tau)

    steps = round(t_end / dt)
    q, v = np.array(q0, dtype=float), np.array(v0, dtype=float)
    qs, vs = [q], [v]
    for k in range(steps):
        t = k * dt
        q, v = rk4_step_t(f, t, q, v, dt)
        qs.append(q)
        vs.append(v)
    return dt * np.arange(steps + 1), np.array(qs), np.array(vs)


def fixed(q: np.ndarray) -> Callable[[float], Sample]:
    return lambda t: Sample(q, np.zeros(5), np.zeros(5))


AMPLITUDE = np.array([0.1, 0.2, 0.1, 0.5, 0.5])
OMEGA = math.pi


def sinusoid(t: float) -> Sample:
    """A smooth joint reference, every joint moving (rad/s = π)."""
    return Sample(
        Q_CENTRE + AMPLITUDE * math.sin(OMEGA * t),
        AMPLITUDE * OMEGA * math.cos(OMEGA * t),
        -AMPLITUDE * OMEGA**2 * math.sin(OMEGA * t),
    )


@pytest.fixture(scope="module")
def heavy_plant() -> hybrid5dof.Robot:
    """The plant with every link's mass and inertia 20 % above the controller's model."""
    p = REFERENCE
    inertias = tuple(tuple(tuple(1.2 * x for x in row) for row in inertia) for inertia in p.link_inertias)
    return hybrid5dof.load(p.replace(link_masses=tuple(1.2 * m for m in p.link_masses), link_inertias=inertias))


# -- computed torque ---------------------------------------------------------------------
@given(q=in_limit_q(), v=any_v(), qd=in_limit_q(), qd_dot=any_v(), qd_ddot=any_v(10.0))
def test_computed_torque_gives_linear_error_dynamics_on_exact_model(robot, q, v, qd, qd_dot, qd_ddot) -> None:
    controller = ComputedTorque(robot)
    tau, x_dot = controller.output(0.0, q, v, Sample(qd, qd_dot, qd_ddot), np.zeros(0))
    qddot = robot.forward_dynamics(q, v, tau)
    e, e_dot, e_ddot = qd - q, qd_dot - v, qd_ddot - qddot
    np.testing.assert_allclose(e_ddot + 10.0 * e_dot + 25.0 * e, 0.0, atol=1e-9)
    assert x_dot.shape == (0,)


@pytest.fixture(scope="module")
def rough_robot() -> hybrid5dof.Robot:
    """The reference robot with joint friction (viscous and Coulomb) in its model."""
    return hybrid5dof.load(
        REFERENCE.replace(viscous_friction=(50.0, 5.0, 50.0, 1.0, 1.0), coulomb_friction=(20.0, 2.0, 20.0, 0.5, 0.5))
    )


@given(q=in_limit_q(), v=any_v(), qd=in_limit_q(), qd_dot=any_v())
def test_computed_torque_compensates_model_friction_once(rough_robot, q, v, qd, qd_dot) -> None:
    # The plant's forward dynamics subtracts its friction: exact error dynamics must survive.
    tau, _ = ComputedTorque(rough_robot).output(0.0, q, v, Sample(qd, qd_dot, np.zeros(5)), np.zeros(0))
    e_ddot = -rough_robot.forward_dynamics(q, v, tau)
    np.testing.assert_allclose(e_ddot + 10.0 * (qd_dot - v) + 25.0 * (qd - q), 0.0, atol=1e-9)
    assert np.any(rough_robot.friction_torque(v) != 0.0) or not np.any(v)


def test_computed_torque_offset_decays_as_critically_damped(robot) -> None:
    offset = np.array([0.05, -0.1, 0.08, 0.3, -0.4])
    t, qs, _ = rk4(robot, ComputedTorque(robot), fixed(Q_CENTRE), Q_CENTRE + offset, np.zeros(5), 1.5, 5e-3)
    expected = offset * ((1 + 5 * t) * np.exp(-5 * t))[:, None]
    np.testing.assert_allclose(qs - Q_CENTRE, expected, atol=1e-7)


def test_per_joint_gains_act_per_joint(robot) -> None:
    kp, kd = np.array([25.0, 100.0, 16.0, 4.0, 1.0]), np.array([10.0, 20.0, 8.0, 4.0, 2.0])
    controller = ComputedTorque(robot, kp=kp, kd=kd)
    q, v, qd = Q_CENTRE + 0.01, np.full(5, 0.2), Q_CENTRE
    tau, _ = controller.output(0.0, q, v, Sample(qd, np.zeros(5), np.zeros(5)), np.zeros(0))
    e_ddot = -robot.forward_dynamics(q, v, tau)
    np.testing.assert_allclose(e_ddot + kd * (-v) + kp * (qd - q), 0.0, atol=1e-9)
    assert controller.describe() == {"name": "computed torque", "kp": list(kp), "kd": list(kd)}


def test_computed_torque_error_under_mass_error_is_bounded_by_the_predicted_disturbance(robot, heavy_plant) -> None:
    # Plant = 1.2 × model (M, C, g all scale), so a − q̈ = (a + M̂⁻¹ĥ)/6 =: d, and the error
    # obeys ë + 10ė + 25e = d from e(0) = 0: |e| ≤ max|d| · ∫ t e^(−5t) dt = max|d| / 25.
    controller = ComputedTorque(robot)
    t, qs, vs = rk4(heavy_plant, controller, sinusoid, sinusoid(0).q, sinusoid(0).qd, 1.5, 2e-3)
    errors = np.array([sinusoid(tk).q - q for tk, q in zip(t, qs, strict=True)])
    d = np.array(
        [
            (controller.commanded_acceleration(q, v, sinusoid(tk)) - robot.forward_dynamics(q, v, np.zeros(5))) / 6
            for tk, q, v in zip(t, qs, vs, strict=True)
        ]
    )
    assert np.all(np.abs(errors).max(axis=0) <= np.abs(d).max(axis=0) / 25 * 1.01 + 1e-12)
    assert np.abs(errors[:, 2]).max() > 0.03  # and it is real: centimetres of sag on the ram


# -- sliding mode -------------------------------------------------------------------------
@given(q=in_limit_q(), v=any_v(), qd=in_limit_q(), qd_dot=any_v(), qd_ddot=any_v(10.0))
def test_sliding_mode_on_exact_model_dissipates_the_sliding_variable(
    robot, rough_robot, q, v, qd, qd_dot, qd_ddot
) -> None:
    # With the exact model: M ṡ + C s + M Kd s = −K sat(s/φ), so each entry opposes s.
    for model in (robot, rough_robot):
        check_sliding_dissipation(model, q, v, qd, qd_dot, qd_ddot)


def check_sliding_dissipation(robot, q, v, qd, qd_dot, qd_ddot) -> None:
    controller = SlidingMode(robot, lam=5.0, kd=5.0)
    tau, _ = controller.output(0.0, q, v, Sample(qd, qd_dot, qd_ddot), np.zeros(0))
    qddot = robot.forward_dynamics(q, v, tau)
    s = (v - qd_dot) + 5.0 * (q - qd)
    s_dot = (qddot - qd_ddot) + 5.0 * (v - qd_dot)
    M = robot.mass_matrix(q)
    residual = M @ s_dot + robot.coriolis_matrix(q, v) @ s + 5.0 * M @ s
    assert np.all(residual * s <= 1e-9 * (1 + np.abs(residual)))
    # …and the Lyapunov rate ½ d(sᵀMs)/dt = sᵀ(Mṡ + Cs) (Ṁ − 2C skew) is ≤ −5 sᵀMs.
    assert s @ (M @ s_dot + robot.coriolis_matrix(q, v) @ s) <= -5.0 * s @ M @ s + 1e-9


def test_sliding_mode_beats_computed_torque_under_20_percent_mass_error(robot, heavy_plant) -> None:
    rms = {}
    peak = {}
    for controller in (ComputedTorque(robot), SlidingMode(robot)):
        t, qs, _ = rk4(heavy_plant, controller, sinusoid, sinusoid(0).q, sinusoid(0).qd, 1.5, 2e-3)
        errors = np.array([sinusoid(tk).q - q for tk, q in zip(t, qs, strict=True)])
        rms[controller.name] = np.sqrt(np.mean(errors**2, axis=0))
        peak[controller.name] = np.abs(errors).max(axis=0)
    assert np.all(rms["sliding mode"] < 0.25 * rms["computed torque"])
    # Starting on the surface, the error stays inside the boundary layer's |e| ≤ φ/Λ = 4 mm (mrad).
    assert np.all(peak["sliding mode"] <= 0.02 / 5.0)


# -- PD + gravity ---------------------------------------------------------------------------
def test_pd_gravity_holds_the_reference_and_converges_to_it(robot) -> None:
    M_diag = np.diag(robot.mass_matrix(Q_CENTRE))
    controller = PDGravity(robot, kp=25.0 * M_diag, kd=10.0 * M_diag)
    tau, _ = controller.output(0.0, Q_CENTRE, np.zeros(5), fixed(Q_CENTRE)(0.0), np.zeros(0))
    np.testing.assert_allclose(robot.forward_dynamics(Q_CENTRE, np.zeros(5), tau), 0.0, atol=1e-9)
    offset = np.array([0.05, -0.1, 0.08, 0.3, -0.4])
    _, qs, _ = rk4(robot, controller, fixed(Q_CENTRE), Q_CENTRE + offset, np.zeros(5), 3.0, 5e-3)
    assert np.all(np.abs(qs[-1] - Q_CENTRE) < 0.01 * np.abs(offset))


# -- independent-joint PID ------------------------------------------------------------------
def test_joint_pid_on_one_joint_reproduces_the_single_motor_loop() -> None:
    controller = IndependentJointPID(one_joint_robot(0.0), gear_ratio=1.0)
    plant = one_joint_robot(float(controller.armature[0]))
    damping = float(controller.viscous_friction[0])

    def rhs(t: float, state: np.ndarray, load: float) -> np.ndarray:
        q, v, x = state[:1], state[1:2], state[2:]
        tau, x_dot = controller.output(t, q, v, Sample(np.ones(1), np.zeros(1), np.zeros(1)), x)
        a = plant.forward_dynamics(q, v, tau - damping * v - load)
        return np.concatenate([v, a, x_dot])

    rest = Sample(np.zeros(1), np.zeros(1), np.zeros(1))   # the step happens just after t0
    state = np.concatenate([[0.0, 0.0], controller.initial_state(np.zeros(1), np.zeros(1), rest)])
    t_eval = [np.linspace(0.0, 0.5, 501), np.linspace(0.5, 1.0, 501)]
    angles = []
    for segment, load in zip(t_eval, (0.0, 1.0), strict=True):
        sol = scipy.integrate.solve_ivp(
            rhs, (segment[0], segment[-1]), state, "Radau", t_eval=segment, args=(load,), rtol=1e-10, atol=1e-12
        )
        angles.append(sol.y[0])
        state = sol.y[:, -1]
    expected = pid_step_scenario(1.0, 0.5, 1.0, True, dt=1e-3, motor=DCMotor(J=0.015))
    np.testing.assert_allclose(np.concatenate([angles[0], angles[1][1:]]), expected.angle, atol=1e-6)


def test_joint_pid_starts_bumplessly_and_reflects_the_rotor(robot) -> None:
    controller = IndependentJointPID(robot)
    np.testing.assert_allclose(controller.armature, [1e4, 100.0, 1e4, 100.0, 100.0])
    np.testing.assert_allclose(controller.viscous_friction, [1e5, 1e3, 1e5, 1e3, 1e3])
    plant_params = controller.plant_params(REFERENCE)
    plant = hybrid5dof.load(plant_params)
    np.testing.assert_allclose(plant.model.armature, controller.armature)
    reference = fixed(Q_CENTRE)(0.0)
    x0 = controller.initial_state(Q_CENTRE, np.zeros(5), reference)
    assert x0.shape == (controller.n_states,) == (20,)
    tau, x_dot = controller.output(0.0, Q_CENTRE, np.zeros(5), reference, x0)
    np.testing.assert_allclose(x_dot, 0.0, atol=1e-9)
    np.testing.assert_allclose(plant.forward_dynamics(Q_CENTRE, np.zeros(5), tau), 0.0, atol=1e-9)
    assert IndependentJointPID(robot, prefilter=False).n_states == 15


# -- rejections -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda r: ComputedTorque(r, kp=-1.0), r"kp\[0\] = -1.0 is invalid: gains must be finite and > 0"),
        (lambda r: ComputedTorque(r, kp=True), r"kp must be a number or a sequence of 5 numbers, got True"),
        (lambda r: ComputedTorque(r, kd="10"), r"kd must be a number or a sequence of 5 numbers, got '10'"),
        (lambda r: ComputedTorque(r, kd=[1.0, 2.0]), r"kd must be a scalar or have shape \(5,\).*got shape \(2,\)"),
        (lambda r: ComputedTorque(r, kp=[25, 25, math.nan, 25, 25]), r"kp\[2\] = nan is invalid"),
        (lambda r: ComputedTorque(r, kp="stiff"), r"kp must be a number or a sequence of 5 numbers, got 'stiff'"),
        (lambda r: PDGravity(r, kp=1.0, kd=0.0), r"kd\[0\] = 0.0 is invalid"),
        (lambda r: SlidingMode(r, boundary=math.inf), r"boundary\[0\] = inf is invalid"),
        (lambda r: SlidingMode(r, model_error=-0.1), r"model_error\[0\] = -0.1 is invalid: .* ≥ 0"),
        (lambda r: IndependentJointPID(r, gear_ratio=[1, 2, 3]), r"gear_ratio must be a scalar or have shape \(5,\)"),
        (lambda r: ComputedTorque(None), r"ComputedTorque needs a robot model \(a hybrid5dof.Robot.*got NoneType"),
        (lambda r: PDGravity(r.params, 1.0, 1.0), r"PDGravity needs a robot model .*got Params"),
        (lambda r: SlidingMode("robot"), r"SlidingMode needs a robot model .*got str 'robot'"),
        (lambda r: IndependentJointPID(None), r"IndependentJointPID needs a robot model"),
        (lambda r: IndependentJointPID(r, motor="maxon"), r"motor must be a hybrid5dof.control.DCMotor, got str"),
        (lambda r: IndependentJointPID(r, pid=REPORT_MOTOR), r"pid must be a hybrid5dof.control.PIDGains, got DCMotor"),
        # any truthy value used to switch the prefilter on: "no" included
        (lambda r: IndependentJointPID(r, prefilter="no"), r"prefilter must be True or False, got 'no'"),
        (lambda r: IndependentJointPID(r, preload_gravity=0), r"preload_gravity must be True or False, got 0"),
    ],
)
def test_bad_gains_are_rejected(robot, make, match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        make(robot)


HOLD = Sample(Q_CENTRE, np.zeros(5), np.zeros(5))


class NoAcceleration(NamedTuple):
    q: np.ndarray
    qd: np.ndarray


@pytest.mark.parametrize("controller_type", [ComputedTorque, SlidingMode, lambda r: PDGravity(r, 1.0, 1.0)])
@pytest.mark.parametrize(
    ("q", "v", "reference", "match"),
    [
        (np.zeros(4), np.zeros(5), HOLD, r"q must have shape \(5,\), got shape \(4,\)"),
        (Q_CENTRE, np.full(5, math.nan), HOLD, r"v must be finite"),
        (Q_CENTRE, np.zeros(5), Sample(Q_CENTRE, np.zeros(3), np.zeros(5)), r"reference.qd must have shape \(5,\)"),
        (Q_CENTRE, np.zeros(5), NoAcceleration(Q_CENTRE, np.zeros(5)), r"NoAcceleration has no 'qdd'"),
    ],
)
def test_bad_states_and_references_are_rejected(robot, controller_type, q, v, reference, match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        controller_type(robot).output(0.0, q, v, reference, np.zeros(0))


def test_joint_pid_rejects_a_wrong_state_size(robot) -> None:
    controller = IndependentJointPID(robot)
    with pytest.raises(InvalidInput, match=r"x \(controller state\) must have shape \(20,\), got shape \(15,\)"):
        controller.output(0.0, Q_CENTRE, np.zeros(5), fixed(Q_CENTRE)(0.0), np.zeros(15))


@given(kp=st.floats(0.1, 100.0), kd=st.floats(0.1, 100.0))
def test_describe_reports_the_gains(robot, kp: float, kd: float) -> None:
    assert ComputedTorque(robot, kp=kp, kd=kd).describe() == {"name": "computed torque", "kp": kp, "kd": kd}


def test_computed_torque_tracks_the_saddle_exactly_with_an_exact_model(robot) -> None:
    # The package's own trajectory samples (hybrid5dof.trajectory.JointSample) drive it directly.
    from hybrid5dof import trajectory

    saddle = trajectory.saddle()
    start = saddle.joint(0.0)
    assert isinstance(start, trajectory.JointSample)
    t, qs, _ = rk4(robot, ComputedTorque(robot), saddle.joint, start.q, start.qd, 0.3, 1e-3)
    errors = np.array([saddle.joint(tk).q - q for tk, q in zip(t, qs, strict=True)])
    assert np.abs(errors).max() < 1e-8


def test_helper_methods_check_their_inputs(robot) -> None:
    reference = fixed(Q_CENTRE)(0.0)
    with pytest.raises(InvalidInput, match=r"q must have shape \(5,\), got shape \(3,\)"):
        SlidingMode(robot).sliding_variable(np.zeros(3), np.zeros(5), reference)
    pid = IndependentJointPID(robot)
    with pytest.raises(InvalidInput, match=r"x \(controller state\) must have shape \(20,\), got shape \(3,\)"):
        pid.voltages(Q_CENTRE, reference, np.zeros(3))
    with pytest.raises(InvalidInput, match=r"q must be finite"):
        pid.voltages(np.full(5, math.nan), reference, np.zeros(20))
    with pytest.raises(InvalidInput, match=r"the independent-joint PID's plant needs a robot model.*got str"):
        pid.plant_for("plant")
    with pytest.raises(InvalidInput, match=r"plant needs a robot model.*got NoneType"):
        pid.check_plant(None)


def test_joint_pid_voltage_is_the_pid_law_written_out(robot) -> None:
    """V = P e + I x_I + D N (e − x_D), e = r_f − G q, from the state layout [x_I, x_D, i, r_f]."""
    pid = IndependentJointPID(robot, gear_ratio=[1000.0, 100.0, 1000.0, 100.0, 100.0])
    x = np.linspace(-0.3, 0.4, 20)
    x_i, x_d, r_f = x[:5], x[5:10], x[15:]
    q = Q_CENTRE
    e = r_f - np.array([1000.0, 100.0, 1000.0, 100.0, 100.0]) * q
    expected = P * e + I * x_i + D * N * (e - x_d)
    np.testing.assert_allclose(pid.voltages(q, fixed(Q_CENTRE)(0.0), x), expected, rtol=1e-12)


@given(q=in_limit_q(), v=any_v(), qd=in_limit_q(), qd_dot=any_v(), qd_ddot=any_v(10.0))
def test_sliding_mode_closed_loop_is_the_slotine_li_law_written_out(robot, q, v, qd, qd_dot, qd_ddot) -> None:
    """Exact model: M ṡ + C s = −M Kd s − K sat(s/φ), K = ρ|M q̈r + C q̇r + g| + η diag M (signs and layer)."""
    lam, kd, rho, eta, phi = 4.0, 3.0, 0.3, 2.0, 0.05
    controller = SlidingMode(robot, lam=lam, kd=kd, model_error=rho, eta=eta, boundary=phi)
    tau, _ = controller.output(0.0, q, v, Sample(qd, qd_dot, qd_ddot), np.zeros(0))
    e, e_dot = q - qd, v - qd_dot
    s = e_dot + lam * e
    vr, ar = qd_dot - lam * e, qd_ddot - lam * e_dot
    M, C = robot.mass_matrix(q), robot.coriolis_matrix(q, v)
    K = rho * np.abs(M @ ar + C @ vr + robot.gravity(q)) + eta * np.diag(M)
    s_dot = (robot.forward_dynamics(q, v, tau) - qd_ddot) + lam * e_dot
    saturated = np.clip(s / phi, -1.0, 1.0)  # linear inside |s| < φ, ±1 outside
    np.testing.assert_allclose(M @ s_dot + C @ s, -M @ (kd * s) - K * saturated, rtol=1e-7, atol=1e-6)


@given(q=in_limit_q(), v=any_v(), qd=in_limit_q(), qd_dot=any_v(), qd_ddot=any_v(10.0))
def test_output_is_compute_on_checked_inputs(robot, q, v, qd, qd_dot, qd_ddot) -> None:
    """The checked entry converts (lists, any sample type) and hands compute the same numbers."""
    from hybrid5dof.trajectory import JointSample

    for controller in (ComputedTorque(robot), SlidingMode(robot), PDGravity(robot, 100.0, 10.0),
                       IndependentJointPID(robot)):
        x = np.linspace(-1.0, 1.0, controller.n_states)
        checked = controller.output(0.0, list(q), list(v), Sample(list(qd), list(qd_dot), list(qd_ddot)), list(x))
        bare = controller.compute(0.0, q, v, JointSample(qd, qd_dot, qd_ddot), x)
        for got, expected in zip(checked, bare, strict=True):
            np.testing.assert_array_equal(got, expected, err_msg=controller.name)
