"""Plots: every figure is written as a real, non-empty PNG."""

from __future__ import annotations

import numpy as np
from test_history import synthetic

from hybrid5dof import plots
from hybrid5dof.control import pid_step_scenario

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _is_png(path) -> bool:
    data = path.read_bytes()
    return data.startswith(PNG_SIGNATURE) and len(data) > 5000


def test_save_all_writes_four_pngs(tmp_path):
    paths = plots.save_all(synthetic(), tmp_path / "figs")
    assert [p.name for p in paths] == ["joints.png", "errors.png", "efforts.png", "tool_path.png"]
    assert all(_is_png(p) for p in paths)


def test_figures_without_tool_reference_or_screws(tmp_path):
    history = synthetic(with_screws=False)
    history.tool_ref = None
    for function in (plots.plot_tracking_errors, plots.plot_efforts, plots.plot_tool_path):
        assert _is_png(function(history, tmp_path / f"{function.__name__}.png"))


def test_step_response_figure(tmp_path):
    response = pid_step_scenario(t_end=6.0, load_step_time=3.0)
    path = plots.plot_step_response(response, tmp_path / "sub" / "pid.png")
    assert path.parent.name == "sub" and _is_png(path)


def test_figures_differ_with_the_data(tmp_path):
    """A plot that ignored its data would give identical files for different histories."""
    a, b = synthetic(), synthetic()
    b.q = b.q + np.linspace(0.0, 0.5, b.t.size)[:, None]
    first = plots.plot_joint_tracking(a, tmp_path / "a.png").read_bytes()
    second = plots.plot_joint_tracking(b, tmp_path / "b.png").read_bytes()
    assert first != second
