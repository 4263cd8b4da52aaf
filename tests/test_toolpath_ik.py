"""Joint motion along 5-axis tool paths: FK (Pinocchio) reproduces the path, continuity, the pole."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

import hybrid5dof
from hybrid5dof import feasibility
from hybrid5dof.errors import UnreachablePose
from hybrid5dof.machines.hybrid5dof.paths5x import dome_raster, saddle_normal
from hybrid5dof.machines.hybrid5dof.toolpath_check import pole_report
from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
from hybrid5dof.toolpath import LinearMove, MotionLimits, PartFrame, ProgramError, ToolPath, parse_apt
from tests.helpers import assert_no_jump

ORIGIN = np.array([0.0, -1.4, -1.6])
# tilts from the pole, crosses it while moving, leaves it in another direction (a φ4-only turn), ...
PROGRAM = """UNITS/MM
MULTAX/ON
FEDRAT/3000,MMPM
GOTO/0,0,10,0,0,1
GOTO/10,0,0,0,0,1
GOTO/20,0,0,0.1736482,0,0.9848078
GOTO/40,0,0,-0.1736482,0,0.9848078
GOTO/40,20,0,0,0.5,0.8660254
GOTO/40,20,0,0,0,1
GOTO/40,20,0,0.5,0,0.8660254
GOTO/60,30,-20,-0.3,0.4,0.8660254
FINI
"""


@pytest.fixture(scope="module")
def robot():
    return hybrid5dof.load()


@pytest.fixture(scope="module")
def program_trajectory():
    path = parse_apt(PROGRAM)
    return path, ToolPathTrajectory(path.timed(PartFrame(ORIGIN)))


def _fk(robot, q):
    poses = np.array([robot.fk(qi).homogeneous for qi in q])
    return poses[:, :3, 3], poses[:, :3, 2]


def _angle(a, b):
    return 2.0 * np.arcsin(np.clip(0.5 * np.linalg.norm(a - b, axis=1), 0.0, 1.0))


def test_fk_reproduces_every_programmed_point_and_axis(robot, program_trajectory):
    path, traj = program_trajectory
    ends = [p.end for p in traj.motion.pieces if p.kind != "dwell"]
    times = np.array([0.0] + ends)
    tip, axis = _fk(robot, traj.joint(times).q)
    np.testing.assert_allclose(tip, path.points + ORIGIN, atol=1e-9, rtol=0)
    assert _angle(axis, path.axes).max() <= 1e-9
    assert traj.dwells, "leaving the pole towards y after arriving from x needs a φ4-only turn"


def test_tip_stays_on_the_segments_and_axis_on_the_great_circles(robot, program_trajectory):
    path, traj = program_trajectory
    points, axes = path.points + ORIGIN, path.axes
    moves = [p for p in traj.motion.pieces if p.kind != "dwell"]
    for k, piece in enumerate(moves):
        t = np.linspace(piece.start, piece.end, 41)
        tip, axis = _fk(robot, traj.joint(t).q)
        a, b = points[k], points[k + 1]
        span = b - a
        along = np.clip((tip - a) @ span / max(span @ span, 1e-300), 0.0, 1.0)
        assert np.linalg.norm(tip - (a + along[:, None] * span), axis=1).max() <= 1e-9
        cross = np.cross(axes[k], axes[k + 1])
        if np.linalg.norm(cross) > 1e-9:
            assert np.abs(axis @ (cross / np.linalg.norm(cross))).max() <= 1e-9
            total = _angle(axes[k][None], axes[k + 1][None])[0]
            assert np.all(_angle(axis, axes[k][None]) + _angle(axis, axes[k + 1][None]) <= total + 1e-9)
        else:
            assert _angle(axis, axes[k][None]).max() <= 1e-9


def test_dwell_turns_phi4_only(robot, program_trajectory):
    _, traj = program_trajectory
    dwell = next(p for p in traj.motion.pieces if p.kind == "dwell")
    t = np.linspace(dwell.start, dwell.end, 101)
    sample = traj.joint(t)
    tip, axis = _fk(robot, sample.q)
    assert np.ptp(tip, axis=0).max() < 1e-12 and _angle(axis, axis[:1]).max() < 1e-12
    assert np.ptp(sample.q[:, :3], axis=0).max() < 1e-12 and np.ptp(sample.q[:, 4]) < 1e-12
    assert abs(sample.q[-1, 3] - sample.q[0, 3]) == pytest.approx(math.pi / 2, abs=1e-9)
    assert np.abs(sample.qd[:, 3]).max() <= traj.spin_speed * (1 + 1e-9)


def test_continuous_and_rates_match_differences(program_trajectory):
    _, traj = program_trajectory
    t = traj.times(1e-3)
    sample = traj.joint(t)
    # no jump anywhere: each step is bounded by the largest rate
    steps = np.abs(np.diff(sample.q, axis=0)).max(axis=0)
    assert np.all(steps <= np.abs(sample.qd).max(axis=0) * 1e-3 * 1.01 + 1e-12)
    h = 1e-6
    inner = t[1:-1]
    forward, backward = traj.joint(inner + h), traj.joint(inner - h)
    rate = np.abs(sample.qd).max(axis=0) + 1.0
    np.testing.assert_allclose((forward.q - backward.q) / (2 * h), sample.qd[1:-1], atol=1e-7 * rate.max())
    np.testing.assert_allclose((forward.qd - backward.qd) / (2 * h), sample.qdd[1:-1], atol=1e-4 * rate.max())


def _great_circle_program(miss: float, before: float = 0.3, after: float = 0.3) -> str:
    """A pure reorientation (tip still) whose axis great circle passes ``miss`` rad from the pole.

    The axis turns from ``before`` rad ahead of the closest point to ``after`` rad past it.
    """
    u = np.array([0.0, math.sin(miss), -math.cos(miss)])  # closest point to the pole (0, 0, -1)
    n = np.array([0.0, math.cos(miss), math.sin(miss)])
    w = np.cross(n, u)
    a0, a1 = math.cos(before) * u - math.sin(before) * w, math.cos(after) * u + math.sin(after) * w
    ijk0, ijk1 = (", ".join(f"{v:.12f}" for v in -a) for a in (a0, a1))
    return f"MULTAX/ON\nFEDRAT/1000\nGOTO/0,0,0,{ijk0}\nGOTO/0,0,0,{ijk1}\n"


def test_a_path_through_the_pole_is_carried_by_phi5(robot):
    traj = ToolPathTrajectory(parse_apt(_great_circle_program(0.0)).timed(PartFrame(ORIGIN)))
    t = traj.times(1e-4)
    sample = traj.joint(t)
    phi5, phi5_d = sample.q[:, 4], sample.qd[:, 4]
    assert phi5.min() < -0.2 and phi5.max() > 0.2  # φ5 changes sign: it carries the crossing
    # the axis stays in one vertical plane (its azimuth only flips at the pole), so ψ follows φ5 alone:
    # ψ = atan2(r sin φ5, (1 − cos φ5)/2) − azimuth, ψ̇ = (h r cos φ5 − r sin²φ5 / 2)/(r² sin²φ5 + h²) φ̇5
    r, h = math.sqrt(0.5), (1.0 - np.cos(phi5)) / 2.0
    off = np.abs(phi5) > 1e-3
    p5, h = phi5[off], h[off]
    coupling = (h * r * np.cos(p5) - r * np.sin(p5) ** 2 / 2.0) / (r * r * np.sin(p5) ** 2 + h * h)
    psi_d = sample.qd[:, 1] + sample.qd[:, 3]
    np.testing.assert_allclose(psi_d[off], coupling * phi5_d[off], atol=1e-9)
    assert np.abs(psi_d).max() <= 0.36 * np.abs(phi5_d).max()  # |dψ/dφ5| → 1/(2√2) at the pole
    psi = sample.q[:, 1] + sample.q[:, 3]
    assert np.abs(np.diff(psi)).max() <= np.abs(psi_d).max() * 1e-4 * 1.01  # no jump at the crossing
    _, axis = _fk(robot, sample.q[::50])
    assert _angle(axis, traj.tool_axis(t[::50])).max() <= 1e-9


def test_near_the_pole_phi4_speed_is_reported_with_its_rating(robot):
    miss = 0.01
    traj = ToolPathTrajectory(parse_apt(_great_circle_program(miss)).timed(PartFrame(ORIGIN)))
    report = pole_report(traj, dt=1e-4)
    # at the closest approach the axis moves across the meridian at the cruise 1.5 rad/s: ψ̇ = ω / sin(miss)
    expected = MotionLimits().angular_speed / math.sin(miss)
    assert report.peak_phi4_speed == pytest.approx(expected, rel=2e-3)
    assert report.closest_angle == pytest.approx(miss, abs=1e-6)
    assert report.phi4_rating == robot.params.velocity_limits[3] and report.ratio > 1.0
    assert "EXCEEDS" in report.message()
    sample = traj.joint(traj.times(1e-4))
    assert np.abs(np.diff(sample.q[:, 3])).max() <= expected * 1e-4 * 1.01  # fast but continuous
    check = feasibility.check(robot, traj, dt=1e-4)
    assert check.velocity_ratio[3] == pytest.approx(report.ratio, rel=1e-9)


def test_unreachable_axes_and_points_are_refused():
    with pytest.raises(UnreachablePose, match="upward"):
        ToolPathTrajectory(parse_apt("MULTAX/ON\nFEDRAT/100\nGOTO/0,0,0,0,0,1\nGOTO/0,0,0,0.8,0,-0.6\n")
                           .timed(PartFrame(ORIGIN)))
    with pytest.raises(UnreachablePose, match="out of reach"):
        ToolPathTrajectory(parse_apt("FEDRAT/1000\nGOTO/0,0,0\nGOTO/600,0,0\n").timed(PartFrame(ORIGIN)))


def test_dome_raster_is_feasible_and_on_the_sphere(robot):
    motion = dome_raster(duration=30.0)
    traj = ToolPathTrajectory(motion)
    report = feasibility.check(robot, traj, dt=0.01)
    assert report.feasible and np.all(report.velocity_ratio <= 1.0)
    t = np.linspace(0.0, 30.0, 301)
    sample = traj.joint(t)
    tip, axis = _fk(robot, sample.q)
    centre, radius = np.array([0.0, -1.0, -2.2]), 0.25
    np.testing.assert_allclose(np.linalg.norm(tip - centre, axis=1), radius, atol=1e-9)
    assert _angle(axis, -(tip - centre) / radius).max() <= 1e-9
    mid = traj.joint(np.linspace(14.5, 15.5, 1001)).q[:, 4]
    assert mid.min() < 0.0 < mid.max()  # the top (the pole) is crossed at T/2 on φ5


def test_saddle_with_the_tool_normal_is_feasible(robot):
    traj = ToolPathTrajectory(saddle_normal())
    report = feasibility.check(robot, traj, dt=0.02)
    assert report.feasible and np.all(report.velocity_ratio <= 1.0)
    t = np.linspace(0.0, traj.duration, 401)
    tip, axis = _fk(robot, traj.joint(t).q)
    x, y = tip[:, 0], tip[:, 1]
    np.testing.assert_allclose(tip[:, 2], -(x * x / 0.15 - (y + 1) ** 2 / 0.2) / 4 - 2, atol=1e-9)
    normal = np.column_stack([-x / 0.3, (y + 1) / 0.4, -np.ones_like(x)])
    assert _angle(axis, normal / np.linalg.norm(normal, axis=1)[:, None]).max() <= 1e-9


_TILT = st.floats(0.0, 1.2)
_AZIMUTH = st.floats(-math.pi, math.pi)
_OFFSET = st.floats(-0.1, 0.1)


@settings(max_examples=25)
@given(st.lists(st.tuples(_OFFSET, _OFFSET, _OFFSET, _TILT, _AZIMUTH), min_size=2, max_size=4),
       st.sampled_from([1, -1]))
# found by hypothesis: an axis 5e-13 rad off the pole (printed as 1e-12 by the program) must count as
# on the pole, else leaving it towards another azimuth swings φ4 by 1 rad in 2 ms
@example([(0.0, 0.0, 0.0, 5.402307083948244e-13, 0.0), (0.0, 0.0, 0.0, 1.0, 1.0)], 1)
def test_random_programs_are_reproduced_by_the_fk(robot, points, branch):
    """Any reachable 5-axis program: FK of the reference hits every point and axis, with no jump."""
    lines = ["MULTAX/ON", "FEDRAT/6000,MMPM"]
    for x, y, z, tilt, azimuth in points:
        ijk = (math.sin(tilt) * math.cos(azimuth), math.sin(tilt) * math.sin(azimuth), math.cos(tilt))
        lines.append(f"GOTO/{x * 1e3:.6f},{y * 1e3:.6f},{z * 1e3:.6f},{ijk[0]:.12f},{ijk[1]:.12f},{ijk[2]:.12f}")
    try:
        path = parse_apt("\n".join(lines))
    except ProgramError:  # coincident points: no motion, or a 180° axis flip
        assume(False)
    traj = ToolPathTrajectory(path.timed(PartFrame(ORIGIN)), branch=branch)
    times = np.array([0.0] + [p.end for p in traj.motion.pieces if p.kind != "dwell"])
    tip, axis = _fk(robot, traj.joint(times).q)
    np.testing.assert_allclose(tip, path.points + ORIGIN, atol=1e-9, rtol=0)
    assert _angle(axis, path.axes).max() <= 1e-9
    assert_no_jump(traj)


# found by hypothesis: the walk once took the small φ5 jump of a crossing here, flipping φ4 by ≈ π
def test_a_near_miss_of_the_pole_stays_continuous(robot):
    lines = ["MULTAX/ON", "FEDRAT/6000,MMPM"]
    for tilt, azimuth in ((1.0, 2.625), (0.015625, -0.5)):
        ijk = (math.sin(tilt) * math.cos(azimuth), math.sin(tilt) * math.sin(azimuth), math.cos(tilt))
        lines.append(f"GOTO/0.000000,0.000000,0.000000,{ijk[0]:.12f},{ijk[1]:.12f},{ijk[2]:.12f}")
    traj = ToolPathTrajectory(parse_apt("\n".join(lines)).timed(PartFrame(ORIGIN)), branch=1)
    q = traj.joint(traj.times(2e-3)).q
    assert np.abs(np.diff(q[:, 3])).max() > 1.0  # the fast φ4 swing of the near miss is there ...
    assert np.all(q[:, 4] > 0.0)  # ... and φ5 keeps its sign: the pole is not crossed
    assert_no_jump(traj)


@settings(max_examples=20)
@given(st.floats(-9.0, -1.0), st.sampled_from([1.0, -1.0]), st.floats(0.02, 1.0), st.floats(0.02, 1.0),
       st.sampled_from([1, -1]))
def test_near_misses_keep_the_branch_and_stay_continuous(robot, exponent, side, before, after, branch):
    """A great circle passing 1e-9 … 0.1 rad from the pole: φ5 never changes sign, q never jumps."""
    program = _great_circle_program(side * 10.0**exponent, before, after)
    traj = ToolPathTrajectory(parse_apt(program).timed(PartFrame(ORIGIN)), branch=branch)
    phi5 = traj.joint(traj.times(1e-3)).q[:, 4]
    assert np.all(phi5 * branch > 0.0)
    assert_no_jump(traj)


@pytest.mark.parametrize("miss", [1e-5, 1e-7, 2e-10])
def test_the_pole_report_finds_the_peak_of_a_miss_far_shorter_than_a_sample(miss):
    """At 1 ms sampling a 1e-7 rad miss's φ4 spike (≈ miss / ω = 0.07 µs) falls between samples."""
    traj = ToolPathTrajectory(parse_apt(_great_circle_program(miss)).timed(PartFrame(ORIGIN)))
    report = pole_report(traj, dt=1e-3)
    assert report.closest_angle == pytest.approx(miss, rel=1e-3)
    assert report.peak_phi4_speed == pytest.approx(MotionLimits().angular_speed / math.sin(miss), rel=1e-2)
    assert "EXCEEDS" in report.message()


