"""Old import path of :mod:`hybrid5dof.machines.hybrid5dof.loop_kinematics` (re-exports only)."""

from .machines.hybrid5dof.loop_kinematics import *  # noqa: F403
from .machines.hybrid5dof.loop_kinematics import __all__  # noqa: F401
