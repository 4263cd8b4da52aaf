"""The report's DC-motor PID loop (SPEC §6), checked against hand-built transfer functions."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.signal

from hybrid5dof.control import dc_motor
from hybrid5dof.control.dc_motor import REPORT_MOTOR, REPORT_PID, DCMotor, PIDGains, pid_step_scenario
from hybrid5dof.errors import InvalidInput

# SPEC §6 constants, written out here independently of the package.
J, b, Km, Kb, Ra, La = 0.01, 0.1, 0.01, 0.01, 1.0, 0.01
P, I, D, N = 2873.62283256097, 18485.7039211383, 95.6806561043878, 11196.5093281835


def hand_polynomials() -> dict[str, np.ndarray]:
    """Plant, controller and closed-loop polynomials by polynomial algebra."""
    quadratic = np.polyadd(np.polymul([J, b], [La, Ra]), [Km * Kb])
    plant_den = np.polymul([1.0, 0.0], quadratic)                    # θ/V = Km / plant_den
    # P + I/s + D N s/(s + N) over the common denominator s (s + N).
    pid_num = P * np.array([1.0, N, 0.0]) + I * np.array([0.0, 1.0, N]) + D * N * np.array([1.0, 0.0, 0.0])
    pid_den = np.array([1.0, N, 0.0])                                 # s (s + N)
    characteristic = np.polyadd(np.polymul(plant_den, pid_den), Km * pid_num)
    return {
        "plant_den": plant_den,
        "pid_num": pid_num,
        "characteristic": characteristic,
        "reference_num": Km * pid_num,                                # θ/r (no prefilter)
        "load_num": -np.polymul([La, Ra], pid_den),                   # θ/T_load
    }


def sort_poles(p: np.ndarray) -> np.ndarray:
    return p[np.lexsort((p.imag, p.real))]


def test_loop_poles_match_polynomial_algebra_and_spec() -> None:
    from_polynomials = sort_poles(np.roots(hand_polynomials()["characteristic"]))
    A, _, _, _ = dc_motor.closed_loop_state_space(prefilter=False)
    from_state_space = sort_poles(np.linalg.eigvals(A))
    np.testing.assert_allclose(from_state_space, from_polynomials, rtol=1e-9)
    np.testing.assert_allclose(dc_motor.closed_loop_poles(), from_polynomials, rtol=1e-9)
    # SPEC's values, each good to half a unit of its last printed digit.
    spec = sort_poles(np.array([-11197, -37.2 - 79.8j, -37.2 + 79.8j, -25.4, -9.39]))
    half_digit = np.array([0.5, 0.05, 0.05, 0.05, 0.005])
    assert np.all(np.abs(from_polynomials.real - spec.real) <= half_digit)
    assert np.all(np.abs(from_polynomials.imag - spec.imag) <= half_digit)


def test_prefilter_adds_only_its_own_pole_at_minus_25() -> None:
    A, _, _, _ = dc_motor.closed_loop_state_space(prefilter=True)
    expected = sort_poles(np.append(np.roots(hand_polynomials()["characteristic"]), -25.0))
    np.testing.assert_allclose(sort_poles(np.linalg.eigvals(A)), expected, rtol=1e-9)


def test_plant_state_space_is_the_spec_transfer_function() -> None:
    A, B, C = dc_motor.plant_state_space()
    den = hand_polynomials()["plant_den"]
    for s in (0.3j, 2.0 + 5.0j, 40.0j, -3.0 + 100.0j):
        from_ss = (C @ np.linalg.solve(s * np.eye(3) - A, B[:, 0]))[0]
        assert from_ss == pytest.approx(Km / np.polyval(den, s), rel=1e-12)
    num, den_pkg = REPORT_MOTOR.transfer_function()
    np.testing.assert_allclose(np.polyval(den_pkg, 2.0 + 1j) / num[0], np.polyval(den, 2.0 + 1j) / Km, rtol=1e-12)


@pytest.mark.parametrize("prefilter", [False, True])
def test_scenario_matches_lsim_of_hand_transfer_functions(prefilter: bool) -> None:
    response = pid_step_scenario(prefilter=prefilter, dt=1e-3)
    poly = hand_polynomials()
    num, den = poly["reference_num"], poly["characteristic"]
    if prefilter:
        num, den = np.polymul(num, [25.0]), np.polymul(den, [1.0, 25.0])
    t = response.time
    _, from_reference, _ = scipy.signal.lsim((num, den), np.ones_like(t), t)
    after = t >= 5.0
    load_system = (poly["load_num"], poly["characteristic"])
    _, from_load, _ = scipy.signal.lsim(load_system, np.ones(after.sum()), t[after] - 5.0)
    expected = from_reference.copy()
    expected[after] += from_load
    np.testing.assert_allclose(response.angle, expected, atol=2e-6)


def test_without_prefilter_overshoot_is_41_percent() -> None:
    response = pid_step_scenario(prefilter=False, dt=1e-4)
    assert response.overshoot == pytest.approx(40.7, abs=0.1)
    assert (response.angle.max() - 1.0) * 100 == pytest.approx(response.overshoot)


def test_prefilter_removes_the_overshoot_and_both_steps_leave_no_error() -> None:
    response = pid_step_scenario(prefilter=True)
    assert response.overshoot < 0.5
    assert abs(response.steady_state_error) < 1e-8
    assert abs(response.final_error) < 1e-8
    # Final-value theorem on the hand polynomials: θ/r → 1 and θ/T_load → 0 at s = 0.
    poly = hand_polynomials()
    assert np.polyval(poly["reference_num"], 0.0) / np.polyval(poly["characteristic"], 0.0) == pytest.approx(1.0)
    assert np.polyval(poly["load_num"], 0.0) == 0.0
    assert 0.0 < response.rise_time < response.settling_time < 1.0


def test_voltage_is_zero_before_and_holds_the_load_after() -> None:
    response = pid_step_scenario(prefilter=True)
    before = np.searchsorted(response.time, 5.0) - 1
    assert abs(response.voltage[before]) < 1e-6
    # At rest under 1 N·m: Km i = T_load and V = Ra i.
    assert response.voltage[-1] == pytest.approx(Ra * 1.0 / Km, rel=1e-6)
    assert response.load[before] == 0.0 and response.load[-1] == 1.0


def test_load_step_peak_and_recovery_match_the_report() -> None:
    response = pid_step_scenario(prefilter=True, dt=1e-4)
    assert math.degrees(response.load_peak_deviation) == pytest.approx(-1.85, abs=0.01)
    assert response.load_recovery_time == pytest.approx(0.51, abs=0.01)
    after = response.time >= 5.0
    deviation = response.angle[after] - 1.0
    assert deviation.min() == pytest.approx(response.load_peak_deviation)
    late = response.time[after] - 5.0 > response.load_recovery_time
    assert np.all(np.abs(deviation[late]) <= 0.02 * abs(deviation.min()))
    # The load response does not depend on the prefilter.
    bare = pid_step_scenario(prefilter=False, dt=1e-4)
    assert bare.load_peak_deviation == pytest.approx(response.load_peak_deviation, rel=1e-6)


def test_summary_is_plain_numbers() -> None:
    summary = pid_step_scenario().summary()
    assert summary["load_peak_deviation_deg"] == pytest.approx(math.degrees(summary["load_peak_deviation_rad"]))
    assert len(summary["poles"]) == 5


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"t_end": -1.0}, r"t_end must be finite and > 0, got -1.0"),
        ({"load_step_time": 12.0}, r"load_step_time must lie in \(0, t_end = 10.0\) s, got 12.0"),
        ({"load_torque": math.nan}, r"load_torque must be finite"),
        ({"reference": 0.0}, r"reference step height must be ≠ 0"),
        ({"dt": 0.0}, r"dt must be finite and > 0, got 0.0"),
        ({"prefilter": "off"}, r"prefilter must be True or False, got 'off'"),  # was truthy: filter on
        ({"motor": 0.01}, r"motor must be a DCMotor, got float"),
        ({"pid": DCMotor()}, r"pid must be a PIDGains, got DCMotor"),
    ],
)
def test_scenario_rejects_bad_arguments(kwargs: dict, match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        pid_step_scenario(**kwargs)


def test_motor_and_gains_reject_bad_values() -> None:
    with pytest.raises(InvalidInput, match=r"DCMotor.J must be finite and > 0, got -1"):
        DCMotor(J=-1.0)
    with pytest.raises(InvalidInput, match=r"PIDGains.N must be finite"):
        PIDGains(N=math.inf)
    assert REPORT_PID.P == P
