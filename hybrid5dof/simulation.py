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
import weakref
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_finite_float
from ._memory import check_memory
from .control.base import Controller, as_flag
from .divergence import first_invalid_row, prefill, region_error, with_partial_history
from .errors import InvalidInput, SimulationDiverged, SingularConfiguration
from .history import History
from .integrators import INTEGRATORS, Recorder, integrate
from .run_history import build_history, build_plant, check_start, check_window
from .simulation_backend import choose_backend
from .stage_law import stage_law
from .step_bounds import STABILITY_BOUNDS, check_step, max_stable_step, step_counts
from .trajectory import JointSample, Trajectory

__all__ = ["INTEGRATORS", "STABILITY_BOUNDS", "max_stable_step", "simulate"]

Array = NDArray[np.float64]

# shared reference rows already found finite (by id): a trajectory's remembered arrays, which no reader changes
_FINITE: weakref.WeakValueDictionary[int, Any] = weakref.WeakValueDictionary()


def _reference_arrays(trajectory: Any, times: Array, nv: int, shared: bool = False) -> tuple[Array, Array, Array]:
    """The reference at ``times``: contiguous float64 q, qd, qdd (N, nv), all checked (``shared``: for a reader
    that never changes them, e.g. the compiled loop: a trajectory's remembered rows, not copied)."""
    # a trajectory that shares its rows (overrides Trajectory.shared_joint) hands out the same arrays again
    own = getattr(type(trajectory), "shared_joint", Trajectory.shared_joint) is not Trajectory.shared_joint
    batch = trajectory.shared_joint(times) if shared and own else trajectory.joint(times)
    fields = []
    for field in ("q", "qd", "qdd"):
        value = np.ascontiguousarray(getattr(batch, field), dtype=float)
        if value.shape != (times.size, nv) or not (_FINITE.get(id(value)) is value or np.all(np.isfinite(value))):
            raise InvalidInput(f"trajectory.joint(t).{field} must be finite with shape ({times.size}, {nv}), "
                               f"got shape {value.shape}")
        if shared and own:
            _FINITE[id(value)] = value
        fields.append(value)
    return fields[0], fields[1], fields[2]


def _samples(rows: Array, stride: int, shared: bool) -> Array:
    """The reference rows at the sample times: a copy, or (``shared`` rows) a read-only view that the History
    copies when it is first read (most runs never read it: ~0.5 ms of a 12 s RK4 run at 1 kHz)."""
    if not shared:
        return rows[::stride].copy()
    view = rows[::stride]
    view.setflags(write=False)
    return view


def _require(value: Any, what: str, attributes: tuple[str, ...]) -> None:
    """Raise :class:`InvalidInput` naming ``what`` if ``value`` lacks one of ``attributes``."""
    missing = [name for name in attributes if not hasattr(value, name)]
    if missing:
        raise InvalidInput(f"{what} must have {', '.join(attributes)}; {type(value).__name__} {value!r:.60} "
                           f"has no {', '.join(missing)}")


