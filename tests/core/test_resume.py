"""A run killed after k windows (SIGKILL of a child process), resumed, equals the uninterrupted run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import h5py
from result_helpers import assert_same_result, demo_scenario, railmbs_cli

from railmbs.core.results import Result

SCENARIO = demo_scenario(windows=14, settle_s=0.05)


def _run(args, env):
    return railmbs_cli(*args, env=env, timeout_s=600)


def _complete(path) -> int:
    try:
        with h5py.File(path, "r") as f:
            return int(f["windows"].attrs["complete"])
    except Exception:
        return 0


def test_killed_run_resumes_bit_exact(tmp_path):
    # commit every window (no batching), so that the kill falls between committed windows
    env = {**os.environ, "HDF5_USE_FILE_LOCKING": "FALSE", "RAILMBS_FLUSH_INTERVAL_S": "0"}
    scen = tmp_path / "scenario.toml"
    scen.write_text(SCENARIO)
    ref = tmp_path / "ref.h5"
    out = _run(["run", str(scen), "-o", str(ref), "--quiet"], env)
    assert out.returncode == 0, out.stderr
    killed = tmp_path / "killed.h5"
    child = subprocess.Popen(
        [sys.executable, "-m", "railmbs.cli", "run", str(scen), "-o", str(killed), "--quiet"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    t0 = time.time()
    while _complete(killed) < 3 and time.time() - t0 < 300:
        time.sleep(0.02)
    child.send_signal(signal.SIGKILL)
    child.wait()
    k = _complete(killed)
    assert 3 <= k < 14, f"child finished {k} windows before the kill"
    partial = Result(killed)
    assert partial.n_windows == k
    out = _run(["resume", str(killed), "--quiet", "--json"], env)
    assert out.returncode == 0, out.stderr
    assert_same_result(ref, killed, 14)
