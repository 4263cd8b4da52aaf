"""MuJoCo stepping the same chain (built from the same Params) vs the toolkit's compiled backend, one run.

The MJCF is written from the modified-DH table and :class:`hybrid5dof.Params` (links 1 and 2 share one
body: link 1 is massless in the reference set); its M and bias forces are checked against Pinocchio first.
Loops, all 12 s of the saddle at 1 ms: MuJoCo RK4 with computed torque in a Python ``mjcb_control``,
Euler with computed torque between ``mj_step1``/``mj_step2``, bare ``mj_step`` loops (no control: the
floor of any MuJoCo loop), and the toolkit's ``simulate(..., backend="compiled")`` (whole call).
Needs the ``bench`` extra (mujoco). Run: ``python benchmarks/bench_peers.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import best_of, machine

import hybrid5dof
from hybrid5dof.control import ComputedTorque
from hybrid5dof.dh import modified_dh_transform
from hybrid5dof.machines.hybrid5dof.dh_table import hybrid_dh_table
from hybrid5dof.trajectory import saddle

DT, DURATION = 1e-3, 12.0


def _quat(R: np.ndarray) -> str:
    import mujoco

    q = np.empty(4)
    mujoco.mju_mat2Quat(q, R.reshape(-1))
    return " ".join(f"{x:.17g}" for x in q)


def _inertial(params: hybrid5dof.Params, index: int) -> str:
    mass, com, I = params.link(index)
    full = f"{I[0, 0]:.17g} {I[1, 1]:.17g} {I[2, 2]:.17g} {I[0, 1]:.17g} {I[0, 2]:.17g} {I[1, 2]:.17g}"
    return f'<inertial pos="{com[0]:.17g} {com[1]:.17g} {com[2]:.17g}" mass="{mass:.17g}" fullinertia="{full}"/>'


def mjcf(params: hybrid5dof.Params) -> str:
    """The serial chain as MJCF: one body per DH frame (frames 1 and 2 merged), joints along local z."""
    if params.link_masses[0] != 0.0:
        raise ValueError("the merged carriage body assumes a massless link 1 (the reference set)")
    rows = [row for row in hybrid_dh_table(params) if row.joint != "fixed"]
    fixed = [modified_dh_transform(r.alpha, r.a, r.theta, r.d) for r in rows]  # joint variable 0
    armature = params.rotor_inertia
    T12 = fixed[0] @ fixed[1]  # frame 2 at φ1 = φ2 = 0; the slide φ1 runs along z1, in frame-2 axes:
    slide_axis = fixed[1][:3, :3].T @ np.array([0.0, 0.0, 1.0])
    body = (f'<body name="link2" pos="{T12[0, 3]:.17g} {T12[1, 3]:.17g} {T12[2, 3]:.17g}" quat="{_quat(T12[:3, :3])}">'
            f'<joint name="phi1" type="slide" axis="{slide_axis[0]:.17g} {slide_axis[1]:.17g} {slide_axis[2]:.17g}" '
            f'armature="{armature[0]:.17g}"/>'
            f'<joint name="phi2" type="hinge" axis="0 0 1" armature="{armature[1]:.17g}"/>{_inertial(params, 2)}')
    closing = "</body>"
    for i in (2, 3, 4):
        T = fixed[i]
        kind = "slide" if rows[i].joint == "prismatic" else "hinge"
        body += (f'<body name="link{i + 1}" pos="{T[0, 3]:.17g} {T[1, 3]:.17g} {T[2, 3]:.17g}" '
                 f'quat="{_quat(T[:3, :3])}">'
                 f'<joint name="phi{i + 1}" type="{kind}" axis="0 0 1" armature="{armature[i]:.17g}"/>'
                 f'{_inertial(params, i + 1)}')
        closing += "</body>"
    return (f'<mujoco model="hybrid5dof"><option timestep="{DT}" gravity="0 0 {-params.gravity:.17g}" '
            f'integrator="RK4"><flag contact="disable"/></option><compiler angle="radian"/>'
            f'<worldbody>{body}{closing}</worldbody>'
            '<actuator>' + "".join(f'<motor joint="phi{i}" gear="1"/>' for i in range(1, 6)) + '</actuator></mujoco>')


def check_against_pinocchio(model, data, robot) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    import mujoco

    rng = np.random.default_rng(0)
    dm = db = 0.0
    for _ in range(200):
        q, v = rng.uniform(-1, 1, 5), rng.uniform(-2, 2, 5)
        data.qpos[:], data.qvel[:] = q, v
        mujoco.mj_forward(model, data)
        M = np.zeros((5, 5))
        mujoco.mj_fullM(model, data, M)  # mujoco ≥ 3.5 signature
        dm = max(dm, float(np.abs(M - robot.mass_matrix(q)).max()))
        db = max(db, float(np.abs(data.qfrc_bias - robot.nonlinear_effects(q, v)).max()))
    return dm, db


def main() -> None:
    import mujoco

    robot = hybrid5dof.load()
    trajectory = saddle()
    n = round(DURATION / DT)
    model = mujoco.MjModel.from_xml_string(mjcf(robot.params))
    data = mujoco.MjData(model)
    dm, db = check_against_pinocchio(model, data, robot)
    print(f"machine: {machine()}; mujoco {mujoco.__version__}")
    print(f"MuJoCo chain vs Pinocchio on 200 random states: max|ΔM| = {dm:.2e}, max|Δbias| = {db:.2e}")
    ref_half = trajectory.joint(np.arange(2 * n + 1) * (DT / 2))
    q_ref, qd_ref, qdd_ref = (np.ascontiguousarray(getattr(ref_half, f)) for f in ("q", "qd", "qdd"))
    kp, kd = 25.0, 10.0
    def reset() -> None:
        mujoco.mj_resetData(model, data)
        data.qpos[:], data.qvel[:] = q_ref[0], qd_ref[0]

    def ct_force(row: int) -> np.ndarray:
        a = qdd_ref[row] + kd * (qd_ref[row] - data.qvel) + kp * (q_ref[row] - data.qpos)
        out = np.empty(5)
        mujoco.mj_mulM(model, data, out, a)
        return out + data.qfrc_bias

    def rk4_python_ct() -> np.ndarray:
        reset()
        model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4

        def control(m, d):  # type: ignore[no-untyped-def]
            row = min(round(d.time / (DT / 2)), 2 * n)
            d.ctrl[:] = ct_force(row)

        mujoco.set_mjcb_control(control)
        try:
            for _ in range(n):
                mujoco.mj_step(model, data)
        finally:
            mujoco.set_mjcb_control(None)
        return data.qpos.copy()

    def euler_python_ct() -> np.ndarray:
        reset()
        model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
        for k in range(n):
            mujoco.mj_step1(model, data)
            data.ctrl[:] = ct_force(2 * k)
            mujoco.mj_step2(model, data)
        return data.qpos.copy()

    def bare(integrator: int) -> None:
        reset()
        model.opt.integrator = integrator
        for _ in range(n):
            mujoco.mj_step(model, data)

    controller = ComputedTorque(robot, kp, kd)
    compiled = hybrid5dof.simulate(robot, trajectory, controller, DT, backend="compiled")
    rows = {
        "MuJoCo RK4 + Python CT (mjcb_control)": best_of(rk4_python_ct, 3),
        "MuJoCo Euler + Python CT (mj_step1/2)": best_of(euler_python_ct, 3),
        "MuJoCo mj_step RK4, no control": best_of(lambda: bare(mujoco.mjtIntegrator.mjINT_RK4), 3),
        "MuJoCo mj_step Euler, no control": best_of(lambda: bare(mujoco.mjtIntegrator.mjINT_EULER), 3),
        "hybrid5dof compiled RK4 + CT (whole simulate call)": best_of(
            lambda: hybrid5dof.simulate(robot, trajectory, controller, DT, backend="compiled"), 5),
        "hybrid5dof compiled Euler + CT (whole simulate call)": best_of(
            lambda: hybrid5dof.simulate(robot, trajectory, controller, DT, backend="compiled",
                                        integrator="semi-implicit-euler"), 5),
    }
    final = rk4_python_ct()
    print(f"final q, MuJoCo RK4 + CT vs the toolkit's compiled run: {np.abs(final - compiled.q[-1]).max():.2e}")
    print(f"{'loop (12 s saddle, 1 kHz)':55s} {'wall [ms]':>10s} {'real-time factor':>17s}")
    for name, wall in rows.items():
        print(f"{name:55s} {wall * 1e3:10.1f} {DURATION / wall:16.0f}×")
    fastest_mujoco = min(v for k, v in rows.items() if k.startswith("MuJoCo") and "no control" not in k)
    ours = rows["hybrid5dof compiled RK4 + CT (whole simulate call)"]
    print(f"compiled RK4 + CT ÷ fastest MuJoCo loop with control: {fastest_mujoco / ours:.2f}× "
          f"(÷ bare mj_step RK4: {rows['MuJoCo mj_step RK4, no control'] / ours:.2f}×)")


if __name__ == "__main__":
    main()
