"""Robot parameters: the single source of truth (SPEC §3), in SI units.

Every length is in m, angle in rad, mass in kg, inertia in kg·m². The URDF,
the Pinocchio models and the hand-derived references all read from
:class:`Params`; nothing else holds a number of the machine.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import InvalidParameters
from ...inertia import check_inertia, pseudo_inertia
from .drive_params import REFERENCE_DRIVES, DriveParams
from .params_bounds import MAX_LENGTH, check_plausible

__all__ = ["JOINT_NAMES", "MAX_LENGTH", "REFERENCE", "Params", "check_inertia", "pseudo_inertia"]

#: Names of the equivalent serial joints, in the order of ``q``.
JOINT_NAMES = ("phi1", "phi2", "phi3", "phi4", "phi5")

_MM = 1e-3

# MAX_LENGTH: the longest link length accepted [m], a machine tool, not a crane (catches mm given
# as m); it lives with the other plausibility bounds in params_bounds.
_KG_MM2 = 1e-6

# Link masses [kg], COM in DH frame i [mm], rotational inertia about the COM [kg·mm²]
# (SPEC §3: Q·I·Qᵀ of the report's source values). Link 1 is the massless carriage.
_LINK_MASSES = (0.0, 83.025, 21.333, 8.022, 9.120)
_LINK_COMS_MM = (
    (0.0, 0.0, 0.0),
    (0.0, 0.0, -44.182),
    (145.437, -1.306, -848.925),
    (0.0, 285.9908, -376.0564),
    (-52.909, -184.7253, -184.7253),
)
_LINK_INERTIAS_KG_MM2 = (
    ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    ((3291706.841, 61.008, 15.858), (61.008, 5095170.782, 1019.065), (15.858, 1019.065, 2367692.766)),
    ((1475990.573, -3970.014, -748196.633), (-3970.014, 2366543.574, -8327.223), (-748196.633, -8327.223, 911968.216)),
    ((142265.977, -0.082, -0.079), (-0.082, 31202.774, -32188.731), (-0.079, -32188.731, 123206.966)),
    ((36160.108, -13028.529, -13067.197), (-13028.529, 106824.280, -12748.551), (-13067.197, -12748.551, 106825.978)),
)

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]


def _scaled(values: Any, factor: float) -> Any:
    if isinstance(values, tuple):
        return tuple(_scaled(v, factor) for v in values)
    return float(values) * factor


def _box_inertia(mass: float, size: tuple[float, ...]) -> NDArray[np.float64]:
    """Inertia of a solid box of ``mass`` [kg] and edge lengths ``size`` [m] about its centre [kg·m²]."""
    x, y, z = size
    return mass / 12.0 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])


@dataclass(frozen=True)
class Params:
    """Parameters of the hybrid 5-DOF robot, SI units (SPEC §3).

    Attributes:
        L0: ram offset along the DH z3 axis [m].
        L1: horizontal arm length [m].
        L3: spacing of the two ball screws [m].
        q_lower: lower joint limits (φ1 [m], φ2 [rad], φ3 [m], φ4 [rad], φ5 [rad]);
            ``-inf`` marks an unlimited (continuous) joint.
        q_upper: upper joint limits, same units; ``+inf`` for unlimited.
        link_masses: masses of DH links 1..5 [kg].
        link_coms: centre of mass of each link in its DH frame [m], 5×3.
        link_inertias: rotational inertia about each COM, DH-frame axes [kg·m²], 5×3×3.
        nut_block_mass: mass of each nut with its sliding block [kg] (assumption).
        block_mass_fraction: share of ``nut_block_mass`` in the rotating block; the rest is
            the nut, which only translates (assumption).
        block_size: block box dimensions (x, y, z) [m]; gives the block's rotational inertia.
        screw_stroke: usable nut travel (X_min, X_max) on each screw, along −y0 [m].
        gravity: gravitational acceleration magnitude, acting along −z0 [m/s²].
        viscous_friction: joint viscous friction coefficients (N·s/m or N·m·s/rad), 5.
        coulomb_friction: joint Coulomb friction levels (N or N·m), 5.
        rotor_inertia: reflected rotor inertia per joint (kg or kg·m²), 5 (Pinocchio armature).
            The serial model puts entry i on φi. The closed-loop machine has motors on the
            screws, not on φ1, φ2: entry 0 goes on each screw X1 and X2 and entry 1 is unused,
            so the two models agree (``nut_block_mass = 0``) only when entries 0 and 1 are zero.
        velocity_limits: nominal joint speed ratings (m/s or rad/s), 5 (assumption: the report
            gives none; written to the URDF and reported, never a hard limit of SPEC).
        effort_limits: nominal joint effort ratings (N or N·m), 5 (assumption, as above).
        drives: the five servo drives on X1, X2, φ3, φ4, φ5 and the joint acceleration ratings
            (:class:`~hybrid5dof.machines.hybrid5dof.drive_params.DriveParams`, catalogue-like assumptions).
    """

    L0: float = 1.085
    L1: float = 0.450
    L3: float = 0.420
    q_lower: tuple[float, ...] = (-0.20, -math.radians(53.0), 0.0, -math.inf, -math.inf)
    q_upper: tuple[float, ...] = (1.80, math.radians(53.0), 1.20, math.inf, math.inf)
    link_masses: tuple[float, ...] = _LINK_MASSES
    link_coms: tuple[Vec3, ...] = field(default=_scaled(_LINK_COMS_MM, _MM))
    link_inertias: tuple[Mat3, ...] = field(default=_scaled(_LINK_INERTIAS_KG_MM2, _KG_MM2))
    nut_block_mass: float = 2.5
    block_mass_fraction: float = 0.4
    block_size: Vec3 = (0.10, 0.08, 0.06)
    screw_stroke: tuple[float, float] = (-0.48, 2.08)
    gravity: float = 9.81
    viscous_friction: tuple[float, ...] = (0.0,) * 5
    coulomb_friction: tuple[float, ...] = (0.0,) * 5
    rotor_inertia: tuple[float, ...] = (0.0,) * 5
    velocity_limits: tuple[float, ...] = (5.0, 12.0, 5.0, 12.0, 12.0)
    effort_limits: tuple[float, ...] = (20000.0, 5000.0, 20000.0, 1000.0, 1000.0)
    drives: DriveParams = REFERENCE_DRIVES

    def __post_init__(self) -> None:
        # lists and arrays become nested tuples of floats: hashable, comparable, immutable
        for name, shape in _FIELD_SHAPES.items():
            object.__setattr__(self, name, _as_float_tuple(name, getattr(self, name), shape))
        _validate(self)

    # -- derived quantities (arrays are fresh copies: the dataclass stays immutable) --
    @property
    def lower(self) -> NDArray[np.float64]:
        """Lower joint limits as an array, shape (5,)."""
        return np.array(self.q_lower, dtype=float)

    @property
    def upper(self) -> NDArray[np.float64]:
        """Upper joint limits as an array, shape (5,)."""
        return np.array(self.q_upper, dtype=float)

    @functools.cached_property
    def limit_arrays(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(lower, upper) joint limits, shape (5,) each, computed once and read-only (hot paths)."""
        lower, upper = self.lower, self.upper
        lower.flags.writeable = upper.flags.writeable = False
        return lower, upper

    @property
    def nut_mass(self) -> float:
        """Mass of one nut, which only translates [kg]."""
        return self.nut_block_mass * (1.0 - self.block_mass_fraction)

    @property
    def block_mass(self) -> float:
        """Mass of one sliding block, which translates and turns [kg]."""
        return self.nut_block_mass * self.block_mass_fraction

    @property
    def block_inertia(self) -> NDArray[np.float64]:
        """Rotational inertia of one block about its centre (a solid box) [kg·m²], 3×3."""
        return _box_inertia(self.block_mass, self.block_size)

    @property
    def nut_inertia(self) -> NDArray[np.float64]:
        """Rotational inertia of one nut about its centre [kg·m²], 3×3: a box of ``block_size``.

        The nut only translates, so this never enters the dynamics; it makes the URDF body valid.
        """
        return _box_inertia(self.nut_mass, self.block_size)

    @property
    def total_moving_mass(self) -> float:
        """Mass carried by φ1 in the equivalent serial model [kg] (121.5 for the reference)."""
        return float(sum(self.link_masses))

    def link(self, index: int) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
        """Mass [kg], COM [m] (3,) and inertia about the COM [kg·m²] (3, 3) of DH link ``index`` (1..5)."""
        if not isinstance(index, (int, np.integer)) or isinstance(index, bool) or index not in range(1, 6):
            raise InvalidParameters(f"link index must be 1..5, got {index!r}")
        i = index - 1
        return float(self.link_masses[i]), np.array(self.link_coms[i]), np.array(self.link_inertias[i])

    def replace(self, **changes: Any) -> Params:
        """Return a copy with ``changes`` applied (validated like any construction).

        Raises:
            InvalidParameters: an unknown field name (the message lists the valid ones) or a bad value.
        """
        unknown = sorted(set(changes) - set(_FIELD_SHAPES) - {"drives"})
        if unknown:
            valid = sorted([*_FIELD_SHAPES, "drives"])
            raise InvalidParameters(f"unknown parameter(s) {unknown}; valid names: {valid}")
        return dataclasses.replace(self, **changes)


