"""The branch plan along a tool motion (toolpath_plan): the pole is crossed on φ5, near misses keep the branch."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid5dof.machines.hybrid5dof.tool_axis import angle_from_pole, branch_angles
from hybrid5dof.machines.hybrid5dof.toolpath_ik import ToolPathTrajectory
from hybrid5dof.machines.hybrid5dof.toolpath_plan import MAX_STEP, POLE, plan_piece
from hybrid5dof.toolpath.geometry import PathPoint
from hybrid5dof.toolpath.motion import Piece, ToolMotionPath
from tests.helpers import assert_no_jump

TIP = np.array([0.0, -1.4, -1.6])


class _Swing:
    """Tip held at TIP; the axis turns at 1 rad per unit of u in a vertical plane, ``miss`` rad off the pole.

    The plane passes ``miss`` from the pole; the closest point is at u = ``at``.
    """

    def __init__(self, at: float, miss: float = 0.0) -> None:
        self.at_u, self.miss = at, miss

    def at(self, u):
        s = np.asarray(u, dtype=float).reshape(-1) - self.at_u
        zero = np.zeros((s.size, 3))
        c, m = math.cos(self.miss), math.sin(self.miss)
        # a great circle: cos s · closest + sin s · heading, closest = (0, m, −c), heading = (1, 0, 0)
        axis = np.column_stack([np.sin(s), m * np.cos(s), -c * np.cos(s)])
        rate = np.column_stack([np.cos(s), -m * np.sin(s), c * np.sin(s)])
        return PathPoint(np.tile(TIP, (s.size, 1)), zero, zero.copy(), axis, rate, -axis)


def _piece(geometry, u0: float) -> Piece:
    return Piece(0.0, 1.0, geometry, lambda t: (u0 + np.asarray(t, dtype=float), np.ones_like(t), np.zeros_like(t)),
                 kind="curve")


def _plan(geometry, u0):
    """The plan from the start's +φ5 branch."""
    psi, phi5 = branch_angles(geometry.at(np.array([u0])).axis, 1.0)
    return plan_piece(_piece(geometry, u0), float(psi[0]), float(phi5[0]))


@pytest.mark.parametrize("u0", [0.0, 1e4])
def test_a_crossing_is_carried_by_phi5_even_where_the_grid_cannot_reach_the_pole(u0):
    """At u ≈ 1e4 the grid's spacing stops at ≈ 1e-9 (rounding of u), 10× POLE: no sample lands on the pole."""
    plan = _plan(_Swing(u0 + 0.3), u0)
    assert plan.kind == "path"
    assert np.abs(np.diff(plan.psi)).max() < MAX_STEP and np.abs(np.diff(plan.phi5)).max() < MAX_STEP
    assert plan.phi5[0] > 0.25 and plan.phi5[-1] < -0.9  # φ5 changes sign: it carries the crossing
    if u0 > 0.0:
        closest = angle_from_pole(_Swing(u0 + 0.3).at(plan.u).axis).min()
        assert closest > POLE  # the case the fallback is for: the pole is crossed between two samples


@pytest.mark.parametrize("miss", [1e-8, 1e-4, 0.05])
def test_a_near_miss_keeps_the_branch_and_swings_psi(miss):
    plan = _plan(_Swing(0.3, miss), 0.0)
    assert np.all(plan.phi5 > 0.0)  # never through zero: the pole is not crossed
    assert np.abs(np.diff(plan.psi)).max() < MAX_STEP
    assert abs(plan.psi[-1] - plan.psi[0]) > 2.5  # the azimuth turned by ≈ π, so ψ did too


def test_the_trajectory_of_an_unresolvable_crossing_is_continuous_and_exact():
    u0 = 1e4
    motion = ToolMotionPath("swing", [_piece(_Swing(u0 + 0.3), u0)])
    traj = ToolPathTrajectory(motion)
    assert_no_jump(traj, dt=1e-3)
    q = traj.joint(traj.times(1e-3)).q
    assert q[:, 4].min() < -0.9 and q[:, 4].max() > 0.25
