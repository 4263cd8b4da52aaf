"""The pole tolerance (toolpath.snap): axes passing near the pole are led through it, within the tolerance."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import hybrid5dof
from hybrid5dof.cli import main
from hybrid5dof.errors import InvalidInput
from hybrid5dof.machines.hybrid5dof.tool_axis import POLE_AXIS
from hybrid5dof.machines.hybrid5dof.toolpath_check import pole_report
from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
from hybrid5dof.toolpath import PartFrame, parse_apt, parse_gcode, snap_to_direction
from tests.helpers import assert_no_jump

ORIGIN = np.array([0.0, -1.4, -1.6])
DOWN = np.array([0.0, 0.0, -1.0])  # the pole in the part frame (axes parallel to the base)


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def _near_miss(miss: float) -> str:
    """The tip moves 20 mm in x while the axis turns 0.6 rad on a great circle passing ``miss`` from the pole."""
    u = np.array([0.0, math.sin(miss), -math.cos(miss)])  # closest point of the circle to (0, 0, −1)
    w = np.cross(np.array([0.0, math.cos(miss), math.sin(miss)]), u)
    a0, a1 = math.cos(0.25) * u - math.sin(0.25) * w, math.cos(0.35) * u + math.sin(0.35) * w
    ijk0, ijk1 = (",".join(f"{v:.12f}" for v in -a) for a in (a0, a1))
    return f"MULTAX/ON\nFEDRAT/600\nGOTO/0,0,0,{ijk0}\nGOTO/20,0,0,{ijk1}\n"


def test_a_near_miss_is_split_at_its_closest_point_within_the_tolerance():
    miss = 1e-4
    path = parse_apt(_near_miss(miss))
    result = snap_to_direction(path, DOWN, 1e-3)
    assert (result.snapped, result.splits) == (0, 1)
    assert result.largest_change == pytest.approx(miss, rel=1e-6)
    first, second = result.path.moves
    np.testing.assert_array_equal(first.axis_end, DOWN)
    np.testing.assert_array_equal(second.axis_start, DOWN)
    # closest point at 0.25 / 0.6 of the turn: the tip is split there, on the segment
    u_star = 0.25 / 0.6
    np.testing.assert_allclose(first.end, [0.020 * u_star, 0.0, 0.0], atol=1e-12)
    # at the same u the new axis is within the miss of the programmed one, and the tip is the same
    original = path.moves[0]
    s = np.linspace(0.0, 1.0, 101)
    for piece, (lo, hi) in ((first, (0.0, u_star)), (second, (u_star, 1.0))):
        new, old = piece.at(s), original.at(lo + s * (hi - lo))
        np.testing.assert_allclose(new.p, old.p, atol=1e-15)
        assert _angle(new.axis, old.axis).max() <= miss * (1 + 1e-6)
    assert "1 moves split" in result.path.notes[-1]


def test_led_through_the_pole_the_near_miss_becomes_feasible_and_stays_continuous():
    miss = 1e-4
    path = parse_apt(_near_miss(miss))
    exact = ToolPathTrajectory(path.timed(PartFrame(ORIGIN)))
    assert pole_report(exact, dt=1e-4).ratio > 100.0  # ω / sin(miss): φ4 far beyond its 12 rad/s
    led = ToolPathTrajectory(snap_to_direction(path, DOWN, 1e-3).path.timed(PartFrame(ORIGIN)))
    report = pole_report(led, dt=1e-3)
    assert report.ratio <= 1.0 and report.closest_angle < 1e-12
    assert_no_jump(led, dt=1e-3)
    robot = hybrid5dof.load()
    ends = [p.end for p in led.motion.pieces if p.kind != "dwell"]
    for t, point, axis in zip([0.0, ends[-1]], path.points[[0, -1]], path.axes[[0, -1]], strict=True):
        pose = robot.fk(led.joint(t).q)  # the programmed ends are reproduced as programmed
        np.testing.assert_allclose(pose.translation, point + ORIGIN, atol=1e-9)
        assert _angle(pose.rotation[:, 2], axis) <= 1e-9


def test_noisy_vertical_axes_hold_phi4_still_once_led_onto_the_pole():
    """A 'vertical' section printed with noise: 1e-6 rad off vertical at a new azimuth every point."""
    lines = ["MULTAX/ON", "FEDRAT/1200"]
    for k, azimuth in enumerate((0.0, 1.6, 3.1, -1.5, 0.7)):
        lines.append(f"GOTO/{10 * k},0,0,{1e-6 * math.cos(azimuth):.12f},{1e-6 * math.sin(azimuth):.12f},1")
    path = parse_apt("\n".join(lines))
    wild = ToolPathTrajectory(path.timed(PartFrame(ORIGIN)))
    assert np.ptp(wild.joint(wild.times(1e-3)).q[:, 3]) > 1.0  # φ4 chases the noise
    result = snap_to_direction(path, DOWN, 1e-5)
    assert result.snapped == 5 and result.splits == 0 and result.largest_change == pytest.approx(1e-6, rel=1e-6)
    calm = ToolPathTrajectory(result.path.timed(PartFrame(ORIGIN)))
    assert np.ptp(calm.joint(calm.times(1e-3)).q[:, 3]) < 1e-12  # at the pole φ4 is held still


def test_fixed_axes_of_arcs_and_far_paths():
    gcode = parse_gcode("G1 X10 F600\nG3 X10 Y0 I-10 J0\n", tool_axis=(1e-7, 0.0, -1.0))
    snapped = snap_to_direction(gcode, DOWN, 1e-6)
    assert all(np.array_equal(m.axis_start, DOWN) for m in snapped.path.moves) and snapped.snapped == 3
    far = parse_apt(_near_miss(0.05))
    untouched = snap_to_direction(far, DOWN, 0.01)
    assert (untouched.snapped, untouched.splits, untouched.largest_change) == (0, 0, 0.0)
    assert untouched.path.moves == far.moves
    assert snap_to_direction(far, DOWN, 0.0).path is far
    # a rotated part frame: the pole is the base vertical, whatever the part's axes
    tilt = PartFrame(ORIGIN, np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]))
    rotated = snap_to_direction(far, tilt.rotation.T @ POLE_AXIS, 0.01)
    assert rotated.path.moves == far.moves  # far from the (rotated) pole as well


@pytest.mark.parametrize("bad", [-1e-3, math.nan, 0.2, "0.001", True])
def test_bad_tolerances_are_refused_with_the_range(bad):
    with pytest.raises(InvalidInput, match=r"pole tolerance"):
        snap_to_direction(parse_apt(_near_miss(1e-4)), DOWN, bad)


def test_cli_pole_tolerance(tmp_path, capsys):
    program = tmp_path / "near.apt"
    program.write_text(_near_miss(1e-4))
    out = tmp_path / "run"
    code = main(["toolpath", str(program), "--part-origin", "0,-1400,-1600", "--pole-tolerance", "0.1",
                 "--out", str(out), "--json", "--no-progress"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["pole_tolerance"]["moves_split"] == 1
    assert summary["pole_tolerance"]["largest_axis_change_rad"] == pytest.approx(1e-4, rel=1e-6)
    assert summary["pole"]["ratio"] <= 1.0 and summary["program"]["moves"] == 1  # as programmed
    assert summary["program"]["moves_run"] == 2  # the split one
    assert "split at their closest approach" in (out / "summary.txt").read_text()
    assert main(["toolpath", str(program), "--part-origin", "0,0,0", "--pole-tolerance", "10",
                 "--out", str(tmp_path / "x")]) == 2
    assert "--pole-tolerance must lie in [0, 5.72958] degrees, got 10.0" in capsys.readouterr().err


def test_a_reorientation_between_two_axes_led_onto_the_pole_is_dropped_with_a_note(tmp_path, capsys):
    program = tmp_path / "reorient.apt"
    program.write_text("MULTAX/ON\nFEDRAT/600\nGOTO/0,0,0,0.0001,0,1\nGOTO/10,0,0,0.0001,0,1\n"
                       "GOTO/10,0,0,0,0.0001,1\nGOTO/20,0,0,0.3,0,0.95393920141694566\nFINI\n")
    result = snap_to_direction(parse_apt(program.read_text()), DOWN, 1e-3)
    assert len(result.path.moves) == 2 and "line 5: no motion left" in result.path.notes[-1]
    assert result.snapped == 3
    code = main(["toolpath", str(program), "--part-origin", "0,-1400,-1600", "--pole-tolerance", "0.1",
                 "--out", str(tmp_path / "run"), "--json", "--no-progress"])
    assert code == 0, capsys.readouterr().err


def test_the_largest_tolerance_is_accepted_and_a_bad_direction_refused(tmp_path, capsys):
    program = tmp_path / "near.apt"
    program.write_text(_near_miss(1e-4))
    assert main(["toolpath", str(program), "--part-origin", "0,-1400,-1600", "--pole-tolerance",
                 repr(math.degrees(0.1)), "--out", str(tmp_path / "run"), "--no-progress"]) == 0
    for direction in ((0.0, 0.0, -1.0, 0.0), "abc"):
        with pytest.raises(InvalidInput, match="pole direction"):
            snap_to_direction(parse_apt(_near_miss(1e-4)), direction, 1e-3)
