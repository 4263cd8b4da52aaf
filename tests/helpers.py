"""Test-side helpers written from SPEC or from scratch, independent of the package code under test."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

import hybrid5dof

Rate = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
TimeRate = Callable[[float, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


def screw_jacobian(phi2: float, L3: float) -> np.ndarray:
    """∂X/∂φ of SPEC §4, written out here: X_i = φ1 ∓ (L3/2) tan φ2."""
    k = L3 / (2 * math.cos(phi2) ** 2)
    return np.array([[1.0, -k], [1.0, k]])


def clip_phi2(q: np.ndarray, bound: float = 0.9) -> np.ndarray:
    """A copy of ``q`` with φ2 clipped to ±bound [rad] (inside the ±53° limits)."""
    q = q.copy()
    q[1] = float(np.clip(q[1], -bound, bound))
    return q


def rk4_step(rate: Rate, q: np.ndarray, v: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One classical RK4 step of q̇ = rate(q, v)[0], v̇ = rate(q, v)[1]."""
    return rk4_step_t(lambda _t, x, y: rate(x, y), 0.0, q, v, dt)


def rk4_step_t(rate: TimeRate, t: float, q: np.ndarray, v: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One classical RK4 step from time ``t`` of q̇ = rate(t, q, v)[0], v̇ = rate(t, q, v)[1]."""
    k1 = rate(t, q, v)
    k2 = rate(t + dt / 2, q + dt / 2 * k1[0], v + dt / 2 * k1[1])
    k3 = rate(t + dt / 2, q + dt / 2 * k2[0], v + dt / 2 * k2[1])
    k4 = rate(t + dt, q + dt * k3[0], v + dt * k3[1])
    return (q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
            v + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]))


def one_joint_robot(rotor_inertia: float) -> hybrid5dof.Robot:
    """A disc on a vertical revolute joint: no gravity torque, inertia 0.005 kg·m², rotor ``rotor_inertia``."""
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j")
    model.appendBodyToJoint(joint, pin.Inertia(1.0, np.zeros(3), np.diag([0.003, 0.003, 0.005])), pin.SE3.Identity())
    model.addFrame(pin.Frame("tool", joint, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    model.armature = np.array([rotor_inertia])
    return hybrid5dof.Robot(model, "tool")


#: The ways an output file path can be unwritable (keys of :func:`bad_output_paths`).
BAD_OUTPUT_CASES = ("missing parent", "parent is a file", "path is a directory")


def bad_output_paths(tmp_path: Path, suffix: str) -> dict[str, tuple[Path, str]]:
    """Per :data:`BAD_OUTPUT_CASES`: an unwritable file path under ``tmp_path`` and the words its error names."""
    blocker = tmp_path / "a_file"
    blocker.write_text("in the way")
    (tmp_path / f"a_dir{suffix}").mkdir()  # a directory with the file's name
    return {
        "missing parent": (tmp_path / "missing" / f"out{suffix}", "does not exist"),
        "parent is a file": (blocker / f"out{suffix}", "is not a directory"),
        "path is a directory": (tmp_path / f"a_dir{suffix}", "is a directory"),
    }


def assert_no_jump(traj: Any, dt: float = 2e-3) -> None:
    """No jump in q: each large step between ``dt`` samples shrinks when its interval is bisected.

    A fast but continuous swing (φ4 near the pole) gives a small step after 30 bisections (the half
    with the larger step is kept each time); a jump stays the same size however fine the sampling.
    """
    t = traj.times(dt)
    q = traj.joint(t).q
    for i in np.flatnonzero(np.abs(np.diff(q, axis=0)).max(axis=1) > 0.05)[:4]:
        a, b = t[i], t[i + 1]
        first = np.abs(q[i + 1] - q[i]).max()
        for _ in range(30):
            qa, qm, qb = traj.joint(np.array([a, 0.5 * (a + b), b])).q
            a, b = (a, 0.5 * (a + b)) if np.abs(qm - qa).max() >= np.abs(qb - qm).max() else (0.5 * (a + b), b)
        step = np.abs(np.diff(traj.joint(np.array([a, b])).q, axis=0)).max()
        assert step < 0.1 * first, f"q jumps by {step:.3g} near t = {a:.9g} s"

