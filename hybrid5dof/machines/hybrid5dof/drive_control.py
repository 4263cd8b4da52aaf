"""Control of the hybrid machine through its five drives, and the ``"actuator-pid"`` registry entry.

* :func:`actuator_pid` — the position → velocity → current cascade on X1, X2, φ3, φ4, φ5
  (:class:`hybrid5dof.drives.DriveCascade`), tuned on the machine's inertia at the start.
* :func:`through_drives` — any joint-space controller (the report's joint PID, computed torque…)
  commanding the drives' currents (:class:`hybrid5dof.drives.ThroughDrives`).
* :func:`drive_plant` — the robot to simulate: the machine with the drives' reflected inertia
  (``simulate(..., closed_loop=True)``: the motors drive the screws, not φ1, φ2).
* :func:`record_drives` — after a run, the drive signals as History channels and the per-motor
  summary ``history.metadata["actuators"]``.

Importing this module registers ``"actuator-pid"`` in :mod:`hybrid5dof.control.registry`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...control.registry import controller_names, register_controller
from ...drives.controllers import DriveCascade, ThroughDrives
from ...errors import InvalidInput
from .actuators import HybridActuators, drive_plant_params
from .params import Params

__all__ = ["actuator_pid", "check_closed_loop", "drive_plant", "drive_plant_params", "record_drives", "through_drives"]


def _params_of(robot: Any) -> Params:
    params = getattr(robot, "params", None)
    if not isinstance(params, Params):
        raise InvalidInput(f"the hybrid machine's drives need its model (robot.params a Params), got "
                           f"{type(robot).__name__}")
    return params


def actuator_pid(robot: Any, q0: Any = None, *, feedforward: bool = True) -> DriveCascade:
    """The cascade on the five motors of ``robot`` (a hybrid :class:`~hybrid5dof.Robot` or its closed-loop view).

    Args:
        robot: the controller's model; its ``params.drives`` are the drives.
        q0: configuration (5,) where the machine's inertia tunes the velocity loops (mid-range when ``None``).
        feedforward: acceleration feedforward through the inertia at ``q0``.
    """
    params = _params_of(robot)
    q = 0.5 * (params.lower + params.upper) if q0 is None else np.asarray(q0, dtype=float)
    q = np.where(np.isfinite(q), q, 0.0)
    actuators = HybridActuators(params, load_plant=_load)
    return DriveCascade(robot, actuators, params.drives.bank(), actuators.actuator_inertia(q), feedforward=feedforward)


def through_drives(controller: Any, params: Params) -> ThroughDrives:
    """``controller``'s joint efforts commanded as currents of the drives of ``params``."""
    return ThroughDrives(controller, HybridActuators(params, load_plant=_load), params.drives.bank())


def check_closed_loop(closed_loop: bool) -> None:
    """Refuse the drives on the serial chain: the machine's motors turn the screws X1, X2, not φ1, φ2.

    Raises:
        InvalidInput: ``closed_loop`` is false (CLI: ``--drives`` / ``actuator-pid`` without ``--closed-loop``).
    """
    if not closed_loop:
        raise InvalidInput(
            "the drives act on the real actuators X1, X2 (the screw nuts), φ3, φ4, φ5 of the whole machine: "
            "pass --closed-loop (simulate(..., closed_loop=True)); the serial chain has no screws to drive"
        )


def _load(params: Params) -> Any:
    from .serial import load

    return load(params)


def drive_plant(params: Params) -> Any:
    """The serial robot of :func:`~.actuators.drive_plant_params` (``simulate(..., plant=…, closed_loop=True)``)."""
    return _load(drive_plant_params(params))


def record_drives(history: Any, controller: Any) -> list[dict[str, Any]]:
    """Add the drive signals of the run to ``history`` (channels ``drive_*``, ``metadata["actuators"]``).

    Returns:
        The per-motor summary (``name``, ``peak_voltage_V``, ``voltage_limit_V``, ``peak_current_A``,
        ``current_limit_A``, peak speed, torque, power, saturated time).
    """
    if not isinstance(controller, (DriveCascade, ThroughDrives)):
        raise InvalidInput(f"record_drives needs a drive controller, got {type(controller).__name__}")
    history.channels.update(controller.channels(history.t))
    report = controller.actuator_report(history.t)
    history.metadata["actuators"] = report
    return report


if "actuator-pid" not in controller_names():
    register_controller(
        "actuator-pid", lambda robot, q0: actuator_pid(robot, q0),
        description="position → velocity → current cascade on the real motors X1, X2, φ3, φ4, φ5 (needs "
                    "--closed-loop)",
        gain_policy="bandwidths 1000 / 150 / 30 rad/s (current, velocity, position) on the drives of Params.drives; "
                    "no kp or kd",
    )
