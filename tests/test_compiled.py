"""The compiled backend: generated closed forms vs Pinocchio, whole runs vs the Pinocchio path, batches."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import any_q, any_v
from hypothesis import given, settings

import hybrid5dof
from hybrid5dof import InvalidInput, SimulationDiverged
from hybrid5dof.control import ComputedTorque, IndependentJointPID, PDGravity, SlidingMode
from hybrid5dof.machines.hybrid5dof.compiled import _generated as gen
from hybrid5dof.machines.hybrid5dof.compiled import cache
from hybrid5dof.machines.hybrid5dof.compiled.batch import simulate_batch
from hybrid5dof.machines.hybrid5dof.compiled.layout import PARAMETER_INDEX, parameter_vector
from hybrid5dof.machines.hybrid5dof.perturbed import mass_perturbed
from hybrid5dof.trajectory import saddle

FRICTION = hybrid5dof.REFERENCE.replace(viscous_friction=(3.0, 2.0, 1.0, 0.5, 0.2),
                                        coulomb_friction=(5.0, 2.0, 3.0, 0.4, 0.1),
                                        rotor_inertia=(0.5, 0.2, 0.4, 0.01, 0.02))
HEAVY = mass_perturbed(hybrid5dof.REFERENCE, 0.2)


@pytest.fixture(scope="module")
def trajectory():
    return saddle()


@pytest.fixture(scope="module")
def robots():
    return {"reference": hybrid5dof.load(), "friction": hybrid5dof.load(FRICTION), "heavy": hybrid5dof.load(HEAVY)}


# -- the generated closed forms ---------------------------------------------------------------
@settings(max_examples=15)
@given(any_q(2.0), any_v(), any_v())
def test_generated_dynamics_equal_pinocchio(robots, q, v, a):
    for robot in robots.values():
        p = parameter_vector(robot.params)
        model, data = robot.model, robot.model.createData()
        M, h, tau, g = np.empty((5, 5)), np.empty(5), np.empty(5), np.empty(5)
        gen.mass_bias(q, v, p, M, h)
        gen.rnea(q, v, a, p, tau)
        gen.gravity(q, p, g)
        M_pin = pin.crba(model, data, q)
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
        for ours, theirs in ((M, M_pin), (h, pin.nonLinearEffects(model, data, q, v)),
                             (tau, pin.rnea(model, data, q, v, a)), (g, pin.computeGeneralizedGravity(model, data, q))):
            assert np.abs(ours - theirs).max() <= 1e-10 * (1.0 + np.abs(theirs).max())


@pytest.fixture(scope="module")
def loop():
    return hybrid5dof.load_closed_loop(FRICTION).serial_model()


@settings(max_examples=15)
@given(any_q(1.2), any_v())
def test_generated_closed_loop_equals_the_pinocchio_tree(loop, q, v):
    p = parameter_vector(FRICTION)
    M, h = np.empty((5, 5)), np.empty(5)
    gen.loop_mass_bias(q, v, p, M, h)
    assert np.abs(M - loop.mass_matrix(q)).max() < 1e-10 * np.abs(M).max()
    bias = loop.nonlinear_effects(q, v) - loop.friction_torque(v)
    assert np.abs(h - bias).max() < 1e-10 * (1.0 + np.abs(bias).max())


def test_committed_generated_code_is_what_the_generator_writes():
    pytest.importorskip("sympy")
    from hybrid5dof.machines.hybrid5dof.compiled.generate import TARGET, generate_source

    expected = TARGET.read_text()
    assert generate_source() == expected, "regenerate: python -m hybrid5dof.machines.hybrid5dof.compiled.generate"


def test_kernel_reads_l3_where_the_layout_puts_it():
    from hybrid5dof.machines.hybrid5dof.compiled import kernels

    assert PARAMETER_INDEX["L3"] == kernels.PARAM_L3


# -- whole runs against the Pinocchio path -----------------------------------------------------
def _pair(robot, trajectory, controller, dt=1e-3, **kwargs):
    reference = hybrid5dof.simulate(robot, trajectory, controller, dt, backend="pinocchio", **kwargs)
    compiled = hybrid5dof.simulate(robot, trajectory, controller, dt, backend="compiled", **kwargs)
    assert compiled.metadata["backend"] == "compiled"
    return reference, compiled


def test_computed_torque_over_the_whole_12_s_saddle(robots, trajectory):
    reference, compiled = _pair(robots["reference"], trajectory, ComputedTorque(robots["reference"]))
    assert compiled.t.size == 12001
    assert np.abs(compiled.q - reference.q).max() <= 1e-9
    assert np.abs(compiled.tau - reference.tau).max() <= 1e-9 * np.abs(reference.tau).max()
    assert np.abs(compiled.qdd - reference.qdd).max() <= 1e-9


CASES = {
    "perturbed plant": dict(controller="ct", plant="heavy"),
    "semi-implicit Euler": dict(controller="ct", integrator="semi-implicit-euler"),
    "sampled control, RK4": dict(controller="ct", control_period=3e-3),
    "sampled control, Euler": dict(controller="ct", control_period=2e-3, integrator="semi-implicit-euler"),
    "friction and rotors": dict(controller="ct", robot="friction"),
    "PD + gravity": dict(controller="pdg"),
    "sliding mode, perturbed plant": dict(controller="smc", plant="heavy"),
    "sliding mode, friction, Euler": dict(controller="smc", robot="friction", integrator="semi-implicit-euler"),
    "joint PID": dict(controller="pid", dt=1e-4, duration=0.3),
    "joint PID, sampled": dict(controller="pid", dt=1e-4, duration=0.3, control_period=1e-4),
}


def _controller(kind, robot):
    if kind == "ct":
        return ComputedTorque(robot)
    if kind == "pdg":
        return PDGravity(robot, kp=[4e4, 4e3, 4e4, 1e3, 1e3], kd=[4e3, 4e2, 4e3, 50.0, 50.0])
    if kind == "smc":
        return SlidingMode(robot)
    return IndependentJointPID(robot)


@pytest.mark.parametrize("case", list(CASES))
def test_every_supported_combination_equals_the_pinocchio_path(robots, trajectory, case):
    options = dict(CASES[case])
    robot = robots[options.pop("robot", "reference")]
    controller = _controller(options.pop("controller"), robot)
    if "plant" in options:
        options["plant"] = robots[options["plant"]]
    options.setdefault("duration", 0.8)
    reference, compiled = _pair(robot, trajectory, controller, options.pop("dt", 1e-3), **options)
    assert np.abs(compiled.q - reference.q).max() <= 1e-9
    # efforts: the sliding mode's boundary layer (gain K/φ) amplifies rounding in q̇ (Euler: ~1e-9 relative)
    assert np.abs(compiled.tau - reference.tau).max() <= 1e-8 * np.abs(reference.tau).max()


def test_closed_loop_plant(robots, trajectory, loop):
    """Against the constrained tree: the tree's own Baumgarte-stabilised drift bounds the agreement (~1e-9 in
    1 s); against the closed loop in serial coordinates (an exact reduction, like ours) to rounding."""
    robot = robots["friction"]
    reference, compiled = _pair(robot, trajectory, ComputedTorque(robot), closed_loop=True, duration=1.0)
    assert np.abs(compiled.q - reference.q).max() <= 2e-9
    reference, compiled = _pair(robot, trajectory, ComputedTorque(loop), plant=loop, duration=1.0)
    assert np.abs(compiled.q - reference.q).max() <= 1e-12


# -- backend selection ---------------------------------------------------------------------------
def test_auto_falls_back_to_pinocchio_and_says_why(robots, trajectory):
    robot = robots["reference"]
    history = hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), duration=0.01, backend="auto",
                                  disturbance=lambda t, q, v: np.zeros(5))
    assert history.metadata["backend"].startswith("pinocchio (auto:") and "disturbance" in history.metadata["backend"]
    history = hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), duration=0.01, backend="auto")
    assert history.metadata["backend"] == "compiled"


def test_compiled_refuses_what_it_does_not_support(robots, trajectory):
    robot = robots["reference"]

    class Custom(ComputedTorque):
        pass

    with pytest.raises(InvalidInput, match="disturbance"):
        hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), duration=0.01, backend="compiled",
                            disturbance=lambda t, q, v: np.zeros(5))
    with pytest.raises(InvalidInput, match="Custom"):
        hybrid5dof.simulate(robot, trajectory, Custom(robot), duration=0.01, backend="compiled")
    with pytest.raises(InvalidInput, match="backend must be one of"):
        hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), duration=0.01, backend="numba")
    # the kernel steps the closed loop in φ, the Pinocchio path in the tree: first-order steps differ by O(dt)
    euler = {"duration": 0.05, "closed_loop": True, "integrator": "semi-implicit-euler"}
    with pytest.raises(InvalidInput, match="closed-loop machine with semi-implicit Euler"):
        hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), backend="compiled", **euler)
    auto = hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), backend="auto", **euler)
    assert "semi-implicit Euler" in auto.metadata["backend"] and auto.metadata["backend"].startswith("pinocchio")
    with pytest.raises(InvalidInput, match="closed-loop machine with semi-implicit Euler"):
        simulate_batch(robot, trajectory, ComputedTorque(robot), 1e-3, plants=[hybrid5dof.REFERENCE], **euler)


def test_a_model_edited_behind_its_params_is_refused(trajectory):
    robot = hybrid5dof.load()
    robot.model.inertias[3].mass *= 2.0  # Params no longer describe this model
    with pytest.raises(InvalidInput, match="differs from the closed form"):
        hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), duration=0.01, backend="compiled")


def test_divergence_is_reported(robots, trajectory):
    robot = robots["reference"]
    with pytest.raises(SimulationDiverged, match="diverged at t ="):
        hybrid5dof.simulate(robot, trajectory, ComputedTorque(robot), duration=0.5, backend="compiled",
                            divergence_threshold=1.0)


# -- batches ----------------------------------------------------------------------------------
def test_batch_results_equal_single_runs(robots, trajectory):
    robot = robots["reference"]
    controller = ComputedTorque(robot)
    plants = [hybrid5dof.REFERENCE, HEAVY, mass_perturbed(hybrid5dof.REFERENCE, -0.15)]
    results = simulate_batch(robot, trajectory, controller, 1e-3, plants=plants, duration=1.0, histories=True)
    assert len(results) == 3
    for params, result in zip(plants, results, strict=True):
        single = hybrid5dof.simulate(robot, trajectory, controller, plant=hybrid5dof.load(params), duration=1.0)
        error = np.abs(single.q - single.q_ref)
        assert np.allclose(result.max_error, error.max(axis=0), rtol=0, atol=1e-12)
        assert np.allclose(result.rms_error, np.sqrt((error**2).mean(axis=0)), rtol=1e-12, atol=1e-15)
        assert np.allclose(result.peak_effort, np.abs(single.tau).max(axis=0), rtol=1e-12)
        k = np.cos(single.q[:, 1]) ** 2 / params.L3  # F1,2 = τ1/2 ∓ τ2 cos²φ2 / L3 (SPEC §4, virtual work)
        forces = np.abs(np.stack([single.tau[:, 0] / 2 - k * single.tau[:, 1],
                                  single.tau[:, 0] / 2 + k * single.tau[:, 1]], axis=1)).max(axis=0)
        assert np.allclose(result.peak_screw_force, forces, rtol=1e-12)
        assert np.abs(result.history.q - single.q).max() <= 1e-12
    assert results[1].max_error[2] > results[0].max_error[2]  # the heavier ram sags more


def test_batch_metrics_without_histories_equal_the_history_summaries(robots, trajectory):
    # the kernel's tool error (closed-form tool point) against History.summary's (numpy FK of the recorded q)
    robot = robots["reference"]
    controller = ComputedTorque(robot)
    plants = [HEAVY, mass_perturbed(hybrid5dof.REFERENCE, -0.15), mass_perturbed(hybrid5dof.REFERENCE, 0.07)]
    results = simulate_batch(robot, trajectory, controller, 1e-3, plants=plants, duration=0.3)
    for params, result in zip(plants, results, strict=True):
        assert result.history is None
        single = hybrid5dof.simulate(robot, trajectory, controller, plant=hybrid5dof.load(params), duration=0.3,
                                     backend="compiled").summary()
        batch = result.summary()
        assert batch["joints"] == single["joints"]
        for key in ("max_tool_error_m", "rms_tool_error_m", "max_error_overall", "rms_error_overall"):
            assert batch[key] == pytest.approx(single[key], rel=1e-12, abs=0), key
        for key in ("max_error", "rms_error", "peak_tau", "peak_screw_force_N"):
            assert np.allclose(batch[key], single[key], rtol=1e-12, atol=0), key
        assert batch["max_tool_error_m"] > 1e-4  # a perturbed plant leaves the path: the check has teeth


def test_batch_refuses_bad_plants(robots, trajectory):
    robot = robots["reference"]
    for threshold in (0.0, -1.0):  # once every plant "diverged" at the first step
        with pytest.raises(InvalidInput, match="divergence_threshold must be > 0"):
            simulate_batch(robot, trajectory, ComputedTorque(robot), 1e-3, plants=[hybrid5dof.REFERENCE],
                           duration=0.01, divergence_threshold=threshold)
    with pytest.raises(InvalidInput, match="rotors have no place"):  # as simulate: once run without the rotors
        simulate_batch(robot, trajectory, IndependentJointPID(robot), 1e-4, plants=[hybrid5dof.REFERENCE],
                       duration=0.01, closed_loop=True)
    with pytest.raises(InvalidInput, match="plants"):
        simulate_batch(robots["reference"], trajectory, ComputedTorque(robots["reference"]), plants=[])
    with pytest.raises(InvalidInput, match=r"plants\[1\]"):
        simulate_batch(robots["reference"], trajectory, ComputedTorque(robots["reference"]),
                       plants=[hybrid5dof.REFERENCE, "heavy"])


# -- the kernel cache -------------------------------------------------------------------------
def test_cache_goes_to_the_user_directory_when_the_package_is_read_only(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(cache, "_writable", lambda path: False)
    monkeypatch.setenv("HYBRID5DOF_CACHE_DIR", str(tmp_path / "kernels"))
    from numba.core import config

    monkeypatch.setattr(config, "CACHE_DIR", config.CACHE_DIR)
    assert cache.cache_dir() == tmp_path / "kernels" and (tmp_path / "kernels").is_dir()
    assert str(tmp_path / "kernels") == config.CACHE_DIR
