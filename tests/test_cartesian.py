"""CartesianTrajectory: the remembered last query (reference rows of repeated simulations)."""

from __future__ import annotations

import numpy as np

import hybrid5dof
from hybrid5dof.machines.hybrid5dof.task_ik import joint_from_task
from hybrid5dof.trajectory import saddle


def test_a_repeated_query_returns_fresh_arrays_equal_to_the_ik():
    path = saddle()
    times = np.linspace(0.0, 12.0, 3001)
    first = path.joint(times)
    first.q[:] = 0.0  # the caller owns what it got: the next answer is not touched
    second = path.joint(times)
    expected = joint_from_task(path._task(times), times, path.psi, path.phi5, path.params)  # the IK by hand
    for got, want in zip(second, expected, strict=True):
        assert np.array_equal(got, want)
    assert np.array_equal(path.task(times[::2]).p, path._task(times[::2]).p)


def test_other_times_or_attributes_are_computed_again():
    path = saddle()
    times = np.linspace(0.0, 12.0, 1001)
    before = path.joint(times)
    assert not np.array_equal(path.joint(times + 1e-3).q, before.q)
    path.psi = 0.2  # ψ = φ2 + φ4: only φ4 moves
    after = path.joint(times)
    assert np.allclose(after.q[:, 3] - before.q[:, 3], 0.2, rtol=0, atol=1e-15)
    path.params = hybrid5dof.REFERENCE.replace(L0=hybrid5dof.REFERENCE.L0 + 0.01)  # φ3 = −pz − L0
    assert np.allclose(path.joint(times).q[:, 2] - after.q[:, 2], -0.01, rtol=0, atol=1e-15)
