"""Memory budget of large allocations: estimate first, refuse with the estimate and the limit.

A run or a sampling whose arrays would not fit is refused *before* anything is allocated, with
:class:`~hybrid5dof.errors.InvalidInput` naming the estimate, the limit and how to change either,
instead of dying minutes later in a raw ``MemoryError`` (or swapping the machine to a halt).

The limit is :data:`DEFAULT_LIMIT` (4 GiB) unless the environment variable
``HYBRID5DOF_MEMORY_LIMIT`` sets another: bytes, or a number with a ``K``/``M``/``G``/``T`` suffix
(powers of 1024), e.g. ``HYBRID5DOF_MEMORY_LIMIT=16G``.
"""

from __future__ import annotations

import math
import os
import re

from .errors import InvalidInput

__all__ = ["DEFAULT_LIMIT", "ENV_VAR", "check_memory", "format_bytes", "memory_limit"]

#: Default budget for one allocation-heavy call [bytes].
DEFAULT_LIMIT = 4 * 1024**3
#: The environment variable overriding :data:`DEFAULT_LIMIT`.
ENV_VAR = "HYBRID5DOF_MEMORY_LIMIT"
_SUFFIXES = {"": 1, "K": 1024, "M": 1024**2, "G": 1024**3, "T": 1024**4}
_SIZE = re.compile(r"([0-9.E+-]+)\s*([KMGT]?)(?:I?B)?")


def memory_limit() -> int:
    """The memory budget [bytes]: ``$HYBRID5DOF_MEMORY_LIMIT`` if set, else :data:`DEFAULT_LIMIT`.

    Raises:
        InvalidInput: the variable is set but is not a positive size such as ``8G`` or ``500000000``.
    """
    raw = os.environ.get(ENV_VAR, "").strip()
    if not raw:
        return DEFAULT_LIMIT
    match = _SIZE.fullmatch(raw.upper())
    try:
        value = float(match.group(1)) * _SUFFIXES[match.group(2)] if match else math.nan
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise InvalidInput(f"{ENV_VAR}={raw!r} must be a positive size in bytes, e.g. 8G, 512M or 4000000000")
    return int(value)


def format_bytes(nbytes: float) -> str:
    """``nbytes`` in human units, e.g. ``"3.7 GiB"``."""
    value = float(nbytes)
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if value < 1024.0 or unit == "TiB":
            return f"{value:.3g} {unit}" if unit != "B" else f"{value:.0f} B"
        value /= 1024.0
    raise AssertionError("unreachable")  # pragma: no cover


def check_memory(nbytes: float, what: str, hint: str) -> None:
    """Refuse an allocation of about ``nbytes`` above :func:`memory_limit`.

    Args:
        nbytes: the estimate [bytes].
        what: what needs it, e.g. ``"simulate: 2.0e+10 steps of dt = 1e-09 s"``.
        hint: how to need less, e.g. ``"use a larger dt or a shorter duration"``.

    Raises:
        InvalidInput: the estimate exceeds the limit; the message gives both and the variable to set.
    """
    limit = memory_limit()
    if nbytes > limit:
        raise InvalidInput(
            f"{what} needs ≈ {format_bytes(nbytes)} of memory, over the limit of {format_bytes(limit)}: {hint} "
            f"(or raise the limit, e.g. {ENV_VAR}={max(1, math.ceil(1.25 * nbytes / 1024**3))}G)"
        )
