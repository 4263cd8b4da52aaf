"""Issue 16, class 3: a diverging run raises ``SimulationDiverged`` with the time and the joint,
and keeps its History up to the last valid sample (``exc.history``; the CLI writes it to --out).

Cases: a step far too large (the serial chain swings φ2 past ±90° in one step), a plant 51× heavier
than the controller's model (φ2 sags past the parallel pair's singularity), and a plant 100× lighter
(the effective gains explode: the integrator's divergence threshold trips first).
"""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from hybrid5dof import control, trajectory
from hybrid5dof.cli import main
from hybrid5dof.errors import SimulationDiverged
from hybrid5dof.simulation import simulate

#: The parallel pair's singularity as SPEC §4 states it: the swing rod parallel to the screws at 90°;
#: the toolkit refuses from 89.9° on.
SINGULAR_DEG = 89.9


def _plant(robot, error):
    from hybrid5dof.machines.hybrid5dof.perturbed import mass_perturbed
    from hybrid5dof.machines.hybrid5dof.serial import load

    return load(mass_perturbed(robot.params, error))


def _check_partial(history, fail_time, dt):
    """The kept run: every sample before the failure, finite, inside the valid region."""
    assert history is not None
    assert history.t[-1] == pytest.approx(fail_time - dt, abs=1e-12)
    assert np.all(np.isfinite(history.q)) and np.all(np.isfinite(history.qd)) and np.all(np.isfinite(history.tau))
    assert np.all(np.abs(np.degrees(history.q[:, 1])) < SINGULAR_DEG)
    assert np.allclose(np.diff(history.t), dt)


def test_a_step_too_large_leaves_the_valid_region_at_the_first_step(robot):
    with pytest.raises(SimulationDiverged) as info:
        simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), 0.5)
    message = str(info.value)
    assert "simulation diverged at t = 0.5 s (sample 1)" in message
    assert "phi2 = " in message and "89.9°" in message and "reduce dt" in message
    history = info.value.history
    assert history.n_steps == 0 and history.t.tolist() == [0.0]


@pytest.mark.parametrize(("error", "cause"), [
    (50.0, "it left the valid region of the hybrid5dof machine: phi2 = "),
    (-0.99, "phi1 velocity = "),  # the effective gains ×100: beyond RK4's stability at dt = 1 ms
])
def test_a_wrong_plant_diverges_with_time_joint_and_the_run_kept(robot, error, cause):
    dt = 1e-3
    with pytest.raises(SimulationDiverged) as info:
        simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), dt, duration=0.5,
                 plant=_plant(robot, error))
    message = str(info.value)
    assert cause in message
    fail_time = float(message.split("at t = ")[1].split(" s")[0])
    assert 0.0 < fail_time < 0.5
    _check_partial(info.value.history, fail_time, dt)
    # the region case: the next sample (not kept) is the first at or past the singularity
    if error > 0:
        phi2 = float(message.split("phi2 = ")[1].split(" rad")[0])
        assert abs(math.degrees(phi2)) >= SINGULAR_DEG


@pytest.mark.parametrize(("flags", "written"), [(["--dt", "0.5"], False),
                                                (["--mass-error", "50", "--duration", "0.5"], True)])
def test_cli_reports_the_divergence_in_one_line_and_writes_the_run(tmp_path, capsys, flags, written):
    assert main(["simulate", "--no-progress", "--out", str(tmp_path), *flags]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert err.startswith("hybrid5dof simulate: error: simulation diverged at t = ") and "phi2 = " in err
    assert (tmp_path / "history.csv").exists() == written
    if written:
        samples = int(err.split("Its first ")[1].split(" samples")[0])
        with (tmp_path / "history.csv").open() as handle:
            rows = list(csv.reader(handle))
        assert len(rows) == samples + 1  # the header and one row per kept sample
        assert f"written to {tmp_path}/" in err


@pytest.mark.parametrize("row", [0, 7, 49, None])
def test_the_vectorised_region_scan_agrees_with_the_per_sample_hook(robot, row):
    from hybrid5dof.machine import NO_HOOKS, MachineHooks, hooks_of

    hooks = hooks_of(robot)
    q = np.random.default_rng(3).uniform(-1.0, 1.0, (50, 5))
    if row is not None:
        q[row, 1] = math.radians(SINGULAR_DEG) * (-1 if row % 2 else 1)  # exactly on the refused bound
        q[row + 1:, 1] = 2.0  # later rows far past it: the first one must be reported
    found = hooks.first_outside_valid_region(q)
    assert found == MachineHooks.first_outside_valid_region(hooks, q)  # the default: the per-sample hook
    assert (found is None) if row is None else (found[0] == row and "phi2 = " in found[1])
    assert NO_HOOKS.first_outside_valid_region(q) is None
