"""Plants the simulator integrates: a robot's forward dynamics, or a closed-loop machine's.

* :class:`SerialPlant`: a :class:`hybrid5dof.Robot` — Pinocchio's ABA on its model, with its joint
  friction; state ``[q, v]``.
* :class:`DynamicsPlant`: any other dynamics object with ``forward_dynamics(q, v, tau)`` (e.g. a
  closed-loop machine in its robot's coordinates, ``load_closed_loop().serial_model()``): its own
  forward dynamics (its friction included), never the ABA of whatever ``.model`` it carries.
* :class:`ClosedLoopPlant`: a machine with its loops closed (a
  :class:`hybrid5dof.machine.ClosedLoopModel`, from the robot's machine hooks); state ``[q_tree, v_tree]``.

Every plant adds the disturbance; the robot's friction is applied once, where its dynamics put it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .errors import InvalidInput
from .machine import ClosedLoopModel
from .robot import Robot

__all__ = ["ClosedLoopPlant", "Disturbance", "DynamicsPlant", "SerialPlant", "plant_dynamics"]

Array = NDArray[np.float64]
Disturbance = Callable[[float, Array, Array], Any]


class SerialPlant:
    """Forward dynamics (ABA) of a :class:`hybrid5dof.Robot`'s model, with joint friction and a disturbance.

    ``q̈ = ABA(q, v, τ + τ_ext(t, q, v) − τ_f(v))`` with the plant's joint friction ``τ_f``
    (``robot.friction``, viscous + smooth Coulomb; none for robots without it).
    """

    def __init__(self, robot: Any, disturbance: Disturbance | None) -> None:
        self.model = robot.model
        self.data = robot.model.createData()  # own data: the controller may use robot.data
        self.n = int(robot.nv)
        self.size = 2 * self.n
        self.joint_names = list(robot.joint_names)  # robot joints, those of the recorded q̈ and τ
        self.names = [f"{name} position" for name in robot.joint_names] + [
            f"{name} velocity" for name in robot.joint_names
        ]
        friction = getattr(robot, "friction", None)  # hybrid5dof.friction.JointFriction
        self.friction = None if friction is None or friction.is_zero else friction
        self.disturbance = disturbance
        self.effort = np.zeros(self.n)
        self.plain = disturbance is None and self.friction is None  # τ goes to ABA untouched

    def initial_state(self, q0: Array, v0: Array) -> Array:
        """Mechanical state ``[q, v]`` at t0, shape (2 nv,)."""
        return np.concatenate([q0, v0])

    def measure(self, y: Array) -> tuple[Array, Array]:
        """Robot ``(q, v)`` from the mechanical state (views, no copy)."""
        return y[: self.n], y[self.n :]

    def applied_effort(self, t: float, q: Array, v: Array, tau: Array) -> Array:
        """Total joint effort: command + disturbance − friction, shape (nv,) (a buffer)."""
        effort = self.effort
        effort[:] = tau
        if self.disturbance is not None:
            external = np.asarray(self.disturbance(t, q, v), dtype=float)
            if external.shape != (self.n,):
                raise InvalidInput(f"disturbance(t, q, v) must return shape ({self.n},), got {external.shape}")
            if not np.all(np.isfinite(external)):
                raise InvalidInput(f"disturbance(t, q, v) must return finite efforts [N or N·m], got {external} "
                                   f"at t = {t:.6g} s")
            effort += external
        if self.friction is not None:
            effort -= self.friction.torque(v)
        return effort

    def rate(self, t: float, y: Array, tau: Array, out: Array) -> Array:
        """Write d(y_mech)/dt into ``out``; returns the joint acceleration (a view of ``out``)."""
        n = self.n
        q, v = y[:n], y[n:]
        out[:n] = v
        effort = tau if self.plain else self.applied_effort(t, q, v, tau)
        out[n:] = pin.aba(self.model, self.data, q, v, effort)
        return out[n:]


class DynamicsPlant(SerialPlant):
    """A plant given as a dynamics object: ``q̈ = plant.forward_dynamics(q, v, τ + τ_ext)``.

    Its ``forward_dynamics`` is the truth (its friction included, so none is subtracted here).
    """

    def __init__(self, dynamics: Any, disturbance: Disturbance | None) -> None:
        super().__init__(dynamics, disturbance)
        self.friction = None  # inside dynamics.forward_dynamics
        self.forward_dynamics = dynamics.forward_dynamics

    def rate(self, t: float, y: Array, tau: Array, out: Array) -> Array:
        """Write d(y_mech)/dt into ``out``; returns the joint acceleration (a view of ``out``)."""
        n = self.n
        q, v = y[:n], y[n:]
        out[:n] = v
        out[n:] = self.forward_dynamics(q, v, self.applied_effort(t, q, v, tau))
        return out[n:]


class ClosedLoopPlant(SerialPlant):
    """A closed-loop machine: the constrained dynamics of its tree (``closed`` integrates it).

    The controller's joint efforts, plus the disturbance, minus the robot's joint friction, go to
    ``closed.accelerations``, which maps them to the machine's actuators (virtual work for the
    hybrid machine: ``[F1, F2] = (∂X/∂φ)⁻ᵀ [τ1, τ2]``).
    """

    def __init__(self, robot: Any, closed: ClosedLoopModel, disturbance: Disturbance | None) -> None:
        super().__init__(robot, disturbance)
        self.closed = closed
        self.nt = len(closed.tree_names)
        self.size = 2 * self.nt
        self.names = [f"{n} position" for n in closed.tree_names] + [f"{n} velocity" for n in closed.tree_names]

    def initial_state(self, q0: Array, v0: Array) -> Array:
        """Tree state ``[q_tree, v_tree]`` consistent with the loop closures."""
        q_tree, v_tree = self.closed.tree_state(q0, v0)
        return np.concatenate([q_tree, v_tree])

    def measure(self, y: Array) -> tuple[Array, Array]:
        """Robot ``(q, v)`` from the tree state."""
        return self.closed.robot_state(y[: self.nt], y[self.nt : self.size])

    def rate(self, t: float, y: Array, tau: Array, out: Array) -> Array:
        """Write d(y_tree)/dt into ``out``; returns the robot's joint acceleration."""
        nt = self.nt
        q_tree, v_tree = y[:nt], y[nt : self.size]
        q, v = self.measure(y)
        a_tree, a = self.closed.accelerations(q_tree, v_tree, q, self.applied_effort(t, q, v, tau))
        out[:nt] = v_tree
        out[nt : self.size] = a_tree
        return a


def plant_dynamics(plant: Any) -> str:
    """How :func:`hybrid5dof.simulate` integrates ``plant`` (recorded in the History's metadata)."""
    if isinstance(plant, Robot):
        return "Pinocchio ABA of the plant's model"
    return f"{type(plant).__name__}.forward_dynamics"
