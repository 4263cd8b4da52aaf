"""Manipulability, conditioning and singularity distance, against hand derivations.

Hand derivation for this robot (J0 of SPEC §4): columns φ1, φ3 are unit vectors orthogonal to
the rest; Gram matrix of the remaining columns (φ2 with its φ1-component removed, φ4, φ5):
``G = [[L1²c2² + 1, 1, r], [1, 1, r], [r, r, 1]]``, r = √2/2, so
``det(J0ᵀJ0) = L1² cos²φ2 · (1 − r²)`` and ``w_full = L1|cos φ2|/√2``.
Linear rows: ``w_lin = |det [[0, −L1c2, 0], [−1, L1s2, 0], [0, 0, −1]]| = L1|cos φ2|``.
Angular rows: columns φ2 and φ4 coincide, rank 2, so ``w_ang = 0`` everywhere.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from conftest import any_q, in_limit_q
from hypothesis import given

from hybrid5dof import InvalidInput, Robot
from hybrid5dof.errors import SingularConfiguration
from hybrid5dof.machines.hybrid5dof.singularity import actuator_map_condition, singularity_distance
from hybrid5dof.manipulability import (
    condition_number,
    manipulability,
    manipulability_profile,
    smallest_singular_value,
)


@pytest.fixture(scope="module")
def arm6():
    """A generic 6-DOF arm (Pinocchio's sample manipulator)."""
    return Robot(pin.buildSampleModelManipulator(), "effector_body")


@given(any_q())
def test_hybrid_manipulability_matches_hand_formula(robot, params, q):
    c2 = abs(math.cos(q[1]))
    assert manipulability(robot, q) == pytest.approx(params.L1 * c2 / math.sqrt(2), abs=1e-12)
    assert manipulability(robot, q, part="linear") == pytest.approx(params.L1 * c2, abs=1e-12)
    assert manipulability(robot, q, part="angular") == pytest.approx(0.0, abs=1e-12)
    # the tool-frame Jacobian is a rotation of J0: same singular values
    assert manipulability(robot, q, reference="local") == pytest.approx(params.L1 * c2 / math.sqrt(2), abs=1e-12)


@given(in_limit_q())
def test_condition_and_sigma_min_match_eigenvalues_of_gram(robot, q):
    J = robot.jacobian(q)
    eig = np.linalg.eigvalsh(J.T @ J)  # 6×5: the five squared singular values
    assert smallest_singular_value(robot, q) == pytest.approx(math.sqrt(eig[0]), rel=1e-9)
    assert condition_number(robot, q) == pytest.approx(math.sqrt(eig[-1] / eig[0]), rel=1e-9)


def test_generic_arm_uses_det_of_jjt(arm6):
    rng = np.random.default_rng(5)
    qs = rng.uniform(-3, 3, (6, arm6.nq))
    w = manipulability(arm6, qs)
    assert w.shape == (6,)
    for qi, wi in zip(qs, w, strict=True):
        J = arm6.jacobian(qi)
        assert wi == pytest.approx(math.sqrt(abs(np.linalg.det(J @ J.T))), rel=1e-8)
        lin = J[:3]
        assert manipulability(arm6, qi, part="linear") == pytest.approx(math.sqrt(np.linalg.det(lin @ lin.T)), rel=1e-8)


def test_singular_configuration_of_the_serial_chain(robot):
    q = np.array([0.3, math.pi / 2, 0.4, 0.2, 0.1])
    assert smallest_singular_value(robot, q) < 1e-12
    assert manipulability(robot, q) < 1e-12
    assert condition_number(robot, q) > 1e12
    assert singularity_distance(q) == 0.0


def test_trajectory_evaluation_and_profile(robot, params):
    phi2 = np.linspace(-1.4, 1.4, 9)
    qs = np.column_stack([np.full(9, 0.5), phi2, np.full(9, 0.3), np.zeros(9), np.full(9, 0.4)])
    profile = manipulability_profile(robot, qs, part="linear")
    assert np.allclose(profile.manipulability, params.L1 * np.abs(np.cos(phi2)), atol=1e-12)
    assert np.allclose(profile.sigma_min, [smallest_singular_value(robot, qi, part="linear") for qi in qs])
    assert np.allclose(profile.condition, condition_number(robot, qs, part="linear"))
    assert np.allclose(singularity_distance(qs), np.abs(math.pi / 2 - np.abs(phi2)), atol=1e-15)


@given(any_q(scale=3.1))
def test_singularity_distance_formula(q):
    expected = abs(math.pi / 2 - abs(q[1]))  # |90° − |φ2||, valid for |φ2| ≤ 180°
    assert singularity_distance(q) == pytest.approx(expected, abs=1e-12)
    assert singularity_distance(q, which="actuator") == pytest.approx(expected, abs=1e-12)


def test_singularity_distance_at_the_limits(params):
    q = np.array([0.0, math.radians(53.0), 0.0, 0.0, 0.0])
    assert math.degrees(singularity_distance(q)) == pytest.approx(37.0, abs=1e-9)


@given(in_limit_q())
def test_actuator_map_condition_matches_numpy(params, q):
    a = params.L3 / (2 * math.cos(q[1]) ** 2)
    dX_dphi = np.array([[1.0, -a], [1.0, a]])
    assert actuator_map_condition(q) == pytest.approx(np.linalg.cond(dX_dphi), rel=1e-10)


def test_actuator_map_condition_refuses_the_singularity():
    with pytest.raises(SingularConfiguration, match=r"phi2\[1\] = 1\.5708 rad \(90\.0000°\).*< 89\.9°"):
        actuator_map_condition(np.array([[0.0, 0.2, 0.0, 0.0, 0.0], [0.0, math.pi / 2, 0.0, 0.0, 0.0]]))
    with pytest.raises(SingularConfiguration, match=r"beyond the parallel-pair singularity"):
        actuator_map_condition([0.0, 2.0, 0.0, 0.0, 0.0])  # behind the singularity: no mechanism there


def test_empty_trajectories_give_empty_measures(robot):
    empty = np.zeros((0, 5))
    assert manipulability(robot, empty).shape == (0,)
    assert condition_number(robot, empty, part="linear").shape == (0,)
    profile = manipulability_profile(robot, empty)
    assert profile.manipulability.shape == profile.condition.shape == profile.sigma_min.shape == (0,)
    assert actuator_map_condition(empty).shape == (0,) and singularity_distance(empty).shape == (0,)


def test_rejections(robot):
    q = np.zeros(5)
    with pytest.raises(InvalidInput, match=r"part must be one of \['angular', 'full', 'linear'\], got 'rot'"):
        manipulability(robot, q, part="rot")
    with pytest.raises(InvalidInput, match=r"which must be one of \['serial', 'actuator'\], got 'parallel'"):
        singularity_distance(q, which="parallel")
    with pytest.raises(InvalidInput, match=r"params must be a hybrid5dof.Params or None \(the reference\), got dict"):
        singularity_distance(q, {})
    with pytest.raises(InvalidInput, match=r"q must have shape \(5,\) or \(N, 5\), got shape \(3, 4\)"):
        condition_number(robot, np.zeros((3, 4)))
    with pytest.raises(InvalidInput, match=r"q must be finite"):
        smallest_singular_value(robot, [0, 0, np.nan, 0, 0])
    with pytest.raises(InvalidInput, match=r"reference must be one of"):
        manipulability(robot, q, reference="base")
