"""Benchmark: the default scenario (ice1-oor3) for a fixed simulated time.

Prints the real-time factor (simulated seconds per wall second) of the compiled slow-loop
windows, the projected wall time of the full 73 600 km-equivalent run, the wall time per
integration step inside the windows and the step budget: a profiling build of the same model
(cycle counters around every element group, :mod:`railmbs.core.cycles`; the contact element
counts its search, normal and tangential problems itself) runs one more window and its cycles
per step are converted to microseconds:

* ``contact_search_us``: pose of the wheels relative to the rails and the tracked contact search;
* ``normal_us``: Hertz problems; ``fastsim_us``: tangential problems (FASTSIM);
* ``contact_other_us``: the rest of the contact element (radius map, creepages, loads, records);
* ``body_rhs_us``: kinematics and dynamics of all bodies (elastic wheelset, bogie, rails);
* ``track_us``: the other force elements (rail pads, ballast, suspension, gravity);
* ``wear_observer_us``: the wear observers; ``integrator_us``: the rest of the RK4 driver.

Last line: JSON ``{"real_time_factor": …, "projected_full_run_s": …, "per_step_us": …,
"contact_search_us": …, …, "full_search_share": …}``.

Run: ``python benchmarks/longterm.py [--windows N]``
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from railmbs.core.cycles import cycles_per_second
from railmbs.core.results import Result
from railmbs.core.runner import default_scenario_name, execute
from railmbs.core.scenario import load
from railmbs.core.slow_loop import SlowLoop


def step_budget(name: str) -> dict[str, float]:
    """Microseconds per RK4 step by part, from a profiling build running one window."""
    from railmbs.plugins.contact_kalker.element import work_counters

    scen = load(name)
    model = scen.vehicle.compile(profile=True)
    loop = SlowLoop(scen, model, None)
    x, h = loop.settle(model.x0.copy())
    model.profile[:] = 0.0
    out = loop._integrate_window(0, x, h)
    steps = float(out.steps)
    prof = dict(zip(model.profile_slots, model.profile))
    rate = cycles_per_second()

    def us(cyc: float) -> float:
        return round(cyc / rate / steps * 1e6, 2)

    contacts = [e for e in scen.vehicle.elements if e.type_name == "wheel_rail_contact"]
    work = [work_counters(model, e) for e in contacts]
    search = sum(w["search_cycles"] for w in work)
    normal = sum(w["normal_cycles"] for w in work)
    tangential = sum(w["tangential_cycles"] for w in work)
    contact_group = prof.get("force:wheel_rail_contact", 0.0)
    body = sum(v for k, v in prof.items() if k.startswith("body_"))
    forces = sum(v for k, v in prof.items() if k.startswith("force:"))
    calls = sum(w["search_calls"] for w in work)
    full = sum(w["full_searches"] for w in work)
    return {
        "contact_search_us": us(search),
        "normal_us": us(normal),
        "fastsim_us": us(tangential),
        "contact_other_us": us(contact_group - search - normal - tangential),
        "body_rhs_us": us(body),
        "track_us": us(forces - contact_group),
        "wear_observer_us": us(prof["observe"]),
        "integrator_us": us(prof["total"] - body - forces - prof["observe"]),
        "profiled_step_us": us(prof["total"]),
        "full_search_share": round(full / calls, 4) if calls else float("nan"),
    }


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
    # the start (equilibrium, settle, opening the file) once, the windows as many times as the
    # full run has them (per window: integration, wear update, writing)
    start = wall - window_wall
    per_window = window_wall / args.windows
    projected = start + per_window * full_windows
    print(
        f"scenario {name}: {args.windows} windows of {scen.window_s:.4f} s (+{scen.settle_s} s settle) "
        f"in {wall:.2f} s wall; full run: {full_windows} windows"
    )
    print(
        f"real-time factor {rtf:.3f} (simulated s per wall s); projected full run {projected:.0f} s; "
        f"{per_step_us:.1f} us per step"
    )
    budget = step_budget(name)
    print("step budget [us per RK4 step, profiling build]:")
    for key, value in budget.items():
        print(f"  {key:22s} {value}")
    print(
        json.dumps(
            {
                "real_time_factor": round(rtf, 4),
                "projected_full_run_s": round(projected, 1),
                "per_step_us": round(per_step_us, 2),
                **budget,
            }
        )
    )


if __name__ == "__main__":
    main()
