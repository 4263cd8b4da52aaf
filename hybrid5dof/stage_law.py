"""The per-stage control law the integrators call, built from a controller's ``compute``.

:func:`stage_law` checks the controller once (its first call's result, at the start state)
and returns ``law(t, i, q, v, x) -> (tau, x_dot)``, a :data:`Law` that wraps reference row
``i`` of arrays precomputed before the run in a :class:`hybrid5dof.trajectory.JointSample`
and calls :meth:`hybrid5dof.control.Controller.compute`. Nothing is checked per stage: the
inputs come from the integrator (float64, right shapes), and a controller that turns
non-finite later makes the state diverge, which the integrators report.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from .control.base import Controller, check_output
from .errors import InvalidInput
from .trajectory import JointSample

__all__ = ["Law", "stage_law"]

Array = NDArray[np.float64]

#: ``law(t, i, q, v, x) -> (tau, x_dot)``: the control law at time ``t`` [s] on reference row ``i``,
#: measured ``q``, ``v`` (nv,) and controller state ``x`` (n_states,); ``tau`` (nv,) may be a
#: buffer the law reuses at its next call (the integrators copy it).
Law = Callable[[float, int, Array, Array, Array], tuple[Array, Array]]


def stage_law(controller: Controller, q_rows: Array, qd_rows: Array, qdd_rows: Array, *,
              q0: Array, v0: Array, x0: Array) -> Law:
    """The law over reference rows ``(M, nv)``, after one checked call at ``t = 0`` on row 0.

    Args:
        controller: a :class:`~hybrid5dof.control.Controller`.
        q_rows, qd_rows, qdd_rows: the reference at every stage time, finite float64 (M, nv).
        q0, v0: the start state (nv,); x0: the controller's start state (n_states,).

    Raises:
        InvalidInput: ``controller`` is not a Controller, or its first result is not a pair of
            finite arrays of shapes (nv,), (n_states,) (the message names it and the shapes).
    """
    if not isinstance(controller, Controller):
        raise InvalidInput(
            "controller must be a hybrid5dof.control.Controller (subclass it and implement "
            f"compute(t, q, v, reference, x) -> (tau, x_dot)), got {type(controller).__name__} {controller!r:.60}"
        )
    nv = q_rows.shape[1]
    if controller.nv != nv:
        hint = " (a subclass sets self.nv, its number of joints, in __init__)" if controller.nv == 0 else ""
        raise InvalidInput(f"the {controller.name} drives nv = {controller.nv} joints, the robot has {nv}{hint}")
    compute = controller.compute
    check_output(controller, compute(0.0, q0, v0, JointSample(q_rows[0], qd_rows[0], qdd_rows[0]), x0), 0.0)

    # each row is wrapped once: RK4's two middle stages share a row, and a step's last stage is
    # the next step's first (the sample is immutable, so sharing it is safe)
    last_row, last_reference = -1, None

    def law(t: float, i: int, q: Array, v: Array, x: Array) -> tuple[Array, Array]:
        nonlocal last_row, last_reference
        if i != last_row:
            last_row, last_reference = i, JointSample(q_rows[i], qd_rows[i], qdd_rows[i])
        return compute(t, q, v, last_reference, x)

    return law

