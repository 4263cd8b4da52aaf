"""APT CL and G-code readers against hand-written programs: every word, units, modes, errors by line."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid5dof.errors import InvalidInput
from hybrid5dof.toolpath import ArcMove, LinearMove, ProgramError, parse_apt, parse_gcode, read_program

APT = """PARTNO BRACKET 7
$$ a comment line
UNITS/MM
MULTAX/ON
RAPID
GOTO/0,0,10,0,0,1        $$ start: the first point
FEDRAT/600,MMPM
GOTO/10,0,0,0,0,1
GOTO/20,0,0,0.6,0,0.8
UNITS/INCHES
FEDRAT/10
GOTO/1,1,0,$
0,0,1
MULTAX/OFF
RAPID
GOTO/1,2,0
FINI
"""


def test_apt_every_statement_in_si():
    path = parse_apt(APT)
    assert path.name == "BRACKET 7"
    assert path.units == "inch"
    inch = 0.0254
    expected = np.array([[0, 0, 0.010], [0.010, 0, 0], [0.020, 0, 0], [inch, inch, 0], [inch, 2 * inch, 0]])
    np.testing.assert_allclose(path.points, expected, atol=1e-15)
    # APT's (i, j, k) points from the tip to the spindle: the robot's tool axis is its negative
    np.testing.assert_allclose(path.axes, [[0, 0, -1], [0, 0, -1], [-0.6, 0, -0.8], [0, 0, -1], [0, 0, -1]],
                               atol=1e-15)
    moves = path.moves
    assert all(isinstance(m, LinearMove) for m in moves)
    assert [m.rapid for m in moves] == [False, False, False, True]  # RAPID binds the next GOTO only
    assert moves[0].feed == pytest.approx(0.6 / 60.0)  # 600 mm/min
    assert moves[2].feed == pytest.approx(10 * inch / 60.0)  # FEDRAT/10 under UNITS/INCHES is in/min
    assert [m.line for m in moves] == [8, 9, 12, 16]  # the continued GOTO keeps its first line
    assert moves[1].turn == pytest.approx(math.atan2(0.6, 0.8))


def test_apt_feed_units_and_multax_default():
    path = parse_apt("UNITS/INCHES\nMULTAX\nGOTO/0,0,0,0,0,1\nFEDRAT/1500,MMPM\nGOTO/1,0,0,0,0,1\n")
    assert path.moves[0].feed == pytest.approx(1.5 / 60.0)
    assert any("no FINI" in note for note in path.notes)


@pytest.mark.parametrize("partno", ["PARTNO BRACKET 7", "PARTNO/BRACKET 7", "partno / BRACKET 7"])
def test_apt_partno_with_or_without_slash_and_comments_after_fini(partno):
    path = parse_apt(f"{partno}\nFEDRAT/5\nGOTO/0,0,0\nGOTO/1e9,0,-.5E3\nFINI\n$$ trailing comment\n\n")
    assert path.name == "BRACKET 7"
    np.testing.assert_array_equal(path.points[-1], [1e6, 0.0, -0.5])  # 1e9 mm: the largest coordinate
    assert not any("no FINI" in note for note in path.notes)


@pytest.mark.parametrize(("program", "line", "words"), [
    ("UNITS/MM\nGOTO/0,0,0\nGOTO/1,0,0\n", 3, "no FEDRAT"),
    ("UNITS/MM\nFEDRAT/100\nGOTO/0,0,0\nSPINDL/3000\n", 4, "unknown statement 'SPINDL'"),
    ("UNITS/FEET\n", 1, "MM or INCHES"),
    ("MULTAX/ON\nGOTO/0,0,0\n", 2, "needs 6 values"),
    ("GOTO/0,0,0,0,0,1\n", 1, "needs 3 values"),
    ("FEDRAT/100\nGOTO/0,0,abc\n", 2, "must be a number"),
    ("MULTAX/ON\nGOTO/0,0,0,0,0,2\n", 2, "not a unit vector"),
    ("FEDRAT/-5\n", 1, "must be > 0"),
    ("FEDRAT/5,MMPR\n", 1, "MMPM or IPM"),
    ("FEDRAT/5\nGOTO/0,0,0\nGOTO/1,0,0\nFINI\nGOTO/2,0,0\n", 5, "after FINI"),
    ("RAPID/5\n", 1, "no arguments"),
    ("MULTAX/ON\nFEDRAT/9\nGOTO/0,0,0,0,0,1\nGOTO/1,0,0,0,0,-1\n", 4, "180°"),
    ("UNITS/MM\nFEDRAT/5\nGOTO/0,0,0\n", 3, "no motion"),
    ("GOTO 1,2,3\n", 1, "cannot read"),
    # numbers that overflow to inf, or whose SI value is beyond any machine (|x| ≤ 1e6 m)
    ("UNITS/MM\nMULTAX/ON\nFEDRAT/3000,MMPM\nGOTO/0,0,0,0,0,1\nGOTO/1e400,0,0,0,0,1\n", 5,
     "GOTO coordinate 1 must be finite .*got '1e400'"),
    ("FEDRAT/5\nGOTO/0,0,0\nGOTO/0," + "9" * 400 + ",0\n", 3, "GOTO coordinate 2 must be finite"),
    ("MULTAX/ON\nGOTO/0,0,0,0,0,-1e400\n", 2, "GOTO coordinate 6 must be finite"),
    ("FEDRAT/1e400\n", 1, "FEDRAT feed must be finite"),
    ("FEDRAT/5\nGOTO/0,0,0\nGOTO/0,1e308,0\n", 3, r"GOTO coordinate 2 = 1e\+308 mm is out of range.*1e\+09 mm"),
    ("UNITS/INCHES\nFEDRAT/5\nGOTO/0,0,0\nGOTO/0,0,-4e7\n", 4, "GOTO coordinate 3 .* out of range"),
    # nothing but comments may follow FINI; a RAPID must be followed by its GOTO
    ("FEDRAT/5\nGOTO/0,0,0\nGOTO/1,0,0\nFINI\nPARTNO renamed\n", 5, "'PARTNO renamed' after FINI .line 4"),
    ("FEDRAT/5\nGOTO/0,0,0\nGOTO/1,0,0\nFINI\n$$ c\n\nGOTO 2,0,0\n", 7, "after FINI"),
    ("FEDRAT/5\nGOTO/0,0,0\nGOTO/1,0,0\nRAPID\nFINI\n", 4, "RAPID is not followed by a GOTO .FINI on line 5"),
    ("FEDRAT/5\nGOTO/0,0,0\nGOTO/1,0,0\nRAPID\n$$ end\n", 4, "RAPID is not followed by a GOTO .the program ends"),
])
def test_apt_errors_name_the_line(program, line, words):
    with pytest.raises(ProgramError, match=words) as info:
        parse_apt(program, "part.apt")
    assert info.value.line == line
    assert f"part.apt, line {line}:" in str(info.value)
    assert isinstance(info.value, InvalidInput) and isinstance(info.value, ValueError)


GCODE = """%
O0042 (a program number)
N10 G21 G90 G17 (mm, absolute)
N20 S8000 M3
G0 X10 Y0 Z5
G1 Z0 F600 ; plunge
X20
G2 X30 Y10 I10 J0
G3 X20 Y20 R10
G91 G1 Y-5
G90 G20 G1 X1 Y1
G21 G2 X25.4 Y25.4 I0 J-20 Z-1
M5
M30
%
"""


def test_gcode_every_word_in_si():
    path = parse_gcode(GCODE, "p.nc")
    moves = path.moves
    kinds = [type(m).__name__ for m in moves]
    assert kinds == ["LinearMove", "LinearMove", "LinearMove", "ArcMove", "ArcMove", "LinearMove", "LinearMove",
                     "ArcMove"]
    mm, inch = 1e-3, 0.0254
    ends = np.array([m.at(np.ones(1)).p[0] for m in moves])
    expected = np.array([[10, 0, 5], [10, 0, 0], [20, 0, 0], [30, 10, 0], [20, 20, 0], [20, 15, 0],
                         [25.4, 25.4, 0], [25.4, 25.4, -1]]) * mm
    np.testing.assert_allclose(ends, expected, atol=1e-12)
    assert moves[0].rapid and not moves[1].rapid
    assert moves[1].feed == pytest.approx(0.6 / 60.0)
    assert path.units == "mm"
    # the first arc: clockwise about (30, 0) from 180° to 90°, a quarter turn
    arc = moves[3]
    assert isinstance(arc, ArcMove)
    np.testing.assert_allclose(arc.centre, [0.030, 0.0, 0.0], atol=1e-15)
    assert arc.sweep == pytest.approx(-math.pi / 2) and arc.radius == pytest.approx(0.010)
    # R10 counter-clockwise from (30, 10) to (20, 20): centre (20, 10), a quarter turn
    np.testing.assert_allclose(moves[4].centre, [0.020, 0.010, 0.0], atol=1e-15)
    assert moves[4].sweep == pytest.approx(math.pi / 2)
    # the helix: G2 from (25.4, 25.4, 0) about (25.4, 5.4): a full clockwise turn down 1 mm
    assert moves[7].sweep == pytest.approx(-2 * math.pi) and moves[7].rise == pytest.approx(-1e-3)
    assert all(np.allclose(m.axis_start, [0, 0, -1]) for m in moves)
    assert sum("no effect on the path" in note for note in path.notes) == 4  # S8000, M3, M5, M30
    del inch


def _rotation(axis: int, angle: float) -> np.ndarray:
    """Right-handed rotation by ``angle`` about base axis ``axis`` (0: X, 1: Y, 2: Z), written out."""
    c, s = math.cos(angle), math.sin(angle)
    return {0: np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), 1: np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            2: np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]


@pytest.mark.parametrize(("program", "normal", "start", "turn", "rise"), [
    # G18 (ZX, normal +Y): G3 turns counter-clockwise seen from +Y, a right-handed turn about +Y:
    # from (10, 0, 0) about the origin a quarter turn ends at (0, 0, −10)
    ("G1 X10 F100\nG18 G3 X0 Z-10 I-10 K0\n", 1, [10, 0, 0], math.pi / 2, 0.0),
    ("G1 X10 F100\nG18\nG3 X0 Z-10 R10\n", 1, [10, 0, 0], math.pi / 2, 0.0),  # modal plane, R format
    # G19 (YZ, normal +X): G2 clockwise seen from +X: from (0, 10, 0) a quarter turn ends at (0, 0, −10)
    ("G1 Y10 F100\nG19 G2 Y0 Z-10 J-10\n", 0, [0, 10, 0], -math.pi / 2, 0.0),
    # a G18 helix: a full counter-clockwise turn about +Y rising 2 mm along Y
    ("G1 X10 F100\nG18 G3 X10 Y2 Z0 I-10 K0\n", 1, [10, 0, 0], 2 * math.pi, 2.0),
    ("G1 X10 F100\nG17 G3 X0 Y10 I-10 J0\n", 2, [10, 0, 0], math.pi / 2, 0.0),  # G17 for comparison
])
def test_gcode_arcs_in_every_plane_follow_the_right_hand_rule(program, normal, start, turn, rise):
    arc = parse_gcode(program).moves[-1]
    assert isinstance(arc, ArcMove) and arc.sweep == pytest.approx(turn, abs=1e-12)
    u = np.linspace(0.0, 1.0, 9)
    lift = np.zeros(3)
    lift[normal] = rise
    expected = np.array([_rotation(normal, k * turn) @ np.array(start, dtype=float) + k * lift for k in u]) * 1e-3
    np.testing.assert_allclose(arc.at(u).p, expected, atol=1e-15)


def test_gcode_modal_lines_without_a_g_word():
    # ISO 6983: a feed alone and coordinates alone keep the modal motion (gcodeparser alone drops both)
    path = parse_gcode("G1 X1 F100\nF250\nY2\nG91\nX1 Y1\n")
    np.testing.assert_allclose(path.points, [[0, 0, 0], [1e-3, 0, 0], [1e-3, 2e-3, 0], [2e-3, 3e-3, 0]], atol=1e-15)
    assert [m.feed for m in path.moves] == pytest.approx([0.1 / 60, 0.25 / 60, 0.25 / 60])


def test_gcode_fixed_tool_axis_and_reader(tmp_path):
    path = parse_gcode("G1 X1 F100\n", tool_axis=(0.0, 3.0, -4.0))
    np.testing.assert_allclose(path.moves[0].axis_start, [0, 0.6, -0.8])
    file = tmp_path / "a.apt"
    file.write_text("FEDRAT/100\nGOTO/0,0,0\nGOTO/0,0,1\n")
    assert isinstance(read_program(file).moves[0], LinearMove)
    other = tmp_path / "a.ngc"
    other.write_text("G1 X1 F100\n")
    assert read_program(other).moves[0].length == pytest.approx(1e-3)


@pytest.mark.parametrize(("program", "line", "words"), [
    ("G1 X1\n", 1, "no F word"),
    ("X1 Y2\n", 1, "without a motion mode"),
    ("G1 X1 F100\nG2 X1 Y0 I0 J1 K1\n", 2, "K is not an arc word in the G17 plane"),
    ("G1 X1 F100\nG18\nG2 X1 Z2 I0 J1\n", 3, "J is not an arc word in the G18 plane .its words are K and I"),
    ("G1 X1 F100\nG19 G3 Y1 Z1\n", 2, "needs the centre .J, K in G19"),
    ("G1 X1 F100\nG19 G3 Y1 Z1 R1 K1\n", 2, "either R or J/K"),
    ("G1 X1 F100 K2\n", 1, "belong to arcs"),
    ("G1 X1 F100\nG1 A30\n", 2, "unsupported word A30"),
    ("G1 X1 F100 (open comment\n", 1, "not closed"),
    ("G1 X1 F100 X2\n", 1, "twice"),
    ("G0 G1 X1 F100\n", 1, "two motion words"),
    ("G1 X1 F100\nG2 X2 Y0 I0 J3\n", 2, "must agree"),
    ("G1 X1 F100\nG2 X2\n", 2, "needs the centre"),
    ("G1 X1 F100\nG2 X9 Y0 R1\n", 2, "too small"),
    ("G1 X1 F100\nG2 X1 Y0 R1\n", 2, "full circle"),
    ("G1 X1 F100\nM30\nG1 X2\n", 3, "after the program end"),
    ("G1 X1 F100\nM7\n", 2, "unsupported M7"),
    ("G1 X1 F100\nG54\n", 2, "unsupported G54"),
    ("G1 X1 F100\nG1 X1..2\n", 2, "cannot read"),
    ("G1 X1 F100 I2\n", 1, "belong to arcs"),
    ("G1 X1 F100\nG1 X2 N5\n", 2, "must start the line"),
    ("G1 F0 X1\n", 1, "must be > 0"),
    ("G21\n", 1, "no motion"),
    ("G1 X1 F100\nG1 X" + "9" * 400 + "\n", 2, "X = 99999.*400 characters. must be finite"),
    ("G1 X1 F100\nG1 X2000000000\n", 2, r"X2e\+09 is out of range: \|X\| must be ≤ 1e\+09 mm"),
    ("G20 G1 X1 F100\nG2 X1 Y0 I0 J50000000\n", 2, r"J5e\+07 is out of range: \|J\| must be ≤ 3.937e\+07 inch"),
    ("G1 X1 F100\nG1.5 X10\n", 2, r"unsupported G1\.5; supported: G0 G1 G2 G3 G17"),
    ("G1 X1 F100\nM3.5\n", 2, r"unsupported M3\.5; supported: M2 M3"),
    ("G1 X1 F100\nG-1 X2\n", 2, "unsupported G-1; supported"),
    ("G1 X0.004 F100\nG2 X0.002 Y0 I-0.002\n", 2, "arc end lies on its centre"),
    ("G1 X1 F100\nG2 X1 Y0 I0 J0\n", 2, "arc start lies on its centre"),
])
def test_gcode_errors_name_the_line(program, line, words):
    with pytest.raises(ProgramError, match=words) as info:
        parse_gcode(program, "p.nc")
    assert info.value.line == line


@pytest.mark.parametrize(("program", "probe", "expected"), [
    # gcodeparser splits 1e-05 into the words 1 and E-5: each number must reach it positional and exact
    ("G1 X10 Y0.00001 F1000\n", lambda path: path.moves[0].end[1], 0.00001 * 1e-3),
    ("G1 X-0.00005 F1000\n", lambda path: path.moves[0].end[0], -0.00005 * 1e-3),
    ("G1 X1 F0.00001\n", lambda path: path.moves[0].feed, 0.00001 * 1e-3 / 60.0),
    ("G1 X10 F100\nG2 X0 Y0 I-5 J0.000001\n", lambda path: path.moves[1].centre[1], 0.000001 * 1e-3),
    ("G1 X1 F10000000000000000\n", lambda path: path.moves[0].feed, 1e16 * 1e-3 / 60.0),
    ("G1 X1000000000 F100\n", lambda path: path.moves[0].end[0], 1e6),  # 1e9 mm: the largest coordinate
    ("G1 X0.1 F100 S12345678901234567890\n", lambda path: path.notes[0],
     "line 1: S1.23457e+19 (no effect on the path)"),
])
def test_gcode_numbers_of_any_size_are_read_exactly(program, probe, expected):
    assert probe(parse_gcode(program)) == expected


def test_a_full_circle_reached_by_many_increments_stays_a_full_circle():
    """130 G91 steps of 0.1 inch leave the end ~1e-15 m off the start by rounding: still one full turn."""
    program = "G20\nG91 G1 F10\n" + "X0.1\n" * 130 + "G90\nG2 X13 Y0 I-1\n"
    arc = parse_gcode(program).moves[-1]
    assert isinstance(arc, ArcMove) and arc.sweep == pytest.approx(-2 * math.pi)
    assert arc.length == pytest.approx(2 * math.pi * 0.0254, rel=1e-9)
