"""The :class:`Controller` interface shared by every joint-space controller, and gain checks.

A controller is a (possibly dynamic) map from the *measured* joint state and the reference to
joint efforts. A subclass implements **one** method, :meth:`Controller.compute`::

    compute(t, q, v, reference, x) -> (tau, x_dot)

with ``t`` the time [s], ``q``, ``v`` the measured joint positions and velocities (nv,),
``reference`` an object with ``.q``, ``.qd``, ``.qdd`` (each (nv,), e.g. a
:class:`hybrid5dof.trajectory.JointSample`), ``x`` the controller's internal state
(n_states,); it returns the efforts ``tau`` (nv,) [N or N·m per joint] and ``dx/dt``
(n_states,). Units follow the joints: m, m/s, m/s² for prismatic joints, rad, rad/s, rad/s² for
revolute ones.

Internal continuous states (integrators, filters, motor currents) are owned by the simulator,
which integrates ``x_dot`` together with the robot, so ``compute`` must be pure in
``(t, q, v, reference, x)``: it may be called at any integrator stage, in any order.

``compute`` receives float64 arrays of the right shapes, all finite, and does no checks;
:meth:`Controller.output` is the checked entry for callers (inputs converted and checked, the
result's shapes checked, errors naming the controller). ``output`` is not an extension point:
a subclass that overrides it is refused at class creation.
"""

from __future__ import annotations

import abc
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from .._checks import as_float_array
from ..dynamics import fast_vector
from ..errors import InvalidInput
from ..trajectory import JointSample

__all__ = [
    "Controller",
    "ReferenceLike",
    "as_flag",
    "as_gain",
    "check_output",
    "check_reference",
    "model_friction",
    "plain_gain",
    "robot_size",
]

Array = NDArray[np.float64]


class ReferenceLike(Protocol):
    """What a controller reads from a reference sample (duck-typed ``JointSample``)."""

    q: Any
    qd: Any
    qdd: Any


def as_gain(value: Any, size: int, name: str, *, allow_zero: bool = False) -> Array:
    """Return a gain as a finite array of shape (size,), broadcasting a scalar.

    Args:
        value: a scalar or a sequence of ``size`` per-joint values.
        size: number of joints.
        name: the gain's name, used in error messages.
        allow_zero: accept 0 (otherwise gains must be strictly positive).

    Raises:
        InvalidInput: wrong shape, non-numeric, NaN/inf or a non-positive (negative) entry.
    """
    try:
        array = as_float_array(value, name)  # strings, bools and complex numbers refused
    except InvalidInput as exc:
        raise InvalidInput(f"{name} must be a number or a sequence of {size} numbers, got {value!r}") from exc
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.shape != (size,):
        raise InvalidInput(f"{name} must be a scalar or have shape ({size},) (one per joint), got shape {array.shape}")
    for i, entry in enumerate(array):
        bad = not np.isfinite(entry) or entry < 0.0 or (entry == 0.0 and not allow_zero)
        if bad:
            bound = "≥ 0" if allow_zero else "> 0"
            raise InvalidInput(f"{name}[{i}] = {float(entry)!r} is invalid: gains must be finite and {bound}")
    return array


def robot_size(robot: Any, controller: str) -> int:
    """Number of joints ``robot.nv`` of a controller's model, checked to be a robot.

    Raises:
        InvalidInput: ``robot`` has no ``model`` or ``nv`` (e.g. ``None`` or a parameter set).
    """
    if not (hasattr(robot, "model") and hasattr(robot, "nv")):
        raise InvalidInput(f"{controller} needs a robot model (a hybrid5dof.Robot, e.g. hybrid5dof.load()), "
                           f"got {type(robot).__name__} {robot!r:.60}")
    return int(robot.nv)


def as_flag(value: Any, name: str) -> bool:
    """Return ``value`` as a bool, refusing anything but True/False (``"no"`` is not False).

    Raises:
        InvalidInput: ``value`` is not a bool.
    """
    if isinstance(value, bool | np.bool_):
        return bool(value)
    raise InvalidInput(f"{name} must be True or False, got {value!r}")


def check_reference(reference: Any, size: int) -> tuple[Array, Array, Array]:
    """Return ``(q, qd, qdd)`` of a reference sample as finite (size,) arrays.

    Raises:
        InvalidInput: a field is missing, has the wrong shape or holds NaN/inf.
    """
    fields = []
    for field in ("q", "qd", "qdd"):
        if not hasattr(reference, field):
            raise InvalidInput(
                f"reference must have attributes q, qd, qdd (a JointSample); "
                f"{type(reference).__name__} has no {field!r}"
            )
        fields.append(fast_vector(getattr(reference, field), (size,), f"reference.{field}"))
    return fields[0], fields[1], fields[2]


def check_output(controller: Controller, result: Any, t: float) -> tuple[Array, Array]:
    """``result`` of ``controller.compute`` at time ``t`` [s] as finite ``(tau (nv,), x_dot (n_states,))``.

    Raises:
        InvalidInput: not a pair, or an entry of the wrong shape or not finite; the message names
            the controller, the returned value's shape and the expected one.
    """
    where = f"the {controller.name}'s compute(t, q, v, reference, x)"
    try:
        tau, x_dot = result
    except (TypeError, ValueError) as exc:
        raise InvalidInput(f"at t = {t:.6g} s: {where} must return a pair (tau, x_dot), got {result!r:.80}") from exc
    n_states = int(controller.n_states)
    try:
        tau = fast_vector(tau, (controller.nv,), f"tau returned by {where} (one effort per joint)")
        x_dot = fast_vector(x_dot, (n_states,), f"x_dot returned by {where} (n_states = {n_states})")
    except InvalidInput as exc:
        raise InvalidInput(f"at t = {t:.6g} s: {exc}") from exc
    return tau, x_dot


