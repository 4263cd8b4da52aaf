"""Every figure of the report the toolkit can draw, regenerated in one call, with ``index.md``.

:func:`make_figures` writes ``figNN_<content>.png`` files and ``index.md``: for each report
figure (شکل N) the files, the function that drew them and, where the report gave numbers, the
report's numbers next to the toolkit's. Figures the toolkit cannot draw (a photo, Simulink and
block diagrams, code listings) are listed with what stands for them. ``hybrid5dof figures`` is the CLI.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...._io import output_dir, write_text
from ....errors import InvalidInput
from .._resolve import resolve_params
from ..params import Params
from ._axes import figure as _figure

__all__ = ["FIGURES", "FigureRecord", "make_figures", "write_index"]


@dataclass
class FigureRecord:
    """One report figure: what the toolkit drew for it (paths relative to the output directory)."""

    number: str
    title: str
    files: list[str] = field(default_factory=list)
    how: str = ""
    report: str = ""
    toolkit: str = ""


def _fig02(out: Path, p: Params, ctx: dict[str, Any]) -> FigureRecord:
    from ..kinematics import forward
    from .schematic import SCHEMATIC_Q, draw_dh_schematic

    fig = _figure((12, 7), None)
    frames = draw_dh_schematic(fig, SCHEMATIC_Q, p)
    fig.savefig(out / "fig02_dh_frames.png", dpi=100)
    gap = float(np.max(np.abs(frames[-1] - forward(np.array(SCHEMATIC_Q), p))))
    return FigureRecord("2", "kinematic schematic with the DH frames", ["fig02_dh_frames.png"],
                        "`report.schematic.draw_dh_schematic` (DH chain of `dh_table.hybrid_dh_table`)",
                        "L0 = 465+50+2·285 mm (RVC offset), L1 = 0.45 (its Jacobian, in m)",
                        f"L0 = {p.L0 * 1e3:.0f} mm, L1 = {p.L1 * 1e3:.0f} mm; frame 6 of the DH chain = closed-form "
                        f"FK to {gap:.1e}")


def _fig03_04(out: Path, p: Params, ctx: dict[str, Any]) -> list[FigureRecord]:
    from .parallel_view import draw_parallel_top_view

    q = (0.6, 0.35)
    fig = _figure((7.5, 7.5))
    g = draw_parallel_top_view(fig.add_subplot(), q, p)
    fig.suptitle("Parallel module, top view (from the geometry at φ1 = 0.6 m, φ2 = 20°)", fontsize=10)
    fig.savefig(out / "fig03_parallel_top_view.png", dpi=100)
    fig = _figure((13, 7))
    limit = float(p.q_upper[1])
    for k, phi2 in enumerate((p.q_lower[1], p.q_upper[1])):
        ax = fig.add_subplot(1, 2, k + 1)
        draw_parallel_top_view(ax, (0.6, float(phi2)), p)
        ax.set_title(f"φ2 = {np.degrees(phi2):+.0f}° (its limit)", fontsize=10)
    fig.savefig(out / "fig04_phi2_limits.png", dpi=90)
    reach = 0.5 * p.L3 * math.tan(limit)
    return [
        FigureRecord("3", "parallel module, annotated top view", ["fig03_parallel_top_view.png"],
                     "`report.parallel_view.draw_parallel_top_view` (nuts from `parallel.to_actuators`)",
                     "\\|X2 − X1\\| = L3 tan φ2, X1,2 = φ1 ± (L3/2) tan φ2, 'needs tan φ2 > 0'",
                     f"X2 − X1 = L3 tan φ2 signed, no sign condition (SPEC §4); at φ1 = 0.6 m, φ2 = 20°: "
                     f"X1 = {g.X1 * 1e3:.0f} mm, X2 = {g.X2 * 1e3:.0f} mm; L3 = {p.L3 * 1e3:.0f} mm (assumed)"),
        FigureRecord("4", "physical range of φ2", ["fig04_phi2_limits.png"], "`draw_parallel_top_view` at ±limit",
                     "φ2 ∈ [−53°, 53°]", f"φ2 ∈ ±{np.degrees(limit):.0f}°; there the nuts stand ∓{reach * 1e3:.0f} mm "
                     "from φ1"),
    ]


def _fig05(out: Path, p: Params, ctx: dict[str, Any]) -> FigureRecord:
    from .ranges import REPORT_LOWER, REPORT_UPPER, plot_joint_ranges

    plot_joint_ranges(out / "fig05_joint_ranges.png", p)

    def fmt(lo: float, hi: float, j: int) -> str:
        if not (math.isfinite(lo) and math.isfinite(hi)):
            return "unlimited"
        return f"{lo * 1e3:.0f}–{hi * 1e3:.0f} mm" if j in (0, 2) else f"{lo:.3g}–{hi:.3g} rad"

    report = ", ".join(f"φ{j + 1} {fmt(REPORT_LOWER[j], REPORT_UPPER[j], j)}" for j in range(5))
    spec = ", ".join(f"φ{j + 1} {fmt(p.q_lower[j], p.q_upper[j], j)}" for j in range(5))
    return FigureRecord("5", "joint ranges (code listing)", ["fig05_joint_ranges.png"],
                        "`report.ranges.plot_joint_ranges` (`workspace --ranges report` or `spec`)", report,
                        spec + " (the report's φ3 0–500 mm cannot hold its own paths)")


def _fig07(out: Path, p: Params, ctx: dict[str, Any]) -> FigureRecord:
    from ....workspace_plot import plot_workspace
    from ....workspace_views import plot_workspace_projection, plot_workspace_views
    from ..workspace import REPORT_GRID, exact_volume, sample_workspace
    from .ranges import report_ranges_params

    cloud = sample_workspace(p, samples=int(ctx["workspace_samples"]), seed=0)
    files = ["fig07_workspace_3d.png", "fig07_workspace_xz.png", "fig07_workspace_yz.png",
             "fig07_workspace_views.png", "fig07_workspace_report_ranges.png"]
    shown = 25_000  # points drawn per plot: legible, and the 3-D scatters dominate the run time
    plot_workspace(cloud, out / files[0], title="Tool-point workspace, SPEC joint ranges", max_points=shown)
    plot_workspace_projection(cloud, out / files[1], "xz", max_points=shown)
    plot_workspace_projection(cloud, out / files[2], "yz", max_points=shown)
    plot_workspace_views(cloud, out / files[3], title="Tool-point workspace, SPEC joint ranges", max_points=shown)
    rp = report_ranges_params(p)
    report_cloud = sample_workspace(rp, grid=REPORT_GRID)
    plot_workspace_views(report_cloud, out / files[4], max_points=shown,
                         title="Tool-point workspace, the report's joint ranges and 100×30×25×10×10 grid")
    lo, hi = cloud.bounds()
    rlo, rhi = report_cloud.bounds()
    box = ", ".join(f"{a} [{1e3 * lo[k]:.0f}, {1e3 * hi[k]:.0f}]" for k, a in enumerate("xyz"))
    rbox = ", ".join(f"{a} [{1e3 * rlo[k]:.0f}, {1e3 * rhi[k]:.0f}]" for k, a in enumerate("xyz"))
    return FigureRecord("7", "workspace: 3-D, top view, and the x–z and y–z projections", files,
                        "`workspace_views.plot_workspace_views`/`plot_workspace_projection`, `workspace_plot."
                        "plot_workspace`; CLI `hybrid5dof workspace --ranges report --report-grid --projections F`",
                        "a MATLAB scatter of its grid, no numbers",
                        f"SPEC ranges: {box} mm, exact volume {exact_volume(p):.3f} m³; report ranges: {rbox} mm, "
                        f"{exact_volume(rp):.3f} m³")


def _fig10_13(out: Path, p: Params, ctx: dict[str, Any]) -> list[FigureRecord]:
    from ..report_paths import lissajous, saddle
    from .playback import kinematic_playback, plot_playback, plot_reference_path, plot_stick_playback

    traj = saddle(p)
    pb = kinematic_playback(traj, 0.01, p)
    plot_stick_playback(pb, out / "fig10_playback_3d.png", p)
    plot_playback(pb, out / "fig11_playback_saddle.png", p)
    liss = lissajous(p)
    plot_reference_path(liss, out / "fig12_lissajous_reference.png", p)
    plot_reference_path(traj, out / "fig13_saddle_reference.png", p)
    liss_phi2 = float(np.degrees(np.max(np.abs(kinematic_playback(liss, 0.005, p).q[:, 1]))))
    saddle_phi2 = float(np.degrees(np.max(np.abs(pb.q[:, 1]))))
    a = np.asarray(traj.task(pb.t).a)
    accel, accel_x = float(np.max(np.linalg.norm(a, axis=1))) / 9.81, float(np.max(np.abs(a[:, 0]))) / 9.81
    return [
        FigureRecord("10", "3-D playback (RVC)", ["fig10_playback_3d.png"], "`report.playback.plot_stick_playback`",
                     "RVC animation of the IK joint values",
                     "stick figure at 7 instants of the saddle, joints from IK"),
        FigureRecord("11", "tool position and joint values along the path, from IK alone",
                     ["fig11_playback_saddle.png"], "`report.playback.kinematic_playback` + `plot_playback`",
                     "plots only",
                     f"saddle, FK(IK) − path ≤ {pb.round_trip_error:.1e} m; φ1..φ5 within the SPEC limits"),
        FigureRecord("12", "Lissajous reference path", ["fig12_lissajous_reference.png"],
                     "`report.playback.plot_reference_path(report_paths.lissajous())`",
                     "x = 400 sin 5t, y = 400 cos 5t − 1500, z = 400 sin 6t − 1800 mm, 10 s; presented as usable",
                     f"same path; needs peak \\|φ2\\| = {liss_phi2:.1f}° > 53°: infeasible for this robot"),
        FigureRecord("13", "saddle reference path", ["fig13_saddle_reference.png"],
                     "`report.playback.plot_reference_path(report_paths.saddle())`",
                     "10 s in the text (12 s in its script); z formula printed without the /200",
                     f"12 s with /200 (SPEC §5); peak \\|φ2\\| = {saddle_phi2:.1f}°, peak tool acceleration "
                     f"{accel:.1f} g (x alone {accel_x:.1f} g, SPEC's ≈ 4 g)"),
    ]


def _fig16(out: Path, p: Params, ctx: dict[str, Any]) -> list[FigureRecord]:
    from ....control import pid_step_scenario
    from ....plots import plot_step_response
    from .runs import joint_pid_saddle, plot_pid_claim

    response = pid_step_scenario()
    plot_step_response(response, out / "fig16_pid_step.png")
    s = response.summary()
    bare = pid_step_scenario(prefilter=False).summary()
    history = joint_pid_saddle(p)
    plot_pid_claim(history, out / "fig16_joint_pid_saddle_errors.png")
    peak = np.max(np.abs(history.error), axis=0)
    ctx["joint_pid_peak"] = peak
    errors = ", ".join(f"{name} {peak[j] * (1e3 if u == 'm' else 1.0):.3g} {'mm' if u == 'm' else 'rad'}"
                       for j, (name, u) in enumerate(zip(history.joint_names, history.units, strict=True)))
    return [
        FigureRecord("16", "motor PID step with a 1 N·m load step at t = 5 s", ["fig16_pid_step.png"],
                     "`control.pid_step_scenario` + `plots.plot_step_response` (CLI `hybrid5dof pid-step`)",
                     "P = 2873.6, I = 18485.7, D = 95.68, N = 11196.5; prefilter 25/(s+25); plot only",
                     f"overshoot {s['overshoot_percent']:.2f} % ({bare['overshoot_percent']:.0f} % without the "
                     f"prefilter), load peak {s['load_peak_deviation_deg']:.2f}°, recovered to 2 % in "
                     f"{s['load_recovery_time_s']:.2f} s"),
        FigureRecord("16 (claim)", "'one PID per joint is enough for the robot'", ["fig16_joint_pid_saddle_errors.png"],
                     "`report.runs.joint_pid_saddle` (CLI `hybrid5dof simulate --controller joint-pid`)",
                     "claimed, not simulated on the robot",
                     f"**fails on the saddle**: peak errors {errors} (motor rotors on the plant, RK4 at 0.1 ms)"),
    ]


def _fig19(out: Path, p: Params, ctx: dict[str, Any]) -> FigureRecord:
    from ....plots import plot_joint_tracking, plot_tool_path
    from .runs import FIG19_OFFSET, computed_torque_offset, plot_convergence, settle_time_2pct

    history = computed_torque_offset(FIG19_OFFSET, p)
    files = ["fig19_computed_torque_joints.png", "fig19_computed_torque_convergence.png",
             "fig19_computed_torque_tool_path.png"]
    plot_joint_tracking(history, out / files[0], limits=(p.lower, p.upper))
    plot_convergence(history, out / files[1])
    plot_tool_path(history, out / files[2])
    rel = np.abs(history.error) / np.abs(history.error[0])
    settled = [float(history.t[np.nonzero(rel[:, j] > 0.02)[0][-1] + 1]) for j in range(rel.shape[1])]
    return FigureRecord("19", "computed torque converging onto the saddle", files,
                        "`simulate(..., initial_offset=Δq)` via `report.runs.computed_torque_offset` (CLI "
                        "`hybrid5dof simulate --initial-offset 0.05,0.1,0.05,0.2,0.2`)",
                        "Kp = 25, Kd = 10; 'reduces the error to zero very fast' (its run starts on the path)",
                        f"from Δq = {list(FIG19_OFFSET)} (m/rad): every joint within 2 % of its offset after "
                        f"{min(settled):.2f}–{max(settled):.2f} s (theory (1+5t)e^(−5t): {settle_time_2pct():.2f} s)")


def _velocity(out: Path, p: Params, ctx: dict[str, Any]) -> FigureRecord:
    from ....resolved_rate import resolved_rates
    from ..serial import load
    from .schematic import SCHEMATIC_Q

    robot = load(p)
    q = np.array(SCHEMATIC_Q)
    psi = float(q[1] + q[3])
    tilt = resolved_rates(robot, q, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0])  # 1 rad/s about x0: partly not realisable
    qdot = np.array([0.1, 0.2, -0.1, 0.3, -0.2])
    back = resolved_rates(robot, q, robot.jacobian(q) @ qdot)
    return FigureRecord("J", "velocity appendix (no figure): Jacobian, twist → joint rates", [],
                        "`hybrid5dof.resolved_rate.resolved_rates(robot, q, twist)` (any Robot; least squares, "
                        "the non-realisable part reported)",
                        "Jee printed with cos φ3 for cos φ5 in entry (1,1) and L1 = 0.45 (m) amid mm; ω6 as printed "
                        "is right; no twist → rates map",
                        f"Jee with the typo fixed = Pinocchio's to 1e-12; the robot cannot turn the tool about "
                        f"(sin ψ, cos ψ, 0): at ψ = {np.degrees(psi):.0f}° a 1 rad/s turn about x0 leaves "
                        f"{tilt.residual_norm:.3f} rad/s unrealised (= \\|sin ψ\\|); realisable twists give the rates "
                        f"back to {np.max(np.abs(back.qdot - qdot)):.0e}")


def _not_drawn() -> list[FigureRecord]:
    return [
        FigureRecord("1", "photo of the robot", [], "3-D model instead: `hybrid5dof view` (meshcat)", "", ""),
        FigureRecord("6", "forward-kinematics loop (code listing)", [], "`workspace.sample_workspace`", "", ""),
        FigureRecord("8.1, 8.2", "SolidWorks model", [], "`hybrid5dof view` (meshcat, URDF of the whole machine)",
                     "", ""),
        FigureRecord("9", "RVC robot definition (code listing)", [], "`machines.hybrid5dof.dh_table.hybrid_dh_table`; "
                     "its rows are printed on fig02", "RVC adds frame 6 as a 6th revolute joint",
                     "frame 6 fixed (SPEC §2)"),
        FigureRecord("14, 15", "DC-motor block diagram and PID gains", [], "`control.dc_motor` (REPORT_MOTOR, "
                     "REPORT_PID)", "J = 0.01, b = 0.1, Km = Kb = 0.01, Ra = 1, La = 0.01", "same; closed-loop poles "
                     "−11197, −37.2 ± 79.8j, −25.4, −9.39 (`hybrid5dof pid-step`)"),
        FigureRecord("17, 18", "Simulink diagrams", [], "`hybrid5dof.simulate` (the loop), `Robot.forward_dynamics`",
                     "", ""),
    ]


#: Figure groups by report figure number: the drawers :func:`make_figures` can run.
FIGURES: dict[int, Callable[[Path, Params, dict[str, Any]], Any]] = {
    2: _fig02, 3: _fig03_04, 5: _fig05, 7: _fig07, 10: _fig10_13, 16: _fig16, 19: _fig19,
}
#: Report figures each drawer covers (``only=[4]`` runs the drawer of 3 and 4).
_COVERS = {2: (2,), 3: (3, 4), 5: (5,), 7: (7,), 10: (10, 11, 12, 13), 16: (16,), 19: (19,)}


def make_figures(out: str | Path, *, only: Iterable[int] | None = None, params: Params | None = None,
                 workspace_samples: int = 100_000, progress: bool = False) -> list[FigureRecord]:
    """Draw the report's figures into ``out`` (created if needed) and write ``out/index.md``.

    Args:
        out: output directory.
        only: report figure numbers to draw (e.g. ``[2, 3, 7]``); all when ``None``. The index
            still lists every report figure (those skipped say so).
        params: parameter set (reference when ``None``).
        workspace_samples: random joint samples of the Fig. 7 workspace (SPEC ranges).
        progress: print one line per figure group to stderr.

    Returns:
        The :class:`FigureRecord` of every report figure, in report order.

    Raises:
        InvalidInput: an ``only`` number that is no report figure the toolkit draws.
    """
    import sys

    p = resolve_params(params)
    directory = output_dir(out, "the figures --out")
    wanted = None if only is None else {int(n) for n in only}
    drawable = {n for covered in _COVERS.values() for n in covered}
    if wanted is not None and not wanted <= drawable:
        raise InvalidInput(f"figures {sorted(wanted - drawable)} are not drawn by the toolkit; choose from "
                           f"{sorted(drawable)}")
    ctx: dict[str, Any] = {"workspace_samples": workspace_samples}
    records = _not_drawn() + [_velocity(directory, p, ctx)]
    for key, drawer in FIGURES.items():
        covers = _COVERS[key]
        if wanted is not None and not wanted & set(covers):
            records += [FigureRecord(str(n), "(not drawn in this run)") for n in covers]
            continue
        if progress:
            print(f"figures: drawing Fig. {', '.join(map(str, covers))}", file=sys.stderr, flush=True)
        result = drawer(directory, p, ctx)
        records += result if isinstance(result, list) else [result]
    records.sort(key=lambda r: (float(r.number.split()[0].split(",")[0]) if r.number[0].isdigit() else 99.0, r.number))
    write_index(records, directory / "index.md")
    return records


def write_index(records: list[FigureRecord], path: Path) -> Path:
    """Write ``index.md``: per report figure the files, how they were drawn, the report's and the toolkit's numbers."""
    lines = ["# The report's figures, regenerated by hybrid5dof", "",
             "Written by `hybrid5dof figures --out DIR` (`machines.hybrid5dof.report.figures.make_figures`). "
             "Functions are in `hybrid5dof` (`report.` = `hybrid5dof.machines.hybrid5dof.report.`). SI inside, "
             "mm/deg on the plots.", "",
             "| Fig. | content | files | drawn by | report | toolkit |", "|---|---|---|---|---|---|"]
    for r in records:
        files = "<br>".join(f"[{name}]({name})" for name in r.files) or "—"
        lines.append(f"| {r.number} | {r.title} | {files} | {r.how or '—'} | {r.report or '—'} | {r.toolkit or '—'} |")
    lines.append("")
    return write_text(path, "\n".join(lines), "the figure index")
