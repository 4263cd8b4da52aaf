"""Reference trajectories: analytic position, velocity and acceleration at any time.

* Joint space, any robot: :func:`quintic`, :func:`trapezoidal`, :func:`waypoint_spline`.
* Tool-point paths of the hybrid robot (orientation held): :func:`line`, :func:`circle`
  and the report's :func:`saddle` and :func:`lissajous` (SPEC §5); their joint motion
  comes from the closed-form inverse kinematics and its exact derivatives.

>>> from hybrid5dof import trajectory
>>> path = trajectory.saddle()
>>> path.task(0.0).p          # doctest: +SKIP
array([ 0. , -0.4, -1.825])
"""

from __future__ import annotations

from ..machines.hybrid5dof.cartesian import CartesianTrajectory
from ..machines.hybrid5dof.paths import ArcPath, LinePath, circle, line
from ..machines.hybrid5dof.report_paths import (
    LISSAJOUS_DURATION,
    SADDLE_DURATION,
    Lissajous,
    Saddle,
    lissajous,
    saddle,
)
from ..machines.hybrid5dof.task_ik import joint_from_task
from .base import JointSample, TaskSample, Trajectory, as_times
from .joint import JointMove, quintic, trapezoidal
from .spline import SPLINE_KINDS, WaypointSpline, waypoint_spline
from .timescaling import MIN_DURATION, PROFILES, TimeScaling, named_scaling, polynomial_scaling, trapezoidal_scaling

__all__ = [
    "LISSAJOUS_DURATION",
    "MIN_DURATION",
    "PROFILES",
    "SADDLE_DURATION",
    "SPLINE_KINDS",
    "ArcPath",
    "CartesianTrajectory",
    "JointMove",
    "JointSample",
    "LinePath",
    "Lissajous",
    "Saddle",
    "TaskSample",
    "TimeScaling",
    "Trajectory",
    "WaypointSpline",
    "as_times",
    "circle",
    "joint_from_task",
    "line",
    "lissajous",
    "named_scaling",
    "polynomial_scaling",
    "quintic",
    "saddle",
    "trapezoidal",
    "trapezoidal_scaling",
    "waypoint_spline",
]
