"""The hybrid machine's studies: Monte-Carlo robustness to model error, design and gain sweeps.

Both build points for the generic engine (:func:`hybrid5dof.studies.run_study`) and evaluate them
with :func:`evaluate_chunk`: one row per (controller, plant) with the tracking error on the report's
paths, per-joint peak efforts, screw forces, feasibility, workspace volume and conditioning.

>>> from hybrid5dof.studies import monte_carlo  # doctest: +SKIP
>>> table = monte_carlo(100, mass_error=0.2, seed=1, controllers=["computed-torque", "sliding-mode"])  # doctest: +SKIP
>>> table.groupby("controller")["max_tool_error_m"].describe()  # doctest: +SKIP
"""

from __future__ import annotations

import functools
import importlib
import inspect
import itertools
import math
import os
from collections import defaultdict
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ..._checks import as_finite_float
from ...errors import InvalidInput, SimulationDiverged
from ...studies import point_seed, run_study
from ...studies.executors import error_message
from .actuators import drive_plant_params
from .params import REFERENCE, Params
from .study_plants import DESIGN_NAMES, GAIN_NAMES, design_params, draw_plant

__all__ = ["CONTROLLERS", "TRAJECTORIES", "controller_choices", "evaluate_chunk", "monte_carlo", "sweep"]

#: Reference paths a study can run.
TRAJECTORIES = ("saddle", "lissajous")
#: Controllers built without the registry (``hybrid5dof.control.registry``, when present, decides).
CONTROLLERS = ("computed-torque", "pd-gravity", "sliding-mode", "joint-pid")
_DEFAULT_DT, _STIFF_DT = 1e-3, 1e-4
#: Configurations per second of path at which the manipulability is evaluated (20 Hz: the saddle's
#: features last seconds; every sample would cost more than the simulation).
_MANIPULABILITY_RATE = 20.0


# -- worker-side caches: one robot, path and feasibility verdict per design and process --------------
@functools.lru_cache(maxsize=16)
def _robot(params: Params) -> Any:
    from .serial import load

    return load(params)


@functools.lru_cache(maxsize=16)
def _trajectory(name: str, params: Params) -> Any:
    from . import report_paths

    return getattr(report_paths, name)(params)


def _exact_volume(params: Params) -> float:
    try:  # the machine's own module once the workspace formulas have moved in
        module = importlib.import_module(".workspace", __package__)
    except ImportError:
        module = importlib.import_module("hybrid5dof.workspace")
    return float(module.exact_volume(params))


@functools.lru_cache(maxsize=16)
def _path_info(params: Params, trajectory: str, dt: float) -> tuple[dict[str, Any], str]:
    """Columns that depend only on the design and path, and the error that stops a simulation ("")."""
    from ...feasibility import check
    from ...manipulability import manipulability

    columns: dict[str, Any] = {"feasible": False, "first_violation": "", "workspace_volume_m3": _exact_volume(params),
                               "min_manipulability": math.nan}
    try:
        robot, path = _robot(params), _trajectory(trajectory, params)
        report = check(robot, path, dt=dt)
        times = np.linspace(0.0, path.duration, max(2, int(path.duration * _MANIPULABILITY_RATE) + 1))
        columns["min_manipulability"] = float(np.min(manipulability(robot, path.joint(times).q)))
    except Exception as exc:  # an unreachable path (e.g. L1 too short): infeasible, say why
        columns["first_violation"] = error_message(exc)
        return columns, error_message(exc)
    columns["feasible"] = report.feasible
    if report.violations:
        columns["first_violation"] = report.violations[0].message()
        try:
            report.raise_if_infeasible()
        except Exception as exc:
            return columns, error_message(exc)
    return columns, ""


def _registry() -> Any:
    """``hybrid5dof.control.registry`` when it exists (controllers by name), else ``None``."""
    try:
        return importlib.import_module("hybrid5dof.control.registry")
    except ImportError:
        return None


