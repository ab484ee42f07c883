"""``railmbs reproduce paper``: the paper's §6 results as independent tasks, and a report.

Each task is a plain, picklable description (:class:`Task`) executed by :func:`run_task` in a
worker process; the tasks go through a ``concurrent.futures`` executor (local processes by
default), so a distributed engine with the same interface (e.g. ``dask.distributed.Client``'s
``submit``/``result``) can run them unchanged. A task runs railmbs's own command line in a
subprocess and returns its JSON, which keeps workers independent of each other's compiled state.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from railmbs.core.errors import InputError

#: What the paper states for each study (§6; Figs. 11-17).
PAPER = {
    "campbell": "bending modes split into forward and backward whirl; torsion independent of speed (Fig. 11)",
    "ice1-oor1": {
        "radius_loss_mm": 0.4,
        "final_amplitude_mm": 0.2,
        "dominant_order_end": 2,
        "statement": "order 1 turns into order 2 (Fig. 12)",
    },
    "ice1-oor2": {
        "radius_loss_mm": 0.4,
        "final_amplitude_mm": 0.4,
        "dominant_order_end": 2,
        "statement": "order 2 stable, accelerated growth (Fig. 13)",
    },
    "ice1-oor3": {
        "radius_loss_mm": 0.7,
        "final_amplitude_mm": 0.1,
        "dominant_order_end": 3,
        "statement": "highest overall wear, slow amplitude growth (Fig. 14)",
    },
    "ice1-oor5": {
        "radius_loss_mm": None,
        "final_amplitude_mm": 0.2,
        "dominant_order_end": 5,
        "statement": "order 5 stable like order 2 (Fig. 15)",
    },
    "ice1-static-unbalance": {
        "dominant_order_end": 1,
        "statement": "first order emerges; small influence (Fig. 16)",
    },
    "ice1-dynamic-unbalance": {
        "dominant_order_end": 1,
        "statement": "first order emerges about 3x faster than static (Fig. 17)",
    },
}

WEAR_SCENARIOS = (
    "ice1-oor1",
    "ice1-oor2",
    "ice1-oor3",
    "ice1-oor5",
    "ice1-static-unbalance",
    "ice1-dynamic-unbalance",
)

#: The order of the initial out-of-roundness of each scenario (Figs. 12-15).
INITIAL_ORDER = {"ice1-oor1": 1, "ice1-oor2": 2, "ice1-oor3": 3, "ice1-oor5": 5}

#: The model sets that ``reproduce paper`` runs: the physical default (free rolling) and the
#: calibrated set ``calibration = "paper"`` (scenario files ``ice1-paper-*``; docs/studies.md).
SETS = {
    "free": {s: s for s in WEAR_SCENARIOS},
    "paper": {s: s.replace("ice1-", "ice1-paper-", 1) for s in WEAR_SCENARIOS},
}


@dataclass(frozen=True)
class Task:
    """One independent piece of the reproduction."""

    kind: str  #: "campbell" or "wear"
    name: str
    out_dir: str
    distance_km: float | None = None
    extra: tuple[str, ...] = field(default_factory=tuple)
    scenario: str | None = None  #: scenario to run (default: ``name``)


def _railmbs(args: Sequence[str], timeout_s: float | None = None) -> dict[str, Any]:
    env = dict(os.environ)
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout_s,
    )
    if out.returncode != 0:
        raise RuntimeError(
            f"railmbs {' '.join(args)} failed ({out.returncode}): {out.stderr.strip()[-2000:]}"
        )
    return json.loads(out.stdout)


def run_task(task: Task) -> dict[str, Any]:
    """Execute one task; returns its JSON summary (with wall time)."""
    t0 = time.perf_counter()
    out = Path(task.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if task.kind == "campbell":
        data = _railmbs(
            [
                "campbell",
                "--model",
                "ice1-ba14",
                "--speed-kmh",
                "0:300:10",
                "--json",
                "--plot",
                str(out / "fig11_campbell.png"),
                *task.extra,
            ]
        )
    elif task.kind == "wear":
        result = out / f"{task.name}.h5"
        args = [
            "run",
            task.scenario or task.name,
            "-o",
            str(result),
            "--overwrite",
            "--quiet",
            "--json",
            *task.extra,
        ]
        if task.distance_km is not None:
            args += ["--distance-km", str(task.distance_km)]
        run = _railmbs(args)
        report = _railmbs(["report", str(result), "--json", "--plots", str(out / task.name)])
        data = {"run": run, "report": report}
    else:
        raise InputError(f"reproduce: unknown task kind '{task.kind}'")
    data["wall_s"] = time.perf_counter() - t0
    data["task"] = asdict(task)
    return data


def tasks_for(
    out_dir: str | Path,
    distance_km: float | None = None,
    scenarios: Sequence[str] = WEAR_SCENARIOS,
    sets: Sequence[str] = ("free", "paper"),
) -> list[Task]:
    """The paper's tasks: Fig. 11 and the six wear scenarios of each model set in ``sets``."""
    out = str(out_dir)
    for name in sets:
        if name not in SETS:
            raise InputError(f"reproduce: unknown set '{name}'; valid: {', '.join(SETS)}")
    wear = [Task("wear", SETS[k][s], out, distance_km) for k in sets for s in scenarios]
    return [Task("campbell", "campbell", out)] + wear


