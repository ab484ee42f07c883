"""Spin-up of a rotating cantilever (Kane, Ryan & Banerjee, J. Guidance 10(2) (1987) 139-151):
bounded with geometric stiffening, divergent without it."""

from __future__ import annotations

import numpy as np
import pytest
from test_flex_mbs_body import standard_elements

import railmbs
from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
from railmbs.plugins.bodies_flexible.beam.rotor_geometry import Material, RotorGeometry, Segment
from railmbs.plugins.bodies_flexible.fembs import FEModel, free_modes, shape_integrals
from railmbs.plugins.bodies_flexible.flexible_body import add_flexible_body, add_node_marker
from railmbs.plugins.bodies_flexible.spin_drive import kane_profile

# Kane et al. (1987): L = 10 m, A = 4e-4 m^2, I = 2e-7 m^4, E = 7e10 Pa, rho = 3000 kg/m^3
L_M, AREA, IZ, E_PA, RHO = 10.0, 4e-4, 2e-7, 7e10, 3000.0
OMEGA_S, T_S = 6.0, 15.0
HUB_KG_M2 = 1000.0  # rigid hub (prescribed motion: its inertia does not enter the result)


def _cantilever_sid(stiffening: bool):
    s1, s2 = 4 * AREA / np.pi, 16 * IZ / AREA  # tube with the given A and I
    d_out, d_in = np.sqrt((s2 + s1) / 2), np.sqrt((s2 - s1) / 2)
    geo = RotorGeometry(Material(E_PA, 0.3, RHO), [Segment(0.0, L_M, d_out, d_in)])
    fe = FEModel.from_rotor(
        build_fe_model(geo, max_element_length_m=0.5, shear=False, rotary_inertia=False)
    )
    fe.mass[3:6, 3:6] += np.diag([0.6, 0.6, 1.0]) * HUB_KG_M2
    fe.lumped_inertia_kg_m2 = fe.lumped_inertia_kg_m2.copy()
    fe.lumped_inertia_kg_m2[0] += np.array([0.6, 0.6, 1.0]) * HUB_KG_M2
    nn = len(fe.nodes_m)
    # clamped root; motion in the plane of rotation (x-y): uz, rx, ry suppressed
    fixed = sorted(set(range(6)) | {6 * k + c for k in range(nn) for c in (2, 3, 4)})
    _, shapes, _ = free_modes(fe, fixed)
    bend = [
        j
        for j in range(shapes.shape[1])
        if np.abs(shapes[1::6, j]).max() > np.abs(shapes[0::6, j]).max()
    ]
    tip = int(np.argmax(fe.nodes_m[:, 0]))
    return shape_integrals(
        fe,
        shapes[:, bend[:4]],
        [0, tip],
        marker_names=["root", "tip"],
        fixed_dofs=fixed,
        geometric_stiffening=stiffening,
    )


def _spin_up(stiffening: bool) -> tuple[np.ndarray, np.ndarray, object]:
    sid = _cantilever_sid(stiffening)
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    b = add_flexible_body(
        v,
        "beam",
        sid,
        rotation_sequence="xyz",
        locked=["x", "y", "z", "rx", "ry"],
        formulation="lagrange",
    )
    standard_elements(v, b)
    add_node_marker(b, "tip", "tip")
    j = HUB_KG_M2 + RHO * AREA * L_M**3 / 3
    wd = 30.0  # drive bandwidth [rad/s]
    v.connect(
        "spin_drive",
        b.marker("origin"),
        axis="z",
        k_n_m_rad=j * wd**2,
        d_n_m_s_rad=2 * j * wd,
        profile="kane",
        final_rate_rad_s=OMEGA_S,
        spin_up_time_s=T_S,
        name="drive",
    )
    model = v.compile()
    res = model.simulate(20.0, rtol=1e-7, atol=1e-9, output_dt_s=0.25)
    q = res.x[:, [model.index(f"beam.q{k + 1}") for k in range(sid.nq)]]
    tip = q @ sid.nodes[1].phi.m0[1]  # in-plane deflection in the rotating frame [m]
    return res.t_s, tip, (model, res)


def test_kane_profile():
    th, w = kane_profile(T_S, OMEGA_S, T_S)
    assert w == pytest.approx(OMEGA_S) and th == pytest.approx(OMEGA_S * T_S / 2)
    h = 1e-6
    assert (kane_profile(3.0 + h, 6.0, 15.0)[0] - kane_profile(3.0 - h, 6.0, 15.0)[0]) / (
        2 * h
    ) == pytest.approx(kane_profile(3.0, 6.0, 15.0)[1], rel=1e-7)


def test_spin_up_bounded_with_geometric_stiffening():
    t, tip, (model, res) = _spin_up(True)
    assert res["beam.rz_dot"][-1] == pytest.approx(OMEGA_S, rel=1e-4)
    # curve shape: the tip lags (negative), one smooth dip near mid spin-up, back to zero
    k_min = int(np.argmin(tip))
    assert 5.0 < t[k_min] < 9.0
    assert tip.max() < 0.01
    assert np.all(np.abs(tip[t > T_S + 0.5]) < 0.01)
    # the dip against the quasi-static lag of an Euler-Bernoulli cantilever under the
    # Euler load rho A x Omega' (11 q0 L^4 / 120 EI), stiffened by the spin
    # (chordwise: w^2 = w0^2 + (K_s - 1) Omega^2, Southwell K_s = 1.193, w0 = 1.875^2 r)
    tq = T_S / 2
    wdot = 2 * OMEGA_S / T_S
    ei = E_PA * IZ
    static = 11 * RHO * AREA * wdot * L_M**5 / (120 * ei)  # q0 = rho A L Omega'
    w0sq = 1.8751**4 * ei / (RHO * AREA * L_M**4)
    factor = w0sq / (w0sq + 0.193 * (OMEGA_S / 2) ** 2)
    k = int(np.argmin(np.abs(t - tq)))
    assert tip[k] == pytest.approx(-static * factor, rel=0.05)


def test_spin_up_diverges_without_geometric_stiffening():
    t, tip, _ = _spin_up(False)
    # the in-plane softening -Omega^2 exceeds w0^2 once Omega > 3.79 rad/s (t ~ 8.5 s)
    assert np.abs(tip[t < 6.0]).max() < 1.0
    assert np.abs(tip[t > 12.0]).max() > 10.0
