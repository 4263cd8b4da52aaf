"""What the report's drawers share: an off-screen figure and the millimetre labelling of a 3-D axes."""

from __future__ import annotations

from typing import Any

__all__ = ["figure", "label_mm_axes_3d"]


def figure(size: tuple[float, float], layout: Any = "constrained") -> Any:
    """A matplotlib Figure of ``size`` (inches) on the Agg canvas: no pyplot, no GUI backend, no global state."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def label_mm_axes_3d(ax: Any, frame: str = "") -> None:
    """Label a 3-D axes ``x{frame} [mm]`` … with four ticks per axis (more crowd the tilted labels)."""
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.set_xlabel(f"x{frame} [mm]", labelpad=6)
    ax.set_ylabel(f"y{frame} [mm]", labelpad=8)
    ax.set_zlabel(f"z{frame} [mm]", labelpad=8)
