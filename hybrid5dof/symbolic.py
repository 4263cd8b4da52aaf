"""Short import path of :mod:`hybrid5dof.machines.hybrid5dof.symbolic` (re-exports only; sympy loads on first use)."""

from typing import Any

from .machines.hybrid5dof import symbolic as _symbolic
from .machines.hybrid5dof.symbolic import __all__


def __getattr__(name: str) -> Any:
    return getattr(_symbolic, name)


def __dir__() -> list[str]:
    return sorted(__all__)
