"""Pinocchio pieces of the closed-loop model: the tree, its loop constraints, the solvers.

Kept free of input checking (done by :class:`hybrid5dof.closed_loop.ClosedLoopRobot`) so the
hot paths stay short. Conventions follow Pinocchio's constrained dynamics:

    M(q) a + h(q, v) = τ_tree + Jcᵀ λ,        Jc a + J̇c v = −Kp e − Kd ė    (Baumgarte)

with ``λ`` (12,) = [force (3), moment (3)] of leg 1 then leg 2, in the LOCAL frame of the
nut-side marker of each leg (N, N·m).

**Massless bodies.** A joint whose whole subtree is massless (the sliders s1, s2 always; with
``nut_block_mass = 0`` also the nuts X1, X2 and the blocks beta1, beta2) has a zero row in the
tree's M, and Pinocchio's constraint Cholesky needs M positive definite (it returns NaN
otherwise). The forward-dynamics model therefore adds a small regularising inertia ``ε``
(armature) on exactly those joints (:func:`regularisation`), and the solve is refined: the
fictitious effort ``ε·a`` is fed back on them, ``a ← FD(τ + E a)``, whose fixed point is the
exact (ε-free) solution. Each refinement shrinks the error by about ε over the inertia the
loop reflects onto those joints (~2 kg), while rounding grows like (effort on the joint)/ε:

* passive massless joints (the slides) get ε = 1e-6 and one refinement (error ~1e-12);
* a massless leg under a screw force gets ε = 1e-3 (F/1e-6 would cost ~1e-8 of rounding)
  and three refinements (error ~1e-11 relative, measured over random states).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ...errors import ModelError, SimulationDiverged
from .loop_kinematics import ACTUATED_INDEX, TREE_JOINTS
from .params import Params
from .serial import build_full_model

__all__ = [
    "ACTUATED_MASSLESS_REGULARISATION",
    "LOOP_FRAMES",
    "MASSLESS_REGULARISATION",
    "LoopModel",
    "build_loop_model",
    "constraint_jacobian",
    "default_refinements",
    "massless_joints",
    "regularisation",
    "selection_matrix",
]

Array = NDArray[np.float64]

#: (nut-side, rod-side) marker frames of each leg; they coincide when the loop is closed.
LOOP_FRAMES = (("loop_1_nut_side", "loop_1_rod_side"), ("loop_2_nut_side", "loop_2_rod_side"))
#: Regularising inertia on passive joints of massless subtrees in the forward-dynamics model
#: [kg or kg·m²] (removed again by the refinement of :meth:`LoopModel.forward_dynamics`).
MASSLESS_REGULARISATION = 1e-6
#: The same on a massless subtree under an actuated joint (a massless nut with its leg).
ACTUATED_MASSLESS_REGULARISATION = 1e-3


def default_refinements(regularisation: Array) -> int:
    """Refinements that bring the ε error below ~1e-10 (1 for ε ≤ 1e-6, else 3)."""
    return 1 if float(np.max(regularisation, initial=0.0)) <= MASSLESS_REGULARISATION else 3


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


def massless_joints(model: pin.Model) -> tuple[int, ...]:
    """Indices (in ``v``) of the joints whose whole subtree is massless and that have no armature.

    Such a joint's row of M is zero at every configuration: no body it moves has mass or
    rotational inertia, and no rotor adds to its diagonal.
    """
    out = []
    for joint_id in range(1, model.njoints):
        inertias = [model.inertias[int(k)] for k in model.subtrees[joint_id]]
        massless = all(float(i.mass) == 0.0 and not np.any(np.asarray(i.inertia)) for i in inertias)
        index = model.joints[joint_id].idx_v
        if massless and model.armature[index] == 0.0:
            out.append(int(index))
    return tuple(out)


def regularisation(model: pin.Model) -> Array:
    """Fictitious armature (nv,) [kg or kg·m²] that makes the tree's M positive definite.

    Zero on joints with mass; :data:`ACTUATED_MASSLESS_REGULARISATION` on a massless
    actuated joint and its subtree, :data:`MASSLESS_REGULARISATION` on other massless joints.
    """
    massless = set(massless_joints(model))
    out = np.zeros(model.nv)
    for index in massless:
        out[index] = MASSLESS_REGULARISATION
    for index in ACTUATED_INDEX:
        if index in massless:
            joint_id = index + 1  # one-dof joints: v index + 1 (universe is joint 0)
            for k in model.subtrees[joint_id]:
                out[model.joints[int(k)].idx_v] = ACTUATED_MASSLESS_REGULARISATION
    return out


@dataclass
class LoopModel:
    """The whole-machine tree with its two 6D loop closures.

    Attributes:
        model: physical tree (nq = nv = 11, order ``TREE_JOINTS``); used for RNEA and energies.
        data: data of ``model``.
        fd_model: copy of ``model`` with the fictitious armature :func:`regularisation` added.
        fd_data: data of ``fd_model``.
        constraint_models / constraint_datas: the two CONTACT_6D closures (on ``fd_model``).
        prox: proximal settings of the (redundant) constraint solve.
        refinements: number of fictitious-inertia refinements per forward-dynamics call.
        regularisation: the fictitious armature of ``fd_model`` (11,) [kg or kg·m²].
    """

    model: pin.Model
    data: pin.Data
    fd_model: pin.Model
    fd_data: pin.Data
    constraint_models: pin.StdVec_RigidConstraintModel
    constraint_datas: pin.StdVec_RigidConstraintData
    prox: pin.ProximalSettings
    refinements: int
    regularisation: Array

    def accelerations(self, q: Array, v: Array, tau_tree: Array) -> Array:
        """Constrained accelerations (11,) for tree efforts (11,); λ stays in ``fd_data.lambda_c``.

        Raises:
            SimulationDiverged: the solver returned a non-finite acceleration (the message
                names the state), e.g. for velocities so large that the bias forces overflow.
        """
        m, d, prox = self.fd_model, self.fd_data, self.prox
        cms, cds = self.constraint_models, self.constraint_datas
        a = pin.constraintDynamics(m, d, q, v, tau_tree, cms, cds, prox)
        for _ in range(self.refinements):
            # the fictitious armature's effort ε·a, fed back: the fixed point is the ε-free solution
            a = pin.constraintDynamics(m, d, q, v, tau_tree + self.regularisation * a, cms, cds, prox)
        a = a.copy()  # the binding returns d.ddq, which the next call overwrites
        # one float sum catches NaN/inf cheaply; a huge finite a may overflow it, so confirm
        if not math.isfinite(sum(a.tolist())) and not np.isfinite(a).all():
            raise SimulationDiverged(
                f"constrained forward dynamics returned non-finite accelerations {a.tolist()} at "
                f"q_tree={q.tolist()}, v_tree={v.tolist()}, tau_tree={tau_tree.tolist()}"
            )
        return a

    def forward_dynamics(self, q: Array, v: Array, tau_tree: Array) -> tuple[Array, Array]:
        """Constrained accelerations (11,) and constraint forces λ (12,) for tree efforts (11,).

        Raises:
            SimulationDiverged: see :meth:`accelerations`.
        """
        a = self.accelerations(q, v, tau_tree)
        return a, np.array(self.fd_data.lambda_c)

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
    params: Params, *, kp: float, kd: float, accuracy: float, mu: float, max_iter: int, refinements: int | None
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
    fictitious = regularisation(model)
    fd_model.armature = armature + fictitious
    _check_positive_definite(fd_model)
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
        refinements=default_refinements(fictitious) if refinements is None else refinements,
        regularisation=fictitious,
    )


def _check_positive_definite(model: pin.Model) -> None:
    """Raise :class:`ModelError` if the regularised tree's M is singular at a probe configuration.

    The massless-subtree rule covers every zero row; a singular M left after it (a body whose
    inertia happens to vanish about its joint axis) would make the constrained solver return NaN.
    """
    probe = np.array([0.5, -0.3, 0.21, 0.7, -0.3, 0.21, 0.6, 0.3, 0.5, 0.4, -0.2])
    lowest = float(np.linalg.eigvalsh(pin.crba(model, model.createData(), probe)).min())
    if not lowest > 0.0:
        raise ModelError(f"the whole-machine tree's mass matrix is singular (lowest eigenvalue {lowest:.3g})")
