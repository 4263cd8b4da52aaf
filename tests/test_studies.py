"""The study engine (hybrid5dof.studies): points, storage and resume, executors, lost workers.

The evaluators below are module-level so the process pool and the Dask workers can import them
(this directory is on the workers' sys.path, passed on by spawn/forkserver). One real Dask
``LocalCluster`` (2 worker processes) serves the whole module and is closed at the end.
"""

from __future__ import annotations

import json
import os
import signal
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

from hybrid5dof.errors import InvalidInput
from hybrid5dof.studies import per_point, point_id, point_seed, read_results, run_study
from hybrid5dof.studies.engine import _dask_client
from hybrid5dof.studies.executors import iter_local
from hybrid5dof.studies.points import check_points

distributed = pytest.importorskip("distributed")


# -- evaluators (run in other processes) -----------------------------------------------------------
def record_and_square(point: dict[str, Any], context: dict[str, Any]) -> dict[str, Any]:
    """y = x², a draw from the point's own seed; logs each call; may kill its own worker once."""
    directory = Path(context["dir"])
    with open(directory / "calls.txt", "a") as log:
        log.write(f"{point['x']}\n")
    marker = directory / "killed"
    if point.get("kill") == "always" or (point.get("kill") == "once" and not marker.exists()):
        marker.write_text(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    if point["x"] < 0:
        raise ValueError(f"x = {point['x']} must be ≥ 0")
    return {"y": point["x"] ** 2, "draw": float(np.random.default_rng(point["seed"]).uniform())}


EVALUATE = per_point(record_and_square)


def _points(n: int, seed: int = 7, **extra: Any) -> list[dict[str, Any]]:
    return [{"x": i, "seed": point_seed(seed, i), **extra} for i in range(n)]


def _calls(directory: Path) -> list[int]:
    path = directory / "calls.txt"
    return [int(line) for line in path.read_text().split()] if path.exists() else []


def _expected(points: list[dict[str, Any]]) -> pd.DataFrame:
    """The table written by hand: x, seed, y = x², the seed's first uniform draw, error "", ids."""
    rows = [{**p, "y": p["x"] ** 2, "draw": float(np.random.default_rng(p["seed"]).uniform()), "error": "",
             "point_id": point_id(p)} for p in points]
    return pd.DataFrame(rows)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.fixture(scope="module")
def client():
    """The engine's embedded cluster (what ``executor="dask"`` starts), 2 worker processes; none left after."""
    with _dask_client("dask", 2) as dask_client:
        assert len(dask_client.scheduler_info()["workers"]) == 2
        yield dask_client
        pids = list(dask_client.run(os.getpid).values())  # the workers now (one was restarted after its kill)
    deadline = time.monotonic() + 10.0
    while any(_alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(pid) for pid in pids), f"worker processes {pids} outlived their cluster"


# -- points ---------------------------------------------------------------------------------------
def test_point_identity_ignores_key_order_and_seeds_are_per_point():
    assert point_id({"a": 1, "b": 2.5}) == point_id({"b": 2.5, "a": 1})
    assert point_id({"a": 1}) != point_id({"a": 2})
    seeds = [point_seed(3, i) for i in range(100)]
    assert len(set(seeds)) == 100 and point_seed(3, 5) == seeds[5]  # nothing depends on the neighbours
    assert point_seed(4, 5) != point_seed(3, 5)


@pytest.mark.parametrize("points, fragment", [
    ([], "at least one point"),
    ([{"x": 1}, {"x": 1}], "same inputs"),
    ([{"error": 1}], "reserved"),
    ([{"x": [1, 2]}], "one table cell"),
    ([{"x": float("nan")}], "NaN"),
    ({"x": 1}, "list of dicts"),
])
def test_bad_points_are_refused(points, fragment):
    with pytest.raises(InvalidInput, match=fragment):
        check_points(points)


# -- rows, failures, chunking (in this process) ----------------------------------------------------
def test_a_failing_point_is_a_row_and_chunking_changes_nothing(tmp_path):
    points = _points(5)
    points[2] = {"x": -3, "seed": 1}
    context = {"dir": str(tmp_path)}
    one = run_study(points, EVALUATE, context, executor="serial", chunk_size=1, progress=False)
    three = run_study(points, EVALUATE, context, executor="serial", chunk_size=3, progress=False)
    pd.testing.assert_frame_equal(one, three)
    assert list(one["x"]) == [0, 1, -3, 3, 4]
    assert one.loc[2, "error"] == "ValueError: x = -3 must be ≥ 0" and np.isnan(one.loc[2, "y"])
    good = one.drop(index=2)
    assert list(good["y"]) == [0, 1, 9, 16] and set(good["error"]) == {""}


def bad_outputs(points: list[dict[str, Any]], context: Any) -> list[dict[str, Any]]:
    return [{"y": [1, 2]} if p["x"] == 1 else {"y": 1.0} for p in points]


def test_an_output_that_is_not_one_cell_is_that_points_error():
    table = run_study([{"x": 0}, {"x": 1}], bad_outputs, executor="serial", progress=False)
    assert table.loc[0, "error"] == "" and table.loc[0, "y"] == 1.0
    assert "output 'y' must be a number" in table.loc[1, "error"]


def test_bad_arguments_are_refused(tmp_path):
    with pytest.raises(InvalidInput, match="executor must be one of"):
        run_study(_points(1), EVALUATE, {"dir": str(tmp_path)}, executor="threads", progress=False)
    with pytest.raises(InvalidInput, match=r"\.parquet .* or \.csv"):
        run_study(_points(1), EVALUATE, {"dir": str(tmp_path)}, out=tmp_path / "x.json", progress=False)
    with pytest.raises(InvalidInput, match="picklable"):
        run_study(_points(1), per_point(lambda p, c: {}), progress=False)


# -- storage and resume ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["rows.csv", "rows.parquet"])
def test_rows_are_written_as_they_arrive_and_a_rerun_computes_only_the_missing(tmp_path, name):
    out, context = tmp_path / name, {"dir": str(tmp_path)}
    points = _points(7)
    points[0] = {"x": -1, "seed": 5}  # the first chunk holds only a failure: no output columns yet
    run_study(points[:4], EVALUATE, context, executor="serial", chunk_size=1, out=out, progress=False)
    assert len(read_results(out)) == 4
    if name.endswith(".parquet"):
        assert len(list(out.glob("part-*.parquet"))) == 4  # one part per chunk
    assert sorted(_calls(tmp_path)) == [-1, 1, 2, 3]
    table = run_study(points, EVALUATE, context, executor="serial", chunk_size=2, out=out, progress=False)
    assert sorted(_calls(tmp_path)) == [-1, 1, 2, 3, 4, 5, 6]  # only the 3 missing points ran again
    expected = _expected(points[1:])
    pd.testing.assert_frame_equal(table.iloc[1:].drop(columns="study_id").reset_index(drop=True), expected,
                                  check_dtype=False)
    assert table.loc[0, "error"].startswith("ValueError") and len(set(table["study_id"])) == 1
    run_study(points, EVALUATE, context, executor="serial", out=out, progress=False)
    assert len(_calls(tmp_path)) == 7 and len(read_results(out)) == 7  # complete: nothing ran, nothing added


def test_resuming_another_studys_output_is_refused(tmp_path):
    out = tmp_path / "rows.csv"
    run_study(_points(2), EVALUATE, {"dir": str(tmp_path)}, executor="serial", out=out, progress=False)
    with pytest.raises(InvalidInput, match="another study"):
        run_study(_points(2), EVALUATE, {"dir": str(tmp_path), "other": 1}, executor="serial", out=out,
                  progress=False)


# -- process pool ---------------------------------------------------------------------------------
def test_process_pool_survives_a_killed_worker_and_matches_the_serial_table(tmp_path):
    points = _points(8)
    points[5]["kill"] = "once"  # its worker kills itself (SIGKILL by pid) the first time
    table = run_study(points, EVALUATE, {"dir": str(tmp_path)}, workers=2, chunk_size=2, progress=False)
    assert (tmp_path / "killed").exists()
    serial = run_study(points, EVALUATE, {"dir": str(tmp_path)}, executor="serial", progress=False)
    pd.testing.assert_frame_equal(table, serial)
    pd.testing.assert_frame_equal(table.drop(columns=["kill", "study_id"]), _expected(points).drop(columns="kill"),
                                  check_dtype=False)


def test_a_point_that_always_kills_its_worker_becomes_an_error_row(tmp_path):
    points = [{"x": 1, "seed": 1, "kill": "always"}]
    results = list(iter_local([points], EVALUATE, {"dir": str(tmp_path)}, workers=1, max_attempts=1))
    assert len(results) == 1
    (row,) = results[0][1]
    assert row["x"] == 1 and row["error"].startswith("WorkerDied")


# -- Dask -----------------------------------------------------------------------------------------
def test_dask_cluster_gives_the_local_table_and_survives_a_killed_worker(tmp_path, client):
    points = _points(10)
    points[6]["kill"] = "once"
    table = run_study(points, EVALUATE, {"dir": str(tmp_path)}, executor=client, chunk_size=3,
                      out=tmp_path / "rows.parquet", progress=False)
    assert (tmp_path / "killed").exists()  # a worker process died mid-study...
    local = run_study(points, EVALUATE, {"dir": str(tmp_path)}, workers=2, chunk_size=4, progress=False)
    pd.testing.assert_frame_equal(table, local, check_dtype=False)  # ...and no row was lost or changed
    pd.testing.assert_frame_equal(table.drop(columns=["kill", "study_id"]), _expected(points).drop(columns="kill"),
                                  check_dtype=False)
    assert len(read_results(tmp_path / "rows.parquet")) == 10


def test_hybrid_monte_carlo_is_the_same_on_the_cluster_and_in_process(client):
    from hybrid5dof.studies import monte_carlo

    options = {"mass_error": 0.3, "com_error": 0.01, "seed": 11, "controllers": ["computed-torque", "sliding-mode"],
               "duration": 0.2, "progress": False}
    on_cluster = monte_carlo(3, executor=client, chunk_size=2, **options)
    in_process = monte_carlo(3, executor="serial", chunk_size=6, **options)
    pd.testing.assert_frame_equal(on_cluster, in_process)
    assert len(on_cluster) == 6 and set(on_cluster["error"]) == {""}


def test_cli_study_on_a_scheduler_address(tmp_path, client, capsys):
    from hybrid5dof.cli import main

    out = tmp_path / "mc.parquet"
    argv = ["study", "monte-carlo", "--samples", "2", "--mass-error", "0.2", "--seed", "3", "--duration", "0.2",
            "--scheduler", client.scheduler.address, "--out", str(out), "--json"]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["points"] == 2 and summary["ran"] == 2 and summary["failed"] == 0
    assert len(read_results(out)) == 2
