"""The controller registry: names, the built-ins' gain policies, and errors naming the user's own values."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from hybrid5dof import control
from hybrid5dof.cli import main
from hybrid5dof.control.registry import (
    build_controller,
    controller_entry,
    controller_names,
    register_controller,
    unregister_controller,
)
from hybrid5dof.errors import InvalidInput

Q0 = np.array([0.8, 0.1, 0.6, 0.2, -0.3])
FLAGS = {"kp": "--kp", "kd": "--kd"}


def test_the_built_ins_are_registered_in_order():
    assert controller_names()[:4] == ["computed-torque", "pd-gravity", "sliding-mode", "joint-pid"]
    for name in controller_names():
        entry = controller_entry(name)
        assert entry.description and entry.gain_policy


def test_an_unknown_name_lists_the_choices(robot):
    with pytest.raises(InvalidInput, match=r"unknown controller 'lqr'; choices: \['computed-torque', 'pd-gravity', "
                                           r"'sliding-mode', 'joint-pid'"):
        build_controller("lqr", robot)


def test_computed_torque_uses_the_gains_as_given(robot):
    default = build_controller("computed-torque", robot, Q0)
    assert isinstance(default, control.ComputedTorque)
    np.testing.assert_array_equal(default.kp, np.full(5, 25.0))
    np.testing.assert_array_equal(default.kd, np.full(5, 10.0))
    tuned = build_controller("computed-torque", robot, Q0, kp=16.0, kd=None)  # None: not given
    np.testing.assert_array_equal(tuned.kp, np.full(5, 16.0))
    np.testing.assert_array_equal(tuned.kd, np.full(5, 10.0))


def test_pd_gravity_scales_the_gains_by_the_inertia_at_the_start(robot):
    inertia = np.diag(pin.crba(robot.model, robot.model.createData(), Q0))  # symmetric at the diagonal anyway
    controller = build_controller("pd-gravity", robot, Q0, kp=100.0, kd=20.0)
    assert isinstance(controller, control.PDGravity)
    np.testing.assert_allclose(controller.kp, 100.0 * inertia, rtol=1e-12)
    np.testing.assert_allclose(controller.kd, 20.0 * inertia, rtol=1e-12)
    default = build_controller("pd-gravity", robot, Q0)
    np.testing.assert_allclose(default.kp, 400.0 * inertia, rtol=1e-12)
    assert default.kp[0] == pytest.approx(400.0 * 121.5)  # φ1 carries the whole 121.5 kg


def test_pd_gravity_without_a_start_uses_the_middle_of_the_limits(robot):
    middle = np.array([0.8, 0.0, 0.6, 0.0, 0.0])  # φ1 ∈ [−0.2, 1.8] m, φ2 symmetric, φ3 ∈ [0, 1.2] m; φ4, φ5 unlimited
    assert np.all(np.isinf(robot.q_lower[3:]))
    controller = build_controller("pd-gravity", robot, kp=1.0, kd=1.0)
    np.testing.assert_allclose(controller.kp, np.diag(robot.mass_matrix(middle)), rtol=1e-12)


def test_sliding_mode_takes_its_bandwidth_from_kd(robot):
    controller = build_controller("sliding-mode", robot, Q0, kd=10.0)
    assert isinstance(controller, control.SlidingMode)
    np.testing.assert_array_equal(controller.lam, np.full(5, 5.0))
    np.testing.assert_array_equal(controller.kd, np.full(5, 5.0))
    default = build_controller("sliding-mode", robot, Q0)
    np.testing.assert_array_equal(default.lam, np.full(5, 5.0))


@pytest.mark.parametrize(
    ("name", "options", "message"),
    [
        # the derived values (−121.5 = −1·M_11, λ = −5 = kd/2) used to be what the message named
        ("pd-gravity", {"kp": -1.0}, r"^--kp -1.0 is invalid for the pd-gravity controller: it must be a finite "
                                     r"number > 0 \(its gains: kp \[1/s²\] and kd \[1/s\] scaled"),
        ("sliding-mode", {"kd": -10.0}, r"^--kd -10.0 is invalid for the sliding-mode controller"),
        ("computed-torque", {"kd": 0.0}, r"^--kd 0.0 is invalid for the computed-torque controller"),
        ("computed-torque", {"kp": math.nan}, r"^--kp nan is invalid"),
        ("pd-gravity", {"kd": math.inf}, r"^--kd inf is invalid"),
        ("computed-torque", {"kp": "stiff"}, r"^--kp 'stiff' is invalid"),
        ("computed-torque", {"kp": True}, r"^--kp True is invalid"),
        ("joint-pid", {"kp": 5.0}, r"^the joint-pid controller does not use --kp \(got 5.0\): it takes no options "
                                   r"\(its gains: the report's motor-loop gains"),
        ("joint-pid", {"kd": 3.0}, r"^the joint-pid controller does not use --kd \(got 3.0\)"),
        ("sliding-mode", {"kp": 25.0}, r"^the sliding-mode controller does not use --kp \(got 25.0\): it takes --kd"),
    ],
)
def test_gain_errors_name_the_flag_and_the_value_typed(robot, name, options, message):
    with pytest.raises(InvalidInput, match=message) as caught:
        build_controller(name, robot, Q0, labels=FLAGS, **options)
    assert "121.5" not in str(caught.value) and "lam" not in str(caught.value)


def test_without_labels_the_options_are_named_as_keywords(robot):
    with pytest.raises(InvalidInput, match=r"^kp = -1.0 is invalid for the pd-gravity controller"):
        build_controller("pd-gravity", robot, Q0, kp=-1.0)


class Spring(control.Controller):
    """A plug-in controller: a joint spring without model, ``τ = k (qd − q)``."""

    name = "spring"

    def __init__(self, robot, k: float) -> None:
        self.nv, self.k = robot.nv, k

    def compute(self, t, q, v, reference, x):
        return self.k * (reference.q - q), np.zeros(0)


@pytest.fixture
def spring():
    entry = register_controller("spring", lambda robot, q0, k=3.0: Spring(robot, k), description="a test spring",
                                gain_policy="k [N/m or N·m/rad] on every joint", options=("k",))
    yield entry
    unregister_controller("spring")
    assert "spring" not in controller_names()


def test_a_registered_controller_is_built_by_name_with_its_options_checked(robot, spring):
    assert controller_names()[-1] == "spring"
    assert build_controller("spring", robot).k == 3.0
    assert build_controller("spring", robot, k=7).k == 7.0  # checked and converted to a float
    with pytest.raises(InvalidInput, match=r"^k = -2 is invalid for the spring controller"):
        build_controller("spring", robot, k=-2)
    with pytest.raises(InvalidInput, match=r"the spring controller does not use kp \(got 1.0\): it takes k"):
        build_controller("spring", robot, kp=1.0)
    with pytest.raises(InvalidInput, match=r"controller 'spring' is already registered; pass replace=True"):
        register_controller("spring", lambda robot, q0: Spring(robot, 1.0), description="", gain_policy="")


@pytest.mark.parametrize(
    ("name", "factory", "extra", "message"),
    [
        ("", lambda r, q0: None, {}, r"controller name must be a non-empty string without spaces, got ''"),
        ("my pd", lambda r, q0: None, {}, r"without spaces, got 'my pd'"),
        ("thing", "not callable", {}, r"factory for 'thing' must be callable"),
        ("thing", lambda r, q0: None, {"options": ("kp",), "positive": ("kd",)},
         r"positive options \['kd'\] of 'thing' are not among its options \['kp'\]"),
    ],
)
def test_bad_registrations_are_refused(name, factory, extra, message):
    with pytest.raises(InvalidInput, match=message):
        register_controller(name, factory, description="", gain_policy="", **extra)
    assert "thing" not in controller_names()


def test_unregistering_an_unknown_name_lists_the_choices():
    with pytest.raises(InvalidInput, match=r"unknown controller 'nothing'; choices: \['computed-torque'"):
        unregister_controller("nothing")


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--controller", "pd-gravity", "--kp", "-1"], "--kp -1.0 is invalid for the pd-gravity controller"),
        (["--controller", "sliding-mode", "--kd", "-10"], "--kd -10.0 is invalid for the sliding-mode controller"),
        (["--controller", "joint-pid", "--kp", "100"], "the joint-pid controller does not use --kp (got 100.0)"),
    ],
)
def test_the_cli_reports_the_users_flag_values(tmp_path, capsys, flags, message):
    code = main(["simulate", *flags, "--duration", "0.01", "--no-progress", "--out", str(tmp_path)])
    assert code == 2
    error = capsys.readouterr().err
    assert message in error
    assert "121.5" not in error and "lam[0]" not in error