def run_all(
    tasks: Sequence[Task],
    jobs: int = 1,
    executor: Executor | None = None,
    progress: Callable[[Task, dict[str, Any] | None, BaseException | None], None] | None = None,
) -> dict[str, dict[str, Any]]:
    """Run ``tasks`` through ``executor`` (default: ``jobs`` local processes)."""
    own = executor is None
    if own:
        executor = (
            ProcessPoolExecutor(max_workers=jobs) if jobs > 1 else ThreadPoolExecutor(max_workers=1)
        )
    results: dict[str, dict[str, Any]] = {}
    try:
        futures = {executor.submit(run_task, t): t for t in tasks}
        for fut, task in futures.items():
            try:
                results[task.name] = fut.result()
                if progress:
                    progress(task, results[task.name], None)
            except Exception as exc:  # a failed task is reported, the others go on
                results[task.name] = {"error": str(exc), "task": asdict(task)}
                if progress:
                    progress(task, None, exc)
    finally:
        if own:
            executor.shutdown()
    return results


# ----------------------------------------------------------------------------- report
def _fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def _wear_row(name: str, data: dict[str, Any]) -> dict[str, Any]:
    wheels = data["report"]["wheels"]
    w = wheels.get("wheel_right") or next(iter(wheels.values()))
    hist = w["history"]
    amps = np.asarray(hist["order_amplitudes_mm"])
    dist = np.asarray(hist["equivalent_distance_km"])
    base = next((b for b in WEAR_SCENARIOS if SETS["paper"][b] == name), name)
    n0 = INITIAL_ORDER.get(base)
    growth = None
    if n0 and amps.size and dist[-1] > 0 and amps.shape[1] >= n0 and amps[0, n0 - 1] > 0:
        # exponential growth rate of the initial order over the run [1/10^4 km]
        growth = float(np.log(amps[-1, n0 - 1] / amps[0, n0 - 1]) / dist[-1] * 1e4)
    return {
        "initial_order_growth_per_1e4km": growth,
        "radius_loss_mm": w["mean_radius_loss_mm"],
        "peak_to_peak_mm": w["peak_to_peak_mm"],
        "dominant_order_end": w["dominant_order"],
        "final_amplitude_mm": float(amps[-1].max()) if amps.size else None,
        "order1_growth_mm_per_1000km": (
            float((amps[-1, 0] - amps[0, 0]) / max(dist[-1], 1e-9) * 1000.0)
            if amps.size and dist[-1] > 0
            else None
        ),
        "equivalent_distance_km": float(dist[-1]) if dist.size else 0.0,
        "plots": data["report"].get("plots", []),
    }


