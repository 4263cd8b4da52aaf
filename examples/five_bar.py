"""The planar five-bar through the closed-loop API and ``simulate``: a computed-torque move, its HTML view.

Run: ``.venv/bin/python examples/five_bar.py [output.html]`` (default ``five_bar.html``, ~3 s).

The machine is ``hybrid5dof.load_closed_loop("five_bar")``: independent coordinates θ = [θ1, θ2]
(the proximal links' angles from +x towards +z), torques [τ1, τ2] at the base motors. Its robot
view, ``bar.as_robot()``, is what ``simulate`` and the controllers take: the move is a quintic from
θ = (120°, 60°) to (100°, 85°) in 0.6 s under computed torque on the machine's own inverse
dynamics, integrated with RK4 on its reduced forward dynamics, then again on its tree with the loop
closed by Pinocchio's constrained dynamics (``closed_loop=True``): two routes, one motion.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import hybrid5dof
from hybrid5dof import control, simulate, trajectory
from hybrid5dof.viz import export_html

__all__ = ["main"]


def main(out: str = "five_bar.html") -> Path:
    """Simulate the move both ways, print figures, write the HTML view; returns its path."""
    bar = hybrid5dof.load_closed_loop("five_bar")
    robot = bar.as_robot()
    start, goal = np.radians([120.0, 60.0]), np.radians([100.0, 85.0])
    move = trajectory.quintic(start, goal, 0.6)
    controller = control.ComputedTorque(robot, kp=400.0, kd=40.0)
    reduced = simulate(robot, move, controller, 1e-3)
    tree = simulate(robot, move, controller, 1e-3, closed_loop=True)
    tip = reduced.tool_pose[:, :3, 3]
    print(f"five-bar: {bar}")
    print(f"  tip P from ({tip[0, 0]:+.4f}, {tip[0, 2]:.4f}) m to ({tip[-1, 0]:+.4f}, {tip[-1, 2]:.4f}) m (x, z)")
    print(f"  peak |tau| = {np.abs(reduced.tau).max(axis=0).round(3).tolist()} N·m, "
          f"max tracking error {np.degrees(np.abs(reduced.error).max()):.2e}°")
    print(f"  reduced vs tree-level integration: max |Δθ| = {np.abs(tree.q - reduced.q).max():.1e} rad")
    path = export_html(reduced, out, title="five-bar move")
    print(f"  wrote {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
