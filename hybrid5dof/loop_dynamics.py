"""Old import path of :mod:`hybrid5dof.machines.hybrid5dof.loop_dynamics` (re-exports only)."""

from .machines.hybrid5dof.loop_dynamics import *  # noqa: F403
from .machines.hybrid5dof.loop_dynamics import __all__  # noqa: F401
