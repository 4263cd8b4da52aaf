"""Input checks shared by the public functions (shapes, types, finiteness)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidInput, SimulationDiverged

__all__ = [
    "as_batch",
    "as_duration",
    "as_finite_array",
    "as_finite_float",
    "as_float_array",
    "as_matrix",
    "as_times",
    "as_vector",
    "check_finite_output",
    "check_rigid_transform",
    "fast_pair",
    "fast_triple",
    "fast_vector",
    "positive_int",
]

Array = NDArray[np.float64]

_FLOAT64 = np.dtype(np.float64)
_isfinite = math.isfinite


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


def _real_array(value: Any, must: str, name_entry: bool = True) -> NDArray[np.float64]:
    """``value`` as a float array, else :class:`InvalidInput` saying ``"{must}, got …"``.

    ``name_entry`` adds the first refused entry of a sequence to the message. A Python float or a
    real-kind ndarray (the hot paths) skips the entry walk.
    """
    if type(value) is not float and not (isinstance(value, np.ndarray) and value.dtype.kind in _REAL_KINDS):
        refused = _refused_entry(value)
        if refused is not None:
            entry = ""
            if name_entry and refused is not value:
                entry = f": {type(refused).__name__} {refused!r:.40} is not a real number"
            raise InvalidInput(f"{must}, got {value!r:.80}{entry} (strings, bools and complex numbers are refused)")
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInput(f"{must}, got {value!r}") from exc


def as_float_array(value: Any, name: str) -> NDArray[np.float64]:
    """``value`` as a float array of its own shape (NaN and inf kept), else :class:`InvalidInput` naming ``name``.

    Only real numbers pass: strings (even numeric ones), bools and complex numbers are refused.
    """
    return _real_array(value, f"{name} must be numeric")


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


# -- cheap checks of the per-state hot paths (Robot's dynamics, the closed-loop models) --------
def fast_vector(value: Any, shape: tuple[int], name: str) -> Array:
    """Return ``value`` as a finite float vector of shape ``shape`` = (n,) (cheap for ndarrays).

    A float64 ndarray of the right shape is accepted after one finiteness test on the
    sum of its entries (NaN or ±inf anywhere makes the sum non-finite); anything else,
    or a sum that overflows, goes through :func:`hybrid5dof._checks.as_vector`, which
    converts or raises :class:`InvalidInput` naming the entry.
    """
    try:
        if value.dtype is _FLOAT64 and value.shape == shape and _isfinite(sum(value.tolist())):
            return value
    except AttributeError:  # not an ndarray: convert and check below
        pass
    return as_vector(value, shape[0], name)


def fast_pair(q: Any, v: Any, q_shape: tuple[int], v_shape: tuple[int]) -> tuple[Array, Array]:
    """:func:`fast_vector` of ``q`` (shape ``q_shape``) and ``v`` (shape ``v_shape``), one sum test."""
    try:
        if (
            q.dtype is _FLOAT64
            and v.dtype is _FLOAT64
            and q.shape == q_shape
            and v.shape == v_shape
            and _isfinite(sum(q.tolist() + v.tolist()))
        ):
            return q, v
    except AttributeError:
        pass
    return as_vector(q, q_shape[0], "q"), as_vector(v, v_shape[0], "v")


def fast_triple(
    q: Any, v: Any, w: Any, q_shape: tuple[int], v_shape: tuple[int], w_name: str
) -> tuple[Array, Array, Array]:
    """:func:`fast_vector` of ``q``, ``v`` and ``w`` (``w`` shaped like ``v``), one sum test."""
    try:
        if (
            q.dtype is _FLOAT64
            and v.dtype is _FLOAT64
            and w.dtype is _FLOAT64
            and q.shape == q_shape
            and v.shape == v_shape
            and w.shape == v_shape
            and _isfinite(sum(q.tolist() + v.tolist() + w.tolist()))
        ):
            return q, v, w
    except AttributeError:
        pass
    return as_vector(q, q_shape[0], "q"), as_vector(v, v_shape[0], "v"), as_vector(w, v_shape[0], w_name)


def check_finite_output(out: Array, what: str, q: Array, v: Array) -> Array:
    """Return ``out`` if finite, else raise :class:`SimulationDiverged` naming the state.

    Finite inputs can still overflow (bias forces grow like v², so |v| ≳ 1e150 gives inf and
    ABA then NaN); one float sum catches NaN/inf cheaply, confirmed entry-wise.
    """
    if not _isfinite(sum(out.tolist())) and not np.isfinite(out).all():
        raise SimulationDiverged(
            f"{what} is not finite ({out.tolist()}) at q={q.tolist()}, v={v.tolist()}: "
            "the state overflows double precision"
        )
    return out


# -- times, durations, rigid transforms -------------------------------------------------------
def as_times(t: Any) -> tuple[Array, bool]:
    """Return ``t`` as a finite 1-D float array [s] and whether it was an array.

    Raises:
        InvalidInput: ``t`` is not a scalar or a 1-D array, or holds NaN/inf, a string, a bool or a
            complex number.
    """
    times = _real_array(t, "t must be a number or a 1-D array of times in s", name_entry=False)
    if times.ndim > 1:
        raise InvalidInput(f"t must be a scalar or have shape (N,), got shape {times.shape}")
    if not np.all(np.isfinite(times)):
        bad = int(np.argmax(~np.isfinite(times.reshape(-1))))
        raise InvalidInput(f"t must be finite; entry {bad} is {float(times.reshape(-1)[bad])!r}")
    return times.reshape(-1), times.ndim == 1


def as_duration(value: Any) -> float:
    """``value`` as a finite duration ≥ 0 [s].

    Raises:
        InvalidInput: non-numeric, NaN/inf or negative.
    """
    duration = as_finite_float(value, "duration")
    if duration < 0.0:
        raise InvalidInput(f"duration must be ≥ 0 s, got {duration!r}")
    return duration




def check_rigid_transform(T: Any, tol: float = 1e-9, name: str = "T") -> Array:
    """Return ``T`` as a float 4×4 rigid transform or raise :class:`InvalidInput`.

    Args:
        T: homogeneous transform, shape (4, 4); a ``pinocchio.SE3`` is accepted too.
        tol: tolerance on orthonormality, det R = 1 and the last row [0, 0, 0, 1].
        name: the argument's name in error messages.
    """
    if hasattr(T, "homogeneous"):
        T = T.homogeneous
    T = as_matrix(T, (4, 4), name)
    R = T[:3, :3]
    if np.max(np.abs(T[3] - [0.0, 0.0, 0.0, 1.0])) > tol:
        raise InvalidInput(
            f"{name} is not a homogeneous transform: its last row is {T[3].tolist()}, expected [0, 0, 0, 1]"
        )
    orthogonality = float(np.max(np.abs(R.T @ R - np.eye(3))))
    if orthogonality > tol:
        raise InvalidInput(
            f"{name}'s rotation block is not orthonormal: max |RᵀR − I| = {orthogonality:.3g} > {tol:.3g}"
        )
    det = float(np.linalg.det(R))
    if abs(det - 1.0) > tol:
        raise InvalidInput(
            f"{name}'s rotation block has det = {det:.6g}; a rotation needs det = +1 (reflections refused)"
        )
    return T
