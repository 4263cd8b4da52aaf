"""Tests of the generic URDF loader (issue 16, classes 6 and 10): encodings, binary files,
directories, inconsistent inertials, and massless moving joints, each a named ``ModelError``.

The dynamics of a small hand-written arm is checked against its hand formula, so that a loader
that mangled the inertials could not pass.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybrid5dof.errors import ModelError
from hybrid5dof.urdf_loader import from_urdf, massless_joints

_LIMIT = '<limit lower="-1" upper="1" effort="10" velocity="1"/>'


def _arm(name: str = "arm", mass: str = "2.0", inertia: str = "0.1 0.2 0.25", com: str = "0.5 0 0",
         second: str | None = None) -> str:
    """A revolute joint about z carrying one link (mass, COM, diagonal inertia), optionally a second one."""
    ixx, iyy, izz = inertia.split()
    inertial = (f'<inertial><origin xyz="{com}"/><mass value="{mass}"/>'
                f'<inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0" ixz="0" iyz="0"/></inertial>')
    extra = ""
    if second is not None:
        extra = (f'<link name="tip">{second}</link><joint name="slide" type="prismatic"><parent link="l1"/>'
                 f'<child link="tip"/><axis xyz="1 0 0"/>{_LIMIT}</joint>')
    return (f'<robot name="{name}"><link name="base"/><link name="l1">{inertial}</link>'
            f'<joint name="turn" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>'
            f"{_LIMIT}</joint>{extra}</robot>")


def test_a_consistent_arm_loads_with_its_hand_inertia():
    robot = from_urdf(_arm(), with_geometry=False)
    # M = Izz + m·r² about the joint axis (parallel-axis theorem): 0.25 + 2·0.5² = 0.75 kg·m²
    assert robot.mass_matrix(np.zeros(1))[0, 0] == pytest.approx(0.75, abs=1e-12)


@pytest.mark.parametrize("encoding", ["ISO-8859-1", "latin-1", "windows-1252", "UTF-8"])
def test_the_declared_encoding_is_honoured(tmp_path, encoding):
    text = f'<?xml version="1.0" encoding="{encoding}"?>\n' + _arm(name="bras_élévateur")
    path = tmp_path / "arm.urdf"
    path.write_bytes(text.encode(encoding))
    assert from_urdf(path, with_geometry=False).name == "bras_élévateur"


@pytest.mark.parametrize(("data", "message"), [
    (_arm(name="bras_é").encode("latin-1"), r"is not valid UTF-8 text: byte \d+ \(b'\\xe9'\).*encoding='…'"),
    (bytes(range(256)) * 4, "is a binary file"),
    (b"\x89PNG\r\n\x1a\n" + bytes(100), "is a binary file"),
    (b'<?xml version="1.0" encoding="no-such-codec"?><robot/>', "unknown encoding 'no-such-codec'"),
    (b"", "not well-formed XML"),
])
def test_undecodable_files_are_model_errors(tmp_path, data, message):
    path = tmp_path / "bad.urdf"
    path.write_bytes(data)
    with pytest.raises(ModelError, match=message):
        from_urdf(path)


def test_a_directory_is_a_model_error(tmp_path):
    with pytest.raises(ModelError, match="is a directory, not a URDF file"):
        from_urdf(tmp_path)
    with pytest.raises(ModelError, match="is a directory"):
        from_urdf(str(tmp_path))


@pytest.mark.parametrize(("changes", "message"), [
    ({"mass": "-1.0"}, "link 'l1': mass must be ≥ 0 kg, got -1.0"),
    ({"inertia": "0.1 0.2 -0.25"}, "not positive semi-definite"),
    ({"inertia": "0.1 0.1 0.5"}, "violate the triangle inequality"),
    ({"mass": "nan"}, "must be finite"),
    ({"mass": "heavy"}, "value='heavy' must be a number"),
    ({"com": "0.5 0"}, "xyz='0.5 0' must be 3 numbers"),
])
def test_inconsistent_inertials_are_refused_naming_the_link(changes, message):
    with pytest.raises(ModelError, match=message):
        from_urdf(_arm(**changes), with_geometry=False)


def test_an_inconsistent_fixed_link_is_refused_too():
    """Pinocchio merges fixed links into their parent: the check reads every <inertial> of the file."""
    bad = ('<link name="plate"><inertial><mass value="-0.5"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" '
           'iyz="0"/></inertial></link><joint name="fix" type="fixed"><parent link="l1"/><child link="plate"/>'
           "</joint></robot>")
    with pytest.raises(ModelError, match="link 'plate': mass must be ≥ 0 kg"):
        from_urdf(_arm().replace("</robot>", bad), with_geometry=False)


def test_a_massless_moving_joint_is_named():
    robot = from_urdf(_arm(second=""), with_geometry=False)  # the prismatic 'slide' moves a massless 'tip'
    assert massless_joints(robot.model) == [("slide", ["tip"])]
    with pytest.raises(ModelError, match=r"joint 'slide' moves no mass \(links \['tip'\]"):
        robot.forward_dynamics(np.zeros(2), np.zeros(2), np.zeros(2))
    with pytest.raises(ModelError, match="joint 'slide' moves no mass"):
        from_urdf(_arm(second=""), with_geometry=False, require_mass=True)


def test_a_massive_second_link_is_not_flagged():
    tip = '<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
    robot = from_urdf(_arm(second=tip), with_geometry=False, require_mass=True)
    assert massless_joints(robot.model) == []
    acc = robot.forward_dynamics(np.zeros(2), np.zeros(2), np.array([0.0, 1.0]))
    assert np.all(np.isfinite(acc))