def _controller(name: str, robot: Any, path: Any, gains: dict[str, float]) -> Any:
    """The named controller on the nominal ``robot``: the registry's when it exists, else the constructors."""
    q0 = path.joint(0.0).q
    registry = _registry()
    if registry is not None:
        start = {"q0": q0} if "q0" in inspect.signature(registry.build_controller).parameters else {}
        return registry.build_controller(name, robot, **start, **gains)
    from ... import control

    kp, kd = gains.get("kp"), gains.get("kd")
    if name == "computed-torque":
        return control.ComputedTorque(robot, kp=25.0 if kp is None else kp, kd=10.0 if kd is None else kd)
    if name == "pd-gravity":  # gains per unit inertia at the start, as the CLI does
        inertia = np.diag(robot.mass_matrix(q0))
        return control.PDGravity(robot, kp=(400.0 if kp is None else kp) * inertia,
                                 kd=(40.0 if kd is None else kd) * inertia)
    if name == "sliding-mode":
        return control.SlidingMode(robot) if kd is None else control.SlidingMode(robot, lam=0.5 * kd, kd=0.5 * kd)
    if name == "joint-pid":
        return control.IndependentJointPID(robot)
    raise InvalidInput(f"unknown controller {name!r}; choices: {list(CONTROLLERS)}")


def controller_choices() -> list[str]:
    """The controller names a study accepts (the registry's, else :data:`CONTROLLERS`)."""
    registry = _registry()
    return list(registry.controller_names()) if registry is not None else list(CONTROLLERS)


def _step(dt: float | None, controller: Any) -> float:
    from ...simulation import max_stable_step

    if dt is not None:
        return dt
    return _DEFAULT_DT if max_stable_step(controller) >= _DEFAULT_DT else _STIFF_DT


def _metrics(summary: dict[str, Any]) -> dict[str, Any]:
    """The row's simulation columns from :meth:`History.summary` (SI: m, N, N·m)."""
    out = {"max_tool_error_m": summary["max_tool_error_m"], "rms_tool_error_m": summary["rms_tool_error_m"],
           "max_joint_error": summary["max_error_overall"]}
    for name, peak in zip(summary["joints"], summary["peak_tau"], strict=True):
        out[f"peak_tau_{name}"] = peak
    forces = summary.get("peak_screw_force_N")
    out["peak_screw_force_N"] = None if forces is None else max(forces)
    for k in (0, 1):
        out[f"peak_screw_force_F{k + 1}_N"] = None if forces is None else forces[k]
    return out


def _batch_columns(result: Any) -> dict[str, Any]:
    """A row's simulation columns from one ``simulate_batch`` result.

    Accepted: a ``BatchResult`` or a History (``.summary()`` under History.summary's keys), a summary
    dict, or a result with ``.diverged`` (a message or ``None``) and ``.history``; a divergence reads as
    :func:`hybrid5dof.simulate`'s would.
    """
    if isinstance(result, BaseException):
        return {"error": error_message(result)}
    diverged = getattr(result, "diverged", None)
    if diverged:
        return {"error": error_message(SimulationDiverged(str(diverged)))}
    if isinstance(result, dict):
        return _metrics(result)
    if hasattr(result, "summary"):
        return _metrics(result.summary())
    history = getattr(result, "history", None)
    if history is None:
        raise InvalidInput(f"simulate_batch gave no tool error (no History) in {type(result).__name__}")
    return _metrics(history.summary())


def _batched(batch: Any, robot: Any, path: Any, controller: Any, dt: float, plants: list[Params],
             options: dict[str, Any]) -> list[dict[str, Any]] | None:
    """Columns per plant from ``simulate_batch``, or ``None`` when it cannot run this group."""
    accepted = inspect.signature(batch).parameters
    if not all(name in accepted or not value for name, value in options.items()):
        return None
    kwargs = {name: value for name, value in options.items() if name in accepted}
    try:  # no Histories: the batch returns the tool error (and every other column) itself
        results = batch(robot, path, controller, dt=dt, plants=plants, **kwargs)
        if len(results) != len(plants):
            return None
        return [_batch_columns(result) for result in results]
    except Exception:  # the per-point path tells which plant fails, and why
        return None


