"""Closed-form forward kinematics of SPEC §4 (hand-derived, independent of Pinocchio)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...._checks import as_batch
from .._resolve import resolve_params
from ..params import Params

__all__ = ["forward", "tool_point"]

_R = np.sqrt(0.5)  # cos 45° = sin 45°, the tilt of the φ5 axis (also used by jacobian.py)


def tool_point(phi1: Any, phi2: Any, phi3: Any, params: Params) -> tuple[Any, Any, Any]:
    """Tool point (x, y, z) [m] = (−L1 sin φ2, −φ1 − L1 cos φ2, −φ3 − L0) of SPEC §4, no checks.

    Args:
        phi1: φ1 [m]; phi2: φ2 [rad]; phi3: φ3 [m]: floats or broadcastable arrays, already checked.
        params: parameter set; L0 and L1 are used.

    Returns:
        The three coordinates, each of the broadcast shape (φ4, φ5 turn the tool about this point).
    """
    return -params.L1 * np.sin(phi2), -phi1 - params.L1 * np.cos(phi2), -phi3 - params.L0


def forward(q: Any, params: Params | None = None) -> NDArray[np.float64]:
    """Tool pose in the base frame from the closed form of SPEC §4.

    Args:
        q: joint vector [φ1 m, φ2 rad, φ3 m, φ4 rad, φ5 rad], shape (5,) or (N, 5).
        params: parameter set (reference when ``None``); only L0 and L1 are used.

    Returns:
        Homogeneous transform(s), shape (4, 4) or (N, 4, 4).

    Raises:
        InvalidInput: wrong shape, non-numeric, NaN or inf.
    """
    p = resolve_params(params)
    qs, batched = as_batch(q, 5, "q")
    phi1, phi2, phi3, phi4, phi5 = qs.T
    psi = phi2 + phi4
    s5, c5 = np.sin(phi5), np.cos(phi5)
    sp, cp = np.sin(psi), np.cos(psi)
    T = np.zeros((qs.shape[0], 4, 4))
    T[:, 0, 0] = -_R * s5 * cp - c5 * sp
    T[:, 0, 1] = _R * s5 * sp - 0.5 * (c5 + 1.0) * cp
    T[:, 0, 2] = _R * s5 * sp - 0.5 * (c5 - 1.0) * cp
    T[:, 1, 0] = _R * s5 * sp - c5 * cp
    T[:, 1, 1] = _R * s5 * cp + 0.5 * (c5 + 1.0) * sp
    T[:, 1, 2] = _R * s5 * cp + 0.5 * (c5 - 1.0) * sp
    T[:, 2, 0] = -_R * s5
    T[:, 2, 1] = 0.5 * (1.0 - c5)
    T[:, 2, 2] = -0.5 * (1.0 + c5)
    T[:, 0, 3], T[:, 1, 3], T[:, 2, 3] = tool_point(phi1, phi2, phi3, p)
    T[:, 3, 3] = 1.0
    return T if batched else T[0]
