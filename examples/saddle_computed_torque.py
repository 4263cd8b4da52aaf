"""The report's headline scenario: computed torque tracking the saddle path (SPEC §5, §6).

Runs the exact-model case, then the same controller against a plant 20 % heavier, and the
sliding-mode controller against that plant; writes histories and figures to ``out/example``.

    python examples/saddle_computed_torque.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import hybrid5dof
from hybrid5dof import control, plots, trajectory
from hybrid5dof.machines.hybrid5dof import mass_perturbed
from hybrid5dof.simulation import simulate


def main(out_dir: str = "out/example") -> None:
    out = Path(out_dir)
    robot = hybrid5dof.load()
    saddle = trajectory.saddle()
    heavier = hybrid5dof.load(mass_perturbed(robot.params, 0.2))
    runs = {
        "exact": (control.ComputedTorque(robot, kp=25.0, kd=10.0), None),
        "ct_mass_error": (control.ComputedTorque(robot), heavier),
        "smc_mass_error": (control.SlidingMode(robot), heavier),
    }
    for label, (controller, plant) in runs.items():
        history = simulate(robot, saddle, controller, dt=1e-3, plant=plant, progress=True)
        out.mkdir(parents=True, exist_ok=True)
        history.to_npz(out / f"{label}.npz")
        figures = plots.save_all(history, out / label, limits=(robot.q_lower, robot.q_upper))
        s = history.summary()
        print(f"{label:>15}: {controller.name:<16} max joint error {s['max_error_overall']:.3e}, "
              f"RMS tool error {1e3 * s['rms_tool_error_m']:.3g} mm, peak screw forces "
              f"{s['peak_screw_force_N'][0]:.0f} / {s['peak_screw_force_N'][1]:.0f} N "
              f"({len(figures)} figures in {out / label})")


if __name__ == "__main__":
    main(*sys.argv[1:2])
