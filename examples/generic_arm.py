"""The toolkit on any serial arm: example-robot-data's ur5 or panda (``python examples/generic_arm.py panda``).

Loads the arm with its meshes, checks the dynamics identities at a random state, solves a
numerical IK problem, simulates computed-torque tracking of a quintic joint move, saves the
plots and writes an offline HTML animation.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from hybrid5dof import numerical_ik, plots
from hybrid5dof.control import ComputedTorque
from hybrid5dof.example_robots import EXAMPLES, load_example
from hybrid5dof.simulation import simulate
from hybrid5dof.trajectory import quintic
from hybrid5dof.viz import export_html


def run(name: str, out: Path) -> None:
    """Run the whole tour on arm ``name``, writing files to ``out``."""
    arm = load_example(name)
    print(arm)
    rng = np.random.default_rng(0)
    lower = np.maximum(arm.model.lowerPositionLimit, -np.pi)
    upper = np.minimum(arm.model.upperPositionLimit, np.pi)
    q_start, q_goal = (rng.uniform(0.5 * lower, 0.5 * upper) for _ in range(2))

    v = rng.uniform(-1, 1, arm.nv)
    tau = arm.inverse_dynamics(q_start, v, v)
    print(f"ABA(RNEA) error: {np.abs(arm.forward_dynamics(q_start, v, tau) - v).max():.2e}")
    print(f"smallest eigenvalue of M: {np.linalg.eigvalsh(arm.mass_matrix(q_start))[0]:.3e}")

    # a local method: seed it near the answer (here, the goal perturbed by ~0.2 rad per joint)
    seed = np.clip(q_goal + rng.normal(0.0, 0.2, arm.nq), lower, upper)
    result = numerical_ik.solve(arm, arm.fk(q_goal), seed)
    print(f"numerical IK: converged={result.converged} in {result.iterations} iterations, "
          f"residual {result.residual:.2e}")

    move = quintic(q_start, result.q, duration=2.0)
    history = simulate(arm, move, ComputedTorque(arm), dt=1e-3, q0=q_start + 0.02)
    print(history.summary_text())
    out.mkdir(parents=True, exist_ok=True)
    for path in plots.save_all(history, out):
        print(f"wrote {path}")
    print(f"wrote {export_html(history, out / 'animation.html', robot=arm)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("name", nargs="?", default="ur5", choices=sorted(EXAMPLES))
    parser.add_argument("--out", type=Path, default=Path("out/examples"))
    args = parser.parse_args()
    run(args.name, args.out / args.name)


if __name__ == "__main__":
    main()
