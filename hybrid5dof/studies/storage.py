"""Where a study's rows go as they arrive: a Parquet dataset directory or a CSV file.

* ``*.parquet`` (or ``*.pq``): a directory holding one ``part-NNNNN.parquet`` file per finished
  chunk, each written to a temporary name and renamed, so a crash never leaves half a part.
  Read it with :func:`read_results` (parts may hold different columns: a chunk of failed points
  has no metrics; ``pandas.read_parquet`` on the directory keeps only the first part's schema).
* ``*.csv``: one file, rows appended; when a chunk brings new columns the file is rewritten once
  with the union of the columns. CSV keeps no types: empty text reads back as ``""`` in a text
  column, but a text column empty in every row reads back as missing numbers (Parquet keeps types).
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import pandas as pd

from .._io import writing
from ..errors import InvalidInput

__all__ = ["CsvStore", "ParquetStore", "open_store", "read_results"]

_PART = re.compile(r"^part-(\d+)\.parquet$")
_TEXT_COLUMNS = {"point_id": str, "study_id": str, "error": str}


class ParquetStore:
    """A dataset directory of Parquet part files (see the module docstring).

    Args:
        path: the directory (created on the first write).
    """

    def __init__(self, path: Path) -> None:
        if path.exists() and not path.is_dir():
            raise InvalidInput(f"out = {str(path)!r} is a file; a Parquet study output is a directory of part files "
                               "(choose a new name ending in .parquet, or .csv for one file)")
        self.path = path

    def _parts(self) -> list[tuple[int, Path]]:
        if not self.path.is_dir():
            return []
        found = [(int(m.group(1)), p) for p in self.path.iterdir() if (m := _PART.match(p.name))]
        return sorted(found)

    def read(self) -> pd.DataFrame | None:
        """Every row written so far (parts concatenated in write order), or ``None`` if there is none."""
        frames = [pd.read_parquet(p) for _, p in self._parts()]
        frames = [f for f in frames if len(f)]
        return pd.concat(frames, ignore_index=True) if frames else None

    def append(self, rows: list[dict[str, Any]]) -> Path:
        """Write ``rows`` as the next part file; returns its path."""
        self.path.mkdir(parents=True, exist_ok=True)
        parts = self._parts()
        number = parts[-1][0] + 1 if parts else 0
        target = self.path / f"part-{number:05d}.parquet"
        temporary = self.path / f".part-{number:05d}.parquet.tmp"
        pd.DataFrame.from_records(rows).to_parquet(temporary, engine="pyarrow", index=False)
        os.replace(temporary, target)
        return target


class CsvStore:
    """One CSV file, appended to (see the module docstring).

    Args:
        path: the file (created on the first write).
    """

    def __init__(self, path: Path) -> None:
        if path.is_dir():
            raise InvalidInput(f"out = {str(path)!r} is a directory; a CSV study output is one file")
        self.path = path

    def read(self) -> pd.DataFrame | None:
        """Every row written so far, or ``None`` for a missing or empty file."""
        if not self.path.is_file() or self.path.stat().st_size == 0:
            return None
        frame = pd.read_csv(self.path, dtype=_TEXT_COLUMNS)
        # CSV writes "" and a missing value alike: text columns read back with "" (never NaN) where empty
        for name in frame.columns:
            if name == "error" or frame[name].dtype == object or pd.api.types.is_string_dtype(frame[name]):
                frame[name] = frame[name].fillna("")
        return frame

    def append(self, rows: list[dict[str, Any]]) -> Path:
        """Append ``rows`` (rewriting the file once if they bring new columns); returns the path."""
        new = pd.DataFrame.from_records(rows)
        if not self.path.is_file() or self.path.stat().st_size == 0:
            with writing(self.path, "the results CSV"):  # into an existing directory (hybrid5dof._io)
                new.to_csv(self.path, index=False)
            return self.path
        header = list(pd.read_csv(self.path, nrows=0).columns)
        if set(new.columns) <= set(header):
            new.reindex(columns=header).to_csv(self.path, mode="a", header=False, index=False)
            return self.path
        old = self.read()
        merged = pd.concat([old, new], ignore_index=True)
        temporary = self.path.with_name(f".{self.path.name}.tmp")
        merged.to_csv(temporary, index=False)
        os.replace(temporary, self.path)
        return self.path


def open_store(out: str | os.PathLike[str] | None) -> ParquetStore | CsvStore | None:
    """The store for ``out`` by its extension (``None`` → no file, rows kept in memory only).

    Raises:
        InvalidInput: an extension other than ``.parquet``/``.pq``/``.csv``, or a file/directory mix-up.
    """
    if out is None:
        return None
    path = Path(out)
    suffix = path.suffix.lower()
    if suffix in (".parquet", ".pq"):
        return ParquetStore(path)
    if suffix == ".csv":
        return CsvStore(path)
    raise InvalidInput(f"out = {str(out)!r}: the output must end in .parquet (a dataset directory) or .csv, "
                       f"got suffix {suffix or '(none)'!r}")


def read_results(path: str | os.PathLike[str]) -> pd.DataFrame:
    """All rows of a study output (Parquet dataset directory or CSV), in the order they were written.

    Raises:
        InvalidInput: a bad extension, or the output holds no rows yet.
    """
    store = open_store(path)
    frame = None if store is None else store.read()
    if frame is None:
        raise InvalidInput(f"{str(path)!r} holds no study rows (missing or empty)")
    return frame
