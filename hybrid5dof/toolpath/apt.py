"""Reader of APT cutter-location data (ISO 4343 style CL files) into a :class:`ToolPath`.

Supported statements (case-insensitive; anything else is an error naming the line)::

    PARTNO text            program name
    UNITS/MM | UNITS/INCHES  length unit of what follows (default mm)
    MULTAX[/ON] | MULTAX/OFF GOTO carries a tool axis (i, j, k) or not
    FEDRAT/f[,MMPM|IPM]    feed in unit/min (the unit of UNITS when omitted)
    RAPID                  the next GOTO is a positioning move at the rapid speed
    GOTO/x,y,z[,i,j,k]     go to the point (with the axis under MULTAX/ON)
    FINI                   end of the program (nothing may follow)
    $$ comment             to the end of the line; a line ending in a single $ continues

In APT the vector (i, j, k) points from the tool tip towards the spindle; the robot's tool z axis
points from the spindle into the workpiece, so the path stores −(i, j, k), normalized. The first
GOTO is the start point (the machine is placed there); every later GOTO is a straight move.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .errors import ProgramError
from .geometry import SAME_AXIS, LinearMove
from .path import ToolPath, feed_in_si

__all__ = ["UNIT_LENGTHS", "parse_apt", "read_apt"]

Array = NDArray[np.float64]

#: Length of one program unit [m].
UNIT_LENGTHS = {"mm": 1e-3, "inch": 0.0254}
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
_WORD = re.compile(r"^([A-Za-z][A-Za-z0-9]*)\s*(?:/(.*))?$")
_UNIT_WORDS = {"MM": "mm", "INCHES": "inch", "INCH": "inch"}
_FEED_WORDS = {"MMPM": "mm", "IPM": "inch"}
_AXIS_TOLERANCE = 1e-4  # |(i, j, k)| must be 1 within this (CAM systems write 6-8 digits)


class _AptState:
    def __init__(self, source: str) -> None:
        self.source = source
        self.units = "mm"
        self.multax = False
        self.axis = np.array([0.0, 0.0, -1.0])  # APT default tool axis (0, 0, 1), robot convention
        self.feed: float | None = None
        self.rapid_next = False
        self.position: Array | None = None
        self.finished = 0
        self.name = Path(source).stem if source != "<string>" else "apt program"
        self.moves: list[LinearMove] = []
        self.notes: list[str] = []

    def error(self, line: int, message: str) -> ProgramError:
        return ProgramError(self.source, line, message)


def _number(text: str, what: str, state: _AptState, line: int) -> float:
    value = text.strip()
    if not _NUMBER.match(value):
        raise state.error(line, f"{what} must be a number, got {value!r}")
    return float(value)


def _statements(text: str) -> list[tuple[int, str]]:
    """(first line number, statement text) with comments removed and continuations joined."""
    out: list[tuple[int, str]] = []
    pending, start = "", 0
    for number, raw in enumerate(text.splitlines(), start=1):
        body = raw.split("$$", 1)[0].rstrip()
        if not pending:
            start = number
        if body.endswith("$"):
            pending += body[:-1] + " "
            continue
        statement = (pending + body).strip()
        pending = ""
        if statement:
            out.append((start, statement))
    if pending.strip():
        out.append((start, pending.strip()))
    return out


def _goto(args: list[str], state: _AptState, line: int) -> None:
    values = [_number(a, f"GOTO coordinate {i + 1}", state, line) for i, a in enumerate(args)]
    expected = 6 if state.multax else 3
    if len(values) != expected:
        mode = "MULTAX/ON: x,y,z,i,j,k" if state.multax else "MULTAX/OFF: x,y,z"
        raise state.error(line, f"GOTO needs {expected} values under {mode}, got {len(values)}")
    scale = UNIT_LENGTHS[state.units]
    point = np.array(values[:3]) * scale
    axis = state.axis
    if state.multax:
        ijk = np.array(values[3:])
        norm = float(np.linalg.norm(ijk))
        if abs(norm - 1.0) > _AXIS_TOLERANCE:
            raise state.error(line, f"GOTO tool axis (i, j, k) = {ijk.tolist()} is not a unit vector "
                                    f"(|ijk| = {norm:.6g}, must be 1 within {_AXIS_TOLERANCE:g})")
        axis = -ijk / norm
    rapid, state.rapid_next = state.rapid_next, False
    if state.position is None:
        state.position, state.axis = point, axis
        return
    if not rapid and state.feed is None:
        raise state.error(line, "GOTO cuts at the feed but no FEDRAT was programmed before it (or use RAPID)")
    move = LinearMove(state.position, point, state.axis, axis, 0.0 if rapid else float(state.feed or 0.0),
                      rapid=rapid, line=line)
    if move.turn > math.pi - 1e-9:
        raise state.error(line, "the tool axis turns by 180° from the last point: the great circle between "
                                "them is undefined (add an intermediate point)")
    if move.length == 0.0 and move.turn < SAME_AXIS:
        state.notes.append(f"line {line}: GOTO to the current point and axis (no motion)")
    else:
        state.moves.append(move)
    state.position, state.axis = point, axis


def _statement(statement: str, state: _AptState, line: int) -> None:
    head = statement.split(None, 1)
    if head[0].upper() == "PARTNO":
        state.name = head[1].strip() if len(head) > 1 else state.name
        return
    match = _WORD.match(statement)
    if not match:
        raise state.error(line, f"cannot read {statement!r}: expected WORD or WORD/arguments")
    word, rest = match.group(1).upper(), match.group(2)
    args = [] if rest is None else [a.strip() for a in rest.split(",")]
    if state.finished:
        raise state.error(line, f"{word} after FINI (line {state.finished}): FINI must end the program")
    if word == "GOTO":
        _goto(args, state, line)
    elif word == "UNITS":
        if len(args) != 1 or args[0].upper() not in _UNIT_WORDS:
            raise state.error(line, f"UNITS needs MM or INCHES, got {rest!r}")
        state.units = _UNIT_WORDS[args[0].upper()]
    elif word == "MULTAX":
        if args and (len(args) != 1 or args[0].upper() not in ("ON", "OFF")):
            raise state.error(line, f"MULTAX takes ON or OFF, got {rest!r}")
        state.multax = not args or args[0].upper() == "ON"
    elif word == "FEDRAT":
        _fedrat(args, state, line)
    elif word in ("RAPID", "FINI"):
        if args:
            raise state.error(line, f"{word} takes no arguments, got {rest!r}")
        if word == "RAPID":
            state.rapid_next = True
        else:
            state.finished = line
    else:
        raise state.error(line, f"unknown statement {word!r}; supported: PARTNO, UNITS, MULTAX, FEDRAT, RAPID, "
                                "GOTO, FINI and $$ comments")


def _fedrat(args: list[str], state: _AptState, line: int) -> None:
    if not 1 <= len(args) <= 2:
        raise state.error(line, f"FEDRAT needs f[,MMPM|IPM], got {','.join(args)!r}")
    unit = state.units
    if len(args) == 2:
        if args[1].upper() not in _FEED_WORDS:
            raise state.error(line, f"FEDRAT unit must be MMPM or IPM (per-revolution feeds are not supported), "
                                    f"got {args[1]!r}")
        unit = _FEED_WORDS[args[1].upper()]
    value = _number(args[0], "FEDRAT feed", state, line)
    if not (math.isfinite(value) and value > 0.0):
        raise state.error(line, f"FEDRAT feed must be > 0, got {value!r}")
    state.feed = feed_in_si(value, UNIT_LENGTHS[unit], line)


def parse_apt(text: str, source: str = "<string>") -> ToolPath:
    """Read APT CL data from a string.

    Args:
        text: the program.
        source: its name for messages (a file name).

    Returns:
        The :class:`ToolPath` in the part frame, SI; ``units`` is the last UNITS in force.

    Raises:
        ProgramError: an unknown or malformed statement (with its line), a GOTO before any feed,
            a statement after FINI, or a program without motion.
    """
    state = _AptState(source)
    for line, statement in _statements(text):
        _statement(statement, state, line)
    if not state.moves:
        raise ProgramError(source, max(1, len(text.splitlines())), "the program has no motion (fewer than two "
                                                                    "distinct GOTO points)")
    if not state.finished:
        state.notes.append("no FINI: the program ends at its last statement")
    return ToolPath(tuple(state.moves), state.name, state.units, tuple(state.notes))


def read_apt(path: str | Path) -> ToolPath:
    """Read an APT CL file (see :func:`parse_apt`)."""
    file = Path(path)
    return parse_apt(file.read_text(), str(file))
