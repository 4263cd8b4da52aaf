"""Jerk-limited rest-to-rest time law (the "double S" profile): s(t) from 0 to ``distance``.

Seven phases: jerk +J, 0, −J (acceleration), cruise at the speed limit, and the mirror image
(deceleration). Velocity and acceleration are continuous, jerk is bounded, and the speed,
acceleration and jerk limits are never exceeded. When the distance is too short to reach the
speed (or the acceleration) limit the profile shrinks in closed form (Biagiotti & Melchiorri,
*Trajectory Planning for Automatic Machines and Robots*, 2008, §3.4, with v0 = v1 = 0).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInput

__all__ = ["SCurve"]

Array = NDArray[np.float64]


class SCurve:
    """A rest-to-rest double-S profile over ``distance`` (any unit u: m, rad or a path parameter).

    Args:
        distance: length to travel [u], ≥ 0 (0 gives a zero-duration profile).
        speed: speed limit [u/s], > 0.
        acceleration: acceleration limit [u/s²], > 0.
        jerk: jerk limit [u/s³], > 0.

    Attributes:
        duration: total time T [s]. peak_speed [u/s], peak_acceleration [u/s²] reached.
        jerk_time Tj, accel_time Ta, cruise_time Tv [s]: phase lengths (T = 2 Ta + Tv).

    Raises:
        InvalidInput: a negative distance or a non-positive/non-finite limit.
    """

    def __init__(self, distance: float, speed: float, acceleration: float, jerk: float) -> None:
        for name, value in (("speed", speed), ("acceleration", acceleration), ("jerk", jerk)):
            if not (math.isfinite(value) and value > 0.0):
                raise InvalidInput(f"S-curve {name} limit must be a finite number > 0, got {value!r}")
        if not (math.isfinite(distance) and distance >= 0.0):
            raise InvalidInput(f"S-curve distance must be finite and ≥ 0, got {distance!r}")
        h, v, a, j = float(distance), float(speed), float(acceleration), float(jerk)
        self.distance, self.jerk = h, j
        if v * j >= a * a:
            tj, ta = a / j, a / j + v / a
        else:
            tj = math.sqrt(v / j)
            ta = 2.0 * tj
        tv = h / v - ta if h > 0.0 else 0.0
        if tv < 0.0:  # the speed limit is not reached: no cruise
            tv = 0.0
            if h >= 2.0 * a**3 / j**2:
                tj = a / j
                ta = 0.5 * tj + math.sqrt(0.25 * tj * tj + h / a)
            else:
                tj = (h / (2.0 * j)) ** (1.0 / 3.0)
                ta = 2.0 * tj
        if h == 0.0:
            tj = ta = tv = 0.0
        self.jerk_time, self.accel_time, self.cruise_time = tj, ta, tv
        self.duration = 2.0 * ta + tv
        self.peak_acceleration = j * tj
        self.peak_speed = self.peak_acceleration * (ta - tj)

    def _accelerating(self, t: Array) -> tuple[Array, Array, Array]:
        """s, ṡ, s̈ on [0, Ta] (and the cruise beyond it), from rest."""
        tj, ta, j = self.jerk_time, self.accel_time, self.jerk
        alim, vlim = self.peak_acceleration, self.peak_speed
        s, sd, sdd = np.empty_like(t), np.empty_like(t), np.empty_like(t)
        first = t < tj
        middle = (t >= tj) & (t < ta - tj)
        last = (t >= ta - tj) & (t < ta)
        cruise = t >= ta
        tt = t[first]
        s[first], sd[first], sdd[first] = j * tt**3 / 6.0, 0.5 * j * tt**2, j * tt
        tt = t[middle]
        s[middle] = alim / 6.0 * (3.0 * tt**2 - 3.0 * tj * tt + tj**2)
        sd[middle], sdd[middle] = alim * (tt - 0.5 * tj), alim
        tau = ta - t[last]
        s[last] = 0.5 * vlim * ta - vlim * tau + j * tau**3 / 6.0
        sd[last], sdd[last] = vlim - 0.5 * j * tau**2, j * tau
        tt = t[cruise]
        s[cruise], sd[cruise], sdd[cruise] = 0.5 * vlim * ta + vlim * (tt - ta), vlim, 0.0
        return s, sd, sdd

    def __call__(self, t: Array) -> tuple[Array, Array, Array]:
        """Position [u], speed [u/s] and acceleration [u/s²] at times ``t`` (N,) [s], held outside [0, T]."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        if self.duration == 0.0:
            return np.full_like(t, self.distance), np.zeros_like(t), np.zeros_like(t)
        half = t > 0.5 * self.duration
        mirrored = np.where(half, self.duration - t, t)
        s, sd, sdd = self._accelerating(mirrored)
        s = np.where(half, self.distance - s, s)
        sdd = np.where(half, -sdd, sdd)
        return s, sd, sdd

    def __repr__(self) -> str:
        return (f"SCurve(distance={self.distance:g}, duration={self.duration:.6g} s, "
                f"peak speed={self.peak_speed:.6g}, peak acceleration={self.peak_acceleration:.6g})")
