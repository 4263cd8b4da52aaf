"""Numerical evaluation of the symbolic model (sympy ``lambdify`` to numpy, built once per quantity).

Every function takes one configuration ``q`` (5,) [m, rad], optionally ``v`` (5,), and a parameter
set (the reference :data:`~hybrid5dof.REFERENCE` by default); the serial armature is
``params.rotor_inertia``. These evaluate the derived expressions themselves, for the tests that hold
them against Pinocchio and the report; the simulation uses the generated code instead.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...._checks import as_vector
from ....errors import InvalidInput
from .._resolve import resolve_params
from ..compiled.layout import parameter_vector
from ..params import Params

__all__ = [
    "closed_loop_coriolis_matrix",
    "closed_loop_gravity",
    "closed_loop_mass_matrix",
    "coriolis_matrix",
    "forward_kinematics",
    "gravity",
    "inverse_dynamics",
    "jacobian",
    "mass_matrix",
    "nut_positions",
]

Array = NDArray[np.float64]


@functools.cache
def _compiled(quantity: str) -> Callable[..., Any]:
    import sympy as sp

    from .derive import derive

    model = derive()
    expressions = {
        "M": model.M, "C": model.C, "g": model.g, "T06": model.transforms[-1], "J_tool": model.jacobian_tool,
        "J_base": model.jacobian_base, "M_loop": model.M_loop, "C_loop": model.C_loop, "g_loop": model.g_loop,
        "rnea": model.rnea, "nuts": sp.Matrix(model.nut_positions),
    }
    args = [list(model.q), list(model.dq), list(model.ddq), [model.p[name] for name in model.p]]
    return sp.lambdify(args, expressions[quantity], modules="numpy", cse=True)


def _evaluate(quantity: str, q: Any, params: Params | None, v: Any = None, a: Any = None) -> Array:
    p = parameter_vector(resolve_params(params))
    zeros = np.zeros(5)
    q = as_vector(q, 5, "q")
    v = zeros if v is None else as_vector(v, 5, "v")
    a = zeros if a is None else as_vector(a, 5, "a")
    return np.array(_compiled(quantity)(q, v, a, p), dtype=float)


def mass_matrix(q: Any, params: Params | None = None) -> Array:
    """Serial M(q) (5×5) [kg, kg·m, kg·m²], rotor inertia included."""
    return _evaluate("M", q, params)


def coriolis_matrix(q: Any, v: Any, params: Params | None = None) -> Array:
    """Serial C(q, q̇) (5×5) from the Christoffel symbols of M."""
    return _evaluate("C", q, params, v)


def gravity(q: Any, params: Params | None = None) -> Array:
    """Serial g(q) = ∂V/∂q (5,) [N, N·m]."""
    return _evaluate("g", q, params).reshape(5)


def inverse_dynamics(q: Any, v: Any, a: Any, params: Params | None = None) -> Array:
    """Serial τ = M a + C q̇ + g (5,) from the symbolic Newton–Euler recursion (no friction)."""
    return _evaluate("rnea", q, params, v, a).reshape(5)


def forward_kinematics(q: Any, params: Params | None = None) -> Array:
    """Tool pose T06 (4×4) in the base frame [m]."""
    return _evaluate("T06", q, params)


def jacobian(q: Any, params: Params | None = None, frame: str = "tool") -> Array:
    """Tool Jacobian (6×5, rows [linear; angular]) in tool axes (``"tool"``) or base axes (``"base"``)."""
    if frame not in ("tool", "base"):
        raise InvalidInput(f"frame must be 'tool' or 'base', got {frame!r}")
    return _evaluate("J_tool" if frame == "tool" else "J_base", q, params)


def closed_loop_mass_matrix(q: Any, params: Params | None = None) -> Array:
    """The closed-loop machine's M(q) in φ coordinates (5×5): nuts, blocks and screw rotors included."""
    return _evaluate("M_loop", q, params)


def closed_loop_coriolis_matrix(q: Any, v: Any, params: Params | None = None) -> Array:
    """The closed-loop machine's C(q, q̇) in φ coordinates (5×5), Christoffel symbols of its M."""
    return _evaluate("C_loop", q, params, v)


def closed_loop_gravity(q: Any, params: Params | None = None) -> Array:
    """The closed-loop machine's g(q) in φ (5,): the serial one (the nuts move horizontally)."""
    return _evaluate("g_loop", q, params).reshape(5)


def nut_positions(q: Any, params: Params | None = None) -> Array:
    """(X1, X2) [m] of the parallel pair."""
    return _evaluate("nuts", q, params).reshape(2)
