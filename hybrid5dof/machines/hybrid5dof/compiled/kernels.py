"""The numba kernels: the whole simulation loop (reference rows, controller, plant, integrator).

One kernel, :func:`integrate`, covers every supported combination through runtime options (one
compile, cached on disk): controller kind (:data:`COMPUTED_TORQUE`, :data:`PD_GRAVITY`,
:data:`SLIDING_MODE`, :data:`JOINT_PID`), RK4 or semi-implicit Euler, continuous or sampled
control (zero-order hold, controller state by forward Euler per period), serial or closed-loop
plant and controller model, viscous + smooth-Coulomb friction. :func:`integrate_batch` runs many
plants in parallel (``prange``) and keeps per-plant summaries. Units: SI throughout.

The building blocks (closed forms, the solve, the controller laws, the plant) are in :mod:`.stages`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = ["COMPUTED_TORQUE", "JOINT_PID", "PD_GRAVITY", "SLIDING_MODE", "integrate", "integrate_batch"]

from .kernels_ids import COMPUTED_TORQUE, JOINT_PID, PD_GRAVITY, SLIDING_MODE
from .stages import (
    control_law,
    ct_stage,
    ct_stage_perturbed,
    jit,
    loop_mass_bias,
    mass_bias,
    plant_acceleration,
    rnea,
    solve,
    tool_error,
)

PARAM_L3 = 58  # index of L3 in layout.PARAMETER_NAMES (checked by the tests)


@jit
def _ct_stage(i, q, v, cp, pc, fc, pp, fp, share, cloop, ploop, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs):
    """One stage of continuous computed torque: τ at (q, q̇) and the plant's q̈ (everything in one call)."""
    for j in range(5):  # a = (q̈d + Kd q̇d + Kp qd) − (Kp q + Kd q̇), grouped like the controller
        a[j] = (rqdd[i, j] + cp[5 + j] * rqd[i, j] + cp[j] * rq[i, j]) - (cp[j] * q[j] + cp[5 + j] * v[j])
    if share or cloop:
        if cloop:
            loop_mass_bias(q, v, pc, M, h)
        else:
            mass_bias(q, v, pc, M, h)
        for j in range(5):
            s = 0.0
            for k in range(5):
                s += M[j, k] * a[k]
            tau[j] = s + h[j]
    else:  # one RNEA pass is cheaper than M a + h
        rnea(q, v, a, pc, tau)
    if not share:
        if ploop:
            loop_mass_bias(q, v, pp, M, h)
        else:
            mass_bias(q, v, pp, M, h)
    for j in range(5):  # the model's friction joins τ, the plant's opposes the motion
        model_effort = fc[j] * v[j]
        if fc[5 + j] != 0.0:
            model_effort += fc[5 + j] * math.tanh(v[j] / fc[10])
        plant_effort = fp[j] * v[j]
        if fp[5 + j] != 0.0:
            plant_effort += fp[5 + j] * math.tanh(v[j] / fp[10])
        tau[j] += model_effort
        rhs[j] = (tau[j] - h[j]) - plant_effort
    solve(M, rhs, acc, L, y)


