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

:func:`singularity_distance` is specific to the hybrid robot (SPEC §4): the serial chain's J0
is singular at φ2 = ±90°, and the actuator map of the parallel module degenerates there too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_batch
from .errors import InvalidInput
from .machines.hybrid5dof._resolve import resolve_params
from .machines.hybrid5dof.kinematics.jacobian import TASK_ROWS
from .machines.hybrid5dof.parallel import check_singularity
from .machines.hybrid5dof.params import Params
from .robot import Robot

__all__ = [
    "JACOBIAN_PARTS",
    "SINGULAR_MAPS",
    "ManipulabilityProfile",
    "actuator_map_condition",
    "condition_number",
    "jacobians",
    "manipulability",
    "manipulability_profile",
    "singular_values",
    "singularity_distance",
    "smallest_singular_value",
]

Array = NDArray[np.float64]

#: Row selections of the Jacobian accepted by ``part=`` (the ``rows=`` of
#: :func:`hybrid5dof.kinematics.joint_accelerations_from_task`).
JACOBIAN_PARTS = TASK_ROWS

#: Maps accepted by :func:`singularity_distance`.
SINGULAR_MAPS = ("serial", "actuator")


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


def singularity_distance(q: Any, params: Params | None = None, *, which: str = "serial") -> Any:
    """Distance [rad] of φ2 from the singular set of the hybrid robot.

    * ``"serial"``: J0 (SPEC §4) loses rank where cos φ2 = 0, i.e. φ2 = ±90° (+ k·180°);
      the distance is ``|90° − |φ2||`` for |φ2| ≤ 180° (wrapped beyond).
    * ``"actuator"``: the screw map X = φ1 ∓ (L3/2) tan φ2 has ∂X/∂φ with determinant
      ``L3/cos²φ2``, which blows up as |φ2| → 90° (the rod turns parallel to the screws and
      the nut travel per radian becomes unbounded); the distance is the same angle, reported
      separately because the two singularities have different physical meaning.

    Args:
        q: configuration(s), shape (5,) or (N, 5) (SI).
        params: parameter set (reference when ``None``); unused by the formula, checked only.
        which: ``"serial"`` or ``"actuator"``.

    Returns:
        A float in [0, π/2] or an (N,) array.
    """
    if which not in SINGULAR_MAPS:
        raise InvalidInput(f"which must be one of {list(SINGULAR_MAPS)}, got {which!r}")
    resolve_params(params)
    qs, batched = as_batch(q, 5, "q")
    wrapped = qs[:, 1] - math.pi * np.round(qs[:, 1] / math.pi)  # in [−π/2, π/2]
    distance = 0.5 * math.pi - np.abs(wrapped)
    return distance if batched else float(distance[0])


def actuator_map_condition(q: Any, params: Params | None = None) -> Any:
    """Condition number of the parallel module's ∂X/∂φ = [[1, −a], [1, a]], a = L3/(2cos²φ2).

    Its singular values are √2 and √2·a, so the condition number is ``max(a, 1/a)`` (→ ∞ as
    |φ2| → 90°). Units are mixed (m/m and m/rad), so this depends on the length unit.

    Args:
        q: configuration(s), shape (5,) or (N, 5) (SI).
        params: parameter set (reference when ``None``); L3 is used.

    Returns:
        A float ≥ 1 or an (N,) array.

    Raises:
        InvalidInput: wrong shape, NaN or inf.
        SingularConfiguration: some |φ2| ≥ 89.9° (:data:`hybrid5dof.parallel.SINGULAR_PHI2`), where
            the mechanism cannot be (as everywhere in :mod:`hybrid5dof.parallel`).
    """
    p = resolve_params(params)
    qs, batched = as_batch(q, 5, "q")
    a = 0.5 * p.L3 / np.cos(check_singularity(qs[:, 1])) ** 2
    condition = np.maximum(a, 1.0 / a)
    return condition if batched else float(condition[0])


def _reduce(values: Array) -> Any:
    return float(values) if np.ndim(values) == 0 else values
