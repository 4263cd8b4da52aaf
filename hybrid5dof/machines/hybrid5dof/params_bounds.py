"""Plausibility bounds of :class:`~hybrid5dof.machines.hybrid5dof.params.Params`: unit slips refused.

The report gives its numbers in mm, kg·mm² and degrees; ``Params`` is SI. A value typed in the
report's unit is 10³–10⁶ too large and every dynamics result is then silently wrong by as much.
Each dimensional field has an upper bound far above any machine tool of this kind and far below
the slipped value; a value beyond it is refused with :class:`~hybrid5dof.errors.InvalidParameters`
naming the field, the value, the bound and the likely slip ("did you give mm?").

Bounds (SI): prismatic limits and screw strokes ≤ 20 m (:data:`MAX_LENGTH`); revolute limits
≤ 4π rad; centres of mass ≤ 5 m from their frame; radii of gyration √(tr I / 2m) ≤ 5 m; link masses
≤ 10 t, each nut block ≤ 1 t; block edges ≤ 2 m; gravity ≤ 100 m/s²; speed ratings ≤ 100 m/s
or 200 rad/s; effort ratings ≤ 10⁶ N or 10⁵ N·m. The friction and rotor-inertia entries are not
bounded: reflected through a screw they legitimately span many decades.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...errors import InvalidParameters

__all__ = [
    "MAX_BLOCK_SIZE",
    "MAX_COM_OFFSET",
    "MAX_GRAVITY",
    "MAX_GYRATION_RADIUS",
    "MAX_LENGTH",
    "MAX_LINK_MASS",
    "MAX_NUT_BLOCK_MASS",
    "MAX_REVOLUTE_LIMIT",
    "check_plausible",
]

#: Longest length accepted [m] (limits of the prismatic joints, screw strokes).
MAX_LENGTH = 20.0
#: Largest finite revolute joint limit [rad] (two turns).
MAX_REVOLUTE_LIMIT = 4.0 * math.pi
#: Farthest centre of mass from its link frame [m].
MAX_COM_OFFSET = 5.0
#: Largest radius of gyration √(tr I / 2m) of a link about its COM [m].
MAX_GYRATION_RADIUS = 5.0
#: Heaviest link [kg].
MAX_LINK_MASS = 10_000.0
#: Heaviest nut with its block [kg].
MAX_NUT_BLOCK_MASS = 1_000.0
#: Longest block edge [m].
MAX_BLOCK_SIZE = 2.0
#: Strongest gravity [m/s²] (ten times the Earth's).
MAX_GRAVITY = 100.0
#: Speed rating bounds: prismatic [m/s], revolute [rad/s].
_MAX_SPEED = {"m": 100.0, "rad": 200.0}
#: Effort rating bounds: prismatic [N], revolute [N·m].
_MAX_EFFORT = {"m": 1e6, "rad": 1e5}
#: Joint kinds in the order of q: φ1, φ3 prismatic; φ2, φ4, φ5 revolute.
_KINDS = ("m", "rad", "m", "rad", "rad")


def _refuse(field: str, value: float, unit: str, bound: float, slip: str, factor: float) -> None:
    """Raise the "did you give …?" error: ``value`` of ``field`` in ``unit`` exceeds ``bound``."""
    raise InvalidParameters(
        f"{field} = {value:.6g} {unit} is beyond the plausible {bound:.4g} {unit}; Params takes {unit} "
        f"(did you give {slip}? {value:.6g} {slip} = {value * factor:.6g} {unit})"
    )


def _over(value: float, bound: float) -> bool:
    return math.isfinite(value) and abs(value) > bound  # NaN and inf: left to the finiteness checks


def _check_limits(p: Any) -> None:
    for side in ("q_lower", "q_upper"):
        for i, (value, kind) in enumerate(zip(getattr(p, side), _KINDS, strict=True)):
            if not math.isfinite(value):
                continue  # ±inf marks an unlimited joint
            if kind == "m" and _over(value, MAX_LENGTH):
                _refuse(f"{side}[{i}]", value, "m", MAX_LENGTH, "mm", 1e-3)
            if kind == "rad" and _over(value, MAX_REVOLUTE_LIMIT):
                _refuse(f"{side}[{i}]", value, "rad", MAX_REVOLUTE_LIMIT, "degrees", math.pi / 180.0)


def _check_links(p: Any) -> None:
    for i, mass in enumerate(p.link_masses):
        if _over(mass, MAX_LINK_MASS):
            _refuse(f"link_masses[{i}]", mass, "kg", MAX_LINK_MASS, "g", 1e-3)
    for i, com in enumerate(p.link_coms):
        for axis, value in zip("xyz", com, strict=True):
            if _over(value, MAX_COM_OFFSET):
                _refuse(f"link_coms[{i}] ({axis})", value, "m", MAX_COM_OFFSET, "mm", 1e-3)
    for i, (mass, inertia) in enumerate(zip(p.link_masses, p.link_inertias, strict=True)):
        trace = float(np.trace(np.asarray(inertia, dtype=float)))
        if not (mass > 0.0 and math.isfinite(trace)):
            continue  # massless or non-finite: check_inertia reports it
        radius = math.sqrt(max(trace, 0.0) / (2.0 * mass))
        if radius > MAX_GYRATION_RADIUS:
            raise InvalidParameters(
                f"link_inertias[{i}] has trace {trace:.6g} kg·m² for a mass of {mass:g} kg: a radius of gyration "
                f"of {radius:.4g} m, beyond the plausible {MAX_GYRATION_RADIUS:g} m; inertias are in kg·m² "
                f"(did you give kg·mm²? trace {trace:.6g} kg·mm² = {trace * 1e-6:.6g} kg·m²)"
            )


def _check_nuts_and_screws(p: Any) -> None:
    if _over(p.nut_block_mass, MAX_NUT_BLOCK_MASS):
        _refuse("nut_block_mass", p.nut_block_mass, "kg", MAX_NUT_BLOCK_MASS, "g", 1e-3)
    for i, value in enumerate(p.block_size):
        if _over(value, MAX_BLOCK_SIZE):
            _refuse(f"block_size[{i}]", value, "m", MAX_BLOCK_SIZE, "mm", 1e-3)
    for i, value in enumerate(p.screw_stroke):
        if _over(value, MAX_LENGTH):
            _refuse(f"screw_stroke[{i}]", value, "m", MAX_LENGTH, "mm", 1e-3)


def _check_environment_and_ratings(p: Any) -> None:
    if _over(p.gravity, MAX_GRAVITY):
        _refuse("gravity", p.gravity, "m/s²", MAX_GRAVITY, "mm/s²", 1e-3)
    for i, (speed, effort, kind) in enumerate(zip(p.velocity_limits, p.effort_limits, _KINDS, strict=True)):
        if _over(speed, _MAX_SPEED[kind]):
            slip, factor = ("mm/s", 1e-3) if kind == "m" else ("deg/s", math.pi / 180.0)
            _refuse(f"velocity_limits[{i}]", speed, f"{kind}/s", _MAX_SPEED[kind], slip, factor)
        if _over(effort, _MAX_EFFORT[kind]):
            unit, slip = ("N", "mN") if kind == "m" else ("N·m", "N·mm")
            _refuse(f"effort_limits[{i}]", effort, unit, _MAX_EFFORT[kind], slip, 1e-3)


def check_plausible(p: Any) -> None:
    """Refuse a parameter set with a value beyond its field's plausibility bound (a unit slip).

    Args:
        p: a :class:`~hybrid5dof.machines.hybrid5dof.params.Params` (fields already converted to floats).

    Raises:
        InvalidParameters: naming the field, the value, the bound and the likely unit slip.
    """
    _check_limits(p)
    _check_links(p)
    _check_nuts_and_screws(p)
    _check_environment_and_ratings(p)
