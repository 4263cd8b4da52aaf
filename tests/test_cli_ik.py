"""Tests of ``hybrid5dof ik``: hand-computed answers, units flags, branches, exit codes."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from hybrid5dof.cli import main
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

L0, L1, L3 = REFERENCE.L0, REFERENCE.L1, REFERENCE.L3


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert main(["ik", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_answer_matches_hand_formulas(capsys) -> None:
    result = run_json(capsys, "0.1", "-1.0", "-1.5", "--psi", "0.3", "--phi5", "-0.5")
    (solution,) = result["solutions"]
    phi2 = -math.asin(0.1 / L1)
    phi1 = 1.0 - L1 * math.cos(phi2)
    assert solution["phi1_m"] == pytest.approx(phi1, abs=1e-12)
    assert solution["phi2_rad"] == pytest.approx(phi2, abs=1e-12)
    assert solution["phi2_deg"] == pytest.approx(math.degrees(phi2), abs=1e-9)
    assert solution["phi3_m"] == pytest.approx(1.5 - L0, abs=1e-12)
    assert solution["phi4_rad"] == pytest.approx(0.3 - phi2, abs=1e-12)
    assert solution["phi5_rad"] == pytest.approx(-0.5, abs=1e-12)
    assert solution["X1_m"] == pytest.approx(phi1 - 0.5 * L3 * math.tan(phi2), abs=1e-12)
    assert solution["X2_m"] == pytest.approx(phi1 + 0.5 * L3 * math.tan(phi2), abs=1e-12)
    assert solution["within_limits"] and solution["within_screw_stroke"]


def test_mm_and_deg_flags_convert_at_the_boundary(capsys) -> None:
    si = run_json(capsys, "0.1", "-1.0", "-1.5", "--psi", "0.5235987755982988")
    scaled = run_json(capsys, "100", "-1000", "-1500", "--mm", "--deg", "--psi", "30")
    assert scaled["solutions"][0]["q"] == pytest.approx(si["solutions"][0]["q"], abs=1e-12)


def test_all_branches_adds_the_out_of_limit_solution(capsys) -> None:
    result = run_json(capsys, "0.1", "-1.0", "-1.5", "--all-branches")
    assert len(result["solutions"]) == 2
    second = result["solutions"][1]
    assert not second["within_limits"]
    assert second["phi2_rad"] == pytest.approx(-(math.pi - math.asin(0.1 / L1)), abs=1e-12)
    assert second["X1_m"] is None  # |φ2| > 90°: beyond the parallel singularity


def test_text_output_lists_joints_and_actuators(capsys) -> None:
    assert main(["ik", "0", "-1.0", "-1.5"]) == 0
    out = capsys.readouterr().out
    assert "phi1 = 0.550000 m" in out and "phi2 = +0.000000 rad (+0.0000°)" in out
    assert "actuators: X1 = 0.550000 m, X2 = 0.550000 m" in out


def test_unreachable_exits_2_with_reason(capsys) -> None:
    assert main(["ik", "0.1", "-1.0", "-3.0"]) == 2
    err = capsys.readouterr().err
    assert "phi3 = 1.915 m is outside [0, 1.2] m by 0.715 m" in err
    assert main(["ik", "0.6", "-1.0", "-1.5"]) == 2
    assert "exceeds the arm length" in capsys.readouterr().err


def test_installed_entry_point() -> None:
    executable = Path(sys.executable).parent / "hybrid5dof"
    if not executable.exists():
        pytest.skip(f"console script not installed at {executable}")
    done = subprocess.run([str(executable), "ik", "0", "-1.0", "-3.0"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert "hybrid5dof ik: error:" in done.stderr and "phi3" in done.stderr
