"""The simulator's inner loop: fixed-step integrators over a plant (:mod:`hybrid5dof.plants`).

The state integrated is ``y = [y_mech, x]``: the plant's mechanical state (serial ``[q, v]``, or
the whole machine's tree ``[q_tree, v_tree]``) followed by the controller's internal state ``x``.
Everything is preallocated; Pinocchio is called directly on the arrays; no object is created
per step apart from what the controller and Pinocchio return.

The control law is a :data:`hybrid5dof.stage_law.Law` ``law(t, i, q, v, x)`` over reference
arrays indexed by ``i`` (:func:`hybrid5dof.stage_law.stage_law`: the controller's ``compute``,
checked once before the run). A serial plant under continuous control runs :func:`integrate`'s
lean loop, which checks for divergence on the recorded states every :data:`CHECK_EVERY` steps
instead of every step (same error, same time and component).
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import nullcontext

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .errors import InvalidInput, SimulationDiverged
from .plants import ClosedLoopPlant, SerialPlant
from .stage_law import Law

__all__ = ["CHECK_EVERY", "INTEGRATORS", "ClosedLoopPlant", "Recorder", "SerialPlant", "divergence_hint", "integrate"]

Array = NDArray[np.float64]

INTEGRATORS = ("rk4", "semi-implicit-euler")

#: Steps between two divergence checks of the lean serial loop (every step with a disturbance,
#: which is user code that must not see a diverged state).
CHECK_EVERY = 16


class Recorder:
    """Preallocated arrays filled by :func:`integrate`: q, v, q̈, τ at each of ``n + 1`` instants.

    ``states`` (n + 1, 2 nv) holds ``[q, v]`` rows; ``q`` and ``v`` are views of its halves. With
    ``split=True`` (for a loop that writes q and v itself, e.g. a compiled kernel) ``q`` and ``v`` are
    two contiguous arrays instead and ``states`` is ``None``.
    """

    def __init__(self, n_samples: int, nv: int, *, split: bool = False) -> None:
        if split:
            self.states: Array | None = None
            self.q, self.v = np.empty((n_samples, nv)), np.empty((n_samples, nv))
        else:
            self.states = np.empty((n_samples, 2 * nv))
            self.q = self.states[:, :nv]
            self.v = self.states[:, nv:]
        self.qdd = np.empty((n_samples, nv))
        self.tau = np.empty((n_samples, nv))


def divergence_hint(method: str) -> str:
    """What to try after a divergence under ``method``: a smaller step or lower gains, RK4 if not already."""
    other = "" if method == "rk4" else ", or use integrator='rk4' (larger stability region)"
    return f"reduce dt or lower the gains{other}; a loop that diverges at every dt is unstable itself"


def _diverged(plant: SerialPlant, y: Array, t: float, threshold: float, method: str) -> SimulationDiverged | None:
    """The error to raise if the mechanical state is non-finite or beyond the threshold, else None."""
    mech = y[: plant.size]
    bad = np.flatnonzero(~np.isfinite(mech) | (np.abs(mech) > threshold))
    if bad.size == 0:
        return None
    i = int(bad[0])
    return SimulationDiverged(
        f"simulation diverged at t = {t:.6g} s: {plant.names[i]} = {float(mech[i]):.6g} (non-finite or |value| > "
        f"divergence_threshold = {threshold:g}) with integrator={method!r}; {divergence_hint(method)}"
    )


def _nonfinite_row(plant: SerialPlant, record: Recorder, k: int, t: float, method: str) -> SimulationDiverged | None:
    """The error to raise if the q̈ or τ recorded at row ``k`` is non-finite (its state being finite), else None.

    Needed for the last row only: a non-finite q̈ or τ at an earlier row makes the next state non-finite.
    """
    cause = {"effort": ", returned by the controller from a finite state", "acceleration": ""}
    for what, row in (("effort", record.tau[k]), ("acceleration", record.qdd[k])):  # the cause first
        bad = np.flatnonzero(~np.isfinite(row))
        if bad.size:
            j = int(bad[0])
            return SimulationDiverged(
                f"simulation diverged at t = {t:.6g} s: the {what} of {plant.joint_names[j]} = {float(row[j])} "
                f"(non-finite{cause[what]}) with integrator={method!r}; {divergence_hint(method)}"
            )
    return None


def _first_divergence(plant: SerialPlant, states: Array, first: int, last: int, dt: float,
                      threshold: float, method: str) -> SimulationDiverged | None:
    """The error for the first recorded state row in ``first..last`` that diverged, else None."""
    rows = states[first : last + 1]
    if rows.size == 0 or np.max(np.abs(rows)) <= threshold:  # NaN fails the comparison
        return None
    for row in range(first, last + 1):
        error = _diverged(plant, states[row], row * dt, threshold, method)
        if error is not None:
            return error
    return None  # pragma: no cover - the block test and the row tests agree


def integrate(
    plant: SerialPlant,
    law: Law,
    y0: Array,
    dt: float,
    n_steps: int,
    *,
    method: str,
    hold_every: int = 0,
    threshold: float = 1e4,
    record: Recorder,
    on_progress: Callable[[int], None] | None = None,
) -> Array:
    """Integrate plant + controller over ``n_steps`` fixed steps of ``dt``; returns the final state.

    Args:
        plant: the plant (:class:`SerialPlant` or :class:`ClosedLoopPlant`).
        law: the control law ``law(t, i, q, v, x) -> (tau, x_dot)``
            (:func:`~hybrid5dof.stage_law.stage_law`); reference row ``i = 2k`` (RK4) or
            ``k`` (Euler) is time ``k·dt``, RK4's odd rows are the half steps.
        y0: initial state ``[y_mech, x]``.
        dt: step [s].
        n_steps: number of steps.
        method: ``"rk4"`` or ``"semi-implicit-euler"``.
        hold_every: 0 for continuous control (the law at every stage); ``m > 0`` to evaluate it every
            ``m`` steps and hold τ (zero-order hold), the controller state then advancing by forward
            Euler at the control instants.
        threshold: divergence bound on |q|, |v| (and tree coordinates).
        record: filled with q, v, q̈, τ at ``t = k·dt``, k = 0..n_steps.
        on_progress: called with the number of completed steps every 250 steps.

    Raises:
        SimulationDiverged: naming the time and the state component.
    """
    if method not in INTEGRATORS:
        raise InvalidInput(f"integrator must be one of {list(INTEGRATORS)}, got {method!r}")
    if type(plant) is SerialPlant and hold_every == 0:
        return _integrate_serial(plant, law, y0, dt, n_steps, method == "rk4", threshold, record, on_progress)
    return _integrate_general(plant, law, y0, dt, n_steps, method == "rk4", hold_every, threshold, record,
                              on_progress)


def _integrate_serial(plant: SerialPlant, law: Law, y0: Array, dt: float, n_steps: int, rk4: bool,
                      threshold: float, record: Recorder, on_progress: Callable[[int], None] | None) -> Array:
    """The lean loop: serial plant, continuous control; views and buffers made once."""
    method = "rk4" if rk4 else "semi-implicit-euler"
    n, ms = plant.n, plant.size
    y = np.array(y0, dtype=float)
    work = np.empty_like(y)
    ks = [np.zeros_like(y) for _ in range(4)]
    k1, k2, k3, k4 = ks

    def views(a: Array) -> tuple[Array, Array, Array, Array]:
        return a[:n], a[n:ms], a[:ms], a[ms:]

    yq, yv, ymech, yx = views(y)
    wq, wv, _, wx = views(work)
    kq, kv, _, kx = zip(*(views(k) for k in ks), strict=True)
    scratch = np.empty(n)
    states, accels, taus = record.states, record.qdd, record.tau
    if states is None:
        raise InvalidInput("integrate needs a Recorder with states rows (split=False)")
    model, data, aba = plant.model, plant.data, pin.aba
    effort = None if plant.plain else plant.applied_effort
    has_states = y.size > ms
    every = 1 if plant.disturbance is not None else CHECK_EVERY
    half, sixth = 0.5 * dt, dt / 6.0
    checked = 0  # state rows 1..checked are known not to have diverged
    reported: SimulationDiverged | None = None  # the divergence this loop found (others are translated)
    k, t = 0, 0.0
    # Diverged states run through numpy for < CHECK_EVERY steps before the check: no warnings then.
    quiet = np.errstate(over="ignore", invalid="ignore") if every > 1 else nullcontext()
    try:
        with quiet:
            for k in range(n_steps + 1):
                t = k * dt
                i = 2 * k if rk4 else k
                tau, x_dot = law(t, i, yq, yv, yx)
                acc = aba(model, data, yq, yv, tau if effort is None else effort(t, yq, yv, tau))
                states[k] = ymech
                taus[k] = tau
                accels[k] = acc
                if k - checked >= every or k == n_steps:
                    error = _first_divergence(plant, states, checked + 1, k, dt, threshold, method)
                    if error is None and k == n_steps:
                        error = _nonfinite_row(plant, record, k, t, method)
                    if error is not None:
                        reported = error
                        raise error
                    checked = k
                if k == n_steps:
                    break
                if not rk4:  # semi-implicit (symplectic) Euler: v (and x) first, then q with the new v
                    acc *= dt
                    yv += acc
                    if has_states:
                        yx += dt * np.asarray(x_dot)
                    np.multiply(yv, dt, out=scratch)
                    yq += scratch
                else:
                    kq[0][:] = yv
                    kv[0][:] = acc
                    if has_states:
                        kx[0][:] = x_dot
                    # stages 2-4 unrolled: the loop is per-stage overhead the budget cannot afford
                    np.multiply(k1, half, out=work)
                    work += y
                    th = t + half
                    tau, x_dot = law(th, i + 1, wq, wv, wx)
                    kq[1][:] = wv
                    kv[1][:] = aba(model, data, wq, wv, tau if effort is None else effort(th, wq, wv, tau))
                    if has_states:
                        kx[1][:] = x_dot
                    np.multiply(k2, half, out=work)
                    work += y
                    tau, x_dot = law(th, i + 1, wq, wv, wx)
                    kq[2][:] = wv
                    kv[2][:] = aba(model, data, wq, wv, tau if effort is None else effort(th, wq, wv, tau))
                    if has_states:
                        kx[2][:] = x_dot
                    np.multiply(k3, dt, out=work)
                    work += y
                    tn = t + dt
                    tau, x_dot = law(tn, i + 2, wq, wv, wx)
                    kq[3][:] = wv
                    kv[3][:] = aba(model, data, wq, wv, tau if effort is None else effort(tn, wq, wv, tau))
                    if has_states:
                        kx[3][:] = x_dot
                    k2 += k3
                    k2 *= 2.0
                    k1 += k2
                    k1 += k4
                    k1 *= sixth
                    y += k1
                if on_progress is not None and (k + 1) % 250 == 0:
                    on_progress(k + 1)
    except Exception as exc:  # e.g. a law's own check on a diverged state: report the divergence
        if exc is reported:
            raise
        # rows before k are recorded; y is the state at t = k·dt while step k is being taken
        error = (_first_divergence(plant, states, checked + 1, k - 1, dt, threshold, method)
                 or _diverged(plant, y, t, threshold, method))
        if error is not None:
            raise error from exc
        raise
    return y


def _integrate_general(plant: SerialPlant, law: Law, y0: Array, dt: float, n_steps: int, rk4: bool,
                       hold_every: int, threshold: float, record: Recorder,
                       on_progress: Callable[[int], None] | None) -> Array:
    """Any plant, continuous or sampled control; divergence checked after every step."""
    method = "rk4" if rk4 else "semi-implicit-euler"
    stride = 2 if rk4 else 1
    ms = plant.size
    y = np.array(y0, dtype=float)
    work = np.empty_like(y)
    k1, k2, k3, k4 = (np.zeros_like(y) for _ in range(4))
    tau = np.zeros(plant.n)
    held_x_next = y[ms:].copy()
    limit2 = threshold * threshold
    half, sixth = 0.5 * dt, dt / 6.0
    rate = plant.rate
    measure = plant.measure
    sampled = hold_every > 0
    period = hold_every * dt
    has_states = y.size > ms

    def stage(t: float, i: int, state: Array, out: Array, control: bool) -> Array:
        mech = state[:ms]
        if control:
            q, v = measure(mech)
            command, x_dot = law(t, i, q, v, state[ms:])
            tau[:] = command  # copied at once: the law may hand out a buffer it reuses
            if has_states:
                out[ms:] = x_dot
        return rate(t, mech, tau, out[:ms])

    for k in range(n_steps + 1):
        t = k * dt
        control = not sampled or k % hold_every == 0
        if sampled and control:
            y[ms:] = held_x_next
        accel = stage(t, stride * k, y, k1, control)
        if sampled:
            if control:
                held_x_next = y[ms:] + period * k1[ms:]
            k1[ms:] = 0.0
        q, v = measure(y[:ms])
        record.q[k], record.v[k], record.qdd[k], record.tau[k] = q, v, accel, tau
        if k == n_steps:
            error = _nonfinite_row(plant, record, k, t, method)
            if error is not None:
                raise error
            break
        continuous = not sampled
        if rk4:
            np.multiply(k1, half, out=work)
            work += y
            stage(t + half, 2 * k + 1, work, k2, continuous)
            np.multiply(k2, half, out=work)
            work += y
            stage(t + half, 2 * k + 1, work, k3, continuous)
            np.multiply(k3, dt, out=work)
            work += y
            stage(t + dt, 2 * k + 2, work, k4, continuous)
            if sampled:
                k2[ms:] = k3[ms:] = k4[ms:] = 0.0
            k2 += k3
            k2 *= 2.0
            k1 += k2
            k1 += k4
            k1 *= sixth
            y += k1
        else:  # semi-implicit (symplectic) Euler: v first, then q with the new v
            n_half = ms // 2
            y[n_half:] += dt * k1[n_half:]
            y[:n_half] += dt * y[n_half:ms]
        mech = y[:ms]
        size2 = float(mech @ mech)
        if not size2 < limit2:
            error = _diverged(plant, y, t + dt, threshold, method)
            if error is not None:  # else a false alarm: the norm exceeds the bound, no component does
                raise error
        if on_progress is not None and (k + 1) % 250 == 0:
            on_progress(k + 1)
    return y
