"""hybrid5dof: kinematics, dynamics, simulation and control of a 5-DOF hybrid
(2 parallel + 3 serial DOF) machining robot, built on Pinocchio.

>>> import hybrid5dof
>>> robot = hybrid5dof.load()
>>> robot.fk([0, 0, 0, 0, 0]).translation  # doctest: +SKIP
array([ 0.   , -0.45 , -1.085])
"""

from __future__ import annotations

__version__ = "0.1.0"

from . import description, dh, kinematics, params
from .errors import (
    ConvergenceError,
    Hybrid5dofError,
    InfeasibleTrajectory,
    InvalidInput,
    InvalidParameters,
    JointLimitViolation,
    ModelError,
    SimulationDiverged,
    SingularConfiguration,
    UnreachablePose,
    ViewerError,
)
from .params import REFERENCE, Params
from .robot import Robot, load

__all__ = [
    "REFERENCE",
    "ConvergenceError",
    "Hybrid5dofError",
    "InfeasibleTrajectory",
    "InvalidInput",
    "InvalidParameters",
    "JointLimitViolation",
    "ModelError",
    "Params",
    "Robot",
    "SimulationDiverged",
    "SingularConfiguration",
    "UnreachablePose",
    "ViewerError",
    "__version__",
    "description",
    "dh",
    "kinematics",
    "load",
    "params",
]
