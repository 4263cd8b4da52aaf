"""3D visualisation with meshcat: the whole machine (or any Robot), animations, HTML export.

* :class:`RobotScene` — a robot in a meshcat scene (drawn through its machine's display when it
  has one: the hybrid robot as the whole machine, its parallel pair closed).
* :func:`export_html` / :func:`export_scene_html` — standalone, offline HTML pages of a
  History (with play controls, tool paths and an effort panel) or of a still configuration.
* ``hybrid5dof.viz.live``: ``LiveViewer``, ``start_server``, ``connect`` — a live meshcat server (``hybrid5dof view``).
* :func:`screenshot` — PNG of an exported page in headless Chromium.
"""

from __future__ import annotations

from .animation import animate, export_html, export_scene_html, frame_indices
from .browser import find_chromium, screenshot
from .recorder import SceneRecorder, offline_visualizer
from .scene import RobotScene

__all__ = [
    "RobotScene",
    "SceneRecorder",
    "animate",
    "export_html",
    "export_scene_html",
    "find_chromium",
    "frame_indices",
    "offline_visualizer",
    "screenshot",
]
