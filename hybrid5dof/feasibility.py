"""Feasibility of a trajectory for a robot: joint ranges, rates, efforts and screw strokes.

:func:`check` samples a trajectory, runs the inverse dynamics along it and compares
what it needs with the robot's limits. Position limits (``robot.q_lower/q_upper``,
±inf = unlimited) and, for the hybrid robot, the ball-screw strokes are hard limits.
Speed and effort ratings are hard limits only when passed; otherwise the nominal
ratings (``params.velocity_limits/effort_limits``, assumptions of SPEC §3, or the
model's limits for other robots) are reported as ratios.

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
from .machines.hybrid5dof import parallel
from .robot import Robot, prismatic_joints
from .trajectory import CartesianTrajectory, Trajectory

__all__ = ["VIOLATION_KINDS", "FeasibilityReport", "Violation", "check"]

Array = NDArray[np.float64]

#: Kinds of :class:`Violation`.
VIOLATION_KINDS = ("position", "velocity", "effort", "stroke", "singularity")

_G = 9.80665  # standard gravity [m/s²], only to state accelerations in g


@dataclass(frozen=True)
class Violation:
    """One limit exceeded along the trajectory.

    Attributes:
        joint: joint name (``"phi2"``) or screw name (``"X1"``).
        number: 1-based joint number (screws: 1 or 2).
        kind: one of :data:`VIOLATION_KINDS`.
        value: the worst value reached (signed; speeds and efforts as magnitudes).
        limit: the bound it passes (signed).
        first_time: first sample time at which the bound is passed [s].
        excess: ``|value − limit|`` (> 0), same unit as ``value``.
        revolute: angles are shown in degrees.
    """

    joint: str
    number: int
    kind: str
    value: float
    limit: float
    first_time: float
    excess: float
    revolute: bool = False

    def message(self) -> str:
        """One line: e.g. "joint 2 (phi2) reaches 62.7° > limit 53.0° first at t = 0.157 s"."""
        relation = ">" if self.value > self.limit else "<"
        show = _display(self.kind, self.revolute)
        subject = f"screw {self.joint}" if self.kind == "stroke" else f"joint {self.number} ({self.joint})"
        what = {"velocity": " speed", "effort": " effort", "singularity": " |angle|"}.get(self.kind, "")
        bound = {"stroke": "stroke end", "singularity": "singular at"}.get(self.kind, "limit")
        return (f"{subject}{what} reaches {show(self.value)} {relation} {bound} {show(self.limit)} "
                f"first at t = {self.first_time:.4g} s (excess {show(self.excess)})")

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dictionary (SI units: m, rad, s, N, N·m)."""
        return {"joint": self.joint, "number": self.number, "kind": self.kind, "value": self.value,
                "limit": self.limit, "first_time": self.first_time, "excess": self.excess,
                "message": self.message()}


def _display(kind: str, revolute: bool) -> Any:
    unit = {"position": ("m", "°"), "velocity": ("m/s", "°/s"), "effort": ("N", "N·m"),
            "stroke": ("m", "m"), "singularity": ("m", "°")}[kind][revolute]
    if not unit.startswith("°"):
        return lambda x: f"{x:.4g} {unit}"
    return lambda x: f"{math.degrees(x):.1f}{unit}" if abs(math.degrees(x)) >= 1.0 else f"{math.degrees(x):.3g}{unit}"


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

    Per-joint arrays have shape (nq,); screw arrays shape (2,) (``None`` for robots
    without the parallel pair). Units are SI (m, rad, s, N, N·m).

    Attributes:
        trajectory: trajectory name. duration: [s]. dt: sample step [s]. samples: count.
        joint_names, revolute: per joint.
        q_min, q_max: range used. q_lower, q_upper: limits (±inf = unlimited).
        peak_velocity, peak_acceleration, peak_effort: peak magnitudes along the path.
        velocity_limits, effort_limits: the ratings compared with (given or nominal; may be inf).
        limits_enforced: (velocity, effort) were given as hard limits.
        screw_min, screw_max, screw_stroke, peak_screw_speed, peak_screw_force: nut X1, X2.
        screw_force_source: ``"closed_loop"`` or ``"virtual_work"`` (None without screws).
        peak_tool_speed [m/s], peak_tool_acceleration [m/s²] and its time [s].
        violations: every hard limit exceeded, earliest first.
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
    screw_min: Array | None = None
    screw_max: Array | None = None
    screw_stroke: tuple[float, float] | None = None
    peak_screw_speed: Array | None = None
    peak_screw_force: Array | None = None
    screw_force_source: str | None = None
    violations: tuple[Violation, ...] = field(default_factory=tuple)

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
            value = getattr(self, name)
            out[name] = [v.to_dict() for v in value] if name == "violations" else _json(value)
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
        if self.screw_min is not None and self.screw_max is not None and self.screw_stroke is not None:
            assert self.peak_screw_speed is not None and self.peak_screw_force is not None
            lo, hi = self.screw_stroke
            lines.append(f"{'screw':<10}{'range used [m]':>22}{'stroke [m]':>22}{'|Xdot| m/s':>12}"
                         f"{'|F| [N] (' + str(self.screw_force_source) + ')':>30}")
            for j in range(2):
                lines.append(f"{'X' + str(j + 1):<10}{self.screw_min[j]:>11.4g} .. {self.screw_max[j]:<8.4g}"
                             f"{lo:>11.4g} .. {hi:<8.4g}{self.peak_screw_speed[j]:>12.4g}"
                             f"{self.peak_screw_force[j]:>30.4g}")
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
    if robot.params is not None:
        return np.array(robot.params.velocity_limits, dtype=float), np.array(robot.params.effort_limits, dtype=float)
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
        times = self.times if times is None else times
        for limit, outside, worst in ((upper, signal > upper, np.max), (lower, signal < lower, np.min)):
            if math.isfinite(limit) and np.any(outside):
                value = float(worst(signal))
                self.found.append(Violation(joint, number, kind, value, float(limit),
                                            float(times[np.argmax(outside)]), abs(value - limit), revolute))


