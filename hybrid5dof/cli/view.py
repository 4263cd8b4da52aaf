"""``hybrid5dof view``: the whole machine in a live meshcat viewer (works without a display).

Starts a meshcat server (or joins one with ``--zmq-url``), prints the URL to open in a
browser and shows the machine at ``--q`` or animates a reference trajectory's joint
motion (``--trajectory saddle``). When it started the server it keeps serving until
Ctrl+C (``--once`` sends the scene and exits); a joined server keeps the scene.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from ..machines.hybrid5dof.scenarios import TRAJECTORIES, build_trajectory

__all__ = ["TRAJECTORIES", "register", "run"]


def _outside_limits(q: np.ndarray) -> str | None:
    """A note naming the joints of ``q`` outside the reference limits, or ``None``."""
    from ..machines.hybrid5dof.params import JOINT_NAMES, REFERENCE

    lower, upper = np.array(REFERENCE.q_lower), np.array(REFERENCE.q_upper)
    bad = [f"{name} = {value:.4g} not in [{lo:.4g}, {hi:.4g}]"
           for name, value, lo, hi in zip(JOINT_NAMES, q, lower, upper, strict=True) if not lo <= value <= hi]
    return "note: outside the joint limits: " + "; ".join(bad) if bad else None


def _check_arguments(args: argparse.Namespace) -> None:
    """Refuse bad values before a server is started (InvalidInput names the flag and the range)."""
    from ..errors import InvalidInput
    from ..machines.hybrid5dof.hooks import tree_configuration

    if not (np.isfinite(args.fps) and args.fps > 0.0):
        raise InvalidInput(f"--fps must be a positive number of frames per second, got {args.fps!r}")
    if not (np.isfinite(args.timeout) and args.timeout > 0.0):
        raise InvalidInput(f"--timeout must be a positive number of seconds, got {args.timeout!r}")
    from ..viz.live import check_port

    check_port(args.port, "--port")
    if args.trajectory is None:
        tree_configuration(args.q)  # finite, and the parallel loop can close (|phi2| < 90°)


def run(args: argparse.Namespace) -> int:
    """Run the command for parsed arguments (see :func:`register`); returns the exit code."""
    from ..viz.live import LiveViewer

    _check_arguments(args)
    with LiveViewer(zmq_url=args.zmq_url, port=args.port, timeout=args.timeout, host=args.host) as viewer:
        print(f"meshcat viewer: {viewer.url}", flush=True)
        if args.trajectory is None:
            q = np.array(args.q, dtype=float)
            viewer.show(q)
            print(f"showing the machine at q = {np.array2string(q, precision=4)}", flush=True)
            note = _outside_limits(q)
            if note:
                print(note, flush=True)
        else:
            path = build_trajectory(args.trajectory)
            t = path.times(1.0 / args.fps)
            viewer.play(t, path.joint(t).q, fps=args.fps)
            if hasattr(path, "task"):
                viewer.scene.add_path("reference", path.task(t).p, 0x1060D0)
            print(f"animating {args.trajectory} ({t[-1]:g} s); use Animations > play in the viewer", flush=True)
        if viewer.server is not None and not args.once:
            print("serving; press Ctrl+C to stop", flush=True)
            try:
                while viewer.server.process.poll() is None:
                    time.sleep(0.5)
            except KeyboardInterrupt:
                pass
    return 0


def register(subparsers: Any) -> None:
    """Add the ``view`` command."""
    parser = subparsers.add_parser("view", help="show the machine in a live meshcat viewer")
    parser.add_argument("--trajectory", choices=TRAJECTORIES, default=None, help="animate this reference trajectory")
    parser.add_argument("--q", nargs=5, type=float, default=[0.6, 0.3, 0.6, 0.0, 0.0], metavar="Q",
                        help="configuration to show: φ1 φ2 φ3 φ4 φ5 (m, rad)")
    parser.add_argument("--zmq-url", default=None, help="join the meshcat server at this ZeroMQ URL")
    parser.add_argument("--port", type=int, default=None, help="web port 1..65535 of the server started here")
    parser.add_argument("--host", default="127.0.0.1",
                        help="interface the server started here listens on (default 127.0.0.1; 0.0.0.0 for all)")
    parser.add_argument("--fps", type=float, default=30.0, help="animation frame rate [1/s]")
    parser.add_argument("--timeout", type=float, default=5.0, help="seconds allowed to reach the server")
    parser.add_argument("--once", action="store_true", help="send the scene and exit (do not keep serving)")
    parser.set_defaults(func=run)
