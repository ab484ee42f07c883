"""Benchmark: frequency-domain wear stability of the default scenario.

Times (after a warm-up that compiles every kernel) 40 orders at the scenario's speed with the
second-order terms, and a 40-order x 30-speed stability map (100..300 km/h, linear growth
rates, each speed settled from the previous one). Prints the ratio of the map's time per speed
to the single-speed time in the same process. Last line: JSON
``{"orders_per_s": …, "single_speed_40_orders_s": …, "map_40x30_s": …, "map_per_speed_s": …}``.

Run: ``python benchmarks/wear_stability.py [--speeds 30]``
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from railmbs.core.runner import default_scenario_name
from railmbs.plugins.wear_frictional_power.stability import wear_stability


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", type=int, default=30, help="speeds of the map (default 30)")
    ap.add_argument("--scenario", default=None, help="scenario (default: the default scenario)")
    args = ap.parse_args()
    name = args.scenario or default_scenario_name()
    orders = list(range(1, 41))
    wear_stability(name, [1, 2])  # warm-up: compile and load every kernel
    t0 = time.perf_counter()
    single = wear_stability(name, orders, second_order=True)
    t_single = time.perf_counter() - t0
    speeds = list(np.linspace(100.0, 300.0, args.speeds))
    t0 = time.perf_counter()
    wear_stability(name, orders, speeds, second_order=False)
    t_map = time.perf_counter() - t0
    g = single.growth_map()[0]
    print(f"scenario {name}: 40 orders at {single.speeds_km_h[0]:g} km/h in {t_single:.2f} s")
    print(f"  largest growth: order {orders[int(np.argmax(g))]} at {g.max():.3g} per 10^4 km")
    print(
        f"map 40 orders x {args.speeds} speeds: {t_map:.1f} s "
        f"({t_map / args.speeds:.2f} s per speed, {t_map / args.speeds / t_single:.2f} x single)"
    )
    print(
        json.dumps(
            {
                "orders_per_s": len(orders) / t_single,
                "single_speed_40_orders_s": t_single,
                "map_40x30_s": t_map * 30.0 / args.speeds,
                "map_per_speed_s": t_map / args.speeds,
            }
        )
    )


if __name__ == "__main__":
    main()
