"""The toolkit on generic arms (example-robot-data ur5 and panda): loading, dynamics identities,
numerical IK round trip, computed-torque tracking of a quintic move."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid5dof import InvalidInput
from hybrid5dof.example_robots import EXAMPLES, load_example

ARMS = ("ur5", "panda")


@pytest.fixture(scope="module", params=ARMS)
def arm(request):
    return load_example(request.param)


def _state(arm, seed):
    rng = np.random.default_rng(seed)
    lo, hi = arm.model.lowerPositionLimit, arm.model.upperPositionLimit
    q = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
    return q, rng.uniform(-1, 1, arm.nv), rng.uniform(-1, 1, arm.nv)


def test_unknown_name_lists_the_available_ones():
    with pytest.raises(InvalidInput, match=r"unknown example robot 'ur6'; available: \[.*'panda'.*'ur5'"):
        load_example("ur6")
    with pytest.raises(InvalidInput, match=r"unknown example robot \['ur5'\]; available"):
        load_example(["ur5"])  # type: ignore[arg-type]


def test_every_listed_arm_loads_with_meshes():
    for name in EXAMPLES:
        robot = load_example(name)
        assert robot.nq == robot.nv >= 2
        assert robot.visual_model is not None and robot.visual_model.ngeoms > 0
        assert all(obj.meshPath == "" or obj.meshPath.startswith("/") for obj in robot.visual_model.geometryObjects)


@settings(max_examples=20)
@given(st.integers(0, 2**31 - 1))
def test_dynamics_identities(arm, seed):
    q, v, a = _state(arm, seed)
    M = arm.mass_matrix(q)
    assert np.allclose(M, M.T, atol=1e-12)
    assert np.linalg.eigvalsh(M)[0] > 0
    tau = arm.inverse_dynamics(q, v, a)
    assert np.allclose(arm.forward_dynamics(q, v, tau), a, atol=1e-8)
    assert np.allclose(arm.inverse_dynamics(q, v, np.zeros(arm.nv)), arm.nonlinear_effects(q, v), atol=1e-10)
    assert np.allclose(arm.inverse_dynamics(q, np.zeros(arm.nv), np.zeros(arm.nv)), arm.gravity(q), atol=1e-10)
    # Ṁ − 2C is skew-symmetric, Ṁ by central differences along v
    h = 1e-6
    M_dot = (arm.mass_matrix(q + h * v) - arm.mass_matrix(q - h * v)) / (2 * h)
    N = M_dot - 2 * arm.coriolis_matrix(q, v)
    assert np.allclose(N, -N.T, atol=1e-6)


def test_numerical_ik_round_trip(arm):
    from hybrid5dof import numerical_ik

    rng = np.random.default_rng(11)
    for _ in range(5):
        q_goal, _, _ = _state(arm, int(rng.integers(1 << 30)))
        target = arm.fk(q_goal)
        q0 = q_goal + rng.normal(0, 0.15, arm.nq)
        result = numerical_ik.solve(arm, target, q0)
        assert result.converged
        reached = arm.fk(result.q)
        assert np.allclose(reached.homogeneous, target.homogeneous, atol=1e-8)


def test_computed_torque_tracks_a_quintic_move(arm):
    from hybrid5dof.control import ComputedTorque
    from hybrid5dof.simulation import simulate
    from hybrid5dof.trajectory import quintic

    q0, _, _ = _state(arm, 3)
    q1, _, _ = _state(arm, 4)
    move = quintic(q0, q1, 1.0)
    history = simulate(arm, move, ComputedTorque(arm), dt=2e-3, q0=q0 + 0.01)
    # a 0.01 rad offset decays as (1 + 5t)e^(−5t): ≈ 4e-4 rad left at t = 1 s
    final_error = np.abs(history.error[-1]).max()
    assert final_error < 0.01 * (1 + 5) * np.exp(-5) * 1.05
    assert np.allclose(history.q[-1], q1, atol=1e-3)
