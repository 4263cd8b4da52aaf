"""Report Fig. 2: the kinematic schematic with the modified-DH frames 0–6, from the DH table at any q.

The frames are the chain products of :func:`~hybrid5dof.machines.hybrid5dof.dh_table.hybrid_dh_table`
(:func:`hybrid5dof.dh.chain_transforms`), so the picture is the model, not a drawing of it. Frames
that share an origin (1 and 2; 4, 5 and 6) are drawn with shrinking triads so each stays visible.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ....dh.table import chain_transforms
from .._resolve import resolve_params
from ..dh_table import hybrid_dh_table
from ..params import Params
from ._axes import label_mm_axes_3d

__all__ = ["SCHEMATIC_Q", "dh_frames", "draw_dh_schematic", "draw_stick_robot"]

Array = NDArray[np.float64]

#: A configuration that shows every joint displaced (m, rad, m, rad, rad).
SCHEMATIC_Q = (0.6, 0.35, 0.35, 0.6, 0.9)

_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")


def dh_frames(q: Any, params: Params | None = None) -> Array:
    """Poses of the DH frames 0..6 in frame 0, shape (7, 4, 4) [m] (frame 0 is the identity)."""
    p = resolve_params(params)
    poses = chain_transforms(hybrid_dh_table(p), np.asarray(q, dtype=float), "modified")
    return np.concatenate([np.eye(4)[None], poses])


def _triad_lengths(origins: Array, base: float) -> list[float]:
    """Triad length per frame: shorter for each later frame on an origin already used."""
    lengths: list[float] = []
    seen: list[Array] = []
    for origin in origins:
        same = sum(bool(np.linalg.norm(origin - other) < 1e-6) for other in seen)
        lengths.append(base * (1.0 - 0.28 * same))
        seen.append(origin)
    return lengths


def draw_stick_robot(ax: Any, q: Any, params: Params | None = None, *, colour: str = "0.25", lw: float = 3.0,
                     alpha: float = 1.0) -> Array:
    """Draw the links as a stick figure on a 3-D axes [mm] (carriage, ram, arm); returns the origins (7, 3) [m]."""
    frames = dh_frames(q, params)
    origins = frames[:, :3, 3]
    pts = 1e3 * origins[[0, 1, 3, 4]]  # base → turntable (φ1) → ram foot (L0 + φ3) → arm end = tool point (L1)
    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], color=colour, lw=lw, alpha=alpha, solid_capstyle="round")
    ax.scatter(pts[1:, 0], pts[1:, 1], pts[1:, 2], color=colour, s=18, alpha=alpha, depthshade=False)
    return origins


def draw_dh_schematic(fig: Any, q: Any = SCHEMATIC_Q, params: Params | None = None) -> Array:
    """Draw Fig. 2 on ``fig``: links, the triads x (red), y (green), z (blue) of frames 0–6, the DH table.

    Args:
        fig: a Matplotlib Figure (empty).
        q: configuration (5,) [m, rad, m, rad, rad].
        params: parameter set (reference when ``None``).

    Returns:
        The frame poses drawn, shape (7, 4, 4) [m].
    """
    p = resolve_params(params)
    frames = dh_frames(q, p)
    ax = fig.add_axes((0.0, 0.02, 0.64, 0.93), projection="3d")
    origins = draw_stick_robot(ax, q, p)
    # the rails (φ1 stroke) for context
    rail = 1e3 * np.array([[0.0, -p.q_lower[0], 0.0], [0.0, -p.q_upper[0], 0.0]])
    ax.plot(rail[:, 0], rail[:, 1], rail[:, 2], color="0.6", lw=1.0, ls="--")
    lengths = _triad_lengths(origins, 220.0)
    # frames on one origin get their labels spread apart (mm, base axes)
    label_offsets = {0: (0, 0, 40), 1: (0, 0, 60), 2: (0, 0, -70), 3: (0, 0, -60), 4: (0, -260, 170),
                     5: (0, -260, 20), 6: (0, -260, -130)}
    for i, T in enumerate(frames):
        o = 1e3 * T[:3, 3]
        for k in range(3):
            tip = o + lengths[i] * T[:3, k]
            ax.plot([o[0], tip[0]], [o[1], tip[1]], [o[2], tip[2]], color=_AXIS_COLOURS[k], lw=1.6)
        z_tip = o + lengths[i] * T[:3, 2]
        dx, dy, dz = label_offsets[i]
        ax.text(z_tip[0] + dx, z_tip[1] + dy, z_tip[2] + dz, f"{{{i}}}", fontsize=10, weight="bold",
                color="0.1")
    pts = 1e3 * origins
    ax.set_box_aspect(tuple(np.maximum(np.ptp(np.vstack([pts, rail]), axis=0), 500.0)))
    label_mm_axes_3d(ax, "0")
    ax.view_init(elev=18, azim=-35)
    ax.set_title("DH frames {0}–{6}: x red, y green, z blue", fontsize=10)
    _dh_text(fig, q, p)
    return frames


def _dh_text(fig: Any, q: Any, p: Params) -> None:
    qv = np.asarray(q, dtype=float)
    rows = ["modified DH (SPEC §2)", f"i  {'α(i−1)':<6} {'a(i−1)':<8}  {'d(i)':<19} θ(i)"]
    cells = [
        ("1", "90°", "0", f"φ1 = {qv[0] * 1e3:.0f} mm", "0"),
        ("2", "90°", "0", "0", f"φ2 = {np.degrees(qv[1]):.0f}°"),
        ("3", "0", "0", f"L0+φ3 = {(p.L0 + qv[2]) * 1e3:.0f} mm", "90°"),
        ("4", "0", f"L1={p.L1 * 1e3:.0f}", "0", f"φ4 = {np.degrees(qv[3]):.0f}°"),
        ("5", "45°", "0", "0", f"φ5 = {np.degrees(qv[4]):.0f}°"),
        ("6", "−45°", "0", "0", "0 (tool)"),
    ]
    rows += [f"{i}  {al:<6} {a:<8}  {d:<19} {th}" for i, al, a, d, th in cells]
    rows += ["", f"L0 = {p.L0 * 1e3:.0f} mm (RVC: 465+50+2·285)", f"L1 = {p.L1 * 1e3:.0f} mm",
             "φ1 moves frame 1 along −y0,", "the ram (φ3) along −z0.", "Tool point: frames 4, 5, 6",
             "share the origin (θ4, θ5 axes meet)."]
    fig.text(0.64, 0.92, "\n".join(rows), family="monospace", fontsize=8.5, va="top")