def _run_bytes(n_steps: int, nv: int, rk4: bool) -> float:
    """Memory a run of ``n_steps`` holds at once [bytes]: the reference at every stage time (RK4 also
    at the half steps), its copies at the samples, the recorder, and the History's poses and records."""
    stride = 2 if rk4 else 1
    per_sample = stride * (1 + 3 * nv) + (1 + 3 * nv) + 4 * nv + 2 * 16 + 3 + 4
    return 8.0 * per_sample * (n_steps + 1)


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
    initial_offset: Any = None,
    disturbance: Callable[[float, Array, Array], Any] | None = None,
    allow_limit_violations: bool = False,
    progress: bool = False,
    divergence_threshold: float = 1e4,
    backend: str = "pinocchio",
) -> History:
    """Simulate ``controller`` driving ``plant`` (default ``robot``) along ``trajectory``.

    Args:
        robot: the nominal :class:`hybrid5dof.Robot` (joint names, limits, tool frame).
        trajectory: ``joint(t) -> JointSample`` (batched), with ``name``, ``duration``; Cartesian
            ones also ``task(t)`` for the tool reference.
        controller: a :class:`hybrid5dof.control.Controller` (a subclass implementing
            ``compute(t, q, v, reference, x) -> (tau, x_dot)``); its result's shapes are checked
            once, at the start state, then ``compute`` runs at every stage unchecked.
        dt: integration step [s], > 0, at most :func:`max_stable_step` for a stiff controller
            (e.g. 2.48e-4 s with RK4 for the joint PID; 1e-4 s is a good choice there).
        duration: simulated time [s], a multiple of ``dt``; the trajectory's duration by default.
        integrator: ``"rk4"`` (4th order) or ``"semi-implicit-euler"`` (1st order, symplectic).
        plant: the simulated robot (e.g. with perturbed parameters: ``machines.hybrid5dof.mass_perturbed``;
            a :class:`hybrid5dof.Robot` is integrated by ABA on its model), or any dynamics object
            with ``forward_dynamics(q, v, tau)``, integrated by it (e.g.
            ``load_closed_loop().serial_model()``: the closed loop in serial coordinates); when
            ``None``, ``controller.plant_for(robot)``: ``robot`` itself, or with the actuator dynamics
            the controller models (the joint PID's motor rotors, reflected inertia ``G²J`` and
            damping ``G²b``). It must have the same joints and pass
            ``controller.check_plant`` (the joint PID refuses a plant without its rotors).
        closed_loop: integrate the plant's machine with its loops closed (its hooks'
            ``closed_loop_model()``; the hybrid's τ1, τ2 go to the screws as F1, F2 by virtual work).
        control_period: ``None`` for continuous control; ``Ts`` (a multiple of dt) [s] for a
            sampled controller with zero-order hold.
        q0, v0: initial state (nv,); the reference's ``q(0)``, ``q̇(0)`` by default.
        initial_offset: ``Δq`` (nv,) [m or rad per joint] added to the start position (``q0``, or
            the reference's ``q(0)``): the run starts off the path, e.g. to show a controller converging.
        disturbance: ``disturbance(t, q, v) -> tau_ext`` (nv,) [N or N·m] added to the plant.
        allow_limit_violations: run a trajectory that leaves the joint limits.
        progress: show a tqdm progress bar.
        divergence_threshold: bound on every |q|, |v| component (SI) beyond which the run stops.
        backend: ``"pinocchio"`` (the reference loop), ``"compiled"`` (the machine's compiled loop,
            e.g. the hybrid's numba kernel; refused with :class:`InvalidInput` naming what it does not
            support) or ``"auto"`` (compiled when supported; ``metadata["backend"]`` says which ran and why).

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
    if not isinstance(controller, Controller):
        raise InvalidInput(
            "controller must be a hybrid5dof.control.Controller (subclass it and implement compute(t, q, v, "
            f"reference, x) -> (tau, x_dot)); got {type(controller).__name__} {controller!r:.60}"
        )
    dt = as_finite_float(dt, "dt")
    if dt <= 0.0:
        raise InvalidInput(f"dt must be > 0 s, got {dt!r}")
    if integrator not in INTEGRATORS:
        raise InvalidInput(f"integrator must be one of {list(INTEGRATORS)}, got {integrator!r}")
    closed_loop = as_flag(closed_loop, "closed_loop")  # "no" is not False
    allow_limit_violations = as_flag(allow_limit_violations, "allow_limit_violations")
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
    name = getattr(controller, "name", type(controller).__name__)
    if getattr(controller, "requires_closed_loop", False) and not closed_loop:
        raise InvalidInput(f"the {name} drives the machine's actuators (e.g. the hybrid's screws), which only the "
                           "closed-loop machine has: run it with closed_loop=True")
    if closed_loop and hasattr(controller, "plant_params"):
        # a closed-loop machine is driven at its actuators, not at the robot's joints: rotors
        # reflected to the joints have no counterpart there, so the plant would be another machine
        raise InvalidInput(
            f"the {name} adds motor rotors to the robot's joints; "
            "closed_loop=True drives the machine's actuators instead (the hybrid's screws), where those rotors have "
            "no place. Run it with closed_loop=False"
        )
    threshold = as_finite_float(divergence_threshold, "divergence_threshold")
    if threshold <= 0.0:
        raise InvalidInput(f"divergence_threshold must be > 0, got {threshold!r}")
    default_duration = duration is None
    duration = as_finite_float(trajectory.duration if default_duration else duration, "duration")
    period = None if control_period is None else as_finite_float(control_period, "control_period")
    n_steps, hold = step_counts(duration, dt, period, default=default_duration)
    check_step(controller, integrator, dt, period)
    check_memory(_run_bytes(n_steps, robot.nv, integrator == "rk4"),
                 f"simulate: {n_steps:,} steps of dt = {dt:g} s over {duration:g} s",
                 "use a larger dt or a shorter duration")
    if disturbance is not None and not callable(disturbance):
        raise InvalidInput(f"disturbance must be callable(t, q, v) -> tau_ext, got {disturbance!r}")

    compiled, backend_note = choose_backend(backend, robot, plant, controller, closed_loop=closed_loop,
                                            disturbance=disturbance, integrator=integrator)
    rk4 = integrator == "rk4"
    stride = 2 if rk4 else 1
    ref_times: Array = np.arange(stride * n_steps + 1, dtype=float) * (dt / stride)
    # the compiled loop only reads the rows (a Python controller might change the rows it is handed)
    q_rows, qd_rows, qdd_rows = _reference_arrays(trajectory, ref_times, robot.nv, shared=compiled is not None)
    t = ref_times[::stride].copy()
    q_ref, qd_ref, qdd_ref = (_samples(rows, stride, compiled is not None) for rows in (q_rows, qd_rows, qdd_rows))
    # the simulated window only, against the joint ranges and the machine's own hard limits
    ignored = check_window(robot, trajectory, q_ref, t, allow=allow_limit_violations)

    q_start = q_ref[0].copy() if q0 is None else robot.check_q(q0, "q0")
    if initial_offset is not None:
        q_start = q_start + robot.check_v(initial_offset, "initial_offset")
    if not allow_limit_violations:  # the start is held to the limits like the reference
        check_start(robot, q_start, "q0 + initial_offset" if q0 is not None and initial_offset is not None
                    else "q0" if q0 is not None else "the start (the reference's q(0) + initial_offset)")
    v_start = qd_ref[0].copy() if v0 is None else robot.check_v(v0, "v0")
    model = build_plant(robot, plant, closed_loop, disturbance) if compiled is None else None
    controller.reset()
    n_states = int(getattr(controller, "n_states", 0))
    start_sample = JointSample(q_ref[0].copy(), qd_ref[0].copy(), qdd_ref[0].copy())
    x0 = np.asarray(controller.initial_state(q_start, v_start, start_sample), dtype=float).reshape(-1)
    if x0.shape != (n_states,) or not np.all(np.isfinite(x0)):
        raise InvalidInput(f"controller.initial_state must return a finite ({n_states},) array, got {x0!r}")
    # the compiled loop writes q and v straight into contiguous arrays, and every row (NaN past a divergence)
    record = Recorder(n_steps + 1, robot.nv, split=model is None)
    if model is not None:
        prefill(record)  # NaN rows: what a divergence left unreached is recognisable (the partial History)
        y0 = np.concatenate([model.initial_state(q_start, v_start), x0])
        # compute at every stage, its result's shapes checked once here
        law = stage_law(controller, q_rows, qd_rows, qdd_rows, q0=q_start, v0=v_start, x0=x0)

    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=n_steps, unit="step", desc=f"simulate {trajectory.name}", leave=False)
    done = [0]

    def advance(steps: int) -> None:
        if bar is not None:
            bar.update(steps - done[0])
        done[0] = steps

    def partial(part: Any, rows: int) -> History:
        return build_history(robot, plant, trajectory, controller, part, t[:rows], q_ref[:rows], qd_ref[:rows],
                             qdd_ref[:rows], {"integrator": integrator, "dt": dt, "diverged": True})

    start = time.perf_counter()
    try:
        if model is None:
            compiled.integrate(robot, plant, controller, integrator=integrator, closed_loop=closed_loop,
                               hold_every=hold, dt=dt, n_steps=n_steps, threshold=threshold, q0=q_start,
                               v0=v_start, x0=x0, q_rows=q_rows, qd_rows=qd_rows, qdd_rows=qdd_rows, record=record)
        else:
            integrate(model, law, y0, dt, n_steps, method=integrator, hold_every=hold,
                      threshold=threshold, record=record, on_progress=advance if bar is not None else None)
    except SimulationDiverged as exc:  # keep the run up to its last valid sample in exc.history
        invalid = first_invalid_row(robot, record, threshold)
        with_partial_history(exc, n_steps + 1 if invalid is None else invalid[0], partial, record)
        raise
    except SingularConfiguration as exc:  # a model (plant's or controller's) refused the state: a closed loop
        reached = first_invalid_row(robot, record, threshold)
        row = n_steps if reached is None else reached[0]
        error = region_error(row, f"a dynamics model refused the state (outside its valid region): {exc}", t,
                             integrator)
        with_partial_history(error, row, partial, record)
        raise error from exc
    finally:
        if bar is not None:
            bar.close()
    # e.g. past the hybrid's φ2 singularity (the compiled kernel checked finiteness and the threshold at every step)
    invalid = first_invalid_row(robot, record, threshold, checked=model is None)
    if invalid is not None:
        error = region_error(invalid[0], invalid[1], t, integrator)
        with_partial_history(error, invalid[0], partial, record)
        raise error
    wall = time.perf_counter() - start
    return build_history(robot, plant, trajectory, controller, record, t, q_ref, qd_ref, qdd_ref, {
        "integrator": integrator, "dt": dt, "control_period": period, "closed_loop": bool(closed_loop),
        "wall_time_s": wall, "real_time_factor": (n_steps * dt) / wall if wall > 0 else math.inf,
        "limit_violations_allowed": bool(allow_limit_violations), "limit_violations": ignored,
        "disturbance": disturbance is not None, "backend": backend_note,
        **({"plant": f"{plant.name} (built by the controller)"} if built and plant is not robot else {}),
    })
