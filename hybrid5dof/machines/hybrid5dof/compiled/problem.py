"""From a robot, its plant and a controller to the compiled kernel's arguments (or why not).

:func:`plan` checks that a run is one the kernel reproduces — the hybrid machine's serial chain or
closed loop as plant and controller model, one of the four built-in controllers, no Python
disturbance — and packs the numbers: parameter vectors (:mod:`.layout`), friction rows
``[viscous (5), coulomb (5), v_s]`` and the controller's gains. A robot's Pinocchio model is
compared with the closed form at a probe state, so a model edited behind its ``params`` is refused
rather than simulated wrongly (at every call; what depends on the params only is computed once per robot).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..params import JOINT_NAMES, Params
from .layout import parameter_vector

__all__ = ["Plan", "Unsupported", "friction_row", "model_vector", "plan"]

Array = NDArray[np.float64]

_PROBE_Q = np.array([0.31, 0.27, 0.42, -0.7, 1.1])
_PROBE_V = np.array([0.2, -0.5, 0.3, 0.9, -1.3])
_PROBE_A = np.array([-1.1, 0.7, 0.4, -2.0, 1.5])


class Unsupported(Exception):
    """The run is not one the compiled backend reproduces; the message says what is not supported."""


@dataclass
class Plan:
    """Kernel arguments of one run, all but the reference rows and the initial state."""

    kind: int
    gains: Array
    n_states: int
    controller_p: Array
    controller_friction: Array
    controller_loop: bool
    plant_p: Array
    plant_friction: Array
    plant_loop: bool


def friction_row(friction: Any) -> Array:
    """``[viscous (5), coulomb (5), v_s]`` of a :class:`hybrid5dof.dynamics.JointFriction` (or zeros)."""
    row = np.zeros(11)
    row[10] = 1e-2
    if friction is not None:
        row[:5] = np.asarray(friction.viscous, dtype=float)
        row[5:10] = np.asarray(friction.coulomb, dtype=float)
        row[10] = float(friction.velocity_scale)
    return row


@dataclass
class _Probe:
    """What one robot's check needs beside its model: ``p`` and the closed form at the probe state."""

    params: Params
    armature: bytes
    p: Array
    M: Array
    tau: Array
    model: Any
    data: Any


# per robot object (its params are frozen; its model is compared again at every call)
_PROBES: weakref.WeakKeyDictionary[Any, _Probe] = weakref.WeakKeyDictionary()


def _probe(robot: Any, params: Params, armature: Array) -> _Probe:
    """The robot's parameter vector and closed-form M, τ at the probe state, remembered per robot."""
    from . import _generated as gen

    found = _PROBES.get(robot)
    if found is not None and found.params is params and found.armature == armature.tobytes() \
            and found.model is robot.model and len(found.data.oMi) == robot.model.njoints:
        return found
    p = parameter_vector(params, armature)
    M, tau = np.empty((5, 5)), np.empty(5)
    gen.mass_matrix(_PROBE_Q, p, M)
    gen.rnea(_PROBE_Q, _PROBE_V, _PROBE_A, p, tau)
    found = _Probe(params, armature.tobytes(), p, M, tau, robot.model, robot.model.createData())
    _PROBES[robot] = found
    return found


def _check_against_pinocchio(robot: Any, probe: _Probe, what: str) -> None:
    model, data, M, tau = probe.model, probe.data, probe.M, probe.tau
    M_pin = pin.crba(model, data, _PROBE_Q)
    M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
    tau_pin = pin.rnea(model, data, _PROBE_Q, _PROBE_V, _PROBE_A)
    scale_m, scale_t = 1.0 + np.abs(M_pin).max(), 1.0 + np.abs(tau_pin).max()
    if np.abs(M - M_pin).max() > 1e-9 * scale_m or np.abs(tau - tau_pin).max() > 1e-9 * scale_t:
        raise Unsupported(f"the {what}'s Pinocchio model differs from the closed form of its params "
                          "(a model edited after loading?)")


def model_vector(robot: Any, what: str) -> tuple[Array, Array, bool]:
    """(parameter vector, friction row, closed loop?) of a controller model or plant, else Unsupported."""
    from ....robot import Robot
    from ..loop_serial import SerialLoopDynamics

    if type(robot) is SerialLoopDynamics:
        return parameter_vector(robot.params), friction_row(robot.friction), True
    if type(robot) is not Robot:
        raise Unsupported(f"the {what} is a {type(robot).__name__}; the compiled backend knows the hybrid "
                          "machine's serial chain (hybrid5dof.load) and closed loop (serial_model()) only")
    params = getattr(robot, "params", None)
    if not isinstance(params, Params) or robot.nq != 5 or robot.nv != 5 or tuple(robot.joint_names) != JOINT_NAMES:
        raise Unsupported(f"the {what} {getattr(robot, 'name', '')!r} is not the hybrid machine's serial chain")
    probe = _probe(robot, params, np.asarray(robot.model.armature, dtype=float))
    _check_against_pinocchio(robot, probe, what)
    return probe.p, friction_row(getattr(robot, "friction", None)), False


def _controller(controller: Any) -> tuple[int, Array, Any]:
    """(kind, gains, model robot or None) of a built-in controller, else Unsupported."""
    from ....control import ComputedTorque, IndependentJointPID, PDGravity, SlidingMode
    from . import kernels_ids as ids

    kind = type(controller)
    if kind is ComputedTorque:
        return ids.COMPUTED_TORQUE, np.concatenate([controller.kp, controller.kd]), controller.robot
    if kind is PDGravity:
        return ids.PD_GRAVITY, np.concatenate([controller.kp, controller.kd]), controller.robot
    if kind is SlidingMode:
        c = controller
        return ids.SLIDING_MODE, np.concatenate([c.lam, c.kd, c.model_error, c.eta, c.boundary]), c.robot
    if kind is IndependentJointPID:
        m, g = controller.motor, controller.pid
        gains = np.concatenate([controller.gear, [m.Ra, m.La, m.Km, m.Kb, g.P, g.I, g.D, g.N, g.prefilter_pole,
                                                  1.0 if controller.prefilter else 0.0]])
        return ids.JOINT_PID, gains, None
    raise Unsupported(f"the controller is a {kind.__name__}; the compiled backend runs ComputedTorque, PDGravity, "
                      "SlidingMode and IndependentJointPID (exact types, not subclasses)")


def plan(robot: Any, plant: Any, controller: Any, *, closed_loop: bool, disturbance: Any) -> Plan:
    """The kernel arguments of a run, or :class:`Unsupported` naming what is not supported."""
    if disturbance is not None:
        raise Unsupported("a disturbance (a Python callable evaluated at every stage) is not supported")
    kind, gains, model = _controller(controller)
    plant_p, plant_friction, plant_is_loop = model_vector(plant, "plant")
    if plant_is_loop and closed_loop:
        raise Unsupported("closed_loop=True with a plant that is the closed loop already (serial_model())")
    if closed_loop:
        plant_p = parameter_vector(plant.params)  # the closed loop's rotors come from params (SPEC §3)
    if model is None:
        controller_p, controller_friction, controller_loop = plant_p, plant_friction, False
    elif model is plant and not closed_loop:  # checked above already
        controller_p, controller_friction, controller_loop = plant_p, plant_friction, plant_is_loop
    else:
        controller_p, controller_friction, controller_loop = model_vector(model, "controller's model")
    n_states = int(getattr(controller, "n_states", 0))
    return Plan(kind, np.ascontiguousarray(gains, dtype=float), n_states, controller_p, controller_friction,
                controller_loop, plant_p, plant_friction, bool(closed_loop or plant_is_loop))
