"""Controllers by name: the registry the CLI (``--controller``) and scripts build controllers from.

A registry entry is a factory ``factory(robot, q0, **options) -> Controller`` plus what the
user may pass it: ``robot`` is the controller's model, ``q0`` the start configuration (nq,)
(``None`` when unknown; a factory may use it, e.g. to scale gains by the inertia there), and
``options`` the user's settings (the CLI's ``--kp``/``--kd`` arrive as ``kp``/``kd``).
:func:`build_controller` refuses an unknown name (listing the choices), an option the entry
does not take, and a gain that is not a finite number > 0, *before* the factory derives its
own values, so every message names the number the user typed.

Adding a controller (e.g. in its own module, registered when that module is imported)::

    from hybrid5dof.control.registry import register_controller

    register_controller(
        "my-pd", lambda robot, q0, kp=100.0, kd=20.0: MyPD(robot, kp, kd),
        description="joint PD without model", gain_policy="kp [N·m/rad], kd [N·m·s/rad] per joint, used as is",
        options=("kp", "kd"),
    )

The built-ins ("computed-torque", "pd-gravity", "sliding-mode", "joint-pid") are registered below.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInput
from .base import Controller
from .computed_torque import ComputedTorque
from .joint_pid import IndependentJointPID
from .pd_gravity import PDGravity
from .sliding_mode import SlidingMode

__all__ = [
    "ControllerEntry",
    "build_controller",
    "controller_entry",
    "controller_names",
    "register_controller",
    "unregister_controller",
]

#: ``factory(robot, q0, **options) -> Controller``.
Factory = Callable[..., Controller]


@dataclass(frozen=True)
class ControllerEntry:
    """One registered controller.

    Attributes:
        name: the registry key (the CLI's ``--controller`` value), e.g. ``"computed-torque"``.
        factory: ``factory(robot, q0, **options) -> Controller``.
        description: one line on what the controller is.
        gain_policy: how the options become the controller's gains (units, defaults, scaling).
        options: the option names the factory takes (others are refused).
        positive: the options that must be finite numbers > 0 (checked on the user's values).
    """

    name: str
    factory: Factory
    description: str
    gain_policy: str
    options: tuple[str, ...] = ()
    positive: tuple[str, ...] = ()


_REGISTRY: dict[str, ControllerEntry] = {}


def register_controller(name: str, factory: Factory, *, description: str, gain_policy: str,
                        options: tuple[str, ...] = (), positive: tuple[str, ...] | None = None,
                        replace: bool = False) -> ControllerEntry:
    """Register ``factory`` under ``name``; returns the entry.

    Args:
        name: a non-empty key without spaces (``--controller NAME``).
        factory: ``factory(robot, q0, **options) -> Controller``; options absent from the call
            take the factory's own defaults.
        description: one line for listings and ``--help``.
        gain_policy: how options map to gains, with units and defaults (shown in ``--help``).
        options: names of the options the factory accepts.
        positive: the options checked to be finite numbers > 0 (default: all of ``options``).
        replace: allow replacing an existing entry (otherwise a second registration is refused).

    Raises:
        InvalidInput: a bad name, a name already taken, a non-callable factory, or ``positive``
            naming an option not in ``options``.
    """
    if not isinstance(name, str) or not name or any(c.isspace() for c in name):
        raise InvalidInput(f"controller name must be a non-empty string without spaces, got {name!r}")
    if name in _REGISTRY and not replace:
        raise InvalidInput(f"controller {name!r} is already registered; pass replace=True to replace it")
    if not callable(factory):
        raise InvalidInput(f"factory for {name!r} must be callable(robot, q0, **options), got {factory!r:.60}")
    options = tuple(options)
    checked = options if positive is None else tuple(positive)
    unknown = [option for option in checked if option not in options]
    if unknown:
        raise InvalidInput(f"positive options {unknown} of {name!r} are not among its options {list(options)}")
    entry = ControllerEntry(name, factory, str(description), str(gain_policy), options, checked)
    _REGISTRY[name] = entry
    return entry


def unregister_controller(name: str) -> None:
    """Remove the entry registered under ``name`` (e.g. a plug-in's, in its tests).

    Raises:
        InvalidInput: ``name`` is not registered (the message lists the choices).
    """
    controller_entry(name)
    del _REGISTRY[name]


def controller_names() -> list[str]:
    """The registered names, in registration order."""
    return list(_REGISTRY)


def controller_entry(name: str) -> ControllerEntry:
    """The entry registered under ``name``.

    Raises:
        InvalidInput: ``name`` is not registered (the message lists the choices).
    """
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise InvalidInput(f"unknown controller {name!r}; choices: {controller_names()}") from None


def _positive_number(value: Any, label: str, entry: ControllerEntry) -> float:
    """``value`` as a float, refused unless a finite real number > 0 (the message names ``label``)."""
    number = None
    if isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool | np.bool_):
        number = float(value)
    if number is None or not math.isfinite(number) or number <= 0.0:
        raise InvalidInput(f"{label} {value!r} is invalid for the {entry.name} controller: it must be a finite "
                           f"number > 0 (its gains: {entry.gain_policy})")
    return number


def build_controller(name: str, robot: Any, q0: Any = None, *, labels: Mapping[str, str] | None = None,
                     **options: Any) -> Controller:
    """The controller registered under ``name``, on the controller model ``robot``.

    Args:
        name: a registered name (:func:`controller_names`).
        robot: the controller's model (a :class:`hybrid5dof.Robot`).
        q0: the start configuration (nq,), or ``None``; used by factories that scale by it.
        labels: how to name each option in messages (the CLI passes ``{"kp": "--kp", ...}``);
            by default ``"kp ="``.
        **options: the user's settings; ``None`` values count as not given.

    Raises:
        InvalidInput: an unknown name (the choices listed), an option the controller does not
            take, a gain that is not a finite number > 0 (named as the user gave it), or the
            controller's own refusal.
    """
    entry = controller_entry(name)
    given = {key: value for key, value in options.items() if value is not None}
    labels = dict(labels or {})
    for key, value in given.items():
        label = labels.get(key, f"{key} =")
        if key not in entry.options:
            takes = f"it takes {', '.join(labels.get(o, o) for o in entry.options)}" if entry.options else \
                "it takes no options"
            raise InvalidInput(f"the {entry.name} controller does not use {label.rstrip(' =')} (got {value!r}): "
                               f"{takes} (its gains: {entry.gain_policy})")
        if key in entry.positive:
            given[key] = _positive_number(value, label, entry)
    return entry.factory(robot, q0, **given)


# -- the built-ins -------------------------------------------------------------------------------
def _computed_torque(robot: Any, q0: Any, kp: float = 25.0, kd: float = 10.0) -> Controller:
    return ComputedTorque(robot, kp=kp, kd=kd)


def _start_inertia(robot: Any, q0: Any) -> Any:
    """diag M(q0) [kg or kg·m²], (nv,); without q0, at the middle of the joint limits (0 on an unlimited joint)."""
    if q0 is None:
        lower, upper = np.asarray(robot.q_lower, dtype=float), np.asarray(robot.q_upper, dtype=float)
        bounded = np.isfinite(lower) & np.isfinite(upper)
        q0 = np.clip(np.zeros(lower.shape), lower, upper)
        q0[bounded] = 0.5 * (lower[bounded] + upper[bounded])
    return np.diag(robot.mass_matrix(q0))


def _pd_gravity(robot: Any, q0: Any, kp: float = 400.0, kd: float = 40.0) -> Controller:
    inertia = _start_inertia(robot, q0)
    return PDGravity(robot, kp=kp * inertia, kd=kd * inertia)


def _sliding_mode(robot: Any, q0: Any, kd: float | None = None) -> Controller:
    return SlidingMode(robot) if kd is None else SlidingMode(robot, lam=0.5 * kd, kd=0.5 * kd)


def _joint_pid(robot: Any, q0: Any) -> Controller:
    return IndependentJointPID(robot)


register_controller(
    "computed-torque", _computed_torque, description="inverse-dynamics control on the controller's model (SPEC §6)",
    gain_policy="kp [1/s²] and kd [1/s] used as is on every joint, default 25 and 10: a double pole at −5 rad/s",
    options=("kp", "kd"),
)
register_controller(
    "pd-gravity", _pd_gravity, description="joint PD with gravity compensation",
    gain_policy="kp [1/s²] and kd [1/s] scaled by each joint's inertia at the start, Kp_i = kp·M_ii(q0), "
                "Kd_i = kd·M_ii(q0); default 400 and 40 (ωn = 20 rad/s)",
    options=("kp", "kd"),
)
register_controller(
    "sliding-mode", _sliding_mode, description="Slotine–Li sliding mode with a boundary layer, robust to model error",
    gain_policy="kd [1/s] sets Λ = Kd = kd/2 (the computed-torque bandwidth for the same kd); default Λ = Kd = 5; "
                "no kp",
    options=("kd",),
)
register_controller(
    "joint-pid", _joint_pid, description="the report's DC-motor PID on every joint through a gear (SPEC §6)",
    gain_policy="the report's motor-loop gains P, I, D, N (SPEC §6); no kp or kd",
)
