"""``hybrid5dof demo``: the report's headline scenario in one command.

The saddle path (SPEC §5) tracked by computed torque (Kp = 25, Kd = 10) on the exact model,
RK4 at 1 kHz. Writes the CSV/NPZ history, the figures, the summary and, when
:mod:`hybrid5dof.viz` is available, a standalone ``animation.html``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

__all__ = ["register", "run_demo"]


def run_demo(out_dir: str | Path, *, progress: bool = True) -> tuple[Any, dict[str, Any], str | None]:
    """Run the scenario and write every output into ``out_dir``.

    Returns:
        ``(history, summary, note)``; ``note`` explains a skipped animation (else ``None``).
    """
    from .. import control, trajectory
    from ..errors import Hybrid5dofError
    from ..machines.hybrid5dof.serial import load
    from ..outputs import export_html, write_outputs
    from ..simulation import simulate

    robot = load()
    # the compiled loop where it supports the run (it does here); Pinocchio stays the reference path
    history = simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 1e-3, progress=progress,
                       backend="auto")
    out = Path(out_dir)
    summary = write_outputs(history, out)
    note = None
    try:
        summary["files"].append(str(export_html(history, out / "animation.html")))
    except (Hybrid5dofError, ImportError, OSError) as exc:  # the animation is a bonus, never a failure
        note = f"animation.html skipped: {exc}"
    return history, summary, note


def _run(args: argparse.Namespace) -> int:
    from ..outputs import prepare_output_dir

    start = time.perf_counter()
    prepare_output_dir(args.out)
    history, summary, note = run_demo(args.out, progress=not args.no_progress)
    print("hybrid5dof demo: saddle path, computed torque (Kp = 25, Kd = 10), RK4 at 1 kHz")
    print(history.summary_text())
    speed = history.metadata["real_time_factor"]
    backend = history.metadata.get("backend", "pinocchio")
    # a fresh process's compiled run includes loading (or, the first time, compiling) its kernels
    print(f"done in {time.perf_counter() - start:.1f} s (simulation {speed:.1f}× real time, {backend} backend)")
    print(f"outputs in {args.out}/:")
    for path in summary["files"]:
        print(f"  {path}")
    if note:
        print(note)
    return 0


def register(subparsers: Any) -> None:
    """Add the ``demo`` command."""
    parser = subparsers.add_parser("demo", help="the headline scenario: saddle path under computed torque")
    parser.add_argument("--out", default="out/demo", help="output directory (default out/demo)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=_run)
