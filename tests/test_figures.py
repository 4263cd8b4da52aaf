"""The report's figures: geometry drawn = the models (DH chain vs closed-form FK, nuts vs the parallel
map), the initial offset of Fig. 19 against the closed-form error decay, the workspace ranges by hand,
and ``hybrid5dof figures`` writing its index and PNGs that change with the data."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import in_limit_q
from hypothesis import given, settings

from hybrid5dof.cli import main
from hybrid5dof.errors import InvalidInput
from hybrid5dof.machines.hybrid5dof.kinematics import forward
from hybrid5dof.machines.hybrid5dof.parallel import to_actuators
from hybrid5dof.machines.hybrid5dof.params import Params
from hybrid5dof.machines.hybrid5dof.report.figures import make_figures
from hybrid5dof.machines.hybrid5dof.report.parallel_view import draw_parallel_top_view, parallel_geometry
from hybrid5dof.machines.hybrid5dof.report.ranges import ranges_params, report_ranges_params
from hybrid5dof.machines.hybrid5dof.report.schematic import dh_frames

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
WIDE = Params().replace(L3=0.6, L1=0.5, screw_stroke=(-0.6, 2.2))  # non-reference geometry


def _axes():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure()
    FigureCanvasAgg(fig)
    return fig.add_subplot()


@pytest.mark.parametrize("params", [Params(), WIDE])
@given(q=in_limit_q())
@settings(max_examples=25)
def test_dh_frame_6_is_the_closed_form_tool_pose(params, q):
    frames = dh_frames(q, params)
    assert np.allclose(frames[0], np.eye(4))
    assert np.allclose(frames[6], forward(q, params), atol=1e-12)
    # frames 4, 5, 6 share the tool point (the θ4 and θ5 axes meet there); frame 1 is the carriage at (0, −φ1, 0)
    assert np.allclose(frames[4][:3, 3], frames[6][:3, 3]) and np.allclose(frames[5][:3, 3], frames[6][:3, 3])
    assert np.allclose(frames[1][:3, 3], [0.0, -q[0], 0.0], atol=1e-12)


@pytest.mark.parametrize("params", [Params(), WIDE])
@given(q=in_limit_q())
@settings(max_examples=25)
def test_parallel_geometry_is_the_parallel_map_and_the_fk(params, q):
    g = parallel_geometry(q, params)
    X1, X2 = to_actuators(q[0], q[1], params, check=False)
    assert np.allclose(g.nut_A, [-params.L3 / 2, -X1]) and np.allclose(g.nut_C, [params.L3 / 2, -X2])
    # both nuts lie on the rod through the turntable centre; the arm to the tool is perpendicular to it
    for nut in (g.nut_A, g.nut_C):
        d = nut - g.centre
        assert abs(d[0] * g.rod_direction[1] - d[1] * g.rod_direction[0]) < 1e-12
    assert abs((g.tool - g.centre) @ g.rod_direction) < 1e-12
    assert np.allclose(g.tool, forward(q, params)[:2, 3], atol=1e-12)


@pytest.mark.parametrize("q", [(0.6, 0.35), (1.2, -0.9), (0.0, 0.0)])
def test_drawn_nuts_sit_at_the_actuator_positions(q):
    ax = _axes()
    g = draw_parallel_top_view(ax, q, WIDE)
    X1, X2 = to_actuators(q[0], q[1], WIDE, check=False)
    from matplotlib.patches import Rectangle

    centres = [np.array(p.get_xy()) + 0.5 * np.array([p.get_width(), p.get_height()])
               for p in ax.patches if isinstance(p, Rectangle)]
    for expected in (1e3 * np.array([-WIDE.L3 / 2, -X1]), 1e3 * np.array([WIDE.L3 / 2, -X2])):
        assert any(np.allclose(c, expected, atol=1e-9) for c in centres), expected
    labels = " ".join(t.get_text() for t in ax.texts)
    assert f"X1 = {X1 * 1e3:.0f} mm" in labels and f"X2 = {X2 * 1e3:.0f} mm" in labels
    assert f"φ2 = {math.degrees(q[1]):.1f}°" in labels and f"L3 = {WIDE.L3 * 1e3:.0f} mm" in labels
    assert pytest.approx(X1) == g.X1


def test_report_ranges_are_the_reports_fig5():
    p = report_ranges_params()
    assert np.allclose(p.lower, [0.0, -0.92, 0.0, 0.0, 0.0])
    assert np.allclose(p.upper, [2.0, 0.92, 0.5, 2 * math.pi, 2 * math.pi])
    assert ranges_params("spec") == Params()
    with pytest.raises(InvalidInput, match="spec"):
        ranges_params("matlab")


def test_workspace_cli_report_ranges_and_the_deprecated_seed_grid(capsys, tmp_path):
    assert main(["workspace", "--report-grid", "--ranges", "report", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    # V = L1 (sin φ2max − sin φ2min) Δφ1 Δφ3, by hand with the report's ranges
    assert info["exact_volume_m3"] == pytest.approx(0.45 * 2 * math.sin(0.92) * 2.0 * 0.5, rel=1e-12)
    assert info["ranges"] == "report" and info["n_samples"] == 100 * 30 * 25 * 10 * 10
    assert info["bounds_min_m"][2] == pytest.approx(-1.085 - 0.5) and info["bounds_max_m"][2] == pytest.approx(-1.085)
    out = tmp_path / "views.png"
    assert main(["workspace", "--seed-grid", "--json", "--projections", str(out)]) == 0
    captured = capsys.readouterr()
    assert "deprecated" in captured.err and "--report-grid" in captured.err
    assert json.loads(captured.out)["sampling"].startswith("report grid")
    assert out.read_bytes().startswith(PNG_SIGNATURE)


def test_initial_offset_starts_off_the_path_and_decays_like_the_closed_form(robot):
    """Computed torque with an exact model: ë + 10 ė + 25 e = 0, e(0) = −Δq, ė(0) = 0 → e = −Δq (1 + 5t) e^(−5t)."""
    from hybrid5dof.control.registry import build_controller
    from hybrid5dof.machines.hybrid5dof.report_paths import saddle
    from hybrid5dof.simulation import simulate

    traj = saddle(robot.params)
    controller = build_controller("computed-torque", robot, traj.joint(0.0).q)
    dq = np.array([0.02, -0.05, 0.03, 0.1, -0.2])
    history = simulate(robot, traj, controller, 1e-3, duration=1.0, initial_offset=dq)
    assert np.allclose(history.q[0], traj.joint(0.0).q + dq, atol=1e-15)
    t = history.t[:, None]
    assert np.allclose(history.error, -dq * (1 + 5 * t) * np.exp(-5 * t), atol=1e-8)
    # added to an explicit q0 too; a wrong length is refused by name
    q0 = traj.joint(0.0).q + 0.01
    both = simulate(robot, traj, controller, 1e-3, duration=0.01, q0=q0, initial_offset=dq)
    assert np.allclose(both.q[0], q0 + dq)
    with pytest.raises(InvalidInput, match="initial_offset"):
        simulate(robot, traj, controller, 1e-3, duration=0.01, initial_offset=[0.1, 0.2])


def test_simulate_cli_reads_the_initial_offset(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["simulate", "--duration", "0.05", "--initial-offset=-0.02,0,0.01,0,0", "--out", str(out),
                 "--json", "--no-progress"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["max_error"][0] == pytest.approx(0.02) and summary["max_error"][2] == pytest.approx(0.01)
    with pytest.raises(SystemExit) as refused:  # argparse's usage error
        main(["simulate", "--initial-offset", "0.1,abc", "--out", str(out)])
    assert refused.value.code == 2
    assert "--initial-offset" in capsys.readouterr().err


def test_figures_command_writes_the_index_and_pngs(tmp_path, capsys):
    out = tmp_path / "figs"
    assert main(["figures", "--out", str(out), "--only", "3,5", "--no-progress"]) == 0
    assert "index.md" in capsys.readouterr().out
    index = (out / "index.md").read_text(encoding="utf-8")
    for number in ("| 1 |", "| 2 |", "| 3 |", "| 4 |", "| 7 |", "| 11 |", "| 16 |", "| 19 |"):
        assert number in index
    assert "fig03_parallel_top_view.png" in index and "0–500 mm" in index  # Fig. 5: the report's φ3 range
    for name in ("fig03_parallel_top_view.png", "fig04_phi2_limits.png", "fig05_joint_ranges.png"):
        assert (out / name).read_bytes().startswith(PNG_SIGNATURE) and (out / name).stat().st_size > 10_000
    assert not (out / "fig19_computed_torque_joints.png").exists()  # not asked for
    with pytest.raises(InvalidInput, match="not drawn"):
        make_figures(tmp_path / "none", only=[8])


def test_figures_change_with_the_data(tmp_path):
    reference = make_figures(tmp_path / "a", only=[3])
    wide = make_figures(tmp_path / "b", only=[3], params=WIDE)
    name = "fig03_parallel_top_view.png"
    assert (tmp_path / "a" / name).read_bytes() != (tmp_path / "b" / name).read_bytes()
    row = {r.number: r for r in reference}["3"]
    row_wide = {r.number: r for r in wide}["3"]
    assert "L3 = 420 mm" in row.toolkit and "L3 = 600 mm" in row_wide.toolkit
