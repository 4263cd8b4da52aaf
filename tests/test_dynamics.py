"""Serial-model dynamics: physical identities, friction, energies, batches, validation, input checks."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from conftest import any_q, any_v, in_limit_q
from hypothesis import given

import hybrid5dof
from hybrid5dof import dynamics
from hybrid5dof.dh import chain_transforms
from hybrid5dof.dynamics import JointFriction
from hybrid5dof.errors import InvalidInput, InvalidParameters, SimulationDiverged
from hybrid5dof.machines.hybrid5dof.dh_table import hybrid_dh_table
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

LOSSY = REFERENCE.replace(
    rotor_inertia=(2.0, 0.35, 1.5, 0.08, 0.05),
    viscous_friction=(40.0, 6.0, 30.0, 1.2, 0.8),
    coulomb_friction=(25.0, 4.0, 20.0, 0.9, 0.6),
)
ZERO_TENSOR = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


@pytest.fixture(scope="module")
def lossy_robot() -> hybrid5dof.Robot:
    return hybrid5dof.load(LOSSY)


# -- physical identities ----------------------------------------------------------------------
@given(q=any_q())
def test_mass_matrix_symmetric_positive_definite_and_carries_121_5_kg(robot, q) -> None:
    M = robot.mass_matrix(q)
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M)[0] > 1e-3
    assert M[0, 0] == pytest.approx(121.5, rel=1e-12)  # SPEC §3: every link moves with φ1


@given(q=any_q(), v=any_v())
def test_mdot_minus_2c_is_skew_symmetric(robot, q, v) -> None:
    h = 1e-6
    M_dot = (robot.mass_matrix(q + h * v) - robot.mass_matrix(q - h * v)) / (2 * h)
    N = M_dot - 2.0 * robot.coriolis_matrix(q, v)
    assert np.max(np.abs(N + N.T)) <= 1e-6 * max(1.0, np.max(np.abs(M_dot)))


@given(q=any_q(), v=any_v(), a=any_v(scale=10.0))
def test_aba_inverts_rnea_with_and_without_friction(robot, lossy_robot, q, v, a) -> None:
    for r in (robot, lossy_robot):
        np.testing.assert_allclose(r.forward_dynamics(q, v, r.inverse_dynamics(q, v, a)), a, rtol=0, atol=1e-8)


@given(q=any_q(), v=any_v())
def test_nonlinear_effects_and_gravity_are_rnea_special_cases(lossy_robot, q, v) -> None:
    zero = np.zeros(5)
    np.testing.assert_allclose(lossy_robot.nonlinear_effects(q, v), lossy_robot.inverse_dynamics(q, v, zero), atol=1e-9)
    np.testing.assert_allclose(lossy_robot.gravity(q), lossy_robot.inverse_dynamics(q, zero, zero), atol=1e-9)
    M = lossy_robot.mass_matrix(q)
    a = np.linspace(-1.0, 1.0, 5)
    np.testing.assert_allclose(
        lossy_robot.inverse_dynamics(q, v, a), M @ a + lossy_robot.nonlinear_effects(q, v), rtol=1e-10, atol=1e-8
    )


@given(q=any_q(), v=any_v())
def test_friction_is_viscous_plus_tanh_coulomb(lossy_robot, q, v) -> None:
    """τ_ID − τ_ID(no friction) = b v + F_c tanh(v / v_s), with SPEC-free hand numbers."""
    frictionless = hybrid5dof.Robot(lossy_robot.model, "tool")  # generic robot: no friction unless given
    a = np.full(5, 0.3)
    b, fc, vs = np.array(LOSSY.viscous_friction), np.array(LOSSY.coulomb_friction), 1e-2
    expected = b * v + fc * np.tanh(v / vs)
    np.testing.assert_allclose(
        lossy_robot.inverse_dynamics(q, v, a) - frictionless.inverse_dynamics(q, v, a), expected, atol=1e-9
    )
    np.testing.assert_allclose(lossy_robot.friction_torque(v), expected, atol=1e-12)


def test_generic_robot_friction_is_zero_until_given(robot) -> None:
    generic = hybrid5dof.Robot(robot.model.copy(), "tool")
    q, v, a = np.zeros(5), np.array([0.1, -0.2, 0.3, 0.4, -0.5]), np.zeros(5)
    assert generic.friction.is_zero
    base = generic.inverse_dynamics(q, v, a)
    generic.friction = JointFriction(np.full(5, 2.0), np.full(5, 1.0), velocity_scale=0.1)
    np.testing.assert_allclose(generic.inverse_dynamics(q, v, a) - base, 2.0 * v + np.tanh(v / 0.1), atol=1e-12)
    with pytest.raises(InvalidInput, match="JointFriction over 5 joints"):
        generic.friction = JointFriction(np.zeros(3), np.zeros(3))
    with pytest.raises(InvalidParameters, match="viscous friction entries must be ≥ 0"):
        JointFriction(np.array([1.0, -1.0]), np.zeros(2))
    with pytest.raises(InvalidParameters, match="velocity scale must be a finite number > 0"):
        JointFriction(np.zeros(2), np.zeros(2), velocity_scale=0.0)


# -- energies ---------------------------------------------------------------------------------
@given(q=any_q())
def test_potential_energy_is_sum_of_m_g_z_of_the_dh_coms(robot, params, q) -> None:
    """Zero of V: every COM at z0 = 0. COM heights from the plain-numpy DH chain."""
    frames = chain_transforms(hybrid_dh_table(params), q)
    expected = 0.0
    for i in range(1, 6):
        mass, com, _ = params.link(i)
        expected += mass * params.gravity * (frames[i - 1] @ np.append(com, 1.0))[2]
    assert robot.potential_energy(q) == pytest.approx(expected, rel=1e-10, abs=1e-9)


@given(q=any_q(), v=any_v())
def test_kinetic_energy_is_half_vt_m_v_with_rotor_inertia(lossy_robot, q, v) -> None:
    from hybrid5dof.machines.hybrid5dof.newton_euler import hybrid_newton_euler

    M = hybrid_newton_euler(LOSSY).mass_matrix(q)  # independent M, armature on the diagonal
    assert lossy_robot.kinetic_energy(q, v) == pytest.approx(0.5 * v @ M @ v, rel=1e-10, abs=1e-12)


@given(q=in_limit_q(), v=any_v(), tau=any_v(scale=200.0))
def test_power_balance_along_forward_dynamics(lossy_robot, q, v, tau) -> None:
    """d(T + V)/dt = q̇ᵀ (τ − τ_f(q̇)) at any state, with q̈ = ABA(τ); dE/dt by central differences."""
    a = lossy_robot.forward_dynamics(q, v, tau)
    h = 1e-4

    def energy(s: float) -> float:
        qs, vs = q + s * v + 0.5 * s * s * a, v + s * a
        return lossy_robot.kinetic_energy(qs, vs) + lossy_robot.potential_energy(qs)

    # Fourth-order central difference: truncation ~h⁴, round-off ~1e-16·|E|/h.
    dE_dt = (energy(-2 * h) - 8 * energy(-h) + 8 * energy(h) - energy(2 * h)) / (12 * h)
    friction = lossy_robot.friction_torque(v)
    power = v @ (tau - friction)
    # The error is relative to the gross power flows and the energy level, not to their (possibly small) sum.
    gross = 1.0 + np.abs(v) @ (np.abs(tau) + np.abs(friction) + np.abs(lossy_robot.gravity(q))) + abs(energy(0.0))
    assert abs(dE_dt - power) <= 1e-7 * gross


def test_energy_is_conserved_in_a_short_free_motion(robot) -> None:
    """No effort, no friction: RK4 with 1 ms steps keeps T + V constant over 0.2 s."""
    q, v = np.array([0.5, 0.2, 0.6, 0.3, -0.4]), np.array([0.2, -0.5, 0.1, 1.0, 2.0])
    tau = np.zeros(5)

    def f(state: np.ndarray) -> np.ndarray:
        return np.concatenate([state[5:], robot.forward_dynamics(state[:5], state[5:], tau)])

    state = np.concatenate([q, v])
    e0 = robot.kinetic_energy(q, v) + robot.potential_energy(q)
    dt = 1e-3
    for _ in range(200):
        k1 = f(state)
        k2 = f(state + 0.5 * dt * k1)
        k3 = f(state + 0.5 * dt * k2)
        k4 = f(state + dt * k3)
        state = state + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    e1 = robot.kinetic_energy(state[:5], state[5:]) + robot.potential_energy(state[:5])
    assert abs(e1 - e0) < 1e-8 * max(1.0, abs(e0))
    assert not np.allclose(state[:5], q)  # it did move


# -- batched forms ----------------------------------------------------------------------------
def test_batched_forms_equal_per_state_calls(lossy_robot) -> None:
    rng = np.random.default_rng(7)
    Q, V, A = rng.uniform(-1, 1, (20, 5)), rng.uniform(-2, 2, (20, 5)), rng.uniform(-3, 3, (20, 5))
    r = lossy_robot
    TAU = dynamics.inverse_dynamics_batch(r, Q, V, A)
    cases = [
        (TAU, [r.inverse_dynamics(*s) for s in zip(Q, V, A, strict=True)]),
        (dynamics.forward_dynamics_batch(r, Q, V, TAU), A),
        (dynamics.mass_matrix_batch(r, Q), [r.mass_matrix(q) for q in Q]),
        (dynamics.coriolis_matrix_batch(r, Q, V), [r.coriolis_matrix(q, v) for q, v in zip(Q, V, strict=True)]),
        (dynamics.gravity_batch(r, Q), [r.gravity(q) for q in Q]),
        (dynamics.nonlinear_effects_batch(r, Q, V), [r.nonlinear_effects(q, v) for q, v in zip(Q, V, strict=True)]),
        (dynamics.kinetic_energy_batch(r, Q, V), [r.kinetic_energy(q, v) for q, v in zip(Q, V, strict=True)]),
        (dynamics.potential_energy_batch(r, Q), [r.potential_energy(q) for q in Q]),
    ]
    for batch, single in cases:
        np.testing.assert_allclose(batch, np.array(single), rtol=1e-12, atol=1e-9)
    assert dynamics.gravity_batch(r, Q[0]).shape == (5,)  # one state in, one state out
    assert dynamics.kinetic_energy_batch(r, Q, V).shape == (20,)


def test_batched_forms_check_their_inputs_once(robot) -> None:
    Q = np.zeros((4, 5))
    with pytest.raises(InvalidInput, match=r"same number of states N.*'Q': 4.*'V': 3"):
        dynamics.inverse_dynamics_batch(robot, Q, np.zeros((3, 5)), np.zeros((4, 5)))
    with pytest.raises(InvalidInput, match="every input as one state or every input as an"):
        dynamics.inverse_dynamics_batch(robot, Q, np.zeros(5), np.zeros((4, 5)))
    bad = Q.copy()
    bad[2, 3] = np.nan
    with pytest.raises(InvalidInput, match=r"Q must be finite; entry \(2, 3\)"):
        dynamics.mass_matrix_batch(robot, bad)
    with pytest.raises(InvalidInput, match=r"V must have shape \(5,\) or \(N, 5\), got shape \(4, 6\)"):
        dynamics.kinetic_energy_batch(robot, Q, np.zeros((4, 6)))


# -- per-state input checks -------------------------------------------------------------------
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("argument", [0, 1, 2])
def test_non_finite_inputs_are_refused(robot, bad, argument) -> None:
    args = [np.zeros(5), np.zeros(5), np.zeros(5)]
    args[argument][argument + 1] = bad
    name = ["q", "v", "a"][argument]
    with pytest.raises(InvalidInput, match=rf"{name} must be finite; entry \({argument + 1},\)"):
        robot.inverse_dynamics(*args)
    with pytest.raises(InvalidInput, match=rf"{['q', 'v', 'tau'][argument]} must be finite"):
        robot.forward_dynamics(*args)
    if argument < 2:
        with pytest.raises(InvalidInput, match=rf"{name} must be finite"):
            robot.kinetic_energy(args[0], args[1])
        with pytest.raises(InvalidInput, match=rf"{name} must be finite"):
            robot.coriolis_matrix(args[0], args[1])
    if argument == 0:
        for method in (robot.mass_matrix, robot.gravity, robot.potential_energy):
            with pytest.raises(InvalidInput, match="q must be finite"):
                method(args[0])


def test_shapes_and_types_are_checked_and_lists_accepted(robot) -> None:
    with pytest.raises(InvalidInput, match=r"q must have shape \(5,\), got shape \(4,\)"):
        robot.mass_matrix(np.zeros(4))
    with pytest.raises(InvalidInput, match=r"v must have shape \(5,\), got shape \(5, 1\)"):
        robot.inverse_dynamics(np.zeros(5), np.zeros((5, 1)), np.zeros(5))
    with pytest.raises(InvalidInput, match="tau must be numeric"):
        robot.forward_dynamics(np.zeros(5), np.zeros(5), ["a", 1, 2, 3, 4])
    q = [0.1, 0.2, 0.3, 0.4, 0.5]
    np.testing.assert_array_equal(robot.gravity(q), robot.gravity(np.array(q)))
    np.testing.assert_array_equal(robot.gravity(np.array(q, dtype=np.float32)).shape, (5,))


# -- validation of parameter sets -------------------------------------------------------------
def _with_link(index: int, mass: float, inertia=ZERO_TENSOR, **changes):
    masses = list(REFERENCE.link_masses)
    inertias = list(REFERENCE.link_inertias)
    masses[index - 1], inertias[index - 1] = mass, inertia
    return REFERENCE.replace(link_masses=tuple(masses), link_inertias=tuple(inertias), **changes)


def test_params_refuse_negative_mass_and_unphysical_inertia() -> None:
    with pytest.raises(InvalidParameters, match=r"link 5: mass must be ≥ 0 kg, got -1.0"):
        _with_link(5, -1.0, REFERENCE.link_inertias[4])
    with pytest.raises(InvalidParameters, match="link 4: inertia tensor is not positive semi-definite"):
        _with_link(4, 8.0, ((-0.1, 0.0, 0.0), (0.0, 0.1, 0.0), (0.0, 0.0, 0.1)))
    with pytest.raises(InvalidParameters, match=r"link 4: .*violate the triangle inequality"):
        _with_link(4, 8.0, ((0.01, 0.0, 0.0), (0.0, 0.01, 0.0), (0.0, 0.0, 0.1)))
    with pytest.raises(InvalidParameters, match="link 3: a massless body cannot have rotational inertia"):
        _with_link(3, 0.0, REFERENCE.link_inertias[2])


def test_load_refuses_a_singular_mass_matrix_and_names_the_joint() -> None:
    with pytest.raises(InvalidParameters, match=r"joint 'phi5' .*singular mass matrix"):
        hybrid5dof.load(_with_link(5, 0.0))
    massless_ram = REFERENCE.replace(
        link_masses=(0.0, 83.025, 0.0, 0.0, 0.0),
        link_inertias=(ZERO_TENSOR, REFERENCE.link_inertias[1], ZERO_TENSOR, ZERO_TENSOR, ZERO_TENSOR),
    )
    with pytest.raises(InvalidParameters, match=r"joint 'phi3' .*singular mass matrix"):
        hybrid5dof.load(massless_ram)
    # A rotor inertia gives the joint something to accelerate: then the set is usable.
    rescued = hybrid5dof.load(_with_link(5, 0.0, rotor_inertia=(0.0, 0.0, 0.0, 0.0, 0.01)))
    assert np.all(np.isfinite(rescued.forward_dynamics(np.zeros(5), np.zeros(5), np.ones(5))))


def test_load_rechecks_a_tampered_parameter_set() -> None:
    """A frozen Params mutated behind its back (negative mass) is caught by load() too."""
    tampered = _with_link(5, 9.12, REFERENCE.link_inertias[4])
    object.__setattr__(tampered, "link_masses", (*REFERENCE.link_masses[:4], -9.12))
    with pytest.raises(InvalidParameters, match=r"mass must be ≥ 0 kg, got -9.12"):
        hybrid5dof.load(tampered)


def test_why_validation_matters_pinocchio_gives_nan_or_garbage(robot) -> None:
    """Pinocchio never validates: a zero-inertia leaf gives NaN, a negative mass an indefinite M."""
    q, v = np.array([0.3, 0.2, 0.5, 0.4, -0.7]), np.array([0.1, -0.3, 0.2, 0.5, 1.0])
    massless = robot.model.copy()
    massless.inertias[5] = pin.Inertia.Zero()
    assert not np.all(np.isfinite(pin.aba(massless, massless.createData(), q, v, np.ones(5))))
    negative = robot.model.copy()
    leaf = robot.model.inertias[5]
    negative.inertias[5] = pin.Inertia(-leaf.mass, leaf.lever, leaf.inertia)
    M = pin.crba(negative, negative.createData(), q)
    assert np.linalg.eigvalsh(M)[0] < 0.0  # "negative kinetic energy" for some velocity
    with pytest.raises(InvalidParameters, match=r"body of joint 'phi5': mass must be ≥ 0"):
        dynamics.check_model_inertias(negative)
    with pytest.raises(InvalidParameters, match=r"joint 'phi5' .*singular mass matrix"):
        dynamics.check_mass_matrix(hybrid5dof.Robot(massless, "tool"))
    assert math.isfinite(robot.kinetic_energy(q, v))


def test_overflowing_states_raise_instead_of_returning_nan(robot) -> None:
    """Finite but huge velocities overflow the bias forces (~v²): ABA returned NaN silently."""
    q = np.array([0.5, 0.3, 0.6, 0.4, -0.2])
    with pytest.raises(SimulationDiverged, match=r"forward dynamics is not finite .* at q=\[0.5, 0.3"):
        robot.forward_dynamics(q, np.full(5, 1e200), np.zeros(5))
    with pytest.raises(SimulationDiverged, match=r"inverse dynamics is not finite"):
        robot.inverse_dynamics(q, np.full(5, 1e160), np.zeros(5))
