"""What a drive controller needs from a machine: :class:`ActuatorMap`, and a log of the drive signals.

A machine whose motors drive coordinates ``u`` other than its serial joints ``q`` (e.g. ball-screw
nuts behind a parallel pair) provides an :class:`ActuatorMap`; the generic drive controllers of
:mod:`hybrid5dof.drives.controllers` only talk to it. Efforts relate by virtual work,
``τ = (∂u/∂q)ᵀ w``.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ..machine import Channel

__all__ = ["SIGNALS", "ActuatorMap", "DriveLog"]

Array = NDArray[np.float64]


class ActuatorMap(Protocol):
    """The map between a machine's serial joints ``q`` (nv,) and its motor coordinates ``u`` (n,)."""

    names: tuple[str, ...]

    def actuator_state(self, q: Array, v: Array) -> tuple[Array, Array]:
        """``(u, u̇)`` (n,) each of a joint state ``q, v`` (nv,)."""
        ...

    def actuator_reference(self, q: Array, qd: Array, qdd: Array) -> tuple[Array, Array, Array]:
        """``(u, u̇, ü)`` (N, n) each of a joint motion (N, nv) each."""
        ...

    def actuator_motion(self, q: Array, qd: Array, qdd: Array) -> tuple[Array, Array, Array]:
        """``(u, u̇, ü)`` (n,) each of one joint motion sample (nv,) each."""
        ...

    def joint_efforts(self, q: Array, w: Array) -> Array:
        """Joint efforts ``τ = (∂u/∂q)ᵀ w`` (nv,) of actuator efforts ``w`` (n,)."""
        ...

    def actuator_efforts(self, q: Array, tau: Array) -> Array:
        """Actuator efforts ``w = (∂u/∂q)⁻ᵀ τ`` (n,) of joint efforts ``tau`` (nv,)."""
        ...

    def holding_efforts(self, q: Array) -> Array:
        """Actuator efforts (n,) that hold the machine still at ``q`` (gravity) [N or N·m]."""
        ...

    def drive_plant(self, robot: Any) -> Any:
        """``robot`` carrying the drives' reflected inertia (the plant a drive controller needs)."""
        ...

    def check_drive_plant(self, plant: Any) -> None:
        """Raise :class:`~hybrid5dof.errors.InvalidInput` if ``plant`` lacks the drives' reflected inertia."""
        ...


#: Signals a :class:`DriveLog` keeps per motor: (key, unit, description).
SIGNALS = (
    ("voltage", "V", "amplifier output voltage (clipped)"),
    ("current", "A", "armature current"),
    ("current_cmd", "A", "current command (clipped)"),
    ("speed", "rad/s", "motor speed"),
    ("torque", "N·m", "motor torque Kt·i"),
    ("power", "W", "electrical power V·i"),
    ("voltage_saturated", "1", "1 while the voltage command is clipped"),
    ("current_saturated", "1", "1 while the current command is clipped"),
)


class DriveLog:
    """The drive signals at every time a control law was evaluated; the last call at a time wins.

    The simulator evaluates the law at each recorded instant ``k·dt`` after the stages that led
    there (RK4's last stage of the previous step lands on the same time), so the last write at a
    sample time is the value at the recorded state. Sample times never evaluated (between the
    instants of a sampled controller) hold the previous value (zero-order hold).
    """

    def __init__(self, names: tuple[str, ...]) -> None:
        self.names = names
        self.times: list[float] = []
        self.rows: list[Array] = []

    def write(self, t: float, *values: Array) -> None:
        """Store the signals (n,) each evaluated at time ``t`` [s], in the order of :data:`SIGNALS`."""
        self.times.append(t)
        self.rows.append(np.array(values, dtype=float))

    def samples(self, times: Array) -> dict[str, Array]:
        """Each signal at the recorded instants ``times`` (N,) [s, evenly spaced], shape (N, n) each."""
        times = np.asarray(times, dtype=float)
        n = len(self.names)
        table = np.full((times.size, len(SIGNALS), n), np.nan)
        if self.times and times.size:
            dt = float(times[1] - times[0]) if times.size > 1 else 1.0
            position = (np.asarray(self.times) - times[0]) / dt
            index = np.rint(position).astype(int)
            on_sample = (np.abs(position - index) < 1e-6) & (index >= 0) & (index < times.size)
            for call in np.flatnonzero(on_sample):  # in call order: the last call at a sample wins
                table[index[call]] = self.rows[call]
        for k in range(1, times.size):  # zero-order hold of a sampled controller
            missing = np.isnan(table[k])
            table[k][missing] = table[k - 1][missing]
        table = np.nan_to_num(table, nan=0.0)
        return {key: table[:, j, :] for j, (key, _, _) in enumerate(SIGNALS)}

    def summary(self, times: Array, limits: Any) -> list[dict[str, Any]]:
        """One entry per motor: name, peaks, limits and the time spent saturated [s].

        Args:
            times: the recorded instants (N,) [s], evenly spaced.
            limits: the drives (``voltage_limit``, ``current_limit``, ``max_speed`` arrays (n,)).
        """
        s = self.samples(times)
        dt = float(times[1] - times[0]) if len(times) > 1 else 0.0
        entries = []
        for j, name in enumerate(self.names):
            saturated = (s["voltage_saturated"][:, j] > 0.5) | (s["current_saturated"][:, j] > 0.5)
            entries.append({
                "name": name,
                "peak_voltage_V": float(np.max(np.abs(s["voltage"][:, j]))),
                "voltage_limit_V": float(limits.voltage_limit[j]),
                "peak_current_A": float(np.max(np.abs(s["current"][:, j]))),
                "peak_current_cmd_A": float(np.max(np.abs(s["current_cmd"][:, j]))),
                "current_limit_A": float(limits.current_limit[j]),
                "peak_speed_rad_s": float(np.max(np.abs(s["speed"][:, j]))),
                "max_speed_rad_s": float(limits.max_speed[j]),
                "peak_torque_Nm": float(np.max(np.abs(s["torque"][:, j]))),
                "peak_power_W": float(np.max(np.abs(s["power"][:, j]))),
                "saturated_time_s": float(np.count_nonzero(saturated) * dt),
                "voltage_saturated_time_s": float(np.count_nonzero(s["voltage_saturated"][:, j] > 0.5) * dt),
                "current_saturated_time_s": float(np.count_nonzero(s["current_saturated"][:, j] > 0.5) * dt),
            })
        return entries

    def channels(self, times: Array) -> dict[str, Channel]:
        """The signals as History channels ``"drive_<signal>"``, one column per motor (N, n) each."""
        s = self.samples(times)
        labels = tuple(self.names)
        return {f"drive_{key}": Channel(s[key], tuple(f"{key}_{n}" for n in labels), unit,
                                        "velocity" if key == "speed" else "other", f"motor {text}")
                for key, unit, text in SIGNALS}
