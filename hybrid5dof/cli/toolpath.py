"""``hybrid5dof toolpath``: run a CAM program (APT CL data or G-code) on the hybrid machine.

Parses the program, places it with ``--part-origin`` (in the program's units), solves the 5-axis
inverse kinematics along it (``--pole-tolerance``: axes passing near vertical are led through it),
reports feasibility (joint ranges, speeds against their ratings, φ4 near the pole), simulates it
under a controller (optionally with a cutting force at the tool) and writes the outputs of
``simulate`` plus the tool-axis error, and an animation with the tool axis.

Example::

    hybrid5dof toolpath examples/toolpaths/dome.apt --part-origin 0,-1000,-1950 --out out/dome \\
        --cutting-force 0,50,-200 --html out/dome/animation.html
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from .._io import output_file
from ..errors import InvalidInput

__all__ = ["build_run", "register", "triple"]


def triple(text: str, flag: str) -> tuple[float, float, float]:
    """``"X,Y,Z"`` as three finite floats.

    Raises:
        InvalidInput: not three comma-separated finite numbers (the flag named).
    """
    parts = text.split(",")
    try:
        values = tuple(float(part) for part in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        example = {"--tool-axis": "0,0,1", "--cutting-force": "0,50,-200"}.get(flag, "0,-1000,-1950")
        raise InvalidInput(f"{flag} needs three comma-separated numbers like {example}, got {text!r}")
    return values[0], values[1], values[2]


def _step(dt: float | None, controller: Any) -> float:
    from ..simulation import max_stable_step

    limit = max_stable_step(controller)
    if dt is None:
        return 1e-3 if limit >= 1e-3 else 1e-4
    if not (math.isfinite(dt) and 0.0 < dt <= limit):
        raise InvalidInput(f"--dt {dt!r} s must be > 0 and ≤ {limit:.3g} s for the {controller.name}")
    return dt


def _check_flags(args: argparse.Namespace) -> None:
    """Refuse bad numeric flags in the user's units, before the program is read.

    Raises:
        InvalidInput: a non-finite ``--part-yaw`` (a cosine of inf would fail without naming it) or a
            ``--rapid-speed`` that is not a finite number > 0 (MotionLimits would name its SI field).
    """
    if not math.isfinite(args.part_yaw):
        raise InvalidInput(f"--part-yaw must be a finite angle in degrees, got {args.part_yaw:g}")
    speed = args.rapid_speed
    if speed is not None and not (math.isfinite(speed) and speed > 0.0):
        valid = "> 0" if speed <= 0.0 else "a finite number > 0"  # NaN fails both comparisons: the second
        raise InvalidInput(f"--rapid-speed must be {valid} (program units per minute), got {speed:g}")


def build_run(args: argparse.Namespace) -> dict[str, Any]:
    """Parse, place, solve and check: returns the pieces of the run (no simulation yet)."""
    from ..control.registry import build_controller
    from ..feasibility import check
    from ..machines.hybrid5dof.serial import load
    from ..machines.hybrid5dof.tool_axis import POLE_AXIS
    from ..machines.hybrid5dof.toolpath_check import pole_report
    from ..machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
    from ..toolpath import APT_SUFFIXES, UNIT_LENGTHS, MotionLimits, PartFrame, parse_gcode, read_apt, snap_to_direction
    from ..toolpath.snap import MAX_TOLERANCE

    _check_flags(args)
    file = Path(args.file)
    if not file.is_file():
        raise InvalidInput(f"program file {str(file)!r} does not exist")
    if file.suffix.lower() in APT_SUFFIXES:
        if args.tool_axis is not None:
            raise InvalidInput("--tool-axis is for 3-axis G-code; an APT program carries its own tool axes")
        program = read_apt(file)
    else:
        ijk = np.array(triple(args.tool_axis, "--tool-axis")) if args.tool_axis else np.array([0.0, 0.0, 1.0])
        program = parse_gcode(file.read_text(), str(file), tool_axis=-ijk)
    scale = UNIT_LENGTHS[program.units]
    yaw = math.radians(args.part_yaw)
    rotation = np.array([[math.cos(yaw), -math.sin(yaw), 0.0], [math.sin(yaw), math.cos(yaw), 0.0], [0, 0, 1.0]])
    frame = PartFrame(np.array(triple(args.part_origin, "--part-origin")) * scale, rotation)
    snapped, programmed = None, len(program.moves)
    if args.pole_tolerance:
        if not (math.isfinite(args.pole_tolerance) and 0.0 < args.pole_tolerance <= math.degrees(MAX_TOLERANCE)):
            raise InvalidInput(f"--pole-tolerance must lie in [0, {math.degrees(MAX_TOLERANCE):.6g}] degrees, "
                               f"got {args.pole_tolerance!r}")
        tolerance = min(math.radians(args.pole_tolerance), MAX_TOLERANCE)  # the bound itself, not 1 ulp over
        snapped = snap_to_direction(program, frame.rotation.T @ POLE_AXIS, tolerance)
        programmed = len(program.moves)
        program = snapped.path
    limits = MotionLimits(**({} if args.rapid_speed is None else {"rapid_speed": args.rapid_speed * scale / 60.0}))
    robot = load()
    trajectory = ToolPathTrajectory(program.timed(frame, limits), robot.params)
    controller = build_controller(args.controller, robot, trajectory.joint(0.0).q, labels={"kp": "--kp", "kd": "--kd"},
                                  kp=args.kp, kd=args.kd)
    dt = _step(args.dt, controller)
    report = check(robot, trajectory, dt=max(dt, 1e-3))
    return {"program": program, "programmed_moves": programmed, "frame": frame, "robot": robot,
            "trajectory": trajectory, "controller": controller,
            "dt": dt, "feasibility": report, "pole": pole_report(trajectory, max(dt, 1e-3)), "snapped": snapped}


def _simulate(run: dict[str, Any], args: argparse.Namespace, progress: bool) -> Any:
    from ..loads import ToolWrench
    from ..machines.hybrid5dof.serial import load
    from ..simulation import simulate

    robot, controller, trajectory, dt = run["robot"], run["controller"], run["trajectory"], run["dt"]
    plant = load(controller.plant_params(robot.params)) if hasattr(controller, "plant_params") else None
    load_model = None
    if args.cutting_force is not None:
        load_model = ToolWrench(plant or robot, triple(args.cutting_force, "--cutting-force"), frame=args.force_frame,
                                spindle_hz=args.spindle_hz, teeth=args.teeth, ripple=args.ripple)
    run["load"] = load_model
    duration = math.ceil(trajectory.duration / dt - 1e-9) * dt  # the path holds its end after it
    return simulate(robot, trajectory, controller, dt, duration=duration, plant=plant, disturbance=load_model,
                    allow_limit_violations=args.allow_limit_violations, progress=progress)


def _summary(run: dict[str, Any], history: Any, args: argparse.Namespace) -> tuple[dict[str, Any], list[str]]:
    from ..toolpath import tool_axis_error

    program, frame = run["program"], run["frame"]
    axis_error = tool_axis_error(history, run["trajectory"])
    extra = {
        "program": {"file": str(args.file), "name": program.name, "units": program.units,
                    "moves": run.get("programmed_moves", len(program.moves)), "moves_run": len(program.moves),
                    "notes": list(program.notes), "part_origin_m": frame.origin.tolist(),
                    "dwells_inserted": {str(k): v for k, v in run["trajectory"].dwells.items()}},
        "rms_tool_axis_error_rad": float(np.sqrt(np.mean(axis_error**2))),
        "max_tool_axis_error_rad": float(np.max(axis_error)),
        "feasibility": run["feasibility"].to_dict(),
        "pole": run["pole"].to_dict(),
        "cutting_load": None if run.get("load") is None else run["load"].describe(),
        "pole_tolerance": None if run.get("snapped") is None else {
            "tolerance_deg": args.pole_tolerance, "axes_led_onto_the_pole": run["snapped"].snapped,
            "moves_split": run["snapped"].splits, "largest_axis_change_rad": run["snapped"].largest_change},
    }
    lines = [f"program {program.name!r} ({args.file}): {extra['program']['moves']} moves, units {program.units}, "
             f"part origin {np.round(frame.origin, 6).tolist()} m, {run['trajectory'].duration:.4g} s",
             f"tool axis error RMS / max: {extra['rms_tool_axis_error_rad'] * 1e3:.4g} / "
             f"{extra['max_tool_axis_error_rad'] * 1e3:.4g} mrad", run["pole"].message()]
    if run.get("load") is not None:
        lines.append(f"cutting load {run['load'].describe()}")
    if run.get("snapped") is not None:
        lines.append(program.notes[-1])  # what the pole tolerance changed
    return extra, lines


def _run(args: argparse.Namespace) -> int:
    from ..outputs import prepare_output_dir, write_outputs

    out = prepare_output_dir(args.out)
    if args.html is not None:
        output_file(args.html, "the animation --html")  # before the run: its directory must exist
    run = build_run(args)
    if not args.json:
        print(run["feasibility"].summary())
        print(run["pole"].message())
    history = _simulate(run, args, progress=not args.no_progress and not args.json)
    extra, lines = _summary(run, history, args)
    writer = None
    if args.html is not None:
        from ..viz.toolpath import export_toolpath_html

        writer = partial(export_toolpath_html, trajectory=run["trajectory"])
    summary = write_outputs(history, out, html=args.html, extra=extra, notes=lines, html_writer=writer)
    text = history.summary_text() + "\n" + "\n".join(lines) + "\n"
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        print(text, end="")
        print(f"wrote {len(summary['files'])} files to {args.out}/")
    sys.stdout.flush()
    return 0


def register(subparsers: Any) -> None:
    """Add the ``toolpath`` command."""
    from ..control.registry import controller_names

    parser = subparsers.add_parser("toolpath", help="run an APT CL or G-code program on the machine")
    parser.add_argument("file", help="the program: .apt/.cl/.cls (APT CL data) or anything else (G-code)")
    parser.add_argument("--part-origin", required=True, metavar="X,Y,Z",
                        help="the part frame's origin in the robot base frame, in the program's units")
    parser.add_argument("--part-yaw", type=float, default=0.0, metavar="DEG",
                        help="part frame turned about the vertical [deg] (default 0: axes parallel to the base)")
    parser.add_argument("--tool-axis", default=None, metavar="I,J,K",
                        help="G-code only: the fixed tool axis, APT convention (tip towards spindle), default 0,0,1")
    parser.add_argument("--rapid-speed", type=float, default=None, metavar="F",
                        help="speed of RAPID/G0 moves in program units per minute (default 15000 mm/min)")
    parser.add_argument("--pole-tolerance", type=float, default=0.0, metavar="DEG",
                        help="lead tool axes passing within DEG of vertical through it (default 0: exact program)")
    parser.add_argument("--controller", choices=controller_names(), default="computed-torque")
    parser.add_argument("--kp", type=float, default=None, help="position gain (see hybrid5dof simulate --help)")
    parser.add_argument("--kd", type=float, default=None, help="velocity gain")
    parser.add_argument("--dt", type=float, default=None, help="integration step [s] (default 1e-3; 1e-4 if stiff)")
    parser.add_argument("--cutting-force", default=None, metavar="FX,FY,FZ",
                        help="force on the tool [N], tool frame (z along the tool axis) unless --force-frame base")
    parser.add_argument("--force-frame", choices=["tool", "base"], default="tool")
    parser.add_argument("--spindle-hz", type=float, default=0.0, help="spindle frequency [Hz]: the cross force turns")
    parser.add_argument("--teeth", type=int, default=1, help="cutting edges (tooth-passing ripple)")
    parser.add_argument("--ripple", type=float, default=0.0, help="relative tooth-passing ripple in [0, 1]")
    parser.add_argument("--allow-limit-violations", action="store_true", help="run a path that leaves the limits")
    parser.add_argument("--out", default="out/toolpath", help="output directory (default out/toolpath)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    parser.add_argument("--html", default=None, metavar="FILE", help="also write the animation with the tool axis")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=_run)
