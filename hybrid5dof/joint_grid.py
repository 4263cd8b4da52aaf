"""Joint-space sampling grids and limits (any robot), used by :mod:`hybrid5dof.workspace`.

Limits are SI (m or rad per joint), shape (nq,); ``-inf`` lower / ``+inf`` upper marks an
unlimited (continuous) joint, which is sampled over one turn (−π, π]. So does ±1.797e308
(the largest float), Pinocchio's default "no limit" of a model built in code.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_float_array, positive_int
from .errors import InvalidInput

__all__ = ["finite_limits", "grid_axes", "joint_samples", "limits_arg", "positive_int"]

Array = NDArray[np.float64]

# Pinocchio's default limits of a joint built in code are ∓DBL_MAX: no limit
_NO_LIMIT = float(np.finfo(float).max)


def _unlimited(values: Any) -> NDArray[np.bool_]:
    """Mask of limits that mean "unlimited" (±inf or ±DBL_MAX), same shape as ``values``."""
    return np.abs(values) >= _NO_LIMIT


def finite_limits(lower: Any, upper: Any, n: int) -> tuple[Array, Array]:
    """Checked limits, shape (n,), with unlimited joints (−inf lower, +inf upper) as (−π, π].

    Args:
        lower, upper: joint limits [m or rad], shape (n,); no NaN.
        n: number of joints.

    Returns:
        ``(lower, upper)``, finite arrays of shape (n,).

    Raises:
        InvalidInput: wrong shape, NaN, an empty range (lower > upper, lower = +inf,
            upper = −inf), or a range whose width overflows.
    """
    lo, hi = limits_arg(lower, n, "lower"), limits_arg(upper, n, "upper")
    wrong_way = (lo == np.inf) | (hi == -np.inf)
    if np.any(wrong_way):
        bad = int(np.argmax(wrong_way))
        raise InvalidInput(
            f"joint {bad}: limits [{float(lo[bad])!r}, {float(hi[bad])!r}] are empty "
            f"(only a lower limit of -inf or an upper limit of +inf marks an unlimited joint)"
        )
    lo = np.where(_unlimited(lo), -math.pi, lo)  # unlimited joint: one turn (−π, π]
    hi = np.where(_unlimited(hi), math.pi, hi)
    if np.any(lo > hi):
        bad = int(np.argmax(lo > hi))
        raise InvalidInput(f"joint {bad}: lower limit {float(lo[bad])!r} exceeds upper limit {float(hi[bad])!r}")
    with np.errstate(over="ignore"):
        span = hi - lo
    if not np.all(np.isfinite(span)):
        bad = int(np.argmax(~np.isfinite(span)))
        raise InvalidInput(
            f"joint {bad}: the range [{float(lo[bad])!r}, {float(hi[bad])!r}] is too wide to sample "
            f"(its width overflows); use ±inf for an unlimited joint"
        )
    return lo, hi


def limits_arg(value: Any, n: int, name: str) -> Array:
    """Joint limits ``value`` [m or rad] as a float array of shape (n,) without NaN (±inf allowed).

    Raises:
        InvalidInput: non-numeric, wrong shape or NaN; the message names ``name``.
    """
    array = as_float_array(value, name)
    if array.shape != (n,) or np.any(np.isnan(array)):
        raise InvalidInput(f"{name} must have shape ({n},) without NaN (±inf = unlimited), got {value!r}")
    return array


def _joint_count(lower: Any) -> int:
    """Number of joints implied by a lower-limit vector (checked in full by :func:`limits_arg`)."""
    return int(as_float_array(lower, "lower").reshape(-1).shape[0])


def grid_axes(lower: Any, upper: Any, grid: Any) -> list[Array]:
    """Grid values per joint: ``linspace(lower, upper, n)``; unlimited joints over (−π, π].

    Args:
        lower: lower limits, shape (nq,) (±inf for unlimited joints).
        upper: upper limits, shape (nq,).
        grid: number of values per joint, nq positive integers.

    Returns:
        One 1-D array per joint.
    """
    n = _joint_count(lower)
    lo_raw, hi_raw = limits_arg(lower, n, "lower"), limits_arg(upper, n, "upper")
    counts = _grid_counts(grid, n)
    lo, hi = finite_limits(lo_raw, hi_raw, n)
    axes = []
    for i, n in enumerate(counts):
        if _unlimited(lo_raw[i]) or _unlimited(hi_raw[i]):
            axes.append(np.linspace(-math.pi, math.pi, n + 1)[1:])  # (−π, π]: no duplicate angle
        else:
            axes.append(np.linspace(lo[i], hi[i], n))
    return axes


def _grid_counts(grid: Any, n: int) -> tuple[int, ...]:
    counts = tuple(np.asarray(grid).reshape(-1).tolist())
    if len(counts) != n or not all(isinstance(c, int) and c >= 1 for c in counts):
        raise InvalidInput(f"grid must hold {n} positive integers (one per joint), got {grid!r}")
    return counts


def joint_samples(lower: Any, upper: Any, *, samples: int, seed: int | None = None) -> Array:
    """Uniform random joint samples inside the limits, shape (samples, nq).

    Args:
        lower, upper: joint limits [m or rad], shape (nq,); unlimited joints (±inf) are drawn
            from (−π, π].
        samples: number of samples, ≥ 1.
        seed: seed of ``numpy.random.default_rng``.
    """
    lo, hi = finite_limits(lower, upper, _joint_count(lower))
    count = positive_int(samples, "samples")
    rng = np.random.default_rng(seed)
    return lo + (hi - lo) * rng.random((count, lo.shape[0]))
