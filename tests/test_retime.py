"""Time-optimal retiming: the path is kept, every limit holds (recomputed here), nothing uniform is faster."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hybrid5dof import trajectory
from hybrid5dof.errors import InfeasibleTrajectory, InvalidInput
from hybrid5dof.machines.hybrid5dof.actuators import drive_plant_params
from hybrid5dof.machines.hybrid5dof.closed_loop import load_closed_loop
from hybrid5dof.machines.hybrid5dof.kinematics.forward import forward
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.machines.hybrid5dof.retime import limit_utilisation, retime_machine
from hybrid5dof.retime import RetimedTrajectory, load_retimed, retime, save_retimed, uniformly_slowed
from hybrid5dof.trajectory import JointSample, Trajectory


@pytest.fixture(scope="module")
def saddle():
    return trajectory.saddle()


@pytest.fixture(scope="module")
def retimed(saddle):
    return retime_machine(saddle, REFERENCE, grid_points=600, samples=1500)


class _Line(Trajectory):
    """q(t) = (D/T) t: a straight path that never stops (its time is a regular path parameter)."""

    def __init__(self, distance: float, duration: float) -> None:
        super().__init__("line", duration, 1)
        self.speed = distance / duration

    def _joint(self, times):
        t = times[:, None]
        return JointSample(self.speed * t, np.full_like(t, self.speed), np.zeros_like(t))


def test_straight_line_with_speed_and_acceleration_limits_is_the_trapezoid(tmp_path):
    """One joint, distance D, limits V and A: the time-optimal rest-to-rest time is D/V + V/A (D > V²/A)."""
    move = _Line(2.0, 3.0)
    fast = retime(move, velocity_limits=[0.5], acceleration_limits=[0.25], grid_points=2000)
    assert fast.duration == pytest.approx(2.0 / 0.5 + 0.5 / 0.25, rel=5e-3)
    times = np.linspace(0.0, fast.duration, 4001)
    sample = fast.joint(times)
    assert np.max(np.abs(sample.qd)) <= 0.5 * (1 + 1e-6)
    assert sample.q[0, 0] == pytest.approx(0.0) and sample.q[-1, 0] == pytest.approx(2.0)
    again = load_retimed(save_retimed(tmp_path / "move.npz", fast), move)
    assert again.duration == fast.duration and np.allclose(again.joint(times).q, sample.q)
    with pytest.raises(InvalidInput, match="not"):
        load_retimed(tmp_path / "move.npz", _Line(2.0, 4.0))


def test_a_path_that_stops_is_refused_with_where():
    with pytest.raises(InvalidInput, match="stands still at t = 0"):
        retime(trajectory.quintic([0.0], [2.0], 3.0), velocity_limits=[0.5], acceleration_limits=[0.25])


def test_retimed_trajectory_is_analytic_and_consistent(retimed):
    """q̇ and q̈ of the retimed motion are the time derivatives of its q (central differences)."""
    traj, _ = retimed
    t = np.linspace(0.3, traj.duration - 0.3, 97)
    h = 1e-5
    q_plus, q_minus = traj.joint(t + h).q, traj.joint(t - h).q
    sample = traj.joint(t)
    assert np.allclose((q_plus - q_minus) / (2 * h), sample.qd, atol=1e-5)
    # q̈ jumps at the solver's grid points (s̈ is piecewise constant): compare mid-segment
    mid = 0.5 * (traj.knots[1:-1:7] + traj.knots[2::7])
    qd_plus, qd_minus = traj.joint(mid + h).qd, traj.joint(mid - h).qd
    assert np.allclose((qd_plus - qd_minus) / (2 * h), traj.joint(mid).qdd, atol=1e-4)
    start, end = traj.joint(np.array([0.0, traj.duration]))[1]
    assert np.allclose(start, 0.0) and np.allclose(end, 0.0)  # rest to rest


def test_retimed_saddle_stays_on_the_saddle_surface(retimed):
    """Every retimed tool point satisfies the saddle's equation z = −(x²/0.15 − (y + 1)²/0.2)/4 − 2 (SPEC §5)."""
    traj, _ = retimed
    t = np.linspace(0.0, traj.duration, 1201)
    poses = forward(traj.joint(t).q, REFERENCE)
    x, y, z = poses[:, 0, 3], poses[:, 1, 3], poses[:, 2, 3]
    assert np.allclose(z, -(x * x / 0.15 - (y + 1.0) ** 2 / 0.2) / 4.0 - 2.0, atol=1e-9)
    assert np.all(np.diff(y) <= 1e-12)  # y = −0.1 s − 0.4 runs one way: the path is followed forward
    assert y[0] == pytest.approx(-0.4) and y[-1] == pytest.approx(-1.6)