def test_a_horizontal_tool_axis_has_finite_rates_that_match_differences():
    """The equator (φ5 = π): ∂a/∂ψ ∥ ∂a/∂φ5 there, so the closed-form rates are 0/0; a stencil takes over."""
    program = "MULTAX/ON\nFEDRAT/3000\nGOTO/0,0,0,-1,0,0\nGOTO/10,0,0,0,-1,0\nGOTO/10,0,0,-0.6,0,0.8\n"
    traj = ToolPathTrajectory(parse_apt(program).timed(PartFrame(ORIGIN)))
    t = traj.times(1e-3)[1:-1]
    sample = traj.joint(t)
    assert np.all(np.isfinite(sample.qd)) and np.all(np.isfinite(sample.qdd))
    h = 1e-6
    forward, backward = traj.joint(t + h), traj.joint(t - h)
    np.testing.assert_allclose((forward.q - backward.q) / (2 * h), sample.qd, atol=1e-5)
    horizontal = np.abs(traj.tool_axis(t)[:, 2]) < 1e-12
    assert horizontal.sum() > 100 and np.allclose(np.abs(sample.q[horizontal, 4]), math.pi)  # on the equator


def test_a_brief_upward_axis_is_refused_at_construction_with_its_line():
    program = ("MULTAX/ON\nFEDRAT/10\nGOTO/0,0,0,0.5,0,0.8660254\nGOTO/20,0,0,0.5,0,0.8660254\n"
               "GOTO/20,0,0,1,0,-0.00001\nGOTO/20,0,0,0.5,0,0.8660254\n")  # 12 ms of a 120 s program
    with pytest.raises(UnreachablePose, match=r"\(program line 5\) points upward \(a_z = 1e-05 > 0\)"):
        ToolPathTrajectory(parse_apt(program).timed(PartFrame(ORIGIN)))


