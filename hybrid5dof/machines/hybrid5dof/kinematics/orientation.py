"""The 2-parameter family of tool orientations the 5-DOF arm reaches (SPEC §4).

The third row of R = R(ψ, φ5) is [−r s5, (1 − c5)/2, −(1 + c5)/2] (r = √2/2): the base
vertical seen from the tool, w = Rᵀ e_z, always makes 45° with u = (0, 1, −1)/√2, i.e.
R32 − R33 = 1. Every rotation with this property is reached, by exactly one (ψ, φ5)
modulo 2π. The closest reachable rotation turns w onto that cone within the plane of
(w, u); the geodesic angle of that turn is the least possible, since any rotation
taking w to a vector v turns by at least the angle between w and v.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["nearest_reachable_rotation", "orientation_angles"]

Array = NDArray[np.float64]

_U = np.array([0.0, 1.0, -1.0]) / math.sqrt(2.0)
_CONE_ANGLE = math.pi / 4


def _axis_angle_matrix(axis: Array, angle: float) -> Array:
    """Rodrigues' formula for a unit ``axis`` [-] and ``angle`` [rad], 3×3."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def nearest_reachable_rotation(R: Array) -> tuple[Array, float]:
    """Closest reachable rotation to ``R`` and the geodesic angle between them.

    Args:
        R: a rotation matrix (already checked orthonormal with det +1), 3×3.

    Returns:
        (R_reachable 3×3, angle [rad] ≥ 0); the angle is 0 exactly on the reachable family.
    """
    w = R[2, :]
    angle_to_u = math.acos(min(1.0, max(-1.0, float(w @ _U))))
    delta = angle_to_u - _CONE_ANGLE
    cross = np.array([w[1] * _U[2] - w[2] * _U[1], w[2] * _U[0] - w[0] * _U[2], w[0] * _U[1] - w[1] * _U[0]])
    norm = float(np.linalg.norm(cross))
    # w = ±u: every direction across the cone is equally near; u ⟂ x, so x will do
    axis = cross / norm if norm > 1e-12 else np.array([1.0, 0.0, 0.0])
    # R' = R·Rot(n, −δ) gives R'ᵀ e_z = Rot(n, δ) w, which lies on the cone
    reachable = R @ _axis_angle_matrix(axis, -delta)
    return reachable, abs(delta)


def orientation_angles(R: Array) -> tuple[float, float]:
    """(ψ, φ5) [rad] in (−π, π] of a reachable rotation (SPEC §4 closed forms).

    φ5 = atan2(−√2 R31, −(R32 + R33)), ψ = atan2(R22 − R23, R13 − R12).
    """
    phi5 = math.atan2(-math.sqrt(2.0) * R[2, 0], -(R[2, 1] + R[2, 2]))
    psi = math.atan2(R[1, 1] - R[1, 2], R[0, 2] - R[0, 1])
    return psi, phi5
