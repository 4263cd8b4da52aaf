"""Drawing the tool axis along a path, and the animation page of a tool-path run."""

from __future__ import annotations

import numpy as np
import pytest

import hybrid5dof
from hybrid5dof import control
from hybrid5dof.errors import InvalidInput
from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
from hybrid5dof.toolpath import PartFrame, parse_apt
from hybrid5dof.viz import toolpath as viz_toolpath
from hybrid5dof.viz.scene import RobotScene


def test_axis_segments_run_from_the_tip_towards_the_spindle():
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    axes = np.array([[0.0, 0.0, -1.0], [0.6, 0.0, -0.8], [0.0, 0.0, -1.0]])
    segments = viz_toolpath.axis_segments(points, axes, length=0.5, count=2)
    np.testing.assert_allclose(segments, [[0, 0, 0], [0, 0, 0.5], [2, 0, 0], [2, 0, 0.5]])
    with pytest.raises(InvalidInput, match="shape"):
        viz_toolpath.axis_segments(points, axes[:2])
    with pytest.raises(InvalidInput, match="length"):
        viz_toolpath.axis_segments(points, axes, length=0.0)


def test_tool_axes_are_recorded_in_the_scene():
    scene = RobotScene()
    viz_toolpath.draw_tool_axes(scene, np.zeros((4, 3)), np.tile([0.0, 0.0, -1.0], (4, 1)))
    assert scene.viewer.window.tree.find(["meshcat", "paths", "tool_axis"]).object is not None


def test_export_draws_the_reference_axes(tmp_path, monkeypatch):
    robot = hybrid5dof.load()
    program = "MULTAX/ON\nFEDRAT/6000\nGOTO/0,0,0,0,0,1\nGOTO/10,0,0,0.2588190,0,0.9659258\n"
    trajectory = ToolPathTrajectory(parse_apt(program).timed(PartFrame(np.array([0.0, -1.4, -1.6]))))
    history = hybrid5dof.simulate(robot, trajectory, control.ComputedTorque(robot), 1e-3, duration=0.2)
    drawn = []
    real = viz_toolpath.draw_tool_axes
    monkeypatch.setattr(viz_toolpath, "draw_tool_axes", lambda scene, p, a, **kw: drawn.append(a) or real(
        scene, p, a, **kw))
    page = viz_toolpath.export_toolpath_html(history, tmp_path / "run.html", trajectory)
    assert page.stat().st_size > 10_000
    np.testing.assert_allclose(drawn[0], trajectory.tool_axis(history.t))
