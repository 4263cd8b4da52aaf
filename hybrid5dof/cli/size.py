"""``hybrid5dof size``: what each drive must deliver along a trajectory, against its rating.

Example::

    hybrid5dof size --trajectory saddle --json
    hybrid5dof size --trajectory saddle --retime --out out/size   # the retimed saddle
"""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import InvalidInput
from ..outputs import prepare_output_dir
from ._report import print_report

__all__ = ["register", "run"]


_MIN_SAMPLES = 100


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Size the drives for ``args.trajectory`` (retimed first with ``--retime``); write the PNG to ``--out``."""
    from ..machines.hybrid5dof.scenarios import build_trajectory
    from ..machines.hybrid5dof.serial import load
    from ..machines.hybrid5dof.sizing import plot_torque_speed, size

    if not args.dt > 0.0:
        raise InvalidInput(f"--dt must be > 0 s, got {args.dt!r}")
    params = load().params
    assert params is not None
    trajectory = build_trajectory(args.trajectory)
    if args.retime:
        from ..machines.hybrid5dof.retime import retime_machine

        trajectory, _ = retime_machine(trajectory, params)
    if trajectory.duration / args.dt < _MIN_SAMPLES:  # peaks and RMS of a handful of samples are not the path's
        raise InvalidInput(f"--dt {args.dt:g} s leaves {int(trajectory.duration / args.dt) + 1} samples of the "
                           f"{trajectory.duration:g} s trajectory; sizing needs ≥ {_MIN_SAMPLES} "
                           f"(--dt ≤ {trajectory.duration / _MIN_SAMPLES:.3g} s)")
    report, loads = size(trajectory, params, dt=args.dt)
    if args.out is not None:
        out = prepare_output_dir(args.out)
        png = plot_torque_speed(loads, params, out / "torque_speed.png",
                                title=f"{trajectory.name}: torque–speed needs against each drive")
        report["files"] = [str(png)]
    return report


def _run(args: argparse.Namespace) -> int:
    from ..machines.hybrid5dof.sizing import sizing_text

    report = run(args)
    return print_report(report, args.json, sizing_text(report))


def register(subparsers: Any) -> None:
    """Add the ``size`` command."""
    from ..machines.hybrid5dof.scenarios import TRAJECTORIES

    parser = subparsers.add_parser("size", help="drive sizing: peak/RMS loads, speeds, power, energy, utilisation")
    parser.add_argument("--trajectory", choices=TRAJECTORIES, default="saddle")
    parser.add_argument("--retime", action="store_true", help="size the time-optimally retimed trajectory")
    parser.add_argument("--dt", type=float, default=0.01, help="sample step [s] (default 0.01)")
    parser.add_argument("--out", default=None, help="directory for torque_speed.png (none by default)")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.set_defaults(func=_run)
