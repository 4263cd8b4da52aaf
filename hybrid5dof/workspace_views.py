"""Workspace projections (report Fig. 7 and the views it lacks): x–y, x–z, y–z and all four at once.

Any robot's tool-point cloud (a :class:`~hybrid5dof.workspace.WorkspaceCloud` or an (M, 3)
array [m]). Drawn in mm, Matplotlib object API on the Agg canvas (no pyplot state).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._io import writing
from .errors import InvalidInput
from .workspace_plot import prepared_points

__all__ = ["PLANES", "plot_workspace_projection", "plot_workspace_views"]

#: Projection planes: name → (horizontal axis, vertical axis, colour axis), axes 0, 1, 2 = x, y, z.
PLANES = {"xy": (0, 1, 2), "xz": (0, 2, 1), "yz": (1, 2, 0)}
_AXIS = "xyz"
_TITLES = {"xy": "top view (x–y)", "xz": "front view (x–z)", "yz": "side view (y–z)"}


def _prepared(points: Any, path: str | Path, max_points: int, seed: int) -> tuple[NDArray[np.float64], int, Path]:
    """:func:`~hybrid5dof.workspace_plot.prepared_points` in mm, with the number of samples it stands for."""
    pts, n_samples, out = prepared_points(points, path, max_points, seed)
    return 1e3 * pts, int(n_samples if n_samples is not None else pts.shape[0]), out


def _draw_plane(ax: Any, pts: NDArray[np.float64], plane: str) -> Any:
    h, v, c = PLANES[plane]
    # far points first, so the nearer layers of the projection stay visible on top
    order = np.argsort(pts[:, c] if plane != "xz" else -pts[:, c])
    artist = ax.scatter(pts[order, h], pts[order, v], c=pts[order, c], s=0.6, cmap="viridis", linewidths=0,
                        rasterized=True)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{_AXIS[h]} [mm]")
    ax.set_ylabel(f"{_AXIS[v]} [mm]")
    ax.set_title(_TITLES[plane], fontsize=10)
    ax.grid(alpha=0.3)
    return artist


def _save(fig: Any, out: Path, dpi: int) -> Path:
    with writing(out, "the workspace plot"):
        fig.savefig(out, dpi=dpi)
    return out


def plot_workspace_projection(points: Any, path: str | Path, plane: str = "xz", *, max_points: int = 60_000,
                              seed: int = 0, title: str | None = None, dpi: int = 110) -> Path:
    """One orthogonal projection of the workspace, coloured by the third coordinate, as a PNG.

    Args:
        points: a :class:`~hybrid5dof.workspace.WorkspaceCloud` or tool points [m], shape (M, 3).
        path: output ``.png`` file.
        plane: ``"xy"``, ``"xz"`` or ``"yz"``.
        max_points: a random subset of at most this many points is drawn.
        seed: seed of that subset.
        title: figure title (default: the plane and the number of samples).
        dpi: resolution.

    Returns:
        The path written.

    Raises:
        InvalidInput: unknown plane, bad or empty points, a suffix other than ``.png``.
    """
    if plane not in PLANES:
        raise InvalidInput(f"plane must be one of {list(PLANES)}, got {plane!r}")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    pts, n, out = _prepared(points, path, max_points, seed)
    h, v, _ = PLANES[plane]
    ratio = float(np.ptp(pts[:, h]) + 1e-9) / float(np.ptp(pts[:, v]) + 1e-9)
    fig = Figure(figsize=(float(np.clip(5.0 * ratio + 2.5, 5.5, 13.0)), 5.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    artist = _draw_plane(ax, pts, plane)
    fig.colorbar(artist, ax=ax, shrink=0.8, label=f"{_AXIS[PLANES[plane][2]]} [mm]")
    fig.suptitle(title or f"Tool-point workspace, {_TITLES[plane]} ({n:,} joint samples)")
    return _save(fig, out, dpi)


def plot_workspace_views(points: Any, path: str | Path, *, max_points: int = 60_000, seed: int = 0,
                         title: str | None = None, dpi: int = 110) -> Path:
    """The workspace in four views, 3-D, x–y, x–z, y–z (report Fig. 7 and its missing projections), as a PNG.

    Arguments, return and errors as :func:`plot_workspace_projection` (no ``plane``).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    pts, n, out = _prepared(points, path, max_points, seed)
    fig = Figure(figsize=(12, 10), layout="constrained")
    FigureCanvasAgg(fig)
    # the tall top view beside the 3-D plot, the long side view below it: fits clouds long in y (gantries)
    axes = fig.subplot_mosaic([["3d", "3d", "xy"], ["3d", "3d", "xy"], ["yz", "yz", "xz"]],
                              per_subplot_kw={"3d": {"projection": "3d"}})
    ax3d: Any = axes["3d"]  # an Axes3D (subplot_mosaic is typed as returning plain Axes)
    artist = ax3d.scatter(pts[:, 0], pts[:, 1], pts[:, 2], c=pts[:, 2], s=0.4, cmap="viridis", linewidths=0,
                          rasterized=True)
    for axis in (ax3d.xaxis, ax3d.yaxis, ax3d.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax3d.set_xlabel("x [mm]", labelpad=8)
    ax3d.set_ylabel("y [mm]", labelpad=8)
    ax3d.set_zlabel("z [mm]", labelpad=14)
    ax3d.set_box_aspect(tuple(np.ptp(pts, axis=0) + 1e-9))
    ax3d.set_title("3-D (colour: z)", fontsize=10)
    fig.colorbar(artist, ax=ax3d, shrink=0.6, pad=0.02, label="z [mm]")
    for plane in ("xy", "xz", "yz"):
        # the bottom row's bars go below their panels: beside them their labels would touch the next panel
        fig.colorbar(_draw_plane(axes[plane], pts, plane), ax=axes[plane], shrink=0.9,
                     location="right" if plane == "xy" else "bottom", label=f"{_AXIS[PLANES[plane][2]]} [mm]")
    fig.suptitle(title or f"Tool-point workspace ({n:,} joint samples)")
    return _save(fig, out, dpi)
