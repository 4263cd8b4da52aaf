"""The :class:`Robot` wrapper around a Pinocchio model, and :func:`load` for this machine.

:class:`Robot` is generic: it wraps any fixed-base Pinocchio model with a named tool
frame (the hybrid robot, a DH-built chain, an example-robot-data arm). :func:`load`
builds the hybrid robot's *equivalent serial chain* (SPEC §2, nq = nv = 5) from the
URDF of the whole machine by locking the parallel-pair joints, whose bodies then
hang on the fixed base and leave the serial dynamics untouched.
"""

from __future__ import annotations

from functools import cached_property
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ._checks import check_finite_output, fast_pair, fast_triple, fast_vector
from .errors import InvalidInput, ModelError
from .friction import JointFriction
from .inertia import check_model_inertias

__all__ = ["REFERENCE_FRAMES", "Robot", "prismatic_joints", "require_robot"]


#: Names accepted by ``reference=`` and their Pinocchio meaning.
REFERENCE_FRAMES = {
    "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
    "local": pin.ReferenceFrame.LOCAL,
    "world": pin.ReferenceFrame.WORLD,
}

Array = NDArray[np.float64]

# Frames that share a name (a link and the joint of the same name) resolve in this order.
_FRAME_PREFERENCE = (pin.FrameType.OP_FRAME, pin.FrameType.BODY, pin.FrameType.FIXED_JOINT, pin.FrameType.JOINT)


def _find_frame(model: pin.Model, name: str) -> int | None:
    matches = [i for i, frame in enumerate(model.frames) if frame.name == name]
    if not matches:
        return None
    return min(matches, key=lambda i: _FRAME_PREFERENCE.index(model.frames[i].type)
               if model.frames[i].type in _FRAME_PREFERENCE else len(_FRAME_PREFERENCE))


def prismatic_joints(model: pin.Model) -> list[bool]:
    """Per joint of ``model`` (universe excluded): True for prismatic (m, N), False otherwise (rad, N·m)."""
    return [joint.shortname().startswith("JointModelP") for joint in list(model.joints)[1:]]


