"""The planar five-bar through the closed-loop API: a computed-torque move, then an offline HTML view.

Run: ``.venv/bin/python examples/five_bar.py [output.html]`` (default ``five_bar.html``, ~2 s).

The machine is ``hybrid5dof.load_closed_loop("five_bar")``: independent coordinates θ = [θ1, θ2]
(the proximal links' angles from +x towards +z), torques [τ1, τ2] at the base motors. The move is a
quintic from θ = (120°, 60°) to (100°, 85°) in 0.6 s, tracked with computed torque on the machine's
own inverse dynamics (plus a PD term), integrated with RK4 on its forward dynamics.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import hybrid5dof
from hybrid5dof.machines.five_bar import FiveBarClosureMap, viewer_robot
from hybrid5dof.viz import export_html

__all__ = ["main", "quintic", "simulate_move"]

DT = 1.0 / 300.0  # s; the view shows every 10th sample (30 frames per second)
DURATION = 0.8  # s (the move takes 0.6 s, then it holds)


def quintic(t: float, start: np.ndarray, goal: np.ndarray, move: float) -> tuple[np.ndarray, ...]:
    """Position, velocity, acceleration (each (2,)) of a rest-to-rest quintic of length ``move`` [s]."""
    s = min(max(t / move, 0.0), 1.0)
    shape = (10 * s**3 - 15 * s**4 + 6 * s**5, (30 * s**2 - 60 * s**3 + 30 * s**4) / move,
             (60 * s - 180 * s**2 + 120 * s**3) / move**2)
    return tuple(start + (goal - start) * k if i == 0 else (goal - start) * k for i, k in enumerate(shape))


def simulate_move(bar, start: np.ndarray, goal: np.ndarray) -> dict[str, np.ndarray]:
    """RK4 at ``DT`` of the five-bar under computed torque; returns t, q, tau (arrays)."""
    kp, kd = 400.0, 40.0
    q, v = start.copy(), np.zeros(2)
    times, qs, taus = [], [], []
    for k in range(round(DURATION / DT) + 1):
        t = k * DT
        q_ref, v_ref, a_ref = quintic(t, start, goal, 0.6)
        tau = bar.inverse_dynamics(q, v, a_ref + kp * (q_ref - q) + kd * (v_ref - v))
        times.append(t), qs.append(q.copy()), taus.append(tau)

        def rate(x: np.ndarray, y: np.ndarray, tau: np.ndarray = tau) -> tuple[np.ndarray, np.ndarray]:
            return y, bar.forward_dynamics(x, y, tau)

        k1 = rate(q, v)
        k2 = rate(q + DT / 2 * k1[0], v + DT / 2 * k1[1])
        k3 = rate(q + DT / 2 * k2[0], v + DT / 2 * k2[1])
        k4 = rate(q + DT * k3[0], v + DT * k3[1])
        q = q + DT / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v = v + DT / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return {"t": np.array(times), "q": np.array(qs), "tau": np.array(taus)}


def main(out: str = "five_bar.html") -> Path:
    """Simulate the move, print figures, write the HTML view; returns its path."""
    bar = hybrid5dof.load_closed_loop("five_bar")
    start, goal = np.radians([120.0, 60.0]), np.radians([100.0, 85.0])
    run = simulate_move(bar, start, goal)
    error = np.degrees(np.abs(run["q"][-1] - goal)).max()
    tips = np.array([FiveBarClosureMap.tip(q, bar.params) for q in run["q"]])
    print(f"five-bar: {bar}")
    print(f"  tip P from ({tips[0, 0]:+.4f}, {tips[0, 1]:.4f}) m to ({tips[-1, 0]:+.4f}, {tips[-1, 1]:.4f}) m")
    print(f"  peak |tau| = {np.abs(run['tau']).max(axis=0).round(3).tolist()} N·m, final error {error:.2e}°")
    q_tree = np.array([bar.tree_configuration(q) for q in run["q"][::10]])  # 30 frames per second
    path = export_html(q_tree, out, robot=viewer_robot(), fps=30.0, title="five-bar move")
    print(f"  wrote {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
