"""``hybrid5dof workspace``: sample the tool-point workspace, print its bounds and volume, plot it."""

from __future__ import annotations

import argparse
import json
from typing import Any

__all__ = ["register", "workspace_summary"]

_MIN_POINTS_PER_VOXEL = 3.0


def workspace_summary(
    *, samples: int | None = None, seed_grid: bool = False, voxel: float = 0.05, seed: int | None = 0,
    out: str | None = None, progress: bool = False,
) -> dict[str, Any]:
    """Sample the reference robot's workspace and summarise it (SI units).

    Args:
        samples: number of random joint samples (ignored with ``seed_grid``).
        seed_grid: use the report's 100×30×25×10×10 grid instead.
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
    from ..workspace import REPORT_GRID, VOXEL_BYTES_PER_POINT, exact_volume, sample_workspace, voxel_count

    # every flag checked before the sampling, which can take minutes
    if not as_finite_float(voxel, "--voxel") > 0.0:
        raise InvalidInput(f"--voxel must be a positive edge length in m, got {voxel!r}")
    if out is not None:
        if not str(out).lower().endswith(".png"):
            raise InvalidInput(f"--out must be a .png file, got {out!r}")
        output_file(out, "the plot --out")
    if not seed_grid and samples is not None:
        check_memory(samples * (24 + VOXEL_BYTES_PER_POINT), f"workspace --samples {samples:,}",
                     "use fewer --samples")
    if seed_grid:
        cloud = sample_workspace(grid=REPORT_GRID, progress=progress)
    else:
        cloud = sample_workspace(samples=samples, seed=seed, progress=progress)
    lower, upper = cloud.bounds()
    summary: dict[str, Any] = {
        "sampling": "report grid 100x30x25x10x10" if seed_grid else f"{samples} random samples (seed {seed})",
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
    summary["exact_volume_m3"] = exact_volume()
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
    return summary


def _run(args: argparse.Namespace) -> int:
    info = workspace_summary(
        samples=args.samples, seed_grid=args.seed_grid, voxel=args.voxel, seed=args.seed, out=args.out,
        progress=not args.json,
    )
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"workspace of hybrid5dof: {info['sampling']} -> {info['n_points']:,} tool points ({info['method']})")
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
    return 0


def register(subparsers: Any) -> None:
    """Add the ``workspace`` command."""
    parser = subparsers.add_parser("workspace", help="tool-point workspace: bounds, volume, 3-D plot")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--samples", type=int, default=200_000, help="random joint samples (default 200000)")
    group.add_argument("--seed-grid", action="store_true", help="the report's 100x30x25x10x10 joint grid")
    parser.add_argument("--voxel", type=float, default=0.05, help="voxel edge for the volume [m] (default 0.05)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--out", default=None, help="write the 3-D scatter plot to this PNG file")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    parser.set_defaults(func=_run)
