"""Closed-loop dynamics of the whole machine against the serial model, hand formulas and physics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import any_v, in_limit_q
from helpers import clip_phi2, rk4_step, screw_jacobian
from hypothesis import given, settings

import hybrid5dof
from hybrid5dof import InvalidInput, InvalidParameters, JointLimitViolation, SimulationDiverged, SingularConfiguration
from hybrid5dof.machines.hybrid5dof.closed_loop import load_closed_loop
from hybrid5dof.machines.hybrid5dof.loop_kinematics import TREE_JOINTS
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

ACTUATED = [0, 3, 8, 9, 10]  # X1, X2, phi3, phi4, phi5 in the tree order
MASSLESS = REFERENCE.replace(nut_block_mass=0.0)


@pytest.fixture(scope="module")
def loop():
    return load_closed_loop()


@pytest.fixture(scope="module")
def loop_massless():
    return load_closed_loop(MASSLESS)


@pytest.mark.parametrize("gravity", [9.81, 3.0])
def test_massless_nuts_give_the_virtual_work_map_of_the_serial_model(gravity):
    params = MASSLESS.replace(gravity=gravity, rotor_inertia=(0.0, 0.0, 0.3, 0.2, 0.1))
    loop, serial = load_closed_loop(params), hybrid5dof.load(params)

    @given(q=in_limit_q(), v=any_v(), a=any_v())
    @settings(max_examples=40)
    def check(q, v, a):
        efforts = loop.inverse_dynamics(q, v, a)
        tau = serial.inverse_dynamics(q, v, a)
        forces = np.linalg.solve(screw_jacobian(q[1], params.L3).T, tau[:2])
        np.testing.assert_allclose(efforts[:2], forces, rtol=0, atol=1e-8)
        np.testing.assert_allclose(efforts[2:], tau[2:], rtol=0, atol=1e-8)

    check()


@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=40)
def test_reference_masses_add_the_nut_and_block_inertia(loop, robot, q, v, a):
    """Hand calculation: nut + block translate with Ẍ_i; each block turns with β̈ = −φ̈2."""
    p = REFERENCE
    m_nut_block = p.nut_block_mass  # nut and block both ride the screw
    m_block = p.nut_block_mass * p.block_mass_fraction
    bx, by, _ = p.block_size
    izz_block = m_block * (bx**2 + by**2) / 12.0  # solid box about its vertical axis
    c, t = math.cos(q[1]), math.tan(q[1])
    half = p.L3 / 2
    # Ẍ_i = d²/dt² [φ1 ∓ (L3/2) tan φ2] = φ̈1 ∓ (L3/2)(sec²φ2 φ̈2 + 2 sec²φ2 tan φ2 φ̇2²)
    tan_dd = a[1] / c**2 + 2 * t / c**2 * v[1] ** 2
    x_dd = np.array([a[0] - half * tan_dd, a[0] + half * tan_dd])
    # the two blocks' rotation: kinetic energy 2·½ Izz φ̇2², i.e. a φ2 effort 2 Izz φ̈2,
    # carried by the screws through the loop like the serial τ2
    tau = robot.inverse_dynamics(q, v, a)
    tau_12 = tau[:2] + np.array([0.0, 2 * izz_block * a[1]])
    expected = np.linalg.solve(screw_jacobian(q[1], p.L3).T, tau_12) + m_nut_block * x_dd
    efforts = loop.inverse_dynamics(q, v, a)
    np.testing.assert_allclose(efforts[:2], expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(efforts[2:], tau[2:], rtol=0, atol=1e-8)


@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=30)
def test_forward_then_inverse_dynamics_round_trip(loop, q, v, a):
    q = clip_phi2(q)
    q_tree, v_tree, a_tree = loop.tree_state(q, v, a)
    efforts = loop.inverse_dynamics(q, v, a)
    a_back, wrenches = loop.constrained_dynamics(q_tree, v_tree, efforts)
    np.testing.assert_allclose(a_back, a_tree, rtol=0, atol=1e-7 * max(1.0, np.abs(a_tree).max()))
    # and the other way: arbitrary efforts → accelerations → the same efforts
    forces = np.array([300.0, -200.0, 50.0, 3.0, -2.0]) * (1 + v[0])
    a_fd = loop.tree_forward_dynamics(q_tree, v_tree, forces)
    np.testing.assert_allclose(loop.inverse_dynamics(q, v, a_fd[6:]), forces, rtol=1e-8, atol=1e-6)
    # the least-squares closure wrenches agree with Pinocchio's λ in the planar components
    solved = loop.constraint_forces(q, v, a)
    assert solved.residual < 1e-8 * max(1.0, np.abs(efforts).max())
    planar = [0, 1, 5, 6, 7, 11]  # fx, fy, mz of each leg (the rest are redundant, ~0)
    np.testing.assert_allclose(solved.wrenches[planar], wrenches[planar], rtol=0,
                               atol=1e-6 * max(1.0, np.abs(wrenches).max()))
    assert np.abs(wrenches[[2, 3, 4, 8, 9, 10]]).max() < 1e-5 * max(1.0, np.abs(wrenches).max())


def test_only_the_massless_joints_are_regularised(loop, loop_massless):
    """Reference masses: only the sliders carry no mass; nut_block_mass = 0: the whole of both legs."""
    fictitious = dict(zip(TREE_JOINTS, loop._loop.regularisation, strict=True))
    assert {name for name, eps in fictitious.items() if eps} == {"s1", "s2"}
    assert fictitious["s1"] == 1e-6 and loop._loop.refinements == 1
    fictitious = dict(zip(TREE_JOINTS, loop_massless._loop.regularisation, strict=True))
    assert {name for name, eps in fictitious.items() if eps} == {"X1", "beta1", "s1", "X2", "beta2", "s2"}
    assert loop_massless._loop.refinements == 3
    # the physical model (RNEA, energies) keeps no fictitious inertia
    np.testing.assert_array_equal(loop_massless.model.armature, np.zeros(11))


@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=40)
def test_massless_nuts_forward_dynamics_inverts_inverse_dynamics(loop_massless, q, v, a):
    """nut_block_mass = 0 (six massless joints): forward ∘ inverse = identity to ~1e-10, both ways."""
    q = clip_phi2(q)
    q_tree, v_tree, a_tree = loop_massless.tree_state(q, v, a)
    efforts = loop_massless.inverse_dynamics(q, v, a)
    a_back = loop_massless.tree_forward_dynamics(q_tree, v_tree, efforts)
    assert np.all(np.isfinite(a_back))
    np.testing.assert_allclose(a_back, a_tree, rtol=0, atol=1e-10 * max(1.0, np.abs(a_tree).max()))
    forces = np.array([300.0, -200.0, 50.0, 3.0, -2.0]) * (1 + v[0])
    a_fd = loop_massless.tree_forward_dynamics(q_tree, v_tree, forces)
    np.testing.assert_allclose(loop_massless.inverse_dynamics(q, v, a_fd[6:]), forces, rtol=0, atol=1e-7)


@pytest.mark.parametrize("q", [[0.5, 0.0, 0.6, 0.0, 0.0], [0.9, 0.4, 0.3, 1.0, -0.7]])
def test_massless_nuts_unpowered_machine_falls_freely_by_hand(loop_massless, q):
    """Efforts 0, at rest, massless legs: the screws hold nothing, φ1 (−y0) and φ2 (about z0) are
    horizontal/vertical-axis motions gravity cannot drive, and the ram (moving along −z0) falls
    freely; in the falling ram the wrist feels no gravity. So a_tree = g·e(φ3) exactly."""
    q_tree = loop_massless.tree_configuration(q)
    a = loop_massless.tree_forward_dynamics(q_tree, np.zeros(11), np.zeros(5))
    expected = np.zeros(11)
    expected[TREE_JOINTS.index("phi3")] = REFERENCE.gravity
    np.testing.assert_allclose(a, expected, rtol=0, atol=1e-10)


def test_non_finite_solver_output_raises_naming_the_state(loop):
    q_tree = loop.tree_configuration([0.5, 0.2, 0.6, 0.0, 0.0])
    with pytest.raises(SimulationDiverged, match=r"non-finite accelerations .* at q_tree=\[0\.457.*v_tree=\[1e\+160"):
        loop.tree_forward_dynamics(q_tree, np.full(11, 1e160), np.zeros(5))  # the bias forces overflow


def test_closure_wrenches_by_hand_statics(loop_massless):
    """φ2 = 0, massless nuts, the turntable stack accelerated along φ1 (−y0) at 2 m/s².

    Hand statics: the screws together push the 121.5 kg stack, F1 + F2 = 121.5·2 N. The massless
    block + slider of leg i carry no force along the slide (x) and no moment about the block
    pivot, so at the marker (L3/2 from the pivot, towards the centre): f_x = 0, |f_y| = F_i and
    m_z = ∓(L3/2)·f_y (leg 1 slides along +x, leg 2 along −x).
    """
    q, a = np.array([0.5, 0.0, 0.6, 0.0, 0.0]), np.array([2.0, 0.0, 0.0, 0.0, 0.0])
    efforts = loop_massless.inverse_dynamics(q, np.zeros(5), a)
    assert efforts[0] + efforts[1] == pytest.approx(121.5 * 2.0, rel=1e-12)
    solved = loop_massless.constraint_forces(q, np.zeros(5), a)
    assert solved.residual < 1e-9
    half = REFERENCE.L3 / 2
    for leg, sign in ((0, -1.0), (1, 1.0)):
        force, moment = solved.wrenches[6 * leg : 6 * leg + 3], solved.wrenches[6 * leg + 3 : 6 * leg + 6]
        assert abs(force[0]) < 1e-9
        assert abs(force[1]) == pytest.approx(efforts[leg], rel=1e-10)
        assert moment[2] == pytest.approx(sign * half * force[1], rel=1e-10)


def _desired(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    centre = np.array([0.8, 0.0, 0.6, 0.0, 0.0])
    amplitude = np.array([0.6, 0.6, 0.4, 1.0, 1.0])
    omega = np.array([0.5, 0.8, 0.6, 0.7, 0.9])
    s, c = np.sin(omega * t), np.cos(omega * t)
    return centre + amplitude * s, amplitude * omega * c, -amplitude * omega**2 * s


def test_twelve_second_motion_keeps_the_loops_closed(loop):
    """RK4, dt = 2 ms (6000 steps, ~3 s), efforts = closed-loop ID feed-forward + actuator PD (zero-order hold)."""
    dt, steps = 2e-3, 6000
    q_tree, v_tree, _ = loop.tree_state(*_desired(0.0))
    worst_closure, worst_tracking = 0.0, 0.0
    for k in range(steps):
        qd, vd, ad = _desired(k * dt)
        efforts = loop.inverse_dynamics(qd, vd, ad)
        efforts += 400.0 * (loop.tree_configuration(qd)[ACTUATED] - q_tree[ACTUATED])
        efforts += 40.0 * (loop.actuator_rates(qd, vd) - v_tree[ACTUATED])

        def rate(x, y, efforts=efforts):
            return y, loop.tree_forward_dynamics(x, y, efforts)

        q_tree, v_tree = rk4_step(rate, q_tree, v_tree, dt)
        if k % 50 == 49:
            residual = loop.closure_residual(q_tree)
            worst_closure = max(worst_closure, residual.position.max())
            worst_tracking = max(worst_tracking, np.abs(q_tree[6:] - _desired((k + 1) * dt)[0]).max())
    assert worst_closure < 1e-9
    assert loop.closure_residual(q_tree).angle.max() < 1e-9
    assert worst_tracking < 2e-3  # the feed-forward is exact; the ZOH costs a fraction of a mm/mrad


def test_unactuated_loop_conserves_energy(loop):
    """Efforts 0, no friction: the parallel pair swings and the ram falls freely (limits off).

    RK4, dt = 1 ms, 1.5 s. Tolerance: 1e-9 of the energy exchanged (potential energy drops by
    ~2.5 kJ while the kinetic energy starts at ~9 J).
    """
    q0 = np.array([0.8, 0.1, 0.5, 0.3, -0.2])
    q_tree, v_tree, _ = loop.tree_state(q0, np.array([0.4, 0.5, 0.0, 0.8, -1.5]), np.zeros(5))

    def energy(x, y):
        return loop.kinetic_energy(x, y) + loop.potential_energy(x)

    def rate(x, y):
        return y, loop.tree_forward_dynamics(x, y, np.zeros(5), check_limits=False)

    e0, pe0, dt, drift = energy(q_tree, v_tree), loop.potential_energy(q_tree), 1e-3, 0.0
    for _ in range(1500):
        q_tree, v_tree = rk4_step(rate, q_tree, v_tree, dt)
        drift = max(drift, abs(energy(q_tree, v_tree) - e0))
    exchanged = abs(loop.potential_energy(q_tree) - pe0)
    assert exchanged > 1000.0  # the test really exchanges energy
    assert drift < 1e-9 * exchanged
    assert loop.closure_residual(q_tree).position.max() < 1e-9


# -- rejections ---------------------------------------------------------------------------
def test_invalid_parameters_and_settings_are_refused():
    with pytest.raises(InvalidParameters, match=r"nut_block_mass must be ≥ 0 kg, got -1\.0"):
        REFERENCE.replace(nut_block_mass=-1.0)
    with pytest.raises(InvalidInput, match=r"params must be a hybrid5dof\.Params, got dict"):
        load_closed_loop({"L3": 0.4})  # type: ignore[arg-type]
    with pytest.raises(InvalidInput, match=r"mu must be > 0 .*got 0\.0"):
        load_closed_loop(mu=0.0)
    with pytest.raises(InvalidInput, match=r"baumgarte gains \(Kp, Kd\) must be ≥ 0, got \(-1\.0, 2\.0\)"):
        load_closed_loop(baumgarte=(-1.0, 2.0))
    with pytest.raises(InvalidInput, match=r"max_iter must be an integer ≥ 1, got 0"):
        load_closed_loop(max_iter=0)
    with pytest.raises(InvalidInput, match=r"refinements must be None or an integer ≥ 0, got -1"):
        load_closed_loop(refinements=-1)
    with pytest.raises(InvalidInput, match=r"accuracy must (be numeric|hold real numbers), got .*'tight'"):
        load_closed_loop(accuracy="tight")  # type: ignore[arg-type]
    with pytest.raises(InvalidInput, match=r"mu must be finite"):
        load_closed_loop(mu=math.inf)
    with pytest.raises(InvalidInput, match=r"max_iter must be an integer ≥ 1, got 'a'"):
        load_closed_loop(max_iter="a")  # type: ignore[arg-type]


def test_dynamics_refuse_bad_input(loop):
    q_tree = loop.tree_configuration([0.5, 0.2, 0.6, 0.0, 0.0])
    with pytest.raises(JointLimitViolation, match=r"phi2 = 1\.2 rad \(sample 0\) is outside its range"):
        loop.inverse_dynamics([0.5, 1.2, 0.6, 0, 0], np.zeros(5), np.zeros(5))
    assert np.all(np.isfinite(loop.inverse_dynamics([0.5, 1.2, 0.6, 0, 0], np.zeros(5), np.zeros(5),
                                                    check_limits=False)))
    with pytest.raises(SingularConfiguration, match=r"phi2 = 1\.5707963267948966 rad \(sample 0\) is at or beyond"):
        loop.inverse_dynamics([0.5, math.pi / 2, 0.6, 0, 0], np.zeros(5), np.zeros(5), check_limits=False)
    bad = q_tree.copy()
    bad[0] = 3.0
    with pytest.raises(JointLimitViolation, match=r"X1 = 3\.0 m is outside the screw stroke \[-0\.48, 2\.08\] m"):
        loop.tree_forward_dynamics(bad, np.zeros(11), np.zeros(5))
    bad = q_tree.copy()
    bad[8] = 1.5
    with pytest.raises(JointLimitViolation, match=r"phi3 = 1\.5 m"):
        loop.tree_forward_dynamics(bad, np.zeros(11), np.zeros(5))
    with pytest.raises(InvalidInput, match=r"efforts must have shape \(5,\), got shape \(11,\)"):
        loop.tree_forward_dynamics(q_tree, np.zeros(11), np.zeros(11))
    with pytest.raises(InvalidInput, match=r"v_tree must be finite; entry \(3,\) is nan"):
        loop.tree_forward_dynamics(q_tree, np.array([0, 0, 0, np.nan, 0, 0, 0, 0, 0, 0, 0]), np.zeros(5))
    with pytest.raises(InvalidInput, match=r"a must have shape \(5,\)"):
        loop.constraint_forces(np.zeros(5) + 0.1, np.zeros(5), np.zeros(4))
    with pytest.raises(InvalidInput, match=r"q_tree must have shape \(11,\)"):
        loop.to_serial(np.zeros(5), np.zeros(11))


def test_baumgarte_stabilisation_closes_an_opened_loop_at_the_set_rate():
    """Open leg 1 by 0.1 mm along its slide, start at rest, efforts 0, no gravity.

    With Kp = 100 s⁻², Kd = 20 s⁻¹ (critically damped, ω = 10 s⁻¹) the closure error obeys
    ë + Kd ė + Kp e = 0, so e(t) = e0 (1 + ω t) e^{−ω t}: 0.1991 e0 at t = 0.3 s.
    """
    loop = load_closed_loop(REFERENCE.replace(gravity=0.0), baumgarte=(100.0, 20.0))
    q_tree = loop.tree_configuration([0.6, 0.2, 0.5, 0.0, 0.0])
    q_tree[2] += 1e-4  # s1
    v_tree = np.zeros(11)
    e0, dt = loop.closure_residual(q_tree).position[0], 1e-3

    def rate(x, y):
        return y, loop.tree_forward_dynamics(x, y, np.zeros(5))

    for _ in range(300):
        q_tree, v_tree = rk4_step(rate, q_tree, v_tree, dt)
    assert e0 == pytest.approx(1e-4, rel=1e-9)
    expected = (1 + 10 * 0.3) * math.exp(-10 * 0.3)
    assert loop.closure_residual(q_tree).position[0] / e0 == pytest.approx(expected, rel=1e-3)


def test_a_joint_that_moves_no_inertia_is_refused_not_solved_with_a_fictitious_answer():
    """Link 5 massless and no rotor on φ5: M is singular in φ5, so a5 is undetermined. The tree's
    regularising armature would hide it (FD returned an arbitrary a5); load_closed_loop refuses."""
    zero = ((0.0, 0.0, 0.0),) * 3
    massless_wrist = REFERENCE.replace(link_masses=(*REFERENCE.link_masses[:4], 0.0),
                                       link_inertias=(*REFERENCE.link_inertias[:4], zero))
    with pytest.raises(InvalidParameters, match=r"joint 'phi5' gives the closed-loop machine a singular mass matrix"):
        load_closed_loop(massless_wrist)
    # a rotor inertia on φ5 gives it something to accelerate: a5 = τ5 / I_r by hand (nothing else moves with it)
    rotor = load_closed_loop(massless_wrist.replace(rotor_inertia=(0.0, 0.0, 0.0, 0.0, 0.02)))
    q, v, a = np.array([0.5, 0.3, 0.6, 0.4, -0.2]), np.zeros(5), np.array([0.0, 0.0, 0.0, 0.0, 3.0])
    assert rotor.inverse_dynamics(q, v, a)[4] == pytest.approx(0.02 * 3.0, rel=1e-12)


@pytest.mark.parametrize("method", ["tree_configuration", "tree_state", "velocity_map", "tree_inverse_dynamics"])
def test_the_phi2_singularity_is_refused_even_without_limit_checks(loop, method):
    """At φ2 = 90° the nuts and slides are at infinity: no tree state exists (it returned ~1e15 m)."""
    q = [0.5, math.pi / 2, 0.6, 0.0, 0.0]
    args = (q,) if method in ("tree_configuration", "velocity_map") else (q, np.zeros(5), np.zeros(5))
    with pytest.raises(SingularConfiguration, match=r"phi2 = 1\.5707963267948966 rad \(sample 0\) is at or beyond"):
        getattr(loop, method)(*args, check_limits=False)
    assert np.all(np.isfinite(loop.tree_configuration([0.5, math.radians(89.8), 0.6, 0, 0], check_limits=False)))


def test_inverse_dynamics_includes_the_serial_joint_friction_by_virtual_work():
    """Viscous b and Coulomb F_c on the serial joints: the efforts grow by (∂X/∂φ)⁻ᵀ τ_f for the
    screws and τ_f for φ3..φ5, τ_f = b v + F_c tanh(v / 0.01) written out here."""
    b, fc = np.array([40.0, 5.0, 30.0, 2.0, 1.0]), np.array([10.0, 2.0, 8.0, 0.5, 0.3])
    lossy = load_closed_loop(REFERENCE.replace(viscous_friction=tuple(b), coulomb_friction=tuple(fc)))
    plain = load_closed_loop()
    q, v, a = np.array([0.5, 0.3, 0.6, 0.4, -0.2]), np.array([0.3, -0.2, 0.1, 0.5, 0.004]), np.ones(5)
    tau_f = b * v + fc * np.tanh(v / 0.01)
    extra = lossy.inverse_dynamics(q, v, a) - plain.inverse_dynamics(q, v, a)
    np.testing.assert_allclose(extra[:2], np.linalg.solve(screw_jacobian(q[1], REFERENCE.L3).T, tau_f[:2]),
                               rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(extra[2:], tau_f[2:], rtol=1e-10, atol=1e-9)


@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=20)
def test_screw_rotor_inertia_adds_I_times_the_nut_acceleration(loop, q, v, a):
    """rotor_inertia[0] sits on each screw: F_i grows by I_r Ẍ_i, Ẍ_i = φ̈1 ∓ (L3/2)(sec²φ2 φ̈2 +
    2 sec²φ2 tan φ2 φ̇2²) by hand; entry 1 (no φ2 motor on the machine) changes nothing."""
    rotor = load_closed_loop(REFERENCE.replace(rotor_inertia=(0.7, 0.4, 0.0, 0.0, 0.0)))
    c, t = math.cos(q[1]), math.tan(q[1])
    tan_dd = a[1] / c**2 + 2 * t / c**2 * v[1] ** 2
    x_dd = np.array([a[0] - REFERENCE.L3 / 2 * tan_dd, a[0] + REFERENCE.L3 / 2 * tan_dd])
    extra = rotor.inverse_dynamics(q, v, a) - loop.inverse_dynamics(q, v, a)
    np.testing.assert_allclose(extra[:2], 0.7 * x_dd, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(extra[2:], 0.0, atol=1e-9)


@pytest.mark.parametrize("degrees", [-62.7, 70.0])
def test_massless_legs_forward_dynamics_stays_exact_beyond_the_limits_lissajous_needs(loop_massless, degrees):
    """The Lissajous path needs |φ2| up to 62.7° (run with limits off): FD ∘ ID = identity there too."""
    q = np.array([0.8, math.radians(degrees), 0.6, 0.4, -0.2])
    v, a = np.array([0.3, -0.2, 0.1, 0.5, 0.4]), np.array([0.1, 0.2, -0.3, 0.4, 0.5])
    q_tree, v_tree, a_tree = loop_massless.tree_state(q, v, a, check_limits=False)
    efforts = loop_massless.inverse_dynamics(q, v, a, check_limits=False)
    a_back = loop_massless.tree_forward_dynamics(q_tree, v_tree, efforts, check_limits=False)
    np.testing.assert_allclose(a_back, a_tree, rtol=0, atol=1e-9 * np.abs(a_tree).max())


# -- forward dynamics in the serial coordinates, and the tree-level accuracy bound ----------
@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=30)
def test_forward_dynamics_takes_the_coordinates_inverse_dynamics_returns(q, v, a):
    """FD(q, v, ID(q, v, a)) = a in φ1..φ5, with serial friction (both include it), and the
    tree-level FD agrees with it on the loop-consistent state (frictionless, net efforts)."""
    b, fc = np.array([40.0, 5.0, 30.0, 2.0, 1.0]), np.array([10.0, 2.0, 8.0, 0.5, 0.3])
    lossy = _lossy_loop(tuple(b), tuple(fc))
    efforts = lossy.inverse_dynamics(q, v, a)
    np.testing.assert_allclose(lossy.forward_dynamics(q, v, efforts), a, rtol=0, atol=1e-9 * max(1.0, np.abs(a).max()))
    q_tree, v_tree, _ = lossy.tree_state(q, v, a)
    tau_f = b * v + fc * np.tanh(v / 0.01)  # serial friction, written out
    net = efforts - np.concatenate([np.linalg.solve(screw_jacobian(q[1], REFERENCE.L3).T, tau_f[:2]), tau_f[2:]])
    a_tree = lossy.tree_forward_dynamics(q_tree, v_tree, net)
    np.testing.assert_allclose(a_tree[6:], a, rtol=0, atol=1e-7 * max(1.0, np.abs(a).max()))


_LOSSY: dict = {}


def _lossy_loop(b, fc):
    if (b, fc) not in _LOSSY:
        _LOSSY[(b, fc)] = load_closed_loop(REFERENCE.replace(viscous_friction=b, coulomb_friction=fc))
    return _LOSSY[(b, fc)]


@pytest.mark.parametrize("degrees", [-86.0, 88.0, 89.0, 89.8])
def test_serial_forward_dynamics_stays_exact_up_to_the_singularity(loop_massless, degrees):
    """Issue 16.9: beyond the strokes (limits off) the tree-level solve went wrong (1e-2 at 88°);
    the reduced dynamics in φ1..φ5 inverts inverse dynamics to ~1e-10 up to 89.8°."""
    q = np.array([0.8, math.radians(degrees), 0.6, 0.4, -0.2])
    v, a = np.array([0.3, -0.2, 0.1, 0.5, 0.4]), np.array([0.1, 0.2, -0.3, 0.4, 0.5])
    for machine in (loop_massless, load_closed_loop()):
        efforts = machine.inverse_dynamics(q, v, a, check_limits=False)
        back = machine.forward_dynamics(q, v, efforts, check_limits=False)
        np.testing.assert_allclose(back, a, rtol=0, atol=1e-9)


@pytest.mark.parametrize(("massless", "bound_deg"), [(False, 85.0), (True, 75.0)])
def test_tree_forward_dynamics_refuses_beyond_its_accuracy_bound(loop, loop_massless, massless, bound_deg):
    """Inside the bound (0.2° short of it) the tree solve meets 1e-8 relative against ID; 0.2° past
    it the call is refused naming the angle and the bound (it would be silently wrong further out)."""
    machine = loop_massless if massless else loop
    assert machine.tree_fd_max_phi2 == pytest.approx(math.radians(bound_deg), abs=1e-15)
    v, a = np.array([0.3, -0.2, 0.1, 0.5, 0.4]), np.array([0.1, 0.2, -0.3, 0.4, 0.5])
    for sign in (1.0, -1.0):
        q = np.array([0.8, sign * math.radians(bound_deg - 0.2), 0.6, 0.4, -0.2])
        q_tree, v_tree, _ = machine.tree_state(q, v, a, check_limits=False)
        efforts = machine.inverse_dynamics(q, v, a, check_limits=False)
        a_back = machine.tree_forward_dynamics(q_tree, v_tree, efforts, check_limits=False)
        np.testing.assert_allclose(a_back[6:], a, rtol=0, atol=1e-8 * np.abs(a).max())
        q[1] = sign * math.radians(bound_deg + 0.2)
        q_tree, v_tree, _ = machine.tree_state(q, v, a, check_limits=False)
        with pytest.raises(SingularConfiguration,
                           match=rf"phi2 = -?[0-9.]+ rad \(-?{bound_deg + 0.2:.4g}°\) is beyond the accuracy bound .*"
                                 rf"\(-?{bound_deg:.4g}°\)"):
            machine.tree_forward_dynamics(q_tree, v_tree, efforts, check_limits=False)
        with pytest.raises(SingularConfiguration, match=r"beyond the accuracy bound"):
            machine.constrained_dynamics(q_tree, v_tree, efforts, check_limits=False)


def test_the_generic_core_reproduces_the_closed_form_dynamics(loop):
    """loop.core (generic M, h, ID in φ1..φ5) against serial_model() (the closed-form stack)."""
    q, v, a = np.array([0.5, 0.3, 0.6, 0.4, -0.2]), np.array([0.3, -0.2, 0.1, 0.5, 0.4]), np.ones(5)
    view = loop.serial_model()
    np.testing.assert_allclose(loop.core.mass_matrix(q), view.mass_matrix(q), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(loop.core.nonlinear_effects(q, v), view.nonlinear_effects(q, v), rtol=1e-12, atol=1e-10)
    np.testing.assert_allclose(loop.core.inverse_dynamics(q, v, a), loop.inverse_dynamics(q, v, a), rtol=1e-12,
                               atol=1e-9)
