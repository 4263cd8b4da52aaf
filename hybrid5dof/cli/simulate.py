"""``hybrid5dof simulate``: run a trajectory under a controller and write CSV, NPZ, PNGs, summary.

Example::

    hybrid5dof simulate --trajectory saddle --controller computed-torque --out out/saddle
    hybrid5dof simulate --trajectory saddle --controller sliding-mode --mass-error 0.2 --json
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InfeasibleTrajectory, InvalidInput

__all__ = [
    "CONTROLLERS",
    "DEFAULT_DT",
    "JOINT_PID_DT",
    "TRAJECTORIES",
    "build_controller",
    "build_trajectory",
    "export_html",
    "integration_step",
    "prepare_output_dir",
    "register",
    "run",
    "write_outputs",
]

TRAJECTORIES = ("saddle", "lissajous")
CONTROLLERS = ("computed-torque", "pd-gravity", "sliding-mode", "joint-pid")


def build_trajectory(name: str, params: Any = None) -> Any:
    """The named reference trajectory (see :data:`TRAJECTORIES`)."""
    from .. import trajectory

    if name == "saddle":
        return trajectory.saddle(params)
    if name == "lissajous":
        return trajectory.lissajous(params)
    raise InvalidInput(f"unknown trajectory {name!r}; choices: {list(TRAJECTORIES)}")


def build_controller(name: str, robot: Any, traj: Any, kp: float | None = None, kd: float | None = None) -> Any:
    """The named controller on the nominal ``robot`` (see :data:`CONTROLLERS`).

    ``kp`` [1/s²] and ``kd`` [1/s] set the bandwidth: computed torque uses them directly
    (default 25, 10: the report's double pole at −5 rad/s); sliding mode takes Λ = Kd = kd/2
    when ``kd`` is given (its own defaults otherwise); PD + gravity scales them by each joint's
    inertia at the start, ``Kp_i = kp·M_ii(q0)`` (default 400, 40: ωn = 20 rad/s); the joint
    PID ignores them (the report's motor loop).
    """
    from .. import control

    if name == "computed-torque":
        return control.ComputedTorque(robot, kp=25.0 if kp is None else kp, kd=10.0 if kd is None else kd)
    if name == "pd-gravity":
        inertia = np.diag(robot.mass_matrix(traj.joint(0.0).q))
        return control.PDGravity(robot, kp=(400.0 if kp is None else kp) * inertia,
                                 kd=(40.0 if kd is None else kd) * inertia)
    if name == "sliding-mode":
        if kd is None:
            return control.SlidingMode(robot)
        return control.SlidingMode(robot, lam=0.5 * kd, kd=0.5 * kd)
    if name == "joint-pid":
        return control.IndependentJointPID(robot)
    raise InvalidInput(f"unknown controller {name!r}; choices: {list(CONTROLLERS)}")


def write_outputs(history: Any, out: Path, *, html: str | None = None, limits: Any = None) -> dict[str, Any]:
    """Write ``history.csv``, ``history.npz``, the PNGs, ``summary.json`` and ``summary.txt``.

    Args:
        history: the run.
        out: output directory (created if needed).
        html: also write a standalone animation to this file.
        limits: ``(q_lower, q_upper)`` (SI) to draw on ``joints.png``; the reference robot's
            when ``None`` and the run has its five joints.

    Returns:
        The summary dict with an added ``files`` entry (paths as strings).
    """
    from .. import plots
    from ..machines.hybrid5dof.params import JOINT_NAMES, REFERENCE

    if limits is None and tuple(history.joint_names) == JOINT_NAMES:
        limits = (REFERENCE.q_lower, REFERENCE.q_upper)
    out.mkdir(parents=True, exist_ok=True)
    files = [history.to_csv(out / "history.csv"), history.to_npz(out / "history.npz")]
    files += plots.save_all(history, out, limits=limits)
    if html is not None:
        files.append(export_html(history, Path(html)))
    summary = history.summary()
    summary["files"] = [str(f) for f in files] + [str(out / "summary.json"), str(out / "summary.txt")]
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str))
    (out / "summary.txt").write_text(history.summary_text() + "\n")
    return summary


def export_html(history: Any, path: Path) -> Path:
    """Standalone meshcat animation of the run (needs :mod:`hybrid5dof.viz`)."""
    try:
        from ..viz import export_html as viz_export
    except ImportError as exc:
        raise InvalidInput(f"--html needs hybrid5dof.viz (its export_html could not be imported: {exc})") from exc
    path.parent.mkdir(parents=True, exist_ok=True)  # an OSError here is reported as "cannot write the outputs"
    return viz_export(history, path)


#: Default integration step [s]; the joint PID's derivative filter (pole ≈ −11197 rad/s) needs less.
DEFAULT_DT = 1e-3
JOINT_PID_DT = 1e-4


def integration_step(dt: float | None, controller: Any, *, integrator: str = "rk4",
                     control_period: float | None = None) -> float:
    """The step [s] to use: ``dt``, or the default for ``controller`` when ``None``.

    A stiff controller (the joint PID, fastest pole ≈ −11197 rad/s) gets :data:`JOINT_PID_DT`
    by default, and a step beyond the integrator's stability bound
    (:func:`hybrid5dof.simulation.max_stable_step`) is refused: it would diverge within a few steps.

    Raises:
        InvalidInput: ``dt`` is too large for the controller's fastest pole.
    """
    from ..simulation import max_stable_step

    limit = max_stable_step(controller, integrator, control_period)
    if dt is None:
        return DEFAULT_DT if limit >= DEFAULT_DT else JOINT_PID_DT
    if dt > limit:
        raise InvalidInput(
            f"--dt {dt:g} s is too large for the {controller.name} (fastest pole ≈ "
            f"−{controller.fastest_rate:.0f} rad/s): use --dt ≤ {limit:.3g} s with --integrator {integrator} "
            f"(default {JOINT_PID_DT:g} s)"
        )
    return dt


def run(args: argparse.Namespace, *, progress: bool) -> Any:
    """Build robot, plant, trajectory and controller from parsed flags and simulate; returns the History.

    The plant is the nominal robot, with ``--mass-error`` applied to its links and, for the
    joint PID, the motor rotors it drives (``IndependentJointPID.plant_params``: reflected
    inertia and damping belong to the plant, without them the motor loop is unstable).
    """
    from ..machines.hybrid5dof.serial import load
    from ..simulation import mass_perturbed, simulate

    robot = load()
    assert robot.params is not None
    traj = build_trajectory(args.trajectory)
    controller_model: Any = robot
    if args.controller_model == "closed-loop":
        from ..machines.hybrid5dof.closed_loop import load_closed_loop

        # the exact machine model (nuts, blocks, sliders) in the serial coordinates
        controller_model = load_closed_loop(robot.params).serial_model()
    controller = build_controller(args.controller, controller_model, traj, args.kp, args.kd)
    dt = integration_step(args.dt, controller, integrator=args.integrator, control_period=args.control_period)
    plant_params = mass_perturbed(robot.params, args.mass_error) if args.mass_error else robot.params
    with_rotors = hasattr(controller, "plant_params")
    if with_rotors:
        plant_params = controller.plant_params(plant_params)
    plant = None if plant_params is robot.params else load(plant_params)
    try:
        history = simulate(
            robot, traj, controller, dt, duration=args.duration, integrator=args.integrator, plant=plant,
            closed_loop=args.closed_loop, control_period=args.control_period,
            allow_limit_violations=args.allow_limit_violations, progress=progress,
        )
    except InfeasibleTrajectory as exc:
        if "--allow-limit-violations" in str(exc):
            raise
        raise InfeasibleTrajectory(f"{str(exc).rstrip()}\n(pass --allow-limit-violations to run it anyway)") from exc
    parts = [f"link masses and inertias ×{1.0 + args.mass_error:g} (controller nominal)"] if args.mass_error else []
    if args.closed_loop:
        parts.append("whole machine with both loops closed (nuts and blocks included)")
    if with_rotors:
        parts.append("motor rotors reflected to the joints (inertia G²J, damping G²b)")
    if parts:
        history.metadata["plant"] = "; ".join(parts)
    history.metadata["controller_model"] = (
        "closed-loop machine (exact)" if args.controller_model == "closed-loop" else "equivalent serial chain"
    )
    return history


def prepare_output_dir(path: str | Path, flag: str = "--out") -> Path:
    """Create the output directory ``path`` before any long computation; returns it.

    Raises:
        InvalidInput: it cannot be created (a file is in the way, no permission...).
    """
    out = Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InvalidInput(f"cannot create the output directory {flag} {str(path)!r}: {exc}") from exc
    return out


def _run(args: argparse.Namespace) -> int:
    prepare_output_dir(args.out)
    history = run(args, progress=not args.no_progress and not args.json)
    try:
        summary = write_outputs(history, Path(args.out), html=args.html)
    except OSError as exc:  # a file where a directory should be, no permission, disk full...
        raise InvalidInput(f"cannot write the outputs (--out {args.out!r}, --html {args.html!r}): {exc}") from exc
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        print(history.summary_text())
        print(f"wrote {len(summary['files'])} files to {args.out}/")
    sys.stdout.flush()
    return 0


def add_simulation_flags(parser: argparse.ArgumentParser) -> None:
    """The flags shared by ``simulate`` (and reused by ``demo``)."""
    parser.add_argument("--dt", type=float, default=None,
                        help="integration step [s] (default 1e-3; 1e-4 for joint-pid, whose filter is stiff)")
    parser.add_argument("--integrator", choices=["rk4", "semi-implicit-euler"], default="rk4")
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s] (default: whole trajectory)")
    parser.add_argument("--mass-error", type=float, default=0.0,
                        help="relative mass/inertia error of the plant, e.g. 0.2 for +20 %% (controller nominal)")
    parser.add_argument("--control-period", type=float, default=None,
                        help="sampled control with zero-order hold every TS s (a multiple of --dt)")
    parser.add_argument("--closed-loop", action="store_true", help="simulate the whole machine with closed loops")
    parser.add_argument("--controller-model", choices=["serial", "closed-loop"], default="serial",
                        help="the model inside a model-based controller: the equivalent serial chain (the "
                             "report's, default) or the exact closed-loop machine")
    parser.add_argument("--kp", type=float, default=None, help="position gain [1/s²] (see docs per controller)")
    parser.add_argument("--kd", type=float, default=None, help="velocity gain [1/s]")
    parser.add_argument("--allow-limit-violations", action="store_true",
                        help="run a trajectory that leaves the joint limits (e.g. the Lissajous)")
    parser.add_argument("--html", default=None, metavar="FILE", help="also write a standalone 3D animation")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def register(subparsers: Any) -> None:
    """Add the ``simulate`` command."""
    parser = subparsers.add_parser("simulate", help="simulate a controller tracking a trajectory")
    parser.add_argument("--trajectory", choices=TRAJECTORIES, default="saddle")
    parser.add_argument("--controller", choices=CONTROLLERS, default="computed-torque")
    parser.add_argument("--out", default="out/simulate", help="output directory (default out/simulate)")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON on stdout")
    add_simulation_flags(parser)
    parser.set_defaults(func=_run)
