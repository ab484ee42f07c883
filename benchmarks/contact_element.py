"""Benchmark of the ``wheel_rail_contact`` force element: one full contact evaluation of a wheel.

Times, on one core, inside a compiled loop (as in the time integration):

* ``contact_eval_us``: one call of the element's group kernel for one wheel — relative pose
  from the markers, contact-point search, radius map, Hertz, creepages, FASTSIM at the in-loop
  default grid, loads and the contact-patch records;
* ``fastsim_us``: FASTSIM alone at the default grid for the same patch;
* ``speedup_vs_reference``: time of a straightforward NumPy/SciPy implementation of the same
  chain in the same run — brute-force gap minimisation on a profile grid
  (``geometry.contact_minima_numpy``), Hertz through ``scipy.special.ellipk/ellipe`` and
  ``brentq``, vectorised creepages, Kalker's original FASTSIM vectorised over strips
  (``fastsim_reference.classic_fastsim_numpy``) on a grid of the same size — divided by
  ``contact_eval_us``. The reference's penetration and normal force are checked against the
  compiled chain.

Cases: a wheelset 2 mm off centre at 30 m/s with 0.5 mrad yaw (one tread contact, creepage and
spin; the headline figures) and the centred wheelset (two-point contact on S1002/UIC60 1:40:
two patches, so Hertz and FASTSIM twice; printed on the line before the JSON).

Run: ``python benchmarks/contact_element.py``; last line: one JSON object.
"""

from __future__ import annotations

import json
import math
import time

import numpy as np
from numba import njit
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from railmbs.plugins.contact_kalker import element as wrc
from railmbs.plugins.contact_kalker.fastsim import DEFAULT_NX, DEFAULT_NY, N_FIELD, fastsim_core
from railmbs.plugins.contact_kalker.fastsim_reference import classic_fastsim_numpy
from railmbs.plugins.contact_kalker.geometry import ContactGeometry, contact_minima_numpy
from railmbs.rail import contact_patch as cp
from railmbs.rail.kalker import flexibilities, flexibilities_nb

V0 = 30.0
R0 = 0.46
E_PA, NU = 2.1e11, 0.28
E_STAR = E_PA / (2.0 * (1.0 - NU**2))
G_PA = E_PA / (2.0 * (1.0 + NU))


def rz_rx_ry(yaw, roll, spin):
    cz, sz = math.cos(yaw), math.sin(yaw)
    cx, sx = math.cos(roll), math.sin(roll)
    cy, sy = math.cos(spin), math.sin(spin)
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1.0]])
    rx = np.array([[1.0, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1.0, 0], [-sy, 0, cy]])
    return rz @ rx @ ry


def setup(lateral_m, yaw_rad):
    """Packed element (right wheel) and marker arrays for a wheelset pose in contact."""
    etype = wrc.WheelRailContactType()
    params = etype.validate({"side": "right", "speed_m_s": V0}, "benchmark")
    pair = params["pair"]
    geom = ContactGeometry(pair, near_gap_m=1.0)
    vert = 0.0
    for _ in range(6):
        vert += geom.search("right", lateral_m, vert, 0.0, yaw_rad)[:, 3].max() - 6e-5
    ints, floats = etype.pack(params, [0, 1], 0, {})
    ei = ints.reshape(1, -1)
    ef = floats.reshape(1, -1)
    rot_ws = rz_rx_ry(yaw_rad, 0.0, 0.7)
    centre = np.array([0.0, lateral_m, R0 + vert])
    mk_pos = np.zeros((2, 3))
    mk_rot = np.zeros((2, 3, 3))
    mk_pos[0] = centre + rot_ws @ np.array([0.0, -0.75, 0.0])
    mk_rot[0] = rot_ws
    mk_rot[1] = np.eye(3)
    mk_vel = np.zeros((2, 3))
    mk_vel[0] = [0.0, 0.01, 0.0]
    mk_omg = np.zeros((2, 3))
    mk_omg[0] = rot_ws @ np.array([0.0, V0 * (1 - 2e-4) / 0.4598, 0.0])
    return {
        "ei": ei,
        "ef": ef,
        "pos": mk_pos,
        "rot": mk_rot,
        "vel": mk_vel,
        "omg": mk_omg,
        "pair": pair,
        "params": params,
        "rot_ws": rot_ws,
    }


