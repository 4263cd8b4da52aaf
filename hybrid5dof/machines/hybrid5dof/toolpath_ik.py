"""Joint motion of the hybrid robot along a 5-axis tool motion: :class:`ToolPathTrajectory`.

The tool tip follows the motion's p(t) and the tool z axis its a(t); the rotation about the tool
axis is left free (the spindle's), so each sample has the closed-form solution of SPEC §4 on the
continuous branch planned by :mod:`.toolpath_plan` (no branch flips, φ4 and φ5 unwrapped).

**Accuracy: analytic.** q(t) is the closed form at every queried t (not interpolated); q̇, q̈ are
the exact rates of the position joints (SPEC §4 differentiated) and of (ψ, φ5) by implicit
differentiation of the axis. Within :data:`NEAR_POLE` of the pole, where that differentiation is
ill-conditioned, and on the equator (within 1e-9 rad of a horizontal axis, φ5 = ±π, where ∂a/∂ψ ∥ ∂a/∂φ5),
the rates of ψ and φ5 come from a cubic through four closed-form samples of the path parameter
1e-4 rad of axis travel away (error O(h²) relative on q̈). Every batch of samples is
checked by the closed-form FK: tip within 1e-9 m, axis within 1e-9 rad, or an internal error is raised.

At a pole departure from rest where ψ must change (the previous ψ is not the departure limit), a
dwell is inserted: tip and axis hold while φ4 turns by a quintic rest-to-rest law (the tool spins
about its own axis), with peak speed ≤ ``spin_speed`` and acceleration ≤ ``spin_acceleration``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._checks import as_finite_float
from ...errors import Hybrid5dofError, InvalidInput, UnreachablePose
from ...toolpath.motion import Hold, ToolMotion, ToolMotionPath, by_piece
from ...trajectory.base import JointSample, TaskSample, Trajectory, _unbatch, as_times
from ...trajectory.timescaling import polynomial_scaling
from ._resolve import resolve_params
from .kinematics import forward
from .params import Params
from .task_ik import joint_from_task
from .tool_axis import angle_from_pole, axis_rates, branch_angles
from .toolpath_plan import POLE, PiecePlan, departure_limit, entry_at_pole, plan_piece, unwrap_near

__all__ = ["FK_TOLERANCE", "NEAR_POLE", "ToolPathTrajectory"]

Array = NDArray[np.float64]

#: Below this axis angle from the pole [rad] the (ψ, φ5) rates come from a stencil.
NEAR_POLE = 1e-6
#: FK check of every sample: tip [m] and axis [rad].
FK_TOLERANCE = 1e-9
_STENCIL_TRAVEL = 1e-4  # rad of axis travel between stencil points
_UPWARD_SLACK = 1e-12  # a_z may exceed 0 by rounding only
_ON_EQUATOR = 1e-9  # |π − |φ5|| [rad] below which the axis counts as on the equator (the solve is singular)
_CROSSING_ZONE = 1e-4  # rad from the pole: where a crossing's axis is led exactly through it
_MAX_PSI0 = 100.0  # rad: a few turns either way; far beyond, the angles lose the digits the FK check needs
# quintic rest-to-rest: peak speed 15/8 Δ/T, peak acceleration 10/√3 Δ/T²
_QUINTIC_SPEED, _QUINTIC_ACCEL = 1.875, 10.0 / math.sqrt(3.0)


class ToolPathTrajectory(Trajectory):
    """The hybrid robot's joint trajectory along a tool motion (tip and tool axis, base frame).

    Args:
        motion: a :class:`~hybrid5dof.toolpath.ToolMotionPath` (e.g. ``ToolPath.timed(frame)``).
        params: robot parameters (reference when ``None``).
        branch: sign of φ5 where the start leaves it free (+1 or −1).
        psi0: ψ = φ2 + φ4 [rad] at the start when the path begins with the axis held vertical (ψ free
            there; a φ4-only turn is inserted before the axis leaves the pole if needed). By default the
            ψ the first departure from the pole needs (no turn), or φ2(0) (φ4(0) = 0).
        spin_speed, spin_acceleration: limits of the φ4 turns inserted at pole departures [rad/s, rad/s²].
        name: trajectory name (the motion's by default).

    Raises:
        UnreachablePose: the axis points upward somewhere (a_z > 0), or the tip leaves |px| ≤ L1.
        InvalidInput: a bad branch or limit.
    """

    def __init__(self, motion: ToolMotionPath, params: Params | None = None, *, branch: int = 1,
                 psi0: float | None = None, spin_speed: float = 2.0, spin_acceleration: float = 10.0,
                 name: str | None = None) -> None:
        if branch not in (1, -1):
            raise InvalidInput(f"branch must be +1 or -1 (the sign of phi5), got {branch!r}")
        for label, value in (("spin_speed", spin_speed), ("spin_acceleration", spin_acceleration)):
            if not as_finite_float(value, label) > 0.0:  # a string or NaN: InvalidInput naming it
                raise InvalidInput(f"{label} must be a finite number > 0, got {value!r}")
        if psi0 is not None and not abs(as_finite_float(psi0, "psi0")) <= _MAX_PSI0:
            raise InvalidInput(f"psi0 must be an angle within ±{_MAX_PSI0:g} rad (φ2 + φ4 at the start), got {psi0!r}")
        self.params = resolve_params(params)
        self.branch, self.spin_speed, self.spin_acceleration = branch, float(spin_speed), float(spin_acceleration)
        self._check_reach(motion)
        start_phi2 = float(joint_from_task(self._task_of(motion, np.zeros(1)), np.zeros(1), 0.0, 0.0,
                                           self.params).q[0, 1])
        self._psi_ref = start_phi2 if psi0 is None else float(psi0)
        if psi0 is None:  # a start at the pole leaves ψ free: take the first departure's, no spin needed
            for piece in motion.pieces:
                at_pole, direction = entry_at_pole(piece)
                if not at_pole:
                    break
                if direction is not None:  # φ4 is held until then: φ4 = limit − φ2 where the axis leaves
                    start = np.array([piece.start])
                    phi2 = float(joint_from_task(self._task_of(motion, start), start, 0.0, 0.0, self.params).q[0, 1])
                    phi4 = float(unwrap_near(departure_limit(direction, float(branch)) - phi2, 0.0))
                    self._psi_ref = start_phi2 + phi4
                    break
        plans, dwells = self._plan(motion)
        if dwells:
            motion = motion.with_dwells(dwells)
            plans, again = self._plan(motion)
            assert not again, "a pole dwell was still needed after inserting the dwells"
        self.motion, self.plans, self.dwells = motion, plans, dwells
        super().__init__(name or motion.name, motion.duration, 5)

    # -- planning ----------------------------------------------------------------------------
    def _check_reach(self, motion: ToolMotionPath) -> None:
        """Every piece's ends and 17 points inside it, and a uniform grid: axis downward, tip in reach.

        The ends hold every programmed point (a great circle between two axes of the lower hemisphere
        stays in it, so a linear move is settled there); the inner points catch curved pieces.
        """
        inner = np.linspace(0.0, 1.0, 17)
        for piece in motion.pieces:  # piece by piece: a refused point is named by its own program line
            times = piece.start + inner * piece.duration
            axis = piece.geometry.at(piece.parameter(inner * piece.duration)[0]).axis
            up = axis[:, 2] > _UPWARD_SLACK
            if np.any(up):
                i = int(np.argmax(up))
                line = getattr(piece.geometry, "line", 0)
                where = f" (program line {line})" if line else ""
                raise UnreachablePose(
                    f"the tool axis {axis[i].tolist()} at t = {times[i]:.6g} s{where} points upward (a_z = "
                    f"{axis[i, 2]:.3g} > 0): the robot reaches only the lower hemisphere of tool directions")
        times = np.unique(np.concatenate(
            [np.linspace(0.0, motion.duration, 2001)] + [p.start + inner * p.duration for p in motion.pieces]))
        sample = motion.motion(times)
        joint_from_task(TaskSample(sample.p, sample.v, sample.a), times, 0.0, 0.0, self.params)

    @staticmethod
    def _task_of(motion: ToolMotionPath, times: Array) -> TaskSample:
        sample = motion.motion(times)
        return TaskSample(sample.p, sample.v, sample.a)

    def _departure(self, piece: Any, psi_prev: float) -> tuple[float, float] | None:
        """(ψ to start with, its branch sign) when ``piece`` leaves the pole; None when it does not."""
        at_pole, direction = entry_at_pole(piece)
        if not at_pole or direction is None:
            return None
        options = [(float(unwrap_near(departure_limit(direction, s), psi_prev)), s) for s in (1.0, -1.0)]
        return min(options, key=lambda option: (abs(option[0] - psi_prev), -option[1] * self.branch))

    def _plan(self, motion: ToolMotionPath) -> tuple[list[PiecePlan], dict[int, float]]:
        pieces = motion.pieces
        plans: list[PiecePlan] = []
        dwells: dict[int, float] = {}
        psi_prev, phi5_prev = self._psi_ref, 0.0
        first = pieces[0]
        start_axis = first.geometry.at(first.parameter(np.zeros(1))[0]).axis
        if angle_from_pole(start_axis)[0] >= POLE:  # the start fixes ψ up to the branch
            psi, phi5 = branch_angles(start_axis, float(self.branch))
            psi_prev, phi5_prev = float(unwrap_near(psi[0], self._psi_ref)), float(phi5[0])
        else:  # a start at the pole that leaves it at once: ψ is the departure limit of the chosen branch
            direction = entry_at_pole(first)[1]
            if direction is not None:
                psi_prev = float(unwrap_near(departure_limit(direction, float(self.branch)), self._psi_ref))
        for k, piece in enumerate(pieces):
            if piece.kind == "dwell" and isinstance(piece.geometry, Hold) and k + 1 < len(pieces):
                leave = self._departure(pieces[k + 1], psi_prev)
                if leave is not None and abs(leave[0] - psi_prev) > 1e-12:
                    turn = leave[0] - psi_prev
                    plans.append(PiecePlan("spin", psi_prev, leave[0], phi5_prev, phi5_prev, turn=turn))
                    psi_prev = leave[0]
                    continue
            leave = self._departure(piece, psi_prev) if k > 0 else None
            if leave is not None and abs(leave[0] - psi_prev) > 1e-12:
                turn = abs(leave[0] - psi_prev)
                dwells[k - 1] = max(_QUINTIC_SPEED * turn / self.spin_speed,
                                    math.sqrt(_QUINTIC_ACCEL * turn / self.spin_acceleration), 1e-3)
                psi_prev = leave[0]
            plan = plan_piece(piece, psi_prev, phi5_prev)
            if plan.kind == "hold" and not isinstance(piece.geometry, Hold):
                plan = self._hold_phi4(motion, piece, plan)
            plans.append(plan)
            psi_prev, phi5_prev = plan.psi_end, plan.phi5_end
        return plans, dwells

    def _hold_phi4(self, motion: ToolMotionPath, piece: Any, plan: PiecePlan) -> PiecePlan:
        """At the pole φ4 is free: keep it still while the tip moves (ψ = φ2 + φ4 follows φ2)."""
        ends = np.array([piece.start, piece.end])
        phi2 = joint_from_task(self._task_of(motion, ends), ends, 0.0, 0.0, self.params).q[:, 1]
        phi4 = plan.psi_start - float(phi2[0])
        return PiecePlan("hold", plan.psi_start, float(phi2[1]) + phi4, plan.phi5_start, plan.phi5_end, phi4=phi4)

    # -- evaluation --------------------------------------------------------------------------
    def _closed_form(self, plan: PiecePlan, u: Array, axis: Array) -> tuple[Array, Array]:
        """(ψ, φ5) on the planned branch at parameters ``u``: the closed form nearest the plan's grid."""
        assert plan.u is not None and plan.psi is not None and plan.phi5 is not None
        ref_psi = np.interp(u, plan.u, plan.psi) if plan.u[-1] >= plan.u[0] else np.interp(
            u, plan.u[::-1], plan.psi[::-1])
        ref_phi5 = np.interp(u, plan.u, plan.phi5) if plan.u[-1] >= plan.u[0] else np.interp(
            u, plan.u[::-1], plan.phi5[::-1])
        best_psi, best_phi5 = _nearest_branch(axis, ref_psi, ref_phi5)
        angle = angle_from_pole(axis)
        pole = angle < POLE
        best_psi[pole] = ref_psi[pole]  # undetermined there: the plan's continuous value
        best_phi5[pole] = unwrap_near(0.0, ref_phi5[pole])
        if plan.crossings:
            self._through_the_pole(plan, u, axis, angle, ref_psi, ref_phi5, best_psi, best_phi5)
        return best_psi, best_phi5

    @staticmethod
    def _through_the_pole(plan: PiecePlan, u: Array, axis: Array, angle: Array, ref_psi: Array, ref_phi5: Array,
                          psi: Array, phi5: Array) -> None:
        """Near a crossing, (ψ, φ5) of the axis moved onto a line exactly through the pole (in place).

        The plan crosses where its grid lands within POLE of the pole; the line itself may miss it by
        δ < POLE, and followed exactly ψ would swing by δ/θ (up to 1 rad) in θ/ω seconds. Subtracting
        the horizontal part b_c the axis has at the grid's pole sample leads it through the pole; the
        axis moves by |b_c| < POLE (inside the FK check), and ψ is smooth. Blended back into the closed
        form between 1e-5 and 1e-4 rad from the pole, where the two differ by ≤ POLE / θ.
        """
        for u_c, speed, bx, by, dbx, dby in plan.crossings:
            near = (angle < _CROSSING_ZONE) & (np.abs(u - u_c) * speed <= 2.0 * _CROSSING_ZONE)
            if not np.any(near):
                continue
            moved = axis[near].copy()
            moved[:, 0] -= bx
            moved[:, 1] -= by
            # where the moved horizontal part is tiny its azimuth is rounding: take the line through the
            # pole itself, (u − u_c) b'(u_c) (off the true one by b'' Δu²/2, far below POLE)
            tiny = np.hypot(moved[:, 0], moved[:, 1]) < 1e-8
            du = u[near][tiny] - u_c
            moved[tiny, 0], moved[tiny, 1] = du * dbx, du * dby
            moved /= np.linalg.norm(moved, axis=1)[:, None]
            line_psi, line_phi5 = _nearest_branch(moved, ref_psi[near], ref_phi5[near])
            on_pole = angle_from_pole(moved) == 0.0  # u = u_c itself: ψ undetermined, the plan's
            line_psi[on_pole] = ref_psi[near][on_pole]
            x = np.clip((np.log10(np.maximum(angle[near], 1e-300)) + 5.0), 0.0, 1.0)  # 0 below 1e-5, 1 at 1e-4
            w = x * x * (3.0 - 2.0 * x)
            psi[near] = line_psi + w * (psi[near] - line_psi)
            phi5[near] = line_phi5 + w * (phi5[near] - line_phi5)

    def _stencil(self, k: int, u: Array) -> tuple[Array, Array, Array, Array, Array]:
        """ψ, Ψ', Ψ'', Φ5', Φ5'' at parameters ``u`` (M,) from cubics through four closed-form samples each.

        The samples lie ±1, ±2 steps h away, h = 1e-4 rad of axis travel; where the axis does not
        move with u (|da/du| < 1e-12) the rates are 0 and ψ is the closed form.
        """
        piece, plan = self.motion.pieces[k], self.plans[k]
        here = piece.geometry.at(u)
        speed = np.linalg.norm(here.daxis, axis=1)
        still = speed < 1e-12
        h = _STENCIL_TRAVEL / np.where(still, 1.0, speed)
        offsets = np.array([-2.0, -1.0, 1.0, 2.0])
        us = (u[:, None] + offsets[None, :] * h[:, None]).reshape(-1)
        psi, phi5 = (values.reshape(-1, 4) for values in self._closed_form(plan, us, piece.geometry.at(us).axis))
        inverse = np.linalg.inv(np.vander(offsets, 4, increasing=True))  # cubic coefficients = V⁻¹ y
        c_psi, c_phi5 = psi @ inverse.T, phi5 @ inverse.T
        value = np.where(still, self._closed_form(plan, u, here.axis)[0], c_psi[:, 0])
        moving = (~still).astype(float)
        return (value, moving * c_psi[:, 1] / h, moving * 2.0 * c_psi[:, 2] / h**2,
                moving * c_phi5[:, 1] / h, moving * 2.0 * c_phi5[:, 2] / h**2)

    def _orientation(self, index: NDArray[np.intp], u: Array, ud: Array, udd: Array, sample: ToolMotion,
                     times: Array) -> tuple[Array, ...]:
        n = u.size
        psi, phi5, psi_d, phi5_d, psi_dd, phi5_dd = (np.zeros(n) for _ in range(6))
        for k, rows in by_piece(index):
            plan, piece = self.plans[k], self.motion.pieces[k]
            if plan.kind == "hold" and plan.phi4 is not None:
                phi5[rows] = plan.phi5_start  # ψ = φ2 + φ4 (held): set in _joint from φ2
            elif plan.kind == "hold":
                psi[rows], phi5[rows] = plan.psi_start, plan.phi5_start
            elif plan.kind == "spin":
                law = polynomial_scaling("quintic", piece.duration)
                s, sd, sdd = law(times[rows] - piece.start)
                psi[rows] = plan.psi_start + plan.turn * s
                psi_d[rows], psi_dd[rows] = plan.turn * sd, plan.turn * sdd
                phi5[rows] = plan.phi5_start
            else:
                axis = sample.axis[rows]
                psi[rows], phi5[rows] = self._closed_form(plan, u[rows], axis)
                rates = axis_rates(psi[rows], phi5[rows], sample.axis_rate[rows], sample.axis_acc[rows])
                psi_d[rows], phi5_d[rows], psi_dd[rows], phi5_dd[rows] = rates
                # the closed-form rates are ill-conditioned near the pole (a stencil of closed-form
                # samples there) and singular exactly on the equator (φ5 = ±π, a horizontal axis, where
                # ∂a/∂ψ ∥ ∂a/∂φ5: NaN); next to the equator they are exact, however large
                equator = np.abs(math.pi - np.abs(unwrap_near(phi5[rows], 0.0))) < _ON_EQUATOR
                singular = equator | ~(np.isfinite(psi_d[rows]) & np.isfinite(phi5_d[rows])
                                       & np.isfinite(psi_dd[rows]) & np.isfinite(phi5_dd[rows]))
                near = rows[(angle_from_pole(axis) < NEAR_POLE) | singular]
                if near.size:
                    value, d1, d2, f1, f2 = self._stencil(int(k), u[near])
                    at_pole = angle_from_pole(sample.axis[near]) < POLE
                    psi[near[at_pole]] = value[at_pole]
                    w, c = ud[near], udd[near]
                    psi_d[near], psi_dd[near] = d1 * w, d2 * w**2 + d1 * c
                    phi5_d[near], phi5_dd[near] = f1 * w, f2 * w**2 + f1 * c
        return psi, phi5, psi_d, phi5_d, psi_dd, phi5_dd

    def _joint(self, times: Array) -> JointSample:
        index, u, ud, udd = self.motion.locate(times)
        sample = self.motion.motion(times)
        position = joint_from_task(TaskSample(sample.p, sample.v, sample.a), times, 0.0, 0.0, self.params)
        psi, phi5, psi_d, phi5_d, psi_dd, phi5_dd = self._orientation(index, u, ud, udd, sample, times)
        q, qd, qdd = position.q.copy(), position.qd.copy(), position.qdd.copy()
        for k, rows in by_piece(index):
            held = self.plans[k].phi4
            if held is not None:
                psi[rows], psi_d[rows], psi_dd[rows] = q[rows, 1] + held, qd[rows, 1], qdd[rows, 1]
        q[:, 3], q[:, 4] = psi - q[:, 1], phi5
        qd[:, 3], qd[:, 4] = psi_d - qd[:, 1], phi5_d
        qdd[:, 3], qdd[:, 4] = psi_dd - qdd[:, 1], phi5_dd
        self._verify(q, sample, times)
        return JointSample(q, qd, qdd)

    def _verify(self, q: Array, sample: ToolMotion, times: Array) -> None:
        poses = forward(q, self.params)
        tip = np.linalg.norm(poses[:, :3, 3] - sample.p, axis=1)
        axis = 2.0 * np.arcsin(np.clip(0.5 * np.linalg.norm(poses[:, :3, 2] - sample.axis, axis=1), 0.0, 1.0))
        worst = int(np.argmax(np.maximum(tip, axis)))
        if tip[worst] > FK_TOLERANCE or axis[worst] > FK_TOLERANCE:
            raise Hybrid5dofError(
                f"internal check failed: at t = {times[worst]:.9g} s the FK of q = {q[worst].tolist()} misses the "
                f"tool path by {tip[worst]:.3g} m (tip) and {axis[worst]:.3g} rad (axis); please report this")

    def _bytes_per_sample(self) -> float:
        """A tool-path sample also holds the tool motion, both branches and the FK check: ≈ 3× a joint one
        (measured: 672 B per sample for ``joint()``, 780 B for ``pole_report``)."""
        return 3.0 * super()._bytes_per_sample()

    # -- task-space views ----------------------------------------------------------------------
    def task(self, t: Any) -> TaskSample:
        """Tool-tip position, velocity and acceleration [m, m/s, m/s²] in the base frame at ``t`` [s]."""
        times, batched = as_times(t)
        return _unbatch(self._task_of(self.motion, times), batched)

    def tool_axis(self, t: Any) -> Array:
        """Reference tool axis (unit, base frame) at ``t`` [s]: (3,) or (N, 3)."""
        times, batched = as_times(t)
        axis = self.motion.motion(times).axis
        return axis if batched else axis[0]


def _nearest_branch(axis: Array, ref_psi: Array, ref_phi5: Array) -> tuple[Array, Array]:
    """(ψ, φ5) (N,) of ``axis`` (N, 3) on the branch, and the turns, nearest the reference values."""
    best_psi, best_phi5, best_cost = ref_psi.copy(), ref_phi5.copy(), np.full(len(axis), np.inf)
    for s in (1.0, -1.0):
        psi, phi5 = branch_angles(axis, s)
        psi, phi5 = unwrap_near(psi, ref_psi), unwrap_near(phi5, ref_phi5)
        cost = np.abs(psi - ref_psi) + np.abs(phi5 - ref_phi5)
        better = cost < best_cost
        best_psi[better], best_phi5[better], best_cost[better] = psi[better], phi5[better], cost[better]
    return best_psi, best_phi5
