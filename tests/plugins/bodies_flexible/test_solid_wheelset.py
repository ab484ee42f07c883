"""The built-in solid ICE 1 BA 14-like wheelset: paper frequencies, mass, SID, convergence."""

from __future__ import annotations

import numpy as np
import pytest

from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
from railmbs.plugins.bodies_flexible.fembs import CentrePoint, FEModel
from railmbs.plugins.bodies_flexible.solid.solid_fe import mass_properties, rigid_body_modes
from railmbs.plugins.bodies_flexible.solid.solid_wheelset import (
    build_solid_wheelset,
    solid_modal_analysis,
    solid_wheelset_sid,
)
from railmbs.plugins.studies_ice1.wheelset import PAPER_FREQUENCIES_HZ, ice1_ba14_geometry

#: Paper §3.2 (Fig. 4): label prefix -> frequency [Hz]; bending modes come in pairs.
PAPER = {label: f for label, (f, _) in PAPER_FREQUENCIES_HZ.items()}

#: Tolerance of the issue: +-3 % for each of the seven.
TOL = {label: 0.03 for label in PAPER}


@pytest.fixture(scope="module")
def medium():
    model = build_solid_wheelset(mesh="medium")
    return model, solid_modal_analysis(model, 26)


@pytest.fixture(scope="module")
def coarse():
    model = build_solid_wheelset(mesh="coarse")
    return model, solid_modal_analysis(model, 26)


def _paper_table(modal):
    out = {}
    for label in PAPER:
        hits = [m for m in modal.elastic() if m.label.startswith(label)]
        out[label] = hits
    return out


def test_paper_frequencies_and_mode_types(medium):
    _, modal = medium
    table = _paper_table(modal)
    print("\nsolid ICE 1 wheelset (medium mesh) vs paper §3.2:")
    for label, f_ref in PAPER.items():
        hits = table[label]
        assert hits, f"no mode labelled {label!r}"
        f = hits[0].frequency_hz
        print(f"  {label:<28s} paper {f_ref:6.1f} Hz  railmbs {f:7.2f} Hz  {f / f_ref - 1:+.2%}")
        assert f == pytest.approx(f_ref, rel=TOL[label])
        if "bending" in label:  # vertical and horizontal, degenerate
            assert {m.plane for m in hits[:2]} == {"xy", "xz"}
            assert hits[1].frequency_hz == pytest.approx(f, rel=1e-6)
    # the paper's order of the modes up to 300 Hz
    order = [m.label.split(" (")[0] for m in modal.elastic(300.0)]
    dedup = [lb for i, lb in enumerate(order) if i == 0 or lb != order[i - 1]]
    assert dedup == list(PAPER)


def test_rigid_body_properties_match_beam_model(medium):
    model, _ = medium
    m, c, j = mass_properties(model.solid.mass, rigid_body_modes(model.solid.nodes_m))
    beam = FEModel.from_rotor(build_fe_model(ice1_ba14_geometry()))
    r = beam.rigid_modes()
    g = r.T @ beam.mass @ r
    assert m == pytest.approx(g[0, 0], rel=0.01)
    assert j[0, 0] == pytest.approx(g[3, 3], rel=0.01)
    assert j[1, 1] == pytest.approx(g[4, 4], rel=0.01)
    assert j[2, 2] == pytest.approx(g[5, 5], rel=0.01)
    assert np.allclose(c, 0.0, atol=1e-9)


def test_mesh_convergence_coarse_to_medium(coarse, medium):
    """Mesh convergence of the seven frequencies (the fine mesh: docs/solid_fe.md).

    Curved 20-node elements: 6 -> 8 sectors moves every frequency by less than 1 %.
    """
    tc, tm = _paper_table(coarse[1]), _paper_table(medium[1])
    print(f"\nmesh convergence: coarse {coarse[0].fe.n_dof} DOF -> medium {medium[0].fe.n_dof} DOF")
    for label in PAPER:
        fc, fm = tc[label][0].frequency_hz, tm[label][0].frequency_hz
        print(f"  {label:<28s} {fc:8.2f} -> {fm:8.2f} Hz  ({fm / fc - 1:+.2%})")
        assert fm < fc * 1.005  # stiffer on the coarser mesh
        assert abs(fm / fc - 1) < 0.01
        assert tc[label][0].kind == tm[label][0].kind


def test_sid_of_the_solid_wheelset(medium):
    model, modal = medium
    sid = solid_wheelset_sid(model, modal)
    assert sid.nq == 7
    names = {n.name: n for n in sid.nodes}
    for key in (
        "wheel_left_rim",
        "wheel_right_rim",
        "journal_left",
        "journal_right",
        "centre",
        "brake_inner_left",
        "brake_outer_right",
    ):
        assert key in names
        assert np.allclose(names[key].origin.m0[1:, 0], 0.0, atol=1e-12)  # on the centre line
    # modal frequencies from the SID's K and Me equal the FE ones
    f = np.sqrt(np.diag(sid.k) / np.diag(sid.me)) / (2 * np.pi)
    assert np.allclose(f, sid.frequencies_hz, rtol=1e-8)
    # mass and inertia from the consistent mass matrix
    m, _, j = mass_properties(model.solid.mass, rigid_body_modes(model.solid.nodes_m))
    assert sid.mass == pytest.approx(m, rel=1e-10)
    assert np.allclose(sid.inertia, j, rtol=1e-8, atol=1e-8 * j.max())


def test_rims_move_rigidly_with_their_centre_points(medium):
    """§3.1: rim DOFs constrained to the centre node (rigid rim)."""
    model, modal = medium
    phi = np.column_stack([m.shape for m in modal.elastic(300.0)])
    full = model.expand(phi)
    for name, nodes in model.rim_nodes.items():
        k = model.fe.named_nodes[name]
        dof = model.fe.dof_index[k]
        uc, th = phi[dof[:3]], phi[dof[3:]]
        d = model.solid.nodes_m[nodes] - model.rim_centres_m[name]
        for j in range(phi.shape[1]):
            u = full[:, j].reshape(-1, 3)[nodes]
            assert np.allclose(u, uc[:, j] + np.cross(th[:, j], d), atol=1e-12)


def test_centre_line_markers_are_rigid_fits(medium):
    model, _ = medium
    mk = [m for m in model.markers if isinstance(m, CentrePoint)]
    assert {m.name for m in mk} >= {"journal_left", "journal_right", "centre"}
    for m in mk:
        pts = model.solid.nodes_m[list(m.nodes)]
        assert np.allclose(pts[:, 0], m.position_m[0])
        assert len(m.nodes) >= 6
