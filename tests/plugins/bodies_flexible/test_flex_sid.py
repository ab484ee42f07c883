"""SID shape integrals, file forms and bad input."""

from __future__ import annotations

import re

import numpy as np
import pytest

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.beam.beam import NDOF, build_fe_model
from railmbs.plugins.bodies_flexible.beam.campbell import campbell_diagram
from railmbs.plugins.bodies_flexible.beam.rotor_geometry import (
    Disc,
    Material,
    RotorGeometry,
    Segment,
)
from railmbs.plugins.bodies_flexible.fembs import (
    CentrePoint,
    FEModel,
    free_modes,
    marker_shapes,
    rotor_to_sid,
    shape_integrals,
    tie_rigid,
)
from railmbs.plugins.bodies_flexible.modes import modal_analysis
from railmbs.plugins.bodies_flexible.sid_ascii import (
    read_sid,
    sid_from_text,
    sid_to_text,
    write_sid,
)
from railmbs.plugins.bodies_flexible.sid_hdf5 import read_sid_hdf5, write_sid_hdf5
from railmbs.plugins.studies_ice1.wheelset import ice1_ba14_geometry

STEEL = Material(2.1e11, 0.3, 7850.0)


@pytest.fixture(scope="module")
def ice_sid():
    return rotor_to_sid(build_fe_model(ice1_ba14_geometry()))


def test_uniform_beam_mass_properties_closed_form():
    # shaft from x = -0.4 to 0.8 (origin off-centre): m, m x_c and J about the origin
    L, d, di, x0 = 1.2, 0.12, 0.04, -0.4
    geo = RotorGeometry(STEEL, [Segment(x0, x0 + L, d, di)])
    fe = build_fe_model(geo, max_element_length_m=0.1)
    sid = rotor_to_sid(fe, selection="all", fmax_hz=5000.0)
    rho = STEEL.density_kg_m3
    area, i_a = np.pi / 4 * (d**2 - di**2), np.pi / 64 * (d**4 - di**4)
    m = rho * area * L
    xc = x0 + L / 2
    jd = m * (L**2 / 12 + xc**2) + rho * i_a * L
    assert sid.mass == pytest.approx(m, rel=1e-12)
    assert np.allclose(sid.md_cm, [m * xc, 0, 0], rtol=1e-12, atol=1e-12 * m)
    assert np.allclose(
        sid.inertia, np.diag([rho * 2 * i_a * L, jd, jd]), rtol=1e-10, atol=1e-10 * jd
    )


def test_ice_mass_terms_equal_fe_mass_matrix(ice_sid):
    fe = build_fe_model(ice1_ba14_geometry())
    nn = fe.nodes_m.shape[0]
    r = np.zeros((fe.n_dof, 6))
    for k in range(nn):
        x = fe.nodes_m[k, 0]
        r[NDOF * k : NDOF * k + 3, :3] = np.eye(3)
        # rotation about y moves a node on the axle by -x in z, about z by +x in y
        r[NDOF * k + 2, 4] = -x
        r[NDOF * k + 1, 5] = x
        r[NDOF * k + 3 : NDOF * k + 6, 3:] = np.eye(3)
    mr = r.T @ fe.mass @ r
    assert ice_sid.mass == pytest.approx(mr[0, 0], rel=1e-10)
    assert np.allclose(ice_sid.inertia, mr[3:, 3:], rtol=1e-10, atol=1e-10 * mr[4, 4])
    # symmetric wheelset about its centre: no first moment
    assert np.all(np.abs(ice_sid.md_cm) < 1e-10 * ice_sid.mass)
    assert ice_sid.mass == pytest.approx(ice1_ba14_geometry().total_mass_kg(), rel=1e-10)


def test_modal_mass_and_stiffness():
    geo = RotorGeometry(STEEL, [Segment(0.0, 2.0, 0.16, 0.0)], [Disc("w", 0.3, 250.0, 30.0, 16.0)])
    fe = build_fe_model(geo)
    modal = modal_analysis(fe)
    el = modal.elastic()[:5]
    shapes = np.column_stack([m.shape for m in el])
    gen = FEModel.from_rotor(fe)
    sid = shape_integrals(gen, 2.0 * shapes)  # non-normalised modes
    w2 = (2 * np.pi * np.array([m.frequency_hz for m in el])) ** 2
    assert np.allclose(sid.me, 4.0 * np.eye(5), atol=1e-10)
    assert np.allclose(sid.k, 4.0 * np.diag(w2), rtol=1e-10, atol=1e-8 * w2.max())
    # Ct = int Phi dm: a bending mode of a free body has no net momentum
    assert np.abs(sid.ct).max() < 1e-8 * np.sqrt(sid.mass)


