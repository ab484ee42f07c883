"""Beam FE of the rotor against closed-form beam, torsion and rotor-dynamics results."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.plugins.bodies_flexible.beam.beam import NDOF, build_fe_model
from railmbs.plugins.bodies_flexible.beam.campbell import campbell_diagram
from railmbs.plugins.bodies_flexible.beam.rotor_geometry import (
    Disc,
    Material,
    RotorGeometry,
    Segment,
    Support,
)
from railmbs.plugins.bodies_flexible.beam.web import (
    annular_plate_axial_stiffness,
    annular_plate_tilt_stiffness,
    plate_rigidity,
)
from railmbs.plugins.bodies_flexible.modes import modal_analysis, spin_basis, spinning_modes

STEEL = Material(2.1e11, 0.3, 7850.0)


def uniform(length=2.0, d=0.1, d_in=0.0, discs=(), supports=(), mat=STEEL):
    return RotorGeometry(mat, [Segment(0.0, length, d, d_in)], list(discs), list(supports))


def free_free_frequencies(fe, n=6):
    r = modal_analysis(fe)
    return r, np.array([m.frequency_hz for m in r.elastic()])


def test_euler_bernoulli_free_free_and_convergence():
    # free-free beam: beta_n L = 4.730041, 7.853205, 10.995608 (Blevins, Formulas for
    # Natural Frequency and Mode Shape, Table 8-1)
    L, d = 2.0, 0.05
    area, i_a = np.pi * d**2 / 4, np.pi * d**4 / 64
    betas = np.array([4.730041, 7.853205, 10.995608])
    exact = betas**2 / (2 * np.pi * L**2) * np.sqrt(STEEL.e_pa * i_a / (STEEL.density_kg_m3 * area))
    errors = []
    for h in (0.4, 0.2, 0.1):
        fe = build_fe_model(
            uniform(L, d), max_element_length_m=h, shear=False, rotary_inertia=False
        )
        r = modal_analysis(fe)
        bend = [m.frequency_hz for m in r.elastic() if m.kind == "bending" and m.plane == "xz"]
        errors.append(np.max(np.abs(np.array(bend[:3]) / exact - 1)))
    assert errors[-1] < 2e-4
    # cubic Hermite elements converge as h^4 in frequency
    assert errors[0] / errors[1] > 8 and errors[1] / errors[2] > 8


def test_timoshenko_simply_supported_closed_form():
    # thick beam, pinned ends (uy = uz = 0 at both ends): Timoshenko frequency equation
    # (interdependent-interpolation elements carry a constant shear strain per element, so
    # the frequencies converge as h^2 for thick beams)
    L, d = 1.0, 0.2
    fe = build_fe_model(uniform(L, d), max_element_length_m=0.01)
    g = STEEL.e_pa / 2.6
    area, i_a = np.pi * d**2 / 4, np.pi * d**4 / 64
    kappa = 6 * 1.3 / (7 + 6 * 0.3)
    rho = STEEL.density_kg_m3
    n_axle = fe.nodes_m.shape[0]
    fixed = {NDOF * 0 + 2, NDOF * (n_axle - 1) + 2}
    keep = [i for i in range(fe.n_dof) if i not in fixed and i % NDOF in (2, 4)]
    import scipy.linalg as sla

    lam = sla.eigh(fe.stiffness[np.ix_(keep, keep)], fe.mass[np.ix_(keep, keep)], eigvals_only=True)
    f_fe = np.sqrt(lam[:3]) / (2 * np.pi)
    for n in (1, 2, 3):
        k = n * np.pi / L
        kga = kappa * g * area
        a2 = rho * area * rho * i_a
        a1 = -(rho * area * (STEEL.e_pa * i_a * k**2 + kga) + rho * i_a * kga * k**2)
        a0 = kga * k**2 * STEEL.e_pa * i_a * k**2
        w2 = (-a1 - np.sqrt(a1**2 - 4 * a2 * a0)) / (2 * a2)
        assert f_fe[n - 1] == pytest.approx(np.sqrt(w2) / (2 * np.pi), rel=1.5e-4)
    # shear matters for this thick beam: Euler-Bernoulli is clearly stiffer
    f_eb = (np.pi / L) ** 2 * np.sqrt(STEEL.e_pa * i_a / (rho * area)) / (2 * np.pi)
    assert f_eb > 1.02 * f_fe[0]


def test_torsion_shaft_free_free():
    # f_n = n c / (2 L), c = sqrt(G / rho), hollow shaft
    L = 1.5
    fe = build_fe_model(uniform(L, 0.12, 0.05), max_element_length_m=0.02)
    r = modal_analysis(fe)
    tors = [m for m in r.elastic() if m.kind == "torsion"][:3]
    c = np.sqrt(STEEL.e_pa / 2.6 / STEEL.density_kg_m3)
    for n, m in enumerate(tors, start=1):
        assert m.frequency_hz == pytest.approx(n * c / (2 * L), rel=1e-3)
    # torsion of a free-free shaft: 1st mode odd about the mid-plane, 2nd even
    assert [m.symmetry for m in tors[:2]] == ["anti-metric", "symmetric"]
    bend = [m for m in r.elastic() if m.kind == "bending"]
    assert bend[0].symmetry == "symmetric" and bend[2].symmetry == "anti-metric"
    assert {bend[0].plane, bend[1].plane} == {"xy", "xz"}


def test_disc_on_shaft_gyroscopic_closed_form():
    # massless elastic shaft, disc at the centre, springs k at both ends a = 0.5 m away.
    # Static condensation of each half shaft (cantilever + shear, end spring) gives the disc's
    # translational and tilting stiffness; the conical mode obeys
    # Id l^2 - Ip Omega l - k_theta = 0 (Genta, Dynamics of Rotating Systems, 2005, §4.4);
    # the cylindrical mode sqrt(k_t / m) does not depend on speed.
    mat = Material(2.1e11, 0.3, 1.0)  # (nearly) massless shaft
    m, ip, i_d, k, a, d = 100.0, 4.0, 2.5, 1e7, 0.5, 0.1
    geo = uniform(
        2 * a,
        d,
        mat=mat,
        discs=[Disc("disc", a, m, ip, i_d)],
        supports=[Support("a", 0.0, 0.0, k, k), Support("b", 2 * a, 0.0, k, k)],
    )
    fe = build_fe_model(geo, max_element_length_m=0.05)
    omega = 600.0
    basis = spin_basis(modal_analysis(fe, supported=True))
    ms = [x for x in spinning_modes(basis, omega) if 0.5 < x.frequency_hz < 1000.0]
    ei = mat.e_pa * np.pi * d**4 / 64
    kga = 6 * 1.3 / (7 + 6 * 0.3) * mat.e_pa / 2.6 * np.pi * d**2 / 4
    flex = a**3 / (3 * ei) + a / kga
    kt = 2 * k * a**2 / (1 + k * flex)
    ktr = 2 * k / (1 + k * flex)
    fwd = (ip * omega + np.sqrt((ip * omega) ** 2 + 4 * i_d * kt)) / (2 * i_d) / (2 * np.pi)
    bwd = (-ip * omega + np.sqrt((ip * omega) ** 2 + 4 * i_d * kt)) / (2 * i_d) / (2 * np.pi)
    cyl = np.sqrt(ktr / m) / (2 * np.pi)
    got = {x.whirl: [] for x in ms}
    for x in ms:
        got[x.whirl].append(x.frequency_hz)
    assert min(got["forward"], key=lambda f: abs(f - fwd)) == pytest.approx(fwd, rel=2e-4)
    assert min(got["backward"], key=lambda f: abs(f - bwd)) == pytest.approx(bwd, rel=2e-4)
    # the cylindrical pair does not split
    cyl_found = [f for f in got["forward"] + got["backward"] if abs(f / cyl - 1) < 2e-4]
    assert len(cyl_found) == 2


def test_torsion_speed_independent_and_pairs_split():
    disc = [Disc("w1", 0.3, 200.0, 20.0, 10.0), Disc("w2", 1.7, 200.0, 20.0, 10.0)]
    fe = build_fe_model(uniform(2.0, 0.18, discs=disc), max_element_length_m=0.1)
    speeds = np.linspace(0.0, 300.0, 7)
    tracks = campbell_diagram(fe, speeds, mode_set="all", fmax_hz=400.0)
    tors = [t for t in tracks if t.kind == "torsion"]
    assert tors and all(np.ptp(t.frequency_hz) < 1e-6 * t.frequency_hz[0] for t in tors)
    bend = [t for t in tracks if t.kind == "bending"]
    assert {t.whirl for t in bend} == {"forward", "backward"}
    for t in bend:
        slope = t.frequency_hz[-1] - t.frequency_hz[0]
        assert slope > 0 if t.whirl == "forward" else slope < 0


def test_web_plate_thin_ring_limit():
    # b -> a: the web becomes a clamped-guided strip of width 2 pi r (beam theory)
    e, nu, t = 2.1e11, 0.3, 0.02
    d = plate_rigidity(e, nu, t)
    b, a = 0.995, 1.0
    span, rm = a - b, 0.5 * (a + b)
    assert annular_plate_axial_stiffness(b, a, t, e, nu) == pytest.approx(
        12 * d * 2 * np.pi * rm / span**3, rel=1e-4
    )
    assert annular_plate_tilt_stiffness(b, a, t, e, nu) == pytest.approx(
        12 * d * np.pi * rm**3 / span**3, rel=1e-4
    )


@settings(max_examples=15, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(0.1, 0.6), st.floats(0.08, 0.25), st.floats(0.0, 0.6)),
        min_size=1,
        max_size=4,
    ),
    st.lists(st.tuples(st.floats(0.0, 1.0), st.floats(10.0, 400.0)), max_size=3),
)
def test_mass_and_rigid_modes_invariants(segs, discs):
    x = 0.0
    segments = []
    for length, d, frac in segs:
        segments.append(Segment(x, x + length, d, frac * d * 0.9))
        x += length
    ds = [Disc(f"d{i}", f * x, m, 0.1 * m, 0.06 * m) for i, (f, m) in enumerate(discs)]
    geo = RotorGeometry(STEEL, segments, ds)
    fe = build_fe_model(geo, max_element_length_m=0.15)
    nn = fe.nodes_m.shape[0]
    rigid = np.zeros((fe.n_dof, 6))
    for k in range(nn):
        c = fe.nodes_m[k]
        rigid[NDOF * k : NDOF * k + 3, :3] = np.eye(3)
        rigid[NDOF * k : NDOF * k + 3, 3:] = -np.array(
            [[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]]
        )
        rigid[NDOF * k + 3 : NDOF * k + 6, 3:] = np.eye(3)
    mt = rigid[:, :3].T @ fe.mass @ rigid[:, :3]
    assert np.allclose(mt, geo.total_mass_kg() * np.eye(3), rtol=1e-12)
    assert np.abs(fe.stiffness @ rigid).max() < 1e-6 * np.abs(fe.stiffness).max()
    assert np.allclose(fe.gyro, -fe.gyro.T)
