"""Issue 16, classes 4 and 7 at the API: numbers that must not pass, and allocations too large.

* Joint vectors refuse numeric strings, bools and complex numbers (a complex value cast to float
  silently drops its imaginary part).
* The kinetic energy raises on overflow like the dynamics (it returned NaN).
* ``History.from_npz`` on a file that is not a History archive is a named ``InvalidInput``.
* ``sample_workspace``/``voxel_count`` refuse, before allocating, what exceeds the memory limit.
"""

from __future__ import annotations

import pickle
import zipfile

import numpy as np
import pytest

from hybrid5dof._checks import as_batch, as_finite_float, as_vector
from hybrid5dof.errors import InvalidInput, SimulationDiverged

Q = [0.6, 0.1, 0.6, 0.0, 0.0]

BAD_VECTORS = {
    "numeric strings": ["0.6", "0.1", "0.6", "0", "0"],
    "one string": [0.6, "0.1", 0.6, 0.0, 0.0],
    "bools": [True, False, True, False, False],
    "a bool": [0.6, 0.1, 0.6, True, 0.0],
    "numpy bools": np.array([True, False, True, False, False]),
    "complex array": np.array(Q, dtype=complex),
    "a complex": [0.6, 0.1 + 0.5j, 0.6, 0.0, 0.0],
    "string array": np.array(Q).astype(str),
    "bytes": [b"0.6", 0.1, 0.6, 0.0, 0.0],
}


@pytest.mark.parametrize("case", list(BAD_VECTORS))
@pytest.mark.parametrize("call", ["check_q", "fk", "mass_matrix", "gravity", "as_vector"])
def test_joint_vectors_refuse_strings_bools_and_complex(robot, case, call):
    value = BAD_VECTORS[case]
    function = (lambda q: as_vector(q, 5, "q")) if call == "as_vector" else getattr(robot, call)
    with pytest.raises(InvalidInput, match=r"q must be numeric.*strings, bools and complex numbers are refused"):
        function(value)


@pytest.mark.parametrize("value", [True, "1e-3", 1e-3 + 0j, np.bool_(True), np.complex128(1.0)])
def test_scalars_refuse_strings_bools_and_complex(value):
    with pytest.raises(InvalidInput, match="dt must be numeric"):
        as_finite_float(value, "dt")


@pytest.mark.parametrize("value", [Q, np.array(Q), np.array(Q, dtype=np.float32), [0, 1, 0, 0, 0],
                                   np.arange(5), [np.int64(1), np.float32(0.5), 0.6, 0, 0], tuple(Q)])
def test_real_numbers_of_every_numeric_type_pass(value):
    out = as_vector(value, 5, "q")
    assert out.dtype == np.float64 and np.array_equal(out, np.asarray(value, dtype=float))


def test_batches_refuse_a_complex_row():
    rows = np.zeros((3, 5), dtype=complex)
    rows[1, 2] = 1j
    with pytest.raises(InvalidInput, match="strings, bools and complex"):
        as_batch(rows, 5, "Q")


@pytest.mark.parametrize("speed", [1e160, 1e200, 1e300])
def test_kinetic_energy_overflow_raises_like_the_dynamics(robot, speed):
    v = np.full(5, speed)
    with pytest.raises(SimulationDiverged, match="kinetic energy is not finite.*overflows double precision"):
        robot.kinetic_energy(np.array(Q), v)
    from hybrid5dof.dynamics import kinetic_energy_batch

    with pytest.raises(SimulationDiverged, match="kinetic energy of state 1"):
        kinetic_energy_batch(robot, np.array([Q, Q]), np.array([np.zeros(5), v]))


def test_kinetic_energy_stays_exact_for_large_finite_states(robot):
    """½ vᵀ M v at a pure φ1 speed is ½ · (mass carried by φ1) · v² (SPEC §3: 121.5 kg)."""
    v = np.array([1e100, 0.0, 0.0, 0.0, 0.0])
    assert robot.kinetic_energy(np.array(Q), v) == pytest.approx(0.5 * 121.5 * 1e200, rel=1e-12)


