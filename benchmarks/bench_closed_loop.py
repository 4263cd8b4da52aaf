"""Closed-loop model timings: constrained forward dynamics and closed-loop inverse dynamics.

Prints µs per call (best of several repeats, one run) and ratios against the serial RNEA.
Run: ``.venv/bin/python benchmarks/bench_closed_loop.py`` (takes ~10 s).
"""

from __future__ import annotations

import timeit

import numpy as np
import pinocchio as pin

import hybrid5dof
from hybrid5dof.closed_loop import load_closed_loop

__all__ = ["main"]


def _best_us(statement, number: int = 2000, repeat: int = 5) -> float:
    return min(timeit.repeat(statement, number=number, repeat=repeat)) / number * 1e6


def main() -> None:
    """Measure and print the figures."""
    loop, serial = load_closed_loop(), hybrid5dof.load()
    q, v, a = np.array([0.6, 0.3, 0.5, 1.0, -0.5]), np.array([0.3, -0.6, 0.2, 1.0, 2.0]), np.ones(5)
    q_tree, v_tree, _ = loop.tree_state(q, v, a)
    efforts = loop.inverse_dynamics(q, v, a)
    tau_tree = loop.B @ efforts
    lm = loop._loop  # the raw Pinocchio objects, to separate Pinocchio's cost from the wrapper's

    figures = {
        "serial RNEA, pin.rnea (raw)": _best_us(lambda: pin.rnea(serial.model, serial.data, q, v, a)),
        "serial RNEA, Robot.inverse_dynamics": _best_us(lambda: serial.inverse_dynamics(q, v, a)),
        "tree RNEA, pin.rnea 11 joints (raw)": _best_us(lambda: pin.rnea(lm.model, lm.data, q_tree, v_tree, q_tree)),
        "closed-loop inverse_dynamics (S^T RNEA)": _best_us(lambda: loop.inverse_dynamics(q, v, a)),
        "closed-loop constraint_forces (lstsq)": _best_us(lambda: loop.constraint_forces(q, v, a), number=500),
        "pin.constraintDynamics, one call (raw)": _best_us(
            lambda: pin.constraintDynamics(lm.fd_model, lm.fd_data, q_tree, v_tree, tau_tree,
                                           lm.constraint_models, lm.constraint_datas, lm.prox)
        ),
        "closed-loop forward_dynamics (checked, 1 refinement)": _best_us(
            lambda: loop.forward_dynamics(q_tree, v_tree, efforts)
        ),
        "closed-loop forward_dynamics (check_limits=False)": _best_us(
            lambda: loop.forward_dynamics(q_tree, v_tree, efforts, check_limits=False)
        ),
        "serial ABA, Robot.forward_dynamics": _best_us(lambda: serial.forward_dynamics(q, v, efforts)),
    }
    width = max(len(k) for k in figures)
    print(f"pinocchio {pin.__version__}; best of 5 repeats (provisional: the machine is shared)")
    for name, us in figures.items():
        print(f"  {name:<{width}}  {us:8.2f} µs")
    base = figures["serial RNEA, Robot.inverse_dynamics"]
    ratio = figures["closed-loop inverse_dynamics (S^T RNEA)"] / base
    print(f"  closed-loop ID / serial ID (both wrapped): {ratio:.1f}×")
    raw = figures["serial RNEA, pin.rnea (raw)"]
    print(f"  one constrained FD step / raw serial RNEA: "
          f"{figures['closed-loop forward_dynamics (checked, 1 refinement)'] / raw:.1f}×")
    print(f"  12 s at dt = 2 ms with RK4 = 24000 FD calls ≈ "
          f"{24000 * figures['closed-loop forward_dynamics (checked, 1 refinement)'] * 1e-6:.2f} s of dynamics")


if __name__ == "__main__":
    main()
