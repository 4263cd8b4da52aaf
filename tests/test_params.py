"""Parameter validation: every kind of bad value is refused with a message naming it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid5dof import InvalidParameters, Params
from hybrid5dof.inertia import check_inertia, pseudo_inertia
from hybrid5dof.machines.hybrid5dof.params import REFERENCE


def _with_link_inertia(index: int, inertia: np.ndarray) -> Params:
    inertias = list(REFERENCE.link_inertias)
    inertias[index - 1] = tuple(tuple(float(x) for x in row) for row in inertia)
    return REFERENCE.replace(link_inertias=tuple(inertias))


def test_reference_values_in_si():
    p = REFERENCE
    assert (p.L0, p.L1, p.L3) == (1.085, 0.450, 0.420)
    assert p.q_lower[1] == pytest.approx(-math.radians(53.0))
    assert p.q_upper[2] == 1.20
    assert math.isinf(p.q_lower[3]) and math.isinf(p.q_upper[4])
    assert p.total_moving_mass == pytest.approx(121.5, abs=1e-9)
    # kg·mm² → kg·m² and mm → m (SPEC §3)
    assert p.link_inertias[1][0][0] == pytest.approx(3291706.841e-6)
    assert p.link_coms[2] == pytest.approx((0.145437, -0.001306, -0.848925))


def test_reference_inertias_are_physically_consistent():
    for i in range(2, 6):
        mass, com, inertia = REFERENCE.link(i)
        assert np.allclose(inertia, inertia.T)
        principal = np.linalg.eigvalsh(inertia)
        assert principal[0] > 0
        assert principal[0] + principal[1] >= principal[2]
        assert np.linalg.eigvalsh(pseudo_inertia(mass, com, inertia))[0] > 0


def test_params_are_frozen_and_hashable():
    with pytest.raises(AttributeError):
        REFERENCE.L0 = 2.0  # type: ignore[misc]
    assert hash(REFERENCE) == hash(Params())
    assert Params() == REFERENCE


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"L0": -1.0}, "L0 must be a positive length"),
        ({"L1": 0.0}, "L1 must be a positive length"),
        ({"L0": 1085.0}, r"L0 = 1085.0 m is longer than 20 m; .* \(did you give mm\? 1085.0 mm = 1.085 m\)"),
        ({"L3": float("nan")}, "L3 must be a finite number"),
        ({"gravity": -9.81}, "gravity must be ≥ 0"),
        ({"q_lower": (2.0, -0.9, 0.0, -math.inf, -math.inf)}, r"phi1: q_lower\[0\]=2.0 must be < q_upper\[0\]=1.8"),
        ({"q_lower": (-0.2, -0.9, 0.0, -math.inf)}, "q_lower must have 5 entries"),
        ({"q_upper": (1.8, 0.9, math.inf, math.inf, math.inf)}, "phi3 must have finite limits"),
        ({"q_lower": (-0.2, -1.6, 0.0, -math.inf, -math.inf)}, r"φ2 limits must lie inside \(−π/2, π/2\)"),
        ({"link_masses": (0.0, -83.0, 21.3, 8.0, 9.1)}, "link 2: mass must be ≥ 0 kg, got -83.0"),
        ({"link_masses": (0.0, 0.0, 0.0, 0.0, 0.0)}, "link 2: a massless body cannot have rotational inertia"),
        ({"nut_block_mass": -2.5}, "nut_block_mass must be ≥ 0 kg"),
        ({"block_mass_fraction": 1.5}, r"block_mass_fraction must lie in \[0, 1\]"),
        ({"block_size": (0.1, 0.0, 0.1)}, "block_size must be three positive lengths"),
        ({"screw_stroke": (-0.1, 2.0)}, "screw_stroke .* must cover every in-limit"),
        ({"viscous_friction": (0.0, -1.0, 0.0, 0.0, 0.0)}, "viscous_friction entries must be finite and ≥ 0"),
        ({"velocity_limits": (1.0, 1.0, 0.0, 1.0, 1.0)}, "velocity_limits must hold 5 positive finite values"),
    ],
)
def test_bad_values_are_refused_with_their_name(changes, match):
    with pytest.raises(InvalidParameters, match=match):
        REFERENCE.replace(**changes)


def test_invalid_parameters_is_a_value_error():
    with pytest.raises(ValueError):
        REFERENCE.replace(L0=-1.0)


def test_asymmetric_inertia_refused():
    bad = np.array(REFERENCE.link_inertias[3])
    bad[0, 1] += 1e-3  # the report's one-sided rotation Q·I left its tensors asymmetric
    with pytest.raises(InvalidParameters, match="link 4: inertia tensor is not symmetric"):
        _with_link_inertia(4, bad)


def test_indefinite_inertia_refused():
    with pytest.raises(InvalidParameters, match="link 3: inertia tensor is not positive semi-definite"):
        _with_link_inertia(3, np.diag([1.0, 1.0, -0.1]))


def test_triangle_inequality_refused():
    with pytest.raises(InvalidParameters, match="link 5: .* violate the triangle inequality"):
        _with_link_inertia(5, np.diag([0.01, 0.01, 0.05]))


def test_report_ic4_as_printed_is_refused():
    # the report's Ic4 = Q·I (one-sided rotation of a diagonal tensor): not symmetric
    c = s = math.sqrt(0.5)
    Q = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    one_sided = Q @ np.diag([0.142266, 0.09, 0.064])
    with pytest.raises(InvalidParameters, match="not symmetric"):
        _with_link_inertia(4, one_sided)


def test_pseudo_inertia_catches_what_the_3x3_checks_cannot():
    # a thin disk has moments (a, a, 2a): the boundary of the triangle inequality, valid.
    check_inertia("disk", 1.0, np.zeros(3), np.diag([0.25, 0.25, 0.5]))
    # pseudo-inertia of a point mass at c is [[m c cᵀ, m c], [m cᵀ, m]] ⪰ 0 (rank one)
    J = pseudo_inertia(2.0, np.array([0.1, 0.2, 0.3]), np.zeros((3, 3)))
    assert np.linalg.eigvalsh(J)[0] > -1e-12
    assert np.linalg.matrix_rank(J, tol=1e-9) == 1


def test_nonfinite_inertia_refused():
    with pytest.raises(InvalidParameters, match="must be finite"):
        check_inertia("x", 1.0, np.zeros(3), np.full((3, 3), np.nan))
    with pytest.raises(InvalidParameters, match="COM must be shape"):
        check_inertia("x", 1.0, np.zeros(2), np.eye(3))


def test_derived_nut_and_block_masses():
    assert REFERENCE.nut_mass + REFERENCE.block_mass == pytest.approx(REFERENCE.nut_block_mass)
    x, y, _ = REFERENCE.block_size
    assert REFERENCE.block_inertia[2, 2] == pytest.approx(REFERENCE.block_mass * (x * x + y * y) / 12)
    zero = REFERENCE.replace(nut_block_mass=0.0)
    assert zero.nut_mass == 0.0 and np.all(zero.block_inertia == 0.0)


def test_link_index_checked():
    with pytest.raises(InvalidParameters, match="link index must be 1..5, got 6"):
        REFERENCE.link(6)


def test_lists_and_arrays_become_tuples_so_params_stay_hashable_and_immutable():
    masses = [0.0, 83.025, 21.333, 8.022, 9.120]
    from_list = REFERENCE.replace(link_masses=masses, q_lower=np.array(REFERENCE.q_lower),
                                  link_inertias=np.array(REFERENCE.link_inertias), L0=np.float64(1.085),
                                  gravity=np.int64(9))
    assert isinstance(from_list.link_masses, tuple) and isinstance(from_list.link_inertias[4][2], tuple)
    assert type(from_list.L0) is float and from_list.gravity == 9.0
    masses[1] = -5.0  # the caller's list is not shared: validation cannot be bypassed this way
    assert from_list.link_masses[1] == 83.025
    assert from_list == REFERENCE.replace(gravity=9.0) and hash(from_list) == hash(REFERENCE.replace(gravity=9.0))


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"L0": True}, "L0 must be a number, got True"),
        ({"nut_block_mass": "2.5"}, "nut_block_mass must be a number, got '2.5'"),
        ({"block_size": "abc"}, r"block_size must be numbers of shape \(3,\), got 'abc'"),
        ({"link_coms": REFERENCE.link_coms[:4]}, r"link_coms must have 5 entries .* got shape \(4, 3\)"),
        ({"link_inertias": [[1.0, 2.0]] * 5}, r"link_inertias must have 5 entries .* got shape \(5, 2\)"),
        ({"velocity_limits": (math.inf,) * 5}, "velocity_limits must hold 5 positive finite values"),
        ({"effort_limits": (1.0, 1.0, math.nan, 1.0, 1.0)}, "effort_limits must hold 5 positive finite values"),
        ({"screw_stroke": (math.nan, 3.0)}, "screw_stroke must be two finite positions in m, got"),
    ],
)
def test_wrong_types_and_shapes_are_refused_with_their_name(changes, match):
    with pytest.raises(InvalidParameters, match=match):
        REFERENCE.replace(**changes)


def test_unknown_field_and_non_integer_link_index_are_refused():
    with pytest.raises(InvalidParameters, match=r"unknown parameter\(s\) \['L2'\]; valid names: \['L0', 'L1', 'L3'"):
        REFERENCE.replace(L2=1.0)
    with pytest.raises(InvalidParameters, match="link index must be 1..5, got 1.0"):
        REFERENCE.link(1.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameters, match=r"x: mass, COM and inertia must be numeric, got mass='a'"):
        check_inertia("x", "a", np.zeros(3), np.eye(3))  # type: ignore[arg-type]
