"""The :class:`Controller` interface shared by every joint-space controller, and gain checks.

A controller is a (possibly dynamic) map from the *measured* joint state and the reference
to joint efforts. Internal continuous states (integrators, filters, motor currents) are owned
by the simulator, which integrates ``x_dot`` together with the robot; :meth:`Controller.output`
is therefore pure in ``(t, q, v, reference, x)`` and may be called at any sub-step.

``reference`` is any object with attributes ``q``, ``qd``, ``qdd`` (each shape (nv,)), e.g.
``hybrid5dof.trajectory.JointSample``. Units follow the joints: m, m/s, m/s² for prismatic
joints, rad, rad/s, rad/s² for revolute ones; efforts in N or N·m.

Unchecked fast path (for the simulator's inner loop): :meth:`Controller.output` validates its
inputs and then calls :meth:`Controller._output_unchecked`, the bare law on float64 arrays.
:meth:`Controller._simulation_law` turns the law into a :data:`Law` over reference arrays
precomputed once, ``law(t, i, q, v, qv, x)`` with ``i`` the row of the reference arrays; the
simulator validates the shapes once before the run and calls it at every stage.
:func:`simulation_law` returns that law only when it is consistent with the controller's
``output`` (a subclass overriding ``output`` alone keeps the checked path).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ..dynamics import fast_vector
from ..errors import InvalidInput

__all__ = [
    "Controller",
    "Law",
    "ReferenceLike",
    "as_flag",
    "as_gain",
    "check_reference",
    "controller_law",
    "model_friction",
    "plain_gain",
    "robot_size",
    "simulation_law",
]

Array = NDArray[np.float64]

#: ``law(t, i, q, v, qv, x) -> (tau, x_dot)``: the control law at time ``t`` [s] on reference row
#: ``i``, measured ``q``, ``v`` (nv,), their concatenation ``qv`` (2 nv,) and the state ``x``; no
#: input checks; ``tau`` may be a buffer the law reuses at its next call.
Law = Callable[[float, int, Array, Array, Array, Array], tuple[Array, Array]]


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
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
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


class Controller:
    """Base class of the joint-space controllers.

    Subclasses set :attr:`name` and :attr:`n_states` and implement :meth:`output`
    (and :meth:`initial_state` when ``n_states > 0``).

    Attributes:
        name: a short human-readable name (used in plots and reports).
        n_states: number of internal continuous states the simulator integrates.
        nv: number of joints the controller drives.
    """

    name: str = "controller"
    n_states: int = 0
    nv: int = 0

    def reset(self) -> None:
        """Forget any cached data (the controllers here keep none: their state is ``x``)."""

    def initial_state(self, q: Any, v: Any, reference: Any) -> Array:
        """Internal state at the start time, shape (n_states,).

        Args:
            q: measured joint positions at t0, shape (nv,).
            v: measured joint velocities at t0, shape (nv,).
            reference: the reference sample at t0.
        """
        return np.zeros(self.n_states)

    def output(self, t: float, q: Any, v: Any, reference: Any, x: Any) -> tuple[Array, Array]:
        """Joint efforts and the internal state derivative.

        Args:
            t: time [s].
            q: measured joint positions, shape (nv,).
            v: measured joint velocities, shape (nv,).
            reference: reference sample at ``t`` (``.q``, ``.qd``, ``.qdd``, each (nv,)).
            x: internal state, shape (n_states,).

        Returns:
            ``(tau, x_dot)``: efforts, shape (nv,) [N or N·m], and dx/dt, shape (n_states,).

        Raises:
            InvalidInput: a measurement, the state or the reference has the wrong shape or is not finite.
        """
        q, v = self.check_measurement(q, v)
        x = self.check_state(x)
        qd, qd_dot, qd_ddot = check_reference(reference, self.nv)
        return self._output_unchecked(t, q, v, qd, qd_dot, qd_ddot, x)

    def _output_unchecked(
        self, t: float, q: Array, v: Array, q_ref: Array, qd_ref: Array, qdd_ref: Array, x: Array
    ) -> tuple[Array, Array]:
        """:meth:`output` without input checks: float64 arrays of the right shapes, all finite.

        Subclasses implement it; :meth:`output` is the checks + this, so both give the same bits.
        """
        raise NotImplementedError

    def _simulation_law(self, q_ref: Array, qd_ref: Array, qdd_ref: Array) -> Law:
        """The unchecked law over reference arrays (M, nv), row ``i`` at each call.

        Subclasses may override it to precompute from the whole reference (same results as
        :meth:`_output_unchecked`); this default indexes the rows and calls it.
        """
        unchecked = self._output_unchecked

        def law(t: float, i: int, q: Array, v: Array, qv: Array, x: Array) -> tuple[Array, Array]:
            return unchecked(t, q, v, q_ref[i], qd_ref[i], qdd_ref[i], x)

        return law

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

    def check_plant(self, plant: Any) -> None:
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


def _defining_class(cls: type, attribute: str) -> int:
    """Position in ``cls.__mro__`` of the first class defining ``attribute`` (len(mro) if none)."""
    for position, klass in enumerate(cls.__mro__):
        if attribute in vars(klass):
            return position
    return len(cls.__mro__)


def simulation_law(controller: Any, q_ref: Array, qd_ref: Array, qdd_ref: Array) -> Law | None:
    """The controller's unchecked :data:`Law` over the reference arrays, or ``None`` if it has none.

    ``None`` for duck-typed controllers, and whenever the unchecked path could differ from
    ``output``: the class that provides ``output`` must also provide (or inherit from a subclass)
    ``_output_unchecked``; a specialised ``_simulation_law`` is used only if it is defined at or
    below the class that provides ``_output_unchecked``.

    Args:
        controller: any controller.
        q_ref, qd_ref, qdd_ref: reference rows, float64 arrays (M, nv), finite (checked by the caller).
    """
    if not isinstance(controller, Controller):
        return None
    cls = type(controller)
    unchecked_at = _defining_class(cls, "_output_unchecked")
    if unchecked_at > _defining_class(cls, "output") or cls.__mro__[unchecked_at] is Controller:
        return None
    if _defining_class(cls, "_simulation_law") > unchecked_at:
        return Controller._simulation_law(controller, q_ref, qd_ref, qdd_ref)
    return controller._simulation_law(q_ref, qd_ref, qdd_ref)


def controller_law(controller: Any, q_ref: Array, qd_ref: Array, qdd_ref: Array,
                   make_sample: Callable[[Array, Array, Array], Any]) -> tuple[Law, bool]:
    """The control law over reference rows, and whether it is the unchecked fast path.

    Args:
        controller: a :class:`hybrid5dof.control.Controller` or any object with ``output``.
        q_ref, qd_ref, qdd_ref: reference rows, finite float64 arrays (M, nv).
        make_sample: ``make_sample(q, qd, qdd)`` builds the reference object ``output`` receives
            (used only without a fast path).
    """
    law = simulation_law(controller, q_ref, qd_ref, qdd_ref)
    if law is not None:
        return law, True
    samples = [make_sample(q, qd, qdd) for q, qd, qdd in zip(q_ref, qd_ref, qdd_ref, strict=True)]
    output = controller.output
    # a duck-typed controller's results are checked at every call: a scalar or (1,) x_dot would
    # otherwise broadcast silently into the state, a wrong tau fail deep inside Pinocchio
    name = getattr(controller, "name", type(controller).__name__)
    tau_shape, x_shape = (q_ref.shape[1],), (int(getattr(controller, "n_states", 0)),)
    tau_name = f"tau returned by the {name}'s output(t, q, v, reference, x) (one effort per joint)"
    stateful = x_shape[0] > 0
    x_name = f"x_dot returned by the {name}'s output(t, q, v, reference, x) (n_states = {x_shape[0]})"

    def checked_law(t: float, i: int, q: Array, v: Array, qv: Array, x: Array) -> tuple[Array, Array]:
        result = output(t, q, v, samples[i], x)
        try:
            tau, x_dot = result
        except (TypeError, ValueError) as exc:
            raise InvalidInput(f"the {name}'s output(t, q, v, reference, x) must return a pair (tau, x_dot), "
                               f"got {result!r}") from exc
        try:
            # with no states x_dot is never read: only tau needs the check
            return fast_vector(tau, tau_shape, tau_name), (fast_vector(x_dot, x_shape, x_name) if stateful else x_dot)
        except InvalidInput as exc:
            raise InvalidInput(f"at t = {t:.6g} s: {exc}") from exc

    return checked_law, False


def plain_gain(gain: Array) -> float | list[float]:
    """A gain for :meth:`Controller.describe`: one float when all joints share it, else a list."""
    if np.all(gain == gain[0]):
        return float(gain[0])
    return [float(g) for g in gain]


def model_friction(robot: Any, v: Array) -> Array:
    """Joint friction efforts the controller's model believes in at velocity ``v``, shape (nv,).

    ``robot.friction_torque(v)`` (viscous + smooth Coulomb, from ``params`` for the hybrid
    robot) when the model has one, zeros otherwise.
    """
    friction_torque = getattr(robot, "friction_torque", None)
    if friction_torque is None:
        return np.zeros(robot.nv)
    return np.asarray(friction_torque(v), dtype=float)
