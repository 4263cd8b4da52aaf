"""The planar five-bar (issue 11.3) against a hand derivation written here, physics and its spec.

The reference dynamics is d'Alembert/Lagrange on closed-form kinematics written in this file from
the issue's numbers only: B_i = A_i + l_p (cos θi, sin θi), P the circle intersection above B1B2
(its derivatives by sympy), the rods' COMs at their midpoints, the point mass at P, rod inertia
m(3r² + l²)/12 about y. For rigid bodies in a plane, τ = Σ J_cᵀ m (c̈ + g e_z) + Σ J_ψᵀ I ψ̈ is
Lagrange's equation of L = Σ ½ m |ċ|² + ½ I ψ̇² − m g c_z.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import hybrid5dof
from hybrid5dof import InvalidInput, InvalidParameters, SingularConfiguration
from hybrid5dof.machines.five_bar import URDF_PATH, FiveBarParams, load_five_bar, render_urdf

# -- the issue's numbers, transcribed (not read from FiveBarParams) ------------------------------
A = 0.1  # half base width [m]
LP, LD, R = 0.25, 0.35, 0.01  # proximal, distal length, rod radius [m]
MP, MD, MT = 1.0, 0.8, 0.5  # proximal, distal, tip mass [kg]
G0 = 9.81


def _tip_kinematics():
    """P(θ), ∂P/∂θ (2×2) and ∂²P/∂θ² (2×2×2) of the tip, (x, z) [m], derived here with sympy."""
    t1, t2 = sp.symbols("t1 t2", real=True)
    b1 = sp.Matrix([-A + LP * sp.cos(t1), LP * sp.sin(t1)])
    b2 = sp.Matrix([A + LP * sp.cos(t2), LP * sp.sin(t2)])
    d = b2 - b1
    dist = sp.sqrt(d.dot(d))
    h = sp.sqrt(LD**2 - dist**2 / 4)
    p = (b1 + b2) / 2 + h * sp.Matrix([-d[1], d[0]]) / dist  # +90° from +x towards +z: above B1B2
    jac = p.jacobian([t1, t2])
    hess = [jac[:, k].jacobian([t1, t2]) for k in range(2)]  # hess[k][i, j] = ∂²P_i / ∂θ_k ∂θ_j
    return (sp.lambdify((t1, t2), p, "numpy", cse=True), sp.lambdify((t1, t2), jac, "numpy", cse=True),
            sp.lambdify((t1, t2), hess, "numpy", cse=True))


_P, _JP, _HP = _tip_kinematics()


def HAND_P(t1, t2):
    return np.asarray(_P(t1, t2), dtype=float)


def _bodies(q, v, a):
    """Per body: (mass, inertia about y, COM (2,), J_c (2×2), c̈ (2,), J_ψ (2,), ψ̈) at θ, θ̇, θ̈."""
    p, jp = HAND_P(*q).ravel(), np.asarray(_JP(*q), dtype=float)
    hp = np.asarray(_HP(*q), dtype=float)
    p_ddot = jp @ a + np.einsum("kij,k,j->i", hp, v, v)
    rods = []
    for i, x in ((0, -A), (1, A)):
        e, n = np.array([math.cos(q[i]), math.sin(q[i])]), np.array([-math.sin(q[i]), math.cos(q[i])])
        jb = np.zeros((2, 2))
        jb[:, i] = LP * n
        b_ddot = LP * (n * a[i] - e * v[i] ** 2)
        i_prox, i_dist = MP * (3 * R**2 + LP**2) / 12, MD * (3 * R**2 + LD**2) / 12
        unit = np.zeros(2)
        unit[i] = 1.0
        rods.append((MP, i_prox, np.array([x, 0.0]) + LP * e / 2, jb / 2, b_ddot / 2, unit, a[i]))
        r, jr, r_ddot = p - (np.array([x, 0.0]) + LP * e), jp - jb, p_ddot - b_ddot
        # ψ = angle of r: ψ̇ = (r × ṙ)/|r|², and ψ̈ = (r × r̈)/|r|² since |r| = l_d is constant
        j_psi = (r[0] * jr[1] - r[1] * jr[0]) / LD**2
        psi_ddot = (r[0] * r_ddot[1] - r[1] * r_ddot[0]) / LD**2
        com = np.array([x, 0.0]) + LP * e + r / 2
        rods.append((MD, i_dist, com, (jb + jp) / 2, (b_ddot + p_ddot) / 2, j_psi, psi_ddot))
    rods.append((MT, 0.0, p, jp, p_ddot, np.zeros(2), 0.0))
    return rods


def hand_tau(q, v, a):
    """d'Alembert (= Lagrange): τ = Σ J_cᵀ m (c̈ + g e_z) + J_ψ I ψ̈."""
    return sum(jc.T @ (m * (c_ddot + [0.0, G0])) + j_psi * inertia * psi_ddot
               for m, inertia, _, jc, c_ddot, j_psi, psi_ddot in _bodies(q, v, a))


