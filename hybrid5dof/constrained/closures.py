"""Loop closures as data: pairs of frames of a tree that must coincide (:class:`LoopClosure`).

A closed-loop machine is modelled as a Pinocchio tree whose loops are cut open at one joint each;
every cut becomes a :class:`LoopClosure` between a frame on each side of the cut:

* ``"point"`` (3D): the frames' origins coincide (a spherical joint, or a revolute joint of a
  planar loop, whose rotation is free);
* ``"6d"``: the frames coincide in position and orientation (a weld; used with a marker placed on
  a cut joint that the tree already models on one side).

:func:`build_constraints` turns them into Pinocchio's ``RigidConstraintModel``s (LOCAL frame of the
first frame, Baumgarte gains set); :func:`closure_kinematics` gives the exact world-frame closure
Jacobian and acceleration drift that :class:`~hybrid5dof.constrained.closure_map.JacobianClosureMap`
uses; :func:`closure_residuals` measures how far a tree configuration is from closed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..errors import InvalidInput, ModelError

__all__ = [
    "CLOSURE_KINDS",
    "ClosureResidual",
    "LoopClosure",
    "build_constraints",
    "closure_drift",
    "closure_jacobian",
    "closure_kinematics",
    "closure_residuals",
    "constraint_jacobian",
]

Array = NDArray[np.float64]

#: Constraint kinds and their Pinocchio contact types.
CLOSURE_KINDS = {"point": pin.ContactType.CONTACT_3D, "6d": pin.ContactType.CONTACT_6D}


class ClosureResidual(NamedTuple):
    """Mismatch of the two frames of each closure.

    Attributes:
        position: distance between the frames' origins, one per closure [m].
        angle: rotation angle between the frames, one per closure [rad] (0 for ``"point"`` closures).
    """

    position: Array
    angle: Array


@dataclass(frozen=True)
class LoopClosure:
    """One loop closure: ``frame_a`` and ``frame_b`` of the tree must coincide.

    Attributes:
        name: a label (used in messages and as the constraint's name).
        frame_a: frame on one side of the cut; the constraint force is expressed in it (LOCAL).
        frame_b: frame on the other side.
        kind: ``"point"`` (origins coincide, 3 equations) or ``"6d"`` (placements coincide, 6 equations).
    """

    name: str
    frame_a: str
    frame_b: str
    kind: str = "point"

    def __post_init__(self) -> None:
        if self.kind not in CLOSURE_KINDS:
            raise InvalidInput(f"closure {self.name!r}: kind must be one of {sorted(CLOSURE_KINDS)}, got {self.kind!r}")

    @property
    def size(self) -> int:
        """Number of scalar equations (3 or 6)."""
        return 3 if self.kind == "point" else 6

    def frame_ids(self, model: pin.Model) -> tuple[int, int]:
        """Frame indices of ``(frame_a, frame_b)`` in ``model``.

        Raises:
            ModelError: a frame is missing from the model.
        """
        for frame in (self.frame_a, self.frame_b):
            if not model.existFrame(frame):
                raise ModelError(f"loop closure {self.name!r}: frame {frame!r} is missing from the model")
        return model.getFrameId(self.frame_a), model.getFrameId(self.frame_b)


def build_constraints(
    model: pin.Model, closures: tuple[LoopClosure, ...], kp: float, kd: float
) -> tuple[pin.StdVec_RigidConstraintModel, pin.StdVec_RigidConstraintData]:
    """Pinocchio constraint models and datas of ``closures`` with Baumgarte gains (Kp [1/s²], Kd [1/s])."""
    models = pin.StdVec_RigidConstraintModel()
    for closure in closures:
        id_a, id_b = closure.frame_ids(model)
        fa, fb = model.frames[id_a], model.frames[id_b]
        cm = pin.RigidConstraintModel(
            CLOSURE_KINDS[closure.kind], model, fa.parentJoint, fa.placement, fb.parentJoint, fb.placement,
            pin.ReferenceFrame.LOCAL,
        )
        cm.name = closure.name
        gains = cm.m_baumgarte_parameters
        gains.Kp, gains.Kd = kp, kd
        cm.m_baumgarte_parameters = gains
        models.append(cm)
    datas = pin.StdVec_RigidConstraintData()
    for cm in models:
        datas.append(cm.createData())
    return models, datas


def constraint_jacobian(
    model: pin.Model, data: pin.Data, constraint_models: pin.StdVec_RigidConstraintModel, q: Array
) -> Array:
    """Stacked Pinocchio constraint Jacobian (m×nv) at tree configuration ``q`` (LOCAL frames of ``frame_a``)."""
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    blocks = []
    for cm in constraint_models:
        cd = cm.createData()
        cm.calc(model, data, cd)
        blocks.append(np.array(pin.getConstraintJacobian(model, data, cm, cd)))
    return np.vstack(blocks)


def closure_jacobian(model: pin.Model, data: pin.Data, closures: tuple[LoopClosure, ...], q: Array) -> Array:
    """World-frame closure Jacobian ``J`` (m×nv): the closures' velocity equations are ``J v = 0``.

    Rows per closure: the difference of the two frames' origin velocities (and, for ``"6d"``, angular
    velocities), in the world frame.
    """
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    rows = []
    for closure in closures:
        id_a, id_b = closure.frame_ids(model)
        jac = pin.getFrameJacobian(model, data, id_a, frame) - pin.getFrameJacobian(model, data, id_b, frame)
        rows.append(jac[: closure.size])
    return np.vstack(rows)


def closure_drift(model: pin.Model, data: pin.Data, closures: tuple[LoopClosure, ...], q: Array, v: Array) -> Array:
    """Closure drift ``γ`` (m,): with :func:`closure_jacobian`, the closures hold when ``J a + γ = 0``.

    The difference of the two frames' classical accelerations at ``a = 0`` [m/s², rad/s²], world frame.
    """
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    drift = []
    for closure in closures:
        id_a, id_b = closure.frame_ids(model)
        acc_a = pin.getFrameClassicalAcceleration(model, data, id_a, frame)
        acc_b = pin.getFrameClassicalAcceleration(model, data, id_b, frame)
        drift.append((acc_a.vector - acc_b.vector)[: closure.size])
    return np.concatenate(drift)


def closure_kinematics(
    model: pin.Model, data: pin.Data, closures: tuple[LoopClosure, ...], q: Array, v: Array
) -> tuple[Array, Array]:
    """``(J, γ)`` of :func:`closure_jacobian` and :func:`closure_drift`: exact at any closed ``q``."""
    return closure_jacobian(model, data, closures, q), closure_drift(model, data, closures, q, v)


def closure_residuals(model: pin.Model, data: pin.Data, closures: tuple[LoopClosure, ...], q: Array) -> ClosureResidual:
    """Mismatch of each closure at tree configuration ``q``, from Pinocchio's frame placements.

    The relative placement ``M = oMaᵀ·oMb``: position ``‖M.p‖`` [m], angle ``‖log3(M.R)‖`` [rad]
    (``"6d"`` closures only; 0 for ``"point"``), each shape (number of closures,).
    """
    pin.framesForwardKinematics(model, data, q)
    positions, angles = np.zeros(len(closures)), np.zeros(len(closures))
    for k, closure in enumerate(closures):
        id_a, id_b = closure.frame_ids(model)
        relative = data.oMf[id_a].actInv(data.oMf[id_b])
        positions[k] = np.linalg.norm(relative.translation)
        if closure.kind == "6d":
            angles[k] = np.linalg.norm(pin.log3(relative.rotation))
    return ClosureResidual(positions, angles)
