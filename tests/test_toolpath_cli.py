"""CLI ``toolpath``: a small APT program runs end to end and writes the outputs of ``simulate`` and more."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hybrid5dof
from hybrid5dof.cli import main
from hybrid5dof.history import History
from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
from hybrid5dof.toolpath import PartFrame, parse_apt

PROGRAM = """PARTNO CLI TEST
UNITS/MM
MULTAX/ON
FEDRAT/6000,MMPM
GOTO/0,0,0,0,0,1
GOTO/20,0,0,0.2588190,0,0.9659258
FINI
"""


def test_toolpath_command_writes_outputs_and_json(tmp_path, capsys):
    program = tmp_path / "tilt.apt"
    program.write_text(PROGRAM)
    out = tmp_path / "run"
    code = main(["toolpath", str(program), "--part-origin", "0,-1400,-1600", "--controller", "pd-gravity",
                 "--cutting-force", "0,0,-200", "--out", str(out), "--json", "--no-progress"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    for name in ("history.csv", "history.npz", "joints.png", "summary.json", "summary.txt"):
        assert (out / name).stat().st_size > 0, name
    assert json.loads((out / "summary.json").read_text()) == summary
    assert "q_ref_phi4" in (out / "history.csv").read_text().splitlines()[0]
    assert summary["program"]["moves"] == 1
    assert summary["program"]["part_origin_m"] == pytest.approx([0.0, -1.4, -1.6], abs=1e-15)
    assert summary["feasibility"]["feasible"] is True
    assert summary["cutting_load"]["force_N"] == [0.0, 0.0, -200.0]
    # the 200 N thrust along the (near vertical) tool axis pushes the ram against the PD stiffness
    # Kp3 = 400 M33(q0) (pd-gravity's default): about F / Kp3 of tip error
    robot = hybrid5dof.load()
    trajectory = ToolPathTrajectory(parse_apt(PROGRAM).timed(PartFrame(np.array([0.0, -1.4, -1.6]))))
    q0 = trajectory.joint(0.0).q
    static = 200.0 / (400.0 * robot.mass_matrix(q0)[2, 2])
    assert summary["max_tool_error_m"] == pytest.approx(static, rel=0.3)
    # the tool-axis error by the dot product of the run's tool z axes with the reference axes
    history = History.from_npz(out / "history.npz")
    reference = trajectory.tool_axis(history.t)
    cosines = np.sum(np.asarray(history.tool_pose)[:, :3, 2] * reference, axis=1)
    assert summary["max_tool_axis_error_rad"] == pytest.approx(np.arccos(np.clip(cosines, -1, 1)).max(), rel=1e-6)
    assert "tool axis error" in (out / "summary.txt").read_text()


def test_toolpath_command_refuses_bad_flags(tmp_path, capsys):
    program = tmp_path / "tilt.apt"
    program.write_text(PROGRAM)
    assert main(["toolpath", str(program), "--part-origin", "0,1", "--out", str(tmp_path / "x")]) == 2
    assert "--part-origin needs three" in capsys.readouterr().err
    assert main(["toolpath", str(program), "--part-origin", "0,-1400,-1600", "--tool-axis", "0,0,1",
                 "--out", str(tmp_path / "x")]) == 2
    assert "--tool-axis is for 3-axis G-code" in capsys.readouterr().err
    bad = tmp_path / "bad.apt"
    bad.write_text("FEDRAT/100\nGOTO/0,0,0\nCUTTER/6\n")
    assert main(["toolpath", str(bad), "--part-origin", "0,-1400,-1600", "--out", str(tmp_path / "x")]) == 2
    assert "bad.apt, line 3: unknown statement 'CUTTER'" in capsys.readouterr().err


def test_number_lists_starting_with_a_minus_sign_are_values(tmp_path, capsys):
    # "-10,-1400,-1600" once read as an unknown flag: "argument --part-origin: expected one argument"
    program = tmp_path / "line.nc"
    program.write_text("G21 G90\nG1 X20 F6000\n")
    out = tmp_path / "run"
    code = main(["toolpath", str(program), "--part-origin", "-10,-1400,-1600", "--tool-axis", "-0.2588190,0,0.9659258",
                 "--cutting-force", "-50,0,200", "--controller", "pd-gravity", "--out", str(out), "--json",
                 "--no-progress"])
    assert code == 0, capsys.readouterr().err
    summary = json.loads(capsys.readouterr().out)
    assert summary["program"]["part_origin_m"] == pytest.approx([-0.010, -1.4, -1.6], abs=1e-15)  # mm → m
    assert summary["cutting_load"]["force_N"] == [-50.0, 0.0, 200.0]
    # the tool axis at the start: the robot's is −(I, J, K) (spindle into the work), 15° from −z towards +x
    history = History.from_npz(out / "history.npz")
    np.testing.assert_allclose(np.asarray(history.tool_pose)[0, :3, 2], [0.2588190, 0.0, -0.9659258], atol=1e-6)


@pytest.mark.parametrize(("flags", "message"), [
    (["--part-yaw", "inf"], "--part-yaw must be a finite angle in degrees, got inf"),
    (["--part-yaw=-inf"], "--part-yaw must be a finite angle in degrees, got -inf"),
    (["--part-yaw", "nan"], "--part-yaw must be a finite angle in degrees, got nan"),
    (["--rapid-speed", "-5"], "--rapid-speed must be > 0 (program units per minute), got -5"),
    (["--rapid-speed", "0"], "--rapid-speed must be > 0 (program units per minute), got 0"),
    (["--rapid-speed", "inf"], "--rapid-speed must be a finite number > 0 (program units per minute), got inf"),
    (["--rapid-speed", "nan"], "--rapid-speed must be a finite number > 0 (program units per minute), got nan"),
])
def test_part_yaw_and_rapid_speed_are_checked_in_the_users_units(tmp_path, capsys, flags, message):
    program = tmp_path / "tilt.apt"
    program.write_text(PROGRAM)
    assert main(["toolpath", str(program), "--part-origin", "0,-1400,-1600", *flags, "--out", str(tmp_path / "x"),
                 "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"hybrid5dof toolpath: error: {message}"