#: Shape of every field; () marks a scalar.
_FIELD_SHAPES: dict[str, tuple[int, ...]] = {
    "L0": (), "L1": (), "L3": (), "q_lower": (5,), "q_upper": (5,), "link_masses": (5,),
    "link_coms": (5, 3), "link_inertias": (5, 3, 3), "nut_block_mass": (), "block_mass_fraction": (),
    "block_size": (3,), "screw_stroke": (2,), "gravity": (), "viscous_friction": (5,),
    "coulomb_friction": (5,), "rotor_inertia": (5,), "velocity_limits": (5,), "effort_limits": (5,),
}


def _as_float_tuple(name: str, value: Any, shape: tuple[int, ...]) -> Any:
    """``value`` as a float (shape ``()``) or nested tuples of floats of ``shape``, else InvalidParameters."""
    kind = "a number" if not shape else f"numbers of shape {shape}"
    if isinstance(value, (bool, np.bool_, str, bytes)):
        raise InvalidParameters(f"{name} must be {kind}, got {value!r}")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameters(f"{name} must be {kind}, got {value!r}") from exc
    if array.shape != shape:
        entries = f"{shape[0]} entries" if shape else "a scalar"
        raise InvalidParameters(f"{name} must have {entries} (shape {shape}), got shape {array.shape}: {value!r}")
    return float(array) if not shape else _nested_tuple(array.tolist())


