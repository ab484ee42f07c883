"""Parameter sweeps and Monte Carlo studies: ``railmbs sweep STUDY.toml``.

A study file names a base scenario, fixed parameters, the parameters to vary and how long each
run is::

    [study]
    name = "speed-scan"             # optional (default: the file's stem)
    scenario = "ice1-oor3"          # registered name or scenario TOML file
    windows = 4                     # or: distance_km = 2000.0 (equivalent distance per run)
    collect = ["wheel_right.*"]     # optional: metric names or glob patterns (default: all)

    [parameters]                    # fixed overrides of the base scenario
    c_w = 1.0e5

    [grid]                          # full factorial (every combination)
    speed_km_h = [200.0, 250.0, 300.0]

    [list]                          # zipped: the k-th values belong together (equal lengths)
    oor_order = [2, 3]
    oor_amplitude_m = [2e-5, 1e-5]

    [monte_carlo]                   # random draws (numpy PCG64, reproducible by seed)
    samples = 8
    seed = 1
    [monte_carlo.distributions]
    oor_phase_rad = {uniform = [0.0, 6.283185307179586]}
    oor_amplitude_m = {normal = [2e-5, 5e-6]}      # also loguniform = [a, b], choice = [...]

The tasks are the product grid x list (x samples). Each task is one run into its own HDF5 file
``DIR/runs/<id>.h5``, **idempotent**: a finished run is read back instead of repeated, a run
cut short (a killed worker) resumes from its last finished window (``railmbs resume``), and
the task's row is written once to ``DIR/rows/<id>.json`` (write-then-rename). ``--resume``
skips the tasks whose row exists.

The engine is Dask distributed (optional extra ``railmbs[sweep]``): a ``LocalCluster`` of
single-threaded worker processes on this machine, or an existing scheduler (``--scheduler
tcp://host:8786`` or a scheduler file; dask-jobqueue, Kubernetes, SSH clusters all give one).
Tasks are retried by Dask when a worker dies. Without dask installed, local processes
(``concurrent.futures``) run the same tasks, without retries.

Results: ``DIR/summary.csv`` (and ``summary.parquet`` with pyarrow), ``DIR/summary.json``,
``DIR/sweep.png``. Metrics per run come from the ``railmbs_result_metrics`` hook (e.g. the
wear plugin's per-wheel mean radius loss, order amplitudes and growth rate).
"""

from __future__ import annotations

import csv
import fnmatch
import hashlib
import inspect
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from railmbs.core.errors import InputError, RailmbsError
from railmbs.core.textfile import read_toml

#: Keys of the study file's tables.
STUDY_KEYS = {"name", "scenario", "windows", "distance_km", "retries", "collect"}
TABLES = {"study", "parameters", "grid", "list", "monte_carlo"}
DISTRIBUTIONS = ("uniform", "normal", "loguniform", "choice")


