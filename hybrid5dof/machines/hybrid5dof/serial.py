"""The hybrid machine's equivalent serial chain (SPEC §2): :func:`load`, with the machine hooks attached.

:func:`load` builds the serial chain (nq = nv = 5) from the URDF of the whole machine by locking
the parallel-pair joints (:mod:`~hybrid5dof.machines.hybrid5dof.full_model`), whose bodies then
hang on the fixed base and leave the serial dynamics untouched, and attaches
:class:`~hybrid5dof.machines.hybrid5dof.hooks.HybridHooks` (``robot.machine``).
"""

from __future__ import annotations

from ...robot import Robot
from ._resolve import resolve_params
from .full_model import PARALLEL_JOINTS, build_full_model, serial_chain
from .hooks import HybridHooks
from .params import Params

__all__ = ["PARALLEL_JOINTS", "build_full_model", "load"]


def load(params: Params | None = None) -> Robot:
    """Load the hybrid robot's equivalent serial chain (SPEC §2), its machine hooks attached.

    Args:
        params: parameter set; the reference set of SPEC §3 when ``None``.

    Returns:
        A :class:`Robot` with nq = nv = 5, joints ``phi1..phi5``, tool frame ``"tool"`` and
        ``robot.machine`` a :class:`~hybrid5dof.machines.hybrid5dof.hooks.HybridHooks`.
    """
    p = resolve_params(params)
    robot = serial_chain(p)
    robot.machine = HybridHooks(p)
    return robot