def write_report(results: dict[str, dict[str, Any]], out_dir: str | Path) -> Path:
    """``DIR/report.md``: the model's results beside the paper's statements."""
    out = Path(out_dir)
    lines = [
        "# railmbs: the paper's §6 reproduced",
        "",
        "Model: ICE 1 BA 14-like elastic wheelset (beam-level SID, 7 modes), primary suspension, "
        "moving two-mass track, S1002/UIC60 1:40 with Hertz + FASTSIM, Krause-Poll wear with "
        "c_w = 10 000 and n̄ = 10 (see docs/studies.md). Values are what the model gives; "
        "differences are discussed in docs/studies.md.",
        "",
    ]
    camp = results.get("campbell")
    lines += ["## Fig. 11: eigenfrequencies over speed", ""]
    if camp and "error" not in camp:
        lines += ["| mode | whirl | f at 0 km/h [Hz] | f at 300 km/h [Hz] |", "|---|---|---|---|"]
        for mode in camp.get("modes", []):
            f = mode["frequency_hz"]
            lines.append(
                f"| {mode['label']} | {mode.get('whirl') or '–'} | {f[0]:.1f} | {f[-1]:.1f} |"
            )
        lines += ["", f"Paper: {PAPER['campbell']}.", "", "![Campbell](fig11_campbell.png)", ""]
    else:
        lines += [f"failed: {camp.get('error') if camp else 'not run'}", ""]
    lines += [
        "## Figs. 12-17: wear development",
        "",
        "Right wheel. Two model sets: **free** (the freely rolling wheelset, the physical "
        "default) and **paper** (calibrated: prescribed spin, one parameter fitted on the mean "
        "radius loss of Fig. 13 only; all other numbers are predictions).",
        "",
        "| scenario | set | eq. distance [km] | radius loss [mm] (paper) | final amplitude [mm] "
        "(paper) | dominant order at end (paper) | growth of the initial order [1/10^4 km] | "
        "order-1 growth [mm/1000 km] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    growth: dict[str, dict[str, Any]] = {}
    for base in WEAR_SCENARIOS:
        paper = PAPER[base]
        for set_name, names in SETS.items():
            name = names[base]
            data = results.get(name)
            if data is None:
                continue
            if "error" in data:
                lines.append(f"| {base} | {set_name} | failed: {data['error'][:200]} | | | | | |")
                continue
            row = _wear_row(name, data)
            growth.setdefault(set_name, {})[base] = row["order1_growth_mm_per_1000km"]
            lines.append(
                f"| {base} | {set_name} | {row['equivalent_distance_km']:.0f} | "
                f"{_fmt(row['radius_loss_mm'])} ({_fmt(paper.get('radius_loss_mm'), 1)}) | "
                f"{_fmt(row['final_amplitude_mm'])} ({_fmt(paper.get('final_amplitude_mm'), 1)}) | "
                f"{row['dominant_order_end']} ({paper.get('dominant_order_end')}) | "
                f"{_fmt(row['initial_order_growth_per_1e4km'], 3)} | "
                f"{_fmt(row['order1_growth_mm_per_1000km'], 5)} |"
            )
    lines.append("")
    for name in WEAR_SCENARIOS:
        lines.append(f"- {name}: paper: {PAPER[name]['statement']}")
    for set_name, g in growth.items():
        s_, d_ = g.get("ice1-static-unbalance"), g.get("ice1-dynamic-unbalance")
        if s_ and d_ and s_ > 0:
            lines += [
                "",
                f"Set {set_name}: dynamic vs static unbalance, order-1 growth ratio: "
                f"{d_ / s_:.2f} (paper: about 3).",
            ]
    lines += ["", "## Figures", ""]
    for name in [n for names in SETS.values() for n in names.values()]:
        data = results.get(name)
        if data and "error" not in data:
            for p in data["report"].get("plots", []):
                lines.append(
                    f"![{name}]({Path(p).relative_to(out) if Path(p).is_relative_to(out) else p})"
                )
    lines += ["", "## Wall times", ""]
    for name, data in results.items():
        lines.append(f"- {name}: {data.get('wall_s', float('nan')):.1f} s")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    (out / "results.json").write_text(json.dumps(results, indent=2, default=float))
    return path


def configure(parser) -> None:
    parser.add_argument(
        "what",
        choices=["paper", "sensitivity", "wear-stability"],
        help="paper: Fig. 11 and the wear studies of both model sets; sensitivity: the "
        "mechanisms of steady creepage over their ranges (docs/studies.md); wear-stability: "
        "frequency-domain maps, mechanism scan and unbalances (docs/wear_stability.md)",
    )
    parser.add_argument("-o", "--output", default="reproduce", help="output directory")
    parser.add_argument("--jobs", type=int, default=1, help="parallel worker processes")
    parser.add_argument(
        "--distance-km",
        type=float,
        default=None,
        help="equivalent distance of each wear run [km] (default: the paper's 73 600)",
    )
    parser.add_argument(
        "--only", default=None, help="comma-separated subset of tasks (campbell, ice1-oor1, ...)"
    )
    parser.add_argument(
        "--sets",
        default="free,paper",
        help="model sets to run: free (free rolling, default model), paper (calibrated); "
        "default both",
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        help="run the tasks on an existing Dask scheduler (address or scheduler file); with "
        "--jobs > 1 and dask installed a local Dask cluster is used",
    )
    parser.add_argument(
        "--speeds-km-h",
        default=None,
        help="wear-stability: speeds of the maps 'A:B:S' [km/h] (default 100:300:10)",
    )
    parser.add_argument(
        "--orders", default=None, help="wear-stability: orders of the maps 'A:B' (default 1:40)"
    )
    parser.add_argument(
        "--no-time-domain",
        action="store_true",
        help="wear-stability: skip the time-domain checks (about 2 minutes)",
    )


def run(args) -> int:
    if args.what == "wear-stability":
        from railmbs.plugins.studies_ice1.stability_study import run_wear_stability_study

        return run_wear_stability_study(args)
    if args.what == "sensitivity":
        from railmbs.plugins.studies_ice1.sensitivity import run_sensitivity

        return run_sensitivity(args)
    if args.jobs < 1:
        raise InputError(f"reproduce: --jobs must be >= 1, got {args.jobs}")
    if args.distance_km is not None and not args.distance_km > 0:
        raise InputError(f"reproduce: --distance-km must be > 0, got {args.distance_km}")
    sets = [x.strip() for x in str(getattr(args, "sets", "free,paper")).split(",") if x.strip()]
    tasks = tasks_for(Path(args.output).resolve(), args.distance_km, sets=sets)
    if args.only:
        keep = {s.strip() for s in args.only.split(",")}
        unknown = keep - {t.name for t in tasks}
        if unknown:
            raise InputError(
                f"reproduce: unknown task '{sorted(unknown)[0]}' in --only; valid: "
                f"{', '.join(t.name for t in tasks)}"
            )
        tasks = [t for t in tasks if t.name in keep]

    def progress(task, data, exc):
        status = "failed: " + str(exc)[:200] if exc else f"done in {data['wall_s']:.1f} s"
        print(f"{task.name}: {status}", file=sys.stderr, flush=True)

    scheduler = getattr(args, "scheduler", None)
    from railmbs.core.sweep import _client, dask_available

    if scheduler or (args.jobs > 1 and dask_available()):
        # the sweep's engine: a LocalCluster of --jobs workers, or an existing scheduler
        client, cluster = _client(args.jobs, scheduler)
        try:
            executor = client.get_executor(pure=False, retries=2)
            results = run_all(tasks, executor=executor, progress=progress)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    else:
        results = run_all(tasks, jobs=args.jobs, progress=progress)
    path = write_report(results, Path(args.output))
    print(f"report: {path}")
    failed = [k for k, v in results.items() if "error" in v]
    return 1 if failed else 0
