"""The numba building blocks of the simulation loop: the closed forms, the 5×5 solve, the controller
laws, the plant's q̈ and the tool error (SI throughout). :mod:`.kernels` assembles them into the loop.

The sliding-mode law needs ``C(q, q̇) q̇r``; with the Christoffel ``C`` it is the symmetric bilinear
form of ``Q(v) = C(q, v) v = h(q, v) − g(q)``, so ``C(q, v) w = (h(q, v + w) − h(q, v − w)) / 4``
(gravity cancels) — two evaluations of the generated ``h``.
"""

from __future__ import annotations

import math

from numba import njit

from . import _generated as gen
from .kernels_ids import COMPUTED_TORQUE, PD_GRAVITY, SLIDING_MODE

__all__ = ["control_law", "ct_stage", "ct_stage_perturbed", "gravity", "jit", "loop_mass_bias", "mass_bias",
           "plant_acceleration", "rnea", "solve", "tool_error"]

jit = njit(cache=True, error_model="numpy")

# the four closed forms the loop needs (each compiled function costs seconds of LLVM at the first run)
rnea = jit(gen.rnea)
gravity = jit(gen.gravity)
mass_bias = jit(gen.mass_bias)
loop_mass_bias = jit(gen.loop_mass_bias)
# computed torque with the closed forms written into the stage: plant = model, and a perturbed serial plant
ct_stage = jit(gen.ct_stage)
ct_stage_perturbed = jit(gen.ct_stage_perturbed)


@jit
def solve(M, b, out, L, y):
    """out = M⁻¹ b for a symmetric positive definite 5×5 M (LDLᵀ into L, M untouched; y scratch).

    L holds the unit lower factor below its diagonal, L·D above it and 1/D on it: five divisions, no
    square roots (the generated stages solve the same way).
    """
    for j in range(5):
        s = M[j, j]
        for k in range(j):
            s -= L[j, k] * L[k, j]
        inv = 1.0 / s
        L[j, j] = inv
        for i in range(j + 1, 5):
            s = M[i, j]
            for k in range(j):
                s -= L[i, k] * L[k, j]
            L[j, i] = s
            L[i, j] = s * inv
    for i in range(5):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s
    for i in range(4, -1, -1):
        s = y[i] * L[i, i]
        for k in range(i + 1, 5):
            s -= L[k, i] * out[k]
        out[i] = s


