"""Tests of the closed-form inverse kinematics: round trips through the closed-form FK and
Pinocchio, the reachable-orientation family, seeds, and every rejection path."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import in_limit_q
from hypothesis import given

from hybrid5dof.errors import InvalidInput, UnreachablePose
from hybrid5dof.machines.hybrid5dof import kinematics
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

L0, L1 = REFERENCE.L0, REFERENCE.L1
rng = np.random.default_rng(7)


def random_in_limit_q(n: int) -> np.ndarray:
    lo = np.where(np.isfinite(REFERENCE.lower), REFERENCE.lower, -math.pi)
    hi = np.where(np.isfinite(REFERENCE.upper), REFERENCE.upper, math.pi)
    return rng.uniform(lo, hi, size=(n, 5))


def wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap to (−π, π] (hand-written, independent of the module)."""
    return math.pi - np.mod(math.pi - angle, 2 * math.pi)


# -- inverse_position ---------------------------------------------------------------------
def test_position_ik_round_trip_vectorised() -> None:
    q = random_in_limit_q(5000)
    points = kinematics.forward(q)[:, :3, 3]
    q_ik, ok = kinematics.inverse_position(points, psi=q[:, 1] + q[:, 3], phi5=q[:, 4])
    assert q_ik.shape == (5000, 5) and ok.shape == (5000,) and ok.dtype == bool
    assert ok.all()
    np.testing.assert_allclose(q_ik, q, atol=1e-9)


def test_position_ik_hand_values_and_scalar_form() -> None:
    # px = −L1 sin 30° → φ2 = 30°; py = −φ1 − L1 cos 30°; pz = −φ3 − L0
    point = [-L1 * 0.5, -0.7 - L1 * math.cos(math.pi / 6), -0.4 - L0]
    q, ok = kinematics.inverse_position(point, psi=0.25, phi5=-1.0)
    assert ok is True
    np.testing.assert_allclose(q, [0.7, math.pi / 6, 0.4, 0.25 - math.pi / 6, -1.0], atol=1e-12)
    T = kinematics.forward(q)
    np.testing.assert_allclose(T[:3, 3], point, atol=1e-12)


def test_position_ik_flags_unreachable_rows() -> None:
    points = np.array([
        [0.0, -1.0, -1.5],          # fine
        [0.46, -1.0, -1.5],         # |px| > L1: no solution at all
        [0.0, -1.0, -3.0],          # φ3 = 1.915 > 1.2
        [-0.44, -1.0, -1.5],        # φ2 = asin(0.44/0.45) ≈ 78° > 53°
    ])
    q, ok = kinematics.inverse_position(points)
    assert ok.tolist() == [True, False, False, False]
    assert np.all(np.isnan(q[1])) and np.all(np.isfinite(q[[0, 2, 3]]))
    assert q[2, 2] == pytest.approx(3.0 - L0)        # keeps its out-of-limit value
    assert q[3, 1] == pytest.approx(math.asin(0.44 / 0.45))
    _, ok_any = kinematics.inverse_position(points, within_limits=False)
    assert ok_any.tolist() == [True, False, True, True]


def test_position_ik_strict_names_index_joint_value_range() -> None:
    points = np.array([[0.0, -1.0, -1.5], [0.0, -1.0, -3.0]])
    with pytest.raises(UnreachablePose, match=r"point 1 .* phi3 = 1\.915 m, outside its range \[0, 1\.2\] m by 0\.715"):
        kinematics.inverse_position(points, strict=True)
    with pytest.raises(UnreachablePose, match=r"point 0 .* \|px\| = 0\.5 m exceeds the arm length L1 = 0\.45 m"):
        kinematics.inverse_position([0.5, -1.0, -1.5], strict=True)
    with pytest.raises(UnreachablePose, match=r"phi2 = .* rad \(.*°\), outside its range"):
        kinematics.inverse_position([-0.44, -1.0, -1.5], strict=True)


