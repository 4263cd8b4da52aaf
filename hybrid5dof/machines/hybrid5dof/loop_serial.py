"""The closed-loop machine's exact dynamics in the serial coordinates ``q = [φ1..φ5]``.

:class:`SerialLoopDynamics` offers the dynamics surface the controllers call on their model,
so ``ComputedTorque(load_closed_loop().serial_model())`` is computed torque with the exact
machine model (nuts, blocks and sliders included).
"""

from __future__ import annotations

from functools import cached_property
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ...dynamics import JointFriction, fast_pair, fast_triple, fast_vector, singular_pivot, spread_configurations
from ...errors import InvalidParameters
from .full_model import serial_chain
from .loop_dynamics import LoopModel
from .loop_kinematics import (
    check_not_singular,
    serial_efforts,
    serial_tree_motion,
    serial_velocity_map,
    serial_velocity_map_rate,
)
from .params import JOINT_NAMES, Params

__all__ = ["SerialLoopDynamics", "check_serial_mass_matrix"]

Array = NDArray[np.float64]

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
        return serial_chain(self.params).model

    # -- helpers -------------------------------------------------------------------------
    @staticmethod
    def _check_phi2(q: Array) -> None:
        check_not_singular(q[None, :])  # the machine's one singularity rule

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


def check_serial_mass_matrix(view: SerialLoopDynamics) -> None:
    """Raise :class:`InvalidParameters` naming the joint if the machine's ``M(q) = Gᵀ M_tree G`` is singular.

    Checked at four in-limit configurations (0 clipped into the limits, and the three points of
    :func:`~hybrid5dof.dynamics.spread_configurations`; ±π for the unlimited φ4, φ5). The tree's
    regularising inertia hides a serial joint that moves no inertia (e.g. a massless link 5
    without rotor inertia): the constrained solver would then return an arbitrary acceleration
    for it instead of failing.
    """
    lower, upper = view.params.lower, view.params.upper
    probes = [np.clip(np.zeros(5), lower, upper)] + spread_configurations(lower, upper)
    for q in probes:
        failure = singular_pivot(view.mass_matrix(q))
        if failure is not None:
            k, pivot, tolerance = failure
            raise InvalidParameters(
                f"joint {JOINT_NAMES[k]!r} gives the closed-loop machine a singular mass matrix (pivot "
                f"{pivot:.3g} ≤ {tolerance:.3g} at q={np.round(q, 6).tolist()}): the bodies it moves carry "
                "no inertia along its axis; give them mass/inertia or a rotor inertia"
            )
