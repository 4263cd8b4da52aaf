"""Workspace: bounds and volume against hand derivations, IK membership, the SPEC §5 paths,
closed form = Pinocchio route, plot and CLI.

Hand derivation (SPEC §4, reference limits φ1 ∈ [a, b], |φ2| ≤ β = 53°, φ3 ∈ [c, d]):
p = (−L1 sin φ2, −φ1 − L1 cos φ2, −φ3 − L0), so
  x ∈ [−L1 sin β, L1 sin β];  y ∈ [−b − L1, −a − L1 cos β] (cos φ2 ∈ [cos β, 1]);
  z ∈ [−L0 − d, −L0 − c].
In (x, y) the point runs on an arc (a graph over x) translated along y by b − a: area
A = 2 L1 sin β (b − a); volume V = A (d − c). Its surface: S = 2A + (2·L1·2β + 2(b − a))(d − c).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pinocchio as pin
import pytest

from hybrid5dof import InvalidInput, ModelError, Robot
from hybrid5dof.cli import main as cli_main
from hybrid5dof.machines.hybrid5dof.workspace import REPORT_GRID, contains, exact_volume, sample_workspace
from hybrid5dof.workspace import cross_section, grid_axes, joint_samples, volume, voxel_count
from hybrid5dof.workspace_plot import plot_workspace


def _hand(params):
    a, b = params.lower[0], params.upper[0]
    c, d = params.lower[2], params.upper[2]
    beta = params.upper[1]  # the reference φ2 range is symmetric
    assert params.lower[1] == -beta
    L0, L1 = params.L0, params.L1
    lower = np.array([-L1 * math.sin(beta), -b - L1, -L0 - d])
    upper = np.array([L1 * math.sin(beta), -a - L1 * math.cos(beta), -L0 - c])
    area = 2 * L1 * math.sin(beta) * (b - a)
    V = area * (d - c)
    S = 2 * area + (2 * L1 * 2 * beta + 2 * (b - a)) * (d - c)
    return lower, upper, V, S


def _saddle(t):
    """SPEC §5 saddle, mm → m: x = 350 sin(10πt/3), y = −100t − 400,
    z = −(x²/150 − (y+1000)²/200)/4 − 2000."""
    x = 350 * np.sin(10 * np.pi * t / 3)
    y = -100 * t - 400
    z = -(x**2 / 150 - (y + 1000) ** 2 / 200) / 4 - 2000
    return np.column_stack([x, y, z]) * 1e-3


def _lissajous(t):
    """SPEC §5 Lissajous, mm → m: x = 400 sin 5t, y = 400 cos 5t − 1500, z = 400 sin 6t − 1800."""
    return np.column_stack([400 * np.sin(5 * t), 400 * np.cos(5 * t) - 1500, 400 * np.sin(6 * t) - 1800]) * 1e-3


def test_grid_bounds_equal_the_analytic_bounds(params):
    cloud = sample_workspace(grid=(21, 21, 13, 3, 3))  # odd φ2 count: includes φ2 = 0
    lower, upper, _, _ = _hand(params)
    lo, hi = cloud.bounds()
    assert np.allclose(lo, lower, atol=1e-12) and np.allclose(hi, upper, atol=1e-12)
    assert cloud.n_samples == 21 * 21 * 13 * 3 * 3 and cloud.points.shape == (21 * 21 * 13, 3)


def test_random_cloud_lies_within_and_fills_the_bounds(params):
    cloud = sample_workspace(samples=50_000, seed=2)
    lower, upper, _, _ = _hand(params)
    lo, hi = cloud.bounds()
    assert np.all(lo >= lower - 1e-12) and np.all(hi <= upper + 1e-12)
    assert np.allclose(lo, lower, atol=0.02) and np.allclose(hi, upper, atol=0.02)


def test_report_grid_closed_form_equals_pinocchio_fk(robot, params):
    cloud = sample_workspace(grid=REPORT_GRID)
    assert cloud.n_samples == 7_500_000 and cloud.points.shape == (75_000, 3)
    axes = grid_axes(params.lower, params.upper, REPORT_GRID)
    assert np.allclose(axes[1], np.linspace(-math.radians(53), math.radians(53), 30))
    assert np.allclose(axes[3], np.linspace(-math.pi, math.pi, 11)[1:])  # (−π, π]
    rng = np.random.default_rng(0)
    for _ in range(20):
        i = [int(rng.integers(n)) for n in REPORT_GRID]
        q = np.array([axes[j][i[j]] for j in range(5)])
        flat = (i[0] * 30 + i[1]) * 25 + i[2]  # φ4, φ5 do not move the tool point
        assert np.allclose(cloud.points[flat], robot.fk(q).translation, atol=1e-12)


def test_random_closed_form_equals_pinocchio_route(robot):
    a = sample_workspace(robot, samples=3000, seed=4, method="closed_form")
    b = sample_workspace(robot, samples=3000, seed=4, method="pinocchio", chunk=700)
    assert a.method == "closed_form" and b.method == "pinocchio"
    assert np.allclose(a.points, b.points, atol=1e-12)


def test_grid_shortcut_equals_full_pinocchio_grid(robot):
    """φ4, φ5 do not move the tool point: each closed-form point stands for its φ4 × φ5 block."""
    grid = (3, 4, 3, 2, 5)
    short = sample_workspace(robot, grid=grid, method="closed_form")
    full = sample_workspace(robot, grid=grid, method="pinocchio", chunk=50)
    assert full.points.shape == (360, 3) and short.points.shape == (36, 3)
    assert short.n_samples == full.n_samples == 360
    assert np.allclose(full.points.reshape(36, 10, 3), short.points[:, None, :], atol=1e-12)


def test_generic_robot_uses_pinocchio_fk():
    arm = Robot(pin.buildSampleModelManipulator(), "effector_body")
    cloud = sample_workspace(arm, samples=64, seed=7, chunk=16)
    q = joint_samples(arm.q_lower, arm.q_upper, samples=64, seed=7)
    assert cloud.method == "pinocchio"
    assert np.all((q >= arm.q_lower) & (q <= arm.q_upper))
    assert np.allclose(cloud.points, [arm.fk(qi).translation for qi in q], atol=1e-12)
    with pytest.raises(ModelError, match=r"method='closed_form' needs a machine with closed-form tool points"):
        sample_workspace(arm, samples=10, method="closed_form")


def test_pinocchio_default_limits_mean_unlimited():
    """A joint built in code has limits ∓DBL_MAX (Pinocchio's "none"): sampled over one turn, no NaN."""
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j1")
    model.appendBodyToJoint(joint, pin.Inertia.FromSphere(1.0, 0.1), pin.SE3.Identity())
    model.addFrame(pin.Frame("tip", joint, 0, pin.SE3(np.eye(3), np.array([0.7, 0.0, 0.0])), pin.FrameType.OP_FRAME))
    arm = Robot(model, "tip")
    cloud = sample_workspace(arm, samples=200, seed=3)
    q = joint_samples([-math.inf], [math.inf], samples=200, seed=3)[:, 0]
    assert np.all(np.abs(q) <= math.pi) and np.ptp(q) > 5.0
    # a 0.7 m link turning about z: the tip is 0.7 (cos q, sin q, 0), by hand
    np.testing.assert_allclose(cloud.points, 0.7 * np.column_stack([np.cos(q), np.sin(q), 0 * q]), atol=1e-12)
    axes = grid_axes(arm.q_lower, arm.q_upper, (4,))
    np.testing.assert_allclose(axes[0], [-math.pi / 2, 0.0, math.pi / 2, math.pi])


def test_voxel_volume_converges_to_the_exact_volume(params):
    _, _, V, S = _hand(params)
    assert exact_volume() == pytest.approx(V, rel=1e-12)
    cloud = sample_workspace(grid=(201, 101, 121, 1, 1))  # steps ≤ 0.01 m in every direction
    errors = []
    for h in (0.04, 0.02, 0.01):
        error = volume(cloud, h) - V
        assert 0.0 <= error <= S * h, (h, error)  # one boundary layer of voxels at most
        errors.append(error)
    assert errors[2] < 0.6 * errors[1] < 0.36 * errors[0]  # O(h) convergence to V
    box = np.prod(_hand(params)[1] - _hand(params)[0])
    assert box - V > 3 * errors[2]  # the estimate sees the curved ends, not just the box


def test_voxel_count_by_hand():
    pts = np.array([[0.01, 0.01, 0.01], [0.02, 0.03, 0.04], [0.11, 0.0, 0.0], [-0.01, 0.0, 0.0]])
    assert voxel_count(pts, 0.1) == 3  # the first two share voxel (0, 0, 0)
    assert volume(pts, 0.1) == pytest.approx(3e-3)
    # 1e7 voxels per axis: 1e21 cells overflow a flat int64 key; two distinct voxels, one shared
    far = np.array([[0.0, 0.0, 0.0], [1e4, 1e4, 1e4], [1e4, 1e4, 1e4 + 1e-4]])
    assert voxel_count(far, 1e-3) == 2
    assert voxel_count(far, 1e-5) == 3
    with pytest.raises(InvalidInput, match=r"voxel = 1e-300 m is too small .* voxel must be > 2\.17e-15 m"):
        voxel_count(far, 1e-300)


def test_contains_sampled_points_and_rejects_outside(params):
    cloud = sample_workspace(samples=20_000, seed=5)
    assert np.all(contains(cloud.points))
    grid_cloud = sample_workspace(grid=(11, 11, 5, 1, 1))  # includes the boundary exactly
    assert np.all(contains(grid_cloud.points))
    lower, upper, _, _ = _hand(params)
    z_mid, eps = -params.L0 - 0.6, 1e-4
    outside = np.array([
        [0.0, -1.0, upper[2] + eps],  # above the ram's top
        [0.0, -1.0, lower[2] - eps],  # below its bottom
        [upper[0] + eps, -1.0, z_mid],  # beyond |x| = L1 sin 53°
        [lower[0] - eps, -1.0, z_mid],
        [0.0, lower[1] - eps, z_mid],  # beyond the far end
        [0.0, -params.lower[0] - params.L1 + eps, z_mid],  # inside the box, above the near arc
        [params.L1 + 0.1, -1.0, z_mid],  # beyond the arm's reach: no IK solution at all
    ])
    assert not np.any(contains(outside))
    assert contains(outside[0] - [0, 0, 2 * eps]) is True


def test_saddle_inside_lissajous_not(params):
    t = np.linspace(0.0, 12.0, 2401)
    assert np.all(contains(_saddle(t)))
    t = np.linspace(0.0, 10.0, 2001)
    path = _lissajous(t)
    inside = contains(path)
    assert not np.all(inside)
    # the only violated limit is |φ2| ≤ 53°, i.e. |x| ≤ L1 sin 53°
    assert np.array_equal(inside, np.abs(path[:, 0]) <= params.L1 * math.sin(params.upper[1]))


def test_cross_section_is_the_slab():
    cloud = sample_workspace(samples=20_000, seed=6)
    slab = cross_section(cloud, "z", -1.6, 0.02)
    expected = cloud.points[np.abs(cloud.points[:, 2] + 1.6) <= 0.01]
    assert slab.shape == expected.shape and np.array_equal(slab, expected) and len(slab) > 0
    assert np.array_equal(cross_section(cloud.points, 0, 0.1, 0.05), cross_section(cloud, "x", 0.1, 0.05))
    assert np.array_equal(cross_section(cloud, np.int64(0), 0.1, 0.05), cross_section(cloud, "x", 0.1, 0.05))


def test_plot_writes_a_png(tmp_path):
    out = plot_workspace(sample_workspace(samples=5000, seed=1), tmp_path / "ws.png", max_points=2000)
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_cli_prints_bounds_and_volume(tmp_path, capsys, params):
    out = tmp_path / "w.png"
    assert cli_main(["workspace", "--samples", "40000", "--seed", "3", "--json", "--out", str(out)]) == 0
    info = json.loads(capsys.readouterr().out)
    lower, upper, V, _ = _hand(params)
    assert np.all(np.array(info["bounds_min_m"]) >= lower - 1e-12)
    assert np.all(np.array(info["bounds_max_m"]) <= upper + 1e-12)
    assert info["exact_volume_m3"] == pytest.approx(V) and V < info["volume_m3"] < 1.3 * V
    assert out.exists() and info["n_samples"] == 40000
    assert cli_main(["workspace", "--samples", "0"]) == 2
    assert "samples must be a positive integer, got 0" in capsys.readouterr().err


def test_rejections(robot, tmp_path):
    with pytest.raises(InvalidInput, match=r"give exactly one of samples=N"):
        sample_workspace(samples=10, grid=REPORT_GRID)
    with pytest.raises(InvalidInput, match=r"give exactly one of samples=N"):
        sample_workspace()
    with pytest.raises(InvalidInput, match=r"method must be one of \['auto', 'closed_form', 'pinocchio'\], got 'fk'"):
        sample_workspace(samples=10, method="fk")
    with pytest.raises(InvalidInput, match=r"grid must hold 5 positive integers .*got \(10, 10\)"):
        sample_workspace(grid=(10, 10))
    with pytest.raises(InvalidInput, match=r"samples must be a positive integer, got -3"):
        sample_workspace(samples=-3)
    with pytest.raises(InvalidInput, match=r"lower must have shape \(5,\) without NaN"):
        sample_workspace(samples=10, lower=[0, 0, np.nan, 0, 0])
    with pytest.raises(InvalidInput, match=r"joint 2: lower limit 1.0 exceeds upper limit 0.5"):
        sample_workspace(samples=10, lower=[0, 0, 1.0, 0, 0], upper=[1, 1, 0.5, 1, 1])
    with pytest.raises(InvalidInput, match=r"joint 0: limits \[inf, inf\] are empty"):
        sample_workspace(samples=10, lower=[np.inf, 0, 0, 0, 0], upper=[np.inf, 1, 1, 1, 1])
    with pytest.raises(InvalidInput, match=r"joint 1: the range \[-1e\+308, 1e\+308\] is too wide"):
        joint_samples([0.0, -1e308], [1.0, 1e308], samples=3)
    with pytest.raises(InvalidInput, match=r"lower must be numeric, got 'ab'"):
        grid_axes("ab", [1.0, 2.0], (2, 2))
    with pytest.raises(InvalidInput, match=r"upper must have shape \(2,\) without NaN"):
        joint_samples([0.0, 0.0], [1.0, 1.0, 1.0], samples=3)
    with pytest.raises(InvalidInput, match=r"robot must be a hybrid5dof.Robot, a hybrid5dof.Params or None, got str"):
        sample_workspace("ur5", samples=10)
    with pytest.raises(InvalidInput, match=r"voxel must be a positive edge length in m, got 0"):
        volume(np.zeros((2, 3)), 0)
    with pytest.raises(InvalidInput, match=r"voxel must be finite"):
        voxel_count(np.zeros((2, 3)), np.nan)
    with pytest.raises(InvalidInput, match=r"points must have shape \(3,\) or \(N, 3\), got shape \(2, 2\)"):
        contains(np.zeros((2, 2)))
    with pytest.raises(InvalidInput, match=r"tol must be ≥ 0, got -1"):
        contains(np.zeros(3), tol=-1)
    with pytest.raises(InvalidInput, match=r"axis must be one of 'x', 'y', 'z' or 0, 1, 2, got 'w'"):
        cross_section(np.zeros((2, 3)), "w", 0.0, 0.1)
    with pytest.raises(InvalidInput, match=r"thickness must be > 0 m, got 0"):
        cross_section(np.zeros((2, 3)), "z", 0.0, 0)
    with pytest.raises(InvalidInput, match=r"path must end in .png, got '.*ws.jpg'"):
        plot_workspace(np.zeros((2, 3)), tmp_path / "ws.jpg")
    with pytest.raises(InvalidInput, match=r"points is empty"):
        plot_workspace(np.zeros((0, 3)), tmp_path / "ws.png")
