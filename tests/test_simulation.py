"""simulate(): tracking with the exact model, error dynamics, robustness, integrator orders, rejections."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.errors import InfeasibleTrajectory, InvalidInput, SimulationDiverged
from hybrid5dof.machines.hybrid5dof import mass_perturbed
from hybrid5dof.simulation import simulate

Q_START = np.array([0.3, 0.2, 0.5, 0.1, -0.2])
Q_END = np.array([0.6, -0.3, 0.8, 0.7, 0.4])


class PlainPD(control.Controller):
    """Test-side controller: joint PD around the reference plus the model's gravity (nonlinear loop)."""

    n_states = 0
    name = "test PD"

    def __init__(self, robot: hybrid5dof.Robot, kp: np.ndarray, kd: np.ndarray) -> None:
        self.robot, self.kp, self.kd, self.nv = robot, kp, kd, robot.nv

    def reset(self) -> None:
        pass

    def initial_state(self, q, v, reference):
        return np.zeros(0)

    def compute(self, t, q, v, reference, x):
        tau = self.kp * (reference.q - q) + self.kd * (reference.qd - v) + self.robot.gravity(q)
        return tau, np.zeros(0)

    def describe(self):
        return {"name": self.name}


class IntegralPD(PlainPD):
    """PD + integral action: one controller state per joint (x_dot = e)."""

    name = "test PID"

    def __init__(self, robot, kp, kd, ki):
        super().__init__(robot, kp, kd)
        self.ki = ki
        self.n_states = robot.nv

    def initial_state(self, q, v, reference):
        return np.zeros(self.n_states)

    def compute(self, t, q, v, reference, x):
        tau, _ = super().compute(t, q, v, reference, x)
        return tau + self.ki * x, reference.q - q


def inertia_scaled_pd(robot, wn: float = 6.0) -> PlainPD:
    inertia = np.diag(robot.mass_matrix(Q_START))
    return PlainPD(robot, wn**2 * inertia, 1.2 * wn * inertia)


# -- exact model: computed torque ------------------------------------------------------------
def test_computed_torque_tracks_the_full_saddle_exactly(robot):
    history = simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 1e-3)
    assert history.t[-1] == pytest.approx(12.0)
    assert np.max(np.abs(history.error)) < 1e-6
    summary = history.summary()
    assert summary["max_tool_error_m"] < 1e-6
    assert summary["steps"] == 12000


def test_initial_offset_decays_as_critically_damped_double_pole(robot):
    offset = 0.01  # m on the ram φ3
    q0 = trajectory.saddle().joint(0.0).q + np.array([0.0, 0.0, offset, 0.0, 0.0])
    history = simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 1e-3, duration=2.0, q0=q0)
    t = history.t
    expected = -offset * (1.0 + 5.0 * t) * np.exp(-5.0 * t)  # e = q_ref − q, from ë + 10ė + 25e = 0
    np.testing.assert_allclose(history.error[:, 2], expected, atol=1e-8)
    # the other joints never leave the reference: the error dynamics are decoupled
    assert np.max(np.abs(history.error[:, [0, 1, 3, 4]])) < 1e-7


def test_constant_disturbance_leaves_the_predicted_offset(robot):
    """ë + Kd ė + Kp e = −M⁻¹ d, so at rest e = −M⁻¹ d / Kp."""
    q = Q_START
    hold = trajectory.quintic(q, q, 1.0)
    push = np.array([0.0, 0.0, 50.0, 0.0, 0.0])
    history = simulate(robot, hold, control.ComputedTorque(robot), 1e-3, duration=4.0,
                       disturbance=lambda t, q, v: push)
    expected = -np.linalg.solve(robot.mass_matrix(history.q[-1]), push) / 25.0
    np.testing.assert_allclose(history.error[-1], expected, rtol=2e-3, atol=1e-7)


def test_mass_error_is_bounded_and_sliding_mode_does_better(robot):
    plant = hybrid5dof.load(mass_perturbed(robot.params, 0.2))
    saddle = trajectory.saddle()
    ct = simulate(robot, saddle, control.ComputedTorque(robot), 1e-3, duration=2.0, plant=plant)
    smc = simulate(robot, saddle, control.SlidingMode(robot), 1e-3, duration=2.0, plant=plant)
    ct_error, smc_error = ct.summary()["max_error_overall"], smc.summary()["max_error_overall"]
    assert 1e-3 < ct_error < 1.0  # a real, bounded error (≈0.5 rad on φ4, φ5; ≈9 cm at the tool)
    assert "perturbed" in ct.metadata["plant"]
    assert smc_error < 0.5 * ct_error
    assert smc.summary()["rms_tool_error_m"] < 0.5 * ct.summary()["rms_tool_error_m"]


