"""Resume from any moment and crash-safe result files.

A run killed with SIGKILL at a random (seeded) moment, during start-up and compilation, the
settle phase, the first window or any later one, also in the middle of a result write, is
completed by ``railmbs resume`` (or, when no result file exists yet, by running again) to a
final result equal bit for bit to the uninterrupted one. A result file cut short or corrupted
gives one clear error naming the file.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from result_helpers import demo_scenario, railmbs_cli

from railmbs.core.errors import InputError
from railmbs.core.results import Result

SCENARIO = demo_scenario(windows=8, settle_s=0.2)
ENV = {**os.environ, "HDF5_USE_FILE_LOCKING": "FALSE"}


def _cli(*args):
    return railmbs_cli(*args, env=ENV, timeout_s=600)


def _final(path):
    res = Result(path)
    out = {name: res.slow(name) for name in res.slow_names()}
    out["state"] = res.window("state")
    out["t"], out["x"] = res.timeseries()
    return res.n_windows, out


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    scen = d / "scenario.toml"
    scen.write_text(SCENARIO)
    ref = d / "ref.h5"
    t0 = time.perf_counter()
    out = _cli("run", str(scen), "-o", str(ref), "--quiet")
    wall = time.perf_counter() - t0
    assert out.returncode == 0, out.stderr
    report = _cli("report", str(ref), "--json")
    assert report.returncode == 0, report.stderr
    return scen, ref, wall, json.loads(report.stdout)


@pytest.mark.parametrize("seed", range(6))
def test_kill_at_a_random_moment_then_resume_is_bit_exact(reference, tmp_path, seed):
    scen, ref, wall, ref_report = reference
    rng = np.random.default_rng(1000 + seed)
    kill_after = float(rng.uniform(0.0, 1.0)) * wall
    path = tmp_path / "killed.h5"
    child = subprocess.Popen(
        [sys.executable, "-m", "railmbs.cli", "run", str(scen), "-o", str(path), "--quiet"],
        env=ENV,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    time.sleep(kill_after)
    child.send_signal(signal.SIGKILL)
    child.wait()
    if path.exists():  # killed after the file was created: resume (repeatedly is fine)
        out = _cli("resume", str(path), "--quiet", "--json")
    else:  # killed before anything was written: nothing is lost, run again
        out = _cli("run", str(scen), "-o", str(path), "--quiet", "--overwrite")
    assert out.returncode == 0, (kill_after, out.stderr)
    na, a = _final(ref)
    nb, b = _final(path)
    assert na == nb == 8
    for key in a:
        assert np.array_equal(a[key], b[key]), (key, kill_after)
    report = json.loads(_cli("report", str(path), "--json").stdout)
    report.pop("result")
    assert report == {k: v for k, v in ref_report.items() if k != "result"}


def test_kill_in_the_middle_of_a_write_leaves_the_last_complete_file(reference, tmp_path):
    """A writer killed inside a write (after some datasets changed) leaves the file as it was
    before the write; the next run replaces the stale copy."""
    scen, ref, _, _ = reference
    path = tmp_path / "mid.h5"
    path.write_bytes(ref.read_bytes())
    before = _final(path)
    code = textwrap.dedent(
        f"""
        import os, numpy as np
        from pathlib import Path
        from railmbs.core.results import atomic_h5
        with atomic_h5(Path({str(path)!r}), "a") as f:
            f["windows"].attrs["complete"] = 999
            del f["slow"]
            f.flush()
            os.kill(os.getpid(), 9)
        """
    )
    out = subprocess.run([sys.executable, "-c", code], env=ENV, capture_output=True)
    assert out.returncode == -9
    assert path.with_name(path.name + ".partial").exists()
    after = _final(path)
    assert after[0] == before[0]
    for key in before[1]:
        assert np.array_equal(before[1][key], after[1][key])


@pytest.mark.parametrize("fraction", [0.0, 0.003, 0.3, 0.7, 0.999])
def test_truncated_result_gives_one_clear_error(reference, tmp_path, fraction):
    _, ref, _, _ = reference
    data = ref.read_bytes()
    path = tmp_path / "cut.h5"
    path.write_bytes(data[: int(fraction * len(data))])
    for cmd in ("report", "resume"):
        out = _cli(cmd, str(path))
        assert out.returncode == 2, (cmd, out.stderr)
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0], out.stderr
        assert "Traceback" not in out.stderr


def test_result_missing_a_group_names_it(reference, tmp_path):
    import h5py

    _, ref, _, _ = reference
    path = tmp_path / "nogroup.h5"
    path.write_bytes(ref.read_bytes())
    with h5py.File(path, "a") as f:
        del f["slow"]
    with pytest.raises(InputError, match=r"'/slow' is missing"):
        Result(path)


def test_windows_are_committed_in_batches(tmp_path):
    """Queued windows reach the file only with their batch; a flush commits all of them."""
    from railmbs.core.results import ResultWriter

    path = tmp_path / "batch.h5"
    w = ResultWriter(path, flush_interval_s=3600.0)
    w.create(
        scenario={"name": "x"},
        model={},
        plugins={},
        integrator={"method": "rk4", "dt_s": 1e-3},
        window_s=0.1,
        n_windows=3,
        state_names=["a", "a_dot"],
        slow0={"s": np.zeros(2)},
    )
    for k in range(3):
        w.write_window(
            k,
            t_end_s=0.1 * (k + 1),
            state=np.array([k, 0.0]),
            next_step_s=0.0,
            steps=100,
            wall_s=0.01,
            out_t=np.zeros(0),
            out_x=np.zeros((0, 2)),
            slow={"s": np.full(2, float(k))},
            observers={},
            diagnostics={"d": float(k)},
        )
    assert Result(path).n_windows == 0  # a kill now loses the queued windows, nothing else
    w.flush()
    res = Result(path)
    assert res.n_windows == 3
    assert res.slow("s")[-1].tolist() == [2.0, 2.0]
