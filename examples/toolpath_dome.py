"""Machine a spherical dome from an APT CL program with the tool normal to the surface, under a cutting load.

Reads ``examples/toolpaths/dome.apt`` (a 5-axis raster, tool axes from the CAM system), places the
part in the robot base frame, solves the inverse kinematics along the path (tool tip and tool axis,
the rotation about the tool axis left to the spindle), reports φ4 near the pole (the vertical
tool axis), and simulates computed-torque control with a 200 N thrust and a 50 N cross force at the tool.

Run: ``python examples/toolpath_dome.py`` (about a minute; prints the figures).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import hybrid5dof
from hybrid5dof import control, feasibility
from hybrid5dof.loads import ToolWrench
from hybrid5dof.machines.hybrid5dof.toolpath_check import pole_report
from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
from hybrid5dof.toolpath import PartFrame, read_program, tool_axis_error

PROGRAM = Path(__file__).with_name("toolpaths") / "dome.apt"


def main() -> None:
    """Parse, solve, check, simulate, print."""
    program = read_program(PROGRAM)
    frame = PartFrame(np.array([0.0, -1.0, -1.95]))  # the dome's top (part origin) in the base frame [m]
    trajectory = ToolPathTrajectory(program.timed(frame))
    robot = hybrid5dof.load()
    print(f"{program.name}: {len(program.moves)} moves, {trajectory.duration:.1f} s")
    print(feasibility.check(robot, trajectory, dt=0.01).summary())
    print(pole_report(trajectory, dt=0.01).message())
    load = ToolWrench(robot, (50.0, 0.0, 200.0))  # N, tool frame: z along the tool axis (thrust into the part)
    controller = control.ComputedTorque(robot, kp=400.0, kd=40.0)
    duration = np.ceil(trajectory.duration / 1e-3) * 1e-3
    history = hybrid5dof.simulate(robot, trajectory, controller, 1e-3, duration=duration, disturbance=load)
    summary = history.summary()
    axis_error = tool_axis_error(history, trajectory)
    print(f"tool tip error max {summary['max_tool_error_m'] * 1e3:.3f} mm, tool axis error max "
          f"{axis_error.max() * 1e3:.3f} mrad, peak screw forces {summary['peak_screw_force_N']} N")


if __name__ == "__main__":
    main()
