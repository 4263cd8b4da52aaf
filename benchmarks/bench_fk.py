"""Batch closed-form FK of 1e6 configurations vs a Python loop over Pinocchio FK."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import best_of, machine

import hybrid5dof
from hybrid5dof.machines.hybrid5dof import kinematics


def main() -> None:
    n_batch, n_loop = 1_000_000, 100_000
    rng = np.random.default_rng(0)
    Q = rng.uniform(-2.0, 2.0, size=(n_batch, 5))
    robot = hybrid5dof.load()
    model, data, tool = robot.model, robot.data, robot.tool_frame_id

    t_batch = best_of(lambda: kinematics.forward(Q), repeat=3)

    def pinocchio_loop() -> None:
        for q in Q[:n_loop]:
            pin.framesForwardKinematics(model, data, q)
            _ = data.oMf[tool].homogeneous

    t_loop = best_of(pinocchio_loop, repeat=2) * n_batch / n_loop
    print(f"machine: {machine()}")
    print(f"closed-form FK, vectorised, {n_batch:.0e} configurations: {t_batch:.3f} s "
          f"({n_batch / t_batch / 1e6:.1f} M poses/s)")
    print(f"Pinocchio framesForwardKinematics, Python loop (measured on {n_loop:.0e}, scaled to {n_batch:.0e}): "
          f"{t_loop:.3f} s ({n_batch / t_loop / 1e6:.2f} M poses/s)")
    print(f"ratio loop / batch: {t_loop / t_batch:.1f}x")


if __name__ == "__main__":
    main()
