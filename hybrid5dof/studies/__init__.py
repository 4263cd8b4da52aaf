"""Studies at scale: many simulations (Monte-Carlo robustness, design sweeps, gain grids) as one table.

The engine here is generic (it knows nothing of any machine): a study is a list of *points* (dicts
of named inputs; a random point carries its own seed), an *evaluator* (a picklable module-level
function of a chunk of points) and an *executor* (a local process pool by default, this process,
an embedded Dask ``LocalCluster`` or the user's Dask cluster). :func:`run_study` returns a pandas
DataFrame with one row per point; failures are rows with their ``error``; rows are appended to
``out`` (Parquet or CSV) as chunks finish, and running again on the same ``out`` resumes.

The hybrid machine's studies, :func:`monte_carlo` and :func:`sweep`, live in
:mod:`hybrid5dof.machines.hybrid5dof.studies`; this package re-exports those two names lazily (a
pure re-export, like ``hybrid5dof.params``): none of the engine's modules imports a machine.
"""

from __future__ import annotations

import importlib
from typing import Any

from .engine import PerPoint, per_point, run_study
from .executors import EXECUTORS, cpu_count
from .points import RESERVED_COLUMNS, point_id, point_seed, study_id
from .storage import read_results

__all__ = [
    "EXECUTORS",
    "RESERVED_COLUMNS",
    "PerPoint",
    "cpu_count",
    "monte_carlo",
    "per_point",
    "point_id",
    "point_seed",
    "read_results",
    "run_study",
    "study_id",
    "sweep",
]

_MACHINE_STUDIES = ("monte_carlo", "sweep")


def __getattr__(name: str) -> Any:
    if name in _MACHINE_STUDIES:  # re-export only: the hybrid machine's study builders
        module = importlib.import_module("..machines.hybrid5dof.studies", __name__)
        return getattr(module, name)
    raise AttributeError(f"module 'hybrid5dof.studies' has no attribute {name!r}")
