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
_loaded: ModuleType | None = None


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

        config.CACHE_DIR = str(base)
    except ImportError:  # pragma: no cover - numba is a core dependency
        pass
    return base


def _cached(directory: Path) -> bool:
    """Whether an index of the loop kernel is already on disk (then loading is quick)."""
    return any(directory.rglob("kernels.integrate-*.nbi"))


def load_kernels() -> ModuleType:
    """The kernels module, compiled or loaded from the cache (once per process)."""
    global _loaded
    if _loaded is not None:
        return _loaded
    directory = cache_dir()
    cold = not _cached(directory)
    if cold:
        message = f"hybrid5dof: compiling the simulation kernels (first use; cached in {directory})…"
        _LOG.info(message)
        print(message, file=sys.stderr, flush=True)
    start = time.perf_counter()
    from . import kernels
    from .warm import warm_up

    warm_up(kernels)
    elapsed = time.perf_counter() - start
    if cold:
        message = f"hybrid5dof: compiled the simulation kernels in {elapsed:.1f} s (later runs load them)"
        _LOG.info(message)
        print(message, file=sys.stderr, flush=True)
    else:
        _LOG.info("loaded the cached simulation kernels in %.2f s", elapsed)
    _loaded = kernels
    return kernels
