"""5-axis tool paths, independent of any machine: programmed moves, their time law, CAM readers.

* :class:`ToolPath` (moves with tool-tip positions, tool-axis unit vectors and feeds, part frame),
  placed in the robot base frame by a :class:`PartFrame` and timed with :class:`MotionLimits`
  into a :class:`ToolMotionPath` (tip and axis with exact time derivatives at any t).
* Readers: :func:`read_apt` / :func:`parse_apt` (APT CL data, ISO 4343 style) and
  :func:`read_gcode` / :func:`parse_gcode` (ISO 6983, 3-axis); :func:`read_program` picks by suffix.
* :func:`snap_to_direction`: a pole tolerance (axes passing near a machine's singular direction are
  led through it).

A machine turns a tool motion into joints (for the hybrid robot:
``hybrid5dof.machines.hybrid5dof.toolpath_ik.ToolPathTrajectory``).
"""

from __future__ import annotations

from pathlib import Path

from .apt import UNIT_LENGTHS, parse_apt, read_apt
from .errors import ProgramError
from .gcode import parse_gcode, read_gcode
from .geometry import ArcMove, LinearMove, PathPoint
from .metrics import tool_axis_error
from .motion import Hold, Piece, ToolMotion, ToolMotionPath, identity_law
from .path import MotionLimits, PartFrame, ToolPath
from .scurve import SCurve
from .snap import Snapped, snap_to_direction

__all__ = [
    "APT_SUFFIXES",
    "UNIT_LENGTHS",
    "ArcMove",
    "Hold",
    "LinearMove",
    "MotionLimits",
    "PartFrame",
    "PathPoint",
    "Piece",
    "ProgramError",
    "SCurve",
    "Snapped",
    "ToolMotion",
    "ToolMotionPath",
    "ToolPath",
    "identity_law",
    "parse_apt",
    "parse_gcode",
    "read_apt",
    "read_gcode",
    "read_program",
    "snap_to_direction",
    "tool_axis_error",
]

#: File suffixes read as APT CL data; everything else is read as G-code.
APT_SUFFIXES = (".apt", ".cl", ".cls", ".aptsource")


def read_program(path: str | Path) -> ToolPath:
    """Read a CAM program: APT CL data for the suffixes :data:`APT_SUFFIXES`, G-code otherwise."""
    file = Path(path)
    return read_apt(file) if file.suffix.lower() in APT_SUFFIXES else read_gcode(file)
