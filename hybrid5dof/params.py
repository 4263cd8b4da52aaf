"""Old import path of :mod:`hybrid5dof.machines.hybrid5dof.params` (re-exports only)."""

from .machines.hybrid5dof.params import *  # noqa: F403
from .machines.hybrid5dof.params import __all__  # noqa: F401
