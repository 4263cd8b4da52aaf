"""Generic closed-loop core: a closed-loop machine is data (no machine imports here).

* :class:`LoopClosure` — a pair of frames that must coincide (``"point"`` or ``"6d"``);
* :class:`ConstrainedTree`, :func:`build_constrained_tree` — a Pinocchio tree with its closures,
  massless-body regularisation and the tree-level constrained forward dynamics;
* :class:`ClosureMap`, :class:`JacobianClosureMap` — independent coordinates (tree configuration,
  velocity map ``G``, ``Ġ q̇``, the machine's singularity rule);
* :class:`ClosedLoopMachine` — forward and inverse dynamics, M, h, g in the independent coordinates;
* :class:`MachineRobot` (``machine.as_robot()``) — the machine as a robot for ``simulate`` and the
  controllers; :class:`TreeIntegration` — its tree under constrained dynamics (``closed_loop=True``);
* :func:`solver_settings` — the checked solver settings every closed-loop loader takes.
"""

from __future__ import annotations

from .closure_map import ClosureMap, JacobianClosureMap
from .closures import (
    ClosureResidual,
    LoopClosure,
    build_constraints,
    closure_drift,
    closure_jacobian,
    closure_kinematics,
    closure_residuals,
    constraint_jacobian,
)
from .machine import ClosedLoopMachine
from .regularisation import massless_joints, regularisation
from .robot_view import MachineRobot, TreeIntegration
from .settings import SolverSettings, solver_settings
from .tree import ConstrainedTree, build_constrained_tree

__all__ = [
    "ClosedLoopMachine",
    "ClosureMap",
    "ClosureResidual",
    "ConstrainedTree",
    "JacobianClosureMap",
    "LoopClosure",
    "MachineRobot",
    "SolverSettings",
    "TreeIntegration",
    "build_constrained_tree",
    "build_constraints",
    "closure_drift",
    "closure_jacobian",
    "closure_kinematics",
    "closure_residuals",
    "constraint_jacobian",
    "massless_joints",
    "regularisation",
    "solver_settings",
]
