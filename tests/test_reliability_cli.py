"""Issue 16 at the command line: every bad input a one-line error with exit code 1 or 2, no traceback.

Classes covered: 1 (outputs that cannot be written, for every command that writes), 4 (runs and
samplings too large for memory, refused before allocating, with the estimate and the limit),
8 (``info`` outside the limits, ``--voxel 0`` before the sampling, negative numbers in scientific
notation as flag values) and the CLI's own safety nets (OSError, MemoryError, signals).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from helpers import BAD_OUTPUT_CASES, bad_output_paths

from hybrid5dof.cli import main

#: The commands that write a directory of outputs, with flags making them quick.
DIRECTORY_COMMANDS = {
    "simulate": ["simulate", "--duration", "0.01", "--no-progress"],
    "demo": ["demo", "--no-progress"],
    "pid-step": ["pid-step"],
    "size": ["size"],
    "retime": ["retime", "--trajectory", "saddle"],
}

#: The commands that write one file, with the flag naming it (last) and the file's suffix.
FILE_COMMANDS = {
    "workspace": (["workspace", "--samples", "1000", "--out"], ".png"),
    "equations": (["equations", "--out"], ".txt"),
    "study --out": (["study", "monte-carlo", "--samples", "2", "--duration", "0.05", "--out"], ".csv"),
    "study --plot": (["study", "monte-carlo", "--samples", "2", "--duration", "0.05", "--plot"], ".png"),
    "simulate --html": (["simulate", "--duration", "0.01", "--no-progress", "--html"], ".html"),
}


def _forbid_sampling(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make any workspace sampling fail the test: the checks must come before it."""
    import importlib

    modules = []
    for name in ("hybrid5dof.workspace", "hybrid5dof.machines.hybrid5dof.workspace"):
        try:  # every module imported before any is patched: none may bind the stand-in at its import
            modules.append(importlib.import_module(name))
        except ImportError:
            continue
    for module in modules:
        monkeypatch.setattr(module, "sample_workspace", lambda *a, **k: pytest.fail("sampled before the check"),
                            raising=False)


def _one_line_error(capsys: pytest.CaptureFixture[str], command: str) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"hybrid5dof {command}: error: "), err
    return lines[0]


def _bad_directories(tmp_path: Path) -> dict[str, Path]:
    blocker = tmp_path / "a_file"
    blocker.write_text("in the way")
    return {"a file": blocker, "under a file": blocker / "out", "read-only /sys": Path("/sys/hybrid5dof_h16")}


@pytest.mark.parametrize("case", ["a file", "under a file", "read-only /sys"])
@pytest.mark.parametrize("command", list(DIRECTORY_COMMANDS))
def test_an_output_directory_that_cannot_be_created_is_refused_before_any_work(tmp_path, capsys, command, case):
    out = _bad_directories(tmp_path)[case]
    if case == "read-only /sys" and not Path("/sys/kernel").is_dir():
        pytest.skip("needs the read-only /sys")
    assert main([*DIRECTORY_COMMANDS[command], "--out", str(out)]) == 2
    line = _one_line_error(capsys, command)
    assert "cannot create the output directory --out" in line and str(out) in line


@pytest.mark.parametrize("command", ["simulate", "pid-step"])
def test_an_output_file_blocked_inside_the_directory_is_a_clean_error(tmp_path, capsys, command):
    """The directory exists but a file inside it cannot be written: a directory has its name."""
    name = {"simulate": "history.csv", "pid-step": "pid_step.png"}[command]
    (tmp_path / name).mkdir()
    assert main([*DIRECTORY_COMMANDS[command], "--out", str(tmp_path)]) == 2
    line = _one_line_error(capsys, command)
    assert str(tmp_path / name) in line and "is a directory" in line


@pytest.mark.parametrize("case", BAD_OUTPUT_CASES)
@pytest.mark.parametrize("command", list(FILE_COMMANDS))
def test_an_output_file_path_is_checked_before_any_work(tmp_path, capsys, monkeypatch, command, case):
    _forbid_sampling(monkeypatch)
    argv, suffix = FILE_COMMANDS[command]
    path, reason = bad_output_paths(tmp_path, suffix)[case]
    extra = ["--out", str(tmp_path / "run")] if command == "simulate --html" else []
    assert main([*argv, str(path), *extra]) == 2
    line = _one_line_error(capsys, argv[0])
    assert reason in line and str(path) in line and argv[-1] in line
    assert not (tmp_path / "missing").exists()  # a file's missing directory is never created
    assert not (tmp_path / "run" / "history.csv").exists()  # refused before the simulation


# -- class 4: memory -------------------------------------------------------------------------------

@pytest.mark.parametrize("flags", [["--dt", "1e-9"], ["--duration", "1e7"], ["--dt", "1e-7", "--duration", "100"]])
def test_simulate_too_long_for_memory_is_refused_with_the_estimate(tmp_path, capsys, flags):
    assert main(["simulate", "--no-progress", "--out", str(tmp_path), *flags]) == 2
    line = _one_line_error(capsys, "simulate")
    assert "needs ≈" in line and ("TiB" in line or "GiB" in line)
    assert "over the limit of 4 GiB" in line and "HYBRID5DOF_MEMORY_LIMIT" in line


