"""Tests of hybrid5dof.parallel against the rod/screw geometry, the URDF loop markers,
finite differences and virtual work."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hybrid5dof.errors import InvalidInput, JointLimitViolation, SingularConfiguration
from hybrid5dof.machines.hybrid5dof import parallel
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.machines.hybrid5dof.serial import build_full_model

L3 = REFERENCE.L3
PHI2_MAX = REFERENCE.q_upper[1]
phi1s = st.floats(REFERENCE.q_lower[0], REFERENCE.q_upper[0])
phi2s = st.floats(-PHI2_MAX, PHI2_MAX)


def rod_meets_screws(phi1: float, phi2: float) -> tuple[float, float]:
    """Independent geometry: intersect the rod line with the screw lines x0 = ∓L3/2.

    The rod passes through the turntable centre (0, −φ1) with direction (cos φ2, −sin φ2);
    X is measured along −y0.
    """
    centre = np.array([0.0, -phi1])
    direction = np.array([math.cos(phi2), -math.sin(phi2)])
    xs = []
    for x_screw in (-0.5 * L3, 0.5 * L3):
        t = (x_screw - centre[0]) / direction[0]
        xs.append(-(centre[1] + t * direction[1]))
    return xs[0], xs[1]


@given(phi1s, phi2s)
def test_to_actuators_matches_rod_geometry(phi1: float, phi2: float) -> None:
    X1, X2 = parallel.to_actuators(phi1, phi2)
    assert isinstance(X1, float) and isinstance(X2, float)
    np.testing.assert_allclose((X1, X2), rod_meets_screws(phi1, phi2), atol=1e-12)


@given(phi1s, phi2s)
def test_round_trips(phi1: float, phi2: float) -> None:
    back = parallel.from_actuators(*parallel.to_actuators(phi1, phi2))
    np.testing.assert_allclose(back, (phi1, phi2), atol=1e-12)
    X1, X2 = rod_meets_screws(phi1, phi2)
    np.testing.assert_allclose(parallel.to_actuators(*parallel.from_actuators(X1, X2)), (X1, X2), atol=1e-12)


def test_vectorised_round_trip_and_sign_of_phi2() -> None:
    rng = np.random.default_rng(1)
    phi1 = rng.uniform(-0.2, 1.8, 5000)
    phi2 = rng.uniform(-PHI2_MAX, PHI2_MAX, 5000)
    X1, X2 = parallel.to_actuators(phi1, phi2)
    assert X1.shape == X2.shape == (5000,)
    # a positive φ2 puts nut 2 ahead of nut 1 (the sign the report drops)
    assert np.all(np.sign(X2 - X1) == np.sign(phi2))
    back1, back2 = parallel.from_actuators(X1, X2)
    np.testing.assert_allclose(back1, phi1, atol=1e-12)
    np.testing.assert_allclose(back2, phi2, atol=1e-12)


def test_loop_markers_of_the_urdf_coincide() -> None:
    """With X from to_actuators, the nut-side and rod-side markers of the URDF meet."""
    model, *_ = build_full_model(REFERENCE)
    data = model.createData()
    rng = np.random.default_rng(2)
    for phi1, phi2 in zip(rng.uniform(-0.2, 1.8, 20), rng.uniform(-PHI2_MAX, PHI2_MAX, 20), strict=True):
        X1, X2 = parallel.to_actuators(phi1, phi2)
        q = pin.neutral(model)
        values = {"X1": X1, "X2": X2, "beta1": -phi2, "beta2": -phi2, "s1": 0.5 * L3 / math.cos(phi2),
                  "s2": 0.5 * L3 / math.cos(phi2), "phi1": phi1, "phi2": phi2}
        for name, value in values.items():
            q[model.joints[model.getJointId(name)].idx_q] = value
        pin.framesForwardKinematics(model, data, q)
        for i in (1, 2):
            nut = data.oMf[model.getFrameId(f"loop_{i}_nut_side")].translation.copy()
            rod = data.oMf[model.getFrameId(f"loop_{i}_rod_side")].translation.copy()
            np.testing.assert_allclose(nut, rod, atol=1e-12)


@given(phi2s)
def test_jacobian_equals_finite_differences(phi2: float) -> None:
    h = 1e-6
    J = parallel.actuator_jacobian(phi2)
    assert J.shape == (2, 2)
    phi1 = 0.5
    for col, (d1, d2) in enumerate(((h, 0.0), (0.0, h))):
        plus = np.array(parallel.to_actuators(phi1 + d1, phi2 + d2))
        minus = np.array(parallel.to_actuators(phi1 - d1, phi2 - d2))
        np.testing.assert_allclose(J[:, col], (plus - minus) / (2 * h), rtol=1e-7, atol=1e-8)
    # the inverse Jacobian from finite differences of from_actuators
    X1, X2 = parallel.to_actuators(phi1, phi2)
    Jinv = parallel.inverse_actuator_jacobian(phi2)
    for col, (d1, d2) in enumerate(((h, 0.0), (0.0, h))):
        plus = np.array(parallel.from_actuators(X1 + d1, X2 + d2))
        minus = np.array(parallel.from_actuators(X1 - d1, X2 - d2))
        np.testing.assert_allclose(Jinv[:, col], (plus - minus) / (2 * h), rtol=1e-7, atol=1e-8)
    np.testing.assert_allclose(J @ Jinv, np.eye(2), atol=1e-12)


def test_batched_jacobians_have_batch_shape() -> None:
    phi2 = np.linspace(-0.9, 0.9, 7)
    J = parallel.actuator_jacobian(phi2)
    Jinv = parallel.inverse_actuator_jacobian(phi2)
    assert J.shape == Jinv.shape == (7, 2, 2)
    np.testing.assert_allclose(J[:, 1, 1], 0.5 * L3 / np.cos(phi2) ** 2)
    np.testing.assert_allclose(np.einsum("nij,njk->nik", J, Jinv), np.broadcast_to(np.eye(2), (7, 2, 2)), atol=1e-12)


@given(phi2s, st.floats(-2, 2), st.floats(-3, 3), st.floats(-5000, 5000), st.floats(-800, 800))
def test_virtual_work_power_balance(phi2: float, phi1_dot: float, phi2_dot: float, tau1: float, tau2: float) -> None:
    """F·Ẋ = τ·φ̇ for the forces that realise τ, and joint_efforts inverts actuator_forces."""
    phi_dot = np.array([phi1_dot, phi2_dot])
    tau = np.array([tau1, tau2])
    F = parallel.actuator_forces(phi2, tau)
    X_dot = parallel.actuator_velocities(phi2, phi_dot)
    assert F.shape == X_dot.shape == (2,)
    assert F @ X_dot == pytest.approx(tau @ phi_dot, rel=1e-9, abs=1e-6)
    np.testing.assert_allclose(parallel.joint_efforts(phi2, F), tau, rtol=1e-10, atol=1e-8)
    np.testing.assert_allclose(parallel.joint_velocities(phi2, X_dot), phi_dot, rtol=1e-10, atol=1e-12)
    # hand formula: equal shares of τ1, opposite shares of τ2
    c2 = math.cos(phi2) ** 2
    np.testing.assert_allclose(F, [tau1 / 2 - tau2 * c2 / L3, tau1 / 2 + tau2 * c2 / L3], rtol=1e-12, atol=1e-9)


def test_batched_forces_and_velocities() -> None:
    rng = np.random.default_rng(3)
    phi2 = rng.uniform(-0.9, 0.9, 100)
    tau = rng.normal(size=(100, 2))
    vel = rng.normal(size=(100, 2))
    F = parallel.actuator_forces(phi2, tau)
    X_dot = parallel.actuator_velocities(phi2, vel)
    assert F.shape == X_dot.shape == (100, 2)
    np.testing.assert_allclose(np.sum(F * X_dot, axis=1), np.sum(tau * vel, axis=1), rtol=1e-9, atol=1e-12)


def test_pure_translation_force_is_shared_equally() -> None:
    np.testing.assert_allclose(parallel.actuator_forces(0.3, [100.0, 0.0]), [50.0, 50.0])


# -- rejection paths --------------------------------------------------------------------
def test_singularity_is_refused() -> None:
    for phi2 in (math.radians(89.9), -math.pi / 2, 2.0):
        with pytest.raises(SingularConfiguration, match=r"singularity.*< 89.9°"):
            parallel.to_actuators(0.0, phi2, check=False)
    with pytest.raises(SingularConfiguration, match=r"phi2\[1\]"):
        parallel.actuator_jacobian([0.0, 1.5699])
    with pytest.raises(SingularConfiguration):
        parallel.inverse_actuator_jacobian(-1.5699)
    with pytest.raises(SingularConfiguration):
        parallel.actuator_forces(1.5699, [1.0, 1.0])
    with pytest.raises(SingularConfiguration):
        parallel.from_actuators(0.0, 300.0, check=False)
    # 89.8° is still regular
    parallel.actuator_jacobian(math.radians(89.8))


def test_screw_stroke_is_checked() -> None:
    lo, hi = REFERENCE.screw_stroke
    message = r"screw S2: nut position X2 = 2\.2.* stroke \[-0\.48, 2\.08\] m by 0\.12"
    with pytest.raises(JointLimitViolation, match=message):
        parallel.from_actuators(1.0, 2.2)
    with pytest.raises(JointLimitViolation, match=r"screw S1: nut position X1\[2\]"):
        parallel.from_actuators([0.0, 0.0, lo - 0.01], [0.0, 0.0, 0.0])
    # φ1 = 1.8 at φ2 = −80°: X1 = 1.8 + 0.21·tan 80° leaves the stroke
    with pytest.raises(JointLimitViolation, match=r"screw S1"):
        parallel.to_actuators(1.8, math.radians(-80.0))
    X1, _ = parallel.to_actuators(1.8, math.radians(-80.0), check=False)
    assert hi < X1
    assert parallel.from_actuators(2.2, 2.2, check=False) == pytest.approx((2.2, 0.0))


def test_bad_inputs_are_refused() -> None:
    with pytest.raises(InvalidInput, match=r"phi1 must be finite"):
        parallel.to_actuators(float("nan"), 0.0)
    with pytest.raises(InvalidInput, match=r"phi2 must be finite"):
        parallel.to_actuators(0.0, [0.0, float("inf")])
    with pytest.raises(InvalidInput, match=r"X1 must be numeric"):
        parallel.from_actuators("a", 0.0)
    with pytest.raises(InvalidInput, match=r"tau12 must have shape \(2,\)"):
        parallel.actuator_forces(0.0, [1.0, 2.0, 3.0])
    with pytest.raises(InvalidInput, match=r"F must have shape"):
        parallel.joint_efforts(0.0, 1.0)
    with pytest.raises(InvalidInput, match=r"phi_dot must be finite"):
        parallel.actuator_velocities(0.0, [0.0, float("nan")])
    # shapes that do not broadcast: the toolkit's error naming both shapes, not numpy's
    with pytest.raises(InvalidInput, match=r"phi1 of shape \(2,\) and phi2 of shape \(3,\) do not broadcast"):
        parallel.to_actuators(np.zeros(2), np.zeros(3))
    with pytest.raises(InvalidInput, match=r"X1 of shape \(2,\) and X2 of shape \(3,\) do not broadcast"):
        parallel.from_actuators(np.zeros(2), np.zeros(3), check=False)
    for function, name in ((parallel.actuator_forces, "tau12"), (parallel.joint_efforts, "F"),
                           (parallel.actuator_velocities, "phi_dot"), (parallel.joint_velocities, "X_dot")):
        with pytest.raises(InvalidInput, match=rf"{name} of shape \(2, 2\) does not match phi2 of shape \(3,\)"):
            function(np.zeros(3), np.zeros((2, 2)))
    # broadcasting that is allowed: one (τ1, τ2) for three angles, by hand τ1/2 ∓ τ2 cos²φ2/L3
    phi2 = np.array([0.0, 0.3, -0.6])
    F = parallel.actuator_forces(phi2, [10.0, 2.0])
    expected = np.column_stack([5.0 - 2.0 * np.cos(phi2) ** 2 / L3, 5.0 + 2.0 * np.cos(phi2) ** 2 / L3])
    np.testing.assert_allclose(F, expected, rtol=1e-12)


# -- errata: the report's eq. (7) and its ± solution (tests/report_ik.py) -------------------
def test_report_eq7_loses_the_sign_of_phi2() -> None:
    from report_ik import report_actuators, report_from_actuators

    phi1, phi2 = 0.8, math.radians(-30.0)
    X1, X2 = rod_meets_screws(phi1, phi2)
    # the report's "tan φ2 > 0" condition rejects this valid configuration outright
    assert report_actuators(phi1, phi2, L3) == []
    # |X2 − X1| = L3 tan φ2 returns +30° for a turntable at −30°
    assert report_from_actuators(X1, X2, L3)[1] == pytest.approx(-phi2)
    assert parallel.from_actuators(X1, X2) == pytest.approx((phi1, phi2), abs=1e-12)


def test_report_sign_choice_swaps_the_screws() -> None:
    from report_ik import report_actuators

    phi1, phi2 = 0.8, math.radians(25.0)
    upper, lower = report_actuators(phi1, phi2, L3)
    truth = rod_meets_screws(phi1, phi2)
    # one of the two printed sign choices puts each nut where the other one is
    assert upper == pytest.approx(truth[::-1]) and upper != pytest.approx(truth)
    assert lower == pytest.approx(truth)
    assert parallel.to_actuators(phi1, phi2) == pytest.approx(truth, abs=1e-12)
