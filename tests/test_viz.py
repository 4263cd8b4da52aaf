"""meshcat scene building, HTML export and live-mode errors, without a browser.

References are independent of the code under test: the loop geometry of SPEC §4 written
out here, the closed-form FK (hybrid5dof.kinematics.forward), the physical loop closure
(the two marker frames of each loop coincide), Pinocchio's own geometry placements for a
generic arm, and the msgpack commands decoded back out of the exported HTML.
"""

from __future__ import annotations

import base64
import importlib.metadata
import json
import re
import socket
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import umsgpack
from hypothesis import given

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.errors import InvalidInput, ViewerError
from hybrid5dof.machines.hybrid5dof.hooks import tree_configuration
from hybrid5dof.machines.hybrid5dof.kinematics import forward
from hybrid5dof.machines.hybrid5dof.parallel import SINGULAR_PHI2, actuator_forces
from hybrid5dof.machines.hybrid5dof.serial import build_full_model
from hybrid5dof.simulation import simulate
from hybrid5dof.viz import RobotScene, export_html, export_scene_html, frame_indices
from hybrid5dof.viz.live import LiveViewer, connect, start_server
from tests.conftest import in_limit_q

L3 = hybrid5dof.REFERENCE.L3


@pytest.fixture(scope="module")
def machine() -> RobotScene:
    return RobotScene()


def _commands(html: str) -> list[dict]:
    """Decode the meshcat commands embedded in an exported page."""
    block = re.search(r"var commands = \[(.*?)\];", html, re.S)
    assert block is not None
    return [umsgpack.unpackb(base64.b64decode(b)) for b in re.findall(r'"([A-Za-z0-9+/=]+)"', block.group(1))]


# -- loop closure and placements --------------------------------------------------------------
@given(q=in_limit_q())
def test_tree_configuration_closes_both_loops(q: np.ndarray) -> None:
    model, _, _, _ = build_full_model()
    data = model.createData()
    pin.framesForwardKinematics(model, data, tree_configuration(q))
    for i in (1, 2):
        nut_side = data.oMf[model.getFrameId(f"loop_{i}_nut_side")].translation.copy()
        rod_side = data.oMf[model.getFrameId(f"loop_{i}_rod_side")].translation.copy()
        np.testing.assert_allclose(nut_side, rod_side, atol=1e-9)
    tool = data.oMf[model.getFrameId("tool")].homogeneous
    np.testing.assert_allclose(tool, forward(q), atol=1e-9)


@given(q=in_limit_q())
def test_nuts_are_drawn_at_the_screw_positions_of_spec_4(machine: RobotScene, q: np.ndarray) -> None:
    placements = machine.placements(q)
    x_nut = {1: q[0] - L3 / 2 * np.tan(q[1]), 2: q[0] + L3 / 2 * np.tan(q[1])}  # SPEC §4, along −y0
    for i, sign in ((1, -1), (2, 1)):
        position = placements[f"robot/visuals/nut_{i}_0"][:3, 3]
        np.testing.assert_allclose(position, [sign * L3 / 2, -x_nut[i], 0.055], atol=1e-9)  # URDF visual z offset
    np.testing.assert_allclose(placements["tool_frame"], forward(q), atol=1e-9)


def test_fixed_parts_do_not_move_and_ram_follows_phi3(machine: RobotScene) -> None:
    a, b = machine.placements([0.1, 0.0, 0.2, 0, 0]), machine.placements([0.1, 0.0, 0.7, 0, 0])
    np.testing.assert_allclose(a["robot/visuals/gantry_0"], b["robot/visuals/gantry_0"])
    ram_shift = a["robot/visuals/ram_0"][:3, 3] - b["robot/visuals/ram_0"][:3, 3]
    np.testing.assert_allclose(ram_shift, [0, 0, 0.5], atol=1e-12)  # the ram slides along −z0


def test_tree_configuration_rejects_bad_input() -> None:
    with pytest.raises(InvalidInput, match="parallel to or past the screws"):
        tree_configuration([0, np.pi / 2, 0, 0, 0])
    with pytest.raises(InvalidInput, match="q"):
        tree_configuration([0, 0, 0])
    with pytest.raises(InvalidInput):
        tree_configuration([0, np.nan, 0, 0, 0])
    # past 90° the rod would cross the screws (cos φ2 < 0)
    with pytest.raises(InvalidInput, match=r"phi2 = 2.0 rad puts the swing rod parallel to or past the screws"):
        tree_configuration([0, 2.0, 0, 0, 0])
    # one singularity threshold for every caller: the parallel pair's 89.9°, just below it is drawn
    with pytest.raises(InvalidInput, match=r"need \|phi2\| < 89.9°"):
        tree_configuration([0, SINGULAR_PHI2, 0, 0, 0])
    assert np.all(np.isfinite(tree_configuration([0, SINGULAR_PHI2 - 1e-6, 0, 0, 0])))


