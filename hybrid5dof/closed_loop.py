"""Old import path of :mod:`hybrid5dof.machines.hybrid5dof.closed_loop` (re-exports only)."""

from .machines.hybrid5dof.closed_loop import *  # noqa: F403
from .machines.hybrid5dof.closed_loop import __all__  # noqa: F401
