"""Exception hierarchy of hybrid5dof.

Every error the toolkit raises on purpose derives from :class:`Hybrid5dofError`.
Errors caused by a bad input value also derive from :class:`ValueError`, so
callers that only know the standard library can still catch them.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "ConvergenceError",
    "Hybrid5dofError",
    "InfeasibleTrajectory",
    "InvalidInput",
    "InvalidParameters",
    "JointLimitViolation",
    "ModelError",
    "OutputError",
    "SimulationDiverged",
    "SingularConfiguration",
    "UnreachablePose",
    "ViewerError",
]


class Hybrid5dofError(Exception):
    """Base class of every error raised by hybrid5dof."""


class InvalidInput(Hybrid5dofError, ValueError):
    """An argument has the wrong shape, type, or a NaN/inf entry."""


class InvalidParameters(InvalidInput):
    """A robot parameter set is physically or geometrically inconsistent."""


class UnreachablePose(InvalidInput):
    """A tool pose or point cannot be reached by the robot."""


class JointLimitViolation(InvalidInput):
    """A joint value lies outside its range."""


class SingularConfiguration(InvalidInput):
    """A configuration is (numerically) singular for the requested map."""


class InfeasibleTrajectory(InvalidInput):
    """A trajectory leaves the joint ranges or another hard limit."""


class ModelError(Hybrid5dofError, ValueError):
    """A robot description (URDF/xacro/DH table) is malformed or unusable."""


class ConvergenceError(Hybrid5dofError, RuntimeError):
    """An iterative solver did not converge."""


class SimulationDiverged(Hybrid5dofError, RuntimeError):
    """A simulation produced non-finite or exploding states, or left the machine's valid region.

    Attributes:
        history: the run up to the last valid sample (a ``hybrid5dof.History``) when
            ``simulate`` could keep one, else ``None``.
    """

    history: Any = None


class ViewerError(Hybrid5dofError, RuntimeError):
    """The meshcat viewer could not be started, joined, or exported."""


class OutputError(Hybrid5dofError, OSError):
    """An output (file or directory) cannot be written; the message names the path and the reason."""
