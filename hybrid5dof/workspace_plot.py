"""Workspace figure like the report's Fig. 7: a 3-D scatter of the tool-point cloud, saved as PNG.

Uses Matplotlib's object API with the Agg canvas (no pyplot, no display, no global backend change).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ._checks import as_batch
from ._io import output_file, writing
from .errors import InvalidInput
from .workspace import WorkspaceCloud

__all__ = ["plot_workspace", "prepared_points"]


def prepared_points(points: Any, path: str | Path, max_points: int, seed: int) -> tuple[Any, int | None, Path]:
    """The points to draw [m] (a random subset of at most ``max_points``), the joint-sample count of a
    :class:`~hybrid5dof.workspace.WorkspaceCloud` (``None`` for bare points) and the checked PNG path.

    Raises:
        InvalidInput: bad or empty points, a suffix other than ``.png``, ``max_points < 1``.
        OutputError: the PNG cannot be written there (checked before any drawing).
    """
    n_samples = points.n_samples if isinstance(points, WorkspaceCloud) else None
    pts, _ = as_batch(points.points if isinstance(points, WorkspaceCloud) else points, 3, "points")
    if pts.shape[0] == 0:
        raise InvalidInput("points is empty: nothing to plot")
    out = Path(path)
    if out.suffix.lower() != ".png":
        raise InvalidInput(f"path must end in .png, got {str(path)!r}")
    output_file(out, "the workspace plot")  # before drawing: a missing directory is not created
    if isinstance(max_points, bool) or not isinstance(max_points, int) or max_points < 1:
        raise InvalidInput(f"max_points must be a positive integer, got {max_points!r}")
    if pts.shape[0] > max_points:
        pts = pts[np.random.default_rng(seed).choice(pts.shape[0], max_points, replace=False)]
    return pts, n_samples, out


def plot_workspace(
    points: Any,
    path: str | Path,
    *,
    max_points: int = 60_000,
    seed: int = 0,
    title: str | None = None,
    dpi: int = 120,
) -> Path:
    """Save a 3-D scatter of the workspace (coloured by height) and its top view as a PNG.

    Args:
        points: a :class:`~hybrid5dof.workspace.WorkspaceCloud` or tool points [m], shape (M, 3).
        path: output file; the ``.png`` suffix is required.
        max_points: a random subset of at most this many points is drawn (speed, legibility).
        seed: seed of that subset.
        title: figure title (a default one states the number of samples).
        dpi: resolution.

    Returns:
        The path written.

    Raises:
        InvalidInput: bad points, empty cloud, a suffix other than ``.png``, ``max_points < 1``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    pts, n_samples, out = prepared_points(points, path, max_points, seed)

    fig = Figure(figsize=(11, 5.5), layout="constrained")
    FigureCanvasAgg(fig)
    layout = fig.add_gridspec(1, 2, width_ratios=(1.8, 1.0))
    ax3d = fig.add_subplot(layout[0], projection="3d")
    scatter = ax3d.scatter(pts[:, 0], pts[:, 1], pts[:, 2], c=pts[:, 2], s=0.5, cmap="viridis", linewidths=0)
    ax3d.xaxis.set_major_locator(MaxNLocator(3))
    ax3d.set_xlabel("x [m]")
    ax3d.set_ylabel("y [m]")
    ax3d.set_zlabel("z [m]")
    ax3d.set_box_aspect(tuple(np.ptp(pts, axis=0) + 1e-9))
    fig.colorbar(scatter, ax=ax3d, shrink=0.6, pad=0.12, label="z [m]")
    top = fig.add_subplot(layout[1])
    top.scatter(pts[:, 0], pts[:, 1], c=pts[:, 2], s=0.5, cmap="viridis", linewidths=0)
    top.set_aspect("equal")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title("top view")
    count = f"{n_samples:,} joint samples" if n_samples is not None else f"{pts.shape[0]:,} points"
    fig.suptitle(title or f"Tool-point workspace ({count})")
    with writing(out, "the workspace plot"):
        fig.savefig(out, dpi=dpi)
    return out