class Controller(abc.ABC):
    """Base class of the joint-space controllers: subclass it and implement :meth:`compute`.

    Set :attr:`nv` (and :attr:`n_states` with :meth:`initial_state` for a dynamic controller) in
    ``__init__``. The other methods have working defaults; override them only when the
    controller needs it (:meth:`describe` for reports, :attr:`fastest_rate` for a stiff
    controller, :meth:`plant_for` / :meth:`check_plant` for a controller that models actuators).

    Attributes:
        name: a short human-readable name (used in plots, reports and error messages).
        n_states: number of internal continuous states the simulator integrates.
        nv: number of joints the controller drives.
    """

    name: str = "controller"
    n_states: int = 0
    nv: int = 0

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "output" in vars(cls):
            # the simulator calls compute, never output: an overridden output would be skipped silently
            raise TypeError(f"{cls.__name__} overrides Controller.output; implement compute(t, q, v, reference, x) "
                            "instead (output is the checked entry around it, not an extension point)")

    @abc.abstractmethod
    def compute(self, t: float, q: Array, v: Array, reference: Any, x: Array) -> tuple[Array, Array]:
        """Joint efforts and the internal state derivative (no input checks; pure).

        Args:
            t: time [s].
            q: measured joint positions, float64 (nv,), finite.
            v: measured joint velocities, float64 (nv,), finite.
            reference: the reference at ``t``: ``.q``, ``.qd``, ``.qdd``, float64 (nv,) each.
            x: internal state, float64 (n_states,).

        Returns:
            ``(tau, x_dot)``: efforts, shape (nv,) [N or N·m], and dx/dt, shape (n_states,).
            ``tau`` may be a buffer the controller reuses at its next call (callers copy it).
        """

    def output(self, t: float, q: Any, v: Any, reference: Any, x: Any) -> tuple[Array, Array]:
        """:meth:`compute` with every input and the result checked (the entry for callers).

        Args:
            t: time [s].
            q: measured joint positions, shape (nv,).
            v: measured joint velocities, shape (nv,).
            reference: reference sample at ``t`` (``.q``, ``.qd``, ``.qdd``, each (nv,)).
            x: internal state, shape (n_states,).

        Returns:
            ``(tau, x_dot)``: efforts (nv,) [N or N·m] and dx/dt (n_states,), finite.

        Raises:
            InvalidInput: an input has the wrong shape or is not finite, or ``compute`` returned
                something else than finite arrays of those shapes (the message names the controller).
        """
        q, v = self.check_measurement(q, v)
        x = self.check_state(x)
        sample = JointSample(*check_reference(reference, self.nv))
        return check_output(self, self.compute(t, q, v, sample, x), t)

    def reset(self) -> None:  # noqa: B027 - an optional hook, empty by default
        """Forget any cached data (the controllers here keep none: their state is ``x``)."""

    def initial_state(self, q: Any, v: Any, reference: Any) -> Array:
        """Internal state at the start time, shape (n_states,) (zeros by default).

        Args:
            q: measured joint positions at t0, shape (nv,).
            v: measured joint velocities at t0, shape (nv,).
            reference: the reference sample at t0.
        """
        return np.zeros(self.n_states)

    def describe(self) -> dict[str, Any]:
        """The controller's name and gains as plain Python values (for logs and reports)."""
        return {"name": self.name}

    # -- what the controller needs from the simulation (hybrid5dof.simulate reads these) ----
    @property
    def fastest_rate(self) -> float | None:
        """|fastest pole| [rad/s] of the controller's own dynamics, or ``None`` if not stiff.

        ``simulate`` refuses a step beyond the integrator's stability bound for it
        (:func:`hybrid5dof.simulation.max_stable_step`).
        """
        return None

    def plant_for(self, robot: Any) -> Any:
        """The plant ``simulate`` drives when given none: ``robot`` unless the actuators add to it.

        Controllers that model actuators (e.g. the motor rotors of
        :class:`~hybrid5dof.control.IndependentJointPID`) return ``robot`` with them added.
        """
        return robot

    def check_plant(self, plant: Any) -> None:  # noqa: B027 - an optional hook: any plant by default
        """Raise :class:`InvalidInput` if ``plant`` cannot be driven by this controller (default: any can)."""

    def check_state(self, x: Any) -> Array:
        """Return ``x`` as a finite (n_states,) array or raise :class:`InvalidInput`."""
        return fast_vector(x, (self.n_states,), "x (controller state)")

    def check_measurement(self, q: Any, v: Any) -> tuple[Array, Array]:
        """Return ``(q, v)`` as finite arrays of shapes (nq,), (nv,) of the controller's robot."""
        robot = getattr(self, "robot", None)
        nq = self.nv if robot is None else int(robot.nq)
        return fast_vector(q, (nq,), "q"), fast_vector(v, (self.nv,), "v")

    def __repr__(self) -> str:
        gains = ", ".join(f"{k}={v}" for k, v in self.describe().items() if k != "name")
        return f"{type(self).__name__}({gains})"


def plain_gain(gain: Array) -> float | list[float]:
    """A gain for :meth:`Controller.describe`: one float when all joints share it, else a list."""
    if np.all(gain == gain[0]):
        return float(gain[0])
    return [float(g) for g in gain]


def model_friction(robot: Any, v: Array) -> Array:
    """Joint friction efforts the controller's model believes in at velocity ``v``, shape (nv,).

    ``robot.friction_torque(v)`` (viscous + smooth Coulomb) when the model has one, zeros otherwise.
    """
    friction_torque = getattr(robot, "friction_torque", None)
    if friction_torque is None:
        return np.zeros(robot.nv)
    return np.asarray(friction_torque(v), dtype=float)