def _not_npz_files(tmp_path):
    text = tmp_path / "notes.npz"
    text.write_text("t,q\n0,1\n")
    pickled = tmp_path / "pickle.npz"
    pickled.write_bytes(pickle.dumps({"t": [0.0]}))
    bare = tmp_path / "bare.npz"
    with bare.open("wb") as handle:
        np.save(handle, np.zeros(3))
    truncated = tmp_path / "truncated.npz"
    np.savez(truncated, t=np.zeros(3))
    truncated.write_bytes(truncated.read_bytes()[:40])
    empty = tmp_path / "empty.npz"
    empty.write_bytes(b"")
    other_zip = tmp_path / "other.npz"
    with zipfile.ZipFile(other_zip, "w") as archive:
        archive.writestr("readme.txt", "hello")
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, x=np.zeros(2))
    return {"text": (text, "numpy cannot read it"), "pickle": (pickled, "numpy cannot read it"),
            "bare npy": (bare, "it holds one ndarray"), "truncated": (truncated, "numpy cannot read it"),
            "empty": (empty, "numpy cannot read it"), "zip of text": (other_zip, "missing"),
            "other npz": (foreign, "missing")}


@pytest.mark.parametrize("case", ["text", "pickle", "bare npy", "truncated", "empty", "zip of text", "other npz"])
def test_from_npz_on_a_file_that_is_not_a_history_is_named(tmp_path, case):
    from hybrid5dof.history import History

    path, reason = _not_npz_files(tmp_path)[case]
    with pytest.raises(InvalidInput, match="is not a History archive") as info:
        History.from_npz(path)
    assert reason in str(info.value) and str(path) in str(info.value)


# -- class 4 at the API ------------------------------------------------------------------------------

@pytest.mark.parametrize(("kwargs", "what"), [
    ({"samples": 10**10}, "sample_workspace: 10,000,000,000 samples needs ≈ 224 GiB"),
    ({"samples": 2 * 10**8}, "sample_workspace: 200,000,000 samples needs ≈ 4.47 GiB"),
    ({"grid": (1000, 1000, 1000, 10, 10)}, "a grid of 100,000,000,000 samples"),
])
def test_sample_workspace_refuses_before_allocating(robot, kwargs, what):
    from hybrid5dof.workspace import sample_workspace

    with pytest.raises(InvalidInput, match="over the limit of 4 GiB") as info:
        sample_workspace(robot, method="pinocchio", **kwargs)
    assert what in str(info.value)


def test_the_machine_workspace_sampler_refuses_too(robot):
    """The hybrid machine's closed-form sampler (a wrapper over the generic one) refuses the same way."""
    try:
        from hybrid5dof.machines.hybrid5dof.workspace import sample_workspace
    except ImportError:
        pytest.skip("no machine-specific sampler")
    with pytest.raises(InvalidInput, match="10,000,000,000 samples needs ≈ 224 GiB"):
        sample_workspace(samples=10**10)


def test_voxel_count_and_the_limit_follow_the_environment(monkeypatch):
    from hybrid5dof.workspace import voxel_count

    points = np.random.default_rng(0).random((1000, 3))
    assert voxel_count(points, 0.5) == 8  # the unit cube in 8 voxels of 0.5 m, all hit by 1000 points
    monkeypatch.setenv("HYBRID5DOF_MEMORY_LIMIT", "10KiB")
    with pytest.raises(InvalidInput, match=r"voxel_count: 1,000 points needs ≈ 54.7 KiB.*limit of 10 KiB"):
        voxel_count(points, 0.5)


@pytest.mark.parametrize("dt", [1e-9, 1e-8])
def test_sampling_a_trajectory_too_finely_is_refused_before_allocating(robot, dt):
    from hybrid5dof import trajectory
    from hybrid5dof.feasibility import check

    saddle = trajectory.saddle()
    with pytest.raises(InvalidInput, match=rf"sampling 'saddle' \(12 s\) every dt = {dt:g} s.*over the limit"):
        saddle.times(dt)
    with pytest.raises(InvalidInput, match="use a larger dt"):
        check(robot, saddle, dt=dt)
    assert saddle.times(1e-3).shape == (12001,)  # 12 s every ms: fine


@pytest.mark.parametrize("t", ["0.5", True, 0.5 + 0j, [0.0, "1.0"], np.array([0.0, 1.0j]), np.array(["0.1"])])
def test_trajectory_times_refuse_strings_bools_and_complex(t):
    from hybrid5dof import trajectory

    with pytest.raises(InvalidInput, match="t must be a number or a 1-D array of times in s.*are refused"):
        trajectory.saddle().joint(t)


def test_trajectory_times_of_every_real_type_pass():
    from hybrid5dof import trajectory

    saddle = trajectory.saddle()
    expected = saddle.joint(np.array([0.0, 0.5])).q
    for t in ([0, 0.5], (0.0, 0.5), np.array([0.0, 0.5], dtype=np.float32), [np.int64(0), np.float64(0.5)]):
        np.testing.assert_allclose(saddle.joint(t).q, expected, rtol=1e-7)