@dataclass
class Study:
    """A parsed study: base scenario, fixed parameters and the varied ones.

    Attributes
    ----------
    name : str
    scenario : str
        Registered scenario name or scenario file.
    fixed : dict
        Parameters common to every task.
    grid : dict of list
        Full-factorial parameters.
    zipped : dict of list
        Parameters whose k-th values belong together.
    samples : int
        Monte Carlo samples (0: none).
    seed : int
    distributions : dict
        ``name -> (kind, args)``.
    windows : int or None
    distance_km : float or None
        Equivalent distance per run [km].
    retries : int
        Dask retries of a task (worker loss).
    collect : list of str
        Metric names or glob patterns kept in the rows (empty: every metric).
    source : str
        Where the study came from (file path or built-in name), for messages.
    """

    name: str
    scenario: str
    fixed: dict[str, Any] = field(default_factory=dict)
    grid: dict[str, list[Any]] = field(default_factory=dict)
    zipped: dict[str, list[Any]] = field(default_factory=dict)
    samples: int = 0
    seed: int = 0
    distributions: dict[str, tuple[str, Any]] = field(default_factory=dict)
    windows: int | None = None
    distance_km: float | None = None
    retries: int = 2
    collect: list[str] = field(default_factory=list)
    source: str = ""

    def varied(self) -> list[str]:
        """Names of the parameters that change between tasks."""
        return list(self.grid) + list(self.zipped) + list(self.distributions)

    def draws(self) -> list[dict[str, Any]]:
        """Monte Carlo parameter draws (the same for the same seed)."""
        if not self.samples:
            return [{}]
        rng = np.random.Generator(np.random.PCG64(self.seed))
        out = []
        for _ in range(self.samples):
            row = {}
            for name in sorted(self.distributions):
                kind, args = self.distributions[name]
                if kind == "uniform":
                    row[name] = float(rng.uniform(args[0], args[1]))
                elif kind == "normal":
                    row[name] = float(rng.normal(args[0], args[1]))
                elif kind == "loguniform":
                    row[name] = float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
                else:  # choice
                    row[name] = args[int(rng.integers(len(args)))]
            out.append(row)
        return out

    def tasks(self) -> list[Task]:
        """All tasks, in a fixed order, with stable ids."""
        grid_names = list(self.grid)
        combos = list(itertools.product(*[self.grid[k] for k in grid_names])) or [()]
        n_zip = len(next(iter(self.zipped.values()))) if self.zipped else 1
        tasks = []
        for combo in combos:
            for k in range(n_zip):
                for draw in self.draws():
                    p = dict(zip(grid_names, combo))
                    p.update({name: vals[k] for name, vals in self.zipped.items()})
                    p.update(draw)
                    tasks.append(Task.make(len(tasks), p))
        return tasks


@dataclass(frozen=True)
class Task:
    """One run of a study: its id and the varied parameters."""

    id: str
    parameters: dict[str, Any]

    @staticmethod
    def make(index: int, parameters: Mapping[str, Any]) -> Task:
        text = json.dumps(dict(parameters), sort_keys=True, default=str)
        digest = hashlib.sha1(text.encode()).hexdigest()[:8]
        return Task(f"{index:04d}-{digest}", dict(parameters))


# ----------------------------------------------------------------------------- parsing
def _factory_parameters(scenario: str, where: str) -> set[str] | None:
    """Parameter names the base scenario accepts (None: any, the factory takes **kwargs)."""
    from railmbs.core.registry import registry

    name = scenario
    path = Path(scenario)
    file_params: set[str] = set()
    if path.suffix.lower() == ".toml" or path.exists():
        if not path.exists():
            raise InputError(f"{where}: field 'scenario': file '{path}' does not exist")
        data = read_toml(path, f"{where}: scenario file")
        name = str(data.get("scenario", ""))
        file_params = set(data.get("parameters", {}))
    factories = registry().scenarios
    if name not in factories:
        raise InputError(
            f"{where}: field 'scenario': unknown scenario '{name}'; valid: "
            f"{', '.join(sorted(factories))}"
        )
    sig = inspect.signature(factories[name])
    if any(p.kind == p.VAR_KEYWORD for p in sig.parameters.values()):
        return None
    return set(sig.parameters) | file_params


def _values(where: str, key: str, vals: Any) -> list[Any]:
    if not isinstance(vals, list):
        raise InputError(f"{where}: field '{key}' must be a list of values, got {vals!r}")
    if not vals:
        raise InputError(f"{where}: field '{key}' is an empty range")
    return vals