def _simulate_group(robot: Any, path: Any, controller: Any, dt: float, plants: list[Params],
                    context: dict[str, Any]) -> list[dict[str, Any]]:
    """Columns per plant: through ``hybrid5dof.simulate_batch`` when it exists, else one ``simulate`` each.

    ``plants`` are the perturbed machines without the controller's actuator model: ``simulate_batch``
    adds it (the joint PID's rotors) itself; the per-point path adds it here.
    """
    import hybrid5dof

    options = {"duration": context["duration"], "closed_loop": context["closed_loop"]}
    batch = getattr(hybrid5dof, "simulate_batch", None)
    if batch is not None:
        rows = _batched(batch, robot, path, controller, dt, plants, options)
        if rows is not None:
            return rows
    with_rotors = getattr(controller, "plant_params", None)
    if getattr(controller, "requires_closed_loop", False):  # the drives: their reflected inertia on every plant
        with_rotors = drive_plant_params
    rows = []
    for plant in plants:
        try:
            model = _plant_robot(robot, with_rotors(plant) if with_rotors else plant)
            history = hybrid5dof.simulate(robot, path, controller, dt, plant=model, **options)
            rows.append(_metrics(history.summary()))
        except Exception as exc:  # diverged, refused plant…: this point's error
            rows.append({"error": error_message(exc)})
    return rows


def _plant_robot(robot: Any, plant: Params) -> Any:
    return robot if plant == robot.params else _robot(plant)


def evaluate_chunk(points: list[dict[str, Any]], context: dict[str, Any]) -> list[dict[str, Any]]:
    """Evaluate study points of :func:`monte_carlo` or :func:`sweep` (the engine's evaluator).

    Points sharing a design, controller and gains run as one group (one ``simulate_batch`` call when
    the compiled backend provides it). A point that fails (bad parameters, infeasible path, divergence)
    gets its ``error`` and whatever columns were computed before the failure.
    """
    for module in context.get("imports", ()):  # the controllers' registering modules
        importlib.import_module(module)
    rows: list[dict[str, Any] | None] = [None] * len(points)
    groups: dict[tuple[Any, ...], list[tuple[int, Params, dict[str, Any]]]] = defaultdict(list)
    check_dt = context["dt"] or _DEFAULT_DT
    for i, point in enumerate(points):
        extra: dict[str, Any] = {}
        try:
            design = design_params(context["params"], point)
            gains = {**context["gains"], **{k: float(point[k]) for k in GAIN_NAMES if k in point}}
            plant = design
            if "seed" in point:  # a perturbed plant (Monte-Carlo, or a sweep with samples)
                plant, drawn = draw_plant(design, int(point["seed"]), **context["errors"])
                extra.update(drawn)
            columns, stop = _path_info(design, context["trajectory"], check_dt)
            extra.update(columns)
            if stop:
                rows[i] = {**extra, "error": stop}
                continue
            groups[(design, point["controller"], tuple(sorted(gains.items())))].append((i, plant, extra))
        except Exception as exc:
            rows[i] = {**extra, "error": error_message(exc)}
    for (design, name, gains), members in groups.items():
        try:
            robot, path = _robot(design), _trajectory(context["trajectory"], design)
            controller = _controller(name, robot, path, dict(gains))
            dt = _step(context["dt"], controller)
            results = _simulate_group(robot, path, controller, dt, [p for _, p, _ in members], context)
        except Exception as exc:
            results = [{"error": error_message(exc)}] * len(members)
        for (i, _, extra), result in zip(members, results, strict=True):
            rows[i] = {**extra, **result}
    return [row if row is not None else {"error": "not evaluated"} for row in rows]


# -- building studies ---------------------------------------------------------------------------------
def _names(values: Sequence[str] | str, what: str, choices: Sequence[str] | None) -> list[str]:
    names = [values] if isinstance(values, str) else list(values)
    if not names or any(not isinstance(n, str) for n in names):
        raise InvalidInput(f"{what} must be a non-empty list of names, got {values!r}")
    if choices is not None:
        unknown = [n for n in names if n not in choices]
        if unknown:
            raise InvalidInput(f"unknown {what} {unknown}; choices: {list(choices)}")
    return names


