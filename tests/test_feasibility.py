"""Tests of hybrid5dof.feasibility against hand-derived figures of the report's paths."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import hybrid5dof
from hybrid5dof import feasibility, trajectory
from hybrid5dof.errors import InfeasibleTrajectory, InvalidInput
from hybrid5dof.example_robots import load_example
from hybrid5dof.machines.hybrid5dof.closed_loop import load_closed_loop
from hybrid5dof.machines.hybrid5dof.kinematics import forward

G = 9.80665
OMEGA = 10.0 * math.pi / 3.0  # saddle x frequency [rad/s]
PHI2_LIMIT = math.radians(53.0)


@pytest.fixture(scope="module")
def lissajous_report(robot):
    return feasibility.check(robot, trajectory.lissajous())


@pytest.fixture(scope="module")
def saddle_report(robot):
    return feasibility.check(robot, trajectory.saddle())


def first_grid_time_after(t_star: float, dt: float) -> float:
    return math.floor(t_star / dt + 1.0) * dt


def test_lissajous_is_infeasible_on_joint_2(lissajous_report):
    report = lissajous_report
    assert not report.feasible
    assert {v.joint for v in report.violations} == {"phi2"}
    assert {v.kind for v in report.violations} == {"position"}
    # By hand: φ2 = −asin(x/L1), x = 0.4 sin 5t ⇒ |φ2| ≤ asin(0.4/0.45) = 62.73°.
    peak = math.asin(0.4 / 0.45)
    first = report.violations[0]
    assert first.number == 2 and first.revolute
    assert abs(first.value) == pytest.approx(peak, abs=1e-6)
    assert math.degrees(abs(first.value)) == pytest.approx(62.7, abs=0.05)
    assert abs(first.limit) == pytest.approx(PHI2_LIMIT)
    assert first.excess == pytest.approx(peak - PHI2_LIMIT, abs=1e-6)
    # φ2 < −53° first when 0.4 sin 5t > L1 sin 53°: t* = asin(0.45 sin 53° / 0.4)/5 ≈ 0.2231 s.
    t_star = math.asin(0.45 * math.sin(PHI2_LIMIT) / 0.4) / 5.0
    assert first.first_time == pytest.approx(first_grid_time_after(t_star, 1e-3), abs=1e-12)
    assert first.value < 0.0 and first.limit < 0.0
    # φ2 > +53° first after half a period of sin 5t: t = (π + asin(...))/5.
    upper = next(v for v in report.violations if v.limit > 0)
    assert upper.first_time == pytest.approx(first_grid_time_after(math.pi / 5.0 + t_star, 1e-3), abs=1e-12)


def test_lissajous_message_names_the_joint(lissajous_report):
    with pytest.raises(InfeasibleTrajectory, match=r"joint 2 \(phi2\) reaches -62\.7° < limit -53\.0° first at "
                                                     r"t = 0\.224 s \(excess 9\.7°\)"):
        lissajous_report.raise_if_infeasible()
    assert "INFEASIBLE (2 violations)" in lissajous_report.summary()


def test_lissajous_peaks_match_hand_derivatives(lissajous_report):
    r = lissajous_report
    # φ3 = −L0 − z: |φ̇3| = |ż| ≤ 2.4 m/s, |φ̈3| ≤ 14.4 m/s²; ranges 1.8 − 1.085 ± 0.4.
    assert r.peak_velocity[2] == pytest.approx(2.4, rel=1e-6)
    assert r.peak_acceleration[2] == pytest.approx(14.4, rel=1e-4)
    assert (r.q_min[2], r.q_max[2]) == pytest.approx((0.315, 1.115), abs=1e-6)
    assert r.peak_velocity[4] == 0.0 and r.q_min[3] == pytest.approx(-r.q_max[1])


def test_saddle_is_feasible_and_screws_stay_in_stroke(saddle_report, params):
    report = saddle_report
    assert report.feasible and report.violations == ()
    report.raise_if_infeasible()
    # Hand IK on the same grid: φ2 = −asin(x/L1), φ1 = −y − L1 cos φ2, X1,2 = φ1 ∓ (L3/2) tan φ2.
    t = np.linspace(0.0, 12.0, 12001)
    x, y = 0.35 * np.sin(OMEGA * t), -0.1 * t - 0.4
    phi2 = -np.arcsin(x / params.L1)
    phi1 = -y - params.L1 * np.cos(phi2)
    X = np.column_stack([phi1 - 0.5 * params.L3 * np.tan(phi2), phi1 + 0.5 * params.L3 * np.tan(phi2)])
    np.testing.assert_allclose(report.screw_min, X.min(axis=0), atol=1e-9)
    np.testing.assert_allclose(report.screw_max, X.max(axis=0), atol=1e-9)
    lo, hi = params.screw_stroke
    assert report.screw_stroke == (lo, hi)
    assert lo < report.screw_min.min() and report.screw_max.max() < hi
    assert math.degrees(report.q_max[1]) == pytest.approx(math.degrees(math.asin(0.35 / 0.45)), abs=1e-3)
    assert report.screw_force_source == "virtual_work"


def test_saddle_peak_tool_acceleration(saddle_report):
    """SPEC §5 says "≈ 4 g": that is the lateral (x) peak 0.35 ω² = 3.91 g. With the z term of the
    saddle, |a| peaks at 6.0 g where sin ωt = ±1 (ẍ = ∓0.35 ω², z̈ = 0.35² ω²/0.3 + 0.025)."""
    lateral = 0.35 * OMEGA**2
    assert lateral / G == pytest.approx(4.0, abs=0.1)
    vertical = 0.35**2 * OMEGA**2 / 0.3 + 0.01 * 2.0 / 0.8
    expected = math.hypot(lateral, vertical)
    assert saddle_report.peak_tool_acceleration == pytest.approx(expected, rel=1e-6)
    assert saddle_report.peak_tool_acceleration_g == pytest.approx(6.01, abs=0.01)
    assert saddle_report.peak_tool_acceleration_time == pytest.approx(0.15, abs=1e-9)  # first sin ωt = 1
    assert saddle_report.peak_acceleration[2] == pytest.approx(vertical, rel=1e-6)  # |φ̈3| = |z̈|


def test_peak_efforts_equal_a_loop_of_serial_inverse_dynamics(robot):
    path = trajectory.saddle()
    report = feasibility.check(robot, path, dt=0.05)
    q, v, a = path.joint(path.times(0.05))
    tau = np.array([robot.inverse_dynamics(*state) for state in zip(q, v, a, strict=True)])
    np.testing.assert_allclose(report.peak_effort, np.abs(tau).max(axis=0), rtol=1e-12)
    assert report.samples == 241


def test_closed_loop_forces_equal_virtual_work_without_nut_mass(params):
    light = params.replace(nut_block_mass=0.0)
    robot = hybrid5dof.load(light)
    path = trajectory.saddle()
    plain = feasibility.check(robot, path, dt=0.02)
    looped = feasibility.check(robot, path, dt=0.02, closed_loop=load_closed_loop(light))
    assert looped.screw_force_source == "closed_loop"
    np.testing.assert_allclose(looped.peak_screw_force, plain.peak_screw_force, rtol=1e-6)
    heavy = feasibility.check(hybrid5dof.load(params), path, dt=0.02, closed_loop=load_closed_loop(params))
    assert np.all(heavy.peak_screw_force != plain.peak_screw_force)  # the nuts' 2.5 kg each show up


def test_velocity_and_effort_limits_are_ratios_unless_given(robot, params):
    move = trajectory.quintic([0.0, 0.0, 0.5, 0.0, 0.0], [1.0, 0.0, 0.5, 0.0, 0.0], 2.0)
    relaxed = feasibility.check(robot, move)
    assert relaxed.feasible and relaxed.limits_enforced == (False, False)
    peak = 15.0 / 8.0 * 1.0 / 2.0  # quintic peak speed, by hand
    assert relaxed.peak_velocity[0] == pytest.approx(peak, rel=1e-6)
    assert relaxed.velocity_ratio[0] == pytest.approx(peak / params.velocity_limits[0], rel=1e-6)
    strict = feasibility.check(robot, move, velocity_limits=[0.5, 1, 1, 1, 1])
    (violation,) = strict.violations
    assert (violation.joint, violation.kind, violation.limit) == ("phi1", "velocity", 0.5)
    assert violation.value == pytest.approx(peak, rel=1e-6)
    # First time: 30 τ²(1 − τ)² · (1 m)/(2 s) = 0.5 m/s, root in (0, ½) by bisection.
    lo, hi = 0.0, 0.5
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if 15.0 * mid**2 * (1 - mid) ** 2 < 0.5 else (lo, mid)
    assert violation.first_time == pytest.approx(first_grid_time_after(2.0 * lo, 1e-3), abs=1e-9)
    with pytest.raises(InfeasibleTrajectory, match=r"joint 1 \(phi1\) speed reaches 0\.9375 m/s > limit 0\.5 m/s"):
        strict.raise_if_infeasible()
    tiny = feasibility.check(robot, move, effort_limits=[1.0] * 5)
    assert {v.kind for v in tiny.violations} == {"effort"} and tiny.limits_enforced == (False, True)
    assert feasibility.check(robot, move, velocity_limits="nominal").limits_enforced == (True, False)


def test_stroke_and_position_violations_beyond_the_rails(robot, params):
    move = trajectory.quintic([0.0, 0.0, 0.5, 0.0, 0.0], [2.5, 0.0, 0.5, 0.0, 0.0], 2.0)
    report = feasibility.check(robot, move)
    kinds = {(v.joint, v.kind) for v in report.violations}
    assert kinds == {("phi1", "position"), ("X1", "stroke"), ("X2", "stroke")}
    stroke = next(v for v in report.violations if v.joint == "X1")
    assert stroke.value == pytest.approx(2.5) and stroke.limit == params.screw_stroke[1]
    # φ2 = 0 ⇒ X = φ1 = 2.5 s(t); X > 2.08 first where the quintic s(τ) = 2.08/2.5.
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if 10 * mid**3 - 15 * mid**4 + 6 * mid**5 < 2.08 / 2.5 else (lo, mid)
    assert stroke.first_time == pytest.approx(first_grid_time_after(2.0 * lo, 1e-3), abs=1e-9)
    assert "screw X1 reaches 2.5 m > stroke end 2.08 m" in stroke.message()


def test_singular_turntable_angle_is_reported(robot):
    move = trajectory.quintic([0.5, 0.0, 0.5, 0.0, 0.0], [0.5, 1.6, 0.5, 0.0, 0.0], 1.0)
    report = feasibility.check(robot, move, dt=0.01)
    # Near 90° tan φ2 blows up, so the nuts also run off their strokes before the singularity.
    assert {(v.joint, v.kind) for v in report.violations} == {
        ("phi2", "position"), ("phi2", "singularity"), ("X1", "stroke"), ("X2", "stroke")}
    assert "singular at 89.9°" in next(v for v in report.violations if v.kind == "singularity").message()


def test_joint_trajectory_tool_acceleration_equals_finite_differences_of_fk(robot, params):
    move = trajectory.quintic([0.2, -0.3, 0.4, 0.0, 0.0], [0.9, 0.6, 0.9, 1.0, 2.0], 1.5)
    report = feasibility.check(robot, move, dt=1e-3)
    t, h = np.linspace(0.0, 1.5, 1501), 1e-4
    p = [forward(move.joint(s).q, params)[:, :3, 3] for s in (t - h, t, t + h)]
    accel = np.linalg.norm((p[0] - 2.0 * p[1] + p[2]) / h**2, axis=1)
    assert report.peak_tool_acceleration == pytest.approx(accel.max(), rel=1e-4)


def test_generic_robot_without_screws():
    ur5 = load_example("ur5", with_geometry=False)
    move = trajectory.quintic(np.zeros(6), np.full(6, 1.0), 1.0)
    report = feasibility.check(ur5, move, dt=0.01)
    assert report.feasible and report.extras == {} and not report.extra_lines  # no machine, no extras
    with pytest.raises(AttributeError, match="screw_min"):
        report.screw_min  # noqa: B018
    np.testing.assert_allclose(report.velocity_limits, np.asarray(ur5.model.velocityLimit))
    assert report.revolute == (True,) * 6
    assert "screw" not in report.summary()


def test_report_is_json_able(lissajous_report):
    data = json.loads(json.dumps(lissajous_report.to_dict()))
    assert data["feasible"] is False and data["trajectory"] == "lissajous"
    assert data["q_upper"][3] is None  # +inf (φ4 unlimited) becomes null
    assert data["violations"][0]["joint"] == "phi2" and "62.7°" in data["violations"][0]["message"]
    assert data["screw_stroke"] == [-0.48, 2.08]


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"dt": 0.0}, r"dt must be > 0 s, got 0.0"),
    ({"velocity_limits": [1.0, 2.0]}, r"velocity_limits must hold 5 positive values"),
    ({"effort_limits": [1.0, -2.0, 1.0, 1.0, 1.0]}, r"effort_limits must hold 5 positive values"),
    ({"velocity_limits": "hard"}, r"velocity_limits must be None, 'nominal' or 5 positive values, got 'hard'"),
    ({"effort_limits": ["a"] * 5}, r"effort_limits must be None, 'nominal' or 5 positive values, got \['a'"),
])
def test_bad_arguments_are_rejected(robot, kwargs, match):
    with pytest.raises(InvalidInput, match=match):
        feasibility.check(robot, trajectory.quintic(np.zeros(5), np.full(5, 0.1), 1.0), **kwargs)


def test_mismatched_robot_and_trajectory_are_rejected(robot):
    with pytest.raises(InvalidInput, match=r"trajectory has nq = 2 but the robot has nq = 5"):
        feasibility.check(robot, trajectory.quintic([0.0, 0.0], [1.0, 1.0], 1.0))
    with pytest.raises(InvalidInput, match=r"feasibility.check needs a hybrid5dof.Robot .*got str"):
        feasibility.check("robot", trajectory.saddle())  # type: ignore[arg-type]
    with pytest.raises(InvalidInput, match=r"trajectory must be a hybrid5dof.trajectory.Trajectory, got list"):
        feasibility.check(robot, [0.0])  # type: ignore[arg-type]
