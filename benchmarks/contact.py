"""Benchmark of the wheel-rail contact chain (issue 3, performance).

Times, on one core,

* ``hertz_us``: the compiled Hertz kernel (curvature sums -> a, b, approach, pmax);
* ``fastsim_us``: compiled FASTSIM at the in-loop default grid, mean over a mix of contact
  cases (the ``railmbs creep`` example, pure creepage in partial and full slip, spin-dominated
  patches), called from compiled code as in the time loop;
* the plain NumPy reference (Kalker's original algorithm, vectorised over strips) on a grid
  of the same size, and ``speedup_vs_reference``;
* the accuracy of the default grid against the converged solution (300 x 300) over seeded
  random creepages (a/b in [0.3, 3.3], normalised creepages up to 5, 30 % spin-dominated), with
  the error measures of docs/contact.md.

* ``contact_eval_us``: one full contact evaluation of a wheel — the ``wheel_rail_contact``
  element kernel (pose, contact search, radius map, Hertz, creepages, FASTSIM, loads) for a
  wheelset 2 mm off centre with 0.5 mrad yaw (the case of ``benchmarks/contact_element.py``,
  which also compares it with a NumPy/SciPy chain);
* ``table_s``: the S1002/UIC60 1:40 contact table for ±15 mm in 0.1 mm steps (301 steps,
  10 kN wheel load; ``benchmarks/contact_geometry.py`` has the details).

Last line: one JSON object.

Run: ``python benchmarks/contact.py``
"""

from __future__ import annotations

import json
import math
import time

import numpy as np
from numba import njit

from railmbs.plugins.contact_kalker.fastsim import (
    DEFAULT_NX,
    DEFAULT_NY,
    fastsim_core,
    fastsim_kernel,
)
from railmbs.plugins.contact_kalker.fastsim_reference import classic_fastsim_numpy
from railmbs.plugins.contact_kalker.hertz import ElasticMaterials, hertz_kernel
from railmbs.rail.kalker import flexibilities, kalker_coefficients

G, NU, V = 8.2e10, 0.28, 30.0

#: (a_m, b_m, xi, eta, phi_per_m, normal_force_n, mu)
CASES = [
    (8e-3, 4e-3, 0.0, -0.000625, 0.625, 82000.0, 0.3),  # railmbs creep example
    (6e-3, 5e-3, 1e-3, 0.0, 0.0, 80000.0, 0.3),  # partial slip, longitudinal
    (6e-3, 5e-3, 0.0, 5e-3, 0.0, 80000.0, 0.3),  # full slip, lateral
    (5e-3, 8e-3, 3e-3, 2e-3, 0.5, 60000.0, 0.35),  # combined
    (4e-3, 6e-3, 0.0, 1e-3, 2.0, 40000.0, 0.3),  # flange-like, spin-dominated
    (6e-3, 6e-3, 0.0, 0.0, 2.0, 82000.0, 0.3),  # pure spin
]


@njit  # compiled fresh: a cached loop would keep stale inlined library kernels
def _loop_fastsim(cases: np.ndarray, reps: int, nx: int, ny: int) -> float:
    s = 0.0
    for r in range(reps):
        for i in range(cases.shape[0]):
            c = cases[i]
            out = fastsim_kernel(
                c[0],
                c[1],
                c[2] * (1.0 + 1e-12 * r),
                c[3],
                c[4],
                c[5],
                c[6],
                8.2e10,
                0.28,
                30.0,
                nx,
                ny,
                False,
            )
            s += out[0] + out[3]
    return s


@njit  # compiled fresh: a cached loop would keep stale inlined library kernels
def _loop_hertz(reps: int, e_star: float) -> float:
    s = 0.0
    for r in range(reps):
        out = hertz_kernel(1.2 + 1e-9 * r, 3.5, 6e4, False, e_star)
        s += out[0]
    return s


def _best_of(fn, repeat: int = 5) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def accuracy_study(n_cases: int = 200, seed: int = 7) -> dict[str, float]:
    """Errors [%] of the default grid against 300 x 300 (measures of docs/contact.md)."""
    rng = np.random.default_rng(seed)
    n, mu = 8.0e4, 0.3
    err = {"force": [], "mz": [], "power": []}
    for _ in range(n_cases):
        ratio = math.exp(rng.uniform(math.log(0.3), math.log(3.3)))
        a, b = 6e-3 * math.sqrt(ratio), 6e-3 / math.sqrt(ratio)

        def draw(p_zero: float, hi: float) -> float:
            if rng.random() < p_zero:
                return 0.0
            return rng.choice([-1.0, 1.0]) * 10 ** rng.uniform(-2, math.log10(hi))

        if rng.random() < 0.3:  # spin-dominated
            xn, en, pn = (
                draw(0.5, 0.3),
                draw(0.5, 0.3),
                rng.choice([-1, 1]) * 10 ** rng.uniform(-1, math.log10(5)),
            )
        else:
            xn, en, pn = draw(0.2, 5), draw(0.2, 5), draw(0.4, 3)
        c11, c22, c23 = kalker_coefficients(a / b, NU)
        xi = xn * mu * n / (G * a * b * c11) or 1e-6
        eta = en * mu * n / (G * a * b * c22)
        phi = pn * mu * n / (G * (a * b) ** 1.5 * c23)
        l1, l2, l3 = flexibilities(a, b, G, NU)
        empty = np.zeros((0, 0, 7))
        ref = np.array(
            fastsim_core(a, b, xi, eta, phi, n, mu, l1, l2, l3, V, 300, 300, False, empty)
        )
        res = np.array(
            fastsim_core(
                a, b, xi, eta, phi, n, mu, l1, l2, l3, V, DEFAULT_NX, DEFAULT_NY, False, empty
            )
        )
        f = math.hypot(ref[0], ref[1])
        err["force"].append(math.hypot(*(res[:2] - ref[:2])) / max(f, 0.2 * mu * n))
        err["mz"].append(abs(res[2] - ref[2]) / max(abs(ref[2]), 0.1 * mu * n * math.sqrt(a * b)))
        err["power"].append(abs(res[3] - ref[3]) / ref[3])
    out = {}
    for key, values in err.items():
        v = 100.0 * np.array(values)
        out[f"{key}_max_pct"] = float(v.max())
        out[f"{key}_p95_pct"] = float(np.percentile(v, 95))
        out[f"{key}_median_pct"] = float(np.median(v))
    return out


