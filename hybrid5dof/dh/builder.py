"""Pinocchio models from DH tables, in the spirit of RVC's ``Link(..., 'modified')`` / ``SerialLink``."""

from __future__ import annotations

from collections.abc import Sequence

import coal
import numpy as np
import pinocchio as pin

from .._checks import as_vector
from ..errors import InvalidInput, ModelError
from ..inertia import check_inertia
from ..robot import Robot
from .table import CONVENTIONS, DHLink, dh_transform

__all__ = ["build_model", "build_robot"]

_NO_LIMIT = float(np.finfo(float).max)

_COLOURS = ((0.85, 0.33, 0.10), (0.00, 0.45, 0.74), (0.47, 0.67, 0.19), (0.49, 0.18, 0.56), (0.93, 0.69, 0.13),
            (0.30, 0.75, 0.93), (0.64, 0.08, 0.18))


def _se3(T: np.ndarray) -> pin.SE3:
    return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))


def _inertia(link: DHLink) -> pin.Inertia:
    check_inertia(f"DH row {link.name!r}", float(link.mass), link.com, link.inertia_matrix)
    return pin.Inertia(float(link.mass), np.array(link.com, dtype=float), link.inertia_matrix)


def _geometry(name: str, joint_id: int, frame_id: int, placement: pin.SE3, shape: coal.CollisionGeometry,
              colour: tuple[float, float, float]) -> pin.GeometryObject:
    rgba = np.array([*colour, 1.0])
    return pin.GeometryObject(name, joint_id, frame_id, placement, shape, "", np.ones(3), False, rgba)


def _joint_marker(kind: str, radius: float) -> coal.CollisionGeometry:
    if kind == "revolute":
        return coal.Cylinder(radius, 2.5 * radius)
    return coal.Box(1.6 * radius, 1.6 * radius, 3.0 * radius)


def _rod(name: str, joint_id: int, frame_id: int, vector: np.ndarray, radius: float,
         colour: tuple[float, float, float]) -> pin.GeometryObject | None:
    """A rod from a joint's origin to ``vector`` (the next joint's origin, in this joint's frame)."""
    length = float(np.linalg.norm(vector))
    if length < 1e-9:
        return None
    rotation = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), vector / length).matrix()
    return _geometry(name, joint_id, frame_id, pin.SE3(rotation, 0.5 * vector), coal.Cylinder(0.4 * radius, length),
                     colour)


def build_model(
    links: Sequence[DHLink],
    *,
    convention: str = "modified",
    name: str = "dh_robot",
    gravity: Sequence[float] = (0.0, 0.0, -9.81),
    visual_scale: float = 1.0,
) -> tuple[pin.Model, pin.GeometryModel]:
    """A Pinocchio model (with frames and simple visuals) from a DH table.

    Each moving row becomes a revolute/prismatic joint about/along its z axis, placed so
    that joint frame i is DH frame i (modified) — or frame i−1 moved by the joint (standard),
    in which case the DH frame i is added as an operational frame ``<name>_frame``. Fixed
    rows become operational frames; the last frame is also available as ``"tool"``.

    Args:
        links: the DH rows, base first.
        convention: ``"modified"`` (Craig) or ``"standard"``.
        name: model name.
        gravity: gravity vector in the base frame [m/s²].
        visual_scale: size of the drawn joints and rods [m per 0.06 m of joint radius].

    Returns:
        (model, visual_model); the visual model doubles as a collision model.

    Raises:
        ModelError: unknown convention, empty table, bad rows or inconsistent inertials.
    """
    if convention not in CONVENTIONS:
        raise ModelError(f"DH convention must be one of {CONVENTIONS}, got {convention!r}")
    if not links:
        raise ModelError("a DH table needs at least one row")
    model = pin.Model()
    model.name = name
    try:
        model.gravity.linear = as_vector(gravity, 3, "gravity")
    except InvalidInput as exc:
        raise ModelError(f"gravity must be a finite 3-vector in m/s²: {exc}") from exc
    geometry = pin.GeometryModel()
    parent_joint, parent_frame = 0, 0
    pending = np.eye(4)  # placement of the next joint relative to the parent joint
    names: set[str] = set()
    radius = 0.06 * visual_scale
    parent_colour = _COLOURS[-1]

    def add_rod(vector: np.ndarray, label: str) -> None:
        rod = _rod(f"{label}_rod", parent_joint, parent_frame, vector, radius, parent_colour)
        if rod is not None:
            geometry.addGeometryObject(rod)

    for index, link in enumerate(links):
        row_name = link.name or f"joint{index + 1}"
        if row_name in names:
            raise ModelError(f"DH row names must be unique; {row_name!r} repeats")
        names.add(row_name)
        T_link = dh_transform(convention, link.alpha, link.a, link.theta, link.d)
        if link.joint == "fixed":
            pending = pending @ T_link
            frame = pin.Frame(row_name, parent_joint, parent_frame, _se3(pending), pin.FrameType.OP_FRAME)
            parent_frame = model.addFrame(frame)
            if link.mass > 0.0:
                model.appendBodyToJoint(parent_joint, _inertia(link), _se3(pending))
            continue
        if convention == "modified":
            placement, after_joint = pending @ T_link, np.eye(4)
        else:  # standard: the joint moves about z(i−1); the link's own offset follows it
            placement = pending @ dh_transform("standard", 0.0, 0.0, link.theta, link.d)
            after_joint = dh_transform("standard", link.alpha, link.a, 0.0, 0.0)
        add_rod(placement[:3, 3], row_name)
        joint_model = pin.JointModelRZ() if link.joint == "revolute" else pin.JointModelPZ()
        # no limit: Pinocchio's own convention, ∓DBL_MAX (what joint sampling reads as "unlimited")
        lower = np.array([link.lower if np.isfinite(link.lower) else -_NO_LIMIT])
        upper = np.array([link.upper if np.isfinite(link.upper) else _NO_LIMIT])
        joint_id = model.addJoint(parent_joint, joint_model, _se3(placement), row_name,
                                  np.array([1e10]), np.array([1e10]), lower, upper)
        body_placement = _se3(after_joint)
        model.appendBodyToJoint(joint_id, _inertia(link), body_placement)
        joint_frame = model.addJointFrame(joint_id, parent_frame)
        parent_frame = model.addBodyFrame(f"{row_name}_link", joint_id, body_placement, joint_frame)
        colour = _COLOURS[index % len(_COLOURS)]
        geometry.addGeometryObject(_geometry(f"{row_name}_joint", joint_id, parent_frame, pin.SE3.Identity(),
                                             _joint_marker(link.joint, radius), colour))
        parent_joint, pending, parent_colour = joint_id, after_joint, colour
    add_rod(pending[:3, 3], "tool")
    if not model.existFrame("tool"):
        model.addFrame(pin.Frame("tool", parent_joint, parent_frame, _se3(pending), pin.FrameType.OP_FRAME))
    return model, geometry


def build_robot(links: Sequence[DHLink], *, convention: str = "modified", name: str = "dh_robot",
                tool_frame: str = "tool", gravity: Sequence[float] = (0.0, 0.0, -9.81)) -> Robot:
    """A :class:`~hybrid5dof.robot.Robot` from a DH table (see :func:`build_model`)."""
    model, geometry = build_model(links, convention=convention, name=name, gravity=gravity)
    return Robot(model, tool_frame, visual_model=geometry, collision_model=geometry.copy(), name=name)