def test_mass_perturbed_scales_the_moving_mass(params):
    heavier = mass_perturbed(params, 0.2)
    assert heavier.total_moving_mass == pytest.approx(1.2 * params.total_moving_mass)
    assert heavier.nut_block_mass == pytest.approx(1.2 * params.nut_block_mass)
    with pytest.raises(InvalidInput, match=r"mass error must be > -1"):
        mass_perturbed(params, -1.0)
    with pytest.raises(InvalidInput, match=r"params must be a hybrid5dof.Params \(e.g. robot.params\), got NoneType"):
        mass_perturbed(None, 0.2)


# -- integrators ---------------------------------------------------------------------------
def _final_state(robot, method: str, dt: float) -> np.ndarray:
    move = trajectory.quintic(Q_START, Q_END, 1.0)
    q0 = Q_START + np.array([0.02, -0.05, 0.03, 0.1, -0.1])
    history = simulate(robot, move, inertia_scaled_pd(robot), dt, integrator=method, q0=q0)
    return np.concatenate([history.q[-1], history.qd[-1]])


def test_rk4_converges_at_fourth_order(robot):
    reference = _final_state(robot, "rk4", 1.0 / 1600)
    errors = [np.max(np.abs(_final_state(robot, "rk4", dt) - reference)) for dt in (1.0 / 50, 1.0 / 100)]
    assert errors[0] > 1e-9  # far above rounding, so the ratio means something
    assert 12.0 < errors[0] / errors[1] < 20.0


def test_semi_implicit_euler_converges_at_first_order(robot):
    reference = _final_state(robot, "rk4", 1.0 / 1600)
    errors = [np.max(np.abs(_final_state(robot, "semi-implicit-euler", dt) - reference)) for dt in (1 / 200, 1 / 400)]
    assert 1.7 < errors[0] / errors[1] < 2.3


