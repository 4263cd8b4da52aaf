"""IK speed: vectorised position IK (target ≥ 1e6 poses/s), closed-form full-pose IK per call,
numerical IK (Pinocchio, damped least squares) per solve, and the parallel-pair maps."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import best_of, machine

import hybrid5dof
from hybrid5dof import numerical_ik
from hybrid5dof.machines.hybrid5dof import kinematics, parallel
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

TARGET_POSES_PER_S = 1e6


def _in_limit_q(rng: np.random.Generator, n: int) -> np.ndarray:
    lo = np.where(np.isfinite(REFERENCE.lower), REFERENCE.lower, -np.pi)
    hi = np.where(np.isfinite(REFERENCE.upper), REFERENCE.upper, np.pi)
    margin = np.array([0.1, 0.1, 0.1, 0.0, 0.0])  # seeds ±0.1 around q stay inside the limits
    return rng.uniform(lo + margin, hi - margin, size=(n, 5))


def main() -> None:
    rng = np.random.default_rng(0)
    n_batch = 1_000_000
    Q = _in_limit_q(rng, n_batch)
    poses = kinematics.forward(Q)
    points, psi, phi5 = poses[:, :3, 3].copy(), Q[:, 1] + Q[:, 3], Q[:, 4]

    t_position = best_of(lambda: kinematics.inverse_position(points, psi, phi5), repeat=3)
    q_ik, ok = kinematics.inverse_position(points, psi, phi5)
    assert ok.all() and np.allclose(q_ik, Q, atol=1e-9), "position IK round trip failed"
    rate = n_batch / t_position

    n_full = 2000
    t_full = best_of(lambda: [kinematics.inverse(T) for T in poses[:n_full]], repeat=3) / n_full

    robot = hybrid5dof.load()
    n_num = 200
    seeds = Q[:n_num] + rng.normal(scale=0.1, size=(n_num, 5))
    iterations = []

    def numerical() -> None:
        iterations.clear()
        for T, q0 in zip(poses[:n_num], seeds, strict=True):
            iterations.append(numerical_ik.solve(robot, T, q0).iterations)

    t_numerical = best_of(numerical, repeat=2) / n_num

    t_actuators = best_of(lambda: parallel.to_actuators(Q[:, 0], Q[:, 1]), repeat=3)

    print(f"machine: {machine()} (figures provisional on a shared machine)")
    print(f"inverse_position, vectorised, {n_batch:.0e} poses: {t_position:.3f} s = {rate / 1e6:.2f} M poses/s "
          f"(target {TARGET_POSES_PER_S / 1e6:.0f} M/s: {'met' if rate >= TARGET_POSES_PER_S else 'NOT met'}, "
          f"ratio {rate / TARGET_POSES_PER_S:.1f}x)")
    print(f"inverse (closed form, full pose, FK-verified), per call: {t_full * 1e6:.1f} µs")
    print(f"numerical_ik.solve (Pinocchio DLS, seeds ±0.1), per solve: {t_numerical * 1e6:.1f} µs, "
          f"{np.mean(iterations):.1f} iterations on average (max {max(iterations)})")
    print(f"ratio numerical / closed form: {t_numerical / t_full:.1f}x")
    print(f"parallel.to_actuators, vectorised, {n_batch:.0e} configurations: {t_actuators * 1e3:.1f} ms "
          f"({n_batch / t_actuators / 1e6:.1f} M/s)")


if __name__ == "__main__":
    main()
