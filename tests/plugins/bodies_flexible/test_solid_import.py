"""FE import: Harwell-Boeing / Matrix Market round trips, node tables, SID equality."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.io as sio
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.solid.fe_import import (
    export_solid_model,
    imported_sid,
    load_fe_model,
    read_matrix,
    write_matrix,
)
from railmbs.plugins.bodies_flexible.solid.solid_wheelset import (
    build_solid_wheelset,
    solid_modal_analysis,
    solid_wheelset_sid,
)

TINY = (0.3, 8)  # element size [m], sectors: a small mesh of the ICE section (8-node bricks)


def _spd(n, seed):
    rng = np.random.default_rng(seed)
    a = sp.random(n, n, density=0.2, random_state=rng)
    return (a @ a.T + sp.identity(n) * n).tocsr()


@settings(max_examples=6, deadline=None)
@given(n=st.integers(3, 30), seed=st.integers(0, 1000), ext=st.sampled_from([".mtx", ".rua"]))
def test_matrix_round_trip_is_exact(tmp_path_factory, n, seed, ext):
    a = _spd(n, seed)
    p = tmp_path_factory.mktemp("m") / f"a{ext}"
    write_matrix(p, a)
    b, keys = read_matrix(p)
    assert keys is None
    assert abs(a - b).max() == 0.0


def test_symmetric_harwell_boeing_lower_triangle(tmp_path):
    """ANSYS HBMAT writes RSA files (one triangle); they are mirrored on reading."""
    a = _spd(12, 3)
    p = tmp_path / "k.hb"
    sio.hb_write(p, sp.tril(a).tocsc())
    text = p.read_text().splitlines(keepends=True)
    text[2] = "RSA" + text[2][3:]
    p.write_text("".join(text))
    b, _ = read_matrix(p)
    assert abs(a - b).max() < 1e-12 * abs(a).max()


def test_abaqus_matrix_input_format(tmp_path):
    """Abaqus *MATRIX OUTPUT, FORMAT=MATRIX INPUT: node, dof, node, dof, value (one triangle)."""
    a = _spd(6, 5).toarray()
    keys = [(10, 1), (10, 2), (10, 3), (20, 1), (20, 2), (20, 3)]
    lines = ["** generated"]
    for i in range(6):
        for j in range(i + 1):
            if a[i, j]:
                lines.append(
                    f"{keys[i][0]},{keys[i][1]}, {keys[j][0]},{keys[j][1]}, {float(a[i, j])!r}"
                )
    p = tmp_path / "job_STIF1.mtx"
    p.write_text("\n".join(lines))
    b, k = read_matrix(p)
    assert k == keys
    assert np.allclose(b.toarray(), a, rtol=1e-15)


def test_size_mismatch_names_the_file(tmp_path):
    write_matrix(tmp_path / "m.mtx", _spd(9, 1))
    write_matrix(tmp_path / "k.mtx", _spd(9, 2))
    (tmp_path / "n.csv").write_text("node,x_m,y_m,z_m\n1,0,0,0\n2,1,0,0\n")
    with pytest.raises(InputError, match=r"m\.mtx: 9 rows do not match the 2 nodes of .*n\.csv"):
        load_fe_model(tmp_path / "m.mtx", tmp_path / "k.mtx", tmp_path / "n.csv")
    write_matrix(tmp_path / "k6.mtx", _spd(6, 2))
    with pytest.raises(InputError, match=r"k6\.mtx: size 6 differs"):
        load_fe_model(tmp_path / "m.mtx", tmp_path / "k6.mtx", tmp_path / "n.csv")
    with pytest.raises(InputError, match="missing column"):
        (tmp_path / "bad.csv").write_text("id,x\n1,0\n")
        load_fe_model(tmp_path / "m.mtx", tmp_path / "k.mtx", tmp_path / "bad.csv")


@pytest.fixture(scope="module")
def tiny_direct():
    model = build_solid_wheelset(mesh=TINY, element_type="hex8")
    modal = solid_modal_analysis(model, 22)
    return model, modal, solid_wheelset_sid(model, modal)


@pytest.mark.parametrize("fmt", ["mtx", "hb"])
def test_sid_from_imported_matrices_equals_direct(tmp_path, tiny_direct, fmt):
    model, _, sid_direct = tiny_direct
    untied = build_solid_wheelset(mesh=TINY, element_type="hex8", tie_rims=False)
    mfile, kfile, nfile = export_solid_model(untied, tmp_path, fmt)
    imp = load_fe_model(mfile, kfile, nfile)
    assert imp.fe.n_dof == model.fe.n_dof
    sid_imp = imported_sid(imp, "paper", n_modes=22)
    assert sid_imp.ielastq == sid_direct.ielastq
    assert sid_imp.mass == pytest.approx(sid_direct.mass, rel=1e-12)
    for name, term in sid_direct.terms.items():
        other = sid_imp.terms[name]
        scale = max(np.abs(term.m0).max(), 1e-30)
        assert np.allclose(other.m0, term.m0, atol=1e-8 * scale), name
        if term.m1 is not None:
            s1 = max(np.abs(term.m1).max(), 1e-30)
            assert np.allclose(other.m1, term.m1, atol=1e-8 * s1), name
    by_name = {n.name: n for n in sid_imp.nodes}
    for node in sid_direct.nodes:
        o = by_name[node.name]
        assert np.allclose(o.origin.m0, node.origin.m0, atol=1e-12)
        assert np.allclose(o.phi.m0, node.phi.m0, atol=1e-8 * np.abs(node.phi.m0).max())
        assert np.allclose(o.psi.m0, node.psi.m0, atol=1e-8 * np.abs(node.psi.m0).max())