def test_controller_states_are_integrated(robot):
    """An integral state under a constant disturbance removes the offset, and x = ∫e dt."""
    hold = trajectory.quintic(Q_START, Q_START, 1.0)
    pd = inertia_scaled_pd(robot, wn=8.0)
    pid = IntegralPD(robot, pd.kp, pd.kd, 3.0 * pd.kp)
    push = np.array([30.0, 5.0, 40.0, 1.0, 1.0])
    history = simulate(robot, hold, pid, 1e-3, duration=6.0, disturbance=lambda t, q, v: push)
    assert np.max(np.abs(history.error[-1])) < 1e-4
    assert np.max(np.abs(history.error[history.t.size // 6])) > 1e-3  # it was displaced first


def test_sampled_control_holds_the_command(robot):
    saddle = trajectory.saddle()
    held = simulate(robot, saddle, control.ComputedTorque(robot), 1e-3, duration=0.4, control_period=4e-3)
    blocks = held.tau[:-1].reshape(-1, 4, robot.nv)
    np.testing.assert_array_equal(blocks, np.repeat(blocks[:, :1], 4, axis=1))
    assert not np.allclose(blocks[0, 0], blocks[1, 0])
    continuous = simulate(robot, saddle, control.ComputedTorque(robot), 1e-3, duration=0.4)
    assert held.summary()["max_error_overall"] > 100 * continuous.summary()["max_error_overall"]
    assert held.summary()["max_error_overall"] < 0.05
    assert held.metadata["control_period"] == pytest.approx(4e-3)


def test_closed_loop_plant_matches_the_serial_one_with_light_nuts(params):
    light = hybrid5dof.load(params.replace(nut_block_mass=1e-6))
    saddle = trajectory.saddle(light.params)
    ct = control.ComputedTorque(light)
    closed = simulate(light, saddle, ct, 1e-3, duration=0.3, closed_loop=True)
    assert closed.metadata["closed_loop"] is True
    assert np.max(np.abs(closed.error)) < 1e-5


# -- rejections ----------------------------------------------------------------------------
def test_infeasible_lissajous_is_refused_naming_joint_2(robot):
    with pytest.raises(InfeasibleTrajectory, match=r"(?s)(phi2|joint 2).*(0\.925|53)"):
        simulate(robot, trajectory.lissajous(), control.ComputedTorque(robot), 1e-3, duration=0.3)


def test_allow_limit_violations_runs_the_lissajous(robot):
    history = simulate(robot, trajectory.lissajous(), control.ComputedTorque(robot), 1e-3, duration=0.5,
                       allow_limit_violations=True)
    assert np.max(np.abs(history.q_ref[:, 1])) > robot.q_upper[1]
    assert np.max(np.abs(history.error)) < 1e-6
    # the ignored limit is on record: φ2 = −asin(0.4/0.45) = −62.7°, first at asin(0.8985…)/5 ≈ 0.223 s
    ignored = history.metadata["limit_violations"]
    assert any("joint 2 (phi2)" in line and "62.7" in line for line in ignored)
    assert "limit knowingly ignored: joint 2 (phi2)" in history.summary_text()


def test_divergence_raises_naming_time_and_joint(robot):
    move = trajectory.quintic(Q_START, Q_END, 1.0)
    absurd = control.ComputedTorque(robot, kp=1e7, kd=1e4)
    with pytest.raises(SimulationDiverged, match=r"t = [0-9.e+-]+ s: phi\d (position|velocity)"):
        simulate(robot, move, absurd, 0.01, integrator="semi-implicit-euler", q0=Q_START + 0.01)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"dt": 0.0}, r"dt must be > 0"),
        ({"dt": math.nan}, r"dt must be finite"),
        ({"integrator": "euler"}, r"integrator must be one of \['rk4', 'semi-implicit-euler'\], got 'euler'"),
        ({"duration": 0.0105}, r"duration = 0.0105 s must be a positive multiple of dt"),
        ({"control_period": 2.5e-3}, r"control_period = 0.0025 s must be a positive multiple of dt"),
        ({"q0": [0.0, 0.0]}, r"q0 must have shape \(5,\)"),
        ({"v0": [0.0, 0.0, math.inf, 0.0, 0.0]}, r"v0 must be finite"),
        ({"disturbance": 3.0}, r"disturbance must be callable"),
        ({"disturbance": lambda t, q, v: np.zeros(3)}, r"disturbance\(t, q, v\) must return shape \(5,\)"),
        ({"divergence_threshold": -1.0}, r"divergence_threshold must be > 0"),
        ({"closed_loop": "no"}, r"closed_loop must be True or False, got 'no'"),  # once ran the closed loop
        ({"allow_limit_violations": "no"}, r"allow_limit_violations must be True or False"),
        # the start is held to the limits like the reference (it once ran from φ1 = 5 m)
        ({"q0": [5.0, 0.0, 0.5, 0.0, 0.0]}, r"q0 puts joint phi1 at 5 m, outside its range \[-0.2, 1.8\] m"),
        ({"initial_offset": [0.0, 0.0, -1.0, 0.0, 0.0]}, r"the start .*puts joint phi3 at -0.\d+ m, outside its range"),
    ],
)
def test_bad_arguments_are_rejected(robot, kwargs, message):
    options = {"dt": 1e-3, "duration": 0.02, **kwargs}
    dt = options.pop("dt")
    with pytest.raises(InvalidInput, match=message):
        simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), dt, **options)


def test_a_start_outside_the_limits_runs_when_allowed(robot):
    history = simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 1e-3, duration=0.02,
                       initial_offset=[0.0, 0.0, -1.0, 0.0, 0.0], allow_limit_violations=True)
    assert history.q[0, 2] < 0.0


def test_plant_with_other_joints_is_rejected(robot):
    ur5 = pytest.importorskip("hybrid5dof.example_robots")
    other = ur5.load_example("ur5") if hasattr(ur5, "load_example") else None
    if other is None:
        pytest.skip("no example robot loader")
    with pytest.raises(InvalidInput, match=r"plant joints .* differ from the robot's"):
        simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 1e-3, duration=0.02, plant=other)


# -- recorded quantities against independent formulas ---------------------------------------
def test_screw_records_and_tool_poses(robot, params):
    history = simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 1e-3, duration=0.3)
    phi1, phi2 = history.q[:, 0], history.q[:, 1]
    half = 0.5 * params.L3 * np.tan(phi2)
    np.testing.assert_allclose(history.X, np.column_stack([phi1 - half, phi1 + half]), atol=1e-12)
    tau1, tau2 = history.tau[:, 0], history.tau[:, 1]
    f1 = 0.5 * tau1 - tau2 * np.cos(phi2) ** 2 / params.L3
    f2 = 0.5 * tau1 + tau2 * np.cos(phi2) ** 2 / params.L3
    np.testing.assert_allclose(history.F, np.column_stack([f1, f2]), rtol=1e-10, atol=1e-8)
    for k in (0, 150, 300):
        np.testing.assert_allclose(history.tool_pose[k], robot.fk(history.q[k]).homogeneous, atol=1e-12)
    np.testing.assert_allclose(history.tool_ref, trajectory.saddle().task(history.t).p, atol=0)
    # recorded accelerations are the plant's: a central difference of the velocity (O(h²) error),
    # and, the tracking being exact, the trajectory's analytic acceleration
    fd = (history.qd[2:] - history.qd[:-2]) / (2e-3)
    np.testing.assert_allclose(history.qdd[1:-1], fd, rtol=1e-3, atol=5e-3)
    np.testing.assert_allclose(history.qdd, history.qdd_ref, atol=1e-5)


