"""Benchmark: a new user's first run, with empty kernel caches, against a cached run.

Runs ``railmbs run ice1-oor3 --windows 1`` in a fresh process twice with
``RAILMBS_CACHE_DIR`` and ``NUMBA_CACHE_DIR`` pointing to a new empty folder (the first run
compiles every kernel; the second finds them cached). Wall time of the whole command, imports
included. Last line: JSON ``{"first_run_s": …, "cached_run_s": …}``.

Run: ``python benchmarks/first_run.py [--scenario ice1-oor3]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _run(args: list[str], env: dict[str, str]) -> float:
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", *args], env=env, capture_output=True, text=True
    )
    wall = time.perf_counter() - t0
    if out.returncode != 0:
        raise SystemExit(f"railmbs {' '.join(args)} failed: {out.stderr.strip()[-2000:]}")
    return wall


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="ice1-oor3", help="scenario (default ice1-oor3)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        env = {
            **os.environ,
            "RAILMBS_CACHE_DIR": str(Path(tmp) / "railmbs-cache"),
            "NUMBA_CACHE_DIR": str(Path(tmp) / "numba-cache"),
        }
        cmd = ["run", args.scenario, "--windows", "1", "--quiet", "--overwrite"]
        first = _run([*cmd, "-o", str(Path(tmp) / "first.h5")], env)
        cached = _run([*cmd, "-o", str(Path(tmp) / "cached.h5")], env)
    print(
        f"{args.scenario}, one window: first run {first:.1f} s (empty caches), cached {cached:.1f} s"
    )
    print(json.dumps({"first_run_s": round(first, 2), "cached_run_s": round(cached, 2)}))


if __name__ == "__main__":
    main()
