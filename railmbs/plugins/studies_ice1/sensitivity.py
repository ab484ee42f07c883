"""Sensitivity of wear and out-of-roundness growth to the mechanisms of steady creepage.

``railmbs reproduce sensitivity [--jobs N] [--distance-km X] [-o DIR]`` runs the ICE 1
scenarios with each mechanism option of :func:`~railmbs.plugins.studies_ice1.model.
build_vehicle` over its plausible range (:data:`GRID`), through the executor of
``reproduce paper``, and writes ``DIR/sensitivity.md``, ``DIR/sensitivity.json`` and
``DIR/sensitivity.png`` (mean radius loss and growth rate of the initial order per variant).
The default distance is a tenth of the paper's (7 360 km equivalent) for a fast scan; the
chosen points are confirmed over the full distance by ``reproduce paper``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from railmbs.core.errors import InputError
from railmbs.plugins.studies_ice1.reproduce import INITIAL_ORDER, Task, run_all

#: (label, parameter overrides); the first entry is the free-rolling reference.
GRID: tuple[tuple[str, dict[str, Any]], ...] = (
    ("free rolling", {}),
    (
        "spin, r_ref = r0 - 0.15 mm",
        {"spin": "prescribed", "spin_reference_radius_offset_m": -1.5e-4},
    ),
    (
        "spin, r_ref = r0 - 0.10 mm",
        {"spin": "prescribed", "spin_reference_radius_offset_m": -1.0e-4},
    ),
    (
        "spin, r_ref = r0 - 0.05 mm",
        {"spin": "prescribed", "spin_reference_radius_offset_m": -5.0e-5},
    ),
    ("spin, r_ref = r0", {"spin": "prescribed"}),
    (
        "spin, r_ref = r0 fixed (no wear follow)",
        {"spin": "prescribed", "spin_reference_follows_wear": False},
    ),
    ("brake 1 kN m", {"brake_torque_n_m": 1000.0}),
    ("brake 2 kN m", {"brake_torque_n_m": 2000.0}),
    ("brake 4 kN m", {"brake_torque_n_m": 4000.0}),
    ("yaw 0.1 mrad", {"yaw_misalignment_rad": 1.0e-4}),
    ("yaw 0.2 mrad", {"yaw_misalignment_rad": 2.0e-4}),
    ("yaw 0.4 mrad", {"yaw_misalignment_rad": 4.0e-4}),
    ("lateral 1 mm", {"lateral_offset_m": 1.0e-3}),
    ("lateral 2 mm", {"lateral_offset_m": 2.0e-3}),
    ("lateral 4 mm", {"lateral_offset_m": 4.0e-3}),
    ("modal damping 0.5 %", {"modal_damping_ratio": 0.005}),
    ("modal damping 2 %", {"modal_damping_ratio": 0.02}),
    ("spin r0, damping 0.5 %", {"spin": "prescribed", "modal_damping_ratio": 0.005}),
    ("spin r0, damping 2 %", {"spin": "prescribed", "modal_damping_ratio": 0.02}),
    ("spin r0, threshold 4e-6 W/m2", {"spin": "prescribed", "wear_threshold_w_m2": 4.0e-6}),
    (
        "spin r0, band 40 mm",
        {"spin": "prescribed", "wear_width_mode": "band", "wear_band_width_m": 0.04},
    ),
)
SCENARIOS = ("ice1-oor2", "ice1-oor3")


def _set_args(overrides: dict[str, Any]) -> tuple[str, ...]:
    out = []
    for k, v in overrides.items():
        val = (
            json.dumps(v)
            if isinstance(v, str)
            else ("true" if v is True else "false" if v is False else repr(v))
        )
        out += ["--set", f"{k}={val}"]
    return tuple(out)


def tasks(out_dir: Path, distance_km: float, scenarios=SCENARIOS) -> list[Task]:
    """One wear task per (scenario, grid point)."""
    out = []
    for scen in scenarios:
        for i, (_, over) in enumerate(GRID):
            out.append(
                Task("wear", f"{scen}__v{i:02d}", str(out_dir), distance_km, _set_args(over), scen)
            )
    return out


def summarise(results: dict[str, dict[str, Any]], scenarios=SCENARIOS) -> list[dict[str, Any]]:
    """Rows: scenario, variant, mean radius loss [mm], initial-order amplitude and growth."""
    rows = []
    for scen in scenarios:
        n0 = INITIAL_ORDER.get(scen, 1)
        for i, (label, over) in enumerate(GRID):
            data = results.get(f"{scen}__v{i:02d}")
            row: dict[str, Any] = {"scenario": scen, "variant": label, "overrides": over}
            if not data or "error" in data:
                row["error"] = (data or {}).get("error", "not run")
                rows.append(row)
                continue
            w = data["report"]["wheels"]["wheel_right"]
            hist = w["history"]
            amps = np.asarray(hist["order_amplitudes_mm"])
            dist = np.asarray(hist["equivalent_distance_km"])
            a0, a1 = float(amps[0, n0 - 1]), float(amps[-1, n0 - 1])
            row.update(
                mean_radius_loss_mm=float(w["mean_radius_loss_mm"]),
                initial_order=n0,
                initial_order_amplitude_mm=a1,
                growth_per_1e4km=float(np.log(a1 / a0) / dist[-1] * 1e4) if a0 > 0 else None,
                dominant_order=int(w["dominant_order"]),
                equivalent_distance_km=float(dist[-1]),
                largest_other_order=int(
                    1 + np.argmax(np.where(np.arange(amps.shape[1]) == n0 - 1, -1, amps[-1]))
                ),
            )
            rows.append(row)
    return rows


def write(rows: list[dict[str, Any]], out_dir: Path) -> Path:
    """``sensitivity.md``, ``.json`` and ``.png`` in ``out_dir``."""
    lines = [
        "# Sensitivity of wear to the mechanisms of steady creepage",
        "",
        "Right wheel; growth: exponential rate of the initial order's amplitude [1/10^4 km].",
        "",
        "| scenario | variant | eq. km | mean loss [mm] | initial order amp. [mm] | growth | "
        "dominant order | largest other order |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "error" in r:
            lines.append(
                f"| {r['scenario']} | {r['variant']} | failed: {r['error'][:120]} | | | | | |"
            )
            continue
        g = r["growth_per_1e4km"]
        lines.append(
            f"| {r['scenario']} | {r['variant']} | {r['equivalent_distance_km']:.0f} | "
            f"{r['mean_radius_loss_mm']:.4f} | {r['initial_order_amplitude_mm']:.4f} | "
            f"{'–' if g is None else f'{g:+.3f}'} | {r['dominant_order']} | {r['largest_other_order']} |"
        )
    path = out_dir / "sensitivity.md"
    path.write_text("\n".join(lines) + "\n")
    (out_dir / "sensitivity.json").write_text(json.dumps(rows, indent=1, default=float))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        scens = sorted({r["scenario"] for r in rows})
        fig, axes = plt.subplots(1, 2, figsize=(13, 0.32 * len(GRID) + 2), sharey=True)
        labels = [g[0] for g in GRID]
        ypos = np.arange(len(labels))
        for k, scen in enumerate(scens):
            rs = {r["variant"]: r for r in rows if r["scenario"] == scen and "error" not in r}
            loss = [rs[lab]["mean_radius_loss_mm"] if lab in rs else np.nan for lab in labels]
            gr = [
                (rs[lab]["growth_per_1e4km"] or np.nan) if lab in rs else np.nan for lab in labels
            ]
            off = (k - 0.5 * (len(scens) - 1)) * 0.35
            axes[0].barh(ypos + off, loss, height=0.35, label=scen)
            axes[1].barh(ypos + off, gr, height=0.35, label=scen)
        axes[0].set_xscale("log")
        axes[0].set_xlabel("mean radius loss [mm]")
        axes[1].set_xlabel("growth of the initial order [1/10^4 km]")
        axes[1].axvline(0.0, color="k", lw=0.8)
        axes[0].set_yticks(ypos, labels)
        axes[0].invert_yaxis()
        axes[0].legend()
        fig.tight_layout()
        fig.savefig(out_dir / "sensitivity.png", dpi=110)
        plt.close(fig)
    except Exception as exc:  # plotting is a convenience; the table is the result
        print(f"sensitivity: no plot ({exc})", file=sys.stderr)
    return path


def run_sensitivity(args) -> int:
    if args.jobs < 1:
        raise InputError(f"reproduce: --jobs must be >= 1, got {args.jobs}")
    dist = 7360.0 if args.distance_km is None else float(args.distance_km)
    if not dist > 0:
        raise InputError(f"reproduce: --distance-km must be > 0, got {args.distance_km}")
    out = Path(args.output).resolve()
    out.mkdir(parents=True, exist_ok=True)
    ts = tasks(out, dist)
    if args.only:
        keep = {s.strip() for s in args.only.split(",")}
        ts = [t for t in ts if t.scenario in keep or t.name in keep]

    def progress(task, data, exc):
        status = "failed: " + str(exc)[:200] if exc else f"done in {data['wall_s']:.1f} s"
        print(f"{task.name}: {status}", file=sys.stderr, flush=True)

    results = run_all(ts, jobs=args.jobs, progress=progress)
    path = write(summarise(results), out)
    print(f"report: {path}")
    return 0
