"""The parameter vector of the generated code: names, order and :func:`parameter_vector` (numpy only).

The generated dynamics (:mod:`._generated`) read every physical number from one float64 vector
``p`` (:data:`PARAMETER_NAMES`), so a new :class:`~hybrid5dof.Params` needs no regeneration.
Links enter through their *standard (barycentric) parameters*, in which the dynamics are linear:
per DH link i = 1..5, ``m_i``, the first moments ``m_i c_i`` (3) and the inertia about the frame-i
origin ``J_i = I_c,i + m_i (|c_i|² 1 − c_i c_iᵀ)`` (6: xx, xy, xz, yy, yz, zz), all in frame i.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["LINK_FIELDS", "PARAMETER_INDEX", "PARAMETER_NAMES", "parameter_vector"]

#: Per-link standard parameters, in order (the ``J`` entries are about the frame origin).
LINK_FIELDS = ("m", "mx", "my", "mz", "Jxx", "Jxy", "Jxz", "Jyy", "Jyz", "Jzz")

#: Every entry of ``p``: 5 links × 10, geometry and gravity, the serial armature, then the closed loop's
#: ``L3``, the nut + block mass per leg, the block's inertia about its turning axis and the screw rotor.
PARAMETER_NAMES: tuple[str, ...] = (
    *(f"{name}{i}" for i in range(1, 6) for name in LINK_FIELDS),
    "L0", "L1", "g",
    *(f"Ia{i}" for i in range(1, 6)),
    "L3", "m_leg", "Izz_block", "Ia_screw",
)
PARAMETER_INDEX = {name: i for i, name in enumerate(PARAMETER_NAMES)}


def _standard(mass: float, com: NDArray[np.float64], inertia: NDArray[np.float64]) -> list[float]:
    j = inertia + mass * (float(com @ com) * np.eye(3) - np.outer(com, com))
    first = mass * com
    return [mass, *first.tolist(), j[0, 0], j[0, 1], j[0, 2], j[1, 1], j[1, 2], j[2, 2]]


def parameter_vector(params: Any, armature: Any = None) -> NDArray[np.float64]:
    """``p`` (len(PARAMETER_NAMES),) of a :class:`~hybrid5dof.Params`.

    Args:
        params: the machine's parameter set.
        armature: serial armature (5,) [kg or kg·m²]; ``params.rotor_inertia`` when ``None`` (a robot's
            Pinocchio ``model.armature`` may carry more, e.g. the joint PID's motor rotors).
    """
    values: list[float] = []
    for i in range(1, 6):
        values += _standard(*params.link(i))
    values += [params.L0, params.L1, params.gravity]
    values += list(np.asarray(params.rotor_inertia if armature is None else armature, dtype=float))
    values += [params.L3, params.nut_block_mass, float(params.block_inertia[2, 2]), float(params.rotor_inertia[0])]
    return np.array(values, dtype=float)
