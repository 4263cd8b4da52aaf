"""The ``params=`` argument shared by the hand-derived kinematics: ``None`` or a :class:`Params`."""

from __future__ import annotations

from typing import Any

from ...errors import InvalidInput
from .params import REFERENCE, Params

__all__ = ["resolve_params"]


def resolve_params(params: Any) -> Params:
    """The reference :class:`Params` for ``None``, ``params`` itself if it is one.

    Raises:
        InvalidInput: anything else (e.g. a dict or a :class:`~hybrid5dof.Robot`), named by type.
    """
    if params is None:
        return REFERENCE
    if isinstance(params, Params):
        return params
    raise InvalidInput(
        f"params must be a hybrid5dof.Params or None (the reference), got {type(params).__name__}"
        + (" (pass robot.params)" if hasattr(params, "params") else "")
    )
