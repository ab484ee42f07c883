"""Benchmark: a sweep of 8 short runs on 2 Dask workers against the same runs one by one.

Both in this process's script: the serial pass runs the tasks inline, the parallel pass on a
``LocalCluster`` of 2 single-threaded worker processes that were warmed up first (imports and
kernel loading are not scheduling). Scheduling overhead per task = (parallel wall x workers -
sum of the tasks' own wall times) / tasks. Last line: JSON
``{"speedup_2_workers": …, "overhead_per_task_s": …, "serial_s": …, "parallel_s": …}``.

Run: ``python benchmarks/sweep.py [--windows 60]``
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from railmbs.core.sweep import parse_study, run_task


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--windows", type=int, default=60, help="windows per run (default 60)")
    args = ap.parse_args()
    study = parse_study(
        {
            "study": {"name": "bench", "scenario": "demo-wheel-wear", "windows": args.windows},
            "grid": {"speed_m_s": [20.0, 25.0, 30.0, 35.0], "oor_order": [2, 3]},
        },
        "bench",
    )
    tasks = study.tasks()
    with tempfile.TemporaryDirectory() as tmp:
        run_task(tasks[0], study, str(Path(tmp) / "warm"))  # compile in this process
        t0 = time.perf_counter()
        serial = [run_task(t, study, str(Path(tmp) / "serial")) for t in tasks]
        t_serial = time.perf_counter() - t0
        from distributed import Client, LocalCluster

        cluster = LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
        try:
            # warm-up: every worker imports railmbs and loads the kernels once
            warm = [
                client.submit(run_task, tasks[0], study, str(Path(tmp) / f"w{i}"), pure=False)
                for i in range(2)
            ]
            client.gather(warm)
            t0 = time.perf_counter()
            futs = [
                client.submit(run_task, t, study, str(Path(tmp) / "par"), pure=False) for t in tasks
            ]
            rows = client.gather(futs)
            t_par = time.perf_counter() - t0
        finally:
            client.close()
            cluster.close()
        work = sum(r["wall_s"] for r in rows)
    same = [{k: v for k, v in r.items() if k not in ("wall_s", "how")} for r in rows] == [
        {k: v for k, v in r.items() if k not in ("wall_s", "how")} for r in serial
    ]
    overhead = max(0.0, (t_par * 2 - work) / len(tasks))
    print(f"{len(tasks)} runs of {args.windows} windows: one by one {t_serial:.1f} s, ")
    print(f"2 workers {t_par:.1f} s (speed-up {t_serial / t_par:.2f}); rows identical: {same}")
    print(
        json.dumps(
            {
                "speedup_2_workers": t_serial / t_par,
                "overhead_per_task_s": overhead,
                "serial_s": t_serial,
                "parallel_s": t_par,
                "rows_identical": same,
            }
        )
    )


if __name__ == "__main__":
    main()
