"""One servo drive: a DC servo motor, its amplifier and its transmission to an actuator coordinate.

The motor (armature-controlled, SI)::

    L di/dt = V − R i − Ke ω,          T_m = Kt i                    (electrical side)
    ω = G u̇                                                          (rigid transmission)
    w = η G (T_m − b ω − T_c tanh(ω/ω_s))                            (effort delivered to the machine)

with ``u`` the actuator coordinate (a nut position [m] behind a ball screw, or a joint angle [rad]
behind a gearbox) and ``G`` the transmission ratio (motor rad per m or per rad). The rotor and
the screw or gearbox turn with the motor: their inertia reflects to the actuator as
``(J_m + J_t) G²`` [kg or kg·m²], which belongs to the *machine* (it is added to the plant's
armature), so ``w`` is net of friction but not of inertia. The efficiency ``η`` applies to the
torque in both power directions (a simplification: conservative when motoring, optimistic when
the load drives the motor).

The amplifier limits the voltage to ``|V| ≤ V_max`` and the current to ``|i| ≤ I_max``; in steady
state (``di/dt = 0``) the torque available at speed ω is therefore
``T ≤ Kt min(I_max, (V_max − Ke ω)/R)`` (:meth:`DriveMaths.torque_envelope`).

:class:`Drive` holds one drive's numbers; :class:`DriveBank` stacks several into arrays so the
same formulas (:class:`DriveMaths`) run on all motors at once.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameters

__all__ = ["Drive", "DriveBank", "DriveMaths"]

Array = NDArray[np.float64]

#: Fields that must be finite and > 0.
_POSITIVE = (
    "resistance", "inductance", "torque_constant", "emf_constant", "rotor_inertia", "gear",
    "voltage_limit", "current_limit", "continuous_current", "max_speed", "effort_limit", "friction_speed",
)
#: Fields that must be finite and ≥ 0.
_NON_NEGATIVE = ("transmission_inertia", "viscous_friction", "coulomb_friction")


class DriveMaths:
    """The drive formulas, written once for a :class:`Drive` (floats) or a :class:`DriveBank` (arrays)."""

    resistance: Any
    inductance: Any
    torque_constant: Any
    emf_constant: Any
    rotor_inertia: Any
    transmission_inertia: Any
    lead: Any
    gear: Any
    efficiency: Any
    viscous_friction: Any
    coulomb_friction: Any
    friction_speed: Any
    voltage_limit: Any
    current_limit: Any
    continuous_current: Any
    max_speed: Any
    effort_limit: Any

    @property
    def ratio(self) -> Any:
        """Transmission ratio ``G``: motor rad per actuator unit (``2π·gear/lead`` [rad/m] or ``gear``)."""
        lead = np.asarray(self.lead, dtype=float)
        screw = np.where(lead > 0.0, 2.0 * math.pi / np.where(lead > 0.0, lead, 1.0), 1.0)
        return _out(screw * self.gear)

    @property
    def reflected_inertia(self) -> Any:
        """Rotor + transmission inertia seen at the actuator, ``(J_m + J_t) G²`` [kg or kg·m²]."""
        return (self.rotor_inertia + self.transmission_inertia) * self.ratio**2

    @property
    def electrical_time_constant(self) -> Any:
        """``L / R`` [s]."""
        return self.inductance / self.resistance

    def mechanical_time_constant(self, load_inertia: Any = 0.0) -> Any:
        """``J R / (Kt Ke + R b)`` [s] with ``J = J_m + J_t + load_inertia`` (all at the motor shaft, kg·m²).

        The speed of the motor under a voltage step, with ``L → 0`` and no Coulomb friction, rises
        as ``1 − exp(−t/τ_m)``.
        """
        inertia = self.rotor_inertia + self.transmission_inertia + load_inertia
        return inertia * self.resistance / (self.torque_constant * self.emf_constant
                                            + self.resistance * self.viscous_friction)

    @property
    def peak_torque(self) -> Any:
        """``Kt I_max`` [N·m]: the most torque the amplifier's current limit allows."""
        return self.torque_constant * self.current_limit

    @property
    def continuous_torque(self) -> Any:
        """``Kt I_cont`` [N·m]: the RMS torque the motor carries without overheating."""
        return self.torque_constant * self.continuous_current

    @property
    def no_load_speed(self) -> Any:
        """``V_max / Ke`` [rad/s]: where the back-EMF uses the whole supply voltage."""
        return self.voltage_limit / self.emf_constant

    # -- conversions (arrays broadcast against the drive's fields) ---------------------------
    def motor_speed(self, actuator_rate: Any) -> Any:
        """Motor speed ``ω = G u̇`` [rad/s] of an actuator rate [m/s or rad/s]."""
        return self.ratio * actuator_rate

    def friction_torque(self, motor_speed: Any) -> Any:
        """``b ω + T_c tanh(ω/ω_s)`` [N·m] at the motor shaft (smooth Coulomb friction)."""
        return self.viscous_friction * motor_speed + self.coulomb_friction * np.tanh(motor_speed / self.friction_speed)

    def delivered_effort(self, current: Any, motor_speed: Any) -> Any:
        """Effort at the actuator ``w = η G (Kt i − friction(ω))`` [N or N·m]."""
        return self.efficiency * self.ratio * (self.torque_constant * current - self.friction_torque(motor_speed))

    def motor_torque(self, effort: Any, motor_speed: Any) -> Any:
        """Motor torque [N·m] that delivers the actuator effort ``w`` at speed ω (inverse of :meth:`delivered_effort`).

        ``w`` is what the machine needs including the reflected inertia ``(J_m + J_t) G² ü``.
        """
        return effort / (self.efficiency * self.ratio) + self.friction_torque(motor_speed)

    def current(self, torque: Any) -> Any:
        """Armature current ``T / Kt`` [A]."""
        return torque / self.torque_constant

    def voltage(self, current: Any, motor_speed: Any, current_rate: Any = 0.0) -> Any:
        """Terminal voltage ``R i + L di/dt + Ke ω`` [V]."""
        return self.resistance * current + self.inductance * current_rate + self.emf_constant * motor_speed

    def current_rate(self, voltage: Any, current: Any, motor_speed: Any) -> Any:
        """``di/dt = (V − R i − Ke ω) / L`` [A/s]: the electrical dynamics."""
        return (voltage - self.resistance * current - self.emf_constant * motor_speed) / self.inductance

    def torque_envelope(self, motor_speed: Any) -> tuple[Any, Any]:
        """Steady-state torque range ``(T_min, T_max)`` [N·m] the amplifier allows at speed ω [rad/s].

        ``T_max = Kt min(I_max, (V_max − Ke ω)/R)``, ``T_min = −Kt min(I_max, (V_max + Ke ω)/R)``;
        beyond the no-load speed the range no longer contains 0 (the motor cannot hold that speed).
        """
        kt, r, ke = self.torque_constant, self.resistance, self.emf_constant
        upper = kt * np.minimum(self.current_limit, (self.voltage_limit - ke * motor_speed) / r)
        lower = -kt * np.minimum(self.current_limit, (self.voltage_limit + ke * motor_speed) / r)
        return lower, upper


