"""One limit exceeded along a trajectory: :class:`Violation` (shared by feasibility, simulate and the machines).

It lives on its own so that machine plug-ins (:mod:`hybrid5dof.machines`) can report their own
violations (e.g. screw strokes) through :class:`hybrid5dof.machine.MachineHooks` without importing
the feasibility checker, and the seam module need not import it either.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["VIOLATION_KINDS", "Violation", "bound_violations", "display_format"]

#: Kinds of :class:`Violation`.
VIOLATION_KINDS = ("position", "velocity", "effort", "stroke", "singularity")


@dataclass(frozen=True)
class Violation:
    """One limit exceeded along the trajectory.

    Attributes:
        joint: joint name (``"phi2"``) or actuator name (``"X1"``).
        number: 1-based joint number (actuators: their own number).
        kind: one of :data:`VIOLATION_KINDS`.
        value: the worst value reached (signed; speeds and efforts as magnitudes).
        limit: the bound it passes (signed).
        first_time: first sample time at which the bound is passed [s].
        excess: ``|value − limit|`` (> 0), same unit as ``value``.
        revolute: angles are shown in degrees.
    """

    joint: str
    number: int
    kind: str
    value: float
    limit: float
    first_time: float
    excess: float
    revolute: bool = False

    def message(self) -> str:
        """One line: e.g. "joint 2 (phi2) reaches 62.7° > limit 53.0° first at t = 0.157 s"."""
        relation = ">" if self.value > self.limit else "<"
        show = display_format(self.kind, self.revolute)
        subject = f"screw {self.joint}" if self.kind == "stroke" else f"joint {self.number} ({self.joint})"
        what = {"velocity": " speed", "effort": " effort", "singularity": " |angle|"}.get(self.kind, "")
        bound = {"stroke": "stroke end", "singularity": "singular at"}.get(self.kind, "limit")
        return (f"{subject}{what} reaches {show(self.value)} {relation} {bound} {show(self.limit)} "
                f"first at t = {self.first_time:.4g} s (excess {show(self.excess)})")

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dictionary (SI units: m, rad, s, N, N·m)."""
        return {"joint": self.joint, "number": self.number, "kind": self.kind, "value": self.value,
                "limit": self.limit, "first_time": self.first_time, "excess": self.excess,
                "message": self.message()}


def display_format(kind: str, revolute: bool) -> Callable[[float], str]:
    """Formatter of a value of ``kind`` (SI in, m / ° / N / N·m out)."""
    unit = {"position": ("m", "°"), "velocity": ("m/s", "°/s"), "effort": ("N", "N·m"),
            "stroke": ("m", "m"), "singularity": ("m", "°")}[kind][revolute]
    if not unit.startswith("°"):
        return lambda x: f"{x:.4g} {unit}"
    return lambda x: f"{math.degrees(x):.1f}{unit}" if abs(math.degrees(x)) >= 1.0 else f"{math.degrees(x):.3g}{unit}"


def bound_violations(signal: Any, times: Any, lower: float, upper: float, joint: str, number: int, kind: str,
                     revolute: bool) -> list[Violation]:
    """The violations of ``lower ≤ signal ≤ upper`` by ``signal`` (N,) sampled at ``times`` (N,) [s].

    Infinite bounds are skipped; each side passed gives one :class:`Violation` (worst value, first time).
    """
    signal, times = np.asarray(signal, dtype=float), np.asarray(times, dtype=float)
    found = []
    for limit, outside, worst in ((upper, signal > upper, np.max), (lower, signal < lower, np.min)):
        if math.isfinite(limit) and np.any(outside):
            value = float(worst(signal))
            found.append(Violation(joint, number, kind, value, float(limit), float(times[np.argmax(outside)]),
                                   abs(value - limit), revolute))
    return found
