"""A Pinocchio tree with its loop closures and the tree-level constrained solvers (:class:`ConstrainedTree`).

Conventions follow Pinocchio's constrained dynamics:

    M(q) a + h(q, v) = τ_tree + Jcᵀ λ,        Jc a + J̇c v = −Kp e − Kd ė    (Baumgarte)

with ``λ`` the closure forces (3 or 6 per closure, LOCAL frame of each closure's ``frame_a``).
Massless bodies are handled by :mod:`hybrid5dof.constrained.regularisation`. The tree-level forward
dynamics is what a plant integrates (tree state, Baumgarte keeps the loops closed); the reduced
dynamics in independent coordinates is :class:`hybrid5dof.constrained.machine.ClosedLoopMachine`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..errors import SimulationDiverged
from .closures import ClosureResidual, LoopClosure, build_constraints, closure_residuals, constraint_jacobian
from .regularisation import check_positive_definite, default_refinements, regularisation

__all__ = ["ConstrainedTree", "build_constrained_tree"]

Array = NDArray[np.float64]


@dataclass
class ConstrainedTree:
    """A tree with its loop closures.

    Attributes:
        model: physical tree (gravity and armature set); used for RNEA, CRBA and energies.
        data: data of ``model``.
        closures: the loop closures (:class:`LoopClosure`).
        fd_model: copy of ``model`` with the fictitious armature :attr:`regularisation` added.
        fd_data: data of ``fd_model``.
        constraint_models / constraint_datas: Pinocchio closures (on ``fd_model``).
        prox: proximal settings of the constraint solve (μ > 0 allows redundant closures).
        refinements: fictitious-inertia refinements per forward-dynamics call.
        regularisation: the fictitious armature of ``fd_model`` (nv,) [kg or kg·m²].
    """

    model: pin.Model
    data: pin.Data
    closures: tuple[LoopClosure, ...]
    fd_model: pin.Model
    fd_data: pin.Data
    constraint_models: pin.StdVec_RigidConstraintModel
    constraint_datas: pin.StdVec_RigidConstraintData
    prox: pin.ProximalSettings
    refinements: int
    regularisation: Array

    def accelerations(self, q: Array, v: Array, tau_tree: Array) -> Array:
        """Constrained accelerations (nv,) for tree efforts (nv,); λ stays in ``fd_data.lambda_c``.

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
        """Constrained accelerations (nv,) and closure forces λ for tree efforts (nv,)."""
        a = self.accelerations(q, v, tau_tree)
        return a, np.array(self.fd_data.lambda_c)

    def inverse_dynamics_tree(self, q: Array, v: Array, a: Array) -> Array:
        """Tree joint efforts τ_tree (nv,) = RNEA of the physical tree (no closure forces)."""
        return np.array(pin.rnea(self.model, self.data, q, v, a))

    def constraint_jacobian(self, q: Array) -> Array:
        """Stacked closure Jacobian ``Jc`` (m×nv) at tree configuration ``q`` (LOCAL frames of ``frame_a``)."""
        return constraint_jacobian(self.model, self.data, self.constraint_models, q)

    def residuals(self, q: Array) -> ClosureResidual:
        """``(distances [m], angles [rad])`` of the closures at tree configuration ``q``."""
        return closure_residuals(self.model, self.data, self.closures, q)


def build_constrained_tree(
    model: pin.Model,
    closures: tuple[LoopClosure, ...],
    actuated: tuple[int, ...],
    *,
    kp: float,
    kd: float,
    accuracy: float,
    mu: float,
    max_iter: int,
    refinements: int | None = None,
    probe: Array | None = None,
    name: str = "closed-loop",
) -> ConstrainedTree:
    """Add the fictitious armature, check the regularised M, build and initialise the closures.

    Args:
        model: the physical tree, gravity and armature already set (it is not modified).
        closures: the loop closures.
        actuated: velocity indices of the actuated joints (for the regularisation rule).
        kp, kd: Baumgarte gains [1/s², 1/s].
        accuracy, mu, max_iter: ``pin.ProximalSettings`` of the constraint solve.
        refinements: fictitious-inertia refinements; ``None`` picks them from the regularisation.
        probe: tree configuration where M is checked; ``pin.neutral`` when ``None``.
        name: the machine's name, for messages.

    Raises:
        ModelError: a closure frame is missing, or M is singular after regularisation.
    """
    fd_model = model.copy()
    fictitious = regularisation(model, actuated)
    fd_model.armature = np.asarray(model.armature) + fictitious
    check_positive_definite(fd_model, pin.neutral(model) if probe is None else probe, name)
    fd_data = fd_model.createData()
    cms, cds = build_constraints(fd_model, closures, kp, kd)
    pin.initConstraintDynamics(fd_model, fd_data, cms, cds)
    return ConstrainedTree(
        model=model,
        data=model.createData(),
        closures=tuple(closures),
        fd_model=fd_model,
        fd_data=fd_data,
        constraint_models=cms,
        constraint_datas=cds,
        prox=pin.ProximalSettings(accuracy, mu, max_iter),
        refinements=default_refinements(fictitious) if refinements is None else refinements,
        regularisation=fictitious,
    )