def parse_study(data: Mapping[str, Any], source: str) -> Study:
    """A :class:`Study` from the tables of a study file (errors name the file and field)."""
    where = f"study '{source}'"
    for key in data:
        if key not in TABLES:
            raise InputError(f"{where}: unknown table '{key}'; valid: {', '.join(sorted(TABLES))}")
    head = dict(data.get("study", {}))
    for key in head:
        if key not in STUDY_KEYS:
            raise InputError(
                f"{where}: unknown field 'study.{key}'; valid: {', '.join(sorted(STUDY_KEYS))}"
            )
    if "scenario" not in head:
        raise InputError(f"{where}: missing field 'study.scenario' (the base scenario)")
    study = Study(
        name=str(head.get("name", Path(source).stem)),
        scenario=str(head["scenario"]),
        fixed=dict(data.get("parameters", {})),
        source=source,
    )
    if "windows" in head:
        w = head["windows"]
        if not isinstance(w, int) or w < 1:
            raise InputError(f"{where}: field 'study.windows' must be an integer >= 1, got {w!r}")
        study.windows = w
    if "distance_km" in head:
        d = head["distance_km"]
        if not isinstance(d, (int, float)) or not d > 0:
            raise InputError(f"{where}: field 'study.distance_km' must be > 0, got {d!r}")
        study.distance_km = float(d)
    study.retries = int(head.get("retries", 2))
    collect = head.get("collect", [])
    if not isinstance(collect, list) or not all(isinstance(c, str) and c for c in collect):
        raise InputError(
            f"{where}: field 'study.collect' must be a list of metric names or glob patterns, "
            f"got {collect!r}"
        )
    study.collect = list(collect)
    for key, vals in dict(data.get("grid", {})).items():
        study.grid[key] = _values(where, f"grid.{key}", vals)
    zipped = dict(data.get("list", {}))
    for key, vals in zipped.items():
        study.zipped[key] = _values(where, f"list.{key}", vals)
    lengths = {len(v) for v in study.zipped.values()}
    if len(lengths) > 1:
        raise InputError(
            f"{where}: the lists of table 'list' must have equal lengths, got "
            + ", ".join(f"{k}: {len(v)}" for k, v in study.zipped.items())
        )
    mc = dict(data.get("monte_carlo", {}))
    if mc:
        for key in mc:
            if key not in ("samples", "seed", "distributions"):
                raise InputError(
                    f"{where}: unknown field 'monte_carlo.{key}'; valid: distributions, "
                    "samples, seed"
                )
        samples = mc.get("samples")
        if not isinstance(samples, int) or samples < 1:
            raise InputError(
                f"{where}: field 'monte_carlo.samples' must be an integer >= 1, got {samples!r}"
            )
        study.samples = samples
        study.seed = int(mc.get("seed", 0))
        dists = dict(mc.get("distributions", {}))
        if not dists:
            raise InputError(f"{where}: table 'monte_carlo.distributions' is empty")
        for key, spec in dists.items():
            f = f"monte_carlo.distributions.{key}"
            if not isinstance(spec, Mapping) or len(spec) != 1:
                raise InputError(
                    f"{where}: field '{f}' must be one of {{uniform = [a, b]}}, "
                    f"{{normal = [mean, std]}}, {{loguniform = [a, b]}}, {{choice = [...]}}; "
                    f"got {spec!r}"
                )
            kind, args = next(iter(spec.items()))
            if kind not in DISTRIBUTIONS:
                raise InputError(
                    f"{where}: field '{f}': unknown distribution '{kind}'; valid: "
                    f"{', '.join(DISTRIBUTIONS)}"
                )
            if not isinstance(args, list) or not args:
                raise InputError(f"{where}: field '{f}.{kind}' must be a non-empty list")
            if kind != "choice":
                if len(args) != 2 or not all(isinstance(a, (int, float)) for a in args):
                    raise InputError(f"{where}: field '{f}.{kind}' needs two numbers, got {args}")
                if kind in ("uniform", "loguniform") and not args[0] < args[1]:
                    raise InputError(f"{where}: field '{f}.{kind}' is an empty range: {args}")
                if kind == "loguniform" and args[0] <= 0:
                    raise InputError(f"{where}: field '{f}.{kind}' needs a > 0, got {args}")
                if kind == "normal" and args[1] < 0:
                    raise InputError(f"{where}: field '{f}.{kind}' needs std >= 0, got {args}")
            study.distributions[key] = (kind, list(args))
    names = list(study.fixed) + study.varied()
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise InputError(f"{where}: parameter '{sorted(dup)[0]}' is given in more than one table")
    accepted = _factory_parameters(study.scenario, where)
    if accepted is not None:
        for n in names:
            if n not in accepted:
                table = (
                    "parameters"
                    if n in study.fixed
                    else "grid"
                    if n in study.grid
                    else "list"
                    if n in study.zipped
                    else "monte_carlo.distributions"
                )
                raise InputError(
                    f"{where}: field '{table}.{n}': base scenario '{study.scenario}' has no "
                    f"parameter '{n}'; valid: {', '.join(sorted(accepted))}"
                )
    return study


