"""Sizing the hybrid machine's drives for a motion: what each motor and screw must deliver, against its rating.

:func:`size` samples a trajectory, runs the closed-loop machine's inverse dynamics with the drives'
reflected inertia (:func:`~.actuators.actuator_loads`) and reports per actuator: peak and RMS
force/torque at the screw (the nut or gearbox-output load) and at the motor, peak speed, peak
power, energy, and the utilisation ratios of :func:`~.actuators.utilisation`.
:func:`plot_torque_speed` draws the torque–speed points against each motor's envelope.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..._io import writing
from ...trajectory.base import Trajectory
from .actuators import UTILISATION_KINDS, ActuatorLoads, actuator_loads, utilisation
from .params import Params

__all__ = ["plot_torque_speed", "size", "sizing_text"]


def _rms(x: Any) -> Any:
    return np.sqrt(np.mean(np.asarray(x) ** 2, axis=0))


def size(trajectory: Trajectory, params: Params, *, dt: float = 0.01) -> tuple[dict[str, Any], ActuatorLoads]:
    """Per-actuator needs of ``trajectory`` sampled every ``dt`` [s], and the loads themselves.

    Returns:
        ``(report, loads)``: ``report`` is JSON-able: ``trajectory``, ``duration_s``, ``samples``,
        ``utilisation`` (the worst ratio of all motors) and ``actuators``, one entry per motor with
        ``name``, ``unit`` (of the screw effort), ``peak_screw_effort``, ``rms_screw_effort``,
        ``peak_actuator_effort`` (with the reflected rotor/screw inertia), ``peak_motor_torque_Nm``,
        ``rms_motor_torque_Nm``, ``peak_speed_rad_s``, ``peak_actuator_speed``, ``peak_current_A``,
        ``peak_voltage_V``, ``peak_power_W``, ``energy_J`` (drawn from the supply, no regeneration),
        ``net_energy_J``, the ratings, ``ratios`` per kind, ``utilisation`` and ``limiting``.
    """
    times = trajectory.times(dt)
    q, qd, qdd = (np.atleast_2d(x) for x in trajectory.joint(times))
    loads = actuator_loads(params, times, q, qd, qdd)
    drives = params.drives.bank()
    ratios = utilisation(loads, drives)
    step = np.gradient(times) if times.size > 1 else np.ones(1)
    entries = []
    for j, drive in enumerate(params.drives.drives):
        per_kind = {k: float(ratios[k][j]) for k in UTILISATION_KINDS}
        limiting = max(per_kind, key=lambda k: per_kind[k])
        power = loads.power[:, j]
        entries.append({
            "name": drive.name,
            "unit": "N" if drive.is_screw else "N·m",
            "peak_screw_effort": float(np.max(np.abs(loads.screw_force[:, j]))),
            "rms_screw_effort": float(_rms(loads.screw_force[:, j])),
            "peak_actuator_effort": float(np.max(np.abs(loads.effort[:, j]))),
            "peak_motor_torque_Nm": float(np.max(np.abs(loads.torque[:, j]))),
            "rms_motor_torque_Nm": float(_rms(loads.torque[:, j])),
            "peak_speed_rad_s": float(np.max(np.abs(loads.speed[:, j]))),
            "peak_actuator_speed": float(np.max(np.abs(loads.rate[:, j]))),
            "peak_current_A": float(np.max(np.abs(loads.current[:, j]))),
            "peak_voltage_V": float(np.max(np.abs(loads.voltage[:, j]))),
            "peak_power_W": float(np.max(np.abs(power))),
            "energy_J": float(np.sum(np.maximum(power, 0.0) * step)),
            "net_energy_J": float(np.sum(power * step)),
            "ratings": {"voltage_limit_V": drive.voltage_limit, "current_limit_A": drive.current_limit,
                        "continuous_torque_Nm": float(drive.continuous_torque),
                        "peak_torque_Nm": float(drive.peak_torque), "max_speed_rad_s": drive.max_speed,
                        "effort_limit": drive.effort_limit},
            "ratios": per_kind,
            "utilisation": float(ratios["worst"][j]),
            "limiting": limiting,
        })
    report = {"trajectory": trajectory.name, "duration_s": float(trajectory.duration), "samples": int(times.size),
              "dt": float(dt), "utilisation": float(np.max(ratios["worst"])), "actuators": entries}
    return report, loads


def sizing_text(report: dict[str, Any]) -> str:
    """:func:`size`'s report as a table."""
    lines = [f"sizing of {report['trajectory']!r}: {report['duration_s']:.4g} s, {report['samples']} samples; "
             f"worst utilisation {report['utilisation']:.3f}",
             f"{'motor':<6}{'peak load':>14}{'rms load':>10}{'T peak':>10}{'T rms':>10}{'ω peak':>10}{'P peak':>10}"
             f"{'energy':>10}{'util':>8}  limiting"]
    for e in report["actuators"]:
        numbers = "".join(f"{e[k]:>10.4g}" for k in ("rms_screw_effort", "peak_motor_torque_Nm", "rms_motor_torque_Nm",
                                                        "peak_speed_rad_s", "peak_power_W", "energy_J"))
        lines.append(f"{e['name']:<6}{e['peak_screw_effort']:>10.4g} {e['unit']:<3}{numbers}{e['utilisation']:>8.3f}  "
                     f"{e['limiting']}")
    lines.append("units: load N (screws) or N·m (gearbox outputs), T N·m, ω rad/s, P W, energy J")
    return "\n".join(lines)


def plot_torque_speed(loads: ActuatorLoads, params: Params, path: str | Path, title: str = "") -> Path:
    """PNG of each motor's (speed, torque) points against its envelope, continuous torque and speed limit."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    drives = params.drives.drives
    fig, axes = plt.subplots(1, len(drives), figsize=(4.0 * len(drives), 3.8))
    for ax, drive, j in zip(axes, drives, range(len(drives)), strict=True):
        top = 1.25 * max(drive.max_speed, float(np.max(np.abs(loads.speed[:, j]))))
        omega = np.linspace(-top, top, 400)
        low, high = drive.torque_envelope(omega)
        empty = high < low  # beyond the no-load speed the amplifier cannot drive any current that way
        low, high = np.where(empty, np.nan, low), np.where(empty, np.nan, high)
        ax.fill_between(omega, low, high, color="tab:green", alpha=0.15, label="amplifier envelope")
        ax.plot(omega, high, color="tab:green", lw=1)
        ax.plot(omega, low, color="tab:green", lw=1)
        for sign in (-1.0, 1.0):
            ax.axhline(sign * drive.continuous_torque, color="tab:orange", ls="--", lw=1)
            ax.axvline(sign * drive.max_speed, color="tab:red", ls=":", lw=1)
        ax.plot(loads.speed[:, j], loads.torque[:, j], ".", ms=2, color="tab:blue", label="needed")
        ax.set_title(drive.name)
        ax.set_xlabel("motor speed [rad/s]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("motor torque [N·m]")
    axes[0].legend(loc="lower left", fontsize=7)
    fig.suptitle(title or "torque–speed needs against each drive (dashed: continuous torque, dotted: max speed)")
    fig.tight_layout()
    path = Path(path)
    try:
        with writing(path, "the sizing figure"):  # into an existing directory, OutputError otherwise
            fig.savefig(path, dpi=110)
    finally:
        plt.close(fig)
    return path