# -- what a duck-typed controller or a disturbance returns is checked --------------------------
class ReturnsThis(control.Controller):
    """Test-side duck controller returning gravity-holding efforts, or what ``out(t, q)`` gives."""

    name = "probe"

    def __init__(self, robot, out=None, x_dot=None, n_states: int = 0) -> None:
        self.robot, self.out, self.n_states, self.nv = robot, out, n_states, robot.nv
        self.x_dot = np.zeros(n_states) if x_dot is None else x_dot

    def reset(self) -> None:
        pass

    def initial_state(self, q, v, reference):
        return np.zeros(self.n_states)

    def compute(self, t, q, v, reference, x):
        tau = self.robot.gravity(q) if self.out is None else self.out(t, q)
        return tau, self.x_dot


HOLD = trajectory.quintic(Q_START, Q_START, 0.05)


@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit-euler"])
@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        # a (1,) or scalar x_dot used to broadcast into all 3 states without a word
        ({"x_dot": np.ones(1), "n_states": 3}, r"x_dot returned by the probe's compute.*must have shape \(3,\), "
                                               r"got shape \(1,\)"),
        ({"x_dot": 1.0, "n_states": 3}, r"x_dot .* must have shape \(3,\), got shape \(\)"),
        ({"out": lambda t, q: 1.0}, r"at t = 0 s: tau returned by the probe's compute.*shape \(5,\), got shape \(\)"),
        ({"out": lambda t, q: np.ones(3)}, r"tau returned by the probe's compute.*shape \(5,\), got shape \(3,\)"),
        ({"out": lambda t, q: np.full(5, np.nan)}, r"at t = 0 s: tau .* must be finite"),
    ],
)
def test_a_controllers_bad_result_is_refused_naming_it(robot, integrator, kwargs, message):
    # the simulator checks the first result, at the start state, then calls compute unchecked
    with pytest.raises(InvalidInput, match=message):
        simulate(robot, HOLD, ReturnsThis(robot, **kwargs), 1e-3, integrator=integrator)
    with pytest.raises(InvalidInput, match=message):  # the sampled (general) loop too
        simulate(robot, HOLD, ReturnsThis(robot, **kwargs), 1e-3, integrator=integrator, control_period=2e-3)


@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit-euler"])
@pytest.mark.parametrize("control_period", [None, 2e-3])
def test_a_controller_turning_non_finite_later_is_a_divergence_naming_the_effort(robot, integrator, control_period):
    # Euler records the effort at t = 0.05 s; RK4's last stage of the step to 0.05 s poisons that state
    late_nan = ReturnsThis(robot, out=lambda t, q: np.full(5, np.nan if t > 0.0495 else 0.0))
    cause = (r"phi1 velocity = nan" if integrator == "rk4" and control_period is None else
             r"the effort of phi1 = nan \(non-finite, returned by the controller from a finite state\)")
    with pytest.raises(SimulationDiverged, match=r"at t = 0.05 s: " + cause):
        simulate(robot, HOLD, late_nan, 1e-3, integrator=integrator, control_period=control_period)


@pytest.mark.parametrize("integrator", ["rk4", "semi-implicit-euler"])
def test_a_non_finite_disturbance_is_refused_even_at_the_last_instant(robot, integrator):
    # Euler evaluates the plant at t = duration only to record q̈ there: that row used to hold NaN
    late_nan = lambda t, q, v: np.full(5, np.nan if t > 0.0495 else 0.0)  # noqa: E731
    with pytest.raises(InvalidInput, match=r"disturbance\(t, q, v\) must return finite efforts .* at t = 0.05 s"):
        simulate(robot, HOLD, ReturnsThis(robot), 1e-3, integrator=integrator, disturbance=late_nan)


