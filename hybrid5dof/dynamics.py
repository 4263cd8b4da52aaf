"""Batched dynamics: a whole trajectory (N states, arrays N×nq / N×nv) through Pinocchio at once.

The per-state dynamics live on :class:`hybrid5dof.Robot` (``mass_matrix``, ``inverse_dynamics``,
...); the functions here run N states with one ``Data`` and one input check. The joint friction
is :mod:`hybrid5dof.friction`, the model checks :mod:`hybrid5dof.model_checks`, the cheap input
checks :mod:`hybrid5dof._checks`; their names stay importable from here (older code imports them so).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ._checks import as_batch, check_finite_output, fast_pair, fast_triple, fast_vector
from .errors import InvalidInput
from .friction import DEFAULT_COULOMB_VELOCITY_SCALE, JointFriction
from .model_checks import check_mass_matrix, check_model_inertias, singular_pivot, spread_configurations
from .robot import Robot, require_robot

__all__ = [
    "DEFAULT_COULOMB_VELOCITY_SCALE",
    "JointFriction",
    "check_finite_output",
    "check_mass_matrix",
    "check_model_inertias",
    "coriolis_matrix_batch",
    "fast_pair",
    "fast_triple",
    "fast_vector",
    "forward_dynamics_batch",
    "gravity_batch",
    "inverse_dynamics_batch",
    "kinetic_energy_batch",
    "mass_matrix_batch",
    "nonlinear_effects_batch",
    "potential_energy_batch",
    "singular_pivot",
    "spread_configurations",
]

Array = NDArray[np.float64]


# -- batched forms ---------------------------------------------------------------------------
def _batches(robot: Robot, **arrays: tuple[Any, int]) -> tuple[list[Array], bool]:
    """Check each named array as (N, size) (or one state), with one common N (``robot`` a Robot)."""
    require_robot(robot, "the batched dynamics")
    checked, flags = [], []
    for name, (value, size) in arrays.items():
        array, batched = as_batch(value, size, name)
        checked.append(np.ascontiguousarray(array))
        flags.append(batched)
    if len(set(flags)) > 1:
        given = {name: np.shape(value) for name, (value, _) in arrays.items()}
        raise InvalidInput(f"pass every input as one state or every input as an (N, n) array, got shapes {given}")
    counts = {name: a.shape[0] for name, a in zip(arrays, checked, strict=True)}
    if len(set(counts.values())) > 1:
        raise InvalidInput(f"all inputs must have the same number of states N, got {counts}")
    return checked, flags[0]


def _loop(function: Any, robot: Robot, shape: tuple[int, ...], *columns: Array) -> Array:
    model, data = robot.model, robot.data
    out = np.empty((columns[0].shape[0], *shape))
    for k, row in enumerate(zip(*columns, strict=True)):
        out[k] = function(model, data, *row)
    return out


def _unbatch(out: Array, batched: bool) -> Array:
    return out if batched else out[0]


def inverse_dynamics_batch(robot: Robot, Q: Any, V: Any, A: Any) -> Array:
    """Joint efforts τ = M a + C v + g + τ_f(v) for N states, shape (N, nv) (RNEA)."""
    (Q, V, A), batched = _batches(robot, Q=(Q, robot.nq), V=(V, robot.nv), A=(A, robot.nv))
    tau = _loop(pin.rnea, robot, (robot.nv,), Q, V, A)
    if not robot.friction.is_zero:
        tau += robot.friction.torque(V)
    return _unbatch(tau, batched)


def forward_dynamics_batch(robot: Robot, Q: Any, V: Any, TAU: Any) -> Array:
    """Joint accelerations from efforts for N states (ABA of τ − τ_f(v)), shape (N, nv)."""
    (Q, V, TAU), batched = _batches(robot, Q=(Q, robot.nq), V=(V, robot.nv), TAU=(TAU, robot.nv))
    if not robot.friction.is_zero:
        TAU = TAU - robot.friction.torque(V)
    return _unbatch(_loop(pin.aba, robot, (robot.nv,), Q, V, TAU), batched)


def mass_matrix_batch(robot: Robot, Q: Any) -> Array:
    """Joint-space inertia matrices M(q) (rotor inertia included), shape (N, nv, nv)."""
    (Q,), batched = _batches(robot, Q=(Q, robot.nq))
    return _unbatch(_loop(pin.crba, robot, (robot.nv, robot.nv), Q), batched)


def coriolis_matrix_batch(robot: Robot, Q: Any, V: Any) -> Array:
    """Coriolis matrices C(q, v) (Ṁ − 2C skew), shape (N, nv, nv)."""
    (Q, V), batched = _batches(robot, Q=(Q, robot.nq), V=(V, robot.nv))
    return _unbatch(_loop(pin.computeCoriolisMatrix, robot, (robot.nv, robot.nv), Q, V), batched)


def gravity_batch(robot: Robot, Q: Any) -> Array:
    """Generalised gravity g(q) for N states, shape (N, nv)."""
    (Q,), batched = _batches(robot, Q=(Q, robot.nq))
    return _unbatch(_loop(pin.computeGeneralizedGravity, robot, (robot.nv,), Q), batched)


def nonlinear_effects_batch(robot: Robot, Q: Any, V: Any) -> Array:
    """h(q, v) = C v + g + τ_f(v) for N states, shape (N, nv)."""
    (Q, V), batched = _batches(robot, Q=(Q, robot.nq), V=(V, robot.nv))
    h = _loop(pin.nonLinearEffects, robot, (robot.nv,), Q, V)
    if not robot.friction.is_zero:
        h += robot.friction.torque(V)
    return _unbatch(h, batched)


def kinetic_energy_batch(robot: Robot, Q: Any, V: Any) -> Array:
    """Kinetic energy ½ vᵀ M(q) v [J] (rotor inertia included) for N states, shape (N,)."""
    (Q, V), batched = _batches(robot, Q=(Q, robot.nq), V=(V, robot.nv))
    energy = _loop(pin.computeKineticEnergy, robot, (), Q, V)
    if not np.isfinite(energy).all():  # ½ vᵀ M v overflowed: refuse like the dynamics
        k = int(np.flatnonzero(~np.isfinite(energy))[0])
        check_finite_output(energy[k : k + 1], f"the kinetic energy of state {k}", Q[k], V[k])
    return _unbatch(energy, batched)


def potential_energy_batch(robot: Robot, Q: Any) -> Array:
    """Gravitational potential energy [J] for N states, shape (N,); zero as in ``Robot.potential_energy``."""
    (Q,), batched = _batches(robot, Q=(Q, robot.nq))
    return _unbatch(_loop(pin.computePotentialEnergy, robot, (), Q), batched)
