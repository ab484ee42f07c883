"""``railmbs critical-speed VEHICLE.toml [--json]``: the linear critical speed of a vehicle file."""

from __future__ import annotations

import argparse
import json

from railmbs.core.errors import InputError


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("vehicle", help="vehicle description file (TOML; docs/vehicles.md)")
    p.add_argument("--v-min-m-s", type=float, default=None, help="lowest speed [m/s]")
    p.add_argument("--v-max-m-s", type=float, default=None, help="highest speed [m/s]")
    p.add_argument("--n-speeds", type=int, default=None, help="speeds of the scan (default 25)")
    p.add_argument("--plot", metavar="FILE.png", default=None, help="write the root locus")
    p.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args: argparse.Namespace) -> int:
    from railmbs.core.stability import linear_critical_speed
    from railmbs.plugins.vehicle_dynamics.vehicle_file import read_vehicle_file, vehicle_factory

    data = read_vehicle_file(args.vehicle)
    analysis = dict(data.get("analysis", {}))
    unknown = sorted(set(analysis) - {"v_min_m_s", "v_max_m_s", "n_speeds"})
    if unknown:
        raise InputError(f"{args.vehicle}: unknown key 'analysis.{unknown[0]}'")
    v_min = args.v_min_m_s if args.v_min_m_s is not None else analysis.get("v_min_m_s")
    v_max = args.v_max_m_s if args.v_max_m_s is not None else analysis.get("v_max_m_s")
    n = args.n_speeds if args.n_speeds is not None else analysis.get("n_speeds", 25)
    if v_min is None or v_max is None:
        raise InputError(
            f"{args.vehicle}: the speed range is missing (keys 'analysis.v_min_m_s' and "
            "'analysis.v_max_m_s', or --v-min-m-s/--v-max-m-s)"
        )
    res = linear_critical_speed(vehicle_factory(data), v_min, v_max, n_speeds=n)
    if args.plot:
        res.plot(path=args.plot)
    out = res.as_dict()
    out["vehicle"] = args.vehicle
    if args.json:
        print(json.dumps(out))
    elif res.critical_speed_m_s is None:
        print(f"{args.vehicle}: stable from {v_min:g} to {v_max:g} m/s")
    else:
        print(
            f"{args.vehicle}: linear critical speed {res.critical_speed_m_s:.3f} m/s "
            f"({res.critical_speed_m_s * 3.6:.1f} km/h), mode at {res.frequency_hz:.3f} Hz: "
            + ", ".join(f"{k} {v:.2f}" for k, v in res.mode.items())
        )
    return 0
