"""Export a serial Pinocchio model (e.g. one built from a DH table) as URDF text."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import coal
import pinocchio as pin

from ..errors import ModelError

__all__ = ["UNLIMITED_URDF_BOUND", "to_urdf"]

#: URDF revolute joints need finite limits; unlimited joints are written with this bound [rad].
#: It allows every angle (two full turns of travel), like UR arms.
UNLIMITED_URDF_BOUND = 2.0 * math.pi

_AXES = {"RX": ("revolute", "1 0 0"), "RY": ("revolute", "0 1 0"), "RZ": ("revolute", "0 0 1"),
         "PX": ("prismatic", "1 0 0"), "PY": ("prismatic", "0 1 0"), "PZ": ("prismatic", "0 0 1")}
_BIG = 1e9  # limits beyond this are "none"; URDF still needs numbers, so write ±2π (as description) / ±1e3


def _f(x: float) -> str:
    return repr(float(x))


def _origin(parent: ET.Element, placement: pin.SE3) -> None:
    rpy = pin.rpy.matrixToRpy(placement.rotation)
    ET.SubElement(parent, "origin", xyz=" ".join(map(_f, placement.translation)), rpy=" ".join(map(_f, rpy)))


def _shape(parent: ET.Element, shape: coal.CollisionGeometry) -> None:
    geometry = ET.SubElement(parent, "geometry")
    if isinstance(shape, coal.Cylinder):
        ET.SubElement(geometry, "cylinder", radius=_f(shape.radius), length=_f(2 * shape.halfLength))
    elif isinstance(shape, coal.Box):
        ET.SubElement(geometry, "box", size=" ".join(_f(2 * h) for h in shape.halfSide))
    elif isinstance(shape, coal.Sphere):
        ET.SubElement(geometry, "sphere", radius=_f(shape.radius))
    else:
        raise ModelError(f"URDF export supports cylinders, boxes and spheres, not {type(shape).__name__}")


def _inertial(parent: ET.Element, inertia: pin.Inertia) -> None:
    if inertia.mass <= 0.0:
        return
    node = ET.SubElement(parent, "inertial")
    ET.SubElement(node, "origin", xyz=" ".join(map(_f, inertia.lever)), rpy="0 0 0")
    ET.SubElement(node, "mass", value=_f(inertia.mass))
    I = inertia.inertia
    ET.SubElement(node, "inertia", ixx=_f(I[0, 0]), ixy=_f(I[0, 1]), ixz=_f(I[0, 2]),
                  iyy=_f(I[1, 1]), iyz=_f(I[1, 2]), izz=_f(I[2, 2]))


def to_urdf(model: pin.Model, visual_model: pin.GeometryModel | None = None, *, name: str | None = None) -> str:
    """URDF text of ``model``: one link per joint, inertials, limits, visuals and operational frames.

    Args:
        model: a Pinocchio model whose joints are all 1-DOF revolute/prismatic about x, y or z.
        visual_model: simple-shape visuals (cylinder, box, sphere) to write; none when ``None``.
        name: the URDF robot name (the model's name by default).

    Raises:
        ModelError: a joint type or geometry that URDF export does not support.
    """
    robot = ET.Element("robot", name=name or model.name or "robot")
    link_of = {0: "base_link"}
    ET.SubElement(robot, "link", name="base_link")
    links: dict[int, ET.Element] = {}
    for joint_id in range(1, model.njoints):
        joint = model.joints[joint_id]
        kind = joint.shortname().replace("JointModel", "")
        if kind not in _AXES:
            raise ModelError(
                f"joint {model.names[joint_id]!r} is {joint.shortname()}; URDF export supports {sorted(_AXES)}"
            )
        link_name = f"{model.names[joint_id]}_link"
        link_of[joint_id] = link_name
        links[joint_id] = ET.SubElement(robot, "link", name=link_name)
        _inertial(links[joint_id], model.inertias[joint_id])
        urdf_type, axis = _AXES[kind]
        node = ET.SubElement(robot, "joint", name=model.names[joint_id], type=urdf_type)
        ET.SubElement(node, "parent", link=link_of[model.parents[joint_id]])
        ET.SubElement(node, "child", link=link_name)
        _origin(node, model.jointPlacements[joint_id])
        ET.SubElement(node, "axis", xyz=axis)
        lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
        default = UNLIMITED_URDF_BOUND if urdf_type == "revolute" else 1e3
        ET.SubElement(node, "limit", lower=_f(lo if abs(lo) < _BIG else -default),
                      upper=_f(hi if abs(hi) < _BIG else default),
                      effort=_f(min(model.effortLimit[joint.idx_v], _BIG)),
                      velocity=_f(min(model.velocityLimit[joint.idx_v], _BIG)))
    if visual_model is not None:
        for obj in visual_model.geometryObjects:
            parent = links.get(obj.parentJoint)
            if parent is None:
                parent = robot.find("link")
            visual = ET.SubElement(parent, "visual", name=obj.name)  # type: ignore[arg-type]
            _origin(visual, obj.placement)
            _shape(visual, obj.geometry)
            material = ET.SubElement(visual, "material", name=f"{obj.name}_colour")
            ET.SubElement(material, "color", rgba=" ".join(map(_f, obj.meshColor)))
    for frame in model.frames:
        if frame.type != pin.FrameType.OP_FRAME:
            continue
        ET.SubElement(robot, "link", name=frame.name)
        node = ET.SubElement(robot, "joint", name=f"{frame.name}_mount", type="fixed")
        ET.SubElement(node, "parent", link=link_of[frame.parentJoint])
        ET.SubElement(node, "child", link=frame.name)
        _origin(node, frame.placement)
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"
