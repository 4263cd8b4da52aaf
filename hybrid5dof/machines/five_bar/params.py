"""The five-bar's numbers, in one place: :class:`FiveBarParams` (SI units).

A planar five-bar in the vertical x–z plane (gravity along −z): base pivots A1 = (−a, 0, 0) and
A2 = (+a, 0, 0), actuated proximal links A_i→B_i (length ``proximal_length``), distal links B_i→P
(length ``distal_length``) joined at P by a passive revolute, a point mass at P carried by distal
link 1. Every link is a solid cylinder of radius ``link_radius``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import InvalidParameters

__all__ = ["JOINT_NAMES", "REFERENCE", "FiveBarParams", "rod_inertia"]

#: The independent coordinates θ1, θ2 (the actuated joints).
JOINT_NAMES = ("theta1", "theta2")


def rod_inertia(mass: float, length: float, radius: float) -> NDArray[np.float64]:
    """Inertia (3×3) [kg·m²] about the COM of a solid cylinder along x: m r²/2 along it, m(3r² + l²)/12 across."""
    across = mass * (3.0 * radius**2 + length**2) / 12.0
    return np.diag([mass * radius**2 / 2.0, across, across])


@dataclass(frozen=True)
class FiveBarParams:
    """Geometry and masses of the planar five-bar (m, kg, m/s²).

    Attributes:
        base_half_width: A1 = (−a, 0, 0), A2 = (+a, 0, 0) [m].
        proximal_length: |A_i B_i| [m]. distal_length: |B_i P| [m]. link_radius: cylinder radius [m].
        proximal_mass, distal_mass: each link's mass [kg]. tip_mass: point mass at P on distal link 1 [kg].
        gravity: magnitude along −z [m/s²].
    """

    base_half_width: float = 0.1
    proximal_length: float = 0.25
    distal_length: float = 0.35
    link_radius: float = 0.01
    proximal_mass: float = 1.0
    distal_mass: float = 0.8
    tip_mass: float = 0.5
    gravity: float = 9.81

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise InvalidParameters(f"{field.name} must be a finite number, got {value!r}")
            object.__setattr__(self, field.name, float(value))
        for name in ("base_half_width", "proximal_length", "distal_length", "link_radius", "proximal_mass",
                     "distal_mass"):
            if not getattr(self, name) > 0.0:
                raise InvalidParameters(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("tip_mass", "gravity"):
            if getattr(self, name) < 0.0:
                raise InvalidParameters(f"{name} must be ≥ 0, got {getattr(self, name)!r}")
        if self.link_radius >= 0.5 * min(self.proximal_length, self.distal_length):
            raise InvalidParameters(
                f"link_radius = {self.link_radius!r} m must be below half the shortest link "
                f"({0.5 * min(self.proximal_length, self.distal_length):.6g} m): did you give mm?"
            )

    def replace(self, **changes: Any) -> FiveBarParams:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def link_inertias(self) -> dict[str, tuple[float, NDArray[np.float64]]]:
        """``{link: (mass [kg], inertia about its COM (3×3) [kg·m²])}`` of the proximal and distal rods."""
        r = self.link_radius
        return {
            "proximal": (self.proximal_mass, rod_inertia(self.proximal_mass, self.proximal_length, r)),
            "distal": (self.distal_mass, rod_inertia(self.distal_mass, self.distal_length, r)),
        }


#: The issue's five-bar.
REFERENCE = FiveBarParams()
