"""Joint-space controllers (SPEC §6) and the report's DC-motor position loop.

Every controller follows :class:`Controller`: ``initial_state(q, v, reference)`` and a pure
``output(t, q, v, reference, x) -> (tau, x_dot)``; each uses only the measured joint state, the
reference sample (``.q``, ``.qd``, ``.qdd``) and its *own* robot model.

* :class:`ComputedTorque` — inverse-dynamics control, exact error dynamics with an exact model.
* :class:`PDGravity` — PD with gravity compensation.
* :class:`SlidingMode` — Slotine–Li sliding mode with a boundary layer, robust to model error.
* :class:`IndependentJointPID` — the report's DC-motor PID on every joint through a gear.
* :mod:`~hybrid5dof.control.dc_motor` — the single-motor loop, its poles and step scenario.
"""

from __future__ import annotations

from . import dc_motor
from .base import Controller, as_gain
from .computed_torque import ComputedTorque
from .dc_motor import REPORT_MOTOR, REPORT_PID, DCMotor, PIDGains, StepResponse, pid_step_scenario
from .joint_pid import IndependentJointPID
from .pd_gravity import PDGravity
from .sliding_mode import SlidingMode

__all__ = [
    "REPORT_MOTOR",
    "REPORT_PID",
    "ComputedTorque",
    "Controller",
    "DCMotor",
    "IndependentJointPID",
    "PDGravity",
    "PIDGains",
    "SlidingMode",
    "StepResponse",
    "as_gain",
    "dc_motor",
    "pid_step_scenario",
]