def _tool_acceleration(robot: Robot, trajectory: Trajectory, times: Array, q: Array, v: Array,
                       a: Array) -> tuple[Array, Array]:
    """Tool-point speed and acceleration magnitudes (N,): analytic for Cartesian paths, else Pinocchio."""
    if isinstance(trajectory, CartesianTrajectory):
        task = trajectory.task(times)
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


def _screws(robot: Robot, q: Array, v: Array, a: Array, tau: Array, closed_loop: Any,
            found: _Collector) -> dict[str, Any]:
    """Nut positions, speeds and forces of the parallel pair over the non-singular samples."""
    p = robot.params
    assert p is not None
    singular = np.abs(q[:, 1]) >= parallel.SINGULAR_PHI2
    found.bounds(np.abs(q[:, 1]), -math.inf, parallel.SINGULAR_PHI2, robot.joint_names[1], 2, "singularity", True)
    ok = ~singular
    if not np.any(ok):
        return {}
    X1, X2 = parallel.to_actuators(q[ok, 0], q[ok, 1], p, check=False)
    X = np.column_stack([X1, X2])
    rates = parallel.actuator_velocities(q[ok, 1], v[ok, :2], p)
    if closed_loop is not None:
        forces = np.array([closed_loop.inverse_dynamics(qk, vk, ak, check_limits=False)[:2]
                           for qk, vk, ak in zip(q[ok], v[ok], a[ok], strict=True)])
    else:
        forces = parallel.actuator_forces(q[ok, 1], tau[ok, :2], p)
    stroke = (float(p.screw_stroke[0]), float(p.screw_stroke[1]))
    for j in range(2):
        found.bounds(X[:, j], stroke[0], stroke[1], f"X{j + 1}", j + 1, "stroke", False, found.times[ok])
    return {"screw_min": X.min(axis=0), "screw_max": X.max(axis=0), "screw_stroke": stroke,
            "peak_screw_speed": np.abs(rates).max(axis=0), "peak_screw_force": np.abs(forces).max(axis=0),
            "screw_force_source": "closed_loop" if closed_loop is not None else "virtual_work"}


def check(robot: Robot, trajectory: Trajectory, *, dt: float = 1e-3, closed_loop: Any = None,
          velocity_limits: Any = None, effort_limits: Any = None) -> FeasibilityReport:
    """Sample ``trajectory`` every ``dt`` and compare what it needs with ``robot``'s limits.

    Args:
        robot: the robot (any fixed-base :class:`~hybrid5dof.robot.Robot` with 1-DOF joints).
        trajectory: a trajectory with ``trajectory.nq == robot.nq``.
        dt: sample step [s] (> 0); the samples are ``trajectory.times(dt)``.
        closed_loop: a ``ClosedLoopRobot`` (``hybrid5dof.load_closed_loop()``): the nut forces
            come from its inverse dynamics (nut and block masses included); otherwise from
            the serial efforts by virtual work, F = (∂X/∂φ)^{-T} (τ1, τ2).
        velocity_limits: ``None`` (report ratios to the nominal ratings), ``"nominal"``
            (enforce them) or nq positive values [m/s, rad/s] to enforce (inf = unlimited).
        effort_limits: as ``velocity_limits``, joint efforts [N, N·m] of the serial model.

    Returns:
        A :class:`FeasibilityReport`; ``report.raise_if_infeasible()`` turns violations
        into :class:`InfeasibleTrajectory`.

    Raises:
        InvalidInput: mismatched sizes, bad limits or step, unsupported joints.
    """
    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be a hybrid5dof.Robot, got {type(robot).__name__}")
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
    screws = _screws(robot, q, v, a, tau, closed_loop, found) if robot.params is not None and robot.nq == 5 else {}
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
        violations=tuple(sorted(found.found, key=lambda x: (x.first_time, x.number))), **screws)
