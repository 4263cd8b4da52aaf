"""Feasibility of a trajectory for a robot: joint ranges, rates, efforts and the machine's own limits.

:func:`check` samples a trajectory, runs the inverse dynamics along it and compares
what it needs with the robot's limits. Position limits (``robot.q_lower/q_upper``,
±inf = unlimited) and the machine's own limits (its hooks' ``feasibility_extras``: for the
hybrid robot the ball-screw strokes and the φ2 singularity) are hard limits.
Speed and effort ratings are hard limits only when passed; otherwise the nominal
ratings (the machine's ``nominal_ratings``, for the hybrid robot the assumptions of SPEC §3,
or the model's limits for other robots) are reported as ratios.

>>> from hybrid5dof import load, trajectory, feasibility
>>> report = feasibility.check(load(), trajectory.lissajous())  # doctest: +SKIP
>>> report.feasible  # doctest: +SKIP
False
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .dynamics import inverse_dynamics_batch
from .errors import InfeasibleTrajectory, InvalidInput
from .machine import hooks_of
from .robot import Robot, prismatic_joints, require_robot
from .trajectory.base import Trajectory
from .violations import VIOLATION_KINDS, Violation, bound_violations

__all__ = ["VIOLATION_KINDS", "FeasibilityReport", "Violation", "check"]

Array = NDArray[np.float64]

_G = 9.80665  # standard gravity [m/s²], only to state accelerations in g


def _json(value: Any) -> Any:
    """Arrays and floats to lists with ``None`` for ±inf (JSON has no infinity)."""
    if isinstance(value, np.ndarray):
        return [_json(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [_json(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@dataclass(frozen=True)
class FeasibilityReport:
    """What a trajectory needs from a robot, and which limits it breaks.

    Per-joint arrays have shape (nq,). Units are SI (m, rad, s, N, N·m). What the robot's machine
    adds is in ``extras`` and readable as attributes: for the hybrid robot ``screw_min``,
    ``screw_max``, ``peak_screw_speed``, ``peak_screw_force`` (2,), ``screw_stroke`` (lo, hi) and
    ``screw_force_source`` (``"closed_loop"`` or ``"virtual_work"``).

    Attributes:
        trajectory: trajectory name. duration: [s]. dt: sample step [s]. samples: count.
        joint_names, revolute: per joint.
        q_min, q_max: range used. q_lower, q_upper: limits (±inf = unlimited).
        peak_velocity, peak_acceleration, peak_effort: peak magnitudes along the path.
        velocity_limits, effort_limits: the ratings compared with (given or nominal; may be inf).
        limits_enforced: (velocity, effort) were given as hard limits.
        peak_tool_speed [m/s], peak_tool_acceleration [m/s²] and its time [s].
        violations: every hard limit exceeded, earliest first.
        extras: the machine's named results (:class:`hybrid5dof.machine.FeasibilityExtras`).
        extra_lines: the machine's lines of :meth:`summary`.
    """

    trajectory: str
    duration: float
    dt: float
    samples: int
    joint_names: tuple[str, ...]
    revolute: tuple[bool, ...]
    q_min: Array
    q_max: Array
    q_lower: Array
    q_upper: Array
    peak_velocity: Array
    peak_acceleration: Array
    peak_effort: Array
    velocity_limits: Array
    effort_limits: Array
    limits_enforced: tuple[bool, bool]
    peak_tool_speed: float
    peak_tool_acceleration: float
    peak_tool_acceleration_time: float
    violations: tuple[Violation, ...] = field(default_factory=tuple)
    extras: dict[str, Any] = field(default_factory=dict)
    extra_lines: tuple[str, ...] = ()

    def __getattr__(self, name: str) -> Any:
        # the machine's extras read as attributes (report.screw_min); only reached for unknown names
        extras = self.__dict__.get("extras", {})
        if name in extras:
            return extras[name]
        raise AttributeError(f"FeasibilityReport has no attribute {name!r} (extras: {sorted(extras)})")

    @property
    def feasible(self) -> bool:
        """True when no hard limit is exceeded."""
        return not self.violations

    @property
    def velocity_ratio(self) -> Array:
        """peak |q̇| / rating per joint (0 where the rating is infinite)."""
        return self.peak_velocity / self.velocity_limits

    @property
    def effort_ratio(self) -> Array:
        """peak |τ| / rating per joint (0 where the rating is infinite)."""
        return self.peak_effort / self.effort_limits

    @property
    def peak_tool_acceleration_g(self) -> float:
        """Peak tool-point acceleration in units of standard gravity (9.80665 m/s²)."""
        return self.peak_tool_acceleration / _G

    def raise_if_infeasible(self) -> None:
        """Raise :class:`InfeasibleTrajectory` listing every violation, earliest first."""
        if self.violations:
            lines = "\n  ".join(v.message() for v in self.violations)
            raise InfeasibleTrajectory(f"trajectory {self.trajectory!r} is infeasible:\n  {lines}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dictionary (SI units; ±inf limits become ``None``)."""
        out: dict[str, Any] = {"feasible": self.feasible}
        for name in self.__dataclass_fields__:
            if name in ("extras", "extra_lines"):
                continue
            value = getattr(self, name)
            out[name] = [v.to_dict() for v in value] if name == "violations" else _json(value)
        out.update({name: _json(value) for name, value in self.extras.items()})
        out["velocity_ratio"] = _json(self.velocity_ratio)
        out["effort_ratio"] = _json(self.effort_ratio)
        out["peak_tool_acceleration_g"] = self.peak_tool_acceleration_g
        return out

    def summary(self) -> str:
        """Human-readable table (lengths in m, angles in degrees)."""
        verdict = "feasible" if self.feasible else f"INFEASIBLE ({len(self.violations)} violations)"
        hard = ["hard" if e else "nominal" for e in self.limits_enforced]
        lines = [f"Feasibility of {self.trajectory!r}: {self.duration:g} s, {self.samples} samples at "
                 f"dt = {self.dt:g} s: {verdict}",
                 f"{'joint':<10}{'range used':>22}{'limits':>22}{'peak |v|':>12}{'peak |a|':>12}"
                 f"{'peak |tau|':>12}{'v/' + hard[0]:>11}{'tau/' + hard[1]:>13}"]
        for i, name in enumerate(self.joint_names):
            k = math.degrees(1.0) if self.revolute[i] else 1.0
            unit = "deg" if self.revolute[i] else "m"
            lines.append(
                f"{name + ' [' + unit + ']':<10}{self.q_min[i] * k:>11.4g} .. {self.q_max[i] * k:<8.4g}"
                f"{self.q_lower[i] * k:>11.4g} .. {self.q_upper[i] * k:<8.4g}{self.peak_velocity[i] * k:>12.4g}"
                f"{self.peak_acceleration[i] * k:>12.4g}{self.peak_effort[i]:>12.4g}"
                f"{self.velocity_ratio[i]:>11.3f}{self.effort_ratio[i]:>13.3f}")
        lines += list(self.extra_lines)
        lines.append(f"tool point: peak speed {self.peak_tool_speed:.4g} m/s, peak acceleration "
                     f"{self.peak_tool_acceleration:.4g} m/s² ({self.peak_tool_acceleration_g:.3g} g) "
                     f"at t = {self.peak_tool_acceleration_time:.4g} s")
        lines += [f"  violation: {v.message()}" for v in self.violations]
        return "\n".join(lines)


