"""Time steps of a run: the stability bound of a stiff controller (:func:`max_stable_step`) and the step counts.

:func:`hybrid5dof.simulate` refuses a ``dt`` (or control period) beyond the bound, which would
diverge within a few steps, and a duration or control period that is not a multiple of ``dt``.
"""

from __future__ import annotations

import math
from typing import Any

from ._checks import as_finite_float
from .errors import InvalidInput
from .integrators import INTEGRATORS

__all__ = ["STABILITY_BOUNDS", "check_step", "max_stable_step", "step_counts"]

#: Stability interval ``[-bound, 0]`` of each method on ``ẏ = λ y``, real ``λ < 0``: a mode at
#: ``λ`` stays bounded only if ``dt·|λ| ≤ bound``. RK4: the real root of ``z³ + 4z² + 12z + 24``
#: (where |1 + z + z²/2 + z³/6 + z⁴/24| = 1); semi-implicit Euler advances the controller states
#: by forward Euler (|1 + z| ≤ 1), and so does a sampled controller once per control period.
STABILITY_BOUNDS = {"rk4": 2.785293563405282, "semi-implicit-euler": 2.0}
_FORWARD_EULER_BOUND = 2.0


def max_stable_step(controller: Any, integrator: str = "rk4", control_period: float | None = None) -> float:
    """Largest step [s] that keeps the controller's fastest mode stable (``inf`` if it is not stiff).

    ``bound / controller.fastest_rate`` with the integrator's :data:`STABILITY_BOUNDS` entry; for a
    sampled controller (``control_period`` given) the limit applies to the control period, the
    controller state advancing by forward Euler once per period. :func:`simulate` refuses a larger
    ``dt`` (or period). E.g. the independent-joint PID (pole −11197 rad/s): 2.487e-4 s (RK4),
    1.786e-4 s (semi-implicit Euler, or sampled).

    Args:
        controller: any controller; only ``fastest_rate`` [rad/s] (``None``/absent = not stiff) is read.
        integrator: one of :data:`INTEGRATORS`.
        control_period: ``None`` for continuous control, else the sampling period [s], > 0.

    Raises:
        InvalidInput: an unknown integrator, a non-positive period or ``fastest_rate``.
    """
    if integrator not in STABILITY_BOUNDS:
        raise InvalidInput(f"integrator must be one of {list(INTEGRATORS)}, got {integrator!r}")
    if control_period is not None and not as_finite_float(control_period, "control_period") > 0.0:
        raise InvalidInput(f"control_period must be > 0 s (or None for continuous control), got {control_period!r}")
    rate = getattr(controller, "fastest_rate", None)
    if rate is None:
        return math.inf
    rate = as_finite_float(rate, "controller.fastest_rate")
    if rate <= 0.0:
        raise InvalidInput(f"controller.fastest_rate must be > 0 rad/s (or None), got {rate!r}")
    bound = _FORWARD_EULER_BOUND if control_period is not None else STABILITY_BOUNDS[integrator]
    return bound / rate


def _round_down(value: float, digits: int = 3) -> float:
    """``value`` > 0 rounded down to ``digits`` significant digits (a printed limit that still holds)."""
    scale = 10.0 ** (math.floor(math.log10(value)) - digits + 1)
    return math.floor(value / scale) * scale


def check_step(controller: Any, integrator: str, dt: float, period: float | None) -> None:
    """Raise :class:`InvalidInput` when ``dt`` (or the control period) exceeds :func:`max_stable_step`."""
    limit = max_stable_step(controller, integrator, period)
    step, what = (dt, "dt") if period is None else (period, "control_period")
    if step <= limit:
        return
    name = getattr(controller, "name", type(controller).__name__)
    scheme = f"integrator={integrator!r}" if period is None else "a sampled controller (forward Euler per period)"
    if period is None:
        advice = f"use {what} ≤ {_round_down(limit):.3g} s"
    else:  # a period must also be a multiple of dt: name the largest that is stable
        multiple = math.floor(limit / dt + 1e-9)
        advice = (f"use a multiple of dt = {dt:g} s up to {multiple * dt:.6g} s" if multiple >= 1
                  else f"even one dt = {dt:g} s is too long: use a smaller dt")
    raise InvalidInput(
        f"{what} = {step:g} s is too large for the {name}: its fastest pole ≈ −{controller.fastest_rate:.0f} rad/s "
        f"diverges with {scheme} beyond {what} = {limit:.4g} s; {advice}"
    )


def step_counts(duration: float, dt: float, control_period: float | None, *, default: bool = False) -> tuple[int, int]:
    """Steps of ``dt`` in ``duration`` and steps per control period (0: continuous), checked."""
    n_steps = round(duration / dt)
    if n_steps < 1 or abs(n_steps * dt - duration) > 1e-6 * dt + 1e-12 * duration:
        multiples = sorted({max(1, math.floor(duration / dt)), max(1, math.ceil(duration / dt))})
        choices = " or ".join(f"{m * dt:.6g}" for m in multiples)
        hint = f"pass duration = {choices} s (or a dt dividing it)" if duration > 0 else "pass a duration > 0"
        source = " (the trajectory's duration)" if default else ""
        raise InvalidInput(f"duration = {duration!r} s{source} must be a positive multiple of dt = {dt!r} s: {hint}")
    if control_period is None:
        return n_steps, 0
    ratio = control_period / dt
    hold = round(ratio)
    if hold < 1 or abs(ratio - hold) > 1e-6:
        raise InvalidInput(f"control_period = {control_period!r} s must be a positive multiple of dt = {dt!r} s")
    return n_steps, hold
