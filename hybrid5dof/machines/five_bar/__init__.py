"""A planar five-bar linkage: the toolkit's second closed-loop machine (issue 11).

``hybrid5dof.load_closed_loop("five_bar")`` builds it; :class:`FiveBarParams` holds its numbers.
"""

from __future__ import annotations

from .closure import SINGULAR_SINE, FiveBarClosureMap
from .description import URDF_PATH, build_tree, render_urdf, viewer_robot
from .machine import FiveBarHooks, load_five_bar
from .params import JOINT_NAMES, REFERENCE, FiveBarParams

__all__ = [
    "JOINT_NAMES",
    "REFERENCE",
    "SINGULAR_SINE",
    "URDF_PATH",
    "FiveBarClosureMap",
    "FiveBarHooks",
    "FiveBarParams",
    "build_tree",
    "load_five_bar",
    "render_urdf",
    "viewer_robot",
]
