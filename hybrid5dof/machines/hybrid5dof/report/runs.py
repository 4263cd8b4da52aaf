"""Report Figs. 16 and 19 from the toolkit's own simulations, and the check of the report's PID claim.

* Fig. 16: the DC-motor PID step with the 1 N·m load step (:func:`hybrid5dof.control.pid_step_scenario`).
* The report concludes (after Fig. 16) that "since all motors are the same, this controller is
  enough for the robot": :func:`joint_pid_saddle` runs that joint PID on the whole robot along the
  saddle (motor rotors on the plant, gear ratios of :class:`~hybrid5dof.control.IndependentJointPID`).
* Fig. 19: computed torque (Kp = 25, Kd = 10) started off the path by :data:`FIG19_OFFSET`, so the
  convergence shows; with v(0) on the reference the error of each joint follows ``e0 (1 + 5t) e^{−5t}``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .._resolve import resolve_params
from ..params import Params
from ._axes import figure

__all__ = [
    "FIG19_OFFSET", "computed_torque_offset", "joint_pid_saddle", "plot_convergence", "plot_pid_claim",
    "settle_time_2pct",
]

#: Initial offset of Fig. 19 (m, rad, m, rad, rad) added to the saddle's q(0).
FIG19_OFFSET = (0.05, 0.10, 0.05, 0.20, 0.20)


def settle_time_2pct(omega: float = 5.0) -> float:
    """Time [s] for ``(1 + ωt) e^{−ωt}`` (a critically damped error from rest) to fall to 2 %."""
    t = 1.0
    for _ in range(60):  # Newton on f(t) = (1 + ωt) e^{−ωt} − 0.02, f' = −ω² t e^{−ωt}
        f = (1.0 + omega * t) * math.exp(-omega * t) - 0.02
        t -= f / (-omega * omega * t * math.exp(-omega * t))
    return t


def _on_the_saddle(controller_name: str, params: Params | None) -> tuple[Any, Any, Any]:
    """The robot, the saddle for its parameters and the named controller started at the saddle's q(0)."""
    from ....control.registry import build_controller
    from ..report_paths import saddle
    from ..serial import load

    robot = load(resolve_params(params))
    traj = saddle(robot.params)
    return robot, traj, build_controller(controller_name, robot, np.asarray(traj.joint(0.0).q))


def joint_pid_saddle(params: Params | None = None, dt: float = 1e-4) -> Any:
    """The report's joint PID on the whole robot along the saddle: the History (12 s; compiled backend if available)."""
    from ....simulation import simulate
    from ..serial import load

    robot, traj, controller = _on_the_saddle("joint-pid", params)
    plant = load(controller.plant_params(robot.params))  # the motor rotors belong to the plant
    return simulate(robot, traj, controller, dt, plant=plant, backend="auto")


def computed_torque_offset(offset: Any = FIG19_OFFSET, params: Params | None = None, dt: float = 1e-3) -> Any:
    """Computed torque (Kp = 25, Kd = 10) on the saddle started at ``q_ref(0) + offset``; the History."""
    from ....simulation import simulate

    robot, traj, controller = _on_the_saddle("computed-torque", params)
    return simulate(robot, traj, controller, dt, initial_offset=offset, backend="auto")


def plot_convergence(history: Any, path: str | Path, omega: float = 5.0) -> Path:
    """Fig. 19's convergence: |e_j(t)| / |e_j(0)| per joint (log scale) against ``(1 + ωt) e^{−ωt}``; PNG."""
    fig = figure((8, 4.8))
    ax = fig.add_subplot()
    error = np.abs(np.asarray(history.error))
    start = error[0]
    for j, name in enumerate(history.joint_names):
        if start[j] > 0:
            ax.semilogy(history.t, np.maximum(error[:, j] / start[j], 1e-12), lw=1.2, label=name)
    t = np.asarray(history.t)
    ax.semilogy(t, (1 + omega * t) * np.exp(-omega * t), "k--", lw=1.5, label=f"(1 + {omega:g}t)·e^(−{omega:g}t)")
    settle = settle_time_2pct(omega)
    ax.axhline(0.02, color="0.4", lw=0.8, ls=":")
    ax.axvline(settle, color="0.4", lw=0.8, ls=":")
    ax.text(settle + 0.1, 0.03, f"2 % at {settle:.2f} s", fontsize=9)
    ax.set_ylim(1e-9, 2)
    ax.set_xlim(0, min(float(t[-1]), 6.0))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|e(t)| / |e(0)|")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("computed torque (Kp = 25, Kd = 10) from an initial offset: every joint's error vs the "
                 "double pole at −5", fontsize=10)
    fig.savefig(path, dpi=110)
    return Path(path)


def plot_pid_claim(history: Any, path: str | Path) -> Path:
    """The joint PID on the saddle: each joint's error against time, with the report's claim and the peaks; PNG."""
    fig = figure((10, 6.5))
    lin, ang = fig.subplots(2, 1, sharex=True)
    error = np.asarray(history.error)
    peak = np.max(np.abs(error), axis=0)
    lines = []
    for j, (name, unit) in enumerate(zip(history.joint_names, history.units, strict=True)):
        ax, scale, shown = (lin, 1e3, "mm") if unit == "m" else (ang, float(np.degrees(1.0)), "deg")
        ax.plot(history.t, scale * error[:, j], lw=0.9, label=f"{name} (peak {scale * peak[j]:.3g} {shown})")
        lines.append(f"{name} {peak[j] * (1e3 if unit == 'm' else 1.0):.3g} {'mm' if unit == 'm' else 'rad'}")
    lin.set_ylabel("joint error [mm]")
    ang.set_ylabel("joint error [deg]")
    ang.set_xlabel("t [s]")
    for ax in (lin, ang):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right", ncol=3)
    fig.suptitle("Report: 'all motors are the same, so one PID per joint is enough'. On the saddle it is not:\n"
                 "peak errors " + ", ".join(lines), fontsize=10)
    fig.savefig(path, dpi=100)
    return Path(path)
