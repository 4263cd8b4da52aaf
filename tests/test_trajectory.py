"""Tests of hybrid5dof.trajectory against SPEC §5 formulas, finite differences, FK and Jacobians."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hybrid5dof import trajectory as traj
from hybrid5dof.errors import InvalidInput, SingularConfiguration, UnreachablePose
from hybrid5dof.machines.hybrid5dof.kinematics import forward

_finite = {"allow_nan": False, "allow_infinity": False}


# -- SPEC §5 formulas, written here in the report's mm and converted to m --------------------
def saddle_mm(t: np.ndarray) -> np.ndarray:
    x = 350.0 * np.sin(10.0 * np.pi / 3.0 * t)
    y = -100.0 * t - 400.0
    z = -(x**2 / 150.0 - (y + 1000.0) ** 2 / 200.0) / 4.0 - 2000.0
    return np.column_stack([x, y, z])


def lissajous_mm(t: np.ndarray) -> np.ndarray:
    x, y, z = 400.0 * np.sin(5.0 * t), 400.0 * np.cos(5.0 * t) - 1500.0, 400.0 * np.sin(6.0 * t) - 1800.0
    return np.column_stack([x, y, z])


REPORT_PATHS = [(traj.saddle, saddle_mm, 12.0), (traj.lissajous, lissajous_mm, 10.0)]


def central_difference(f, t: np.ndarray, h: float) -> np.ndarray:
    return (f(t + h) - f(t - h)) / (2.0 * h)


def orientation_psi0_phi5_0() -> np.ndarray:
    """SPEC §4 R at ψ = 0, φ5 = 0 (s5 = 0, c5 = 1): columns by hand."""
    return np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


@pytest.mark.parametrize(("make", "formula", "duration"), REPORT_PATHS)
def test_report_paths_match_spec_formulas(make, formula, duration):
    path = make()
    assert path.duration == duration and path.psi == 0.0 and path.phi5 == 0.0 and path.nq == 5
    t = np.linspace(-1.0, duration + 1.0, 301)  # formula paths keep their formula outside [0, T]
    np.testing.assert_allclose(path.task(t).p, formula(t) * 1e-3, rtol=0, atol=1e-12)
    np.testing.assert_allclose(path.task(3.3).p, formula(np.array([3.3]))[0] * 1e-3, rtol=0, atol=1e-12)


@pytest.mark.parametrize(("make", "formula", "duration"), REPORT_PATHS)
def test_report_path_rates_equal_finite_differences(make, formula, duration):
    path = make()
    t = np.linspace(0.05, duration - 0.05, 233)
    h = 1e-5
    sample = path.task(t)
    np.testing.assert_allclose(sample.v, central_difference(lambda s: formula(s) * 1e-3, t, h), atol=1e-6)
    np.testing.assert_allclose(sample.a, central_difference(lambda s: path.task(s).v, t, h), atol=1e-5)
    joint = path.joint(t)
    np.testing.assert_allclose(joint.qd, central_difference(lambda s: path.joint(s).q, t, h), atol=1e-5)
    np.testing.assert_allclose(joint.qdd, central_difference(lambda s: path.joint(s).qd, t, h), atol=1e-4)


@pytest.mark.parametrize(("make", "formula", "duration"), REPORT_PATHS)
def test_forward_kinematics_of_joint_path_is_task_path(make, formula, duration, params):
    path = make()
    t = path.times(1e-2)
    T = forward(path.joint(t).q, params)
    np.testing.assert_allclose(T[:, :3, 3], path.task(t).p, rtol=0, atol=1e-12)
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(orientation_psi0_phi5_0(), (t.size, 3, 3)), atol=1e-12)


@pytest.mark.parametrize(("make", "formula", "duration"), REPORT_PATHS)
def test_joint_rates_satisfy_pinocchio_jacobian_and_acceleration(make, formula, duration, robot):
    path = make()
    t = np.linspace(0.0, duration, 41)
    joint, task = path.joint(t), path.task(t)
    model, data = robot.model, robot.model.createData()
    frame = model.getFrameId("tool")
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for k in range(t.size):
        J0 = robot.jacobian(joint.q[k])
        np.testing.assert_allclose(J0 @ joint.qd[k], np.r_[task.v[k], 0.0, 0.0, 0.0], atol=1e-10)
        pin.forwardKinematics(model, data, joint.q[k], joint.qd[k], joint.qdd[k])
        pin.updateFramePlacements(model, data)
        accel = pin.getFrameClassicalAcceleration(model, data, frame, world)
        np.testing.assert_allclose(accel.linear, task.a[k], atol=1e-9)
        np.testing.assert_allclose(accel.angular, np.zeros(3), atol=1e-9)


def test_lissajous_needs_phi2_beyond_limit_and_saddle_does_not():
    t = np.linspace(0.0, 10.0, 100001)
    # Hand: φ2 = −asin(x/L1) with x = 0.4 sin 5t ⇒ max |φ2| = asin(0.4/0.45) = 62.73°.
    assert np.degrees(np.max(np.abs(traj.lissajous().joint(t).q[:, 1]))) == pytest.approx(
        math.degrees(math.asin(0.4 / 0.45)), abs=1e-6)
    assert np.degrees(np.max(np.abs(traj.saddle().joint(t * 1.2).q[:, 1]))) == pytest.approx(
        math.degrees(math.asin(0.35 / 0.45)), abs=1e-4)


def test_scalar_and_array_times_give_matching_shapes():
    path = traj.saddle()
    one, many = path.joint(2.5), path.joint(np.array([2.5, 3.0]))
    assert one.q.shape == (5,) and many.q.shape == (2, 5) and path.task(2.5).a.shape == (3,)
    np.testing.assert_array_equal(one.qdd, many.qdd[0])


def test_times_grid():
    t = traj.saddle().times(1e-3)
    assert t[0] == 0.0 and t[-1] == 12.0 and t.size == 12001
    np.testing.assert_allclose(np.diff(t), 1e-3, atol=1e-12)
    odd = traj.quintic([0.0], [1.0], 1.05).times(0.1)
    assert odd[-1] == 1.05 and odd[-2] == pytest.approx(1.0)
    for step in (5.0, 12.0, 100.0, 1e300):  # a step beyond the duration keeps t = 0 (it was replaced by the end)
        grid = traj.saddle().times(step)
        assert grid[0] == 0.0 and grid[-1] == 12.0 and np.all(np.diff(grid) > 0.0)


# -- joint-space moves -----------------------------------------------------------------------
@given(st.integers(1, 7).flatmap(lambda n: st.tuples(
    st.lists(st.floats(-3, 3, **_finite), min_size=n, max_size=n),
    st.lists(st.floats(-3, 3, **_finite), min_size=n, max_size=n))), st.floats(0.1, 10.0))
def test_quintic_boundary_conditions_and_peaks(ends, duration):
    q0, q1 = (np.array(e) for e in ends)
    move = traj.quintic(q0, q1, duration)
    edge = move.joint(np.array([-1.0, 0.0, duration, duration + 1.0]))
    np.testing.assert_allclose(edge.q, [q0, q0, q1, q1], atol=1e-12)
    np.testing.assert_allclose(edge.qd, 0.0, atol=1e-12)
    np.testing.assert_allclose(edge.qdd, 0.0, atol=1e-9)
    middle = move.joint(0.5 * duration)
    np.testing.assert_allclose(middle.q, 0.5 * (q0 + q1), atol=1e-12)
    np.testing.assert_allclose(middle.qd, 15.0 / 8.0 * (q1 - q0) / duration, atol=1e-12)  # peak speed, by hand


def test_quintic_rates_are_derivatives():
    move = traj.quintic([0.0, 1.0, -2.0], [1.0, -1.0, 0.5], 2.0)
    t = np.linspace(0.01, 1.99, 99)
    h = 1e-6
    np.testing.assert_allclose(move.joint(t).qd, central_difference(lambda s: move.joint(s).q, t, h), atol=1e-7)
    np.testing.assert_allclose(move.joint(t).qdd, central_difference(lambda s: move.joint(s).qd, t, h), atol=1e-6)


@given(st.integers(1, 6).flatmap(lambda n: st.tuples(*(st.lists(st.floats(lo, hi, **_finite), min_size=n, max_size=n)
                                                      for lo, hi in ((-2, 2), (-2, 2), (0.1, 5), (0.1, 20))))))
def test_trapezoid_respects_limits_and_is_time_optimal(data):
    q0, q1, v_max, a_max = (np.array(d) for d in data)
    move = traj.trapezoidal(q0, q1, v_max, a_max)
    distance = np.abs(q1 - q0)
    if move.duration == 0.0:
        assert np.all(distance == 0.0)
        return
    t = np.r_[-0.1, np.linspace(0.0, move.duration, 4001), move.duration + 0.1]
    s = move.joint(t)
    assert np.all(np.abs(s.qd) <= v_max * (1 + 1e-9) + 1e-12)
    assert np.all(np.abs(s.qdd) <= a_max * (1 + 1e-9) + 1e-12)
    end = move.joint(np.array([0.0, move.duration]))
    np.testing.assert_allclose(end.q, [q0, q1], atol=1e-12)
    np.testing.assert_allclose(end.qd, 0.0, atol=1e-12)
    assert np.all(np.isfinite(s.q)) and np.all(np.isfinite(s.qdd))
    if move.duration <= traj.MIN_DURATION:  # a move below ~1e-19 m is stretched to MIN_DURATION
        return
    # Some joint reaches its speed or acceleration limit (otherwise the move could be faster).
    usage = max(float(np.max(np.abs(s.qd) / v_max)), float(np.max(np.abs(s.qdd) / a_max)))
    assert usage == pytest.approx(1.0, rel=1e-6)
    # Shortest synchronised profile, by brute force over the common ramp time tb: for a given tb
    # the least T has D_i ≤ v_i (T − tb), D_i ≤ a_i tb (T − tb) and tb ≤ T − tb.
    blends = move.duration * np.geomspace(1e-4, 1.0, 200001)  # relative step 5e-5
    least = blends + np.maximum.reduce([np.full_like(blends, np.max(distance / v_max)),
                                        np.max(distance / a_max) / blends, blends])
    assert move.duration <= least.min() * (1 + 1e-9)
    assert move.duration >= least.min() * (1 - 1e-3)
    if distance.size == 1:  # one joint: the textbook minimum time
        d, v, a = distance[0], v_max[0], a_max[0]
        expected = d / v + v / a if d >= v * v / a else 2.0 * math.sqrt(d / a)
        assert move.duration == pytest.approx(expected, rel=1e-12)


def test_trapezoid_cruises_and_turns_triangular_when_short():
    long_move = traj.trapezoidal([0.0], [2.0], 1.0, 2.0)  # ramps 0.5 s, cruise 1.5 s at 1 m/s
    assert long_move.duration == pytest.approx(2.5)
    np.testing.assert_allclose(long_move.joint(np.array([0.25, 1.0, 2.25])).qd[:, 0], [0.5, 1.0, 0.5])
    short = traj.trapezoidal([0.0], [0.1], 1.0, 2.0)  # D < v²/a: triangle, T = 2√(D/a)
    assert short.duration == pytest.approx(2.0 * math.sqrt(0.05))
    assert short.joint(0.5 * short.duration).qd[0] == pytest.approx(math.sqrt(0.1 * 2.0))  # √(D a) < v_max
    t = np.linspace(0.0, short.duration, 2001)
    np.testing.assert_allclose(np.diff(short.joint(t).q[:, 0]), short.joint(t[:-1] + 0.5 * np.diff(t)).qd[:, 0]
                               * np.diff(t), atol=1e-9)


@pytest.mark.parametrize("kind", ["cubic", "quintic"])
def test_spline_interpolates_with_c2_continuity_and_rests(kind):
    times = np.array([0.5, 1.0, 2.5, 3.0, 4.2])
    rng = np.random.default_rng(3)
    points = rng.uniform(-1.0, 1.0, size=(5, 3))
    spline = traj.waypoint_spline(times, points, kind=kind)
    assert spline.duration == 4.2 and spline.nq == 3
    np.testing.assert_allclose(spline.joint(times).q, points, atol=1e-12)
    eps = 1e-7
    left, right = spline.joint(times[1:-1] - eps), spline.joint(times[1:-1] + eps)
    for a, b in zip(left, right, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-4)
    ends = spline.joint(np.array([0.0, 0.5, 4.2, 5.0]))
    np.testing.assert_allclose(ends.q, [points[0], points[0], points[-1], points[-1]], atol=1e-12)
    np.testing.assert_allclose(ends.qd, 0.0, atol=1e-12)
    if kind == "quintic":
        np.testing.assert_allclose(ends.qdd, 0.0, atol=1e-9)
    t = np.linspace(0.6, 4.1, 71) + 0.0037  # off the knots, where the third derivative jumps
    h = 1e-6
    np.testing.assert_allclose(spline.joint(t).qd, central_difference(lambda s: spline.joint(s).q, t, h), atol=1e-6)
    np.testing.assert_allclose(spline.joint(t).qdd, central_difference(lambda s: spline.joint(s).qd, t, h), atol=1e-5)


# -- Cartesian line and circle ---------------------------------------------------------------
@pytest.mark.parametrize("profile", ["quintic", "cubic", "septic", "trapezoidal"])
def test_line_is_straight_rest_to_rest(profile, params):
    p0, p1 = np.array([0.1, -0.8, -1.4]), np.array([-0.3, -1.2, -1.9])
    path = traj.line(p0, p1, 2.0, profile=profile)
    t = np.linspace(0.0, 2.0, 201)
    task = path.task(t)
    np.testing.assert_allclose(task.p[[0, -1]], [p0, p1], atol=1e-12)
    np.testing.assert_allclose(task.v[[0, -1]], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(task.p - p0, p1 - p0), 0.0, atol=1e-12)
    np.testing.assert_allclose(forward(path.joint(t).q, params)[:, :3, 3], task.p, atol=1e-12)
    tt = np.linspace(0.013, 1.987, 77)
    h = 1e-6
    np.testing.assert_allclose(path.task(tt).v, central_difference(lambda s: path.task(s).p, tt, h), atol=1e-7)
    np.testing.assert_allclose(path.task(tt).a, central_difference(lambda s: path.task(s).v, tt, h), atol=1e-5)
    np.testing.assert_allclose(path.joint(tt).qdd, central_difference(lambda s: path.joint(s).qd, tt, h), atol=1e-5)


def test_circle_stays_on_its_circle(params):
    centre, normal = np.array([0.0, -1.0, -1.6]), np.array([1.0, 0.0, 1.0])
    path = traj.circle(centre, 0.2, 3.0, normal=normal)
    n = normal / np.linalg.norm(normal)
    t = np.linspace(0.0, 3.0, 301)
    p = path.task(t).p
    np.testing.assert_allclose(np.linalg.norm(p - centre, axis=1), 0.2, atol=1e-12)
    np.testing.assert_allclose((p - centre) @ n, 0.0, atol=1e-12)
    # Start: the in-plane projection of base x, scaled to the radius.
    u = np.array([1.0, 0.0, 0.0]) - n[0] * n
    np.testing.assert_allclose(p[0], centre + 0.2 * u / np.linalg.norm(u), atol=1e-12)
    np.testing.assert_allclose(p[-1], p[0], atol=1e-12)
    tt = np.linspace(0.02, 2.98, 61)
    h = 1e-6
    np.testing.assert_allclose(path.task(tt).a, central_difference(lambda s: path.task(s).v, tt, h), atol=1e-5)
    np.testing.assert_allclose(path.joint(tt).qd, central_difference(lambda s: path.joint(s).q, tt, h), atol=1e-6)
    np.testing.assert_allclose(forward(path.joint(t).q, params)[:, :3, 3], p, atol=1e-12)


# -- rejections ------------------------------------------------------------------------------
def test_unreachable_paths_are_rejected_with_the_time():
    with pytest.raises(UnreachablePose, match=r"t = 1\.\d+ s .*\|px\| = 0\.45\d* m > L1 = 0\.45 m"):
        traj.line([0.0, -1.0, -1.5], [0.6, -1.0, -1.5], 2.0)
    with pytest.raises(UnreachablePose, match=r"out of reach"):
        traj.circle([0.3, -1.0, -1.5], 0.2, 2.0)
    with pytest.raises(SingularConfiguration, match=r"φ2 = ±90°"):
        traj.line([0.45, -1.0, -1.5], [0.45, -1.2, -1.5], 1.0)


@pytest.mark.parametrize(("call", "match"), [
    (lambda: traj.saddle().joint(np.array([[0.0, 1.0]])), r"shape \(N,\), got shape \(1, 2\)"),
    (lambda: traj.saddle().task(float("nan")), r"t must be finite"),
    (lambda: traj.saddle().times(0.0), r"dt must be > 0 s, got 0.0"),
    (lambda: traj.quintic([0.0, 1.0], [1.0], 1.0), r"q1 must have shape \(2,\)"),
    (lambda: traj.quintic([0.0], [1.0], 0.0), r"duration > 0 s \(at least 1e-09 s\), got 0.0"),
    (lambda: traj.quintic([0.0], [np.inf], 1.0), r"q1 must be finite"),
    (lambda: traj.trapezoidal([0.0, 0.0], [1.0, 1.0], [1.0, -1.0], 1.0), r"v_max\[1\] must be > 0, got -1.0"),
    (lambda: traj.trapezoidal([0.0], [1.0], 1.0, 0.0), r"a_max\[0\] must be > 0"),
    (lambda: traj.waypoint_spline([0.0, 1.0, 1.0], [[0.0], [1.0], [2.0]]), r"strictly increasing; times\[2\]"),
    (lambda: traj.waypoint_spline([0.0, 1.0], [[0.0], [1.0], [2.0]]), r"waypoints must have shape \(2, nq\)"),
    (lambda: traj.waypoint_spline([-1.0, 1.0], [0.0, 1.0]), r"times\[0\] must be ≥ 0 s"),
    (lambda: traj.waypoint_spline([0.0, 1.0], [0.0, 1.0], kind="akima"), r"unknown spline kind 'akima'"),
    (lambda: traj.line([0, -1, -1.5], [0, -1.1, -1.5], 1.0, profile="bang"), r"unknown profile 'bang'"),
    (lambda: traj.circle([0, -1, -1.5], -0.1, 1.0), r"radius must be > 0 m, got -0.1"),
    (lambda: traj.circle([0, -1, -1.5], 0.1, 1.0, normal=[0, 0, 0]), r"normal must be a non-zero vector"),
    (lambda: traj.circle([0, -1, -1.5], 0.1, 1.0, start_direction=[0, 0, 2]), r"parallel to normal"),
    (lambda: traj.trapezoidal_scaling(1.0, 0.6), r"blend time must lie in \(0, duration/2\]"),
    (lambda: traj.quintic("ab", [0.0, 1.0], 1.0), r"q0 must be numeric, got 'ab'"),
    (lambda: traj.quintic([[0.0], [1.0, 2.0]], [0.0], 1.0), r"q0 must be numeric"),
    (lambda: traj.trapezoidal([0.0, 0.0], [1.0, 1.0], [1.0, "x"], 1.0), r"v_max must be numeric"),
    (lambda: traj.waypoint_spline("ab", [0.0, 1.0]), r"times must be numeric, got 'ab'"),
    (lambda: traj.waypoint_spline([0.0, 1.0], [[0.0], None]), r"waypoints must be numeric"),
    (lambda: traj.waypoint_spline([0.0, np.nan], [0.0, 1.0]), r"times must be finite"),
])
def test_bad_input_is_rejected(call, match):
    with pytest.raises(InvalidInput, match=match):
        call()


def test_scalar_endpoints_are_a_one_joint_move():
    move = traj.quintic(0.2, 1.2, 2.0)
    sample = move.joint(1.0)  # midpoint of a quintic: s = 1/2, ṡ = 15/8 / T
    np.testing.assert_allclose(sample.q, [0.7])
    np.testing.assert_allclose(sample.qd, [15.0 / 8.0 * 1.0 / 2.0])
    assert traj.trapezoidal(0.0, 2.0, 1.0, 1.0).duration == pytest.approx(3.0)  # 1 s ramps, 1 s cruise


def test_held_orientation_other_than_zero(robot, params):
    path = traj.line([0.1, -0.8, -1.4], [-0.2, -1.1, -1.7], 1.5, psi=0.7, phi5=0.3)
    t = np.linspace(0.0, 1.5, 31)
    joint = path.joint(t)
    np.testing.assert_allclose(joint.q[:, 1] + joint.q[:, 3], 0.7, atol=1e-15)  # ψ = φ2 + φ4 held
    np.testing.assert_allclose(joint.q[:, 4], 0.3, atol=0.0)
    # R depends on ψ and φ5 only (SPEC §4), so every sample has the pose of [0, 0, 0, ψ, φ5].
    R = forward(np.array([0.0, 0.0, 0.0, 0.7, 0.3]), params)[:3, :3]
    np.testing.assert_allclose(forward(joint.q, params)[:, :3, :3], np.broadcast_to(R, (t.size, 3, 3)), atol=1e-12)
    for k in range(0, t.size, 5):
        np.testing.assert_allclose(robot.jacobian(joint.q[k]) @ joint.qd[k], np.r_[path.task(t[k]).v, 0, 0, 0],
                                   atol=1e-10)
