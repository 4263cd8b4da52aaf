"""The hybrid machine's models without its hooks: the whole-machine tree and the equivalent serial chain.

:func:`build_full_model` loads the tree of the whole machine (11 joints) from its URDF;
:func:`serial_chain` locks the parallel-pair joints of that tree, whose bodies then hang on the
fixed base and leave the serial dynamics untouched (SPEC §2). The loop modules build on these;
:func:`hybrid5dof.machines.hybrid5dof.serial.load` adds the machine hooks (the import graph stays acyclic).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ...dynamics import JointFriction, check_mass_matrix, check_model_inertias
from ...errors import ModelError
from ...inertia import check_inertia
from ...robot import Robot
from . import description
from ._resolve import resolve_params
from .params import JOINT_NAMES, REFERENCE, Params

__all__ = ["PARALLEL_JOINTS", "build_full_model", "serial_chain"]

#: Joints of the parallel pair, locked in the equivalent serial model.
PARALLEL_JOINTS = ("X1", "beta1", "s1", "X2", "beta2", "s2")


def _serial_reference_locks(full: pin.Model, params: Params) -> np.ndarray:
    """Full-tree configuration for q = 0, used as the locked values of the parallel joints."""
    q_full = pin.neutral(full)
    q_full[full.joints[full.getJointId("s1")].idx_q] = 0.5 * params.L3
    q_full[full.joints[full.getJointId("s2")].idx_q] = 0.5 * params.L3
    return q_full


def build_full_model(params: Params | None = None) -> tuple[pin.Model, pin.GeometryModel, pin.GeometryModel, str]:
    """The tree of the whole machine (11 joints) with visual and collision geometry.

    Returns:
        (model, visual_model, collision_model, urdf_text).
    """
    p = resolve_params(params)
    urdf = description.URDF_PATH.read_text() if p == REFERENCE else description.render_urdf(p)
    try:
        model = pin.buildModelFromXML(urdf)
        visual = pin.buildGeomFromUrdfString(model, urdf, pin.GeometryType.VISUAL)
        collision = pin.buildGeomFromUrdfString(model, urdf, pin.GeometryType.COLLISION)
    except (RuntimeError, ValueError) as exc:
        raise ModelError(f"Pinocchio could not parse the hybrid5dof URDF: {exc}") from exc
    model.armature[:] = 0.0
    return model, visual, collision, urdf


def serial_chain(params: Params | None = None) -> Robot:
    """The hybrid robot's equivalent serial chain (SPEC §2) without machine hooks (see :func:`~.serial.load`).

    Args:
        params: parameter set; the reference set of SPEC §3 when ``None``.

    Returns:
        A :class:`Robot` with nq = nv = 5, joints ``phi1..phi5`` and tool frame ``"tool"``.
    """
    p = resolve_params(params)
    for link_index in range(1, 6):  # again here: a frozen dataclass can still be mutated behind its back
        check_inertia(f"link {link_index}", *p.link(link_index))
    full, visual, collision, _ = build_full_model(p)
    locked = [full.getJointId(name) for name in PARALLEL_JOINTS]
    q_locked = _serial_reference_locks(full, p)
    model, (visual, collision) = pin.buildReducedModel(full, [visual, collision], locked, q_locked)
    if tuple(model.names)[1:] != JOINT_NAMES:
        raise ModelError(f"expected serial joints {JOINT_NAMES}, got {tuple(model.names)[1:]}")
    model.name = "hybrid5dof"
    model.gravity.linear = np.array([0.0, 0.0, -p.gravity])
    model.armature = np.array(p.rotor_inertia, dtype=float)
    # Params validated itself at construction; re-check what Pinocchio will actually use
    # (it never validates inertias, and a singular M makes ABA return NaN).
    check_model_inertias(model)
    robot = Robot(model, "tool", visual_model=visual, collision_model=collision, name="hybrid5dof",
                  lower=p.lower, upper=p.upper, friction=JointFriction.from_params(p), params=p)
    check_mass_matrix(robot)
    return robot
