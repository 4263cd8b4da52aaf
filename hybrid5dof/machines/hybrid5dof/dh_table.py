"""SPEC §2's modified-DH table of the hybrid machine, as :class:`~hybrid5dof.dh.DHLink` rows."""

from __future__ import annotations

import numpy as np

from ...dh.table import DHLink, JointType
from ._resolve import resolve_params
from .params import Params

__all__ = ["hybrid_dh_table"]


def hybrid_dh_table(params: Params | None = None) -> list[DHLink]:
    """SPEC §2's modified-DH table of the hybrid robot, with limits and link inertials.

    Rows 1..5 are the joints φ1..φ5, row 6 the fixed tool frame (SPEC §2).
    """
    p = resolve_params(params)
    quarter = np.pi / 4
    geometry: list[tuple[float, float, float, float, JointType, str]] = [
        (np.pi / 2, 0.0, 0.0, 0.0, "prismatic", "phi1"),
        (np.pi / 2, 0.0, 0.0, 0.0, "revolute", "phi2"),
        (0.0, 0.0, p.L0, np.pi / 2, "prismatic", "phi3"),
        (0.0, p.L1, 0.0, 0.0, "revolute", "phi4"),
        (quarter, 0.0, 0.0, 0.0, "revolute", "phi5"),
    ]
    rows = []
    for i, (alpha, a, d, theta, joint, name) in enumerate(geometry):
        mass, com, inertia = p.link(i + 1)
        rows.append(
            DHLink(alpha, a, d, theta, joint, name, lower=p.q_lower[i], upper=p.q_upper[i], mass=mass,
                   com=tuple(com.tolist()), inertia=tuple(tuple(row) for row in inertia.tolist()))
        )
    rows.append(DHLink(-quarter, 0.0, 0.0, 0.0, "fixed", "tool"))
    return rows
