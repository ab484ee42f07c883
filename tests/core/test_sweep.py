"""Studies on Dask (railmbs.core.sweep): exact rows, killed workers, resume, Monte Carlo, input.

The base scenario is ``demo-wheel-wear`` (a wheel with wear on a flat rail, a few seconds per
run), so that the tests measure the engine, not the model.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from railmbs.core.errors import InputError
from railmbs.core.sweep import Study, load_study, parse_study, run_study, run_task

distributed = pytest.importorskip("distributed")

GRID = {
    "study": {"name": "demo4", "scenario": "demo-wheel-wear", "windows": 3},
    "parameters": {"c_w": 3.0e4},
    "grid": {"speed_m_s": [25.0, 35.0], "oor_order": [2, 3]},
}


def _values(row):
    return {k: v for k, v in row.items() if k not in ("wall_s", "how")}


def test_dask_rows_equal_one_by_one(tmp_path):
    """A 4-task sweep on a LocalCluster with 2 workers gives exactly the rows of the same 4 runs
    done one by one in this process (bitwise equal result fields)."""
    study = parse_study(GRID, "demo4")
    res = run_study(study, tmp_path / "dask", workers=2, engine="dask")
    assert res.ran == 4 and res.failed == 0
    serial = [run_task(t, study, str(tmp_path / "serial")) for t in study.tasks()]
    assert [_values(r) for r in res.rows] == [_values(r) for r in serial]
    # the summary table has one row per task
    lines = (tmp_path / "dask" / "summary.csv").read_text().strip().splitlines()
    assert len(lines) == 1 + 4
    assert (tmp_path / "dask" / "sweep.png").exists()
    # the rows differ where the parameters differ (the table is not constant)
    losses = {r["wheel.mean_radius_loss_mm"] for r in res.rows}
    assert len(losses) == 4


def test_killed_worker_task_retried_once(tmp_path):
    """A worker killed during a task: the study finishes with every row once and the same
    values as undisturbed runs."""
    from distributed import Client, LocalCluster

    study = parse_study({**GRID, "study": {**GRID["study"], "name": "kill", "windows": 40}}, "kill")
    out = tmp_path / "kill"
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = Client(cluster)
    try:
        futs = [
            client.submit(run_task, t, study, str(out), key=f"k-{t.id}", retries=3, pure=False)
            for t in study.tasks()
        ]
        # wait until a run file exists (a task is running), then kill that worker
        deadline = time.time() + 120
        while time.time() < deadline and not list((out / "runs").glob("*.h5")):
            time.sleep(0.2)
        time.sleep(1.0)
        pids = client.run(os.getpid)
        victim = sorted(pids.values())[0]
        rows_before = len(list((out / "rows").glob("*.json")))
        os.kill(victim, signal.SIGKILL)
        rows = client.gather(futs)
    finally:
        client.close()
        cluster.close()
    assert rows_before < 4  # the kill fell inside the study
    ids = [r["id"] for r in rows]
    assert sorted(ids) == sorted(t.id for t in study.tasks())
    assert len(list((out / "rows").glob("*.json"))) == len(ids)
    ref = [run_task(t, study, str(tmp_path / "ref")) for t in study.tasks()]
    assert sorted((_values(r) for r in rows), key=lambda r: r["id"]) == sorted(
        (_values(r) for r in ref), key=lambda r: r["id"]
    )


def test_resume_after_the_study_is_killed(tmp_path):
    """``--resume`` after the whole study is killed runs only the unfinished tasks."""
    study_file = tmp_path / "resume.toml"
    study_file.write_text(
        '[study]\nname = "resume"\nscenario = "demo-wheel-wear"\nwindows = 2\n'
        "[grid]\nspeed_m_s = [20.0, 25.0, 30.0, 35.0, 40.0, 45.0]\n"
    )
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "railmbs.cli", "sweep", str(study_file), "-o", str(out)]
    proc = subprocess.Popen(
        [*cmd, "--engine", "inline", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    deadline = time.time() + 180
    while time.time() < deadline:
        done = list((out / "rows").glob("*.json")) if (out / "rows").exists() else []
        if len(done) >= 2:
            break
        time.sleep(0.1)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    finished = len(list((out / "rows").glob("*.json")))
    assert 2 <= finished < 6
    # without --resume the existing rows are not overwritten: an error, nothing started
    again = subprocess.run([*cmd, "--engine", "inline"], capture_output=True, text=True)
    assert again.returncode == 2 and "--resume" in again.stderr
    out2 = subprocess.run(
        [*cmd, "--engine", "inline", "--resume", "--json", "--quiet"],
        capture_output=True,
        text=True,
    )
    assert out2.returncode == 0, out2.stderr
    summary = json.loads(out2.stdout.strip().splitlines()[-1])
    assert summary["skipped"] == finished
    assert summary["ran"] == 6 - finished
    assert summary["tasks"] == 6


def test_monte_carlo_same_seed_same_draws():
    data = {
        "study": {"scenario": "demo-wheel-wear", "windows": 1},
        "monte_carlo": {
            "samples": 5,
            "seed": 7,
            "distributions": {
                "oor_amplitude_m": {"uniform": [1e-5, 3e-5]},
                "speed_m_s": {"normal": [30.0, 2.0]},
                "oor_order": {"choice": [2, 3, 5]},
            },
        },
    }
    a = parse_study(data, "mc").tasks()
    b = parse_study(data, "mc").tasks()
    assert [t.parameters for t in a] == [t.parameters for t in b]
    assert len({t.id for t in a}) == 5
    c = parse_study({**data, "monte_carlo": {**data["monte_carlo"], "seed": 8}}, "mc").tasks()
    assert [t.parameters for t in a] != [t.parameters for t in c]
    for t in a:
        assert 1e-5 <= t.parameters["oor_amplitude_m"] <= 3e-5
        assert t.parameters["oor_order"] in (2, 3, 5)


def test_grid_and_list_combine():
    s = parse_study(
        {
            "study": {"scenario": "demo-wheel-wear"},
            "grid": {"speed_m_s": [20.0, 30.0]},
            "list": {"oor_order": [2, 3, 4], "oor_amplitude_m": [1e-5, 2e-5, 3e-5]},
        },
        "x",
    )
    tasks = s.tasks()
    assert len(tasks) == 6
    assert {(t.parameters["oor_order"], t.parameters["oor_amplitude_m"]) for t in tasks} == {
        (2, 1e-5),
        (3, 2e-5),
        (4, 3e-5),
    }


@pytest.mark.parametrize(
    "data, message",
    [
        ({"study": {"scenario": "demo-wheel-wear"}, "grid": {"no_such": [1, 2]}}, "no_such"),
        ({"study": {"scenario": "demo-wheel-wear"}, "parameters": {"bogus_m": 1.0}}, "bogus_m"),
        ({"study": {"scenario": "demo-wheel-wear"}, "grid": {"c_w": []}}, "empty range"),
        ({"study": {"scenario": "no-such-scenario"}}, "unknown scenario"),
        (
            {"study": {"scenario": "demo-wheel-wear"}, "list": {"c_w": [1.0], "oor_order": [1, 2]}},
            "equal lengths",
        ),
        (
            {
                "study": {"scenario": "demo-wheel-wear"},
                "monte_carlo": {"samples": 3, "distributions": {"c_w": {"uniform": [2.0, 1.0]}}},
            },
            "empty range",
        ),
        ({"study": {"scenario": "demo-wheel-wear"}, "grids": {}}, "unknown table"),
    ],
)
def test_bad_study(data, message):
    with pytest.raises(InputError, match=message):
        parse_study(data, "bad.toml")


def test_unreachable_scheduler_starts_nothing(tmp_path):
    study = parse_study(GRID, "demo4")
    with pytest.raises(InputError, match="cannot reach scheduler"):
        run_study(study, tmp_path / "o", scheduler="tcp://127.0.0.1:1", engine="dask")
    assert not (tmp_path / "o").exists()


def test_builtin_study_is_the_papers_grid():
    s = load_study("paper-sensitivity")
    assert isinstance(s, Study) and s.scenario == "ice1-oor3"
    assert s.grid == {"c_w": [1e3, 3e3, 1e4, 3e4], "n_bar_revolutions": [1.0, 5.0, 10.0, 20.0]}
    assert len(s.tasks()) == 16


def test_study_file_errors_name_the_file(tmp_path):
    p = tmp_path / "broken.toml"
    p.write_text("[study\nscenario = 1")
    with pytest.raises(InputError, match="broken.toml"):
        load_study(str(p))
    assert isinstance(Path(p), Path)


def test_collect_selects_metrics(tmp_path):
    data = {
        "study": {
            "scenario": "demo-wheel-wear",
            "windows": 1,
            "collect": ["*.mean_radius_loss_mm", "wheel.dominant_order"],
        },
        "grid": {"oor_order": [2]},
    }
    study = parse_study(data, "collect")
    row = run_task(study.tasks()[0], study, str(tmp_path))
    metrics = set(row) - {"id", "parameters", "how", "status", "wall_s"}
    assert metrics == {"wheel.mean_radius_loss_mm", "wheel.dominant_order"}
    bad = parse_study({**data, "study": {**data["study"], "collect": ["nothing.*"]}}, "c2")
    row = run_task(bad.tasks()[0], bad, str(tmp_path / "b"))
    assert row["status"] == "failed" and "nothing.*" in row["error"]
