"""Old import path of :mod:`hybrid5dof.machines.hybrid5dof.parallel` (re-exports only)."""

from .machines.hybrid5dof.parallel import *  # noqa: F403
from .machines.hybrid5dof.parallel import __all__  # noqa: F401
