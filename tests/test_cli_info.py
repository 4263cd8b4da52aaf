"""Tests of ``hybrid5dof info``: the tool pose against the hand formulas of SPEC §4, unit flags,
and bad input (exit code 2 with the reason)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hybrid5dof.cli import main
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

L0, L1 = REFERENCE.L0, REFERENCE.L1


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert main(["info", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_pose_and_model_summary_match_spec(capsys) -> None:
    info = run_json(capsys, "0.3", "0.5", "0.2", "0.1", "0.0")
    # p = [−L1 sin φ2, −φ1 − L1 cos φ2, −φ3 − L0]; φ5 = 0: R = [[−sψ, −cψ, 0], [−cψ, sψ, 0], [0, 0, −1]]
    assert info["tool_position_m"] == pytest.approx([-L1 * math.sin(0.5), -0.3 - L1 * math.cos(0.5), -0.2 - L0])
    psi = 0.6
    expected_R = [[-math.sin(psi), -math.cos(psi), 0.0], [-math.cos(psi), math.sin(psi), 0.0], [0.0, 0.0, -1.0]]
    np.testing.assert_allclose(info["tool_rotation"], expected_R, atol=1e-12)
    assert info["nq"] == info["nv"] == 5 and info["joints"] == ["phi1", "phi2", "phi3", "phi4", "phi5"]
    assert info["moving_mass_kg"] == pytest.approx(121.5, abs=1e-9)  # SPEC §3
    assert info["q_lower"][3] is None and info["q_upper"][4] is None  # φ4, φ5 unlimited
    assert info["q_upper"][1] == pytest.approx(math.radians(53.0))


def test_mm_and_deg_flags_convert_at_the_boundary(capsys) -> None:
    si = run_json(capsys, "0.3", "0.5", "0.2", "0.1", "-1.0")
    scaled = run_json(capsys, "300", str(math.degrees(0.5)), "200", str(math.degrees(0.1)),
                      str(math.degrees(-1.0)), "--mm", "--deg")
    assert scaled["q"] == pytest.approx(si["q"], abs=1e-12)
    assert scaled["tool_position_m"] == pytest.approx(si["tool_position_m"], abs=1e-12)


def test_text_output(capsys) -> None:
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "M[0,0] (mass carried by phi1) = 121.5000 kg" in out and "phi4: unlimited" in out


@pytest.mark.parametrize(("argv", "count"), [(["1", "2", "3", "--deg"], 3), (["1", "--mm"], 1), (["1", "2", "3"], 3)])
def test_wrong_number_of_joints_exits_2(capsys, argv, count) -> None:
    assert main(["info", *argv]) == 2
    expected = f"q (phi1 phi2 phi3 phi4 phi5) must have shape (5,), got shape ({count},)"
    assert expected in capsys.readouterr().err


def test_non_finite_joint_exits_2(capsys) -> None:
    assert main(["info", "nan", "0", "0", "0", "0"]) == 2
    assert "must be finite; entry (0,) is nan" in capsys.readouterr().err
