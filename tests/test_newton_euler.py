"""Pinocchio's serial dynamics against the hand-derived Newton–Euler reference (Craig ch. 6)."""

from __future__ import annotations

import ast
import math
import pathlib

import numpy as np
import pytest
from conftest import any_q, any_v, in_limit_q
from hypothesis import given

import hybrid5dof
from hybrid5dof.dh import DHLink
from hybrid5dof.machines.hybrid5dof.newton_euler import hybrid_newton_euler
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.reference import Body, NewtonEuler

RTOL = 1e-9

#: A parameter set with rotor inertia and both friction terms on (values of a plausible drive train).
LOSSY = REFERENCE.replace(
    rotor_inertia=(2.0, 0.35, 1.5, 0.08, 0.05),
    viscous_friction=(40.0, 6.0, 30.0, 1.2, 0.8),
    coulomb_friction=(25.0, 4.0, 20.0, 0.9, 0.6),
)


def assert_close(actual: np.ndarray, expected: np.ndarray) -> None:
    """Relative agreement to 1e-9 of the largest entry (entries near zero compare absolutely)."""
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=RTOL, atol=RTOL * scale)


@pytest.fixture(scope="module")
def lossy_robot() -> hybrid5dof.Robot:
    return hybrid5dof.load(LOSSY)


@pytest.fixture(scope="module")
def reference() -> NewtonEuler:
    return hybrid_newton_euler(REFERENCE)


def test_reference_matches_a_hand_solved_pendulum() -> None:
    """One revolute link, point mass m at distance l on x1, gravity −g·y0 in the plane of motion:
    τ = m l² q̈ + m g l cos q (+ rotor and friction terms)."""
    m, l, g = 3.0, 0.7, 9.81
    pendulum = NewtonEuler(
        [DHLink(0.0, 0.0, 0.0, 0.0, "revolute")],
        [Body(m, np.array([l, 0.0, 0.0]), np.zeros((3, 3)))],
        [0.0, -g, 0.0],
        rotor_inertia=[0.2],
        viscous=[0.5],
        coulomb=[0.3],
        coulomb_velocity_scale=0.05,
    )
    for q, qd, qdd in [(0.3, 1.1, -2.0), (-2.0, -0.4, 0.7), (1.5, 0.0, 0.0)]:
        expected = m * l * l * qdd + m * g * l * math.cos(q) + 0.2 * qdd + 0.5 * qd + 0.3 * math.tanh(qd / 0.05)
        assert pendulum.torques([q], [qd], [qdd])[0] == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_reference_matches_a_hand_solved_slider() -> None:
    """Prismatic z joint below a revolute z joint (a spinning slider): mass m at radius 0 on the
    slider axis feels no centrifugal term; with the COM offset r on x2, joint 1 sees (I + m r²) q̈1."""
    m, r = 2.0, 0.4
    chain = NewtonEuler(
        [DHLink(0.0, 0.0, 0.0, 0.0, "revolute"), DHLink(0.0, 0.0, 0.0, 0.0, "prismatic")],
        [Body(0.0, np.zeros(3), np.zeros((3, 3))), Body(m, np.array([r, 0.0, 0.0]), np.diag([0.0, 0.0, 0.1]))],
        [0.0, 0.0, -9.81],
    )
    tau = chain.torques([0.4, 0.2], [1.3, -0.5], [2.0, 0.7])
    assert tau[0] == pytest.approx((0.1 + m * r * r) * 2.0, rel=1e-12)
    assert tau[1] == pytest.approx(m * (0.7 + 9.81), rel=1e-12)


def test_reference_has_no_pinocchio() -> None:
    """The reference imports neither Pinocchio nor the toolkit's Pinocchio path."""
    folder = pathlib.Path(hybrid5dof.reference.__file__).parent
    forbidden = ("pinocchio", "robot", "dynamics", "hybrid5dof.robot", "hybrid5dof.dynamics")
    for source in folder.glob("*.py"):
        for node in ast.walk(ast.parse(source.read_text())):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [(node.module or "").lstrip(".")] + [alias.name for alias in node.names]
            else:
                continue
            assert not any(name.split(".")[0] in forbidden or name in forbidden for name in names), (source, names)


def test_moving_mass_is_121_5_kg_in_both_models(robot: hybrid5dof.Robot, reference: NewtonEuler) -> None:
    q = np.array([0.4, 0.3, 0.6, -1.0, 2.0])
    assert reference.mass_matrix(q)[0, 0] == pytest.approx(121.5, rel=1e-12)
    assert robot.mass_matrix(q)[0, 0] == pytest.approx(121.5, rel=1e-12)


@given(q=any_q(), v=any_v(), a=any_v(scale=10.0))
def test_pinocchio_equals_newton_euler(robot: hybrid5dof.Robot, reference: NewtonEuler, q, v, a) -> None:
    assert_close(robot.mass_matrix(q), reference.mass_matrix(q))
    assert_close(robot.gravity(q), reference.gravity(q))
    assert_close(robot.coriolis_matrix(q, v) @ v, reference.velocity_terms(q, v))
    assert_close(robot.nonlinear_effects(q, v), reference.velocity_terms(q, v) + reference.gravity(q))
    assert_close(robot.inverse_dynamics(q, v, a), reference.torques(q, v, a))


@given(q=in_limit_q(), v=any_v(), a=any_v(scale=10.0))
def test_pinocchio_equals_newton_euler_with_rotor_inertia_and_friction(lossy_robot, q, v, a) -> None:
    reference = hybrid_newton_euler(LOSSY, coulomb_velocity_scale=lossy_robot.friction.velocity_scale)
    assert_close(lossy_robot.mass_matrix(q), reference.mass_matrix(q))
    assert_close(lossy_robot.gravity(q), reference.gravity(q))
    assert_close(lossy_robot.nonlinear_effects(q, v) - lossy_robot.gravity(q), reference.velocity_terms(q, v))
    assert_close(lossy_robot.inverse_dynamics(q, v, a), reference.torques(q, v, a))
    # C·q̇ alone: friction is not part of the Coriolis matrix.
    frictionless = hybrid_newton_euler(LOSSY, with_rotor_and_friction=False)
    assert_close(lossy_robot.coriolis_matrix(q, v) @ v, frictionless.velocity_terms(q, v))


@given(q=in_limit_q(), v=any_v())
def test_forward_dynamics_inverts_the_reference(lossy_robot, q, v) -> None:
    """ABA(q, v, τ_NE(q, v, a)) recovers a, friction and rotor inertia on."""
    reference = hybrid_newton_euler(LOSSY, coulomb_velocity_scale=lossy_robot.friction.velocity_scale)
    a = np.array([0.5, -1.0, 2.0, 3.0, -4.0])
    np.testing.assert_allclose(lossy_robot.forward_dynamics(q, v, reference.torques(q, v, a)), a, rtol=0, atol=1e-8)


def test_reference_checks_its_inputs(reference: NewtonEuler) -> None:
    """A NaN or a wrong shape would otherwise give NaN or a numpy reshape error."""
    with pytest.raises(hybrid5dof.InvalidInput, match=r"qd must be finite; entry \(1,\) is nan"):
        reference.torques(np.zeros(5), [0, np.nan, 0, 0, 0], np.zeros(5))
    with pytest.raises(hybrid5dof.InvalidInput, match=r"q must have shape \(5,\), got shape \(4,\)"):
        reference.torques(np.zeros(4), np.zeros(5), np.zeros(5))
