"""Which loop :func:`hybrid5dof.simulate` runs: Pinocchio's (the reference) or the machine's compiled one.

``backend="pinocchio"`` always runs the Python loop over Pinocchio; ``"compiled"`` the machine's
compiled loop (``robot.machine.compiled_backend()``) and refuses a run it does not reproduce;
``"auto"`` takes the compiled loop when it can and otherwise records why it did not.
"""

from __future__ import annotations

from typing import Any

from .errors import InvalidInput
from .machine import hooks_of

__all__ = ["BACKENDS", "choose_backend"]

#: The values of ``simulate(..., backend=)``.
BACKENDS = ("pinocchio", "compiled", "auto")


def choose_backend(backend: str, robot: Any, plant: Any, controller: Any, *, closed_loop: bool,
                   disturbance: Any, integrator: str = "rk4") -> tuple[Any, str]:
    """(the compiled backend object or ``None`` for Pinocchio, a note for the History's metadata).

    Raises:
        InvalidInput: an unknown ``backend``, or ``"compiled"`` for a run the machine's compiled loop
            does not reproduce (the message names what is not supported).
    """
    if backend not in BACKENDS:
        raise InvalidInput(f"backend must be one of {list(BACKENDS)}, got {backend!r}")
    if backend == "pinocchio":
        return None, "pinocchio (requested)"
    compiled = hooks_of(robot).compiled_backend()
    if compiled is None:
        reason = f"the robot {getattr(robot, 'name', '')!r} has no compiled backend (its machine hooks offer none)"
    else:
        reason = compiled.why_not(robot, plant, controller, closed_loop=closed_loop, disturbance=disturbance,
                                  integrator=integrator)
    if reason is None:
        return compiled, "compiled"
    if backend == "compiled":
        raise InvalidInput(f"backend='compiled' cannot run this simulation: {reason}; use backend='auto' (falls back "
                           "to Pinocchio) or backend='pinocchio'")
    return None, f"pinocchio (auto: {reason})"