def _context(study: str, params: Params | None, controllers: Any, trajectory: str, duration: float | None,
             dt: float | None, closed_loop: bool, gains: dict[str, float] | None) -> tuple[list[str], dict[str, Any]]:
    p = REFERENCE if params is None else params
    if not isinstance(p, Params):
        raise InvalidInput(f"params must be a hybrid5dof.Params, got {type(p).__name__}")
    names = _names(controllers, "controllers", controller_choices())
    registry = _registry()
    # a controller registered by a plug-in module exists in a worker only once that module is imported there
    imports = sorted({registry.controller_entry(n).factory.__module__ for n in names}) if registry else []
    _names(trajectory, "trajectory", TRAJECTORIES)
    for name, value in (("duration", duration), ("dt", dt)):
        if value is not None and not as_finite_float(value, name) > 0.0:
            raise InvalidInput(f"{name} must be > 0 s (or None for the default), got {value!r}")
    gains = dict(gains or {})
    unknown = sorted(set(gains) - set(GAIN_NAMES))
    if unknown:
        raise InvalidInput(f"unknown gains {unknown}; choices: {list(GAIN_NAMES)}")
    return names, {"study": study, "params": p, "trajectory": trajectory, "duration": duration, "dt": dt,
                   "closed_loop": bool(closed_loop), "gains": {k: float(v) for k, v in sorted(gains.items())},
                   "imports": imports}


def _plant_errors(context: dict[str, Any], mass_error: float, com_error: float, friction_error: float,
                  nut_mass_error: float) -> None:
    errors = {"mass_error": mass_error, "com_error": com_error, "friction_error": friction_error,
              "nut_mass_error": nut_mass_error}
    draw_plant(context["params"], 0, **errors)  # bad bounds fail here, once, not in every row
    context["errors"] = {k: float(v) for k, v in errors.items()}


def _samples(samples: Any, name: str = "samples") -> int:
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise InvalidInput(f"{name} must be an integer ≥ 1, got {samples!r}")
    return samples


def monte_carlo(samples: int, *, mass_error: float = 0.0, com_error: float = 0.0, friction_error: float = 0.0,
                nut_mass_error: float = 0.0, seed: int = 0, controllers: Sequence[str] | str = ("computed-torque",),
                trajectory: str = "saddle", duration: float | None = None, dt: float | None = None,
                closed_loop: bool = False, gains: dict[str, float] | None = None, params: Params | None = None,
                executor: Any = None, workers: int | None = None, chunk_size: int | None = None,
                out: str | os.PathLike[str] | None = None, progress: bool = True) -> pd.DataFrame:
    """Robustness of each controller to model error: ``samples`` perturbed plants × ``controllers``.

    Every controller keeps the nominal model; plant ``k`` draws its errors from seed
    ``point_seed(seed, k)`` (see :func:`~hybrid5dof.machines.hybrid5dof.study_plants.draw_plant`), so
    the controllers meet the same plants and a row never depends on the executor or the chunking.

    Args:
        samples: plants per controller, ≥ 1.
        mass_error: per-link relative mass (and inertia) error bound, U(−e, e), 0 ≤ e < 1.
        com_error: per-link COM offset bound per axis [m], U(−e, e), ≥ 0.
        friction_error: added viscous friction per joint, U(0, e) [N·s/m or N·m·s/rad], ≥ 0.
        nut_mass_error: relative nut-and-block mass error bound, 0 ≤ e < 1 (acts with ``closed_loop``).
        seed: the study's seed, integer ≥ 0.
        controllers: names (``"computed-torque"``, ``"pd-gravity"``, ``"sliding-mode"``, ``"joint-pid"``).
        trajectory: ``"saddle"`` or ``"lissajous"``. duration: simulated time [s] (the path's by default).
        dt: step [s]; ``None``: 1e-3, or 1e-4 for a stiff controller (the joint PID).
        closed_loop: simulate the whole machine with both loops closed.
        gains: ``kp`` [1/s²], ``kd`` [1/s] for every controller (their defaults when absent).
        params: the nominal machine (the reference by default).
        executor, workers, chunk_size, out, progress: as :func:`hybrid5dof.studies.run_study`.

    Returns:
        One row per (controller, sample): ``controller``, ``sample``, ``seed``, the drawn errors, the
        metrics (``max_tool_error_m``, ``rms_tool_error_m``, ``peak_tau_phi1..5``, ``peak_screw_force_N``…),
        ``feasible``, ``first_violation``, ``workspace_volume_m3``, ``min_manipulability`` and ``error``.
    """
    _samples(samples)
    names, context = _context("monte-carlo", params, controllers, trajectory, duration, dt, closed_loop, gains)
    _plant_errors(context, mass_error, com_error, friction_error, nut_mass_error)
    points = [{"controller": c, "sample": k, "seed": point_seed(seed, k)} for c in names for k in range(samples)]
    return run_study(points, evaluate_chunk, context, executor=executor, workers=workers, chunk_size=chunk_size,
                     out=out, progress=progress, description="monte-carlo")