@jit
def _integrate_ct(cp, q0, v0, rq, rqd, rqdd, pc, fc, cloop, pp, fp, ploop, dt, n_steps, rk4, threshold,
                  record, out_q, out_v, out_qdd, out_tau, summary, tool_ref, tool_l):
    """:func:`integrate` for continuous computed torque (no controller state): the benchmark's hot path,
    one call per stage (≈1.7× faster than the general loop here, the same bits)."""
    share = cloop == ploop
    for c in range(pp.size):
        if pc[c] != pp[c]:
            share = False
    # the fused stages of the serial chain: 1 plant = model, 2 another serial plant; 0 the general stage
    fused = 0 if (cloop or ploop) else (1 if share else 2)
    stride = 2 if rk4 else 1
    q = q0.copy()
    v = v0.copy()
    M = np.empty((5, 5))
    L = np.empty((5, 5))
    h = np.empty(5)
    a = np.empty(5)
    acc = np.empty(5)
    y = np.empty(5)
    rhs = np.empty(5)
    tau = np.empty(5)
    kq = np.empty((4, 5))
    kv = np.empty((4, 5))
    qs = np.empty(5)
    vs = np.empty(5)
    l3 = pp[PARAM_L3]
    for j in range(4):
        for c in range(5):
            summary[j, c] = 0.0
    tool_rows = tool_ref.shape[0] > 0
    for k in range(n_steps + 1):
        i = stride * k
        if fused == 1:
            ct_stage(i, q, v, cp, pc, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs)
        elif fused == 2:
            ct_stage_perturbed(i, q, v, cp, pc, pp, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs)
        else:
            _ct_stage(i, q, v, cp, pc, fc, pp, fp, share, cloop, ploop, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs)
        finite = True
        for c in range(5):
            if not (math.isfinite(acc[c]) and math.isfinite(tau[c])):
                finite = False
            if record:
                out_q[k, c] = q[c]
                out_v[k, c] = v[c]
                out_qdd[k, c] = acc[c]
                out_tau[k, c] = tau[c]
            e = abs(q[c] - rq[i, c])
            summary[0, c] = max(summary[0, c], e)
            summary[1, c] += e * e
            summary[2, c] = max(summary[2, c], abs(tau[c]))
        kk = math.cos(q[1]) ** 2 / l3
        summary[3, 0] = max(summary[3, 0], abs(0.5 * tau[0] - kk * tau[1]))
        summary[3, 1] = max(summary[3, 1], abs(0.5 * tau[0] + kk * tau[1]))
        if tool_rows:
            tool_error(k, q, tool_ref, tool_l, summary)
        if not finite:
            return 2, k, 0
        if k == n_steps:
            break
        if rk4:
            for c in range(5):
                kq[0, c] = v[c]
                kv[0, c] = acc[c]
            for stage in range(1, 4):
                scale = dt if stage == 3 else 0.5 * dt
                for c in range(5):
                    qs[c] = q[c] + scale * kq[stage - 1, c]
                    vs[c] = v[c] + scale * kv[stage - 1, c]
                row = i + (2 if stage == 3 else 1)
                if fused == 1:
                    ct_stage(row, qs, vs, cp, pc, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs)
                elif fused == 2:
                    ct_stage_perturbed(row, qs, vs, cp, pc, pp, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs)
                else:
                    _ct_stage(row, qs, vs, cp, pc, fc, pp, fp, share, cloop, ploop, rq, rqd, rqdd, M, h, a, tau, acc,
                              L, y, rhs)
                for c in range(5):
                    kq[stage, c] = vs[c]
                    kv[stage, c] = acc[c]
            sixth = dt / 6.0
            for c in range(5):
                q[c] += sixth * (kq[0, c] + 2.0 * (kq[1, c] + kq[2, c]) + kq[3, c])
                v[c] += sixth * (kv[0, c] + 2.0 * (kv[1, c] + kv[2, c]) + kv[3, c])
        else:
            for c in range(5):
                v[c] += dt * acc[c]
                q[c] += dt * v[c]
        for c in range(5):
            if not (abs(q[c]) <= threshold):
                return 1, k + 1, c
            if not (abs(v[c]) <= threshold):
                return 1, k + 1, 5 + c
    return 0, n_steps, 0


