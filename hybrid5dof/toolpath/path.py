"""A tool path as programmed: moves in a part frame, and its time law.

:class:`ToolPath` holds the moves of a CAM program (tool-tip positions, tool-axis unit vectors,
feeds) in the part frame, SI. :meth:`ToolPath.timed` places it in the robot base frame with a
:class:`PartFrame` and gives it a time law (:class:`MotionLimits`): every move is a jerk-limited
rest-to-rest profile (exact stop at every programmed point, so the tip stays on the programmed
segments and arcs), the tip never faster than the programmed feed and the axis never turning
faster than ``angular_speed``. On arcs the tip's total acceleration and jerk (the turning terms
included, see :func:`_arc_caps`) stay within ``acceleration`` and ``jerk`` too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import as_finite_float, as_float_array, as_matrix, as_vector
from ..errors import InvalidInput
from .geometry import ArcMove, LinearMove
from .motion import Piece, ToolMotionPath
from .scurve import SCurve

__all__ = ["MotionLimits", "PartFrame", "ToolPath", "feed_in_si"]

Array = NDArray[np.float64]
Move = LinearMove | ArcMove


@dataclass(frozen=True)
class PartFrame:
    """The part frame in the robot base frame: x_base = origin + rotation · x_part.

    Attributes:
        origin: part origin in the base frame (3,) [m].
        rotation: part axes in the base frame (3, 3), a rotation (identity: axes parallel to the base).
    """

    origin: Array = field(default_factory=lambda: np.zeros(3))
    rotation: Array = field(default_factory=lambda: np.eye(3))

    def __post_init__(self) -> None:
        origin = as_vector(self.origin, 3, "part origin")
        rotation = as_matrix(self.rotation, (3, 3), "part rotation")
        if np.max(np.abs(rotation.T @ rotation - np.eye(3))) > 1e-9 or np.linalg.det(rotation) < 0.0:
            raise InvalidInput(f"part rotation must be a rotation matrix (orthonormal, det +1), "
                               f"got {rotation.tolist()}")
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "rotation", rotation)

    def point(self, p: Array) -> Array:
        """A part-frame point (3,) [m] in the base frame."""
        return self.origin + self.rotation @ p

    def vector(self, v: Array) -> Array:
        """A part-frame direction (3,) in the base frame."""
        return self.rotation @ v


@dataclass(frozen=True)
class MotionLimits:
    """Time-law limits (SI). The tip limits apply to the tip travel, the angular ones to the axis turn.

    Attributes:
        rapid_speed: tip speed of RAPID / G0 moves [m/s].
        acceleration, jerk: tip limits [m/s², m/s³].
        angular_speed, angular_acceleration, angular_jerk: tool-axis turn limits [rad/s, rad/s², rad/s³].
        max_feed: cap on any programmed feed [m/s] (inf: none).
    """

    rapid_speed: float = 0.25
    acceleration: float = 2.0
    jerk: float = 50.0
    angular_speed: float = 1.5
    angular_acceleration: float = 10.0
    angular_jerk: float = 200.0
    max_feed: float = math.inf

    def __post_init__(self) -> None:
        for name in ("rapid_speed", "acceleration", "jerk", "angular_speed", "angular_acceleration",
                     "angular_jerk", "max_feed"):
            given = getattr(self, name)
            value = as_float_array(given, f"MotionLimits.{name}")  # strings, bools, complex: refused
            if value.shape != () or math.isnan(value) or value <= 0.0 or (math.isinf(value) and name != "max_feed"):
                valid = "a number > 0 (inf: no cap)" if name == "max_feed" else "a finite number > 0"
                raise InvalidInput(f"MotionLimits.{name} must be {valid}, got {given!r}")
            object.__setattr__(self, name, float(value))  # kept as a Python float, whatever was given


def _arc_caps(move: ArcMove, feed: float, limits: MotionLimits) -> tuple[float, float, float]:
    """Tip speed V, tangential acceleration A and tangential jerk J caps on an arc [m/s, m/s², m/s³].

    On a circle of radius r at speed v, tangential acceleration a_t and tangential jerk j_t the tip has
    acceleration a_t T + (v²/r) N and jerk (j_t − v³/r²) T + (3 v a_t / r) N. With

        V = min(feed, √(a r / 2), (j r² / 4)^(1/3)),  A = min(a √3/2, j r / (12 V)),  J = j / 2

    and |v| ≤ V, |a_t| ≤ A, |j_t| ≤ J (what the S-curve guarantees, wherever it is) the acceleration
    is at most √(3/4 + 1/4) a = a and the jerk at most √((1/2 + 1/4)² + (1/4)²) j ≈ 0.79 j.

    A helix (rise h, sweep Δ, length L = √((rΔ)² + h²)) turns less than its circle: each turning term
    above gains a factor (rΔ / L)² or (rΔ / L)³ ≤ 1, so the smallest radius and the helix length keep
    the bound. A slight spiral (``radius_change`` d, ε = |d| / L ≤ 1) adds d (ü ρ + 2Δ u̇² T) to the
    acceleration (at most 1.87 ε a) and d (u⃛ ρ + 6Δ u̇ ü T − 3Δ² u̇³ ρ) to the jerk (at most 1.75 ε j),
    ρ the radial direction: every cap scaled by 1 / (1 + 2ε) keeps the totals within the limits.
    """
    r, a, j = move.smallest_radius, limits.acceleration, limits.jerk
    scale = 1.0 / (1.0 + 2.0 * abs(move.radius_change) / move.length)  # 1 on circles and helices
    speed = min(feed, scale * math.sqrt(0.5 * a * r), scale * (0.25 * j * r * r) ** (1.0 / 3.0))
    acceleration = scale * min(0.5 * math.sqrt(3.0) * a, j * r / (12.0 * speed))
    return speed, acceleration, scale * 0.5 * j


def _move_law(move: Move, limits: MotionLimits) -> SCurve:
    """The S-curve of the move's parameter u ∈ [0, 1]: each limit divided by the travel it scales."""
    feed = limits.rapid_speed if move.rapid else min(move.feed, limits.max_feed)
    tip_acceleration, tip_jerk = limits.acceleration, limits.jerk
    if isinstance(move, ArcMove):  # the turning terms share the limits with the tangential ones
        feed, tip_acceleration, tip_jerk = _arc_caps(move, feed, limits)
    speed = acceleration = jerk = math.inf
    for travel, v, a, j in ((move.length, feed, tip_acceleration, tip_jerk),
                            (move.turn, limits.angular_speed, limits.angular_acceleration, limits.angular_jerk)):
        if travel > 0.0:
            speed, acceleration, jerk = min(speed, v / travel), min(acceleration, a / travel), min(jerk, j / travel)
    return SCurve(1.0, speed, acceleration, jerk)


