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
from .machines.hybrid5dof.closed_loop import ClosedLoopRobot
from .machines.hybrid5dof.closed_loop import load_closed_loop as _load_hybrid_closed_loop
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
    "studies",
    "symbolic",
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
    "simulate_batch",
    *_LAZY_MODULES,
]


#: The closed-loop machines :func:`load_closed_loop` builds by name.
CLOSED_LOOP_MACHINES = ("hybrid5dof", "five_bar")


def load_closed_loop(machine: Any = None, **options: Any) -> Any:
    """Build a closed-loop machine: the hybrid machine (default) or the planar five-bar.

    Args:
        machine: ``None`` or ``"hybrid5dof"`` (the whole hybrid machine, reference parameters), a
            :class:`Params` (the hybrid machine with those), ``"five_bar"`` or a
            ``FiveBarParams`` (the five-bar of :mod:`hybrid5dof.machines.five_bar`); also accepted
            as ``params=``.
        **options: the chosen loader's keyword options (solver settings, e.g. ``baumgarte``).

    Raises:
        InvalidInput: an unknown machine name or parameter type (the message lists the valid names).
    """
    from .machines.five_bar import FiveBarParams, load_five_bar

    if "params" in options:  # load_closed_loop(params=...) as in SPEC §7
        if machine is not None:
            raise InvalidInput(f"give the machine or params=, not both (got {machine!r} and params=)")
        machine = options.pop("params")
    name = machine if isinstance(machine, str) else None
    if machine is None or isinstance(machine, Params) or name == "hybrid5dof":
        return _load_hybrid_closed_loop(None if name else machine, **options)
    if isinstance(machine, FiveBarParams) or name == "five_bar":
        return load_five_bar(None if name else machine, **options)
    shown = repr(machine) if name is not None else f"of type {type(machine).__name__}"
    raise InvalidInput(
        f"unknown closed-loop machine {shown}; valid machines: {list(CLOSED_LOOP_MACHINES)} "
        "(or a Params / FiveBarParams parameter set)"
    )


def __getattr__(name: str) -> Any:
    if name == "simulate_batch":  # the compiled backend's batch runner: numba loads on first use only
        from .machines.hybrid5dof.compiled.batch import simulate_batch

        globals()[name] = simulate_batch
        return simulate_batch
    if name in _LAZY_MODULES:
        module = importlib.import_module(f".{name}", __name__)
        globals()[name] = module
        return module
    raise AttributeError(f"module 'hybrid5dof' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY_MODULES))
