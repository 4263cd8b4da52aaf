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
from functools import cached_property
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .dynamics import JointFriction, fast_pair, fast_triple, fast_vector
from .errors import ModelError, SimulationDiverged, SingularConfiguration
from .loop_kinematics import (
    ACTUATED_INDEX,
    TREE_JOINTS,
    serial_efforts,
    serial_tree_motion,
    serial_velocity_map,
    serial_velocity_map_rate,
)
from .params import JOINT_NAMES, Params
from .robot import build_full_model, load

__all__ = [
    "ACTUATED_MASSLESS_REGULARISATION",
    "LOOP_FRAMES",
    "MASSLESS_REGULARISATION",
    "LoopModel",
    "SerialLoopDynamics",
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


#: |φ2| at and beyond which the parallel pair is singular [rad] (89.9°, as ``hybrid5dof.parallel``).
_SINGULAR_PHI2 = math.radians(89.9)
_SHAPE = (5,)
_ZERO = np.zeros(5)
_ZERO.flags.writeable = False


class SerialLoopDynamics:
    """The closed-loop machine's exact dynamics in the serial coordinates ``q = [φ1..φ5]``.

    The loop closures are holonomic and solved in closed form, ``v_tree = G(q) q̇``, so the
    constrained tree is a 5-DOF system with

        M(q) = Gᵀ M_tree G,   h(q, q̇) = Gᵀ RNEA_tree(q_tree, G q̇, Ġ q̇) + τ_f(q̇),
        C(q, q̇) = Gᵀ (C_tree G + M_tree Ġ)   (Ṁ − 2C skew),   g(q) = Gᵀ g_tree,

    and equivalent joint efforts ``τ = M q̈ + h``: the actuators deliver them through virtual
    work, ``[F1, F2] = (∂X/∂φ)⁻ᵀ [τ1, τ2]`` (what ``simulate(..., closed_loop=True)`` applies).
    It offers the dynamics surface the controllers of :mod:`hybrid5dof.control` call on their
    model, so ``ComputedTorque(loop.serial_model())`` is computed torque with the exact
    machine model (nuts, blocks and sliders included). ``τ_f`` is the serial joint friction of
    ``params`` (the friction the simulator's plant applies; zero for the reference set).

    No limit checks (like :class:`hybrid5dof.Robot`'s dynamics); inputs are checked for shape
    and finiteness, and ``|φ2| ≥ 89.9°`` (the parallel pair's singularity) is refused.

    Attributes:
        nq, nv: 5. params: the parameter set.
        friction: :class:`hybrid5dof.dynamics.JointFriction` over the five serial joints.
    """

    nq = nv = 5

    def __init__(self, loop: LoopModel, params: Params) -> None:
        self.params = params
        self.name = "hybrid5dof closed loop (serial coordinates)"
        self.friction = JointFriction.from_params(params)
        self._model = loop.model
        self._data = loop.model.createData()  # its own: calls on the loop must not clobber it

    @property
    def joint_names(self) -> list[str]:
        """``["phi1", ..., "phi5"]`` (a list, like :attr:`hybrid5dof.Robot.joint_names`)."""
        return list(JOINT_NAMES)

    def __repr__(self) -> str:
        return "SerialLoopDynamics(nq=5, joints=phi1..phi5, closed loop)"

    @cached_property
    def model(self) -> pin.Model:
        """The equivalent serial chain's Pinocchio model: joint types, names and limits only.

        Its inertias lack the nuts, blocks and sliders; use this object's methods for dynamics.
        """
        return load(self.params).model

    # -- helpers -------------------------------------------------------------------------
    @staticmethod
    def _check_phi2(q: Array) -> None:
        phi2 = float(q[1])
        if not abs(phi2) < _SINGULAR_PHI2:
            raise SingularConfiguration(
                f"phi2 = {phi2!r} rad is at or beyond the parallel pair's singularity |phi2| ≥ "
                f"{_SINGULAR_PHI2:.6g} rad (89.9°): the nut positions φ1 ∓ (L3/2) tan φ2 diverge"
            )

    def _tree(self, q: Array) -> tuple[Array, Array]:
        """``(q_tree, G)`` of a serial configuration (closed form, SPEC §4)."""
        self._check_phi2(q)
        return serial_tree_motion(q, _ZERO, _ZERO, self.params)[0], serial_velocity_map(q, self.params)

    def equivalent_efforts(self, q: Array, v: Array, a: Array) -> Array:
        """``Gᵀ RNEA_tree`` (5,) of a checked (finite, shape (5,)) motion, without friction."""
        self._check_phi2(q)
        q_tree, v_tree, a_tree = serial_tree_motion(q, v, a, self.params)
        return serial_efforts(q, pin.rnea(self._model, self._data, q_tree, v_tree, a_tree), self.params)

    def friction_torque(self, v: Any) -> Array:
        """Serial joint friction τ_f(v) = b ⊙ v + F_c ⊙ tanh(v / v_s), shape (5,) [N or N·m]."""
        return self.friction.torque(fast_vector(v, _SHAPE, "v"))

    # -- dynamics ------------------------------------------------------------------------
    def mass_matrix(self, q: Any) -> Array:
        """``M(q) = Gᵀ M_tree G`` (5×5, symmetric positive definite) [kg, kg·m, kg·m²]."""
        q_tree, G = self._tree(fast_vector(q, _SHAPE, "q"))
        M_tree = pin.crba(self._model, self._data, q_tree)  # the binding fills both triangles
        M = G.T @ M_tree @ G
        return 0.5 * (M + M.T)  # exactly symmetric (the triple product rounds each triangle apart)

    def coriolis_matrix(self, q: Any, v: Any) -> Array:
        """``C(q, q̇) = Gᵀ (C_tree G + M_tree Ġ)`` (5×5), with ``Ṁ − 2C`` skew-symmetric."""
        q, v = fast_pair(q, v, _SHAPE, _SHAPE)
        q_tree, G = self._tree(q)
        C_tree = np.array(pin.computeCoriolisMatrix(self._model, self._data, q_tree, G @ v))
        M_tree = pin.crba(self._model, self._data, q_tree)
        return G.T @ (C_tree @ G + M_tree @ serial_velocity_map_rate(q, v, self.params))

    def gravity(self, q: Any) -> Array:
        """``g(q) = Gᵀ g_tree`` (5,): the equivalent joint efforts that hold the machine still."""
        q = fast_vector(q, _SHAPE, "q")
        q_tree, _ = self._tree(q)
        return serial_efforts(q, pin.computeGeneralizedGravity(self._model, self._data, q_tree), self.params)

    def nonlinear_effects(self, q: Any, v: Any) -> Array:
        """``h(q, q̇) = C q̇ + g + τ_f`` (5,), so that ``τ = M q̈ + h``."""
        q, v = fast_pair(q, v, _SHAPE, _SHAPE)
        h = self.equivalent_efforts(q, v, _ZERO)
        return h if self.friction.is_zero else h + self.friction.torque(v)

    def inverse_dynamics(self, q: Any, v: Any, a: Any) -> Array:
        """Equivalent joint efforts ``τ = M q̈ + h`` (5,) [N, N·m, N, N·m, N·m] of a serial motion.

        ``(∂X/∂φ)⁻ᵀ [τ1, τ2]`` and ``τ3..τ5`` are the closed-loop actuator efforts
        (:meth:`hybrid5dof.closed_loop.ClosedLoopRobot.inverse_dynamics`, plus friction).
        """
        q, v, a = fast_triple(q, v, a, _SHAPE, _SHAPE, "a")
        tau = self.equivalent_efforts(q, v, a)
        return tau if self.friction.is_zero else tau + self.friction.torque(v)

    def forward_dynamics(self, q: Any, v: Any, tau: Any) -> Array:
        """Serial accelerations ``q̈ = M⁻¹ (τ − h)`` (5,) for equivalent joint efforts ``tau`` (5,)."""
        q, v, tau = fast_triple(q, v, tau, _SHAPE, _SHAPE, "tau")
        return np.linalg.solve(self.mass_matrix(q), tau - self.nonlinear_effects(q, v))

    def kinetic_energy(self, q: Any, v: Any) -> float:
        """Kinetic energy ½ q̇ᵀ M q̇ of the whole machine [J] (rotor inertia included)."""
        q, v = fast_pair(q, v, _SHAPE, _SHAPE)
        return 0.5 * float(v @ self.mass_matrix(q) @ v)
