"""The independent-joint DC-motor PID inside simulate(): why it diverged, the plant it needs, its step bound.

Independent references written here: the per-joint motor loop as a hand-built 6-state linear
model (rotor + the joint's own inertia ``M_jj/G²`` on the motor shaft), propagated exactly with
``scipy.signal.lsim``; the stability interval of RK4 / forward Euler on ``ẏ = λy``.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin
import pytest
import scipy.signal
from conftest import in_limit_q
from helpers import one_joint_robot
from hypothesis import given, settings

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.control import IndependentJointPID
from hybrid5dof.dynamics import JointFriction
from hybrid5dof.errors import InvalidInput, SimulationDiverged
from hybrid5dof.simulation import max_stable_step, simulate

# SPEC §6 motor and PID, typed in again (not read from the package)
J, B, KM, KB, RA, LA = 0.01, 0.1, 0.01, 0.01, 1.0, 0.01
P, I, D, N, PREFILTER = 2873.62283256097, 18485.7039211383, 95.6806561043878, 11196.5093281835, 25.0
GEARS = np.array([1000.0, 100.0, 1000.0, 100.0, 100.0])  # prismatic φ1, φ3: rad/m; revolute: rad/rad
# RK4 is stable on ẏ = λy for dt·λ ≥ −2.785: the real root of z³ + 4z² + 12z + 24 (|1 + z + … + z⁴/24| = 1)
RK4_BOUND = -float(next(r.real for r in np.roots([1.0, 4.0, 12.0, 24.0]) if abs(r.imag) < 1e-9))
Q_START = np.array([0.3, 0.2, 0.5, 0.1, -0.2])
Q_END = np.array([0.6, -0.3, 0.8, 0.7, 0.4])


def motor_loop(inertia: float, damping: float) -> tuple[np.ndarray, np.ndarray]:
    """One joint seen from its motor: states [θ, ω, i, x_I, x_D, r_f], input r = G q_ref [rad].

    ``inertia`` [kg·m²] and ``damping`` [N·m·s/rad] are what the motor shaft feels.
    """
    A, Bm = np.zeros((6, 6)), np.zeros((6, 1))
    error = np.array([-1.0, 0.0, 0.0, 0.0, 0.0, 1.0])  # e = r_f − θ
    voltage = (P + D * N) * error
    voltage[3] += I
    voltage[4] -= D * N
    A[0, 1] = 1.0
    A[1, 1], A[1, 2] = -damping / inertia, KM / inertia
    A[2] = voltage / LA
    A[2, 1] -= KB / LA
    A[2, 2] -= RA / LA
    A[3] = error
    A[4] = N * error
    A[4, 4] -= N
    A[5, 5], Bm[5, 0] = -PREFILTER, PREFILTER
    return A, Bm


def decoupled_error(history, robot: hybrid5dof.Robot, stride: int = 1) -> np.ndarray:
    """Tracking error q_ref − q of five independent linear motor loops (at history.t[::stride])."""
    t, q_ref, qd_ref = history.t[::stride], history.q_ref[::stride], history.qd_ref[::stride]
    inertia = np.diag(robot.mass_matrix(q_ref[0]))
    out = np.empty_like(q_ref)
    for j, gear in enumerate(GEARS):
        A, Bm = motor_loop(J + inertia[j] / gear**2, B)
        speed = gear * qd_ref[0, j]
        current = B * speed / KM  # steady running: Km i = b ω, V = Ra i + Kb ω = I x_I, e = 0
        x0 = [gear * q_ref[0, j], speed, current, (RA * current + KB * speed) / I, 0.0, gear * q_ref[0, j]]
        _, theta, _ = scipy.signal.lsim((A, Bm, np.eye(6)[:1], np.zeros((1, 1))), gear * q_ref[:, j], t, X0=x0)
        out[:, j] = q_ref[:, j] - theta / gear
    return out


class Unguarded(IndependentJointPID):
    """The same PID with its stiffness hidden, to see what simulate's step guard prevents."""

    @property
    def fastest_rate(self) -> None:
        return None


