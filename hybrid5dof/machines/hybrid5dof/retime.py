"""Time-optimal retiming of a path of the hybrid machine within its joint and drive limits.

:func:`retime_machine` keeps the path and finds the fastest rest-to-rest timing (TOPP-RA, via
:func:`hybrid5dof.retime.retime`) within

* the joint velocity ratings (``params.velocity_limits``) and acceleration ratings
  (``params.drives.acceleration_limits``);
* per motor: the amplifier current limit (or the continuous current with ``thermal=True``), the
  steady-state voltage limit ``|R i + Ke ω| ≤ V_max``, the maximum speed, and the screw force
  (or gearbox output torque) limit — through the drive model and the closed-loop machine's
  inverse dynamics with the drives' reflected inertia (:class:`DriveConstraint`).

The solver enforces the limits at its grid points; the result is then checked on a dense time grid
with the machine's own inverse dynamics (:func:`limit_utilisation`, independent of the solver's
coefficients) and slowed down uniformly until every ratio is ≤ 1.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import InfeasibleTrajectory
from ...retime import RetimedTrajectory, retime, uniformly_slowed
from ...trajectory.base import Trajectory
from .actuators import HybridActuators, actuator_loads, drive_loop, utilisation
from .params import Params

__all__ = ["INSTANT_KINDS", "DriveConstraint", "limit_profiles", "limit_utilisation", "retime_machine"]

Array = NDArray[np.float64]

#: The ratios a retimed motion keeps ≤ 1 (``rms_torque`` too with ``thermal=True``).
INSTANT_KINDS = ("voltage", "current", "speed", "screw_force", "joint_velocity", "joint_acceleration")


class DriveConstraint:
    """The five drives' current, voltage, speed and screw-force limits as a :class:`hybrid5dof.retime.PathConstraint`.

    Along the path, with ``w = A s̈ + B ṡ² + C`` the actuator efforts of the closed-loop machine
    (``A = E(q, 0, q') − g``, ``B = E(q, q', q'') − g``, ``C = g``, ``E`` its frictionless inverse
    dynamics in serial coordinates mapped by virtual work): current ``i = (w/(η G) + f(ω))/Kt``,
    voltage ``R i + Ke ω``, nut load ``w − J_r ü`` (``ü = u' s̈ + u'' ṡ²``). The friction ``f`` and
    back-EMF ``Ke ω`` (``ω = G u' ṡ``) are evaluated at the guess of ``ṡ``.

    Args:
        params: the machine with its drives. thermal: limit the current to the continuous rating.
    """

    def __init__(self, params: Params, *, thermal: bool = False) -> None:
        self.params = params
        self.drives = params.drives.bank()
        self.actuators = HybridActuators(params)
        self.view = drive_loop(params).serial_model()
        self.thermal = bool(thermal)

    def coefficients(self, s: Array, q: Array, qs: Array, qss: Array, sd_guess: Array) -> tuple[Array, ...]:
        """``(a, b, c, lower, upper, sd_max)``: rows [current (5), voltage (5), load (5)] per path point."""
        d, act, view = self.drives, self.actuators, self.view
        zero = np.zeros(5)
        n = s.size
        A, B, C = np.empty((n, 5)), np.empty((n, 5)), np.empty((n, 5))
        for k in range(n):
            g = view.equivalent_efforts(q[k], zero, zero)
            fr = view.friction.torque(qs[k] * sd_guess[k]) if not view.friction.is_zero else zero
            A[k] = act.actuator_efforts(q[k], view.equivalent_efforts(q[k], zero, qs[k]) - g)
            B[k] = act.actuator_efforts(q[k], view.equivalent_efforts(q[k], qs[k], qss[k]) - g)
            C[k] = act.actuator_efforts(q[k], g + fr)
        _, us, uss = act.actuator_reference(q, qs, qss)
        omega = d.ratio * us * sd_guess[:, None]
        scale = 1.0 / (d.efficiency * d.ratio * d.torque_constant)
        a_i, b_i = A * scale, B * scale
        c_i = C * scale + d.friction_torque(omega) / d.torque_constant
        current_limit = d.continuous_current if self.thermal else d.current_limit
        a = np.hstack([a_i, d.resistance * a_i, A - d.reflected_inertia * us])
        b = np.hstack([b_i, d.resistance * b_i, B - d.reflected_inertia * uss])
        c = np.hstack([c_i, d.resistance * c_i + d.emf_constant * omega, C])
        upper = np.concatenate([current_limit, d.voltage_limit, d.effort_limit])
        rate = np.abs(d.ratio * us)
        sd_max = np.min(np.where(rate > 0.0, d.max_speed / np.where(rate > 0.0, rate, 1.0), np.inf), axis=1)
        return a, b, c, -upper, upper, sd_max


def limit_profiles(trajectory: Trajectory, params: Params, *, samples: int = 2000,
                   loop: Any = None) -> tuple[Array, dict[str, Array], Any]:
    """Ratio of need to limit at ``samples + 1`` evenly spaced times, per kind of :data:`INSTANT_KINDS`.

    Computed from the trajectory's own ``q, q̇, q̈`` with the closed-loop machine's inverse dynamics
    (:func:`~.actuators.actuator_loads`): independent of how the timing was found.

    Returns:
        ``(times (N,), {kind: ratios (N, 5)}, loads)``: motors for the drive kinds, joints for
        ``joint_velocity`` / ``joint_acceleration``.
    """
    times = np.linspace(0.0, trajectory.duration, samples + 1)
    q, qd, qdd = (np.atleast_2d(x) for x in trajectory.joint(times))
    loads = actuator_loads(params, times, q, qd, qdd, loop=loop)
    d = params.drives.bank()
    profiles = {
        "voltage": np.abs(loads.voltage) / d.voltage_limit,
        "current": np.abs(loads.current) / d.current_limit,
        "speed": np.abs(loads.speed) / d.max_speed,
        "screw_force": np.abs(loads.screw_force) / d.effort_limit,
        "joint_velocity": np.abs(qd) / np.asarray(params.velocity_limits),
        "joint_acceleration": np.abs(qdd) / np.asarray(params.drives.acceleration_limits),
    }
    return times, profiles, loads


def limit_utilisation(trajectory: Trajectory, params: Params, *, samples: int = 2000, thermal: bool = False,
                      loop: Any = None) -> dict[str, Any]:
    """The largest ratio of need to limit along ``trajectory`` (:func:`limit_profiles`), per kind and overall.

    Returns:
        ``{"per_motor": {kind: [5 ratios]} (drive kinds and rms_torque), "joint_velocity": [5],
        "joint_acceleration": [5], "worst": float}``; ``worst`` is the largest of
        :data:`INSTANT_KINDS` (and ``rms_torque`` with ``thermal``).
    """
    _, profiles, loads = limit_profiles(trajectory, params, samples=samples, loop=loop)
    peaks = {kind: np.max(values, axis=0) for kind, values in profiles.items()}
    motors = utilisation(loads, params.drives.bank())
    kinds = [peaks[k] for k in INSTANT_KINDS] + ([motors["rms_torque"]] if thermal else [])
    return {"per_motor": {k: v.tolist() for k, v in motors.items()},
            "joint_velocity": peaks["joint_velocity"].tolist(),
            "joint_acceleration": peaks["joint_acceleration"].tolist(),
            "worst": float(max(np.max(x) for x in kinds))}


def _check_positions(trajectory: Trajectory, params: Params, samples: int) -> None:
    """Raise :class:`InfeasibleTrajectory` if the path itself leaves a joint range: no timing can fix that."""
    times = np.linspace(0.0, trajectory.duration, samples + 1)
    q = np.atleast_2d(trajectory.joint(times).q)
    lower, upper = params.lower, params.upper
    over = np.maximum(q - upper, lower - q)
    worst = np.unravel_index(int(np.argmax(over)), over.shape)
    if over[worst] > 1e-9:
        k, j = int(worst[0]), int(worst[1])
        raise InfeasibleTrajectory(
            f"the path of {trajectory.name!r} leaves the range of joint {j + 1} (q = {q[k, j]:.6g} at t = "
            f"{times[k]:.4g} s, limits [{lower[j]:.6g}, {upper[j]:.6g}]): retiming keeps the path, it cannot fix that"
        )


def retime_machine(trajectory: Trajectory, params: Params, *, grid_points: int = 1000, iterations: int = 4,
                   thermal: bool = False, samples: int = 2000,
                   quantum: float | None = 1e-3) -> tuple[RetimedTrajectory, dict[str, Any]]:
    """The fastest timing of ``trajectory``'s path within every joint and drive limit, and its utilisation.

    ``quantum`` [s]: the duration is rounded up to a multiple of it (a slow-down by < quantum/duration),
    so that the simulator's default steps divide it; ``None`` keeps the exact optimum.

    Returns:
        ``(retimed, utilisation)``: the retimed trajectory (after the uniform slow-down that makes
        the dense check pass) and :func:`limit_utilisation` of it plus ``"slowdown"`` (≥ 1).

    Raises:
        InfeasibleTrajectory: the path leaves a joint range, or no timing meets the limits.
    """
    _check_positions(trajectory, params, samples)
    constraint = DriveConstraint(params, thermal=thermal)
    retimed = retime(trajectory, velocity_limits=params.velocity_limits,
                     acceleration_limits=params.drives.acceleration_limits, constraints=[constraint],
                     grid_points=grid_points, iterations=iterations)
    loop = drive_loop(params)
    report = limit_utilisation(retimed, params, samples=samples, thermal=thermal, loop=loop)
    factor = 1.0
    for _ in range(12):  # each pass: speed terms scale 1/k, inertial ones 1/k²; a few passes settle it
        if report["worst"] <= 1.0:
            break
        factor *= float(report["worst"]) ** 0.5 * 1.002
        candidate = uniformly_slowed(retimed, factor)
        assert isinstance(candidate, RetimedTrajectory)
        report = limit_utilisation(candidate, params, samples=samples, thermal=thermal, loop=loop)
    if quantum is not None and quantum > 0.0:
        exact = retimed.duration * factor
        factor *= math.ceil(exact / quantum - 1e-9) * quantum / exact
    final = uniformly_slowed(retimed, factor) if factor > 1.0 else retimed
    assert isinstance(final, RetimedTrajectory)
    report["slowdown"] = factor
    return final, report