@njit  # compiled fresh: a cached loop would keep stale inlined library kernels
def time_kernel(n, ei, ef, pos, rot, vel, omg, load, slow, aux):
    s = 0.0
    for k in range(n):
        for j in range(6):
            load[0, j] = 0.0
            load[1, j] = 0.0
        pos[0, 2] += 1e-12 * ((k & 1) - 0.5)  # defeat any loop-invariant hoisting
        wrc.wheel_rail_contact_kernel(0.0, ei, ef, pos, rot, vel, omg, load, slow, aux)
        s += load[0, 2]
    return s


@njit  # compiled fresh: a cached loop would keep stale inlined library kernels
def time_fastsim(n, a, b, xi, eta, phi, fn, mu, g, nu, v, nx, ny):
    field = np.empty((0, 0, N_FIELD))
    s = 0.0
    for k in range(n):
        l1, l2, l3 = flexibilities_nb(a, b, g, nu)
        fx, fy, mz, pw, sh = fastsim_core(
            a, b, xi * (1.0 + 1e-12 * k), eta, phi, fn, 0.3, l1, l2, l3, v, nx, ny, False, field
        )
        s += fx
    return s


def best_of(fn, *args, repeats=5):
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best


# --------------------------------------------------------------------------- NumPy reference


def hertz_scipy(a_sum, b_sum, pen):
    a_maj, a_min = min(a_sum, b_sum), max(a_sum, b_sum)

    def shape(m):
        k, e = ellipk(m), ellipe(m)
        return (1.0 - m) * (k - e) / (e - (1.0 - m) * k) - a_maj / a_min

    m = brentq(shape, 1e-12, 1.0 - 1e-12, xtol=1e-14)
    k, e = ellipk(m), ellipe(m)
    d = (k - e) / m
    force = (2.0 * math.pi * E_STAR / 3.0) * (pen / k) ** 1.5 * math.sqrt(d / a_maj)
    major = (3.0 * force * d / (2.0 * math.pi * E_STAR * a_maj)) ** (1.0 / 3.0)
    minor = major * math.sqrt(1.0 - m)
    return (major, minor, force) if a_sum <= b_sum else (minor, major, force)


def reference_chain(case):
    """Straightforward NumPy/SciPy implementation of the chain for the right wheel."""
    from railmbs.rail.spline import eval_spline_numpy

    pair = case["pair"]
    rot = case["rot"][0]
    centre = case["pos"][0]
    etype = wrc.WheelRailContactType()
    placement = etype.placement(case["params"])
    # non-spinning frame of the wheel marker (roll and yaw only)
    e_y = rot[:, 1]
    h = math.hypot(e_y[0], e_y[1])
    x_ns = np.array([e_y[1] / h, -e_y[0] / h, 0.0])
    rot_ns = np.column_stack([x_ns, e_y, np.cross(x_ns, e_y)])
    wb, wc = pair.wheel.spline_arrays()
    rb, rc = pair.rail.spline_arrays()
    minima = contact_minima_numpy(
        (wb, wc), (rb, rc), placement, centre, rot_ns, dy_m=5e-5, n_theta=21, theta_max_rad=0.02
    )
    out = []
    for yw, _gap, pen, yr in minima:
        if not pen > 0.0:
            continue
        zw, dzw, ddzw = (v[0] for v in eval_spline_numpy(wb, wc, np.array([yw])))
        zr, dzr, ddzr = (v[0] for v in eval_spline_numpy(rb, rc, np.array([yr])))
        rho = R0 + zw
        qw = 1.0 / math.sqrt(1.0 + dzw * dzw)
        qr = 1.0 / math.sqrt(1.0 + dzr * dzr)
        a_sum = 0.5 * qw / rho
        b_sum = 0.5 * (-ddzw * qw**3 - ddzr * qr**3)
        a, b, fn = hertz_scipy(a_sum, b_sum, pen)
        # contact point and normal in the track frame (rail placement), creepages
        ar = placement[:4].reshape(2, 2)
        br = placement[4:6]
        p_yz = ar @ np.array([yr, zr]) + br
        n_yz = np.linalg.inv(ar).T @ np.array([-dzr, 1.0])
        n = np.array([0.0, *n_yz]) / np.linalg.norm(n_yz)
        p = np.array([0.0, *p_yz]) - 0.5 * pen * n
        vw = case["vel"][0] + np.cross(case["omg"][0], p - centre)
        vr = np.array([-V0, 0.0, 0.0])
        tx = np.cross(e_y, n)
        tx /= np.linalg.norm(tx)
        ty = np.cross(n, tx)
        speed = tx @ (case["vel"][0] - vr)
        dv = vw - vr
        xi, eta = tx @ dv / speed, ty @ dv / speed
        phi = n @ case["omg"][0] / speed
        l1, l2, l3 = flexibilities(a, b, G_PA, NU)
        fx, fy, mz, pw, sh = classic_fastsim_numpy(
            a, b, xi, eta, phi, fn, 0.3, l1, l2, l3, speed, DEFAULT_NX, DEFAULT_NY
        )
        out.append((pen, fn, fx, fy))
    return out


