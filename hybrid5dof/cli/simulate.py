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

from .._io import output_file
from ..errors import InfeasibleTrajectory, InvalidInput, SimulationDiverged
from ..machines.hybrid5dof.scenarios import TRAJECTORIES, build_trajectory
from ..outputs import export_html, prepare_output_dir, write_outputs

__all__ = [
    "DEFAULT_DT",
    "GAIN_FLAGS",
    "JOINT_PID_DT",
    "TRAJECTORIES",
    "build_controller",
    "build_trajectory",
    "controller_help",
    "export_html",
    "integration_step",
    "prepare_output_dir",
    "register",
    "run",
    "write_outputs",
]

#: How the CLI's gain flags are named in messages (the registry's options kp, kd).
GAIN_FLAGS = {"kp": "--kp", "kd": "--kd"}


def build_controller(name: str, robot: Any, traj: Any, kp: float | None = None, kd: float | None = None) -> Any:
    """The controller registered as ``name`` (:mod:`hybrid5dof.control.registry`) on ``robot``.

    ``kp``, ``kd`` are the ``--kp``/``--kd`` values (``None``: not given); each registry entry
    says how it turns them into gains (``--help``), and refuses a flag it does not use or a
    value that is not a finite number > 0, naming the flag and the value typed. ``traj`` gives
    the start configuration (for gains scaled by the inertia there).
    """
    from ..control.registry import build_controller as build

    return build(name, robot, np.asarray(traj.joint(0.0).q, dtype=float), labels=GAIN_FLAGS, kp=kp, kd=kd)


