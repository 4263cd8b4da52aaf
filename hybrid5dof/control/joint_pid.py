"""Independent-joint PID: the report's DC-motor position loop on every joint (SPEC §6).

Each joint ``j`` is driven by an identical DC motor through a gear of ratio ``G_j`` (rad of
motor per m of a prismatic joint, e.g. ``2π/lead`` for a ball screw, or rad per rad of a
revolute one). Motor angle ``θ_j = G_j q_j``; per joint the controller integrates

* the prefilter ``r_f``: ṙ_f = a (G qd − r_f)      (``a = 25 rad/s``; optional),
* the integrator ``x_I``: ẋ_I = e, with ``e = r_f − G q`` [rad of motor],
* the derivative filter ``x_D``: ẋ_D = N (e − x_D),
* the armature current ``i``: La di/dt = V − Ra i − Kb G q̇,  ``V = P e + I x_I + D N (e − x_D)``,

and applies the joint effort ``τ = G Km i``. State layout: ``x = [x_I, x_D, i, r_f]``, each
block (nv,) (``r_f`` only with the prefilter).

**Rotor inertia and damping are part of the plant**, not of this controller: the rotor turns
rigidly with the joint, so it adds ``G² J`` of armature and ``G² b`` of viscous friction to each
joint. :meth:`IndependentJointPID.plant_for` builds that plant from any robot (``hybrid5dof.simulate``
calls it when no ``plant`` is given, and refuses an explicit plant without the rotors, see
:meth:`IndependentJointPID.check_plant`); :meth:`IndependentJointPID.plant_params` returns the
hybrid robot's parameter set with them added (``rotor_inertia`` is Pinocchio's armature).
With the default gears (1000 rad/m, 100 rad/rad) the reflected rotor inertia dominates the
robot's own joint inertia (1e4 kg vs 121.5 kg on φ1), so every joint behaves close to the
report's single-motor design and the robot's coupling acts as a load torque the integral
action rejects. Without the rotors the motor sees only ``M_jj/G²`` (≈ 1e-4 kg·m², 100× less than
J) and no damping: the linearised loop of φ1, φ3, φ4, φ5 then has poles in the right half-plane
(+0.06 to +73 rad/s at ≈ ±900-1560j rad/s on the reference robot) and diverges at any step size.

The derivative filter makes the system stiff (a pole at −11197 rad/s, :attr:`fastest_rate`): RK4
is stable for ``dt ≤ 2.785/11197 ≈ 2.49e-4 s``, the (forward-Euler) controller states of
semi-implicit Euler for ``dt ≤ 2/11197 ≈ 1.79e-4 s``; ``simulate`` refuses larger steps.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInput
from ..robot import prismatic_joints
from .base import Array, Controller, as_flag, as_gain, check_reference, plain_gain, robot_size
from .dc_motor import REPORT_MOTOR, REPORT_PID, DCMotor, PIDGains, closed_loop_poles

__all__ = ["PRISMATIC_GEAR", "REVOLUTE_GEAR", "IndependentJointPID"]

#: Default gear of a prismatic joint [rad/m] (a 6.3 mm-lead ball screw). Assumption.
PRISMATIC_GEAR = 1000.0
#: Default gear of a revolute joint [rad/rad]. Assumption.
REVOLUTE_GEAR = 100.0


def _default_gears(robot: Any) -> Array:
    """One gear per joint from its Pinocchio type (prismatic or revolute)."""
    return np.array([PRISMATIC_GEAR if prismatic else REVOLUTE_GEAR for prismatic in prismatic_joints(robot.model)])


class IndependentJointPID(Controller):
    """The report's PID + DC motor on every joint (decentralised, model-free but for a gravity preload).

    Args:
        robot: the controller's robot model (only its size, joint types and, for the
            optional start-up preload, its gravity are used).
        gear_ratio: motor rad per joint unit, scalar or (nv,), > 0; by default
            :data:`PRISMATIC_GEAR` / :data:`REVOLUTE_GEAR` per joint type.
        motor: the motor of every joint (SPEC §6 values by default).
        pid: the PID gains and prefilter pole (SPEC §6 values by default).
        prefilter: filter each joint reference by ``a/(s + a)``.
        preload_gravity: start with the integrator and current holding the model's gravity
            (a bumpless start); otherwise start from zero current.

    Raises:
        InvalidInput: ``robot`` is not a robot; a gear ratio is non-finite, non-positive or of the
            wrong shape; ``motor``/``pid`` of the wrong type; a flag that is not a bool.
    """

    def __init__(
        self,
        robot: Any,
        gear_ratio: Any = None,
        *,
        motor: DCMotor = REPORT_MOTOR,
        pid: PIDGains = REPORT_PID,
        prefilter: bool = True,
        preload_gravity: bool = True,
    ) -> None:
        self.robot = robot
        self.nv = robot_size(robot, "IndependentJointPID")
        self.gear = _default_gears(robot) if gear_ratio is None else as_gain(gear_ratio, self.nv, "gear_ratio")
        if not isinstance(motor, DCMotor):
            raise InvalidInput(f"motor must be a hybrid5dof.control.DCMotor, got {type(motor).__name__} {motor!r:.60}")
        if not isinstance(pid, PIDGains):
            raise InvalidInput(f"pid must be a hybrid5dof.control.PIDGains, got {type(pid).__name__} {pid!r:.60}")
        self.motor = motor
        self.pid = pid
        self.prefilter = as_flag(prefilter, "prefilter")
        self.preload_gravity = as_flag(preload_gravity, "preload_gravity")
        self.n_states = (4 if self.prefilter else 3) * self.nv
        self.name = "independent-joint PID"

    # -- what the plant must include ------------------------------------------------------
    @property
    def armature(self) -> Array:
        """Rotor inertia reflected to the joints, ``G² J`` [kg or kg·m²], shape (nv,)."""
        return self.gear**2 * self.motor.J

    @property
    def viscous_friction(self) -> Array:
        """Rotor damping reflected to the joints, ``G² b`` [N·s/m or N·m·s/rad], shape (nv,)."""
        return self.gear**2 * self.motor.b

    @property
    def fastest_rate(self) -> float:
        """|fastest pole| of the motor loop [rad/s] (11197 for SPEC §6), which bounds explicit steps.

        The pole of the bare motor's loop (:func:`~hybrid5dof.control.dc_motor.closed_loop_poles`);
        the joint's own inertia ``M_jj/G²`` added to the rotor only slows it (by < 1e-5 relative on
        the reference robot), so it is an upper bound for every joint.
        """
        return float(np.max(np.abs(closed_loop_poles(self.motor, self.pid))))

    def plant_params(self, params: Any) -> Any:
        """``params`` (a :class:`hybrid5dof.Params`) with the reflected rotor inertia and damping added."""
        return params.replace(
            rotor_inertia=tuple(float(a) for a in np.asarray(params.rotor_inertia) + self.armature),
            viscous_friction=tuple(float(b) for b in np.asarray(params.viscous_friction) + self.viscous_friction),
        )

    def _has_rotors(self, robot: Any) -> tuple[Array, Array, NDArray[np.bool_]]:
        """The robot's armature and viscous friction (nv,), and a mask of joints missing the rotor."""
        if robot_size(robot, f"the {self.name}'s plant") != self.nv:
            raise InvalidInput(f"robot has {robot.nv} joints, the {self.name} drives {self.nv}")
        armature = np.asarray(robot.model.armature, dtype=float)
        friction = getattr(robot, "friction", None)
        viscous = np.zeros(self.nv) if friction is None else np.asarray(friction.viscous, dtype=float)
        tolerance = 1e-9  # relative: the plant's own armature/friction are added to the rotor's
        missing = (armature < self.armature * (1.0 - tolerance)) | (viscous < self.viscous_friction * (1.0 - tolerance))
        return armature, viscous, missing

    def plant_for(self, robot: Any) -> Any:
        """The plant this controller drives: ``robot`` with the motor rotors on its joints.

        A copy of ``robot``'s model with ``G² J`` added to its armature and a friction with
        ``G² b`` added to its viscous coefficients (its Coulomb friction kept); the robot's machine
        gets the same additions (``robot.machine.with_rotors``: the hybrid robot's ``params``, as
        :meth:`plant_params`). ``robot`` itself is
        returned when it already carries at least the rotors on every joint (e.g. a plant built
        by this method), so calling it twice does not add them twice.

        Args:
            robot: a :class:`hybrid5dof.Robot` with ``nv`` joints.
        """
        from ..dynamics import JointFriction
        from ..machine import hooks_of
        from ..robot import Robot

        armature, viscous, missing = self._has_rotors(robot)
        if not isinstance(robot, Robot):  # the rotors go into a Pinocchio model of the robot's own dynamics
            raise InvalidInput(f"the {self.name} adds motor rotors to a hybrid5dof.Robot's model; "
                               f"{type(robot).__name__} {getattr(robot, 'name', '')!r} is not one (a closed-loop "
                               "machine's robot view has no such model): use another controller")
        if not np.any(missing):
            return robot
        model = robot.model.copy()
        model.armature = armature + self.armature
        machine, params = hooks_of(robot).with_rotors(self.armature, self.viscous_friction)
        # the same robot otherwise: limits, machine hooks and parameters (with the rotors) carried over
        plant = Robot(model, robot.tool_frame, visual_model=robot.visual_model, collision_model=robot.collision_model,
                      lower=robot.q_lower, upper=robot.q_upper, machine=machine,
                      params=params, name=f"{robot.name} + motor rotors")
        friction = robot.friction
        plant.friction = JointFriction(viscous + self.viscous_friction, friction.coulomb, friction.velocity_scale)
        return plant

    def check_plant(self, plant: Any) -> None:
        """Refuse a plant without the motor rotors (it makes this loop unstable at any step).

        Raises:
            InvalidInput: a joint's armature is below ``G² J`` or its viscous friction below ``G² b``.
        """
        armature, viscous, missing = self._has_rotors(plant)
        if np.any(missing):
            j = int(np.flatnonzero(missing)[0])
            name = plant.joint_names[j]
            raise InvalidInput(
                f"the plant lacks the {self.name}'s motor rotors: joint {name} has armature {armature[j]:g} and "
                f"viscous friction {viscous[j]:g}, the rotor reflects G²J = {self.armature[j]:g} and "
                f"G²b = {self.viscous_friction[j]:g} (SI, joint units); without them the motor loop is unstable. "
                "Pass plant=None (simulate adds them) or plant=controller.plant_for(plant)"
            )

    # -- the controller -------------------------------------------------------------------
    def _split(self, x: Array) -> tuple[Array, Array, Array, Array | None]:
        n = self.nv
        x_i, x_d, current = x[:n], x[n : 2 * n], x[2 * n : 3 * n]
        return x_i, x_d, current, (x[3 * n :] if self.prefilter else None)

    def initial_state(self, q: Any, v: Any, reference: Any) -> Array:
        """Prefilter at rest on the start reference, derivative term at zero, current holding gravity."""
        q, v = self.check_measurement(q, v)
        qd, _, _ = check_reference(reference, self.nv)
        target = self.gear * qd
        error = target - self.gear * q
        m = self.motor
        current = self.robot.gravity(q) / (self.gear * m.Km) if self.preload_gravity else np.zeros(self.nv)
        voltage = m.Ra * current + m.Kb * self.gear * v  # di/dt = 0 at t0
        integrator = (voltage - self.pid.P * error) / self.pid.I
        blocks = [integrator, error, current] + ([target] if self.prefilter else [])
        return np.concatenate(blocks)

    def voltages(self, q: Array, reference: Any, x: Array) -> Array:
        """Motor voltages ``V`` [V], shape (nv,), at joint positions ``q`` (nv,) and state ``x`` (n_states,).

        Raises:
            InvalidInput: ``q``, ``x`` or the reference has the wrong shape or is not finite.
        """
        q, _ = self.check_measurement(q, np.zeros(self.nv))
        x = self.check_state(x)
        qd, _, _ = check_reference(reference, self.nv)
        return self._voltage_terms(q, qd, x)[0]

    def _voltage_terms(self, q: Array, qd: Array, x: Array) -> tuple[Array, Array, Array, Array]:
        x_i, x_d, _, r_f = self._split(x)
        target = self.gear * qd
        error = (target if r_f is None else r_f) - self.gear * q
        p = self.pid
        voltage = p.P * error + p.I * x_i + p.D * p.N * (error - x_d)
        r_dot = np.zeros(0) if r_f is None else p.prefilter_pole * (target - r_f)
        return voltage, error, p.N * (error - x_d), r_dot

    def compute(self, t: float, q: Array, v: Array, reference: Any, x: Array) -> tuple[Array, Array]:
        """Joint efforts ``G Km i`` [N or N·m] and dx/dt, shapes (nv,), (n_states,)."""
        voltage, error, xd_dot, r_dot = self._voltage_terms(q, reference.q, x)
        current = self._split(x)[2]
        m = self.motor
        i_dot = (voltage - m.Ra * current - m.Kb * self.gear * v) / m.La
        tau = self.gear * m.Km * current
        return tau, np.concatenate([error, xd_dot, i_dot, r_dot])

    def describe(self) -> dict[str, Any]:
        """Name, gears, motor and PID constants."""
        m, p = self.motor, self.pid
        return {
            "name": self.name,
            "gear_ratio": plain_gain(self.gear),
            "motor": {"J": m.J, "b": m.b, "Km": m.Km, "Kb": m.Kb, "Ra": m.Ra, "La": m.La},
            "pid": {"P": p.P, "I": p.I, "D": p.D, "N": p.N},
            "prefilter_pole": p.prefilter_pole if self.prefilter else None,
        }


