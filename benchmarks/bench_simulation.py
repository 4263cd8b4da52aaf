"""Simulation speed: the 12 s saddle at 1 kHz under computed torque, continuous control.

Prints, from one run:
* RK4 (target ≥ 25× real time) and semi-implicit Euler (target ≥ 100×) with the toolkit's
  ComputedTorque, and with a computed torque written here as a user would, a
  ``Controller`` subclass implementing only ``compute`` on raw Pinocchio calls (both go through
  the same per-stage law: ``compute`` on a JointSample of the precomputed reference rows);
* each against the time of the same number of bare Pinocchio calls (crba + nonLinearEffects for
  the control law and aba for the plant, once per stage; also rnea + aba, which is what the
  computed torque and the plant actually call), timed in alternation with the simulations and
  keeping the best of ``REPEATS`` so that a busy machine perturbs both alike;
* the process (CPU) time of each whole ``simulate`` call (setup included), which a busy shared
  machine perturbs much less than the wall time;
* the sampled-mode (zero-order hold) tracking error at 1 kHz, 500 Hz and 250 Hz.

Figures are provisional on a shared machine.
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

import hybrid5dof
from hybrid5dof import control, trajectory
from hybrid5dof.simulation import simulate

REPEATS = 5


class UserComputedTorque(control.Controller):
    """Computed torque straight on Pinocchio, as a user writes it: τ = RNEA(q, v, a) = M a + C v + g."""

    name = "user CT"

    def __init__(self, robot: hybrid5dof.Robot, kp: float = 25.0, kd: float = 10.0) -> None:
        self.model, self.data, self.nv = robot.model, robot.model.createData(), robot.nv
        self.kp, self.kd = kp, kd
        self.empty = np.zeros(0)

    def compute(self, t, q, v, reference, x):
        a = reference.qdd + self.kd * (reference.qd - v) + self.kp * (reference.q - q)
        return pin.rnea(self.model, self.data, q, v, a), self.empty


def raw_pinocchio_time(robot: hybrid5dof.Robot, calls: int, *, rnea: bool = False) -> float:
    """Seconds for ``calls`` × (crba + nonLinearEffects + aba), or (rnea + aba), on fixed arrays."""
    model, data = robot.model, robot.model.createData()
    q, v, tau = np.array([0.5, 0.2, 0.6, 0.1, 0.0]), np.full(5, 0.3), np.full(5, 10.0)
    start = time.perf_counter()
    if rnea:
        for _ in range(calls):
            pin.rnea(model, data, q, v, tau)
            pin.aba(model, data, q, v, tau)
    else:
        for _ in range(calls):
            pin.crba(model, data, q)
            pin.nonLinearEffects(model, data, q, v)
            pin.aba(model, data, q, v, tau)
    return time.perf_counter() - start


def main() -> None:
    robot = hybrid5dof.load()
    saddle = trajectory.saddle()
    steps = round(saddle.duration / 1e-3)
    print(f"saddle {saddle.duration:g} s at 1 kHz ({steps} steps), computed torque, continuous control, "
          f"best of {REPEATS}")
    print(f"{'integrator':>20} {'controller':>17} {'wall [s]':>9} {'× real time':>12} {'target':>7} "
          f"{'÷ crba+nle+aba':>15} {'÷ rnea+aba':>11} {'max |e|':>9} {'cpu [s]':>8} {'× rt (cpu)':>10}")
    for integrator, stages, target in (("rk4", 4, 25), ("semi-implicit-euler", 1, 100)):
        calls = stages * steps + 1
        controllers = (control.ComputedTorque(robot), UserComputedTorque(robot))
        walls = {c.name: np.inf for c in controllers}
        cpus = dict(walls)  # process time of the whole simulate call: robust to a busy machine, setup included
        raw = raw_rnea = np.inf
        errors = {}
        for _ in range(REPEATS):  # alternate simulations and bare calls
            raw = min(raw, raw_pinocchio_time(robot, calls))
            raw_rnea = min(raw_rnea, raw_pinocchio_time(robot, calls, rnea=True))
            for ctrl in controllers:
                cpu = time.process_time()
                history = simulate(robot, saddle, ctrl, 1e-3, integrator=integrator)
                cpus[ctrl.name] = min(cpus[ctrl.name], time.process_time() - cpu)
                walls[ctrl.name] = min(walls[ctrl.name], history.metadata["wall_time_s"])
                errors[ctrl.name] = float(np.max(np.abs(history.error)))
        for ctrl in controllers:
            wall = walls[ctrl.name]
            print(f"{integrator:>20} {ctrl.name:>17} {wall:9.3f} {saddle.duration / wall:12.1f} {target:>6}× "
                  f"{wall / raw:15.2f} {wall / raw_rnea:11.2f} {errors[ctrl.name]:9.2e} {cpus[ctrl.name]:8.3f} "
                  f"{saddle.duration / cpus[ctrl.name]:10.1f}")
        print(f"{'':>20} {'bare crba+nle+aba':>17} {raw:9.3f} {saddle.duration / raw:12.1f}")
        print(f"{'':>20} {'bare rnea+aba':>17} {raw_rnea:9.3f} {saddle.duration / raw_rnea:12.1f}")
    print("\nsampled control (zero-order hold), RK4 at dt = 1 ms, computed torque:")
    for rate in (1000, 500, 250):
        history = simulate(robot, saddle, control.ComputedTorque(robot), 1e-3, control_period=1.0 / rate)
        s = history.summary()
        print(f"  {rate:4d} Hz: max joint error {s['max_error_overall']:.3e}, "
              f"RMS tool error {1e3 * s['rms_tool_error_m']:.4f} mm, "
              f"max tool error {1e3 * s['max_tool_error_m']:.4f} mm")


if __name__ == "__main__":
    main()