def _s_law(curve: SCurve) -> Any:
    return lambda t: curve(t)


@dataclass(frozen=True)
class ToolPath:
    """A programmed tool path in the part frame (SI).

    Attributes:
        moves: the moves, in order (zero-length ones are dropped by the parsers, and counted in ``notes``).
        name: a name (the program's PARTNO or file name).
        units: the program's length unit at its end (``"mm"`` or ``"inch"``): the unit of ``--part-origin``.
        notes: what the parser accepted without effect on the motion (spindle, coolant words…), with lines.
    """

    moves: tuple[Move, ...]
    name: str = "toolpath"
    units: str = "mm"
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.moves:
            raise InvalidInput(f"tool path {self.name!r} has no motion (at least two distinct points are needed)")

    @property
    def points(self) -> Array:
        """Programmed tip points (M + 1, 3) [m], part frame: the start and every move's end."""
        return np.array([self.moves[0].at(np.zeros(1)).p[0]] + [m.at(np.ones(1)).p[0] for m in self.moves])

    @property
    def axes(self) -> Array:
        """Programmed tool axes (M + 1, 3), part frame, at the same points."""
        return np.array([self.moves[0].axis_start] + [m.axis_end for m in self.moves])

    def placed(self, frame: PartFrame) -> ToolPath:
        """The same path with every move expressed in the base frame."""
        moves: list[Move] = []
        for move in self.moves:
            if isinstance(move, LinearMove):
                moves.append(replace(move, start=frame.point(move.start), end=frame.point(move.end),
                                     axis_start=frame.vector(move.axis_start), axis_end=frame.vector(move.axis_end)))
            else:
                moves.append(replace(move, centre=frame.point(move.centre), normal=frame.vector(move.normal),
                                     e1=frame.vector(move.e1), axis=frame.vector(move.axis)))
        return replace(self, moves=tuple(moves))

    def timed(self, frame: PartFrame | None = None, limits: MotionLimits | None = None) -> ToolMotionPath:
        """The path placed by ``frame`` (the base frame when ``None``) with its time law.

        Returns:
            A :class:`ToolMotionPath`, one piece per move (kind ``"rapid"`` or ``"move"``).
        """
        placed = self if frame is None else self.placed(frame)
        limits = MotionLimits() if limits is None else limits
        pieces, t = [], 0.0
        for k, move in enumerate(placed.moves):
            curve = _move_law(move, limits)
            pieces.append(Piece(t, curve.duration, move, _s_law(curve), "rapid" if move.rapid else "move", k))
            t += curve.duration
        return ToolMotionPath(self.name, pieces)


def feed_in_si(value: Any, per_minute_unit: float, line: int) -> float:
    """A feed [unit/min] as m/s; ``per_minute_unit`` is the unit's length in m."""
    feed = as_finite_float(value, f"feed on line {line}")
    if feed <= 0.0:
        raise InvalidInput(f"line {line}: the feed rate must be > 0, got {feed!r}")
    return feed * per_minute_unit / 60.0