# -- the cause ----------------------------------------------------------------------------
def test_without_the_rotor_the_linearised_loop_is_unstable_with_it_stable(robot):
    """The motor of joint j feels J + M_jj/G² and b with the rotor in the plant, only M_jj/G² without."""
    inertia = np.diag(robot.mass_matrix(trajectory.saddle().joint(0.0).q))
    rate = IndependentJointPID(robot).fastest_rate
    for j, gear in enumerate(GEARS):
        with_rotor = np.linalg.eigvals(motor_loop(J + inertia[j] / gear**2, B)[0])
        bare = np.linalg.eigvals(motor_loop(inertia[j] / gear**2, 1e-12)[0])
        assert with_rotor.real.max() < -9.0  # slowest loop pole ≈ −9.4 rad/s
        if j == 1:  # φ2's own 7.7 kg·m² (7.7e-4 on the shaft) happens to keep it stable
            assert -30.0 < bare.real.max() < 0.0
        else:  # +0.06 (φ1) … +73 rad/s (φ3) at ≈ 900-1560 rad/s: diverges at any dt
            assert bare.real.max() > 0.05
        assert np.abs(with_rotor).max() <= rate * (1 + 1e-12)  # the PID's bound covers every joint
        assert np.abs(with_rotor).max() == pytest.approx(rate, rel=1e-5)


def test_max_stable_step_is_the_methods_stability_interval_over_the_fastest_pole(robot):
    pid = IndependentJointPID(robot)
    fastest = np.abs(np.linalg.eigvals(motor_loop(J, B)[0])).max()  # the bare motor's loop
    assert max_stable_step(pid) == pytest.approx(RK4_BOUND / fastest, rel=1e-9)
    assert max_stable_step(pid, "semi-implicit-euler") == pytest.approx(2.0 / fastest, rel=1e-9)
    assert max_stable_step(pid, "rk4", control_period=1e-4) == pytest.approx(2.0 / fastest, rel=1e-9)
    assert max_stable_step(control.ComputedTorque(robot)) == math.inf
    assert control.ComputedTorque(robot).plant_for(robot) is robot  # no actuator model: the plant as given
    assert 2.48e-4 < max_stable_step(pid) < 2.49e-4


@pytest.mark.parametrize(("integrator", "bound"), [("rk4", RK4_BOUND), ("semi-implicit-euler", 2.0)])
def test_the_step_bound_is_where_the_simulation_starts_to_diverge(integrator, bound):
    """Just below the bound the saddle start runs, 5 % above it diverges (guard bypassed)."""
    robot = hybrid5dof.load()
    pid = Unguarded(robot)
    limit = bound / IndependentJointPID(robot).fastest_rate
    below, above = 0.98 * limit, 1.05 * limit
    history = simulate(robot, trajectory.saddle(), pid, below, duration=1200 * below, integrator=integrator)
    assert np.abs(history.error).max() < 0.4
    with pytest.raises(SimulationDiverged) as caught:
        simulate(robot, trajectory.saddle(), pid, above, duration=1200 * above, integrator=integrator)
    message = str(caught.value)
    assert "np.float64" not in message
    assert re.search(r"phi\d (position|velocity) = -?\d+(\.\d+)?(e[+-]\d+)? \(non-finite", message), message
    assert f"with integrator={integrator!r}; reduce dt or lower the gains" in message
    assert ("use integrator='rk4'" in message) == (integrator != "rk4")


# -- the fix: simulate builds the plant, tracks as the decoupled motor loops predict ----------
def test_full_saddle_runs_and_its_error_is_the_decoupled_motor_loops_lag(robot):
    history = simulate(robot, trajectory.saddle(), IndependentJointPID(robot), 1.5e-4,
                       integrator="semi-implicit-euler")
    assert history.t[-1] == pytest.approx(12.0)
    assert "motor rotors (built by the controller)" in history.metadata["plant"]
    error = np.abs(history.error).max(axis=0)
    # the 25 rad/s prefilter lags the 8.1 rad/s of φ2/φ4 by ≈ 8.1/25 = 0.32 rad
    np.testing.assert_allclose(error[[1, 3]], 8.14487 / PREFILTER, rtol=0.02)
    stride = 4
    residual = np.abs(history.error[::stride] - decoupled_error(history, robot, stride)).max(axis=0)
    # measured 3.4e-4, 0.027, 5.1e-4, 0.027, 1.3e-4: φ2/φ4's own inertia varies by ~8 % of the rotor's
    assert np.all(residual[[0, 2]] < 0.02 * error[[0, 2]])
    assert np.all(residual[[1, 3]] < 0.12 * error[[1, 3]])
    assert residual[4] < 1e-3  # φ5 holds still against its varying gravity load


def test_gentle_quintic_tracks_like_the_linear_loop_and_settles(robot):
    move = trajectory.quintic(Q_START, Q_END, 2.0)
    history = simulate(robot, move, IndependentJointPID(robot), 2e-4, duration=2.6)
    expected = decoupled_error(history, robot)
    np.testing.assert_allclose(history.error, expected, rtol=0, atol=5e-6)
    peak_speed = 1.875 * np.abs(Q_END - Q_START) / 2.0  # quintic: 15/8 Δq/T
    np.testing.assert_allclose(np.abs(history.error).max(axis=0), peak_speed / PREFILTER, rtol=0.05)
    assert np.abs(history.error[-1]).max() < 1e-5  # 0.6 s after the move: settled


