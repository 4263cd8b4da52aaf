"""The machine's dynamics derived symbolically (sympy) from its modified-DH table.

Symbols: joint coordinates ``q1..q5`` (φ1..φ5), rates ``dq1..dq5``, accelerations ``ddq1..ddq5``
and every entry of :data:`~hybrid5dof.machines.hybrid5dof.compiled.layout.PARAMETER_NAMES` (link
standard parameters, ``L0``, ``L1``, ``g``, armature, the closed loop's ``L3``, ``m_leg``,
``Izz_block``, ``Ia_screw``). The DH angles (α, θ offsets) are exact (π/2, π/4).

* Kinematics: ``T0i`` (Craig's ``RotX(α) TransX(a) RotZ(θ) TransZ(d)``), the tool pose ``T06``.
* Velocities by the outward recursion, expressed in each link frame; their Jacobians in q̇.
* ``M(q)`` from the kinetic energy of the standard parameters
  ``T_i = ½ (m vᵀv + 2 vᵀ(ω × mc) + ωᵀ J ω)`` plus the armature; ``g(q) = ∂V/∂q``,
  ``V = Σ g (m z_i + (R_i mc)_z)``; ``C`` from the Christoffel symbols of ``M``.
* RNEA about the frame origins (the linear-in-parameters form of Craig's recursion): the code
  generator's source for ``τ(q, q̇, q̈)`` and ``h = τ(q, q̇, 0)``.
* The closed-loop machine in φ coordinates: each leg's nut + block (``m_leg``) and screw rotor
  (``Ia_screw``) move with ``X_i = φ1 ∓ (L3/2) tan φ2``, each block turns by ``β_i = −φ2``
  (``Izz_block``), the sliders are massless and the nuts move horizontally (no potential); the
  serial armature of φ1, φ2 is replaced by the screw rotors (SPEC §3).
"""

from __future__ import annotations

import functools
from typing import Any

import sympy as sp

from ..compiled.layout import LINK_FIELDS, PARAMETER_NAMES

__all__ = ["SymbolicModel", "derive"]

_N = 5
_JOINTS = ("prismatic", "revolute", "prismatic", "revolute", "revolute")


class SymbolicModel:
    """Every symbolic quantity of the machine (sympy objects, each derived on first access).

    Attributes:
        q, dq, ddq: joint symbols (5 each). p: parameter symbols by name (``PARAMETER_NAMES``).
        links: ``ⁱ⁻¹T_i`` for i = 1..6 (the 6th: the fixed tool row).
        transforms: ``T0i`` for i = 1..5 and the tool ``T06`` (6 matrices 4×4).
        jacobian_tool: the tool-frame Jacobian (6×5, rows [linear; angular], tool axes); expanded, and
            trig-simplified as ``jacobian_tool_simplified`` (``tool_pose_simplified`` for ``T06``).
        jacobian_base: the same in base axes (6×5).
        M, C, g: serial mass matrix (5×5, armature included), Coriolis matrix (5×5), gravity (5,).
        rnea: τ(q, q̇, q̈) (5,), armature included, no friction.
        M_loop, C_loop, g_loop: the closed-loop machine in φ coordinates.
        loop_extra: ``M_loop − M`` (5×5). nut_positions: (X1, X2) of the parallel pair.
    """

    def __init__(self) -> None:
        self.q = sp.symbols("q1:6", real=True)
        self.dq = sp.symbols("dq1:6", real=True)
        self.ddq = sp.symbols("ddq1:6", real=True)
        self.p = {name: sp.Symbol(name, real=True) for name in PARAMETER_NAMES}
        self.links = _link_transforms(self.q, self.p)

    @functools.cached_property
    def transforms(self) -> tuple[sp.Matrix, ...]:
        out, current = [], sp.eye(4)
        for T in self.links:
            current = (current * T).applyfunc(sp.expand)
            out.append(current)
        return tuple(out)

    @functools.cached_property
    def velocities(self) -> list[tuple[sp.Matrix, sp.Matrix]]:
        return _velocities(self.links, self.dq)

    @functools.cached_property
    def jacobian_tool(self) -> sp.Matrix:
        omega5, vel5 = self.velocities[-1]
        R = self.links[-1][:3, :3].T  # ⁶₅R; the tool origin coincides with frame 5's
        twist = sp.Matrix.vstack(R * vel5, R * omega5)
        return twist.jacobian(sp.Matrix(self.dq)).applyfunc(sp.expand)

    @functools.cached_property
    def jacobian_base(self) -> sp.Matrix:
        R, J = self.transforms[-1][:3, :3], self.jacobian_tool
        return sp.Matrix.vstack(R * J[:3, :], R * J[3:, :]).applyfunc(sp.expand)

    @functools.cached_property
    def tool_pose_simplified(self) -> sp.Matrix:
        """``T06`` trig-simplified (sums of angles combined; about a second): for documents."""
        return self.transforms[-1].applyfunc(sp.trigsimp)

    @functools.cached_property
    def jacobian_tool_simplified(self) -> sp.Matrix:
        """The tool-frame Jacobian trig-simplified: for documents."""
        return self.jacobian_tool.applyfunc(sp.trigsimp)

    @functools.cached_property
    def M(self) -> sp.Matrix:
        return _mass_matrix(self.velocities, self.dq, self.p)

    @functools.cached_property
    def C(self) -> sp.Matrix:
        return _christoffel(self.M, self.q, self.dq)

    @functools.cached_property
    def potential(self) -> Any:
        return _potential(self.transforms, self.p)

    @functools.cached_property
    def g(self) -> sp.Matrix:
        return sp.Matrix([sp.expand(sp.diff(self.potential, qi)) for qi in self.q])

    @functools.cached_property
    def rnea(self) -> sp.Matrix:
        return _rnea(self.links, self.q, self.dq, self.ddq, self.p)

    @functools.cached_property
    def _loop(self) -> tuple[sp.Matrix, tuple[Any, Any]]:
        return _loop_terms(self.q, self.p)

    @property
    def loop_extra(self) -> sp.Matrix:
        return self._loop[0]

    @property
    def nut_positions(self) -> tuple[Any, Any]:
        return self._loop[1]

    @functools.cached_property
    def loop_coriolis_extra(self) -> sp.Matrix:
        return _christoffel(self.loop_extra, self.q, self.dq)

    @property
    def M_loop(self) -> sp.Matrix:
        return self.M + self.loop_extra

    @property
    def C_loop(self) -> sp.Matrix:
        return self.C + self.loop_coriolis_extra

    @property
    def g_loop(self) -> sp.Matrix:
        return self.g  # the nuts and blocks move horizontally


