"""Sweep throughput (hill.sweep_arm, 1 vs 2 threads) and Dask overhead per partition.

Run by hand (not a test): ``.venv/bin/python benches/sweep_bench.py [N_RUNS]``.
Prints medians of repeated runs; the machine and method go into BENCHMARKS.md.
"""

from __future__ import annotations

import functools
import os
import statistics
import sys
import time

import numpy as np

import hill


def median_time(f, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    side = round(n**0.5)
    q, inertia = np.meshgrid(np.linspace(0.4, 1.0, side), np.linspace(0.04, 0.06, side))
    runs = {"q_flex": q.ravel(), "I": inertia.ravel()}
    n = q.size
    print(f"hill {hill.__version__}, {os.cpu_count()} CPUs; {n} arm runs (haeufle2014, rtol 1e-6, atol 1e-9)")
    rows = {}
    for threads in (1, 2):
        t = median_time(lambda threads=threads: rows.__setitem__(threads, hill.sweep_arm(runs, threads=threads)))
        print(f"  hill.sweep_arm threads={threads}: {t:.3f} s  {n / t:,.0f} runs/s")
        rows[f"t{threads}"] = t
    ok = all(np.array_equal(rows[1][k], rows[2][k], equal_nan=rows[1][k].dtype.kind == "f") for k in rows[1])
    print(
        f"  1 vs 2 threads identical: {ok}; speed-up {rows['t1'] / rows['t2']:.2f}x; "
        f"failed runs: {int((rows[1]['error'] != '').sum())}"
    )

    try:
        import distributed
    except ImportError:
        print("  (dask.distributed not installed: skipping the Dask part)")
        return
    from hill import dask as hill_dask

    small = {k: v[:1000] for k, v in runs.items()}
    local = median_time(lambda: hill.sweep_arm(small, threads=1))
    print(
        f"Dask LocalCluster(n_workers=2, threads_per_worker=1, processes=True), {small['I'].size} runs; "
        f"local 1 thread {local:.3f} s"
    )
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        hill_dask.sweep_arm(small, client=client, partitions=2, threads=1)  # warm the workers
        points = []
        for parts in (2, 8, 32, 128):
            t = median_time(functools.partial(hill_dask.sweep_arm, small, client=client, partitions=parts, threads=1))
            points.append((parts, t))
            print(f"  partitions={parts:4d}: {t:.3f} s")
        (p0, t0), (p1, t1) = points[0], points[-1]
        print(f"  overhead per partition (slope {p0}->{p1} partitions): {(t1 - t0) / (p1 - p0) * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