def HAND_M(t1, t2):
    return sum(m * jc.T @ jc + inertia * np.outer(j_psi, j_psi)
               for m, inertia, _, jc, _, j_psi, _ in _bodies(np.array([t1, t2]), np.zeros(2), np.zeros(2)))


def HAND_ENERGY(t1, t2, w1, w2):
    """Kinetic + potential energy [J]: Σ ½ m |J_c θ̇|² + ½ I (J_ψ θ̇)² + m g c_z."""
    v = np.array([w1, w2])
    return sum(0.5 * m * (jc @ v) @ (jc @ v) + 0.5 * inertia * (j_psi @ v) ** 2 + m * G0 * com[1]
               for m, inertia, com, jc, _, j_psi, _ in _bodies(np.array([t1, t2]), v, np.zeros(2)))


@pytest.fixture(scope="module")
def bar():
    return hybrid5dof.load_closed_loop("five_bar")


def near_reference():
    """θ within ±20° of (120°, 60°): far from both singularities."""
    return st.tuples(st.floats(math.radians(100), math.radians(140)), st.floats(math.radians(40), math.radians(80))
                     ).map(np.array)


def small(n=2, scale=2.0):
    return st.tuples(*(st.floats(-scale, scale) for _ in range(n))).map(np.array)


def test_tip_is_where_the_issue_puts_it(bar):
    """θ = (120°, 60°): P = (0, 0, 0.4846) m, read from Pinocchio's frames on both legs."""
    q_tree = bar.tree_configuration(np.radians([120.0, 60.0]))
    data = bar.model.createData()
    pin.framesForwardKinematics(bar.model, data, q_tree)
    for frame in ("p_1", "p_2"):
        np.testing.assert_allclose(data.oMf[bar.model.getFrameId(frame)].translation, [0.0, 0.0, 0.4846], atol=5e-5)
    np.testing.assert_allclose(HAND_P(*np.radians([120.0, 60.0])).ravel(), [0.0, 0.4846], atol=5e-5)
    assert bar.closure_residual(q_tree).position[0] < 1e-15


