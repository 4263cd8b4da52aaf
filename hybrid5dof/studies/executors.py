"""Where a study's chunks run: in-process, a local process pool, or Dask (embedded or remote).

Each executor takes the chunks (lists of points) and yields ``(points, rows)`` as chunks finish, in
completion order. :func:`run_chunk`, the task every executor runs, never raises: a chunk whose
evaluator fails is re-evaluated point by point, and a point that fails becomes a row with its
``error``. What is left to lose is a worker process itself; both pools retry its chunks:

* the process pool (:class:`concurrent.futures.ProcessPoolExecutor`, forkserver or spawn start: no
  forked threads or locks) breaks as a whole when a worker dies; the unfinished chunks go to a
  fresh pool, and a chunk caught in ``max_attempts`` breaks is split into single points; a single
  point that still kills its worker becomes an error row;
* Dask reschedules a dead worker's tasks itself (``distributed.scheduler.allowed-failures``);
  a task that keeps killing workers (``KilledWorker``) is split and finally reported the same way.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from ..errors import InvalidInput
from .points import RESERVED_COLUMNS, scalar

__all__ = ["EXECUTORS", "cpu_count", "error_message", "iter_dask", "iter_local", "iter_serial", "run_chunk"]

#: Named executors (besides a scheduler address string or a ``distributed.Client``).
EXECUTORS = ("local", "serial", "dask")

Rows = list[dict[str, Any]]
Chunk = list[dict[str, Any]]


def cpu_count() -> int:
    """CPUs this process may use (its affinity mask where the OS has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # macOS, Windows
        return os.cpu_count() or 1


def error_message(exc: BaseException) -> str:
    """``"<ExceptionType>: <message>"`` on one line (a table cell)."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _row(point: dict[str, Any], outputs: Any) -> dict[str, Any]:
    """``point``'s inputs, then its outputs (plain scalars), then ``error`` ("" when it ran)."""
    row = dict(point)
    try:
        if not isinstance(outputs, dict):
            raise InvalidInput(f"the evaluator must return one dict of outputs per point, got {type(outputs).__name__}")
        error = outputs.get("error", "")
        for name, value in outputs.items():
            if name in RESERVED_COLUMNS:
                continue
            if name in point:
                raise InvalidInput(f"output {name!r} has the name of an input; rename it")
            row[name] = scalar(value, f"output {name!r}")
        row["error"] = "" if error is None else str(error)
    except InvalidInput as exc:
        row = {**point, "error": error_message(exc)}
    return row


def run_chunk(evaluate: Callable[[Chunk, Any], list[Any]], points: Chunk, context: Any) -> Rows:
    """Evaluate a chunk; one row per point, in order. Never raises (failures become ``error`` rows)."""
    try:
        outputs = evaluate(points, context)
        if not isinstance(outputs, list) or len(outputs) != len(points):
            raise InvalidInput(f"the evaluator must return a list of {len(points)} dicts, got {outputs!r:.80}")
    except Exception as exc:  # any failure of a point is a result, never the end of the study
        if len(points) == 1:
            return [{**points[0], "error": error_message(exc)}]
        return [row for point in points for row in run_chunk(evaluate, [point], context)]
    return [_row(point, out) for point, out in zip(points, outputs, strict=True)]


def _dead_worker_rows(points: Chunk, attempts: int) -> Rows:
    message = f"WorkerDied: the worker process died evaluating this point ({attempts} attempts)"
    return [{**point, "error": message} for point in points]


def iter_serial(chunks: list[Chunk], evaluate: Callable[..., Any], context: Any) -> Iterator[tuple[Chunk, Rows]]:
    """Run every chunk in this process, one after the other (debugging, tiny studies)."""
    for points in chunks:
        yield points, run_chunk(evaluate, points, context)


def _mp_context() -> Any:
    """forkserver where available (no forked threads), else spawn; never plain fork.

    The fork server imports the toolkit once (Pinocchio, numpy: ≈ 1-2 s), so a pool started again
    after a worker died forks ready workers instead of importing everything again.
    """
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["hybrid5dof.studies.engine"])  # no effect once the server runs
    return context


def iter_local(chunks: list[Chunk], evaluate: Callable[..., Any], context: Any, workers: int,
               max_attempts: int = 3) -> Iterator[tuple[Chunk, Rows]]:
    """Run the chunks on a pool of ``workers`` processes, yielding each as it finishes.

    A broken pool (a worker killed) is replaced; the chunks it had not finished run again there.
    """
    pending: dict[int, tuple[Chunk, int]] = {i: (points, 0) for i, points in enumerate(chunks)}
    serial = len(chunks)
    while pending:
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=_mp_context())
        broken = drained = False
        try:
            futures: dict[Future[Rows], int] = {
                pool.submit(run_chunk, evaluate, points, context): key for key, (points, _) in pending.items()
            }
            waiting = set(futures)
            while waiting:
                done, waiting = wait(waiting, return_when=FIRST_COMPLETED)
                for future in done:
                    key = futures[future]
                    try:
                        rows = future.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    points, _ = pending.pop(key)
                    yield points, rows
            drained = True
        finally:
            # join the workers after a normal end; after a break, or when the caller stops early
            # (an interrupt, a full disk), do not wait for the chunks still running
            pool.shutdown(wait=drained and not broken, cancel_futures=True)
        for key in list(pending):  # only a broken pool leaves chunks behind
            points, attempts = pending.pop(key)
            attempts += 1
            if attempts < max_attempts:
                pending[key] = (points, attempts)
            elif len(points) > 1:
                for point in points:
                    pending[serial] = ([point], 0)
                    serial += 1
            else:
                yield points, _dead_worker_rows(points, attempts)


def iter_dask(chunks: list[Chunk], evaluate: Callable[..., Any], context: Any,
              client: Any) -> Iterator[tuple[Chunk, Rows]]:
    """Run the chunks as Dask tasks on ``client``'s cluster, yielding each as it finishes."""
    from distributed import as_completed

    def submit(points: Chunk) -> Any:
        return client.submit(run_chunk, evaluate, points, context, pure=False)

    futures = {submit(points): points for points in chunks}
    stream = as_completed(list(futures))
    try:
        for future in stream:
            points = futures.pop(future)
            try:
                rows = future.result()
            except Exception as exc:  # KilledWorker, a lost scheduler connection's CancelledError…
                if len(points) > 1:
                    for point in points:
                        retry = submit([point])
                        futures[retry] = [point]
                        stream.add(retry)
                else:
                    yield points, [{**points[0], "error": f"WorkerDied: {error_message(exc)}"}]
                continue
            finally:
                future.release()
            yield points, rows
    finally:
        if futures:  # the caller stopped early: free the user's cluster of the rest
            client.cancel(list(futures))
