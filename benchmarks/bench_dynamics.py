"""Benchmark: toolkit dynamics calls vs the raw Pinocchio calls, and batched RNEA throughput.

Prints, for each call, the best time per call (9 alternating rounds) of the toolkit method (input checks,
friction) and of the bare Pinocchio function on the same model/data, and their ratio
(target ≤ 2×). Then the batched inverse dynamics over 1e5 states (states/s), against a
bare Python loop over ``pin.rnea``. Runs in a few seconds; figures are from one run.

    .venv/bin/python benchmarks/bench_dynamics.py
"""

from __future__ import annotations

import sys
import time
import timeit
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import best_of

import hybrid5dof
from hybrid5dof import dynamics

__all__ = ["main"]


def _paired(toolkit, raw, number: int = 10000, rounds: int = 9) -> tuple[float, float]:
    """Best seconds per call of two functions timed in alternation (a busy machine hits both alike)."""
    best_toolkit = best_raw = float("inf")
    for _ in range(rounds):
        best_toolkit = min(best_toolkit, timeit.timeit(toolkit, number=number) / number)
        best_raw = min(best_raw, timeit.timeit(raw, number=number) / number)
    return best_toolkit, best_raw


def main() -> None:
    robot = hybrid5dof.load()
    model, data = robot.model, robot.data
    q = np.array([0.3, 0.2, 0.5, 0.4, -0.7])
    v = np.array([0.1, -0.3, 0.2, 0.5, 1.0])
    a = np.array([1.0, -2.0, 0.5, 3.0, -1.0])
    pairs = {
        "mass_matrix": (lambda: robot.mass_matrix(q), lambda: pin.crba(model, data, q)),
        "coriolis_matrix": (lambda: robot.coriolis_matrix(q, v), lambda: pin.computeCoriolisMatrix(model, data, q, v)),
        "gravity": (lambda: robot.gravity(q), lambda: pin.computeGeneralizedGravity(model, data, q)),
        "nonlinear_effects": (lambda: robot.nonlinear_effects(q, v), lambda: pin.nonLinearEffects(model, data, q, v)),
        "inverse_dynamics": (lambda: robot.inverse_dynamics(q, v, a), lambda: pin.rnea(model, data, q, v, a)),
        "forward_dynamics": (lambda: robot.forward_dynamics(q, v, a), lambda: pin.aba(model, data, q, v, a)),
        "kinetic_energy": (lambda: robot.kinetic_energy(q, v), lambda: pin.computeKineticEnergy(model, data, q, v)),
        "potential_energy": (lambda: robot.potential_energy(q), lambda: pin.computePotentialEnergy(model, data, q)),
    }
    print(f"{'call':<20}{'toolkit [µs]':>14}{'raw pin [µs]':>14}{'ratio':>8}")
    for name, (toolkit, raw) in pairs.items():
        t_toolkit, t_raw = _paired(toolkit, raw)
        print(f"{name:<20}{t_toolkit * 1e6:>14.3f}{t_raw * 1e6:>14.3f}{t_toolkit / t_raw:>8.2f}")

    lossy = hybrid5dof.load(hybrid5dof.REFERENCE.replace(viscous_friction=(1.0,) * 5, coulomb_friction=(1.0,) * 5))
    t_lossy = best_of(lambda: lossy.inverse_dynamics(q, v, a), number=20000)
    print(f"{'inverse_dyn+friction':<20}{t_lossy * 1e6:>14.3f}")

    n = 100_000
    rng = np.random.default_rng(0)
    Q, V, A = rng.uniform(-1, 1, (n, 5)), rng.uniform(-2, 2, (n, 5)), rng.uniform(-5, 5, (n, 5))
    start = time.perf_counter()
    dynamics.inverse_dynamics_batch(robot, Q, V, A)
    t_batch = time.perf_counter() - start
    start = time.perf_counter()
    out = np.empty((n, 5))
    for k in range(n):
        out[k] = pin.rnea(model, data, Q[k], V[k], A[k])
    t_loop = time.perf_counter() - start
    print(f"\ninverse_dynamics_batch, {n} states: {t_batch:.3f} s = {n / t_batch:,.0f} states/s "
          f"(bare Python loop over pin.rnea: {n / t_loop:,.0f} states/s, ratio {t_batch / t_loop:.2f})")


if __name__ == "__main__":
    main()
