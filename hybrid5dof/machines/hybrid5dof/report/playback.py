"""Report Figs. 10–13: kinematic playback of a tool path from the inverse kinematics alone (no dynamics).

The joint values are the closed-form IK of the path (``trajectory.joint``); the tool position
drawn is the forward kinematics of those joint values (so the plots also show the IK∘FK round trip).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._resolve import resolve_params
from ..kinematics import forward
from ..params import Params
from ._axes import figure, label_mm_axes_3d
from .schematic import draw_stick_robot

__all__ = ["Playback", "kinematic_playback", "plot_playback", "plot_reference_path", "plot_stick_playback"]

Array = NDArray[np.float64]
_NAMES = ("φ1", "φ2", "φ3", "φ4", "φ5")
_PRISMATIC = (True, False, True, False, False)


@dataclass(frozen=True)
class Playback:
    """A path played back through the IK (SI).

    Attributes:
        name: trajectory name.
        t: times [s], shape (N,).
        q: joint values [m, rad], shape (N, 5).
        tool: FK of ``q``, tool point [m], shape (N, 3).
        tool_ref: the path's tool point [m], shape (N, 3).
        round_trip_error: max ‖tool − tool_ref‖ [m].
    """

    name: str
    t: Array
    q: Array
    tool: Array
    tool_ref: Array
    round_trip_error: float


def kinematic_playback(trajectory: Any, dt: float = 0.01, params: Params | None = None) -> Playback:
    """Sample ``trajectory`` (a Cartesian path with ``task``/``joint``) every ``dt`` [s] through IK and FK."""
    p = resolve_params(params)
    t = np.linspace(0.0, float(trajectory.duration), round(float(trajectory.duration) / dt) + 1)
    q = np.asarray(trajectory.joint(t).q, dtype=float)
    tool = forward(q, p)[:, :3, 3]
    ref = np.asarray(trajectory.task(t).p, dtype=float)
    return Playback(str(trajectory.name), t, q, tool, ref, float(np.max(np.linalg.norm(tool - ref, axis=1))))


def _scaled(j: int, values: Array) -> tuple[Array, str]:
    return (1e3 * values, "mm") if _PRISMATIC[j] else (np.degrees(values), "deg")


def plot_playback(pb: Playback, path: str | Path, params: Params | None = None) -> Path:
    """Fig. 11: tool x, y, z and the five joints against time, from IK alone; writes a PNG."""
    p = resolve_params(params)
    fig = figure((11, 10))
    axes = fig.subplots(5, 2, sharex=True)
    for k, axis in enumerate("xyz"):
        ax = axes[k, 0]
        ax.plot(pb.t, 1e3 * pb.tool_ref[:, k], "k--", lw=1.0, label="path")
        ax.plot(pb.t, 1e3 * pb.tool[:, k], lw=1.2, label="FK(IK)")
        ax.set_ylabel(f"tool {axis} [mm]")
        ax.legend(fontsize=7, loc="upper right")
    psi = np.degrees(pb.q[:, 1] + pb.q[:, 3])
    axes[3, 0].plot(pb.t, psi, lw=1.2, label="ψ = φ2 + φ4")
    axes[3, 0].plot(pb.t, np.degrees(pb.q[:, 4]), lw=1.2, ls=":", label="φ5")
    axes[3, 0].set_ylabel("tool angles [deg]")
    axes[3, 0].set_ylim(-5, 5)
    axes[3, 0].legend(fontsize=7, loc="upper right")
    err = np.linalg.norm(pb.tool - pb.tool_ref, axis=1)
    axes[4, 0].plot(pb.t, err, lw=1.0, color="tab:red")
    axes[4, 0].set_ylabel("‖FK(IK) − path‖ [m]")
    axes[4, 0].set_xlabel("t [s]")
    for j in range(5):
        ax = axes[j, 1]
        values, unit = _scaled(j, pb.q[:, j])
        ax.plot(pb.t, values, lw=1.2, color=f"C{j + 2}")
        for bound in (p.q_lower[j], p.q_upper[j]):
            if np.isfinite(bound):
                ax.axhline(_scaled(j, np.array([bound]))[0][0], color="r", lw=0.8, ls="--")
        ax.set_ylabel(f"{_NAMES[j]} [{unit}]")
    axes[4, 1].set_xlabel("t [s]")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.suptitle(f"{pb.name}: tool position and joint values from the inverse kinematics alone (no dynamics); "
                 "red dashed: joint limits", fontsize=11)
    fig.savefig(path, dpi=100)
    return Path(path)


def plot_stick_playback(pb: Playback, path: str | Path, params: Params | None = None, poses: int = 7) -> Path:
    """Fig. 10: the robot as a stick figure at ``poses`` instants along the path, with the tool path; PNG."""
    p = resolve_params(params)
    fig = figure((9, 7))
    ax = fig.add_subplot(projection="3d")
    ref = 1e3 * pb.tool_ref
    ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], "r-", lw=1.2, label="tool path")
    picks = np.linspace(0, pb.t.size - 1, poses).astype(int)
    for n, index in enumerate(picks):
        draw_stick_robot(ax, pb.q[index], p, colour="0.2", lw=2.0, alpha=0.25 + 0.75 * n / max(poses - 1, 1))
    rail = 1e3 * np.array([[0.0, -p.q_lower[0], 0.0], [0.0, -p.q_upper[0], 0.0]])
    ax.plot(rail[:, 0], rail[:, 1], rail[:, 2], color="0.6", lw=1.0, ls="--", label="rail axis (φ1)")
    pts = np.vstack([ref, rail, [[0.0, 0.0, 0.0]]])
    ax.set_box_aspect(tuple(np.maximum(np.ptp(pts, axis=0), 400.0)), zoom=0.92)
    label_mm_axes_3d(ax)
    ax.view_init(elev=20, azim=-40)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"{pb.name}: the robot at {poses} instants (later = darker), joints from IK", fontsize=10)
    fig.savefig(path, dpi=100)
    return Path(path)


def plot_reference_path(trajectory: Any, path: str | Path, params: Params | None = None, dt: float = 0.01) -> Path:
    """Figs. 12, 13: the reference tool path in 3-D and the φ2 it needs against its ±limit; PNG.

    The joint values come from the IK without limits, so an infeasible path (the Lissajous) is
    drawn too, with the stretches outside the φ2 range in red.
    """
    p = resolve_params(params)
    pb = kinematic_playback(trajectory, dt, p)
    fig = figure((12, 5.5))
    layout = fig.add_gridspec(1, 2, width_ratios=(1.3, 1.0))
    ax = fig.add_subplot(layout[0], projection="3d")
    ref = 1e3 * pb.tool_ref
    phi2 = pb.q[:, 1]
    outside = (phi2 < p.q_lower[1]) | (phi2 > p.q_upper[1])
    ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], lw=1.2, label="tool path")
    if outside.any():
        ax.scatter(ref[outside, 0], ref[outside, 1], ref[outside, 2], color="r", s=3, label="φ2 beyond its limit")
    ax.scatter(*ref[0], color="g", s=25, label="start")
    ax.set_box_aspect(tuple(np.maximum(np.ptp(ref, axis=0), 100.0)), zoom=0.9)
    label_mm_axes_3d(ax)
    ax.legend(fontsize=8, loc="upper left")
    side = fig.add_subplot(layout[1])
    side.plot(pb.t, np.degrees(phi2), lw=1.2, label="φ2 needed (IK)")
    for bound in (p.q_lower[1], p.q_upper[1]):
        side.axhline(np.degrees(bound), color="r", lw=0.9, ls="--")
    side.fill_between(pb.t, np.degrees(phi2), np.clip(np.degrees(phi2), np.degrees(p.q_lower[1]),
                      np.degrees(p.q_upper[1])), color="r", alpha=0.3, label="beyond ±53°")
    peak = float(np.degrees(np.max(np.abs(phi2))))
    side.set_title(f"peak |φ2| = {peak:.1f}° (limit ±{np.degrees(p.q_upper[1]):.0f}°)", fontsize=10)
    side.set_xlabel("t [s]")
    side.set_ylabel("φ2 [deg]")
    side.grid(alpha=0.3)
    side.legend(fontsize=8, loc="lower right")
    fig.suptitle(f"Reference path '{pb.name}' ({trajectory.duration:g} s)", fontsize=11)
    fig.savefig(path, dpi=100)
    return Path(path)
