"""Resolved-rate kinematics: against finite differences of the FK, least-squares identities, a hand
derivation of the hybrid's non-realisable twist direction, and the report's velocity formulas."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import any_v, in_limit_q
from hypothesis import given
from hypothesis import strategies as st
from report_jacobian import report_jee

from hybrid5dof.errors import InvalidInput
from hybrid5dof.machines.hybrid5dof.kinematics import forward
from hybrid5dof.resolved_rate import joint_rates, resolved_rates

twists = st.lists(st.floats(-2.0, 2.0), min_size=6, max_size=6).map(np.array)


def _fd_twist(q: np.ndarray, qdot: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """[v; ω] of the tool (base axes) by central differences of the closed-form FK along qdot."""
    Tp, Tm = forward(q + h * qdot), forward(q - h * qdot)
    v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
    omega = pin.log3(Tp[:3, :3] @ Tm[:3, :3].T) / (2 * h)
    return np.concatenate([v, omega])


def _unrealisable_direction(q: np.ndarray) -> np.ndarray:
    """Hand derivation from SPEC's J0: the angular columns are (0,0,−1) (φ2, φ4) and r(cψ, −sψ, −1) (φ5),
    the linear part spans R³; the unit twist orthogonal to all five columns is ω along (sin ψ, cos ψ, 0)."""
    psi = q[1] + q[3]
    return np.array([0.0, 0.0, 0.0, np.sin(psi), np.cos(psi), 0.0])


@given(q=in_limit_q(), qdot=any_v())
def test_realisable_twist_gives_back_the_joint_rates_and_matches_finite_differences(robot, q, qdot):
    twist = _fd_twist(q, qdot)  # a twist the robot can make, from the FK alone
    result = resolved_rates(robot, q, twist)
    assert result.rank == 5
    assert np.allclose(result.qdot, qdot, atol=1e-6 * (1 + np.abs(qdot).max()))
    assert result.residual_norm < 1e-6 * (1 + np.linalg.norm(twist))
    assert result.realisable or result.residual_norm < 1e-6


@given(q=in_limit_q(), twist=twists)
def test_residual_is_the_hand_derived_unrealisable_component(robot, q, twist):
    n = _unrealisable_direction(q)
    result = resolved_rates(robot, q, twist)
    assert np.allclose(result.residual, (n @ twist) * n, atol=1e-10)
    # least squares: the residual is orthogonal to every column of J (normal equations)
    J = robot.jacobian(q)
    assert np.allclose(J.T @ result.residual, 0.0, atol=1e-10)
    assert np.allclose(result.realised + result.residual, twist, atol=1e-12)


@given(q=in_limit_q(), twist=twists, other=any_v())
def test_least_squares_is_no_worse_than_any_other_rates(robot, q, twist, other):
    result = resolved_rates(robot, q, twist)
    J = robot.jacobian(q)
    assert np.linalg.norm(J @ other - twist) >= result.residual_norm - 1e-12


@given(q=in_limit_q(), twist=twists, w=st.lists(st.floats(0.1, 10.0), min_size=6, max_size=6))
def test_weighted_residual_is_orthogonal_in_the_weighted_metric(robot, q, twist, w):
    weights = np.array(w)
    result = resolved_rates(robot, q, twist, weights=weights)
    J = robot.jacobian(q)
    assert np.allclose(J.T @ (weights**2 * result.residual), 0.0, atol=1e-9 * (1 + np.abs(twist).max()))
    assert result.residual_norm == pytest.approx(np.linalg.norm(weights * result.residual))


def test_reports_tool_frame_jacobian_with_typo_fixed_is_inverted(robot):
    q = np.array([0.4, 0.3, 0.6, -0.7, 1.1])
    qdot = np.array([0.2, -0.5, 0.1, 0.8, -0.3])
    twist_tool = report_jee(q, fix_typo=True) @ qdot  # the report's Jee, in SI (L1 = 0.45 m)
    result = resolved_rates(robot, q, twist_tool, reference="local")
    assert np.allclose(result.qdot, qdot, atol=1e-12)
    # the report's Jee as printed (cos φ3 in entry (1,1)) is not the machine's: its twist is realisable
    # (the linear rows span R³) but resolves to other rates than the ones that made it
    printed = report_jee(q) @ qdot
    assert not np.allclose(resolved_rates(robot, q, printed, reference="local").qdot, qdot, atol=1e-6)


def test_reports_angular_velocity_formula_omega6(robot):
    """ω6 of the report's velocity propagation (tool frame), transcribed: correct as printed."""
    q = np.array([0.1, -0.6, 0.3, 0.9, 0.7])
    d2, d4, d5 = 0.4, -1.3, 0.6
    s5, c5, rt = np.sin(q[4]), np.cos(q[4]), np.sqrt(2.0)
    omega6 = np.array([
        rt * s5 * (d2 + d4) / 2,
        d2 * c5 / 2 - d4 / 2 - rt * d5 / 2 - d2 / 2 + d4 * c5 / 2,
        d2 / 2 + d4 / 2 + rt * d5 / 2 + d2 * c5 / 2 + d4 * c5 / 2,
    ])
    # the full rates: ω6 is the angular part of the twist they make
    qdot = np.array([0.0, d2, 0.0, d4, d5])
    assert np.allclose(robot.jacobian(q, "local")[3:] @ qdot, omega6, atol=1e-12)
    # φ2 also moves the tool point; without it (d2 = 0) the twist is [0; ω6] and resolves back to (d4, d5)
    omega6_no_phi2 = np.array(
        [rt * s5 * d4 / 2, -d4 / 2 - rt * d5 / 2 + d4 * c5 / 2, d4 / 2 + rt * d5 / 2 + d4 * c5 / 2]
    )
    result = resolved_rates(robot, q, np.concatenate([np.zeros(3), omega6_no_phi2]), reference="local")
    assert result.realisable
    assert np.allclose(result.qdot, [0.0, 0.0, 0.0, d4, d5], atol=1e-12)


