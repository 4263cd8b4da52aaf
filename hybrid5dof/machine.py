"""The seam between the generic layers and a machine plug-in: :class:`MachineHooks`.

A machine (a subpackage of :mod:`hybrid5dof.machines`) attaches one hook object to the robots it
builds (``robot.machine``). Generic code (simulation, history, feasibility, viz, workspace) asks that
object for what only the machine knows — actuator coordinates and forces, closed-form tool poses, its
own limits, its drawn model, its closed-loop dynamics — and never asks "which machine is this?". A
plain robot (a URDF, a DH table, an example-robot-data arm) has ``robot.machine is None``;
:func:`hooks_of` then returns :data:`NO_HOOKS`, whose answers are all "nothing extra".

Subclass :class:`MachineHooks` and override what the machine adds; every method has a neutral default.
The hybrid machine's hooks are :class:`hybrid5dof.machines.hybrid5dof.hooks.HybridHooks`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidInput
from .violations import Violation

__all__ = [
    "CHANNEL_KINDS",
    "NO_HOOKS",
    "Channel",
    "ClosedLoopModel",
    "Display",
    "FeasibilityExtras",
    "MachineHooks",
    "hooks_of",
]

Array = NDArray[np.float64]

#: Kinds of :class:`Channel` (plots and the HTML effort panel group channels by kind).
CHANNEL_KINDS = ("position", "velocity", "effort", "other")


@dataclass(frozen=True, eq=False)  # eq would compare arrays ambiguously
class Channel:
    """A named extra signal recorded along a run, e.g. the screw positions X1, X2.

    Attributes:
        values: samples, shape (N, k).
        labels: one column name per column, length k (e.g. ``("X1", "X2")``).
        unit: SI unit of every column (``"m"``, ``"rad"``, ``"N"``, ``"N·m"``, ``"V"``, ``"A"``, …).
        kind: one of :data:`CHANNEL_KINDS`; ``"effort"`` channels join the torque panels.
        description: a short human-readable name (``"screw forces"``), for plot legends and summaries.
        summary_key: when set, :meth:`hybrid5dof.History.summary` also reports the per-column peak
            magnitudes under this key (the hybrid's ``"peak_screw_force_N"``).
    """

    values: Array
    labels: tuple[str, ...]
    unit: str
    kind: str = "other"
    description: str = ""
    summary_key: str | None = None

    def __post_init__(self) -> None:
        values = np.asarray(self.values, dtype=float)
        if values.ndim == 1:
            values = values[:, None]
        if values.ndim != 2 or values.shape[1] != len(self.labels):
            raise InvalidInput(f"channel {self.labels} must have shape (N, {len(self.labels)}), got {values.shape}")
        if self.kind not in CHANNEL_KINDS:
            raise InvalidInput(f"channel kind must be one of {list(CHANNEL_KINDS)}, got {self.kind!r}")
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "labels", tuple(str(label) for label in self.labels))

    def peaks(self) -> list[float]:
        """Peak magnitude of each column, length k (SI)."""
        return np.max(np.abs(self.values), axis=0).tolist() if self.values.size else [0.0] * len(self.labels)


@dataclass(frozen=True)
class Display:
    """What the viewer draws for a machine whose drawn model differs from its robot's model.

    Attributes:
        model: the Pinocchio model drawn (e.g. the whole machine's tree).
        visual_model: its visual geometry.
        configuration: ``configuration(q)`` → the drawn model's configuration for the robot's ``q``
            (nq,); raises :class:`hybrid5dof.errors.InvalidInput` outside the drawable region.
    """

    model: Any
    visual_model: Any
    configuration: Callable[[Array], Array]


@dataclass(frozen=True)
class FeasibilityExtras:
    """A machine's additions to a feasibility report.

    Attributes:
        violations: hard limits of the machine that the trajectory passes (beyond the joint ranges).
        fields: JSON-able named results (SI), e.g. ``{"screw_min": array, ...}``; readable on the
            report as attributes.
        lines: extra lines for the report's text summary.
    """

    violations: list[Violation] = field(default_factory=list)
    fields: dict[str, Any] = field(default_factory=dict)
    lines: list[str] = field(default_factory=list)


class ClosedLoopModel(Protocol):
    """What the simulator needs to integrate a closed-loop machine (:class:`hybrid5dof.plants.ClosedLoopPlant`).

    The integrated state is ``[q_tree, v_tree]`` of the machine's tree; the controller still sees the
    robot's coordinates ``q, v`` (nv,) and commands their efforts, which the model maps to its actuators.
    """

    #: Names of the tree's coordinates, length n_tree (named in divergence messages).
    tree_names: list[str]

    def tree_state(self, q: Array, v: Array) -> tuple[Array, Array]:
        """Loop-consistent ``(q_tree, v_tree)`` (n_tree,) of the robot state ``q, v`` (nv,)."""
        ...

    def robot_state(self, q_tree: Array, v_tree: Array) -> tuple[Array, Array]:
        """The robot's ``(q, v)`` (nv,) of a tree state."""
        ...

    def accelerations(self, q_tree: Array, v_tree: Array, q: Array, effort: Array) -> tuple[Array, Array]:
        """``(a_tree (n_tree,), a (nv,))`` under the robot-coordinate joint efforts ``effort`` (nv,)."""
        ...


class MachineHooks:
    """What a machine adds to the generic layers. The defaults add nothing.

    Attributes:
        name: the machine's name (``"hybrid5dof"``, ``"five_bar"``).
        tool_point_joints: the number of leading joints that alone place the tool *point* (the others
            only turn the tool), or ``None`` when all do; workspace grids then skip the others.
    """

    name: str = "robot"
    tool_point_joints: int | None = None

    def tool_poses(self, q: Array) -> Array | None:
        """Tool poses (N, 4, 4) at configurations ``q`` (N, nq), or ``None`` to let Pinocchio compute them."""
        return None

    def tool_points(self, q: Array) -> Array | None:
        """Tool points (N, 3) [m] at configurations ``q`` (N, nq), or ``None`` to let Pinocchio compute them."""
        return None

    def history_channels(self, q: Array, v: Array, tau: Array) -> dict[str, Channel]:
        """Extra channels of a run from its joint positions, velocities and efforts (each (N, nv))."""
        return {}

    def limit_violations(self, q: Array, times: Array, joint_names: list[str]) -> list[Violation]:
        """The machine's own hard limits (beyond the joint ranges) passed by ``q`` (N, nq) at ``times`` (N,)."""
        return []

    def feasibility_extras(self, q: Array, v: Array, a: Array, tau: Array, times: Array, joint_names: list[str],
                           *, closed_loop: Any = None) -> FeasibilityExtras:
        """The machine's additions to a feasibility report along a sampled reference (arrays (N, nv)).

        ``closed_loop`` is the caller's closed-loop model, when the forces should come from it.
        """
        return FeasibilityExtras(self.limit_violations(q, times, joint_names))

    def nominal_ratings(self) -> tuple[Array, Array] | None:
        """Nominal (speed, effort) ratings per joint (nv,) each, or ``None`` for the model's own limits."""
        return None

    def leaves_valid_region(self, q: Array) -> str | None:
        """Why configuration ``q`` (nq,) is outside the machine's valid region, or ``None`` inside it."""
        return None

    def first_outside_valid_region(self, q: Array) -> tuple[int, str] | None:
        """The first row of ``q`` (N, nq) outside the valid region and why, or ``None`` (all inside).

        The default asks :meth:`leaves_valid_region` row by row; a machine whose region has a
        vectorised test overrides it (``simulate`` scans every recorded sample).
        """
        if type(self).leaves_valid_region is MachineHooks.leaves_valid_region:
            return None  # no region: nothing to scan
        for k in range(q.shape[0]):
            reason = self.leaves_valid_region(q[k])
            if reason is not None:
                return k, reason
        return None

    def display(self) -> Display | None:
        """What the viewer draws: ``None`` for the robot's own model and visual geometry."""
        return None

    def closed_loop_model(self) -> ClosedLoopModel | None:
        """The machine with its loops closed, for ``simulate(closed_loop=True)``; ``None``: it has none."""
        return None

    def with_rotors(self, armature: Array, viscous: Array) -> tuple[MachineHooks | None, Any]:
        """This machine with motor rotors added at the robot's joints, for a plant that carries them.

        Args:
            armature: reflected rotor inertia added per joint (nv,) [kg or kg·m²].
            viscous: reflected rotor damping added per joint (nv,) [N·s/m or N·m·s/rad].

        Returns:
            ``(hooks, params)``: the hooks of the plant and the machine's parameter set with the
            rotors (``None`` for a machine that keeps none); ``(None, None)`` for a plain robot.
        """
        return (None if self is NO_HOOKS else self), None

    def compiled_backend(self) -> Any:
        """A compiled simulation loop for ``simulate(backend="compiled" | "auto")``; ``None``: it has none.

        The object offers ``why_not(robot, plant, controller, *, closed_loop, disturbance)`` (``None``
        when it reproduces the run, else the reason) and ``integrate(robot, plant, controller, *,
        integrator, closed_loop, hold_every, dt, n_steps, threshold, q0, v0, x0, q_rows, qd_rows,
        qdd_rows, record)``, which fills the record the Pinocchio loop fills.
        """
        return None


#: The hooks of a robot that is none of the toolkit's machines.
NO_HOOKS = MachineHooks()


def hooks_of(robot: Any) -> MachineHooks:
    """``robot.machine`` if the robot carries machine hooks, else :data:`NO_HOOKS`."""
    hooks = getattr(robot, "machine", None)
    return NO_HOOKS if hooks is None else hooks
