"""Benchmark: compiled RHS and RK4 step of a 10-body rigid chain with 20 spring-dampers.

Compares against a plain Python/numpy implementation of the same right-hand side in the same
run (and checks that both give the same x'). Last line: one JSON object with
``rhs_us``, ``rk4_step_us``, ``speedup_vs_reference``, ``compile_s``.

Run: ``python benchmarks/core_rhs.py``
"""

from __future__ import annotations

import json
import time

import numpy as np
from scipy.spatial.transform import Rotation

import railmbs


def build_chain(n_bodies: int = 10) -> railmbs.Vehicle:
    """A chain of rigid bodies along x, each joined to its neighbours by two bushings."""
    v = railmbs.Vehicle(speed_m_s=50.0, gravity_m_s2=9.81, name="chain10")
    rng = np.random.default_rng(1)
    prev = v.track.marker("origin")
    k = np.diag([2e6, 1e6, 1.5e6, 2e5, 3e5, 1e5])
    d = np.diag([2e3, 1e3, 1.5e3, 2e2, 3e2, 1e2])
    for i in range(n_bodies):
        b = v.add_body(
            f"b{i}",
            mass_kg=100.0 + 10 * i,
            inertia_kg_m2=[10.0, 12.0, 15.0, 0.5, 0.2, 0.1],
            com_m=[0.01, 0.02, -0.01],
            position_m=[1.0 * (i + 1), 0.0, 0.0],
            angles_rad=rng.normal(0, 0.01, 3),
            angle_rates_rad_s=[0.1, 30.0, 0.2],
        )
        b.add_marker("left", [-0.5, 0.0, 0.0])
        b.add_marker("right", [0.5, 0.0, 0.0])
        v.connect(
            "spring_damper",
            prev,
            b.marker("left"),
            k=k,
            d=d,
            deflection0=[0.5 if i == 0 else 0.0, 0, 0, 0, 0, 0],
        )
        v.connect(
            "spring_damper",
            v.track.marker("origin"),
            b.marker("origin"),
            k=k * 0.1,
            d=d * 0.1,
            deflection0=[1.0 * (i + 1), 0, 0, 0, 0, 0],
        )
        prev = b.marker("right")
    return v


# ----------------------------------------------------------------------------- reference
def _rot(seq: str, a) -> np.ndarray:
    return Rotation.from_euler(seq.upper(), a).as_matrix()


def _hmap(seq: str, a, ad):
    # numerical derivative-free closed form via unit rates
    axes = {"x": 0, "y": 1, "z": 2}
    i, j, k = (axes[c] for c in seq)
    e = np.eye(3)
    Rk = Rotation.from_euler(seq[2].upper(), a[2]).as_matrix()
    Rj = Rotation.from_euler(seq[1].upper(), a[1]).as_matrix()
    H = np.column_stack([Rk.T @ Rj.T @ e[i], Rk.T @ e[j], e[k]])
    c1 = H[:, 0]
    c2 = H[:, 1]
    dc2 = -ad[2] * np.cross(e[k], c2)
    dc1 = -ad[2] * np.cross(e[k], c1) + Rk.T @ (-ad[1] * np.cross(e[j], Rj.T @ e[i]))
    return H, dc1 * ad[0] + dc2 * ad[1]