def load_study(name_or_file: str) -> Study:
    """A study from a TOML file or a built-in name (hook ``railmbs_studies``)."""
    from railmbs.core.registry import registry

    path = Path(name_or_file)
    if path.suffix.lower() == ".toml" or path.exists():
        return parse_study(read_toml(path, "study file"), str(path))
    studies = registry().studies
    if name_or_file not in studies:
        raise InputError(
            f"sweep: unknown study '{name_or_file}' (not a file); built-in studies: "
            f"{', '.join(sorted(studies)) or '(none)'}"
        )
    data = studies[name_or_file]
    if isinstance(data, (str, Path)):
        return parse_study(read_toml(data, "study file"), str(data))
    return parse_study(data, name_or_file)


# ----------------------------------------------------------------------------- one task
def _write_json_atomic(path: Path, data: Any) -> None:
    tmp = path.with_name(path.name + ".partial")
    with open(tmp, "w", encoding="utf-8") as fh:
        json.dump(data, fh, default=float)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def collect_metrics(result_path: Path) -> dict[str, Any]:
    """Metrics of a result file from every plugin's ``railmbs_result_metrics`` hook."""
    from railmbs.core.registry import registry
    from railmbs.core.results import Result

    res = Result(result_path)
    out: dict[str, Any] = {}
    for _name, fn in sorted(registry().result_metrics.items()):
        for key, val in (fn(res) or {}).items():
            out[key] = val
    return out


def run_task(
    task: Task,
    study: Study,
    out_dir: str,
) -> dict[str, Any]:
    """Run (or finish, or read back) one task; returns its row and writes ``rows/<id>.json``."""
    from railmbs.core.results import Result
    from railmbs.core.runner import execute, resume
    from railmbs.core.scenario import load

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    out = Path(out_dir)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    (out / "rows").mkdir(parents=True, exist_ok=True)
    row_path = out / "rows" / f"{task.id}.json"
    if row_path.exists():
        return json.loads(row_path.read_text(encoding="utf-8"))
    t0 = time.perf_counter()
    result = out / "runs" / f"{task.id}.h5"
    params = {**study.fixed, **task.parameters}
    row: dict[str, Any] = {"id": task.id, "parameters": task.parameters}
    try:
        scen = load(study.scenario, params)
        windows = study.windows
        if study.distance_km is not None:
            if not scen.distance_per_window_m > 0:
                raise InputError(
                    f"study '{study.source}': field 'study.distance_km': scenario "
                    f"'{scen.name}' defines no equivalent distance; use 'windows'"
                )
            windows = max(1, int(np.ceil(study.distance_km * 1e3 / scen.distance_per_window_m)))
        windows = windows or scen.windows
        done = 0
        if result.exists():
            try:
                done = Result(result).n_windows
            except RailmbsError:
                done = -1  # unreadable: start again
        if done >= windows:
            row["how"] = "read back"
        elif done > 0:
            resume(result, windows=windows)
            row["how"] = f"resumed from window {done}"
        else:
            execute(scen, result, windows=windows, overwrite=True)
            row["how"] = "run"
        metrics = collect_metrics(result)
        if study.collect:
            keep = {k for k in metrics if any(fnmatch.fnmatchcase(k, c) for c in study.collect)}
            unmatched = [
                c for c in study.collect if not any(fnmatch.fnmatchcase(k, c) for k in metrics)
            ]
            if unmatched:
                raise InputError(
                    f"study '{study.source}': field 'study.collect': no metric matches "
                    f"'{unmatched[0]}'; metrics: {', '.join(sorted(metrics))}"
                )
            metrics = {k: v for k, v in metrics.items() if k in keep}
        row.update(metrics)
        row["status"] = "ok"
    except RailmbsError as exc:
        row["status"] = "failed"
        row["error"] = str(exc)
    row["wall_s"] = time.perf_counter() - t0
    _write_json_atomic(row_path, row)
    return row


