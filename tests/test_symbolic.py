"""The symbolic model (sympy) against Pinocchio, the numpy Newton–Euler oracle, SPEC §4 and the report."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import any_q, any_v
from hypothesis import given, settings
from report_jacobian import report_jee

import hybrid5dof
from hybrid5dof import InvalidInput
from hybrid5dof.machines.hybrid5dof import symbolic
from hybrid5dof.machines.hybrid5dof.newton_euler import hybrid_newton_euler
from hybrid5dof.machines.hybrid5dof.parallel import to_actuators

pytest.importorskip("sympy")


def _random_params(seed: int) -> hybrid5dof.Params:
    """A valid parameter set far from the reference: every link scaled and shifted, a massive link 1."""
    rng = np.random.default_rng(seed)
    ref = hybrid5dof.REFERENCE
    masses, coms, inertias = [], [], []
    for i in range(5):
        mass, com, inertia = ref.link(i + 1)
        if i == 0:  # the reference carriage is massless: give it a body so its terms are tested too
            mass, inertia = 7.5, np.diag([0.11, 0.09, 0.13])
        scale = rng.uniform(0.7, 1.3)
        rotation = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        masses.append(mass * scale)
        coms.append(tuple(com + rng.uniform(-0.05, 0.05, 3)))
        inertias.append(tuple(map(tuple, scale * rotation @ inertia @ rotation.T)))
    return ref.replace(
        link_masses=tuple(masses), link_coms=tuple(coms), link_inertias=tuple(inertias),
        L0=float(rng.uniform(0.9, 1.3)), L1=float(rng.uniform(0.3, 0.6)), gravity=float(rng.uniform(9.0, 10.0)),
        rotor_inertia=tuple(rng.uniform(0.0, 0.5, 5)), nut_block_mass=float(rng.uniform(1.0, 4.0)),
        block_mass_fraction=float(rng.uniform(0.1, 0.9)),
    )


PARAMS = [hybrid5dof.REFERENCE, _random_params(1), _random_params(2)]


@pytest.fixture(scope="module")
def robots() -> list[hybrid5dof.Robot]:
    return [hybrid5dof.load(p) for p in PARAMS]


@pytest.fixture(scope="module")
def loops() -> list[object]:
    return [hybrid5dof.load_closed_loop(p).serial_model() for p in PARAMS]


def _close(a: np.ndarray, b: np.ndarray, rel: float = 1e-10) -> bool:
    return bool(np.abs(a - b).max() <= rel * (1.0 + np.abs(b).max()))


@settings(max_examples=12)
@given(any_q(2.0), any_v())
def test_dynamics_equal_pinocchio_for_random_params(robots, q, v):
    for params, robot in zip(PARAMS, robots, strict=True):
        assert _close(symbolic.mass_matrix(q, params), robot.mass_matrix(q))
        assert _close(symbolic.coriolis_matrix(q, v, params), robot.coriolis_matrix(q, v))
        assert _close(symbolic.gravity(q, params), robot.gravity(q))


@settings(max_examples=12)
@given(any_q(2.0), any_v(), any_v())
def test_recursion_equals_the_numpy_newton_euler_oracle(q, v, a):
    for params in PARAMS:
        oracle = hybrid_newton_euler(params, with_rotor_and_friction=True)
        assert _close(symbolic.inverse_dynamics(q, v, a, params), oracle.torques(q, v, a, with_friction=False))


@settings(max_examples=12)
@given(any_q(2.0), any_v())
def test_christoffel_c_makes_mdot_minus_2c_skew(q, v):
    """Ṁ − 2C is skew-symmetric (Ṁ by central differences along v): an identity, no other model."""
    params = PARAMS[1]
    h = 1e-6
    m_dot = (symbolic.mass_matrix(q + h * v, params) - symbolic.mass_matrix(q - h * v, params)) / (2 * h)
    n = m_dot - 2.0 * symbolic.coriolis_matrix(q, v, params)
    assert np.abs(n + n.T).max() < 1e-6 * (1.0 + np.abs(m_dot).max())


@settings(max_examples=12)
@given(any_q(2.0))
def test_kinematics_equal_pinocchio(robots, q):
    for params, robot in zip(PARAMS, robots, strict=True):
        assert _close(symbolic.forward_kinematics(q, params), robot.fk(q).homogeneous, 1e-12)
        assert _close(symbolic.jacobian(q, params, "tool"), robot.jacobian(q, "local"), 1e-12)
        assert _close(symbolic.jacobian(q, params, "base"), robot.jacobian(q, "local_world_aligned"), 1e-12)


@settings(max_examples=12)
@given(any_q(2.0))
def test_kinematics_equal_spec_section_4_and_the_report(q):
    """SPEC §4's hand-derived R, p and J0; the report's printed Jee with its cos φ3 typo fixed."""
    p = hybrid5dof.REFERENCE
    psi, s5, c5, r = q[1] + q[3], np.sin(q[4]), np.cos(q[4]), np.sqrt(0.5)
    sp_, cp_ = np.sin(psi), np.cos(psi)
    R = np.array([[-r * s5 * cp_ - c5 * sp_, r * s5 * sp_ - (c5 + 1) / 2 * cp_, r * s5 * sp_ - (c5 - 1) / 2 * cp_],
                  [r * s5 * sp_ - c5 * cp_, r * s5 * cp_ + (c5 + 1) / 2 * sp_, r * s5 * cp_ + (c5 - 1) / 2 * sp_],
                  [-r * s5, (1 - c5) / 2, -(1 + c5) / 2]])
    position = [-p.L1 * np.sin(q[1]), -q[0] - p.L1 * np.cos(q[1]), -q[2] - p.L0]
    T = symbolic.forward_kinematics(q)
    assert np.allclose(T[:3, :3], R, atol=1e-12) and np.allclose(T[:3, 3], position, atol=1e-12)
    J0 = np.array([[0, -p.L1 * np.cos(q[1]), 0, 0, 0], [-1, p.L1 * np.sin(q[1]), 0, 0, 0], [0, 0, -1, 0, 0],
                   [0, 0, 0, 0, r * np.cos(psi)], [0, 0, 0, 0, -r * np.sin(psi)], [0, -1, 0, -1, -r]])
    assert np.allclose(symbolic.jacobian(q, frame="base"), J0, atol=1e-12)
    assert np.allclose(symbolic.jacobian(q), report_jee(q, fix_typo=True), atol=1e-12)


def test_mass_on_phi1_is_the_moving_mass_plus_its_rotor():
    """SPEC §3: M[0, 0] = 121.5 kg (+ the rotor), at any configuration."""
    params = hybrid5dof.REFERENCE.replace(rotor_inertia=(0.7, 0, 0, 0, 0))
    for q in ([0, 0, 0, 0, 0], [1.2, -0.6, 0.9, 2.0, -1.0]):
        assert symbolic.mass_matrix(q, params)[0, 0] == pytest.approx(121.5 + 0.7, abs=1e-9)


@settings(max_examples=12)
@given(any_q(1.2), any_v())
def test_closed_loop_model_equals_the_pinocchio_tree_in_serial_coordinates(loops, q, v):
    for params, loop in zip(PARAMS, loops, strict=True):
        assert _close(symbolic.closed_loop_mass_matrix(q, params), loop.mass_matrix(q))
        assert _close(symbolic.closed_loop_coriolis_matrix(q, v, params), loop.coriolis_matrix(q, v))
        assert _close(symbolic.closed_loop_gravity(q, params), loop.gravity(q))


def test_massless_nuts_without_screw_rotors_make_the_closed_loop_the_serial_chain():
    """SPEC §3: nut_block_mass = 0 (and no φ1/φ2 rotors) makes both models equal."""
    params = PARAMS[1].replace(nut_block_mass=0.0, rotor_inertia=(0.0, 0.0, 0.3, 0.2, 0.1))
    q, v = np.array([0.4, 0.5, 0.3, -1.0, 2.0]), np.array([0.3, -1.0, 0.2, 0.5, 1.5])
    assert np.allclose(symbolic.closed_loop_mass_matrix(q, params), symbolic.mass_matrix(q, params), atol=1e-13)
    assert np.allclose(symbolic.closed_loop_coriolis_matrix(q, v, params), symbolic.coriolis_matrix(q, v, params),
                       atol=1e-13)


def test_nut_positions_equal_the_parallel_map():
    q = np.array([0.7, 0.4, 0.1, 0.0, 0.0])
    assert np.allclose(symbolic.nut_positions(q, PARAMS[2]), to_actuators(q[0], q[1], PARAMS[2]), atol=1e-14)


def test_bad_input_is_refused():
    with pytest.raises(InvalidInput, match="q"):
        symbolic.mass_matrix([0.0, 0.0, np.nan, 0.0, 0.0])
    with pytest.raises(InvalidInput, match="frame"):
        symbolic.jacobian(np.zeros(5), frame="world")


def test_short_import_path_reexports_the_evaluators():
    import hybrid5dof.symbolic as short

    q = np.array([0.2, 0.1, 0.3, -0.4, 0.5])
    assert np.array_equal(short.mass_matrix(q), symbolic.mass_matrix(q))
    assert set(short.__all__) == set(symbolic.__all__)
