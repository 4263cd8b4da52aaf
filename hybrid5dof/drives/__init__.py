"""Servo drives on a machine's actuators: motor + amplifier + transmission models, cascades, limits.

Generic (no machine imports): a machine supplies its drives' numbers (:class:`Drive`) and an
:class:`~hybrid5dof.drives.actuated.ActuatorMap` between its joints and its motor coordinates.

* :mod:`~hybrid5dof.drives.drive` — :class:`Drive` / :class:`DriveBank`: the DC motor's electrical
  and mechanical equations, the transmission (ball screw or gearbox), friction and efficiency,
  and the amplifier's voltage and current limits (torque–speed envelope).
* :mod:`~hybrid5dof.drives.cascade` — position → velocity → current loops with back-calculation
  anti-windup, and their tuning.
* :mod:`~hybrid5dof.drives.controllers` — :class:`DriveCascade` and :class:`ThroughDrives`.
"""

from __future__ import annotations

from typing import Any

from .cascade import CascadeGains, pi_antiwindup, tune
from .drive import Drive, DriveBank

__all__ = [
    "ActuatorMap",
    "CascadeGains",
    "Drive",
    "DriveBank",
    "DriveCascade",
    "DriveLog",
    "ThroughDrives",
    "pi_antiwindup",
    "tune",
]


def __getattr__(name: str) -> Any:
    # the controllers (and the log, which uses hybrid5dof.machine) load on first use: the machine's
    # parameters import Drive from here, and the controllers import the control layer, which
    # imports the machine's parameters
    if name in ("DriveCascade", "ThroughDrives"):
        from . import controllers

        return getattr(controllers, name)
    if name in ("ActuatorMap", "DriveLog"):
        from . import actuated

        return getattr(actuated, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