def test_bounds_enclose_the_gantry(machine: RobotScene) -> None:
    lower, upper = machine.bounds([np.zeros(5)])
    # URDF: the swing rod (0.92 m box along x at φ2 = 0) is the widest part; gantry legs are
    # 0.10 m boxes centred at y = 0.63 / −2.23 reaching down to z = −2.635
    np.testing.assert_allclose(lower[:2], [-0.46, -2.28], atol=1e-9)
    assert upper[1] == pytest.approx(0.68) and lower[2] == pytest.approx(-2.635)


# -- export ----------------------------------------------------------------------------------
def test_frame_indices_pick_nearest_samples_in_real_time() -> None:
    t = np.arange(0.0, 2.0 + 1e-12, 0.001)
    idx, fps = frame_indices(t, 30.0, 1000)
    assert len(idx) == 61 and fps == pytest.approx(30.0)
    np.testing.assert_allclose(t[idx], np.linspace(0, 2, 61), atol=0.0005)
    idx, fps = frame_indices(t, 30.0, 11)
    assert len(idx) == 11 and fps == pytest.approx(5.0)
    for bad, match in (((t, 0.0, 5), "fps"), ((t, 30.0, 0), "max_frames"), ((t[::-1], 30.0, 5), "non-decreasing")):
        with pytest.raises(InvalidInput, match=match):
            frame_indices(*bad)


@pytest.fixture(scope="module")
def run() -> hybrid5dof.History:
    """A real History: 0.4 s of the saddle under computed torque (what ``hybrid5dof demo`` exports)."""
    robot = hybrid5dof.load()
    return simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 2e-3, duration=0.4)


def _panel(html: str) -> dict:
    """The effort panel's data embedded in an exported page."""
    found = re.search(r"var DATA = (\{.*?\});\n", html, re.S)
    assert found is not None
    return json.loads(found.group(1).replace("<\\/", "</"))


def test_export_html_is_self_contained_and_animates_the_nuts(tmp_path: Path, run: hybrid5dof.History) -> None:
    html = export_html(run, tmp_path / "a.html", fps=10).read_text()
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", html)  # nothing loaded from elsewhere
    assert set(re.findall(r"https?://[^\s\"'<>]+", html)) <= {"http://www.w3.org/1999/xhtml"}
    assert "MeshCat.Viewer" in html and "hybrid5dof" in html
    commands = _commands(html)
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    clips = {a["path"]: a["clip"] for a in animation["animations"]}
    nut = clips["/meshcat/robot/visuals/nut_1_0"]
    keys = next(tr for tr in nut["tracks"] if tr["name"] == ".position")["keys"]
    assert len(keys) == 5 and nut["fps"] == pytest.approx(10.0)
    for key in keys:
        q = run.q[round(key["time"] * 0.1 / 2e-3)]  # key times count frames (0.1 s), samples are 2 ms apart
        assert key["value"][1] == pytest.approx(-(q[0] - L3 / 2 * np.tan(q[1])), abs=1e-9)
    assert "/meshcat/robot/visuals/gantry_0" not in clips  # fixed parts are not keyed
    reference = next(c for c in commands if c["type"] == "set_object" and c["path"] == "/meshcat/paths/reference")
    assert reference["object"]["object"]["type"] == "Line"


def test_exported_effort_panel_shows_the_screw_forces_of_a_real_history(tmp_path: Path,
                                                                       run: hybrid5dof.History) -> None:
    """The bug of issue 11: the panel read History attributes that do not exist and never showed F1/F2."""
    panel = _panel(export_html(run, tmp_path / "f.html", fps=10).read_text())
    labels = [ch["label"] for ch in panel["channels"]]
    assert labels == ["τ1", "τ2", "τ3", "τ4", "τ5", "F1", "F2"]
    assert [ch["unit"] for ch in panel["channels"]][5:] == ["N", "N"]
    idx, _ = frame_indices(run.t, 10.0, 900)
    # independent of the History's own channel: virtual work F = (∂X/∂φ)^{-T} (τ1, τ2) at the shown frames
    forces = actuator_forces(run.q[idx, 1], run.tau[idx, :2])
    for k, channel in enumerate(panel["channels"][5:]):
        np.testing.assert_allclose(channel["values"], forces[:, k], rtol=1e-4, atol=1e-9)
    assert panel["title"] == "hybrid5dof"


def test_export_rejects_mismatched_history(tmp_path: Path) -> None:
    history = hybrid5dof.History(t=np.arange(3.0), q=np.zeros((3, 4)), qd=np.zeros((3, 4)), qdd=np.zeros((3, 4)),
                                 tau=np.zeros((3, 4)), q_ref=np.zeros((3, 4)), qd_ref=np.zeros((3, 4)),
                                 qdd_ref=np.zeros((3, 4)), tool_pose=np.tile(np.eye(4), (3, 1, 1)))
    with pytest.raises(InvalidInput, match=r"\(3, 5\)"):
        export_html(history, tmp_path / "x.html")