# ----------------------------------------------------------------------------- engine
def dask_available() -> bool:
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def _client(workers: int, scheduler: str | None):
    """A dask ``Client``: an existing scheduler or a LocalCluster of ``workers`` processes."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            if Path(scheduler).exists():
                return Client(scheduler_file=scheduler, timeout="5s"), None
            return Client(scheduler, timeout="5s"), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(
                f"sweep: field '--scheduler': cannot reach scheduler '{scheduler}': {exc}"
            ) from None
    try:
        import bokeh  # noqa: F401

        dashboard: str | None = ":0"
    except ImportError:
        dashboard = None
    os.environ["OMP_NUM_THREADS"] = "1"  # one BLAS thread per worker process
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=dashboard,
        silence_logs=40,
    )
    return Client(cluster), cluster


@dataclass
class SweepOutcome:
    """What a sweep did: the rows (in task order) and the counts."""

    rows: list[dict[str, Any]]
    ran: int
    skipped: int
    failed: int
    wall_s: float
    engine: str
    dashboard: str | None = None
    out_dir: str = ""


def run_study(
    study: Study,
    out_dir: str | Path,
    *,
    workers: int = 2,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[str], None] | None = None,
    engine: str | None = None,
) -> SweepOutcome:
    """Run every task of ``study`` into ``out_dir`` and write the summary.

    Parameters
    ----------
    workers : int
        Worker processes of the local cluster (>= 1).
    scheduler : str, optional
        Address or scheduler file of an existing Dask scheduler.
    resume : bool
        Skip tasks whose row is already written; without it, an ``out_dir`` holding rows is
        an error (nothing is overwritten).
    engine : {"dask", "processes", "inline"}, optional
        Default: dask when installed, else local processes. ``inline`` runs in this process.
    """
    t0 = time.perf_counter()
    out = Path(out_dir)
    tasks = study.tasks()
    rows_dir = out / "rows"
    existing = {p.stem for p in rows_dir.glob("*.json")} if rows_dir.exists() else set()
    if existing and not resume:
        raise InputError(
            f"sweep: output directory '{out}' already holds {len(existing)} finished runs; "
            "continue with --resume or choose another -o"
        )
    if workers < 1:
        raise InputError(f"sweep: field '--workers' must be >= 1, got {workers}")
    pending = [t for t in tasks if t.id not in existing]
    skipped = len(tasks) - len(pending)
    if engine is None:
        engine = "dask" if (dask_available() or scheduler) else "processes"
    if scheduler and engine != "dask":
        raise InputError("sweep: field '--scheduler' needs dask (pip install 'railmbs[sweep]')")
    if engine == "dask" and not dask_available():
        raise InputError("sweep: dask is not installed (pip install 'railmbs[sweep]')")
    if engine not in ("dask", "processes", "inline"):
        raise InputError(f"sweep: unknown engine '{engine}'; valid: dask, processes, inline")
    client = cluster = None
    if pending and engine == "dask":  # connect first: an unreachable scheduler starts nothing
        client, cluster = _client(workers, scheduler)
    out.mkdir(parents=True, exist_ok=True)
    (out / "study.json").write_text(
        json.dumps(
            {
                "name": study.name,
                "scenario": study.scenario,
                "fixed": study.fixed,
                "tasks": [{"id": t.id, "parameters": t.parameters} for t in tasks],
            },
            indent=1,
            default=str,
        ),
        encoding="utf-8",
    )
    rows: dict[str, dict[str, Any]] = {}
    dashboard = None
    state = {"done": 0, "failed": 0}
    started = time.perf_counter()

    def report(row: dict[str, Any]) -> None:
        rows[row["id"]] = row
        state["done"] += 1
        state["failed"] += row.get("status") != "ok"
        if progress:
            n = len(pending)
            el = time.perf_counter() - started
            eta = el / state["done"] * (n - state["done"])
            progress(
                f"{state['done']}/{n} finished, {state['failed']} failed, "
                f"{min(workers, n - state['done'])} running, ETA {eta:.0f} s"
            )

    if pending:
        if engine == "dask":
            from distributed import as_completed

            try:
                dashboard = getattr(client, "dashboard_link", None) if cluster else None
                if progress and dashboard:
                    progress(f"dashboard: {dashboard}")
                futures = [
                    client.submit(
                        run_task,
                        t,
                        study,
                        str(out.resolve()),
                        key=f"railmbs-sweep-{study.name}-{t.id}",
                        retries=study.retries,
                        pure=False,
                    )
                    for t in pending
                ]
                for fut in as_completed(futures):
                    try:
                        report(fut.result())
                    except Exception as exc:  # a task that kept failing is one failed row
                        key = str(fut.key).rsplit("-", 2)
                        tid = f"{key[-2]}-{key[-1]}"
                        report({"id": tid, "status": "failed", "error": repr(exc)})
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
        elif engine == "processes":
            from concurrent.futures import ProcessPoolExecutor, as_completed

            with ProcessPoolExecutor(max_workers=workers) as ex:
                futs = {ex.submit(run_task, t, study, str(out.resolve())): t for t in pending}
                for fut in as_completed(futs):
                    try:
                        report(fut.result())
                    except Exception as exc:
                        report({"id": futs[fut].id, "status": "failed", "error": repr(exc)})
        elif engine == "inline":
            for t in pending:
                report(run_task(t, study, str(out.resolve())))
    all_rows = []
    for t in tasks:
        path = rows_dir / f"{t.id}.json"
        if t.id in rows:
            all_rows.append(rows[t.id])
        elif path.exists():
            all_rows.append(json.loads(path.read_text(encoding="utf-8")))
    outcome = SweepOutcome(
        rows=all_rows,
        ran=len(pending),
        skipped=skipped,
        failed=sum(r.get("status") != "ok" for r in all_rows),
        wall_s=time.perf_counter() - t0,
        engine=engine,
        dashboard=dashboard,
        out_dir=str(out),
    )
    write_summary(study, outcome, out)
    return outcome


# ----------------------------------------------------------------------------- summary
def flat_row(row: Mapping[str, Any]) -> dict[str, Any]:
    """One CSV row: id, status, wall time, ``param.<name>``, metrics (lists as ``name.k``)."""
    out: dict[str, Any] = {
        "id": row["id"],
        "status": row.get("status"),
        "wall_s": row.get("wall_s"),
    }
    for k, v in row.get("parameters", {}).items():
        out[f"param.{k}"] = v
    for k, v in row.items():
        if k in ("id", "status", "wall_s", "parameters", "how", "error"):
            continue
        if isinstance(v, list):
            for i, vi in enumerate(v, start=1):
                out[f"{k}.{i}"] = vi
        else:
            out[k] = v
    if "error" in row:
        out["error"] = row["error"]
    return out


def write_summary(study: Study, outcome: SweepOutcome, out: Path) -> dict[str, Path]:
    """``summary.csv`` (+ ``summary.parquet`` with pyarrow), ``summary.json``, ``sweep.png``."""
    flat = [flat_row(r) for r in outcome.rows]
    cols: list[str] = []
    for r in flat:
        cols += [c for c in r if c not in cols]
    paths = {"csv": out / "summary.csv", "json": out / "summary.json"}
    with open(paths["csv"], "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in flat:
            w.writerow(r)
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.table({c: [r.get(c) for r in flat] for c in cols})
        pq.write_table(table, out / "summary.parquet")
        paths["parquet"] = out / "summary.parquet"
    except Exception:  # pyarrow absent, or mixed column types: CSV and JSON stay
        pass
    summary = {
        "study": study.name,
        "scenario": study.scenario,
        "tasks": len(outcome.rows),
        "ran": outcome.ran,
        "skipped": outcome.skipped,
        "failed": outcome.failed,
        "engine": outcome.engine,
        "wall_s": outcome.wall_s,
        "rows": outcome.rows,
    }
    paths["json"].write_text(json.dumps(summary, indent=1, default=float), encoding="utf-8")
    try:
        p = plot_sweep(study, outcome.rows, out / "sweep.png")
        if p:
            paths["plot"] = p
    except Exception as exc:  # a plot must not lose the table
        print(f"sweep: plot skipped: {exc}", file=sys.stderr)
    return paths


def _numeric_metrics(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    keys: list[str] = []
    for r in rows:
        for k, v in r.items():
            if k in ("wall_s",) or k in keys:
                continue
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                keys.append(k)
    # rates first (comparable between runs of different distances), then the raw figures
    rates = [k for k in keys if "per_10000_km" in k]
    raw = [k for k in keys if "mean_radius_loss" in k and k not in rates]
    return (rates + raw or keys)[:4]


def plot_sweep(study: Study, rows: Sequence[Mapping[str, Any]], path: Path) -> Path | None:
    """Each chosen metric over the first varied parameter, one line per value of the second."""
    ok = [r for r in rows if r.get("status") == "ok"]
    varied = study.varied()
    metrics = _numeric_metrics(ok)
    if not ok or not varied or not metrics:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = varied[0]
    group = varied[1] if len(varied) > 1 else None
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.6), squeeze=False)
    for ax, m in zip(axes[0], metrics):
        keys = (
            sorted(
                {r["parameters"].get(group) for r in ok},
                key=lambda v: (
                    not isinstance(v, (int, float)),
                    v if isinstance(v, (int, float)) else str(v),
                ),
            )
            if group
            else [None]
        )
        for g in keys:
            sel = [r for r in ok if group is None or r["parameters"].get(group) == g]
            pts = sorted(
                (r["parameters"][x], r[m])
                for r in sel
                if isinstance(r["parameters"].get(x), (int, float)) and m in r
            )
            if pts:
                style = "o-" if not study.samples else "o"
                ax.plot(*zip(*pts), style, ms=4, label=f"{group} = {g}" if group else None)
        ax.set_xlabel(x)
        ax.set_ylabel(m)
        if (
            x in ("c_w",)
            or all(
                isinstance(r["parameters"].get(x), (int, float)) and r["parameters"][x] > 0
                for r in ok
            )
            and max(r["parameters"][x] for r in ok) / min(r["parameters"][x] for r in ok) > 50
        ):
            ax.set_xscale("log")
        ax.grid(True, alpha=0.3)
        if group:
            ax.legend(fontsize=7)
    fig.suptitle(f"sweep '{study.name}' on {study.scenario}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------- command line
def configure(parser) -> None:
    """Arguments of ``railmbs sweep``."""
    parser.add_argument("study", help="study TOML file or built-in study (e.g. paper-sensitivity)")
    parser.add_argument(
        "-o", "--output", default=None, help="output directory (default: study name)"
    )
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--workers", type=int, default=2, help="worker processes of the local cluster (default 2)"
    )
    group.add_argument(
        "--scheduler",
        default=None,
        help="address (tcp://host:8786) or scheduler file of an existing Dask scheduler",
    )
    parser.add_argument(
        "--resume", action="store_true", help="skip finished runs of an interrupted study"
    )
    parser.add_argument(
        "--distance-km",
        type=float,
        default=None,
        help="equivalent distance per run [km] (replaces the study's)",
    )
    parser.add_argument(
        "--engine",
        choices=("dask", "processes", "inline"),
        default=None,
        help="task engine (default: dask when installed, else local processes)",
    )
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")


def command(args) -> int:
    """``railmbs sweep``: run a study, print its summary (last line JSON with ``--json``)."""
    study = load_study(args.study)
    if args.distance_km is not None:
        if not args.distance_km > 0:
            raise InputError(f"sweep: field '--distance-km' must be > 0, got {args.distance_km}")
        study.distance_km = float(args.distance_km)
        study.windows = None
    out = Path(args.output or study.name)

    def progress(msg: str) -> None:
        if not args.quiet:
            print(f"sweep {study.name}: {msg}", file=sys.stderr, flush=True)

    res = run_study(
        study,
        out,
        workers=args.workers,
        scheduler=args.scheduler,
        resume=args.resume,
        progress=progress,
        engine=args.engine,
    )
    summary = {
        "study": study.name,
        "output": str(out),
        "tasks": len(res.rows),
        "ran": res.ran,
        "skipped": res.skipped,
        "failed": res.failed,
        "engine": res.engine,
        "wall_s": res.wall_s,
        "summary_csv": str(out / "summary.csv"),
    }
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"sweep {study.name}: {len(res.rows)} tasks ({res.ran} run, {res.skipped} skipped, "
            f"{res.failed} failed) in {res.wall_s:.1f} s; summary: {out / 'summary.csv'}"
        )
    return 1 if res.failed else 0