def sweep(grid: Mapping[str, Sequence[float]], *, controllers: Sequence[str] | str = ("computed-torque",),
          trajectory: str = "saddle", duration: float | None = None, dt: float | None = None,
          closed_loop: bool = False, gains: dict[str, float] | None = None, params: Params | None = None,
          samples: int | None = None, mass_error: float = 0.0, com_error: float = 0.0, friction_error: float = 0.0,
          nut_mass_error: float = 0.0, seed: int = 0, executor: Any = None, workers: int | None = None,
          chunk_size: int | None = None, out: str | os.PathLike[str] | None = None,
          progress: bool = True) -> pd.DataFrame:
    """Every combination of ``grid`` (design parameters and gains) × ``controllers``.

    The controller is built on the swept design. Without ``samples`` the plant is that design itself
    (an exact model: the study of forces, efforts, feasibility, workspace and conditioning); with
    ``samples`` each grid point meets that many perturbed plants, drawn as in :func:`monte_carlo`
    (plant ``k`` is the same perturbation at every grid point: the study of robust gains and designs).

    Args:
        grid: name → values, e.g. ``{"L1": [0.40, 0.45, 0.50], "kp": [16, 25]}``; names from
            :data:`~hybrid5dof.machines.hybrid5dof.study_plants.DESIGN_NAMES` (SI) and ``kp``, ``kd``.
        controllers, trajectory, duration, dt, closed_loop, gains, params: as :func:`monte_carlo`.
        samples, mass_error, com_error, friction_error, nut_mass_error, seed: as :func:`monte_carlo`
            (``samples=None``: the unperturbed design).
        executor, workers, chunk_size, out, progress: as :func:`hybrid5dof.studies.run_study`.

    Returns:
        One row per grid point, controller (and sample): the grid values, ``controller`` (``sample``,
        ``seed``), then the columns of :func:`monte_carlo` (a design the parameters reject is a row with
        its error).
    """
    if not isinstance(grid, Mapping) or not grid:
        raise InvalidInput(f"grid must be a non-empty dict name -> list of values, got {grid!r:.80}")
    valid = (*DESIGN_NAMES, *GAIN_NAMES)
    unknown = [name for name in grid if name not in valid]
    if unknown:
        raise InvalidInput(f"unknown sweep parameter(s) {unknown}; choices: {list(valid)}")
    axes = {}
    for name, values in grid.items():
        listed = [values] if np.isscalar(values) else list(values)
        if not listed:
            raise InvalidInput(f"sweep parameter {name!r} needs at least one value")
        axes[name] = [as_finite_float(v, f"sweep value of {name}") for v in listed]
    names, context = _context("sweep", params, controllers, trajectory, duration, dt, closed_loop, gains)
    _plant_errors(context, mass_error, com_error, friction_error, nut_mass_error)
    draws = [{}] if samples is None else [{"sample": k, "seed": point_seed(seed, k)} for k in range(_samples(samples))]
    points = [{**dict(zip(axes, combo, strict=True)), "controller": c, **draw}
              for combo in itertools.product(*axes.values()) for c in names for draw in draws]
    return run_study(points, evaluate_chunk, context, executor=executor, workers=workers, chunk_size=chunk_size,
                     out=out, progress=progress, description="sweep")