def reference_rhs(model, vehicle, x: np.ndarray) -> np.ndarray:
    """Plain numpy right-hand side of the same model (rigid bodies + spring_damper + gravity)."""
    n = model.n_dof
    y, yd = x[:n], x[n:]
    kin = {}
    for b in vehicle.bodies:
        off, nf = model.body_offsets[b.name]
        q = b.q0.copy()
        qd = np.zeros(6)
        free = np.array(b.free_mask)
        q[free] = y[off : off + nf]
        qd[free] = yd[off : off + nf]
        R = _rot(b.rotation_sequence, q[3:])
        H, hd = _hmap(b.rotation_sequence, q[3:], qd[3:])
        wb = H @ qd[3:]
        w = R @ wb
        kin[b.name] = (q, qd, R, H, hd, wb, w, free)
    track = (np.zeros(6), np.zeros(6), np.eye(3), None, None, np.zeros(3), np.zeros(3), None)

    def marker_state(m):
        q, qd, R, H, hd, wb, w, free = track if m.body.is_ground else kin[m.body.name]
        p = q[:3] + R @ m.position_m
        return p, R @ m.orientation, qd[:3] + np.cross(w, R @ m.position_m), w

    loads = {b.name: np.zeros(6) for b in vehicle.bodies}

    def add(m, f, t, pos):
        if m.body.is_ground:
            return
        q = kin[m.body.name][0]
        loads[m.body.name][:3] += f
        loads[m.body.name][3:] += t + np.cross(pos - q[:3], f)

    for el in vehicle.elements:
        if el.type_name == "gravity":
            m = el.markers[0]
            p, *_ = marker_state(m)
            add(m, el.params["mass_kg"] * el.params["g_m_s2"], np.zeros(3), p)
            continue
        mi, mj = el.markers
        pi, Ri, vi, wi = marker_state(mi)
        pj, Rj, vj, wj = marker_state(mj)
        e = np.empty(6)
        e[:3] = Ri.T @ (pj - pi)
        Rr = Ri.T @ Rj
        e[3:] = 0.5 * np.array([Rr[2, 1] - Rr[1, 2], Rr[0, 2] - Rr[2, 0], Rr[1, 0] - Rr[0, 1]])
        wi_i = Ri.T @ wi
        ed = np.empty(6)
        ed[:3] = Ri.T @ (vj - vi) - np.cross(wi_i, e[:3])
        G = 0.5 * (np.trace(Rr) * np.eye(3) - Rr)
        ed[3:] = G @ (Ri.T @ (wj - wi))
        lam = (
            el.params["preload"]
            - el.params["k"] @ (e - el.params["deflection0"])
            - el.params["d"] @ ed
        )
        f = Ri @ lam[:3]
        tj = Ri @ (G.T @ lam[3:])
        add(mj, f, tj, pj)
        add(mi, -f, -tj + Ri @ np.cross(lam[:3], e[:3]), pi)

    xd = np.zeros_like(x)
    xd[:n] = yd
    for b in vehicle.bodies:
        q, qd, R, H, hd, wb, w, free = kin[b.name]
        m, c = b.mass_kg, b.com_m
        IO = b.inertia_kg_m2 + m * (c @ c * np.eye(3) - np.outer(c, c))
        ct = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
        M6 = np.block([[m * np.eye(3), -m * R @ ct], [m * ct @ R.T, IO]])
        g = loads[b.name].copy()
        g[3:] = R.T @ g[3:]
        g[:3] -= m * R @ np.cross(wb, np.cross(wb, c))
        g[3:] -= np.cross(wb, IO @ wb)
        g -= M6 @ np.concatenate([np.zeros(3), hd])
        J = np.zeros((6, 6))
        J[:3, :3] = np.eye(3)
        J[3:, 3:] = H
        J = J[:, free]
        A = J.T @ M6 @ J
        off, nf = model.body_offsets[b.name]
        xd[n + off : n + off + nf] = np.linalg.solve(A, J.T @ g)
    return xd


def main() -> None:
    t0 = time.perf_counter()
    v = build_chain()
    model = v.compile()
    compile_s = time.perf_counter() - t0
    x = model.x0.copy()
    x[model.n_dof :] += 0.01
    xd_ref = reference_rhs(model, v, x)
    xd = model.rhs(0.0, x)
    agree = float(np.max(np.abs(xd - xd_ref)) / max(1.0, np.max(np.abs(xd_ref))))
    # compiled RHS: time many evaluations inside one compiled call-free loop of calls
    out = np.zeros_like(x)
    ev = model.evaluate_into
    for _ in range(1000):
        ev(0.0, x, out)
    n = 20000
    t = time.perf_counter()
    for _ in range(n):
        ev(0.0, x, out)
    per_call_py = (time.perf_counter() - t) / n
    # RK4 steps in one compiled loop (no Python per step); RHS cost = step / 4
    xs = x.copy()
    model.integrate(0.0, 1e-3, xs, method="rk4", dt_s=1e-5)
    # median of five repeats (the minimum is printed too: the spread shows machine load)
    nsteps = 20000
    steps = []
    for _ in range(5):
        xs = x.copy()
        t = time.perf_counter()
        model.integrate(0.0, nsteps * 1e-5, xs, method="rk4", dt_s=1e-5)
        steps.append((time.perf_counter() - t) / nsteps)
    rk4_step = float(np.median(steps))
    rk4_best = min(steps)
    rhs_us = rk4_step / 4 * 1e6
    nref = 200
    t = time.perf_counter()
    for _ in range(nref):
        reference_rhs(model, v, x)
    ref = (time.perf_counter() - t) / nref
    print(
        f"bodies: {len(v.bodies)}, spring-dampers: {sum(e.type_name == 'spring_damper' for e in v.elements)}, dof: {model.n_dof}"
    )
    print(
        f"compiled RHS inside the RK4 loop: {rhs_us:.2f} us median of 5 (best {rk4_best / 4 * 1e6:.2f} us;"
        f" one call from Python: {per_call_py * 1e6:.2f} us)"
    )
    print(
        f"RK4 step: {rk4_step * 1e6:.2f} us; numpy reference RHS: {ref * 1e6:.1f} us; agreement {agree:.1e}"
    )
    print(
        json.dumps(
            {
                "rhs_us": round(rhs_us, 3),
                "rk4_step_us": round(rk4_step * 1e6, 3),
                "speedup_vs_reference": round(ref / (rhs_us * 1e-6), 1),
                "compile_s": round(compile_s, 3),
            }
        )
    )


if __name__ == "__main__":
    main()