def test_damping_shrinks_the_rates_and_vanishes_continuously(robot):
    q = np.array([0.5, 0.2, 0.5, 0.0, 0.3])
    twist = np.array([0.3, -0.2, 0.1, 0.4, 0.2, -0.5])
    exact = resolved_rates(robot, q, twist)
    damped = resolved_rates(robot, q, twist, damping=0.5)
    assert np.linalg.norm(damped.qdot) < np.linalg.norm(exact.qdot)
    assert np.allclose(resolved_rates(robot, q, twist, damping=1e-9).qdot, exact.qdot, atol=1e-7)
    # damped least squares solves (JᵀJ + λ²I) q̇ = Jᵀ ξ
    J = robot.jacobian(q)
    assert np.allclose((J.T @ J + 0.25 * np.eye(5)) @ damped.qdot, J.T @ twist, atol=1e-12)


def test_six_joint_robot_has_no_residual():
    from hybrid5dof.example_robots import load_example

    try:
        ur5 = load_example("ur5", with_geometry=False)
    except Exception as exc:  # example-robot-data is an optional extra
        pytest.skip(f"example-robot-data not available: {exc}")
    q = np.array([0.3, -1.2, 1.4, -0.7, 0.9, 0.2])
    twist = np.array([0.1, -0.2, 0.05, 0.3, -0.1, 0.2])
    result = resolved_rates(ur5, q, twist)
    assert result.rank == 6 and result.realisable
    assert np.allclose(ur5.jacobian(q) @ joint_rates(ur5, q, twist), twist, atol=1e-10)


def test_singular_configuration_loses_rank(robot):
    """At φ2 = 90° the φ1 and φ2 columns of J0 are parallel (SPEC §4): rank 4, condition infinite."""
    q = np.array([0.5, np.pi / 2, 0.5, 0.0, 0.0])
    result = resolved_rates(robot, q, np.array([0.0, 0.1, 0.0, 0.0, 0.0, 0.0]))
    assert result.rank == 4 and result.condition == float("inf")
    assert np.all(np.isfinite(result.qdot))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"twist": np.zeros(5)}, "twist"),
        ({"twist": np.full(6, np.nan)}, "twist"),
        ({"weights": [1, 1, 1, 1, 1, 0]}, "weights"),
        ({"damping": -0.1}, "damping"),
        ({"rcond": 1.5}, "rcond"),
    ],
)
def test_bad_input_is_refused_with_its_name(robot, kwargs, match):
    arguments = {"twist": np.zeros(6), **kwargs}
    with pytest.raises(InvalidInput, match=match):
        resolved_rates(robot, np.zeros(5), **arguments)
