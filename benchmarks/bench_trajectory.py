"""Benchmark: analytic trajectory evaluation (batched vs per-sample) and the feasibility check.

Prints measured figures and ratios from one run (best of a few repeats). Run:
``.venv/bin/python benchmarks/bench_trajectory.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import best_of, machine

import hybrid5dof
from hybrid5dof import feasibility, trajectory
from hybrid5dof.machines.hybrid5dof.closed_loop import load_closed_loop


def main() -> None:
    print(machine())
    robot = hybrid5dof.load()
    saddle = trajectory.saddle()
    times = saddle.times(1e-3)
    few = times[::20]
    batched = best_of(lambda: saddle.joint(times), repeat=5)
    looped = best_of(lambda: [saddle.joint(t) for t in few], repeat=3) * times.size / few.size
    print(f"saddle.joint, {times.size} samples: batched {batched * 1e3:.2f} ms, "
          f"per-sample loop {looped * 1e3:.1f} ms (extrapolated from {few.size}), ratio {looped / batched:.0f}x")
    spline = trajectory.waypoint_spline(np.linspace(0.0, 12.0, 13), np.random.default_rng(0).uniform(-1, 1, (13, 5)))
    print(f"cubic spline joint, {times.size} samples: {best_of(lambda: spline.joint(times)) * 1e3:.2f} ms")
    plain = best_of(lambda: feasibility.check(robot, saddle), repeat=3)
    print(f"feasibility.check(saddle, dt=1 ms), virtual-work screw forces: {plain * 1e3:.0f} ms")
    loop = load_closed_loop()
    looped_check = best_of(lambda: feasibility.check(robot, saddle, closed_loop=loop), repeat=1)
    print(f"feasibility.check(saddle, dt=1 ms), closed-loop screw forces: {looped_check * 1e3:.0f} ms "
          f"(ratio {looped_check / plain:.1f}x)")
    _long_programs()


def _long_programs() -> None:
    """A 5-axis program's IK cost per sample against its length (it was quadratic in the moves)."""
    import math
    import time

    from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
    from hybrid5dof.toolpath import PartFrame, parse_apt

    rng = np.random.default_rng(0)
    for moves in (250, 1000, 4000):
        lines = ["UNITS/MM", "MULTAX/ON", "FEDRAT/3000,MMPM"]
        for _ in range(moves + 1):
            tilt, azimuth = 0.3 + 0.2 * rng.random(), rng.uniform(-3.0, 3.0)
            x, y, z = rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-20, 20)
            lines.append(f"GOTO/{x:.4f},{y:.4f},{z:.4f},{math.sin(tilt) * math.cos(azimuth):.9f},"
                         f"{math.sin(tilt) * math.sin(azimuth):.9f},{math.cos(tilt):.9f}")
        path = parse_apt("\n".join(lines))
        start = time.perf_counter()
        traj = ToolPathTrajectory(path.timed(PartFrame(np.array([0.0, -1.4, -1.6]))))
        build = time.perf_counter() - start
        times = traj.times(1e-3)
        start = time.perf_counter()
        traj.joint(times)
        evaluate = time.perf_counter() - start
        print(f"5-axis APT program, {moves} moves ({traj.duration:.0f} s): plan {build:.2f} s, joint() "
              f"{evaluate / times.size * 1e6:.2f} µs per sample ({times.size} samples)")


if __name__ == "__main__":
    main()
