"""Pinocchio pieces of the closed-loop model: the tree, its loop constraints, the solvers.

Kept free of input checking (done by :class:`hybrid5dof.closed_loop.ClosedLoopRobot`) so the
hot paths stay short. Conventions follow Pinocchio's constrained dynamics:

    M(q) a + h(q, v) = τ_tree + Jcᵀ λ,        Jc a + J̇c v = −Kp e − Kd ė    (Baumgarte)

with ``λ`` (12,) = [force (3), moment (3)] of leg 1 then leg 2, in the LOCAL frame of the
nut-side marker of each leg (N, N·m).

**Massless slides.** The sliders (joints s1, s2) carry no mass, so the tree's M is singular,
and Pinocchio's constraint Cholesky needs M positive definite (it returns NaN otherwise). The
forward-dynamics model therefore adds a small regularising inertia ``ε`` (armature) on s1, s2
only, and the solve is refined: the fictitious force ``ε·a_s`` is fed back as an effort on the
slides, ``a ← FD(τ + E a)``, which drives the result to the exact (ε-free) solution
(each refinement shrinks the error by roughly ε/|M|, so one or two are enough).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .errors import ModelError
from .loop_kinematics import ACTUATED_INDEX, TREE_JOINTS
from .params import Params
from .robot import build_full_model

__all__ = [
    "LOOP_FRAMES",
    "SLIDE_REGULARISATION",
    "LoopModel",
    "build_loop_model",
    "constraint_jacobian",
    "selection_matrix",
]

Array = NDArray[np.float64]

#: (nut-side, rod-side) marker frames of each leg; they coincide when the loop is closed.
LOOP_FRAMES = (("loop_1_nut_side", "loop_1_rod_side"), ("loop_2_nut_side", "loop_2_rod_side"))
#: Regularising inertia on the massless slides in the forward-dynamics model [kg].
SLIDE_REGULARISATION = 1e-6
_SLIDES = (TREE_JOINTS.index("s1"), TREE_JOINTS.index("s2"))


def selection_matrix() -> Array:
    """``B`` (11×5): ``τ_tree = B · [F1, F2, τ3, τ4, τ5]`` (passive joints get no effort)."""
    B = np.zeros((11, 5))
    for column, row in enumerate(ACTUATED_INDEX):
        B[row, column] = 1.0
    return B


def _constraints(
    model: pin.Model, kp: float, kd: float
) -> tuple[pin.StdVec_RigidConstraintModel, pin.StdVec_RigidConstraintData]:
    models = pin.StdVec_RigidConstraintModel()
    for nut_side, rod_side in LOOP_FRAMES:
        f1 = model.frames[model.getFrameId(nut_side)]
        f2 = model.frames[model.getFrameId(rod_side)]
        cm = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_6D, model, f1.parentJoint, f1.placement, f2.parentJoint, f2.placement,
            pin.ReferenceFrame.LOCAL,
        )
        cm.name = nut_side.replace("_nut_side", "")
        gains = cm.m_baumgarte_parameters
        gains.Kp, gains.Kd = kp, kd
        cm.m_baumgarte_parameters = gains
        models.append(cm)
    datas = pin.StdVec_RigidConstraintData()
    for cm in models:
        datas.append(cm.createData())
    return models, datas


@dataclass
class LoopModel:
    """The whole-machine tree with its two 6D loop closures.

    Attributes:
        model: physical tree (nq = nv = 11, order ``TREE_JOINTS``); used for RNEA and energies.
        data: data of ``model``.
        fd_model: copy of ``model`` with ``SLIDE_REGULARISATION`` armature on s1, s2.
        fd_data: data of ``fd_model``.
        constraint_models / constraint_datas: the two CONTACT_6D closures (on ``fd_model``).
        prox: proximal settings of the (redundant) constraint solve.
        refinements: number of fictitious-slide-inertia refinements per forward-dynamics call.
    """

    model: pin.Model
    data: pin.Data
    fd_model: pin.Model
    fd_data: pin.Data
    constraint_models: pin.StdVec_RigidConstraintModel
    constraint_datas: pin.StdVec_RigidConstraintData
    prox: pin.ProximalSettings
    refinements: int

    def forward_dynamics(self, q: Array, v: Array, tau_tree: Array) -> tuple[Array, Array]:
        """Constrained accelerations (11,) and constraint forces λ (12,) for tree efforts (11,)."""
        m, d = self.fd_model, self.fd_data
        cms, cds = self.constraint_models, self.constraint_datas
        a = np.array(pin.constraintDynamics(m, d, q, v, tau_tree, cms, cds, self.prox))
        corrected = tau_tree.copy()
        for _ in range(self.refinements):
            corrected[_SLIDES[0]] = tau_tree[_SLIDES[0]] + SLIDE_REGULARISATION * a[_SLIDES[0]]
            corrected[_SLIDES[1]] = tau_tree[_SLIDES[1]] + SLIDE_REGULARISATION * a[_SLIDES[1]]
            a = np.array(pin.constraintDynamics(m, d, q, v, corrected, cms, cds, self.prox))
        return a, np.array(d.lambda_c)

    def inverse_dynamics_tree(self, q: Array, v: Array, a: Array) -> Array:
        """Tree joint efforts τ_tree (11,) = RNEA of the physical tree (no closure forces)."""
        return np.array(pin.rnea(self.model, self.data, q, v, a))


def constraint_jacobian(loop: LoopModel, q: Array) -> Array:
    """Stacked constraint Jacobian ``Jc`` (12×11) of both closures at tree configuration ``q``."""
    m, d = loop.model, loop.data
    pin.computeJointJacobians(m, d, q)
    pin.updateFramePlacements(m, d)
    blocks = []
    for cm in loop.constraint_models:
        cd = cm.createData()
        cm.calc(m, d, cd)
        blocks.append(np.array(pin.getConstraintJacobian(m, d, cm, cd)))
    return np.vstack(blocks)


def build_loop_model(
    params: Params, *, kp: float, kd: float, accuracy: float, mu: float, max_iter: int, refinements: int
) -> LoopModel:
    """Build the tree from the xacro description, set gravity and armature, add the closures.

    Rotor inertias (``params.rotor_inertia``, SPEC §3 per serial joint) go where the motors
    are: entry 0 (φ1's drive) on each screw X1, X2; entries 2..4 on φ3..φ5; entry 1 has no
    motor in the parallel pair and is not used.
    """
    model, _, _, _ = build_full_model(params)
    names = tuple(model.names)[1:]
    if names != TREE_JOINTS:
        raise ModelError(f"expected whole-machine joints {TREE_JOINTS}, got {names}")
    for frame_pair in LOOP_FRAMES:
        for frame in frame_pair:
            if not model.existFrame(frame):
                raise ModelError(f"loop marker frame {frame!r} is missing from the description")
    model.gravity.linear = np.array([0.0, 0.0, -params.gravity])
    armature = np.zeros(11)
    rotor = np.asarray(params.rotor_inertia, dtype=float)
    armature[[TREE_JOINTS.index("X1"), TREE_JOINTS.index("X2")]] = rotor[0]
    armature[8:11] = rotor[2:5]
    model.armature = armature
    fd_model = model.copy()
    fd_armature = armature.copy()
    fd_armature[list(_SLIDES)] += SLIDE_REGULARISATION
    fd_model.armature = fd_armature
    fd_data = fd_model.createData()
    cms, cds = _constraints(fd_model, kp, kd)
    pin.initConstraintDynamics(fd_model, fd_data, cms, cds)
    return LoopModel(
        model=model,
        data=model.createData(),
        fd_model=fd_model,
        fd_data=fd_data,
        constraint_models=cms,
        constraint_datas=cds,
        prox=pin.ProximalSettings(accuracy, mu, max_iter),
        refinements=refinements,
    )