@jit
def integrate(kind, cp, nx, x0, q0, v0, rq, rqd, rqdd, pc, fc, cloop, pp, fp, ploop, dt, n_steps, rk4, hold,
              threshold, record, out_q, out_v, out_qdd, out_tau, summary, tool_ref, tool_l):
    """Integrate one run; returns (status, step, component).

    status 0: done; 1: the state left the threshold or became non-finite after ``step`` steps
    (``component`` 0..9 = q1..q5, v1..v5); 2: a non-finite effort or acceleration at row ``step``.
    With ``record`` the rows go into ``out_*`` (n_steps + 1, 5); ``summary`` (4, 5) always receives
    max |q − q_ref| per joint, Σ (q − q_ref)² per joint, max |τ|, and [max |F1|, max |F2|, max e, Σ e², 0]:
    the screw forces by virtual work (``pp``'s L3) and the Euclidean tool position error
    ``e = ‖tool_ref[k] − p(q)‖`` [m] against ``tool_ref`` (n_steps + 1, 3), ``p`` the tool point of SPEC §4
    with ``tool_l = [L0, L1]`` (zeros when ``tool_ref`` has no rows).
    """
    if kind == COMPUTED_TORQUE and hold == 0:
        return _integrate_ct(cp, q0, v0, rq, rqd, rqdd, pc, fc, cloop, pp, fp, ploop, dt, n_steps, rk4, threshold,
                             record, out_q, out_v, out_qdd, out_tau, summary, tool_ref, tool_l)
    stride = 2 if rk4 else 1
    sampled = hold > 0
    period = hold * dt
    q = q0.copy()
    v = v0.copy()
    x = x0.copy()
    xs = x0.copy()  # the state fed to a stage
    qs = np.empty(5)
    vs = np.empty(5)
    tau = np.zeros(5)
    xdot = np.zeros(max(nx, 1))
    held_next = x0.copy()
    M = np.empty((5, 5))
    L = np.empty((5, 5))
    W = np.empty((8, 5))
    h = np.empty(5)
    a = np.empty(5)
    rhs = np.empty(5)
    y = np.empty(5)
    # computed torque on a model equal to the plant: one M(q), h(q, q̇) per stage serves both
    same = kind == COMPUTED_TORQUE and cloop == ploop
    if same:
        for c in range(pp.size):
            if pc[c] != pp[c]:
                same = False
    acc = np.empty(5)
    kq = np.empty((4, 5))
    kv = np.empty((4, 5))
    kx = np.zeros((4, max(nx, 1)))
    half = 0.5 * dt
    l3 = pp[PARAM_L3]
    for j in range(4):
        for c in range(5):
            summary[j, c] = 0.0
    tool_rows = tool_ref.shape[0] > 0
    for k in range(n_steps + 1):
        i = stride * k
        control = (not sampled) or (k % hold == 0)
        if sampled and control:
            for c in range(nx):
                x[c] = held_next[c]
        if control:
            control_law(kind, cp, i, q, v, x, rq, rqd, rqdd, pc, fc, cloop, tau, xdot, M, h, W, same, a)
        plant_acceleration(q, v, tau, pp, fp, ploop, acc, M, h, rhs, y, L, same and control)
        if sampled:
            if control:
                for c in range(nx):
                    held_next[c] = x[c] + period * xdot[c]
            for c in range(nx):
                kx[0, c] = 0.0
        else:
            for c in range(nx):
                kx[0, c] = xdot[c]
        finite = True
        for c in range(5):
            if not (math.isfinite(acc[c]) and math.isfinite(tau[c])):
                finite = False
        if record:
            for c in range(5):
                out_q[k, c] = q[c]
                out_v[k, c] = v[c]
                out_qdd[k, c] = acc[c]
                out_tau[k, c] = tau[c]
        for c in range(5):
            e = abs(q[c] - rq[i, c])
            summary[0, c] = max(summary[0, c], e)
            summary[1, c] += e * e
            summary[2, c] = max(summary[2, c], abs(tau[c]))
        kk = math.cos(q[1]) ** 2 / l3
        summary[3, 0] = max(summary[3, 0], abs(0.5 * tau[0] - kk * tau[1]))
        summary[3, 1] = max(summary[3, 1], abs(0.5 * tau[0] + kk * tau[1]))
        if tool_rows:
            tool_error(k, q, tool_ref, tool_l, summary)
        if not finite:
            return 2, k, 0
        if k == n_steps:
            break
        if rk4:
            for c in range(5):
                kq[0, c] = v[c]
                kv[0, c] = acc[c]
            for stage in range(1, 4):
                scale = dt if stage == 3 else half
                ts = i + (2 if stage == 3 else 1)
                for c in range(5):
                    qs[c] = q[c] + scale * kq[stage - 1, c]
                    vs[c] = v[c] + scale * kv[stage - 1, c]
                for c in range(nx):
                    xs[c] = x[c] + scale * kx[stage - 1, c]
                if not sampled:
                    control_law(kind, cp, ts, qs, vs, xs, rq, rqd, rqdd, pc, fc, cloop, tau, xdot, M, h, W, same, a)
                plant_acceleration(qs, vs, tau, pp, fp, ploop, acc, M, h, rhs, y, L, same and not sampled)
                for c in range(5):
                    kq[stage, c] = vs[c]
                    kv[stage, c] = acc[c]
                for c in range(nx):
                    kx[stage, c] = 0.0 if sampled else xdot[c]
            sixth = dt / 6.0
            for c in range(5):
                q[c] += sixth * (kq[0, c] + 2.0 * (kq[1, c] + kq[2, c]) + kq[3, c])
                v[c] += sixth * (kv[0, c] + 2.0 * (kv[1, c] + kv[2, c]) + kv[3, c])
            for c in range(nx):
                x[c] += sixth * (kx[0, c] + 2.0 * (kx[1, c] + kx[2, c]) + kx[3, c])
        else:  # semi-implicit Euler: v and x first, then q with the new v
            for c in range(5):
                v[c] += dt * acc[c]
            for c in range(nx):
                x[c] += dt * kx[0, c]
            for c in range(5):
                q[c] += dt * v[c]
        for c in range(5):
            if not (abs(q[c]) <= threshold):
                return 1, k + 1, c
            if not (abs(v[c]) <= threshold):
                return 1, k + 1, 5 + c
    return 0, n_steps, 0



@njit(cache=True, parallel=True)
def integrate_batch(kind, cp, nx, x0, q0, v0, rq, rqd, rqdd, pc, fc, cloop, pps, fps, ploop, dt, n_steps, rk4,
                    hold, threshold, summaries, status, full, out_q, out_v, out_qdd, out_tau, tool_ref, tool_l):
    """:func:`integrate` for each plant row of ``pps`` (N, P) / ``fps`` (N, 11), in parallel.

    ``summaries`` (N, 4, 5) and ``status`` (N, 3) receive each run's results; with ``full`` the rows go
    into ``out_*`` (N, n_steps + 1, 5); ``tool_ref``, ``tool_l``: the tool error's reference, as in :func:`integrate`.
    """
    n = pps.shape[0]
    for r in prange(n):
        st = integrate(kind, cp, nx, x0, q0, v0, rq, rqd, rqdd, pc, fc, cloop, pps[r], fps[r], ploop, dt, n_steps,
                       rk4, hold, threshold, full, out_q[r], out_v[r], out_qdd[r], out_tau[r], summaries[r], tool_ref,
                       tool_l)
        status[r, 0] = st[0]
        status[r, 1] = st[1]
        status[r, 2] = st[2]
