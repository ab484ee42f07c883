"""Command line of the solid models: modes, sid export/from-fe, fe export-*."""

from __future__ import annotations

import json

import numpy as np

from railmbs.cli import main
from railmbs.plugins.bodies_flexible.sid_ascii import read_sid
from railmbs.plugins.bodies_flexible.solid.fe_import import write_matrix, write_node_table
from railmbs.plugins.bodies_flexible.solid.solid_fe import assemble_solid
from railmbs.plugins.bodies_flexible.solid.solid_geometry import cylinder_regions
from railmbs.plugins.bodies_flexible.solid.solid_mesh import mesh_regions


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_modes_solid_json_contract(capsys):
    code, out, _ = run(
        capsys,
        "modes",
        "--model",
        "ice1-ba14-solid",
        "--mesh",
        "coarse",
        "--fmax-hz",
        "400",
        "--json",
    )
    assert code == 0
    data = json.loads(out)
    modes = data["modes"]
    assert all(set(m) >= {"frequency_hz", "kind", "symmetry", "whirl", "label"} for m in modes)
    labels = [m["label"] for m in modes]
    assert labels[0] == "1st anti-metric torsion"
    assert "1st symmetric umbrella" in labels and "1st anti-metric umbrella" in labels
    assert data["mesh"] == "coarse" and data["dofs"] > 10000


def test_modes_solid_rejects_spin(capsys):
    code, _, err = run(capsys, "modes", "--model", "ice1-ba14-solid", "--speed-rpm", "100")
    assert code == 2 and "--speed-rpm" in err


def test_export_calculix_deck(capsys, tmp_path):
    p = tmp_path / "ice.inp"
    code, out, _ = run(
        capsys, "fe", "export-calculix", "--mesh", "coarse", "--element", "hex8", "-o", str(p)
    )
    assert code == 0 and p.is_file()
    text = p.read_text()
    assert "*ELEMENT, TYPE=C3D8" in text and "*FREQUENCY" in text
    code, _, err = run(capsys, "fe", "export-calculix", "--model", "nope", "-o", str(p))
    assert code == 2 and "unknown solid model" in err


def test_sid_from_fe_cli(capsys, tmp_path):
    fe = assemble_solid(mesh_regions(cylinder_regions(1.0, 0.2, 0.05), 0.1, 8), "hex20")
    write_matrix(tmp_path / "M.mtx", fe.mass)
    write_matrix(tmp_path / "K.mtx", fe.stiffness)
    nn = fe.n_nodes
    idx = np.column_stack([np.arange(3 * nn).reshape(nn, 3), -np.ones((nn, 3), int)])
    ends = {
        "end_left": list(np.flatnonzero(np.isclose(fe.nodes_m[:, 0], -0.5))),
        "end_right": list(np.flatnonzero(np.isclose(fe.nodes_m[:, 0], 0.5))),
    }
    write_node_table(tmp_path / "nodes.csv", fe.nodes_m, idx, ends)
    out_sid = tmp_path / "cyl.sid"
    code, out, _ = run(
        capsys,
        "sid",
        "from-fe",
        "--mass",
        str(tmp_path / "M.mtx"),
        "--stiffness",
        str(tmp_path / "K.mtx"),
        "--nodes",
        str(tmp_path / "nodes.csv"),
        "--fmax-hz",
        "2000",
        "-o",
        str(out_sid),
    )
    assert code == 0, out
    sid = read_sid(out_sid)
    assert {n.name for n in sid.nodes} == {"end_left", "end_right"}
    rho = 7850.0
    assert abs(sid.mass / (rho * np.pi / 4 * (0.2**2 - 0.05**2) * 1.0) - 1) < 1e-9
    # bad sizes: clear error naming the file, exit code 2
    write_matrix(tmp_path / "K2.mtx", fe.stiffness[:30, :30])
    code, _, err = run(
        capsys,
        "sid",
        "from-fe",
        "--mass",
        str(tmp_path / "M.mtx"),
        "--stiffness",
        str(tmp_path / "K2.mtx"),
        "--nodes",
        str(tmp_path / "nodes.csv"),
        "-o",
        str(out_sid),
    )
    assert code == 2 and "K2.mtx" in err
