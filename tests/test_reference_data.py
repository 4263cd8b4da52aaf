"""The reference numbers, pinned against SPEC §3 typed here by hand (issue 16, class 11).

The dynamics tests elsewhere compare two computations that both read ``Params``: a sign typo in a
centre of mass or a transposed digit in an inertia would pass them. Here SPEC §2-§3 is transcribed
independently (nothing is imported from the package's parameter module to build the expectations):

* every number of ``Params`` (lengths, limits, masses, COMs, inertias) against the transcription;
* M(q) and g(q) of the loaded robot against a small independent Jacobian model built from the DH
  table of SPEC §2, plus closed forms computed by hand (M[0,0] = 121.5 kg, the ram's mass, the
  zero couplings of orthogonal axes, the ram's weight, φ5's gravity torque);
* the feasibility report's numbers against hand values (a move starting exactly on a limit, the
  excess of a small overshoot, the peak screw force as a magnitude);
* ``exact_volume`` at non-reference limits against a Monte-Carlo estimate written here;
* the joint PID's bumpless start from a moving, off-target state.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings

from tests.conftest import in_limit_q

# -- SPEC §3, typed by hand -------------------------------------------------------------------------
L0, L1, L3 = 1.085, 0.450, 0.420
PHI2_MAX = 53.0 * math.pi / 180.0
Q_LOWER = (-0.20, -PHI2_MAX, 0.0, -math.inf, -math.inf)
Q_UPPER = (1.80, PHI2_MAX, 1.20, math.inf, math.inf)
MASSES = (0.0, 83.025, 21.333, 8.022, 9.120)
COMS_MM = ((0.0, 0.0, 0.0), (0.0, 0.0, -44.182), (145.437, -1.306, -848.925), (0.0, 285.9908, -376.0564),
           (-52.909, -184.7253, -184.7253))
INERTIAS_KG_MM2 = (
    ((0, 0, 0), (0, 0, 0), (0, 0, 0)),
    ((3291706.841, 61.008, 15.858), (61.008, 5095170.782, 1019.065), (15.858, 1019.065, 2367692.766)),
    ((1475990.573, -3970.014, -748196.633), (-3970.014, 2366543.574, -8327.223),
     (-748196.633, -8327.223, 911968.216)),
    ((142265.977, -0.082, -0.079), (-0.082, 31202.774, -32188.731), (-0.079, -32188.731, 123206.966)),
    ((36160.108, -13028.529, -13067.197), (-13028.529, 106824.280, -12748.551),
     (-13067.197, -12748.551, 106825.978)),
)
GRAVITY = 9.81
NUT_BLOCK_MASS = 2.5
COMS = np.array(COMS_MM) * 1e-3
INERTIAS = np.array(INERTIAS_KG_MM2, dtype=float) * 1e-6
R = math.sqrt(2.0) / 2.0


def test_every_reference_number_matches_spec(params):
    assert (params.L0, params.L1, params.L3) == (L0, L1, L3)
    np.testing.assert_array_equal(params.q_lower, Q_LOWER)
    np.testing.assert_allclose(params.q_upper, Q_UPPER, rtol=1e-15)
    np.testing.assert_allclose(params.q_lower[1], -0.925025, atol=5e-7)  # SPEC's ±0.925 rad
    assert params.link_masses == MASSES
    np.testing.assert_allclose(params.link_coms, COMS, rtol=1e-14, atol=0.0)
    np.testing.assert_allclose(params.link_inertias, INERTIAS, rtol=1e-14, atol=0.0)
    assert params.gravity == GRAVITY and params.nut_block_mass == NUT_BLOCK_MASS
    assert sum(MASSES) == pytest.approx(121.5, abs=1e-12)  # SPEC: the mass moving with φ1


# -- an independent model from SPEC §2's modified DH table -----------------------------------------------

def _rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _trans(x=0.0, z=0.0):
    t = np.eye(4)
    t[0, 3], t[2, 3] = x, z
    return t


def _frames(q):
    """Frames 1..5 of SPEC §2 (T = RotX(α)·TransX(a)·RotZ(θ)·TransZ(d)) and each joint's kind."""
    rows = [(math.pi / 2, 0.0, q[0], 0.0, "P"), (math.pi / 2, 0.0, 0.0, q[1], "R"),
            (0.0, 0.0, L0 + q[2], math.pi / 2, "P"), (0.0, L1, 0.0, q[3], "R"), (math.pi / 4, 0.0, 0.0, q[4], "R")]
    frames, kinds, t = [], [], np.eye(4)
    for alpha, a, d, theta, kind in rows:
        t = t @ _rot_x(alpha) @ _trans(x=a) @ _rot_z(theta) @ _trans(z=d)
        frames.append(t.copy())
        kinds.append(kind)
    return frames, kinds


