"""The wear stability of the ICE 1 scenarios: maps, mechanism scan, unbalances, validation.

``railmbs reproduce wear-stability [-o DIR] [--speeds-km-h A:B:S] [--orders A:B]
[--no-time-domain]`` writes ``DIR/wear_stability.md``, ``DIR/wear_stability.json`` and the
figures ``DIR/wear_stability_map_{free,paper}.png``, ``DIR/wear_stability_orders.png``,
``DIR/wear_stability_validation.png``:

1. the stability maps (speed x order) of the free-rolling model and of the calibrated set;
2. the growth of orders 1, 2, 3, 5 (both patterns) and the steady mean wear at 256 km/h for
   every mechanism variant of the sensitivity study (:data:`.sensitivity.GRID`), seconds each
   instead of minutes of time-domain wear;
3. order 1 from the static and the dynamic unbalance at 264 km/h per variant: the forced wear,
   its pattern and the amplitude after 73 600 km of the linear loop, and their ratio (the
   paper's Figs. 16-17 report about 3);
4. the frequency-domain rate against short time-domain runs (c_w = 1e5) for the initial order
   of oor1, oor2, oor3, oor5 in both sets.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

#: Orders whose growth is tabulated per mechanism.
TABLE_ORDERS = (1, 2, 3, 5)
#: The paper's distance [km] for the unbalance amplitudes.
PAPER_DISTANCE_KM = 73600.0
#: Time-domain checks: (scenario, initial order, windows at c_w = 1e5).
TIME_DOMAIN_CHECKS = (
    ("ice1-oor1", 1, 12),
    ("ice1-oor2", 2, 12),
    ("ice1-oor3", 3, 12),
    ("ice1-oor5", 5, 12),
    ("ice1-paper-oor1", 1, 8),
    ("ice1-paper-oor2", 2, 8),
    ("ice1-paper-oor3", 3, 8),
    ("ice1-paper-oor5", 5, 8),
)


def _rate(order_result, pattern: str) -> float:
    if pattern in order_result.pattern:
        return order_result.growth_rate_per_10000_km[order_result.pattern.index(pattern)]
    return float("nan")


def mechanism_scan(progress=None) -> list[dict[str, Any]]:
    """Growth per order and unbalance response of every sensitivity variant (frequency domain)."""
    from railmbs.core.errors import RailmbsError
    from railmbs.plugins.studies_ice1.sensitivity import GRID
    from railmbs.plugins.wear_frictional_power.stability import wear_stability

    rows = []
    for label, over in GRID:
        t0 = time.perf_counter()
        try:
            row = _mechanism_row(label, over, wear_stability)
        except RailmbsError as exc:  # reported in the table, the scan goes on
            row = {"variant": label, "overrides": over, "error": str(exc)}
        row["wall_s"] = time.perf_counter() - t0
        rows.append(row)
        if progress:
            progress(f"{label}: {row['wall_s']:.1f} s" + (" (failed)" if "error" in row else ""))
    return rows


def _mechanism_row(label, over, wear_stability) -> dict[str, Any]:
    """Growth per order at 256 km/h and the unbalance response of one variant."""
    res = wear_stability("ice1-oor2", TABLE_ORDERS, overrides=over, second_order=True)
    a = res.analyses[0]
    row: dict[str, Any] = {
        "variant": label,
        "overrides": over,
        "mean_radius_loss_mm_per_10000_km": a.mean_radius_loss_mm_per_10000_km[1],
        "orders": {},
    }
    for o in a.orders:
        row["orders"][str(o.order)] = {
            "growth_per_10000_km": o.growth_rate_per_10000_km,
            "pattern": o.pattern,
            "in_phase_per_10000_km": _rate(o, "in-phase"),
            "anti_phase_per_10000_km": _rate(o, "anti-phase"),
            "largest_per_10000_km": max(o.growth_rate_per_10000_km),
            "transfer_to_2n": o.transfer_to_2n,
        }
    unb = {}
    for kind in ("static", "dynamic"):
        r = wear_stability(f"ice1-{kind}-unbalance", [1], overrides=over, second_order=False)
        o = r.analyses[0].orders[0]
        unb[kind] = {
            "forced_wear_mm_per_10000_km": o.forced_wear_mm_per_10000_km[1],
            "forced_pattern": o.forced_pattern,
            "order1_after_73600_km_mm": 1e3 * float(o.amplitude_after_km(PAPER_DISTANCE_KM)[1]),
        }
    unb["dynamic_over_static"] = (
        unb["dynamic"]["order1_after_73600_km_mm"] / unb["static"]["order1_after_73600_km_mm"]
    )
    row["unbalance"] = unb
    return row


def time_domain_checks(progress=None) -> list[dict[str, Any]]:
    """Frequency-domain rate of the initial order against a short time-domain run."""
    from railmbs.core.results import Result
    from railmbs.core.runner import execute
    from railmbs.core.scenario import load
    from railmbs.plugins.wear_frictional_power.report import wheel_report
    from railmbs.plugins.wear_frictional_power.stability import wear_stability

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, order, windows in TIME_DOMAIN_CHECKS:
            fd = wear_stability(name, [order], second_order=False).analyses[0].orders[0]
            rate = _rate(fd, "in-phase")
            sc = load(name, {"c_w": 1e5})
            out = Path(tmp) / f"{name}.h5"
            execute(sc, out, windows=windows)
            hist = wheel_report(Result(out), "wheel_right", "radius_deviation_m.wheel_right")[
                "history"
            ]
            amps = np.array(hist["order_amplitudes_mm"])[:, order - 1]
            dist = hist["equivalent_distance_km"][-1]
            td = math.log(amps[-1] / amps[0]) / dist * 1e4
            rows.append(
                {
                    "scenario": name,
                    "order": order,
                    "frequency_domain_per_10000_km": rate,
                    "time_domain_per_10000_km": td,
                    "time_domain_distance_km": dist,
                    "ratio": td / rate if rate else float("nan"),
                }
            )
            if progress:
                progress(f"time domain {name}: fd {rate:.4f}, td {td:.4f}")
    return rows


def plot_validation(data: dict[str, Any], path: Path) -> Path | None:
    """Frequency-domain growth over the order at 256 km/h (in phase) with the time-domain
    rates of the initial orders, both model sets."""
    if not data.get("time_domain"):
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for tag, color in (("free", "C0"), ("paper", "C3")):
        rows = data["maps"][tag].get("at_256_km_h") or []
        n = [o["order"] for o in rows if o["order"] <= 12]
        g = [
            dict(zip(o["pattern"], o["growth_rate_per_10000_km"])).get("in-phase", float("nan"))
            for o in rows
            if o["order"] <= 12
        ]
        ax.plot(n, g, "-", color=color, label=f"frequency domain, {tag} (in phase)")
        td = [r for r in data["time_domain"] if ("paper" in r["scenario"]) == (tag == "paper")]
        ax.plot(
            [r["order"] for r in td],
            [r["time_domain_per_10000_km"] for r in td],
            "o",
            color=color,
            mfc="none",
            ms=8,
            label=f"time domain, {tag} (c_w = 1e5)",
        )
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("out-of-roundness order n [-]")
    ax.set_ylabel("growth rate [1/(10⁴ km)]")
    ax.set_title("ICE 1 at 256 km/h: frequency domain against the time-domain wear loop")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def _fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return f"{v:.{digits}g}"


def _cell(o: dict[str, Any]) -> str:
    """``in-phase / anti-phase`` rates, or the two rates (largest first, ``*``) for mixed
    left/right patterns of an asymmetric variant."""
    ip, ap = o["in_phase_per_10000_km"], o["anti_phase_per_10000_km"]
    if math.isfinite(ip) and math.isfinite(ap):
        return f"{_fmt(ip)} / {_fmt(ap)}"
    g = o.get("growth_per_10000_km") or [o["largest_per_10000_km"]]
    return " / ".join(_fmt(v) for v in g) + " *"


def write_report(data: dict[str, Any], out: Path) -> Path:
    lines = ["# Wear stability of the ICE 1 scenarios (frequency domain)", ""]
    lines += [
        "Growth rates per 10^4 km of physical distance (c_w removed); "
        "`railmbs reproduce wear-stability`.",
        "",
        "## Mechanisms at 256 km/h (order: in-phase / anti-phase growth)",
        "",
        "`*`: the variant is not left/right symmetric; the two rates of its mixed patterns, "
        "largest first. Unbalances at 264 km/h, order 1 of the linear loop after 73 600 km "
        "(`amplitude_after_km`, right wheel).",
        "",
        "| variant | mean loss [mm/10^4 km] | "
        + " | ".join(f"order {n}" for n in TABLE_ORDERS)
        + " | unbalance: order 1 after 73 600 km static / dynamic [mm] | dynamic/static |",
        "|---|---|" + "---|" * len(TABLE_ORDERS) + "---|---|",
    ]
    for r in data["mechanisms"]:
        if "error" in r:
            lines.append(f"| {r['variant']} | failed: {r['error'][:80]} |")
            continue
        cells = [_cell(r["orders"][str(n)]) for n in TABLE_ORDERS]
        u = r["unbalance"]
        lines.append(
            f"| {r['variant']} | {_fmt(r['mean_radius_loss_mm_per_10000_km'])} | "
            + " | ".join(cells)
            + f" | {_fmt(u['static']['order1_after_73600_km_mm'])} / "
            f"{_fmt(u['dynamic']['order1_after_73600_km_mm'])} | "
            f"{_fmt(u['dynamic_over_static'])} |"
        )
    if data.get("time_domain"):
        lines += [
            "",
            "## Against the time domain (initial order, in-phase, c_w = 1e5)",
            "",
            "| scenario | order | frequency domain | time domain | distance [km] | ratio |",
            "|---|---|---|---|---|---|",
        ]
        for r in data["time_domain"]:
            lines.append(
                f"| {r['scenario']} | {r['order']} | {_fmt(r['frequency_domain_per_10000_km'])} | "
                f"{_fmt(r['time_domain_per_10000_km'])} | {r['time_domain_distance_km']:.0f} | "
                f"{_fmt(r['ratio'])} |"
            )
    path = out / "wear_stability.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def run_wear_stability_study(args) -> int:
    from railmbs.plugins.wear_frictional_power.stability import (
        parse_orders,
        parse_speeds,
        wear_stability,
    )

    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    speeds = parse_speeds(getattr(args, "speeds_km_h", None) or "100:300:10")
    orders = parse_orders(getattr(args, "orders", None) or "1:40")

    def progress(msg: str) -> None:
        print(f"wear-stability: {msg}", file=sys.stderr, flush=True)

    data: dict[str, Any] = {"speeds_km_h": speeds, "orders": orders, "maps": {}}
    for tag, name in (("free", "ice1-oor3"), ("paper", "ice1-paper-oor3")):
        res = wear_stability(name, orders, speeds, second_order=False)
        res.plot_map(str(out / f"wear_stability_map_{tag}.png"))
        data["maps"][tag] = {
            "scenario": name,
            "largest_growth_per_10000_km": res.growth_map().tolist(),
        }
        progress(f"map {tag} in {res.wall_s:.1f} s")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4), sharey=False)
    for ax, (tag, name) in zip(axes, (("free", "ice1-oor3"), ("paper", "ice1-paper-oor3"))):
        res = wear_stability(name, orders, second_order=True)
        res.plot_orders(ax=ax)
        ax.set_title(f"{name} at {res.speeds_km_h[0]:g} km/h")
        data["maps"][tag]["at_256_km_h"] = res.as_dict()["orders"]
    fig.savefig(out / "wear_stability_orders.png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    data["mechanisms"] = mechanism_scan(progress)
    if not getattr(args, "no_time_domain", False):
        data["time_domain"] = time_domain_checks(progress)
    plot_validation(data, out / "wear_stability_validation.png")
    (out / "wear_stability.json").write_text(json.dumps(data, indent=1), encoding="utf-8")
    path = write_report(data, out)
    print(f"report: {path}")
    return 0
