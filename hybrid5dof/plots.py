"""PNG figures of a simulation :class:`~hybrid5dof.history.History` and of the motor PID step.

Matplotlib with the non-interactive Agg backend (works headless). Every function takes the
data and an output path and returns the path. Plots show mm / deg for readability (the data
stay SI).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ._io import output_dir, writing

__all__ = [
    "plot_efforts",
    "plot_joint_tracking",
    "plot_step_response",
    "plot_tool_path",
    "plot_tracking_errors",
    "save_all",
]


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _display(units: list[str]) -> list[tuple[float, str]]:
    """Per-joint display scale and unit: m → mm, rad → deg."""
    return [(1e3, "mm") if u == "m" else (float(np.degrees(1.0)), "deg") for u in units]


#: Smallest y-span shown for a joint position [display unit]: a joint that holds still (or
#: moves by rounding noise, 1e-14) is drawn as a flat line, not as magnified noise.
_MIN_SPAN = {"mm": 1.0, "deg": 0.1}


def _at_least(ax: Any, span: float) -> None:
    """Widen the y-range of ``ax`` to ``span`` around its centre when it is narrower."""
    low, high = ax.get_ylim()
    if high - low < span:
        centre = 0.5 * (low + high)
        ax.set_ylim(centre - 0.5 * span, centre + 0.5 * span)


#: Position units of History joints, in panel order (prismatic first).
_UNITS = ("m", "rad")


def _groups(units: list[str]) -> list[tuple[str, list[int]]]:
    """Joints grouped by position unit, prismatic first: ``[("m", [0, 2]), ("rad", [1, 3, 4])]``."""
    return [(unit, [j for j, u in enumerate(units) if u == unit]) for unit in _UNITS if unit in units]


def _save(fig: Any, path: str | Path) -> Path:
    path = Path(path)
    try:
        with writing(path, "the figure"):
            fig.savefig(path, dpi=110)
    finally:
        _pyplot().close(fig)
    return path


def _title(history: Any) -> str:
    """Trajectory — controller, and the plant when it is not the nominal model (figures of runs differ)."""
    meta = history.metadata
    title = f"{meta.get('trajectory', '')} — {meta.get('controller', '')}"
    error = meta.get("mass_error")
    if isinstance(error, (int, float)) and error:
        return f"{title} (plant mass error {error:+.0%})"
    plant = meta.get("plant")
    if isinstance(plant, str) and plant and plant != "nominal model":
        return f"{title} (plant: {plant[:60]})"
    return title


def _joint_panels(history: Any, values: Any, panels: dict[str, tuple[float, str]], extra_row: int,
                  title: str) -> tuple[Any, Any]:
    """One panel per position unit (prismatic first) of ``values`` (N, nv), plus ``extra_row`` empty last rows.

    ``panels[unit]`` is the display scale and the y-label of the joints with that unit (``"m"``, ``"rad"``).
    """
    groups = _groups(history.units)
    rows = len(groups) + extra_row
    fig, axes = _pyplot().subplots(rows, 1, figsize=(8, 2.8 * rows + 0.4), sharex=True, squeeze=False)
    for ax, (unit, joints) in zip(axes[:, 0], groups, strict=False):
        scale, label = panels[unit]
        for j in joints:
            ax.plot(history.t, scale * values[:, j], lw=1.0, label=history.joint_names[j])
        ax.set_ylabel(label)
        ax.legend(loc="best", fontsize=8, ncol=3)
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(title)
    return fig, axes


def plot_joint_tracking(history: Any, path: str | Path, *, limits: Any = None) -> Path:
    """Each joint's reference and actual position against time (report Fig. 19).

    Args:
        history: a :class:`~hybrid5dof.history.History`.
        path: the PNG to write.
        limits: optional ``(q_lower, q_upper)``, each shape (nv,) in SI (±inf = unlimited);
            finite limits are drawn as red dotted lines.
    """
    plt = _pyplot()
    n = history.q.shape[1]
    bounds = None if limits is None else [np.asarray(b, dtype=float).reshape(n) for b in limits]
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.9 * n + 0.6), sharex=True, squeeze=False)
    drawn = False
    for j, ((scale, unit), ax) in enumerate(zip(_display(history.units), axes[:, 0], strict=True)):
        ax.plot(history.t, scale * history.q_ref[:, j], "k--", lw=1.2, label="reference")
        ax.plot(history.t, scale * history.q[:, j], lw=1.0, label="actual")
        _at_least(ax, _MIN_SPAN[unit])
        if bounds is not None:
            low, high = ax.get_ylim()
            for bound in (bounds[0][j], bounds[1][j]):
                with np.errstate(over="ignore"):  # Pinocchio's ±DBL_MAX (unlimited) overflows once scaled
                    shown = scale * bound
                if np.isfinite(shown):
                    ax.axhline(shown, color="r", lw=0.9, ls=":")
                    drawn = True
            ax.set_ylim(low, high)  # a far-away limit must not squash the motion
        ax.set_ylabel(f"{history.joint_names[j]} [{unit}]")
        ax.grid(alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if drawn:
        handles.append(plt.Line2D([], [], color="r", lw=0.9, ls=":"))
        labels.append("joint limit")
    axes[0, 0].legend(handles, labels, loc="best", fontsize=8)
    axes[0, 0].set_title(_title(history))
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    return _save(fig, path)


def plot_tracking_errors(history: Any, path: str | Path) -> Path:
    """Joint errors ``q_ref − q`` (one panel in mm, one in deg) and, when known, the tool error norm."""
    tool = history.tool_error
    panels = {unit: (scale, f"joint error [{shown}]") for unit in _UNITS for scale, shown in _display([unit])}
    fig, axes = _joint_panels(history, history.error, panels, tool is not None,
                              f"{_title(history)}: tracking error (reference − actual)")
    if tool is not None:
        norm = 1e3 * np.linalg.norm(tool, axis=1)
        ax = axes[-1, 0]
        if np.any(norm > 0.0):  # zeros (an exact start) have no logarithm: leave gaps, not a fake floor
            ax.semilogy(history.t, np.where(norm > 0.0, norm, np.nan), lw=1.0)
        else:
            ax.plot(history.t, norm, lw=1.0)
        ax.set_ylabel("|tool error| [mm]")
        ax.grid(alpha=0.3, which="both")
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    return _save(fig, path)


def plot_efforts(history: Any, path: str | Path) -> Path:
    """Joint forces [N] and torques [N·m] in separate panels, then one panel per effort channel.

    The effort channels are those the robot's machine records (``history.effort_channels()``; the
    hybrid robot's screw forces F1, F2 [N]).
    """
    panels = {"m": (1.0, "joint force [N]"), "rad": (1.0, "joint torque [N·m]")}
    channels = list(history.effort_channels().values()) if hasattr(history, "effort_channels") else []
    fig, axes = _joint_panels(history, history.tau, panels, len(channels), f"{_title(history)}: commanded efforts")
    for ax, channel in zip(axes[len(axes) - len(channels):, 0], channels, strict=True):
        for k, label in enumerate(channel.labels):
            ax.plot(history.t, channel.values[:, k], lw=1.0, label=label)
        ax.set_ylabel(f"{channel.description or 'effort'} [{channel.unit}]")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    return _save(fig, path)


def plot_tool_path(history: Any, path: str | Path) -> Path:
    """3D tool-point path (mm) against the reference path."""
    plt = _pyplot()
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    actual = 1e3 * history.tool_position
    if history.tool_ref is not None:
        ref = 1e3 * history.tool_ref
        ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], "k--", lw=1.2, label="reference")
    ax.plot(actual[:, 0], actual[:, 1], actual[:, 2], lw=1.0, label="actual")
    ax.scatter(*actual[0], color="g", s=20, label="start")
    points = actual if history.tool_ref is None else np.vstack([actual, 1e3 * history.tool_ref])
    ax.set_box_aspect(np.maximum(np.ptp(points, axis=0), 1e-3 * max(np.ptp(points), 1.0)))  # equal scale on x, y, z
    ax.set_xlabel("x [mm]", labelpad=8)
    ax.set_ylabel("y [mm]", labelpad=8)
    ax.set_zlabel("z [mm]", labelpad=12)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(_title(history))
    fig.tight_layout()
    return _save(fig, path)


def plot_step_response(response: Any, path: str | Path) -> Path:
    """The motor PID step with the load step (report Fig. 16).

    Panels: reference and motor angle; the deviation θ − r around the load step [deg];
    motor voltage and load torque.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), gridspec_kw={"height_ratios": [2, 1.4, 1]})
    t_load = response.load_step_time
    axes[0].plot(response.time, response.reference, "k--", lw=1.2, label="reference")
    axes[0].plot(response.time, response.angle, lw=1.2, label="motor angle θ")
    axes[0].axvline(t_load, color="r", lw=0.8, ls=":", label="load step")
    axes[0].set_ylabel("angle [rad]")
    axes[0].grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[0].set_title("DC-motor PID: reference step, then load-torque step")
    window = (response.time >= t_load - 0.2) & (response.time <= t_load + 1.5)
    deviation = np.degrees(response.angle - response.reference)
    axes[1].plot(response.time[window], deviation[window], lw=1.2)
    axes[1].axvline(t_load, color="r", lw=0.8, ls=":")
    axes[1].set_ylabel("θ − r [deg]")
    axes[1].set_xlabel("t [s] (around the load step)")
    axes[1].grid(alpha=0.3)
    axes[2].plot(response.time, response.voltage, lw=1.0, label="voltage V [V]")
    twin = axes[2].twinx()
    twin.plot(response.time, response.load, "r", lw=1.0, label="load [N·m]")
    twin.set_ylabel("load [N·m]")
    axes[2].set_ylabel("voltage [V]")
    lines = axes[2].get_lines() + twin.get_lines()
    axes[2].legend(lines, [line.get_label() for line in lines], loc="center right", fontsize=8)
    axes[2].set_xlabel("t [s]")
    axes[2].grid(alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)


def save_all(history: Any, out_dir: str | Path, *, limits: Any = None) -> list[Path]:
    """Write every History figure into ``out_dir`` (created if needed); returns the paths.

    Files: ``joints.png``, ``errors.png``, ``efforts.png``, ``tool_path.png``. ``limits``
    (``(q_lower, q_upper)``, SI) is drawn on the joint plot (see :func:`plot_joint_tracking`).
    """
    out = output_dir(out_dir, "the figure directory")
    return [
        plot_joint_tracking(history, out / "joints.png", limits=limits),
        plot_tracking_errors(history, out / "errors.png"),
        plot_efforts(history, out / "efforts.png"),
        plot_tool_path(history, out / "tool_path.png"),
    ]
