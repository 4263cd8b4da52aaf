"""Cutting loads: an external wrench at the tool, applied to the plant as joint efforts τ_ext = Jᵀ(q) w.

:class:`ToolWrench` is a ``disturbance(t, q, v) -> tau_ext`` for :func:`hybrid5dof.simulate`, for any
robot with a tool frame: the wrench w = (force, moment) [N, N·m] acts at the tool frame's origin (the
tool tip), given in the tool frame (``frame="tool"``: z along the tool axis, x and y across it) or
in the base frame (``frame="base"``). By virtual work, τ_ext = Jᵀ w with the matching Jacobian of
``robot.jacobian`` (``"local"`` for the tool frame, ``"local_world_aligned"`` for base axes).

Spindle-periodic loads: with ``spindle_hz`` > 0 the force across the tool axis turns with the
spindle (angle θ = 2π f t), as the radial force of a rotating cutter does seen from the tool frame,
and every component is modulated by ``1 + ripple·cos(teeth·θ)`` (the tooth-passing ripple).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_finite_float, as_vector, positive_int
from .errors import InvalidInput

__all__ = ["FRAMES", "ToolWrench"]

Array = NDArray[np.float64]

#: ``frame=`` choices and the Jacobian reference each uses.
FRAMES = {"tool": "local", "base": "local_world_aligned"}


class ToolWrench:
    """A constant or spindle-periodic wrench on the tool, as a ``disturbance`` for ``simulate``.

    Args:
        robot: the plant's robot (``robot.jacobian(q, reference)``, 6 × nv, rows [linear; angular]).
        force: force on the tool (3,) [N] (exerted by the workpiece on the tool).
        moment: moment on the tool about its origin (3,) [N·m].
        frame: ``"tool"`` (components along the tool frame's axes) or ``"base"``.
        spindle_hz: spindle rotation frequency [Hz] (0: a constant wrench); only with ``frame="tool"``.
        teeth: cutting edges (tooth-passing frequency = teeth · spindle_hz).
        ripple: relative amplitude of the tooth-passing modulation, in [0, 1].

    Raises:
        InvalidInput: non-finite values, an unknown frame, a negative frequency, bad teeth or ripple.
    """

    def __init__(self, robot: Any, force: Any, moment: Any = (0.0, 0.0, 0.0), *, frame: str = "tool",
                 spindle_hz: float = 0.0, teeth: int = 1, ripple: float = 0.0) -> None:
        if frame not in FRAMES:
            raise InvalidInput(f"frame must be one of {sorted(FRAMES)}, got {frame!r}")
        self.robot, self.frame = robot, frame
        self.force = as_vector(force, 3, "force")
        self.moment = as_vector(moment, 3, "moment")
        self.spindle_hz = as_finite_float(spindle_hz, "spindle_hz")
        self.ripple = as_finite_float(ripple, "ripple")
        if self.spindle_hz < 0.0:
            raise InvalidInput(f"spindle_hz must be ≥ 0 Hz, got {self.spindle_hz!r}")
        if self.spindle_hz > 0.0 and frame != "tool":
            raise InvalidInput("a spindle-periodic load turns about the tool axis: use frame='tool'")
        if not 0.0 <= self.ripple <= 1.0:
            raise InvalidInput(f"ripple must lie in [0, 1], got {self.ripple!r}")
        self.teeth = positive_int(teeth, "teeth")  # bool refused too
        self._reference = FRAMES[frame]

    def wrench(self, t: float) -> Array:
        """The wrench (6,) [N, N·m] at time ``t`` [s], in the chosen frame: [force; moment]."""
        force, moment = self.force.copy(), self.moment.copy()
        if self.spindle_hz > 0.0:
            angle = 2.0 * math.pi * self.spindle_hz * t
            c, s = math.cos(angle), math.sin(angle)
            force[:2] = c * self.force[0] - s * self.force[1], s * self.force[0] + c * self.force[1]
            scale = 1.0 + self.ripple * math.cos(self.teeth * angle)
            force, moment = force * scale, moment * scale
        return np.concatenate([force, moment])

    def __call__(self, t: float, q: Array, v: Array) -> Array:
        """τ_ext = J(q)ᵀ w(t) (nv,) [N or N·m]."""
        jacobian = np.asarray(self.robot.jacobian(q, self._reference), dtype=float)
        return jacobian.T @ self.wrench(t)

    def describe(self) -> dict[str, Any]:
        """JSON-able description (SI)."""
        return {"force_N": self.force.tolist(), "moment_Nm": self.moment.tolist(), "frame": self.frame,
                "spindle_hz": self.spindle_hz, "teeth": self.teeth, "ripple": self.ripple}
