"""The report's DC-motor position loop (SPEC §6): motor, PID with filtered derivative, prefilter.

Motor (armature-controlled, SI)::

    J ω̇ = Km i − b ω − T_load,   La di/dt = V − Ra i − Kb ω,   θ̇ = ω
    θ/V = Km / (s [(J s + b)(La s + Ra) + Km Kb])

Controller, parallel form with filtered derivative, on ``e = r_f − θ``::

    V = (P + I/s + D·N/(1 + N/s)) e,    r_f = 25/(s + 25) r   (prefilter, optional)

realised with an integrator ``x_I`` (ẋ_I = e) and a derivative filter ``x_D``
(ẋ_D = N (e − x_D), derivative term ``D N (e − x_D)``). The closed loop is linear and
time-invariant, and the scenario's inputs (reference and load steps) are piecewise constant,
so :func:`pid_step_scenario` propagates it *exactly* with the matrix exponential of each
step (zero-order hold is exact for steps); that is stable for any step size despite the
derivative-filter pole at −11197 rad/s, which no explicit integrator would tolerate at 1 ms.

The loop poles (without prefilter) are −11197, −37.2 ± 79.8j, −25.4 and −9.39 rad/s. The
prefilter's pole at −25 rad/s lies outside the feedback loop: it is a pole of the reference
response only (it does not change the load response). The PID puts zeros at −20.6 and
−9.34 rad/s into the reference response; the second almost cancels the pole −9.39, the first,
faster than the dominant poles, causes the 41 % overshoot of the bare loop, and the prefilter
pole at −25 rad/s largely offsets it (0.2 % overshoot).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import as_finite_float
from ..errors import InvalidInput
from .base import as_flag
from .step_metrics import StepResponse

__all__ = [
    "REPORT_MOTOR",
    "REPORT_PID",
    "DCMotor",
    "PIDGains",
    "StepResponse",
    "closed_loop_poles",
    "closed_loop_state_space",
    "pid_step_scenario",
    "plant_state_space",
]

Array = np.ndarray


def _positive(value: float, name: str) -> float:
    number = as_finite_float(value, name)
    if number <= 0.0:
        raise InvalidInput(f"{name} must be finite and > 0, got {value!r}")
    return number


@dataclass(frozen=True)
class DCMotor:
    """Armature-controlled DC motor (SPEC §6 values by default).

    Attributes:
        J: rotor inertia [kg·m²].
        b: viscous friction [N·m·s/rad].
        Km: torque constant [N·m/A].
        Kb: back-EMF constant [V·s/rad].
        Ra: armature resistance [Ω].
        La: armature inductance [H].
    """

    J: float = 0.01
    b: float = 0.1
    Km: float = 0.01
    Kb: float = 0.01
    Ra: float = 1.0
    La: float = 0.01

    def __post_init__(self) -> None:
        for name in ("J", "b", "Km", "Kb", "Ra", "La"):
            _positive(getattr(self, name), f"DCMotor.{name}")

    def transfer_function(self) -> tuple[Array, Array]:
        """θ/V as ``(numerator, denominator)`` polynomial coefficients (highest power first)."""
        quadratic = np.polyadd(np.polymul([self.J, self.b], [self.La, self.Ra]), [self.Km * self.Kb])
        return np.array([self.Km]), np.polymul(quadratic, [1.0, 0.0])


@dataclass(frozen=True)
class PIDGains:
    """Parallel PID with filtered derivative ``P + I/s + D·N/(1 + N/s)`` and a prefilter.

    Attributes:
        P: proportional gain [V/rad].
        I: integral gain [V/(rad·s)].
        D: derivative gain [V·s/rad].
        N: derivative filter coefficient [rad/s].
        prefilter_pole: pole ``a`` of the reference prefilter ``a/(s + a)`` [rad/s].
    """

    P: float = 2873.62283256097
    I: float = 18485.7039211383
    D: float = 95.6806561043878
    N: float = 11196.5093281835
    prefilter_pole: float = 25.0

    def __post_init__(self) -> None:
        for name in ("P", "I", "D", "N", "prefilter_pole"):
            _positive(getattr(self, name), f"PIDGains.{name}")


#: The report's motor and PID (SPEC §6).
REPORT_MOTOR = DCMotor()
REPORT_PID = PIDGains()


def plant_state_space(motor: DCMotor = REPORT_MOTOR) -> tuple[Array, Array, Array]:
    """Motor state space: states ``[θ, ω, i]``, inputs ``[V, T_load]``.

    Returns:
        ``(A (3, 3), B (3, 2), C (1, 3))`` with output θ.
    """
    m = motor
    A = np.array([[0.0, 1.0, 0.0], [0.0, -m.b / m.J, m.Km / m.J], [0.0, -m.Kb / m.La, -m.Ra / m.La]])
    B = np.array([[0.0, 0.0], [0.0, -1.0 / m.J], [1.0 / m.La, 0.0]])
    C = np.array([[1.0, 0.0, 0.0]])
    return A, B, C


def closed_loop_state_space(
    motor: DCMotor = REPORT_MOTOR, pid: PIDGains = REPORT_PID, prefilter: bool = True
) -> tuple[Array, Array, Array, Array]:
    """Closed loop: states ``[θ, ω, i, x_I, x_D]`` (+ ``r_f`` with prefilter), inputs ``[r, T_load]``.

    Returns:
        ``(A, B, C, D)`` with outputs ``[θ, V]`` (angle [rad], motor voltage [V]).
    """
    Ap, Bp, _ = plant_state_space(motor)
    n = 6 if prefilter else 5
    A = np.zeros((n, n))
    B = np.zeros((n, 2))
    C = np.zeros((2, n))
    D = np.zeros((2, 2))
    # e = e_theta·x + e_r·r, written as a row over the states plus a reference coefficient.
    e_row = np.zeros(n)
    e_row[0] = -1.0
    e_r = 0.0
    if prefilter:
        e_row[5] = 1.0
        A[5, 5] = -pid.prefilter_pole
        B[5, 0] = pid.prefilter_pole
    else:
        e_r = 1.0
    dn = pid.D * pid.N
    v_row = (pid.P + dn) * e_row
    v_row[3] += pid.I
    v_row[4] -= dn
    v_r = (pid.P + dn) * e_r
    A[:3, :3] = Ap
    A[:3, :] += np.outer(Bp[:, 0], v_row)
    B[:3, 0] = Bp[:, 0] * v_r
    B[:3, 1] = Bp[:, 1]
    A[3, :] = e_row
    B[3, 0] = e_r
    A[4, :] = pid.N * e_row
    A[4, 4] -= pid.N
    B[4, 0] = pid.N * e_r
    C[0, 0] = 1.0
    C[1, :] = v_row
    D[1, 0] = v_r
    return A, B, C, D


def closed_loop_poles(motor: DCMotor = REPORT_MOTOR, pid: PIDGains = REPORT_PID) -> Array:
    """Poles of the feedback loop (prefilter excluded) [rad/s], sorted by real part, shape (5,)."""
    A, _, _, _ = closed_loop_state_space(motor, pid, prefilter=False)
    poles = np.linalg.eigvals(A)
    return poles[np.lexsort((poles.imag, poles.real))]


def _step_propagator(A: Array, B: Array, h: float) -> tuple[Array, Array]:
    """Exact zero-order-hold map ``x⁺ = Φ x + Γ u`` over a step ``h`` (expm of the augmented matrix)."""
    import scipy.linalg  # here, not at import: ``import hybrid5dof`` loads this module via simulate

    n, m = B.shape
    augmented = np.zeros((n + m, n + m))
    augmented[:n, :n] = A
    augmented[:n, n:] = B
    exponential = scipy.linalg.expm(augmented * h)
    return exponential[:n, :n], exponential[:n, n:]


def pid_step_scenario(
    t_end: float = 10.0,
    load_step_time: float = 5.0,
    load_torque: float = 1.0,
    prefilter: bool = True,
    *,
    reference: float = 1.0,
    dt: float = 1e-3,
    motor: DCMotor = REPORT_MOTOR,
    pid: PIDGains = REPORT_PID,
) -> StepResponse:
    """The report's Fig. 16 scenario: a reference step at t = 0, a load-torque step later.

    Args:
        t_end: end time [s], > 0.
        load_step_time: time of the load step [s], in (0, t_end).
        load_torque: load torque opposing the motor [N·m] (finite, may be 0).
        prefilter: filter the reference by ``a/(s + a)``.
        reference: reference step height [rad], finite and ≠ 0.
        dt: output sample spacing [s] (the propagation is exact at every sample; the grid is
            adjusted so that the load step falls on a sample).

    Returns:
        A :class:`StepResponse` (time, reference, angle, voltage, load and its metrics).

    Raises:
        InvalidInput: a time or amplitude is non-finite or out of range; ``motor``, ``pid`` or
            ``prefilter`` of the wrong type.
    """
    if not isinstance(motor, DCMotor):
        raise InvalidInput(f"motor must be a DCMotor, got {type(motor).__name__} {motor!r:.60}")
    if not isinstance(pid, PIDGains):
        raise InvalidInput(f"pid must be a PIDGains, got {type(pid).__name__} {pid!r:.60}")
    prefilter = as_flag(prefilter, "prefilter")
    t_end = _positive(t_end, "t_end")
    t_load = as_finite_float(load_step_time, "load_step_time")
    if not 0.0 < t_load < t_end:
        raise InvalidInput(f"load_step_time must lie in (0, t_end = {t_end}) s, got {load_step_time!r}")
    load = as_finite_float(load_torque, "load_torque")
    r0 = as_finite_float(reference, "reference")
    if r0 == 0.0:
        raise InvalidInput("reference step height must be ≠ 0 rad (metrics are relative to it), got 0.0")
    dt = _positive(dt, "dt")
    A, B, C, D = closed_loop_state_space(motor, pid, prefilter)
    segments = [(0.0, t_load, np.array([r0, 0.0])), (t_load, t_end, np.array([r0, load]))]
    times: list[Array] = [np.zeros(1)]
    states: list[Array] = [np.zeros((1, A.shape[0]))]
    inputs: list[Array] = [segments[0][2][None, :]]
    x = np.zeros(A.shape[0])
    for start, stop, u in segments:
        steps = max(1, math.ceil((stop - start) / dt - 1e-9))
        h = (stop - start) / steps
        Phi, Gamma = _step_propagator(A, B, h)
        drive = Gamma @ u
        block = np.empty((steps, x.size))
        for k in range(steps):
            x = Phi @ x + drive
            block[k] = x
        times.append(start + h * np.arange(1, steps + 1))
        states.append(block)
        inputs.append(np.tile(u, (steps, 1)))
    time = np.concatenate(times)
    X = np.vstack(states)
    U = np.vstack(inputs)
    # The input is right-continuous: the sample at t_load already carries the load.
    U[time >= t_load, 1] = load
    Y = X @ C.T + U @ D.T
    return StepResponse(
        time=time,
        reference=U[:, 0].copy(),
        angle=Y[:, 0].copy(),
        voltage=Y[:, 1].copy(),
        load=U[:, 1].copy(),
        step_height=r0,
        load_step_time=t_load,
        poles=closed_loop_poles(motor, pid),
    )