@jit
def control_law(kind, cp, i, q, v, x, rq, rqd, rqdd, pc, fc, cloop, tau, xdot, M, h, W, share, a):
    """τ (5,) and ẋ of the controller at reference row i (laws of hybrid5dof.control).

    With ``share`` (computed torque on a model equal to the plant), ``M`` (5×5) and ``h`` (5,) receive
    the model's M(q) and h(q, q̇) for the plant to reuse; ``a`` (5,) and ``W`` (8, 5) are scratch (rows of
    ``W`` are views, which cost reference counting: the hot computed-torque path uses ``a`` only).
    """
    if kind == COMPUTED_TORQUE:
        for j in range(5):  # a = (q̈d + Kd q̇d + Kp qd) − (Kp q + Kd q̇), grouped like the controller
            a[j] = (rqdd[i, j] + cp[5 + j] * rqd[i, j] + cp[j] * rq[i, j]) - (cp[j] * q[j] + cp[5 + j] * v[j])
        if share or cloop:
            if cloop:  # the wrapper function cost ~0.7 µs per call: called directly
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
        for j in range(5):  # friction τ_f(v) (inline: a helper call cost more than the sum)
            effort = fc[j] * v[j]
            if fc[5 + j] != 0.0:
                effort += fc[5 + j] * math.tanh(v[j] / fc[10])
            tau[j] += effort
    elif kind == PD_GRAVITY:
        gravity(q, pc, a)
        for j in range(5):
            tau[j] = cp[j] * (rq[i, j] - q[j]) + cp[5 + j] * (rqd[i, j] - v[j]) + a[j]
    elif kind == SLIDING_MODE:
        # cp = [lam, kd, model_error, eta, boundary] (5 each)
        w1, w2, w3, s_var, vr, ar = W[0], W[1], W[2], W[3], W[4], W[5]
        for j in range(5):
            e = q[j] - rq[i, j]
            e_dot = v[j] - rqd[i, j]
            s_var[j] = e_dot + cp[j] * e
            vr[j] = rqd[i, j] - cp[j] * e
            ar[j] = rqdd[i, j] - cp[j] * e_dot
        for j in range(5):  # C(q, v) vr by polarisation of h − g
            w1[j] = v[j] + vr[j]
            w2[j] = v[j] - vr[j]
        if cloop:  # the wrapper function cost ~0.7 µs per call: called directly
            loop_mass_bias(q, w2, pc, M, h)
        else:
            mass_bias(q, w2, pc, M, h)
        if cloop:  # the wrapper function cost ~0.7 µs per call: called directly
            loop_mass_bias(q, w1, pc, M, w3)
        else:
            mass_bias(q, w1, pc, M, w3)
        for j in range(5):
            w1[j] = h[j]
        gravity(q, pc, w2)
        for j in range(5):
            w3[j] = 0.25 * (w3[j] - w1[j])
        for j in range(5):
            m_ar = 0.0
            m_s = 0.0
            for k in range(5):
                m_ar += M[j, k] * ar[k]
                m_s += M[j, k] * (cp[5 + k] * s_var[k])
            nominal = m_ar + w3[j] + w2[j]
            gain = cp[10 + j] * abs(nominal) + cp[15 + j] * M[j, j]
            ratio = min(max(s_var[j] / cp[20 + j], -1.0), 1.0)
            tau[j] = nominal - m_s - gain * ratio
        for j in range(5):  # friction τ_f(v) (inline: a helper call cost more than the sum)
            effort = fc[j] * v[j]
            if fc[5 + j] != 0.0:
                effort += fc[5 + j] * math.tanh(v[j] / fc[10])
            tau[j] += effort
    else:  # JOINT_PID; cp = [gear (5), Ra, La, Km, Kb, P, I, D, N, pole, prefilter]
        ra, la, km, kb = cp[5], cp[6], cp[7], cp[8]
        kp_, ki, kd_, nf, pole = cp[9], cp[10], cp[11], cp[12], cp[13]
        pre = cp[14] > 0.5
        for j in range(5):
            gear = cp[j]
            target = gear * rq[i, j]
            ref = x[15 + j] if pre else target
            error = ref - gear * q[j]
            deriv = nf * (error - x[5 + j])
            voltage = kp_ * error + ki * x[j] + kd_ * deriv
            current = x[10 + j]
            xdot[j] = error
            xdot[5 + j] = deriv
            xdot[10 + j] = (voltage - ra * current - kb * gear * v[j]) / la
            if pre:
                xdot[15 + j] = pole * (target - x[15 + j])
            tau[j] = gear * km * current


@jit
def plant_acceleration(q, v, tau, pp, fp, ploop, acc, M, h, rhs, y, L, shared):
    """q̈ of the plant: M(q) q̈ = τ − τ_f(v) − h(q, v); ``shared``: M, h hold the plant's already."""
    if not shared:
        if ploop:  # the wrapper function cost ~0.7 µs per call: called directly
            loop_mass_bias(q, v, pp, M, h)
        else:
            mass_bias(q, v, pp, M, h)
    for j in range(5):
        rhs[j] = tau[j] - h[j]
    for j in range(5):  # friction τ_f(v) (inline: a helper call cost more than the sum)
        effort = fp[j] * v[j]
        if fp[5 + j] != 0.0:
            effort += fp[5 + j] * math.tanh(v[j] / fp[10])
        rhs[j] -= effort
    solve(M, rhs, acc, L, y)


@jit
def tool_error(k, q, tool_ref, tool_l, summary):
    """summary[3, 2] = max e, summary[3, 3] += e² of e = ‖tool_ref[k] − p(q)‖ [m], p = (−L1 sin φ2,
    −φ1 − L1 cos φ2, −φ3 − L0) (SPEC §4; φ4, φ5 turn the tool about that point)."""
    ex = tool_ref[k, 0] + tool_l[1] * math.sin(q[1])
    ey = tool_ref[k, 1] - (-q[0] - tool_l[1] * math.cos(q[1]))
    ez = tool_ref[k, 2] - (-q[2] - tool_l[0])
    e = math.sqrt(ex * ex + ey * ey + ez * ez)
    summary[3, 2] = max(summary[3, 2], e)
    summary[3, 3] += e * e
