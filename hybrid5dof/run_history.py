"""What :func:`hybrid5dof.simulate` does around the integration: the limit check of the simulated
window, the choice of plant, and the :class:`~hybrid5dof.History` built from the recorded arrays.

Everything machine-specific comes from the robot's hooks (:func:`hybrid5dof.machine.hooks_of`):
its own hard limits, its History channels, its closed-form tool poses, its closed-loop model.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InfeasibleTrajectory, InvalidInput, JointLimitViolation
from .history import History, joint_units
from .machine import hooks_of
from .plants import ClosedLoopPlant, Disturbance, DynamicsPlant, SerialPlant, plant_dynamics
from .robot import Robot
from .tool_poses import tool_poses
from .violations import Violation, bound_violations

__all__ = ["build_history", "build_plant", "check_start", "check_window", "window_violations"]

Array = NDArray[np.float64]


def window_violations(robot: Any, q: Array, times: Array) -> list[Violation]:
    """Hard limits passed by the reference ``q`` (N, nq) at ``times`` (N,) [s], earliest first.

    The joint ranges (``robot.q_lower`` / ``q_upper``, 1e-12 slack) and the machine's own hard
    limits (:meth:`hybrid5dof.machine.MachineHooks.limit_violations`, e.g. the hybrid's screw strokes).
    """
    found: list[Violation] = []
    names = list(robot.joint_names)
    lower = np.asarray(robot.q_lower, dtype=float) - 1e-12
    upper = np.asarray(robot.q_upper, dtype=float) + 1e-12
    # one pass over every joint (rows of the transposed copy: numpy reduces an (N, 5) array along its
    # first axis ~10× slower); the per-joint report only for joints that leave their range or hold a NaN
    columns = np.ascontiguousarray(np.asarray(q, dtype=float).T)
    lowest, highest = columns.min(axis=1), columns.max(axis=1)
    outside = np.flatnonzero((lowest < lower) | (highest > upper) | np.isnan(lowest))
    if outside.size:
        prismatic = [unit == "m" for unit in joint_units(robot.model)]
        for j in outside.tolist():
            found += bound_violations(q[:, j], times, float(lower[j]), float(upper[j]), names[j], j + 1, "position",
                                      not prismatic[j])
    found += hooks_of(robot).limit_violations(q, times, names)
    return sorted(found, key=lambda v: (v.first_time, v.number))


def check_start(robot: Any, q: Array, what: str) -> None:
    """Refuse a start configuration ``q`` (nq,) outside the joint ranges or the machine's valid region.

    Raises:
        JointLimitViolation: naming the joint, its value and its range (or the machine's reason).
    """
    lower, upper = np.asarray(robot.q_lower, dtype=float), np.asarray(robot.q_upper, dtype=float)
    outside = np.flatnonzero((q < lower - 1e-12) | (q > upper + 1e-12))
    if outside.size:
        j = int(outside[0])
        unit = joint_units(robot.model)[j]
        raise JointLimitViolation(
            f"{what} puts joint {robot.joint_names[j]} at {float(q[j]):.6g} {unit}, outside its range "
            f"[{float(lower[j]):.6g}, {float(upper[j]):.6g}] {unit}; pass allow_limit_violations=True to start there")
    reason = hooks_of(robot).leaves_valid_region(q)
    if reason is not None:
        raise JointLimitViolation(f"{what} is outside the valid region of the {hooks_of(robot).name} machine: {reason}")


def check_window(robot: Any, trajectory: Any, q_ref: Array, t: Array, *, allow: bool) -> list[str]:
    """Hold the simulated window of the reference against the robot's limits.

    Returns:
        The messages of the violations knowingly allowed (``allow=True``), else ``[]``.

    Raises:
        InfeasibleTrajectory: a limit is passed in ``[t[0], t[-1]]`` and ``allow`` is false.
    """
    found = window_violations(robot, q_ref, t)
    if allow or not found:
        return [v.message() for v in found]
    lines = "\n  ".join(v.message() for v in found)
    raise InfeasibleTrajectory(
        f"trajectory {trajectory.name!r} leaves the robot's limits within the simulated {t[-1] - t[0]:.4g} s:\n  "
        f"{lines}\npass allow_limit_violations=True (CLI: --allow-limit-violations) to run it anyway"
    )


def build_plant(robot: Any, plant: Any, closed_loop: bool, disturbance: Disturbance | None) -> SerialPlant:
    """The plant to integrate: the closed-loop machine of ``plant``'s hooks, ABA of a Robot, or its own dynamics.

    Raises:
        InvalidInput: ``closed_loop=True`` for a plant whose machine has no closed-loop model, or a
            non-Robot plant without ``forward_dynamics``.
    """
    if closed_loop:
        closed = hooks_of(plant).closed_loop_model()
        if closed is None:
            raise InvalidInput(
                f"closed_loop=True needs a plant whose machine has loops to close (robot.machine.closed_loop_model()); "
                f"{getattr(plant, 'name', type(plant).__name__)!r} has none. A closed-loop model in the robot's "
                "coordinates (e.g. load_closed_loop().serial_model()) is integrated as it is: pass it as plant= "
                "with closed_loop=False"
            )
        return ClosedLoopPlant(plant, closed, disturbance)
    if isinstance(plant, Robot):
        return SerialPlant(plant, disturbance)
    if not callable(getattr(plant, "forward_dynamics", None)):
        raise InvalidInput(f"plant must be a hybrid5dof.Robot or have forward_dynamics(q, v, tau); "
                           f"{type(plant).__name__} has none")
    return DynamicsPlant(plant, disturbance)


def build_history(robot: Any, plant: Any, trajectory: Any, controller: Any, record: Any, t: Array,
                  q_ref: Array, qd_ref: Array, qdd_ref: Array, info: dict[str, Any]) -> History:
    """The :class:`History` of a run from the recorder's q, v, q̈, τ (N, nv) and the reference at ``t``."""
    if hasattr(trajectory, "task"):
        shared = getattr(trajectory, "shared_task", None)  # remembered rows: a read-only view the History copies
        if shared is not None:
            tool_ref = np.asarray(shared(t).p, dtype=float).view()
            tool_ref.setflags(write=False)
        else:
            tool_ref = np.array(np.asarray(trajectory.task(t).p), dtype=float)
    else:  # a joint-space reference: the tool position it implies
        tool_ref = tool_poses(robot, q_ref)[:, :3, 3].copy()
    q, v = np.ascontiguousarray(record.q), np.ascontiguousarray(record.v)
    describe = controller.describe() if hasattr(controller, "describe") else {"name": str(controller)}
    integrated = ("closed-loop tree of the plant's machine (constrained dynamics)" if info.get("closed_loop")
                  else plant_dynamics(plant))
    metadata = {
        "trajectory": str(getattr(trajectory, "name", type(trajectory).__name__)),
        "controller": str(describe.get("name", getattr(controller, "name", "controller"))),
        "controller_params": describe,
        "robot": str(robot.name),
        "machine": hooks_of(robot).name,
        "plant": "nominal model" if plant is robot else f"{getattr(plant, 'name', type(plant).__name__)} "
                                                        "(perturbed plant)",
        "plant_dynamics": integrated,
        **info,
    }
    return History(
        t=t, q=q, qd=v, qdd=record.qdd, tau=record.tau, q_ref=q_ref, qd_ref=qd_ref, qdd_ref=qdd_ref,
        tool_ref=tool_ref, channels=None,  # the machine's channels, computed on first access
        joint_names=list(robot.joint_names), units=joint_units(robot.model), metadata=metadata, robot=robot,
    )