def test_position_ik_bad_input() -> None:
    with pytest.raises(InvalidInput, match=r"points must have shape \(3,\) or \(N, 3\)"):
        kinematics.inverse_position([1.0, 2.0])
    with pytest.raises(InvalidInput, match=r"points must be finite"):
        kinematics.inverse_position([0.0, float("nan"), 0.0])
    with pytest.raises(InvalidInput, match=r"psi must be a scalar or have shape \(2,\)"):
        kinematics.inverse_position(np.zeros((2, 3)), psi=[0.0, 0.0, 0.0])
    with pytest.raises(InvalidInput, match=r"phi5 must be finite"):
        kinematics.inverse_position([0.0, -1.0, -1.5], phi5=float("inf"))


def test_position_ik_turns_periodic_joints_into_finite_limits() -> None:
    """φ4, φ5 with finite limits: ψ − φ2 outside them is the same pose one turn away."""
    limited = REFERENCE.replace(q_lower=(*REFERENCE.q_lower[:3], -math.pi, 3.0),
                                q_upper=(*REFERENCE.q_upper[:3], math.pi, 4.0))
    point = [-L1 * 0.5, -1.0, -1.5]  # φ2 = 30°
    q, ok = kinematics.inverse_position(point, psi=3.1, phi5=3.5 - 4 * math.pi, params=limited)
    assert ok is True
    # by hand: φ4 = 3.1 − π/6 = 2.576 is inside [−π, π]; φ5 = 3.5 − 4π comes back to 3.5
    assert q[3] == pytest.approx(3.1 - math.pi / 6, abs=1e-12) and q[4] == pytest.approx(3.5, abs=1e-12)
    q, ok = kinematics.inverse_position(point, psi=-3.0, phi5=3.5, params=limited)
    assert ok is True and q[3] == pytest.approx(-3.0 - math.pi / 6 + 2 * math.pi, abs=1e-12)
    np.testing.assert_allclose(kinematics.forward(q, limited)[:3, :3],
                               kinematics.forward([0.0, 0.0, 0.0, -3.0, 3.5])[:3, :3], atol=1e-12)
    # no turn of φ5 = 5.0 fits in [3, 4]: flagged, value kept, strict names the joint
    q, ok = kinematics.inverse_position(point, psi=0.0, phi5=5.0, params=limited)
    assert ok is False and q[4] == 5.0
    with pytest.raises(UnreachablePose, match=r"phi5 = 5 rad .*outside its range \[3, 4\] rad by 1 rad"):
        kinematics.inverse_position(point, psi=0.0, phi5=5.0, params=limited, strict=True)
    # unlimited joints (the reference) are never wrapped: a continuous ψ(t) stays continuous
    q, _ = kinematics.inverse_position(point, psi=10.0, phi5=-20.0)
    assert q[3] == pytest.approx(10.0 - math.pi / 6) and q[4] == -20.0