def test_ascii_roundtrip_bit_exact(ice_sid, tmp_path):
    p = tmp_path / "ice.sid"
    write_sid(ice_sid, p)
    back = read_sid(p)
    a, b = ice_sid.kernel_arrays(), back.kernel_arrays()
    for key in a:
        assert a[key].tobytes() == b[key].tobytes(), key
    assert back.ielastq == ice_sid.ielastq
    assert [n.name for n in back.nodes] == [n.name for n in ice_sid.nodes]
    assert sid_to_text(back) == p.read_text()


def test_hdf5_roundtrip(ice_sid, tmp_path):
    p = tmp_path / "ice.h5"
    write_sid_hdf5(ice_sid, p)
    back = read_sid_hdf5(p)
    for key, val in ice_sid.kernel_arrays().items():
        assert np.array_equal(val, back.kernel_arrays()[key]), key
    assert read_sid(p).nq == 7  # read_sid recognises HDF5 by its signature


def _edit(text: str, block: str, old: str, new: str) -> str:
    start = text.index(f"\n{block}\n")
    end = text.index(f"\nend {block}\n", start)
    seg = text[start:end]
    new_seg = re.sub(old, new, seg, count=1)
    assert new_seg != seg
    return text[:start] + new_seg + text[end:]


@pytest.mark.parametrize(
    "mutate, words",
    [
        (lambda s: s[: s.index("\nK\n")] + s[s.index("\nend K\n") + 6 :], ["missing block 'K'"]),
        (lambda s: s.replace("nelastq        = 7", "nelastq        = 6"), ["inconsistent nq"]),
        (lambda s: _edit(s, "K", r"m0\(    1,    1\) = ", "m0(    1,    1) = -"), ["'K'", "> 0"]),
        (
            lambda s: _edit(s, "Me", r"m0\(    1,    1\) = \S+", "m0(    1,    1) = nan"),
            ["'Me'", "not finite", "nan"],
        ),
        (
            lambda s: _edit(
                s,
                "J",
                "structure      = 2",
                "structure      = 2\n    m0(    1,    2) = 5.0\n    m0(    2,    1) = 4.0",
            ),
            ["'J'", "symmetric", "5.0"],
        ),
    ],
)
def test_bad_sid_input(ice_sid, mutate, words):
    text = mutate(sid_to_text(ice_sid))
    with pytest.raises(InputError) as exc:
        sid_from_text(text, "bad.sid")
    msg = str(exc.value)
    assert "bad.sid" in msg and "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_sid_gyroscopic_terms_reproduce_fe_campbell():
    # second method: rotating-frame equations from the SID (Ge, Oe incl. disc rotary inertia)
    # Me q'' + W Ge_x q' + (K + W^2 Oe1_xx) q = 0 must give the FE inertial-frame whirl
    # frequencies shifted by -W (forward) and +W (backward) for an axisymmetric rotor.
    geo = RotorGeometry(
        STEEL,
        [Segment(0.0, 1.6, 0.14, 0.0)],
        [Disc("a", 0.4, 150.0, 12.0, 6.5), Disc("b", 1.2, 150.0, 12.0, 6.5)],
    )
    fe = build_fe_model(geo, max_element_length_m=0.02)
    speed = 400.0
    tracks = campbell_diagram(fe, [speed], mode_set="all", fmax_hz=500.0)
    sid = rotor_to_sid(fe, selection="all", fmax_hz=4000.0, geometric_stiffening=False)
    nq = sid.nq
    ge_x = sid.ge[:, 0::3]
    k_eff = sid.k + speed**2 * sid.oe1[:, 0, :]
    a = np.block(
        [
            [np.zeros((nq, nq)), np.eye(nq)],
            [-np.linalg.solve(sid.me, k_eff), -speed * np.linalg.solve(sid.me, ge_x)],
        ]
    )
    lam = np.linalg.eigvals(a)
    f_rot = np.sort(lam.imag[lam.imag > 1e-6]) / (2 * np.pi)
    shift = speed / (2 * np.pi)
    n_checked = 0
    for t in tracks:
        if t.kind != "bending":
            continue
        f_in = t.frequency_hz[0]
        target = f_in - shift if t.whirl == "forward" else f_in + shift
        assert np.min(np.abs(f_rot - target)) < 5e-3 * f_in, (t.label, target)
        n_checked += 1
    assert n_checked >= 4


