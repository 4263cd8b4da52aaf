"""The closed-loop dynamics in serial coordinates (``ClosedLoopRobot.serial_model()``) and control with it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import any_v, in_limit_q
from helpers import clip_phi2, screw_jacobian
from hypothesis import given, settings

import hybrid5dof
from hybrid5dof import InvalidInput, SingularConfiguration, trajectory
from hybrid5dof.control import ComputedTorque, IndependentJointPID, PDGravity, SlidingMode
from hybrid5dof.machines.hybrid5dof.closed_loop import load_closed_loop
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

MASSLESS_WITH_FRICTION = REFERENCE.replace(
    nut_block_mass=0.0,
    viscous_friction=(40.0, 5.0, 30.0, 2.0, 1.0),
    coulomb_friction=(10.0, 2.0, 8.0, 0.5, 0.3),
)


@pytest.fixture(scope="module")
def loop():
    return load_closed_loop()


@pytest.fixture(scope="module")
def view(loop):
    return loop.serial_model()


@given(q=in_limit_q())
@settings(max_examples=40)
def test_mass_matrix_is_spd_and_adds_the_nuts_and_blocks_by_hand(view, robot, q):
    """Kinetic energy of the legs by hand: nut + block (m each leg) translate with
    Ẋ_i = φ̇1 ∓ k φ̇2, k = L3 / (2 cos²φ2); each block turns with β̇ = −φ̇2 (Izz of a solid box).
    ½ m Σ Ẋ_i² + ½ Σ Izz β̇² adds diag(2m, 2m k² + 2 Izz) to the serial model's M."""
    p = REFERENCE
    M = view.mass_matrix(q)
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0.0
    m_block = p.nut_block_mass * p.block_mass_fraction
    bx, by, _ = p.block_size
    izz = m_block * (bx**2 + by**2) / 12.0
    k = p.L3 / (2 * math.cos(q[1]) ** 2)
    added = np.zeros((5, 5))
    added[0, 0] = 2 * p.nut_block_mass
    added[1, 1] = 2 * p.nut_block_mass * k**2 + 2 * izz
    np.testing.assert_allclose(M - robot.mass_matrix(q), added, rtol=0, atol=1e-10)


@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=25)
def test_massless_nuts_give_the_serial_model_friction_included(q, v, a):
    """nut_block_mass = 0: every dynamics term equals the equivalent serial chain's (SPEC §2),
    friction from params included (the serial Robot applies the same τ_f)."""
    view = load_closed_loop(MASSLESS_WITH_FRICTION).serial_model()
    serial = hybrid5dof.load(MASSLESS_WITH_FRICTION)
    np.testing.assert_allclose(view.mass_matrix(q), serial.mass_matrix(q), rtol=0, atol=1e-10)
    np.testing.assert_allclose(view.coriolis_matrix(q, v), serial.coriolis_matrix(q, v), rtol=0, atol=1e-10)
    np.testing.assert_allclose(view.gravity(q), serial.gravity(q), rtol=0, atol=1e-9)
    np.testing.assert_allclose(view.nonlinear_effects(q, v), serial.nonlinear_effects(q, v), rtol=0, atol=1e-9)
    np.testing.assert_allclose(view.inverse_dynamics(q, v, a), serial.inverse_dynamics(q, v, a), rtol=0, atol=1e-9)
    np.testing.assert_allclose(view.friction_torque(v),
                               np.array(MASSLESS_WITH_FRICTION.viscous_friction) * v
                               + np.array(MASSLESS_WITH_FRICTION.coulomb_friction)
                               * np.tanh(v / view.friction.velocity_scale),
                               rtol=0, atol=1e-12)


@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=40)
def test_inverse_dynamics_maps_by_virtual_work_to_the_closed_loop_efforts(loop, view, q, v, a):
    """F = (∂X/∂φ)⁻ᵀ [τ1, τ2] and τ3..τ5 are ClosedLoopRobot.inverse_dynamics (reference masses).

    (Both share the tree RNEA; ClosedLoopRobot.inverse_dynamics is checked against hand formulas
    and Pinocchio's constrained solver in test_closed_loop.py, the view against the solver below.)"""
    tau = view.inverse_dynamics(q, v, a)
    efforts = loop.inverse_dynamics(q, v, a)
    forces = np.linalg.solve(screw_jacobian(q[1], REFERENCE.L3).T, tau[:2])
    np.testing.assert_allclose(forces, efforts[:2], rtol=1e-12, atol=1e-8)
    np.testing.assert_allclose(tau[2:], efforts[2:], rtol=1e-12, atol=1e-8)


