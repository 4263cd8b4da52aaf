"""Pictures of a study table: histograms per group, and a sweep's metric over one or two inputs.

Both write a PNG with matplotlib's Agg backend (no display needed) and return its path. Failed
rows (``error`` not empty) are left out; a metric is drawn in ``unit`` after multiplying by ``scale``
(e.g. metres as mm: ``scale=1e3, unit="mm"``).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._io import writing
from ..errors import InvalidInput

__all__ = ["plot_histograms", "plot_sweep"]


def _ran(frame: pd.DataFrame, columns: list[str]) -> pd.DataFrame:
    missing = [c for c in columns if c not in frame]
    if missing:
        raise InvalidInput(f"the table has no column {missing}; it has {list(frame.columns)}")
    ok = frame[frame["error"] == ""] if "error" in frame else frame
    return ok.dropna(subset=columns)


def _label(column: str, unit: str) -> str:
    """Axis label: the column in ``unit`` (``max_tool_error_m`` in mm → ``max_tool_error [mm]``)."""
    if not unit:
        return column
    base = column.removesuffix("_m") if column.endswith("_m") else column
    return f"{base} [{unit}]"


def _figure(rows: int, cols: int) -> tuple[Any, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(rows, cols, figsize=(5.0 * cols, 3.6 * rows), squeeze=False)
    return fig, axes


def _save(fig: Any, path: str | os.PathLike[str]) -> Path:
    import matplotlib.pyplot as plt

    target = Path(path)
    try:
        fig.tight_layout()
        with writing(target, "the study plot"):  # into an existing directory (hybrid5dof._io)
            fig.savefig(target, dpi=110)
    finally:
        plt.close(fig)
    return target


def plot_histograms(frame: pd.DataFrame, columns: list[str], path: str | os.PathLike[str], *, by: str | None = None,
                    scale: float = 1.0, unit: str = "", bins: int = 30) -> Path:
    """One histogram per column, one colour per value of ``by`` (e.g. the controller).

    Raises:
        InvalidInput: a missing column, or no row that ran.
    """
    ok = _ran(frame, columns + ([by] if by else []))
    if ok.empty:
        raise InvalidInput("no point of the study ran (every row has an error): nothing to plot")
    fig, axes = _figure(1, len(columns))
    groups = list(ok.groupby(by, sort=False)) if by else [("all", ok)]
    for ax, column in zip(axes[0], columns, strict=True):
        values = ok[column].to_numpy(dtype=float) * scale
        edges = np.histogram_bin_edges(values, bins=bins)
        for label, group in groups:
            ax.hist(group[column].to_numpy(dtype=float) * scale, bins=edges, alpha=0.6, label=str(label))
        ax.set_xlabel(_label(column, unit))
        ax.set_ylabel("points")
        if by:
            ax.legend(fontsize=8)
    fig.suptitle(f"{len(ok)} points ({len(frame) - len(ok)} failed)")
    return _save(fig, path)


def plot_sweep(frame: pd.DataFrame, inputs: list[str], metric: str, path: str | os.PathLike[str], *,
               by: str | None = None, scale: float = 1.0, unit: str = "") -> Path:
    """``metric`` over the swept ``inputs``: lines over one input, a heat map over the first two.

    With more than two inputs the heat map shows the worst (largest) value over the others. One
    line per ``by`` value (one panel per value for heat maps). Failed points are gaps.

    Raises:
        InvalidInput: no input, a missing column, or no row that ran.
    """
    if not inputs:
        raise InvalidInput("plot_sweep needs at least one swept input")
    ok = _ran(frame, [*inputs, metric] + ([by] if by else []))
    if ok.empty:
        raise InvalidInput("no point of the study ran (every row has an error): nothing to plot")
    label = _label(metric, unit)
    groups = list(ok.groupby(by, sort=False)) if by else [("", ok)]
    if len(inputs) == 1:
        fig, axes = _figure(1, 1)
        ax = axes[0][0]
        for name, group in groups:
            line = group.groupby(inputs[0])[metric].max().sort_index()
            ax.plot(line.index.to_numpy(dtype=float), line.to_numpy(dtype=float) * scale, "o-", label=str(name))
        ax.set_xlabel(inputs[0])
        ax.set_ylabel(label)
        if by:
            ax.legend(fontsize=8)
        return _save(fig, path)
    x_name, y_name = inputs[0], inputs[1]
    xs, ys = sorted(frame[x_name].dropna().unique()), sorted(frame[y_name].dropna().unique())
    fig, axes = _figure(1, len(groups))
    for ax, (name, group) in zip(axes[0], groups, strict=True):
        table = group.groupby([y_name, x_name])[metric].max().unstack(x_name).reindex(index=ys, columns=xs)
        values = table.to_numpy(dtype=float) * scale
        image = ax.imshow(values, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(xs)), [f"{x:.4g}" for x in xs], rotation=45 if len(xs) > 6 else 0)
        ax.set_yticks(range(len(ys)), [f"{y:.4g}" for y in ys])
        ax.set_xlabel(x_name)
        ax.set_ylabel(y_name)
        ax.set_title(str(name) if by else "")
        fig.colorbar(image, ax=ax, label=label)
        for (i, j), value in np.ndenumerate(values):
            if not math.isnan(value):
                ax.text(j, i, f"{value:.3g}", ha="center", va="center", fontsize=7, color="w")
    return _save(fig, path)
