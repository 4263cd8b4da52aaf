"""``hybrid5dof study``: Monte-Carlo robustness and design/gain sweeps, locally or on a Dask cluster.

Examples::

    hybrid5dof study monte-carlo --samples 200 --mass-error 0.2 --seed 1 --controller computed-torque \\
        --controller sliding-mode --duration 3 --out mc.parquet --plot mc.png
    hybrid5dof study sweep --param L1=0.40,0.45,0.50 --param kp=16,25,36 --out sweep.csv --plot sweep.png
    hybrid5dof study sweep --param L3=0.38:0.46:5 --dask 2            # an embedded LocalCluster
    hybrid5dof study monte-carlo --samples 1000 --scheduler tcp://head:8786 --out mc.parquet

Running the same command again on the same ``--out`` computes only the missing points.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import numpy as np

from .._io import output_dir, output_file
from ..errors import InvalidInput

__all__ = ["parse_param", "register", "summarise"]


def parse_param(text: str) -> tuple[str, list[float]]:
    """``NAME=v1,v2,…`` or ``NAME=start:stop:count`` (inclusive linspace) → ``(name, values)`` (SI).

    Raises:
        InvalidInput: no ``=``, an empty name, a value that is not a number, a count < 1.
    """
    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or not name or not values.strip():
        raise InvalidInput(f"--param {text!r} must be NAME=v1,v2,... or NAME=start:stop:count, e.g. L1=0.40,0.45,0.50")
    try:
        if ":" in values:
            start, stop, count = values.split(":")
            n = int(count)
            if n < 1:
                raise ValueError(f"count {count!r} < 1")
            return name, [float(v) for v in np.linspace(float(start), float(stop), n)]
        return name, [float(v) for v in values.split(",")]
    except ValueError as exc:
        raise InvalidInput(f"--param {text!r}: the values must be numbers (v1,v2,... or start:stop:count): "
                           f"{exc}") from exc


def _executor(args: argparse.Namespace) -> tuple[Any, int | None]:
    if args.scheduler is not None and args.dask is not None:
        raise InvalidInput("give --dask [N] (an embedded cluster) or --scheduler ADDRESS (yours), not both")
    if args.scheduler is not None:
        return args.scheduler, None
    if args.dask is not None:
        if args.dask < 0:
            raise InvalidInput(f"--dask N needs N ≥ 1 workers (or no N for one per CPU), got {args.dask}")
        return "dask", args.dask or None
    return ("serial" if args.workers == 1 else None), args.workers


def _check_out(args: argparse.Namespace) -> None:
    for flag, value, suffixes in (("--out", args.out, (".parquet", ".pq", ".csv")), ("--plot", args.plot, (".png",))):
        if value is not None and not value.lower().endswith(suffixes):
            raise InvalidInput(f"{flag} {value!r} must end in {' or '.join(suffixes)}")
    # the output rule (hybrid5dof._io), before any point runs: a CSV file or a PNG goes into an existing
    # directory; a Parquet dataset is a directory, created with its parents
    if args.out is not None:
        if args.out.lower().endswith(".csv"):
            output_file(args.out, "the results --out")
        else:
            output_dir(args.out, "the results dataset --out")
    if args.plot is not None:
        output_file(args.plot, "the plot --plot")


def _mm(value: float) -> str:
    return f"{value * 1e3:.4g}"


def summarise(frame: Any, elapsed: float, *, by_input: list[str] | None = None) -> dict[str, Any]:
    """Counts, the tool-error distribution per controller [m], the errors met, and the best sweep point."""
    ok = frame[frame["error"] == ""]
    summary: dict[str, Any] = {"points": len(frame), "ran": len(ok), "failed": len(frame) - len(ok),
                               "elapsed_s": elapsed, "errors": {}}
    for message, count in frame.loc[frame["error"] != "", "error"].str.slice(0, 160).value_counts().items():
        summary["errors"][str(message)] = int(count)
    per: dict[str, Any] = {}
    for controller, group in ok.groupby("controller", sort=False):
        error = group["max_tool_error_m"].to_numpy(dtype=float)
        entry = {"points": len(group), "max_tool_error_m": {
            "median": float(np.median(error)), "p95": float(np.percentile(error, 95)), "max": float(error.max())},
            "rms_tool_error_m_median": float(np.median(group["rms_tool_error_m"].to_numpy(dtype=float))),
            "peak_screw_force_N_max": float(np.nanmax(group["peak_screw_force_N"].to_numpy(dtype=float)))}
        if by_input:  # the grid point whose worst sample is the smallest
            worst = group.groupby(by_input)["max_tool_error_m"].max()
            best = worst.idxmin()
            values = best if isinstance(best, tuple) else (best,)
            entry["best"] = {**{name: float(v) for name, v in zip(by_input, values, strict=True)},
                             "max_tool_error_m": float(worst.min())}
        per[str(controller)] = entry
    summary["controllers"] = per
    return summary


def _print_summary(summary: dict[str, Any]) -> None:
    rate = summary["points"] / summary["elapsed_s"] if summary["elapsed_s"] > 0 else float("inf")
    print(f"{summary['points']} points: {summary['ran']} ran, {summary['failed']} failed "
          f"({summary['elapsed_s']:.1f} s, {rate:.3g} points/s including points already in --out)")
    for name, entry in summary["controllers"].items():
        err = entry["max_tool_error_m"]
        print(f"  {name}: max tool error median {_mm(err['median'])} mm, p95 {_mm(err['p95'])} mm, "
              f"max {_mm(err['max'])} mm; RMS median {_mm(entry['rms_tool_error_m_median'])} mm; "
              f"peak screw force {entry['peak_screw_force_N_max']:.4g} N")
        if "best" in entry:
            best = ", ".join(f"{k}={v:.4g}" for k, v in entry["best"].items() if k != "max_tool_error_m")
            print(f"    best: {best} (max tool error {_mm(entry['best']['max_tool_error_m'])} mm)")
    for message, count in summary["errors"].items():
        print(f"  {count} × {message}")


def _finish(args: argparse.Namespace, frame: Any, start: float, *, inputs: list[str] | None,
            metric: str = "max_tool_error_m") -> int:
    summary = summarise(frame, time.perf_counter() - start, by_input=inputs)
    if args.plot is not None:
        from ..studies import plots

        if summary["ran"] == 0:
            print("no point ran: no plot", file=sys.stderr)
        elif inputs is None:
            plots.plot_histograms(frame, ["max_tool_error_m", "rms_tool_error_m"], args.plot, by="controller",
                                  scale=1e3, unit="mm")
        else:
            in_mm = metric.endswith("_m")  # lengths drawn in mm
            plots.plot_sweep(frame, inputs, metric, args.plot, by="controller", scale=1e3 if in_mm else 1.0,
                             unit="mm" if in_mm else "")
        summary["plot"] = args.plot
    summary["out"] = args.out
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_summary(summary)
        if args.out:
            print(f"rows in {args.out}")
        if args.plot:
            print(f"plot in {args.plot}")
    return 0


def _common(args: argparse.Namespace) -> dict[str, Any]:
    _check_out(args)
    executor, workers = _executor(args)
    return {"controllers": args.controller or ["computed-torque"], "trajectory": args.trajectory,
            "duration": args.duration, "dt": args.dt, "closed_loop": args.closed_loop, "executor": executor,
            "workers": workers, "chunk_size": args.chunk_size, "out": args.out,
            "progress": not (args.no_progress or args.json)}


def _run_monte_carlo(args: argparse.Namespace) -> int:
    from ..machines.hybrid5dof.studies import monte_carlo

    options = _common(args)
    gains = {k: v for k, v in (("kp", args.kp), ("kd", args.kd)) if v is not None}
    start = time.perf_counter()
    frame = monte_carlo(args.samples, gains=gains, **_plant_error_options(args), **options)
    return _finish(args, frame, start, inputs=None)


def _run_sweep(args: argparse.Namespace) -> int:
    from ..machines.hybrid5dof.studies import sweep

    if not args.param:
        raise InvalidInput("study sweep needs at least one --param NAME=v1,v2,...")
    grid: dict[str, list[float]] = {}
    for text in args.param:
        name, values = parse_param(text)
        if name in grid:
            raise InvalidInput(f"--param {name} is given twice")
        grid[name] = values
    options = _common(args)
    start = time.perf_counter()
    frame = sweep(grid, samples=args.samples, **_plant_error_options(args), **options)
    varied = [name for name, values in grid.items() if len(values) > 1] or list(grid)
    return _finish(args, frame, start, inputs=varied, metric=args.metric)


def _add_plant_errors(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--mass-error", type=float, default=0.0, help="per-link relative mass/inertia error bound")
    parser.add_argument("--com-error", type=float, default=0.0, help="per-link COM offset bound per axis [m]")
    parser.add_argument("--friction-error", type=float, default=0.0,
                        help="added viscous friction bound per joint [N·s/m or N·m·s/rad]")
    parser.add_argument("--nut-mass-error", type=float, default=0.0, help="relative nut-and-block mass error bound")
    parser.add_argument("--seed", type=int, default=0, help="the study's seed (each plant derives its own)")


def _plant_error_options(args: argparse.Namespace) -> dict[str, Any]:
    return {"mass_error": args.mass_error, "com_error": args.com_error, "friction_error": args.friction_error,
            "nut_mass_error": args.nut_mass_error, "seed": args.seed}


def _add_common(parser: argparse.ArgumentParser, controllers: list[str]) -> None:
    parser.add_argument("--controller", action="append", choices=controllers, default=None,
                        help="controller (repeat for several; default computed-torque)")
    parser.add_argument("--trajectory", choices=["saddle", "lissajous"], default="saddle")
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s] (default: whole path)")
    parser.add_argument("--dt", type=float, default=None, help="step [s] (default 1e-3; 1e-4 for joint-pid)")
    parser.add_argument("--closed-loop", action="store_true", help="simulate the whole machine with closed loops")
    parser.add_argument("--out", default=None, metavar="FILE",
                        help="rows as they arrive: FILE.parquet (a dataset directory) or FILE.csv; rerun to resume")
    parser.add_argument("--plot", default=None, metavar="FILE.png", help="draw the result")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--dask", type=int, nargs="?", const=0, default=None, metavar="N_WORKERS",
                       help="run on an embedded Dask LocalCluster (N workers; default one per CPU)")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run on your Dask cluster, e.g. tcp://head:8786")
    parser.add_argument("--workers", type=int, default=None,
                        help="local process-pool size (default: all CPUs; 1 runs in this process)")
    parser.add_argument("--chunk-size", type=int, default=None, help="points per task (default: ≈ 4 tasks/worker)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def register(subparsers: Any) -> None:
    """Add the ``study`` command (``monte-carlo``, ``sweep``)."""
    try:
        from ..control.registry import controller_names

        controllers = controller_names()
    except ImportError:
        controllers = ["computed-torque", "pd-gravity", "sliding-mode", "joint-pid"]
    parser = subparsers.add_parser("study", help="Monte-Carlo robustness and design/gain sweeps (local or Dask)")
    kinds = parser.add_subparsers(dest="study", metavar="KIND", required=True)
    mc = kinds.add_parser("monte-carlo", help="perturbed plants × controllers: robustness to model error")
    mc.add_argument("--samples", type=int, required=True, help="plants per controller")
    _add_plant_errors(mc)
    mc.add_argument("--kp", type=float, default=None, help="position gain [1/s²] for every controller")
    mc.add_argument("--kd", type=float, default=None, help="velocity gain [1/s] for every controller")
    _add_common(mc, controllers)
    mc.set_defaults(func=_run_monte_carlo)
    sw = kinds.add_parser("sweep", help="a grid of design parameters and gains × controllers")
    sw.add_argument("--param", action="append", default=[], metavar="NAME=VALUES",
                    help="NAME=v1,v2,... or NAME=start:stop:count (SI); NAME is a design parameter (L0, L1, L3, "
                         "phi1_max, screw_stroke_max, mass_scale, link_mass_2, ...) or a gain (kp, kd); repeat")
    sw.add_argument("--samples", type=int, default=None,
                    help="perturbed plants per grid point (default: none, the design itself is the plant)")
    _add_plant_errors(sw)
    sw.add_argument("--metric", default="max_tool_error_m", help="column drawn by --plot (default max_tool_error_m)")
    _add_common(sw, controllers)
    sw.set_defaults(func=_run_sweep)
