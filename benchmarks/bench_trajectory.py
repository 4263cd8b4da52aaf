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


if __name__ == "__main__":
    main()
