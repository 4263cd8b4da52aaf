"""The seam between the generic layers and a machine plug-in: :class:`MachineHooks`.

A machine (a subpackage of :mod:`hybrid5dof.machines`) attaches one hook object to the robots it
builds (``robot.machine``). Generic code (simulation, history, feasibility, viz, plots) asks that
object for what only the machine knows — actuator coordinates and forces, closed-form tool poses, its
own feasibility checks, its drawn model — and never asks "which machine is this?". A plain robot
(a URDF, a DH table, an example-robot-data arm) has ``robot.machine is None``; :func:`hooks_of` then
returns :data:`NO_HOOKS`, whose answers are all "nothing extra".

Subclass :class:`MachineHooks` and override what the machine adds; every method has a neutral default.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["NO_HOOKS", "Channel", "MachineHooks", "hooks_of"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Channel:
    """A named extra signal recorded along a run, e.g. the screw positions X1, X2.

    Attributes:
        values: samples, shape (N, k).
        labels: one column name per column, length k (e.g. ``("X1", "X2")``).
        unit: SI unit of every column (``"m"``, ``"rad"``, ``"N"``, ``"N·m"``, ``"V"``, ``"A"``, …).
        kind: ``"position"``, ``"velocity"``, ``"effort"`` or ``"other"`` (plots group channels by kind).
    """

    values: Array
    labels: tuple[str, ...]
    unit: str
    kind: str = "other"


class MachineHooks:
    """What a machine adds to the generic layers. The defaults add nothing.

    Attributes:
        name: the machine's name (``"hybrid5dof"``, ``"five_bar"``).
    """

    name: str = "robot"

    def tool_poses(self, q: Array) -> Array | None:
        """Tool poses (N, 4, 4) at configurations ``q`` (N, nq), or ``None`` to let Pinocchio compute them."""
        return None

    def history_channels(self, q: Array, v: Array, tau: Array) -> dict[str, Channel]:
        """Extra channels of a run from its joint positions, velocities and efforts (each (N, nv))."""
        return {}

    def feasibility_checks(self, q: Array, v: Array, a: Array, tau: Array, times: Array) -> list[Any]:
        """Machine-specific violations (``hybrid5dof.feasibility.Violation``) along a reference."""
        return []

    def leaves_valid_region(self, q: Array) -> str | None:
        """Why configuration ``q`` (nq,) is outside the machine's valid region, or ``None`` inside it."""
        return None

    def display(self) -> Any:
        """What the viewer draws: ``None`` for the robot's own model, else a machine-specific scene spec."""
        return None


#: The hooks of a robot that is none of the toolkit's machines.
NO_HOOKS = MachineHooks()


def hooks_of(robot: Any) -> MachineHooks:
    """``robot.machine`` if the robot carries machine hooks, else :data:`NO_HOOKS`."""
    hooks = getattr(robot, "machine", None)
    return NO_HOOKS if hooks is None else hooks
