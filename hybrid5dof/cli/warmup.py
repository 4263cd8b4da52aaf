"""``hybrid5dof warmup``: compile the compiled simulation backend's kernels ahead of the first run."""

from __future__ import annotations

import argparse
import time
from typing import Any

__all__ = ["register"]


def _run(args: argparse.Namespace) -> int:
    from ..machines.hybrid5dof.compiled.cache import cache_dir, load_kernels

    start = time.perf_counter()
    load_kernels(batch=True)
    print(f"simulation kernels ready in {time.perf_counter() - start:.1f} s (cache: {cache_dir()})")
    return 0


def register(subparsers: Any) -> None:
    """Add the ``warmup`` command."""
    parser = subparsers.add_parser("warmup", help="compile the compiled simulation kernels now (numba, cached on disk)")
    parser.set_defaults(func=_run)
