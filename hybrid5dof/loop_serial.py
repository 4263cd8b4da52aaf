"""Old import path of :mod:`hybrid5dof.machines.hybrid5dof.loop_serial` (re-exports only)."""

from .machines.hybrid5dof.loop_serial import *  # noqa: F403
from .machines.hybrid5dof.loop_serial import __all__  # noqa: F401
