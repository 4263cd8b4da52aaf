"""hybrid5dof: kinematics, dynamics, simulation and control of a 5-DOF hybrid
(2 parallel + 3 serial DOF) machining robot, built on Pinocchio.

>>> import hybrid5dof
>>> robot = hybrid5dof.load()
>>> robot.fk([0, 0, 0, 0, 0]).translation  # doctest: +SKIP
array([ 0.   , -0.45 , -1.085])

The core (parameters, models, kinematics, dynamics, closed loop, simulation) is imported
with the package; the heavier subpackages (``control``, ``trajectory``, ``viz``, ``plots``,
``workspace``, …) load on first use, so ``hybrid5dof.trajectory.saddle()`` just works.
"""

from __future__ import annotations

__version__ = "0.1.0"

import importlib
from typing import Any

from . import dh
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
from .example_robots import load_example
from .history import History
from .machines.hybrid5dof import description, kinematics, params
from .machines.hybrid5dof.closed_loop import ClosedLoopRobot, load_closed_loop
from .machines.hybrid5dof.params import REFERENCE, Params
from .machines.hybrid5dof.serial import load
from .robot import Robot
from .simulation import simulate
from .urdf_loader import from_urdf

_LAZY_MODULES = (
    "control",
    "dynamics",
    "feasibility",
    "loop_kinematics",
    "manipulability",
    "numerical_ik",
    "parallel",
    "plots",
    "reference",
    "trajectory",
    "viz",
    "workspace",
    "workspace_plot",
)

__all__ = [
    "REFERENCE",
    "ClosedLoopRobot",
    "ConvergenceError",
    "History",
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
    "from_urdf",
    "kinematics",
    "load",
    "load_closed_loop",
    "load_example",
    "params",
    "simulate",
    *_LAZY_MODULES,
]


def __getattr__(name: str) -> Any:
    if name in _LAZY_MODULES:
        module = importlib.import_module(f".{name}", __name__)
        globals()[name] = module
        return module
    raise AttributeError(f"module 'hybrid5dof' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY_MODULES))
