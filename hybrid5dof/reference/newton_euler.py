"""Hand-derived recursive Newton–Euler dynamics (Craig, *Introduction to Robotics*, ch. 6).

An independent reference for the Pinocchio path: plain numpy, modified-DH frames, the
method of the source report's dynamics live script. Outward recursion (frame i → i+1)::

    ω_{i+1}  = R ω_i + θ̇ Z                      (revolute; prismatic: R ω_i)
    ω̇_{i+1}  = R ω̇_i + (R ω_i) × θ̇ Z + θ̈ Z      (revolute; prismatic: R ω̇_i)
    v̇_{i+1}  = R (ω̇_i × P + ω_i × (ω_i × P) + v̇_i)  [+ 2 ω_{i+1} × ḋ Z + d̈ Z if prismatic]
    v̇_c      = ω̇ × P_c + ω × (ω × P_c) + v̇
    F = m v̇_c,   N = I_c ω̇ + ω × I_c ω

with ``R = ⁱ⁺¹ᵢR``, ``P = ⁱP_{i+1}``, ``Z = [0, 0, 1]``, and gravity entered as the base
acceleration ``v̇_0 = −g``. Inward recursion::

    f_i = ⁱR_{i+1} f_{i+1} + F_i
    n_i = N_i + ⁱR_{i+1} n_{i+1} + P_c × F_i + P_{i+1} × ⁱR_{i+1} f_{i+1}
    τ_i = n_i · Z (revolute) or f_i · Z (prismatic)

Optional terms, as the toolkit models them: rotor inertia ``τ_i += I_r,i q̈_i`` and joint
friction ``τ_i += b_i q̇_i + F_c,i tanh(q̇_i / v_s)``. The matrices are extracted the
report's way: ``M`` column j = τ(q, 0, e_j) without gravity; ``g = τ(q, 0, 0)``;
``V(q, q̇) = τ − M q̈ − g`` (= C q̇, plus friction when it is on).

Deliberately shares no code with :mod:`hybrid5dof.robot` / :mod:`hybrid5dof.dynamics`
(no Pinocchio); only the DH table and the parameter set are read.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import as_vector
from ..dh import DHLink, modified_dh_transform
from ..errors import InvalidInput

__all__ = ["Body", "NewtonEuler"]

Array = NDArray[np.float64]
_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Body:
    """Rigid body attached to DH frame i.

    Attributes:
        mass: [kg].
        com: centre of mass in frame i, shape (3,) [m].
        inertia: rotational inertia about the COM, frame-i axes, shape (3, 3) [kg·m²].
    """

    mass: float
    com: Array
    inertia: Array


class NewtonEuler:
    """Craig's Newton–Euler recursion over a modified-DH chain (moving rows only).

    Args:
        links: DH rows of the moving joints, base to tip (``fixed`` rows are not allowed: a
            massless fixed tool frame carries no load and is simply left out).
        bodies: one :class:`Body` per link.
        gravity: gravity vector in frame 0, shape (3,) [m/s²].
        rotor_inertia: per-joint reflected rotor inertia [kg or kg·m²] (zeros if ``None``).
        viscous: per-joint viscous friction [N·s/m or N·m·s/rad] (zeros if ``None``).
        coulomb: per-joint Coulomb friction level [N or N·m] (zeros if ``None``).
        coulomb_velocity_scale: ``v_s`` of the smooth sign tanh(q̇ / v_s) [m/s or rad/s].
    """

    def __init__(
        self,
        links: list[DHLink],
        bodies: list[Body],
        gravity: Any,
        *,
        rotor_inertia: Any = None,
        viscous: Any = None,
        coulomb: Any = None,
        coulomb_velocity_scale: float = 1e-2,
    ) -> None:
        if any(link.joint == "fixed" for link in links) or len(links) != len(bodies):
            raise InvalidInput("NewtonEuler needs one Body per moving DH row and no fixed rows")
        self.links = list(links)
        self.bodies = list(bodies)
        self.n = len(links)
        self.gravity_vector = np.asarray(gravity, dtype=float)
        zeros = np.zeros(self.n)
        self.rotor_inertia = zeros if rotor_inertia is None else np.asarray(rotor_inertia, dtype=float)
        self.viscous = zeros if viscous is None else np.asarray(viscous, dtype=float)
        self.coulomb = zeros if coulomb is None else np.asarray(coulomb, dtype=float)
        self.coulomb_velocity_scale = float(coulomb_velocity_scale)

    def _link_transform(self, i: int, q_i: float) -> Array:
        link = self.links[i]
        theta = link.theta + (q_i if link.joint == "revolute" else 0.0)
        d = link.d + (q_i if link.joint == "prismatic" else 0.0)
        return modified_dh_transform(link.alpha, link.a, theta, d)

    def torques(self, q: Any, qd: Any, qdd: Any, *, with_gravity: bool = True, with_friction: bool = True) -> Array:
        """Joint efforts τ for joint positions, velocities and accelerations, each shape (n,).

        Args:
            q, qd, qdd: joint coordinates [m or rad], rates, accelerations.
            with_gravity: include gravity (base acceleration −g).
            with_friction: include the joint friction terms.

        Returns:
            τ, shape (n,) [N or N·m].
        """
        q, qd, qdd = (as_vector(x, self.n, name) for x, name in ((q, "q"), (qd, "qd"), (qdd, "qdd")))
        transforms = [self._link_transform(i, q[i]) for i in range(self.n)]
        omega = np.zeros(3)
        omega_dot = np.zeros(3)
        v_dot = -self.gravity_vector if with_gravity else np.zeros(3)
        forces, moments = [], []
        for i in range(self.n):  # outward: kinematics of frame i+1 from frame i
            R = transforms[i][:3, :3].T  # ⁱ⁺¹ᵢR
            P = transforms[i][:3, 3]  # ⁱP_{i+1}
            v_dot_new = R @ (np.cross(omega_dot, P) + np.cross(omega, np.cross(omega, P)) + v_dot)
            if self.links[i].joint == "revolute":
                omega_new = R @ omega + qd[i] * _Z
                omega_dot = R @ omega_dot + np.cross(R @ omega, qd[i] * _Z) + qdd[i] * _Z
            else:
                omega_new = R @ omega
                omega_dot = R @ omega_dot
                v_dot_new = v_dot_new + 2.0 * np.cross(omega_new, qd[i] * _Z) + qdd[i] * _Z
            omega, v_dot = omega_new, v_dot_new
            body = self.bodies[i]
            com_acc = np.cross(omega_dot, body.com) + np.cross(omega, np.cross(omega, body.com)) + v_dot
            forces.append(body.mass * com_acc)
            moments.append(body.inertia @ omega_dot + np.cross(omega, body.inertia @ omega))
        tau = np.zeros(self.n)
        f_next, n_next = np.zeros(3), np.zeros(3)
        for i in reversed(range(self.n)):  # inward: ⁱf_i, ⁱn_i
            if i + 1 < self.n:
                R_next = transforms[i + 1][:3, :3]  # ⁱR_{i+1}
                P_next = transforms[i + 1][:3, 3]  # ⁱP_{i+1}
                f_out, n_out = R_next @ f_next, R_next @ n_next
                n_i = moments[i] + n_out + np.cross(self.bodies[i].com, forces[i]) + np.cross(P_next, f_out)
                f_i = forces[i] + f_out
            else:
                f_i = forces[i]
                n_i = moments[i] + np.cross(self.bodies[i].com, forces[i])
            tau[i] = n_i @ _Z if self.links[i].joint == "revolute" else f_i @ _Z
            f_next, n_next = f_i, n_i
        tau += self.rotor_inertia * qdd
        if with_friction:
            tau += self.viscous * qd + self.coulomb * np.tanh(qd / self.coulomb_velocity_scale)
        return tau

    def mass_matrix(self, q: Any) -> Array:
        """M(q): column j is τ(q, 0, e_j) without gravity, shape (n, n)."""
        zero = np.zeros(self.n)
        return np.column_stack(
            [self.torques(q, zero, np.eye(self.n)[j], with_gravity=False) for j in range(self.n)]
        )

    def gravity(self, q: Any) -> Array:
        """g(q) = τ(q, 0, 0), shape (n,)."""
        zero = np.zeros(self.n)
        return self.torques(q, zero, zero)

    def velocity_terms(self, q: Any, qd: Any, qdd: Any | None = None) -> Array:
        """V(q, q̇) = τ − M q̈ − g (C q̇, plus friction when on), shape (n,)."""
        qdd = np.zeros(self.n) if qdd is None else np.asarray(qdd, dtype=float)
        return self.torques(q, qd, qdd) - self.mass_matrix(q) @ qdd - self.gravity(q)
