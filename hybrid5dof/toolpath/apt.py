"""Reader of APT cutter-location data (ISO 4343 style CL files) into a :class:`ToolPath`.

Supported statements (case-insensitive; anything else is an error naming the line)::

    PARTNO text | PARTNO/text  program name (the rest of the statement)
    UNITS/MM | UNITS/INCHES  length unit of what follows (default mm)
    MULTAX[/ON] | MULTAX/OFF GOTO carries a tool axis (i, j, k) or not
    FEDRAT/f[,MMPM|IPM]    feed in unit/min (the unit of UNITS when omitted)
    RAPID                  the next GOTO is a positioning move at the rapid speed (one must follow)
    GOTO/x,y,z[,i,j,k]     go to the point (with the axis under MULTAX/ON)
    FINI                   end of the program (only comments and blank lines may follow)
    $$ comment             to the end of the line; a line ending in a single $ continues

Numbers must be finite, and coordinates at most :data:`MAX_COORDINATE` in SI.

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

__all__ = ["MAX_COORDINATE", "UNIT_LENGTHS", "parse_apt", "read_apt"]

Array = NDArray[np.float64]

#: Length of one program unit [m].
UNIT_LENGTHS = {"mm": 1e-3, "inch": 0.0254}
#: Largest |coordinate| [m] a program may hold: far beyond any machine, small enough that squares
#: and sums of coordinates stay finite.
MAX_COORDINATE = 1e6
_PARTNO = re.compile(r"^PARTNO(?:\s*/|\s+|$)(.*)$", re.IGNORECASE | re.DOTALL)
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
        self.rapid_next = 0  # line of a RAPID waiting for its GOTO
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
    number = float(value)
    if not math.isfinite(number):  # 1e400 or 400 digits: the regex admits them, the float overflows
        shown = value if len(value) <= 24 else f"{value[:12]}…{value[-6:]} ({len(value)} characters)"
        raise state.error(line, f"{what} must be finite (|value| < 1.8e308), got {shown!r}")
    return number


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
    unit_name = "inch" if state.units == "inch" else "mm"
    for i, value in enumerate(values[:3]):
        if abs(value) * scale > MAX_COORDINATE:
            raise state.error(line, f"GOTO coordinate {i + 1} = {value:g} {unit_name} is out of range: |x| must be "
                                    f"≤ {MAX_COORDINATE / scale:.4g} {unit_name} ({MAX_COORDINATE:g} m)")
    point = np.array(values[:3]) * scale
    axis = state.axis
    if state.multax:
        ijk = np.array(values[3:])
        norm = math.hypot(*values[3:])  # no overflow for huge components (they are refused below)
        if abs(norm - 1.0) > _AXIS_TOLERANCE:
            raise state.error(line, f"GOTO tool axis (i, j, k) = {ijk.tolist()} is not a unit vector "
                                    f"(|ijk| = {norm:.6g}, must be 1 within {_AXIS_TOLERANCE:g})")
        axis = -ijk / norm
    rapid, state.rapid_next = bool(state.rapid_next), 0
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
    if state.finished:  # before reading the statement: whatever it is, it must not be there
        shown = statement if len(statement) <= 30 else statement[:27] + "..."
        raise state.error(line, f"{shown!r} after FINI (line {state.finished}): FINI must end the program "
                                "(only $$ comments and blank lines may follow)")
    partno = _PARTNO.match(statement)
    if partno:
        state.name = partno.group(1).strip() or state.name
        return
    match = _WORD.match(statement)
    if not match:
        raise state.error(line, f"cannot read {statement!r}: expected WORD or WORD/arguments")
    word, rest = match.group(1).upper(), match.group(2)
    args = [] if rest is None else [a.strip() for a in rest.split(",")]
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
            state.rapid_next = line
        else:
            _no_pending_rapid(state, f"FINI on line {line}")
            state.finished = line
    else:
        raise state.error(line, f"unknown statement {word!r}; supported: PARTNO, UNITS, MULTAX, FEDRAT, RAPID, "
                                "GOTO, FINI and $$ comments")


def _no_pending_rapid(state: _AptState, ending: str) -> None:
    """Refuse a RAPID that no GOTO followed: it would be dropped without effect."""
    if state.rapid_next:
        raise state.error(state.rapid_next, f"RAPID is not followed by a GOTO ({ending}): RAPID makes the next "
                                            "GOTO a rapid move, so a GOTO must follow it")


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
        ProgramError: an unknown or malformed statement (with its line), a number that is not
            finite or a coordinate beyond :data:`MAX_COORDINATE`, a GOTO before any feed, a RAPID
            without its GOTO, a statement after FINI, or a program without motion.
    """
    state = _AptState(source)
    for line, statement in _statements(text):
        _statement(statement, state, line)
    _no_pending_rapid(state, "the program ends")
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
