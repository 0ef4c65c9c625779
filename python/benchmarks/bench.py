"""Python-side benchmarks of the cdpr package (medians over repeats; see README "Python").

    RAYON_NUM_THREADS=1 python python/benchmarks/bench.py [--poses 1000000] [--cdpr target/release/cdpr]

Measures, in one run on one machine:
- ``robot.tensions`` (exact-qp) over N poses on one core (set RAYON_NUM_THREADS=1);
- ``robot.solve`` per call, against the same pose solved inside a batch (the Rust cost alone),
  so the difference is the per-call overhead of the Python boundary and the result dict;
- the anchor a Python user has today: a scipy ``linprog`` loop (min Σ τ, the seed's LP) against
  ``robot.tensions(method="exact-lp")``, and one ``cdpr solve --json`` process per pose;
- the distributed workspace on a 2-worker LocalCluster against the single-process run.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import time

import numpy as np

import cdpr


def median_time(fn, repeat=5, number=1):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--poses", type=int, default=1_000_000)
    ap.add_argument("--cdpr", default=shutil.which("cdpr") or "target/release/cdpr")
    ap.add_argument("--skip-dask", action="store_true")
    args = ap.parse_args()
    robot = cdpr.Robot.builtin("seed8")
    rng = np.random.default_rng(0)
    n = args.poses
    p = rng.uniform([-2.5, -2.5, 0.6], [2.5, 2.5, 2.8], (n, 3))
    rows = {}

    t = median_time(lambda: robot.tensions(p), repeat=3)
    rows["tensions, exact-qp, %d poses" % n] = (t, t / n)

    small = p[:20000]
    per_pose = median_time(lambda: robot.tensions(small)) / len(small)
    one = p[0].tolist()
    solve = median_time(lambda: robot.solve(one), repeat=5, number=2000)
    rows["solve (dict, one pose)"] = (solve, solve)
    rows["  of which the Rust solve (batched, per pose)"] = (per_pose, per_pose)
    batch1 = median_time(lambda: robot.tensions(one), repeat=5, number=2000)
    rows["tensions on a batch of one"] = (batch1, batch1)

    # The anchor: scipy's linprog per pose (min sum tau, J_inv^T tau = w, bounds), vs exact-lp.
    from scipy.optimize import linprog

    m = 300
    jac = robot.jacobians(p[:m])
    w = np.array([0, 0, -1470.0, 0, 0, 0])

    def scipy_loop():
        for k in range(m):
            linprog(np.ones(8), A_eq=jac[k].T, b_eq=w, bounds=[(0, None)] * 8, method="highs")

    t_scipy = median_time(scipy_loop, repeat=3) / m
    t_lp = median_time(lambda: robot.tensions(p[:20000], method="exact-lp")) / 20000
    rows["scipy linprog (HiGHS) per pose"] = (t_scipy, t_scipy)
    rows["robot.tensions exact-lp per pose"] = (t_lp, t_lp)

    if os.path.exists(args.cdpr):
        k = 50

        def cli_loop():
            for i in range(k):
                x, y, z = p[i]
                subprocess.run([args.cdpr, "solve", f"--position={x},{y},{z}", "--gravity", "--json"],
                               capture_output=True)

        t_cli = median_time(cli_loop, repeat=3) / k
        rows["cdpr solve --json, one process per pose"] = (t_cli, t_cli)

    if not args.skip_dask:
        from dask.distributed import Client, LocalCluster

        from cdpr.distributed import workspace

        kwargs = dict(resolution=32, tilt_deg=10, tilt_samples=3)
        t_one = median_time(lambda: robot.workspace(**kwargs), repeat=3)
        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            workspace(robot, client, progress=False, **kwargs)  # warm the workers
            t_dask = median_time(lambda: workspace(robot, client, progress=False, **kwargs), repeat=3)
        rows["workspace 32³ × 9 orientations, one process"] = (t_one, t_one)
        rows["  the same on a 2-worker LocalCluster"] = (t_dask, t_dask)

    width = max(len(k) for k in rows)
    for name, (total, each) in rows.items():
        print(f"{name:<{width}}  {total * 1e3:10.3f} ms   {each * 1e6:10.3f} µs")
    print(json.dumps({k: v[0] for k, v in rows.items()}))


if __name__ == "__main__":
    main()
