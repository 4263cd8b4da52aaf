"""Rest-to-rest time scalings s(t): [0, T] → [0, 1] with s(0) = 0, s(T) = 1, ṡ(0) = ṡ(T) = 0.

A path ``f(s)`` or a straight joint move ``q0 + s·(q1 − q0)`` becomes a trajectory by
composing it with a time scaling. Before 0 the scaling holds 0, after T it holds 1.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import as_finite_float
from ..errors import InvalidInput
from .base import as_duration

__all__ = ["MIN_DURATION", "PROFILES", "TimeScaling", "named_scaling", "polynomial_scaling", "trapezoidal_scaling"]

Array = NDArray[np.float64]

# Coefficients of s(τ) in powers of τ = t/T: each is the minimum-degree polynomial with the
# given number of vanishing end derivatives (cubic: velocity; quintic: + acceleration; septic: + jerk).
_POLYNOMIALS = {
    "cubic": (0.0, 0.0, 3.0, -2.0),
    "quintic": (0.0, 0.0, 0.0, 10.0, -15.0, 6.0),
    "septic": (0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0),
}

#: Shortest non-zero duration [s]: below it 1/T² overflows toward inf for tiny moves.
MIN_DURATION = 1e-9

#: Profile names accepted by ``profile=`` arguments.
PROFILES = (*_POLYNOMIALS, "trapezoidal")


class TimeScaling:
    """A rest-to-rest scalar time scaling over ``[0, duration]``.

    Subclasses implement :meth:`_inside` for times within the interval.
    """

    def __init__(self, name: str, duration: float) -> None:
        self.name = name
        self.duration = as_duration(duration)

    def __call__(self, times: Array) -> tuple[Array, Array, Array]:
        """s, ṡ [1/s], s̈ [1/s²] at ``times`` (N,) [s], holding the end values outside [0, T]."""
        t = np.asarray(times, dtype=float)
        s, sd, sdd = np.zeros_like(t), np.zeros_like(t), np.zeros_like(t)
        s[t >= self.duration] = 1.0
        inside = (t > 0.0) & (t < self.duration)
        if np.any(inside):
            s[inside], sd[inside], sdd[inside] = self._inside(t[inside])
        return s, sd, sdd

    def _inside(self, t: Array) -> tuple[Array, Array, Array]:
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, duration={self.duration:g} s)"


class _Polynomial(TimeScaling):
    def __init__(self, name: str, duration: float) -> None:
        super().__init__(name, duration)
        if not self.duration >= MIN_DURATION:
            raise InvalidInput(
                f"a {name} time scaling needs duration > 0 s (at least {MIN_DURATION:g} s), got {self.duration!r}"
            )
        self.coefficients = np.polynomial.Polynomial(_POLYNOMIALS[name])
        self._rates = (self.coefficients.deriv(1), self.coefficients.deriv(2))

    def _inside(self, t: Array) -> tuple[Array, Array, Array]:
        T = self.duration
        tau = t / T
        first, second = self._rates
        return self.coefficients(tau), first(tau) / T, second(tau) / T**2


class _Trapezoid(TimeScaling):
    """Constant acceleration for ``blend`` s, cruise, constant deceleration for ``blend`` s."""

    def __init__(self, duration: float, blend: float) -> None:
        super().__init__("trapezoidal", duration)
        self.blend = as_finite_float(blend, "blend")
        if 0.0 < self.duration < MIN_DURATION:
            raise InvalidInput(f"duration must be 0 or at least {MIN_DURATION:g} s, got {self.duration!r}")
        if self.duration > 0.0 and not 0.0 < self.blend <= 0.5 * self.duration:
            raise InvalidInput(
                f"blend time must lie in (0, duration/2] = (0, {0.5 * self.duration:g}] s, got {self.blend!r}"
            )
        cruise_end = self.duration - self.blend
        self.peak_rate = 1.0 / cruise_end if self.duration > 0.0 else 0.0
        self.rate_change = self.peak_rate / self.blend if self.duration > 0.0 else 0.0

    def _inside(self, t: Array) -> tuple[Array, Array, Array]:
        T, tb, v, a = self.duration, self.blend, self.peak_rate, self.rate_change
        rising, falling = t < tb, t > T - tb
        s = 0.5 * a * tb**2 + v * (t - tb)
        sd = np.full_like(t, v)
        sdd = np.zeros_like(t)
        s[rising], sd[rising], sdd[rising] = 0.5 * a * t[rising] ** 2, a * t[rising], a
        left = T - t[falling]
        s[falling], sd[falling], sdd[falling] = 1.0 - 0.5 * a * left**2, a * left, -a
        return s, sd, sdd


def polynomial_scaling(name: str, duration: float) -> TimeScaling:
    """A polynomial rest-to-rest scaling: ``"cubic"``, ``"quintic"`` or ``"septic"``."""
    if name not in _POLYNOMIALS:
        raise InvalidInput(f"unknown polynomial profile {name!r}; choose one of {sorted(_POLYNOMIALS)}")
    return _Polynomial(name, duration)


def trapezoidal_scaling(duration: float, blend: float | None = None) -> TimeScaling:
    """A trapezoidal-velocity scaling; ``blend`` (default duration/4) is the ramp time [s].

    ``blend = duration/2`` gives the triangular profile.
    """
    T = as_finite_float(duration, "duration")
    return _Trapezoid(T, 0.25 * T if blend is None else blend)


def named_scaling(profile: Any, duration: float) -> TimeScaling:
    """A scaling from a name in :data:`PROFILES` or a ready :class:`TimeScaling`."""
    if isinstance(profile, TimeScaling):
        if abs(profile.duration - duration) > 1e-12 * max(1.0, duration):
            raise InvalidInput(f"time scaling lasts {profile.duration:g} s but the duration is {duration:g} s")
        return profile
    if profile == "trapezoidal":
        return trapezoidal_scaling(duration)
    if profile not in _POLYNOMIALS:
        raise InvalidInput(f"unknown profile {profile!r}; choose one of {list(PROFILES)} or pass a TimeScaling")
    return _Polynomial(profile, duration)
