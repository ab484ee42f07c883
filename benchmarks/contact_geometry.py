"""Benchmark: geometric wheel-rail contact (online search and contact table), S1002 on UIC60 1:40.

* ``geometry_us``: µs per wheel evaluation of the compiled online search
  (:func:`railmbs.plugins.contact_kalker.geometry.contact_points`) over random poses (lateral
  shift ±8 mm, vertical ±0.2 mm, roll ±2 mrad, yaw ±5 mrad), best of 7 runs;
* ``reference_us``: the same poses through the plain numpy brute-force reference
  (:func:`~railmbs.plugins.contact_kalker.geometry.contact_minima_numpy`), which also checks
  that both find the same deepest gap;
* ``table_s``: contact table ±15 mm in 0.1 mm steps with a 10 kN wheel load (301 steps);
  ``cli_s`` the whole ``contact-table`` computation for it (table + equivalent conicity).

Run: ``python benchmarks/contact_geometry.py``. Last line: one JSON object.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from numba import njit

from railmbs.plugins.contact_kalker import geometry_record as rec
from railmbs.plugins.contact_kalker.contact_table import solve_steps
from railmbs.plugins.contact_kalker.geometry import (
    MAX_POINTS,
    N_GEOM,
    ContactGeometry,
    contact_minima_numpy,
    contact_points,
    rotation_matrix,
)
from railmbs.plugins.profiles import WheelRailPair, s1002_profile, uic60_profile


@njit  # compiled fresh: a cached loop would keep stale inlined library kernels
def _loop(wb, wc, rb, rc, pl, poss, rots, out, pens):
    total = 0
    for k in range(poss.shape[0]):
        n = contact_points(wb, wc, rb, rc, 1.0, pl, poss[k], rots[k], 0.0, out)
        total += n
        best = -1.0
        for i in range(max(n, 0)):
            best = max(best, out[i, 3])
        pens[k] = best
    return total


def main() -> None:
    pair = WheelRailPair(s1002_profile(), uic60_profile())
    geo = ContactGeometry(pair)
    wb, wc = geo.wheel_arrays
    rb, rc = geo.rail_arrays
    pl = geo.placement["right"]
    rng = np.random.default_rng(0)
    n = 4000
    poss = np.zeros((n, 3))
    rots = np.zeros((n, 3, 3))
    for k in range(n):
        poss[k] = [0.0, rng.uniform(-8e-3, 8e-3), 0.46 + rng.uniform(-2e-4, 1e-4)]
        rots[k] = rotation_matrix(rng.uniform(-2e-3, 2e-3), rng.uniform(-5e-3, 5e-3))
    out = np.zeros((MAX_POINTS, N_GEOM))
    pens = np.zeros(n)
    t0 = time.perf_counter()
    _loop(wb, wc, rb, rc, pl, poss[:2], rots[:2], out, pens[:2])
    compile_s = time.perf_counter() - t0
    best = np.inf
    for _ in range(7):
        t0 = time.perf_counter()
        total = _loop(wb, wc, rb, rc, pl, poss, rots, out, pens)
        best = min(best, time.perf_counter() - t0)
    geometry_us = best / n * 1e6

    # numpy reference on a subset (same poses), with a check of the deepest penetration
    m = 12
    t0 = time.perf_counter()
    worst = 0.0
    for k in range(m):
        ref = contact_minima_numpy(geo.wheel_arrays, geo.rail_arrays, pl, poss[k], rots[k])
        pen_ref = ref[:, 2].max() if ref.size else -1.0
        if pen_ref >= -1e-4 or pens[k] >= -1e-4:
            worst = max(worst, abs(pen_ref - pens[k]))
    reference_us = (time.perf_counter() - t0) / m * 1e6

    y = np.round(np.arange(-15e-3, 15.00001e-3, 1e-4), 10)
    solve_steps(pair, y[:3], None, 1e4)
    t0 = time.perf_counter()
    steps = solve_steps(pair, y, None, 1e4)
    table_s = time.perf_counter() - t0

    from railmbs.plugins.contact_kalker.table_cli import compute

    args = argparse.Namespace(
        wheel="S1002", rail="UIC60", inclination="1/40", gauge_mm=1435.0, flange_back_mm=1360.0,
        radius_mm=460.0, wheel_load_n=1e4, lateral_shift_mm="-15:15:0.1", yaw_mrad=None,
        conicity_amplitude_mm=3.0, json=True, plot=None,
    )  # fmt: skip
    t0 = time.perf_counter()
    result = compute(args)
    cli_s = time.perf_counter() - t0

    print(f"online search: {geometry_us:.2f} us per wheel ({total / n:.2f} points on average)")
    print(f"numpy brute-force reference: {reference_us:.0f} us per wheel; max |dpen| {worst:.2e} m")
    print(f"contact table +-15 mm / 0.1 mm ({y.size} steps, 10 kN): {table_s:.3f} s")
    print(f"contact-table command (table + conicity): {cli_s:.3f} s, "
          f"tan(gamma_e) at 3 mm = {result['equivalent_conicity']:.4f}")  # fmt: skip
    assert worst < 1e-7, worst
    assert steps.records.shape[-1] == rec.N_GEOM
    print(
        json.dumps(
            {
                "geometry_us": round(geometry_us, 3),
                "reference_us": round(reference_us, 1),
                "speedup_vs_reference": round(reference_us / geometry_us, 1),
                "table_s": round(table_s, 4),
                "cli_s": round(cli_s, 4),
                "compile_s": round(compile_s, 2),
                "max_penetration_diff_m": worst,
            }
        )
    )


if __name__ == "__main__":
    main()