def main() -> None:
    rows = {}
    for label, lateral, yaw in (("tread", 0.002, 5e-4), ("two-point", 0.0, 0.0)):
        case = setup(lateral, yaw)
        load = np.zeros((2, 6))
        slow = np.zeros(1)
        aux = np.zeros(wrc.N_AUX)
        args = (case["ei"], case["ef"], case["pos"], case["rot"], case["vel"], case["omg"])
        time_kernel(10, *args, load, slow, aux)
        n = 20000
        t = best_of(time_kernel, n, *args, load, slow, aux) / n
        rec = aux[: wrc.MAX_POINTS * cp.N_FIELDS].reshape(wrc.MAX_POINTS, cp.N_FIELDS)
        ex = aux[wrc.MAX_POINTS * cp.N_FIELDS :]
        act = rec[:, cp.ACTIVE] > 0.5
        p0 = rec[np.argmax(rec[:, cp.NORMAL_FORCE_N])]
        fargs = (
            p0[cp.A_M],
            p0[cp.B_M],
            p0[cp.XI],
            p0[cp.ETA],
            p0[cp.PHI_PER_M],
            p0[cp.NORMAL_FORCE_N],
            0.3,
            G_PA,
            NU,
            V0,
            DEFAULT_NX,
            DEFAULT_NY,
        )
        time_fastsim(10, *fargs)
        tf = best_of(time_fastsim, n, *fargs) / n
        ref = reference_chain(case)
        t_ref = best_of(reference_chain, case, repeats=3)
        pens = sorted(ex[wrc.X_PEN : wrc.X_PEN + wrc.MAX_POINTS][act])
        ref_pens = sorted(r[0] for r in ref)
        n_comp = sorted(rec[act, cp.NORMAL_FORCE_N])
        n_ref = sorted(r[1] for r in ref)
        rows[label] = {
            "contact_eval_us": t * 1e6,
            "fastsim_us": tf * 1e6,
            "reference_ms": t_ref * 1e3,
            "points": int(act.sum()),
            "penetration_um": [round(1e6 * p, 3) for p in pens],
            "penetration_ref_um": [round(1e6 * p, 3) for p in ref_pens],
            "normal_force_n": [round(x, 1) for x in n_comp],
            "normal_force_ref_n": [round(x, 1) for x in n_ref],
            "fx_n": [round(x, 1) for x in rec[act, cp.FX_N]],
            "fx_ref_n": [round(r[2], 1) for r in ref],
        }
        print(f"{label}: {json.dumps(rows[label])}")
    tread = rows["tread"]["contact_eval_us"]
    two = rows["two-point"]["contact_eval_us"]
    fs = rows["tread"]["fastsim_us"]
    speedup = rows["tread"]["reference_ms"] * 1e3 / tread
    print(
        f"full contact evaluation (one tread contact): {tread:.2f} us (target <= 20 us); "
        f"two-point contact {two:.2f} us; FASTSIM {fs:.2f} us; NumPy reference {speedup:.0f}x "
        "slower"
    )
    from railmbs.plugins.contact_kalker.contact_table import solve_steps

    y = np.round(np.arange(-15e-3, 15.00001e-3, 1e-4), 10)
    pair = setup(0.002, 5e-4)["pair"]
    solve_steps(pair, y[:3], None, 1e4)
    t0 = time.perf_counter()
    solve_steps(pair, y, None, 1e4)
    table_s = time.perf_counter() - t0
    print(
        json.dumps(
            {
                "contact_eval_us": round(tread, 3),
                "fastsim_us": round(fs, 3),
                "speedup_vs_reference": round(speedup, 1),
                "table_s": round(table_s, 4),
            }
        )
    )


if __name__ == "__main__":
    main()
