"""CLI: ``simulate``, ``pid-step`` and ``demo`` write their files and print valid JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hybrid5dof.cli import main
from hybrid5dof.history import History

OUTPUTS = ("history.csv", "history.npz", "joints.png", "errors.png", "efforts.png", "tool_path.png",
           "summary.json", "summary.txt")


def test_simulate_writes_every_output_and_json(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["simulate", "--trajectory", "saddle", "--controller", "computed-torque", "--out", str(out),
                 "--duration", "0.3", "--json", "--no-progress"])
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    for name in OUTPUTS:
        assert (out / name).stat().st_size > 0, name
    assert printed["steps"] == 300
    assert printed["max_error_overall"] < 1e-6
    assert json.loads((out / "summary.json").read_text())["rms_error"] == printed["rms_error"]
    history = History.from_npz(out / "history.npz")
    assert history.t[-1] == pytest.approx(0.3)


def test_mass_error_and_sampled_control_flags(tmp_path, capsys):
    out = tmp_path / "robust"
    code = main(["simulate", "--controller", "sliding-mode", "--mass-error", "0.2", "--control-period", "0.002",
                 "--duration", "0.2", "--out", str(out), "--json", "--no-progress"])
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    assert "×1.2" in printed["metadata"]["plant"]
    assert printed["metadata"]["control_period"] == pytest.approx(0.002)
    assert np.isfinite(printed["max_error_overall"])


def test_infeasible_lissajous_fails_with_a_clear_message_unless_allowed(tmp_path, capsys):
    code = main(["simulate", "--trajectory", "lissajous", "--duration", "0.3", "--out", str(tmp_path / "a"),
                 "--no-progress"])  # φ2 leaves its limit at 0.223 s: inside the simulated window
    assert code == 2
    error = capsys.readouterr().err
    assert "phi2" in error and "--allow-limit-violations" in error
    code = main(["simulate", "--trajectory", "lissajous", "--duration", "0.2", "--out", str(tmp_path / "b"),
                 "--allow-limit-violations", "--no-progress"])
    assert code == 0
    assert "phi2" in capsys.readouterr().out


def test_text_output_summarises_the_run(tmp_path, capsys):
    assert main(["simulate", "--controller", "pd-gravity", "--duration", "0.1", "--out", str(tmp_path),
                 "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "PD + gravity" in text and "wrote" in text


def test_pid_step_json_and_files(tmp_path, capsys):
    assert main(["pid-step", "--json", "--out", str(tmp_path)]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["load_peak_deviation_deg"] == pytest.approx(-1.85, abs=0.01)  # SPEC §6
    assert info["load_recovery_time_s"] == pytest.approx(0.51, abs=0.02)
    assert (tmp_path / "pid_step.png").stat().st_size > 0
    assert json.loads((tmp_path / "pid_step.json").read_text())["poles"] == info["poles"]
    assert main(["pid-step"]) == 0
    assert "recovery" in capsys.readouterr().out


def test_demo_writes_everything(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    for name in OUTPUTS:
        assert (out / name).stat().st_size > 0, name
        assert str(out / name) in text
    html = out / "animation.html"
    if html.exists():
        assert html.stat().st_size > 1000
    else:
        assert "animation.html skipped" in text


def test_joint_pid_drives_a_plant_with_its_motor_rotors_at_a_stable_default_step(tmp_path, capsys):
    # without the reflected rotor inertia the motor loop diverged within 2 ms at the old 1 ms step
    out = tmp_path / "pid"
    assert main(["simulate", "--controller", "joint-pid", "--duration", "0.05", "--out", str(out), "--json",
                 "--no-progress"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["metadata"]["dt"] == pytest.approx(1e-4)
    assert "rotors" in printed["metadata"]["plant"]
    # the 25/(s+25) prefilter lags the moving saddle start (≈ 0.27 rad on phi2 after 50 ms), but stays bounded
    assert printed["max_error_overall"] < 0.5


def test_joint_pid_refuses_a_step_beyond_its_stability_bound(tmp_path, capsys):
    code = main(["simulate", "--controller", "joint-pid", "--dt", "1e-3", "--out", str(tmp_path), "--no-progress"])
    assert code == 2
    assert "--dt 0.001 s is too large for the independent-joint PID" in capsys.readouterr().err


@pytest.mark.parametrize("command", [["simulate", "--duration", "0.01", "--no-progress"], ["demo", "--no-progress"],
                                     ["pid-step"]])
def test_unwritable_output_is_a_one_line_error_before_any_work(tmp_path, capsys, command):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    assert main([*command, "--out", str(blocker)]) == 2
    error = capsys.readouterr().err
    assert error.startswith(f"hybrid5dof {command[0]}: error: cannot create the output directory --out ")
    assert "File exists" in error and "Traceback" not in error


def test_unwritable_html_is_a_one_line_error(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    code = main(["simulate", "--duration", "0.01", "--out", str(tmp_path / "run"), "--html",
                 str(blocker / "page.html"), "--no-progress"])
    assert code == 2
    assert "cannot write the animation --html" in capsys.readouterr().err  # checked before the run


def test_closed_loop_plant_with_the_serial_or_the_exact_controller_model(tmp_path, capsys):
    """On the whole machine, the report's serial model leaves the nut/block inertia as a model
    error (the saddle asks φ̈2 ≈ 136 rad/s² at the start, Kp = 25 is soft); the exact
    closed-loop model tracks to round-off."""
    errors = {}
    for model in ("serial", "closed-loop"):
        code = main(["simulate", "--closed-loop", "--controller-model", model, "--duration", "0.3",
                     "--out", str(tmp_path / model), "--json", "--no-progress"])
        assert code == 0
        printed = json.loads(capsys.readouterr().out)
        assert "both loops closed" in printed["metadata"]["plant"]
        errors[model] = printed["max_error_overall"]
    assert errors["closed-loop"] < 1e-6
    assert errors["serial"] > 1e-3
