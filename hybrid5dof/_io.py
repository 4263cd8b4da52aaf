"""The one output policy of every writer (History, plots, HTML export, workspace plot, the CLI).

The rule:

* A **directory** named as an output (the CLI's ``--out DIR``, ``plots.save_all(history, out_dir)``)
  is created when missing, with its missing parents, like ``mkdir -p``: naming it asks for it.
* A **file** path is written only into an existing directory: its missing parents are never
  created silently (the path may hold a typo), the error names the missing directory. The file
  itself is created or replaced.
* Every failure (a missing parent, a file where a directory should be, a directory where the file
  should be, no permission, a full disk) raises :class:`~hybrid5dof.errors.OutputError`, an
  ``OSError`` naming the path and the reason; the CLI prints it in one line and exits with 2.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import OutputError

__all__ = ["output_dir", "output_file", "write_text", "writing"]


def output_dir(path: str | os.PathLike[str], what: str = "the output directory") -> Path:
    """Create the output directory ``path`` (and its missing parents) unless it exists; returns it.

    Args:
        path: the directory.
        what: how messages name it, e.g. ``"the output directory --out"``.

    Raises:
        OutputError: it cannot be created (a file is in the way, no permission, …).
    """
    if isinstance(path, str) and not path.strip():  # Path("") is the working directory: never meant
        raise OutputError(f"{what} is an empty name: give a directory, e.g. out/run")
    out = Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create {what} {str(out)!r}: {exc}") from exc
    return out


def output_file(path: str | os.PathLike[str], what: str = "the output file") -> Path:
    """Check that the file ``path`` can be written where it is: its directory exists; returns it.

    Raises:
        OutputError: the parent directory is missing (it is never created) or is not a directory,
            or ``path`` is an existing directory.
    """
    out = Path(path)
    parent = out.parent
    if out.is_dir():
        raise OutputError(f"cannot write {what} {str(out)!r}: it is a directory (give a file name)")
    if not parent.exists():
        raise OutputError(
            f"cannot write {what} {str(out)!r}: its directory {str(parent)!r} does not exist "
            "(files are only written into existing directories: create it first)"
        )
    if not parent.is_dir():
        raise OutputError(f"cannot write {what} {str(out)!r}: {str(parent)!r} is not a directory")
    return out


@contextmanager
def writing(path: str | os.PathLike[str], what: str = "the output file") -> Iterator[Path]:
    """Context for writing the file ``path``: checked by :func:`output_file`, any ``OSError`` inside
    the block re-raised as :class:`~hybrid5dof.errors.OutputError` naming the path.

    Example::

        with writing(path, "the History CSV") as out:
            out.write_text(text)
    """
    out = output_file(path, what)
    try:
        yield out
    except OutputError:
        raise
    except OSError as exc:
        raise OutputError(f"cannot write {what} {str(out)!r}: {exc}") from exc


def write_text(path: str | os.PathLike[str], text: str, what: str = "the output file") -> Path:
    """Write ``text`` (UTF-8) to the file ``path`` under the output rule; returns the path.

    Raises:
        OutputError: see :func:`output_file`, or the write failed.
    """
    with writing(path, what) as out:
        out.write_text(text, encoding="utf-8")
    return out
