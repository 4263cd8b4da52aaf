"""Massless bodies in a constrained tree: fictitious armature plus fixed-point refinement.

A joint whose whole subtree is massless (e.g. a slider that only transmits a force) has a zero row
in the tree's mass matrix M, and Pinocchio's constraint Cholesky needs M positive definite (it
returns NaN otherwise). The forward-dynamics model therefore adds a small regularising inertia
``ε`` (armature) on exactly those joints (:func:`regularisation`), and the solve is refined: the
fictitious effort ``ε·a`` is fed back, ``a ← FD(τ + E a)``, whose fixed point is the exact
(ε-free) solution. Each refinement shrinks the error by about ε over the inertia the loop reflects
onto those joints, while rounding grows like (effort on the joint)/ε:

* passive massless joints get ε = 1e-6 and one refinement (error ~1e-12 on the hybrid machine);
* a massless subtree under an actuated joint gets ε = 1e-3 (an actuator force over 1e-6 would
  cost ~1e-8 of rounding) and three refinements.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..errors import ModelError

__all__ = [
    "ACTUATED_MASSLESS_REGULARISATION",
    "MASSLESS_REGULARISATION",
    "check_positive_definite",
    "default_refinements",
    "massless_joints",
    "regularisation",
]

Array = NDArray[np.float64]

#: Regularising inertia on passive joints of massless subtrees [kg or kg·m²].
MASSLESS_REGULARISATION = 1e-6
#: The same on a massless subtree under an actuated joint.
ACTUATED_MASSLESS_REGULARISATION = 1e-3


def default_refinements(fictitious: Array) -> int:
    """Refinements that bring the ε error below ~1e-10 (0 without ε, 1 for ε ≤ 1e-6, else 3)."""
    largest = float(np.max(fictitious, initial=0.0))
    if largest == 0.0:
        return 0
    return 1 if largest <= MASSLESS_REGULARISATION else 3


def massless_joints(model: pin.Model) -> tuple[int, ...]:
    """Indices (in ``v``) of the one-dof joints whose whole subtree is massless and that have no armature."""
    out = []
    for joint_id in range(1, model.njoints):
        inertias = [model.inertias[int(k)] for k in model.subtrees[joint_id]]
        massless = all(float(i.mass) == 0.0 and not np.any(np.asarray(i.inertia)) for i in inertias)
        index = model.joints[joint_id].idx_v
        if massless and model.armature[index] == 0.0:
            out.append(int(index))
    return tuple(out)


def _joint_of_velocity_index(model: pin.Model, index: int) -> int:
    for joint_id in range(1, model.njoints):
        if model.joints[joint_id].idx_v == index:
            return joint_id
    raise ModelError(f"no joint has velocity index {index} (nv = {model.nv})")


def regularisation(model: pin.Model, actuated: tuple[int, ...]) -> Array:
    """Fictitious armature (nv,) [kg or kg·m²] that makes the tree's M positive definite.

    Args:
        model: the physical tree (its armature included).
        actuated: velocity indices of the actuated joints.

    Returns:
        Zero on joints with mass; :data:`ACTUATED_MASSLESS_REGULARISATION` on a massless actuated
        joint and its subtree, :data:`MASSLESS_REGULARISATION` on other massless joints.
    """
    massless = set(massless_joints(model))
    out = np.zeros(model.nv)
    for index in massless:
        out[index] = MASSLESS_REGULARISATION
    for index in actuated:
        if index in massless:
            for k in model.subtrees[_joint_of_velocity_index(model, index)]:
                out[model.joints[int(k)].idx_v] = ACTUATED_MASSLESS_REGULARISATION
    return out


def check_positive_definite(model: pin.Model, probe: Array, what: str) -> None:
    """Raise :class:`ModelError` if the (regularised) tree's M is singular at configuration ``probe``.

    The massless-subtree rule covers every zero row; a singular M left after it (a body whose
    inertia happens to vanish about its joint axis) would make the constrained solver return NaN.
    """
    lowest = float(np.linalg.eigvalsh(pin.crba(model, model.createData(), probe)).min())
    if not lowest > 0.0:
        raise ModelError(f"the {what} tree's mass matrix is singular (lowest eigenvalue {lowest:.3g})")
