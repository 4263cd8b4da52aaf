"""Tool motion in time: tip position and tool axis with their time derivatives, piece by piece.

A :class:`ToolMotionPath` is a sequence of :class:`Piece` objects, each a geometry (something
with ``at(u) -> PathPoint``, e.g. a :class:`~hybrid5dof.toolpath.geometry.LinearMove`) driven by a
time law u(t). The tool motion follows by the chain rule, exactly:

    ṗ = p'(u) u̇,   p̈ = p''(u) u̇² + p'(u) ü   (likewise for the tool axis).

Everything is in the robot base frame, SI (m, s, rad).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInput
from .geometry import PathPoint

__all__ = ["Hold", "Piece", "ToolMotion", "ToolMotionPath", "by_piece", "identity_law"]

Array = NDArray[np.float64]
Law = Callable[[Array], tuple[Array, Array, Array]]


class ToolMotion(NamedTuple):
    """Tool motion at times t: each field (N, 3) (or (3,) for a scalar time), base frame.

    Attributes:
        p, v, a: tip position [m], velocity [m/s], acceleration [m/s²].
        axis, axis_rate, axis_acc: unit tool axis, its rate [1/s] and its second derivative [1/s²].
    """

    p: Array
    v: Array
    a: Array
    axis: Array
    axis_rate: Array
    axis_acc: Array


@dataclass(frozen=True)
class Hold:
    """A still tool (a dwell): tip at ``point`` (3,) [m], axis ``axis`` (3,) unit."""

    point: Array
    axis: Array
    line: int = 0

    def at(self, u: Array) -> PathPoint:
        """Constant geometry at parameters ``u`` (N,)."""
        n = np.asarray(u).reshape(-1).size
        zero = np.zeros((n, 3))
        return PathPoint(np.tile(self.point, (n, 1)), zero, zero.copy(), np.tile(self.axis, (n, 1)),
                         zero.copy(), zero.copy())


def by_piece(index: NDArray[np.intp]) -> Iterator[tuple[int, NDArray[np.intp]]]:
    """``(k, rows)`` for every piece k present in ``index`` (N,): the sample rows of piece k, in order.

    One sort for all pieces (O(N log N)); a boolean mask per piece costs O(N × pieces), which made long
    programs quadratic.
    """
    if index.size == 0:
        return
    order = np.argsort(index, kind="stable")
    ordered = index[order]
    starts = np.flatnonzero(np.r_[True, ordered[1:] != ordered[:-1]])
    ends = np.r_[starts[1:], ordered.size]
    for start, end in zip(starts.tolist(), ends.tolist(), strict=True):
        yield int(ordered[start]), order[start:end]


def identity_law(t: Array) -> tuple[Array, Array, Array]:
    """u = t: for geometries already parametrized by time (u̇ = 1, ü = 0)."""
    t = np.asarray(t, dtype=float)
    return t.copy(), np.ones_like(t), np.zeros_like(t)


@dataclass(frozen=True)
class Piece:
    """One piece of a timeline.

    Attributes:
        start: start time [s]. duration: [s] (> 0).
        geometry: ``at(u) -> PathPoint``.
        law: local time [s] → (u, u̇, ü); u at 0 and at ``duration`` are the piece's ends.
        kind: ``"move"``, ``"rapid"``, ``"dwell"`` or ``"curve"``.
        source: index of the program move it comes from (−1 for inserted pieces).
    """

    start: float
    duration: float
    geometry: Any
    law: Law
    kind: str = "move"
    source: int = -1

    @property
    def end(self) -> float:
        """End time [s]."""
        return self.start + self.duration

    def parameter(self, local: Array) -> tuple[Array, Array, Array]:
        """(u, u̇, ü) at local times (N,) [s], clipped to the piece."""
        return self.law(np.clip(np.asarray(local, dtype=float), 0.0, self.duration))


def _compose(point: PathPoint, ud: Array, udd: Array) -> ToolMotion:
    w, w2 = ud[:, None], (ud * ud)[:, None]
    c = udd[:, None]
    return ToolMotion(point.p, point.dp * w, point.ddp * w2 + point.dp * c,
                      point.axis, point.daxis * w, point.ddaxis * w2 + point.daxis * c)


class ToolMotionPath:
    """A tool motion made of consecutive pieces, defined for every time (held outside [0, duration]).

    Args:
        name: short name.
        pieces: consecutive :class:`Piece` objects (the first starts at 0, each where the last ended).

    Raises:
        InvalidInput: no pieces, or pieces that are not consecutive.
    """

    def __init__(self, name: str, pieces: Sequence[Piece]) -> None:
        if not pieces:
            raise InvalidInput("a tool motion needs at least one piece (the program has no motion)")
        t = 0.0
        for k, piece in enumerate(pieces):
            if abs(piece.start - t) > 1e-9 * max(1.0, t) or not piece.duration > 0.0:
                raise InvalidInput(f"piece {k} starts at {piece.start:g} s with duration {piece.duration:g} s; "
                                   f"expected a start at {t:g} s and a duration > 0")
            t = piece.end
        self.name = name
        self.pieces = tuple(pieces)
        self.starts = np.array([p.start for p in self.pieces])
        self.duration = float(t)

    def locate(self, t: Array) -> tuple[NDArray[np.intp], Array, Array, Array]:
        """Piece index (N,) int, and u, u̇, ü (N,) at times ``t`` (N,) [s]."""
        times = np.asarray(t, dtype=float).reshape(-1)
        index = np.clip(np.searchsorted(self.starts, times, side="right") - 1, 0, len(self.pieces) - 1).astype(np.intp)
        u, ud, udd = np.empty_like(times), np.empty_like(times), np.empty_like(times)
        for k, rows in by_piece(index):
            piece = self.pieces[k]
            u[rows], ud[rows], udd[rows] = piece.parameter(times[rows] - piece.start)
        return index, u, ud, udd

    def motion(self, t: Any) -> ToolMotion:
        """Tool motion at time(s) ``t`` [s] (scalar → fields (3,), array (N,) → (N, 3))."""
        times = np.asarray(t, dtype=float)
        index, u, ud, udd = self.locate(times)
        fields = [np.empty((u.size, 3)) for _ in range(6)]
        for k, rows in by_piece(index):
            sample = _compose(self.pieces[k].geometry.at(u[rows]), ud[rows], udd[rows])
            for out, value in zip(fields, sample, strict=True):
                out[rows] = value
        motion = ToolMotion(*fields)
        return motion if times.ndim == 1 else ToolMotion(*(f[0] for f in motion))

    def with_dwells(self, dwells: dict[int, float]) -> ToolMotionPath:
        """A copy with a still piece of ``dwells[k]`` seconds inserted after piece k (k = −1: before the first).

        Raises:
            InvalidInput: a piece index out of range or a non-positive dwell.
        """
        pieces: list[Piece] = []
        t = 0.0

        def add(geometry: Any, duration: float, law: Law, kind: str, source: int) -> None:
            nonlocal t
            pieces.append(Piece(t, duration, geometry, law, kind, source))
            t += duration

        for k in sorted(dwells):
            if not -1 <= k < len(self.pieces) or not dwells[k] > 0.0:
                raise InvalidInput(f"dwell after piece {k} of {dwells[k]!r} s: the index must lie in "
                                   f"[-1, {len(self.pieces) - 1}] and the time be > 0")
        for k in range(-1, len(self.pieces)):
            if k >= 0:
                piece = self.pieces[k]
                add(piece.geometry, piece.duration, piece.law, piece.kind, piece.source)
            if k in dwells:
                anchor = self.pieces[max(k, 0)]
                u_end = float(anchor.parameter(np.array([anchor.duration if k >= 0 else 0.0]))[0][0])
                point = anchor.geometry.at(np.array([u_end]))
                add(Hold(point.p[0], point.axis[0]), float(dwells[k]), identity_law, "dwell", -1)
        return ToolMotionPath(self.name, pieces)

    def __repr__(self) -> str:
        return f"ToolMotionPath({self.name!r}, {len(self.pieces)} pieces, duration={self.duration:g} s)"
