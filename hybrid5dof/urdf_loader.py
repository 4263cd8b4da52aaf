"""Load any fixed-base robot from a URDF file or string into a :class:`~hybrid5dof.robot.Robot`."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import pinocchio as pin

from .errors import ModelError
from .robot import Robot

__all__ = ["from_urdf"]


def _read(urdf: str | Path) -> tuple[str, Path | None]:
    text = str(urdf)
    if text.lstrip().startswith("<"):
        return text, None
    path = Path(text)
    if not path.is_file():
        raise ModelError(f"URDF file not found: {path}")
    return path.read_text(), path


def from_urdf(
    urdf: str | Path,
    tool_frame: str | None = None,
    *,
    package_dirs: Sequence[str | Path] = (),
    name: str | None = None,
    with_geometry: bool = True,
) -> Robot:
    """Build a :class:`Robot` from a URDF (path or XML text).

    Args:
        urdf: a path to a ``.urdf`` file, or the URDF XML itself.
        tool_frame: the frame :meth:`Robot.fk` refers to; the last frame of the model when ``None``.
        package_dirs: folders that ``package://`` mesh URIs are resolved against.
        name: a display name (the URDF's robot name by default).
        with_geometry: also build the visual and collision geometry (needs the meshes).

    Raises:
        ModelError: the file is missing, not XML, not a URDF, or Pinocchio cannot parse it,
            or ``tool_frame`` is not one of its frames.
    """
    text, path = _read(urdf)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ModelError(f"malformed URDF ({path or 'string'}): not well-formed XML: {exc}") from exc
    if root.tag != "robot":
        raise ModelError(f"malformed URDF ({path or 'string'}): root element is <{root.tag}>, expected <robot>")
    try:
        model = pin.buildModelFromXML(text)
    except (RuntimeError, ValueError, IndexError) as exc:
        raise ModelError(f"Pinocchio could not parse the URDF ({path or 'string'}): {exc}") from exc
    visual = collision = None
    if with_geometry:
        dirs = [str(d) for d in package_dirs]
        try:
            visual = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.VISUAL, package_dirs=dirs)
            collision = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.COLLISION, package_dirs=dirs)
        except (RuntimeError, ValueError, OSError) as exc:
            raise ModelError(
                f"could not load the URDF geometry ({path or 'string'}) with package_dirs={dirs}: {exc}"
            ) from exc
    frame = tool_frame if tool_frame is not None else model.frames[len(model.frames) - 1].name
    return Robot(model, frame, visual_model=visual, collision_model=collision, name=name or root.get("name"))
