"""Shared pieces of the resume, crash-safety and determinism tests."""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from railmbs.core.results import Result


def demo_scenario(windows: int, settle_s: float) -> str:
    """A small, fast wear scenario (the demo wheel) as TOML text."""
    return f"""
scenario = "demo-wheel-wear"
[parameters]
n_segments = 90
revolutions_per_window = 5
c_w = 20000.0
[run]
windows = {windows}
settle_s = {settle_s}
"""


def assert_same_result(path_a, path_b, windows: int) -> None:
    """Both results have ``windows`` windows and equal slow states, window states and time
    series, bit for bit."""
    a, b = Result(path_a), Result(path_b)
    assert a.n_windows == b.n_windows == windows
    for name in a.slow_names():
        assert np.array_equal(a.slow(name), b.slow(name)), name
    assert np.array_equal(a.window("state"), b.window("state"))
    ta, xa = a.timeseries()
    tb, xb = b.timeseries()
    assert np.array_equal(ta, tb) and np.array_equal(xa, xb)


def railmbs_cli(*args: str, env=None, timeout_s: float = 900) -> subprocess.CompletedProcess:
    """Run ``python -m railmbs.cli ARGS`` in a fresh process; output captured as text."""
    return subprocess.run(
        [sys.executable, "-m", "railmbs.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout_s,
    )