@pytest.mark.parametrize(("psi0", "words"), [("abc", "numeric"), (math.nan, "finite"), (1e20, "within ±100 rad")])
def test_psi0_is_checked(psi0, words):
    with pytest.raises(hybrid5dof.InvalidInput, match=words):
        ToolPathTrajectory(parse_apt(PROGRAM).timed(PartFrame(ORIGIN)), psi0=psi0)


def test_a_crossing_printed_with_twelve_decimals_is_smooth_and_reported_so():
    """The line misses the pole by 9e-14 rad (rounding): a crossing; followed exactly ψ would swing by δ/θ."""
    program = ("MULTAX/ON\nFEDRAT/600\nGOTO/0,0,0,0.236354029830,0.073112869168,0.968912421711\n"
               "GOTO/20,0,0,-0.327582787503,-0.101333230923,0.939372712847\n")
    traj = ToolPathTrajectory(parse_apt(program).timed(PartFrame(ORIGIN)))
    report = pole_report(traj, dt=1e-3)
    assert report.closest_angle < 1e-12 and report.peak_phi4_speed < 1.0  # carried by φ5: ψ smooth
    q = traj.joint(traj.times(1e-3)).q
    assert q[:, 4].min() < 0.0 < q[:, 4].max()
    t = report.closest_time + np.linspace(-3e-9, 3e-9, 61)  # at the crossing itself, nanoseconds apart
    assert np.ptp(traj.joint(t).q[:, 3]) < 1e-6
    assert_no_jump(traj)


