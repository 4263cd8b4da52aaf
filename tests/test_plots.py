"""Plots: every figure is written as a real, non-empty PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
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
    (tmp_path / "sub").mkdir()  # a file's directory is never created (hybrid5dof._io)
    path = plots.plot_step_response(response, tmp_path / "sub" / "pid.png")
    assert path.parent.name == "sub" and _is_png(path)


def test_figures_differ_with_the_data(tmp_path):
    """A plot that ignored its data would give identical files for different histories."""
    a, b = synthetic(), synthetic()
    b.q = b.q + np.linspace(0.0, 0.5, b.t.size)[:, None]
    first = plots.plot_joint_tracking(a, tmp_path / "a.png").read_bytes()
    second = plots.plot_joint_tracking(b, tmp_path / "b.png").read_bytes()
    assert first != second


@pytest.fixture
def figures(monkeypatch):
    """Keep every figure the plot functions save (they close it otherwise)."""
    kept = []

    def keep(fig, path):
        kept.append(fig)
        return Path(path)

    monkeypatch.setattr(plots, "_save", keep)
    yield kept
    import matplotlib.pyplot as plt

    for fig in kept:
        plt.close(fig)


def _ylabels(fig) -> list[str]:
    return [ax.get_ylabel() for ax in fig.axes]


def test_joint_plot_units_limits_and_no_magnified_rounding_noise(tmp_path, figures):
    history = synthetic()
    history.q_ref[:, 1] = 0.0
    history.q[:, 1] = 1e-14 * np.sin(50.0 * history.t)  # a joint that holds still, up to rounding
    plots.plot_joint_tracking(history, tmp_path / "j.png", limits=([-1.0, -0.5], [2.0, np.inf]))
    (fig,) = figures
    slide, turn = fig.axes
    assert _ylabels(fig) == ["slide [mm]", "turn [deg]"]
    low, high = turn.get_ylim()
    assert high - low >= 0.1  # degrees: noise of 1e-14 rad is drawn as a flat line
    np.testing.assert_allclose(turn.lines[1].get_ydata(), np.degrees(history.q[:, 1]))
    # limits in display units: slide at -1000 and 2000 mm, turn at -0.5 rad = -28.6° (the +inf bound is not drawn)
    limit_levels = sorted(line.get_ydata()[0] for line in slide.lines[2:])
    assert limit_levels == pytest.approx([-1000.0, 2000.0])
    assert [line.get_ydata()[0] for line in turn.lines[2:]] == pytest.approx([np.degrees(-0.5)])
    assert turn.get_ylim() == (low, high)  # a far-away limit does not squash the motion
    assert "joint limit" in [t.get_text() for t in slide.get_legend().get_texts()]


def test_error_and_effort_panels_keep_one_unit_each(tmp_path, figures):
    history = synthetic()
    plots.plot_tracking_errors(history, tmp_path / "e.png")
    plots.plot_efforts(history, tmp_path / "f.png")
    errors, efforts = figures
    assert _ylabels(errors) == ["joint error [mm]", "joint error [deg]", "|tool error| [mm]"]
    np.testing.assert_allclose(errors.axes[0].lines[0].get_ydata(), 1e3 * 0.01 * np.sin(2 * np.pi * history.t),
                               atol=1e-12)
    np.testing.assert_allclose(errors.axes[1].lines[0].get_ydata(), np.full(history.t.size, np.degrees(0.002)))
    np.testing.assert_allclose(errors.axes[2].lines[0].get_ydata(), 5.0)  # the constant 5 mm tool offset
    assert _ylabels(efforts)[:3] == ["joint force [N]", "joint torque [N·m]", "screw forces [N]"]  # the F channel
    np.testing.assert_allclose(efforts.axes[2].lines[1].get_ydata(), -80.0 * history.t)  # F2 of synthetic()
    np.testing.assert_allclose(efforts.axes[1].lines[0].get_ydata(), -3.0 + history.t)


def test_exact_start_leaves_a_gap_on_the_log_axis_not_a_fake_floor(tmp_path, figures):
    history = synthetic()
    history.tool_ref = history.tool_position.copy()
    history.tool_ref[1:, 2] += 1e-3 * history.t[1:]  # zero error at t = 0 only
    plots.plot_tracking_errors(history, tmp_path / "e.png")
    tool = figures[0].axes[-1].lines[0].get_ydata()
    assert np.isnan(tool[0]) and tool[-1] == pytest.approx(1.0)


def test_tool_path_axes_share_one_scale(tmp_path, figures):
    plots.plot_tool_path(synthetic(), tmp_path / "p.png")
    ax = figures[0].axes[0]
    assert [ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()] == ["x [mm]", "y [mm]", "z [mm]"]
    aspect = ax.get_box_aspect()
    # synthetic path: x spans 1000 mm, the reference is offset by 3 mm in y and 4 mm in z
    assert aspect[1] / aspect[0] == pytest.approx(3.0 / 1000.0) and aspect[2] / aspect[0] == pytest.approx(0.004)
