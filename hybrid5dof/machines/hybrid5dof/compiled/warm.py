"""A two-step run of every kernel with the argument types of real runs: compiles or loads the cache."""

from __future__ import annotations

from types import ModuleType

import numpy as np

from .layout import parameter_vector

__all__ = ["warm_up"]


def warm_up(kernels: ModuleType, *, batch: bool = False) -> None:
    """Call :func:`kernels.integrate` (and with ``batch`` :func:`kernels.integrate_batch`) on a tiny problem."""
    from ..params import REFERENCE

    p = parameter_vector(REFERENCE)
    friction = np.zeros(11)
    friction[10] = 1e-2
    cp = np.zeros(25)
    cp[:10] = 1.0
    rows = np.zeros((5, 5))
    q0, v0, x0 = np.zeros(5), np.zeros(5), np.zeros(0)
    out = np.empty((3, 5))
    summary = np.empty((4, 5))
    kernels.integrate(0, cp, 0, x0, q0, v0, rows, rows, rows, p, friction, False, p, friction, False, 1e-3, 2, True,
                      0, 1e4, True, out, out, out, out, summary, np.zeros((0, 3)), np.zeros(2))
    if not batch:
        return
    status = np.zeros((1, 3), dtype=np.int64)
    full = np.empty((1, 3, 5))
    kernels.integrate_batch(0, cp, 0, x0, q0, v0, rows, rows, rows, p, friction, False, p[None, :], friction[None, :],
                            False, 1e-3, 2, True, 0, 1e4, summary[None], status, True, full, full, full, full,
                            np.zeros((3, 3)), np.zeros(2))