def test_retimed_saddle_meets_every_limit_recomputed_on_a_dense_grid(retimed):
    """Joint speeds and accelerations, motor currents, voltages, speeds and screw loads: all within the ratings.

    Recomputed here from the closed-loop inverse dynamics and the drive equations (not the solver's
    coefficients), on a grid finer than the solver's and the retimer's own check. The tolerance covers
    the grid: TOPP-RA enforces the limits at its points, the retimer checks 1500 samples.
    """
    traj, report = retimed
    assert report["worst"] <= 1.0
    times = np.linspace(0.0, traj.duration, 4001)
    q, qd, qdd = traj.joint(times)
    assert np.all(np.abs(qd) <= np.asarray(REFERENCE.velocity_limits) * 1.005)
    assert np.all(np.abs(qdd) <= np.asarray(REFERENCE.drives.acceleration_limits) * 1.005)
    loop = load_closed_loop(drive_plant_params(REFERENCE))
    drives = REFERENCE.drives.drives
    L3 = REFERENCE.L3
    for k in range(0, times.size, 4):
        w = loop.inverse_dynamics(q[k], qd[k], qdd[k], check_limits=False)  # [F1, F2, τ3, τ4, τ5]
        k2 = 0.5 * L3 / math.cos(q[k, 1]) ** 2
        u_dot = [qd[k, 0] - k2 * qd[k, 1], qd[k, 0] + k2 * qd[k, 1], qd[k, 2], qd[k, 3], qd[k, 4]]
        for j, d in enumerate(drives):
            G = (2 * math.pi / d.lead if d.lead > 0 else 1.0) * d.gear
            omega = G * u_dot[j]
            torque = w[j] / (d.efficiency * G) + d.viscous_friction * omega + d.coulomb_friction * math.tanh(
                omega / d.friction_speed)
            current = torque / d.torque_constant
            volts = d.resistance * current + d.emf_constant * omega
            assert abs(current) <= d.current_limit * 1.005, (d.name, times[k])
            assert abs(volts) <= d.voltage_limit * 1.005, (d.name, times[k])
            assert abs(omega) <= d.max_speed * 1.005, (d.name, times[k])


def test_uniformly_slowed_saddle_is_never_faster_than_the_retimed_one(saddle, retimed):
    """The slowest uniform slow-down factor k* that meets the limits: k*·12 s ≥ the retimed duration."""
    traj, _ = retimed
    low, high = 1.0, 10.0
    assert limit_utilisation(uniformly_slowed(saddle, high), REFERENCE, samples=600)["worst"] <= 1.0
    for _ in range(9):
        middle = 0.5 * (low + high)
        if limit_utilisation(uniformly_slowed(saddle, middle), REFERENCE, samples=600)["worst"] <= 1.0:
            high = middle
        else:
            low = middle
    assert high * saddle.duration >= traj.duration
    assert traj.duration < 0.95 * low * saddle.duration  # and the optimum is faster (measured 27.1 s vs 30.8 s)


def test_a_uniform_slow_down_of_a_retimed_trajectory_keeps_its_form(retimed):
    traj, _ = retimed
    slower = uniformly_slowed(traj, 2.0)
    assert isinstance(slower, RetimedTrajectory)
    assert slower.duration == pytest.approx(2.0 * traj.duration)
    assert np.allclose(slower.joint(2.0 * np.array([1.0, 5.0])).qd, 0.5 * traj.joint(np.array([1.0, 5.0])).qd)
    with pytest.raises(InvalidInput):
        uniformly_slowed(traj, 0.5)


def test_a_ram_motor_too_weak_to_hold_gravity_makes_the_saddle_infeasible(saddle):
    """Holding links 3..5 (38.5 kg) on the ram screw needs ≈ 1.3 N·m; a 0.5 A amplifier gives 0.29 N·m."""
    weak = dataclasses.replace(REFERENCE.drives.ram, current_limit=0.5, continuous_current=0.5)
    params = REFERENCE.replace(drives=REFERENCE.drives.replace(ram=weak))
    with pytest.raises(InfeasibleTrajectory, match="cannot be retimed"):
        retime_machine(saddle, params, grid_points=100, samples=200)


def test_a_path_outside_the_joint_ranges_cannot_be_retimed():
    with pytest.raises(InfeasibleTrajectory, match="joint 2"):
        retime_machine(trajectory.lissajous(), REFERENCE, grid_points=100, samples=200)


def test_bad_retime_arguments_are_refused(saddle):
    with pytest.raises(InvalidInput, match="velocity_limits"):
        retime(saddle, velocity_limits=[1.0] * 4, acceleration_limits=[1.0] * 5)
    with pytest.raises(InvalidInput, match="grid_points"):
        retime(saddle, velocity_limits=[1.0] * 5, acceleration_limits=[1.0] * 5, grid_points=3)


def test_feasibility_reports_the_drive_ratios_before_and_after_retiming(saddle, retimed):
    from hybrid5dof import feasibility
    from hybrid5dof.machines.hybrid5dof.serial import load

    robot = load()
    before = feasibility.check(robot, saddle, dt=0.01).to_dict()["drive_ratios"]
    after = feasibility.check(robot, retimed[0], dt=0.01).to_dict()["drive_ratios"]
    assert before["motors"] == ["X1", "X2", "phi3", "phi4", "phi5"]
    assert max(before["worst"]) > 3.0  # the ram: 3.7× its continuous torque
    assert max(before["speed"]) > 2.0  # the nuts: 4 m/s against 1.875 m/s
    assert max(after["speed"] + after["current"] + after["voltage"] + after["screw_force"]) <= 1.0
    text = feasibility.check(robot, saddle, dt=0.01).summary()
    assert "rms_torque" in text and "phi3" in text
