"""The hybrid machine's symbolic model (sympy, the ``symbolic`` extra): kinematics, M, C, g, closed loop.

:func:`derive` builds the expressions (:class:`~.derive.SymbolicModel`); the evaluators
(:func:`mass_matrix`, :func:`coriolis_matrix`, :func:`gravity`, …) compute them numerically.
sympy is imported on first use only.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "closed_loop_coriolis_matrix",
    "closed_loop_gravity",
    "closed_loop_mass_matrix",
    "coriolis_matrix",
    "derive",
    "forward_kinematics",
    "gravity",
    "inverse_dynamics",
    "jacobian",
    "mass_matrix",
    "nut_positions",
]


def __getattr__(name: str) -> Any:
    if name == "derive":
        from .derive import derive

        return derive
    if name in __all__:
        from . import evaluate

        return getattr(evaluate, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
