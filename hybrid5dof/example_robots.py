"""Fixed-base arms shipped by ``example-robot-data``, loaded as :class:`~hybrid5dof.robot.Robot`.

``example-robot-data`` (an optional extra: ``pip install hybrid5dof[examples]``) is data
only from version 6: the URDFs and meshes are found through its installed files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import InvalidInput, ModelError
from .robot import Robot
from .urdf_loader import from_urdf

__all__ = ["EXAMPLES", "ExampleSpec", "example_robots_dir", "load_example"]


@dataclass(frozen=True)
class ExampleSpec:
    """Where an example robot's URDF is and how to make it a clean arm.

    Attributes:
        urdf: path relative to example-robot-data's ``robots`` folder.
        tool_frame: frame used as the tool.
        locked: joints locked at zero (grippers), so every remaining joint is a 1-DOF arm joint.
    """

    urdf: str
    tool_frame: str
    locked: tuple[str, ...] = ()


#: The fixed-base arms this toolkit knows, by name.
EXAMPLES: dict[str, ExampleSpec] = {
    "ur3": ExampleSpec("ur_description/urdf/ur3_robot.urdf", "tool0"),
    "ur5": ExampleSpec("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "ur10": ExampleSpec("ur_description/urdf/ur10_robot.urdf", "tool0"),
    "panda": ExampleSpec("panda_description/urdf/panda.urdf", "panda_hand_tcp",
                         ("panda_finger_joint1", "panda_finger_joint2")),
    "xarm7": ExampleSpec("xarm_description/urdf/xarm7.urdf", "link_eef"),
    "z1": ExampleSpec("z1_description/urdf/z1.urdf", "gripperStator", ("jointGripper",)),
    "double_pendulum": ExampleSpec("double_pendulum_description/urdf/double_pendulum.urdf", "link2"),
}


def example_robots_dir() -> Path:
    """The ``robots`` folder of the installed example-robot-data package.

    Raises:
        ModelError: example-robot-data is not installed (it is the ``examples`` extra).
    """
    import importlib.metadata  # ~17 ms (email, zipfile, csv): only when an example is loaded

    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:
        raise ModelError("example-robot-data is not installed: pip install 'hybrid5dof[examples]'") from exc
    path = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    if not path.is_dir():
        raise ModelError(f"example-robot-data is installed but its robots folder is missing: {path}")
    return path


def load_example(name: str, *, with_geometry: bool = True) -> Robot:
    """Load a fixed-base arm of example-robot-data with its meshes resolved.

    Args:
        name: one of :data:`EXAMPLES` (``"ur5"``, ``"panda"``, …).
        with_geometry: also load the visual/collision meshes.

    Raises:
        InvalidInput: unknown name (the message lists the available ones).
        ModelError: example-robot-data missing or its files unreadable.
    """
    if not isinstance(name, str) or name not in EXAMPLES:
        raise InvalidInput(f"unknown example robot {name!r}; available: {sorted(EXAMPLES)}")
    spec = EXAMPLES[name]
    robots = example_robots_dir()
    # package://example-robot-data/robots/... resolves against the share/ folder
    robot = from_urdf(robots / spec.urdf, spec.tool_frame, package_dirs=[robots.parent.parent],
                      name=name, with_geometry=with_geometry)
    if not spec.locked:
        return robot
    model = robot.model
    locked = [model.getJointId(joint) for joint in spec.locked]
    geometries = [g for g in (robot.visual_model, robot.collision_model) if g is not None]
    if geometries:
        reduced, reduced_geometries = pin.buildReducedModel(model, geometries, locked, pin.neutral(model))
    else:
        reduced, reduced_geometries = pin.buildReducedModel(model, locked, pin.neutral(model)), []
    if reduced.nq != reduced.nv or np.any(np.isinf(reduced.lowerPositionLimit)):
        raise ModelError(f"{name}: expected an arm of 1-DOF joints with finite limits")
    visual = reduced_geometries[0] if reduced_geometries else None
    collision = reduced_geometries[1] if len(reduced_geometries) > 1 else None
    return Robot(reduced, spec.tool_frame, visual_model=visual, collision_model=collision, name=name)
