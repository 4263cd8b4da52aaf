"""Benchmark: drive sizing, time-optimal retiming and the drive cascade on the closed-loop machine.

Prints, measured in one run: the time to size the saddle, to retime it (TOPP-RA, 1000 grid points,
with the dense check), and the real-time factor of 1 s of the retimed saddle under the actuator
cascade against computed torque on the same plant (the cost of the drive states and their log).

Run: ``.venv/bin/python benchmarks/bench_drives.py``
"""

from __future__ import annotations

import time


def main() -> None:
    from hybrid5dof import trajectory
    from hybrid5dof.control import ComputedTorque
    from hybrid5dof.machines.hybrid5dof.actuators import drive_plant_params
    from hybrid5dof.machines.hybrid5dof.closed_loop import load_closed_loop
    from hybrid5dof.machines.hybrid5dof.drive_control import actuator_pid, drive_plant
    from hybrid5dof.machines.hybrid5dof.params import REFERENCE
    from hybrid5dof.machines.hybrid5dof.retime import retime_machine
    from hybrid5dof.machines.hybrid5dof.sizing import size
    from hybrid5dof.simulation import simulate

    saddle = trajectory.saddle()
    start = time.perf_counter()
    report, _ = size(saddle, REFERENCE, dt=0.01)
    sizing = time.perf_counter() - start
    start = time.perf_counter()
    retimed, limits = retime_machine(saddle, REFERENCE)
    retiming = time.perf_counter() - start
    print(f"size saddle (1201 samples): {sizing:.3f} s, utilisation {report['utilisation']:.3f}")
    print(f"retime saddle: {retiming:.3f} s, 12 s -> {retimed.duration:.3f} s, utilisation {limits['worst']:.4f}")

    plant = drive_plant(REFERENCE)
    cascade = actuator_pid(plant, retimed.joint(0.0).q)
    computed = ComputedTorque(load_closed_loop(drive_plant_params(REFERENCE)).serial_model())
    factors = {}
    for name, controller in (("actuator cascade", cascade), ("computed torque", computed)):
        start = time.perf_counter()
        simulate(plant, retimed, controller, 1e-3, duration=1.0, closed_loop=True)
        factors[name] = 1.0 / (time.perf_counter() - start)
        print(f"{name}: 1 s of the retimed saddle, closed loop, dt 1 ms: real-time factor {factors[name]:.2f}")
    print(f"cascade / computed torque speed ratio: {factors['actuator cascade'] / factors['computed torque']:.2f}")


if __name__ == "__main__":
    main()