def test_export_scene_html_of_a_still_configuration(tmp_path: Path) -> None:
    html = export_scene_html([0.5, 0.2, 0.5, 0.1, 0.2], tmp_path / "s.html").read_text()
    commands = _commands(html)
    assert not any(c["type"] == "set_animation" for c in commands)
    transforms = {c["path"]: c["matrix"] for c in commands if c["type"] == "set_transform"}
    tool = np.reshape(transforms["/meshcat/tool_frame"], (4, 4)).T  # meshcat sends column-major
    np.testing.assert_allclose(tool, forward([0.5, 0.2, 0.5, 0.1, 0.2]))


# -- generic robots --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def ur5() -> hybrid5dof.Robot:
    robots = Path(str(importlib.metadata.distribution("example-robot-data").locate_file(
        "cmeel.prefix/share/example-robot-data/robots")))
    urdf = robots / "ur_description" / "urdf" / "ur5_robot.urdf"
    model, collision, visual = pin.buildModelsFromUrdf(str(urdf), package_dirs=[str(robots.parent.parent)])
    return hybrid5dof.Robot(model, "tool0", visual_model=visual, collision_model=collision, name="ur5")


def test_generic_robot_scene_matches_pinocchio(ur5: hybrid5dof.Robot, tmp_path: Path) -> None:
    scene = RobotScene(ur5)
    q = np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.1])
    placements = scene.placements(q)
    data, gdata = ur5.model.createData(), pin.GeometryData(ur5.visual_model)
    pin.forwardKinematics(ur5.model, data, q)
    pin.updateGeometryPlacements(ur5.model, data, ur5.visual_model, gdata)
    for obj, oMg in zip(ur5.visual_model.geometryObjects, gdata.oMg, strict=True):
        np.testing.assert_allclose(placements[f"robot/visuals/{obj.name}"], oMg.homogeneous, atol=1e-12)
    html = export_html(np.array([q, q + 0.2]), tmp_path / "ur5.html", robot=ur5).read_text()
    assert "_meshfile" in str([c["object"] for c in _commands(html) if c["type"] == "set_object"])[:10**7]


def test_robot_without_visual_model_is_refused(ur5: hybrid5dof.Robot) -> None:
    bare = hybrid5dof.Robot(ur5.model, "tool0", name="bare")
    with pytest.raises(ViewerError, match="no visual_model"):
        RobotScene(bare)


# -- live mode -------------------------------------------------------------------------------
def test_missing_server_is_a_clear_error() -> None:
    with socket.socket() as s:  # a port that nobody serves
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(ViewerError, match=f"no meshcat server answered at tcp://127.0.0.1:{port}"):
        connect(f"tcp://127.0.0.1:{port}", timeout=0.5)


def test_cli_reports_a_missing_server(capsys: pytest.CaptureFixture[str]) -> None:
    from hybrid5dof.cli import main

    assert main(["view", "--zmq-url", "tcp://127.0.0.1:9", "--timeout", "0.3", "--once"]) == 1
    assert "no meshcat server answered" in capsys.readouterr().err


@pytest.mark.parametrize(("flags", "message"), [
    (["--fps", "0", "--trajectory", "saddle"], "--fps must be a positive number of frames per second, got 0.0"),
    (["--timeout", "-1"], "--timeout must be a positive number of seconds, got -1.0"),
    (["--q", "0", "2", "0", "0", "0"], "phi2 = 2.0 rad puts the swing rod parallel to or past the screws"),
])
def test_cli_refuses_bad_values_before_starting_a_server(capsys: pytest.CaptureFixture[str], flags: list[str],
                                                        message: str) -> None:
    from hybrid5dof.cli import main

    assert main(["view", "--once", *flags]) == 2
    error = capsys.readouterr().err
    assert message in error and "meshcat viewer:" not in capsys.readouterr().out


def test_taken_port_is_a_clear_error() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        with pytest.raises(ViewerError, match=f"web port {s.getsockname()[1]}"):
            start_server(port=s.getsockname()[1])


def test_live_viewer_joins_a_server_and_sends_the_scene() -> None:
    with start_server() as server:
        with LiveViewer(zmq_url=server.zmq_url) as live:
            assert live.url == server.web_url and live.server is None
            live.show([0.5, 0.2, 0.5, 0.0, 0.0])
            html = live.viewer.static_html()  # meshcat's own server-side export
        assert "set_transform" in str([umsgpack.unpackb(base64.b64decode(b)) for b in
                                       re.findall(r"octet-binary;base64,([A-Za-z0-9+/=]+)", html)])
    assert server.process.poll() is not None  # the server is gone
