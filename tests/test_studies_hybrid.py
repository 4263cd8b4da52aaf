"""The hybrid machine's studies (machines/hybrid5dof/studies.py, study_plants.py) and ``hybrid5dof study``.

Everything here runs in this process (``executor="serial"``) on short stretches (0.2 s) of the
saddle; the executors themselves are tested in test_studies.py.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

import hybrid5dof
from hybrid5dof.errors import InvalidInput, InvalidParameters
from hybrid5dof.machines.hybrid5dof.params import REFERENCE
from hybrid5dof.machines.hybrid5dof.study_plants import design_params, draw_plant
from hybrid5dof.studies import monte_carlo, point_seed, sweep

SHORT = {"duration": 0.2, "executor": "serial", "progress": False}


# -- plants and designs ---------------------------------------------------------------------------
def test_draw_plant_stays_within_its_bounds_and_spares_massless_links():
    plant, drawn = draw_plant(REFERENCE, 42, mass_error=0.2, com_error=0.01, friction_error=3.0, nut_mass_error=0.1)
    nominal_masses = np.array(REFERENCE.link_masses)
    scales = np.array(plant.link_masses)[1:] / nominal_masses[1:]
    assert np.all(np.abs(scales - 1.0) <= 0.2) and np.ptp(scales) > 0  # per link, not one common factor
    for k in range(1, 5):  # inertia scaled with the mass: same shape, uniformly denser
        expected = scales[k - 1] * np.array(REFERENCE.link_inertias[k])
        np.testing.assert_allclose(np.array(plant.link_inertias[k]), expected, rtol=1e-12)
    shifts = np.array(plant.link_coms) - np.array(REFERENCE.link_coms)
    assert np.all(np.abs(shifts) <= 0.01) and np.all(shifts[0] == 0.0)  # link 1 is massless: untouched
    assert plant.link_masses[0] == 0.0 and drawn["mass_scale_1"] == 1.0
    added = np.array(plant.viscous_friction) - np.array(REFERENCE.viscous_friction)
    assert np.all((added >= 0.0) & (added <= 3.0))
    assert abs(plant.nut_block_mass / REFERENCE.nut_block_mass - 1.0) <= 0.1
    assert drawn["com_shift_m_3"] == pytest.approx(np.linalg.norm(shifts[2]), rel=1e-12)


def test_draws_depend_only_on_the_seed_and_one_bound_never_moves_another():
    mass_only, _ = draw_plant(REFERENCE, 9, mass_error=0.2)
    with_com, _ = draw_plant(REFERENCE, 9, mass_error=0.2, com_error=0.02)
    again, _ = draw_plant(REFERENCE, 9, mass_error=0.2)
    assert mass_only == again and mass_only.link_masses == with_com.link_masses
    assert draw_plant(REFERENCE, 10, mass_error=0.2)[0] != mass_only
    assert draw_plant(REFERENCE, 3)[0] == REFERENCE  # no error: the nominal machine


@pytest.mark.parametrize("bounds, fragment", [
    ({"mass_error": 1.0}, "mass_error must be in"), ({"com_error": -0.1}, "com_error must be ≥ 0"),
    ({"nut_mass_error": float("nan")}, "nut_mass_error"),
])
def test_bad_error_bounds_are_refused(bounds, fragment):
    with pytest.raises(InvalidInput, match=fragment):
        draw_plant(REFERENCE, 0, **bounds)


def test_design_params_sets_fields_limits_and_masses():
    p = design_params(REFERENCE, {"L1": 0.5, "phi3_max": 1.0, "link_mass_2": 100.0, "kp": 9.0, "controller": "x"})
    assert p.L1 == 0.5 and p.q_upper[2] == 1.0 and p.q_lower == REFERENCE.q_lower
    factor = 100.0 / 83.025
    assert p.link_masses[1] == pytest.approx(100.0)
    np.testing.assert_allclose(np.array(p.link_inertias[1]), factor * np.array(REFERENCE.link_inertias[1]), rtol=1e-12)
    assert design_params(REFERENCE, {"kp": 3.0}) is REFERENCE
    with pytest.raises(InvalidInput, match="link 1 is massless"):
        design_params(REFERENCE, {"link_mass_1": 2.0})
    with pytest.raises(InvalidParameters, match="screw_stroke"):
        design_params(REFERENCE, {"L3": 5.0})  # screws too short for that spacing


# -- Monte-Carlo ----------------------------------------------------------------------------------
def test_monte_carlo_rows_match_a_direct_simulation_of_the_same_plant():
    table = monte_carlo(2, mass_error=0.3, seed=5, controllers=["computed-torque"], **SHORT)
    assert list(table["sample"]) == [0, 1] and list(table["seed"]) == [point_seed(5, 0), point_seed(5, 1)]
    robot = hybrid5dof.load()
    path = hybrid5dof.trajectory.saddle()
    plant, _ = draw_plant(REFERENCE, point_seed(5, 1), mass_error=0.3)
    controller = hybrid5dof.control.ComputedTorque(robot)
    summary = hybrid5dof.simulate(robot, path, controller, 1e-3, plant=hybrid5dof.load(plant), duration=0.2).summary()
    row = table.iloc[1]
    # the batch computes the tool error in its kernel (closed-form tool point), the History with numpy
    assert row["max_tool_error_m"] == pytest.approx(summary["max_tool_error_m"], rel=1e-12, abs=0)
    assert row["rms_tool_error_m"] == pytest.approx(summary["rms_tool_error_m"], rel=1e-12, abs=0)
    for j, name in enumerate(robot.joint_names):
        assert row[f"peak_tau_{name}"] == pytest.approx(summary["peak_tau"][j], rel=1e-12, abs=0)
    assert row["peak_screw_force_N"] == pytest.approx(max(summary["peak_screw_force_N"]), rel=1e-12, abs=0)
    assert row["feasible"] and row["first_violation"] == "" and row["error"] == ""
    p = REFERENCE  # the workspace by hand: L1 (sin φ2max − sin φ2min) Δφ1 Δφ3
    volume = p.L1 * (math.sin(p.q_upper[1]) - math.sin(p.q_lower[1])) * (p.q_upper[0] - p.q_lower[0]) * (
        p.q_upper[2] - p.q_lower[2])
    assert row["workspace_volume_m3"] == pytest.approx(volume, rel=1e-12)
    assert 0.0 < row["min_manipulability"] < math.inf


def test_exact_model_tracks_perfectly_and_model_error_does_not():
    exact = monte_carlo(1, seed=1, **SHORT)  # no error: the computed torque's error dynamics start at rest
    wrong = monte_carlo(1, mass_error=0.3, seed=1, **SHORT)
    assert exact.loc[0, "max_tool_error_m"] < 1e-9
    assert wrong.loc[0, "max_tool_error_m"] > 1e-5


# -- sweeps and failures --------------------------------------------------------------------------
def test_sweep_rows_name_their_design_and_keep_failures():
    table = sweep({"L1": [0.40, 0.45], "L3": [0.42, 5.0]}, **SHORT)
    assert list(zip(table["L1"], table["L3"], strict=True)) == [(0.40, 0.42), (0.40, 5.0), (0.45, 0.42), (0.45, 5.0)]
    bad = table[table["L3"] == 5.0]
    assert all(bad["error"].str.startswith("InvalidParameters: screw_stroke"))
    short_arm = table.iloc[0]  # L1 = 0.40: the saddle needs |φ2| beyond its 53° limit
    assert short_arm["error"].startswith("InfeasibleTrajectory") and not short_arm["feasible"]
    assert "phi2" in short_arm["first_violation"] and np.isnan(short_arm["max_tool_error_m"])
    assert short_arm["workspace_volume_m3"] == pytest.approx(table.iloc[2]["workspace_volume_m3"] * 0.40 / 0.45)
    assert table.iloc[2]["error"] == "" and table.iloc[2]["feasible"]


def test_sweep_over_gains_with_perturbed_plants_refuses_a_gain_a_controller_lacks():
    table = sweep({"kd": [6.0, 14.0]}, controllers=["computed-torque", "sliding-mode"], samples=2,
                  mass_error=0.2, seed=2, **SHORT)
    assert len(table) == 8 and set(table["error"]) == {""}
    # the same sample is the same plant at every grid point (common random numbers)
    assert table.groupby("sample")["mass_scale_2"].nunique().eq(1).all()
    refused = sweep({"kp": [9.0]}, controllers=["sliding-mode"], **SHORT)
    assert "does not use kp" in refused.loc[0, "error"]


@pytest.mark.parametrize("call, fragment", [
    (lambda: sweep({"arm": [1.0]}, **SHORT), "unknown sweep parameter"),
    (lambda: sweep({"L1": []}, **SHORT), "at least one value"),
    (lambda: monte_carlo(0, **SHORT), "samples must be"),
    (lambda: monte_carlo(1, controllers=["pid"], **SHORT), "unknown controllers"),
    (lambda: monte_carlo(1, trajectory="circle", **SHORT), "unknown trajectory"),
])
def test_bad_study_arguments_are_refused(call, fragment):
    with pytest.raises(InvalidInput, match=fragment):
        call()


def test_a_chunk_runs_through_simulate_batch_when_it_exists(monkeypatch):
    per_point = monte_carlo(3, mass_error=0.2, seed=4, controllers=["computed-torque", "sliding-mode"], **SHORT)
    calls = []

    def simulate_batch(robot, trajectory, controller, *, dt, plants, duration=None, closed_loop=False):
        calls.append(len(plants))
        return [hybrid5dof.simulate(robot, trajectory, controller, dt, plant=hybrid5dof.load(p), duration=duration)
                for p in plants]

    monkeypatch.setattr(hybrid5dof, "simulate_batch", simulate_batch, raising=False)
    batched = monte_carlo(3, mass_error=0.2, seed=4, controllers=["computed-torque", "sliding-mode"], chunk_size=6,
                          **SHORT)
    assert calls == [3, 3]  # one batch per controller in the chunk
    pd.testing.assert_frame_equal(batched, per_point)


# -- CLI ------------------------------------------------------------------------------------------
def test_cli_monte_carlo_writes_rows_and_a_plot_and_resumes(tmp_path, capsys):
    from hybrid5dof.cli import main

    out, plot = tmp_path / "mc.csv", tmp_path / "mc.png"
    argv = ["study", "monte-carlo", "--samples", "2", "--mass-error", "0.2", "--seed", "3", "--controller",
            "computed-torque", "--duration", "0.2", "--out", str(out), "--plot", str(plot), "--workers", "1",
            "--no-progress"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "2 points: 2 ran, 0 failed" in text and "computed-torque: max tool error median" in text
    assert len(pd.read_csv(out)) == 2 and plot.stat().st_size > 1000
    assert main(argv[:-5] + argv[-3:]) == 0 and len(pd.read_csv(out)) == 2  # resumed (no --plot): nothing added


def test_cli_sweep_json_summary_and_bad_flags(tmp_path, capsys):
    from hybrid5dof.cli import main
    from hybrid5dof.cli.study import parse_param

    assert parse_param("L1=0.40:0.50:3") == ("L1", [0.40, 0.45, 0.50])
    argv = ["study", "sweep", "--param", "L1=0.45,0.46", "--param", "L3=0.42", "--duration", "0.2", "--workers", "1",
            "--json", "--plot", str(tmp_path / "s.png")]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["points"] == 2 and summary["ran"] == 2
    assert summary["controllers"]["computed-torque"]["best"]["L1"] in (0.45, 0.46)
    assert (tmp_path / "s.png").exists()
    assert main(["study", "sweep", "--param", "L1=abc"]) == 2
    assert "--param 'L1=abc'" in capsys.readouterr().err
    assert main(["study", "sweep", "--param", "L1=0.45", "--out", str(tmp_path / "x.txt")]) == 2


def test_drive_controllers_in_a_study_run_on_the_drive_plant_and_the_closed_loop():
    """Once the study ran the cascade on plants without the drives' inertia (and without the closed loop)."""
    from hybrid5dof.machines.hybrid5dof import drive_control

    options = {"controllers": ["actuator-pid"], "duration": 0.05, "progress": False, "workers": 1}
    refused = monte_carlo(1, **options)
    assert "run it with closed_loop=True" in refused.iloc[0]["error"]
    table = monte_carlo(1, closed_loop=True, **options)
    robot, path = hybrid5dof.load(), hybrid5dof.trajectory.saddle()
    cascade = drive_control.actuator_pid(robot, path.joint(0.0).q)
    direct = hybrid5dof.simulate(robot, path, cascade, 1e-3, duration=0.05, closed_loop=True,
                                 plant=drive_control.drive_plant(REFERENCE)).summary()
    assert table.iloc[0]["max_tool_error_m"] == pytest.approx(direct["max_tool_error_m"], rel=1e-9)
