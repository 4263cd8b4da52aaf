"""Controllers that act through real drives: :class:`DriveCascade` and :class:`ThroughDrives`.

Both output the joint efforts ``τ = (∂u/∂q)ᵀ w`` of the efforts ``w`` the drives deliver from their
armature currents (:meth:`~hybrid5dof.drives.drive.DriveMaths.delivered_effort`); the currents
are controller states, driven by the amplifier voltage through the armature's ``L di/dt``. The
plant must carry the drives' reflected inertia (rotor + screw), which moves with the machine.

* :class:`DriveCascade` — position → velocity → current per motor (:mod:`hybrid5dof.drives.cascade`),
  on the motor coordinates ``u`` of an :class:`~hybrid5dof.drives.actuated.ActuatorMap`;
  state ``[x_v, x_i, i]`` (3 n).
* :class:`ThroughDrives` — any joint-space controller whose efforts become current commands
  ``i* = clip(T(w*)/Kt, ±I_max)`` (``T`` the motor torque of :meth:`DriveMaths.motor_torque`),
  followed by the current loop; state ``[inner states, x_i, i]``.

Each keeps a :class:`~hybrid5dof.drives.actuated.DriveLog` of the calls since its last
:meth:`reset` (:attr:`log`): voltages, currents, speeds, saturation flags
(:meth:`actuator_report`, :meth:`channels`). With a sampled controller (``control_period``) the
currents, being controller states, advance once per period with the held rate (the simulator's
zero-order hold), so keep the period well below ``1/ω_c``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..control.base import Array, Controller, robot_size
from ..errors import InvalidInput
from ..machine import Channel
from .actuated import ActuatorMap, DriveLog
from .cascade import CascadeGains, current_loop, tune, velocity_loop
from .drive import DriveBank

__all__ = ["DriveCascade", "ThroughDrives"]


class _DriveController(Controller):
    """What both drive controllers share: the drives, the actuator map, the current loop and the log."""

    def __init__(self, robot: Any, actuators: ActuatorMap, drives: DriveBank, gains: CascadeGains) -> None:
        if not isinstance(drives, DriveBank):
            raise InvalidInput(f"drives must be a hybrid5dof.drives.DriveBank, got {type(drives).__name__}")
        if tuple(actuators.names) != tuple(drives.names):
            raise InvalidInput(f"the drives {list(drives.names)} must match the actuators {list(actuators.names)}")
        self.robot = robot
        self.nv = robot_size(robot, type(self).__name__)
        self.actuators = actuators
        self.drives = drives
        self.gains = gains
        self.n_motors = len(drives)
        self.log = DriveLog(drives.names)

    def reset(self) -> None:
        """Start a new drive log (``simulate`` calls this before a run)."""
        self.log = DriveLog(self.drives.names)

    @property
    def fastest_rate(self) -> float:
        """|fastest pole| of the current loops [rad/s] (:meth:`CascadeGains.fastest_rate`)."""
        return self.gains.fastest_rate(self.drives)

    def _holding_current(self, q: Array, omega: Array) -> Array:
        """Armature currents that hold the machine at ``q`` while turning at ``omega`` (friction included)."""
        w = self.actuators.holding_efforts(q)
        return np.clip(self.drives.current(self.drives.motor_torque(w, omega)), -self.drives.current_limit,
                       self.drives.current_limit)

    def _current_stage(self, t: float, q: Array, omega: Array, current_cmd: Array, unclipped_cmd: Array,
                       x_i: Array, current: Array) -> tuple[Array, Array, Array]:
        """Current loop and log: ``(τ (nv,), x_i_dot, di_dt)``."""
        d = self.drives
        voltage, unclipped_v, xi_dot, di_dt = current_loop(d, self.gains, current_cmd, current, omega, x_i)
        self.log.write(t, voltage, current, current_cmd, omega, d.torque_constant * current, voltage * current,
                       unclipped_v != voltage, unclipped_cmd != current_cmd)  # the order of SIGNALS
        return self.actuators.joint_efforts(q, d.delivered_effort(current, omega)), xi_dot, di_dt

    def actuator_report(self, times: Array) -> list[dict[str, Any]]:
        """Per motor over the last run, at its recorded instants ``times`` (N,) [s]: ``name``,
        ``peak_voltage_V``, ``voltage_limit_V``, ``peak_current_A``, ``current_limit_A``, peak speed,
        torque and power, and the time spent saturated [s]."""
        return self.log.summary(np.asarray(times, dtype=float), self.drives)

    def channels(self, times: Array) -> dict[str, Channel]:
        """The drive signals of the last run as History channels (``"drive_voltage"``, …)."""
        return self.log.channels(np.asarray(times, dtype=float))

    #: The drives turn the machine's actuators: ``simulate`` refuses ``closed_loop=False``.
    requires_closed_loop = True

    def plant_for(self, robot: Any) -> Any:
        """``robot`` with the drives' reflected inertia (the machine's :meth:`ActuatorMap.drive_plant`)."""
        return self.actuators.drive_plant(robot)

    def check_plant(self, plant: Any) -> None:
        """Refuse a plant without the drives' reflected inertia (the motors would drive a lighter machine).

        Raises:
            InvalidInput: see :meth:`ActuatorMap.check_drive_plant`.
        """
        self.actuators.check_drive_plant(plant)


class DriveCascade(_DriveController):
    """Position → velocity → current cascade on every motor, with anti-windup and amplifier limits.

    Args:
        robot: the controller's robot (its size).
        actuators: the machine's :class:`ActuatorMap` (names match ``drives.names``).
        drives: the drives (n motors).
        load_inertia: the machine inertia each motor moves, at the actuator [kg or kg·m²] (n,),
            used to tune the velocity loop (``/ G²`` to the motor shaft) and the acceleration
            feedforward.
        gains: explicit :class:`CascadeGains` (otherwise :func:`~hybrid5dof.drives.cascade.tune`).
        feedforward: add the reference's acceleration ``J α_ref/(η Kt)`` to the current command.
    """

    def __init__(self, robot: Any, actuators: ActuatorMap, drives: DriveBank, load_inertia: Any = 0.0, *,
                 gains: CascadeGains | None = None, feedforward: bool = True) -> None:
        ratio = np.asarray(drives.ratio)
        motor_side = np.broadcast_to(np.asarray(load_inertia, dtype=float), (len(drives),)) / ratio**2
        super().__init__(robot, actuators, drives, tune(drives, motor_side) if gains is None else gains)
        inertia = drives.rotor_inertia + drives.transmission_inertia + motor_side
        self._accel_gain = inertia / (drives.efficiency * drives.torque_constant) if feedforward \
            else np.zeros(self.n_motors)
        self.n_states = 3 * self.n_motors
        self.name = "actuator cascade PID"

    def initial_state(self, q: Any, v: Any, reference: Any) -> Array:
        """Integrators and currents holding the machine at the start (a bumpless start)."""
        q, v = self.check_measurement(q, v)
        omega = self.drives.ratio * self.actuators.actuator_state(q, v)[1]
        current = self._holding_current(q, omega)
        return np.concatenate([current, self.drives.resistance * current, current])  # di/dt = 0

    def compute(self, t: float, q: Array, v: Array, reference: Any, x: Array) -> tuple[Array, Array]:
        """Joint efforts of the drives' currents and ``[ẋ_v, ẋ_i, di/dt]``."""
        n, d = self.n_motors, self.drives
        u_ref, ud_ref, udd_ref = self.actuators.actuator_motion(reference.q, reference.qd, reference.qdd)
        u, ud = self.actuators.actuator_state(q, v)
        ratio = d.ratio
        theta, omega = ratio * u, ratio * ud
        x_v, x_i, current = x[:n], x[n : 2 * n], x[2 * n :]
        cmd, unclipped, xv_dot = velocity_loop(d, self.gains, ratio * u_ref, ratio * ud_ref, theta, omega,
                                               x_v, self._accel_gain * ratio * udd_ref)
        tau, xi_dot, di_dt = self._current_stage(t, q, omega, cmd, unclipped, x_i, current)
        return tau, np.concatenate([xv_dot, xi_dot, di_dt])

    def describe(self) -> dict[str, Any]:
        """Name, motors and the loop gains (per motor)."""
        g = self.gains
        return {"name": self.name, "motors": list(self.drives.names),
                "position_gain": g.position.tolist(), "velocity_p": g.velocity_p.tolist(),
                "velocity_i": g.velocity_i.tolist(), "current_p": g.current_p.tolist(),
                "current_i": g.current_i.tolist()}