def _hand_dynamics(q):
    """M(q) (5, 5) [SI] and g(q) (5,) [N, N·m] from Jacobians of the transcribed bodies: M = Σ m JvᵀJv +
    JωᵀRIRᵀJω, g = Σ m g ∂z_c/∂q (the gradient of the potential energy)."""
    frames, kinds = _frames(q)
    mass_matrix, gravity = np.zeros((5, 5)), np.zeros(5)
    for k in range(5):
        rotation, com = frames[k][:3, :3], frames[k][:3, :3] @ COMS[k] + frames[k][:3, 3]
        jv, jw = np.zeros((3, 5)), np.zeros((3, 5))
        for j in range(k + 1):
            axis, origin = frames[j][:3, 2], frames[j][:3, 3]
            if kinds[j] == "P":
                jv[:, j] = axis
            else:
                jv[:, j], jw[:, j] = np.cross(axis, com - origin), axis
        inertia = rotation @ INERTIAS[k] @ rotation.T
        mass_matrix += MASSES[k] * jv.T @ jv + jw.T @ inertia @ jw
        gravity += MASSES[k] * GRAVITY * jv[2]
    return mass_matrix, gravity


def test_the_hand_model_reproduces_spec_tool_position():
    """Check of the transcription itself: frame 5's origin is SPEC §4's tool point."""
    q = [0.3, 0.4, 0.2, 0.7, -1.1]
    frames, _ = _frames(q)
    expected = [-L1 * math.sin(q[1]), -q[0] - L1 * math.cos(q[1]), -q[2] - L0]
    np.testing.assert_allclose(frames[4][:3, 3], expected, atol=1e-15)