class Robot:
    """A fixed-base robot: a Pinocchio model, its data, geometry and a tool frame.

    Args:
        model: the Pinocchio model (any fixed-base tree).
        tool_frame: name of the frame that :meth:`fk` and :meth:`jacobian` refer to.
        visual_model: visual geometry (optional).
        collision_model: collision geometry (optional).
        name: a human-readable name.
        lower, upper: joint limits (nq,) [m or rad], ``±inf`` for unlimited joints; the model's
            ``lowerPositionLimit`` / ``upperPositionLimit`` when ``None``.
        friction: joint friction applied by the dynamics methods; none when ``None``.
        machine: the machine plug-in's hook object (:class:`hybrid5dof.machine.MachineHooks`) for a
            robot that is one of the toolkit's machines, ``None`` for any other robot.
        params: the machine's parameter set, kept for the user (``robot.params``); generic code
            never reads it.

    Raises:
        ModelError: ``model`` is not a Pinocchio model, or the tool frame does not exist in it.
        InvalidParameters: a body's inertia is not physical (negative or NaN mass, an indefinite
            tensor, …); Pinocchio itself never checks them.
    """

    def __init__(
        self,
        model: pin.Model,
        tool_frame: str,
        *,
        visual_model: pin.GeometryModel | None = None,
        collision_model: pin.GeometryModel | None = None,
        name: str | None = None,
        lower: Any = None,
        upper: Any = None,
        friction: JointFriction | None = None,
        machine: Any = None,
        params: Any = None,
    ) -> None:
        if not isinstance(model, pin.Model):
            raise ModelError(f"model must be a pinocchio.Model, got {type(model).__name__}")
        tool_frame_id = _find_frame(model, tool_frame)
        if tool_frame_id is None:
            frames = sorted({f.name for f in model.frames})
            raise ModelError(f"tool frame {tool_frame!r} is not in the model; frames are {frames}")
        check_model_inertias(model)
        self.model = model
        self.data = model.createData()
        self.tool_frame = tool_frame
        self.tool_frame_id = tool_frame_id
        self.visual_model = visual_model
        self.collision_model = collision_model
        self.params = params
        self.machine = machine
        self.name = name or model.name
        self._lower = None if lower is None else np.array(lower, dtype=float).reshape(model.nq)
        self._upper = None if upper is None else np.array(upper, dtype=float).reshape(model.nq)
        self._friction: JointFriction | None = None
        if friction is not None:
            self.friction = friction

    # -- sizes and names ---------------------------------------------------------------
    @property
    def nq(self) -> int:
        """Number of configuration coordinates."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Number of velocity coordinates."""
        return int(self.model.nv)

    @property
    def joint_names(self) -> list[str]:
        """Names of the joints in the order of ``q`` (universe excluded)."""
        return list(self.model.names)[1:]

    @property
    def q_lower(self) -> Array:
        """Lower joint limits (nq,); ``-inf`` for unlimited joints when the robot was given its limits."""
        if self._lower is not None:
            return self._lower
        return np.array(self.model.lowerPositionLimit, dtype=float)

    @property
    def q_upper(self) -> Array:
        """Upper joint limits (nq,); ``+inf`` for unlimited joints when the robot was given its limits."""
        if self._upper is not None:
            return self._upper
        return np.array(self.model.upperPositionLimit, dtype=float)

    def neutral(self) -> Array:
        """The model's neutral configuration, shape (nq,)."""
        return np.array(pin.neutral(self.model), dtype=float)

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, nq={self.nq}, nv={self.nv}, tool_frame={self.tool_frame!r})"

    # -- input checks -------------------------------------------------------------------
    def check_q(self, q: Any, name: str = "q") -> Array:
        """Return ``q`` as a finite array of shape (nq,) or raise :class:`InvalidInput`."""
        return fast_vector(q, self._q_shape, name)

    def check_v(self, v: Any, name: str = "v") -> Array:
        """Return ``v`` as a finite array of shape (nv,) or raise :class:`InvalidInput`."""
        return fast_vector(v, self._v_shape, name)

    def frame_id(self, frame: str) -> int:
        """Index of frame ``frame``; unknown names raise :class:`InvalidInput` listing the valid ones."""
        frame_index = _find_frame(self.model, frame)
        if frame_index is None:
            frames = sorted({f.name for f in self.model.frames})
            raise InvalidInput(f"unknown frame {frame!r}; valid frames: {frames}")
        return frame_index

    # -- kinematics ---------------------------------------------------------------------
    def frame_placement(self, frame: str, q: Any) -> pin.SE3:
        """Pose of frame ``frame`` in the base frame at configuration ``q`` (a copy)."""
        frame_index = self.frame_id(frame)
        pin.forwardKinematics(self.model, self.data, self.check_q(q))
        return pin.updateFramePlacement(self.model, self.data, frame_index).copy()

    def fk(self, q: Any) -> pin.SE3:
        """Tool pose in the base frame at configuration ``q`` (SE3, SI units)."""
        pin.forwardKinematics(self.model, self.data, self.check_q(q))
        return pin.updateFramePlacement(self.model, self.data, self.tool_frame_id).copy()

    def jacobian(self, q: Any, reference: str = "local_world_aligned", frame: str | None = None) -> Array:
        """Geometric Jacobian of a frame (the tool by default), shape (6, nv), rows [linear; angular].

        Args:
            q: configuration, shape (nq,).
            reference: ``"local_world_aligned"`` (SPEC's J0), ``"local"`` (Jee) or ``"world"``,
                with Pinocchio's meanings.
            frame: frame name; the tool frame when ``None``.
        """
        frame_index, pin_reference = self._jacobian_frame(reference, frame)
        pin.computeJointJacobians(self.model, self.data, self.check_q(q))
        # getFrameJacobian places the frame itself (data.oMf[frame_index]); no updateFramePlacements
        return np.array(pin.getFrameJacobian(self.model, self.data, frame_index, pin_reference))

    def jacobian_derivative(
        self, q: Any, v: Any, reference: str = "local_world_aligned", frame: str | None = None
    ) -> Array:
        """Time derivative dJ/dt of :meth:`jacobian` along velocity ``v``, shape (6, nv).

        For every ``reference`` this is the exact time derivative of the matrix that
        :meth:`jacobian` returns (checked against finite differences); with
        ``"local_world_aligned"``, ``[p̈; ω̇] = J·a + J̇·v`` (classical frame-origin acceleration).

        Args:
            q: configuration, shape (nq,).
            v: joint velocity, shape (nv,).
            reference: ``"local_world_aligned"``, ``"local"`` or ``"world"``.
            frame: frame name; the tool frame when ``None``.
        """
        frame_index, pin_reference = self._jacobian_frame(reference, frame)
        pin.computeJointJacobiansTimeVariation(self.model, self.data, self.check_q(q), self.check_v(v))
        return np.array(pin.getFrameJacobianTimeVariation(self.model, self.data, frame_index, pin_reference))

    def _jacobian_frame(self, reference: str, frame: str | None) -> tuple[int, pin.ReferenceFrame]:
        """Frame index (the tool's when ``frame`` is ``None``) and Pinocchio frame of ``reference``."""
        if reference not in REFERENCE_FRAMES:
            raise InvalidInput(f"reference must be one of {sorted(REFERENCE_FRAMES)}, got {reference!r}")
        return (self.tool_frame_id if frame is None else self.frame_id(frame)), REFERENCE_FRAMES[reference]

    # -- dynamics (the core set; batched forms live in hybrid5dof.dynamics) --------------
    # Inputs go through _checks.fast_vector: a float64 ndarray of the right shape costs one
    # finiteness test; anything else is converted and checked by _checks.as_vector.
    # Rotor inertia is Pinocchio's model.armature, so crba/rnea/aba/kinetic energy include it.
    _friction: JointFriction | None = None

    @cached_property
    def _q_shape(self) -> tuple[int]:
        return (self.nq,)

    @cached_property
    def _v_shape(self) -> tuple[int]:
        return (self.nv,)

    @property
    def friction(self) -> JointFriction:
        """Joint friction applied by the dynamics methods (:class:`hybrid5dof.friction.JointFriction`).

        Defaults to the ``friction=`` given at construction (the machines give theirs), else none;
        assign a ``JointFriction`` to change it.
        """
        friction = self._friction
        if friction is None:
            friction = JointFriction.zero(self.nv)
            self._friction = friction
        return friction

    @friction.setter
    def friction(self, friction: JointFriction) -> None:
        if not isinstance(friction, JointFriction) or friction.nv != self.nv:
            raise InvalidInput(f"friction must be a JointFriction over {self.nv} joints, got {friction!r}")
        self._friction = friction

    def friction_torque(self, v: Any) -> Array:
        """Friction efforts τ_f(v) = b ⊙ v + F_c ⊙ tanh(v / v_s), shape (nv,) [N or N·m]."""
        return self.friction.torque(fast_vector(v, self._v_shape, "v"))

    def mass_matrix(self, q: Any) -> Array:
        """Joint-space inertia matrix M(q) (CRBA, both triangles, rotor inertia included), shape (nv, nv)."""
        # The Python binding of crba copies the upper triangle into the lower one.
        return pin.crba(self.model, self.data, fast_vector(q, self._q_shape, "q"))

    def coriolis_matrix(self, q: Any, v: Any) -> Array:
        """Coriolis/centrifugal matrix C(q, v) with Ṁ − 2C skew-symmetric, shape (nv, nv)."""
        q, v = fast_pair(q, v, self._q_shape, self._v_shape)
        return pin.computeCoriolisMatrix(self.model, self.data, q, v)

    def gravity(self, q: Any) -> Array:
        """Generalised gravity g(q) = ∂V/∂q, shape (nv,) (joint efforts that hold the robot still)."""
        return pin.computeGeneralizedGravity(self.model, self.data, fast_vector(q, self._q_shape, "q"))

    def nonlinear_effects(self, q: Any, v: Any) -> Array:
        """h(q, v) = C(q, v)·v + g(q) + τ_f(v), shape (nv,), so that τ = M a + h."""
        q, v = fast_pair(q, v, self._q_shape, self._v_shape)
        h = pin.nonLinearEffects(self.model, self.data, q, v)
        if not self.friction.is_zero:
            h += self.friction.torque(v)
        return h

    def inverse_dynamics(self, q: Any, v: Any, a: Any) -> Array:
        """Joint efforts τ = M a + C v + g + τ_f(v) (RNEA plus friction), shape (nv,) [N or N·m]."""
        q, v, a = fast_triple(q, v, a, self._q_shape, self._v_shape, "a")
        tau = pin.rnea(self.model, self.data, q, v, a)
        if not self.friction.is_zero:
            tau += self.friction.torque(v)
        return check_finite_output(tau, "inverse dynamics", q, v)

    def forward_dynamics(self, q: Any, v: Any, tau: Any) -> Array:
        """Joint accelerations a = M⁻¹(τ − τ_f(v) − C v − g) (ABA), shape (nv,) [m/s² or rad/s²].

        The exact inverse of :meth:`inverse_dynamics`, friction included.

        Raises:
            InvalidInput: wrong shape, NaN or inf in an argument.
            SimulationDiverged: the result overflows (e.g. |v| ≳ 1e150); the message names the state.
        """
        q, v, tau = fast_triple(q, v, tau, self._q_shape, self._v_shape, "tau")
        if not self.friction.is_zero:
            tau = tau - self.friction.torque(v)
        acc = pin.aba(self.model, self.data, q, v, tau)
        if acc.dtype.kind == "f" and not np.isfinite(acc).all():
            self._refuse_singular_mass()
        return check_finite_output(acc, "forward dynamics", q, v)

    def _refuse_singular_mass(self) -> None:
        """Raise :class:`ModelError` naming a moving joint that carries no mass (M(q) singular), if any."""
        from .inertia import massless_joints

        massless = massless_joints(self.model)
        if massless:
            joint, links = massless[0]
            raise ModelError(
                f"forward dynamics of {self.name!r} is undefined: joint {joint!r} moves no mass (links {links} have "
                "no mass and the joint no rotor inertia), so the mass matrix is singular; give those links a mass"
            )

    def kinetic_energy(self, q: Any, v: Any) -> float:
        """Kinetic energy T = ½ vᵀ M(q) v [J] (rotor inertia included)."""
        q, v = fast_pair(q, v, self._q_shape, self._v_shape)
        energy = pin.computeKineticEnergy(self.model, self.data, q, v)  # a Python float
        if energy - energy != 0.0:  # NaN or inf: ½ vᵀ M v overflowed, as the dynamics would
            check_finite_output(np.array([energy]), "the kinetic energy", q, v)
        return energy

    def potential_energy(self, q: Any) -> float:
        """Gravitational potential energy V(q) = −Σ mᵢ g·cᵢ [J], with g = ``model.gravity``.

        Zero of potential energy: every centre of mass cᵢ on the plane through the base-frame
        origin normal to gravity (z0 = 0 for the hybrid robot, so V = Σ mᵢ |g| zᵢ and V < 0
        below the base). Bodies fixed to the base are left out (constant).
        """
        return pin.computePotentialEnergy(self.model, self.data, fast_vector(q, self._q_shape, "q"))  # a Python float


def require_robot(robot: Any, what: str) -> Robot:
    """``robot`` if it is a :class:`Robot` (a Pinocchio model of its own dynamics), else :class:`InvalidInput`.

    Functions that run Pinocchio on ``robot.model`` call this: a closed-loop machine's robot view
    (:class:`hybrid5dof.constrained.MachineRobot`) has no such model.
    """
    if not isinstance(robot, Robot):
        raise InvalidInput(f"{what} needs a hybrid5dof.Robot (it runs Pinocchio on the robot's own model), got "
                           f"{type(robot).__name__} {getattr(robot, 'name', '')!r}")
    return robot
