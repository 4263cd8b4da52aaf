"""Resolved-rate kinematics: joint rates from a tool twist, for any :class:`~hybrid5dof.Robot`.

A robot with fewer than six joints (the hybrid machine has five) cannot follow every tool
twist: the twists it can make are the range of its geometric Jacobian ``J`` (6 × nv). For a
requested twist ``ξ`` the least-squares joint rates

    q̇ = argmin ‖W (J q̇ − ξ)‖,   i.e. q̇ = (W J)⁺ W ξ

give the realisable twist ``J q̇`` closest to ``ξ`` in the row metric ``W`` and leave the
residual ``ξ − J q̇``: the part of the twist the robot cannot make (``Jᵀ W² r = 0``: orthogonal
to the Jacobian's range in that metric). It is reported, never silently dropped.

``W = diag(weights)`` puts linear [m/s] and angular [rad/s] rows on one scale; the default
(all ones) is the plain Moore–Penrose inverse. With ``damping`` λ > 0 the damped least-squares
inverse ``(JᵀW²J + λ²I)⁻¹ JᵀW²`` is used instead (bounded rates near a singularity; then the
residual is no longer exactly orthogonal to the range).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_finite_float, as_vector
from .errors import InvalidInput

__all__ = ["ResolvedRate", "joint_rates", "resolved_rates"]

Array = NDArray[np.float64]

#: Singular values below ``rcond × σ_max`` count as zero (rank-deficient Jacobian).
DEFAULT_RCOND = 1e-10


@dataclass(frozen=True)
class ResolvedRate:
    """Result of :func:`resolved_rates` (SI: m/s and rad/s for twists, m/s or rad/s per joint).

    Attributes:
        qdot: joint rates, shape (nv,).
        twist: the requested twist ``[v; ω]``, shape (6,).
        realised: the twist the rates produce, ``J q̇``, shape (6,).
        residual: the non-realisable part ``twist − realised``, shape (6,).
        residual_norm: ``‖W · residual‖`` (weighted like the fit).
        rank: numerical rank of ``W J``.
        condition: σ_max / σ_min of ``W J`` over its ``min(6, nv)`` singular values (``inf`` when rank-deficient).
        singular_values: of ``W J``, descending.
    """

    qdot: Array
    twist: Array
    realised: Array
    residual: Array
    residual_norm: float
    rank: int
    condition: float
    singular_values: Array

    @property
    def realisable(self) -> bool:
        """Whether the twist is realised to rounding (residual ≤ 1e-9 of the twist, absolute floor 1e-12)."""
        return self.residual_norm <= 1e-9 * max(float(np.linalg.norm(self.twist)), 1e-3)


def _weights(weights: Any) -> Array:
    if weights is None:
        return np.ones(6)
    w = as_vector(weights, 6, "weights")
    if np.any(w <= 0.0):
        raise InvalidInput(f"weights must be 6 positive numbers (rows [v; ω]), got {w.tolist()}")
    return w


def resolved_rates(
    robot: Any,
    q: Any,
    twist: Any,
    *,
    reference: str = "local_world_aligned",
    frame: str | None = None,
    weights: Any = None,
    damping: float = 0.0,
    rcond: float = DEFAULT_RCOND,
) -> ResolvedRate:
    """Least-squares joint rates for a tool twist, with the part the robot cannot make.

    Args:
        robot: any robot with ``jacobian(q, reference, frame) -> (6, nv)`` (a :class:`~hybrid5dof.Robot`).
        q: configuration, shape (nq,).
        twist: requested ``[v; ω]`` of the frame [m/s, rad/s], shape (6,), expressed like ``reference``
            (``"local_world_aligned"``: base axes at the frame origin, SPEC's J0; ``"local"``: frame axes).
        reference: Jacobian reference (Pinocchio's meanings, see :meth:`hybrid5dof.Robot.jacobian`).
        frame: frame name; the tool frame when ``None``.
        weights: row weights ``W`` (6,), > 0; e.g. ``[1, 1, 1, L, L, L]`` weighs rotations like a
            motion of a point at distance L [m]. All ones by default.
        damping: damped-least-squares λ ≥ 0 (0: the exact pseudo-inverse).
        rcond: relative cut-off for small singular values of ``W J``.

    Returns:
        A :class:`ResolvedRate`.

    Raises:
        InvalidInput: a bad ``twist``, ``weights``, ``damping`` or ``rcond`` (and ``q`` via the robot's checks).
    """
    xi = as_vector(twist, 6, "twist")
    w = _weights(weights)
    lam = as_finite_float(damping, "damping")
    cut = as_finite_float(rcond, "rcond")
    if lam < 0.0:
        raise InvalidInput(f"damping must be ≥ 0, got {damping!r}")
    if not 0.0 <= cut < 1.0:
        raise InvalidInput(f"rcond must be in [0, 1), got {rcond!r}")
    J = np.asarray(robot.jacobian(q, reference, frame), dtype=float)
    WJ = w[:, None] * J
    U, sigma, Vt = np.linalg.svd(WJ, full_matrices=False)
    kept = sigma > cut * sigma[0] if sigma.size else np.zeros(0, dtype=bool)  # all False when W J = 0
    rank = int(np.count_nonzero(kept))
    full = min(WJ.shape)
    condition = float(sigma[0] / sigma[full - 1]) if rank == full else float("inf")
    if lam > 0.0:
        # (JᵀW²J + λ²I) q̇ = JᵀW² ξ, solved as a stacked least-squares problem (no normal equations)
        stacked = np.vstack([WJ, lam * np.eye(J.shape[1])])
        rhs = np.concatenate([w * xi, np.zeros(J.shape[1])])
        qdot = np.linalg.lstsq(stacked, rhs, rcond=None)[0]
    else:
        # the pseudo-inverse from the SVD above (what np.linalg.pinv(WJ, rcond=cut) would compute again)
        inverse_sigma = np.divide(1.0, sigma, out=np.zeros_like(sigma), where=kept)
        qdot = Vt.T @ (inverse_sigma * (U.T @ (w * xi)))
    realised = J @ qdot
    residual = xi - realised
    return ResolvedRate(qdot=qdot, twist=xi, realised=realised, residual=residual,
                        residual_norm=float(np.linalg.norm(w * residual)), rank=rank, condition=condition,
                        singular_values=sigma)


def joint_rates(robot: Any, q: Any, twist: Any, **options: Any) -> Array:
    """Only the joint rates of :func:`resolved_rates` (nv,) [m/s or rad/s]; same arguments."""
    return resolved_rates(robot, q, twist, **options).qdot
