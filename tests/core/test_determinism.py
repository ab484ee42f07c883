"""Determinism: the same input gives the same result bits in two processes, whether the
compiled kernels come from a cold (empty) or a warm cache."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

from railmbs.core.results import Result

SCENARIO = """
scenario = "demo-wheel-wear"
[parameters]
n_segments = 90
revolutions_per_window = 5
c_w = 20000.0
[run]
windows = 3
settle_s = 0.05
"""


def _run(tmp_path, out, env):
    scen = tmp_path / "s.toml"
    scen.write_text(SCENARIO)
    res = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", "run", str(scen), "-o", str(out), "--quiet"],
        capture_output=True,
        text=True,
        env=env,
        timeout=900,
    )
    assert res.returncode == 0, res.stderr


def test_cold_and_warm_kernel_cache_give_the_same_bits(tmp_path):
    env = {
        **os.environ,
        "RAILMBS_CACHE_DIR": str(tmp_path / "railmbs-cache"),
        "NUMBA_CACHE_DIR": str(tmp_path / "numba-cache"),
        "HDF5_USE_FILE_LOCKING": "FALSE",
    }
    cold, warm = tmp_path / "cold.h5", tmp_path / "warm.h5"
    _run(tmp_path, cold, env)  # empty caches: everything compiled in this process
    assert any((tmp_path / "numba-cache").rglob("*.nbi"))
    _run(tmp_path, warm, env)  # a second process, kernels loaded from the cache
    a, b = Result(cold), Result(warm)
    assert a.n_windows == b.n_windows == 3
    for name in a.slow_names():
        assert np.array_equal(a.slow(name), b.slow(name)), name
    assert np.array_equal(a.window("state"), b.window("state"))
    ta, xa = a.timeseries()
    tb, xb = b.timeseries()
    assert np.array_equal(ta, tb) and np.array_equal(xa, xb)
