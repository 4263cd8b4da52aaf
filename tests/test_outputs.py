"""outputs.write_outputs: every file of a run, for a robot that is no machine (no hybrid assumption left)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hybrid5dof import control, trajectory
from hybrid5dof.history import History
from hybrid5dof.outputs import write_outputs
from hybrid5dof.simulation import simulate
from tests.helpers import one_joint_robot


def test_write_outputs_of_a_plain_robot_run(tmp_path):
    disc = one_joint_robot(1e-3)
    history = simulate(disc, trajectory.quintic([0.0], [1.0], 0.5), control.ComputedTorque(disc), 1e-3)
    summary = write_outputs(history, tmp_path / "run")
    names = sorted(p.rsplit("/", 1)[-1] for p in summary["files"])
    assert names == ["efforts.png", "errors.png", "history.csv", "history.npz", "joints.png", "summary.json",
                     "summary.txt", "tool_path.png"]
    written = json.loads((tmp_path / "run" / "summary.json").read_text())
    # the disc's inertia 0.005 + rotor 0.001 kg·m² times the quintic's peak acceleration 10/√3 · 1 rad / 0.5² s²
    assert written["peak_tau"][0] == pytest.approx(0.006 * 10 / np.sqrt(3) / 0.25, rel=1e-3)
    assert "peak_screw_force_N" not in written and written["channels"] == {}
    back = History.from_npz(tmp_path / "run" / "history.npz")
    np.testing.assert_array_equal(back.q, history.q)
    np.testing.assert_allclose(back.tool_pose, history.tool_pose)


def test_a_command_adds_its_entries_and_notes_to_the_one_summary(tmp_path):
    disc = one_joint_robot(1e-3)
    history = simulate(disc, trajectory.quintic([0.0], [1.0], 0.2), control.ComputedTorque(disc), 1e-3)
    pages = []

    def page(h, path):
        pages.append(h)
        path.write_text("<html></html>")
        return path

    summary = write_outputs(history, tmp_path, html=tmp_path / "view.html", extra={"program": {"moves": 3}},
                            notes=["tool axis error RMS / max: 0 / 0 mrad"], html_writer=page)
    assert pages == [history] and str(tmp_path / "view.html") in summary["files"]
    assert json.loads((tmp_path / "summary.json").read_text()) == summary
    assert summary["program"] == {"moves": 3} and summary["rms_error"] == history.summary()["rms_error"]
    text = (tmp_path / "summary.txt").read_text()
    assert text == history.summary_text() + "\ntool axis error RMS / max: 0 / 0 mrad\n"
