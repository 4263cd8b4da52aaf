"""DH tables: transforms by hand, both conventions, the DH-built hybrid robot = URDF model (a third
independent route), URDF export round trip, bad tables refused."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import any_q, any_v, in_limit_q
from hypothesis import given

from hybrid5dof import InvalidParameters, ModelError
from hybrid5dof.dh import DHLink, build_robot, chain_transforms, modified_dh_transform, standard_dh_transform, to_urdf
from hybrid5dof.machines.hybrid5dof.dh_table import hybrid_dh_table
from hybrid5dof.urdf_loader import from_urdf


def _rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _trans(x=0.0, z=0.0):
    T = np.eye(4)
    T[0, 3], T[2, 3] = x, z
    return T


@given(any_v(3.0, 4))
def test_link_transforms_are_the_elementary_products(values):
    alpha, a, theta, d = values
    assert np.allclose(modified_dh_transform(alpha, a, theta, d),
                       _rot_x(alpha) @ _trans(x=a) @ _rot_z(theta) @ _trans(z=d), atol=1e-14)
    assert np.allclose(standard_dh_transform(alpha, a, theta, d),
                       _rot_z(theta) @ _trans(z=d) @ _trans(x=a) @ _rot_x(alpha), atol=1e-14)


@pytest.fixture(scope="module")
def dh_robot():
    return build_robot(hybrid_dh_table(), name="hybrid_from_dh")


@given(any_q(), any_v())
def test_dh_built_hybrid_equals_the_urdf_model(robot, dh_robot, q, v):
    assert np.allclose(dh_robot.fk(q).homogeneous, robot.fk(q).homogeneous, rtol=0, atol=1e-12)
    for reference in ("local_world_aligned", "local", "world"):
        assert np.allclose(dh_robot.jacobian(q, reference), robot.jacobian(q, reference), rtol=0, atol=1e-12)
    M_urdf = robot.mass_matrix(q)
    assert np.allclose(dh_robot.mass_matrix(q), M_urdf, rtol=0, atol=1e-12 * np.abs(M_urdf).max())
    g_urdf = robot.gravity(q)
    assert np.allclose(dh_robot.gravity(q), g_urdf, rtol=0, atol=1e-12 * np.abs(g_urdf).max())
    tau = robot.inverse_dynamics(q, v, v)
    assert np.allclose(dh_robot.inverse_dynamics(q, v, v), tau, rtol=0, atol=1e-12 * np.abs(tau).max())


def _ur5_standard_dh():
    # the UR5's published standard DH parameters (Universal Robots)
    d = (0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823)
    a = (0.0, -0.425, -0.39225, 0.0, 0.0, 0.0)
    alpha = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)
    return [DHLink(alpha[i], a[i], d[i], 0.0, "revolute", f"j{i + 1}", mass=1.0,
                   inertia=((0.01, 0, 0), (0, 0.01, 0), (0, 0, 0.01))) for i in range(6)]


@given(any_v(3.0, 6))
def test_standard_convention_builder_matches_the_chain_product(q):
    links = _ur5_standard_dh()
    robot = build_robot(links, convention="standard")
    assert np.allclose(robot.fk(q).homogeneous, chain_transforms(links, q, "standard")[-1], atol=1e-12)
    # every DH frame i is the body frame "<name>_link"
    frames = chain_transforms(links, q, "standard")
    for i, link in enumerate(links):
        assert np.allclose(robot.frame_placement(f"{link.name}_link", q).homogeneous, frames[i], atol=1e-12)


def test_standard_dh_ur5_matches_example_robot_data_tool_position():
    # the UR5 of example-robot-data and its standard DH table place the tool (flange) alike
    from hybrid5dof.example_robots import load_example

    erd = load_example("ur5", with_geometry=False)
    dh = build_robot(_ur5_standard_dh(), convention="standard")
    rng = np.random.default_rng(5)
    for q in rng.uniform(-math.pi, math.pi, size=(10, 6)):
        p_dh = dh.fk(q).translation
        p_erd = erd.fk(q).translation  # tool0
        # ERD's base frame is the DH base turned by π about z
        assert np.allclose(p_erd, [-p_dh[0], -p_dh[1], p_dh[2]], atol=1e-6)


@given(in_limit_q())
def test_urdf_export_round_trip(dh_robot, q):
    exported = from_urdf(to_urdf(dh_robot.model, dh_robot.visual_model), "tool")
    assert exported.visual_model.ngeoms == dh_robot.visual_model.ngeoms
    assert np.allclose(exported.fk(q).homogeneous, dh_robot.fk(q).homogeneous, atol=1e-12)
    assert np.allclose(exported.mass_matrix(q), dh_robot.mass_matrix(q), atol=1e-10)


def test_visuals_and_frames(dh_robot):
    names = {f.name for f in dh_robot.model.frames}
    assert {"phi1", "phi1_link", "phi5_link", "tool"} <= names
    assert dh_robot.visual_model.ngeoms >= 5
    # limits from the table; unlimited joints get a huge finite bound
    assert dh_robot.model.upperPositionLimit[1] == pytest.approx(math.radians(53))


def test_bad_tables_are_refused():
    with pytest.raises(ModelError, match="DH joint type must be"):
        DHLink(0, 0, 0, 0, "spherical")  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="alpha must be a finite number"):
        DHLink(float("nan"), 0, 0, 0, "revolute", "j")
    with pytest.raises(ModelError, match="lower limit 1.0 must be < upper limit 0.0"):
        DHLink(0, 0, 0, 0, "revolute", "j", lower=1.0, upper=0.0)
    with pytest.raises(ModelError, match="DH convention must be one of"):
        build_robot([DHLink(0, 0, 0, 0, "revolute")], convention="craig")
    with pytest.raises(ModelError, match="needs at least one row"):
        build_robot([])
    with pytest.raises(ModelError, match="names must be unique"):
        build_robot([DHLink(0, 0, 0, 0, "revolute", "j"), DHLink(0, 0, 0, 0, "revolute", "j")])
    with pytest.raises(InvalidParameters, match="triangle inequality"):
        build_robot([DHLink(0, 0, 0, 0, "revolute", "j", mass=1.0, inertia=((1, 0, 0), (0, 1, 0), (0, 0, 3)))])
    with pytest.raises(ModelError, match="DH row name must be a string, got 3"):
        DHLink(0, 0, 0, 0, "revolute", 3)  # type: ignore[arg-type]
    with pytest.raises(ModelError, match=r"gravity must be a finite 3-vector in m/s²: gravity must have shape \(3,\)"):
        build_robot([DHLink(0, 0, 0, 0, "revolute", "j")], gravity=(0.0, -9.81))


def test_unlimited_dh_joints_are_sampled_over_one_turn(dh_robot):
    # φ4, φ5 have no limit: the model says ∓DBL_MAX, which workspace sampling reads as (−π, π]
    from hybrid5dof.workspace import sample_workspace

    assert dh_robot.model.upperPositionLimit[3] == np.finfo(float).max
    cloud = sample_workspace(dh_robot, samples=2000, seed=1, method="pinocchio")
    assert np.all(np.isfinite(cloud.points))
    assert np.all(np.abs(cloud.points[:, 0]) <= 0.45 * math.sin(math.radians(53)) + 1e-12)