def test_geometric_stiffening_southwell_coefficient():
    # cantilever spinning about z, flapwise (z) bending: w^2 = w0^2 + K_s W^2 with the
    # Rayleigh quotient K_s = int N phi'^2 / int m phi^2, N = m (L^2 - x^2) / 2 per W^2
    # (Southwell; Wright et al., J. Sound Vib. 1982: K_s = 1.193 for the 1st flap mode)
    L = 2.0
    fe = build_fe_model(
        RotorGeometry(STEEL, [Segment(0.0, L, 0.02, 0.0)]),
        max_element_length_m=0.02,
        shear=False,
        rotary_inertia=False,
    )
    gen = FEModel.from_rotor(fe)
    # clamped root; in-plane (x-y) bending suppressed so that the 1st mode is the flap mode
    fixed = sorted(set(range(6)) | set(range(1, gen.n_dof, 6)) | set(range(5, gen.n_dof, 6)))
    omega, shapes, _ = free_modes(gen, fixed)
    flap = 0
    assert np.abs(shapes[0::6, flap]).max() < 1e-9 * np.abs(shapes[2::6, flap]).max()
    sid = shape_integrals(gen, shapes[:, [flap]], fixed_dofs=fixed)
    ks = sid.oe1[0, 2, 0] / sid.me[0, 0]
    bl = 1.8751040687
    sg = (np.cosh(bl) + np.cos(bl)) / (np.sinh(bl) + np.sin(bl))
    x = np.linspace(0.0, L, 4001)
    b = bl / L
    phi = np.cosh(b * x) - np.cos(b * x) - sg * (np.sinh(b * x) - np.sin(b * x))
    dphi = b * (np.sinh(b * x) + np.sin(b * x) - sg * (np.cosh(b * x) - np.cos(b * x)))
    ref = np.trapezoid((L**2 - x**2) / 2 * dphi**2, x) / np.trapezoid(phi**2, x)
    assert ks == pytest.approx(ref, rel=5e-3)
    assert ks == pytest.approx(1.193, rel=1e-2)
    # without stiffening the flap mode has (almost) no centrifugal term
    sid0 = shape_integrals(gen, shapes[:, [flap]], geometric_stiffening=False)
    assert abs(sid0.oe1[0, 2, 0]) < 1e-3 * ks


def test_centre_point_tie_and_rigid_rim():
    geo = RotorGeometry(STEEL, [Segment(0.0, 1.0, 0.1, 0.0)])
    fe = build_fe_model(geo, max_element_length_m=0.05)
    gen = FEModel.from_rotor(fe)
    rim = [8, 9, 10, 11, 12]
    centre = (0.5, 0.0, 0.05)
    red, t = tie_rigid(gen, rim, centre, "rim_centre")
    omega_r, sh_r, nr = free_modes(red)
    omega_f, _, _ = free_modes(gen)
    assert nr == 6
    # constraining adds no mass but stiffens: every frequency rises (Rayleigh)
    ones = gen.rigid_modes()
    assert np.allclose(
        ones.T @ gen.mass @ ones,
        (t @ red.rigid_modes()).T @ gen.mass @ (t @ red.rigid_modes()),
        rtol=1e-10,
        atol=1e-9,
    )
    assert np.all(omega_r[6:12] >= omega_f[6:12] * (1 - 1e-12))
    full = t @ sh_r[:, 6:10]
    sid = shape_integrals(gen, full, [CentrePoint("rim_centre", centre, tuple(rim))])
    c = red.named_nodes["rim_centre"]
    ci = red.dof_index[c]
    assert np.allclose(sid.node_phi[0], sh_r[ci[:3], 6:10], atol=1e-12)
    assert np.allclose(sid.node_psi[0], sh_r[ci[3:], 6:10], atol=1e-12)


def test_three_dof_rotation_interpolation():
    # point masses on springs (3 DOF per node): a rigid rotation mode gives psi = theta
    rng = np.random.default_rng(1)
    nodes = rng.uniform(-1, 1, (12, 3))
    m = np.eye(36)
    k = np.zeros((36, 36))
    fe = FEModel.three_dof(nodes, m, k)
    theta = np.array([0.01, -0.02, 0.03])
    u = np.concatenate([np.cross(theta, c) for c in nodes])[:, None]
    _, ph, ps = marker_shapes(fe, 3, u)
    assert np.allclose(ps[:, 0], theta, atol=1e-14)
    assert np.allclose(ph[:, 0], np.cross(theta, nodes[3]), atol=1e-14)
    # a centre point of nodes 0..4 at an arbitrary position moves with the same rotation
    _, ph, ps = marker_shapes(fe, CentrePoint("c", (0.1, 0.2, 0.3), (0, 1, 2, 3, 4)), u)
    assert np.allclose(ps[:, 0], theta, atol=1e-14)
    assert np.allclose(ph[:, 0], np.cross(theta, [0.1, 0.2, 0.3]), atol=1e-14)
