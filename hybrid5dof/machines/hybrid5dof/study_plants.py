"""Parameter sets of the hybrid machine's studies: swept designs and randomly perturbed plants.

* :func:`design_params` applies a sweep point's named values (:data:`DESIGN_NAMES`) to a nominal
  :class:`Params`; the result is validated like any parameter set (a design the machine cannot
  have, e.g. screws too short for L3, raises :class:`~hybrid5dof.errors.InvalidParameters`).
* :func:`draw_plant` draws a Monte-Carlo plant from its own seed: per-link mass/inertia scale, COM
  offset, added viscous friction and nut-and-block mass. The same number of draws is made whatever
  the bounds, so with the same seed a plant's mass errors do not change when only ``com_error`` does.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..._checks import as_finite_float
from ...errors import InvalidInput
from .params import JOINT_NAMES, Params

__all__ = ["DESIGN_NAMES", "GAIN_NAMES", "LIMIT_NAMES", "SCALAR_FIELDS", "design_params", "draw_plant"]

#: Scalar :class:`Params` fields a sweep may set directly (SI).
SCALAR_FIELDS = ("L0", "L1", "L3", "nut_block_mass", "block_mass_fraction", "gravity")
#: Joint limits of the linear axes and of φ2 [m, rad]: ``phi1_min``, ``phi1_max``, …, ``phi3_max``.
LIMIT_NAMES = tuple(f"{joint}_{end}" for joint in JOINT_NAMES[:3] for end in ("min", "max"))
#: Everything a sweep may vary in the machine: scalar fields, limits, screw strokes, masses.
DESIGN_NAMES = (*SCALAR_FIELDS, *LIMIT_NAMES, "screw_stroke_min", "screw_stroke_max", "mass_scale",
                *(f"link_mass_{k}" for k in range(1, 6)))
#: Controller gains a study may set: ``kp`` [1/s²], ``kd`` [1/s].
GAIN_NAMES = ("kp", "kd")


def _scaled_link(link: int, factor: float, masses: list[float], inertias: list[Any]) -> None:
    masses[link] *= factor
    inertias[link] = tuple(tuple(factor * x for x in row) for row in inertias[link])


def design_params(nominal: Params, point: dict[str, Any]) -> Params:
    """``nominal`` with the point's :data:`DESIGN_NAMES` applied (other keys are ignored).

    ``link_mass_k`` sets link k's mass [kg] and scales its inertia alike (same shape, other density);
    ``mass_scale`` then scales every link's mass and inertia.

    Raises:
        InvalidInput: a massless link given a mass, a non-positive scale.
        InvalidParameters: the resulting machine is not valid (the message says why).
    """
    changes: dict[str, Any] = {name: float(point[name]) for name in SCALAR_FIELDS if name in point}
    lower, upper = list(nominal.q_lower), list(nominal.q_upper)
    for j, joint in enumerate(JOINT_NAMES[:3]):
        lower[j] = float(point.get(f"{joint}_min", lower[j]))
        upper[j] = float(point.get(f"{joint}_max", upper[j]))
    if (lower, upper) != (list(nominal.q_lower), list(nominal.q_upper)):
        changes.update(q_lower=tuple(lower), q_upper=tuple(upper))
    if "screw_stroke_min" in point or "screw_stroke_max" in point:
        changes["screw_stroke"] = (float(point.get("screw_stroke_min", nominal.screw_stroke[0])),
                                   float(point.get("screw_stroke_max", nominal.screw_stroke[1])))
    masses, inertias = list(nominal.link_masses), list(nominal.link_inertias)
    for k in range(1, 6):
        if f"link_mass_{k}" in point:
            target = float(point[f"link_mass_{k}"])
            if masses[k - 1] == 0.0:
                raise InvalidInput(f"link {k} is massless in the nominal machine; link_mass_{k} = {target!r} kg "
                                   "has no inertia to scale (sweep the links 2..5)")
            if not target > 0.0:
                raise InvalidInput(f"link_mass_{k} must be > 0 kg, got {target!r}")
            _scaled_link(k - 1, target / masses[k - 1], masses, inertias)
    if "mass_scale" in point:
        scale = float(point["mass_scale"])
        if not scale > 0.0:
            raise InvalidInput(f"mass_scale must be > 0, got {scale!r}")
        for k in range(5):
            _scaled_link(k, scale, masses, inertias)
    if masses != list(nominal.link_masses):
        changes.update(link_masses=tuple(masses), link_inertias=tuple(inertias))
    return nominal.replace(**changes) if changes else nominal


def _bound(value: Any, name: str, *, below_one: bool) -> float:
    bound = as_finite_float(value, name)
    if bound < 0.0 or (below_one and bound >= 1.0):
        valid = "in [0, 1) (a relative error)" if below_one else "≥ 0"
        raise InvalidInput(f"{name} must be {valid}, got {value!r}")
    return bound


def draw_plant(params: Params, seed: int, *, mass_error: float = 0.0, com_error: float = 0.0,
               friction_error: float = 0.0, nut_mass_error: float = 0.0) -> tuple[Params, dict[str, float]]:
    """A perturbed plant drawn from ``seed``, and the drawn values as table columns.

    Per link k (massless links keep their zero mass and COM): mass and inertia × ``s_k``,
    ``s_k ~ U(1 − mass_error, 1 + mass_error)`` (uniformly denser: stays physically consistent); COM
    + ``d_k``, each component ``~ U(−com_error, com_error)`` [m]. Per joint: viscous friction
    + ``U(0, friction_error)``. Nut-and-block mass × ``U(1 − nut_mass_error, 1 + nut_mass_error)``.

    Returns:
        ``(plant, columns)``: columns ``mass_scale_1..5``, ``com_shift_m_1..5`` (|d_k|),
        ``added_friction_phi1..5`` and ``nut_mass_scale``.

    Raises:
        InvalidInput: a bound out of range (relative ones in [0, 1), the others ≥ 0).
    """
    e_mass = _bound(mass_error, "mass_error", below_one=True)
    e_com = _bound(com_error, "com_error", below_one=False)
    e_friction = _bound(friction_error, "friction_error", below_one=False)
    e_nut = _bound(nut_mass_error, "nut_mass_error", below_one=True)
    rng = np.random.default_rng(seed)
    # always the same draws in the same order: one bound never shifts another's stream
    scales = 1.0 + e_mass * rng.uniform(-1.0, 1.0, 5)
    shifts = e_com * rng.uniform(-1.0, 1.0, (5, 3))
    friction = e_friction * rng.uniform(0.0, 1.0, 5)
    nut_scale = 1.0 + e_nut * float(rng.uniform(-1.0, 1.0))
    massive = np.array(params.link_masses) > 0.0
    scales, shifts = np.where(massive, scales, 1.0), np.where(massive[:, None], shifts, 0.0)
    plant = params.replace(
        link_masses=tuple(float(s * m) for s, m in zip(scales, params.link_masses, strict=True)),
        link_inertias=tuple(tuple(tuple(float(s * x) for x in row) for row in inertia)
                            for s, inertia in zip(scales, params.link_inertias, strict=True)),
        link_coms=tuple(tuple(float(c + d) for c, d in zip(com, shift, strict=True))
                        for com, shift in zip(params.link_coms, shifts, strict=True)),
        viscous_friction=tuple(float(v + f) for v, f in zip(params.viscous_friction, friction, strict=True)),
        nut_block_mass=nut_scale * params.nut_block_mass,
    )
    columns = {f"mass_scale_{k + 1}": float(scales[k]) for k in range(5)}
    columns.update({f"com_shift_m_{k + 1}": float(math.hypot(*shifts[k])) for k in range(5)})
    columns.update({f"added_friction_{joint}": float(friction[j]) for j, joint in enumerate(JOINT_NAMES)})
    columns["nut_mass_scale"] = nut_scale
    return plant, columns
