"""The hybrid machine's motor coordinates ``u = [X1, X2, φ3, φ4, φ5]`` and what its drives must deliver.

* :class:`HybridActuators` — the :class:`~hybrid5dof.drives.actuated.ActuatorMap` of the machine:
  ``X1,2 = φ1 ∓ (L3/2) tan φ2`` (SPEC §4), ``u̇ = D q̇`` with ``D = blockdiag(∂X/∂φ, I3)``,
  ``ü = D q̈ + Ḋ q̇`` (``Ẍ1,2 = φ̈1 ∓ (k φ̈2 + k' φ̇2²)``, ``k = L3/(2cos²φ2)``,
  ``k' = L3 sin φ2 / cos³φ2``), efforts by virtual work ``τ = Dᵀ w``.
* :func:`drive_plant_params` — the parameter set of the machine *with* its drives: the rotor and
  screw inertias reflected to the actuators become its ``rotor_inertia``.
* :func:`actuator_loads` — along a motion, per motor: actuator effort, screw force, motor speed,
  torque, current, steady-state voltage ``R i + Ke ω``, power; :func:`utilisation` compares them
  with the ratings.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...drives.drive import DriveBank
from ...errors import InvalidInput
from .drive_params import ACTUATOR_NAMES
from .parallel import check_singularity, screw_forces
from .params import Params

__all__ = ["UTILISATION_KINDS", "ActuatorLoads", "HybridActuators", "actuator_loads", "drive_loop",
           "drive_plant_params", "utilisation"]

Array = NDArray[np.float64]


@functools.lru_cache(maxsize=4)
def drive_loop(params: Params) -> Any:
    """The closed-loop machine of :func:`drive_plant_params` (built once per parameter set, shared)."""
    from .closed_loop import load_closed_loop

    return load_closed_loop(drive_plant_params(params))


def drive_plant_params(params: Params) -> Params:
    """``params`` with the drives' reflected inertias as its ``rotor_inertia`` (idempotent).

    The closed-loop machine puts entry 0 on both screws and entries 2..4 on φ3..φ5
    (:attr:`~hybrid5dof.machines.hybrid5dof.drive_params.DriveParams.rotor_inertia`).
    """
    return params.replace(rotor_inertia=params.drives.rotor_inertia)


class HybridActuators:
    """The map between the serial joints ``q = [φ1..φ5]`` and the motor coordinates ``u = [X1, X2, φ3, φ4, φ5]``.

    Args:
        params: the parameter set (``L3``; the holding efforts use its closed-loop machine, built
            on first use with :func:`drive_plant_params`).
        load_plant: ``Params -> robot`` for :meth:`drive_plant` (``hybrid5dof.load``; none: refused).
    """

    names: tuple[str, ...] = ACTUATOR_NAMES

    def __init__(self, params: Params, load_plant: Any = None) -> None:
        self.params = params
        self.L3 = float(params.L3)
        self._load_plant = load_plant  # Params -> robot (drive_control passes its loader: no import cycle here)

    @cached_property
    def _loop(self) -> Any:
        return drive_loop(self.params)

    def drive_plant(self, robot: Any) -> Any:
        """The hybrid ``robot`` with the drives' reflected inertia as its rotor inertia (``robot`` if it has it)."""
        params = getattr(robot, "params", None)
        if not isinstance(params, Params):
            raise InvalidInput(f"the drives need a hybrid robot (hybrid5dof.load()), got {type(robot).__name__}")
        if np.allclose(params.rotor_inertia, params.drives.rotor_inertia, rtol=1e-12, atol=0.0):
            return robot
        if self._load_plant is None:
            raise InvalidInput("this actuator map has no plant loader: pass the drive plant as plant= "
                               "(drive_control.drive_plant(params))")
        return self._load_plant(drive_plant_params(params))

    def check_drive_plant(self, plant: Any) -> None:
        """Refuse a plant whose rotor inertia is not the drives' reflected inertia.

        Raises:
            InvalidInput: naming both (kg, kg·m²) and how to build the right plant.
        """
        params = getattr(plant, "params", None)
        if not isinstance(params, Params):
            raise InvalidInput(f"the drives need a hybrid plant with Params, got {type(plant).__name__}")
        if not np.allclose(params.rotor_inertia, params.drives.rotor_inertia, rtol=1e-12, atol=0.0):
            raise InvalidInput(
                f"the plant's rotor inertia {list(params.rotor_inertia)} is not the drives' reflected inertia "
                f"{list(params.drives.rotor_inertia)} (kg on the screws, kg·m² on φ3..φ5): the motors would drive "
                "another machine. Pass plant=None (simulate builds it) or plant=drive_control.drive_plant(params)")

    def _slopes(self, phi2: Any) -> tuple[Any, Any, Any]:
        """``(L3/2) tan φ2``, ``k = L3/(2cos²φ2)`` and ``dk/dφ2 = L3 sin φ2/cos³φ2``."""
        c = np.cos(phi2)
        return 0.5 * self.L3 * np.tan(phi2), 0.5 * self.L3 / (c * c), self.L3 * np.sin(phi2) / (c * c * c)

    def _scalar_slopes(self, phi2: float) -> tuple[float, float, float]:
        """:meth:`_slopes` of one angle with ``math`` (the controllers' per-stage path)."""
        c = math.cos(phi2)
        return 0.5 * self.L3 * math.tan(phi2), 0.5 * self.L3 / (c * c), self.L3 * math.sin(phi2) / (c * c * c)

    def actuator_state(self, q: Array, v: Array) -> tuple[Array, Array]:
        """``(u, u̇)`` (5,) each of a joint state (5,) each [m, m, m, rad, rad] and rates."""
        offset, k, _ = self._scalar_slopes(float(q[1]))
        u = np.array([q[0] - offset, q[0] + offset, q[2], q[3], q[4]])
        ud = np.array([v[0] - k * v[1], v[0] + k * v[1], v[2], v[3], v[4]])
        return u, ud

    def actuator_motion(self, q: Array, qd: Array, qdd: Array) -> tuple[Array, Array, Array]:
        """``(u, u̇, ü)`` (5,) each of one joint motion sample (5,) each (:meth:`actuator_reference` of one row)."""
        offset, k, dk = self._scalar_slopes(float(q[1]))
        bend = k * qdd[1] + dk * qd[1] * qd[1]
        return (np.array([q[0] - offset, q[0] + offset, q[2], q[3], q[4]]),
                np.array([qd[0] - k * qd[1], qd[0] + k * qd[1], qd[2], qd[3], qd[4]]),
                np.array([qdd[0] - bend, qdd[0] + bend, qdd[2], qdd[3], qdd[4]]))

    def actuator_reference(self, q: Array, qd: Array, qdd: Array) -> tuple[Array, Array, Array]:
        """``(u, u̇, ü)`` (N, 5) each of a joint motion (N, 5) each."""
        q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
        check_singularity(q[:, 1])
        offset, k, dk = self._slopes(q[:, 1])
        u, ud, udd = q.copy(), qd.copy(), qdd.copy()
        u[:, 0], u[:, 1] = q[:, 0] - offset, q[:, 0] + offset
        ud[:, 0], ud[:, 1] = qd[:, 0] - k * qd[:, 1], qd[:, 0] + k * qd[:, 1]
        bend = k * qdd[:, 1] + dk * qd[:, 1] ** 2
        udd[:, 0], udd[:, 1] = qdd[:, 0] - bend, qdd[:, 0] + bend
        return u, ud, udd

    def joint_efforts(self, q: Array, w: Array) -> Array:
        """``τ = Dᵀ w`` (5,): ``τ1 = F1 + F2``, ``τ2 = k (F2 − F1)``, ``τ3..5 = w3..5``."""
        _, k, _ = self._scalar_slopes(float(q[1]))
        return np.array([w[0] + w[1], k * (w[1] - w[0]), w[2], w[3], w[4]])

    def actuator_efforts(self, q: Array, tau: Array) -> Array:
        """``w = D⁻ᵀ τ`` (5,): ``F1,2 = τ1/2 ∓ τ2 cos²φ2/L3``, ``w3..5 = τ3..5``."""
        f1, f2 = screw_forces(float(q[1]), float(tau[0]), float(tau[1]), self.L3)
        return np.array([f1, f2, tau[2], tau[3], tau[4]])

    def holding_efforts(self, q: Array) -> Array:
        """Actuator efforts (5,) [N, N, N, N·m, N·m] holding the machine still at ``q`` (gravity, closed loop)."""
        zero = np.zeros(5)
        return np.asarray(self._loop.inverse_dynamics(q, zero, zero, check_limits=False), dtype=float)

    def actuator_inertia(self, q: Array) -> Array:
        """Diagonal of the machine's inertia in actuator coordinates, ``D⁻ᵀ M D⁻¹`` (5,) [kg, kg, kg, kg·m², kg·m²].

        ``M`` is the closed-loop machine's serial mass matrix with the drives' reflected inertia;
        that inertia is removed again here (the tuning adds the rotor and screw itself).
        """
        M = self._loop.serial_model().mass_matrix(q)
        _, k, _ = self._slopes(q[1])
        D = np.eye(5)
        D[:2, :2] = [[1.0, -k], [1.0, k]]
        Dinv = np.linalg.inv(D)
        inertia = np.diag(Dinv.T @ M @ Dinv) - np.asarray(self.params.drives.bank().reflected_inertia)
        return np.maximum(inertia, 0.0)


