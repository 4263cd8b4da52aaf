"""CLI: ``size``, ``retime`` and ``simulate --drives`` / ``--controller actuator-pid`` on the real actuators."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hybrid5dof.cli import main
from hybrid5dof.history import History
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

MOTORS = ["X1", "X2", "phi3", "phi4", "phi5"]


def test_size_reports_every_actuator_and_flags_the_saddle(tmp_path, capsys):
    code = main(["size", "--trajectory", "saddle", "--json", "--dt", "0.05", "--out", str(tmp_path)])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert [a["name"] for a in report["actuators"]] == MOTORS
    x1 = report["actuators"][0]
    for key in ("peak_screw_effort", "rms_screw_effort", "peak_motor_torque_Nm", "rms_motor_torque_Nm",
                "peak_speed_rad_s", "peak_power_W", "energy_J", "utilisation"):
        assert np.isfinite(x1[key]), key
    # the saddle asks ~4 m/s of the nuts: 4/0.025·2π ≈ 1000 rad/s against 471 rad/s
    assert x1["peak_speed_rad_s"] == pytest.approx(3.99 * 2 * np.pi / 0.025, rel=0.05)  # sampled every 50 ms
    assert x1["ratios"]["speed"] > 2.0 and report["utilisation"] > 1.0
    assert x1["utilisation"] == max(x1["ratios"].values())
    assert (tmp_path / "torque_speed.png").stat().st_size > 10_000


def test_retime_gives_a_longer_saddle_within_the_limits_and_writes_it(tmp_path, capsys):
    code = main(["retime", "--trajectory", "saddle", "--grid", "300", "--json", "--out", str(tmp_path)])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["original_duration_s"] == 12.0
    assert report["duration_s"] > 20.0 and report["utilisation"] <= 1.0 < report["original_utilisation"]
    for name in ("retimed.npz", "retimed.csv", "limits.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    table = np.loadtxt(tmp_path / "retimed.csv", delimiter=",", skiprows=1)
    assert table[-1, 0] == pytest.approx(report["duration_s"], abs=0.01)
    assert np.all(np.abs(table[:, 6:11]) <= np.asarray(REFERENCE.velocity_limits) * 1.005)


def test_actuator_pid_reports_the_drives_and_keeps_every_command_within_its_limits(tmp_path, capsys):
    """The original saddle is too fast for the drives: they saturate, and never beyond their limits."""
    out = tmp_path / "run"
    code = main(["simulate", "--controller", "actuator-pid", "--closed-loop", "--duration", "0.15", "--json",
                 "--out", str(out), "--no-progress"])
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    assert json.loads((out / "summary.json").read_text()) == printed  # the file once lacked "actuators"
    motors = printed["actuators"]
    assert [m["name"] for m in motors] == MOTORS
    for m in motors:
        assert m["peak_voltage_V"] <= m["voltage_limit_V"] + 1e-9
        assert m["peak_current_cmd_A"] <= m["current_limit_A"] + 1e-9
        for key in ("peak_speed_rad_s", "peak_power_W", "saturated_time_s"):
            assert np.isfinite(m[key])
    assert any(m["saturated_time_s"] > 0.0 for m in motors)  # the check is not vacuous
    history = History.from_npz(out / "history.npz")
    volts = history.channel("drive_voltage")
    assert volts is not None and volts.shape == (history.t.size, 5)
    assert np.max(np.abs(volts)) <= 320.0 + 1e-9
    header = (out / "history.csv").read_text().splitlines()[0]
    assert "voltage_X1 [V]" in header


def test_computed_torque_through_the_drives_tracks_the_retimed_saddle(tmp_path, capsys):
    out = tmp_path / "ct"
    code = main(["simulate", "--controller", "computed-torque", "--drives", "--closed-loop", "--retime",
                 "--duration", "0.3", "--json", "--out", str(out), "--no-progress"])
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["max_tool_error_m"] < 1e-3  # within the drives' limits the exact model tracks
    assert all(m["saturated_time_s"] == 0.0 for m in printed["actuators"])
    assert "through the drives" in printed["metadata"]["controller"]


def test_drives_need_the_closed_loop_machine(tmp_path, capsys):
    code = main(["simulate", "--controller", "actuator-pid", "--duration", "0.1", "--out", str(tmp_path),
                 "--no-progress"])
    assert code == 2
    assert "--closed-loop" in capsys.readouterr().err
