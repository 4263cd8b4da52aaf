"""The whole machine with its parallel pair closed: :class:`ClosedLoopRobot`, :func:`load_closed_loop`.

The machine is data for the generic core :mod:`hybrid5dof.constrained` (:attr:`ClosedLoopRobot.core`):
the 11-joint tree (order :data:`~.loop_kinematics.TREE_JOINTS`), two CONTACT_6D closures between the
markers ``loop_i_nut_side`` / ``loop_i_rod_side``, the motors' joints ``u = [X1, X2, φ3, φ4, φ5]``
(efforts ``[F1, F2, τ3, τ4, τ5]``, N, N, N, N·m, N·m) and the independent coordinates φ1..φ5
(:class:`~.loop_kinematics.HybridClosureMap`, closed form).

* :meth:`~ClosedLoopRobot.forward_dynamics` ``(q, q̇, efforts) → q̈`` and :meth:`~ClosedLoopRobot.inverse_dynamics`
  ``(q, q̇, q̈) → efforts`` (RNEA on the tree projected by virtual work, ``efforts = Sᵀ τ_tree``) take
  the same serial coordinates (5,) and invert each other (friction included).
* :meth:`~ClosedLoopRobot.tree_forward_dynamics`: the tree-level constrained solve a plant integrates
  (Pinocchio's ``constraintDynamics``, Baumgarte-stabilised, 11-vectors), refused beyond its |φ2|
  accuracy bound (:data:`TREE_FD_MAX_PHI2`).
* :meth:`~ClosedLoopRobot.serial_model`: the ``Robot``-like surface controllers use (M, C, g, h, ID, FD).

>>> loop = load_closed_loop()
>>> loop.inverse_dynamics([0.5, 0.1, 0.6, 0, 0], [0] * 5, [0] * 5).shape
(5,)
>>> q = [0.5, 0.1, 0.6, 0, 0]
>>> loop.forward_dynamics(q, [0] * 5, loop.inverse_dynamics(q, [0] * 5, [1] * 5)).round(9)
array([1., 1., 1., 1., 1.])
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..._checks import as_vector
from ...constrained import ClosedLoopMachine, ClosureResidual, ConstrainedTree, solver_settings
from ...dynamics import JointFriction, fast_triple, fast_vector
from ...errors import InvalidInput, JointLimitViolation
from . import loop_kinematics as lk
from .loop_dynamics import (
    TREE_FD_MAX_PHI2,
    TREE_FD_MAX_PHI2_MASSLESS_LEGS,
    TREE_FD_RELATIVE_ACCURACY,
    ConstraintForces,
    build_loop_model,
    check_tree_fd_bound,
    constraint_jacobian,
    selection_matrix,
    tree_fd_bound,
)
from .loop_serial import SerialLoopDynamics, check_serial_mass_matrix
from .parallel import screw_forces
from .params import REFERENCE, Params

__all__ = [
    "TREE_FD_MAX_PHI2",
    "TREE_FD_MAX_PHI2_MASSLESS_LEGS",
    "TREE_FD_RELATIVE_ACCURACY",
    "ClosedLoopRobot",
    "ClosureResidual",
    "ConstraintForces",
    "LoopState",
    "load_closed_loop",
]

Array = NDArray[np.float64]
_TREE_SHAPE, _SERIAL_SHAPE, _EFFORT_SHAPE = (11,), (5,), (5,)
_ACTUATED = list(lk.ACTUATED_INDEX)
_X1, _X2 = lk.TREE_JOINTS.index("X1"), lk.TREE_JOINTS.index("X2")

class LoopState(NamedTuple):
    """A loop-consistent state from the actuator motion (every tree joint's value and rates).

    Attributes:
        q_tree, v_tree, a_tree: tree configuration, velocity, acceleration, shape (11,) each.
        q, v, a: the equivalent serial chain's ``[φ1..φ5]`` and rates, shape (5,) each.
    """

    q_tree: Array
    v_tree: Array
    a_tree: Array
    q: Array
    v: Array
    a: Array

    def joint(self, name: str) -> tuple[float, float, float]:
        """(position, velocity, acceleration) of tree joint ``name`` (SI)."""
        if name not in lk.TREE_JOINTS:
            raise InvalidInput(f"unknown tree joint {name!r}; valid joints: {list(lk.TREE_JOINTS)}")
        i = lk.TREE_JOINTS.index(name)
        return float(self.q_tree[i]), float(self.v_tree[i]), float(self.a_tree[i])


class ClosedLoopRobot:
    """The whole machine as a constrained tree. Build it with :func:`load_closed_loop`.

    Attributes:
        params: the parameter set.
        core: the machine in the generic core (:class:`~hybrid5dof.constrained.ClosedLoopMachine`):
            reduced M, h, g, forward and inverse dynamics in φ1..φ5.
        tree_fd_max_phi2: the |φ2| bound [rad] of :meth:`tree_forward_dynamics`.
        model, data: Pinocchio tree (nq = nv = 11) and its data.
        constraint_models, constraint_datas: the two CONTACT_6D closures (``pin.RigidConstraintModel``).
        closures: the same as data (:data:`~.loop_dynamics.LOOP_CLOSURES`).
        prox: ``pin.ProximalSettings`` of the forward-dynamics solve.
        B: actuation matrix (11×5), ``τ_tree = B · efforts``.
    """

    joint_names = lk.TREE_JOINTS
    actuated_joints = lk.ACTUATED_JOINTS
    passive_joints = lk.PASSIVE_JOINTS

    def __init__(self, loop: ConstrainedTree, params: Params) -> None:
        self._loop = loop
        self.core = ClosedLoopMachine(
            loop, lk.HybridClosureMap(params), lk.ACTUATED_INDEX, name="hybrid5dof",
            friction=JointFriction.from_params(params),
        )
        self.tree_fd_max_phi2 = tree_fd_bound(loop)
        self.params = params
        self.model, self.data, self.closures, self.prox = loop.model, loop.data, loop.closures, loop.prox
        self.constraint_models, self.constraint_datas = loop.constraint_models, loop.constraint_datas
        self.B = selection_matrix()
        self._serial_model: SerialLoopDynamics | None = None

    def __repr__(self) -> str:
        return f"ClosedLoopRobot(nq_tree=11, actuated={list(self.actuated_joints)})"

    # -- checks --------------------------------------------------------------------------
    def _check_tree(self, q_tree: Any, check_limits: bool) -> Array:
        q = fast_vector(q_tree, _TREE_SHAPE, "q_tree")
        if check_limits:
            lk.check_serial_limits(q[None, 6:], self.params)
            x_min, x_max = self.params.screw_stroke
            for name, x in (("X1", float(q[_X1])), ("X2", float(q[_X2]))):
                if not x_min <= x <= x_max:
                    raise JointLimitViolation(
                        f"{name} = {x!r} m is outside the screw stroke [{x_min:.6g}, {x_max:.6g}] m; "
                        "pass check_limits=False to allow it"
                    )
        return q

    # -- kinematics ----------------------------------------------------------------------
    def tree_configuration(self, q_serial: Any, *, check_limits: bool = True) -> Array:
        """Loop-closed tree configuration (11,) or (N, 11) of serial ``q`` (5,) or (N, 5)."""
        return lk.tree_configuration(q_serial, self.params, check_limits=check_limits)

    def tree_state(self, q: Any, v: Any, a: Any, *, check_limits: bool = True) -> tuple[Array, Array, Array]:
        """``(q_tree, v_tree, a_tree)`` (11,) each of a serial motion ``q, v, a`` (5,) each (SPEC §2)."""
        return lk.tree_state(q, v, a, self.params, check_limits=check_limits)

    def from_actuators(
        self, X1: Any, X2: Any, phi3: Any, phi4: Any, phi5: Any,
        u_dot: Any = None, u_ddot: Any = None, *, check_limits: bool = True,
    ) -> LoopState:
        """Every joint's value, velocity and acceleration from the actuator motion.

        Args:
            X1, X2: nut positions along −y0 [m]; phi3 [m], phi4, phi5 [rad].
            u_dot: actuator rates ``[Ẋ1, Ẋ2, φ̇3, φ̇4, φ̇5]`` (5,); zero when ``None``.
            u_ddot: actuator accelerations (5,); zero when ``None``.
            check_limits: refuse positions outside the screw strokes or joint limits.
        """
        q = lk.actuator_configuration(X1, X2, phi3, phi4, phi5, self.params, check_limits=check_limits)
        ud = np.zeros(5) if u_dot is None else as_vector(u_dot, 5, "u_dot")
        udd = np.zeros(5) if u_ddot is None else as_vector(u_ddot, 5, "u_ddot")
        S = lk.actuator_velocity_map(q, self.params)
        v_tree = S @ ud
        a_tree = S @ udd + lk.actuator_velocity_bias(q, ud, self.params)
        q_tree = lk.tree_configuration(q, self.params, check_limits=False)
        return LoopState(q_tree, v_tree, a_tree, q, v_tree[6:].copy(), a_tree[6:].copy())

    def velocity_map(self, q: Any, *, check_limits: bool = True) -> Array:
        """``S(q)`` (11×5) with ``v_tree = S u̇`` at serial configuration ``q`` (5,)."""
        q = self._check_serial(q, check_limits)
        return lk.actuator_velocity_map(q, self.params)

    def velocity_map_bias(self, q: Any, u_dot: Any, *, check_limits: bool = True) -> Array:
        """``Ṡ u̇`` (11,) so that ``a_tree = S ü + Ṡ u̇`` [m/s², rad/s²]."""
        q = self._check_serial(q, check_limits)
        return lk.actuator_velocity_bias(q, as_vector(u_dot, 5, "u_dot"), self.params)

    def actuator_rates(self, q: Any, v: Any, *, check_limits: bool = True) -> Array:
        """``[Ẋ1, Ẋ2, φ̇3, φ̇4, φ̇5]`` (5,) of a serial state ``q, v`` (5,) each."""
        q = self._check_serial(q, check_limits)
        return lk.actuator_rates(q, as_vector(v, 5, "v"), self.params)

    def _check_serial(self, q: Any, check_limits: bool) -> Array:
        q = as_vector(q, 5, "q")
        lk.check_not_singular(q[None, :])
        if check_limits:
            lk.check_serial_limits(q[None, :], self.params)
        return q

    def _check_motion(self, q: Any, v: Any, third: Any, name: str, check_limits: bool) -> tuple[Array, Array, Array]:
        """Serial ``q, v`` and a third (5,) vector (``a`` or efforts) checked, the joint limits too if asked."""
        q, v, third = fast_triple(q, v, third, _SERIAL_SHAPE, _SERIAL_SHAPE, name)
        if check_limits:
            lk.check_serial_limits(q[None, :], self.params)
        return q, v, third

    def closure_residual(self, q_tree: Any) -> ClosureResidual:
        """Distance [m] and angle [rad] between the two marker frames of each leg, shape (2,) each.

        Computed from Pinocchio's frame placements (independent of the closed-form loop
        formulas): the relative placement ``M = oMnutᵀ·oMrod``, position ``‖M.p‖``, angle
        ``‖log3(M.R)‖``.
        """
        return self._loop.residuals(as_vector(q_tree, 11, "q_tree"))

    def to_serial(self, q_tree: Any, v_tree: Any) -> tuple[Array, Array]:
        """``(q, v)`` (5,) each of the equivalent serial chain: the φ1..φ5 joints of the tree."""
        return as_vector(q_tree, 11, "q_tree")[6:].copy(), as_vector(v_tree, 11, "v_tree")[6:].copy()

    def constraint_jacobian(self, q_tree: Any) -> Array:
        """Stacked closure Jacobian ``Jc`` (12×11), LOCAL frames of the nut-side markers."""
        return constraint_jacobian(self._loop, as_vector(q_tree, 11, "q_tree"))

    # -- dynamics ------------------------------------------------------------------------
    def _check_tree_fd(self, q_tree: Any, check_limits: bool) -> Array:
        q = self._check_tree(q_tree, check_limits)
        check_tree_fd_bound(float(q[7]), self.tree_fd_max_phi2)
        return q

    def constrained_dynamics(
        self, q_tree: Any, v_tree: Any, efforts: Any, *, check_limits: bool = True
    ) -> tuple[Array, Array]:
        """Tree accelerations ``a_tree`` (11,) and closure wrenches λ (12,) for actuator efforts.

        Args:
            q_tree: tree configuration (11,).
            v_tree: tree velocity (11,).
            efforts: ``[F1, F2, τ3, τ4, τ5]`` (N, N, N, N·m, N·m).
            check_limits: refuse states outside the joint limits or screw strokes.

        Raises:
            InvalidInput: wrong shape, NaN or inf in an argument.
            JointLimitViolation: out of range (unless ``check_limits=False``).
            SingularConfiguration: ``|φ2|`` beyond :attr:`tree_fd_max_phi2` (also with
                ``check_limits=False``): the solve would not meet its accuracy bound there.
            SimulationDiverged: the constrained solver returned a non-finite acceleration
                (the message names the state).
        """
        a = self.tree_forward_dynamics(q_tree, v_tree, efforts, check_limits=check_limits)
        return a, np.array(self._loop.fd_data.lambda_c)

    def tree_forward_dynamics(self, q_tree: Any, v_tree: Any, efforts: Any, *, check_limits: bool = True) -> Array:
        """Constrained tree accelerations ``a_tree`` (11,) for actuator efforts (5,): what a plant integrates.

        Same arguments and errors as :meth:`constrained_dynamics`, without copying λ out. The
        tree is frictionless: ``efforts`` are net of the joint friction of ``params`` (the
        simulator subtracts it).

        Accuracy: relative error ≤ :data:`TREE_FD_RELATIVE_ACCURACY` for ``|φ2| ≤``
        :attr:`tree_fd_max_phi2` (85°; 75° with massless legs, ``nut_block_mass = 0``, whose
        fictitious-inertia refinement converges slowly near the singularity); beyond it the call
        is refused with :class:`SingularConfiguration` naming the angle and the bound.
        """
        q = self._check_tree_fd(q_tree, check_limits)
        v = fast_vector(v_tree, _TREE_SHAPE, "v_tree")
        tau = np.zeros(11)
        tau[_ACTUATED] = fast_vector(efforts, _EFFORT_SHAPE, "efforts")  # B · efforts without the matmul
        return self._loop.accelerations(q, v, tau)

    def forward_dynamics(self, q: Any, v: Any, efforts: Any, *, check_limits: bool = True) -> Array:
        """Serial accelerations ``q̈ = [φ̈1..φ̈5]`` (5,) for actuator efforts ``[F1, F2, τ3, τ4, τ5]`` (5,).

        The inverse of :meth:`inverse_dynamics` (the same coordinates, the serial joint friction of
        ``params`` included): the reduced dynamics ``M q̈ + h = Gᵀ B efforts`` with
        ``M = Gᵀ M_tree G`` of the generic core. Exact up to the singularity (|φ2| < 89.9°; measured
        relative error of FD ∘ ID ≤ 2e-13 at 89.5° with the reference masses, ≤ 4e-12 with massless legs).

        Args:
            q: ``[φ1..φ5]`` (5,) [m, rad, m, rad, rad]; v: its rates (5,).
            efforts: ``[F1, F2, τ3, τ4, τ5]`` (N, N, N, N·m, N·m).
            check_limits: refuse ``q`` outside the joint limits or screw strokes.

        Raises:
            InvalidInput: wrong shape, NaN or inf.
            JointLimitViolation: out of range (unless ``check_limits=False``).
            SingularConfiguration: ``|φ2| ≥ 89.9°`` (also with ``check_limits=False``).
        """
        q, v, tau = self._check_motion(q, v, efforts, "efforts", check_limits)
        return self.core.forward_dynamics(q, v, tau)

    def tree_inverse_dynamics(self, q: Any, v: Any, a: Any, *, check_limits: bool = True) -> Array:
        """RNEA efforts of every tree joint (11,) at the loop-consistent motion of serial ``q, v, a``."""
        q_tree, v_tree, a_tree = lk.tree_state(q, v, a, self.params, check_limits=check_limits)
        return self._loop.inverse_dynamics_tree(q_tree, v_tree, a_tree)

    def inverse_dynamics(self, q: Any, v: Any, a: Any, *, check_limits: bool = True) -> Array:
        """Actuator efforts ``[F1, F2, τ3, τ4, τ5]`` (5,) for a serial motion (SPEC §7).

        Includes the serial joint friction of ``params`` (``viscous_friction``,
        ``coulomb_friction``), mapped by virtual work like the rest: these are the efforts the
        motors deliver on the plant of ``simulate(..., closed_loop=True)``, which applies that
        friction. (:meth:`forward_dynamics` is the frictionless tree's response to net efforts.)

        Args:
            q: ``[φ1..φ5]`` (5,) [m, rad, m, rad, rad]; v, a: its first and second derivatives.
            check_limits: refuse ``q`` outside the joint limits or screw strokes.

        Raises:
            InvalidInput: wrong shape, NaN or inf.
            JointLimitViolation: out of range (unless ``check_limits=False``).
            SingularConfiguration: ``|φ2| ≥ 89.9°`` (also with ``check_limits=False``).
        """
        q, v, a = self._check_motion(q, v, a, "a", check_limits)
        # efforts = Sᵀ τ_tree = Dᵀ (Gᵀ τ_tree), D = blockdiag((∂X/∂φ)⁻¹, I3): virtual work on Gᵀ τ_tree
        view = self.serial_model()
        efforts = view.equivalent_efforts(q, v, a)
        if not view.friction.is_zero:  # the serial joints' friction, which the motors overcome too
            efforts += view.friction.torque(v)
        efforts[0], efforts[1] = screw_forces(float(q[1]), float(efforts[0]), float(efforts[1]), self.params.L3)
        return efforts

    def constraint_forces(self, q: Any, v: Any, a: Any, *, check_limits: bool = True) -> ConstraintForces:
        """Closure wrenches of the inverse-dynamics solution (least squares of ``Jcᵀ λ = τ_tree − B·efforts``).

        The planar loop makes the 6D closures redundant: out-of-plane components are not
        determined by the dynamics; the minimum-norm λ is returned (they come out zero).
        """
        q_tree, v_tree, a_tree = lk.tree_state(q, v, a, self.params, check_limits=check_limits)
        tau_tree = self._loop.inverse_dynamics_tree(q_tree, v_tree, a_tree)
        efforts = lk.actuator_velocity_map(np.asarray(q_tree[6:]), self.params).T @ tau_tree
        rhs = tau_tree - self.B @ efforts
        Jc = constraint_jacobian(self._loop, q_tree)
        wrenches = np.linalg.lstsq(Jc.T, rhs, rcond=None)[0]
        return ConstraintForces(wrenches, float(np.linalg.norm(Jc.T @ wrenches - rhs)))

    def serial_model(self) -> SerialLoopDynamics:
        """This machine's exact dynamics in the serial coordinates ``[φ1..φ5]``, for controllers.

        ``ComputedTorque(loop.serial_model())`` drives ``simulate(..., closed_loop=True)`` with
        the exact model (see :class:`~hybrid5dof.loop_serial.SerialLoopDynamics`). One
        object per loop, built on first use.
        """
        if self._serial_model is None:
            self._serial_model = SerialLoopDynamics(self._loop, self.params)
        return self._serial_model

    # -- energy --------------------------------------------------------------------------
    def kinetic_energy(self, q_tree: Any, v_tree: Any) -> float:
        """Kinetic energy [J] of a tree state (11,) each, armature excluded (``core.kinetic_energy``: in φ1..φ5)."""
        q = as_vector(q_tree, 11, "q_tree")
        return float(pin.computeKineticEnergy(self.model, self.data, q, as_vector(v_tree, 11, "v_tree")))

    def potential_energy(self, q_tree: Any) -> float:
        """Gravitational potential energy of the tree (J), zero at z0 = 0."""
        return float(pin.computePotentialEnergy(self.model, self.data, as_vector(q_tree, 11, "q_tree")))


def load_closed_loop(
    params: Params | None = None,
    *,
    baumgarte: tuple[float, float] = (100.0, 20.0),
    accuracy: float = 1e-12,
    mu: float = 1e-5,
    max_iter: int = 5,
    refinements: int | None = None,
) -> ClosedLoopRobot:
    """Build the closed-loop model of the whole machine.

    Args:
        params: parameter set (SPEC §3); the reference set when ``None``.
        baumgarte: (Kp [1/s²], Kd [1/s]) of the closure stabilisation, both ≥ 0.
        accuracy: proximal-solver accuracy (> 0).
        mu: proximal regularisation (> 0, required: the 6D closures of a planar loop are redundant).
        max_iter: proximal iterations (≥ 1).
        refinements: fictitious-inertia refinements per forward-dynamics call (≥ 0); ``None``
            picks 1 or 3 from the massless joints (see :mod:`hybrid5dof.loop_dynamics`).

    Raises:
        InvalidInput: a bad ``params`` type or solver setting.
        InvalidParameters: a joint moves no inertia (singular mass matrix in serial coordinates).
        ModelError: the description lacks the loop joints or marker frames.
    """
    p = REFERENCE if params is None else params
    if not isinstance(p, Params):
        raise InvalidInput(f"params must be a hybrid5dof.Params, got {type(p).__name__}")
    loop = build_loop_model(p, **solver_settings(baumgarte, accuracy, mu, max_iter, refinements)._asdict())
    robot = ClosedLoopRobot(loop, p)
    check_serial_mass_matrix(robot.serial_model())
    return robot
