"""The machine description: xacro rendered from the parameters, committed URDF up to date."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from hybrid5dof import ModelError
from hybrid5dof.machines.hybrid5dof import description
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.urdf_loader import from_urdf

PARTS = ("gantry", "screw_1", "screw_2", "nut_1", "nut_2", "block_1", "block_2", "turntable",
         "carriage", "ram", "wrist_4", "wrist_5", "tool")


@pytest.fixture(scope="module")
def urdf_text() -> str:
    return description.URDF_PATH.read_text()


def test_committed_urdf_is_the_render_of_the_reference_parameters(urdf_text):
    assert urdf_text == description.render_urdf(REFERENCE), (
        "robot/hybrid5dof.urdf is stale: run `python -m hybrid5dof.description`"
    )


def test_render_follows_the_parameters():
    changed = description.render_urdf(REFERENCE.replace(L0=1.5, nut_block_mass=4.0))
    model = pin.buildModelFromXML(changed)
    joint = model.getJointId("phi3")
    assert model.jointPlacements[joint].translation[2] == pytest.approx(1.5)
    nut = model.inertias[model.getJointId("X1")]
    assert nut.mass == pytest.approx(4.0 * (1 - REFERENCE.block_mass_fraction))


def test_xacro_refuses_to_render_without_the_python_parameters():
    from xacrodoc import XacroDoc

    with pytest.raises(Exception, match="unsupported operand|could not convert|invalid|empty"):
        XacroDoc.from_file(str(description.XACRO_PATH)).to_urdf_string()


def test_urdf_holds_the_whole_machine(urdf_text):
    root = ET.fromstring(urdf_text)
    links = {link.get("name") for link in root.iter("link")}
    assert set(PARTS) <= links
    assert {"loop_1_nut_side", "loop_1_rod_side", "loop_2_nut_side", "loop_2_rod_side"} <= links
    for part in PARTS:
        link = next(lk for lk in root.iter("link") if lk.get("name") == part)
        assert link.find("visual") is not None, f"{part} has no visual"
    colours = {m.find("color").get("rgba") for m in root.iter("material") if m.find("color") is not None}
    assert len(colours) >= 8, "parts should be drawn in distinct colours"


def test_urdf_inertials_and_limits_come_from_the_parameters(urdf_text):
    model = pin.buildModelFromXML(urdf_text)
    for index, joint in enumerate(("phi2", "phi3", "phi4", "phi5"), start=2):
        mass, com, inertia = REFERENCE.link(index)
        body = model.inertias[model.getJointId(joint)]
        assert body.mass == pytest.approx(mass, rel=1e-15)
        assert np.allclose(body.lever, com, atol=1e-15)
        assert np.allclose(body.inertia, inertia, atol=1e-15)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    for k, name in enumerate(("phi1", "phi2", "phi3")):
        idx = model.joints[model.getJointId(name)].idx_q
        assert (lo[idx], hi[idx]) == (REFERENCE.q_lower[k], REFERENCE.q_upper[k])
    # unlimited joints: revolute (nq = 1, not a 2-coordinate continuous joint) with ±2π in the URDF
    for name in ("phi4", "phi5"):
        joint = model.joints[model.getJointId(name)]
        assert joint.nq == 1
        assert hi[joint.idx_q] == pytest.approx(description.UNLIMITED_URDF_BOUND)


def test_urdf_loads_in_yourdfpy(urdf_text, tmp_path):
    path = tmp_path / "hybrid5dof.urdf"
    path.write_text(urdf_text)
    robot = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    assert set(robot.actuated_joint_names) == {"phi1", "phi2", "phi3", "phi4", "phi5",
                                                "X1", "beta1", "s1", "X2", "beta2", "s2"}
    robot.update_cfg({"phi1": 0.3, "phi2": 0.2, "phi3": 0.5})
    T = robot.get_transform("tool", "base_link")
    pin_model = pin.buildModelFromXML(urdf_text)
    data = pin_model.createData()
    q = pin.neutral(pin_model)
    for name, value in (("phi1", 0.3), ("phi2", 0.2), ("phi3", 0.5)):
        q[pin_model.joints[pin_model.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(pin_model, data, q)
    assert np.allclose(T, data.oMf[pin_model.getFrameId("tool")].homogeneous, atol=1e-12)


def test_marker_frames_coincide_when_the_loop_is_closed(urdf_text):
    model = pin.buildModelFromXML(urdf_text)
    data = model.createData()
    phi1, phi2 = 0.7, 0.4
    L3 = REFERENCE.L3
    values = {"phi1": phi1, "phi2": phi2,
              "X1": phi1 - L3 / 2 * math.tan(phi2), "X2": phi1 + L3 / 2 * math.tan(phi2),
              "beta1": -phi2, "beta2": -phi2, "s1": L3 / (2 * math.cos(phi2)), "s2": L3 / (2 * math.cos(phi2))}
    q = pin.neutral(model)
    for name, value in values.items():
        q[model.joints[model.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(model, data, q)
    for side in (1, 2):
        a = data.oMf[model.getFrameId(f"loop_{side}_nut_side")].copy()
        b = data.oMf[model.getFrameId(f"loop_{side}_rod_side")].copy()
        assert np.linalg.norm(pin.log6(a.actInv(b)).vector) < 1e-12


def test_malformed_urdf_gives_a_model_error(tmp_path):
    with pytest.raises(ModelError, match="not well-formed XML"):
        from_urdf("<robot name='x'><link name='a'>")
    with pytest.raises(ModelError, match="expected <robot>"):
        from_urdf("<sdf/>")
    with pytest.raises(ModelError, match="URDF file not found"):
        from_urdf(tmp_path / "missing.urdf")
    broken = "<robot name='x'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>" \
             "<child link='nowhere'/></joint></robot>"
    with pytest.raises(ModelError):
        from_urdf(broken)


def test_from_urdf_loads_the_committed_description():
    robot = from_urdf(description.URDF_PATH, "tool")
    assert robot.nq == 11 and robot.tool_frame == "tool"
    with pytest.raises(ModelError, match="tool frame 'nope' is not in the model"):
        from_urdf(description.URDF_PATH, "nope")


def test_urdf_passes_urdfdom_check_urdf():
    # urdfdom's own checker (the parser behind ROS tools), shipped with pin's cmeel-urdfdom
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    tool = Path(sys.executable).parent / "check_urdf"
    checker = str(tool) if tool.exists() else shutil.which("check_urdf")
    if checker is None:
        pytest.skip("urdfdom's check_urdf is not installed")
    result = subprocess.run([checker, str(description.URDF_PATH)], capture_output=True, text=True, timeout=30)
    assert result.returncode == 0, result.stderr
    assert "Successfully Parsed XML" in result.stdout
    assert "child(1):  tool" in result.stdout
