""":func:`simulate_batch`: one controller, one trajectory, many perturbed plants, all cores (numba prange).

Each plant is a :class:`~hybrid5dof.Params` (e.g. from
:func:`~hybrid5dof.machines.hybrid5dof.perturbed.mass_perturbed`); the controller keeps its own model.
Every run starts on the reference at t = 0 like :func:`hybrid5dof.simulate` and integrates the same loop
as ``simulate(..., backend="compiled")``. Results per plant: the joint tracking errors (max and RMS),
the tool position error (max and RMS, Euclidean, against the reference tool path, computed in the kernel
from the closed-form tool point: no History needed), peak efforts, peak screw forces and, with
``histories=True``, the full :class:`~hybrid5dof.History`. :meth:`BatchResult.summary` gives them
under :meth:`History.summary`'s keys.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...._checks import as_finite_float
from ....errors import InvalidInput, SimulationDiverged
from ..params import Params
from .backend import CLOSED_LOOP_EULER, _arguments, raise_status
from .layout import parameter_vector
from .problem import Unsupported, friction_row, plan

__all__ = ["BatchResult", "simulate_batch"]

Array = NDArray[np.float64]


@dataclass
class BatchResult:
    """One plant's run.

    Attributes:
        params: the plant's parameter set.
        max_error: max |q − q_ref| per joint over the run [m or rad], (5,).
        rms_error: RMS of q − q_ref per joint [m or rad], (5,).
        peak_effort: max |τ| per joint [N or N·m], (5,).
        peak_screw_force: max |F1|, |F2| of the screw forces by virtual work [N], (2,).
        max_tool_error: max ‖tool_ref − tool point‖ over the run [m] (the nominal robot's tool point,
            like :attr:`History.tool_error`).
        rms_tool_error: RMS of that Euclidean tool error [m].
        joint_names: the robot's joint names (5).
        diverged: ``None``, or the divergence message (the figures then cover the run up to it).
        history: the full run (``histories=True`` only).
    """

    params: Params
    max_error: Array
    rms_error: Array
    peak_effort: Array
    peak_screw_force: Array
    max_tool_error: float = math.nan
    rms_tool_error: float = math.nan
    joint_names: tuple[str, ...] = ()
    diverged: str | None = None
    history: Any = None

    def summary(self) -> dict[str, Any]:
        """The figures under the keys of :meth:`hybrid5dof.History.summary` (SI; lists per joint).

        Keys: ``joints``, ``max_error``, ``rms_error``, ``max_error_overall``, ``rms_error_overall``,
        ``max_tool_error_m``, ``rms_tool_error_m``, ``peak_tau``, ``peak_screw_force_N`` and ``diverged``.
        """
        return {
            "joints": list(self.joint_names), "max_error": self.max_error.tolist(),
            "rms_error": self.rms_error.tolist(),
            "max_error_overall": float(self.max_error.max()),
            "rms_error_overall": float(np.sqrt(np.mean(self.rms_error**2))),
            "max_tool_error_m": float(self.max_tool_error), "rms_tool_error_m": float(self.rms_tool_error),
            "peak_tau": self.peak_effort.tolist(), "peak_screw_force_N": self.peak_screw_force.tolist(),
            "diverged": self.diverged,
        }


def _plant_rows(controller: Any, plants: list[Params], closed_loop: bool) -> tuple[Array, Array]:
    from ....dynamics import JointFriction

    rows, frictions = [], []
    for index, params in enumerate(plants):
        if not isinstance(params, Params):
            raise InvalidInput(f"plants[{index}] must be a hybrid5dof.Params, got {type(params).__name__} "
                               f"{params!r:.60}")
        if hasattr(controller, "plant_params") and not closed_loop:  # the joint PID's motor rotors
            params = controller.plant_params(params)
        rows.append(parameter_vector(params))
        frictions.append(friction_row(JointFriction.from_params(params)))
    return np.ascontiguousarray(rows), np.ascontiguousarray(frictions)


def _tool_reference(robot: Any, trajectory: Any, t: Array, q_ref: Array) -> Array:
    """The reference tool point at ``t`` (N, 3) [m], as :func:`hybrid5dof.run_history.build_history` takes it."""
    from ....tool_poses import tool_poses

    if hasattr(trajectory, "task"):
        return np.ascontiguousarray(np.asarray(trajectory.task(t).p, dtype=float))
    return np.ascontiguousarray(tool_poses(robot, q_ref)[:, :3, 3])


def _check_run(trajectory: Any, controller: Any, dt: Any, duration: Any, integrator: str,
               control_period: Any) -> tuple[float, int, int]:
    from ....simulation import INTEGRATORS, max_stable_step

    dt = as_finite_float(dt, "dt")
    if dt <= 0.0:
        raise InvalidInput(f"dt must be > 0 s, got {dt!r}")
    if integrator not in INTEGRATORS:
        raise InvalidInput(f"integrator must be one of {list(INTEGRATORS)}, got {integrator!r}")
    duration = as_finite_float(trajectory.duration if duration is None else duration, "duration")
    n_steps = round(duration / dt)
    if n_steps < 1 or abs(n_steps * dt - duration) > 1e-6 * dt + 1e-12 * duration:
        raise InvalidInput(f"duration = {duration!r} s must be a positive multiple of dt = {dt!r} s")
    hold = 0
    if control_period is not None:
        ratio = as_finite_float(control_period, "control_period") / dt
        hold = round(ratio)
        if hold < 1 or abs(ratio - hold) > 1e-6:
            raise InvalidInput(f"control_period = {control_period!r} s must be a positive multiple of dt = {dt!r} s")
    step = dt if control_period is None else float(control_period)
    limit = max_stable_step(controller, integrator, None if control_period is None else float(control_period))
    if step > limit:
        raise InvalidInput(f"step {step:g} s exceeds the {getattr(controller, 'name', 'controller')}'s stability "
                           f"bound {limit:.4g} s")
    return dt, n_steps, hold


def simulate_batch(robot: Any, trajectory: Any, controller: Any, dt: float = 1e-3, *, plants: list[Params],
                   duration: float | None = None, integrator: str = "rk4", control_period: float | None = None,
                   closed_loop: bool = False, histories: bool = False, allow_limit_violations: bool = False,
                   divergence_threshold: float = 1e4) -> list[BatchResult]:
    """Run ``controller`` on ``trajectory`` once per plant in ``plants``, in parallel.

    Args:
        robot: the nominal hybrid robot (:func:`hybrid5dof.load`): joint names, limits, History building.
        trajectory: a joint trajectory (``joint(t)``, ``duration``, ``name``).
        controller: ComputedTorque, PDGravity, SlidingMode or IndependentJointPID (its own model stays nominal).
        dt: step [s]. plants: parameter sets of the simulated plants (≥ 1).
        duration, integrator, control_period, closed_loop, allow_limit_violations, divergence_threshold:
            as in :func:`hybrid5dof.simulate`.
        histories: also return each run's :class:`~hybrid5dof.History` (memory: ~0.5 kB per sample and plant).

    Returns:
        One :class:`BatchResult` per plant, in order.

    Raises:
        InvalidInput: a bad argument, an unsupported controller (the message says what) or a plant that
            is not a Params.
        InfeasibleTrajectory: the reference leaves the joint limits (unless allowed).
    """
    from ....integrators import Recorder
    from ....run_history import build_history, check_window
    from ....trajectory import JointSample
    from .cache import load_kernels

    if not isinstance(plants, (list, tuple)) or not plants:
        raise InvalidInput(f"plants must be a non-empty list of hybrid5dof.Params, got {plants!r:.80}")
    dt, n_steps, hold = _check_run(trajectory, controller, dt, duration, integrator, control_period)
    threshold = as_finite_float(divergence_threshold, "divergence_threshold")
    if not threshold > 0.0:
        raise InvalidInput(f"divergence_threshold must be > 0 (SI), got {divergence_threshold!r}")
    if closed_loop and integrator != "rk4":
        raise InvalidInput(f"simulate_batch cannot run this: {CLOSED_LOOP_EULER}")
    if closed_loop and hasattr(controller, "plant_params"):  # as simulate: the rotors have no place on the screws
        raise InvalidInput(f"the {controller.name} adds motor rotors to the joints of a serial plant; closed_loop=True "
                           "drives the machine's screws, where those rotors have no place. Run it with "
                           "closed_loop=False")
    try:
        setup = plan(robot, robot, controller, closed_loop=closed_loop, disturbance=None)
    except Unsupported as exc:
        raise InvalidInput(f"simulate_batch cannot run this controller: {exc}") from exc
    rk4 = integrator == "rk4"
    stride = 2 if rk4 else 1
    times = np.arange(stride * n_steps + 1, dtype=float) * (dt / stride)
    ref = trajectory.joint(times)
    q_rows, qd_rows, qdd_rows = (np.ascontiguousarray(getattr(ref, f), dtype=float) for f in ("q", "qd", "qdd"))
    t = times[::stride].copy()
    q_ref, qd_ref, qdd_ref = (rows[::stride].copy() for rows in (q_rows, qd_rows, qdd_rows))
    ignored = check_window(robot, trajectory, q_ref, t, allow=allow_limit_violations)
    tool_ref = _tool_reference(robot, trajectory, t, q_ref)
    q0, v0 = q_ref[0].copy(), qd_ref[0].copy()
    controller.reset()
    x0 = np.asarray(controller.initial_state(q0, v0, JointSample(q_rows[0], qd_rows[0], qdd_rows[0])), dtype=float)
    pps, fps = _plant_rows(controller, list(plants), closed_loop)
    n = len(plants)
    kernels = load_kernels(batch=True)
    summaries = np.zeros((n, 4, 5))
    status = np.zeros((n, 3), dtype=np.int64)
    rows = (n, n_steps + 1, 5) if histories else (n, 1, 5)
    out = [np.zeros(rows) for _ in range(4)]
    start = time.perf_counter()
    kernels.integrate_batch(*_arguments(setup, q0, v0, x0.reshape(-1), q_rows, qd_rows, qdd_rows), pps, fps,
                            bool(closed_loop), dt, n_steps, rk4, hold, threshold, summaries, status, histories, *out,
                            tool_ref, np.array([robot.params.L0, robot.params.L1], dtype=float))
    wall = time.perf_counter() - start
    results = []
    for r, params in enumerate(plants):
        code, step, component = (int(c) for c in status[r])
        message = None
        try:
            raise_status(code, step, component, dt, integrator, threshold)
        except SimulationDiverged as exc:
            message = str(exc)
        samples = (n_steps + 1) if code == 0 else max(step, 1)
        summary = summaries[r]
        history = None
        if histories and code == 0:
            from ..serial import load

            record = Recorder(n_steps + 1, 5)
            record.q[:], record.v[:], record.qdd[:], record.tau[:] = (o[r] for o in out)
            history = build_history(robot, load(params), trajectory, controller, record, t, q_ref, qd_ref, qdd_ref, {
                "integrator": integrator, "dt": dt, "control_period": control_period, "closed_loop": bool(closed_loop),
                "wall_time_s": wall / n, "real_time_factor": n_steps * dt * n / wall if wall > 0 else math.inf,
                "limit_violations_allowed": bool(allow_limit_violations), "limit_violations": ignored,
                "disturbance": False, "backend": "compiled (simulate_batch)"})
        results.append(BatchResult(params, summary[0].copy(), np.sqrt(summary[1] / samples), summary[2].copy(),
                                   summary[3, :2].copy(), float(summary[3, 2]), math.sqrt(summary[3, 3] / samples),
                                   tuple(robot.joint_names), message, history))
    return results