def _dh(alpha: Any, a: Any, theta: Any, d: Any) -> sp.Matrix:
    ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
    return sp.Matrix([
        [ct, -st, 0, a],
        [st * ca, ct * ca, -sa, -sa * d],
        [st * sa, ct * sa, ca, ca * d],
        [0, 0, 0, 1],
    ])


def _geometry(p: dict[str, sp.Symbol]) -> list[tuple[Any, Any, Any, Any]]:
    """SPEC §2's rows (α_{i−1}, a_{i−1}, d_i, θ_i) of hybrid_dh_table, exact, with L0, L1 symbolic."""
    quarter = sp.pi / 4
    return [
        (sp.pi / 2, 0, 0, 0), (sp.pi / 2, 0, 0, 0), (0, 0, p["L0"], sp.pi / 2),
        (0, p["L1"], 0, 0), (quarter, 0, 0, 0), (-quarter, 0, 0, 0),  # the last row: the fixed tool frame
    ]


def _link_transforms(q: tuple[sp.Symbol, ...], p: dict[str, sp.Symbol]) -> list[sp.Matrix]:
    """``ⁱ⁻¹T_i`` for i = 1..6 (the 6th is the fixed tool row)."""
    rows = []
    for i, (alpha, a, d, theta) in enumerate(_geometry(p)):
        if i < _N and _JOINTS[i] == "prismatic":
            d = d + q[i]
        elif i < _N:
            theta = theta + q[i]
        rows.append(_dh(alpha, a, theta, d))
    return rows


