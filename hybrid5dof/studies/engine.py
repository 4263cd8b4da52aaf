"""Run a study: points × an evaluator on an executor → one table row per point, nothing lost.

>>> from hybrid5dof.studies import per_point, run_study
>>> def square(point, context):
...     return {"y": point["x"] ** 2}
>>> run_study([{"x": 1}, {"x": 2}], per_point(square), executor="serial", progress=False)["y"].tolist()
[1, 4]
"""

from __future__ import annotations

import contextlib
import os
import pickle
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import pandas as pd

from ..errors import InvalidInput
from .executors import EXECUTORS, cpu_count, iter_dask, iter_local, iter_serial
from .points import RESERVED_COLUMNS, check_points, chunked, default_chunk_size, point_id, study_id
from .storage import open_store

__all__ = ["PerPoint", "per_point", "run_study"]


@dataclass(frozen=True)
class PerPoint:
    """A chunk evaluator made of a point function ``function(point, context) -> dict``.

    Picklable when ``function`` is a module-level function. A point whose call raises becomes a row
    with its error; the other points of the chunk are unaffected.
    """

    function: Callable[[dict[str, Any], Any], dict[str, Any]]

    def __call__(self, points: list[dict[str, Any]], context: Any) -> list[dict[str, Any]]:
        from .executors import error_message

        outputs = []
        for point in points:
            try:
                outputs.append(self.function(point, context))
            except Exception as exc:  # a failing point is a row
                outputs.append({"error": error_message(exc)})
        return outputs


def per_point(function: Callable[[dict[str, Any], Any], dict[str, Any]]) -> PerPoint:
    """Wrap a point function ``function(point, context) -> outputs`` as a chunk evaluator."""
    if not callable(function):
        raise InvalidInput(f"per_point needs a function(point, context) -> dict, got {function!r:.60}")
    return PerPoint(function)


