"""Benchmark of the flexible wheelset (issue 4, performance).

Times, for the beam-level ICE 1 BA 14-like wheelset, (a) FE assembly + free-free modal
analysis with classification (``modal_s``), (b) the SID shape integrals of the paper's 7
modes with all named markers and geometric stiffening (``sid_s``; target: together <= 1 s),
(c) a 31-speed Campbell diagram and (d) one right-hand-side evaluation of the floating-frame
flexible wheelset in the MBS (6 rigid + 7 elastic DOF, journals on primary springs, gravity):
compiled, measured inside the compiled RK4 loop and divided by 4 (``rhs_us``, target <= 3 us),
against the plain numpy implementation :func:`reference_rhs` of the same equations in the
same run (``speedup_vs_reference``, target >= 30), after checking that both agree.

Run: ``python benchmarks/flexible.py``; the last line is JSON.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the working tree's railmbs

import railmbs  # noqa: E402
from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model  # noqa: E402
from railmbs.plugins.bodies_flexible.beam.campbell import campbell_diagram, kmh_to_rad_s
from railmbs.plugins.bodies_flexible.fembs import FEModel, select_rotor_modes, shape_integrals
from railmbs.plugins.bodies_flexible.modes import modal_analysis
from railmbs.plugins.studies_ice1.wheelset import ice1_ba14_geometry


# ----------------------------------------------------------------------------- reference
def _hmap(seq: str, a, ad):
    axes = {"x": 0, "y": 1, "z": 2}
    i, j, k = (axes[c] for c in seq)
    e = np.eye(3)
    Rk = Rotation.from_euler(seq[2].upper(), a[2]).as_matrix()
    Rj = Rotation.from_euler(seq[1].upper(), a[1]).as_matrix()
    H = np.column_stack([Rk.T @ Rj.T @ e[i], Rk.T @ e[j], e[k]])
    dc2 = -ad[2] * np.cross(e[k], H[:, 1])
    dc1 = -ad[2] * np.cross(e[k], H[:, 0]) + Rk.T @ (-ad[1] * np.cross(e[j], Rj.T @ e[i]))
    return H, dc1 * ad[0] + dc2 * ad[1]


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _hat(w):
    return np.array([w[0] ** 2, w[1] ** 2, w[2] ** 2, w[0] * w[1], w[1] * w[2], w[0] * w[2]])


def reference_rhs(model, vehicle, x: np.ndarray, t_s: float = 0.0) -> np.ndarray:
    """Plain numpy right-hand side: flexible bodies + gravity, spring_damper, spin_drive.

    The floating-frame equations of :mod:`railmbs.plugins.bodies_flexible.flexible_body`
    written with dense matrices (``M_b``, ``J_y = diag(R^T, H, I)``), nothing shared with
    the compiled kernels but the packed SID data (:func:`prepare`).
    """
    from railmbs.plugins.bodies_flexible.flexible_body import _marker_block, prepare
    from railmbs.plugins.bodies_flexible.spin_drive import kane_profile

    n = model.n_dof
    y, yd = x[:n], x[n:]
    st = {}
    mk = {}
    for b in vehicle.bodies:
        if b.type_name != "flexible":
            raise ValueError("reference_rhs handles flexible bodies only")
        prep = prepare(b)
        nq = prep["Me"].shape[0]
        off, nf = model.body_offsets[b.name]
        free = np.array(b.free_mask)
        nr = int(free.sum())
        q6, qd6 = b.q0.copy(), np.zeros(6)
        q6[free] = y[off : off + nr]
        qd6[free] = yd[off : off + nr]
        q, qd = y[off + nr : off + nf], yd[off + nr : off + nf]
        R = Rotation.from_euler(b.rotation_sequence.upper(), q6[3:]).as_matrix()
        H, hd = _hmap(b.rotation_sequence, q6[3:], qd6[3:])
        w = H @ qd6[3:]
        st[b.name] = (prep, nq, free, nr, q6, qd6, q, qd, R, H, hd, w)
        for m in b.markers:
            blk = _marker_block(b, m, prep)
            c, A = blk[:3], blk[3:12].reshape(3, 3)
            Phi = blk[13 : 13 + 3 * nq].reshape(3, nq)
            Psi = blk[13 + 3 * nq :].reshape(3, nq)
            rho = c + Phi @ q
            mk[m.key] = (
                q6[:3] + R @ rho,
                R @ (np.eye(3) + _skew(Psi @ q)) @ A,
                qd6[:3] + R @ (np.cross(w, rho) + Phi @ qd),
                R @ (w + Psi @ qd),
                Phi,
                Psi,
            )
    for m in vehicle.track.markers:
        mk[m.key] = (m.position_m, m.orientation, np.zeros(3), np.zeros(3), None, None)
    loads = {k: np.zeros(6) for k in mk}
    for el in vehicle.elements:
        P = el.params
        if el.type_name == "gravity":
            loads[el.markers[0].key][:3] += P["mass_kg"] * P["g_m_s2"]
        elif el.type_name == "spin_drive":
            key = el.markers[0].key
            k = "xyz".index(P["axis"])
            i, j = (k + 1) % 3, (k + 2) % 3
            if P["profile"] == "kane":
                th, thd = kane_profile(t_s, *P["p"])
            else:
                th, thd = P["p"][0] * t_s, P["p"][0]
            Rm, om = mk[key][1], mk[key][3]
            err = th + P["theta0_rad"] - np.arctan2(Rm[j, i], Rm[i, i])
            err = (err + np.pi) % (2 * np.pi) - np.pi
            loads[key][3 + k] += P["k_n_m_rad"] * err + P["d_n_m_s_rad"] * (thd - om[k])
        elif el.type_name == "spring_damper":
            pi, Ri, vi, wi, *_ = mk[el.markers[0].key]
            pj, Rj, vj, wj, *_ = mk[el.markers[1].key]
            e = np.empty(6)
            e[:3] = Ri.T @ (pj - pi)
            Rr = Ri.T @ Rj
            e[3:] = 0.5 * np.array([Rr[2, 1] - Rr[1, 2], Rr[0, 2] - Rr[2, 0], Rr[1, 0] - Rr[0, 1]])
            ed = np.empty(6)
            ed[:3] = Ri.T @ (vj - vi) - np.cross(Ri.T @ wi, e[:3])
            G = 0.5 * (np.trace(Rr) * np.eye(3) - Rr)
            ed[3:] = G @ (Ri.T @ (wj - wi))
            lam = P["preload"] - P["k"] @ (e - P["deflection0"]) - P["d"] @ ed
            f = Ri @ lam[:3]
            tj = Ri @ (G.T @ lam[3:])
            loads[el.markers[1].key] += np.concatenate([f, tj])
            loads[el.markers[0].key] += np.concatenate([-f, -tj + Ri @ np.cross(lam[:3], e[:3])])
        else:
            raise ValueError(f"reference_rhs: element type {el.type_name}")
    xd = np.zeros_like(x)
    xd[:n] = yd
    for b in vehicle.bodies:
        prep, nq, free, nr, q6, qd6, q, qd, R, H, hd, w = st[b.name]
        Mb, md, cr = _body_mass(prep, q)
        wt = _skew(w)
        ht = wt @ wt @ md + 2 * wt @ prep["Ct"].T @ qd
        gr = prep["Gr"].reshape(3, nq, 3)
        ge = prep["Ge"].reshape(nq, nq, 3)
        hr = wt @ Mb[3:6, 3:6] @ w + np.einsum("akb,b,k->a", gr, w, qd)
        if prep["lagrange"]:
            u1 = (cr - prep["Cr"]).T @ qd
            u2 = (prep["Cr1"] @ qd).T @ qd
            sd = 2 * np.einsum("i,ick,k->c", qd, prep["Oe1"], q)
            J2d = -np.array(
                [
                    [sd[0], sd[3] / 2, sd[5] / 2],
                    [sd[3] / 2, sd[1], sd[4] / 2],
                    [sd[5] / 2, sd[4] / 2, sd[2]],
                ]
            )
            hr = hr + wt @ u1 + u2 + J2d @ w
        he = (
            np.einsum("ikb,b,k->i", ge, w, qd)
            + (prep["Oe"] + np.einsum("ick,k->ic", prep["Oe1"], q)) @ _hat(w)
            + prep["K"] @ q
            + prep["D"] @ qd
        )
        f = np.zeros(6 + nq)
        for m in b.markers:
            p, _, _, _, Phi, Psi = mk[m.key]
            F, T = R.T @ loads[m.key][:3], R.T @ loads[m.key][3:]
            f[:3] += F
            f[3:6] += np.cross(R.T @ (p - q6[:3]), F) + T
            f[6:] += Phi.T @ F + Psi.T @ T
        Jy = np.zeros((6 + nq, 6 + nq))
        Jy[:3, :3] = R.T
        Jy[3:6, 3:6] = H
        Jy[6:, 6:] = np.eye(nq)
        Jy = Jy[:, np.concatenate([free, np.ones(nq, dtype=bool)])]
        g = f - np.concatenate([ht, hr, he]) - Mb[:, 3:6] @ hd
        off, nf = model.body_offsets[b.name]
        xd[n + off : n + off + nf] = np.linalg.solve(Jy.T @ Mb @ Jy, Jy.T @ g)
    return xd


def _body_mass(prep, q):
    from railmbs.plugins.bodies_flexible.flexible_body import body_matrices

    return body_matrices(prep, q)


def wheelset_model(speed_kmh: float = 256.0):
    """The flexible ICE wheelset on its primary springs (gravity, 13 DOF), spinning."""
    from railmbs.plugins.bodies_flexible.fembs import rotor_to_sid
    from railmbs.plugins.bodies_flexible.flexible_body import add_flexible_body, add_node_marker

    sid = rotor_to_sid(build_fe_model(ice1_ba14_geometry()))
    v = railmbs.Vehicle(speed_m_s=speed_kmh / 3.6, gravity_m_s2=9.81, name="flexible-wheelset")
    ws = add_flexible_body(
        v,
        "wheelset",
        sid,
        modes="paper",
        sid_to_body="axle-x-to-y",
        position_m=[0.0, 0.0, 0.46],
        angle_rates_rad_s=[0.0, 0.0, speed_kmh / 3.6 / 0.46],
    )
    k = np.diag([31.391e6, 3.884e6, 1.22e6, 0.0, 0.0, 0.0])  # data/README.md (benchmark frame)
    d = np.diag([15e3, 2e3, 4e3, 0.0, 0.0, 0.0])
    for side in ("left", "right"):
        mk = add_node_marker(ws, f"journal_{side}", f"journal_{side}")
        top = v.track.add_marker(f"box_{side}", mk.position_m + np.array([0.0, 0.0, 0.46]))
        v.connect("spring_damper", top, mk, k=k, d=d, name=f"primary_{side}")
    for side in ("left", "right"):
        ws.add_marker(f"wheel_{side}_rim")
    return v


def best_of(fun, repeat: int = 5) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fun()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    geo = ice1_ba14_geometry()

    def modal():
        fe = build_fe_model(geo)
        return fe, modal_analysis(fe)

    modal_s, (fe, res) = best_of(modal)
    chosen = select_rotor_modes(res, "paper")
    shapes = np.column_stack([m.shape for m in chosen])
    gen = FEModel.from_rotor(fe)
    markers = sorted(set(fe.named_nodes.values()))
    sid_s, sid = best_of(lambda: shape_integrals(gen, shapes, markers))
    campbell_s, _ = best_of(
        lambda: campbell_diagram(fe, kmh_to_rad_s(np.arange(0, 301, 10.0), 0.46)), repeat=3
    )
    # ---- flexible wheelset in the MBS: compiled RHS vs the numpy reference
    v = wheelset_model()
    model = v.compile()
    x = model.x0.copy()
    rng = np.random.default_rng(2)
    nd = model.n_dof
    x[:nd] += rng.normal(0.0, 1e-4, nd)
    x[nd:] += rng.normal(0.0, 1e-2, nd)
    ref = reference_rhs(model, v, x)
    agree = float(np.max(np.abs(model.rhs(0.0, x) - ref)) / np.max(np.abs(ref)))
    xs = x.copy()
    model.integrate(0.0, 1e-3, xs, method="rk4", dt_s=1e-5)  # warm-up (compiled)
    best = np.inf
    nsteps = 1000
    for _ in range(200):  # best of many short runs: robust against a loaded machine
        xs = x.copy()
        t0 = time.perf_counter()
        model.integrate(0.0, nsteps * 1e-5, xs, method="rk4", dt_s=1e-5)
        best = min(best, (time.perf_counter() - t0) / nsteps)
    rhs_us = best / 4 * 1e6
    nref = 300
    t0 = time.perf_counter()
    for _ in range(nref):
        reference_rhs(model, v, x)
    ref_s = (time.perf_counter() - t0) / nref
    print(f"ICE 1 wheelset: {fe.n_dof} DOF, {sid.nq} modes, {len(sid.nodes)} markers")
    print(f"  FE assembly + modal analysis : {modal_s * 1e3:8.1f} ms")
    print(f"  SID shape integrals           : {sid_s * 1e3:8.1f} ms")
    print(f"  Campbell diagram (31 speeds)  : {campbell_s * 1e3:8.1f} ms")
    print(
        f"  flexible-wheelset RHS ({model.n_dof} DOF): {rhs_us:.2f} us compiled (RK4 step / 4), "
        f"{ref_s * 1e6:.0f} us numpy reference, agreement {agree:.1e}"
    )
    print(
        json.dumps(
            {
                "rhs_us": round(rhs_us, 3),
                "speedup_vs_reference": round(ref_s / (rhs_us * 1e-6), 1),
                "modal_s": round(modal_s, 4),
                "sid_s": round(sid_s, 4),
                "campbell_s": round(campbell_s, 4),
            }
        )
    )


if __name__ == "__main__":
    main()
