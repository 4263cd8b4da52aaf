"""A closed-loop machine seen as a robot in its independent coordinates: :class:`MachineRobot`.

``simulate``, the controllers and the History need a robot: joint names, types and limits, the
dynamics a controller calls (M, C, g, h, inverse and forward dynamics) and the tool pose. For a
:class:`~hybrid5dof.constrained.machine.ClosedLoopMachine` whose independent coordinates are tree
joints (e.g. the five-bar's θ1, θ2), :class:`MachineRobot` offers that surface:

* the dynamics are the machine's reduced ones (``M = Gᵀ M_tree G`` …), so
  ``simulate(view, trajectory, ComputedTorque(view), dt)`` integrates the machine exactly in its
  independent coordinates (the loops stay closed by construction);
* ``simulate(..., closed_loop=True)`` integrates the tree instead, with Pinocchio's constrained
  dynamics and Baumgarte stabilisation (:class:`TreeIntegration`) — a second, independent route;
* the Coriolis matrix comes from the closure's drift by polarisation: ``Ġ(q̇) w`` is bilinear and
  symmetric in (q̇, w) (the columns of ``G`` are ∂q_tree/∂q), so
  ``Ġ(q̇) w = [b(q̇ + w) − b(q̇ − w)] / 4`` with ``b(u) = Ġ(u) u``, and
  ``C = Gᵀ (C_tree G + M_tree Ġ(q̇))`` (Ṁ − 2C skew).

``model`` is a Pinocchio model of the independent joints alone (the other joints locked), for joint
types, names and limits only (its masses are NaN, so a Pinocchio algorithm run on it by mistake
gives NaN, and ``Robot(view.model, …)`` is refused); the tool pose is the tree's, through the
machine's hooks or the tree's forward kinematics at ``tool_frame``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..dynamics import JointFriction, fast_pair, fast_vector
from ..errors import InvalidInput, ModelError, SimulationDiverged, SingularConfiguration
from ..machine import NO_HOOKS, MachineHooks
from ..robot import REFERENCE_FRAMES, prismatic_joints

__all__ = ["MachineRobot", "TreeIntegration"]

Array = NDArray[np.float64]


class TreeIntegration:
    """The machine's tree under constrained dynamics, as ``simulate(closed_loop=True)`` integrates it.

    Implements :class:`hybrid5dof.machine.ClosedLoopModel`: the state is the tree's; the efforts of
    the independent coordinates are the actuators' (the machine is fully actuated at those joints).
    """

    #: Largest distance [rad or m] of the tree's passive joints from the closed form of their θ before
    #: the run is stopped as having left the machine's assembly mode (Baumgarte keeps drift ≪ this).
    MODE_TOLERANCE = 1e-3

    def __init__(self, machine: Any) -> None:
        self._machine = machine
        self.tree_names = [machine.model.names[j] for j in range(1, machine.model.njoints)]
        self._revolute = ~np.array(prismatic_joints(machine.model))

    def tree_state(self, q: Array, v: Array) -> tuple[Array, Array]:
        """Loop-closed ``(q_tree, v_tree)`` of ``q, q̇`` (n,)."""
        q_tree, v_tree, _ = self._machine.tree_state(q, v, np.zeros_like(v))
        return q_tree, v_tree

    def robot_state(self, q_tree: Array, v_tree: Array) -> tuple[Array, Array]:
        """Independent ``(q, q̇)`` of a tree state."""
        return self._machine.to_independent(q_tree, v_tree)

    def accelerations(self, q_tree: Array, v_tree: Array, q: Array, effort: Array) -> tuple[Array, Array]:
        """``(a_tree, q̈)`` under actuator efforts ``effort`` (n,) (friction already subtracted by the plant).

        Raises:
            SingularConfiguration: ``q`` breaks the machine's singularity rule.
            SimulationDiverged: the tree left the machine's assembly mode (it crossed a singularity
                between two samples): its passive joints are off their closed form by > MODE_TOLERANCE.
        """
        closure = self._machine.closure_map
        closure.check_singular(q)
        offset = q_tree - closure.tree_configuration(q)
        offset[self._revolute] = np.angle(np.exp(1j * offset[self._revolute]))  # whole turns are the same pose
        worst = int(np.argmax(np.abs(offset)))
        if abs(offset[worst]) > self.MODE_TOLERANCE:
            raise SimulationDiverged(
                f"the tree of {self._machine.name!r} left the machine's assembly mode at θ = {np.asarray(q).tolist()}: "
                f"joint {self.tree_names[worst]!r} is {offset[worst]:.3g} from the closed form of θ (allowed "
                f"{self.MODE_TOLERANCE:g}); it crossed a singularity between samples")
        a_tree = self._machine.tree_forward_dynamics(q_tree, v_tree, effort)
        return a_tree, a_tree[list(closure.independent)]


class _ViewHooks(MachineHooks):
    """The machine's own hooks, plus the tree's tool poses and the tree integration."""

    def __init__(self, view: MachineRobot, own: MachineHooks) -> None:
        self._view, self._own = view, own
        self.name, self.tool_point_joints = own.name, own.tool_point_joints

    def tool_poses(self, q: Array) -> Array:
        poses = self._own.tool_poses(q)
        return self._view.tree_tool_poses(q) if poses is None else poses

    def tool_points(self, q: Array) -> Array:
        points = self._own.tool_points(q)
        return self.tool_poses(q)[:, :3, 3] if points is None else points

    def history_channels(self, q: Array, v: Array, tau: Array) -> Any:
        return self._own.history_channels(q, v, tau)

    def limit_violations(self, q: Array, times: Array, joint_names: list[str]) -> Any:
        return self._own.limit_violations(q, times, joint_names)

    def feasibility_extras(self, q: Array, v: Array, a: Array, tau: Array, times: Array, joint_names: list[str],
                           *, closed_loop: Any = None) -> Any:
        return self._own.feasibility_extras(q, v, a, tau, times, joint_names, closed_loop=closed_loop)

    def nominal_ratings(self) -> Any:
        return self._own.nominal_ratings()

    def leaves_valid_region(self, q: Array) -> str | None:
        return self._own.leaves_valid_region(q)

    def first_outside_valid_region(self, q: Array) -> tuple[int, str] | None:
        return self._own.first_outside_valid_region(q)

    def display(self) -> Any:
        return self._own.display()

    def closed_loop_model(self) -> Any:
        own = self._own.closed_loop_model()
        return TreeIntegration(self._view.closed) if own is None else own


class MachineRobot:
    """The robot view of a closed-loop machine whose independent coordinates are tree joints.

    Args:
        machine: the :class:`~hybrid5dof.constrained.machine.ClosedLoopMachine` (not imported here: it
            builds its view lazily, :meth:`~hybrid5dof.constrained.machine.ClosedLoopMachine.as_robot`).
        tool_frame: the tree frame that carries the tool (its pose is the History's tool pose).

    Attributes:
        closed: the machine. model: the independent joints' model (types, names, limits only).
        nq, nv: number of independent coordinates. q_lower, q_upper: their limits (nq,) each.
        friction: the machine's joint friction over the independent coordinates.
        machine: hooks for the generic layers. name: the machine's name.

    Raises:
        ModelError: an independent coordinate that is not a tree joint, or an unknown ``tool_frame``.
    """

    def __init__(self, machine: Any, tool_frame: str) -> None:
        tree, names = machine.model, list(machine.joint_names)
        missing = [name for name in names if not tree.existJointName(name)]
        if missing:
            raise ModelError(f"{machine.name}: independent coordinates {missing} are not tree joints "
                             f"(tree joints: {list(tree.names)[1:]}); no robot view")
        if not tree.existFrame(tool_frame):
            frames = [frame.name for frame in tree.frames]
            raise ModelError(f"{machine.name}: unknown tool frame {tool_frame!r}; frames: {frames}")
        if tuple(machine.actuated) != tuple(machine.closure_map.independent):
            raise ModelError(f"{machine.name}: the robot view needs the actuators at the independent coordinates "
                             f"(tree velocity indices {list(machine.closure_map.independent)}), got actuated "
                             f"{list(machine.actuated)}: its efforts would not be the coordinates' efforts")
        self.closed, self.name = machine, machine.name
        self.tool_frame = tool_frame
        # the tree's frame index, kept private: view.model is the reduced model, whose frames differ
        self._tool_frame_id = tree.getFrameId(tool_frame)
        kept = {tree.getJointId(name) for name in names}
        locked = [j for j in range(1, tree.njoints) if j not in kept]
        self.model = pin.buildReducedModel(tree, locked, pin.neutral(tree))  # lock values: frames only, unused
        for j in range(self.model.njoints):  # its dynamics are not the machine's: NaN if ever run, refused by Robot
            body = pin.Inertia.Zero()
            body.mass = math.nan
            self.model.inertias[j] = body
        order = [self.model.getJointId(name) for name in names]
        if order != list(range(1, len(names) + 1)):
            raise ModelError(f"{machine.name}: the independent coordinates {names} are not in tree order")
        self.nq = self.nv = machine.nv
        self.joint_names = names
        self.q_lower = np.array(self.model.lowerPositionLimit, dtype=float)
        self.q_upper = np.array(self.model.upperPositionLimit, dtype=float)
        self.friction = JointFriction.zero(self.nv) if machine.friction is None else machine.friction
        self.machine = _ViewHooks(self, machine.machine or NO_HOOKS)
        self._tree_data = tree.createData()
        self._shape = (self.nv,)

    def __repr__(self) -> str:
        return f"MachineRobot({self.name!r}, joints={self.joint_names})"

    # -- dynamics: the machine's reduced model ---------------------------------------------
    def mass_matrix(self, q: Any) -> Array:
        """``M(q) = Gᵀ M_tree G`` (n×n)."""
        return self.closed.mass_matrix(q)

    def gravity(self, q: Any) -> Array:
        """``g(q) = Gᵀ g_tree`` (n,)."""
        return self.closed.gravity(q)

    def nonlinear_effects(self, q: Any, v: Any) -> Array:
        """``h(q, q̇) = C q̇ + g + τ_f`` (n,)."""
        return self.closed.nonlinear_effects(q, v)

    def inverse_dynamics(self, q: Any, v: Any, a: Any) -> Array:
        """Actuator efforts τ (n,) of the motion (friction included)."""
        return self.closed.inverse_dynamics(q, v, a)

    def forward_dynamics(self, q: Any, v: Any, tau: Any) -> Array:
        """``q̈`` (n,) under actuator efforts ``tau`` (n,) (friction included)."""
        return self.closed.forward_dynamics(q, v, tau)

    def kinetic_energy(self, q: Any, v: Any) -> float:
        """½ q̇ᵀ M q̇ [J]."""
        return self.closed.kinetic_energy(q, v)

    def potential_energy(self, q: Any) -> float:
        """Gravitational potential energy [J]."""
        return self.closed.potential_energy(q)

    def coriolis_matrix(self, q: Any, v: Any) -> Array:
        """``C(q, q̇) = Gᵀ (C_tree G + M_tree Ġ)`` (n×n), ``Ġ`` by polarisation of the closure drift."""
        q, v = fast_pair(q, v, self._shape, self._shape)
        closure, tree, data = self.closed.closure_map, self.closed.model, self._tree_data
        self.closed.closure_map.check_singular(q)
        zero = np.zeros(self.nv)
        q_tree, _, _, G = closure.motion_and_map(q, zero, zero)
        G_dot = np.column_stack([(closure.velocity_bias(q, v + e) - closure.velocity_bias(q, v - e)) / 4.0
                                 for e in np.eye(self.nv)])
        C_tree = np.array(pin.computeCoriolisMatrix(tree, data, q_tree, G @ v))
        M_tree = pin.crba(tree, data, q_tree)
        return G.T @ (C_tree @ G + M_tree @ G_dot)

    # -- checks and the tool ---------------------------------------------------------------
    def check_q(self, q: Any, name: str = "q") -> Array:
        """``q`` as a finite array (nq,) or :class:`~hybrid5dof.errors.InvalidInput`."""
        return fast_vector(q, self._shape, name)

    def check_v(self, v: Any, name: str = "v") -> Array:
        """``v`` as a finite array (nv,) or :class:`~hybrid5dof.errors.InvalidInput`."""
        return fast_vector(v, self._shape, name)

    def fk(self, q: Any) -> pin.SE3:
        """Tool pose (base frame) at independent coordinates ``q`` (n,), a copy.

        Raises:
            SingularConfiguration: ``q`` breaks the machine's singularity rule.
        """
        q = self.check_q(q)
        self.closed.closure_map.check_singular(q)
        return pin.SE3(self.machine.tool_poses(q[None, :])[0])

    def tree_tool_poses(self, q: Array) -> Array:
        """Tool poses (N, 4, 4) at independent coordinates ``q`` (N, n): the tree's forward kinematics.

        A row the machine's singularity rule refuses has no closed configuration: its pose is NaN
        (a reference knowingly run outside the valid region, ``allow_limit_violations=True``).
        """
        tree, data = self.closed.model, self._tree_data
        out = np.full((len(q), 4, 4), np.nan)
        for k, qk in enumerate(np.asarray(q, dtype=float)):
            try:
                q_tree = self.closed.tree_configuration(fast_vector(qk, self._shape, "q"))
            except SingularConfiguration:
                continue
            pin.framesForwardKinematics(tree, data, q_tree)
            out[k] = data.oMf[self._tool_frame_id].homogeneous
        return out

    def jacobian(self, q: Any, reference: str = "local_world_aligned", frame: str | None = None) -> Array:
        """Geometric Jacobian (6, n) of a tree frame (the tool by default) in the independent coordinates.

        ``J = J_tree G``: the tree's frame Jacobian (Pinocchio's ``reference`` meanings, as
        :meth:`hybrid5dof.Robot.jacobian`) times the velocity map.
        """
        if reference not in REFERENCE_FRAMES:
            raise InvalidInput(f"reference must be one of {sorted(REFERENCE_FRAMES)}, got {reference!r}")
        tree, data = self.closed.model, self._tree_data
        if frame is not None and not tree.existFrame(frame):
            raise InvalidInput(f"unknown frame {frame!r}; valid frames: {sorted({f.name for f in tree.frames})}")
        q = self.check_q(q)
        self.closed.closure_map.check_singular(q)
        zero = np.zeros(self.nv)
        q_tree, _, _, G = self.closed.closure_map.motion_and_map(q, zero, zero)  # one configuration solve
        frame_id = self._tool_frame_id if frame is None else tree.getFrameId(frame)
        return np.array(pin.computeFrameJacobian(tree, data, q_tree, frame_id, REFERENCE_FRAMES[reference])) @ G

