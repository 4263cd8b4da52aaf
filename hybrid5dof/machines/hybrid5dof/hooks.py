"""The hybrid machine's plug-in: :class:`HybridHooks`, what it adds to the generic layers.

:func:`hybrid5dof.machines.hybrid5dof.serial.load` attaches ``HybridHooks(params)`` to the robot
(``robot.machine``). Through it the generic layers get, without knowing which machine this is:

* closed-form tool poses and tool points (SPEC §4) for the History and the workspace;
* the History channels X1, X2 [m] (nut positions) and F1, F2 [N] (screw forces by virtual work);
* the feasibility extras: screw strokes (hard limits), nut speeds and forces, the φ2 singularity;
* the viewer's display: the whole machine's tree with both loops closed;
* the closed-loop model that ``simulate(closed_loop=True)`` integrates;
* one validity rule, ``|φ2| < SINGULAR_PHI2`` (89.9°), the parallel pair's singularity, for every caller.
"""

from __future__ import annotations

import math
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._checks import as_vector
from ...errors import InvalidInput
from ...machine import Channel, Display, FeasibilityExtras, MachineHooks
from ...violations import Violation, bound_violations
from . import parallel
from .kinematics.forward import forward, tool_point
from .params import Params

__all__ = ["HybridHooks", "HybridLoopModel", "tree_configuration"]

Array = NDArray[np.float64]


def tree_configuration(q: Any, params: Params | None = None) -> Array:
    """Full-tree configuration (11,) of the whole machine from the serial ``q`` (5,), loops closed, for drawing.

    Joint order X1, beta1, s1, X2, beta2, s2, phi1..phi5 (m, rad), by
    :func:`~hybrid5dof.machines.hybrid5dof.loop_kinematics.tree_configuration` without the joint-limit
    check (the viewer must also show infeasible motions, e.g. the report's Lissajous path).

    Raises:
        InvalidInput: ``q`` is not a finite 5-vector, or ``|φ2| ≥`` :data:`~.parallel.SINGULAR_PHI2`:
            the rod is (nearly) parallel to, or would pass, the screws.
    """
    from .loop_kinematics import tree_configuration as closed_tree_configuration

    q = as_vector(q, 5, "q")
    why = _singular(q)
    if why is not None:
        raise InvalidInput(why)
    return np.asarray(closed_tree_configuration(q, params, check_limits=False), dtype=float)


def _singular(q: Array) -> str | None:
    phi2 = float(q[1])
    if abs(phi2) < parallel.SINGULAR_PHI2:
        return None
    return (f"phi2 = {phi2!r} rad puts the swing rod parallel to or past the screws: need |phi2| < "
            f"{math.degrees(parallel.SINGULAR_PHI2):.1f}° (the parallel pair's singularity)")


class HybridLoopModel:
    """The whole machine with both loops closed, as :class:`hybrid5dof.machine.ClosedLoopModel`.

    The robot's joint efforts ``τ`` map to the actuators by virtual work,
    ``[F1, F2] = (∂X/∂φ)⁻ᵀ [τ1, τ2]``, then ``[F1, F2, τ3, τ4, τ5]`` drive the tree
    (:meth:`hybrid5dof.ClosedLoopRobot.tree_forward_dynamics`).
    """

    def __init__(self, loop: Any) -> None:
        self.loop = loop
        self.L3 = float(loop.params.L3)
        self.tree_names = [str(n) for n in list(loop.model.names)[1:]]
        self._efforts = np.zeros(5)
        self._zero = np.zeros(5)

    def tree_state(self, q: Array, v: Array) -> tuple[Array, Array]:
        """Loop-consistent ``(q_tree, v_tree)`` (11,) of the serial state ``q, v`` (5,)."""
        q_tree, v_tree, _ = self.loop.tree_state(q, v, self._zero, check_limits=False)
        return q_tree, v_tree

    def robot_state(self, q_tree: Array, v_tree: Array) -> tuple[Array, Array]:
        """Serial ``(q, v)`` (5,): the tree's φ1..φ5 coordinates."""
        return q_tree[6:], v_tree[6:]

    def accelerations(self, q_tree: Array, v_tree: Array, q: Array, effort: Array) -> tuple[Array, Array]:
        """Tree accelerations (11,) and serial ones (5,) (a view) under serial efforts ``effort`` (5,)."""
        efforts = self._efforts
        efforts[0], efforts[1] = parallel.screw_forces(float(q[1]), float(effort[0]), float(effort[1]), self.L3)
        efforts[2:] = effort[2:]
        a_tree = self.loop.tree_forward_dynamics(q_tree, v_tree, efforts, check_limits=False)
        return a_tree, a_tree[6:]


