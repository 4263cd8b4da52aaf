"""Checked solver settings of a closed-loop machine's loader (:func:`solver_settings`).

Every closed-loop loader takes the same knobs (Baumgarte gains, proximal accuracy, μ, iterations,
fictitious-inertia refinements) and hands them to :func:`~hybrid5dof.constrained.tree.build_constrained_tree`;
they are checked here once, so that every machine refuses bad settings with the same messages.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._checks import as_finite_float, as_vector
from ..errors import InvalidInput

__all__ = ["SolverSettings", "solver_settings"]


class SolverSettings(NamedTuple):
    """Validated keyword arguments of :func:`~hybrid5dof.constrained.tree.build_constrained_tree`.

    Attributes:
        kp, kd: Baumgarte gains [1/s², 1/s], both ≥ 0.
        accuracy, mu: proximal accuracy and regularisation, both > 0.
        max_iter: proximal iterations (≥ 1).
        refinements: fictitious-inertia refinements (≥ 0), ``None`` for the regularisation's choice.
    """

    kp: float
    kd: float
    accuracy: float
    mu: float
    max_iter: int
    refinements: int | None


def _is_integer(value: Any) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def solver_settings(
    baumgarte: Any, accuracy: Any, mu: Any, max_iter: Any, refinements: Any = None
) -> SolverSettings:
    """Check a loader's solver settings and return them as plain Python numbers.

    Args:
        baumgarte: (Kp [1/s²], Kd [1/s]), both ≥ 0.
        accuracy: proximal-solver accuracy (> 0).
        mu: proximal regularisation (> 0: the closures of a planar loop are redundant out of its plane).
        max_iter: proximal iterations (an integer ≥ 1).
        refinements: ``None`` or an integer ≥ 0.

    Raises:
        InvalidInput: a setting out of range, non-numeric or non-finite (the message names it).
    """
    kp, kd = (float(x) for x in as_vector(baumgarte, 2, "baumgarte"))
    if kp < 0.0 or kd < 0.0:
        raise InvalidInput(f"baumgarte gains (Kp, Kd) must be ≥ 0, got ({kp}, {kd})")
    if not as_finite_float(accuracy, "accuracy") > 0.0:
        raise InvalidInput(f"accuracy must be > 0, got {accuracy!r}")
    if not as_finite_float(mu, "mu") > 0.0:
        raise InvalidInput(f"mu must be > 0 (the closures of a planar loop are redundant), got {mu!r}")
    if not _is_integer(max_iter) or max_iter < 1:
        raise InvalidInput(f"max_iter must be an integer ≥ 1, got {max_iter!r}")
    if refinements is not None and (not _is_integer(refinements) or refinements < 0):
        raise InvalidInput(f"refinements must be None or an integer ≥ 0, got {refinements!r}")
    return SolverSettings(
        kp, kd, float(accuracy), float(mu), int(max_iter), None if refinements is None else int(refinements)
    )
