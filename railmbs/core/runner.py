"""``railmbs run`` and ``railmbs resume``: scenario -> compiled model -> slow loop -> HDF5."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from railmbs.core.errors import InputError
from railmbs.core.registry import registry
from railmbs.core.results import Result, ResultWriter
from railmbs.core.scenario import Scenario, load, rebuild
from railmbs.core.slow_loop import LoopState, SlowLoop

#: The scenario ``railmbs run`` uses without an argument: the highest-priority registered
#: scenario flagged ``default`` (attribute on the factory), else this name.
FALLBACK_DEFAULT = "demo-wheel-wear"


def default_scenario_name() -> str:
    """Name of the default scenario: a factory with ``default_priority`` wins (highest first)."""
    scen = registry().scenarios
    flagged = [(getattr(f, "default_priority", None), n) for n, f in scen.items()]
    flagged = [(p, n) for p, n in flagged if p is not None]
    if flagged:
        return max(flagged)[1]
    if FALLBACK_DEFAULT in scen:
        return FALLBACK_DEFAULT
    raise InputError("no scenario registered; install a plugin that provides one")


class Progress:
    """One-line progress on stderr: windows, equivalent distance, ETA, a scenario figure."""

    def __init__(self, scenario: Scenario, start: int, total: int, quiet: bool):
        self.scenario = scenario
        self.start = start
        self.total = total
        self.quiet = quiet or not sys.stderr.isatty() and False
        self.t0 = time.perf_counter()
        self.quiet = quiet

    def __call__(self, k: int, diag: dict[str, float], wall: float) -> None:
        if self.quiet:
            return
        done = k + 1 - self.start
        left = self.total - (k + 1)
        rate = (time.perf_counter() - self.t0) / max(done, 1)
        km = (k + 1) * self.scenario.distance_per_window_m / 1000.0
        extra = ""
        for key, val in diag.items():
            if key.endswith("progress_value"):
                extra = f", {key.rsplit('.', 1)[0]} {val:.4g}"
        width = 24
        filled = int(width * (k + 1) / max(self.total, 1))
        bar = "#" * filled + "-" * (width - filled)
        dist = f", {km:,.0f} km eq." if self.scenario.distance_per_window_m else ""
        msg = f"\r[{bar}] window {k + 1}/{self.total}{dist}, ETA {left * rate:6.1f} s{extra}   "
        sys.stderr.write(msg)
        if k + 1 >= self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _summary(scenario: Scenario, path: Path, state: LoopState, wall: float) -> dict[str, Any]:
    res = Result(path)
    out: dict[str, Any] = {
        "scenario": scenario.name,
        "result": str(path),
        "windows_complete": res.n_windows,
        "windows_planned": scenario.windows,
        "simulated_time_s": res.n_windows * scenario.window_s,
        "equivalent_distance_km": res.n_windows * scenario.distance_per_window_m / 1000.0,
        "wall_s": wall,
    }
    if scenario.report is not None:
        out["report"] = scenario.report(res)
    return out


def _print_summary(summary: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary, indent=2, default=float))
        return
    print(
        f"scenario {summary['scenario']}: {summary['windows_complete']}/{summary['windows_planned']} windows, "
        f"{summary['simulated_time_s']:.4g} s simulated in {summary['wall_s']:.2f} s wall -> {summary['result']}"
    )
    for key, val in (summary.get("report") or {}).items():
        print(f"  {key}: {val}")


def execute(
    scenario: Scenario,
    output: Path,
    *,
    windows: int | None = None,
    overwrite: bool = False,
    quiet: bool = True,
) -> dict[str, Any]:
    """Run ``scenario`` into ``output`` (the Python face of ``railmbs run``)."""
    if windows is not None:
        if windows < 1:
            raise InputError(f"run: --windows must be >= 1, got {windows}")
        scenario.windows = int(windows)
    wall0 = time.perf_counter()
    model = scenario.vehicle.compile()
    writer = ResultWriter(output)
    writer.create(
        scenario=scenario.spec(),
        model=model.describe(),
        plugins=registry().versions(),
        integrator=scenario.integrator,
        window_s=scenario.window_s,
        n_windows=scenario.windows,
        state_names=model.state_names,
        slow0=model.slow_states(),
        overwrite=overwrite,
    )
    loop = SlowLoop(scenario, model, writer)
    x, h = loop.settle(model.x0.copy())
    writer.write_settled(x, h)
    state = LoopState(0, x, h)
    state = loop.run(state, scenario.windows, Progress(scenario, 0, scenario.windows, quiet))
    if loop.stop_requested and state.window < scenario.windows:
        print(
            f"stopped after window {state.window}; continue with: railmbs resume {output}",
            file=sys.stderr,
        )
    return _summary(scenario, output, state, time.perf_counter() - wall0)


def resume(path: Path, *, windows: int | None = None, quiet: bool = True) -> dict[str, Any]:
    """Continue the run stored in ``path`` from its last finished window."""
    res = Result(path)
    scenario = rebuild(res.scenario)
    if windows is not None:
        scenario.windows = int(windows)
    wall0 = time.perf_counter()
    model = scenario.vehicle.compile()
    stored = res.model
    now = model.describe()
    if stored.get("state_names") != now.get("state_names") or stored.get("slow_states") != now.get(
        "slow_states"
    ):
        raise InputError(
            f"result file '{path}' was written by another model than scenario "
            f"'{scenario.name}' builds now (states or slow states differ)"
        )
    changed = {
        name: (old, registry().versions().get(name))
        for name, old in json.loads(res.meta.get("plugins", "{}")).items()
        if registry().versions().get(name) != old
    }
    if changed:
        name, (old, new) = next(iter(changed.items()))
        print(
            f"warning: result file '{path}' was written with plugin '{name}' {old}, now {new}: "
            "the resumed run may differ from an uninterrupted one",
            file=sys.stderr,
        )
    k = res.n_windows
    writer = ResultWriter(path)
    if k == 0 and res.settled is not None:
        x, h = np.array(res.settled[0]), float(res.settled[1])
    elif k == 0:
        x, h = SlowLoop(scenario, model, None).settle(model.x0.copy())
        writer.write_settled(x, h)
    else:
        x = np.array(res.window("state")[k - 1])
        h = float(res.window("next_step_s")[k - 1])
    for name in model.slow_offsets:
        model.slow_state(name)[:] = res.slow(name)[k]
    loop = SlowLoop(scenario, model, writer)
    if k < scenario.windows:
        loop.run(
            LoopState(k, x, h), scenario.windows, Progress(scenario, k, scenario.windows, quiet)
        )
    return _summary(scenario, path, LoopState(scenario.windows, x, h), time.perf_counter() - wall0)


def run_command(args: argparse.Namespace) -> int:
    name = args.scenario or default_scenario_name()
    from railmbs.core.scenario import parse_overrides

    scenario = load(name, parse_overrides(getattr(args, "set", None)))
    if args.distance_km is not None:
        if not args.distance_km > 0:
            raise InputError(f"run: --distance-km must be > 0, got {args.distance_km}")
        if not scenario.distance_per_window_m > 0:
            raise InputError(
                f"run: scenario '{scenario.name}' defines no equivalent distance; use --windows"
            )
        scenario.windows = max(
            1, int(np.ceil(args.distance_km * 1000.0 / scenario.distance_per_window_m))
        )
    output = Path(args.output or f"{scenario.name}.h5")
    summary = execute(
        scenario, output, windows=args.windows, overwrite=args.overwrite, quiet=args.quiet
    )
    _print_summary(summary, args.json)
    return 0


def resume_command(args: argparse.Namespace) -> int:
    summary = resume(Path(args.result), windows=args.windows, quiet=args.quiet)
    _print_summary(summary, args.json)
    return 0
