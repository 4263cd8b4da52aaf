"""Where the compiled kernels are cached, and the one-time "compiling…" notice.

numba caches next to the source (``__pycache__``) when that directory is writable; otherwise (a
read-only install) in ``$HYBRID5DOF_CACHE_DIR`` or ``~/.cache/hybrid5dof/numba``, set through
``NUMBA_CACHE_DIR`` before the kernels are compiled. :func:`load_kernels` imports the kernels and,
the first time in a process, compiles (or loads) them on a tiny run, telling stderr and the
``hybrid5dof.compiled`` logger when that means compiling and how long it took.
"""

from __future__ import annotations

import logging
import os
import sys
import time
from pathlib import Path
from types import ModuleType

__all__ = ["cache_dir", "load_kernels"]

_LOG = logging.getLogger("hybrid5dof.compiled")
_HERE = Path(__file__).parent
_loaded: set[str] = set()  # kernels compiled or loaded in this process
_directory: list[Path] = []  # the cache directory this process uses


def _writable(path: Path) -> bool:
    target = path / "__pycache__"
    try:
        target.mkdir(exist_ok=True)
        probe = target / f".write-probe-{os.getpid()}"
        probe.write_text("")
        probe.unlink()
        return True
    except OSError:
        return False


def cache_dir() -> Path:
    """The directory numba caches the kernels in (created if needed)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    if os.environ.get("HYBRID5DOF_CACHE_DIR") is None and _writable(_HERE):
        return _HERE / "__pycache__"
    base = Path(os.environ.get("HYBRID5DOF_CACHE_DIR") or Path.home() / ".cache" / "hybrid5dof" / "numba")
    base.mkdir(parents=True, exist_ok=True)
    os.environ["NUMBA_CACHE_DIR"] = str(base)
    try:  # numba may already be imported by someone else: its config reads the variable only once
        from numba.core import config

        config.CACHE_DIR = str(base)  # type: ignore[attr-defined]
    except ImportError:  # pragma: no cover - numba is a core dependency
        pass
    return base


_SOURCES = ("kernels.py", "kernels_ids.py", "stages.py", "_generated.py")


def _drop_stale(directory: Path) -> None:
    """Delete cached kernels compiled from other sources.

    numba keys a cached function on its own file only: kernels.py's cache would survive a
    regenerated ``_generated.py`` (whose code it inlines) and run the old closed forms.
    """
    import hashlib

    digest = hashlib.sha256(b"".join((_HERE / name).read_bytes() for name in _SOURCES)).hexdigest()
    stamp = directory / "hybrid5dof-kernels.sha256"
    if stamp.exists() and stamp.read_text() == digest:
        return
    for pattern in ("kernels.*.nb[ic]", "stages.*.nb[ic]", "_generated.*.nb[ic]"):
        for path in directory.rglob(pattern):
            path.unlink(missing_ok=True)
    stamp.write_text(digest)


def _cached(directory: Path, kernel: str) -> bool:
    """Whether an index of ``kernel`` is already on disk (then loading is quick)."""
    return any(directory.rglob(f"kernels.{kernel}-*.nbi"))


def load_kernels(*, batch: bool = False) -> ModuleType:
    """The kernels module, compiled or loaded from the cache (once per process; the batch kernel on request)."""
    wanted = ("integrate", "integrate_batch") if batch else ("integrate",)
    missing = [name for name in wanted if name not in _loaded]
    directory = _directory[0] if _directory else cache_dir()  # before the kernels module: numba picks the
    _directory[:] = [directory]  # cache locator when it decorates
    from . import kernels

    if not missing:
        return kernels
    if not _loaded:
        _drop_stale(directory)
    cold = [name for name in missing if not _cached(directory, name)]
    if cold:
        message = (f"hybrid5dof: compiling the simulation kernels ({', '.join(cold)}; first use, about 15 s per "
                   f"kernel; cached in {directory})…")
        _LOG.info(message)
        print(message, file=sys.stderr, flush=True)
    start = time.perf_counter()
    from .warm import warm_up

    warm_up(kernels, batch=batch)
    elapsed = time.perf_counter() - start
    if cold:
        message = f"hybrid5dof: compiled the simulation kernels in {elapsed:.1f} s (later runs load them from disk)"
        _LOG.info(message)
        print(message, file=sys.stderr, flush=True)
    else:
        _LOG.info("loaded the cached simulation kernels in %.2f s", elapsed)
    _loaded.update(missing)
    return kernels