@given(q=near_reference(), v=small(), a=small(scale=5.0))
@settings(max_examples=40)
def test_inverse_dynamics_matches_the_hand_derivation(bar, q, v, a):
    """[τ1, τ2] at the actuated joints, positive along increasing θ (the hand model's sign)."""
    np.testing.assert_allclose(bar.inverse_dynamics(q, v, a), hand_tau(q, v, a), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(bar.mass_matrix(q), HAND_M(*q), rtol=1e-10, atol=1e-12)


@given(q=near_reference(), v=small(), tau=small(scale=5.0))
@settings(max_examples=40)
def test_forward_dynamics_solves_the_hand_equations_and_inverts_inverse_dynamics(bar, q, v, tau):
    a = bar.forward_dynamics(q, v, tau)
    # the hand model's M a + h = τ, h = τ_hand(q, v, 0)
    expected = np.linalg.solve(HAND_M(*q), tau - hand_tau(q, v, np.zeros(2)))
    np.testing.assert_allclose(a, expected, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(bar.inverse_dynamics(q, v, a), tau, rtol=1e-10, atol=1e-10)


def test_holding_torques_by_hand_statics(bar):
    """At rest the torques are the hand model's gravity terms; both motors push against the fall."""
    q = np.radians([120.0, 60.0])
    tau = bar.inverse_dynamics(q, np.zeros(2), np.zeros(2))
    np.testing.assert_allclose(tau, hand_tau(q, np.zeros(2), np.zeros(2)), rtol=1e-10)
    np.testing.assert_allclose(bar.gravity(q), tau, rtol=1e-12)
    assert tau[0] < 0.0 < tau[1]  # link 1 leans left (falls towards larger θ1), link 2 right


def test_tree_level_forward_dynamics_agrees_with_the_reduced_one(bar):
    q, v, tau = np.radians([115.0, 70.0]), np.array([0.4, -0.7]), np.array([1.5, -2.0])
    q_tree, v_tree, _ = bar.tree_state(q, v, np.zeros(2))
    a = bar.forward_dynamics(q, v, tau)
    a_tree = bar.tree_forward_dynamics(q_tree, v_tree, tau)
    np.testing.assert_allclose(a_tree[[0, 2]], a, rtol=1e-8, atol=1e-8)
    _, _, a_tree_expected = bar.tree_state(q, v, a)
    np.testing.assert_allclose(a_tree, a_tree_expected, rtol=1e-8, atol=1e-8)


def test_unactuated_motion_conserves_the_hand_energy(bar):
    """τ = 0, gravity: RK4 on the reduced dynamics, dt = 1 ms, 0.2 s (it falls ~45° and passes near the
    serial singularity soon after); energy by the hand formula."""
    q, v, dt = np.radians([120.0, 60.0]), np.array([1.0, 0.5]), 1e-3

    def rate(x, y):
        return y, bar.forward_dynamics(x, y, np.zeros(2))

    e0 = float(HAND_ENERGY(*q, *v))
    assert bar.kinetic_energy(q, v) + bar.potential_energy(q) == pytest.approx(e0, rel=1e-12)
    drift, start = 0.0, q.copy()
    for _ in range(200):
        k1 = rate(q, v)
        k2 = rate(q + dt / 2 * k1[0], v + dt / 2 * k1[1])
        k3 = rate(q + dt / 2 * k2[0], v + dt / 2 * k2[1])
        k4 = rate(q + dt * k3[0], v + dt * k3[1])
        q = q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v = v + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        drift = max(drift, abs(float(HAND_ENERGY(*q, *v)) - e0))
    assert np.abs(q - start).max() > 0.1  # it really moved
    kinetic = 0.5 * v @ HAND_M(*q) @ v
    assert kinetic > 0.5  # and exchanged energy (J)
    assert drift < 1e-8 * kinetic


# -- singularity rule, errors --------------------------------------------------------------
def test_distal_links_aligned_is_refused(bar):
    """θ = (180°, 0°): B1B2 = 0.7 m = 2 l_d, the distal links are collinear (no P above the line)."""
    with pytest.raises(SingularConfiguration, match=r"distal links are aligned .*\|B1B2\| = 0\.7 m"):
        bar.inverse_dynamics([math.pi, 0.0], [0, 0], [0, 0])
    assert "distal links are aligned" in bar.machine.leaves_valid_region(np.array([math.pi, 0.0]))
    assert bar.machine.leaves_valid_region(np.radians([120.0, 60.0])) is None
    short = load_five_bar(FiveBarParams(distal_length=0.3))  # 2 l_d = 0.6 m < |B1B2| there
    with pytest.raises(SingularConfiguration, match=r"loop cannot close \(\|B1B2\| = 0\.7 m, closes for .* < 0\.6 m"):
        short.forward_dynamics([math.pi, 0.0], [0, 0], [0, 0])


def test_proximal_aligned_with_distal_is_refused(bar):
    """θ1 = 60° with link 1 straight: P = A1 + 0.6 (cos 60°, sin 60°); θ2 puts B2 0.35 m from P (the
    intersection whose assembly mode is the machine's, picked with the hand model)."""
    p = np.array([-A, 0.0]) + (LP + LD) * np.array([math.cos(math.pi / 3), math.sin(math.pi / 3)])
    a2 = np.array([A, 0.0])
    dist = np.linalg.norm(p - a2)
    base, half = math.atan2(p[1] - a2[1], p[0] - a2[0]), math.acos((LP**2 + dist**2 - LD**2) / (2 * LP * dist))
    q = next(q for q in (np.array([math.pi / 3, base + half]), np.array([math.pi / 3, base - half]))
             if np.allclose(HAND_P(*q).ravel(), p, atol=1e-12))
    with pytest.raises(SingularConfiguration, match=r"proximal link 1 is aligned with distal link 1"):
        bar.inverse_dynamics(q, [0, 0], [0, 0])
    assert np.all(np.isfinite(bar.inverse_dynamics(q + [0.05, 0.0], [0, 0], [0, 0])))


def test_bad_input_gets_clear_errors(bar):
    with pytest.raises(InvalidInput, match=r"q must have shape \(2,\)"):
        bar.inverse_dynamics([0.1, 0.2, 0.3], [0, 0], [0, 0])
    with pytest.raises(InvalidInput, match=r"tau must be finite"):
        bar.forward_dynamics(np.radians([120.0, 60.0]), [0, 0], [np.nan, 0])
    with pytest.raises(InvalidParameters, match=r"link_radius = 10\.0 m .*did you give mm"):
        FiveBarParams(link_radius=10.0)
    with pytest.raises(InvalidParameters, match=r"distal_mass must be > 0, got -0\.8"):
        FiveBarParams(distal_mass=-0.8)
    with pytest.raises(InvalidInput, match=r"unknown closed-loop machine 'six_bar'; valid machines: .*'five_bar'"):
        hybrid5dof.load_closed_loop("six_bar")
    with pytest.raises(InvalidInput, match=r"params must be a FiveBarParams, got Params"):
        load_five_bar(hybrid5dof.REFERENCE)  # type: ignore[arg-type]


# -- the loader and the description -----------------------------------------------------------
def test_load_closed_loop_dispatches_on_name_and_parameters():
    assert hybrid5dof.load_closed_loop().core.name == "hybrid5dof"
    assert hybrid5dof.load_closed_loop("hybrid5dof").core.name == "hybrid5dof"
    heavy = hybrid5dof.load_closed_loop(FiveBarParams(tip_mass=2.0))
    q = np.radians([120.0, 60.0])
    light = load_five_bar(FiveBarParams(tip_mass=0.0))
    # 2 kg more at P: Δτ = Δm g ∂P_z/∂θ (the weight's virtual work), ∂P_z/∂θ by central differences
    eps = 1e-6
    jz = np.array([(HAND_P(*(q + dq))[1, 0] - HAND_P(*(q - dq))[1, 0]) / (2 * eps) for dq in np.eye(2) * eps])
    delta = heavy.gravity(q) - light.gravity(q)
    np.testing.assert_allclose(delta, 2.0 * G0 * jz, rtol=1e-7)


def test_committed_urdf_is_the_render_of_the_reference_parameters():
    assert URDF_PATH.read_text() == render_urdf(), (
        "robot/five_bar.urdf is stale: run `python -m hybrid5dof.machines.five_bar.description`"
    )


def test_urdf_holds_the_issue_numbers():
    """Rod inertias about the COM m(3r² + l²)/12 across, m r²/2 along; leg 1's tip carries the point mass."""
    model = pin.buildModelFromXML(render_urdf())
    assert list(model.names)[1:] == ["theta1", "beta1", "theta2", "beta2"]
    prox = model.inertias[model.getJointId("theta1")]
    assert prox.mass == pytest.approx(MP)
    np.testing.assert_allclose(prox.lever, [LP / 2, 0, 0], atol=1e-15)
    np.testing.assert_allclose(np.diag(prox.inertia), [MP * R**2 / 2] + [MP * (3 * R**2 + LP**2) / 12] * 2, rtol=1e-12)
    distal_1, distal_2 = (model.inertias[model.getJointId(n)] for n in ("beta1", "beta2"))
    assert distal_2.mass == pytest.approx(MD) and distal_1.mass == pytest.approx(MD + MT)
    np.testing.assert_allclose(distal_1.lever[0], (MD * LD / 2 + MT * LD) / (MD + MT), rtol=1e-12)
    # one axis sense for all joints, −y: a positive angle turns +x towards +z
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.array([0.3, 0.0, 0.0, 0.0]))
    b1 = data.oMi[model.getJointId("beta1")].translation
    np.testing.assert_allclose(b1, [-A + LP * math.cos(0.3), 0.0, LP * math.sin(0.3)], atol=1e-15)


def test_the_meshcat_view_draws_the_closed_tree(bar, tmp_path):
    """viewer_robot() + export_html write the page; the drawn tip frame sits at the hand model's P."""
    from hybrid5dof.machines.five_bar import viewer_robot
    from hybrid5dof.viz import RobotScene, export_html

    robot = viewer_robot()
    qs = np.array([bar.tree_configuration(np.radians([120.0 - k, 60.0 + k])) for k in range(3)])
    page = export_html(qs, tmp_path / "five_bar.html", robot=robot, fps=30.0, title="five-bar test")
    assert "five-bar test" in page.read_text()
    scene = RobotScene(robot)
    placements = scene.placements(qs[1])
    np.testing.assert_allclose(placements["tool_frame"][[0, 2], 3], HAND_P(*np.radians([119.0, 61.0])).ravel(),
                               atol=1e-12)


def test_tree_level_integration_keeps_the_loop_closed(bar):
    """The plant's view: RK4 on tree_forward_dynamics (Baumgarte), τ = gravity hold + 0.5 N·m on θ1, 0.3 s."""
    q = np.radians([120.0, 60.0])
    q_tree, v_tree, _ = bar.tree_state(q, np.zeros(2), np.zeros(2))
    tau = bar.gravity(q) + np.array([0.5, 0.0])
    dt, worst = 1e-3, 0.0

    def rate(x, y):
        return y, bar.tree_forward_dynamics(x, y, tau)

    for _ in range(300):
        k1 = rate(q_tree, v_tree)
        k2 = rate(q_tree + dt / 2 * k1[0], v_tree + dt / 2 * k1[1])
        k3 = rate(q_tree + dt / 2 * k2[0], v_tree + dt / 2 * k2[1])
        k4 = rate(q_tree + dt * k3[0], v_tree + dt * k3[1])
        q_tree = q_tree + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v_tree = v_tree + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        worst = max(worst, bar.closure_residual(q_tree).position[0])
    assert worst < 1e-9
    q_end, _ = bar.to_independent(q_tree, v_tree)
    assert abs(q_end[0] - q[0]) > 0.01  # the extra torque really moved it
    assert bar.joint_names == ["theta1", "theta2"]
