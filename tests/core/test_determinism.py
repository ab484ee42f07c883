"""Determinism: the same input gives the same result bits in two processes, whether the
compiled kernels come from a cold (empty) or a warm cache."""

from __future__ import annotations

import os

from result_helpers import assert_same_result, demo_scenario, railmbs_cli

SCENARIO = demo_scenario(windows=3, settle_s=0.05)


def _run(tmp_path, out, env):
    scen = tmp_path / "s.toml"
    scen.write_text(SCENARIO)
    res = railmbs_cli("run", str(scen), "-o", str(out), "--quiet", env=env)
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
    assert_same_result(cold, warm, 3)
