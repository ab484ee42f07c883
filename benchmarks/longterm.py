"""Benchmark: the default scenario (ice1-oor3) for a fixed simulated time.

Prints the real-time factor (simulated seconds per wall second) of the compiled slow-loop
windows, the projected wall time of the full 73 600 km-equivalent run and the wall time per
integration step inside the windows. Last line: JSON
``{"real_time_factor": …, "projected_full_run_s": …, "per_step_us": …}``.

Run: ``python benchmarks/longterm.py [--windows N]``
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from railmbs.core.results import Result
from railmbs.core.runner import default_scenario_name, execute
from railmbs.core.scenario import load


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--windows", type=int, default=8, help="windows to time (after a warm-up)")
    args = ap.parse_args()
    name = default_scenario_name()
    with tempfile.TemporaryDirectory() as tmp:
        warm = load(name)
        execute(warm, Path(tmp) / "warm.h5", windows=1)  # compile everything once
        scen = load(name)
        full_windows = scen.windows
        t0 = time.perf_counter()
        execute(scen, Path(tmp) / "run.h5", windows=args.windows)
        wall = time.perf_counter() - t0
        res = Result(Path(tmp) / "run.h5")
        window_wall = float(np.sum(res.window("wall_s")))
        steps = float(np.sum(res.window("steps")))
    # time per integration step inside the windows (RK4: 4 right-hand sides with both contacts,
    # the wear observer and the integrator), without settle, writing and slow processes
    per_step_us = window_wall / steps * 1e6 if steps else float("nan")
    simulated = args.windows * scen.window_s + scen.settle_s
    rtf = simulated / wall
    projected = (
        wall
        / (args.windows * scen.window_s + scen.settle_s)
        * (full_windows * scen.window_s + scen.settle_s)
    )
    print(
        f"scenario {name}: {args.windows} windows of {scen.window_s:.4f} s (+{scen.settle_s} s settle) "
        f"in {wall:.2f} s wall; full run: {full_windows} windows"
    )
    print(
        f"real-time factor {rtf:.3f} (simulated s per wall s); projected full run {projected:.0f} s; "
        f"{per_step_us:.1f} us per step"
    )
    print(
        json.dumps(
            {
                "real_time_factor": round(rtf, 4),
                "projected_full_run_s": round(projected, 1),
                "per_step_us": round(per_step_us, 2),
            }
        )
    )


if __name__ == "__main__":
    main()
