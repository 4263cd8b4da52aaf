"""Writing a run's outputs: CSV, NPZ, figures, summaries and the standalone animation, for any robot.

The CLI commands (``simulate``, ``demo``) and notebooks call the same functions, so a command never
imports another command.

>>> summary = write_outputs(history, Path("out/saddle"), html="out/saddle/animation.html")  # doctest: +SKIP
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ._io import output_dir, write_text
from .errors import InvalidInput

__all__ = ["export_html", "prepare_output_dir", "write_outputs"]


def write_outputs(history: Any, out: Path, *, html: str | Path | None = None, limits: Any = None,
                  extra: dict[str, Any] | None = None, notes: Sequence[str] = (),
                  html_writer: Callable[[Any, Path], Path] | None = None) -> dict[str, Any]:
    """Write ``history.csv``, ``history.npz``, the PNGs, ``summary.json`` and ``summary.txt`` into ``out``.

    Args:
        history: the run (a :class:`hybrid5dof.History`).
        out: output directory (created if needed).
        html: also write a standalone animation to this file (its directory must exist).
        limits: ``(q_lower, q_upper)`` (SI) to draw on ``joints.png``; the limits of the robot the
            History ran on (``history.robot``) when ``None``.
        extra: entries a command adds to the summary (written in ``summary.json`` with the rest).
        notes: lines a command adds after the History's text in ``summary.txt``.
        html_writer: ``(history, path) -> path`` writing the ``html`` page (the plain animation by default).

    Returns:
        The summary dict with an added ``files`` entry (paths as strings).

    Raises:
        OutputError: a file or the directory cannot be written.
    """
    from . import plots

    robot = getattr(history, "robot", None)
    if limits is None and robot is not None:
        limits = (robot.q_lower, robot.q_upper)
    out = Path(out)
    output_dir(out)
    files = [history.to_csv(out / "history.csv"), history.to_npz(out / "history.npz")]
    files += plots.save_all(history, out, limits=limits)
    if html is not None:
        files.append((html_writer or export_html)(history, Path(html)))
    summary = history.summary()
    summary.update(extra or {})
    summary["files"] = [str(f) for f in files] + [str(out / "summary.json"), str(out / "summary.txt")]
    write_text(out / "summary.json", json.dumps(summary, indent=2, default=str), "the summary")
    write_text(out / "summary.txt", "".join(line + "\n" for line in [history.summary_text(), *notes]), "the summary")
    return summary


def export_html(history: Any, path: Path) -> Path:
    """Standalone meshcat animation of the run (needs :mod:`hybrid5dof.viz`); its directory must exist."""
    try:
        from .viz import export_html as viz_export
    except ImportError as exc:
        raise InvalidInput(f"--html needs hybrid5dof.viz (its export_html could not be imported: {exc})") from exc
    return viz_export(history, path)  # files never create their parents (hybrid5dof._io)


def prepare_output_dir(path: str | Path, flag: str = "--out") -> Path:
    """Create the output directory ``path`` before any long computation; returns it.

    Raises:
        OutputError: it cannot be created (a file is in the way, no permission...).
    """
    return output_dir(path, f"the output directory {flag}")
