"""A run that diverges or leaves its machine's valid region: named, dated, and not lost.

:func:`hybrid5dof.simulation.simulate` records every sample into preallocated rows
(:func:`prefill` sets them to NaN first, so rows never reached are recognisable). After the
integration, :func:`first_invalid_row` finds the first sample that is non-finite, beyond the
divergence threshold, or outside the robot's valid region (its machine's
``leaves_valid_region(q)`` hook, e.g. the hybrid's parallel-pair singularity |φ2| ≥ 89.9°);
the run then raises :class:`~hybrid5dof.errors.SimulationDiverged` naming the time and the
joint, with ``exc.history`` holding the :class:`~hybrid5dof.History` up to the last valid sample
(``None`` when not even the first one is).

Without this, a run with too large a step (``simulate --dt 0.5``) integrated the serial chain past
φ2 = ±90° and then failed in post-processing with an input error: the run was lost, and the
message blamed the wrong thing.
"""

from __future__ import annotations

from collections.abc import Callable
from types import SimpleNamespace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import SimulationDiverged
from .machine import hooks_of

__all__ = ["first_invalid_row", "prefill", "region_error", "with_partial_history"]

Array = NDArray[np.float64]


_PROMISE = "SimulationDiverged.history holds"


def prefill(record: Any) -> None:
    """Set every recorder row to NaN, so that rows the integration never reached are recognisable."""
    for name in ("q", "v", "qdd", "tau"):
        getattr(record, name).fill(np.nan)


def _first_bad_state(record: Any, threshold: float, limit: int | None = None) -> int | None:
    """First row (of the first ``limit``, default all) whose q, v, q̈ or τ is non-finite or whose q, v
    exceeds ``threshold``, else ``None``."""
    q, v, qdd, tau = record.q[:limit], record.v[:limit], record.qdd[:limit], record.tau[:limit]
    with np.errstate(invalid="ignore"):
        bad = (~np.isfinite(q).all(axis=1) | (np.abs(q) > threshold).any(axis=1)
               | ~np.isfinite(v).all(axis=1) | (np.abs(v) > threshold).any(axis=1)
               | ~np.isfinite(qdd).all(axis=1) | ~np.isfinite(tau).all(axis=1))
    rows = np.flatnonzero(bad)
    return int(rows[0]) if rows.size else None


def first_invalid_row(robot: Any, record: Any, threshold: float, *, checked: bool = False) -> tuple[int, str] | None:
    """The first recorded sample that is not a valid state, with the reason, else ``None``.

    Args:
        robot: the simulated robot; its machine hooks decide the valid region.
        record: the recorder (``q`` (N, nq), ``v``, ``qdd``, ``tau`` (N, nv)).
        threshold: the divergence bound on |q|, |v| (SI).
        checked: every row after the first is known finite and within ``threshold`` (a loop that checked
            each step and finished, e.g. the compiled kernel): only the first row and the valid region are scanned.

    Returns:
        ``(row, reason)``: ``reason`` names the joint (from the hook) or says the state diverged.
    """
    end = _first_bad_state(record, threshold, limit=1 if checked else None)
    stop = record.q.shape[0] if end is None else end
    hooks = hooks_of(robot)
    outside = hooks.first_outside_valid_region(record.q[:stop]) if stop > 0 else None
    if outside is not None:
        return outside[0], f"it left the valid region of the {hooks.name} machine: {outside[1]}"
    if end is not None:
        return end, "the state became non-finite or exceeded the divergence threshold"
    return None


def region_error(row: int, reason: str, t: Array, method: str) -> SimulationDiverged:
    """The :class:`SimulationDiverged` for a run whose sample ``row`` (at ``t[row]``) is invalid."""
    return SimulationDiverged(
        f"simulation diverged at t = {float(t[row]):.6g} s (sample {row}): {reason}; with integrator={method!r}, "
        "reduce dt or lower the gains (a plant far from the controller's model can also leave the region); "
        f"{_PROMISE} the run up to t = {float(t[max(row - 1, 0)]):.6g} s"
    )


def with_partial_history(exc: SimulationDiverged, rows: int, build: Callable[[Any, int], Any], record: Any) -> None:
    """Attach to ``exc`` (as ``exc.history``) the History of the first ``rows`` samples (``None`` if 0).

    Args:
        exc: the error about to be raised.
        rows: number of valid leading samples.
        build: ``build(truncated_record, rows) -> History`` (the run's own History builder).
        record: the full recorder.
    """
    exc.history = None
    if rows >= 1:
        part = SimpleNamespace(q=record.q[:rows], v=record.v[:rows], qdd=record.qdd[:rows], tau=record.tau[:rows])
        try:
            exc.history = build(part, rows)
        except Exception:  # the partial record is a bonus: never hide the divergence behind another error
            exc.history = None
    if exc.history is None and exc.args and _PROMISE in str(exc.args[0]):  # do not promise what is not there
        head = str(exc.args[0]).split(_PROMISE)[0].rstrip("; ")
        exc.args = (f"{head}; no partial History could be kept (SimulationDiverged.history is None)",)
