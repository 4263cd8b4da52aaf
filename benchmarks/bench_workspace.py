"""Workspace sampling speed: the report's 7.5 M-sample grid and generic Pinocchio FK throughput.

Run: ``.venv/bin/python benchmarks/bench_workspace.py`` (≈ 10–20 s). Prints figures measured in
this one run; the target is the report grid (100×30×25×10×10) in ≤ 1 s for the hybrid robot.
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

import hybrid5dof
from hybrid5dof.example_robots import load_example
from hybrid5dof.machines.hybrid5dof.kinematics.forward import tool_point
from hybrid5dof.machines.hybrid5dof.workspace import REPORT_GRID, sample_workspace
from hybrid5dof.robot import Robot
from hybrid5dof.workspace import grid_axes, volume

__all__ = ["main"]


def _timed(fn, repeat: int = 3):
    best, result = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def _full_grid_closed_form(chunk: int = 500_000) -> np.ndarray:
    """All 7.5 M grid samples through the vectorised closed-form tool point (no shortcut)."""
    p = hybrid5dof.REFERENCE
    axes = grid_axes(p.lower, p.upper, REPORT_GRID)
    total = int(np.prod(REPORT_GRID))
    out = np.empty((total, 3))
    for start in range(0, total, chunk):
        idx = np.unravel_index(np.arange(start, min(start + chunk, total)), REPORT_GRID)
        phi1, phi2, phi3 = axes[0][idx[0]], axes[1][idx[1]], axes[2][idx[2]]
        out[start : start + len(phi1)] = np.column_stack(tool_point(phi1, phi2, phi3, p))
    return out


def _ur5() -> Robot:
    try:
        return load_example("ur5", with_geometry=False)
    except Exception as exc:  # any failure falls back to Pinocchio's sample arm
        print(f"(ur5 unavailable: {exc}; using pin.buildSampleModelManipulator)")
        return Robot(pin.buildSampleModelManipulator(), "effector_body", name="sample manipulator")


def main() -> None:
    n_grid = int(np.prod(REPORT_GRID))
    t_grid, cloud = _timed(lambda: sample_workspace(grid=REPORT_GRID))
    t_vol, vol = _timed(lambda: volume(cloud, 0.05))
    print(f"report grid {REPORT_GRID} = {n_grid:,} samples, closed form with the φ4/φ5 shortcut:")
    print(f"  {t_grid * 1e3:8.2f} ms ({n_grid / t_grid:,.0f} effective samples/s), target ≤ 1000 ms: "
          f"{'met' if t_grid <= 1.0 else 'MISSED'} ({1.0 / t_grid:,.0f}× margin)")
    print(f"  volume at 0.05 m voxels: {vol:.4f} m³ in {t_vol * 1e3:.2f} ms")

    t_full, full = _timed(_full_grid_closed_form, repeat=1)
    print(f"  without the shortcut (all {n_grid:,} samples, vectorised): {t_full:.3f} s "
          f"({n_grid / t_full:,.0f} samples/s), {t_full / t_grid:,.0f}× slower")
    # every 100th full-grid sample (φ4 = φ5 = first value) is the shortcut's point: same cloud
    assert np.allclose(full[::100], cloud.points, atol=1e-12)

    hybrid = hybrid5dof.load()
    n_pin = 200_000
    t_hp, _ = _timed(lambda: sample_workspace(hybrid, samples=n_pin, seed=0, method="pinocchio"), repeat=1)
    t_hc, _ = _timed(lambda: sample_workspace(hybrid, samples=n_pin, seed=0, method="closed_form"))
    print(f"hybrid robot, {n_pin:,} random samples: Pinocchio FK {n_pin / t_hp:,.0f} samples/s, "
          f"closed form {n_pin / t_hc:,.0f} samples/s ({t_hp / t_hc:,.0f}×)")
    print(f"  report grid through Pinocchio FK would take ≈ {n_grid * t_hp / n_pin:.1f} s")

    arm = _ur5()
    t_arm, arm_cloud = _timed(lambda: sample_workspace(arm, samples=n_pin, seed=0), repeat=1)
    lo, hi = arm_cloud.bounds()
    print(f"{arm.name} ({arm.nq} DOF), generic Pinocchio route: {n_pin / t_arm:,.0f} samples/s; "
          f"bounds {np.round(lo, 3).tolist()} .. {np.round(hi, 3).tolist()} m, "
          f"volume ≈ {volume(arm_cloud, 0.1):.3f} m³ (0.1 m voxels)")


if __name__ == "__main__":
    main()