def controller_help() -> str:
    """``--controller``'s help: every registered controller with its gain policy."""
    from ..control.registry import controller_entry, controller_names

    lines = [f"{name}: {controller_entry(name).gain_policy}" for name in controller_names()]
    return ("controller, with how it reads --kp/--kd: " + "; ".join(lines)).replace("%", "%%")  # argparse format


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
    from ..machines.hybrid5dof import mass_perturbed
    from ..machines.hybrid5dof.serial import load
    from ..simulation import simulate

    robot = load()
    assert robot.params is not None
    traj = build_trajectory(args.trajectory)
    if getattr(args, "retime", False):  # the fastest timing of the path within the joint and drive limits
        from ..machines.hybrid5dof.retime import retime_machine

        traj = retime_machine(traj, robot.params)[0]
    drives = bool(getattr(args, "drives", False)) or args.controller == "actuator-pid"
    if drives:
        from ..machines.hybrid5dof import drive_control

        drive_control.check_closed_loop(args.closed_loop)
    # with the drives, the machine (and a model-based controller's model) carries their reflected inertia
    controller_model: Any = drive_control.drive_plant(robot.params) if drives else robot
    if args.controller_model == "closed-loop" or drives:  # the serial chain has no screws for the drives' rotors
        from ..machines.hybrid5dof.closed_loop import load_closed_loop

        # the exact machine model (nuts, blocks, sliders) in the serial coordinates
        controller_model = load_closed_loop(controller_model.params).serial_model()
    controller = build_controller(args.controller, controller_model, traj, args.kp, args.kd)
    if drives and args.controller != "actuator-pid":  # its efforts become current commands of the drives
        controller = drive_control.through_drives(controller, robot.params)
    dt = integration_step(args.dt, controller, integrator=args.integrator, control_period=args.control_period)
    plant_params = mass_perturbed(robot.params, args.mass_error) if args.mass_error else robot.params
    with_rotors = hasattr(controller, "plant_params")
    if with_rotors:
        plant_params = controller.plant_params(plant_params)
    if drives:
        plant_params = drive_control.drive_plant_params(plant_params)
    plant = None if plant_params is robot.params else load(plant_params)
    try:
        history = simulate(
            robot, traj, controller, dt, duration=args.duration, integrator=args.integrator, plant=plant,
            closed_loop=args.closed_loop, control_period=args.control_period,
            allow_limit_violations=args.allow_limit_violations, progress=progress,
            initial_offset=getattr(args, "initial_offset", None), backend=getattr(args, "backend", "pinocchio"),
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
    if drives:
        drive_control.record_drives(history, controller)
        parts.append("the five drives (rotor and screw inertia reflected to X1, X2, φ3, φ4, φ5; amplifier limits)")
    if parts:
        history.metadata["plant"] = "; ".join(parts)
    if args.mass_error:
        history.metadata["mass_error"] = float(args.mass_error)  # named in the figure titles
    history.metadata["controller_model"] = (
        "closed-loop machine (exact)" if args.controller_model == "closed-loop" or drives else "equivalent serial chain"
    )
    return history


def _run(args: argparse.Namespace) -> int:
    prepare_output_dir(args.out)
    if args.html is not None:
        output_file(args.html, "the animation --html")  # before the run: its directory must exist
    try:
        history = run(args, progress=not args.no_progress and not args.json)
    except SimulationDiverged as exc:  # the run up to the divergence is not lost: write it, then report
        partial = exc.history
        if partial is None or partial.n_steps < 1:
            raise
        write_outputs(partial, Path(args.out))
        raise SimulationDiverged(f"{exc}. Its first {partial.n_steps + 1} samples (t = 0 to "
                                 f"{partial.t[-1]:.6g} s) are written to {args.out}/") from exc
    # the drives' peaks, limits and saturated time, one entry per motor
    extra = {"actuators": history.metadata["actuators"]} if "actuators" in history.metadata else None
    try:
        summary = write_outputs(history, Path(args.out), html=args.html, extra=extra)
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
    parser.add_argument("--kp", type=float, default=None,
                        help="position gain [1/s²]; how each controller uses it: see --controller")
    parser.add_argument("--kd", type=float, default=None, help="velocity gain [1/s]; see --controller")
    parser.add_argument("--allow-limit-violations", action="store_true",
                        help="run a trajectory that leaves the joint limits (e.g. the Lissajous)")
    parser.add_argument("--html", default=None, metavar="FILE", help="also write a standalone 3D animation")
    parser.add_argument("--drives", action="store_true",
                        help="drive the real motors (X1, X2, φ3..5) through their current loops and amplifier "
                             "limits (needs --closed-loop; implied by --controller actuator-pid)")
    parser.add_argument("--retime", action="store_true",
                        help="first retime the trajectory to the fastest timing within the joint and drive limits")
    parser.add_argument("--initial-offset", type=initial_offset, default=None, metavar="DQ1,..,DQ5",
                        help="start off the path by this joint offset, SI (m for φ1, φ3; rad for φ2, φ4, φ5), "
                             "added to the reference's q(0), e.g. 0.05,0.1,0.05,0.2,0.2 or -0.05,0,0,0,0")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--backend", choices=["pinocchio", "compiled", "auto"], default="pinocchio",
                        help="simulation loop: Pinocchio (reference), the compiled numba kernel (refused for what it "
                             "does not support), or auto (compiled when supported)")


def initial_offset(text: str) -> list[float]:
    """``--initial-offset``'s value: comma-separated finite numbers (SI, m or rad per joint)."""
    import math

    try:
        values = [float(part) for part in text.split(",")]
    except ValueError:
        values = []
    if not values or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected comma-separated finite numbers (m or rad), got {text!r}")
    return values


def register(subparsers: Any) -> None:
    """Add the ``simulate`` command."""
    parser = subparsers.add_parser("simulate", help="simulate a controller tracking a trajectory")
    parser.add_argument("--trajectory", choices=TRAJECTORIES, default="saddle")
    from ..control.registry import controller_names
    from ..machines.hybrid5dof import drive_control  # noqa: F401 - registers "actuator-pid"

    parser.add_argument("--controller", choices=controller_names(), default="computed-torque", help=controller_help())
    parser.add_argument("--out", default="out/simulate", help="output directory (default out/simulate)")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON on stdout")
    add_simulation_flags(parser)
    parser.set_defaults(func=_run)
