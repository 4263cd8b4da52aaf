"""Drawing a tool path's tool axis in the meshcat scene, and the animation page of a tool-path run.

The tool axis is drawn as short segments from the tip back towards the spindle (along −a, the
robot's tool z axis pointing into the workpiece) at evenly spaced samples of the path.
"""

from __future__ import annotations

import inspect
import os
import warnings
from pathlib import Path
from typing import Any

import meshcat.geometry as mg
import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInput
from .animation import export_html
from .scene import RobotScene

__all__ = ["TOOL_AXIS_COLOUR", "axis_segments", "draw_tool_axes", "export_toolpath_html"]

Array = NDArray[np.float64]

#: Colour of the drawn tool axes (0xRRGGBB).
TOOL_AXIS_COLOUR = 0xE08A00


def axis_segments(points: Any, axes: Any, length: float = 0.05, count: int = 60) -> Array:
    """Segment end points (2M, 3) [m]: tip, tip − length·axis for ``count`` evenly spaced samples.

    Args:
        points: tips (N, 3) [m]. axes: unit tool axes (N, 3). length: drawn length [m].
        count: how many segments at most (M = min(N, count)).

    Raises:
        InvalidInput: shapes that differ or are not (N, 3), non-finite values, length ≤ 0, count < 1.
    """
    p, a = np.asarray(points, dtype=float), np.asarray(axes, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape != a.shape or len(p) == 0:
        raise InvalidInput(f"points and axes must both have shape (N, 3), got {p.shape} and {a.shape}")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(a))):
        raise InvalidInput("points and axes must be finite")
    if not length > 0.0 or count < 1:
        raise InvalidInput(f"length must be > 0 m and count ≥ 1, got {length!r}, {count!r}")
    pick = np.unique(np.linspace(0, len(p) - 1, min(count, len(p))).round().astype(int))
    segments = np.empty((2 * pick.size, 3))
    segments[0::2] = p[pick]
    segments[1::2] = p[pick] - length * a[pick]
    return segments


def draw_tool_axes(scene: RobotScene, points: Any, axes: Any, *, length: float = 0.05, count: int = 60,
                   colour: int = TOOL_AXIS_COLOUR) -> None:
    """Draw the tool axis at up to ``count`` samples under ``paths/tool_axis`` of ``scene``."""
    segments = axis_segments(points, axes, length, count)
    geometry = mg.PointsGeometry(segments.T)
    scene.viewer["paths/tool_axis"].set_object(
        mg.LineSegments(geometry, mg.LineBasicMaterial(color=colour, linewidth=2)))


def export_toolpath_html(history: Any, path: str | os.PathLike[str], trajectory: Any, *, robot: Any = None,
                         length: float = 0.05, count: int = 60) -> Path:
    """The animation page of a run (:func:`hybrid5dof.viz.export_html`) with the reference tool axis drawn.

    Args:
        history: the run. path: the ``.html`` file (its directory must exist).
        trajectory: the tool-path trajectory it followed (``task(t).p`` and ``tool_axis(t)``).
        robot: as for ``export_html``. length, count: as for :func:`axis_segments`.
    """
    t = np.asarray(history.t, dtype=float)
    points, axes = trajectory.task(t).p, trajectory.tool_axis(t)
    axis_segments(points, axes, length, count)  # bad input fails before any rendering

    def decorate(scene: RobotScene) -> None:
        draw_tool_axes(scene, points, axes, length=length, count=count)

    if "decorate" not in inspect.signature(export_html).parameters:  # an export_html without the hook
        warnings.warn("hybrid5dof.viz.export_html has no decorate= hook here: the page is written without the "
                      "tool axes", RuntimeWarning, stacklevel=2)
        return export_html(history, path, robot=robot)
    return export_html(history, path, robot=robot, decorate=decorate)
