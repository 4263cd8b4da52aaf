"""Where the shipped robot descriptions are: ``robot/`` in a checkout, ``hybrid5dof/_robot`` in a wheel."""

from __future__ import annotations

from pathlib import Path

from .errors import ModelError

__all__ = ["robot_description_dir"]


def robot_description_dir(marker: str) -> Path:
    """The folder holding the shipped description file ``marker`` (e.g. ``"hybrid5dof.urdf.xacro"``).

    Raises:
        ModelError: neither ``hybrid5dof/_robot/`` (installed) nor ``../robot/`` (a checkout) holds it.
    """
    package = Path(__file__).resolve().parent
    candidates = (package / "_robot", package.parent / "robot")
    for candidate in candidates:
        if (candidate / marker).is_file():
            return candidate
    raise ModelError(f"robot description {marker!r} not found; looked in {[str(c) for c in candidates]}")
