"""Cost of one controller evaluation and of the DC-motor scenario (figures from one run).

Run: ``.venv/bin/python benchmarks/bench_control.py`` (≈ 5 s). Prints µs per ``compute`` call
for each controller (what the simulator calls, 4× per RK4 step) and per checked ``output`` call
(inputs and result checked around ``compute``), the ratio to one ABA call (the plant's share of
a step), and the DC-motor scenario's wall time and metrics.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import best_of, machine

import hybrid5dof
from hybrid5dof.control import ComputedTorque, IndependentJointPID, PDGravity, SlidingMode, pid_step_scenario
from hybrid5dof.trajectory import JointSample


def main() -> None:
    robot = hybrid5dof.load()
    rng = np.random.default_rng(0)
    q = np.array([0.8, 0.1, 0.6, 0.2, -0.3])
    v = rng.normal(size=5)
    reference = JointSample(q + 0.01, rng.normal(size=5), rng.normal(size=5))
    print(f"machine: {machine()}")
    aba = best_of(lambda: robot.forward_dynamics(q, v, v), repeat=3, number=20000)
    print(f"ABA (plant) per call: {aba * 1e6:8.2f} µs")
    controllers = [
        ComputedTorque(robot),
        PDGravity(robot, kp=1000.0, kd=100.0),
        SlidingMode(robot),
        IndependentJointPID(robot),
    ]
    for controller in controllers:
        x = controller.initial_state(q, v, reference)
        bare = best_of(lambda c=controller, x=x: c.compute(0.0, q, v, reference, x), repeat=3, number=10000)
        checked = best_of(lambda c=controller, x=x: c.output(0.0, q, v, reference, x), repeat=3, number=10000)
        print(f"{controller.name:>24}: {bare * 1e6:8.2f} µs per compute() ({bare / aba:5.1f}× ABA), "
              f"{checked * 1e6:8.2f} µs per checked output()")
    for prefilter in (False, True):
        start = time.perf_counter()
        response = pid_step_scenario(prefilter=prefilter, dt=1e-4)
        elapsed = time.perf_counter() - start
        s = response.summary()
        print(
            f"DC-motor scenario (prefilter={prefilter}, 100001 samples): {elapsed * 1e3:7.1f} ms; "
            f"overshoot {s['overshoot_percent']:.2f} %, rise {s['rise_time_s']:.4f} s, "
            f"settling {s['settling_time_s']:.3f} s, load peak {s['load_peak_deviation_deg']:.3f}°, "
            f"recovery {s['load_recovery_time_s']:.4f} s"
        )


if __name__ == "__main__":
    main()