@pytest.mark.parametrize("control_period", [None, 1e-3])
def test_an_overflowing_last_acceleration_is_a_divergence_not_a_nan_in_the_history(robot, control_period):
    def kick(t, q):  # finite, but φ5's ≈0.4 kg·m² turns 1e308 N·m into an infinite acceleration
        tau = robot.gravity(q)
        tau[4] = 1e308 if t > 0.0495 else tau[4]
        return tau

    with pytest.raises(SimulationDiverged, match=r"t = 0.05 s: the acceleration of phi\d = (nan|inf|-inf)"):
        simulate(robot, HOLD, ReturnsThis(robot, out=kick), 1e-3, integrator="semi-implicit-euler",
                 control_period=control_period)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ((None, HOLD, "ct"), r"robot \(a hybrid5dof.Robot\) must have model, .*; NoneType None has no model"),
        (("robot", None, "ct"), r"trajectory must have joint, duration, name; NoneType None has no joint"),
        (("robot", HOLD, None), r"controller must be a hybrid5dof.control.Controller \(subclass it and implement "
                                r"compute\(t, q, v, reference, x\) -> \(tau, x_dot\)\); got NoneType None"),
    ],
)
def test_wrong_objects_are_refused_naming_the_argument(robot, arguments, message):
    ct = control.ComputedTorque(robot)
    real = [robot if a == "robot" else ct if a == "ct" else a for a in arguments]
    with pytest.raises(InvalidInput, match=message):
        simulate(*real, 1e-3)
    with pytest.raises(InvalidInput, match=r"plant \(a hybrid5dof.Robot\) must have model, nv, joint_names; str"):
        simulate(robot, HOLD, ct, 1e-3, plant="heavy")


def test_a_trajectory_duration_off_the_grid_names_its_source_and_the_nearest_multiples(robot):
    odd = trajectory.quintic(Q_START, Q_START, 0.0105)
    with pytest.raises(InvalidInput, match=r"duration = 0.0105 s \(the trajectory's duration\) must be a positive "
                                           r"multiple of dt = 0.001 s: pass duration = 0.01 or 0.011 s"):
        simulate(robot, odd, control.ComputedTorque(robot), 1e-3)
    with pytest.raises(InvalidInput, match=r"duration = 0.05 s \(the trajectory's duration\) .* pass duration = 1 s"):
        simulate(robot, HOLD, control.ComputedTorque(robot), 1.0)


class ClockStates(ReturnsThis):
    """States ẋ = [t³, −a x₂], x(0) = [0, 1]; τ = g(q) + [0, 0, 0, x₁, x₂] shows them in the History."""

    name = "clock"
    decay = 20.0

    def __init__(self, robot) -> None:
        super().__init__(robot, n_states=2)

    def initial_state(self, q, v, reference):
        return np.array([0.0, 1.0])

    def compute(self, t, q, v, reference, x):
        tau = self.robot.gravity(q)
        tau[3:] += x
        return tau, np.array([t**3, -self.decay * x[1]])


def _observed_states(robot, history) -> np.ndarray:
    gravity = np.array([robot.gravity(q) for q in history.q])
    return history.tau[:, 3:] - gravity[:, 3:]


def test_controller_states_follow_each_schemes_own_recursion(robot):
    """RK4 is Simpson's rule on t³ (exact: x₁ = t⁴/4) and multiplies x₂ by R(−a·dt) per step, R the
    degree-4 Taylor polynomial of exp; Euler gives x₁ = dt⁴ (k(k−1)/2)², x₂ = (1 − a·dt)^k; a sampled
    controller does Euler once per period T and holds the result (and the effort) in between."""
    dt, a = 1e-3, ClockStates.decay
    k = np.arange(51)
    z = -a * dt
    r4 = 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24
    cases = {
        ("rk4", None): (k * dt) ** 4 / 4, ("semi-implicit-euler", None): dt**4 * (k * (k - 1) / 2) ** 2,
    }
    expected_x2 = {("rk4", None): r4**k, ("semi-implicit-euler", None): (1 + z) ** k}
    n = k // 5  # control instants every T = 5 dt, held in between
    for method in ("rk4", "semi-implicit-euler"):
        cases[(method, 5e-3)] = (5 * dt) ** 4 * (n * (n - 1) / 2) ** 2
        expected_x2[(method, 5e-3)] = (1 - a * 5 * dt) ** n
    for (method, period), x1 in cases.items():
        history = simulate(robot, HOLD, ClockStates(robot), dt, integrator=method, control_period=period)
        rows = slice(None) if period is None else slice(None, None, 5)  # τ held: g(q) moved on since
        observed = _observed_states(robot, history)[rows]
        np.testing.assert_allclose(observed[:, 0], x1[rows], rtol=1e-9, atol=1e-14, err_msg=f"{method}, {period}")
        np.testing.assert_allclose(observed[:, 1], expected_x2[(method, period)][rows], rtol=1e-12, atol=1e-12,
                                   err_msg=f"{method}, {period}")
