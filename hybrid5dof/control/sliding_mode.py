"""Robust sliding-mode control (Slotine–Li form with a boundary layer).

The report recommends adaptive or sliding-mode control against model error (SPEC §6). With
the tracking error ``e = q − qd``, the sliding variable ``s = ė + Λ e`` and the reference
velocity ``q̇r = q̇d − Λ e``::

    τ = M̂(q) (q̈r − Kd s) + Ĉ(q, q̇) q̇r + ĝ(q) + τ̂_f(q̇) − K ⊙ sat(s / φ)
    K = ρ |M̂ q̈r + Ĉ q̇r + ĝ| + η ⊙ diag M̂

Why it is robust: with the true model the loop is ``M ṡ + C s = −M̂ Kd s − K sat(s/φ) + Δ``,
where Δ is the model's effort error. ``V = ½ sᵀ M s`` (Ṁ − 2C skew) gives
``V̇ = sᵀ(Δ − M̂ Kd s − K sat(s/φ))``: outside the boundary layer, every |Δᵢ| < Kᵢ drives
|sᵢ| into ``φ`` in finite time, after which ``|eᵢ| → ≤ φᵢ/Λᵢ`` whatever the error. A
relative mass/inertia error ε scales M, C and g by (1 + ε), so ``Δ ≈ ε·(M̂ q̈ + Ĉ q̇ + ĝ)``,
bounded by ``K`` when ``ρ > ε`` (ρ = 0.3 covers the 20 % case with margin, η covers the
rest). Computed torque instead divides that disturbance by its soft outer loop
(``e ≈ M̂⁻¹Δ / Kp``, ≈ 8 cm of sag on the ram for 20 % more mass).

Tuning: ``Λ = Kd = 5`` reproduces computed torque's nominal double pole at −5 rad/s, so the
two controllers are compared at equal bandwidth; ``φ`` trades precision (|e| ≤ φ/Λ) against
the high gain ``K/φ`` inside the layer (chattering and the integration step: keep
``dt·(ρ ĝ/M̂ + η)/φ`` well below 1; the defaults give ≈ 0.2 at dt = 1 ms).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import Array, Controller, as_gain, check_reference, model_friction, plain_gain, robot_size

__all__ = ["SlidingMode"]


class SlidingMode(Controller):
    """Slotine–Li sliding-mode controller with a boundary layer, on the controller's own model.

    Args:
        robot: the controller's model (a :class:`hybrid5dof.Robot`, possibly wrong).
        lam: sliding-surface slope Λ [1/s], scalar or (nv,), > 0.
        kd: linear damping of ``s`` [1/s] (scaled by M̂), scalar or (nv,), > 0.
        model_error: ρ, bound of the relative model error (0.3 = 30 %), ≥ 0.
        eta: extra switching gain [m/s² or rad/s²] (scaled by diag M̂), scalar or (nv,), > 0.
        boundary: boundary-layer width φ of ``s`` [m/s or rad/s], scalar or (nv,), > 0.

    Raises:
        InvalidInput: a gain is non-finite, out of range or of the wrong shape.
    """

    n_states = 0

    def __init__(
        self,
        robot: Any,
        lam: Any = 5.0,
        kd: Any = 5.0,
        model_error: Any = 0.3,
        eta: Any = 1.0,
        boundary: Any = 0.02,
    ) -> None:
        self.robot = robot
        self.nv = robot_size(robot, "SlidingMode")
        self.lam = as_gain(lam, self.nv, "lam")
        self.kd = as_gain(kd, self.nv, "kd")
        self.model_error = as_gain(model_error, self.nv, "model_error", allow_zero=True)
        self.eta = as_gain(eta, self.nv, "eta")
        self.boundary = as_gain(boundary, self.nv, "boundary")
        self.name = "sliding mode"

    def sliding_variable(self, q: Array, v: Array, reference: Any) -> Array:
        """``s = ė + Λ e`` with ``e = q − qd`` [m/s or rad/s], shape (nv,).

        Raises:
            InvalidInput: ``q``, ``v`` or the reference has the wrong shape or is not finite.
        """
        q, v = self.check_measurement(q, v)
        qd, qd_dot, _ = check_reference(reference, self.nv)
        return (v - qd_dot) + self.lam * (q - qd)

    def compute(self, t: float, q: Array, v: Array, reference: Any, x: Array) -> tuple[Array, Array]:
        """Efforts of the Slotine–Li law with the boundary-layer switching term, shape (nv,)."""
        qd, qd_dot, qd_ddot = reference.q, reference.qd, reference.qdd
        e, e_dot = q - qd, v - qd_dot
        s = e_dot + self.lam * e
        vr = qd_dot - self.lam * e
        ar = qd_ddot - self.lam * e_dot
        M = np.array(self.robot.mass_matrix(q))  # a copy: later calls reuse robot.data
        nominal = M @ ar + self.robot.coriolis_matrix(q, v) @ vr + self.robot.gravity(q)
        gain = self.model_error * np.abs(nominal) + self.eta * np.diag(M)
        switching = gain * np.clip(s / self.boundary, -1.0, 1.0)
        tau = nominal - M @ (self.kd * s) + model_friction(self.robot, v) - switching
        return tau, np.zeros(0)

    def describe(self) -> dict[str, Any]:
        """Name and gains."""
        return {
            "name": self.name,
            "lam": plain_gain(self.lam),
            "kd": plain_gain(self.kd),
            "model_error": plain_gain(self.model_error),
            "eta": plain_gain(self.eta),
            "boundary": plain_gain(self.boundary),
        }