def main() -> None:
    cases = np.array(CASES)
    e_star = ElasticMaterials().effective_modulus_pa
    t0 = time.perf_counter()
    _loop_fastsim(cases, 1, DEFAULT_NX, DEFAULT_NY)
    _loop_hertz(1, e_star)
    compile_s = time.perf_counter() - t0

    reps = 2000
    t_fs = _best_of(lambda: _loop_fastsim(cases, reps, DEFAULT_NX, DEFAULT_NY))
    fastsim_us = t_fs / (reps * len(CASES)) * 1e6
    per_case = []
    for c in cases:
        t = _best_of(lambda c=c: _loop_fastsim(c[None, :], reps, DEFAULT_NX, DEFAULT_NY))
        per_case.append(t / reps * 1e6)
    t_h = _best_of(lambda: _loop_hertz(20000, e_star))
    hertz_us = t_h / 20000 * 1e6

    # plain NumPy reference on a grid of the same size (Kalker's algorithm)
    ref_reps = 50

    def numpy_run() -> None:
        for c in CASES:
            a, b, xi, eta, phi, n, mu = c
            l1, l2, l3 = flexibilities(a, b, G, NU)
            for _ in range(ref_reps):
                classic_fastsim_numpy(
                    a, b, xi, eta, phi, n, mu, l1, l2, l3, V, DEFAULT_NX, DEFAULT_NY
                )

    t_np = _best_of(numpy_run, repeat=3)
    numpy_us = t_np / (ref_reps * len(CASES)) * 1e6

    acc = accuracy_study()

    # full contact evaluation and contact table (helpers of the sibling benchmarks)
    from contact_element import setup, time_kernel

    from railmbs.plugins.contact_kalker import element as wrc
    from railmbs.plugins.contact_kalker.contact_table import solve_steps

    case = setup(0.002, 5e-4)
    kargs = (case["ei"], case["ef"], case["pos"], case["rot"], case["vel"], case["omg"])
    kbuf = (np.zeros((2, 6)), np.zeros(1), np.zeros(wrc.N_AUX))
    time_kernel(10, *kargs, *kbuf)
    n_eval = 20000
    contact_eval_us = _best_of(lambda: time_kernel(n_eval, *kargs, *kbuf)) / n_eval * 1e6
    y = np.round(np.arange(-15e-3, 15.00001e-3, 1e-4), 10)
    solve_steps(case["pair"], y[:3], None, 1e4)
    t0 = time.perf_counter()
    solve_steps(case["pair"], y, None, 1e4)
    table_s = time.perf_counter() - t0
    print(f"compile + first call          {compile_s:8.2f} s")
    print(f"Hertz (compiled)              {hertz_us:8.3f} us per call")
    print(f"FASTSIM {DEFAULT_NX}x{DEFAULT_NY} (compiled)     {fastsim_us:8.3f} us per call (mean)")
    for c, t in zip(CASES, per_case):
        print(
            f"    a={c[0] * 1e3:.0f} b={c[1] * 1e3:.0f} mm xi={c[2]:g} eta={c[3]:g} "
            f"phi={c[4]:g}: {t:.2f} us"
        )
    print(f"full contact evaluation       {contact_eval_us:8.2f} us per wheel (tread contact)")
    print(f"contact table +-15 mm/0.1 mm  {table_s:8.3f} s ({y.size} steps)")
    print(f"FASTSIM NumPy reference       {numpy_us:8.1f} us per call")
    print(f"speedup vs reference          {numpy_us / fastsim_us:8.1f} x")
    print("default grid vs converged (300 x 300), 200 seeded cases [%]:")
    for key in ("force", "mz", "power"):
        print(
            f"    {key:6s} max {acc[key + '_max_pct']:.2f}  p95 {acc[key + '_p95_pct']:.2f}  "
            f"median {acc[key + '_median_pct']:.3f}"
        )
    print(
        json.dumps(
            {
                "contact_eval_us": round(contact_eval_us, 3),
                "fastsim_us": round(fastsim_us, 3),
                "speedup_vs_reference": round(numpy_us / fastsim_us, 1),
                "table_s": round(table_s, 4),
                "fastsim_max_us": round(max(per_case), 3),
                "hertz_us": round(hertz_us, 3),
                "fastsim_max_error_pct": round(
                    max(acc["force_max_pct"], acc["mz_max_pct"], acc["power_max_pct"]), 2
                ),
            }
        )
    )


if __name__ == "__main__":
    main()
