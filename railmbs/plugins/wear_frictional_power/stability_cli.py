"""``railmbs wear-stability [SCENARIO|FILE.toml]``: growth rate of every out-of-roundness order.

Frequency-domain analysis of the linearised wear loop
(:mod:`railmbs.plugins.wear_frictional_power.stability`, docs/wear_stability.md). Last line of
``--json``::

    {"scenario": ..., "speeds_km_h": [...],
     "orders": [{"order": n, "speed_km_h": v, "growth_rate_per_10000_km": [λ1, λ2],
                 "drift_rad_per_10000_km": [...], "pattern": [...],
                 "transfer_to_2n": [...], "mean_loss_per_amplitude2": [...]}, ...],
     "mean_radius_loss_mm_per_10000_km": {"<speed>": [left, right]}, "wall_s": ...,
     "plots": [...]}

Rates are per physical distance (the scenario's c_w is not applied).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from railmbs.core.errors import InputError


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``railmbs wear-stability``."""
    parser.add_argument(
        "scenario",
        nargs="?",
        default=None,
        help="scenario name or TOML file (default: the default scenario)",
    )
    parser.add_argument(
        "--orders", default="1:20", help="orders 'A:B' (inclusive) or 'n1,n2,...' (default 1:20)"
    )
    parser.add_argument(
        "--speeds-km-h",
        default=None,
        help="speeds 'A:B:S' (stop included), 'A:B' or 'v1,v2,...' [km/h] (default: the "
        "scenario's speed)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="scenario parameter (repeatable), as for 'railmbs run'",
    )
    parser.add_argument(
        "--harmonics",
        type=int,
        default=2,
        help="spin harmonics of the harmonic balance (default 2)",
    )
    parser.add_argument(
        "--second-order",
        choices=("auto", "on", "off"),
        default="auto",
        help="quadratic terms (transfer n -> 2n, extra mean wear): 'auto' computes them for up "
        "to 3 speeds (default)",
    )
    parser.add_argument(
        "--plot",
        default=None,
        metavar="FILE",
        help="save the growth rate over the order (first speed) to FILE; with several speeds "
        "also the stability map to FILE's stem + '_map'",
    )
    parser.add_argument("--json", action="store_true", help="print JSON (last line)")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")


def run(args: argparse.Namespace) -> int:
    from railmbs.core.runner import default_scenario_name
    from railmbs.core.scenario import parse_overrides
    from railmbs.plugins.wear_frictional_power.stability import (
        parse_orders,
        parse_speeds,
        wear_stability,
    )

    name = args.scenario or default_scenario_name()
    orders = parse_orders(args.orders)
    speeds = parse_speeds(args.speeds_km_h) if args.speeds_km_h else None
    if args.harmonics < 0:
        raise InputError(f"wear-stability: field '--harmonics' must be >= 0, got {args.harmonics}")
    n_speeds = 1 if speeds is None else len(speeds)
    second = {"on": True, "off": False}.get(args.second_order, n_speeds <= 3)

    def progress(msg: str) -> None:
        if not args.quiet:
            print(f"wear-stability: {msg}", file=sys.stderr, flush=True)

    res = wear_stability(
        name,
        orders,
        speeds,
        overrides=parse_overrides(args.set, "wear-stability: --set"),
        harmonics=args.harmonics,
        second_order=second,
        progress=progress,
    )
    plots: list[str] = []
    if args.plot:
        path = Path(args.plot)
        path.parent.mkdir(parents=True, exist_ok=True)
        res.plot_orders(str(path))
        plots.append(str(path))
        if len(res.speeds_km_h) > 1:
            mpath = path.with_name(path.stem + "_map" + (path.suffix or ".png"))
            res.plot_map(str(mpath))
            plots.append(str(mpath))
    out = res.as_dict()
    out["plots"] = plots
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"wear stability of '{res.scenario}' (growth per 10^4 km, physical distance)")
    for a in res.analyses:
        print(f"  {a.speed_km_h:g} km/h: mean radius loss {a.mean_radius_loss_mm_per_10000_km} mm")
        for o in a.orders:
            rates = ", ".join(
                f"{g:+.3g} ({p})" for g, p in zip(o.growth_rate_per_10000_km, o.pattern)
            )
            extra = f"; to 2n {max(o.transfer_to_2n):.3g}/(mm 10^4 km)" if o.transfer_to_2n else ""
            print(f"    order {o.order:3d}: {rates}{extra}")
    for p in plots:
        print(f"  plot: {p}")
    return 0
