"""The hybrid robot's singularity measures (SPEC §4): distance of φ2 from ±90°, condition of the screw map.

The serial chain's J0 is singular at φ2 = ±90°, and the actuator map of the parallel module
degenerates there too. The generic measures (manipulability, condition number, smallest
singular value of any robot's Jacobian) are in :mod:`hybrid5dof.manipulability`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..._checks import as_batch
from ...errors import InvalidInput
from ._resolve import resolve_params
from .parallel import check_singularity
from .params import Params

__all__ = ["SINGULAR_MAPS", "actuator_map_condition", "singularity_distance"]

#: Maps accepted by :func:`singularity_distance`.
SINGULAR_MAPS = ("serial", "actuator")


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