# -- checking --------------------------------------------------------------------------------
def _joint_kinds(robot: Robot) -> tuple[bool, ...]:
    """Revolute flag per joint; only 1-DOF joints with nq = nv are supported."""
    for joint in list(robot.model.joints)[1:]:
        if joint.nq != 1 or joint.nv != 1:
            raise InvalidInput(
                f"feasibility needs 1-DOF joints with nq = nv = 1; {joint.shortname()} has nq={joint.nq}, nv={joint.nv}"
            )
    return tuple(not prismatic for prismatic in prismatic_joints(robot.model))


def _ratings(value: Any, nominal: Array, name: str, nq: int) -> tuple[Array, bool]:
    """(ratings, enforced): the given hard limits, or the nominal ones to report as ratios."""
    if value is None:
        return nominal, False
    if isinstance(value, str):
        if value != "nominal":
            raise InvalidInput(f"{name} must be None, 'nominal' or {nq} positive values, got {value!r}")
        return nominal, True
    try:
        limits = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInput(f"{name} must be None, 'nominal' or {nq} positive values, got {value!r}") from exc
    if limits.shape != (nq,) or np.any(np.isnan(limits)) or np.any(limits <= 0.0):
        raise InvalidInput(f"{name} must hold {nq} positive values (inf = unlimited), got {value!r}")
    return limits, True


def _nominal(robot: Robot) -> tuple[Array, Array]:
    ratings = hooks_of(robot).nominal_ratings()
    if ratings is not None:
        return ratings
    speeds, efforts = (np.array(x, dtype=float) for x in (robot.model.velocityLimit, robot.model.effortLimit))
    # URDF joints without a rating come in as 0 or huge numbers: treat as unlimited.
    return (np.where((speeds > 0.0) & (speeds < 1e10), speeds, np.inf),
            np.where((efforts > 0.0) & (efforts < 1e10), efforts, np.inf))


class _Collector:
    """Gathers violations of bounds on sampled signals."""

    def __init__(self, times: Array) -> None:
        self.times = times
        self.found: list[Violation] = []

    def bounds(self, signal: Array, lower: float, upper: float, joint: str, number: int, kind: str,
               revolute: bool, times: Array | None = None) -> None:
        """Record ``signal`` passing ``lower``/``upper``; ``times`` (default all samples) are its sample times."""
        self.found += bound_violations(signal, self.times if times is None else times, lower, upper, joint, number,
                                       kind, revolute)


