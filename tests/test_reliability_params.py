"""Issue 16, class 2: unit slips in ``Params`` are refused with "did you give mm?"-style messages.

Each case gives a field the report's unit (mm, kg·mm², g, mm/s², degrees) instead of SI; the
slipped numbers are computed here from the reference values, the expected bound is SPEC-independent
(a plausibility limit), and the message must name the field, the value and the likely slip.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid5dof.errors import InvalidParameters
from hybrid5dof.machines.hybrid5dof.params import REFERENCE as R

_INF = math.inf

SLIPS = {
    # field: (slipped value, the field named in the message, the unit slip suggested)
    "COMs in mm": ("link_coms", np.array(R.link_coms) * 1e3, "link_coms[1] (z) = -44.182 m", "did you give mm?"),
    "inertias in kg·mm²": ("link_inertias", np.array(R.link_inertias) * 1e6, "link_inertias[1]",
                           "did you give kg·mm²?"),
    "one inertia in kg·mm²": ("link_inertias", np.concatenate([np.array(R.link_inertias)[:4],
                                                               np.array(R.link_inertias)[4:] * 1e6]),
                              "link_inertias[4]", "did you give kg·mm²?"),
    "block in mm": ("block_size", (100.0, 80.0, 60.0), "block_size[0] = 100 m", "did you give mm?"),
    "gravity in mm/s²": ("gravity", 9810.0, "gravity = 9810 m/s²", "did you give mm/s²? 9810 mm/s² = 9.81 m/s²"),
    "strokes in mm": ("screw_stroke", (-480.0, 2080.0), "screw_stroke[0] = -480 m", "did you give mm?"),
    "masses in g": ("link_masses", np.array(R.link_masses) * 1e3, "link_masses[1] = 83025 kg", "did you give g?"),
    "nut block in g": ("nut_block_mass", 2500.0, "nut_block_mass = 2500 kg", "did you give g?"),
    "prismatic limits in mm": ("q_upper", (1800.0, R.q_upper[1], 1200.0, _INF, _INF), "q_upper[0] = 1800 m",
                               "did you give mm?"),
    "wrist limits in degrees": ("q_lower", (*R.q_lower[:3], -180.0, -180.0), "q_lower[3] = -180 rad",
                                "did you give degrees?"),
    "speed in mm/s": ("velocity_limits", (5000.0, *R.velocity_limits[1:]), "velocity_limits[0] = 5000 m/s",
                      "did you give mm/s?"),
    "speed in deg/s": ("velocity_limits", (5.0, 687.5, 5.0, 12.0, 12.0), "velocity_limits[1] = 687.5 rad/s",
                       "did you give deg/s?"),
    "torque in N·mm": ("effort_limits", (20000.0, 5e6, 20000.0, 1000.0, 1000.0), "effort_limits[1] = 5e+06 N·m",
                       "did you give N·mm?"),
}


@pytest.mark.parametrize("case", list(SLIPS))
def test_a_unit_slip_is_refused_naming_field_value_and_slip(case):
    field, value, named, slip = SLIPS[case]
    with pytest.raises(InvalidParameters) as info:
        R.replace(**{field: value})
    message = str(info.value)
    assert named in message and slip in message and "plausible" in message


@pytest.mark.parametrize(("field", "value"), [
    ("gravity", 0.0), ("gravity", 24.79),  # no gravity, Jupiter
    ("block_size", (0.5, 0.4, 0.3)),
    ("link_masses", (0.0, 2000.0, 21.333, 8.022, 9.12)),
    ("q_lower", (*R.q_lower[:3], -2 * math.pi, -4 * math.pi)),  # bounds are inclusive: two turns pass
    ("velocity_limits", (100.0, 200.0, 100.0, 200.0, 200.0)),
])
def test_plausible_non_reference_values_pass(field, value):
    assert getattr(R.replace(**{field: value}), field) is not None


def test_the_gyration_bound_scales_with_the_mass():
    """A 10× heavier link with 10× the inertia is the same shape: accepted (radius of gyration unchanged)."""
    masses = np.array(R.link_masses)
    inertias = np.array(R.link_inertias)
    masses[1] *= 10.0
    inertias[1] *= 10.0
    heavier = R.replace(link_masses=masses, link_inertias=inertias)
    assert heavier.link_masses[1] == pytest.approx(830.25)
    # and the radius of gyration of the reference link 2 is the hand value √(tr I / 2m) ≈ 0.2545 m
    trace = 3291706.841e-6 + 5095170.782e-6 + 2367692.766e-6
    assert math.sqrt(trace / (2 * 83.025)) == pytest.approx(0.25450, abs=1e-4)


def test_lengths_in_mm_keep_their_existing_message():
    with pytest.raises(InvalidParameters, match=r"L0 = 1085.*did you give mm\?"):
        R.replace(L0=1085.0)
