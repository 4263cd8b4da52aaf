"""Manipulability measures and distance to singularities, for any :class:`~hybrid5dof.Robot`.

All measures come from the singular values σ1 ≥ … ≥ σk (k = min(m, n)) of the m×n geometric
Jacobian (or of its translational or rotational rows):

* Yoshikawa manipulability ``w = σ1·…·σk``, i.e. ``√det(J Jᵀ)`` when m ≤ n and
  ``√det(Jᵀ J)`` when m > n (the 6×5 Jacobian of this robot: ``√det(JᵀJ)``; ``√det(JJᵀ)``
  would be identically zero).
* condition number ``σ1/σk`` (``inf`` at a singularity), and the smallest singular value ``σk``.

The full 6-row Jacobian mixes m/s and rad/s, so its measures depend on the length unit;
``part="linear"`` or ``"angular"`` gives unit-consistent measures. Every function accepts a
single configuration (nq,) or a trajectory (N, nq) and returns a float or an (N,) array.

The hybrid robot's own singularity measures (the distance of φ2 from ±90°, the condition of its
screw map) are in :mod:`hybrid5dof.machines.hybrid5dof.singularity`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_batch
from .errors import InvalidInput
from .robot import Robot

__all__ = [
    "JACOBIAN_PARTS",
    "ManipulabilityProfile",
    "condition_number",
    "jacobians",
    "manipulability",
    "manipulability_profile",
    "singular_values",
    "smallest_singular_value",
]

Array = NDArray[np.float64]

#: Row selections of a 6×n Jacobian [linear; angular] accepted by ``part=`` (also the ``rows=`` of
#: :func:`hybrid5dof.kinematics.joint_accelerations_from_task`).
JACOBIAN_PARTS = {"full": slice(0, 6), "linear": slice(0, 3), "angular": slice(3, 6)}


def jacobians(robot: Robot, q: Any, *, part: str = "full", reference: str = "local_world_aligned") -> Array:
    """Tool Jacobians along a trajectory.

    Args:
        robot: any robot.
        q: configuration(s), shape (nq,) or (N, nq).
        part: ``"full"`` (6 rows), ``"linear"`` or ``"angular"`` (3 rows).
        reference: as in :meth:`~hybrid5dof.Robot.jacobian`. Singular values do not depend on
            ``"local"`` vs ``"local_world_aligned"`` (a rotation); ``"world"`` differs for ``"full"``.

    Returns:
        Shape (rows, nv) or (N, rows, nv).
    """
    if part not in JACOBIAN_PARTS:
        raise InvalidInput(f"part must be one of {sorted(JACOBIAN_PARTS)}, got {part!r}")
    qs, batched = as_batch(q, robot.nq, "q")
    rows = JACOBIAN_PARTS[part].stop - JACOBIAN_PARTS[part].start
    stack = np.empty((qs.shape[0], rows, robot.nv))
    for i, qi in enumerate(qs):
        stack[i] = robot.jacobian(qi, reference)[JACOBIAN_PARTS[part]]
    return stack if batched else stack[0]


def singular_values(robot: Robot, q: Any, *, part: str = "full", reference: str = "local_world_aligned") -> Array:
    """Singular values of the (selected rows of the) Jacobian, descending, shape (k,) or (N, k)."""
    return np.asarray(np.linalg.svd(jacobians(robot, q, part=part, reference=reference), compute_uv=False), dtype=float)


def manipulability(robot: Robot, q: Any, *, part: str = "full", reference: str = "local_world_aligned") -> Any:
    """Yoshikawa manipulability ``√det(JJᵀ)`` (m ≤ n) or ``√det(JᵀJ)`` (m > n).

    Returns:
        A float for one configuration, shape (N,) for a trajectory (units: the product of
        the singular values' units; mixed for ``part="full"``).
    """
    return _reduce(np.prod(singular_values(robot, q, part=part, reference=reference), axis=-1))


def condition_number(robot: Robot, q: Any, *, part: str = "full", reference: str = "local_world_aligned") -> Any:
    """Condition number σmax/σmin ≥ 1 of the Jacobian (``inf`` where σmin = 0); float or (N,)."""
    return _reduce(_condition(singular_values(robot, q, part=part, reference=reference)))


def _condition(sv: Array) -> Array:
    """σmax/σmin of singular values ``sv`` (..., k), ``inf`` where σmin = 0."""
    smallest = sv[..., -1]
    safe = np.where(smallest > 0.0, smallest, 1.0)
    return np.where(smallest > 0.0, sv[..., 0] / safe, np.inf)


def smallest_singular_value(robot: Robot, q: Any, *, part: str = "full", reference: str = "local_world_aligned") -> Any:
    """Smallest singular value σmin ≥ 0 of the Jacobian (0 at a singularity); float or (N,)."""
    return _reduce(singular_values(robot, q, part=part, reference=reference)[..., -1])


@dataclass(frozen=True)
class ManipulabilityProfile:
    """Measures along a trajectory, each shape (N,) (see the module docstring).

    Attributes:
        manipulability: Yoshikawa index.
        condition: condition number σmax/σmin.
        sigma_min: smallest singular value.
        part: the Jacobian rows used.
    """

    manipulability: Array
    condition: Array
    sigma_min: Array
    part: str


def manipulability_profile(
    robot: Robot, q: Any, *, part: str = "full", reference: str = "local_world_aligned"
) -> ManipulabilityProfile:
    """All three measures along a trajectory ``q`` (N, nq) with a single SVD per sample."""
    qs, _ = as_batch(q, robot.nq, "q")
    sv = singular_values(robot, qs, part=part, reference=reference)
    return ManipulabilityProfile(np.prod(sv, axis=1), _condition(sv), sv[:, -1].copy(), part)


def _reduce(values: Array) -> Any:
    return float(values) if np.ndim(values) == 0 else values
