"""``hybrid5dof retime``: the fastest timing of a trajectory's path within every joint and drive limit.

Example::

    hybrid5dof retime --trajectory saddle --json --out out/retime

``--out`` writes ``retimed.npz`` (the timing, :func:`hybrid5dof.retime.load_retimed`), ``retimed.csv``
(t, q, q̇, q̈ every 10 ms) and ``limits.png`` (every ratio of need to limit along the path, and ṡ).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from .._io import writing
from ..errors import InvalidInput
from ..outputs import prepare_output_dir
from ._report import print_report

__all__ = ["plot_limits", "register", "run"]


#: Largest TOPP-RA path grid accepted (1000 is the default; 40 000 took 10 s and 0.4 GB here).
_MAX_GRID = 100_000

def plot_limits(times: Any, profiles: dict[str, Any], retimed: Any, path: Path) -> Path:
    """PNG: the worst ratio of each limit kind along the retimed motion, and the path speed ṡ(s)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6.5))
    for kind, ratios in profiles.items():
        top.plot(times, np.max(ratios, axis=1), lw=1, label=kind.replace("_", " "))
    top.axhline(1.0, color="k", ls="--", lw=1)
    top.set_xlabel("time of the retimed motion [s]")
    top.set_ylabel("need / limit (worst motor or joint)")
    top.set_ylim(0.0, 1.1)
    top.legend(fontsize=8, ncol=3, loc="lower right")
    top.grid(True, alpha=0.3)
    bottom.plot(retimed.grid, retimed.sd, color="tab:purple")
    bottom.axhline(1.0, color="k", ls=":", lw=1, label="original timing")
    bottom.set_xlabel("path parameter s (original time) [s]")
    bottom.set_ylabel("path speed ds/dt")
    bottom.legend(fontsize=8)
    bottom.grid(True, alpha=0.3)
    fig.suptitle(f"{retimed.name}: {retimed.source.duration:.4g} s → {retimed.duration:.4g} s")
    fig.tight_layout()
    try:
        with writing(path, "the retiming plot"):
            fig.savefig(path, dpi=110)
    finally:
        plt.close(fig)
    return path


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Retime ``args.trajectory``; the JSON-able report (and the files with ``--out``)."""
    from ..machines.hybrid5dof.retime import limit_profiles, limit_utilisation, retime_machine
    from ..machines.hybrid5dof.scenarios import build_trajectory
    from ..machines.hybrid5dof.serial import load
    from ..retime import save_retimed

    if not 10 <= args.grid <= _MAX_GRID:  # TOPP-RA's cost and memory grow with the grid (40 000: 10 s, 0.4 GB)
        raise InvalidInput(f"--grid must lie in [10, {_MAX_GRID}] path points, got {args.grid!r}")
    out = None if args.out is None else prepare_output_dir(args.out)
    params = load().params
    assert params is not None
    source = build_trajectory(args.trajectory)
    before = limit_utilisation(source, params, thermal=args.thermal)
    retimed, after = retime_machine(source, params, grid_points=args.grid, thermal=args.thermal)
    report: dict[str, Any] = {
        "trajectory": source.name, "duration_s": retimed.duration, "original_duration_s": source.duration,
        "utilisation": after["worst"], "original_utilisation": before["worst"], "slowdown": after["slowdown"],
        "thermal": bool(args.thermal), "grid_points": args.grid, "limits": after,
    }
    if out is not None:
        times = np.linspace(0.0, retimed.duration, int(np.ceil(retimed.duration / 0.01)) + 1)
        q, qd, qdd = retimed.joint(times)
        header = ",".join(["t [s]"] + [f"{p}_{j}" for p in ("q", "qd", "qdd") for j in ("phi1", "phi2", "phi3",
                                                                                       "phi4", "phi5")])
        np.savetxt(out / "retimed.csv", np.column_stack([times, q, qd, qdd]), delimiter=",", header=header,
                   comments="")
        samples, profiles, _ = limit_profiles(retimed, params)
        files = [save_retimed(out / "retimed.npz", retimed), out / "retimed.csv",
                 plot_limits(samples, profiles, retimed, out / "limits.png")]
        report["files"] = [str(f) for f in files]
    return report


def _run(args: argparse.Namespace) -> int:
    report = run(args)
    text = (f"{report['trajectory']}: {report['original_duration_s']:.4g} s → {report['duration_s']:.4g} s; "
            f"utilisation {report['original_utilisation']:.3f} → {report['utilisation']:.3f}")
    return print_report(report, args.json, text)


def register(subparsers: Any) -> None:
    """Add the ``retime`` command."""
    from ..machines.hybrid5dof.scenarios import TRAJECTORIES

    parser = subparsers.add_parser("retime", help="time-optimal retiming (TOPP-RA) within joint and drive limits")
    parser.add_argument("--trajectory", choices=TRAJECTORIES, default="saddle")
    parser.add_argument("--grid", type=int, default=1000, help="path grid points of the solver (default 1000)")
    parser.add_argument("--thermal", action="store_true",
                        help="limit the currents to the continuous rating (RMS torque within rating too)")
    parser.add_argument("--out", default=None, help="directory for retimed.npz, retimed.csv, limits.png")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.set_defaults(func=_run)
