"""Load any fixed-base robot from a URDF file or string into a :class:`~hybrid5dof.robot.Robot`.

Checks what Pinocchio does not: the file is a readable text file (a directory, a binary file or
undecodable bytes are a :class:`~hybrid5dof.errors.ModelError`; the encoding named by the XML
declaration, e.g. ISO-8859-1, is honoured), every ``<inertial>`` is physically consistent
(:func:`hybrid5dof.inertia.check_inertia`: no negative mass, no indefinite inertia), and, with
``require_mass=True``, that every moving joint carries mass (:func:`massless_joints`).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import InvalidParameters, ModelError
from .inertia import check_inertia, massless_joints
from .robot import Robot

__all__ = ["from_urdf", "massless_joints"]

#: The encoding named by an XML declaration, e.g. ``<?xml version="1.0" encoding="ISO-8859-1"?>``.
_DECLARED_ENCODING = re.compile(rb"""^\s*<\?xml[^>]*?\sencoding\s*=\s*["']([A-Za-z0-9._:-]+)["']""")
_DECLARATION = re.compile(r"^\s*<\?xml[^>]*\?>")


def _decode(data: bytes, where: str) -> str:
    """The text of a URDF file: decoded with its declared encoding (UTF-8 when none), declaration dropped."""
    if b"\x00" in data[:4096]:
        raise ModelError(f"{where} is not a URDF: it is a binary file (NUL bytes), not XML text")
    declared = _DECLARED_ENCODING.match(data)
    encoding = declared.group(1).decode("ascii") if declared else "utf-8-sig"
    try:
        text = data.decode(encoding)
    except LookupError as exc:
        raise ModelError(f"{where}: its XML declaration names an unknown encoding {encoding!r}") from exc
    except UnicodeDecodeError as exc:
        hint = "" if declared else " (a file in another encoding must say so: <?xml version='1.0' encoding='…'?>)"
        raise ModelError(
            f"{where} is not valid {encoding.removesuffix('-sig').upper()} text: byte {exc.start} "
            f"({data[exc.start:exc.start + 1]!r}) cannot be decoded{hint}"
        ) from exc
    # the text is now a Python string: a declaration still naming the old encoding would mislead parsers
    return _DECLARATION.sub("", text, count=1) if declared else text


def _read(urdf: str | Path) -> tuple[str, Path | None]:
    text = str(urdf)
    if not isinstance(urdf, Path) and text.lstrip().startswith("<"):
        return text, None
    path = Path(text)
    if path.is_dir():
        raise ModelError(f"{str(path)!r} is a directory, not a URDF file (give the .urdf file inside it)")
    if not path.is_file():
        raise ModelError(f"URDF file not found: {path}")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ModelError(f"cannot read the URDF file {str(path)!r}: {exc}") from exc
    return _decode(data, f"URDF file {str(path)!r}"), path


def _floats(element: ET.Element | None, attribute: str, count: int, default: str, where: str) -> list[float]:
    raw = default if element is None else element.get(attribute, default)
    try:
        values = [float(v) for v in raw.split()]
    except ValueError:
        values = []
    if len(values) != count:
        raise ModelError(f"{where}: {attribute}={raw!r} must be {'a number' if count == 1 else f'{count} numbers'}")
    return values


def _check_inertials(root: ET.Element, where: str) -> None:
    """Every ``<link><inertial>`` physically consistent, else :class:`ModelError` naming the link."""
    for link in root.iter("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        name = f"{where}: link {link.get('name')!r}"
        mass_element = inertial.find("mass")
        (mass,) = _floats(mass_element, "value", 1, "0", f"{name} <mass>")
        com = _floats(inertial.find("origin"), "xyz", 3, "0 0 0", f"{name} <inertial><origin>")
        values = dict(zip(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"),
                          (_floats(inertial.find("inertia"), key, 1, "0", f"{name} <inertia>")[0]
                           for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")), strict=True))
        tensor = np.array([[values["ixx"], values["ixy"], values["ixz"]],
                           [values["ixy"], values["iyy"], values["iyz"]],
                           [values["ixz"], values["iyz"], values["izz"]]])
        # the rotation of the inertial frame changes neither the principal moments nor the pseudo-inertia test
        try:
            check_inertia(name, mass, com, tensor)
        except InvalidParameters as exc:
            raise ModelError(f"inconsistent inertial: {exc}") from exc


def _check_moving_mass(model: pin.Model, where: str) -> None:
    """Every moving joint must carry mass (``require_mass=True``), else :class:`ModelError` naming it."""
    massless = massless_joints(model)
    if massless:
        joint, links = massless[0]
        raise ModelError(
            f"{where}: joint {joint!r} moves no mass (links {links} have no <inertial> mass), so the mass matrix "
            "is singular and the forward dynamics undefined; give those links an <inertial>"
        )


def from_urdf(
    urdf: str | Path,
    tool_frame: str | None = None,
    *,
    package_dirs: Sequence[str | Path] = (),
    name: str | None = None,
    with_geometry: bool = True,
    require_mass: bool = False,
) -> Robot:
    """Build a :class:`Robot` from a URDF (path or XML text).

    Args:
        urdf: a path to a ``.urdf`` file, or the URDF XML itself.
        tool_frame: the frame :meth:`Robot.fk` refers to; the last frame of the model when ``None``.
        package_dirs: folders that ``package://`` mesh URIs are resolved against.
        name: a display name (the URDF's robot name by default).
        with_geometry: also build the visual and collision geometry (needs the meshes).
        require_mass: refuse a moving joint that carries no mass (its forward dynamics is undefined;
            :meth:`Robot.forward_dynamics` then names it). Off by default: kinematics-only models and
            the massless loop-closing sliders of closed-loop machines are legitimate.

    Raises:
        ModelError: the file is missing, a directory, binary or not decodable, not XML, not a URDF,
            Pinocchio cannot parse it, an ``<inertial>`` is inconsistent (negative mass, indefinite
            inertia), a moving joint carries no mass (with ``require_mass``), or ``tool_frame`` is not
            one of its frames.
    """
    text, path = _read(urdf)
    where = f"URDF {str(path)!r}" if path is not None else "URDF string"
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ModelError(f"malformed URDF ({path or 'string'}): not well-formed XML: {exc}") from exc
    if root.tag != "robot":
        raise ModelError(f"malformed URDF ({path or 'string'}): root element is <{root.tag}>, expected <robot>")
    _check_inertials(root, where)
    try:
        model = pin.buildModelFromXML(text)
    except (RuntimeError, ValueError, IndexError) as exc:
        raise ModelError(f"Pinocchio could not parse the URDF ({path or 'string'}): {exc}") from exc
    if require_mass:
        _check_moving_mass(model, where)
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
