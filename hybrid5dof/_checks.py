"""Input checks shared by the public functions (shapes, types, finiteness)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidInput

__all__ = ["as_batch", "as_finite_array", "as_finite_float", "as_float_array", "as_matrix", "as_vector", "positive_int"]


#: numpy dtype kinds that are real numbers (signed, unsigned integers, floats); bool, complex,
#: strings, bytes, dates are refused: ``"1.5"`` or ``True`` as a joint value is a slip, and
#: converting a complex number to float silently drops its imaginary part.
_REAL_KINDS = frozenset("iuf")


def _refused_entry(value: Any) -> Any:
    """The first entry of ``value`` (a scalar or nested sequences) that is not a real number, else None."""
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, (str, bytes, bool, complex, np.bool_, np.complexfloating)):
            return item
        if isinstance(item, np.ndarray):
            if item.dtype.kind in _REAL_KINDS:
                continue
            if item.dtype.kind != "O":
                return item.flat[0] if item.size else item
            stack.extend(item.tolist() if item.ndim else [item.item()])
        elif isinstance(item, (list, tuple)):
            stack.extend(item)
    return None


def as_float_array(value: Any, name: str) -> NDArray[np.float64]:
    """``value`` as a float array of its own shape (NaN and inf kept), else :class:`InvalidInput` naming ``name``.

    Only real numbers pass: strings (even numeric ones), bools and complex numbers are refused.
    """
    if not (isinstance(value, np.ndarray) and value.dtype.kind in _REAL_KINDS):
        refused = _refused_entry(value)
        if refused is not None:
            entry = "" if refused is value else f": {type(refused).__name__} {refused!r:.40} is not a real number"
            raise InvalidInput(f"{name} must be numeric, got {value!r:.80}{entry} (strings, bools and complex "
                               "numbers are refused)")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInput(f"{name} must be numeric, got {value!r}") from exc
    return array


def _require_finite(array: NDArray[np.float64], name: str) -> None:
    if not np.all(np.isfinite(array)):
        bad = np.argwhere(~np.isfinite(array))
        where = tuple(int(i) for i in bad[0])
        raise InvalidInput(
            f"{name} must be finite; entry {where} is {float(array[where])!r} (NaN and inf are refused)"
        )


def as_finite_array(value: Any, name: str) -> NDArray[np.float64]:
    """``value`` as a finite float array of its own shape.

    Raises:
        InvalidInput: non-numeric or ragged entries, NaN or inf; the message names ``name``.
    """
    array = as_float_array(value, name)
    _require_finite(array, name)
    return array


def as_finite_float(value: Any, name: str) -> float:
    """Return ``value`` as a finite Python float or raise :class:`InvalidInput`."""
    array = as_float_array(value, name)
    if array.shape != ():
        raise InvalidInput(f"{name} must be a scalar, got shape {array.shape}")
    _require_finite(array.reshape(1), name)
    return float(array)


def as_vector(value: Any, size: int, name: str = "q") -> NDArray[np.float64]:
    """Return ``value`` as a finite float vector of shape ``(size,)``.

    Raises:
        InvalidInput: wrong shape, non-numeric entries, NaN or inf.
    """
    array = as_float_array(value, name)
    if array.shape != (size,):
        raise InvalidInput(f"{name} must have shape ({size},), got shape {array.shape}")
    _require_finite(array, name)
    return array


def as_batch(value: Any, size: int, name: str = "q") -> tuple[NDArray[np.float64], bool]:
    """Return ``value`` as an ``(N, size)`` finite array and whether it was batched.

    A single vector of shape ``(size,)`` becomes ``(1, size)`` with ``False``.

    Raises:
        InvalidInput: wrong shape, non-numeric entries, NaN or inf.
    """
    array = as_float_array(value, name)
    if array.ndim == 1 and array.shape == (size,):
        _require_finite(array, name)
        return array.reshape(1, size), False
    if array.ndim == 2 and array.shape[1] == size:
        _require_finite(array, name)
        return array, True
    raise InvalidInput(f"{name} must have shape ({size},) or (N, {size}), got shape {array.shape}")


def as_matrix(value: Any, shape: tuple[int, ...], name: str) -> NDArray[np.float64]:
    """Return ``value`` as a finite float array of exactly ``shape``."""
    array = as_float_array(value, name)
    if array.shape != shape:
        raise InvalidInput(f"{name} must have shape {shape}, got shape {array.shape}")
    _require_finite(array, name)
    return array


def positive_int(value: Any, name: str) -> int:
    """``value`` as a Python int ≥ 1 (numpy integers accepted, bool refused), else :class:`InvalidInput`."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise InvalidInput(f"{name} must be a positive integer, got {value!r}")
    return int(value)
