"""The tool axis of the hybrid robot and its two angles ψ = φ2 + φ4 and φ5, in closed form.

The tool z axis (third column of R in SPEC §4) is, with r = √2/2 and h = (1 − cos φ5)/2,

    a = (r sin φ5 sin ψ + h cos ψ,  r sin φ5 cos ψ − h sin ψ,  −(1 + cos φ5)/2).

So cos φ5 = −2 a_z − 1 (a reaches the whole lower hemisphere a_z ≤ 0, φ5 = ±acos(−2 a_z − 1):
two branches) and ψ = atan2(r sin φ5, h) − atan2(a_y, a_x). The rotation about the tool axis is
not prescribed (it is the spindle's): the axis fixes (ψ, φ5) up to the branch. At the pole
a = (0, 0, −1) (φ5 = 0) ψ is undetermined: φ5 sweeps the axis through the pole while ψ stays put.
The rates follow by implicit differentiation of a(ψ, φ5): ȧ = J [ψ̇, φ̇5], with
∂a/∂ψ = (a_y, −a_x, 0), singular at the pole (|∂a/∂ψ| = sin of the axis' angle from the pole).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["POLE_AXIS", "angle_from_pole", "axis_from_angles", "axis_jacobian", "axis_rates", "branch_angles"]

Array = NDArray[np.float64]

_R = math.sqrt(0.5)
#: The pole: the tool axis (base frame) along φ4's axis, where ψ is undetermined.
POLE_AXIS = np.array([0.0, 0.0, -1.0])
POLE_AXIS.flags.writeable = False


def axis_from_angles(psi: Array, phi5: Array) -> Array:
    """Tool axes (N, 3) at angles ψ, φ5 [rad] (N,): the closed form above."""
    s5, c5, sp, cp = np.sin(phi5), np.cos(phi5), np.sin(psi), np.cos(psi)
    h = 0.5 * (1.0 - c5)
    return np.column_stack([_R * s5 * sp + h * cp, _R * s5 * cp - h * sp, -0.5 * (1.0 + c5)])


def angle_from_pole(axis: Array) -> Array:
    """Angle [rad] (N,) between each axis (N, 3) and the pole (0, 0, −1), by atan2 (accurate near 0)."""
    return np.arctan2(np.hypot(axis[:, 0], axis[:, 1]), -axis[:, 2])


def branch_angles(axis: Array, sign: float) -> tuple[Array, Array]:
    """(ψ, φ5) [rad] (N,) of the branch with sign(φ5) = ``sign``; ψ in (−π, π], meaningless at the pole.

    h = (1 − cos φ5)/2 = sin²(φ5/2) is taken from the horizontal part b of the axis,
    h = |b|²/(1 + √(1 − |b|²)) (from |b|² = h (2 − h)), near the pole, where 1 + a_z loses every
    digit, and as 1 + a_z near the equator; φ5/2 = atan2(√h, √(1 − h)).

    Args:
        axis: unit tool axes (N, 3) with a_z ≤ 0 (checked by the caller).
        sign: +1 or −1.
    """
    b2 = np.minimum(axis[:, 0] ** 2 + axis[:, 1] ** 2, 1.0)
    h = np.where(axis[:, 2] < -0.5, b2 / (1.0 + np.sqrt(1.0 - b2)), 1.0 + axis[:, 2])
    h = np.clip(h, 0.0, 1.0)
    phi5 = sign * 2.0 * np.arctan2(np.sqrt(h), np.sqrt(1.0 - h))
    psi = np.arctan2(_R * np.sin(phi5), h) - np.arctan2(axis[:, 1], axis[:, 0])
    return np.angle(np.exp(1j * psi)), phi5


def axis_jacobian(psi: Array, phi5: Array) -> tuple[Array, Array, Array, Array, Array]:
    """∂a/∂ψ, ∂a/∂φ5 and the second derivatives ∂²a/∂ψ², ∂²a/∂ψ∂φ5, ∂²a/∂φ5², each (N, 3)."""
    s5, c5, sp, cp = np.sin(phi5), np.cos(phi5), np.sin(psi), np.cos(psi)
    A, B = _R * s5, 0.5 * (1.0 - c5)
    dA, dB, ddA, ddB = _R * c5, 0.5 * s5, -_R * s5, 0.5 * c5
    zero = np.zeros_like(psi)
    a_psi = np.column_stack([A * cp - B * sp, -A * sp - B * cp, zero])
    a_5 = np.column_stack([dA * sp + dB * cp, dA * cp - dB * sp, 0.5 * s5])
    a_psipsi = np.column_stack([-(A * sp + B * cp), -(A * cp - B * sp), zero])
    a_psi5 = np.column_stack([dA * cp - dB * sp, -dA * sp - dB * cp, zero])
    a_55 = np.column_stack([ddA * sp + ddB * cp, ddA * cp - ddB * sp, 0.5 * c5])
    return a_psi, a_5, a_psipsi, a_psi5, a_55


def _solve(c1: Array, c2: Array, rhs: Array) -> tuple[Array, Array]:
    """Least-squares x (2 × (N,)) of [c1 c2] x = rhs (rhs lies in their span: the sphere's tangent plane)."""
    g11, g12, g22 = (c1 * c1).sum(1), (c1 * c2).sum(1), (c2 * c2).sum(1)
    r1, r2 = (c1 * rhs).sum(1), (c2 * rhs).sum(1)
    det = g11 * g22 - g12 * g12
    with np.errstate(divide="ignore", invalid="ignore"):  # det = 0 at the pole: the caller replaces those
        return (g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det


def axis_rates(psi: Array, phi5: Array, axis_rate: Array, axis_acc: Array) -> tuple[Array, Array, Array, Array]:
    """(ψ̇, φ̇5, ψ̈, φ̈5) from the axis rate ȧ [1/s] and ä [1/s²] (N, 3): exact away from the pole.

    ä = J [ψ̈, φ̈5] + a_ψψ ψ̇² + 2 a_ψ5 ψ̇ φ̇5 + a_55 φ̇5². The conditioning degrades as 1/sin θ near
    the pole (θ: angle from the pole) and as 1/|π − |φ5|| near the equator (a horizontal axis, where
    ∂a/∂ψ ∥ ∂a/∂φ5); callers switch to a stencil within ~1e-6 rad of either (NaN rows exactly there).
    """
    a_psi, a_5, a_psipsi, a_psi5, a_55 = axis_jacobian(psi, phi5)
    psi_d, phi5_d = _solve(a_psi, a_5, axis_rate)
    w1, w2 = psi_d[:, None], phi5_d[:, None]
    with np.errstate(invalid="ignore"):  # NaN rows of a singular solve (pole, equator): the caller replaces them
        curvature = a_psipsi * w1 * w1 + 2.0 * a_psi5 * w1 * w2 + a_55 * w2 * w2
    psi_dd, phi5_dd = _solve(a_psi, a_5, axis_acc - curvature)
    return psi_d, phi5_d, psi_dd, phi5_dd
