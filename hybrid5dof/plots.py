"""PNG figures of a simulation :class:`~hybrid5dof.history.History` and of the motor PID step.

Matplotlib with the non-interactive Agg backend (works headless). Every function takes the
data and an output path and returns the path. Plots show mm / deg for readability (the data
stay SI).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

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


def _save(fig: Any, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    _pyplot().close(fig)
    return path


def _title(history: Any) -> str:
    meta = history.metadata
    return f"{meta.get('trajectory', '')} — {meta.get('controller', '')}"


def plot_joint_tracking(history: Any, path: str | Path) -> Path:
    """Each joint's reference and actual position against time (report Fig. 19)."""
    plt = _pyplot()
    n = history.q.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.9 * n + 0.6), sharex=True, squeeze=False)
    for j, ((scale, unit), ax) in enumerate(zip(_display(history.units), axes[:, 0], strict=True)):
        ax.plot(history.t, scale * history.q_ref[:, j], "k--", lw=1.2, label="reference")
        ax.plot(history.t, scale * history.q[:, j], lw=1.0, label="actual")
        ax.set_ylabel(f"{history.joint_names[j]} [{unit}]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize=8)
    axes[0, 0].set_title(_title(history))
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    return _save(fig, path)


def plot_tracking_errors(history: Any, path: str | Path) -> Path:
    """Joint errors ``q_ref − q`` (mm / deg) and, when known, the tool position error norm."""
    plt = _pyplot()
    tool = history.tool_error
    rows = 2 if tool is not None else 1
    fig, axes = plt.subplots(rows, 1, figsize=(8, 3.2 * rows), sharex=True, squeeze=False)
    error = history.error
    for j, (scale, unit) in enumerate(_display(history.units)):
        axes[0, 0].plot(history.t, scale * error[:, j], lw=1.0, label=f"{history.joint_names[j]} [{unit}]")
    axes[0, 0].set_ylabel("joint error")
    axes[0, 0].legend(loc="best", fontsize=8, ncol=2)
    axes[0, 0].grid(alpha=0.3)
    axes[0, 0].set_title(_title(history))
    if tool is not None:
        axes[1, 0].semilogy(history.t, np.maximum(1e3 * np.linalg.norm(tool, axis=1), 1e-12), lw=1.0)
        axes[1, 0].set_ylabel("|tool error| [mm]")
        axes[1, 0].grid(alpha=0.3, which="both")
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    return _save(fig, path)


def plot_efforts(history: Any, path: str | Path) -> Path:
    """Joint efforts and, for the hybrid robot, the screw forces F1, F2."""
    plt = _pyplot()
    rows = 2 if history.F is not None else 1
    fig, axes = plt.subplots(rows, 1, figsize=(8, 3.2 * rows), sharex=True, squeeze=False)
    for j, unit in enumerate(history.units):
        axes[0, 0].plot(history.t, history.tau[:, j], lw=1.0,
                        label=f"{history.joint_names[j]} [{'N' if unit == 'm' else 'N·m'}]")
    axes[0, 0].set_ylabel("joint effort")
    axes[0, 0].legend(loc="best", fontsize=8, ncol=2)
    axes[0, 0].grid(alpha=0.3)
    axes[0, 0].set_title(_title(history))
    if history.F is not None:
        axes[1, 0].plot(history.t, history.F[:, 0], lw=1.0, label="F1 (screw S1)")
        axes[1, 0].plot(history.t, history.F[:, 1], lw=1.0, label="F2 (screw S2)")
        axes[1, 0].set_ylabel("screw force [N]")
        axes[1, 0].legend(loc="best", fontsize=8)
        axes[1, 0].grid(alpha=0.3)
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
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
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
    axes[1].grid(alpha=0.3)
    axes[2].plot(response.time, response.voltage, lw=1.0, label="voltage V [V]")
    twin = axes[2].twinx()
    twin.plot(response.time, response.load, "r", lw=1.0, label="load [N·m]")
    twin.set_ylabel("load [N·m]")
    axes[2].set_ylabel("voltage [V]")
    axes[2].set_xlabel("t [s]")
    axes[2].grid(alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)


def save_all(history: Any, out_dir: str | Path) -> list[Path]:
    """Write every History figure into ``out_dir`` (created if needed); returns the paths.

    Files: ``joints.png``, ``errors.png``, ``efforts.png``, ``tool_path.png``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [
        plot_joint_tracking(history, out / "joints.png"),
        plot_tracking_errors(history, out / "errors.png"),
        plot_efforts(history, out / "efforts.png"),
        plot_tool_path(history, out / "tool_path.png"),
    ]