class HybridHooks(MachineHooks):
    """The hybrid 5-DOF machine's hooks (see the module docstring).

    Args:
        params: the parameter set of the robot they are attached to.
    """

    name = "hybrid5dof"
    tool_point_joints = 3  # the φ4, φ5 axes meet at the tool point

    def __init__(self, params: Params) -> None:
        self.params = params

    def __repr__(self) -> str:
        return "HybridHooks(params)"

    # -- kinematics ----------------------------------------------------------------------
    def tool_poses(self, q: Array) -> Array:
        """Closed-form tool poses (N, 4, 4) of SPEC §4 at ``q`` (N, 5)."""
        return np.asarray(forward(q, self.params))

    def tool_points(self, q: Array) -> Array:
        """Closed-form tool points (N, 3) [m]; only φ1, φ2, φ3 of ``q`` (N, ≥ 3) are read."""
        return np.column_stack(tool_point(q[:, 0], q[:, 1], q[:, 2], self.params))

    def leaves_valid_region(self, q: Array) -> str | None:
        """Why ``q`` is at or past the parallel pair's singularity ``|φ2| ≥ SINGULAR_PHI2``, else ``None``."""
        return _singular(np.asarray(q, dtype=float))

    def first_outside_valid_region(self, q: Array) -> tuple[int, str] | None:
        """The first row of ``q`` (N, 5) at or past the singularity and why (vectorised), else ``None``."""
        limit = parallel.SINGULAR_PHI2
        if q.shape[0] and -limit < float(q[:, 1].min()) <= float(q[:, 1].max()) < limit:
            return None  # every row short of it (the column's extremes; a NaN fails this and is found below)
        rows = np.flatnonzero(~(np.abs(q[:, 1]) < parallel.SINGULAR_PHI2))
        if rows.size == 0:
            return None
        k = int(rows[0])
        return k, _singular(q[k]) or f"phi2 = {float(q[k, 1])!r} rad is not a valid angle"

    # -- records -------------------------------------------------------------------------
    def history_channels(self, q: Array, v: Array, tau: Array) -> dict[str, Channel]:
        """``"X"``: nut positions X1, X2 [m]; ``"F"``: screw forces F1, F2 [N] of τ1, τ2 by virtual work."""
        x1, x2 = parallel.to_actuators(q[:, 0], q[:, 1], self.params, check=False)
        # parallel.actuator_forces' F = (∂φ/∂X)ᵀ τ written out (its 2×2 einsum was ~0.5 ms of a 12 s run)
        gain = np.cos(q[:, 1]) ** 2 / self.params.L3
        half = 0.5 * tau[:, 0]
        forces = np.column_stack([half - gain * tau[:, 1], half + gain * tau[:, 1]])
        return {
            "X": Channel(np.column_stack([x1, x2]), ("X1", "X2"), "m", "position", "nut positions"),
            "F": Channel(forces, ("F1", "F2"), "N", "effort", "screw forces", summary_key="peak_screw_force_N"),
        }

    # -- limits --------------------------------------------------------------------------
    def nominal_ratings(self) -> tuple[Array, Array]:
        """The nominal joint speed and effort ratings of ``params`` (SPEC §3 assumptions)."""
        return (np.array(self.params.velocity_limits, dtype=float), np.array(self.params.effort_limits, dtype=float))

    def limit_violations(self, q: Array, times: Array, joint_names: list[str]) -> list[Violation]:
        """The φ2 singularity and the screw strokes (over the non-singular samples) passed by ``q`` (N, 5)."""
        if q.shape[0] and self._clear_of_limits(q[:, 0], q[:, 1]):
            return []
        magnitude = np.abs(q[:, 1])
        found = bound_violations(magnitude, times, -math.inf, parallel.SINGULAR_PHI2, joint_names[1], 2,
                                 "singularity", True)
        ok = magnitude < parallel.SINGULAR_PHI2
        every = bool(ok.all())
        if every or np.any(ok):
            # rows already finite and short of the singularity (ok): the closure's formula without re-checks
            phi1, phi2, at = (q[:, 0], q[:, 1], times) if every else (q[ok, 0], q[ok, 1], times[ok])
            lo, hi = (float(x) for x in self.params.screw_stroke)
            for j, x in enumerate(parallel.nut_positions(phi1, phi2, self.params.L3)):
                if not (x.min() >= lo and x.max() <= hi):  # the report only for a stroke passed (or NaN)
                    found += bound_violations(x, at, lo, hi, f"X{j + 1}", j + 1, "stroke", False)
        return found

    def _clear_of_limits(self, phi1: Array, phi2: Array) -> bool:
        """True when the columns' extremes alone show every row short of the singularity and inside both
        strokes by 1e-9 m: X = φ1 ∓ (L3/2) tan φ2 with tan increasing on the non-singular range (else: check rows)."""
        lo1, hi1, lo2, hi2 = float(phi1.min()), float(phi1.max()), float(phi2.min()), float(phi2.max())
        if not -parallel.SINGULAR_PHI2 < lo2 <= hi2 < parallel.SINGULAR_PHI2 or not math.isfinite(lo1 + hi1):
            return False
        half, low_tan, high_tan = 0.5 * self.params.L3, math.tan(lo2), math.tan(hi2)
        lo, hi = (float(x) for x in self.params.screw_stroke)
        ends = (lo1 - half * high_tan, hi1 - half * low_tan, lo1 + half * low_tan, hi1 + half * high_tan)
        return lo + 1e-9 < min(ends) and max(ends) < hi - 1e-9

    def feasibility_extras(self, q: Array, v: Array, a: Array, tau: Array, times: Array, joint_names: list[str],
                           *, closed_loop: Any = None) -> FeasibilityExtras:
        """Screw ranges, strokes, nut speeds and forces (from ``closed_loop.inverse_dynamics`` when given).

        ``fields``: ``screw_min``, ``screw_max`` (2,) [m], ``screw_stroke`` (lo, hi) [m],
        ``peak_screw_speed`` (2,) [m/s], ``peak_screw_force`` (2,) [N], ``screw_force_source``
        (``"closed_loop"`` or ``"virtual_work"``); empty when every sample is singular.
        """
        extras = FeasibilityExtras(self.limit_violations(q, times, joint_names))
        ok = np.abs(q[:, 1]) < parallel.SINGULAR_PHI2
        if not np.any(ok):
            return extras
        from .drive_feasibility import add_drive_limits

        add_drive_limits(extras, self.params, times[ok], q[ok], v[ok], a[ok])  # the drives' ratings, as ratios
        p = self.params
        X = np.column_stack(parallel.to_actuators(q[ok, 0], q[ok, 1], p, check=False))
        rates = parallel.actuator_velocities(q[ok, 1], v[ok, :2], p)
        if closed_loop is not None:
            forces = np.array([closed_loop.inverse_dynamics(qk, vk, ak, check_limits=False)[:2]
                               for qk, vk, ak in zip(q[ok], v[ok], a[ok], strict=True)])
        else:
            forces = parallel.actuator_forces(q[ok, 1], tau[ok, :2], p)
        stroke = (float(p.screw_stroke[0]), float(p.screw_stroke[1]))
        source = "closed_loop" if closed_loop is not None else "virtual_work"
        extras.fields.update(screw_min=X.min(axis=0), screw_max=X.max(axis=0), screw_stroke=stroke,
                             peak_screw_speed=np.abs(rates).max(axis=0), peak_screw_force=np.abs(forces).max(axis=0),
                             screw_force_source=source)
        f = extras.fields
        extras.lines.append(f"{'screw':<10}{'range used [m]':>22}{'stroke [m]':>22}{'|Xdot| m/s':>12}"
                            f"{'|F| [N] (' + source + ')':>30}")
        for j in range(2):
            extras.lines.append(f"{'X' + str(j + 1):<10}{f['screw_min'][j]:>11.4g} .. {f['screw_max'][j]:<8.4g}"
                                f"{stroke[0]:>11.4g} .. {stroke[1]:<8.4g}{f['peak_screw_speed'][j]:>12.4g}"
                                f"{f['peak_screw_force'][j]:>30.4g}")
        return extras

    def with_rotors(self, armature: Array, viscous: Array) -> tuple[HybridHooks, Params]:
        """The machine with the rotors in its parameters (``rotor_inertia`` += armature, ``viscous_friction`` +=
        viscous), so its closed-loop model and compiled loop see the plant the joint PID drives."""
        p = self.params
        rotated = p.replace(
            rotor_inertia=tuple(float(x) for x in np.asarray(p.rotor_inertia) + armature),
            viscous_friction=tuple(float(x) for x in np.asarray(p.viscous_friction) + viscous),
        )
        return HybridHooks(rotated), rotated

    # -- display and closed loop ---------------------------------------------------------
    def display(self) -> Display:
        """The whole machine's tree (gantry, screws, nuts, blocks, swing rod, …) with both loops closed."""
        from .full_model import build_full_model

        model, visual, _, _ = build_full_model(self.params)
        return Display(model, visual, lambda q: tree_configuration(q, self.params))

    def closed_loop_model(self) -> HybridLoopModel:
        """The whole machine with both loops closed (built on first use, one per hooks object)."""
        return self._loop_model

    def compiled_backend(self) -> Any:
        """The numba loop of :mod:`hybrid5dof.machines.hybrid5dof.compiled` (imports no numba until it runs)."""
        from .compiled.backend import BACKEND

        return BACKEND

    @cached_property
    def _loop_model(self) -> HybridLoopModel:
        from .closed_loop import load_closed_loop

        return HybridLoopModel(load_closed_loop(self.params))
