"""Plants the simulator integrates: the serial chain's or the whole machine's forward dynamics.

The mechanical state is ``[q, v]`` for the serial chain and ``[q_tree, v_tree]`` for the
closed-loop machine; both plants add the disturbance and friction of the simulated robot.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .errors import InvalidInput
from .machines.hybrid5dof.closed_loop import load_closed_loop
from .machines.hybrid5dof.parallel import screw_forces

__all__ = ["ClosedLoopPlant", "Disturbance", "SerialPlant"]

Array = NDArray[np.float64]
Disturbance = Callable[[float, Array, Array], Any]


class SerialPlant:
    """Forward dynamics (ABA) of a serial Pinocchio model, with joint friction and a disturbance.

    ``q̈ = ABA(q, v, τ + τ_ext(t, q, v) − τ_f(v))`` with the plant's joint friction ``τ_f``
    (``robot.friction``, viscous + smooth Coulomb; none for robots without it).
    """

    def __init__(self, robot: Any, disturbance: Disturbance | None) -> None:
        self.model = robot.model
        self.data = robot.model.createData()  # own data: the controller may use robot.data
        self.n = int(robot.nv)
        self.size = 2 * self.n
        self.joint_names = list(robot.joint_names)  # serial joints, those of the recorded q̈ and τ
        self.names = [f"{name} position" for name in robot.joint_names] + [
            f"{name} velocity" for name in robot.joint_names
        ]
        friction = getattr(robot, "friction", None)  # hybrid5dof.dynamics.JointFriction
        self.friction = None if friction is None or friction.is_zero else friction
        self.disturbance = disturbance
        self.effort = np.zeros(self.n)
        self.plain = disturbance is None and self.friction is None  # τ goes to ABA untouched

    def initial_state(self, q0: Array, v0: Array) -> Array:
        """Mechanical state ``[q, v]`` at t0, shape (2 nv,)."""
        return np.concatenate([q0, v0])

    def measure(self, y: Array) -> tuple[Array, Array]:
        """Serial ``(q, v)`` from the mechanical state (views, no copy)."""
        return y[: self.n], y[self.n :]

    def applied_effort(self, t: float, q: Array, v: Array, tau: Array) -> Array:
        """Total serial joint effort: command + disturbance − friction, shape (nv,) (a buffer)."""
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
        """Write d(y_mech)/dt into ``out``; returns the serial acceleration (a view of ``out``)."""
        n = self.n
        q, v = y[:n], y[n:]
        out[:n] = v
        effort = tau if self.plain else self.applied_effort(t, q, v, tau)
        out[n:] = pin.aba(self.model, self.data, q, v, effort)
        return out[n:]


class ClosedLoopPlant(SerialPlant):
    """Constrained dynamics of the whole machine (both parallel loops closed).

    The serial joint efforts τ are mapped to the actuators by virtual work:
    ``[F1, F2] = (∂X/∂φ)⁻ᵀ [τ1, τ2]``, then ``[F1, F2, τ3, τ4, τ5]`` drive the tree.
    """

    def __init__(self, robot: Any, disturbance: Disturbance | None) -> None:
        super().__init__(robot, disturbance)
        if robot.params is None:
            raise InvalidInput("closed_loop=True needs the hybrid robot (a plant with .params)")
        self.loop = load_closed_loop(robot.params)
        self.params = robot.params
        self.nt = int(self.loop.model.nv)
        self.size = 2 * self.nt
        names = [str(n) for n in list(self.loop.model.names)[1:]]
        self.names = [f"{n} position" for n in names] + [f"{n} velocity" for n in names]
        self.efforts = np.zeros(5)

    def initial_state(self, q0: Array, v0: Array) -> Array:
        """Tree state ``[q_tree, v_tree]`` consistent with the loop closures."""
        q_tree, v_tree, _ = self.loop.tree_state(q0, v0, np.zeros(self.n), check_limits=False)
        return np.concatenate([q_tree, v_tree])

    def measure(self, y: Array) -> tuple[Array, Array]:
        """Serial ``(q, v)`` from the tree state."""
        return self.loop.to_serial(y[: self.nt], y[self.nt :])

    def rate(self, t: float, y: Array, tau: Array, out: Array) -> Array:
        """Write d(y_tree)/dt into ``out``; returns the serial acceleration."""
        nt = self.nt
        q_tree, v_tree = y[:nt], y[nt:]
        q, v = self.measure(y)
        effort = self.applied_effort(t, q, v, tau)
        self.efforts[0], self.efforts[1] = screw_forces(float(q[1]), float(effort[0]), float(effort[1]), self.params.L3)
        self.efforts[2:] = effort[2:]
        out[:nt] = v_tree
        a_tree = self.loop.forward_dynamics(q_tree, v_tree, self.efforts, check_limits=False)
        out[nt:] = a_tree
        # the serial coordinates φ1..φ5 are the tree's last five (loop.to_serial), so q̈ = a_tree[6:]
        return a_tree[6:]