def _nested_tuple(values: Any) -> Any:
    return tuple(_nested_tuple(v) for v in values) if isinstance(values, list) else float(values)


def _validate(p: Params) -> None:
    if not isinstance(p.drives, DriveParams):  # the five drives (drive_params.py), validated there
        raise InvalidParameters(f"drives must be a DriveParams (drive_params.py), got {type(p.drives).__name__}")
    check_plausible(p)  # unit slips first (COMs in mm, inertias in kg·mm², g = 9810…): they pass the physics
    for name in ("L0", "L1", "L3", "gravity"):
        value = getattr(p, name)
        if not math.isfinite(value):
            raise InvalidParameters(f"{name} must be a finite number, got {value!r}")
    for name in ("L0", "L1", "L3"):
        value = getattr(p, name)
        if value <= 0.0:
            raise InvalidParameters(f"{name} must be a positive length in m, got {value!r}")
        if value > MAX_LENGTH:
            # the report works in mm: 1085 for L0 is almost certainly a unit slip
            raise InvalidParameters(
                f"{name} = {value!r} m is longer than {MAX_LENGTH:g} m; lengths are in metres "
                f"(did you give mm? {value!r} mm = {value * 1e-3!r} m)"
            )
    if p.gravity < 0.0:
        raise InvalidParameters(f"gravity must be ≥ 0 m/s², got {p.gravity!r}")
    lower, upper = p.lower, p.upper
    if np.any(np.isnan(lower)) or np.any(np.isnan(upper)):
        raise InvalidParameters(f"joint limits must not be NaN: q_lower={p.q_lower}, q_upper={p.q_upper}")
    for i in range(5):
        if not lower[i] < upper[i]:
            raise InvalidParameters(
                f"joint {JOINT_NAMES[i]}: q_lower[{i}]={float(lower[i])!r} must be < q_upper[{i}]={float(upper[i])!r}"
            )
    for i in (0, 1, 2):
        if not (math.isfinite(lower[i]) and math.isfinite(upper[i])):
            raise InvalidParameters(
                f"joint {JOINT_NAMES[i]} must have finite limits, got [{float(lower[i])}, {float(upper[i])}]"
            )
    phi2_max = max(abs(lower[1]), abs(upper[1]))
    if phi2_max >= math.pi / 2:
        raise InvalidParameters(
            f"φ2 limits must lie inside (−π/2, π/2) rad (the screw map is singular at ±π/2), got {phi2_max!r}"
        )
    for name in ("velocity_limits", "effort_limits"):
        values = np.asarray(getattr(p, name), dtype=float)
        if not (np.all(np.isfinite(values)) and np.all(values > 0.0)):
            raise InvalidParameters(f"{name} must hold 5 positive finite values, got {getattr(p, name)}")
    for name in ("viscous_friction", "coulomb_friction", "rotor_inertia"):
        values = np.asarray(getattr(p, name), dtype=float)
        if not np.all(np.isfinite(values)) or np.any(values < 0.0):
            raise InvalidParameters(f"{name} entries must be finite and ≥ 0, got {getattr(p, name)}")
    for i in range(5):
        check_inertia(f"link {i + 1}", float(p.link_masses[i]), p.link_coms[i], p.link_inertias[i])
    if p.total_moving_mass <= 0.0:
        raise InvalidParameters("the links carried by φ1 must have a positive total mass")
    if not (math.isfinite(p.nut_block_mass) and p.nut_block_mass >= 0.0):
        raise InvalidParameters(f"nut_block_mass must be ≥ 0 kg, got {p.nut_block_mass!r}")
    if not 0.0 <= p.block_mass_fraction <= 1.0:
        raise InvalidParameters(f"block_mass_fraction must lie in [0, 1], got {p.block_mass_fraction!r}")
    if any(not (math.isfinite(s) and s > 0.0) for s in p.block_size):
        raise InvalidParameters(f"block_size must be three positive lengths in m, got {p.block_size!r}")
    x_min, x_max = p.screw_stroke
    if not (math.isfinite(x_min) and math.isfinite(x_max)):
        raise InvalidParameters(f"screw_stroke must be two finite positions in m, got {p.screw_stroke!r}")
    reach = 0.5 * p.L3 * math.tan(phi2_max)
    need = (lower[0] - reach, upper[0] + reach)
    if not (x_min <= need[0] and need[1] <= x_max):
        raise InvalidParameters(
            f"screw_stroke {p.screw_stroke} m must cover every in-limit (φ1, φ2): it needs "
            f"[{need[0]:.4f}, {need[1]:.4f}] m"
        )


#: The reference parameter set of SPEC §3.
REFERENCE = Params()
