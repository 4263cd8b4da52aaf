"""Serial-model dynamics helpers: joint friction, cheap input checks, model validation, batches.

The per-state dynamics live on :class:`hybrid5dof.Robot` (``mass_matrix``,
``inverse_dynamics``, ...). This module holds what they share and the batched forms
that run a whole trajectory (N states, arrays N×nq / N×nv) through Pinocchio with
one ``Data`` and one input check.

Friction model (per joint, applied in both directions so that
``forward_dynamics(q, v, inverse_dynamics(q, v, a)) == a``)::

    τ_f(v) = b ⊙ v + F_c ⊙ tanh(v / v_s)

``b`` viscous coefficients [N·s/m or N·m·s/rad], ``F_c`` Coulomb levels [N or N·m],
``v_s`` the Coulomb velocity scale [m/s or rad/s]. The smooth ``tanh`` sign keeps
forward dynamics a smooth ODE right-hand side (exact ``sign`` makes it discontinuous
at v = 0 and needs an event-driven stick–slip integrator). Below ``|v| ≈ v_s`` the
Coulomb part behaves like a steep viscous term of slope ``F_c / v_s``: an explicit
integrator needs ``dt ≲ 2 v_s m_eff / F_c`` there (``m_eff`` the effective joint
inertia), so raise ``v_s`` for coarse steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ._checks import as_batch, as_vector
from .errors import InvalidInput, InvalidParameters, SimulationDiverged
from .inertia import check_inertia

if TYPE_CHECKING:  # the Robot imports this module; only the type checker needs the name
    from .robot import Robot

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

#: Default Coulomb velocity scale v_s of the tanh sign [m/s or rad/s].
DEFAULT_COULOMB_VELOCITY_SCALE = 1e-2

_FLOAT64 = np.dtype(np.float64)
_isfinite = math.isfinite


def fast_vector(value: Any, shape: tuple[int], name: str) -> Array:
    """Return ``value`` as a finite float vector of shape ``shape`` = (n,) (cheap for ndarrays).

    A float64 ndarray of the right shape is accepted after one finiteness test on the
    sum of its entries (NaN or ±inf anywhere makes the sum non-finite); anything else,
    or a sum that overflows, goes through :func:`hybrid5dof._checks.as_vector`, which
    converts or raises :class:`InvalidInput` naming the entry.
    """
    try:
        if value.dtype is _FLOAT64 and value.shape == shape and _isfinite(sum(value.tolist())):
            return value
    except AttributeError:  # not an ndarray: convert and check below
        pass
    return as_vector(value, shape[0], name)


def fast_pair(q: Any, v: Any, q_shape: tuple[int], v_shape: tuple[int]) -> tuple[Array, Array]:
    """:func:`fast_vector` of ``q`` (shape ``q_shape``) and ``v`` (shape ``v_shape``), one sum test."""
    try:
        if (
            q.dtype is _FLOAT64
            and v.dtype is _FLOAT64
            and q.shape == q_shape
            and v.shape == v_shape
            and _isfinite(sum(q.tolist() + v.tolist()))
        ):
            return q, v
    except AttributeError:
        pass
    return as_vector(q, q_shape[0], "q"), as_vector(v, v_shape[0], "v")


def fast_triple(
    q: Any, v: Any, w: Any, q_shape: tuple[int], v_shape: tuple[int], w_name: str
) -> tuple[Array, Array, Array]:
    """:func:`fast_vector` of ``q``, ``v`` and ``w`` (``w`` shaped like ``v``), one sum test."""
    try:
        if (
            q.dtype is _FLOAT64
            and v.dtype is _FLOAT64
            and w.dtype is _FLOAT64
            and q.shape == q_shape
            and v.shape == v_shape
            and w.shape == v_shape
            and _isfinite(sum(q.tolist() + v.tolist() + w.tolist()))
        ):
            return q, v, w
    except AttributeError:
        pass
    return as_vector(q, q_shape[0], "q"), as_vector(v, v_shape[0], "v"), as_vector(w, v_shape[0], w_name)


def check_finite_output(out: Array, what: str, q: Array, v: Array) -> Array:
    """Return ``out`` if finite, else raise :class:`SimulationDiverged` naming the state.

    Finite inputs can still overflow (bias forces grow like v², so |v| ≳ 1e150 gives inf and
    ABA then NaN); one float sum catches NaN/inf cheaply, confirmed entry-wise.
    """
    if not _isfinite(sum(out.tolist())) and not np.isfinite(out).all():
        raise SimulationDiverged(
            f"{what} is not finite ({out.tolist()}) at q={q.tolist()}, v={v.tolist()}: "
            "the state overflows double precision"
        )
    return out


def _nonnegative_vector(value: Any, size: int, name: str) -> Array:
    array = as_vector(value, size, name)
    if np.any(array < 0.0):
        raise InvalidParameters(f"{name} entries must be ≥ 0, got {array.tolist()}")
    return array


@dataclass(frozen=True)
class JointFriction:
    """Viscous + smooth-Coulomb joint friction, ``τ_f = b ⊙ v + F_c ⊙ tanh(v / v_s)``.

    Attributes:
        viscous: viscous coefficients ``b``, shape (nv,) [N·s/m or N·m·s/rad], ≥ 0.
        coulomb: Coulomb levels ``F_c``, shape (nv,) [N or N·m], ≥ 0.
        velocity_scale: ``v_s`` of the smooth sign [m/s or rad/s], > 0.
    """

    viscous: Array
    coulomb: Array
    velocity_scale: float = DEFAULT_COULOMB_VELOCITY_SCALE
    is_zero: bool = field(init=False)

    def __post_init__(self) -> None:
        nv = np.asarray(self.viscous).size
        object.__setattr__(self, "viscous", _nonnegative_vector(self.viscous, nv, "viscous friction"))
        object.__setattr__(self, "coulomb", _nonnegative_vector(self.coulomb, nv, "Coulomb friction"))
        scale = self.velocity_scale
        if not (isinstance(scale, (int, float)) and math.isfinite(scale) and scale > 0.0):
            raise InvalidParameters(f"Coulomb velocity scale must be a finite number > 0, got {scale!r}")
        object.__setattr__(self, "is_zero", not (np.any(self.viscous) or np.any(self.coulomb)))

    @classmethod
    def zero(cls, nv: int) -> JointFriction:
        """No friction on ``nv`` joints."""
        return cls(np.zeros(nv), np.zeros(nv))

    @classmethod
    def from_params(cls, params: Any, velocity_scale: float = DEFAULT_COULOMB_VELOCITY_SCALE) -> JointFriction:
        """Friction from any parameter set with ``viscous_friction`` and ``coulomb_friction`` sequences (nv,)."""
        return cls(np.array(params.viscous_friction, float), np.array(params.coulomb_friction, float), velocity_scale)

    @property
    def nv(self) -> int:
        """Number of joints."""
        return int(self.viscous.size)

    def torque(self, v: Array) -> Array:
        """Friction efforts at joint velocities ``v``, shape (nv,) or (N, nv); opposes motion."""
        return self.viscous * v + self.coulomb * np.tanh(v / self.velocity_scale)


# -- validation of a model before use ------------------------------------------------------
def check_model_inertias(model: pin.Model) -> None:
    """Raise :class:`InvalidParameters` naming the joint if a body's inertia is not physical.

    Pinocchio never validates inertias; a negative mass or an indefinite tensor gives an
    indefinite mass matrix and garbage accelerations.
    """
    for joint_id in range(1, model.njoints):
        inertia = model.inertias[joint_id]
        name = f"body of joint {model.names[joint_id]!r}"
        check_inertia(name, float(inertia.mass), np.array(inertia.lever), np.array(inertia.inertia))


def spread_configurations(lower: Array, upper: Array) -> list[Array]:
    """Three fixed configurations spread over the joint ranges ``[lower, upper]``, each shape (n,).

    An infinite bound (an unlimited joint) counts as ±π. Used to probe a model's mass matrix.
    """
    low = np.where(np.isfinite(lower), lower, -math.pi)
    high = np.where(np.isfinite(upper), upper, math.pi)
    pattern = np.array([0.29, 0.71, 0.43, 0.87, 0.13, 0.61, 0.37])
    return [low + np.resize(np.roll(pattern, k), low.size) * (high - low) for k in range(3)]


def _probe_configurations(robot: Robot) -> list[Array]:
    """Neutral and, for nq = nv, :func:`spread_configurations` over the robot's joint ranges."""
    neutral = robot.neutral()
    if robot.nq != robot.nv:
        return [neutral]
    return [neutral] + spread_configurations(robot.q_lower, robot.q_upper)


