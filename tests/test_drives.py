"""Drive models against closed forms; the actuator map against virtual work; saturation and anti-windup by hand."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import any_v, in_limit_q
from hypothesis import given
from hypothesis import strategies as st

from hybrid5dof.drives import DriveBank, pi_antiwindup, tune
from hybrid5dof.drives.cascade import current_loop
from hybrid5dof.errors import InvalidParameters
from hybrid5dof.machines.hybrid5dof.actuators import HybridActuators, drive_plant_params
from hybrid5dof.machines.hybrid5dof.drive_params import REFERENCE_DRIVES, DriveParams, screw_drive
from hybrid5dof.machines.hybrid5dof.params import REFERENCE, Params

SCREW = REFERENCE_DRIVES.x1


def _rk4(f, y, dt, steps):
    """A test-side fixed-step RK4 of ẏ = f(y), returning every state (steps + 1, n)."""
    out = [np.array(y, dtype=float)]
    for _ in range(steps):
        y = out[-1]
        k1 = f(y)
        k2 = f(y + 0.5 * dt * k1)
        k3 = f(y + 0.5 * dt * k2)
        k4 = f(y + dt * k3)
        out.append(y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4))
    return np.array(out)


# -- the motor ---------------------------------------------------------------------------------
def test_electrical_step_is_first_order_with_time_constant_l_over_r():
    """Locked rotor, voltage step V: i(t) = V/R (1 − exp(−t R/L)); at t = L/R it reaches 63.2 %."""
    d, volts = SCREW, 10.0
    tau_e = d.inductance / d.resistance  # 6.4 mH / 0.8 Ω = 8 ms
    assert d.electrical_time_constant == pytest.approx(8e-3)
    dt = tau_e / 200
    states = _rk4(lambda y: np.array([d.current_rate(volts, y[0], 0.0)]), [0.0], dt, 1000)
    t = dt * np.arange(states.shape[0])
    assert np.allclose(states[:, 0], volts / d.resistance * (1.0 - np.exp(-t / tau_e)), atol=1e-9)
    assert states[200, 0] == pytest.approx((1.0 - math.exp(-1.0)) * volts / d.resistance, rel=1e-9)


def _speed_step(d, volts, dt, steps):
    """Motor speed ω(t) under a voltage step, the rotor + screw alone (reflected to the nut), test-side RK4."""
    G = d.ratio

    def rate(y):  # y = [i, u̇]
        current, u_dot = y
        omega = G * u_dot
        return np.array([d.current_rate(volts, current, omega),
                         d.delivered_effort(current, omega) / d.reflected_inertia])

    states = _rk4(rate, [0.0, 0.0], dt, steps)
    return dt * np.arange(steps + 1), G * states[:, 1]


def test_speed_step_matches_the_closed_form_second_order_response():
    """ω/V = Kt/((L s + R)(J s + b) + Kt Ke): ω(t) = ω_ss [1 + (p2 e^{p1 t} − p1 e^{p2 t})/(p1 − p2)]."""
    d = dataclasses.replace(SCREW, coulomb_friction=0.0, efficiency=1.0)
    volts = 50.0
    J = d.rotor_inertia + d.transmission_inertia
    L, R, Kt, Ke, b = d.inductance, d.resistance, d.torque_constant, d.emf_constant, d.viscous_friction
    p1, p2 = np.roots([L * J, R * J + L * b, R * b + Kt * Ke]).astype(complex)
    omega_ss = volts * Kt / (R * b + Kt * Ke)
    t, omega = _speed_step(d, volts, 2e-5, 2500)
    exact = (omega_ss * (1 + (p2 * np.exp(p1 * t) - p1 * np.exp(p2 * t)) / (p1 - p2))).real
    assert np.allclose(omega, exact, rtol=1e-7, atol=1e-7 * omega_ss)


def test_mechanical_step_with_small_inductance_has_time_constant_jr_over_ktke_plus_rb():
    """L → 0, no Coulomb friction, η = 1: ω(t) → ω_ss (1 − exp(−t/τ_m)), τ_m = J R/(Kt Ke + R b)."""
    d = dataclasses.replace(SCREW, inductance=1e-5, coulomb_friction=0.0, efficiency=1.0)
    volts = 50.0
    J = d.rotor_inertia + d.transmission_inertia
    tau_m = J * d.resistance / (d.torque_constant * d.emf_constant + d.resistance * d.viscous_friction)
    assert d.mechanical_time_constant() == pytest.approx(tau_m, rel=1e-12)
    omega_ss = volts * d.torque_constant / (d.torque_constant * d.emf_constant + d.resistance * d.viscous_friction)
    dt = tau_m / 500
    t, omega = _speed_step(d, volts, dt, 3000)
    # L/R = 12.5 µs against τ_m ≈ 2.6 ms: the first-order curve holds to ~ (L/R)/τ_m ≈ 0.5 %
    assert np.allclose(omega, omega_ss * (1.0 - np.exp(-t / tau_m)), atol=1e-2 * omega_ss)
    assert omega[500] == pytest.approx((1.0 - math.exp(-1.0)) * omega_ss, rel=1e-2)


def test_torque_speed_envelope_by_hand():
    """T_max = Kt min(I_max, (V − Ke ω)/R): 19.2 N·m at rest, 0.64 (320 − 0.64·480)/0.8 = 10.24 N·m at 480 rad/s."""
    low, high = SCREW.torque_envelope(np.array([0.0, 480.0, -480.0]))
    assert high[0] == pytest.approx(19.2) and low[0] == pytest.approx(-19.2)
    assert high[1] == pytest.approx(0.64 * (320.0 - 0.64 * 480.0) / 0.8)
    assert low[1] == pytest.approx(-19.2)  # braking at speed: the back-EMF helps
    assert low[2] == pytest.approx(-high[1])
    assert SCREW.no_load_speed == pytest.approx(500.0)


def test_delivered_effort_and_motor_torque_are_inverse_and_match_hand_values():
    d = SCREW
    # 10 A at rest: η G Kt i = 0.9 · 2π/0.025 · 0.64 · 10, less no friction at ω = 0
    assert d.delivered_effort(10.0, 0.0) == pytest.approx(0.9 * 2 * math.pi / 0.025 * 6.4)
    w = np.array([-3000.0, 0.0, 1234.0])
    omega = np.array([-300.0, 5.0, 100.0])
    assert np.allclose(d.delivered_effort(d.current(d.motor_torque(w, omega)), omega), w)
    assert d.voltage(10.0, 100.0) == pytest.approx(0.8 * 10 + 0.64 * 100)


def test_reflected_inertia_of_the_screw_drives_by_hand():
    """(J_m + π ρ ℓ d⁴/32) (2π/lead)² with the catalogue numbers: ≈ 82.9 kg on each nut."""
    screw = math.pi * 7850 * 2.7 * 0.025**4 / 32
    assert SCREW.reflected_inertia == pytest.approx((5e-4 + screw) * (2 * math.pi / 0.025) ** 2)
    assert 80.0 < SCREW.reflected_inertia < 86.0
    assert REFERENCE_DRIVES.phi4.reflected_inertia == pytest.approx((3.7e-5 + 1e-5) * 50**2)
    assert drive_plant_params(REFERENCE).rotor_inertia[0] == pytest.approx(SCREW.reflected_inertia)


# -- validation ---------------------------------------------------------------------------------
@pytest.mark.parametrize("change", [
    {"resistance": 0.0}, {"inductance": -1e-3}, {"efficiency": 1.2}, {"efficiency": 0.0},
    {"continuous_current": 40.0}, {"lead": -0.01}, {"torque_constant": float("nan")}, {"coulomb_friction": -0.1},
    {"resistance": 40.0},  # R·I_cont = 400 V > 320 V: the amplifier could not drive the rated current
])
def test_bad_drive_numbers_are_refused(change):
    with pytest.raises(InvalidParameters):
        dataclasses.replace(SCREW, **change)


def test_drive_params_validation():
    with pytest.raises(InvalidParameters, match="same inertia"):
        DriveParams(x2=dataclasses.replace(screw_drive("X2"), rotor_inertia=1e-3))
    with pytest.raises(InvalidParameters, match="named"):
        DriveParams(x1=screw_drive("S1"))
    with pytest.raises(InvalidParameters, match="acceleration_limits"):
        DriveParams(acceleration_limits=(1.0, 1.0, 0.0, 1.0, 1.0))
    with pytest.raises(InvalidParameters, match="drives"):
        Params(drives="big motors")  # type: ignore[arg-type]
    changed = REFERENCE.replace(drives=REFERENCE_DRIVES.replace(acceleration_limits=(1, 2, 3, 4, 5)))
    assert changed.drives.acceleration_limits == (1.0, 2.0, 3.0, 4.0, 5.0)
    assert changed != REFERENCE and hash(changed) != hash(REFERENCE)


# -- the actuator map ------------------------------------------------------------------------------
@given(in_limit_q(), any_v(), any_v(scale=500.0))
def test_actuator_map_obeys_virtual_work(q, v, w):
    """w·u̇ = τ·q̇ with τ = Dᵀ w; actuator_efforts inverts joint_efforts; u̇ is the derivative of u."""
    act = HybridActuators(REFERENCE)
    u, ud = act.actuator_state(q, v)
    tau = act.joint_efforts(q, w)
    assert float(w @ ud) == pytest.approx(float(tau @ v), rel=1e-9, abs=1e-9)
    assert np.allclose(act.actuator_efforts(q, tau), w, rtol=1e-9, atol=1e-9)
    h = 1e-6
    up, _ = act.actuator_state(q + h * v, v)
    um, _ = act.actuator_state(q - h * v, v)
    assert np.allclose((up - um) / (2 * h), ud, rtol=1e-5, atol=1e-6)
    X1 = q[0] - 0.5 * REFERENCE.L3 * math.tan(q[1])  # SPEC §4
    assert u[0] == pytest.approx(X1) and u[1] == pytest.approx(2 * q[0] - X1)


@given(in_limit_q(), any_v(), any_v())
def test_actuator_acceleration_is_the_derivative_of_the_actuator_rate(q, v, a):
    act = HybridActuators(REFERENCE)
    _, _, udd = act.actuator_reference(q, v, a)
    h = 1e-6
    _, udp = act.actuator_state(q + h * v, v + h * a)
    _, udm = act.actuator_state(q - h * v, v - h * a)
    assert np.allclose((udp - udm) / (2 * h), udd[0], rtol=1e-5, atol=1e-5)


def test_holding_efforts_are_the_closed_loop_gravity():
    act = HybridActuators(REFERENCE)
    q = np.array([0.5, 0.2, 0.7, 0.3, -0.4])
    w = act.holding_efforts(q)
    # the ram carries links 3..5 against gravity: τ3 = −(m3 + m4 + m5) g (the ram moves along −z0)
    assert w[2] == pytest.approx(-sum(REFERENCE.link_masses[2:]) * REFERENCE.gravity, rel=1e-9)
    assert np.allclose(act.joint_efforts(q, w), act._loop.serial_model().gravity(q), atol=1e-8)


# -- saturation and anti-windup by hand --------------------------------------------------------------
def test_pi_back_calculation_settles_at_the_hand_computed_integrator():
    """kp = 2, ki = 10, k_aw = 5, limit 1, e = 1: x* = u_sat − kp e + ki e/k_aw = 1 − 2 + 2 = 1."""
    kp, ki, kaw, limit, e = 2.0, 10.0, 5.0, 1.0, 1.0

    def rate(x):
        return np.array([pi_antiwindup(e, x[0], kp, ki, kaw, limit)[2]])

    x = _rk4(rate, [0.0], 1e-3, 3000)[-1, 0]
    assert x == pytest.approx(1.0, abs=1e-5)
    out, unclipped, _ = pi_antiwindup(e, x, kp, ki, kaw, limit)
    assert out == 1.0 and unclipped == pytest.approx(3.0)
    # the error reverses to −0.5: u = −1 + 1 = 0, out of saturation at once
    out, unclipped, _ = pi_antiwindup(-0.5, x, kp, ki, kaw, limit)
    assert out == unclipped and abs(out) < 1e-5
    # without anti-windup the integrator winds up to ki·e·t = 30 after 3 s and would hold u at +1 long after
    wound = _rk4(lambda y: np.array([pi_antiwindup(e, y[0], kp, ki, 0.0, limit)[2]]), [0.0], 1e-3, 3000)[-1, 0]
    assert wound == pytest.approx(30.0)
    assert pi_antiwindup(-0.5, wound, kp, ki, 0.0, limit)[0] == 1.0


def _bank():
    return DriveBank.of([SCREW])


def test_current_loop_step_is_first_order_at_the_tuned_bandwidth():
    """Kpi = L ω_c, Kii = R ω_c cancel the electrical pole: i(t) = i* (1 − exp(−ω_c t)) at a locked rotor."""
    bank = _bank()
    gains = tune(bank, 0.0, (1000.0, 150.0, 30.0))
    target = np.array([5.0])

    def rate(y):
        _, _, xi_dot, di = current_loop(bank, gains, target, y[1:2], np.zeros(1), y[0:1])
        return np.concatenate([xi_dot, di])

    dt = 1e-5
    states = _rk4(rate, [0.0, 0.0], dt, 500)
    t = dt * np.arange(states.shape[0])
    assert np.allclose(states[:, 1], 5.0 * (1.0 - np.exp(-1000.0 * t)), atol=1e-6)
    assert gains.fastest_rate(bank) == pytest.approx(1000.0)


def test_current_loop_clips_the_voltage_and_then_rises_like_the_bare_armature():
    """A 30 A step needs Kpi·30 = 192 V at once plus R·i: clipped at 320 V only when R i + Kpi (i* − i) > 320."""
    bank = _bank()
    gains = tune(bank, 0.0, (1000.0, 150.0, 30.0))
    target = np.array([30.0])
    omega = np.array([400.0])  # at speed the back-EMF 256 V eats most of the 320 V
    voltages = []

    def rate(y):
        volts, _, xi_dot, di = current_loop(bank, gains, target, y[1:2], omega, y[0:1])
        voltages.append(float(volts[0]))
        return np.concatenate([xi_dot, di])

    dt = 1e-5
    states = _rk4(rate, [0.0, 0.0], dt, 3000)
    assert max(voltages) == pytest.approx(320.0) and max(voltages) <= 320.0
    # saturated from the start: L di/dt = 320 − R i − 256 → i(t) = (64/R)(1 − exp(−t R/L)) while clipped
    t = dt * np.arange(40)
    assert np.allclose(states[:40, 1], 64.0 / 0.8 * (1.0 - np.exp(-t / 8e-3)), rtol=1e-6, atol=1e-9)
    assert states[-1, 1] == pytest.approx(30.0, abs=0.05)  # within reach (80 A ≥ 30 A), it gets there


@given(st.floats(-200.0, 200.0), st.floats(-500.0, 500.0), st.floats(-100.0, 100.0), st.floats(-2e4, 2e4))
def test_commanded_voltage_never_exceeds_the_limit(target, omega, current, integral):
    bank = _bank()
    gains = tune(bank, 1e-3)
    volts, unclipped, _, _ = current_loop(bank, gains, np.array([target]), np.array([current]), np.array([omega]),
                                          np.array([integral]))
    assert abs(volts[0]) <= 320.0
    assert volts[0] == unclipped[0] or abs(volts[0]) == 320.0


# -- the cascade on the whole machine ---------------------------------------------------------------
def test_sampled_cascade_holds_its_commands_between_control_instants():
    """control_period = 2·dt: the logged drive signals change only at the control instants (zero-order hold)."""
    from hybrid5dof import trajectory
    from hybrid5dof.machines.hybrid5dof.drive_control import actuator_pid, drive_plant, record_drives
    from hybrid5dof.simulation import simulate

    plant = drive_plant(REFERENCE)
    saddle = trajectory.saddle()
    controller = actuator_pid(plant, saddle.joint(0.0).q)
    history = simulate(plant, saddle, controller, 5e-4, duration=0.1, closed_loop=True, control_period=1e-3)
    report = record_drives(history, controller)
    volts = history.channel("drive_voltage")
    assert np.array_equal(volts[1::2], volts[0:-1:2])  # held over each period
    assert not np.array_equal(volts[2::2], volts[0:-2:2])
    for motor in report:
        assert motor["peak_voltage_V"] <= motor["voltage_limit_V"]
        assert motor["peak_current_cmd_A"] <= motor["current_limit_A"]
    tau = history.tau
    assert np.array_equal(tau[1::2], tau[0:-1:2])


def test_the_drives_run_only_on_the_closed_loop_machine_with_their_inertia():
    """Once the cascade ran on the serial chain, or on a plant without the reflected rotor and screw inertia."""
    import hybrid5dof
    from hybrid5dof.errors import InvalidInput
    from hybrid5dof.machines.hybrid5dof import drive_control

    robot, path = hybrid5dof.load(), hybrid5dof.trajectory.saddle()
    cascade = drive_control.actuator_pid(robot, path.joint(0.0).q)
    with pytest.raises(InvalidInput, match="only the closed-loop machine has: run it with closed_loop=True"):
        hybrid5dof.simulate(robot, path, cascade, 1e-3, duration=0.02)
    with pytest.raises(InvalidInput, match="is not the drives' reflected inertia"):
        hybrid5dof.simulate(robot, path, cascade, 1e-3, duration=0.02, closed_loop=True, plant=robot)
    built = hybrid5dof.simulate(robot, path, cascade, 1e-3, duration=0.02, closed_loop=True)
    given = hybrid5dof.simulate(robot, path, cascade, 1e-3, duration=0.02, closed_loop=True,
                                plant=drive_control.drive_plant(robot.params))
    np.testing.assert_array_equal(built.q, given.q)  # plant=None builds the drive plant itself