# -- the plant the PID needs ----------------------------------------------------------------
@settings(max_examples=10, deadline=None)
@given(q=in_limit_q())
def test_plant_for_adds_the_reflected_rotor_to_the_mass_matrix_and_friction(robot, params, q):
    pid = IndependentJointPID(robot)
    plant = pid.plant_for(robot)
    np.testing.assert_allclose(plant.mass_matrix(q), robot.mass_matrix(q) + np.diag(GEARS**2 * J), rtol=1e-12)
    np.testing.assert_allclose(plant.friction.viscous, np.asarray(params.viscous_friction) + GEARS**2 * B)
    built_from_params = hybrid5dof.load(pid.plant_params(params))
    np.testing.assert_allclose(plant.mass_matrix(q), built_from_params.mass_matrix(q), rtol=1e-12)
    assert pid.plant_for(plant) is plant  # already has the rotors: not added twice
    pid.check_plant(plant)


def test_plant_for_a_generic_robot_keeps_its_coulomb_friction():
    disc = one_joint_robot(0.0)
    disc.friction = JointFriction(np.array([0.2]), np.array([0.3]))
    plant = IndependentJointPID(disc, gear_ratio=10.0).plant_for(disc)
    assert plant.params is None and disc.model.armature[0] == 0.0
    assert plant.mass_matrix(np.zeros(1))[0, 0] == pytest.approx(0.005 + 100 * J)
    np.testing.assert_allclose([plant.friction.viscous[0], plant.friction.coulomb[0]], [0.2 + 100 * B, 0.3])


# -- rejections -----------------------------------------------------------------------------
def test_a_step_beyond_the_bound_is_refused_with_the_largest_stable_step(robot):
    pid = IndependentJointPID(robot)
    with pytest.raises(InvalidInput, match=r"dt = 0.001 s is too large for the independent-joint PID: its fastest "
                                           r"pole ≈ −11197 rad/s diverges with integrator='rk4' beyond "
                                           r"dt = 0.0002487 s; use dt ≤ 0.000248 s"):
        simulate(robot, trajectory.saddle(), pid)
    with pytest.raises(InvalidInput, match=r"dt = 0.0002 s .* integrator='semi-implicit-euler' beyond dt = 0.0001786"):
        simulate(robot, trajectory.saddle(), pid, 2e-4, integrator="semi-implicit-euler")
    # a period must be a multiple of dt: the advice names the largest stable one
    sampled = r"control_period = 0.0002 s .* sampled .* beyond control_period = 0.0001786 s; use a multiple of dt = " \
              r"0.0001 s up to 0.0001 s"
    with pytest.raises(InvalidInput, match=sampled):
        simulate(robot, trajectory.saddle(), pid, 1e-4, control_period=2e-4)
    with pytest.raises(InvalidInput, match=r"integrator must be one of \['rk4', 'semi-implicit-euler'\], got 'rk2'"):
        max_stable_step(pid, "rk2")


def test_a_plant_without_the_rotors_is_refused(robot):
    pid = IndependentJointPID(robot)
    with pytest.raises(InvalidInput, match=r"the plant lacks the independent-joint PID's motor rotors: joint phi1 "
                                           r"has armature 0 and viscous friction 0, the rotor reflects G²J = 10000 "
                                           r"and G²b = 100000 .* Pass plant=None"):
        simulate(robot, trajectory.saddle(), pid, 1e-4, plant=robot)
    disc_model = pin.Model()
    disc_model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j")
    disc_model.addFrame(pin.Frame("tool", 1, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    with pytest.raises(InvalidInput, match=r"robot has 1 joints, the independent-joint PID drives 5"):
        pid.plant_for(hybrid5dof.Robot(disc_model, "tool"))


def test_joint_pid_is_refused_on_the_closed_loop_plant():
    import hybrid5dof
    from hybrid5dof import InvalidInput, trajectory
    from hybrid5dof.control import IndependentJointPID

    robot = hybrid5dof.load()
    with pytest.raises(InvalidInput, match="adds motor rotors .* closed_loop=True drives the machine.s actuators"):
        hybrid5dof.simulate(robot, trajectory.saddle(), IndependentJointPID(robot), dt=1e-4, duration=0.01,
                            closed_loop=True)


@pytest.mark.parametrize("period", [0.0, -1e-3, math.nan])
def test_max_stable_step_refuses_a_non_positive_control_period(robot, period):
    with pytest.raises(InvalidInput, match=r"control_period must (be > 0 s|be finite)"):
        max_stable_step(IndependentJointPID(robot), "rk4", period)