def _skew(w: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def _link_parameters(p: dict[str, sp.Symbol], i: int) -> tuple[Any, sp.Matrix, sp.Matrix]:
    m, mx, my, mz, jxx, jxy, jxz, jyy, jyz, jzz = (p[f"{name}{i + 1}"] for name in LINK_FIELDS)
    return m, sp.Matrix([mx, my, mz]), sp.Matrix([[jxx, jxy, jxz], [jxy, jyy, jyz], [jxz, jyz, jzz]])


def _velocities(links: list[sp.Matrix], dq: tuple[sp.Symbol, ...]) -> list[tuple[sp.Matrix, sp.Matrix]]:
    """(ω_i, v_i) of each link frame origin, in frame i (outward recursion)."""
    z = sp.Matrix([0, 0, 1])
    omega, vel = sp.zeros(3, 1), sp.zeros(3, 1)
    out = []
    for i in range(_N):
        R = links[i][:3, :3].T
        P = links[i][:3, 3]
        vel = R * (vel + omega.cross(P))
        omega = R * omega
        if _JOINTS[i] == "revolute":
            omega = omega + dq[i] * z
        else:
            vel = vel + dq[i] * z
        out.append((omega, vel))
    return out


def _rnea(links: list[sp.Matrix], q: Any, dq: Any, ddq: Any, p: dict[str, sp.Symbol]) -> sp.Matrix:
    """Craig's recursion about the frame origins, in the standard parameters (gravity −g z0)."""
    z = sp.Matrix([0, 0, 1])
    omega, omega_dot = sp.zeros(3, 1), sp.zeros(3, 1)
    v_dot = sp.Matrix([0, 0, p["g"]])
    wrenches = []
    for i in range(_N):
        R = links[i][:3, :3].T
        P = links[i][:3, 3]
        v_dot = R * (omega_dot.cross(P) + omega.cross(omega.cross(P)) + v_dot)
        if _JOINTS[i] == "revolute":
            omega_rot = R * omega
            omega = omega_rot + dq[i] * z
            omega_dot = R * omega_dot + omega_rot.cross(dq[i] * z) + ddq[i] * z
        else:
            omega = R * omega
            omega_dot = R * omega_dot
            v_dot = v_dot + 2 * omega.cross(dq[i] * z) + ddq[i] * z
        m, mc, J = _link_parameters(p, i)
        force = m * v_dot + omega_dot.cross(mc) + omega.cross(omega.cross(mc))
        moment = J * omega_dot + omega.cross(J * omega) + mc.cross(v_dot)
        wrenches.append((force, moment))
    tau = [sp.Integer(0)] * _N
    f_next, n_next = sp.zeros(3, 1), sp.zeros(3, 1)
    for i in reversed(range(_N)):
        force, moment = wrenches[i]
        if i + 1 < _N:
            R_next, P_next = links[i + 1][:3, :3], links[i + 1][:3, 3]
            f_out = R_next * f_next
            n_i = moment + R_next * n_next + P_next.cross(f_out)
            f_i = force + f_out
        else:
            f_i, n_i = force, moment
        tau[i] = (n_i if _JOINTS[i] == "revolute" else f_i)[2] + p[f"Ia{i + 1}"] * ddq[i]
        f_next, n_next = f_i, n_i
    return sp.Matrix(tau)


def _mass_matrix(velocities: list[tuple[sp.Matrix, sp.Matrix]], dq: Any, p: dict[str, sp.Symbol]) -> sp.Matrix:
    M = sp.zeros(_N, _N)
    dqv = sp.Matrix(dq)
    for i, (omega, vel) in enumerate(velocities):
        m, mc, J = _link_parameters(p, i)
        Jw, Jv = omega.jacobian(dqv), vel.jacobian(dqv)
        S = _skew(mc)
        M += m * Jv.T * Jv - Jv.T * S * Jw + Jw.T * S * Jv + Jw.T * J * Jw
    for i in range(_N):
        M[i, i] += p[f"Ia{i + 1}"]
    return M.applyfunc(lambda e: sp.expand(e))


def _christoffel(M: sp.Matrix, q: Any, dq: Any) -> sp.Matrix:
    """``C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i``."""
    dM = [M.diff(qi) for qi in q]
    C = sp.zeros(_N, _N)
    for k in range(_N):
        for j in range(_N):
            C[k, j] = sp.expand(sum(sp.Rational(1, 2) * (dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * dq[i]
                                    for i in range(_N)))
    return C


def _potential(transforms: Any, p: dict[str, sp.Symbol]) -> Any:
    V = sp.Integer(0)
    for i in range(_N):
        m, mc, _ = _link_parameters(p, i)
        T = transforms[i]
        V += p["g"] * (m * T[2, 3] + (T[2, :3] * mc)[0])
    return V


def _loop_terms(q: Any, p: dict[str, sp.Symbol]) -> tuple[sp.Matrix, tuple[Any, Any]]:
    """The parallel pair's extra mass matrix in φ (its kinetic energy's Hessian in q̇) and X1, X2."""
    x1 = q[0] - p["L3"] / 2 * sp.tan(q[1])
    x2 = q[0] + p["L3"] / 2 * sp.tan(q[1])
    leg = p["m_leg"] + p["Ia_screw"]  # nut + block translate with X_i, the screw rotor turns with it
    extra = sp.zeros(_N, _N)
    for x in (x1, x2):
        row = sp.Matrix([[sp.diff(x, qi) for qi in q]])
        extra += leg * row.T * row
    extra[1, 1] += 2 * p["Izz_block"]  # each block turns with β_i = −φ2
    # the closed loop's motors drive the screws: no armature on φ1, φ2 there
    extra[0, 0] -= p["Ia1"]
    extra[1, 1] -= p["Ia2"]
    return extra, (x1, x2)


@functools.lru_cache(maxsize=1)
def derive() -> SymbolicModel:
    """The machine's symbolic model (one per process; each quantity derived on first use)."""
    return SymbolicModel()
