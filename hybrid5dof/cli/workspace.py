"""``hybrid5dof workspace``: sample the tool-point workspace, print its bounds and volume, plot it."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

__all__ = ["register", "workspace_summary"]

_MIN_POINTS_PER_VOXEL = 3.0


def workspace_summary(
    *, samples: int | None = None, seed_grid: bool = False, voxel: float = 0.05, seed: int | None = 0,
    out: str | None = None, progress: bool = False, report_grid: bool = False, ranges: str = "spec",
    projections: str | None = None,
) -> dict[str, Any]:
    """Sample the reference robot's workspace and summarise it (SI units).

    Args:
        samples: number of random joint samples (ignored with ``report_grid``).
        seed_grid: deprecated alias of ``report_grid``.
        report_grid: use the report's 100×30×25×10×10 grid instead.
        ranges: joint ranges sampled: ``"spec"`` (SPEC §3) or ``"report"`` (the report's Fig. 5:
            φ1 0–2 m, φ2 ±0.92 rad, φ3 0–0.5 m, φ4, φ5 0–2π).
        projections: PNG path for the four views (3-D, x–y, x–z, y–z; none when ``None``).
        voxel: voxel edge for the volume estimate [m]; it should hold several points on average
            (a ``warning`` entry says when it does not).
        seed: random seed.
        out: PNG path for the plot (none when ``None``).
        progress: show a progress bar.
    """
    from .._checks import as_finite_float
    from .._io import output_file
    from .._memory import check_memory
    from ..errors import InvalidInput
    from ..machines.hybrid5dof.report.ranges import ranges_params
    from ..machines.hybrid5dof.workspace import REPORT_GRID, exact_volume, sample_workspace
    from ..workspace import VOXEL_BYTES_PER_POINT, voxel_count

    report_grid = report_grid or seed_grid
    params = ranges_params(ranges)

    # every flag checked before the sampling, which can take minutes
    if not as_finite_float(voxel, "--voxel") > 0.0:
        raise InvalidInput(f"--voxel must be a positive edge length in m, got {voxel!r}")
    if out is not None:
        if not str(out).lower().endswith(".png"):
            raise InvalidInput(f"--out must be a .png file, got {out!r}")
        output_file(out, "the plot --out")
    if projections is not None:
        if not str(projections).lower().endswith(".png"):
            raise InvalidInput(f"--projections must be a .png file, got {projections!r}")
        output_file(projections, "the plot --projections")
    if not report_grid and samples is not None:
        check_memory(samples * (24 + VOXEL_BYTES_PER_POINT), f"workspace --samples {samples:,}",
                     "use fewer --samples")
    if report_grid:
        cloud = sample_workspace(params, grid=REPORT_GRID, progress=progress)
    else:
        cloud = sample_workspace(params, samples=samples, seed=seed, progress=progress)
    lower, upper = cloud.bounds()
    summary: dict[str, Any] = {
        "sampling": "report grid 100x30x25x10x10" if report_grid else f"{samples} random samples (seed {seed})",
        "ranges": ranges,
        "n_samples": cloud.n_samples,
        "n_points": int(cloud.points.shape[0]),
        "method": cloud.method,
        "bounds_min_m": lower.tolist(),
        "bounds_max_m": upper.tolist(),
        "voxel_m": voxel,
        "plot": None,
    }
    occupied = voxel_count(cloud, voxel)
    summary["volume_m3"] = occupied * voxel**3
    summary["exact_volume_m3"] = exact_volume(params)
    summary["points_per_voxel"] = cloud.points.shape[0] / occupied
    # Fewer than a few points per occupied voxel leaves inner voxels empty: the count is then low.
    summary["warning"] = (
        None
        if summary["points_per_voxel"] >= _MIN_POINTS_PER_VOXEL
        else f"sparse sampling ({summary['points_per_voxel']:.2f} points per occupied voxel): the volume is "
        "under-estimated; use a larger --voxel or more --samples"
    )
    if out is not None:
        from ..workspace_plot import plot_workspace

        summary["plot"] = str(plot_workspace(cloud, out))
    if projections is not None:
        from ..workspace_views import plot_workspace_views

        summary["projections"] = str(plot_workspace_views(cloud, projections))
    return summary


def _run(args: argparse.Namespace) -> int:
    info = workspace_summary(
        samples=args.samples, report_grid=args.report_grid, voxel=args.voxel, seed=args.seed, out=args.out,
        progress=not args.json, ranges=args.ranges, projections=args.projections,
    )
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"workspace of hybrid5dof ({info['ranges']} joint ranges): {info['sampling']} -> {info['n_points']:,} "
          f"tool points ({info['method']})")
    for axis, lo, hi in zip("xyz", info["bounds_min_m"], info["bounds_max_m"], strict=True):
        print(f"  {axis}: [{lo:+.4f}, {hi:+.4f}] m")
    print(
        f"volume ≈ {info['volume_m3']:.4f} m³ (occupied {info['voxel_m']:g} m voxels; "
        f"exact {info['exact_volume_m3']:.4f} m³, the voxels add a boundary layer)"
    )
    if info["warning"]:
        print(f"warning: {info['warning']}")
    if info["plot"]:
        print(f"plot written to {info['plot']}")
    if info.get("projections"):
        print(f"projections written to {info['projections']}")
    return 0


class _DeprecatedReportGrid(argparse.Action):
    """``--seed-grid``: still accepted (it read like ``--seed``), with a warning naming its new spelling."""

    def __call__(self, parser: Any, namespace: argparse.Namespace, values: Any, option_string: Any = None) -> None:
        print("warning: --seed-grid is deprecated (it reads like --seed); use --report-grid", file=sys.stderr)
        setattr(namespace, self.dest, True)


def register(subparsers: Any) -> None:
    """Add the ``workspace`` command."""
    parser = subparsers.add_parser("workspace", help="tool-point workspace: bounds, volume, 3-D plot")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--samples", type=int, default=200_000, help="random joint samples (default 200000)")
    group.add_argument("--report-grid", action="store_true", help="the report's 100x30x25x10x10 joint grid")
    group.add_argument("--seed-grid", action=_DeprecatedReportGrid, nargs=0, dest="report_grid",
                       help="deprecated alias of --report-grid")
    parser.add_argument("--ranges", choices=["spec", "report"], default="spec",
                        help="joint ranges: SPEC's (default) or the report's own (Fig. 5: φ1 0-2 m, φ2 ±0.92 rad, "
                             "φ3 0-0.5 m, φ4, φ5 0-2π)")
    parser.add_argument("--projections", default=None, metavar="PNG",
                        help="also write the four views (3-D, x-y, x-z, y-z) to this PNG file")
    parser.add_argument("--voxel", type=float, default=0.05, help="voxel edge for the volume [m] (default 0.05)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--out", default=None, help="write the 3-D scatter plot to this PNG file")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    parser.set_defaults(func=_run)
