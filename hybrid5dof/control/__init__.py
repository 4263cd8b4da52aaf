"""Joint-space controllers (SPEC §6), the report's DC-motor position loop, and the registry.

Every controller is a :class:`Controller`: a subclass implements one method,
``compute(t, q, v, reference, x) -> (tau, x_dot)`` (pure; ``reference`` has ``.q``, ``.qd``,
``.qdd``), and sets ``nv`` (and ``n_states`` with ``initial_state`` for internal states);
``output`` is the checked entry around it. Each uses only the measured joint state, the
reference sample and its *own* robot model.

* :class:`ComputedTorque` — inverse-dynamics control, exact error dynamics with an exact model.
* :class:`PDGravity` — PD with gravity compensation.
* :class:`SlidingMode` — Slotine–Li sliding mode with a boundary layer, robust to model error.
* :class:`IndependentJointPID` — the report's DC-motor PID on every joint through a gear.
* :mod:`~hybrid5dof.control.dc_motor` — the single-motor loop, its poles and step scenario.
* :mod:`~hybrid5dof.control.registry` — controllers by name (:func:`build_controller`,
  :func:`register_controller`), which the CLI's ``--controller`` reads.
"""

from __future__ import annotations

from . import dc_motor
from .base import Controller, as_gain
from .computed_torque import ComputedTorque
from .dc_motor import REPORT_MOTOR, REPORT_PID, DCMotor, PIDGains, StepResponse, pid_step_scenario
from .joint_pid import IndependentJointPID
from .pd_gravity import PDGravity
from .registry import build_controller, controller_names, register_controller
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
    "build_controller",
    "controller_names",
    "dc_motor",
    "pid_step_scenario",
    "register_controller",
]