def check_mass_matrix(robot: Robot, configurations: list[Array] | None = None) -> None:
    """Raise :class:`InvalidParameters` naming the joint if M(q) is not positive definite.

    The check factors M = L D Lᵀ at a few configurations (neutral and three fixed points
    spread over the joint ranges, unless given). The first joint ``k`` whose pivot
    ``D_k`` is ≤ 1e-10·max(diag M) cannot be accelerated independently of the joints
    before it: e.g. all links beyond a prismatic joint massless, or a revolute joint whose
    subtree has no rotational inertia about its axis (and no rotor inertia). Forward
    dynamics is then undefined (Pinocchio returns NaN). A model singular only at isolated
    configurations would pass; such parameter sets are not physical machines.
    """
    probes = _probe_configurations(robot) if configurations is None else [robot.check_q(q) for q in configurations]
    for q in probes:
        M = np.array(pin.crba(robot.model, robot.data, q))
        failure = singular_pivot(M)
        if failure is not None:
            k, pivot, tolerance = failure
            raise InvalidParameters(
                f"joint {robot.joint_names[min(k, len(robot.joint_names) - 1)]!r} (velocity index {k}) "
                f"gives a singular mass matrix (pivot {pivot:.3g} ≤ {tolerance:.3g} "
                f"at q={np.round(q, 6).tolist()}): "
                "the bodies it moves carry no inertia along its axis; give them mass/inertia or a rotor inertia"
            )


def singular_pivot(M: Array) -> tuple[int, float, float] | None:
    """First pivot of the L D Lᵀ factorisation of ``M`` (n, n) that is ≤ 1e-10·max(diag M).

    Returns:
        ``(k, pivot, tolerance)`` for the first such index ``k`` (NaN counts as singular), or
        ``None`` when every pivot is above the tolerance (M positive definite).
    """
    tolerance = 1e-10 * max(float(np.max(np.diag(M))), 1e-300)
    work = np.array(M, dtype=float)
    for k in range(work.shape[0]):
        pivot = float(work[k, k])
        if not pivot > tolerance:  # also catches NaN
            return k, pivot, tolerance
        work[k + 1 :, k + 1 :] -= np.outer(work[k + 1 :, k], work[k, k + 1 :]) / pivot
    return None


# -- batched forms ---------------------------------------------------------------------------
def _batches(robot: Robot, **arrays: tuple[Any, int]) -> tuple[list[Array], bool]:
    """Check each named array as (N, size) (or one state), with one common N."""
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
