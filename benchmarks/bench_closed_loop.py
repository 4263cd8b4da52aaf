"""Closed-loop model timings against the raw Pinocchio calls they wrap.

Prints µs per call (best of 5 repeats, one run), the wrapper overhead over the raw calls, and
what a closed-loop simulation spends in the dynamics (the plant integrates the tree-level
``tree_forward_dynamics``; ``forward_dynamics`` is the reduced one in serial coordinates), and the
five-bar's reduced dynamics (generic closure map). Reference masses and nut_block_mass = 0
(where the massless legs need three refinements, i.e. four solver calls per forward dynamics).
Run: ``.venv/bin/python benchmarks/bench_closed_loop.py`` (takes ~10 s).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import best_of

import hybrid5dof
from hybrid5dof.machines.hybrid5dof.closed_loop import ClosedLoopRobot, load_closed_loop
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

__all__ = ["main"]


def _best_us(statement: Callable[[], object], number: int = 2000, repeat: int = 5) -> float:
    return best_of(statement, repeat=repeat, number=number) * 1e6


def _figures(loop: ClosedLoopRobot, serial: hybrid5dof.Robot) -> dict[str, float]:
    q, v, a = np.array([0.6, 0.3, 0.5, 1.0, -0.5]), np.array([0.3, -0.6, 0.2, 1.0, 2.0]), np.ones(5)
    q_tree, v_tree, a_tree = loop.tree_state(q, v, a)
    efforts = loop.inverse_dynamics(q, v, a)
    tau_tree = loop.B @ efforts
    lm = loop._loop  # the raw Pinocchio objects, to separate Pinocchio's cost from the wrapper's
    calls = 1 + lm.refinements
    view = loop.serial_model()
    data = lm.model.createData()

    def raw_fd() -> None:
        for _ in range(calls):
            pin.constraintDynamics(lm.fd_model, lm.fd_data, q_tree, v_tree, tau_tree,
                                   lm.constraint_models, lm.constraint_datas, lm.prox)

    return {
        f"raw: {calls} × pin.constraintDynamics": _best_us(raw_fd),
        "tree_forward_dynamics (checked)": _best_us(lambda: loop.tree_forward_dynamics(q_tree, v_tree, efforts)),
        "tree_forward_dynamics (check_limits=False)": _best_us(
            lambda: loop.tree_forward_dynamics(q_tree, v_tree, efforts, check_limits=False)),
        "forward_dynamics, serial q̈ (check_limits=False)": _best_us(
            lambda: loop.forward_dynamics(q, v, efforts, check_limits=False)),
        "raw: pin.rnea, 11-joint tree": _best_us(lambda: pin.rnea(lm.model, data, q_tree, v_tree, a_tree)),
        "inverse_dynamics (checked)": _best_us(lambda: loop.inverse_dynamics(q, v, a)),
        "inverse_dynamics (check_limits=False)": _best_us(lambda: loop.inverse_dynamics(q, v, a, check_limits=False)),
        "serial_model().inverse_dynamics": _best_us(lambda: view.inverse_dynamics(q, v, a)),
        "serial_model().mass_matrix": _best_us(lambda: view.mass_matrix(q)),
        "raw: pin.crba, 11-joint tree": _best_us(lambda: pin.crba(lm.model, data, q_tree)),
        "constraint_forces (lstsq)": _best_us(lambda: loop.constraint_forces(q, v, a), number=500),
        "serial chain: Robot.inverse_dynamics": _best_us(lambda: serial.inverse_dynamics(q, v, a)),
        "serial chain: Robot.forward_dynamics": _best_us(lambda: serial.forward_dynamics(q, v, efforts)),
    }


def _five_bar() -> None:
    bar = hybrid5dof.load_closed_loop("five_bar")
    q, v, tau = np.radians([115.0, 70.0]), np.array([0.4, -0.7]), np.array([1.5, -2.0])
    q_tree, v_tree, _ = bar.tree_state(q, v, np.zeros(2))
    print("\nfive-bar (generic JacobianClosureMap for G and Ġq̇)")
    for name, us in {
        "forward_dynamics (reduced)": _best_us(lambda: bar.forward_dynamics(q, v, tau), number=500),
        "inverse_dynamics": _best_us(lambda: bar.inverse_dynamics(q, v, tau), number=500),
        "tree_forward_dynamics": _best_us(lambda: bar.tree_forward_dynamics(q_tree, v_tree, tau), number=500),
    }.items():
        print(f"  {name:<28}  {us:8.2f} µs")


def main() -> None:
    """Measure and print the figures."""
    print(f"pinocchio {pin.__version__}; best of 5 repeats (provisional: the machine is shared)")
    cases = (("reference masses", REFERENCE), ("nut_block_mass = 0", REFERENCE.replace(nut_block_mass=0.0)))
    for label, params in cases:
        loop, serial = load_closed_loop(params), hybrid5dof.load(params)
        figures = _figures(loop, serial)
        print(f"\n{label} ({loop._loop.refinements} refinement(s) per forward dynamics)")
        width = max(len(k) for k in figures)
        for name, us in figures.items():
            print(f"  {name:<{width}}  {us:8.2f} µs")
        raw_fd = next(us for name, us in figures.items() if name.startswith("raw: ") and "constraint" in name)
        fd = figures["tree_forward_dynamics (check_limits=False)"]
        id_ = figures["inverse_dynamics (check_limits=False)"]
        print(f"  tree FD wrapper overhead over the raw solver calls: {fd - raw_fd:.1f} µs ({fd / raw_fd:.2f}×)")
        print(f"  ID wrapper overhead over the raw tree RNEA: {id_ - figures['raw: pin.rnea, 11-joint tree']:.1f} µs")
        print(f"  closed-loop FD / serial ABA: {fd / figures['serial chain: Robot.forward_dynamics']:.1f}×")
        per_step = 4 * (fd + figures["serial_model().inverse_dynamics"])  # RK4: 4 plant + 4 controller calls
        print(f"  1 s at dt = 1 ms, RK4, computed torque on serial_model(): ≈ {1000 * per_step * 1e-6:.2f} s "
              "in FD + ID")
    _five_bar()


if __name__ == "__main__":
    main()
