"""The servo cascade of one or several drives: position → velocity → current, with anti-windup.

Per motor, in motor units (θ = G u [rad], ω = G u̇ [rad/s]):

* position P with velocity feedforward: ``ω* = clip(ω_ref + Kp (θ_ref − θ), ±ω_max)``;
* velocity PI: ``i* = clip(Kv (ω* − ω) + x_v + i_ff, ±I_max)`` (``i_ff`` an optional feedforward);
* current PI with back-EMF feedforward: ``V = clip(Kpi (i* − i) + x_i + Ke ω, ±V_max)``;
* the armature: ``L di/dt = V − R i − Ke ω`` (:meth:`~hybrid5dof.drives.drive.DriveMaths.current_rate`).

Both PI integrators use **back-calculation** anti-windup: the integrator holds the integral
*contribution* ``x`` (output units) and ``ẋ = Ki e + k_aw (u_sat − u)``. While the output is
clipped the integrator therefore settles at ``x = u_sat − Kp e + Ki e / k_aw`` instead of
growing without bound, and the loop leaves saturation as soon as the error changes sign.

Tuning (:func:`tune`): the current PI cancels the electrical pole (``Kpi = L ω_c``,
``Kii = R ω_c``: first-order current loop at ``ω_c``); the velocity PI puts ``ω_v`` on the
inertia ``J/η`` seen by the motor (``Kv = ω_v J / (η Kt)``, integral zero at ``ω_v/4``); the
position gain is ``ω_p``. ``k_aw = Ki/Kp`` (tracking time = integral time).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import as_finite_float
from ..errors import InvalidInput
from .drive import DriveBank

__all__ = ["CascadeGains", "current_loop", "pi_antiwindup", "tune", "velocity_loop"]

Array = NDArray[np.float64]

#: Default bandwidths [rad/s] of the current, velocity and position loops (ω_c, ω_v, ω_p).
DEFAULT_BANDWIDTHS = (1000.0, 150.0, 30.0)


@dataclass(frozen=True)
class CascadeGains:
    """Gains of the cascade, one entry per motor, shape (n,) each.

    Attributes:
        position: Kp of the position loop [1/s] (ω* per rad of motor error).
        velocity_p: Kv [A·s/rad]. velocity_i: Ki of the velocity loop [A/rad].
        velocity_aw: back-calculation gain of the velocity integrator [1/s].
        current_p: Kpi [V/A]. current_i: Kii [V/(A·s)]. current_aw: back-calculation gain [1/s].
    """

    position: Array
    velocity_p: Array
    velocity_i: Array
    velocity_aw: Array
    current_p: Array
    current_i: Array
    current_aw: Array

    def fastest_rate(self, drives: DriveBank) -> float:
        """|fastest pole| [rad/s] of the current loops of ``drives``, which bounds an explicit step.

        Unsaturated, the current loop's poles are the roots of ``L s² + (Kpi + R) s + Kii``
        (``−ω_c`` and ``−R/L`` with :func:`tune`'s gains); saturated, ``−k_aw`` and ``−R/L``; the
        velocity integrator adds ``−k_aw`` of the velocity loop when its output is clipped.
        """
        rates = [self.current_aw, self.velocity_aw, drives.resistance / drives.inductance]
        for L, kp, ki, r in zip(drives.inductance, self.current_p, self.current_i, drives.resistance, strict=True):
            rates.append(np.abs(np.roots([L, kp + r, ki])))
        return float(max(np.max(r) for r in rates))


def tune(drives: DriveBank, load_inertia: Any,
         bandwidths: tuple[float, float, float] = DEFAULT_BANDWIDTHS) -> CascadeGains:
    """Cascade gains for ``drives`` driving loads of inertia ``load_inertia`` (n,) at the motor shaft [kg·m²].

    Args:
        drives: the drives (n motors).
        load_inertia: the machine's inertia seen by each motor, ``M_uu / G²`` [kg·m²] (≥ 0);
            the rotor and transmission are added here.
        bandwidths: (ω_c, ω_v, ω_p) [rad/s], each > 0 and ω_c > ω_v > ω_p (a cascade needs
            each inner loop faster than the one around it).

    Raises:
        InvalidInput: a non-finite or non-positive bandwidth, a wrong order, a bad inertia.
    """
    wc, wv, wp = (as_finite_float(b, "bandwidth") for b in bandwidths)
    if not (wc > wv > wp > 0.0):
        raise InvalidInput(f"bandwidths (current, velocity, position) must satisfy ω_c > ω_v > ω_p > 0 rad/s, "
                           f"got {bandwidths!r}")
    load = np.broadcast_to(np.asarray(load_inertia, dtype=float), (len(drives),)).copy()
    if not np.all(np.isfinite(load)) or np.any(load < 0.0):
        raise InvalidInput(f"load_inertia must be {len(drives)} finite values ≥ 0 kg·m², got {load_inertia!r}")
    inertia = (drives.rotor_inertia + drives.transmission_inertia + load) / drives.efficiency
    kv = wv * inertia / drives.torque_constant
    ki_v = kv * wv / 4.0
    kpi = drives.inductance * wc
    kii = drives.resistance * wc
    return CascadeGains(
        position=np.full(len(drives), wp), velocity_p=kv, velocity_i=ki_v, velocity_aw=ki_v / kv,
        current_p=kpi, current_i=kii, current_aw=kii / kpi,
    )


def pi_antiwindup(error: Array, integral: Array, kp: Array, ki: Array, k_aw: Array, limit: Array,
                  offset: Any = 0.0) -> tuple[Array, Array, Array]:
    """PI with output clipping and back-calculation anti-windup (elementwise).

    ``u = kp e + x + offset``, ``u_sat = clip(u, −limit, limit)``, ``ẋ = ki e + k_aw (u_sat − u)``.

    Returns:
        ``(u_sat, u, x_dot)``: the clipped and unclipped outputs and the integrator's rate.
    """
    unclipped = kp * error + integral + offset
    clipped = np.clip(unclipped, -limit, limit)
    return clipped, unclipped, ki * error + k_aw * (clipped - unclipped)


def velocity_loop(drives: DriveBank, gains: CascadeGains, theta_ref: Array, omega_ref: Array, theta: Array,
                  omega: Array, x_v: Array, feedforward: Any = 0.0) -> tuple[Array, Array, Array]:
    """Position P and velocity PI: ``(i_cmd, i_cmd_unclipped, x_v_dot)`` [A, A, A/s], shape (n,)."""
    omega_cmd = np.clip(omega_ref + gains.position * (theta_ref - theta), -drives.max_speed, drives.max_speed)
    return pi_antiwindup(omega_cmd - omega, x_v, gains.velocity_p, gains.velocity_i, gains.velocity_aw,
                         drives.current_limit, feedforward)


def current_loop(drives: DriveBank, gains: CascadeGains, current_cmd: Array, current: Array, omega: Array,
                 x_i: Array) -> tuple[Array, Array, Array, Array]:
    """Current PI with back-EMF feedforward and the armature.

    Returns:
        ``(V_sat, V_unclipped, x_i_dot, di_dt)`` [V, V, V/s, A/s], shape (n,).
    """
    voltage, unclipped, x_dot = pi_antiwindup(current_cmd - current, x_i, gains.current_p, gains.current_i,
                                              gains.current_aw, drives.voltage_limit,
                                              drives.emf_constant * omega)
    return voltage, unclipped, x_dot, drives.current_rate(voltage, current, omega)
