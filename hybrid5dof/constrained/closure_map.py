"""Independent coordinates of a closed-loop machine: :class:`ClosureMap`, :class:`JacobianClosureMap`.

A closure map turns the machine's independent coordinates ``q`` (n,) into the tree's state:

* ``q_tree = tree_configuration(q)``: the loops closed (a machine's closed form, or a Newton solve);
* ``v_tree = G(q) q̇``: :meth:`ClosureMap.velocity_map` (nv_tree×n);
* ``a_tree = G(q) q̈ + Ġ q̇``: :meth:`ClosureMap.velocity_bias` gives ``Ġ q̇``.

It also carries the machine's one singularity rule (:meth:`ClosureMap.check_singular`): the core
calls it on every configuration and never decides singularity itself.

:class:`JacobianClosureMap` does all of this generically when the independent coordinates are
tree joints: ``G`` and ``Ġ q̇`` from the exact world-frame closure Jacobian and drift
(:func:`~hybrid5dof.constrained.closures.closure_jacobian`, :func:`~.closures.closure_drift`),
``q_tree`` by Newton's method on the closure residual. A machine overrides what it has in closed form.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..errors import ConvergenceError, ModelError
from .closures import LoopClosure, closure_drift, closure_jacobian

__all__ = ["ClosureMap", "JacobianClosureMap"]

Array = NDArray[np.float64]


class ClosureMap:
    """Interface: tree state from independent coordinates (override every method).

    Attributes:
        n: number of independent coordinates.
        names: their names, length n.
        independent: tree velocity index of each independent coordinate (length n); the core
            reads ``q = q_tree[independent]`` back from a tree state.
    """

    n: int
    names: tuple[str, ...]
    independent: tuple[int, ...]

    def check_singular(self, q: Array) -> None:
        """Raise :class:`~hybrid5dof.errors.SingularConfiguration` if ``q`` (n,) is singular. Default: never."""

    def tree_configuration(self, q: Array) -> Array:
        """Loop-closed tree configuration (nq_tree,) at ``q`` (n,)."""
        raise NotImplementedError

    def velocity_map(self, q: Array) -> Array:
        """``G(q)`` (nv_tree×n) with ``v_tree = G q̇``."""
        raise NotImplementedError

    def velocity_bias(self, q: Array, v: Array) -> Array:
        """``Ġ(q, q̇) q̇`` (nv_tree,): the part of ``a_tree`` not proportional to ``q̈``."""
        raise NotImplementedError

    def tree_motion(self, q: Array, v: Array, a: Array) -> tuple[Array, Array, Array]:
        """``(q_tree, G q̇, G q̈ + Ġ q̇)`` of a motion in independent coordinates (unchecked)."""
        G = self.velocity_map(q)
        return self.tree_configuration(q), G @ v, G @ a + self.velocity_bias(q, v)

    def motion_and_map(self, q: Array, v: Array, a: Array) -> tuple[Array, Array, Array, Array]:
        """``(q_tree, v_tree, a_tree, G)`` of a motion (override to share work between them)."""
        return (*self.tree_motion(q, v, a), self.velocity_map(q))

    def independent_state(self, q_tree: Array, v_tree: Array) -> tuple[Array, Array]:
        """``(q, q̇)`` (n,) each, read from a tree state."""
        index = list(self.independent)
        return q_tree[index].copy(), v_tree[index].copy()


class JacobianClosureMap(ClosureMap):
    """Generic closure map whose independent coordinates are tree joints (one-dof joints, nq = nv).

    Args:
        model: the tree (revolute/prismatic joints only).
        closures: its loop closures.
        independent: names of the tree joints that are the independent coordinates.
        guess: tree configuration the Newton solve starts from (picks the assembly mode);
            ``pin.neutral`` when ``None``.
        tolerance: Newton stops when the closure residual's norm is below it [m, rad].

    Raises:
        ModelError: a joint name is unknown, or the tree has multi-dof joints.
    """

    def __init__(
        self, model: pin.Model, closures: tuple[LoopClosure, ...], independent: tuple[str, ...],
        guess: Array | None = None, tolerance: float = 1e-13,
    ) -> None:
        if model.nq != model.nv:
            raise ModelError(f"JacobianClosureMap needs one-dof joints (nq = nv), got nq={model.nq}, nv={model.nv}")
        names = list(model.names)[1:]
        missing = [name for name in independent if name not in names]
        if missing:
            raise ModelError(f"independent joints {missing} are not tree joints; tree joints: {names}")
        self.model, self.data, self.closures = model, model.createData(), tuple(closures)
        self.names = tuple(independent)
        self.n = len(independent)
        self.independent = tuple(model.joints[model.getJointId(name)].idx_v for name in independent)
        self.dependent = tuple(i for i in range(model.nv) if i not in self.independent)
        self.guess = pin.neutral(model) if guess is None else np.asarray(guess, dtype=float).copy()
        self.tolerance = tolerance

    def _residual(self, q_tree: Array) -> Array:
        """World-frame closure error: origin offsets (and rotation vectors for ``"6d"``), stacked."""
        pin.framesForwardKinematics(self.model, self.data, q_tree)
        parts = []
        for closure in self.closures:
            id_a, id_b = closure.frame_ids(self.model)
            pa, pb = self.data.oMf[id_a], self.data.oMf[id_b]
            parts.append(pa.translation - pb.translation)
            if closure.kind == "6d":
                parts.append(pin.log3(pa.rotation @ pb.rotation.T))  # world-frame rotation error
        return np.concatenate(parts)

    def tree_configuration(self, q: Array, max_iterations: int = 50) -> Array:
        """Newton's method on the dependent joints from :attr:`guess` (independent joints fixed at ``q``).

        Raises:
            ConvergenceError: the residual is still above :attr:`tolerance` after ``max_iterations``.
        """
        q_tree = self.guess.copy()
        q_tree[list(self.independent)] = q
        dependent = list(self.dependent)
        for _ in range(max_iterations):
            residual = self._residual(q_tree)
            if np.linalg.norm(residual) < self.tolerance:
                return q_tree
            jac = closure_jacobian(self.model, self.data, self.closures, q_tree)
            q_tree[dependent] -= np.linalg.lstsq(jac[:, dependent], residual, rcond=None)[0]
        raise ConvergenceError(
            f"the loop closures did not close at q={np.asarray(q).tolist()} (residual "
            f"{float(np.linalg.norm(self._residual(q_tree))):.3g} after {max_iterations} Newton steps)"
        )

    def _map(self, q_tree: Array) -> tuple[Array, Array]:
        """``(G, J_d)`` at a closed tree configuration: ``G`` (nv×n) is the identity on the independent
        joints and ``−J_d⁺ J_i`` on the dependent ones; ``J_d`` is the closure Jacobian's dependent columns."""
        jac = closure_jacobian(self.model, self.data, self.closures, q_tree)
        dependent = jac[:, list(self.dependent)]
        G = np.zeros((self.model.nv, self.n))
        G[list(self.independent), :] = np.eye(self.n)
        # consistent (possibly redundant, e.g. planar loops) equations: least squares is exact
        G[list(self.dependent), :] = -np.linalg.lstsq(dependent, jac[:, list(self.independent)], rcond=None)[0]
        return G, dependent

    def _bias(self, q_tree: Array, v_tree: Array, dependent: Array) -> Array:
        """``Ġ q̇`` (nv,): zero on the independent joints, ``−J_d⁺ γ(q_tree, v_tree)`` on the dependent ones."""
        drift = closure_drift(self.model, self.data, self.closures, q_tree, v_tree)
        bias = np.zeros(self.model.nv)
        bias[list(self.dependent)] = -np.linalg.lstsq(dependent, drift, rcond=None)[0]
        return bias

    def velocity_map(self, q: Array) -> Array:
        """``G`` (nv×n) from the closure Jacobian: ``J_d v_d + J_i q̇ = 0``."""
        return self._map(self.tree_configuration(q))[0]

    def velocity_bias(self, q: Array, v: Array) -> Array:
        """``Ġ q̇`` (nv,) from the closure drift: ``J_d a_d + J_i q̈ + γ = 0``."""
        return self.motion_and_map(q, v, np.zeros(self.n))[2]

    def tree_motion(self, q: Array, v: Array, a: Array) -> tuple[Array, Array, Array]:
        """``(q_tree, G q̇, G q̈ + Ġ q̇)`` with one configuration solve."""
        return self.motion_and_map(q, v, a)[:3]

    def motion_and_map(self, q: Array, v: Array, a: Array) -> tuple[Array, Array, Array, Array]:
        """``(q_tree, v_tree, a_tree, G)`` with one configuration solve, one Jacobian and one drift evaluation."""
        q_tree = self.tree_configuration(q)
        G, dependent = self._map(q_tree)
        v_tree = G @ v
        return q_tree, v_tree, G @ a + self._bias(q_tree, v_tree, dependent), G