@given(q=in_limit_q(), v=any_v(), a=any_v())
@settings(max_examples=25)
def test_dynamics_identities_and_pinocchio_constrained_solver(loop, view, q, v, a):
    q = clip_phi2(q)
    M, h, g, C = view.mass_matrix(q), view.nonlinear_effects(q, v), view.gravity(q), view.coriolis_matrix(q, v)
    scale = max(1.0, np.abs(h).max(), np.abs(M @ a).max())
    np.testing.assert_allclose(view.inverse_dynamics(q, v, a), M @ a + h, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(C @ v + g, h, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(view.inverse_dynamics(q, np.zeros(5), np.zeros(5)), g, rtol=0, atol=1e-10 * scale)
    # Ṁ − 2C skew-symmetric, Ṁ by central differences along q + t q̇
    step = 1e-6
    M_dot = (view.mass_matrix(q + step * v) - view.mass_matrix(q - step * v)) / (2 * step)
    skew = M_dot - 2 * C
    np.testing.assert_allclose(skew + skew.T, np.zeros((5, 5)), rtol=0, atol=1e-6 * max(1.0, np.abs(M_dot).max()))
    # forward dynamics against Pinocchio's constrained solver on the 11-joint tree (independent)
    tau = np.array([300.0, -20.0, 50.0, 3.0, -2.0])
    a_view = view.forward_dynamics(q, v, tau)
    np.testing.assert_allclose(view.inverse_dynamics(q, v, a_view), tau, rtol=0, atol=1e-9 * scale)
    q_tree, v_tree, _ = loop.tree_state(q, v, np.zeros(5))
    forces = np.linalg.solve(screw_jacobian(q[1], REFERENCE.L3).T, tau[:2])
    a_tree = loop.tree_forward_dynamics(q_tree, v_tree, np.concatenate([forces, tau[2:]]))
    np.testing.assert_allclose(a_view, a_tree[6:], rtol=0, atol=1e-8 * max(1.0, np.abs(a_view).max()))
    assert view.kinetic_energy(q, v) == pytest.approx(loop.kinetic_energy(q_tree, v_tree), rel=1e-12, abs=1e-12)


def test_every_controller_accepts_the_view(view, robot):
    """The surface the controllers call: nq/nv, inverse_dynamics, gravity, mass/Coriolis matrices,
    friction_torque and (for the PID's default gears) model.joints."""
    q, v = np.array([0.6, 0.2, 0.5, 0.3, -0.4]), np.array([0.1, -0.2, 0.1, 0.5, 0.3])
    reference = trajectory.saddle().joint(np.array([0.5]))
    sample = type("Sample", (), {"q": np.asarray(reference.q)[0], "qd": np.asarray(reference.qd)[0],
                                 "qdd": np.asarray(reference.qdd)[0]})()
    for controller in (ComputedTorque(view), PDGravity(view, 100.0, 20.0), SlidingMode(view)):
        tau, _ = controller.output(0.5, q, v, sample, np.zeros(0))
        assert tau.shape == (5,) and np.all(np.isfinite(tau))
    pid = IndependentJointPID(view)
    np.testing.assert_array_equal(pid.gear, IndependentJointPID(robot).gear)
    assert pid.initial_state(q, v, sample).shape == (pid.n_states,)
    assert view.nq == view.nv == 5 and view.joint_names == robot.joint_names


def test_computed_torque_with_the_exact_model_tracks_the_closed_loop_plant(loop, robot):
    """Saddle, 1 s at dt = 1 ms, RK4, plant = the closed-loop machine (``closed_loop=True``).

    Measured (pin 4.1.0): ComputedTorque(loop.serial_model()) keeps every joint within ~8e-10
    (m or rad) of the reference; ComputedTorque(serial robot), which ignores the 2 × 2.5 kg
    nuts/blocks, is off by 10 mm on φ1, 0.14 rad on φ2 and 0.24 rad on φ5 (the saddle's start
    asks for φ̈2 up to 136 rad/s², and Kp = 25 is soft).
    """
    saddle = trajectory.saddle()
    exact = hybrid5dof.simulate(robot, saddle, ComputedTorque(loop.serial_model()), closed_loop=True, duration=1.0)
    error = np.abs(exact.q - exact.q_ref)
    assert error.max() < 1e-5
    serial = hybrid5dof.simulate(robot, saddle, ComputedTorque(robot), closed_loop=True, duration=1.0)
    model_error = np.abs(serial.q - serial.q_ref).max(axis=0)
    assert model_error[0] > 1e-3 and model_error[1] > 1e-2  # the nuts' mass on φ1, their k² on φ2
    assert model_error.max() > 1e4 * error.max()


# -- rejections ---------------------------------------------------------------------------
def test_view_refuses_bad_input(view):
    with pytest.raises(InvalidInput, match=r"q must have shape \(5,\), got shape \(4,\)"):
        view.mass_matrix(np.zeros(4))
    with pytest.raises(InvalidInput, match=r"v must be finite; entry \(1,\) is nan"):
        view.nonlinear_effects(np.zeros(5), np.array([0.0, np.nan, 0.0, 0.0, 0.0]))
    with pytest.raises(InvalidInput, match=r"a must have shape \(5,\)"):
        view.inverse_dynamics(np.zeros(5), np.zeros(5), np.zeros(6))
    with pytest.raises(InvalidInput, match=r"tau must be finite"):
        view.forward_dynamics(np.zeros(5), np.zeros(5), [0, 0, np.inf, 0, 0])
    singular = r"phi2 = 1\.5707963267948966 rad \(sample 0\) is at or beyond the parallel pair's singularity .*89\.9°"
    with pytest.raises(SingularConfiguration, match=singular):
        view.gravity([0.5, math.pi / 2, 0.5, 0.0, 0.0])
    with pytest.raises(SingularConfiguration, match=r"phi2 = -1\.6 rad"):
        view.coriolis_matrix([0.5, -1.6, 0.5, 0.0, 0.0], np.zeros(5))


def test_with_massless_nuts_the_serial_chain_is_exact_on_the_closed_loop_plant():
    """SPEC §2: without nut/block mass the equivalent serial chain *is* the machine, so computed
    torque on it tracks the closed-loop plant exactly (measured ~6e-10 over 0.5 s of the saddle)."""
    params = REFERENCE.replace(nut_block_mass=0.0)
    serial = hybrid5dof.load(params)
    run = hybrid5dof.simulate(serial, trajectory.saddle(params), ComputedTorque(serial), closed_loop=True,
                              duration=0.5)
    assert np.abs(run.q - run.q_ref).max() < 1e-7