class ThroughDrives(_DriveController):
    """A joint-space controller driving the machine through the drives' current loops and limits.

    The inner controller's joint efforts ``τ*`` become actuator efforts ``w* = (∂u/∂q)⁻ᵀ τ*``,
    motor torques ``T* = w*/(η G) + friction(ω)`` and current commands ``i* = clip(T*/Kt, ±I_max)``;
    the current PI then drives the armature within ``±V_max``.

    Args:
        inner: the joint-space controller (e.g. computed torque on a model with the drives' inertia).
        actuators, drives: as :class:`DriveCascade`.
        current_bandwidth: ω_c of the current loop [rad/s].
    """

    def __init__(self, inner: Any, actuators: ActuatorMap, drives: DriveBank, *,
                 current_bandwidth: float = 1000.0) -> None:
        if not isinstance(inner, Controller):
            raise InvalidInput(f"inner must be a hybrid5dof.control.Controller, got {type(inner).__name__}")
        gains = tune(drives, 0.0, (current_bandwidth, 0.5 * current_bandwidth, 0.25 * current_bandwidth))
        super().__init__(inner.robot if hasattr(inner, "robot") else inner, actuators, drives, gains)
        self.inner = inner
        self.n_inner = int(inner.n_states)
        self.n_states = self.n_inner + 2 * self.n_motors
        self.name = f"{inner.name} through the drives"

    @property
    def fastest_rate(self) -> float:
        """The faster of the inner controller's and the current loops' fastest poles [rad/s]."""
        inner = self.inner.fastest_rate
        return max(self.gains.fastest_rate(self.drives), 0.0 if inner is None else float(inner))

    def reset(self) -> None:
        """Reset the inner controller and the drive log."""
        super().reset()
        self.inner.reset()

    def initial_state(self, q: Any, v: Any, reference: Any) -> Array:
        """The inner controller's start state, and currents holding the machine."""
        q, v = self.check_measurement(q, v)
        inner = np.asarray(self.inner.initial_state(q, v, reference), dtype=float).reshape(-1)
        omega = self.drives.ratio * self.actuators.actuator_state(q, v)[1]
        current = self._holding_current(q, omega)
        return np.concatenate([inner, self.drives.resistance * current, current])

    def compute(self, t: float, q: Array, v: Array, reference: Any, x: Array) -> tuple[Array, Array]:
        """Joint efforts of the drives' currents and ``[inner ẋ, ẋ_i, di/dt]``."""
        n, m, d = self.n_inner, self.n_motors, self.drives
        tau_cmd, inner_dot = self.inner.compute(t, q, v, reference, x[:n])
        omega = d.ratio * self.actuators.actuator_state(q, v)[1]
        unclipped = d.current(d.motor_torque(self.actuators.actuator_efforts(q, np.asarray(tau_cmd)), omega))
        cmd = np.clip(unclipped, -d.current_limit, d.current_limit)
        tau, xi_dot, di_dt = self._current_stage(t, q, omega, cmd, unclipped, x[n : n + m], x[n + m :])
        parts = [np.asarray(inner_dot, dtype=float).reshape(-1)] if n else []
        return tau, np.concatenate([*parts, xi_dot, di_dt])

    def describe(self) -> dict[str, Any]:
        """The inner controller's description, the motors and the current-loop gains."""
        return {"name": self.name, "inner": self.inner.describe(), "motors": list(self.drives.names),
                "current_p": self.gains.current_p.tolist(), "current_i": self.gains.current_i.tolist()}
