"""The report's saddle machined with the tool normal to the surface: what the pole costs φ4.

With the tool normal, the sweeps next to the one through the saddle point pass 0.075 rad from the
vertical (the pole), where ψ = φ2 + φ4 must follow the axis' azimuth. This prints, for the report's
12 s and slower runs, the peak joint speeds against their ratings and the pole report.

Run: ``python examples/toolpath_saddle.py`` (a few seconds).
"""

from __future__ import annotations

import hybrid5dof
from hybrid5dof import feasibility
from hybrid5dof.machines.hybrid5dof.paths5x import saddle_normal
from hybrid5dof.machines.hybrid5dof.toolpath_check import pole_report
from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory


def main() -> None:
    """Feasibility and φ4 near the pole for three durations of the same path."""
    robot = hybrid5dof.load()
    for duration in (12.0, 48.0, 180.0):
        trajectory = ToolPathTrajectory(saddle_normal(duration))
        dt = duration / 12000.0
        report = feasibility.check(robot, trajectory, dt=dt)
        ratios = ", ".join(f"{name} {r:.2f}" for name, r in zip(report.joint_names, report.velocity_ratio,
                                                                 strict=True))
        print(f"{duration:5.0f} s: {'feasible' if report.feasible else 'INFEASIBLE'}; speed / rating: {ratios}; "
              f"peak tip acceleration {report.peak_tool_acceleration_g:.2f} g")
        print(f"        {pole_report(trajectory, dt=dt).message()}")


if __name__ == "__main__":
    main()
