"""The hybrid machine's named scenarios: the report's reference paths by name (CLI ``--trajectory``)."""

from __future__ import annotations

from typing import Any

from ...errors import InvalidInput
from .params import Params
from .report_paths import lissajous, saddle

__all__ = ["TRAJECTORIES", "build_trajectory"]

#: Names accepted by :func:`build_trajectory`.
TRAJECTORIES = ("saddle", "lissajous")


def build_trajectory(name: str, params: Params | None = None) -> Any:
    """The named reference trajectory of SPEC §5 (see :data:`TRAJECTORIES`) for ``params`` (reference when ``None``).

    Raises:
        InvalidInput: an unknown name (the message lists the choices).
    """
    if name == "saddle":
        return saddle(params)
    if name == "lissajous":
        return lissajous(params)
    raise InvalidInput(f"unknown trajectory {name!r}; choices: {list(TRAJECTORIES)}")
