"""Report Figs. 3 and 4: an annotated top view of the parallel module from its actual geometry at any q.

Geometry of SPEC §1/§4 in the base x0–y0 plane: screw S1 at x0 = −L3/2, S2 at +L3/2, along y0;
the nuts A (on S1) and C (on S2) at X1, X2 measured along −y0 (``X = φ1 ∓ (L3/2) tan φ2``, the
same map as :func:`~hybrid5dof.machines.hybrid5dof.parallel.to_actuators`); the swing rod
through the turntable centre (0, −φ1) along ``(cos φ2, −sin φ2)``, sliding in the blocks B, D
that turn on the nuts; the arm L1 from the turntable axis to the tool point, perpendicular to the rod.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._resolve import resolve_params
from ..parallel import to_actuators
from ..params import Params

__all__ = ["ParallelGeometry", "draw_parallel_top_view", "parallel_geometry"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ParallelGeometry:
    """Top-view points of the parallel module [m], base frame (x0, y0).

    Attributes:
        X1, X2: nut positions along −y0 [m] (SPEC §4).
        nut_A, nut_C: nut (and block) centres on S1, S2, shape (2,).
        centre: turntable axis, shape (2,).
        rod_direction: unit vector of the swing rod, shape (2,).
        tool: tool point's (x, y), shape (2,).
        phi1, phi2: the equivalent joints [m, rad].
    """

    X1: float
    X2: float
    nut_A: Array
    nut_C: Array
    centre: Array
    rod_direction: Array
    tool: Array
    phi1: float
    phi2: float


def parallel_geometry(q: Any, params: Params | None = None) -> ParallelGeometry:
    """The top-view geometry at ``q`` (5,) or ``(φ1, φ2)`` [m, rad] (screw strokes not checked)."""
    p = resolve_params(params)
    qv = np.asarray(q, dtype=float).reshape(-1)
    phi1, phi2 = float(qv[0]), float(qv[1])
    X1, X2 = to_actuators(phi1, phi2, p, check=False)
    half = 0.5 * p.L3
    return ParallelGeometry(
        X1=float(X1), X2=float(X2), nut_A=np.array([-half, -float(X1)]), nut_C=np.array([half, -float(X2)]),
        centre=np.array([0.0, -phi1]), rod_direction=np.array([np.cos(phi2), -np.sin(phi2)]),
        tool=np.array([-p.L1 * np.sin(phi2), -phi1 - p.L1 * np.cos(phi2)]), phi1=phi1, phi2=phi2,
    )


def _box(ax: Any, centre: Array, size: tuple[float, float], angle_deg: float, **style: Any) -> Any:
    from matplotlib.patches import Rectangle
    from matplotlib.transforms import Affine2D

    w, h = size
    patch = Rectangle((centre[0] - w / 2, centre[1] - h / 2), w, h, **style)
    patch.set_transform(Affine2D().rotate_deg_around(centre[0], centre[1], angle_deg) + ax.transData)
    ax.add_patch(patch)
    return patch


def _dimension(ax: Any, start: Array, end: Array, text: str, offset: Array, colour: str = "k",
               rotation: float = 0.0) -> None:
    ax.annotate("", xy=end, xytext=start, arrowprops={"arrowstyle": "<->", "color": colour, "lw": 1.0})
    mid = 0.5 * (start + end) + offset
    ax.text(mid[0], mid[1], text, color=colour, fontsize=9, ha="center", va="center", rotation=rotation,
            bbox={"fc": "white", "ec": "none", "alpha": 0.85, "pad": 1})


def draw_parallel_top_view(ax: Any, q: Any, params: Params | None = None, *, annotate: bool = True) -> ParallelGeometry:
    """Draw the parallel module seen from above on ``ax`` [mm], annotated with X1, X2, φ1, φ2 and L3.

    Args:
        ax: a 2-D Matplotlib axes.
        q: configuration (5,) or ``(φ1, φ2)`` [m, rad].
        params: parameter set (reference when ``None``).
        annotate: draw the dimension arrows and labels.

    Returns:
        The :class:`ParallelGeometry` drawn (SI).
    """
    from matplotlib.patches import Circle

    p = resolve_params(params)
    g = parallel_geometry(q, p)
    mm = 1e3
    half = 0.5 * p.L3 * mm
    y_top, y_bottom = -p.screw_stroke[0] * mm, -p.screw_stroke[1] * mm  # the whole stroke; the view clips it
    for x in (-half, half):
        ax.plot([x, x], [y_top, y_bottom], color="0.45", lw=5, solid_capstyle="butt", zorder=1)
    angle = -np.degrees(g.phi2)
    block = (p.block_size[0] * mm, p.block_size[1] * mm)
    nut_size = (p.block_size[0] * mm * 1.2, p.block_size[1] * mm * 0.9)
    for nut, nut_name, block_name in ((g.nut_A, "A", "B"), (g.nut_C, "C", "D")):
        _box(ax, mm * nut, nut_size, 0.0, fc="tab:orange", ec="k", lw=0.8, alpha=0.7, zorder=3, label=None)
        _box(ax, mm * nut, block, angle, fc="tab:blue", ec="k", lw=0.8, alpha=0.55, zorder=4)
        side = -1 if nut_name == "A" else 1
        ax.text(mm * nut[0] + side * 65, mm * nut[1] + 30, f"{nut_name} (nut)", fontsize=8,
                ha="right" if side < 0 else "left")
        ax.text(mm * nut[0] + side * 65, mm * nut[1] - 50, f"{block_name} (block)", fontsize=8,
                ha="right" if side < 0 else "left")
    reach = 1.35 * half / max(abs(np.cos(g.phi2)), 1e-3)
    ends = mm * g.centre + np.outer([-reach / mm, reach / mm], mm * g.rod_direction)
    ax.plot(ends[:, 0], ends[:, 1], color="tab:red", lw=3, zorder=5, label="swing rod")
    ax.add_patch(Circle(tuple(mm * g.centre), 0.11 * mm, fc="0.85", ec="k", lw=0.8, zorder=2, alpha=0.9))
    ax.plot(*(mm * np.vstack([g.centre, g.tool])).T, color="k", lw=1.2, ls="--", zorder=6)
    ax.plot(*(mm * g.tool), marker="*", ms=12, color="k", zorder=7)
    ax.text(mm * g.tool[0], mm * g.tool[1] - 45, "tool point (arm L1, below)", ha="center", va="top", fontsize=8)
    ax.plot(0, 0, "k+", ms=10)
    ax.annotate("", xy=(110, 0), xytext=(0, 0), arrowprops={"arrowstyle": "->", "lw": 1.2})
    ax.annotate("", xy=(0, 90), xytext=(0, 0), arrowprops={"arrowstyle": "->", "lw": 1.2})
    ax.text(115, 12, "x0", va="bottom", fontsize=9)
    ax.text(12, 90, "y0", ha="left", fontsize=9)
    if annotate:
        _annotations(ax, g, p, half, y_top)
    ax.set_aspect("equal")
    ax.set_xlabel("x0 [mm]")
    ax.set_ylabel("y0 [mm]")
    ax.grid(alpha=0.25)
    span = mm * max(p.L1, 0.6 * p.L3) + 250
    ax.set_xlim(-span, span)
    ys = [0.0, mm * g.tool[1], mm * g.nut_A[1], mm * g.nut_C[1]]
    y_low, y_high = min(ys) - 220, max(ys) + 260
    ax.set_ylim(y_low, y_high)
    for x, name in ((-half, "S1"), (half, "S2")):  # screw names inside the window, at its top
        ax.text(x + 12, y_high - 25, name, ha="left", va="top", fontsize=10, weight="bold")
    return g


def _annotations(ax: Any, g: ParallelGeometry, p: Params, half: float, y_top: float) -> None:
    from matplotlib.patches import Arc

    mm = 1e3
    ax.axhline(0.0, color="0.5", lw=0.7, ls=":")
    _dimension(ax, np.array([-half - 200, 0.0]), np.array([-half - 200, mm * g.nut_A[1]]),
               f"X1 = {g.X1 * mm:.0f} mm", np.array([0.0, 0.0]), "tab:orange", rotation=90)
    _dimension(ax, np.array([half + 200, 0.0]), np.array([half + 200, mm * g.nut_C[1]]),
               f"X2 = {g.X2 * mm:.0f} mm", np.array([0.0, 0.0]), "tab:orange", rotation=90)
    _dimension(ax, np.array([-60.0, 0.0]), np.array([-60.0, mm * g.centre[1]]), f"φ1 = {g.phi1 * mm:.0f} mm",
               np.array([0.0, 0.12 * mm * g.centre[1]]), "tab:green", rotation=90)
    _dimension(ax, np.array([-half, 170.0]), np.array([half, 170.0]), f"L3 = {p.L3 * mm:.0f} mm",
               np.array([0.0, 30.0]))
    c = mm * g.centre
    radius = 0.16 * mm
    theta = -np.degrees(g.phi2)
    ax.plot([c[0], c[0] + radius * 1.25], [c[1], c[1]], color="tab:purple", lw=0.8, ls="--")
    ax.add_patch(Arc(tuple(c), 2 * radius, 2 * radius, theta1=min(0.0, theta), theta2=max(0.0, theta),
                     color="tab:purple", lw=1.4))
    # above the reference line when the rod turns below it (φ2 > 0), below it otherwise
    ax.text(c[0] + radius * 1.3, c[1] + (35 if g.phi2 >= 0 else -35), f"φ2 = {np.degrees(g.phi2):.1f}°",
            color="tab:purple", fontsize=9, va="bottom" if g.phi2 >= 0 else "top",
            bbox={"fc": "white", "ec": "none", "alpha": 0.8, "pad": 1})
