"""Study points: validation, stable identities, per-point seeds and chunking.

A *point* is a dict of named inputs (``{"controller": "computed-torque", "sample": 3, "seed": …}``):
string keys, scalar values (int, float, bool, str). Its identity, :func:`point_id`, is a hash of
those inputs alone, so it is the same whatever the executor, the chunking or the order of the
points; a resumed study recognises the rows it already has by that identity. A point that draws
random numbers carries its own seed (:func:`point_seed`), so what it computes never depends on
which worker runs it, or with which other points.
"""

from __future__ import annotations

import hashlib
import json
import math
import numbers
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np

from ..errors import InvalidInput

__all__ = [
    "RESERVED_COLUMNS",
    "check_points",
    "chunked",
    "default_chunk_size",
    "point_id",
    "point_seed",
    "scalar",
    "study_id",
]

#: Columns the engine adds to every row; no input or output may use these names.
RESERVED_COLUMNS = ("error", "point_id", "study_id")


def scalar(value: Any, name: str) -> Any:
    """``value`` as a plain Python scalar (numpy scalars unwrapped), else :class:`InvalidInput`.

    Accepted: ``None``, bool, int, float, str. Tables hold one scalar per cell (CSV cannot hold more).
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    raise InvalidInput(f"{name} must be a number, bool, string or None (one table cell), "
                       f"got {type(value).__name__} {value!r:.60}")


def _canonical(value: Any) -> str:
    """Deterministic JSON text of ``value`` (sorted keys; anything else by its ``repr``)."""
    return json.dumps(value, sort_keys=True, default=repr, allow_nan=True)


def point_id(point: dict[str, Any]) -> str:
    """16-hex-digit identity of a point: a hash of its inputs (names and values), order-independent."""
    return hashlib.sha1(_canonical(point).encode()).hexdigest()[:16]


def study_id(evaluate: Callable[..., Any], context: Any) -> str:
    """16-hex-digit identity of a study: its evaluator's qualified name and its shared context.

    Two runs with the same points but another context (duration, errors, nominal parameters…) are
    different studies; resuming one into the other's output is refused.
    """
    target = getattr(evaluate, "function", evaluate)  # a per_point wrapper names what it wraps
    name = f"{getattr(target, '__module__', '?')}.{getattr(target, '__qualname__', type(target).__name__)}"
    return hashlib.sha1(_canonical([name, context]).encode()).hexdigest()[:16]


def point_seed(seed: int, index: int) -> int:
    """Seed of point ``index`` of a study seeded with ``seed``: independent streams, chunking-proof.

    ``numpy.random.SeedSequence([seed, index])`` → one 63-bit integer, so point 7 draws the same
    numbers alone, in a chunk of 50, on any worker.

    Raises:
        InvalidInput: ``seed`` or ``index`` is not a non-negative integer.
    """
    for name, value in (("seed", seed), ("index", index)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
            raise InvalidInput(f"{name} must be an integer ≥ 0, got {value!r}")
    state = np.random.SeedSequence([int(seed), int(index)]).generate_state(2, dtype=np.uint32)
    return int((int(state[0]) << 31) ^ int(state[1]))


def check_points(points: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The points as a list of fresh dicts of plain scalars, checked.

    Raises:
        InvalidInput: no points, a point that is not a dict, a non-string or reserved key, a value that
            is not a scalar (or a NaN), or two points with the same inputs (they would be one row).
    """
    if isinstance(points, (dict, str, bytes)):
        raise InvalidInput(f"points must be a list of dicts, got {type(points).__name__}")
    checked: list[dict[str, Any]] = []
    seen: dict[str, int] = {}
    for i, point in enumerate(points):
        if not isinstance(point, dict):
            raise InvalidInput(f"point {i} must be a dict of named inputs, got {type(point).__name__} {point!r:.60}")
        clean: dict[str, Any] = {}
        for key, value in point.items():
            if not isinstance(key, str) or not key:
                raise InvalidInput(f"point {i}: input names must be non-empty strings, got {key!r}")
            if key in RESERVED_COLUMNS:
                raise InvalidInput(f"point {i}: {key!r} is reserved for the engine ({list(RESERVED_COLUMNS)})")
            clean[key] = scalar(value, f"point {i} input {key!r}")
            if isinstance(clean[key], float) and math.isnan(clean[key]):
                raise InvalidInput(f"point {i} input {key!r} is NaN")
        identity = point_id(clean)
        if identity in seen:
            raise InvalidInput(f"points {seen[identity]} and {i} have the same inputs {clean}; each point must differ "
                               "(give random repeats their own seed or sample number)")
        seen[identity] = i
        checked.append(clean)
    if not checked:
        raise InvalidInput("a study needs at least one point, got none")
    return checked


def default_chunk_size(n_points: int, workers: int) -> int:
    """Points per task: about 4 tasks per worker (load balance, streaming), at most 64 points per task."""
    return max(1, min(64, math.ceil(n_points / (4 * max(1, workers)))))


def chunked(items: Sequence[Any], size: int) -> list[list[Any]]:
    """``items`` cut into consecutive lists of ``size`` (the last may be shorter).

    Raises:
        InvalidInput: ``size`` is not an integer ≥ 1.
    """
    if isinstance(size, bool) or not isinstance(size, numbers.Integral) or size < 1:
        raise InvalidInput(f"chunk_size must be an integer ≥ 1, got {size!r}")
    return [list(items[i:i + int(size)]) for i in range(0, len(items), int(size))]
