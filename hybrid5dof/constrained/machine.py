"""A closed-loop machine in its independent coordinates: :class:`ClosedLoopMachine`.

Data: a :class:`~hybrid5dof.constrained.tree.ConstrainedTree` (the tree and its closures), a
:class:`~hybrid5dof.constrained.closure_map.ClosureMap` (independent coordinates ``q`` (n,), the
velocity map ``G`` and its bias), and the actuated joints (tree velocity indices, ``τ_tree = B τ``).
The closures are holonomic, so the machine is an n-DOF system (Lagrange–d'Alembert on ``v_tree = G q̇``):

    M(q) = Gᵀ M_tree G,   h(q, q̇) = Gᵀ RNEA_tree(q_tree, G q̇, Ġ q̇) + τ_f(q̇),   g(q) = Gᵀ g_tree,
    M(q) q̈ + h(q, q̇) = Gᵀ B τ.

:meth:`ClosedLoopMachine.inverse_dynamics` ``(q, q̇, q̈) → τ`` (at the actuated joints) and
:meth:`~ClosedLoopMachine.forward_dynamics` ``(q, q̇, τ) → q̈`` use the same coordinates, so
``forward_dynamics(q, v, inverse_dynamics(q, v, a)) == a``. The tree-level constrained solve that a
plant integrates (tree state, Baumgarte-stabilised) is :meth:`~ClosedLoopMachine.tree_forward_dynamics`.
Every configuration goes through the closure map's singularity rule first.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..dynamics import JointFriction, fast_pair, fast_triple, fast_vector
from ..errors import ModelError
from .closure_map import ClosureMap
from .closures import ClosureResidual
from .tree import ConstrainedTree

__all__ = ["ClosedLoopMachine"]

Array = NDArray[np.float64]


class ClosedLoopMachine:
    """A closed-loop machine: tree + closures + independent coordinates + actuated joints.

    Args:
        tree: the constrained tree.
        closure_map: the machine's independent coordinates (and its singularity rule).
        actuated: tree velocity index of each actuated joint; as many as independent coordinates.
        name: the machine's name.
        friction: joint friction over the independent coordinates (none when ``None``).
        hooks: the machine's :class:`hybrid5dof.machine.MachineHooks` (``None``: none).
        params: the machine's parameter set (kept as :attr:`params`; the core never reads it).
        tool_frame: the tree frame carrying the tool, for :meth:`as_robot` (``None``: no robot view).

    Attributes:
        nq, nv: number of independent coordinates. B: actuation matrix (nv_tree×n_actuated).
        model, data: the physical tree and its data.

    Raises:
        ModelError: the number of actuated joints differs from the number of independent coordinates.
    """

    def __init__(
        self, tree: ConstrainedTree, closure_map: ClosureMap, actuated: tuple[int, ...], *, name: str,
        friction: JointFriction | None = None, hooks: Any = None, params: Any = None, tool_frame: str | None = None,
    ) -> None:
        if len(actuated) != closure_map.n:
            raise ModelError(f"{name}: {len(actuated)} actuated joints for {closure_map.n} independent coordinates; "
                             "only fully actuated machines are supported")
        self._tree = tree
        self.closure_map = closure_map
        self.actuated = tuple(actuated)
        self.name = name
        self.machine = hooks
        self.params = params
        self.tool_frame = tool_frame
        self._robot: Any = None
        self.nq = self.nv = closure_map.n
        self.model, self.data = tree.model, tree.data
        self.B = np.zeros((tree.model.nv, len(actuated)))
        self.B[list(actuated), range(len(actuated))] = 1.0
        self.friction = None if friction is None or friction.is_zero else friction
        self._shape = (self.nv,)
        self._tree_shape = (tree.model.nv,)

    def __repr__(self) -> str:
        return f"ClosedLoopMachine({self.name!r}, n={self.nv}, nv_tree={self.model.nv})"

    @property
    def joint_names(self) -> list[str]:
        """Names of the independent coordinates (a list, like :attr:`hybrid5dof.Robot.joint_names`)."""
        return list(self.closure_map.names)

    def as_robot(self) -> Any:
        """This machine as a robot in its independent coordinates, for ``simulate`` and the controllers.

        A :class:`~hybrid5dof.constrained.robot_view.MachineRobot`, built once; e.g.
        ``simulate(bar.as_robot(), trajectory, ComputedTorque(bar.as_robot()), 1e-3)``.

        Raises:
            ModelError: the machine names no tool frame, or its coordinates are not tree joints.
        """
        if self._robot is None:
            if self.tool_frame is None:
                raise ModelError(f"{self.name}: no tool_frame was given to the machine, so it has no robot view")
            from .robot_view import MachineRobot  # the view imports this module

            self._robot = MachineRobot(self, self.tool_frame)
        return self._robot

    @property
    def tree(self) -> ConstrainedTree:
        """The constrained tree (model, closures, tree-level solvers)."""
        return self._tree

    # -- kinematics ----------------------------------------------------------------------
    def tree_configuration(self, q: Any) -> Array:
        """Loop-closed tree configuration (nq_tree,) at independent coordinates ``q`` (n,)."""
        q = fast_vector(q, self._shape, "q")
        self.closure_map.check_singular(q)
        return self.closure_map.tree_configuration(q)

    def tree_state(self, q: Any, v: Any, a: Any) -> tuple[Array, Array, Array]:
        """``(q_tree, v_tree, a_tree)`` of a motion in independent coordinates (each (n,))."""
        q, v, a = fast_triple(q, v, a, self._shape, self._shape, "a")
        self.closure_map.check_singular(q)
        return self.closure_map.tree_motion(q, v, a)

    def velocity_map(self, q: Any) -> Array:
        """``G(q)`` (nv_tree×n) with ``v_tree = G q̇``."""
        q = fast_vector(q, self._shape, "q")
        self.closure_map.check_singular(q)
        return self.closure_map.velocity_map(q)

    def to_independent(self, q_tree: Any, v_tree: Any) -> tuple[Array, Array]:
        """Independent ``(q, q̇)`` (n,) each, read from a tree state."""
        q_tree, v_tree = fast_pair(q_tree, v_tree, (self.model.nq,), self._tree_shape)
        return self.closure_map.independent_state(q_tree, v_tree)

    # -- reduced dynamics in independent coordinates --------------------------------------
    def _configuration(self, q: Array) -> tuple[Array, Array]:
        self.closure_map.check_singular(q)
        return self.closure_map.tree_configuration(q), self.closure_map.velocity_map(q)

    def _generalised(self, q: Array, v: Array, a: Array) -> tuple[Array, Array, Array]:
        """``(Gᵀ RNEA_tree (n,), G (nv_tree×n), q_tree)`` at the loop-consistent motion, without friction."""
        self.closure_map.check_singular(q)
        q_tree, v_tree, a_tree, G = self.closure_map.motion_and_map(q, v, a)
        return G.T @ pin.rnea(self.model, self.data, q_tree, v_tree, a_tree), G, q_tree

    def _friction(self, v: Array) -> Array | float:
        return 0.0 if self.friction is None else self.friction.torque(v)

    def mass_matrix(self, q: Any) -> Array:
        """``M(q) = Gᵀ M_tree G`` (n×n, symmetric positive definite)."""
        q_tree, G = self._configuration(fast_vector(q, self._shape, "q"))
        M = G.T @ pin.crba(self.model, self.data, q_tree) @ G
        return 0.5 * (M + M.T)

    def nonlinear_effects(self, q: Any, v: Any) -> Array:
        """``h(q, q̇) = C q̇ + g + τ_f`` (n,), so that ``M q̈ + h = Gᵀ B τ``."""
        q, v = fast_pair(q, v, self._shape, self._shape)
        return self._generalised(q, v, np.zeros(self.nv))[0] + self._friction(v)

    def gravity(self, q: Any) -> Array:
        """``g(q) = Gᵀ g_tree`` (n,): the generalised efforts that hold the machine still."""
        q_tree, G = self._configuration(fast_vector(q, self._shape, "q"))
        return G.T @ pin.computeGeneralizedGravity(self.model, self.data, q_tree)

    def actuation_map(self, q: Any) -> Array:
        """``Gᵀ B`` (n×n): the generalised efforts of unit actuator efforts."""
        _, G = self._configuration(fast_vector(q, self._shape, "q"))
        return G[list(self.actuated), :].T

    def inverse_dynamics(self, q: Any, v: Any, a: Any) -> Array:
        """Actuator efforts τ (n,) [N or N·m, along each actuated joint] for the motion ``q, q̇, q̈`` (n,) each."""
        q, v, a = fast_triple(q, v, a, self._shape, self._shape, "a")
        generalised, G, _ = self._generalised(q, v, a)
        return np.linalg.solve(G[list(self.actuated), :].T, generalised + self._friction(v))

    def forward_dynamics(self, q: Any, v: Any, tau: Any) -> Array:
        """Accelerations ``q̈`` (n,) for actuator efforts ``tau`` (n,): ``M⁻¹ (Gᵀ B τ − h)``."""
        q, v, tau = fast_triple(q, v, tau, self._shape, self._shape, "tau")
        h, G, q_tree = self._generalised(q, v, np.zeros(self.nv))
        M = G.T @ pin.crba(self.model, self.data, q_tree) @ G
        return np.linalg.solve(0.5 * (M + M.T), G[list(self.actuated), :].T @ tau - h - self._friction(v))

    def kinetic_energy(self, q: Any, v: Any) -> float:
        """Kinetic energy ½ q̇ᵀ M q̇ [J] (armature included)."""
        q, v = fast_pair(q, v, self._shape, self._shape)
        return 0.5 * float(v @ self.mass_matrix(q) @ v)

    def potential_energy(self, q: Any) -> float:
        """Gravitational potential energy [J], zero at the world origin's height."""
        q_tree, _ = self._configuration(fast_vector(q, self._shape, "q"))
        return float(pin.computePotentialEnergy(self.model, self.data, q_tree))

    # -- tree level (what a plant integrates) ---------------------------------------------
    def tree_forward_dynamics(self, q_tree: Any, v_tree: Any, tau: Any) -> Array:
        """Constrained tree accelerations ``a_tree`` (nv_tree,) for actuator efforts ``tau`` (n,).

        Pinocchio's ``constraintDynamics`` with Baumgarte stabilisation on the tree state (no
        singularity rule: the tree state need not be exactly closed). Frictionless.
        """
        q_tree, v_tree = fast_pair(q_tree, v_tree, (self.model.nq,), self._tree_shape)
        return self._tree.accelerations(q_tree, v_tree, self.B @ fast_vector(tau, self._shape, "tau"))

    def constrained_dynamics(self, q_tree: Any, v_tree: Any, tau: Any) -> tuple[Array, Array]:
        """:meth:`tree_forward_dynamics` and the closure forces λ (LOCAL frames of each ``frame_a``)."""
        q_tree, v_tree = fast_pair(q_tree, v_tree, (self.model.nq,), self._tree_shape)
        return self._tree.forward_dynamics(q_tree, v_tree, self.B @ fast_vector(tau, self._shape, "tau"))

    def closure_residual(self, q_tree: Any) -> ClosureResidual:
        """``(distances [m], angles [rad])`` of each closure at tree configuration ``q_tree``."""
        return self._tree.residuals(fast_vector(q_tree, (self.model.nq,), "q_tree"))
