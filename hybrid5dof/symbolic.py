"""Short import path of :mod:`hybrid5dof.machines.hybrid5dof.symbolic` (re-exports only; sympy loads on first use)."""

from .machines.hybrid5dof.symbolic import *  # noqa: F403
from .machines.hybrid5dof.symbolic import __all__  # noqa: F401
