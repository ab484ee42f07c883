"""Convergence of the default wear run in the time step: final wear map against a reference.

Runs ``railmbs run <scenario> --set dt_s=<dt>`` for each step (or reads result files given with
``--files``) and compares every run's final wear with the reference run (the first file or step):
the mean radius loss and the amplitudes of the out-of-roundness orders 1-20 of both wheels.
Orders whose reference amplitude is below 1 % of the largest are compared in absolute terms
(relative to the largest order), the others relative to their own amplitude.

Run: ``python benchmarks/step_convergence.py --dt 5e-5,1e-4,2e-4 [-o DIR]`` or
``python benchmarks/step_convergence.py --files ref.h5,a.h5,b.h5``. Last line: JSON
``{"runs": [{"file", "dt_s", "mean_loss_rel_diff", "max_order_rel_diff", ...}, ...]}``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np


def _wear(path: str) -> dict:
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", "report", "--json", path],
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout)


def _compare(ref: dict, run: dict) -> dict:
    res: dict = {"wheels": {}}
    worst_mean, worst_order, worst_small = 0.0, 0.0, 0.0
    for wheel, r in ref["wheels"].items():
        g = run["wheels"][wheel]
        mean = abs(g["mean_radius_loss_mm"] / r["mean_radius_loss_mm"] - 1.0)
        ar = np.asarray(r["order_amplitudes_mm"])
        ag = np.asarray(g["order_amplitudes_mm"])
        big = ar >= 0.01 * ar.max()
        rel = np.abs(ag[big] / ar[big] - 1.0)
        small = np.abs(ag[~big] - ar[~big]) / ar.max() if (~big).any() else np.zeros(1)
        res["wheels"][wheel] = {
            "mean_loss_rel_diff": float(mean),
            "orders": [int(k) + 1 for k in np.flatnonzero(big)],
            "order_rel_diff": [float(v) for v in rel],
            "small_orders_diff_of_largest": float(small.max()),
        }
        worst_mean = max(worst_mean, mean)
        worst_order = max(worst_order, float(rel.max()))
        worst_small = max(worst_small, float(small.max()))
    res["mean_loss_rel_diff"] = worst_mean
    res["max_order_rel_diff"] = worst_order
    res["small_orders_diff_of_largest"] = worst_small
    return res


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="ice1-oor3")
    ap.add_argument("--dt", help="comma-separated time steps [s]; the first is the reference")
    ap.add_argument("--files", help="comma-separated result files; the first is the reference")
    ap.add_argument("-o", "--output", default="step-convergence", help="folder for the runs")
    args = ap.parse_args()
    if args.files:
        files = args.files.split(",")
        steps = [None] * len(files)
    else:
        steps = [float(v) for v in (args.dt or "5e-5,1e-4,2e-4").split(",")]
        Path(args.output).mkdir(parents=True, exist_ok=True)
        files = []
        for dt in steps:
            f = str(Path(args.output) / f"{args.scenario}_dt{dt:g}.h5")
            cmd = [sys.executable, "-m", "railmbs.cli", "run", args.scenario, "-o", f]
            subprocess.run(cmd + ["--set", f"dt_s={dt}", "--quiet", "--overwrite"], check=True)
            files.append(f)
    reports = [_wear(f) for f in files]
    runs = []
    for f, dt, rep in zip(files, steps, reports):
        c = _compare(reports[0], rep)
        c.update({"file": f, "dt_s": dt})
        runs.append(c)
        print(
            f"{f}: mean loss {c['mean_loss_rel_diff']:.2e}, orders (>= 1 % of the largest) "
            f"{c['max_order_rel_diff']:.2e} relative, smaller orders "
            f"{c['small_orders_diff_of_largest']:.2e} of the largest"
        )
    print(json.dumps({"reference": files[0], "runs": runs}))


if __name__ == "__main__":
    main()