# -- inverse (full pose) ------------------------------------------------------------------
def rot(axis: str, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def geodesic(Ra: np.ndarray, Rb: np.ndarray) -> float:
    return math.acos(min(1.0, max(-1.0, (np.trace(Ra.T @ Rb) - 1.0) / 2.0)))


def test_both_branches_reach_the_target_in_pinocchio(robot) -> None:
    """FK (Pinocchio, independent of the closed forms) of both branches equals the target."""
    q = random_in_limit_q(1500)
    targets = kinematics.forward(q)
    for qi, T in zip(q, targets, strict=True):
        solutions = kinematics.inverse(T, within_limits=False)
        assert len(solutions) == 2
        for solution in solutions:
            np.testing.assert_allclose(robot.fk(solution).homogeneous, T, atol=1e-9)
        np.testing.assert_allclose(solutions[0], qi, atol=1e-9)
        # second branch by hand: φ2' = π − φ2, φ1' = φ1 + 2 L1 cos φ2, φ4' = φ4 − (φ2' − φ2)
        phi2b = wrap(math.pi - qi[1])
        expected = [qi[0] + 2 * L1 * math.cos(qi[1]), phi2b, qi[2], wrap(qi[3] - (phi2b - qi[1])), qi[4]]
        np.testing.assert_allclose(solutions[1], expected, atol=1e-9)


@given(in_limit_q())
def test_ik_of_fk_is_identity_on_wrapped_angles(q: np.ndarray) -> None:
    solutions = kinematics.inverse(kinematics.forward(q))
    assert len(solutions) == 1
    np.testing.assert_allclose(solutions[0][:3], q[:3], atol=1e-9)
    # angles agree modulo 2π (near ±π the two ends of (−π, π] are the same angle)
    difference = wrap(solutions[0][3:] - q[3:])
    np.testing.assert_allclose(difference, 0.0, atol=1e-9)
    assert np.all(solutions[0][3:] > -math.pi) and np.all(solutions[0][3:] <= math.pi)


@pytest.mark.parametrize(("phi2", "phi4"), [(0.89453125, -3.1415926535897927), (-0.5, -math.pi)])
def test_ik_of_fk_near_the_wrap_point(phi2: float, phi4: float) -> None:
    # found by hypothesis: near φ4 = −π the wrapped answer must still lie in (−π, π]
    q = np.array([0.0, phi2, 0.0, phi4, 0.0])
    solution = kinematics.inverse(kinematics.forward(q))[0]
    assert abs(wrap(solution[3] - q[3])) < 1e-9
    assert -math.pi < solution[3] <= math.pi


def test_accepts_pinocchio_se3(robot) -> None:
    q = np.array([0.3, -0.4, 0.6, 1.0, 2.5])
    np.testing.assert_allclose(kinematics.inverse(robot.fk(q))[0], q, atol=1e-9)


def test_seed_unwraps_and_orders_nearest_first() -> None:
    q = np.array([0.3, 0.2, 0.6, 0.4 + 6 * math.pi, -2.0 - 4 * math.pi])
    T = kinematics.forward(q)
    np.testing.assert_allclose(kinematics.inverse(T, seed=q + 0.3)[0], q, atol=1e-9)
    # near the second branch the second branch comes first
    both = kinematics.inverse(T, within_limits=False)
    ordered = kinematics.inverse(T, within_limits=False, seed=both[1] + [0, 0, 0, 2 * math.pi, 0])
    np.testing.assert_allclose(ordered[0], both[1] + [0, 0, 0, 2 * math.pi, 0], atol=1e-9)
    np.testing.assert_allclose(ordered[1][:3], both[0][:3], atol=1e-12)
    with pytest.raises(InvalidInput, match=r"seed must have shape \(5,\)"):
        kinematics.inverse(T, seed=[0.0, 0.0])
    # a seed of 1e5 rad still works (rounding 1e-11 rad); at 1e20 rad no turn is representable
    far = kinematics.inverse(T, seed=[0.0, 0.0, 0.0, 1e5, 0.0])[0]
    assert abs(far[3] - 1e5) <= math.pi and np.allclose(kinematics.forward(far), T, atol=1e-9)
    with pytest.raises(InvalidInput, match=r"seed phi4 = 1e\+20 rad is too large .*must be ≤ 281475 rad"):
        kinematics.inverse(T, seed=[0.0, 0.0, 0.0, 1e20, 0.0])


def test_finite_periodic_limits_pick_an_in_range_turn() -> None:
    limited = REFERENCE.replace(q_lower=(*REFERENCE.q_lower[:3], 3.0, -math.inf),
                                q_upper=(*REFERENCE.q_upper[:3], 9.0, math.inf))
    q = np.array([0.3, 0.2, 0.6, 0.4, 0.1])
    (solution,) = kinematics.inverse(kinematics.forward(q, limited), limited)
    assert solution[3] == pytest.approx(0.4 + 2 * math.pi)


def test_unreachable_orientation_reports_its_distance() -> None:
    T = np.eye(4)
    T[:3, 3] = [0.0, -1.0, -1.5]
    # identity: w = e_z makes 135° with u = (0, 1, −1)/√2, so it is 90° from the 45° cone
    with pytest.raises(UnreachablePose, match=r"R32 − R33 = -1 \(must be 1\).* 1\.5708 rad \(90\.0000°\)"):
        kinematics.inverse(T)


def test_nearest_reachable_orientation_is_reachable_and_nearest() -> None:
    base = kinematics.forward([0.4, 0.1, 0.5, 0.7, -0.3])
    samples = kinematics.forward(random_in_limit_q(4000))
    for axis, angle in (("x", 0.2), ("y", -0.5), ("z", 0.3), ("x", 2.5)):
        T = base.copy()
        T[:3, :3] = base[:3, :3] @ rot(axis, angle)
        result = kinematics.inverse(T, approximate=True)
        reached = result.reachable_T
        assert reached[2, 1] - reached[2, 2] == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(reached[:3, 3], T[:3, 3])
        assert result.residual_angle == pytest.approx(geodesic(T[:3, :3], reached[:3, :3]), abs=1e-9)
        assert result.residual_angle <= abs(angle) + 1e-12  # base itself is reachable
        nearest_sampled = min(geodesic(T[:3, :3], S[:3, :3]) for S in samples)
        assert result.residual_angle <= nearest_sampled + 1e-12
        for q in result.solutions:
            np.testing.assert_allclose(kinematics.forward(q), reached, atol=1e-9)
    # a rotation about w keeps the 45° condition: residual 0 and the plain call accepts it
    exact = kinematics.inverse(base, approximate=True)
    assert exact.residual_angle < 1e-12
    with pytest.raises(UnreachablePose, match="approximate=True"):
        kinematics.inverse(T)


def test_joint_limit_rejections_name_joint_and_excess() -> None:
    T = kinematics.forward([0.5, 0.3, 1.5, 0.0, 0.0])  # φ3 = 1.5 > 1.2
    with pytest.raises(UnreachablePose, match=r"phi3 = 1\.5 m is outside \[0, 1\.2\] m by 0\.3 m"):
        kinematics.inverse(T)
    T = kinematics.forward([0.5, 1.2, 0.5, 0.0, 0.0])  # φ2 = 68.75° > 53°; branch 2 at 111°
    with pytest.raises(UnreachablePose, match=r"branch phi2 = -asin.*phi2 = 1\.2 rad \(68\.755°\).*by 0\.27"):
        kinematics.inverse(T)
    assert len(kinematics.inverse(T, within_limits=False)) == 2


def test_rejects_what_is_not_a_rigid_transform() -> None:
    good = kinematics.forward([0.5, 0.3, 0.5, 0.0, 0.0])
    with pytest.raises(UnreachablePose, match=r"not a rigid transform: T must have shape \(4, 4\)"):
        kinematics.inverse(good[:3])
    bad = good.copy()
    bad[0, 3] = float("nan")
    with pytest.raises(UnreachablePose, match=r"not a rigid transform: T must be finite"):
        kinematics.inverse(bad)
    bad = good.copy()
    bad[3, 0] = 0.1
    with pytest.raises(UnreachablePose, match=r"last row is \[0\.1, 0\.0, 0\.0, 1\.0\]"):
        kinematics.inverse(bad)
    bad = good.copy()
    bad[:3, :3] *= 1.01
    with pytest.raises(UnreachablePose, match=r"not orthonormal: max \|RᵀR − I\| = 0\.02"):
        kinematics.inverse(bad)
    bad = good.copy()
    bad[:3, 0] *= -1.0
    with pytest.raises(UnreachablePose, match=r"det = -1.*reflections refused"):
        kinematics.inverse(bad)
    with pytest.raises(InvalidInput, match=r"tol must be > 0"):
        kinematics.inverse(good, tol=0.0)


def test_point_out_of_reach() -> None:
    T = kinematics.forward([0.5, 0.0, 0.5, 0.0, 0.0])
    T[0, 3] = 0.47
    with pytest.raises(UnreachablePose, match=r"\|px\| = 0\.47 m exceeds the arm length L1 = 0\.45 m by 0\.02 m"):
        kinematics.inverse(T)


def test_reach_boundary_gives_one_solution() -> None:
    T = kinematics.forward([0.5, math.pi / 2, 0.5, 0.0, 0.0])
    solutions = kinematics.inverse(T, within_limits=False)
    assert len(solutions) == 1
    np.testing.assert_allclose(kinematics.forward(solutions[0]), T, atol=1e-9)


# -- errata: the report's eqs. (2)–(6) as printed (tests/report_ik.py) ----------------------
def fk_error(q: np.ndarray, T: np.ndarray) -> float:
    return float(np.max(np.abs(kinematics.forward(q) - T))) if np.all(np.isfinite(q)) else math.inf


def test_report_equations_give_spurious_poses_and_the_corrected_ik_does_not(robot) -> None:
    from report_ik import report_candidates

    for T in kinematics.forward(random_in_limit_q(300)):
        candidates = report_candidates(T, L0, L1)
        assert len(candidates) == 8  # 2 (φ2) × 2 (φ5, eq. 3) × 2 (φ4, eq. 6)
        errors = np.array([fk_error(c, T) for c in candidates])
        # the printed set holds the two true solutions (so the transcription is faithful) ...
        assert np.sum(errors < 1e-9) == 2
        # ... and six spurious ones whose FK is another pose
        assert np.sum(errors > 1e-3) == 6
        corrected = kinematics.inverse(T, within_limits=False)
        assert len(corrected) == 2
        for solution in corrected:
            np.testing.assert_allclose(robot.fk(solution).homogeneous, T, atol=1e-9)


def test_report_eq3_second_phi5_branch_flips_cos_phi5() -> None:
    from report_ik import report_phi5

    q = np.array([0.5, 0.2, 0.5, 0.3, 0.7])
    T = kinematics.forward(q)
    true_branch, spurious = report_phi5(T[2, 0])
    assert true_branch == pytest.approx(0.7)
    assert math.cos(spurious) == pytest.approx(-math.cos(0.7))  # R32 + R33 = −c5 then has the wrong sign
    # |φ5| > 90° (φ5 is unlimited): now only the second branch is right, eq. 3's first is wrong
    q[4] = 2.5
    first, second = report_phi5(kinematics.forward(q)[2, 0])
    assert second == pytest.approx(2.5) and first != pytest.approx(2.5)
    assert kinematics.inverse(kinematics.forward(q))[0][4] == pytest.approx(2.5)


def test_report_returns_angles_for_unreachable_orientations() -> None:
    """The report never checks R32 − R33 = 1: for the identity it still outputs joint angles."""
    from report_ik import report_candidates

    T = np.eye(4)
    T[:3, 3] = [0.1, -1.0, -1.5]
    candidates = [c for c in report_candidates(T, L0, L1) if np.all(np.isfinite(c))]
    assert candidates  # numbers come out ...
    assert min(fk_error(c, T) for c in candidates) > 0.1  # ... but none of them reaches T
    with pytest.raises(UnreachablePose, match="outside the reachable family"):
        kinematics.inverse(T)


def test_poses_on_a_joint_limit_survive_round_off() -> None:
    """FK at φ3 = 1.2 gives pz = −2.285 and −L0 − pz = 1.2 + 2e-16: still on the limit."""
    q = np.array([-0.2, 0.0, 1.2, 0.0, 0.0])
    (solution,) = kinematics.inverse(kinematics.forward(q))
    assert solution[2] <= REFERENCE.q_upper[2] and solution[0] >= REFERENCE.q_lower[0]
    np.testing.assert_allclose(solution, q, atol=1e-12)
    q_ik, ok = kinematics.inverse_position(kinematics.forward(q)[:3, 3], strict=True)
    assert ok and q_ik[2] <= REFERENCE.q_upper[2]
