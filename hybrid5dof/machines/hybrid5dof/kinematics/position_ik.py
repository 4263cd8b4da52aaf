"""Vectorised position inverse kinematics with a prescribed tool orientation (SPEC §4).

The tool point depends only on φ1, φ2, φ3 (p = [−L1 sin φ2, −φ1 − L1 cos φ2, −φ3 − L0]),
so a point fixes them; the orientation is then chosen through ψ = φ2 + φ4 and φ5.
Only the principal branch φ2 = −asin(px/L1) is returned: the other root, π + asin(px/L1),
lies beyond the parallel pair's singularity at |φ2| = 90°.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...._checks import as_batch, as_float_array
from ....errors import InvalidInput, UnreachablePose
from .._resolve import resolve_params
from ..params import Params
from .inverse import _PERIODIC, _REACH_SLACK, _TWO_PI, describe_violation, snap_to_limits

__all__ = ["inverse_position"]

Array = NDArray[np.float64]


def _shift_into_range(values: Array, lower: float, upper: float) -> Array:
    """Shift the entries of ``values`` [rad] outside [lower, upper] by 2πk into it where a turn fits.

    Entries already inside (and every entry of an unlimited joint) are left untouched, so a
    continuous input stays continuous; NaN entries stay NaN.
    """
    with np.errstate(invalid="ignore"):
        if np.all((values >= lower) & (values <= upper)):  # the usual case: nothing to shift (NaN goes on)
            return values
        up = values + _TWO_PI * np.ceil((lower - values) / _TWO_PI)  # smallest turn ≥ lower
        down = values + _TWO_PI * np.floor((upper - values) / _TWO_PI)  # largest turn ≤ upper
        shifted = np.where((values < lower) & (up <= upper), up, values)
        return np.where((values > upper) & (down >= lower), down, shifted)


def _per_point(value: Any, n: int, name: str) -> Array:
    array = as_float_array(value, name)
    if array.ndim > 1 or (array.ndim == 1 and array.shape[0] != n):
        raise InvalidInput(f"{name} must be a scalar or have shape ({n},), got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InvalidInput(f"{name} must be finite (NaN and inf are refused), got {array!r}")
    return np.broadcast_to(array, (n,))


def inverse_position(
    points: Any,
    psi: Any = 0.0,
    phi5: Any = 0.0,
    params: Params | None = None,
    *,
    within_limits: bool = True,
    strict: bool = False,
) -> tuple[Array, Any]:
    """Joint vectors that put the tool point at ``points`` with orientation (ψ, φ5).

    Args:
        points: tool point(s) in the base frame [m], shape (3,) or (N, 3).
        psi: tool heading ψ = φ2 + φ4 [rad], scalar or shape (N,); φ4 = ψ − φ2 (not wrapped,
            so a continuous ψ(t) gives a continuous φ4(t)).
        phi5: angle of the 45° joint [rad], scalar or shape (N,).
            Where φ4 or φ5 has finite limits, a value outside them is shifted by a whole
            number of turns into them when one fits (the same pose).
        params: parameter set (reference when ``None``).
        within_limits: include the joint limits in ``reachable``.
        strict: raise on the first unreachable point instead of flagging it.

    Returns:
        ``(q, reachable)``: q [φ1 m, φ2 rad, φ3 m, φ4 rad, φ5 rad] of shape (5,) or (N, 5), and
        a bool (or (N,) bool mask). Points with |px| > L1 have no solution: their rows are NaN
        and False. With ``within_limits`` rows outside the joint limits are False but keep
        their (out-of-limit) values.

    Raises:
        InvalidInput: wrong shapes, NaN or inf.
        UnreachablePose: only with ``strict``; names the first failing point, joint, value, range.
    """
    p = resolve_params(params)
    pts, batched = as_batch(points, 3, "points")
    n = pts.shape[0]
    psi_n, phi5_n = _per_point(psi, n, "psi"), _per_point(phi5, n, "phi5")
    px, py, pz = pts.T
    ratio = px / p.L1
    solvable = np.abs(ratio) <= 1.0 + _REACH_SLACK
    with np.errstate(invalid="ignore"):
        phi2 = -np.arcsin(np.clip(ratio, -1.0, 1.0))
    q = np.empty((n, 5))
    q[:, 0] = -py - p.L1 * np.cos(phi2)
    q[:, 1] = phi2
    q[:, 2] = -p.L0 - pz
    q[:, 3] = psi_n - phi2
    q[:, 4] = phi5_n
    for joint in _PERIODIC:
        q[:, joint] = _shift_into_range(q[:, joint], p.lower[joint], p.upper[joint])
    q[~solvable] = np.nan
    reachable = solvable.copy()
    if within_limits:
        # values within round-off of a limit are put on it (e.g. φ3 = 1.2 + 2e-16 from FK)
        q, near = snap_to_limits(q, p.lower, p.upper)
        reachable &= np.all(near, axis=1)
    if strict and not np.all(reachable):
        _raise_first_failure(pts, q, solvable, p)
    if batched:
        return q, reachable
    return q[0], bool(reachable[0])


def _raise_first_failure(pts: Array, q: Array, solvable: Array, p: Params) -> None:
    lower, upper = p.lower, p.upper
    for index in range(pts.shape[0]):
        if not solvable[index]:
            px = pts[index, 0]
            raise UnreachablePose(
                f"point {index} {pts[index].tolist()} m is unreachable: |px| = {abs(px):.6g} m exceeds the "
                f"arm length L1 = {p.L1:.6g} m by {abs(px) - p.L1:.6g} m"
            )
        for joint in range(5):
            if not lower[joint] <= q[index, joint] <= upper[joint]:
                value_text, range_text = describe_violation(joint, q[index, joint], lower[joint], upper[joint])
                raise UnreachablePose(
                    f"point {index} {pts[index].tolist()} m needs {value_text}, outside its range {range_text}"
                )
