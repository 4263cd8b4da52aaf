"""The compiled simulation backend the hybrid machine offers ``simulate`` (through its hooks).

``simulate(..., backend="compiled" | "auto")`` asks ``robot.machine.compiled_backend()`` for this
object, calls :meth:`CompiledBackend.why_not` (``None`` when the run is supported, else the reason)
and :meth:`CompiledBackend.integrate`, which fills the same record the Pinocchio loop fills
(q, v, q̈, τ at ``t = k·dt``). The reference is precomputed by ``simulate`` at every stage time
(``2k`` rows for RK4's half steps, ``k`` for Euler) and passed as arrays.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ....errors import SimulationDiverged
from ..params import JOINT_NAMES
from .problem import Plan, Unsupported, plan

#: Why the compiled kernel does not take a closed-loop semi-implicit Euler run.
CLOSED_LOOP_EULER = ("the closed-loop machine with semi-implicit Euler: the kernel steps it in φ, the Pinocchio path "
                     "in the tree's coordinates, and the two first-order steps differ by O(dt) (2e-3 rad over 1 s "
                     "of the saddle at 1 ms); RK4 agrees")

__all__ = ["BACKEND", "CLOSED_LOOP_EULER", "CompiledBackend"]

Array = NDArray[np.float64]

# no tool error in the kernel for simulate(): the History computes it from q when asked
_NO_TOOL, _NO_LENGTHS = np.zeros((0, 3)), np.zeros(2)


class CompiledBackend:
    """numba loop of the hybrid machine's serial chain or closed loop, built-in controllers."""

    name = "compiled"

    def __init__(self) -> None:
        # the plan why_not made, for the integrate call that follows it (used once: a model edited
        # between two simulate calls is checked again)
        self._pending: tuple[tuple[Any, ...], Plan] | None = None

    def why_not(self, robot: Any, plant: Any, controller: Any, *, closed_loop: bool = False,
                disturbance: Any = None, integrator: str = "rk4", **_: Any) -> str | None:
        """``None`` if the compiled loop reproduces this run, else what is not supported (one sentence)."""
        if closed_loop and integrator != "rk4":
            return CLOSED_LOOP_EULER
        try:
            setup = plan(robot, plant, controller, closed_loop=closed_loop, disturbance=disturbance)
        except Unsupported as exc:
            return str(exc)
        self._pending = ((robot, plant, controller, closed_loop, disturbance), setup)
        return None

    def _plan(self, robot: Any, plant: Any, controller: Any, closed_loop: bool, disturbance: Any) -> Plan:
        pending, self._pending = self._pending, None
        current = (robot, plant, controller, closed_loop, disturbance)
        if pending is not None and all(a is b for a, b in zip(pending[0], current, strict=True)):
            return pending[1]
        return plan(robot, plant, controller, closed_loop=closed_loop, disturbance=disturbance)

    def integrate(self, robot: Any, plant: Any, controller: Any, *, integrator: str, closed_loop: bool,
                  hold_every: int, dt: float, n_steps: int, threshold: float, q0: Array, v0: Array, x0: Array,
                  q_rows: Array, qd_rows: Array, qdd_rows: Array, record: Any, disturbance: Any = None) -> None:
        """Run the loop and fill ``record.q``, ``.v``, ``.qdd``, ``.tau`` (n_steps + 1, 5): every row, NaN
        past a divergence.

        Raises:
            SimulationDiverged: the state left ``threshold`` or became non-finite (time and component named).
            Unsupported: see :meth:`why_not`.
        """
        from .cache import load_kernels

        setup = self._plan(robot, plant, controller, closed_loop, disturbance)
        kernels = load_kernels()
        # straight into the record's arrays that are contiguous (all four of a Recorder(split=True); q̈, τ of
        # one with states rows, whose q and v views are filled from the kernel's own arrays)
        out = [a if _contiguous(a, n_steps) else np.empty((n_steps + 1, 5))
               for a in (record.q, record.v, record.qdd, record.tau)]
        summary = np.empty((4, 5))
        status, step, component = kernels.integrate(
            *_arguments(setup, q0, v0, x0, q_rows, qd_rows, qdd_rows), setup.plant_p, setup.plant_friction,
            setup.plant_loop, float(dt), int(n_steps), integrator == "rk4", int(hold_every), float(threshold), True,
            *out, summary, _NO_TOOL, _NO_LENGTHS)
        # the rows the kernel wrote: all, or up to the divergence (status 1: `step` valid rows; status 2:
        # the row with the non-finite effort too); the rows beyond are set to NaN
        rows = n_steps + 1 if status == 0 else (int(step) if status == 1 else int(step) + 1)
        for target, source in zip((record.q, record.v, record.qdd, record.tau), out, strict=True):
            if target is not source:
                target[:rows] = source[:rows]
            target[rows:] = np.nan  # never reached: recognisable for the partial History
        raise_status(int(status), int(step), int(component), dt, integrator, threshold)


def _contiguous(array: Any, n_steps: int) -> bool:
    return (isinstance(array, np.ndarray) and array.dtype == np.float64 and array.shape == (n_steps + 1, 5)
            and array.flags.c_contiguous and array.flags.writeable)


def _arguments(setup: Plan, q0: Array, v0: Array, x0: Array, q_rows: Array, qd_rows: Array, qdd_rows: Array
               ) -> tuple[Any, ...]:
    """The kernel's leading arguments (controller and reference), contiguous float64."""
    def rows(a: Array) -> Array:
        return np.ascontiguousarray(a, dtype=float)

    return (setup.kind, setup.gains, setup.n_states, rows(x0).reshape(-1), rows(q0), rows(v0), rows(q_rows),
            rows(qd_rows), rows(qdd_rows), setup.controller_p, setup.controller_friction, setup.controller_loop)


def raise_status(status: int, step: int, component: int, dt: float, integrator: str, threshold: float) -> None:
    """Raise the :class:`SimulationDiverged` a kernel status stands for (nothing for status 0)."""
    if status == 0:
        return
    from ....integrators import divergence_hint

    t = step * dt
    if status == 1:
        name = JOINT_NAMES[component % 5] + (" position" if component < 5 else " velocity")
        raise SimulationDiverged(f"simulation diverged at t = {t:.6g} s ({integrator}, dt = {dt:g} s): {name} "
                                 f"left ±{threshold:g} (SI) or became non-finite; {divergence_hint(integrator)}")
    raise SimulationDiverged(f"simulation diverged at t = {t:.6g} s ({integrator}, dt = {dt:g} s): a non-finite "
                             f"effort or acceleration; {divergence_hint(integrator)}")


#: The one instance the machine's hooks hand out.
BACKEND = CompiledBackend()