@dataclass(frozen=True)
class ActuatorLoads:
    """What each drive delivers along a motion, per sample and motor, shape (N, 5) each (SI).

    Attributes:
        times: sample times (N,) [s]. names: the motors.
        position, rate, acceleration: ``u, u̇, ü`` [m or rad, /s, /s²].
        effort: actuator effort incl. the reflected rotor/screw inertia [N or N·m].
        screw_force: the load on the nut or gearbox output, ``effort − J_r ü`` [N or N·m].
        speed: motor speed ω [rad/s]. torque: motor torque [N·m]. current: [A].
        voltage: steady-state terminal voltage ``R i + Ke ω`` [V]. power: electrical ``V i`` [W].
    """

    times: Array
    names: tuple[str, ...]
    position: Array
    rate: Array
    acceleration: Array
    effort: Array
    screw_force: Array
    speed: Array
    torque: Array
    current: Array
    voltage: Array
    power: Array


def actuator_loads(params: Params, times: Any, q: Any, qd: Any, qdd: Any, *, loop: Any = None) -> ActuatorLoads:
    """Motor loads of the joint motion ``q, qd, qdd`` (N, 5) each at ``times`` (N,) [s].

    The actuator efforts come from the closed-loop machine's inverse dynamics with the drives'
    reflected inertia (:func:`drive_plant_params`) and the joint friction of ``params``; the motor
    torque adds the drive's own friction and efficiency (:meth:`~hybrid5dof.drives.DriveMaths.motor_torque`).

    Args:
        loop: a closed-loop machine of ``drive_plant_params(params)`` (:func:`drive_loop` when ``None``).
    """
    drives: DriveBank = params.drives.bank()
    loop = drive_loop(params) if loop is None else loop
    q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
    effort = np.array([loop.inverse_dynamics(qk, vk, ak, check_limits=False) for qk, vk, ak in zip(q, qd, qdd,
                                                                                                    strict=True)])
    u, ud, udd = HybridActuators(params).actuator_reference(q, qd, qdd)
    speed = drives.ratio * ud
    torque = drives.motor_torque(effort, speed)
    current = drives.current(torque)
    voltage = drives.voltage(current, speed)
    return ActuatorLoads(np.asarray(times, dtype=float), drives.names, u, ud, udd, effort,
                         effort - drives.reflected_inertia * udd, speed, torque, current, voltage, voltage * current)


#: The ratios :func:`utilisation` reports per motor.
UTILISATION_KINDS = ("voltage", "current", "rms_torque", "speed", "screw_force")


def utilisation(loads: ActuatorLoads, drives: DriveBank) -> dict[str, Array]:
    """Ratio of each motor's need to its rating (5,) per kind of :data:`UTILISATION_KINDS`, and ``worst``.

    ``voltage``: peak |V| / V_max; ``current``: peak |i| / I_max; ``rms_torque``: RMS torque / continuous
    torque (thermal); ``speed``: peak |ω| / ω_max; ``screw_force``: peak |load| / effort limit.
    """
    ratios = {
        "voltage": np.max(np.abs(loads.voltage), axis=0) / drives.voltage_limit,
        "current": np.max(np.abs(loads.current), axis=0) / drives.current_limit,
        "rms_torque": np.sqrt(np.mean(loads.torque**2, axis=0)) / drives.continuous_torque,
        "speed": np.max(np.abs(loads.speed), axis=0) / drives.max_speed,
        "screw_force": np.max(np.abs(loads.screw_force), axis=0) / drives.effort_limit,
    }
    ratios["worst"] = np.max(np.stack(list(ratios.values())), axis=0)
    return ratios
