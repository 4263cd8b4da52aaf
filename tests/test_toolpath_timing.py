"""Time law of tool paths: the double-S profile by hand, feeds never exceeded, tips on segments and arcs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hybrid5dof.errors import InvalidInput
from hybrid5dof.toolpath import MotionLimits, PartFrame, SCurve, parse_apt, parse_gcode


def test_scurve_phases_by_hand():
    # v·j = 50 ≥ a² = 4: constant-jerk phases Tj = a/j, Ta = Tj + v/a, cruise Tv = D/v − Ta
    curve = SCurve(2.0, 1.0, 2.0, 50.0)
    assert curve.jerk_time == pytest.approx(0.04)
    assert curve.accel_time == pytest.approx(0.54)
    assert curve.duration == pytest.approx(2.0 + 0.54)
    # short move: no cruise, no constant acceleration (h < 2a³/j²): Tj = (h/2j)^(1/3)
    short = SCurve(1e-4, 1.0, 2.0, 50.0)
    assert short.duration == pytest.approx(4.0 * (1e-4 / 100.0) ** (1.0 / 3.0))


@given(st.floats(1e-6, 5.0), st.floats(0.01, 3.0), st.floats(0.05, 20.0), st.floats(0.5, 500.0))
def test_scurve_respects_every_limit(distance, speed, acceleration, jerk):
    curve = SCurve(distance, speed, acceleration, jerk)
    t = np.linspace(0.0, curve.duration, 4001)
    s, sd, sdd = curve(t)
    assert s[0] == 0.0 and s[-1] == pytest.approx(distance, rel=1e-12)
    assert sd[0] == sd[-1] == 0.0 and abs(sdd[-1]) < 1e-9 * acceleration + 1e-12
    assert np.all(sd <= speed * (1 + 1e-9)) and np.all(np.abs(sdd) <= acceleration * (1 + 1e-9))
    assert np.all(np.diff(s) >= -1e-15)
    # jerk by differences of the acceleration: within the limit (one sample may straddle a switch)
    jerks = np.abs(np.diff(sdd) / np.diff(t))
    assert np.all(jerks <= jerk * (1 + 1e-6))
    # velocity and acceleration are the derivatives of position (central differences)
    h = t[1] - t[0]
    np.testing.assert_allclose((s[2:] - s[:-2]) / (2 * h), sd[1:-1], atol=jerk * h * h + 1e-9 * speed)


def test_scurve_refuses_bad_limits():
    with pytest.raises(InvalidInput, match="speed"):
        SCurve(1.0, 0.0, 1.0, 1.0)
    with pytest.raises(InvalidInput, match="distance"):
        SCurve(-1.0, 1.0, 1.0, 1.0)


PROGRAM = """UNITS/MM
MULTAX/ON
GOTO/0,0,0,0,0,1
FEDRAT/1200,MMPM
GOTO/100,0,0,0,0,1
GOTO/100,50,20,0.5,0,0.8660254
RAPID
GOTO/0,50,20,0.5,0,0.8660254
FINI
"""


def test_feed_is_never_exceeded_and_the_tip_stays_on_the_segments():
    path = parse_apt(PROGRAM)
    origin = np.array([0.1, -1.2, -1.9])
    motion = path.timed(PartFrame(origin), MotionLimits(rapid_speed=0.1, acceleration=1.0, jerk=20.0))
    t = np.linspace(0.0, motion.duration, 20001)
    sample = motion.motion(t)
    speed = np.linalg.norm(sample.v, axis=1)
    pieces = np.searchsorted(motion.starts, t, side="right") - 1
    points = path.points + origin
    feed = [0.02, 0.02, 0.1]
    for k in range(3):
        on = pieces == k
        assert speed[on].max() <= feed[k] * (1 + 1e-12)
        # by differences of the positions too (independent of the analytic velocity)
        steps = np.linalg.norm(np.diff(sample.p[on], axis=0), axis=1) / np.diff(t[on])
        assert steps.max() <= feed[k] * (1 + 1e-9)
        a, b = points[k], points[k + 1]
        along = np.clip((sample.p[on] - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
        off = np.linalg.norm(sample.p[on] - (a + along[:, None] * (b - a)), axis=1)
        assert off.max() < 1e-15 + 1e-12
    # the long first segment cruises at the feed; every programmed point is reached at rest
    assert speed[pieces == 0].max() == pytest.approx(0.02, rel=1e-9)
    ends = motion.motion(np.append(motion.starts, motion.duration))
    np.testing.assert_allclose(ends.p, points, atol=1e-15)
    np.testing.assert_allclose(ends.v, 0.0, atol=1e-15)


def test_tool_axis_is_slerped_on_the_great_circle():
    path = parse_apt(PROGRAM)
    motion = path.timed()
    piece = motion.pieces[1]
    t = np.linspace(piece.start, piece.end, 501)
    axis = motion.motion(t).axis
    a0, a1 = path.axes[1], path.axes[2]
    normal = np.cross(a0, a1) / np.linalg.norm(np.cross(a0, a1))
    np.testing.assert_allclose(np.linalg.norm(axis, axis=1), 1.0, atol=1e-15)
    assert np.abs(axis @ normal).max() < 1e-15 * 10
    total = math.acos(a0 @ a1)
    assert np.all(np.arccos(np.clip(axis @ a0, -1, 1)) + np.arccos(np.clip(axis @ a1, -1, 1)) <= total + 1e-7)
    # the turn respects the angular speed limit (default 1.5 rad/s) by differences
    turn = np.arccos(np.clip(np.sum(axis[1:] * axis[:-1], axis=1), -1, 1)) / np.diff(t)
    assert turn.max() <= MotionLimits().angular_speed * (1 + 1e-6)


@pytest.mark.parametrize(("program", "plane", "normal"), [
    ("G1 X10 F6000\nG3 X10 Y0 I-10 J0\n", [0, 1], 2),  # a full circle of radius 10 mm at 100 mm/s, G17
    ("G1 X10 F6000\nG18 G2 X10 Z0 I-10 K0\n", [2, 0], 1),  # the same in the ZX plane
    ("G1 Y10 F6000\nG19 G3 Y10 Z0 J-10 K0\n", [1, 2], 0),  # and in YZ
])
def test_arc_tip_stays_on_the_circle_and_centripetal_limit_holds(program, plane, normal):
    path = parse_gcode(program)
    limits = MotionLimits(acceleration=0.5)
    motion = path.timed(None, limits)
    piece = motion.pieces[1]
    t = np.linspace(piece.start, piece.end, 4001)
    sample = motion.motion(t)
    radius = np.linalg.norm(sample.p[:, plane], axis=1)
    np.testing.assert_allclose(radius, 0.010, atol=1e-16 * 100)
    np.testing.assert_allclose(sample.p[:, normal], 0.0, atol=0.0)
    assert np.ptp(sample.p[:, plane[0]]) == pytest.approx(0.020, abs=1e-7)  # the whole circle is swept
    speed = np.linalg.norm(sample.v, axis=1)
    # by hand: min(feed 0.1, √(a r / 2) = 0.05, (j r² / 4)^(1/3) = 0.108) m/s, the whole circle cruising at it
    assert speed.max() == pytest.approx(math.sqrt(0.5 * 0.010 / 2), rel=1e-9)
    assert np.linalg.norm(sample.a, axis=1).max() <= 0.5 * (1 + 1e-9)  # centripetal and tangential together
    # the velocity is the derivative of the position (central differences)
    h = t[1] - t[0]
    # truncation error of the difference: h²/6 · |p'''|, the tangential jerk (50 m/s³) plus the turning
    # terms 3 v a_t / r + v³/r² (≈ 15 m/s³ here): 100 m/s³ bounds it
    np.testing.assert_allclose((sample.p[2:] - sample.p[:-2]) / (2 * h), sample.v[1:-1], atol=100.0 * h * h / 6)


#: Arcs (the last move of each program) with the limits they run under: full circles, a partial
#: clockwise arc, helices (a rise along the normal) and slight spirals (an end off the start radius
#: by the tolerance the parser allows: 5 µm on a 0.1 mm arc, as large as the arc's own travel).
ARCS = {
    "r 2 mm, F6000": ("G1 X2 F6000\nG3 I-2\n", MotionLimits()),
    "r 20 mm, F6000": ("G1 X20 F6000\nG3 I-20\n", MotionLimits()),
    "r 0.5 mm, F600": ("G1 X0.5 F600\nG3 I-0.5\n", MotionLimits()),
    "r 50 mm, G2 half turn, F12000, soft limits": ("G1 X50 F12000\nG2 X-50 I-50\n",
                                                    MotionLimits(acceleration=0.5, jerk=5.0)),
    "helix r 10 mm rise 5 mm, F6000": ("G1 X10 F6000\nG3 I-10 Z5\n", MotionLimits()),
    "steep helix r 5 mm rise 40 mm, G18": ("G1 X5 F6000\nG18 G2 X5 Z0 I-5 Y40\n", MotionLimits()),
    "spiral out r 0.1 mm": ("G1 X0.1 F6000\nG3 X0.1049 Y0.0005 I-0.1\n", MotionLimits()),
    "spiral in r 0.1 mm": ("G1 X0.1 F6000\nG3 X0.0951 Y0.0005 I-0.1\n", MotionLimits()),
}


@pytest.mark.parametrize("name", list(ARCS))
def test_arc_tip_speed_acceleration_and_jerk_stay_within_the_limits(name):
    program, limits = ARCS[name]
    motion = parse_gcode(program).timed(None, limits)
    piece = motion.pieces[-1]
    feed = piece.geometry.feed
    t = np.linspace(piece.start, piece.end, 100001)
    sample = motion.motion(t)
    assert np.linalg.norm(sample.v, axis=1).max() <= feed * (1 + 1e-9)
    assert np.linalg.norm(sample.a, axis=1).max() <= limits.acceleration * (1 + 1e-9)
    # the tip jerk by central differences of the exact acceleration: a is continuous and piecewise
    # smooth, so (a(t + h) − a(t − h)) / 2h is the mean of the jerk over [t − h, t + h] and cannot
    # exceed its largest value; only rounding (≈ 1e-15 |a| / h, below 1e-8 m/s³ here) separates them
    h = t[1] - t[0]
    jerk = np.linalg.norm((sample.a[2:] - sample.a[:-2]) / (2 * h), axis=1)
    assert jerk.max() <= limits.jerk * (1 + 1e-9)
    # the tip stays on the arc (helix, spiral): the move ends where programmed, at rest
    end = motion.motion(piece.end)
    np.testing.assert_allclose(end.p, piece.geometry.at(np.ones(1)).p[0], atol=1e-15)
    np.testing.assert_allclose(end.v, 0.0, atol=1e-15)


def test_small_arc_speed_is_capped_by_the_jerk_of_turning():
    # r = 2 mm at F6000 (0.1 m/s): the turning jerk v³/r² alone would be 250 m/s³; the cap
    # v ≤ (j r² / 4)^(1/3) = (50 · 4e-6 / 4)^(1/3) = 0.036840 m/s (< √(a r / 2) = 0.0447 m/s) is cruised
    motion = parse_gcode("G1 X2 F6000\nG3 I-2\n").timed()
    piece = motion.pieces[1]
    speed = np.linalg.norm(motion.motion(np.linspace(piece.start, piece.end, 20001)).v, axis=1)
    assert speed.max() == pytest.approx(0.0368403150, rel=1e-8)


def test_motion_limits_and_part_frame_are_checked():
    with pytest.raises(InvalidInput, match="rapid_speed"):
        MotionLimits(rapid_speed=-1.0)
    for bad in ("0.3", True, 0.3j, [0.3, 0.3], math.nan, math.inf):  # a numeric string was once kept as given
        with pytest.raises(InvalidInput, match=r"MotionLimits\.jerk"):
            MotionLimits(jerk=bad)
    with pytest.raises(InvalidInput, match=r"max_feed must be a number > 0 \(inf: no cap\), got 0"):
        MotionLimits(max_feed=0)
    limits = MotionLimits(jerk=np.float32(20.0), acceleration=1, max_feed=math.inf)
    assert type(limits.jerk) is float and type(limits.acceleration) is float and limits.jerk == 20.0
    with pytest.raises(InvalidInput, match="rotation"):
        PartFrame(np.zeros(3), np.diag([1.0, 1.0, -1.0]))
    yaw = PartFrame(np.array([1.0, 0, 0]), np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]]))
    placed = parse_apt(PROGRAM).placed(yaw)
    np.testing.assert_allclose(placed.moves[0].end, [1.0, 0.1, 0.0], atol=1e-15)  # part x → base y
