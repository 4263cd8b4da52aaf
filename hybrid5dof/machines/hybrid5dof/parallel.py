"""Actuator-space kinematics and statics of the parallel pair (SPEC §4).

The two ball-screw nuts X1 (screw S1 at x0 = −L3/2) and X2 (S2 at x0 = +L3/2) are
measured along −y0 with the same zero as φ1. The swing rod passes through the
turntable centre with direction (cos φ2, −sin φ2, 0), so it meets the screws at

    X1 = φ1 − (L3/2) tan φ2,    X2 = φ1 + (L3/2) tan φ2,
    φ1 = (X1 + X2)/2,           tan φ2 = (X2 − X1)/L3.

The map is singular when the rod turns parallel to the screws (|φ2| → 90°): there
∂X/∂φ2 = ±L3/(2 cos²φ2) blows up. Every function here refuses configurations with
|φ2| ≥ :data:`SINGULAR_PHI2` (89.9°, i.e. cos φ2 < 1.745e−3) with
:class:`SingularConfiguration`. Configurations beyond 90° cannot be reached by the
mechanism either (the turntable would have to pass through the singularity).

Every function is vectorised: arguments broadcast together (any shapes; shapes that do not
broadcast raise :class:`~hybrid5dof.errors.InvalidInput`), scalars in give Python floats out.
Efforts: F = (F1, F2) nut forces [N]; τ = (τ1 [N], τ2 [N·m]) the equivalent joint efforts of
φ1, φ2, related by virtual work τ = (∂X/∂φ)ᵀ F.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._checks import as_finite_array
from ...errors import InvalidInput, JointLimitViolation, SingularConfiguration
from ._resolve import resolve_params
from .params import Params

__all__ = [
    "SINGULAR_PHI2",
    "actuator_forces",
    "actuator_jacobian",
    "actuator_velocities",
    "check_screw_strokes",
    "check_singularity",
    "equivalent_joints",
    "from_actuators",
    "inverse_actuator_jacobian",
    "joint_efforts",
    "joint_velocities",
    "nut_positions",
    "screw_forces",
    "to_actuators",
]

#: |φ2| at and beyond which the parallel pair counts as singular [rad] (89.9°).
SINGULAR_PHI2 = math.radians(89.9)

Array = NDArray[np.float64]


def _pairs(value: Any, name: str) -> Array:
    array = as_finite_array(value, name)
    if array.ndim == 0 or array.shape[-1] != 2:
        raise InvalidInput(f"{name} must have shape (2,) or (..., 2), got shape {array.shape}")
    return array


def _broadcast(first: Array, first_name: str, second_shape: tuple[int, ...], second_name: str) -> None:
    """Raise :class:`InvalidInput` unless ``first`` and an array of ``second_shape`` broadcast."""
    try:
        np.broadcast_shapes(first.shape, second_shape)
    except ValueError as exc:
        raise InvalidInput(
            f"{first_name} of shape {first.shape} and {second_name} of shape {second_shape} do not broadcast "
            f"together (numpy broadcasting rules)"
        ) from exc


def _map_pairs(phi2: Any, pairs: Any, name: str, matrices: Any, transpose: bool) -> Array:
    """Apply the 2×2 map ``matrices(phi2)`` (or its transpose) to ``pairs`` of shape S + (2,)."""
    vectors = _pairs(pairs, name)
    phi2_array = as_finite_array(phi2, "phi2")
    try:
        np.broadcast_shapes(phi2_array.shape, vectors.shape[:-1])
    except ValueError as exc:
        raise InvalidInput(
            f"{name} of shape {vectors.shape} does not match phi2 of shape {phi2_array.shape}: "
            f"it must have shape phi2.shape + (2,) (numpy broadcasting allowed)"
        ) from exc
    return np.einsum("...ji,...j->...i" if transpose else "...ij,...j->...i", matrices(phi2_array), vectors)


def _out(array: Array) -> Any:
    return float(array) if array.ndim == 0 else array


def check_singularity(phi2: Any) -> Array:
    """Return φ2 as a finite array, or raise if any entry is at or beyond the singularity.

    Args:
        phi2: turntable angle(s) [rad], any shape.

    Raises:
        InvalidInput: non-numeric, NaN or inf.
        SingularConfiguration: some |φ2| ≥ :data:`SINGULAR_PHI2` (89.9°).
    """
    phi2 = as_finite_array(phi2, "phi2")
    bad = np.abs(phi2) >= SINGULAR_PHI2
    if np.any(bad):
        where = tuple(int(i) for i in np.argwhere(bad)[0])
        value = float(phi2[where])
        raise SingularConfiguration(
            f"phi2{list(where) if where else ''} = {value:.6g} rad ({math.degrees(value):.4f}°) is at or beyond the "
            f"parallel-pair singularity: |phi2| must be < {math.degrees(SINGULAR_PHI2):.1f}° "
            f"(the swing rod turns parallel to the screws at 90°)"
        )
    return phi2


def check_screw_strokes(X1: Any, X2: Any, params: Params | None = None) -> None:
    """Raise :class:`JointLimitViolation` if a nut position leaves ``params.screw_stroke``.

    Args:
        X1, X2: nut positions on screws S1, S2 along −y0 [m], broadcastable shapes.
        params: parameter set (reference when ``None``).
    """
    lo, hi = resolve_params(params).screw_stroke
    for screw, name, value in (("S1", "X1", X1), ("S2", "X2", X2)):
        values = as_finite_array(value, name)
        bad = (values < lo) | (values > hi)
        if np.any(bad):
            where = tuple(int(i) for i in np.argwhere(bad)[0])
            x = float(values[where])
            excess = lo - x if x < lo else x - hi
            raise JointLimitViolation(
                f"screw {screw}: nut position {name}{list(where) if where else ''} = {x:.6g} m is outside the "
                f"stroke [{lo:.6g}, {hi:.6g}] m by {excess:.6g} m"
            )


def nut_positions(phi1: Any, phi2: Any, L3: float) -> tuple[Any, Any]:
    """The loop closure's geometry, no checks: ``X1,2 = φ1 ∓ (L3/2) tan φ2`` [m] (hot paths).

    Args:
        phi1: turntable position [m]; phi2: turntable angle [rad]; L3: screw spacing [m].
            Floats or broadcastable arrays, already checked by the caller.
    """
    offset = 0.5 * L3 * np.tan(phi2)
    return phi1 - offset, phi1 + offset


def equivalent_joints(X1: Any, X2: Any, L3: float) -> tuple[Any, Any]:
    """Inverse of :func:`nut_positions`, no checks: ``φ1 = (X1+X2)/2``, ``φ2 = atan((X2−X1)/L3)``."""
    return 0.5 * (X1 + X2), np.arctan((X2 - X1) / L3)


def to_actuators(phi1: Any, phi2: Any, params: Params | None = None, *, check: bool = True) -> tuple[Any, Any]:
    """Nut positions from the equivalent joints: X1,2 = φ1 ∓ (L3/2) tan φ2.

    Args:
        phi1: turntable position along −y0 [m]; any shape broadcastable with ``phi2``.
        phi2: turntable angle [rad], |φ2| < 89.9°.
        params: parameter set (reference when ``None``); uses L3 and screw_stroke.
        check: verify the screw strokes (the singularity is always checked).

    Returns:
        (X1, X2) [m], floats for scalar input, else arrays of the broadcast shape.

    Raises:
        SingularConfiguration: |φ2| ≥ 89.9°.
        JointLimitViolation: a nut leaves its stroke (only with ``check``).
    """
    p = resolve_params(params)
    phi1 = as_finite_array(phi1, "phi1")
    phi2 = check_singularity(phi2)
    _broadcast(phi1, "phi1", phi2.shape, "phi2")
    X1, X2 = nut_positions(phi1, phi2, p.L3)
    if check:
        check_screw_strokes(X1, X2, p)
    return _out(X1), _out(X2)


def from_actuators(X1: Any, X2: Any, params: Params | None = None, *, check: bool = True) -> tuple[Any, Any]:
    """Equivalent joints from the nut positions: φ1 = (X1+X2)/2, φ2 = atan((X2−X1)/L3).

    Args:
        X1, X2: nut positions on S1, S2 along −y0 [m], broadcastable shapes.
        params: parameter set (reference when ``None``).
        check: verify that the nut positions lie in ``params.screw_stroke``.

    Returns:
        (φ1 [m], φ2 [rad] in (−π/2, π/2)), floats for scalar input.

    Raises:
        JointLimitViolation: a nut position is outside its stroke (only with ``check``).
        SingularConfiguration: |X2 − X1| so large that |φ2| ≥ 89.9°.
    """
    p = resolve_params(params)
    X1, X2 = as_finite_array(X1, "X1"), as_finite_array(X2, "X2")
    _broadcast(X1, "X1", X2.shape, "X2")
    if check:
        check_screw_strokes(X1, X2, p)
    phi1, phi2 = equivalent_joints(X1, X2, p.L3)
    return _out(phi1), _out(check_singularity(phi2))


def actuator_jacobian(phi2: Any, params: Params | None = None) -> Any:
    """∂X/∂φ = [[1, −L3/(2cos²φ2)], [1, L3/(2cos²φ2)]] (rows X1, X2; columns φ1, φ2).

    Args:
        phi2: turntable angle(s) [rad], scalar or any shape S.

    Returns:
        Shape (2, 2) for a scalar, else S + (2, 2). Units: column 1 dimensionless,
        column 2 [m/rad].
    """
    p = resolve_params(params)
    phi2 = check_singularity(phi2)
    slope = 0.5 * p.L3 / np.cos(phi2) ** 2
    J = np.empty((*phi2.shape, 2, 2))
    J[..., :, 0] = 1.0
    J[..., 0, 1] = -slope
    J[..., 1, 1] = slope
    return J


def inverse_actuator_jacobian(phi2: Any, params: Params | None = None) -> Any:
    """∂φ/∂X = [[1/2, 1/2], [−cos²φ2/L3, cos²φ2/L3]] (rows φ1, φ2; columns X1, X2).

    Args:
        phi2: turntable angle(s) [rad], scalar or any shape S.

    Returns:
        Shape (2, 2) for a scalar, else S + (2, 2). Row 2 in [rad/m].
    """
    p = resolve_params(params)
    phi2 = check_singularity(phi2)
    gain = np.cos(phi2) ** 2 / p.L3
    Jinv = np.empty((*phi2.shape, 2, 2))
    Jinv[..., 0, :] = 0.5
    Jinv[..., 1, 0] = -gain
    Jinv[..., 1, 1] = gain
    return Jinv


def actuator_velocities(phi2: Any, phi_dot: Any, params: Params | None = None) -> Array:
    """Nut speeds Ẋ = (∂X/∂φ) φ̇.

    Args:
        phi2: turntable angle(s) [rad], shape S (scalar allowed).
        phi_dot: (φ̇1 [m/s], φ̇2 [rad/s]), shape S + (2,) (broadcasting allowed).

    Returns:
        (Ẋ1, Ẋ2) [m/s], the broadcast shape (..., 2).
    """
    return _map_pairs(phi2, phi_dot, "phi_dot", lambda a: actuator_jacobian(a, params), transpose=False)


def joint_velocities(phi2: Any, X_dot: Any, params: Params | None = None) -> Array:
    """Equivalent joint speeds φ̇ = (∂φ/∂X) Ẋ.

    Args:
        phi2: turntable angle(s) [rad], shape S.
        X_dot: (Ẋ1, Ẋ2) [m/s], shape S + (2,).

    Returns:
        (φ̇1 [m/s], φ̇2 [rad/s]), shape (..., 2).
    """
    return _map_pairs(phi2, X_dot, "X_dot", lambda a: inverse_actuator_jacobian(a, params), transpose=False)


def actuator_forces(phi2: Any, tau12: Any, params: Params | None = None) -> Array:
    """Nut forces F that produce the equivalent joint efforts: solves τ = (∂X/∂φ)ᵀ F.

    F = (∂φ/∂X)ᵀ τ, i.e. F1,2 = τ1/2 ∓ τ2 cos²φ2 / L3.

    Args:
        phi2: turntable angle(s) [rad], shape S.
        tau12: (τ1 [N] on φ1, τ2 [N·m] on φ2), shape S + (2,).

    Returns:
        (F1, F2) [N] along the screws (positive along −y0, like X), shape (..., 2).
    """
    return _map_pairs(phi2, tau12, "tau12", lambda a: inverse_actuator_jacobian(a, params), transpose=True)


def screw_forces(phi2: float, tau1: float, tau2: float, L3: float) -> tuple[float, float]:
    """Nut forces ``(F1, F2)`` [N] that deliver the serial efforts τ1 [N], τ2 [N·m] at φ2 [rad].

    Virtual work, ``F = (∂X/∂φ)⁻ᵀ (τ1, τ2)``: ``F1,2 = τ1/2 ∓ τ2 cos²φ2 / L3`` (``L3`` [m]). The
    scalar form of :func:`actuator_forces` for the hot paths (closed-loop inverse dynamics,
    the closed-loop plant): finite floats in, no broadcasting.

    Raises:
        SingularConfiguration: ``|φ2| ≥ 89.9°`` (the message of :func:`check_singularity`).
    """
    if not abs(phi2) < SINGULAR_PHI2:
        check_singularity(phi2)
    k = math.cos(phi2) ** 2 / L3
    return 0.5 * tau1 - k * tau2, 0.5 * tau1 + k * tau2


def joint_efforts(phi2: Any, F: Any, params: Params | None = None) -> Array:
    """Equivalent joint efforts of nut forces: τ = (∂X/∂φ)ᵀ F.

    Args:
        phi2: turntable angle(s) [rad], shape S.
        F: (F1, F2) [N], shape S + (2,).

    Returns:
        (τ1 [N], τ2 [N·m]), shape (..., 2).
    """
    return _map_pairs(phi2, F, "F", lambda a: actuator_jacobian(a, params), transpose=True)