@settings(max_examples=25, deadline=None)
@given(in_limit_q())
def test_mass_matrix_and_gravity_match_the_transcribed_spec(robot, q):
    mass_matrix, gravity = _hand_dynamics(q)
    np.testing.assert_allclose(robot.mass_matrix(q), mass_matrix, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(robot.gravity(q), gravity, rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("q", [[0.0, 0.0, 0.0, 0.0, 0.0], [0.6, 0.5, 0.9, 2.0, -1.0], [1.8, -0.925, 1.2, -3.0, 3.0]])
def test_golden_mass_matrix_and_gravity_by_hand(robot, q):
    """Closed forms: φ1 carries every link, φ3 links 3-5; φ1 ⊥ φ3 and the vertical axes do not couple with the
    vertical ram; gravity loads only the ram and the inclined φ5."""
    mass_matrix, gravity = robot.mass_matrix(q), robot.gravity(q)
    assert mass_matrix[0, 0] == pytest.approx(121.5, abs=1e-9)
    assert mass_matrix[2, 2] == pytest.approx(21.333 + 8.022 + 9.120, abs=1e-9)
    assert mass_matrix[0, 2] == pytest.approx(0.0, abs=1e-9) and mass_matrix[1, 2] == pytest.approx(0.0, abs=1e-9)
    assert mass_matrix[2, 3] == pytest.approx(0.0, abs=1e-9)
    # g = ∂V/∂q, V = Σ m g z: φ1 horizontal, φ2 and φ4 about the vertical: no gravity torque
    np.testing.assert_allclose(gravity[[0, 1, 3]], 0.0, atol=1e-9)
    assert gravity[2] == pytest.approx(-GRAVITY * (21.333 + 8.022 + 9.120), abs=1e-9)  # −377.43975 N
    # φ5: the z row of frame 5 is (−r s5, −r c5, −r) (SPEC §4's R times RotX(45°)), so
    # V5 = m5 g (z_p − r (s5 cx + c5 cy + cz)) and ∂V5/∂φ5 = −m5 g r (c5 cx − s5 cy)
    cx, cy = -52.909e-3, -184.7253e-3
    expected = -9.120 * GRAVITY * R * (math.cos(q[4]) * cx - math.sin(q[4]) * cy)
    assert gravity[4] == pytest.approx(expected, abs=1e-9)


def test_golden_values_at_zero():
    assert _hand_dynamics([0.0] * 5)[1][4] == pytest.approx(9.120 * GRAVITY * R * 52.909e-3, abs=1e-12)  # 3.3474 N·m


# -- feasibility numbers, checked by hand ---------------------------------------------------------------

def _quintic_position(q0, q1, duration, t):
    s = t / duration
    return q0 + (q1 - q0) * (10 * s**3 - 15 * s**4 + 6 * s**5)


def test_a_move_starting_and_ending_exactly_on_the_limits_is_feasible(robot):
    from hybrid5dof.feasibility import check
    from hybrid5dof.trajectory import quintic

    start = [Q_LOWER[0], -PHI2_MAX, Q_LOWER[2], 0.0, 0.0]
    end = [Q_UPPER[0], PHI2_MAX, Q_UPPER[2], 1.0, -1.0]
    report = check(robot, quintic(start, end, 4.0))
    position = [v for v in report.violations if v.kind == "position"]
    assert position == [], [v.message() for v in position]
    np.testing.assert_array_equal(report.q_min[:3], np.array(start[:3]))
    np.testing.assert_allclose(report.q_max[:3], end[:3], rtol=0, atol=1e-15)


def test_a_small_overshoot_has_its_hand_excess_and_time(robot):
    from hybrid5dof.feasibility import check
    from hybrid5dof.trajectory import quintic

    overshoot, duration, dt = 2e-3, 2.0, 1e-3
    start, end = [0.5, 0.0, 0.6, 0.0, 0.0], [Q_UPPER[0] + overshoot, 0.0, 0.6, 0.0, 0.0]
    (violation,) = [v for v in check(robot, quintic(start, end, duration), dt=dt).violations if v.kind == "position"]
    assert violation.joint == "phi1" and violation.limit == Q_UPPER[0]
    assert violation.excess == pytest.approx(overshoot, abs=1e-12) and violation.excess > 0
    t = np.arange(0.0, duration + dt / 2, dt)
    first = t[np.argmax(_quintic_position(0.5, end[0], duration, t) > Q_UPPER[0])]
    assert violation.first_time == pytest.approx(first, abs=1e-12)


def test_peak_screw_force_is_the_largest_magnitude(robot):
    """F from τ1, τ2 by virtual work (SPEC §4): F1 + F2 = τ1, (F2 − F1)·L3/(2cos²φ2) = τ2."""
    from hybrid5dof.dynamics import inverse_dynamics_batch
    from hybrid5dof.feasibility import check
    from hybrid5dof.trajectory import quintic

    move = quintic([1.6, 0.6, 0.6, 0.0, 0.0], [0.0, -0.6, 0.6, 0.0, 0.0], 1.0)  # fast, φ1 and φ2 downwards
    report = check(robot, move, dt=1e-3)
    times = move.times(1e-3)
    q, v, a = move.joint(times)
    tau = inverse_dynamics_batch(robot, q, v, a)
    c2 = np.cos(q[:, 1]) ** 2
    f1 = 0.5 * (tau[:, 0] - 2.0 * c2 * tau[:, 1] / L3)
    f2 = 0.5 * (tau[:, 0] + 2.0 * c2 * tau[:, 1] / L3)
    expected = [np.abs(f1).max(), np.abs(f2).max()]
    assert -f1.min() > f1.max()  # F1's peak is negative: the case where a missing abs() shows
    np.testing.assert_allclose(report.peak_screw_force, expected, rtol=1e-9)


# -- the workspace volume at non-reference limits ---------------------------------------------------------

def _monte_carlo_volume(lo, hi, samples=400_000, seed=7):
    """Tool points of SPEC §4 (x = −L1 sin φ2, y = −φ1 − L1 cos φ2, z = −φ3 − L0), counted in a box."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-L1, L1, samples)
    y = rng.uniform(-hi[0] - L1, -lo[0], samples)
    phi2 = -np.arcsin(x / L1)
    phi1 = -y - L1 * np.cos(phi2)
    inside = (phi2 >= lo[1]) & (phi2 <= hi[1]) & (phi1 >= lo[0]) & (phi1 <= hi[0])
    box = (2 * L1) * (hi[0] - lo[0] + L1)
    return inside.mean() * box * (hi[2] - lo[2])


@pytest.mark.parametrize(("lo", "hi"), [
    ((0.1, -0.3, 0.2), (0.9, 0.7, 0.5)),
    ((-0.2, -0.9, 0.0), (0.3, -0.1, 1.2)),
    ((0.0, -PHI2_MAX, 0.0), (1.0, PHI2_MAX, 0.1)),
])
def test_exact_volume_at_non_reference_limits(params, lo, hi):
    try:
        from hybrid5dof.machines.hybrid5dof.workspace import exact_volume
    except ImportError:
        from hybrid5dof.workspace import exact_volume
    changed = params.replace(q_lower=(*lo, -math.inf, -math.inf), q_upper=(*hi, math.inf, math.inf))
    assert exact_volume(changed) == pytest.approx(_monte_carlo_volume(lo, hi), rel=0.02)


# -- the joint PID's bumpless start from a moving, off-target state --------------------------------------

def test_joint_pid_starts_bumplessly_from_a_moving_state(robot):
    from hybrid5dof.control import IndependentJointPID
    from hybrid5dof.trajectory import JointSample

    controller = IndependentJointPID(robot)
    n = 5
    q = np.array([0.7, 0.3, 0.5, 0.4, -0.6])
    v = np.array([0.2, -0.5, 0.1, 1.0, -2.0])  # moving: the back-EMF term Kb·G·q̇ must be balanced
    reference = JointSample(q + np.array([0.01, -0.02, 0.03, 0.05, -0.04]), np.zeros(n), np.zeros(n))
    x0 = controller.initial_state(q, v, reference)
    tau, x_dot = controller.output(0.0, q, v, reference, x0)
    gear = controller.gear
    # SPEC §6: ẋ_I = e (the off-target error, G (q_ref − q)); the derivative filter, the current and
    # the prefilter start at rest (ẋ_D = 0, di/dt = 0, ṙ_f = 0): no step in the voltage or the torque
    np.testing.assert_allclose(x_dot[:n], gear * (reference.q - q), rtol=1e-12)
    np.testing.assert_allclose(x_dot[n:], 0.0, atol=1e-8)
    # the current holds the gravity of the transcribed model: τ = G Km i = g(q)
    np.testing.assert_allclose(tau, _hand_dynamics(q)[1], rtol=1e-9, atol=1e-9)
