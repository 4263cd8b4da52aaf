"""The hybrid machine's reference Newton–Euler recursion (an independent oracle: no Pinocchio)."""

from __future__ import annotations

from typing import Any

from ...reference.newton_euler import Body, NewtonEuler
from .dh_table import hybrid_dh_table
from .params import REFERENCE, Params

__all__ = ["hybrid_newton_euler"]


def hybrid_newton_euler(
    params: Params | None = None, *, coulomb_velocity_scale: float = 1e-2, with_rotor_and_friction: bool = True
) -> NewtonEuler:
    """The reference recursion of the hybrid robot's equivalent serial chain (SPEC §2, §3).

    Args:
        params: parameter set (the reference set when ``None``); link bodies from
            ``params.link(i)``, gravity ``[0, 0, −params.gravity]`` in frame 0.
        coulomb_velocity_scale: ``v_s`` of the friction's smooth sign [m/s or rad/s].
        with_rotor_and_friction: include ``params.rotor_inertia`` and the friction terms.
    """
    p = REFERENCE if params is None else params
    links = [link for link in hybrid_dh_table(p) if link.joint != "fixed"]
    bodies = [Body(*p.link(i)) for i in range(1, 6)]
    extra: dict[str, Any] = {}
    if with_rotor_and_friction:
        extra = {"rotor_inertia": p.rotor_inertia, "viscous": p.viscous_friction, "coulomb": p.coulomb_friction}
    return NewtonEuler(
        links, bodies, [0.0, 0.0, -p.gravity], coulomb_velocity_scale=coulomb_velocity_scale, **extra
    )