@dataclass(frozen=True)
class Drive(DriveMaths):
    """One servo drive's numbers (SI). Every field is validated on construction.

    Attributes:
        name: the actuator it drives (e.g. ``"X1"``).
        resistance: armature resistance R [Ω].
        inductance: armature inductance L [H].
        torque_constant: Kt [N·m/A].
        emf_constant: back-EMF constant Ke [V·s/rad] (= Kt in SI for an ideal motor).
        rotor_inertia: motor rotor inertia J_m [kg·m²].
        transmission_inertia: screw or gearbox inertia at the motor shaft J_t [kg·m²].
        lead: ball-screw lead [m/rev]; 0 for a rotary gearbox.
        gear: reduction between motor and screw (or gearbox output) [rad/rad], ≥ 1 typically.
        efficiency: transmission efficiency η in (0, 1].
        viscous_friction: b at the motor shaft [N·m·s/rad].
        coulomb_friction: T_c at the motor shaft [N·m].
        friction_speed: ω_s of the smooth Coulomb friction ``tanh(ω/ω_s)`` [rad/s].
        voltage_limit: amplifier voltage limit V_max [V].
        current_limit: amplifier (peak) current limit I_max [A].
        continuous_current: motor's continuous (RMS) current rating [A].
        max_speed: motor's maximum speed [rad/s].
        effort_limit: largest actuator effort the transmission takes [N for a screw (axial load), N·m].
    """

    name: str
    resistance: float
    inductance: float
    torque_constant: float
    emf_constant: float
    rotor_inertia: float
    transmission_inertia: float
    lead: float
    gear: float
    efficiency: float
    viscous_friction: float
    coulomb_friction: float
    voltage_limit: float
    current_limit: float
    continuous_current: float
    max_speed: float
    effort_limit: float
    friction_speed: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InvalidParameters(f"Drive.name must be a non-empty string, got {self.name!r}")
        for item in fields(self):
            if item.name == "name":
                continue
            value = getattr(self, item.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
                raise InvalidParameters(f"drive {self.name}: {item.name} must be a number, got {value!r}")
            object.__setattr__(self, item.name, float(value))
        for name in _POSITIVE:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise InvalidParameters(f"drive {self.name}: {name} must be finite and > 0, got {value!r}")
        for name in (*_NON_NEGATIVE, "lead"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InvalidParameters(f"drive {self.name}: {name} must be finite and ≥ 0, got {value!r}")
        if not 0.0 < self.efficiency <= 1.0:
            raise InvalidParameters(f"drive {self.name}: efficiency must lie in (0, 1], got {self.efficiency!r}")
        if self.continuous_current > self.current_limit:
            raise InvalidParameters(
                f"drive {self.name}: continuous_current {self.continuous_current!r} A must not exceed the "
                f"amplifier's current_limit {self.current_limit!r} A"
            )
        # the motor must at least hold its rated current at standstill within the supply voltage
        if self.resistance * self.continuous_current >= self.voltage_limit:
            raise InvalidParameters(
                f"drive {self.name}: R·I_cont = {self.resistance * self.continuous_current:.4g} V must be below "
                f"voltage_limit {self.voltage_limit!r} V (the amplifier could not drive the rated current)"
            )

    @property
    def is_screw(self) -> bool:
        """True for a ball-screw drive (``lead > 0``), False for a rotary gearbox."""
        return self.lead > 0.0


@dataclass(frozen=True)
class DriveBank(DriveMaths):
    """Several drives' numbers stacked into arrays of shape (n,) (same field names as :class:`Drive`).

    Attributes:
        names: the drives' names, in order.
    """

    names: tuple[str, ...]
    resistance: Array
    inductance: Array
    torque_constant: Array
    emf_constant: Array
    rotor_inertia: Array
    transmission_inertia: Array
    lead: Array
    gear: Array
    efficiency: Array
    viscous_friction: Array
    coulomb_friction: Array
    voltage_limit: Array
    current_limit: Array
    continuous_current: Array
    max_speed: Array
    effort_limit: Array
    friction_speed: Array

    @classmethod
    def of(cls, drives: Any) -> DriveBank:
        """Stack a sequence of :class:`Drive` (at least one).

        Raises:
            InvalidParameters: an entry is not a :class:`Drive`, or the sequence is empty.
        """
        items = tuple(drives)
        if not items or not all(isinstance(d, Drive) for d in items):
            raise InvalidParameters(f"DriveBank.of needs a non-empty sequence of Drive, got {items!r:.80}")
        columns = {f.name: np.array([getattr(d, f.name) for d in items], dtype=float)
                   for f in fields(Drive) if f.name != "name"}
        for column in columns.values():
            column.flags.writeable = False
        return cls(names=tuple(d.name for d in items), **columns)

    def __len__(self) -> int:
        return len(self.names)

    @functools.cached_property
    def ratio(self) -> Array:
        """Transmission ratios ``G`` (n,), computed once (the controllers read them at every stage)."""
        screw = np.where(self.lead > 0.0, 2.0 * math.pi / np.where(self.lead > 0.0, self.lead, 1.0), 1.0)
        ratio: Array = np.asarray(screw * self.gear, dtype=np.float64)
        ratio.flags.writeable = False
        return ratio


def _out(value: Any) -> Any:
    array = np.asarray(value, dtype=float)
    return float(array) if array.ndim == 0 else array
