"""Kinematics of the parallel pair's two closed loops, in closed form (SPEC §4).

The whole machine is modelled as a Pinocchio tree (``hybrid5dof.robot.build_full_model``)
whose 11 joints are, in the order of ``q_tree`` (each one coordinate, nq = nv = 11)::

    X1, beta1, s1, X2, beta2, s2, phi1, phi2, phi3, phi4, phi5

Leg i is nut (prismatic X_i along −y0) → block (revolute beta_i about +z0) → slider
(prismatic s_i along the block's ±x axis). The loops close when, with t = tan φ2,

    X_i = φ1 ∓ (L3/2) t,   beta_i = −φ2,   s_i = L3 / (2 cos φ2)     (− for leg 1, + for leg 2)

These are the loop's geometry, so this module is the only place that states them; the
independent check is the marker-frame residual in :mod:`hybrid5dof.closed_loop`.

Two velocity maps are provided:

* ``G(q)`` (11×5) from serial rates: ``v_tree = G(q) q̇`` with ``q = [φ1..φ5]`` (SPEC §2);
* ``S(q)`` (11×5) from actuator rates: ``v_tree = S(q) u̇`` with ``u = [X1, X2, φ3, φ4, φ5]``,
  ``S = G · blockdiag((∂X/∂φ)⁻¹, I3)``.

Their acceleration bias terms ``Ġ q̇`` and ``Ṡ u̇`` complete ``a_tree``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._checks import as_batch, as_finite_float, as_vector
from ...constrained import ClosureMap
from ...errors import JointLimitViolation, SingularConfiguration
from ._resolve import resolve_params
from .parallel import SINGULAR_PHI2, equivalent_joints, nut_positions
from .params import JOINT_NAMES, Params

__all__ = [
    "ACTUATED_INDEX",
    "ACTUATED_JOINTS",
    "PASSIVE_JOINTS",
    "SERIAL_INDEX",
    "TREE_JOINTS",
    "HybridClosureMap",
    "actuator_configuration",
    "actuator_rates",
    "actuator_velocity_bias",
    "actuator_velocity_map",
    "check_not_singular",
    "check_serial_limits",
    "serial_efforts",
    "serial_tree_motion",
    "serial_velocity_bias",
    "serial_velocity_map",
    "serial_velocity_map_rate",
    "state_and_velocity_map",
    "tree_configuration",
    "tree_state",
]

Array = NDArray[np.float64]

#: Joints of the whole-machine tree, in the order of ``q_tree`` / ``v_tree``.
TREE_JOINTS = ("X1", "beta1", "s1", "X2", "beta2", "s2", "phi1", "phi2", "phi3", "phi4", "phi5")
#: Motor-driven joints, in the order of the effort vector ``[F1, F2, τ3, τ4, τ5]``.
ACTUATED_JOINTS = ("X1", "X2", "phi3", "phi4", "phi5")
#: Joints that carry no effort (the loop's passive joints).
PASSIVE_JOINTS = ("beta1", "s1", "beta2", "s2", "phi1", "phi2")

_IDX = {name: i for i, name in enumerate(TREE_JOINTS)}
#: Column of ``B`` (11×5) = the tree index of each actuated joint.
ACTUATED_INDEX = tuple(_IDX[n] for n in ACTUATED_JOINTS)
#: Tree index of each serial coordinate φ1..φ5 (the machine's independent coordinates).
SERIAL_INDEX = tuple(_IDX[n] for n in JOINT_NAMES)


def check_serial_limits(q: Array, params: Params) -> None:
    """Raise :class:`JointLimitViolation` if serial ``q`` (N, 5) leaves the joint or screw ranges.

    φ4, φ5 are unlimited; the screw strokes are checked on X1, X2 computed from φ1, φ2.
    """
    lower, upper = params.limit_arrays
    x_min, x_max = params.screw_stroke
    if q.shape[0] == 1:  # one state (the dynamics hot path): plain floats are ~10× faster here
        row = q[0].tolist()
        offset_1 = 0.5 * params.L3 * math.tan(row[1])
        if (
            all(lo <= x <= hi for lo, x, hi in zip(lower.tolist(), row, upper.tolist(), strict=True))
            and x_min <= row[0] - offset_1 and row[0] + offset_1 <= x_max
        ):
            return
    else:
        offset = 0.5 * params.L3 * np.tan(q[:, 1])
        if (
            np.all(q >= lower) and np.all(q <= upper)
            and np.all(q[:, 0] - offset >= x_min) and np.all(q[:, 0] + offset <= x_max)
        ):
            return  # the common case, without building any message
    for j in range(5):
        column = q[:, j]
        bad = np.flatnonzero((column < lower[j]) | (column > upper[j]))
        if bad.size:
            unit = "m" if j in (0, 2) else "rad"
            raise JointLimitViolation(
                f"{JOINT_NAMES[j]} = {float(column[bad[0]])!r} {unit} (sample {bad[0]}) is outside its range "
                f"[{lower[j]:.6g}, {upper[j]:.6g}] {unit}; pass check_limits=False to allow it"
            )
    x1, x2 = nut_positions(q[:, 0], q[:, 1], params.L3)
    _check_stroke(np.stack([x1, x2], axis=1), params)


def check_not_singular(q: Array) -> None:
    """Raise :class:`SingularConfiguration` if some serial ``q`` (N, 5) has ``|φ2| ≥ 89.9°``.

    The closed-loop stack's one singularity rule (:meth:`HybridClosureMap.check_singular`,
    :class:`~.loop_serial.SerialLoopDynamics` and the closed-loop robot all call it).

    There the nut positions ``φ1 ∓ (L3/2) tan φ2`` and the slides ``L3 / (2 cos φ2)`` diverge, so
    no loop-closed tree state exists (checked also when joint limits are not).
    """
    if q.shape[0] == 1 and abs(float(q[0, 1])) < SINGULAR_PHI2:  # one state (the dynamics hot path)
        return
    phi2 = q[:, 1]
    bad = np.flatnonzero(~(np.abs(phi2) < SINGULAR_PHI2))
    if bad.size:
        raise SingularConfiguration(
            f"phi2 = {float(phi2[bad[0]])!r} rad (sample {bad[0]}) is at or beyond the parallel pair's "
            f"singularity |phi2| ≥ {SINGULAR_PHI2:.6g} rad (89.9°): the nut positions φ1 ∓ (L3/2) tan φ2 diverge"
        )


def _check_stroke(x: Array, params: Params) -> None:
    x_min, x_max = params.screw_stroke
    for leg in (0, 1):
        bad = np.flatnonzero((x[:, leg] < x_min) | (x[:, leg] > x_max))
        if bad.size:
            raise JointLimitViolation(
                f"X{leg + 1} = {float(x[bad[0], leg])!r} m (sample {bad[0]}) is outside the screw stroke "
                f"[{x_min:.6g}, {x_max:.6g}] m; pass check_limits=False to allow it"
            )


def _tree_from_serial(q: Array, params: Params) -> Array:
    """Vectorised core: serial (N, 5) → tree (N, 11), no checks."""
    phi1, phi2 = q[:, 0], q[:, 1]
    x1, x2 = nut_positions(phi1, phi2, params.L3)
    slide = 0.5 * params.L3 / np.cos(phi2)
    out = np.empty((q.shape[0], 11))
    out[:, _IDX["X1"]], out[:, _IDX["X2"]] = x1, x2
    out[:, _IDX["beta1"]] = out[:, _IDX["beta2"]] = -phi2
    out[:, _IDX["s1"]] = out[:, _IDX["s2"]] = slide
    out[:, 6:] = q
    return out


def tree_configuration(q_serial: Any, params: Params | None = None, *, check_limits: bool = True) -> Array:
    """Whole-machine tree configuration with both loops closed.

    Args:
        q_serial: serial configuration ``[φ1, φ2, φ3, φ4, φ5]`` (m, rad, m, rad, rad),
            shape (5,) or (N, 5).
        params: parameter set (only L3 and the limits are used); reference when ``None``.
        check_limits: refuse configurations outside the joint limits or screw strokes.

    Returns:
        ``q_tree`` in the order of :data:`TREE_JOINTS`, shape (11,) or (N, 11).

    Raises:
        InvalidInput: wrong shape, NaN or inf.
        JointLimitViolation: out of range (unless ``check_limits=False``).
        SingularConfiguration: ``|φ2| ≥ 89.9°`` (also with ``check_limits=False``).
    """
    p = resolve_params(params)
    q, batched = as_batch(q_serial, 5, "q_serial")
    check_not_singular(q)
    if check_limits:
        check_serial_limits(q, p)
    out = _tree_from_serial(q, p)
    return out if batched else out[0]


#: ``G`` with the φ2-independent entries filled in (rows in the order of TREE_JOINTS).
_G_TEMPLATE = np.zeros((11, 5))
_G_TEMPLATE[[_IDX["X1"], _IDX["X2"], _IDX["phi1"]], 0] = 1.0
_G_TEMPLATE[[_IDX["beta1"], _IDX["beta2"]], 1] = -1.0
_G_TEMPLATE[6:, :] = np.eye(5)


def serial_velocity_map(q: Array, params: Params) -> Array:
    """``G(q)`` (11×5) with ``v_tree = G q̇`` for serial rates q̇ (units of each row/column).

    Column φ2 holds ∂/∂φ2 of the loop closure: X_i ∓ (L3/2) sec²φ2, β_i −1, s_i (L3/2) sec φ2 tan φ2.
    """
    half = 0.5 * params.L3
    c = math.cos(q[1])
    dx = half / (c * c)  # d/dφ2 of (L3/2) tan φ2
    ds = half * math.tan(q[1]) / c  # d/dφ2 of (L3/2) sec φ2
    G = _G_TEMPLATE.copy()
    G[_IDX["X1"], 1], G[_IDX["X2"], 1] = -dx, dx
    G[_IDX["s1"], 1] = G[_IDX["s2"], 1] = ds
    return G


def serial_velocity_map_rate(q: Array, v: Array, params: Params) -> Array:
    """``Ġ(q, q̇)`` (11×5) = (∂G/∂φ2)·φ̇2: only the φ2 column of the leg rows is non-zero.

    ``Ġ q̇`` equals :func:`serial_velocity_bias`.
    """
    half = 0.5 * params.L3
    c, t = math.cos(q[1]), math.tan(q[1])
    rate = np.zeros((11, 5))
    dx_dot = half * 2.0 * t / (c * c) * v[1]  # d/dt of (L3/2) sec²φ2
    rate[_IDX["X1"], 1], rate[_IDX["X2"], 1] = -dx_dot, dx_dot
    rate[_IDX["s1"], 1] = rate[_IDX["s2"], 1] = half * (t * t / c + 1.0 / c**3) * v[1]
    return rate


def serial_velocity_bias(q: Array, v: Array, params: Params) -> Array:
    """``Ġ(q, q̇) q̇`` (11,): the part of ``a_tree`` not proportional to q̈ [m/s², rad/s²]."""
    half = 0.5 * params.L3
    c, t = math.cos(q[1]), math.tan(q[1])
    w2 = v[1] * v[1]
    bias = np.zeros(11)
    # d²/dt² of (L3/2) tan φ2 beyond q̈ is (L3/2)·2 sec²φ2 tan φ2 φ̇2²;
    # of (L3/2) sec φ2 it is (L3/2)(sec φ2 tan²φ2 + sec³φ2) φ̇2².
    bias[_IDX["X1"]] = -half * 2.0 * t / (c * c) * w2
    bias[_IDX["X2"]] = -bias[_IDX["X1"]]
    bias[_IDX["s1"]] = bias[_IDX["s2"]] = half * (t * t / c + 1.0 / c**3) * w2
    return bias


def _serial_from_actuator_rates(q: Array, params: Params) -> Array:
    """``D(q)`` (5×5) with ``q̇ = D u̇``: blockdiag((∂X/∂φ)⁻¹, I3)."""
    c2 = math.cos(q[1]) ** 2
    D = np.eye(5)
    D[:2, :2] = [[0.5, 0.5], [-c2 / params.L3, c2 / params.L3]]
    return D


def actuator_velocity_map(q: Array, params: Params) -> Array:
    """``S(q)`` (11×5) with ``v_tree = S u̇``, ``u = [X1, X2, φ3, φ4, φ5]``, at serial ``q``."""
    return serial_velocity_map(q, params) @ _serial_from_actuator_rates(q, params)


def actuator_rates(q: Array, v: Array, params: Params) -> Array:
    """``u̇ = [Ẋ1, Ẋ2, φ̇3, φ̇4, φ̇5]`` (5,) from serial ``q`` and ``q̇`` [m/s, rad/s]."""
    x_dot = serial_velocity_map(q, params)[[_IDX["X1"], _IDX["X2"]], :2] @ v[:2]
    return np.concatenate([x_dot, v[2:]])


def actuator_velocity_bias(q: Array, u_dot: Array, params: Params) -> Array:
    """``Ṡ u̇`` (11,) so that ``a_tree = S ü + Ṡ u̇``, at serial ``q`` and actuator rates ``u̇``."""
    D = _serial_from_actuator_rates(q, params)
    v = D @ u_dot
    # Ḋ: only d/dt(∓cos²φ2 / L3) = ±2 cos φ2 sin φ2 φ̇2 / L3 is non-zero.
    rate = 2.0 * math.cos(q[1]) * math.sin(q[1]) * v[1] / params.L3
    serial_bias = np.zeros(5)
    serial_bias[1] = rate * (u_dot[0] - u_dot[1])
    return serial_velocity_map(q, params) @ serial_bias + serial_velocity_bias(q, v, params)


def tree_state(
    q: Any, v: Any, a: Any, params: Params | None = None, *, check_limits: bool = True
) -> tuple[Array, Array, Array]:
    """Tree configuration, velocity and acceleration of a serial-model motion (SPEC §2).

    Args:
        q: serial configuration (5,) [m, rad, m, rad, rad].
        v: serial velocity q̇ (5,).
        a: serial acceleration q̈ (5,).
        params: parameter set; reference when ``None``.
        check_limits: refuse ``q`` outside the joint limits or screw strokes.

    Returns:
        ``(q_tree, v_tree, a_tree)``, each shape (11,), order :data:`TREE_JOINTS`.

    Raises:
        InvalidInput: wrong shape, NaN or inf.
        JointLimitViolation: out of range (unless ``check_limits=False``).
        SingularConfiguration: ``|φ2| ≥ 89.9°`` (also with ``check_limits=False``).
    """
    p = resolve_params(params)
    q = as_vector(q, 5, "q")
    v = as_vector(v, 5, "v")
    a = as_vector(a, 5, "a")
    check_not_singular(q[None, :])
    if check_limits:
        check_serial_limits(q[None, :], p)
    G = serial_velocity_map(q, p)
    return _tree_from_serial(q[None, :], p)[0], G @ v, G @ a + serial_velocity_bias(q, v, p)


def state_and_velocity_map(q: Array, v: Array, a: Array, params: Params) -> tuple[Array, Array, Array, Array]:
    """Unchecked fused form for hot paths: ``(q_tree, v_tree, a_tree, S)`` of a serial motion."""
    G = serial_velocity_map(q, params)
    q_tree, v_tree, a_tree = serial_tree_motion(q, v, a, params)
    return q_tree, v_tree, a_tree, G @ _serial_from_actuator_rates(q, params)


def serial_tree_motion(q: Array, v: Array, a: Array, params: Params) -> tuple[Array, Array, Array]:
    """Unchecked scalar form of :func:`tree_state` for hot paths: ``(q_tree, G q̇, G q̈ + Ġ q̇)``."""
    half = 0.5 * params.L3
    qs, vs, acc = q.tolist(), v.tolist(), a.tolist()
    c, t = math.cos(qs[1]), math.tan(qs[1])
    offset, slide = half * t, half / c
    dx, ds = half / (c * c), half * t / c  # the φ2 column of G (see serial_velocity_map)
    w2 = vs[1] * vs[1]
    bias_x, bias_s = half * 2.0 * t / (c * c) * w2, half * (t * t / c + 1.0 / c**3) * w2  # serial_velocity_bias
    x_rate, s_rate = dx * vs[1], ds * vs[1]
    x_acc, s_acc = dx * acc[1] + bias_x, ds * acc[1] + bias_s
    q_tree = np.array([qs[0] - offset, -qs[1], slide, qs[0] + offset, -qs[1], slide, *qs])
    v_tree = np.array([vs[0] - x_rate, -vs[1], s_rate, vs[0] + x_rate, -vs[1], s_rate, *vs])
    a_tree = np.array([acc[0] - x_acc, -acc[1], s_acc, acc[0] + x_acc, -acc[1], s_acc, *acc])
    return q_tree, v_tree, a_tree


def serial_efforts(q: Array, tau_tree: Array, params: Params) -> Array:
    """Unchecked scalar form of ``G(q)ᵀ τ_tree`` (5,): tree efforts (11,) as serial-joint efforts."""
    half = 0.5 * params.L3
    c, t = math.cos(float(q[1])), math.tan(float(q[1]))
    dx, ds = half / (c * c), half * t / c
    f = tau_tree.tolist()
    return np.array([
        f[0] + f[3] + f[6],
        dx * (f[3] - f[0]) - f[1] - f[4] + ds * (f[2] + f[5]) + f[7],
        f[8], f[9], f[10],
    ])


def actuator_configuration(
    x1: Any, x2: Any, phi3: Any, phi4: Any, phi5: Any, params: Params | None = None, *, check_limits: bool = True
) -> Array:
    """Serial configuration ``[φ1..φ5]`` (5,) from the actuator positions (checked)."""
    p = resolve_params(params)
    values = [as_finite_float(x, name) for x, name in zip((x1, x2, phi3, phi4, phi5), ACTUATED_JOINTS, strict=True)]
    if check_limits:
        _check_stroke(np.array([[values[0], values[1]]]), p)
    phi1, phi2 = equivalent_joints(values[0], values[1], p.L3)
    q = np.array([phi1, phi2, *values[2:]], dtype=float)
    if check_limits:
        check_serial_limits(q[None, :], p)
    return q


class HybridClosureMap(ClosureMap):
    """The machine's independent coordinates φ1..φ5 for :mod:`hybrid5dof.constrained`, in closed form.

    Its singularity rule is :func:`check_not_singular` (``|φ2| ≥`` :data:`~.parallel.SINGULAR_PHI2`).

    Args:
        params: the parameter set (L3).
    """

    n = 5
    names = JOINT_NAMES
    independent = SERIAL_INDEX

    def __init__(self, params: Params) -> None:
        self.params = params

    def check_singular(self, q: Array) -> None:
        """Raise :class:`SingularConfiguration` if ``|φ2| ≥ 89.9°``."""
        check_not_singular(q[None, :])

    def tree_configuration(self, q: Array) -> Array:
        """``q_tree`` (11,), closed form (SPEC §4)."""
        return serial_tree_motion(q, q, q, self.params)[0]

    def velocity_map(self, q: Array) -> Array:
        """``G`` (11×5), closed form."""
        return serial_velocity_map(q, self.params)

    def velocity_bias(self, q: Array, v: Array) -> Array:
        """``Ġ q̇`` (11,), closed form."""
        return serial_velocity_bias(q, v, self.params)

    def tree_motion(self, q: Array, v: Array, a: Array) -> tuple[Array, Array, Array]:
        """``(q_tree, G q̇, G q̈ + Ġ q̇)``, closed form in one pass."""
        return serial_tree_motion(q, v, a, self.params)
