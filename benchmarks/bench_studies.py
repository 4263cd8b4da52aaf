"""Study throughput: a Monte-Carlo of mass-perturbed plants on the 12 s saddle, local and on Dask.

Each plant scales every link's mass and inertia by U(0.8, 1.2) (``mass_error=0.2``) under the
nominal computed torque, dt = 1e-3 s, RK4. Prints, from one run, points per second and the time
extrapolated to ``--target-plants`` (1000) for:

* the local process pool with 1 and 2 workers (the scaling with workers);
* an embedded Dask ``LocalCluster`` with 1 and 2 workers (its start-up reported apart);
* in this process (``executor="serial"``) through the compiled ``simulate_batch`` (patched in from
  ``hybrid5dof.machines.hybrid5dof.compiled`` if the package does not export it; worker processes
  cannot see such a patch, so the pool and Dask rows use whatever ``hybrid5dof`` exports).

Target, with the compiled backend's ``hybrid5dof.simulate_batch``: 1000 plants in ≤ 30 s on 2
cores. Without it each point is one ``simulate`` call (≈ 0.5 s for the 12 s saddle). On a shared
machine run it on a reduced size (``--plants 50``) and read the extrapolation; the figures are
provisional then.

    python benchmarks/bench_studies.py --plants 50
"""

from __future__ import annotations

import argparse
import logging
import time

import hybrid5dof
from hybrid5dof.studies import monte_carlo

try:
    from _common import machine
except ImportError:  # run from elsewhere
    from benchmarks._common import machine

TARGET_S = 30.0


def _run(label: str, plants: int, target: int, **options: object) -> float:
    start, cpu = time.perf_counter(), time.process_time()
    table = monte_carlo(plants, mass_error=0.2, seed=1, progress=False, **options)  # type: ignore[arg-type]
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    failed = int((table["error"] != "").sum())
    rate = plants / wall
    print(f"{label:<38} {wall:8.2f} s  {rate:7.2f} points/s  → {target} plants ≈ {target / rate:7.1f} s"
          f"  (this process's CPU {cpu:.2f} s){'' if not failed else f'  ({failed} failed)'}")
    return rate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plants", type=int, default=1000, help="plants per configuration (default 1000)")
    parser.add_argument("--target-plants", type=int, default=1000, help="size the times are extrapolated to")
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s] (default: the 12 s saddle)")
    parser.add_argument("--configs", nargs="+", choices=["pool", "dask", "compiled"],
                        default=["pool", "dask", "compiled"], help="what to measure (default: all)")
    args = parser.parse_args()
    n, target = args.plants, args.target_plants
    backend = "simulate_batch (compiled)" if hasattr(hybrid5dof, "simulate_batch") else "simulate per point"
    print(f"machine: {machine()}")
    print(f"Monte-Carlo of {n} plants, mass error ±20 % per link, computed torque, saddle "
          f"{args.duration or 12.0:g} s at dt = 1e-3 (RK4); backend: {backend}")
    options = {"duration": args.duration}
    rates = {}
    if "pool" in args.configs:
        for workers in (1, 2):
            rates[f"pool {workers}"] = _run(f"local process pool, {workers} worker(s)", n, target, workers=workers,
                                            **options)
        print(f"scaling 1 → 2 workers: pool {rates['pool 2'] / rates['pool 1']:.2f}×")
    if "dask" in args.configs:
        _dask(n, target, options, rates)
    if "compiled" in args.configs:
        if not hasattr(hybrid5dof, "simulate_batch"):
            try:
                from hybrid5dof.machines.hybrid5dof.compiled.batch import simulate_batch
            except ImportError as exc:
                print(f"compiled backend not available: {exc}")
                simulate_batch = None
            if simulate_batch is not None:
                hybrid5dof.simulate_batch = simulate_batch  # type: ignore[attr-defined]
        if hasattr(hybrid5dof, "simulate_batch"):
            _run("in-process warm-up (numba cache)", 2, target, executor="serial", duration=0.01)
            rates["compiled 1"] = _run("in-process, simulate_batch (compiled)", n, target, executor="serial",
                                       chunk_size=64, **options)
    two = [rate for key, rate in rates.items() if key.endswith(" 2")]
    if two:
        verdict = "meets" if target / max(two) <= TARGET_S else "misses"
        print(f"best on 2 workers: {target} plants ≈ {target / max(two):.1f} s ({verdict} the ≤ {TARGET_S:g} s target "
              f"of the compiled backend)")


def _dask(n: int, target: int, options: dict[str, object], rates: dict[str, float]) -> None:
    import distributed

    for workers in (1, 2):
        start = time.perf_counter()
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        client = distributed.Client(cluster)
        try:
            print(f"  (LocalCluster with {workers} worker(s) started in {time.perf_counter() - start:.2f} s)")
            rates[f"dask {workers}"] = _run(f"embedded Dask cluster, {workers} worker(s)", n, target,
                                            executor=client, **options)
        finally:
            client.close()
            cluster.close()
    print(f"scaling 1 → 2 workers: Dask {rates['dask 2'] / rates['dask 1']:.2f}×")


if __name__ == "__main__":
    main()
