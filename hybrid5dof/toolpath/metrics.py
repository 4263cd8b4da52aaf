"""How well a run followed a tool path: tip and tool-axis errors from a History (any robot)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInput

__all__ = ["tool_axis_error"]

Array = NDArray[np.float64]


def tool_axis_error(history: Any, trajectory: Any) -> Array:
    """Angle [rad] (N,) between the run's tool z axis and the reference axis at each sample time.

    Args:
        history: a run with ``t`` (N,) and ``tool_pose`` (N, 4, 4).
        trajectory: anything with ``tool_axis(t) -> (N, 3)`` unit axes (a tool-path trajectory).

    Raises:
        InvalidInput: the history has no tool poses.
    """
    poses = getattr(history, "tool_pose", None)
    if poses is None:
        raise InvalidInput("the history has no tool poses (history.tool_pose); cannot compare tool axes")
    actual = np.asarray(poses, dtype=float)[:, :3, 2]
    reference = np.asarray(trajectory.tool_axis(np.asarray(history.t, dtype=float)), dtype=float)
    chord = np.linalg.norm(actual - reference, axis=1)
    return 2.0 * np.arcsin(np.clip(0.5 * chord, 0.0, 1.0))
