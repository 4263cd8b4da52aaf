"""Closed-loop simulation of a robot tracking a trajectory: :func:`simulate` → :class:`History`.

Fixed-step integration (RK4 or semi-implicit Euler) of the plant's Pinocchio forward dynamics —
or of the whole machine's constrained dynamics (``closed_loop=True``) — under a joint-space
controller. By default the control law is evaluated at every integrator stage (continuous
time, like the report's Simulink model); ``control_period=Ts`` instead samples it every ``Ts``
and holds the command (a digital controller with zero-order hold).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_finite_float
from .control.base import controller_law
from .errors import InfeasibleTrajectory, InvalidInput
from .history import History, joint_units
from .integrators import INTEGRATORS, ClosedLoopPlant, Recorder, SerialPlant, integrate
from .machines.hybrid5dof.params import Params

__all__ = ["INTEGRATORS", "STABILITY_BOUNDS", "mass_perturbed", "max_stable_step", "simulate"]

Array = NDArray[np.float64]

#: Stability interval ``[-bound, 0]`` of each method on ``ẏ = λ y``, real ``λ < 0``: a mode at
#: ``λ`` stays bounded only if ``dt·|λ| ≤ bound``. RK4: the real root of ``z³ + 4z² + 12z + 24``
#: (where |1 + z + z²/2 + z³/6 + z⁴/24| = 1); semi-implicit Euler advances the controller states
#: by forward Euler (|1 + z| ≤ 1), and so does a sampled controller once per control period.
STABILITY_BOUNDS = {"rk4": 2.785293563405282, "semi-implicit-euler": 2.0}
_FORWARD_EULER_BOUND = 2.0


def max_stable_step(controller: Any, integrator: str = "rk4", control_period: float | None = None) -> float:
    """Largest step [s] that keeps the controller's fastest mode stable (``inf`` if it is not stiff).

    ``bound / controller.fastest_rate`` with the integrator's :data:`STABILITY_BOUNDS` entry; for a
    sampled controller (``control_period`` given) the limit applies to the control period, the
    controller state advancing by forward Euler once per period. :func:`simulate` refuses a larger
    ``dt`` (or period). E.g. the independent-joint PID (pole −11197 rad/s): 2.487e-4 s (RK4),
    1.786e-4 s (semi-implicit Euler, or sampled).

    Args:
        controller: any controller; only ``fastest_rate`` [rad/s] (``None``/absent = not stiff) is read.
        integrator: one of :data:`INTEGRATORS`.
        control_period: ``None`` for continuous control, else the sampling period [s], > 0.

    Raises:
        InvalidInput: an unknown integrator, a non-positive period or ``fastest_rate``.
    """
    if integrator not in STABILITY_BOUNDS:
        raise InvalidInput(f"integrator must be one of {list(INTEGRATORS)}, got {integrator!r}")
    if control_period is not None and not as_finite_float(control_period, "control_period") > 0.0:
        raise InvalidInput(f"control_period must be > 0 s (or None for continuous control), got {control_period!r}")
    rate = getattr(controller, "fastest_rate", None)
    if rate is None:
        return math.inf
    rate = as_finite_float(rate, "controller.fastest_rate")
    if rate <= 0.0:
        raise InvalidInput(f"controller.fastest_rate must be > 0 rad/s (or None), got {rate!r}")
    bound = _FORWARD_EULER_BOUND if control_period is not None else STABILITY_BOUNDS[integrator]
    return bound / rate


def _round_down(value: float, digits: int = 3) -> float:
    """``value`` > 0 rounded down to ``digits`` significant digits (a printed limit that still holds)."""
    scale = 10.0 ** (math.floor(math.log10(value)) - digits + 1)
    return math.floor(value / scale) * scale


def _check_step(controller: Any, integrator: str, dt: float, period: float | None) -> None:
    """Raise :class:`InvalidInput` when ``dt`` (or the control period) exceeds :func:`max_stable_step`."""
    limit = max_stable_step(controller, integrator, period)
    step, what = (dt, "dt") if period is None else (period, "control_period")
    if step <= limit:
        return
    name = getattr(controller, "name", type(controller).__name__)
    scheme = f"integrator={integrator!r}" if period is None else "a sampled controller (forward Euler per period)"
    raise InvalidInput(
        f"{what} = {step:g} s is too large for the {name}: its fastest pole ≈ −{controller.fastest_rate:.0f} rad/s "
        f"diverges with {scheme} beyond {what} = {limit:.4g} s; use {what} ≤ {_round_down(limit):.3g} s"
    )


def mass_perturbed(params: Params, error: float) -> Params:
    """Parameters with every link mass and inertia (and the nut blocks) scaled by ``1 + error``.

    The bodies become uniformly denser, so each stays physically consistent. Used to build a
    wrong *plant* for robustness studies (the controller keeps the nominal model).

    Args:
        params: nominal parameter set.
        error: relative mass error, > −1 (0.2 = 20 % heavier).

    Raises:
        InvalidInput: ``params`` is not a :class:`Params`; ``error`` is not finite or ≤ −1.
    """
    if not isinstance(params, Params):
        raise InvalidInput(f"params must be a hybrid5dof.Params (e.g. robot.params), got {type(params).__name__} "
                           f"{params!r:.60}")
    error = as_finite_float(error, "mass error")
    if error <= -1.0:
        raise InvalidInput(f"mass error must be > -1 (a relative change), got {error!r}")
    factor = 1.0 + error
    inertias = tuple(tuple(tuple(factor * x for x in row) for row in inertia) for inertia in params.link_inertias)
    return params.replace(
        link_masses=tuple(factor * m for m in params.link_masses),
        link_inertias=inertias,
        nut_block_mass=factor * params.nut_block_mass,
    )


def _check_feasible(robot: Any, trajectory: Any, dt: float, q_ref: Array, t: Array) -> None:
    """Raise :class:`InfeasibleTrajectory` if the reference leaves the robot's joint limits.

    The hybrid robot goes through :func:`hybrid5dof.feasibility.check`, which already holds the
    whole trajectory (every ``dt`` over ``[0, duration]``) against the joint limits; for any other
    robot that sampling is done here. Then the simulated window is held against
    ``robot.q_lower`` / ``q_upper``.
    """
    if getattr(robot, "params", None) is not None:
        from .feasibility import check

        check(robot, trajectory, dt=dt).raise_if_infeasible()
    elif hasattr(trajectory, "times"):
        whole = np.asarray(trajectory.times(dt), dtype=float)
        t = np.concatenate([whole, t])
        q_ref = np.vstack([np.asarray(trajectory.joint(whole).q, dtype=float), q_ref])
    lower, upper = robot.q_lower, robot.q_upper
    for j, name in enumerate(robot.joint_names):
        over = np.maximum(q_ref[:, j] - upper[j], lower[j] - q_ref[:, j])
        worst = int(np.argmax(over))
        if over[worst] > 1e-12:
            raise InfeasibleTrajectory(
                f"trajectory {trajectory.name!r} leaves the range of joint {j + 1} ({name}): "
                f"q = {q_ref[worst, j]:.6g} at t = {t[worst]:.4g} s, limit [{lower[j]:.6g}, {upper[j]:.6g}]; "
                "pass allow_limit_violations=True (CLI: --allow-limit-violations) to run it anyway"
            )


def _reference_arrays(trajectory: Any, times: Array, nv: int) -> tuple[type, Array, Array, Array]:
    """The reference at ``times``: its sample type and contiguous float64 q, qd, qdd (N, nv), all checked."""
    batch = trajectory.joint(times)
    fields = []
    for field in ("q", "qd", "qdd"):
        value = np.ascontiguousarray(getattr(batch, field), dtype=float)
        if value.shape != (times.size, nv) or not np.all(np.isfinite(value)):
            raise InvalidInput(f"trajectory.joint(t).{field} must be finite with shape ({times.size}, {nv}), "
                               f"got shape {value.shape}")
        fields.append(value)
    return type(batch), fields[0], fields[1], fields[2]


def _tool_poses(robot: Any, q: Array) -> Array:
    """Tool poses (N, 4, 4): the closed form for the hybrid robot, Pinocchio otherwise."""
    if robot.params is not None and robot.nq == 5:
        from .machines.hybrid5dof.kinematics import forward

        return np.asarray(forward(q, robot.params))
    import pinocchio as pin

    data = robot.model.createData()
    poses = np.empty((q.shape[0], 4, 4))
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(robot.model, data, qi)
        poses[i] = data.oMf[robot.tool_frame_id].homogeneous
    return poses


def _screw_records(robot: Any, q: Array, tau: Array) -> tuple[Array | None, Array | None]:
    """Nut positions X1, X2 [m] and the screw forces F1, F2 [N] of τ1, τ2 (virtual work)."""
    if robot.params is None:
        return None, None
    from .machines.hybrid5dof.parallel import actuator_forces, to_actuators

    x1, x2 = to_actuators(q[:, 0], q[:, 1], robot.params, check=False)
    forces = actuator_forces(q[:, 1], tau[:, :2], robot.params)
    return np.column_stack([x1, x2]), np.asarray(forces)


def _require(value: Any, what: str, attributes: tuple[str, ...]) -> None:
    """Raise :class:`InvalidInput` naming ``what`` if ``value`` lacks one of ``attributes``."""
    missing = [name for name in attributes if not hasattr(value, name)]
    if missing:
        raise InvalidInput(f"{what} must have {', '.join(attributes)}; {type(value).__name__} {value!r:.60} "
                           f"has no {', '.join(missing)}")


def _steps(duration: float, dt: float, control_period: float | None, *, default: bool = False) -> tuple[int, int]:
    """Steps of ``dt`` in ``duration`` and steps per control period (0: continuous), checked."""
    n_steps = round(duration / dt)
    if n_steps < 1 or abs(n_steps * dt - duration) > 1e-6 * dt + 1e-12 * duration:
        multiples = sorted({max(1, math.floor(duration / dt)), max(1, math.ceil(duration / dt))})
        choices = " or ".join(f"{m * dt:.6g}" for m in multiples)
        hint = f"pass duration = {choices} s (or a dt dividing it)" if duration > 0 else "pass a duration > 0"
        source = " (the trajectory's duration)" if default else ""
        raise InvalidInput(f"duration = {duration!r} s{source} must be a positive multiple of dt = {dt!r} s: {hint}")
    if control_period is None:
        return n_steps, 0
    ratio = control_period / dt
    hold = round(ratio)
    if hold < 1 or abs(ratio - hold) > 1e-6:
        raise InvalidInput(f"control_period = {control_period!r} s must be a positive multiple of dt = {dt!r} s")
    return n_steps, hold


def simulate(
    robot: Any,
    trajectory: Any,
    controller: Any,
    dt: float = 1e-3,
    *,
    duration: float | None = None,
    integrator: str = "rk4",
    plant: Any = None,
    closed_loop: bool = False,
    control_period: float | None = None,
    q0: Any = None,
    v0: Any = None,
    disturbance: Callable[[float, Array, Array], Any] | None = None,
    allow_limit_violations: bool = False,
    progress: bool = False,
    divergence_threshold: float = 1e4,
) -> History:
    """Simulate ``controller`` driving ``plant`` (default ``robot``) along ``trajectory``.

    Args:
        robot: the nominal :class:`hybrid5dof.Robot` (joint names, limits, tool frame).
        trajectory: ``joint(t) -> JointSample`` (batched), with ``name``, ``duration``; Cartesian
            ones also ``task(t)`` for the tool reference.
        controller: ``output(t, q, v, reference, x) -> (tau, x_dot)``, ``n_states``,
            ``initial_state``, ``reset``, ``describe``.
        dt: integration step [s], > 0, at most :func:`max_stable_step` for a stiff controller
            (e.g. 2.48e-4 s with RK4 for the joint PID; 1e-4 s is a good choice there).
        duration: simulated time [s], a multiple of ``dt``; the trajectory's duration by default.
        integrator: ``"rk4"`` (4th order) or ``"semi-implicit-euler"`` (1st order, symplectic).
        plant: the simulated robot (e.g. with perturbed parameters, see :func:`mass_perturbed`);
            when ``None``, ``controller.plant_for(robot)``: ``robot`` itself, or with the
            actuator dynamics the controller models (the joint PID's motor rotors, reflected
            inertia ``G²J`` and damping ``G²b``). It must have the same joints and pass
            ``controller.check_plant`` (the joint PID refuses a plant without its rotors).
        closed_loop: integrate the whole machine with both parallel loops closed; τ1, τ2 are
            sent to the screws as F1, F2 by virtual work.
        control_period: ``None`` for continuous control; ``Ts`` (a multiple of dt) [s] for a
            sampled controller with zero-order hold.
        q0, v0: initial state (nv,); the reference's ``q(0)``, ``q̇(0)`` by default.
        disturbance: ``disturbance(t, q, v) -> tau_ext`` (nv,) [N or N·m] added to the plant.
        allow_limit_violations: run a trajectory that leaves the joint limits.
        progress: show a tqdm progress bar.
        divergence_threshold: bound on every |q|, |v| component (SI) beyond which the run stops.

    Returns:
        The :class:`History` of the run, sampled every ``dt``.

    Raises:
        InvalidInput: a bad argument (the message names it and the valid choices), a step beyond
            the controller's stability bound, or a plant the controller refuses.
        InfeasibleTrajectory: the reference leaves the joint limits (unless allowed).
        SimulationDiverged: the state became non-finite or exceeded ``divergence_threshold``.
    """
    _require(robot, "robot (a hybrid5dof.Robot)", ("model", "nq", "nv", "joint_names", "q_lower", "q_upper"))
    _require(trajectory, "trajectory", ("joint", "duration", "name"))
    _require(controller, "controller", ("output", "initial_state", "reset"))
    dt = as_finite_float(dt, "dt")
    if dt <= 0.0:
        raise InvalidInput(f"dt must be > 0 s, got {dt!r}")
    if integrator not in INTEGRATORS:
        raise InvalidInput(f"integrator must be one of {list(INTEGRATORS)}, got {integrator!r}")
    if robot.nq != robot.nv:
        raise InvalidInput(f"simulate needs nq == nv (no quaternion or continuous joints), got nq={robot.nq}, "
                           f"nv={robot.nv}")
    if getattr(trajectory, "nq", robot.nq) != robot.nq:
        raise InvalidInput(f"trajectory has nq = {trajectory.nq}, the robot {robot.nq}")
    plant_for, check_plant = getattr(controller, "plant_for", None), getattr(controller, "check_plant", None)
    built = plant is None and plant_for is not None
    if plant is None:
        plant = robot if plant_for is None else plant_for(robot)
    _require(plant, "plant (a hybrid5dof.Robot)", ("model", "nv", "joint_names"))
    if plant.nv != robot.nv or plant.joint_names != robot.joint_names:
        raise InvalidInput(f"plant joints {plant.joint_names} differ from the robot's {robot.joint_names}")
    if check_plant is not None:
        check_plant(plant)
    if closed_loop and plant_for is not None and plant_for(robot) is not robot:
        # the whole machine has screw nuts where the serial chain has φ1/φ2 motors: rotors
        # reflected to φ1, φ2 have no counterpart there, so the plant would be another machine
        raise InvalidInput(
            f"the {getattr(controller, 'name', type(controller).__name__)} adds motor rotors to the joints of the "
            "serial chain; closed_loop=True drives the screws instead, where those rotors have no place. "
            "Run it with closed_loop=False"
        )
    threshold = as_finite_float(divergence_threshold, "divergence_threshold")
    if threshold <= 0.0:
        raise InvalidInput(f"divergence_threshold must be > 0, got {threshold!r}")
    default_duration = duration is None
    duration = as_finite_float(trajectory.duration if default_duration else duration, "duration")
    period = None if control_period is None else as_finite_float(control_period, "control_period")
    n_steps, hold = _steps(duration, dt, period, default=default_duration)
    _check_step(controller, integrator, dt, period)
    if disturbance is not None and not callable(disturbance):
        raise InvalidInput(f"disturbance must be callable(t, q, v) -> tau_ext, got {disturbance!r}")

    rk4 = integrator == "rk4"
    stride = 2 if rk4 else 1
    ref_times: Array = np.arange(stride * n_steps + 1, dtype=float) * (dt / stride)
    sample_type, q_rows, qd_rows, qdd_rows = _reference_arrays(trajectory, ref_times, robot.nv)
    t = ref_times[::stride].copy()
    q_ref, qd_ref, qdd_ref = (rows[::stride].copy() for rows in (q_rows, qd_rows, qdd_rows))
    ignored: list[str] = []
    if not allow_limit_violations:
        _check_feasible(robot, trajectory, dt, q_ref, t)
    elif getattr(robot, "params", None) is not None:
        from .feasibility import check

        # knowingly ignored: keep which limits the run breaks, and when, in the History
        ignored = [violation.message() for violation in check(robot, trajectory, dt=dt).violations]

    q_start = q_ref[0].copy() if q0 is None else robot.check_q(q0, "q0")
    v_start = qd_ref[0].copy() if v0 is None else robot.check_v(v0, "v0")
    model = ClosedLoopPlant(plant, disturbance) if closed_loop else SerialPlant(plant, disturbance)
    controller.reset()
    n_states = int(getattr(controller, "n_states", 0))
    start_sample = sample_type(q_rows[0], qd_rows[0], qdd_rows[0])
    x0 = np.asarray(controller.initial_state(q_start, v_start, start_sample), dtype=float).reshape(-1)
    if x0.shape != (n_states,) or not np.all(np.isfinite(x0)):
        raise InvalidInput(f"controller.initial_state must return a finite ({n_states},) array, got {x0!r}")
    y0 = np.concatenate([model.initial_state(q_start, v_start), x0])
    record = Recorder(n_steps + 1, robot.nv)
    # the controller's unchecked fast path when it has one: every shape was checked above
    law, _ = controller_law(controller, q_rows, qd_rows, qdd_rows, sample_type)

    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=n_steps, unit="step", desc=f"simulate {trajectory.name}", leave=False)
    done = [0]

    def advance(steps: int) -> None:
        if bar is not None:
            bar.update(steps - done[0])
        done[0] = steps

    start = time.perf_counter()
    try:
        integrate(model, law, y0, dt, n_steps, method=integrator, hold_every=hold,
                  threshold=threshold, record=record, on_progress=advance if bar is not None else None)
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - start
    return _history(robot, plant, trajectory, controller, record, t, q_ref, qd_ref, qdd_ref, {
        "integrator": integrator, "dt": dt, "control_period": period, "closed_loop": bool(closed_loop),
        "wall_time_s": wall, "real_time_factor": (n_steps * dt) / wall if wall > 0 else math.inf,
        "limit_violations_allowed": bool(allow_limit_violations), "limit_violations": ignored,
        "disturbance": disturbance is not None,
        **({"plant": f"{plant.name} (built by the controller)"} if built and plant is not robot else {}),
    })


def _history(robot: Any, plant: Any, trajectory: Any, controller: Any, record: Recorder, t: Array,
             q_ref: Array, qd_ref: Array, qdd_ref: Array, info: dict[str, Any]) -> History:
    tool_ref = None
    if hasattr(trajectory, "task"):
        tool_ref = np.array(np.asarray(trajectory.task(t).p), dtype=float)
    else:  # a joint-space reference: the tool position it implies
        tool_ref = _tool_poses(robot, q_ref)[:, :3, 3].copy()
    screws, forces = _screw_records(robot, record.q, record.tau)
    describe = controller.describe() if hasattr(controller, "describe") else {"name": str(controller)}
    metadata = {
        "trajectory": str(getattr(trajectory, "name", type(trajectory).__name__)),
        "controller": str(describe.get("name", getattr(controller, "name", "controller"))),
        "controller_params": describe,
        "robot": str(robot.name),
        "plant": "nominal model" if plant is robot else f"{plant.name} (perturbed plant)",
        **info,
    }
    return History(
        t=t, q=np.ascontiguousarray(record.q), qd=np.ascontiguousarray(record.v), qdd=record.qdd,
        tau=record.tau, q_ref=q_ref, qd_ref=qd_ref, qdd_ref=qdd_ref, tool_pose=_tool_poses(robot, record.q),
        tool_ref=tool_ref, X=screws, F=forces,
        joint_names=list(robot.joint_names), units=joint_units(robot.model), metadata=metadata,
    )
