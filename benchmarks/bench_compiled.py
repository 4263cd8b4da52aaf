"""The compiled backend against the Pinocchio path, one run: 12 s saddle, 1 kHz, computed torque.

Real-time factors of the whole ``simulate()`` call (feasibility check, loop, History) and of the inner
loop alone (``History.metadata["wall_time_s"]``), best of N, both backends interleaved; the closed-loop
plant; ``simulate_batch`` robot-steps/s; the kernels' cold compile and cached start (fresh processes).
Targets (issue 12): RK4 ≥ 1000× (plant = model), ≥ 700× (perturbed plant), semi-implicit Euler ≥ 3000×,
each ≥ 20× the Pinocchio path; closed-loop plant ≥ 300×; batch ≥ 500 000 robot-steps/s on 2 cores;
cold compile ≤ 15 s, cached start ≤ 0.5 s. Run: ``python benchmarks/bench_compiled.py [--no-compile]``
(``--no-compile`` skips the two fresh-process compile measurements, ≈ 25 s). A trajectory remembers
its last reference rows, so repeated calls with one trajectory object skip the IK; the row
"new saddle() per call" shows a first call.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import machine

import hybrid5dof
from hybrid5dof.control import ComputedTorque
from hybrid5dof.machines.hybrid5dof.perturbed import mass_perturbed
from hybrid5dof.trajectory import saddle

DT, DURATION = 1e-3, 12.0
_PROBE = ("import time, hybrid5dof; t = time.perf_counter(); "
          "from hybrid5dof.machines.hybrid5dof.compiled.cache import load_kernels; load_kernels({}); "
          "print(time.perf_counter() - t)")


def _fresh_process(cache: str, batch: bool = False) -> float:
    env = dict(os.environ, HYBRID5DOF_CACHE_DIR=cache)
    env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run([sys.executable, "-c", _PROBE.format("batch=True" if batch else "")], env=env,
                         capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def _best(run, repeat: int) -> tuple[float, float, object]:  # type: ignore[no-untyped-def]
    """(best whole-call seconds, best inner-loop seconds, last History)."""
    whole = inner = float("inf")
    history = None
    for _ in range(repeat):
        start = time.perf_counter()
        history = run()
        whole = min(whole, time.perf_counter() - start)
        inner = min(inner, history.metadata["wall_time_s"])
    return whole, inner, history


def main() -> None:
    print(f"machine: {machine()}")
    if "--no-compile" not in sys.argv[1:]:
        with tempfile.TemporaryDirectory() as cache:
            cold = _fresh_process(cache)
            cached = _fresh_process(cache)
            cold_batch = _fresh_process(cache, batch=True)
        print(f"kernels: cold compile {cold:.1f} s (+ batch kernel {cold_batch:.1f} s), cached start {cached:.2f} s "
              "(after `import hybrid5dof`, numba import included)")
    robot = hybrid5dof.load()
    heavy = hybrid5dof.load(mass_perturbed(robot.params, 0.2))
    trajectory = saddle()
    controller = ComputedTorque(robot)
    cases = {
        "RK4, plant = model": dict(),
        "RK4, perturbed plant (+20 % mass)": dict(plant=heavy),
        "semi-implicit Euler, plant = model": dict(integrator="semi-implicit-euler"),
        "RK4, closed-loop plant": dict(closed_loop=True),
    }
    targets = {"RK4, plant = model": 1000, "RK4, perturbed plant (+20 % mass)": 700,
               "semi-implicit Euler, plant = model": 3000, "RK4, closed-loop plant": 300}
    print(f"\n{'12 s saddle, 1 kHz, computed torque':38s} {'backend':10s} {'whole call':>11s} {'RTF':>7s} "
          f"{'inner loop':>11s} {'RTF':>7s}   max|Δq| vs Pinocchio")
    for name, options in cases.items():
        slow = name.endswith("closed-loop plant")
        results = {}
        for backend in ("pinocchio", "compiled"):
            repeat = 1 if (backend == "pinocchio" and slow) else (3 if backend == "pinocchio" else 7)
            results[backend] = _best(lambda b=backend, o=options: hybrid5dof.simulate(robot, trajectory, controller,
                                                                                      DT, backend=b, **o), repeat)
        dq = float(np.abs(results["compiled"][2].q - results["pinocchio"][2].q).max())
        for backend, (whole, inner, _) in results.items():
            print(f"{name:38s} {backend:10s} {whole * 1e3:9.1f}ms {DURATION / whole:6.0f}× {inner * 1e3:9.1f}ms "
                  f"{DURATION / inner:6.0f}×" + (f"   {dq:.1e}" if backend == "compiled" else ""))
        speedup = results["pinocchio"][0] / results["compiled"][0]
        rtf = DURATION / results["compiled"][0]
        print(f"{'':38s} compiled ÷ pinocchio (whole call) {speedup:.1f}× (target ≥ 20×); "
              f"target ≥ {targets[name]}×: {'met' if rtf >= targets[name] else 'NOT met'}")
    # a new trajectory object per call: nothing remembered from an earlier call (the reference IK runs)
    whole = inner = float("inf")
    for _ in range(7):
        fresh = saddle()
        start = time.perf_counter()
        history = hybrid5dof.simulate(robot, fresh, controller, DT, backend="compiled")
        whole, inner = min(whole, time.perf_counter() - start), min(inner, history.metadata["wall_time_s"])
    print(f"{'RK4, plant = model, new saddle() per call':38s} {'compiled':10s} {whole * 1e3:9.1f}ms "
          f"{DURATION / whole:6.0f}× {inner * 1e3:9.1f}ms {DURATION / inner:6.0f}×")
    rng = np.random.default_rng(0)
    plants = [mass_perturbed(robot.params, float(e)) for e in rng.uniform(-0.2, 0.2, 200)]
    hybrid5dof.simulate_batch(robot, trajectory, controller, DT, plants=plants[:2], duration=0.01)
    start = time.perf_counter()
    hybrid5dof.simulate_batch(robot, trajectory, controller, DT, plants=plants)
    wall = time.perf_counter() - start
    rate = len(plants) * round(DURATION / DT) / wall
    print(f"\nsimulate_batch: {len(plants)} perturbed plants × 12 s (RK4, CT) in {wall:.2f} s = {rate:,.0f} "
          f"robot-steps/s on {os.cpu_count()} cores (target ≥ 500,000: {'met' if rate >= 5e5 else 'NOT met'})")


if __name__ == "__main__":
    main()
