"""Benchmark group ``scale`` (``bench/run.py --only scale``): the sweep engine serial, on a
process pool and on a Dask LocalCluster of 2 workers (1 thread each), on

* a (omega_bar, mu) region map of model B with eigenvalues (the ``fixed-point`` analysis:
  fixed point, region, both systems' eigenvalues; 200 x 200 at ``--scale-size full``);
* the uncertainty study (:mod:`aeroflutter.models.lb16.uncertainty`; 10^4 samples at full
  size).

Points per second on each executor and the parallel efficiency t_serial / (2 t_parallel)
of the same rows in the same run (each executor run twice, in the order serial, pool, dask,
dask, pool, serial, and the faster run kept; at the full size once each, serial, pool,
dask: :data:`SIZES`; the 1-minute load average at the start and the end is recorded: the
machine may be shared); the rows of every executor are checked
identical. At ``--scale-size small`` (the default of a quick run) or ``medium`` (100 x 100,
10^3 samples) the job is a slice of the full one and ``uncertainty_1e4_seconds`` is
extrapolated from the measured rate of the fastest executor
(``uncertainty_1e4_seconds_basis`` says so).

The group runs in its own interpreter (:func:`run_isolated`) with one BLAS/OpenMP thread
(``OMP_NUM_THREADS`` = ``OPENBLAS_NUM_THREADS`` = ``MKL_NUM_THREADS`` = 1), as Dask's
workers and the engine's own pool workers (:mod:`aeroflutter.sweeps.workers`) have:
otherwise the serial run starts a BLAS thread per core, which on 2 shared cores makes the
comparison one of thread contention rather than of executors.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

SINGLE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

#: rounds: each executor is run this many times (serial, pool, dask, then reversed) and its
#: faster run kept; the full size runs once each (one round takes 12 to 30 min here)
SIZES = {"full": {"region": 200, "samples": 10_000, "rounds": 1},
         "medium": {"region": 100, "samples": 1000, "rounds": 2},
         "small": {"region": 40, "samples": 120, "rounds": 2}}
CASE = (10.0, 0.3, 0.6)      # theta0 [deg], M, omega_bar of the uncertainty study


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def bench_scale(results, size="small"):
    import distributed

    import aeroflutter as af
    from aeroflutter.models.lb16.uncertainty import uncertainty_study

    n_reg, n_unc = SIZES[size]["region"], SIZES[size]["samples"]
    fp = af.analysis("lb16", "fixed-point", values={"theta0_deg": 10.0, "mach": 0.3})
    grid = af.Grid([f"omega_bar=0.4:1.2:{n_reg}", f"mu=1:100:{n_reg}:log"])
    print(f"benchmark: scale, region map {n_reg} x {n_reg} and {n_unc} uncertainty samples "
          f"(serial, process pool of 2, LocalCluster of 2) ...", flush=True)
    t0 = time.perf_counter()
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    results["dask_cluster_start_seconds"] = time.perf_counter() - t0
    load0 = os.getloadavg()[0]
    try:
        runs = {}
        executors = {"serial": None, "pool": 2, "dask": client.get_executor()}
        # serial, pool, dask, dask, pool, serial: the best of the two runs of each executor
        # cancels a load that drifts linearly over the run (the machine is shared)
        order = ("serial", "pool", "dask", "dask", "pool", "serial")[:3 * SIZES[size]["rounds"]]
        for tag in order:
            ex = executors[tag]
            t_r, r = _timed(lambda: af.sweep(fp, grid, executor=ex, progress=False))
            t_u, u = _timed(lambda: uncertainty_study(*CASE, n_unc, seed=0, executor=ex))
            print(f"  {tag:<7} region map {t_r:8.2f} s ({grid.size / t_r:8.1f} points/s), "
                  f"uncertainty {t_u:8.2f} s ({n_unc / t_u:6.2f} samples/s); load average "
                  f"{os.getloadavg()[0]:.1f}", flush=True)
            if tag in runs:
                old = runs[tag]
                t_r, r = (t_r, r) if t_r < old[0] else old[:2]
                t_u, u = (t_u, u) if t_u < old[2] else old[2:]
            runs[tag] = (t_r, r, t_u, u)
    finally:
        client.close()
        cluster.close()
    results["scale_load_average"] = [round(load0, 2), round(os.getloadavg()[0], 2)]
    results["scale_rounds"] = SIZES[size]["rounds"]
    same = all(runs[k][1].rows == runs["serial"][1].rows and
               runs[k][3].samples == runs["serial"][3].samples for k in ("pool", "dask"))
    t_rs, _r, t_us, u = runs["serial"]
    for tag in ("serial", "pool", "dask"):
        t_r, _r, t_u, _u = runs[tag]
        results[f"region_map_{tag}_points_per_second"] = grid.size / t_r
        results[f"uncertainty_{tag}_samples_per_second"] = n_unc / t_u
    for tag in ("pool", "dask"):
        t_r, _r, t_u, _u = runs[tag]
        results[f"region_map_{tag}_parallel_efficiency"] = t_rs / (2 * t_r)
        results[f"uncertainty_{tag}_parallel_efficiency"] = t_us / (2 * t_u)
    best = min(runs, key=lambda k: runs[k][2])
    rate = n_unc / runs[best][2]
    results["region_map_points"] = grid.size
    results["uncertainty_samples"] = n_unc
    results["uncertainty_samples_per_second"] = rate
    results["uncertainty_1e4_seconds"] = 1e4 / rate
    results["uncertainty_1e4_seconds_basis"] = (
        f"{'measured' if n_unc == 10_000 else 'extrapolated from'} {n_unc} samples on the "
        f"fastest executor ({best})")
    results["uncertainty_failures"] = u.failures["count"]
    results["dask_parallel_efficiency"] = t_us / (2 * runs["dask"][2])
    results["scale_rows_identical"] = bool(same)
    results["scale_machine"] = f"{os.cpu_count()} logical CPUs (shared)"
    print(f"  uncertainty: {rate:.2f} samples/s ({best}), 1e4 samples in "
          f"{1e4 / rate:.0f} s ({results['uncertainty_1e4_seconds_basis']}); Dask parallel "
          f"efficiency {results['dask_parallel_efficiency']:.2f} (2 workers vs serial); "
          f"rows identical on every executor: {same}", flush=True)
    return same


def run_isolated(results, size="small"):
    """:func:`bench_scale` in a fresh interpreter with :data:`SINGLE_THREAD`; its results
    merged into ``results``; returns whether the rows were identical."""
    env = {**os.environ, **SINGLE_THREAD}
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), size], env=env,
                          stdout=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"the scale benchmark failed (exit {proc.returncode})")
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    results.update(out)
    return bool(out["scale_rows_identical"])


if __name__ == "__main__":
    res: dict = {}
    sys.stdout, real = sys.stderr, sys.stdout     # progress lines to stderr, JSON last
    bench_scale(res, sys.argv[1] if len(sys.argv) > 1 else "small")
    real.write(json.dumps(res) + "\n")