@contextlib.contextmanager
def _dask_client(executor: Any, workers: int | None) -> Iterator[Any]:
    """The Dask client for ``executor``: an embedded LocalCluster ("dask"), an address, or the user's client."""
    try:
        import distributed
    except ImportError as exc:  # the "studies" extra
        raise InvalidInput("a Dask executor needs dask[distributed]: pip install 'hybrid5dof[studies]'") from exc
    if isinstance(executor, distributed.Client):
        yield executor  # the user's: theirs to close
        return
    if executor == "dask":
        import logging

        cluster = distributed.LocalCluster(n_workers=workers or cpu_count(), threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        client = distributed.Client(cluster)
        try:
            yield client
        finally:
            client.close()
            cluster.close()
        return
    try:
        client = distributed.Client(executor, timeout="20s")
    except (OSError, TimeoutError) as exc:
        raise InvalidInput(f"cannot reach the Dask scheduler at {executor!r}: {exc}") from exc
    try:
        yield client
    finally:
        client.close()


def _is_dask(executor: Any) -> bool:
    if executor == "dask" or (isinstance(executor, str) and "://" in executor):
        return True
    return type(executor).__name__ == "Client" and type(executor).__module__.startswith("distributed")


def _check_workers(workers: Any) -> int | None:
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InvalidInput(f"workers must be an integer ≥ 1 (or None for all {cpu_count()} CPUs), got {workers!r}")
    return workers


def _chunks_iter(executor: Any, workers: int | None, chunks: list[list[dict[str, Any]]], evaluate: Any,
                 context: Any, stack: contextlib.ExitStack) -> Iterator[tuple[list[dict[str, Any]], Any]]:
    if executor == "serial":
        return iter_serial(chunks, evaluate, context)
    if executor in (None, "local"):
        try:
            pickle.dumps((evaluate, context))
        except (pickle.PicklingError, AttributeError, TypeError) as exc:
            raise InvalidInput("the evaluator and context must be picklable for the process pool (a module-level "
                               f"function, not a lambda or a local function): {exc}") from exc
        return iter_local(chunks, evaluate, context, workers or cpu_count())
    if _is_dask(executor):
        return iter_dask(chunks, evaluate, context, stack.enter_context(_dask_client(executor, workers)))
    raise InvalidInput(f"executor must be one of {list(EXECUTORS)}, None (local), a scheduler address "
                       f"('tcp://host:8786') or a distributed.Client, got {executor!r:.80}")


def _ordered(frame: pd.DataFrame, inputs: list[str]) -> pd.DataFrame:
    """Inputs first, then the outputs in order of appearance, then the engine's columns."""
    tail = [c for c in RESERVED_COLUMNS if c in frame]
    middle = [c for c in frame.columns if c not in inputs and c not in tail]
    return frame[[c for c in inputs if c in frame] + middle + tail]


def run_study(points: list[dict[str, Any]], evaluate: Callable[[list[dict[str, Any]], Any], list[dict[str, Any]]],
              context: Any = None, *, executor: Any = None, workers: int | None = None,
              chunk_size: int | None = None, out: str | os.PathLike[str] | None = None, progress: bool = True,
              description: str = "study") -> pd.DataFrame:
    """Evaluate every point and return the table, one row per point in the order of ``points``.

    Args:
        points: dicts of named scalar inputs (see :mod:`hybrid5dof.studies.points`), all different.
        evaluate: ``evaluate(points, context) -> [outputs, …]`` for a chunk (one dict of scalar outputs per
            point; an ``"error"`` entry marks a point that failed), e.g. :func:`per_point` of a point
            function. For the process pool it must be picklable (module-level).
        context: what every point shares (picklable; part of the study's identity).
        executor: ``None``/``"local"`` a process pool, ``"serial"`` this process, ``"dask"`` an embedded
            ``distributed.LocalCluster``, a scheduler address (``"tcp://host:8786"``) or a
            ``distributed.Client`` (left open).
        workers: processes of the local pool or of the embedded cluster (all CPUs when ``None``).
        chunk_size: points per task (≈ 4 tasks per worker, ≤ 64, when ``None``); never changes the rows.
        out: ``*.parquet`` (dataset directory) or ``*.csv``: rows are appended as chunks finish, and a
            second run on the same ``out`` computes only the points it lacks.
        progress: show a progress bar (tqdm) on stderr.
        description: the bar's label.

    Returns:
        A DataFrame: the inputs, the outputs, ``error`` ("" when the point ran, else ``"Type: message"``),
        ``point_id`` (hash of the inputs) and ``study_id`` (hash of the evaluator and context).

    Raises:
        InvalidInput: bad points or arguments, an unpicklable evaluator, an unreachable scheduler, or an
            ``out`` that holds another study's rows.
    """
    checked = check_points(points)
    if not callable(evaluate):
        raise InvalidInput(f"evaluate must be callable(points, context) -> list of dicts, got {evaluate!r:.60}")
    n_workers = _check_workers(workers)
    identity = study_id(evaluate, context)
    ids = [point_id(p) for p in checked]
    store = open_store(out)
    existing = None if store is None else store.read()
    have: set[str] = set()
    if existing is not None:
        others = sorted(set(existing.get("study_id", pd.Series(dtype=str)).dropna()) - {identity})
        if others:
            raise InvalidInput(f"out = {str(out)!r} holds rows of another study ({others[0]}; this one is {identity}: "
                               "other context or evaluator); write to a new file")
        have = set(existing["point_id"])
    missing = [p for p, i in zip(checked, ids, strict=True) if i not in have]
    size = chunk_size if chunk_size is not None else default_chunk_size(len(missing), n_workers or cpu_count())
    chunks = chunked(missing, size) if missing else []
    collected: list[dict[str, Any]] = []
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(checked), initial=len(checked) - len(missing), desc=description, unit="point")
    try:
        with contextlib.ExitStack() as stack:
            if chunks:
                for chunk_points, rows in _chunks_iter(executor, n_workers, chunks, evaluate, context, stack):
                    for point, row in zip(chunk_points, rows, strict=True):
                        row["point_id"], row["study_id"] = point_id(point), identity
                    if store is not None:
                        store.append(rows)
                    else:
                        collected.extend(rows)
                    if bar is not None:
                        bar.update(len(rows))
    finally:
        if bar is not None:
            bar.close()
    frame = store.read() if store is not None else pd.DataFrame.from_records(collected)
    assert frame is not None
    frame = frame.drop_duplicates("point_id").set_index("point_id").reindex(ids).reset_index()
    return _ordered(frame, list(checked[0]))