def _tool_acceleration(robot: Robot, trajectory: Trajectory, times: Array, q: Array, v: Array,
                       a: Array) -> tuple[Array, Array]:
    """Tool-point speed and acceleration magnitudes (N,): analytic for Cartesian paths, else Pinocchio."""
    task_of = getattr(trajectory, "task", None)
    if callable(task_of):  # a task-space path: its own analytic tool motion
        task = task_of(times)
        return np.linalg.norm(task.v, axis=1), np.linalg.norm(task.a, axis=1)
    model, data, frame = robot.model, robot.model.createData(), robot.tool_frame_id
    speed, accel = np.empty(times.size), np.empty(times.size)
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for k in range(times.size):
        pin.forwardKinematics(model, data, q[k], v[k], a[k])
        pin.updateFramePlacement(model, data, frame)
        speed[k] = np.linalg.norm(pin.getFrameVelocity(model, data, frame, world).linear)
        accel[k] = np.linalg.norm(pin.getFrameClassicalAcceleration(model, data, frame, world).linear)
    return speed, accel


def check(robot: Robot, trajectory: Trajectory, *, dt: float = 1e-3, closed_loop: Any = None,
          velocity_limits: Any = None, effort_limits: Any = None) -> FeasibilityReport:
    """Sample ``trajectory`` every ``dt`` and compare what it needs with ``robot``'s limits.

    Args:
        robot: the robot (any fixed-base :class:`~hybrid5dof.robot.Robot` with 1-DOF joints).
        trajectory: a trajectory with ``trajectory.nq == robot.nq``.
        dt: sample step [s] (> 0); the samples are ``trajectory.times(dt)``.
        closed_loop: the machine's closed-loop model, handed to its hooks' ``feasibility_extras``
            (for the hybrid robot a ``ClosedLoopRobot``, ``hybrid5dof.load_closed_loop()``: the nut
            forces come from its inverse dynamics, nut and block masses included; otherwise from
            the serial efforts by virtual work, F = (∂X/∂φ)^{-T} (τ1, τ2)).
        velocity_limits: ``None`` (report ratios to the nominal ratings), ``"nominal"``
            (enforce them) or nq positive values [m/s, rad/s] to enforce (inf = unlimited).
        effort_limits: as ``velocity_limits``, joint efforts [N, N·m] of the serial model.

    Returns:
        A :class:`FeasibilityReport`; ``report.raise_if_infeasible()`` turns violations
        into :class:`InfeasibleTrajectory`.

    Raises:
        InvalidInput: mismatched sizes, bad limits or step, unsupported joints.
    """
    require_robot(robot, "feasibility.check")
    if not isinstance(trajectory, Trajectory):
        raise InvalidInput(f"trajectory must be a hybrid5dof.trajectory.Trajectory, got {type(trajectory).__name__}")
    if trajectory.nq != robot.nq:
        raise InvalidInput(f"trajectory has nq = {trajectory.nq} but the robot has nq = {robot.nq}")
    revolute = _joint_kinds(robot)
    nominal_v, nominal_tau = _nominal(robot)
    v_limits, v_enforced = _ratings(velocity_limits, nominal_v, "velocity_limits", robot.nq)
    tau_limits, tau_enforced = _ratings(effort_limits, nominal_tau, "effort_limits", robot.nq)
    times = trajectory.times(dt)
    q, v, a = trajectory.joint(times)
    tau = inverse_dynamics_batch(robot, q, v, a)
    lower, upper = np.array(robot.q_lower, dtype=float), np.array(robot.q_upper, dtype=float)
    found = _Collector(times)
    names = tuple(robot.joint_names)
    for i, name in enumerate(names):
        found.bounds(q[:, i], float(lower[i]), float(upper[i]), name, i + 1, "position", revolute[i])
        if v_enforced:
            found.bounds(np.abs(v[:, i]), -math.inf, float(v_limits[i]), name, i + 1, "velocity", revolute[i])
        if tau_enforced:
            found.bounds(np.abs(tau[:, i]), -math.inf, float(tau_limits[i]), name, i + 1, "effort", revolute[i])
    extras = hooks_of(robot).feasibility_extras(q, v, a, tau, times, list(names), closed_loop=closed_loop)
    found.found += extras.violations
    speed, accel = _tool_acceleration(robot, trajectory, times, q, v, a)
    peak = int(np.argmax(accel))
    return FeasibilityReport(
        trajectory=trajectory.name, duration=trajectory.duration, dt=float(dt), samples=int(times.size),
        joint_names=names, revolute=revolute, q_min=q.min(axis=0), q_max=q.max(axis=0),
        q_lower=np.array(lower, dtype=float), q_upper=np.array(upper, dtype=float),
        peak_velocity=np.abs(v).max(axis=0), peak_acceleration=np.abs(a).max(axis=0),
        peak_effort=np.abs(tau).max(axis=0), velocity_limits=v_limits, effort_limits=tau_limits,
        limits_enforced=(v_enforced, tau_enforced), peak_tool_speed=float(speed.max()),
        peak_tool_acceleration=float(accel[peak]), peak_tool_acceleration_time=float(times[peak]),
        violations=tuple(sorted(found.found, key=lambda x: (x.first_time, x.number))), extras=dict(extras.fields),
        extra_lines=tuple(extras.lines))
