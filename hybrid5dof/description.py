"""Old import path of :mod:`hybrid5dof.machines.hybrid5dof.description` (re-exports only)."""

from .machines.hybrid5dof.description import *  # noqa: F403
from .machines.hybrid5dof.description import __all__  # noqa: F401