def test_the_pole_report_ranks_near_misses_by_their_phi4_demand():
    """210 slow passes 1e-4 rad from the pole, then one fast reorientation 2e-4 rad from it (ω = 1.5 rad/s)."""
    lines = ["MULTAX/ON", "FEDRAT/60"]
    tilt = 0.02
    for k in range(211):  # the axis alternates across the pole along x, just off it in y
        sign = 1.0 if k % 2 == 0 else -1.0
        lines.append(f"GOTO/{k % 2},0,0,{sign * math.sin(tilt):.12f},{1e-4:.12f},{math.cos(tilt):.12f}")
    fast = _great_circle_program(2e-4).splitlines()[2:]  # the reorientation's two GOTOs, tip at 0
    lines += ["FEDRAT/1000", fast[0].replace("GOTO/0,0,0", "GOTO/0,0,0"), fast[1]]
    traj = ToolPathTrajectory(parse_apt("\n".join(lines)).timed(PartFrame(ORIGIN)))
    report = pole_report(traj, dt=1e-3)
    assert report.peak_phi4_speed == pytest.approx(MotionLimits().angular_speed / math.sin(2e-4), rel=2e-2)


def test_arriving_at_the_equator_keeps_its_rates():
    """A move ending on a horizontal axis: with the tip and axis stopping jerk-limited (1 − u ∝ τ³, τ the
    time left), a_z ∝ −τ³ and φ5 = π − 2√(−a_z) + …, so |φ̇5| ∝ τ^½ up to the end (not zero)."""
    move = LinearMove(np.zeros(3), np.array([0.02, 0.0, 0.0]), np.array([0.5, 0.0, -math.sqrt(0.75)]),
                      np.array([0.0, 1.0, 0.0]), 0.01)
    traj = ToolPathTrajectory(ToolPath((move,)).timed(PartFrame(ORIGIN)))
    left = np.array([4e-5, 1e-5])
    rates = np.abs(traj.joint(traj.duration - left).qd[:, 4])
    assert rates[1] > 0.0 and rates[0] / rates[1] == pytest.approx(2.0, rel=0.05)  # (4e-5 / 1e-5)^½
