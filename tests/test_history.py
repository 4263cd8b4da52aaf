"""History: metrics against hand computations, CSV/NPZ round trips, rejections."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from hybrid5dof.errors import InvalidInput
from hybrid5dof.history import History, joint_units
from hybrid5dof.machine import Channel

N, NV = 401, 2


def synthetic(with_screws: bool = True) -> History:
    """Two joints (prismatic, revolute) over one second; the error is known in closed form."""
    t = np.linspace(0.0, 1.0, N)
    q_ref = np.column_stack([np.sin(2 * np.pi * t), 0.5 * t])
    error = np.column_stack([0.01 * np.sin(2 * np.pi * t), np.full(N, 0.002)])
    q = q_ref - error
    tau = np.column_stack([100.0 * np.cos(2 * np.pi * t), -3.0 + t])
    poses = np.tile(np.eye(4), (N, 1, 1))
    poses[:, :3, 3] = np.column_stack([t, np.zeros(N), np.zeros(N)])
    tool_ref = poses[:, :3, 3] + np.array([0.0, 0.003, 0.004])  # constant 5 mm offset
    channels = {
        "X": Channel(np.column_stack([t, -t]), ("X1", "X2"), "m", "position", "nut positions"),
        "F": Channel(np.column_stack([50.0 * t, -80.0 * t]), ("F1", "F2"), "N", "effort", "screw forces",
                     summary_key="peak_screw_force_N"),
    } if with_screws else {}
    return History(
        t=t, q=q, qd=np.gradient(q, t, axis=0), qdd=np.zeros((N, NV)), tau=tau, q_ref=q_ref,
        qd_ref=np.zeros((N, NV)), qdd_ref=np.zeros((N, NV)), tool_pose=poses, tool_ref=tool_ref,
        channels=channels, joint_names=["slide", "turn"], units=["m", "rad"],
        metadata={"trajectory": "synthetic", "controller": "none", "integrator": "rk4", "dt": 2.5e-3},
    )


def test_summary_matches_hand_computed_metrics():
    s = synthetic().summary()
    # RMS of 0.01 sin(2πt) over a whole period (sampled at both ends: N points, one duplicated phase)
    samples = 0.01 * np.sin(2 * np.pi * np.linspace(0.0, 1.0, N))
    assert s["rms_error"][0] == pytest.approx(np.sqrt(np.sum(samples**2) / N))
    assert s["rms_error"][0] == pytest.approx(0.01 / np.sqrt(2), rel=5e-3)
    assert s["max_error"] == pytest.approx([0.01, 0.002], rel=1e-4)
    assert s["rms_error_overall"] == pytest.approx(np.sqrt((np.sum(samples**2) / N + 0.002**2) / 2))
    assert s["rms_tool_error_m"] == pytest.approx(0.005)
    assert s["max_tool_error_m"] == pytest.approx(0.005)
    assert s["peak_tau"] == pytest.approx([100.0, 3.0])
    assert s["peak_screw_force_N"] == pytest.approx([50.0, 80.0])
    assert s["channels"]["X"] == {"labels": ["X1", "X2"], "unit": "m", "kind": "position", "peak": [1.0, 1.0]}
    assert "peak_screw_force_N" not in synthetic(with_screws=False).summary()  # a key of the channel, not of History
    assert s["duration_s"] == pytest.approx(1.0)
    assert s["steps"] == N - 1
    assert s["units"] == ["m", "rad"]


def test_summary_after_skips_the_transient_and_refuses_empty_windows():
    history = synthetic()
    assert history.summary(after=0.5)["max_error"][0] == pytest.approx(0.01, rel=1e-4)
    with pytest.raises(InvalidInput, match=r"after=2.0 s leaves no sample; the run ends at 1 s"):
        history.summary(after=2.0)


def test_summary_text_uses_mm_and_mrad():
    text = synthetic().summary_text()
    assert "slide" in text and "mm" in text and "mrad" in text
    assert "5 / 5 mm" in text  # tool error
    assert "peak screw forces F1 / F2: 50 / 80 N" in text
    assert "X1" not in text  # positions are not efforts


def test_csv_has_units_in_the_header_and_round_trips(tmp_path):
    history = synthetic()
    path = history.to_csv(tmp_path / "h.csv")
    with path.open() as handle:
        header = next(csv.reader(handle))
    for column in ("t [s]", "q_slide [m]", "q_turn [rad]", "qd_turn [rad/s]", "qdd_slide [m/s^2]",
                   "tau_slide [N]", "tau_turn [N·m]", "error_turn [rad]", "tool_ref_z [m]", "F2 [N]"):
        assert column in header
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    assert table.shape == (N, len(header))
    np.testing.assert_array_equal(table[:, header.index("q_turn [rad]")], history.q[:, 1])
    np.testing.assert_array_equal(table[:, header.index("error_slide [m]")], history.error[:, 0])
    np.testing.assert_array_equal(table[:, header.index("X2 [m]")], history.X[:, 1])


def test_npz_round_trip_keeps_every_array_and_the_metadata(tmp_path):
    for with_screws in (True, False):
        history = synthetic(with_screws)
        back = History.from_npz(history.to_npz(tmp_path / f"h{with_screws}.npz"))
        for name in ("t", "q", "qd", "qdd", "tau", "q_ref", "qd_ref", "qdd_ref", "tool_pose", "tool_ref"):
            np.testing.assert_array_equal(getattr(back, name), getattr(history, name))
        assert (back.X is None) == (not with_screws)
        assert back.channels.keys() == history.channels.keys()
        for name, channel in history.channels.items():
            np.testing.assert_array_equal(back.channels[name].values, channel.values)
            fields = ("labels", "unit", "kind", "description", "summary_key")
            assert [getattr(back.channels[name], f) for f in fields] == [getattr(channel, f) for f in fields]
        if with_screws:
            assert back.summary()["peak_screw_force_N"] == pytest.approx([50.0, 80.0])
        assert back.joint_names == history.joint_names and back.units == history.units
        assert back.metadata == history.metadata


def test_from_npz_rejects_missing_and_foreign_files(tmp_path):
    with pytest.raises(InvalidInput, match=r"no such History file"):
        History.from_npz(tmp_path / "missing.npz")
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(InvalidInput, match=r"is not a History archive \(missing \['t', 'q'"):
        History.from_npz(tmp_path / "other.npz")


def test_inconsistent_shapes_are_rejected():
    good = synthetic()
    with pytest.raises(InvalidInput, match=r"History.tau must have 401 rows"):
        History(t=good.t, q=good.q, qd=good.qd, qdd=good.qdd, tau=good.tau[:-1], q_ref=good.q_ref,
                qd_ref=good.qd_ref, qdd_ref=good.qdd_ref, tool_pose=good.tool_pose)
    with pytest.raises(InvalidInput, match=r"History.qd must have shape \(401, 2\)"):
        History(t=good.t, q=good.q, qd=good.qd[:, :1], qdd=good.qdd, tau=good.tau, q_ref=good.q_ref,
                qd_ref=good.qd_ref, qdd_ref=good.qdd_ref, tool_pose=good.tool_pose)


def test_joint_units_of_the_hybrid_robot(robot):
    assert joint_units(robot.model) == ["m", "rad", "m", "rad", "rad"]


@pytest.mark.parametrize(("change", "match"), [
    ({"joint_names": ["only_one"]}, r"History.joint_names must name the 2 joints, got \['only_one'\]"),
    ({"units": ["m", "deg"]}, r"History.units must be 2 of 'm' or 'rad', got \['m', 'deg'\]"),
    ({"tool_ref": np.zeros((N, 2))}, r"History.tool_ref must have shape \(401, 3\), got \(401, 2\)"),
    ({"tool_pose": np.zeros((N, 3))}, r"History.tool_pose must have shape \(401, 4, 4\), got \(401, 3\)"),
    ({"channels": {"F": Channel(np.zeros((N - 1, 2)), ("F1", "F2"), "N")}}, r"channel 'F' must have 401 rows"),
    ({"channels": {"F": np.zeros((N, 2))}}, r"History.channels must map names to hybrid5dof.machine.Channel"),
    ({"tool_pose": None}, r"History.tool_pose is needed when no robot is given"),
    ({"t": list(np.linspace(0.0, 1.0, N))}, r"History.t must be a numpy array, got list"),
])
def test_inconsistent_names_units_and_optional_shapes_are_rejected(change, match):
    good = synthetic()
    fields = {name: getattr(good, name) for name in ("t", "q", "qd", "qdd", "tau", "q_ref", "qd_ref", "qdd_ref",
                                                     "tool_pose", "tool_ref", "channels", "joint_names", "units")}
    with pytest.raises(InvalidInput, match=match):
        History(**{**fields, **change})


def test_tool_poses_are_computed_on_first_access_from_q_through_the_robot(robot):
    """A History built without tool poses computes them once from q: the closed form of SPEC §4 here."""
    from hybrid5dof.machines.hybrid5dof.kinematics import forward

    q = np.array([[0.1, 0.2, 0.3, 0.4, 0.5], [0.6, -0.3, 0.2, -1.0, 2.0]])
    zero = np.zeros_like(q)
    history = History(t=np.array([0.0, 0.1]), q=q, qd=zero, qdd=zero, tau=zero, q_ref=q, qd_ref=zero, qdd_ref=zero,
                      robot=robot)
    assert "_tool_pose" not in history.__dict__ or history.__dict__["_tool_pose"] is None  # nothing computed yet
    np.testing.assert_allclose(history.tool_pose, forward(q), atol=1e-12)
    assert history.tool_pose is history.tool_pose  # computed once, then kept
    for k in range(2):  # Pinocchio agrees with the closed form
        np.testing.assert_allclose(history.tool_pose[k], robot.fk(q[k]).homogeneous, atol=1e-12)


def test_a_robot_without_machine_gets_its_tool_poses_from_pinocchio():
    from tests.helpers import one_joint_robot

    disc = one_joint_robot(0.0)
    q = np.array([[0.0], [0.5]])
    zero = np.zeros_like(q)
    history = History(t=np.array([0.0, 1.0]), q=q, qd=zero, qdd=zero, tau=zero, q_ref=q, qd_ref=zero, qdd_ref=zero,
                      robot=disc)
    for k in range(2):
        np.testing.assert_allclose(history.tool_pose[k], disc.fk(q[k]).homogeneous, atol=1e-12)
    assert history.channels == {}


def test_a_pickled_history_keeps_its_poses_but_not_its_robot(robot):
    import pickle

    q = np.array([[0.1, 0.2, 0.3, 0.4, 0.5]])
    zero = np.zeros_like(q)
    history = History(t=np.array([0.0]), q=q, qd=zero, qdd=zero, tau=zero, q_ref=q, qd_ref=zero, qdd_ref=zero,
                      robot=robot)
    back = pickle.loads(pickle.dumps(history))
    assert back.robot is None
    np.testing.assert_allclose(back.tool_pose[0], robot.fk(q[0]).homogeneous, atol=1e-12)
