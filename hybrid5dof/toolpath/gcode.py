"""Reader of ISO 6983 G-code for 3-axis programs into a :class:`ToolPath` (fixed tool axis).

Supported (anything else is an error naming the line; nothing is skipped silently):

* motion G0 (rapid), G1 (feed), G2/G3 (clockwise/counter-clockwise arcs seen from the positive end
  of the plane's normal, centre by the plane's two words of I, J, K — always incremental from the
  start point — or radius R, negative for more than 180°; a move along the normal makes a helix);
  modal, so a line of coordinates alone repeats the last motion;
* the arc plane G17 (XY, words I J, normal +Z), G18 (ZX, words K I, normal +Y), G19 (YZ, words J K,
  normal +X), modal; G20/G21 (inch/mm), G90/G91 (absolute/incremental);
* F feed [unit/min], modal; N sequence numbers, an O program number, ``%`` tape marks;
* comments in parentheses or after ``;``;
* words without effect on the path, kept in ``ToolPath.notes``: S, T, M3/M4/M5 (spindle),
  M6 (tool change), M8/M9 (coolant), M2/M30 (end: nothing may follow).

Words are split by the PyPI package ``gcodeparser`` after a strict lexical check here: that
package (a 3D-printer dialect reader) drops lines without a G/M/T word (ISO modal lines such as
``X10 Y20``), cuts a line at a parenthesized comment and fails on numbers such as ``X+1.``, so each
line is validated and normalized first and its words are checked to come back complete. Every
number must be finite; X, Y, Z, I, J, K, R at most :data:`~hybrid5dof.toolpath.apt.MAX_COORDINATE`
in SI.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
from gcodeparser import parse_gcode_lines
from numpy.typing import NDArray

from .apt import MAX_COORDINATE, UNIT_LENGTHS
from .errors import ProgramError
from .geometry import ArcMove, LinearMove, unit
from .path import ToolPath, feed_in_si

__all__ = ["parse_gcode", "read_gcode"]

Array = NDArray[np.float64]

_TOKEN = re.compile(r"\s*([A-Za-z])\s*([+-]?(?:\d+\.?\d*|\.\d+))")
_AXES = ("X", "Y", "Z")
_G_GROUPS = {0: "motion", 1: "motion", 2: "motion", 3: "motion", 17: "plane", 18: "plane", 19: "plane",
             20: "units", 21: "units", 90: "distance", 91: "distance"}
_M_NOTES = {3: "spindle on clockwise", 4: "spindle on counter-clockwise", 5: "spindle stop", 6: "tool change",
            8: "coolant on", 9: "coolant off", 2: "program end", 30: "program end"}
_VALUE_WORDS = set("XYZIJKRFSTN")
_OFFSET_WORDS = ("I", "J", "K")  # the centre offset along X, Y, Z
_LENGTH_WORDS = ("X", "Y", "Z", "I", "J", "K", "R")
#: Arc plane: (first axis, second axis, normal) as indices of X, Y, Z; (first, second, normal) is right-handed.
PLANES = {17: (0, 1, 2), 18: (2, 0, 1), 19: (1, 2, 0)}
#: An arc's end may lie off its start radius by this much [m] or this fraction of the radius.
ARC_RADIUS_TOLERANCE = (5e-6, 1e-3)


def _strip_comments(raw: str, error: Any) -> str:
    text = raw.split(";", 1)[0]
    out, depth = [], 0
    for ch in text:
        if ch == "(":
            if depth:
                raise error("nested parentheses in a comment")
            depth = 1
        elif ch == ")":
            if not depth:
                raise error("')' without an opening '('")
            depth = 0
        elif not depth:
            out.append(ch)
    if depth:
        raise error("comment '(' is not closed on its line")
    return "".join(out).strip()


def _tokens(text: str, error: Any) -> list[tuple[str, str]]:
    """(LETTER, number text) words of a comment-free line; anything else raises."""
    words, position = [], 0
    while position < len(text):
        match = _TOKEN.match(text, position)
        if not match:
            rest = text[position:].strip()
            if not rest:
                break
            raise error(f"cannot read {rest[:20]!r}: expected words like X12.5 (a letter and a number)")
        words.append((match.group(1).upper(), match.group(2)))
        position = match.end()
    return words


def _shown(text: str) -> str:
    """A number as written, shortened when it is too long for a message."""
    return text if len(text) <= 24 else f"{text[:12]}…{text[-6:]} ({len(text)} characters)"


def _unsupported(letter: str, shown: str) -> str:
    """The message for an unsupported G or M code, listing the supported ones."""
    codes = sorted(_G_GROUPS if letter == "G" else _M_NOTES)
    return f"unsupported {letter}{shown}; supported: " + " ".join(f"{letter}{code}" for code in codes)


def _through_gcodeparser(words: list[tuple[str, str]], error: Any) -> list[tuple[str, float]]:
    """The words as gcodeparser reads the normalized line; raise if any word is lost or changed.

    Numbers are checked first: a G/M code that is not a supported integer would be truncated by
    gcodeparser, and an infinite value would reach it as ``inf`` (read as the words I, N, F).
    """
    for letter, text in words:
        value = float(text)
        if not math.isfinite(value):
            raise error(f"{letter} = {_shown(text)} must be finite (|value| < 1.8e308), it overflows to {value}")
        if letter in "GM" and not (value.is_integer() and int(value) in (_G_GROUPS if letter == "G" else _M_NOTES)):
            raise error(_unsupported(letter, _shown(text)))
    commands = [f"{letter}{int(float(value))}" for letter, value in words if letter in "GM"]
    # positional, shortest round-trip text: gcodeparser reads the e of 1e-05 as a word E-5
    params = [f"{letter}{np.format_float_positional(float(value), trim='-')}" for letter, value in words
              if letter not in "GMN"]
    text = " ".join(commands[:1] + params + commands[1:]) if commands else ""
    parsed: list[tuple[str, float]] = []
    for line in parse_gcode_lines(text):
        parsed.append((line.command[0], float(line.command[1] or 0)))
        parsed += [(name, float(value)) for name, value in line.params.items()]
    expected = [(letter, float(value)) for letter, value in words if letter != "N"]
    if commands and sorted(parsed) != sorted(expected):
        raise error(f"gcodeparser read {parsed} but the line holds {expected}; please report this")
    return expected if not commands else parsed


class _GcodeState:
    def __init__(self, source: str, tool_axis: Array) -> None:
        self.source = source
        self.axis = tool_axis
        self.units = "mm"
        self.absolute = True
        self.motion: int | None = None
        self.plane = 17
        self.feed: float | None = None
        self.position = np.zeros(3)  # [m]: the unit may change between lines
        self.ended = 0
        self.moves: list[LinearMove | ArcMove] = []
        self.notes: list[str] = []
        self.started = False

    def scale(self) -> float:
        return UNIT_LENGTHS[self.units]


def _line_words(words: list[tuple[str, float]], error: Any) -> tuple[dict[str, int], dict[str, float], list[int]]:
    groups: dict[str, int] = {}
    values: dict[str, float] = {}
    m_words: list[int] = []
    for letter, value in words:
        if letter == "G":  # a supported integer (checked before gcodeparser)
            group = _G_GROUPS[int(value)]
            if group in groups:
                raise error(f"two {group} words on one line (G{groups[group]} and G{int(value)})")
            groups[group] = int(value)
        elif letter == "M":  # a supported integer (checked before gcodeparser)
            m_words.append(int(value))
        elif letter in _VALUE_WORDS:
            if letter in values:
                raise error(f"word {letter} appears twice on one line")
            values[letter] = value
        else:
            raise error(f"unsupported word {letter}{value:g} (rotary and other axes are not part of a 3-axis "
                        "program); supported: G, M, X, Y, Z, I, J, K, R, F, S, T, N")
    return groups, values, m_words


def _target(state: _GcodeState, values: dict[str, float]) -> Array:
    """The programmed end point [m]."""
    target = state.position.copy()
    scale = state.scale()
    for i, name in enumerate(_AXES):
        if name in values:
            target[i] = values[name] * scale if state.absolute else state.position[i] + values[name] * scale
    return target


def _arc(state: _GcodeState, motion: int, target: Array, values: dict[str, float], error: Any, line: int) -> ArcMove:
    start, scale = state.position, state.scale()
    first, second, normal = PLANES[state.plane]
    words = (_OFFSET_WORDS[first], _OFFSET_WORDS[second])
    if _OFFSET_WORDS[normal] in values:
        raise error(f"{_OFFSET_WORDS[normal]} is not an arc word in the G{state.plane} plane "
                    f"(its words are {words[0]} and {words[1]})")
    plane = [first, second]
    chord = target[plane] - start[plane]
    if "R" in values:
        if words[0] in values or words[1] in values:
            raise error(f"an arc takes either R or {words[0]}/{words[1]}, not both")
        radius_word = values["R"] * scale
        d = float(np.linalg.norm(chord))
        if d == 0.0:
            raise error(f"an R-format arc cannot be a full circle (use {words[0]}/{words[1]})")
        if d > 2.0 * abs(radius_word) * (1.0 + 1e-9):
            raise error(f"R = {values['R']:g} is too small for the chord {d / scale:g} (needs |R| ≥ "
                        f"{d / (2 * scale):g}, units of the program)")
        h = math.sqrt(max(0.0, radius_word**2 - 0.25 * d * d))
        left = np.array([-chord[1], chord[0]]) / d
        side = (1.0 if motion == 3 else -1.0) * (1.0 if radius_word > 0 else -1.0)
        centre = start[plane] + 0.5 * chord + side * h * left
    else:
        if words[0] not in values and words[1] not in values:
            raise error(f"G{motion} needs the centre ({words[0]}, {words[1]} in G{state.plane}) or a radius R")
        centre = start[plane] + np.array([values.get(words[0], 0.0), values.get(words[1], 0.0)]) * scale
    r0 = float(np.linalg.norm(start[plane] - centre))
    r1 = float(np.linalg.norm(target[plane] - centre))
    # the radius tolerance exceeds tiny radii, so a zero radius must be refused on its own: the
    # arc's angle there is undefined and its smallest radius 0 would stop the feed later
    for end, radius in (("start", r0), ("end", r1)):
        if radius == 0.0:
            raise error(f"arc {end} lies on its centre: the {end} radius must be > 0")
    tolerance = max(ARC_RADIUS_TOLERANCE[0], ARC_RADIUS_TOLERANCE[1] * r0)
    if abs(r1 - r0) > tolerance:
        raise error(f"arc end is {r1 / scale:g} from the centre but the start {r0 / scale:g} (units of the "
                    f"program): they must agree within {tolerance / scale:g}")
    a0 = math.atan2(start[second] - centre[1], start[first] - centre[0])
    a1 = math.atan2(target[second] - centre[1], target[first] - centre[0])
    # a full circle ends where it starts: in the program's digits, not to the last bit (an end reached
    # by many G91 increments is off by their rounding, ~1e-15 m, and must not become a zero-length arc)
    full = bool(np.linalg.norm(chord) <= max(1e-12, 1e-9 * r0))
    if motion == 3:
        sweep = 2.0 * math.pi if full else (a1 - a0) % (2.0 * math.pi)
    else:
        sweep = -2.0 * math.pi if full else -((a0 - a1) % (2.0 * math.pi))
    assert state.feed is not None
    basis = np.eye(3)
    centre_3d = start.copy()
    centre_3d[plane] = centre
    return ArcMove(centre=centre_3d, normal=basis[normal], e1=basis[first], radius=r0, start_angle=a0, sweep=sweep,
                   rise=target[normal] - start[normal], axis=state.axis, feed=state.feed, line=line,
                   radius_change=r1 - r0)


def _line(state: _GcodeState, words: list[tuple[str, float]], line: int, error: Any) -> None:
    groups, values, m_words = _line_words(words, error)
    if state.ended:
        raise error(f"words after the program end (M2/M30 on line {state.ended})")
    if "plane" in groups:
        state.plane = groups["plane"]
    if "units" in groups:
        state.units = "inch" if groups["units"] == 20 else "mm"
    if "distance" in groups:
        state.absolute = groups["distance"] == 90
    scale = state.scale()  # after G20/G21 of this line
    for word in _LENGTH_WORDS:
        if word in values and abs(values[word]) * scale > MAX_COORDINATE:
            raise error(f"{word}{values[word]:g} is out of range: |{word}| must be ≤ {MAX_COORDINATE / scale:.4g} "
                        f"{state.units} ({MAX_COORDINATE:g} m)")
    if "F" in values:
        if not values["F"] > 0.0:
            raise error(f"the feed F must be > 0, got F{values['F']:g}")
        state.feed = feed_in_si(values["F"], scale, line)
    for word in ("S", "T"):
        if word in values:
            state.notes.append(f"line {line}: {word}{values[word]:g} (no effect on the path)")
    for m in m_words:
        state.notes.append(f"line {line}: M{m} {_M_NOTES[m]} (no effect on the path)")
        if m in (2, 30):
            state.ended = line
    if "motion" in groups:
        state.motion = groups["motion"]
    moving = any(a in values for a in _AXES) or any(a in values for a in "IJKR")
    if not moving:
        return
    if state.motion is None:
        raise error("coordinates without a motion mode: program G0, G1, G2 or G3 first")
    if state.motion != 0 and state.feed is None:
        raise error(f"G{state.motion} cuts at the feed but no F word was programmed before it")
    if state.motion in (0, 1) and any(a in values for a in "IJKR"):
        raise error(f"I, J, K, R belong to arcs, not to G{state.motion}")
    target = _target(state, values)
    if state.motion in (0, 1):
        move: LinearMove | ArcMove = LinearMove(state.position, target, state.axis, state.axis,
                                                0.0 if state.motion == 0 else float(state.feed or 0.0),
                                                rapid=state.motion == 0, line=line)
    else:
        move = _arc(state, state.motion, target, values, error, line)
    if move.length == 0.0:
        state.notes.append(f"line {line}: motion to the current point (no motion)")
    else:
        state.moves.append(move)
    state.position = target


def parse_gcode(text: str, source: str = "<string>", *, tool_axis: Any = (0.0, 0.0, -1.0)) -> ToolPath:
    """Read a 3-axis ISO 6983 program from a string.

    The machine starts at the program origin (0, 0, 0) of the part frame; the first move leaves it.

    Args:
        text: the program.
        source: its name for messages.
        tool_axis: the fixed tool axis in the part frame (robot convention: from the spindle into
            the workpiece), normalized; default straight down.

    Returns:
        The :class:`ToolPath` in the part frame, SI.

    Raises:
        ProgramError: an unsupported or malformed word (with its line), an arc whose ends are not
            on one circle, a feed move before any F, words after M2/M30, or no motion at all.
    """
    state = _GcodeState(source, unit(np.asarray(tool_axis, dtype=float), "tool_axis"))
    for number, raw in enumerate(text.splitlines(), start=1):
        def error(message: str, number: int = number) -> ProgramError:
            return ProgramError(source, number, message)

        body = _strip_comments(raw, error)
        if body in ("", "%"):
            continue
        tokens = _tokens(body, error)
        if tokens and tokens[0][0] == "O":
            if len(tokens) > 1:
                raise error("an O program number must stand alone on its line")
            continue
        if any(letter == "N" for letter, _ in tokens[1:]):
            raise error("an N sequence number must start the line")
        letters = [letter for letter, _ in tokens if letter not in "GM"]
        twice = sorted({letter for letter in letters if letters.count(letter) > 1})
        if twice:
            raise error(f"word {twice[0]} appears twice on one line")
        _line(state, _through_gcodeparser(tokens, error), number, error)
    if not state.moves:
        raise ProgramError(source, max(1, len(text.splitlines())), "the program has no motion")
    return ToolPath(tuple(state.moves), Path(source).stem if source != "<string>" else "g-code program",
                    state.units, tuple(state.notes))


def read_gcode(path: str | Path, *, tool_axis: Any = (0.0, 0.0, -1.0)) -> ToolPath:
    """Read a G-code file (see :func:`parse_gcode`)."""
    file = Path(path)
    return parse_gcode(file.read_text(), str(file), tool_axis=tool_axis)