def test_the_memory_limit_is_configurable(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("HYBRID5DOF_MEMORY_LIMIT", "64K")
    assert main(["simulate", "--no-progress", "--duration", "1", "--out", str(tmp_path)]) == 2
    assert "over the limit of 64 KiB" in _one_line_error(capsys, "simulate")
    monkeypatch.setenv("HYBRID5DOF_MEMORY_LIMIT", "lots")
    assert main(["simulate", "--no-progress", "--duration", "1", "--out", str(tmp_path)]) == 2
    assert "HYBRID5DOF_MEMORY_LIMIT='lots' must be a positive size" in _one_line_error(capsys, "simulate")


@pytest.mark.parametrize("samples", ["100000000", "10000000000"])
def test_workspace_too_many_samples_is_refused_before_sampling(capsys, monkeypatch, samples):
    _forbid_sampling(monkeypatch)
    assert main(["workspace", "--samples", samples]) == 2
    line = _one_line_error(capsys, "workspace")
    assert f"--samples {int(samples):,}" in line and "needs ≈" in line and "limit" in line


# -- class 8: messages that name the right thing ------------------------------------------------------

@pytest.mark.parametrize(("argv", "expected"), [
    (["0.6", "30", "0.6", "0", "0"],
     "phi2 = 30 rad is outside its limits [-0.925025, 0.925025] rad (given in degrees? add --deg)"),
    (["600", "0.1", "0.6", "0", "0"], "phi1 = 600 m is outside its limits [-0.2, 1.8] m (given in mm? add --mm)"),
    (["0.6", "0.1", "1.5", "0", "0"], "phi3 = 1.5 m is outside its limits [0, 1.2] m"),
    (["0.6", "60", "0.6", "0", "0", "--deg"], "phi2 = 1.0472 rad is outside its limits [-0.925025, 0.925025] rad"),
])
def test_info_warns_about_a_configuration_outside_the_limits(capsys, argv, expected):
    assert main(["info", *argv]) == 0
    out = capsys.readouterr().out
    assert f"warning: {expected}" in out
    assert out.count("warning:") == 1
    if "--deg" in argv or "1.5" in argv:
        assert "add --" not in out  # no unit hint when the flag was given or the value is plausible


def test_info_in_limits_has_no_warning_and_json_lists_none(capsys):
    assert main(["info", "0.6", "0.1", "0.6", "3", "-3"]) == 0
    assert "warning" not in capsys.readouterr().out
    assert main(["info", "0.6", "0.1", "0.6", "0", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["outside_limits"] == []


@pytest.mark.parametrize("voxel", ["0", "-0.05", "nan", "inf"])
def test_workspace_voxel_is_refused_before_the_sampling(capsys, monkeypatch, voxel):
    _forbid_sampling(monkeypatch)
    assert main(["workspace", "--voxel", voxel]) == 2
    assert "--voxel" in _one_line_error(capsys, "workspace")


@pytest.mark.parametrize(("flags", "message"), [
    (["--dt", "-1e-3"], "dt must be > 0 s, got -0.001"),
    (["--dt", "-1E-3"], "dt must be > 0 s, got -0.001"),
    (["--duration", "-2.5e-1"], "-0.25"),
    (["--mass-error", "-2e0"], "mass error must be > -1"),
])
def test_negative_numbers_in_scientific_notation_reach_the_checks(tmp_path, capsys, flags, message):
    assert main(["simulate", "--no-progress", "--out", str(tmp_path), *flags]) == 2
    line = _one_line_error(capsys, "simulate")
    assert message in line and "expected one argument" not in line


def test_negative_scientific_positionals_parse(capsys):
    assert main(["info", "0.6", "-1e-1", "0.6", "-2.5E-1", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["q"][1] == pytest.approx(-0.1)


# -- the CLI's safety nets -------------------------------------------------------------------------

@pytest.mark.parametrize(("raised", "code", "text"), [
    (OSError(28, "No space left on device"), 1, "No space left on device"),
    (MemoryError(), 1, "out of memory"),
    (PermissionError(13, "Permission denied", "/somewhere"), 1, "Permission denied"),
])
def test_unexpected_system_errors_are_one_line(capsys, monkeypatch, raised, code, text):
    import hybrid5dof.cli.info as info

    def boom(*args, **kwargs):
        raise raised

    monkeypatch.setattr(info, "summary", boom)
    assert main(["info"]) == code
    assert text in _one_line_error(capsys, "info")


@pytest.mark.parametrize(("flags", "warned"), [
    (["--psi", "30"], "--psi 30 rad is more than a full turn (given in degrees? add --deg)"),
    (["--phi5", "-90"], "--phi5 -90 rad is more than a full turn"),
    (["--psi", "30", "--deg"], None),
    (["--psi", "1.5"], None),
])
def test_ik_warns_about_angles_that_look_like_degrees(capsys, flags, warned):
    assert main(["ik", "0", "-1.0", "-1.6", *flags]) == 0
    err = capsys.readouterr().err
    assert (f"warning: {warned}" in err) if warned else err == ""


@pytest.mark.parametrize(("module", "extra"), [("sympy", "symbolic"), ("dask.distributed", "studies"),
                                               ("pyarrow", "studies")])
def test_a_missing_optional_dependency_names_its_extra(capsys, monkeypatch, module, extra):
    import hybrid5dof.cli.info as info

    def missing(*args, **kwargs):
        raise ModuleNotFoundError(f"No module named {module!r}", name=module)

    monkeypatch.setattr(info, "summary", missing)
    assert main(["info"]) == 1
    assert f"pip install 'hybrid5dof[{extra}]'" in _one_line_error(capsys, "info")


def test_a_missing_core_module_keeps_its_traceback(monkeypatch):
    import hybrid5dof.cli.info as info

    def broken(*args, **kwargs):
        raise ModuleNotFoundError("No module named 'hybrid5dof.nowhere'", name="hybrid5dof.nowhere")

    monkeypatch.setattr(info, "summary", broken)
    with pytest.raises(ModuleNotFoundError):
        main(["info"])


@pytest.mark.parametrize(("command", "flag", "value", "parsed"), [
    (["toolpath", "part.apt"], "--part-origin", "-10,-1000,-1950", "-10,-1000,-1950"),
    (["toolpath", "part.nc", "--part-origin", "0,0,0"], "--tool-axis", "-1,0,0", "-1,0,0"),
    (["toolpath", "part.apt", "--part-origin", "0,0,0"], "--cutting-force", "-50,0,200", "-50,0,200"),
    (["toolpath", "part.apt"], "--part-origin", "-1e1,-1E3,-1.95e3", "-1e1,-1E3,-1.95e3"),
    (["simulate"], "--initial-offset", "-0.05,0,0,0,0", [-0.05, 0.0, 0.0, 0.0, 0.0]),
    (["simulate"], "--initial-offset", "-.05,-1e-2,0,0,-0.2", [-0.05, -0.01, 0.0, 0.0, -0.2]),
])
def test_number_lists_starting_with_a_minus_sign_are_flag_values(command, flag, value, parsed):
    from hybrid5dof.cli import build_parser

    parser = build_parser()
    dest = flag.lstrip("-").replace("-", "_")
    spaced = parser.parse_args([*command, flag, value])  # once: "expected one argument"
    assert getattr(spaced, dest) == parsed
    assert vars(parser.parse_args([*command, f"{flag}={value}"])) == vars(spaced)  # the = form as before


def test_a_negative_initial_offset_without_equals_sign_runs(tmp_path, capsys):
    # the offset is the tracking error at t = 0: |Δq| on φ1 and φ3 (what the = form gives, test_figures)
    code = main(["simulate", "--duration", "0.05", "--initial-offset", "-0.02,0,0.01,0,0", "--out", str(tmp_path),
                 "--json", "--no-progress"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["max_error"][0] == pytest.approx(0.02) and summary["max_error"][2] == pytest.approx(0.01)


def test_a_bad_list_starting_with_a_minus_sign_gets_the_flags_own_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as refused:  # argparse's usage error, from the flag's type
        main(["simulate", "--initial-offset", "-0.1,abc", "--out", str(tmp_path)])
    assert refused.value.code == 2
    err = capsys.readouterr().err
    assert "argument --initial-offset: expected comma-separated finite numbers (m or rad), got '-0.1,abc'" in err
    program = tmp_path / "part.apt"
    program.write_text("UNITS/MM\nFEDRAT/600\nGOTO/0,0,0\nGOTO/10,0,0\n")
    assert main(["toolpath", str(program), "--part-origin", "-10,x,5", "--out", str(tmp_path / "x")]) == 2
    assert "--part-origin needs three comma-separated numbers like 0,-1000,-1950, got '-10,x,5'" in _one_line_error(
        capsys, "toolpath")


@pytest.mark.parametrize(("argv", "words"), [
    (["simulate", "--out", "", "--duration", "0.01", "--no-progress"], "--out is an empty name"),
    (["size", "--dt", "100"], r"--dt 100 s leaves 1 samples .* needs ≥ 100 \(--dt ≤ 0.12 s\)"),
    (["retime", "--grid", "100000000"], r"--grid must lie in \[10, 100000\] path points"),
    (["simulate", "--initial-offset", "10,0,0,0,0", "--duration", "0.01", "--no-progress"],
     r"puts joint phi1 at 9.95 m, outside its range \[-0.2, 1.8\] m"),
])
def test_values_that_would_give_meaningless_runs_are_refused(tmp_path, capsys, argv, words):
    if "--out" not in argv and argv[0] != "size":
        argv = [*argv, "--out", str(tmp_path / "x")]
    assert main(argv) == 2
    assert re.search(words, _one_line_error(capsys, argv[0]))
