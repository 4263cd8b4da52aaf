"""Closed-form inverse kinematics of a full tool pose (SPEC §4), verified by the FK.

φ3 = −L0 − pz; φ2 = −asin(px/L1) or π + asin(px/L1); φ1 = −py − L1 cos φ2;
φ5 = atan2(−√2 R31, −(R32 + R33)); φ4 = atan2(R22 − R23, R13 − R12) − φ2.
A reachable pose has exactly these two solutions (modulo 2π on φ4, φ5); only the first
can lie inside the reference φ2 limits. The report's eqs. 3 and 6 give spurious branches
and never check that the orientation is reachable (R32 − R33 = 1); this module does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import NDArray

from ...._checks import as_finite_float, as_vector, check_rigid_transform
from ....errors import Hybrid5dofError, InvalidInput, UnreachablePose
from .._resolve import resolve_params
from ..params import JOINT_NAMES, Params
from .forward import forward
from .orientation import nearest_reachable_rotation, orientation_angles

__all__ = ["LIMIT_SLACK", "ApproximateIK", "check_rigid_transform", "describe_violation", "inverse", "snap_to_limits"]

Array = NDArray[np.float64]

_TWO_PI = 2.0 * math.pi
# |px| may exceed L1 by rounding only (points computed by FK at |φ2| = 90°).
_REACH_SLACK = 1e-12
_PERIODIC = (3, 4)  # φ4, φ5: continuous joints, defined modulo 2π
#: Joint values this close to a limit [m or rad] count as on it (round-off of FK/IK).
LIMIT_SLACK = 1e-12


@dataclass(frozen=True)
class ApproximateIK:
    """Result of :func:`inverse` with ``approximate=True``.

    Attributes:
        solutions: joint vectors (5,) reaching ``reachable_T`` exactly.
        residual_angle: geodesic angle between the requested and the reached orientation [rad].
        reachable_T: the closest reachable pose (same position), 4×4.
    """

    solutions: list[Array]
    residual_angle: float
    reachable_T: Array


def _wrap(angle: float) -> float:
    """Wrap to (−π, π]."""
    wrapped = math.pi - (math.pi - angle) % _TWO_PI
    # just above −π the remainder rounds to 2π − ulp and the result to −π itself
    return math.pi if wrapped <= -math.pi else wrapped


def _place(angle: float, reference: float, lower: float, upper: float) -> float:
    """Shift ``angle`` by 2πk to be nearest ``reference``, inside [lower, upper] if possible."""
    value = angle + _TWO_PI * round((reference - angle) / _TWO_PI)
    if lower <= value <= upper:
        return value
    shifts = []
    if math.isfinite(lower):
        shifts.append(math.ceil((lower - angle) / _TWO_PI))
    if math.isfinite(upper):
        shifts.append(math.floor((upper - angle) / _TWO_PI))
    inside = [angle + _TWO_PI * k for k in shifts if lower <= angle + _TWO_PI * k <= upper]
    return min(inside, key=lambda v: abs(v - reference)) if inside else value


def describe_violation(joint: int, value: float, lower: float, upper: float) -> tuple[str, str]:
    """Texts for joint ``joint`` (0..4) at ``value`` outside [lower, upper] (m or rad).

    Returns:
        ``("phi2 = 1.2 rad (68.755°)", "[-0.925025, 0.925025] rad by 0.274975 rad")``: the value
        (degrees added for angles) and the range with the excess.
    """
    excess = lower - value if value < lower else value - upper
    unit = "m" if joint in (0, 2) else "rad"
    degrees = f" ({math.degrees(value):.3f}°)" if unit == "rad" else ""
    return (
        f"{JOINT_NAMES[joint]} = {value:.6g} {unit}{degrees}",
        f"[{lower:.6g}, {upper:.6g}] {unit} by {excess:.6g} {unit}",
    )


def snap_to_limits(q: Array, lower: Array, upper: Array) -> tuple[Array, NDArray[np.bool_]]:
    """Put joint values within :data:`LIMIT_SLACK` of a limit on it (round-off of FK/IK).

    Args:
        q: joint values [m or rad], shape (5,) or (N, 5); NaN allowed.
        lower, upper: joint limits, shape (5,).

    Returns:
        ``(q_snapped, near)``: a new array, and the mask of values within the limits widened
        by :data:`LIMIT_SLACK` (NaN entries are False), same shape as ``q``.
    """
    near = (q >= lower - LIMIT_SLACK) & (q <= upper + LIMIT_SLACK)
    return np.where(near, np.clip(q, lower, upper), q), near


def _limit_violations(q: Array, lower: Array, upper: Array) -> list[str]:
    """Describe each joint outside its range; values within rounding of a limit are put on it (in place)."""
    q[:] = snap_to_limits(q, lower, upper)[0]
    messages = []
    for joint in range(5):
        if not lower[joint] <= q[joint] <= upper[joint]:
            value_text, range_text = describe_violation(joint, q[joint], lower[joint], upper[joint])
            messages.append(f"{value_text} is outside {range_text}")
    return messages


def _branches(T: Array, p: Params) -> list[tuple[str, Array]]:
    """The exact solutions of a reachable pose, φ4 and φ5 wrapped to (−π, π]."""
    px, py, pz = T[:3, 3]
    ratio = px / p.L1
    if abs(ratio) > 1.0 + _REACH_SLACK:
        raise UnreachablePose(
            f"tool point {T[:3, 3].tolist()} m is out of reach: |px| = {abs(px):.6g} m exceeds the arm length "
            f"L1 = {p.L1:.6g} m by {abs(px) - p.L1:.6g} m"
        )
    principal = -math.asin(max(-1.0, min(1.0, ratio)))
    psi, phi5 = orientation_angles(T[:3, :3])
    branches: list[tuple[str, Array]] = []
    for label, phi2 in (("phi2 = -asin(px/L1)", principal), ("phi2 = pi + asin(px/L1)", _wrap(math.pi - principal))):
        if branches and abs(_wrap(phi2 - branches[0][1][1])) < 1e-12:
            continue  # |px| = L1: the two roots coincide
        q = np.array([-py - p.L1 * math.cos(phi2), phi2, -p.L0 - pz, _wrap(psi - phi2), _wrap(phi5)])
        branches.append((label, q))
    return branches


def _check_seed(seed: Any, tol: float) -> Array:
    """The seed as a finite (5,) vector whose φ4, φ5 are small enough to place a turn within ``tol``."""
    seed_q = as_vector(seed, 5, "seed")
    # a value near |seed| carries a rounding of up to |seed|·2⁻⁵²; keep it 16 times below tol
    largest = tol * 2.0**48
    for joint in _PERIODIC:
        if abs(seed_q[joint]) > largest:
            raise InvalidInput(
                f"seed {JOINT_NAMES[joint]} = {seed_q[joint]:.6g} rad is too large to place a solution near it "
                f"to tol = {tol:.3g}: |seed {JOINT_NAMES[joint]}| must be ≤ {largest:.6g} rad"
            )
    return seed_q


def _verify(qs: Array, T: Array, p: Params, tol: float) -> None:
    """Raise unless the closed-form FK of every row of ``qs`` (N, 5) gives ``T``."""
    error = np.abs(forward(qs, p) - T)
    rotation_error, position_error = float(error[:, :3, :3].max()), float(error[:, :3, 3].max())
    if rotation_error > tol or position_error > tol * max(1.0, float(np.max(np.abs(T[:3, 3])))):
        raise Hybrid5dofError(
            f"internal check failed: FK of the IK solutions {qs.tolist()} misses the target by "
            f"{rotation_error:.3g} (rotation entries) and {position_error:.3g} m; please report this"
        )


@overload
def inverse(
    T: Any, params: Params | None = ..., *, within_limits: bool = ..., seed: Any = ...,
    approximate: Literal[False] = ..., tol: float = ...,
) -> list[Array]: ...
@overload
def inverse(
    T: Any, params: Params | None = ..., *, within_limits: bool = ..., seed: Any = ...,
    approximate: Literal[True], tol: float = ...,
) -> ApproximateIK: ...
def inverse(
    T: Any,
    params: Params | None = None,
    *,
    within_limits: bool = True,
    seed: Any = None,
    approximate: bool = False,
    tol: float = 1e-9,
) -> list[Array] | ApproximateIK:
    """Every exact joint solution of a tool pose, each verified by the closed-form FK.

    Args:
        T: target tool pose in the base frame, 4×4 homogeneous transform [m] or ``pinocchio.SE3``.
        params: parameter set (reference when ``None``).
        within_limits: return only solutions inside the joint limits (else both φ2 branches).
        seed: a joint vector (5,); φ4, φ5 of each solution are then shifted by 2πk to be
            nearest the seed and solutions are ordered nearest first (continuous trajectories).
            Without a seed φ4, φ5 are wrapped to (−π, π].
        approximate: if the orientation is not reachable, solve for the closest reachable
            orientation at the same position and return an :class:`ApproximateIK`.
        tol: tolerance on the rigid-transform checks, on the distance to the reachable
            orientation family [rad] and on the FK verification.

    Returns:
        A list of joint vectors (5,) [φ1 m, φ2 rad, φ3 m, φ4 rad, φ5 rad]; with
        ``approximate=True`` an :class:`ApproximateIK` instead.

    Raises:
        UnreachablePose: T is not a finite 4×4 rigid transform (shape, NaN, non-orthonormal,
            det ≠ 1, bad last row); the orientation is outside the reachable family
            R32 − R33 = 1 (with the angular distance; unless ``approximate``); |px| > L1; or
            no solution lies inside the joint limits (each joint that leaves its range and
            by how much).
        InvalidInput: a bad seed (shape, NaN/inf, |φ4| or |φ5| > tol·2⁴⁸ rad, where a whole
            turn can no longer be placed to ``tol``) or a bad tol.
    """
    p = resolve_params(params)
    tol = as_finite_float(tol, "tol")
    if tol <= 0.0:
        raise InvalidInput(f"tol must be > 0, got {tol!r}")
    try:
        T = check_rigid_transform(T, tol)
    except InvalidInput as exc:  # an impossible pose is unreachable too (UnreachablePose ⊂ InvalidInput)
        raise UnreachablePose(f"target is not a rigid transform: {exc}") from exc
    seed_q = None if seed is None else _check_seed(seed, tol)
    reachable_R, residual = nearest_reachable_rotation(T[:3, :3])
    if residual > tol and not approximate:
        raise UnreachablePose(
            f"orientation is outside the reachable family of the 5-DOF arm: R32 − R33 = "
            f"{T[2, 1] - T[2, 2]:.9g} (must be 1); the nearest reachable orientation is "
            f"{residual:.6g} rad ({math.degrees(residual):.4f}°) away (use approximate=True to accept it)"
        )
    target = T.copy()
    target[:3, :3] = reachable_R
    lower, upper = p.lower, p.upper
    branches = _branches(target, p)
    for _, q in branches:
        for joint in _PERIODIC:
            reference = q[joint] if seed_q is None else seed_q[joint]
            q[joint] = _place(q[joint], reference, lower[joint], upper[joint])
    _verify(np.array([q for _, q in branches]), target, p, tol)
    solutions, rejected = [], []
    for label, q in branches:
        violations = _limit_violations(q, lower, upper)
        if within_limits and violations:
            rejected.append(f"branch {label}: " + "; ".join(violations))
        else:
            solutions.append(q)
    if not solutions:
        raise UnreachablePose(f"pose has no solution inside the joint limits: {' | '.join(rejected)}")
    if seed_q is not None:
        solutions.sort(key=lambda q: float(np.linalg.norm(q - seed_q)))
    if approximate:
        return ApproximateIK(solutions, residual, target)
    return solutions
