"""Benchmark of the solid FE wheelset (issue 5, performance).

Times, for the built-in ICE 1 BA 14-like solid wheelset at a mesh level (default
``medium``, 20-node hexahedra): mesh + scikit-fem assembly of K and M (``assembly_s``), 20
free-free modes by shift-invert Lanczos with the rim ties (``modes_s``), and the SID of the
paper's 7 modes with all markers through the FEMBS-like preprocessor (``sid_s``); total
``wall_s`` (target <= 30 s) and peak resident memory ``peak_rss_gib`` (``getrusage``, target
<= 4 GiB). Reference in the same run: the component-block assembly of railmbs against
scikit-fem's vector-valued ``linear_elasticity`` form on a small mesh (the same matrix;
``block_assembly_speedup``).

Run: ``python benchmarks/solid_fe.py [coarse|medium|fine] [--convergence]``; the last line is
JSON. ``--convergence`` also prints the seven paper frequencies on all three meshes.
"""

from __future__ import annotations

import json
import resource
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the working tree's railmbs

from railmbs.plugins.bodies_flexible.solid.solid_fe import assemble_solid  # noqa: E402
from railmbs.plugins.bodies_flexible.solid.solid_geometry import cylinder_regions  # noqa: E402
from railmbs.plugins.bodies_flexible.solid.solid_mesh import mesh_regions  # noqa: E402
from railmbs.plugins.bodies_flexible.solid.solid_wheelset import (  # noqa: E402
    build_solid_wheelset,
    solid_modal_analysis,
    solid_wheelset_sid,
)
from railmbs.plugins.studies_ice1.wheelset import PAPER_FREQUENCIES_HZ  # noqa: E402


def reference_assembly(mesh) -> tuple[float, float]:
    """Seconds of the railmbs block assembly and of scikit-fem's vector form (same K)."""
    from skfem import Basis, ElementHexS2, ElementVector, MeshHex1
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    from railmbs.plugins.bodies_flexible.solid.solid_fe import _skfem_permutation

    t0 = time.perf_counter()
    fe = assemble_solid(mesh, "hex20", parts_energy=())
    t_block = time.perf_counter() - t0
    t0 = time.perf_counter()
    skm = MeshHex1(mesh.points_m.T.copy(), mesh.hexes[:, _skfem_permutation()].T.copy())
    basis = Basis(skm, ElementVector(ElementHexS2()), intorder=4)
    k_ref = linear_elasticity(*lame_parameters(fe.e_pa, fe.poisson)).assemble(basis)
    t_vec = time.perf_counter() - t0
    # same matrix: compare through the energy of random displacement fields at the nodes
    rng = np.random.default_rng(0)
    u = rng.standard_normal(fe.n_dof)
    # scikit-fem vector DOFs: node k, component a -> basis.nodal_dofs / edge_dofs
    n_scalar = fe.n_nodes
    v = np.empty(k_ref.shape[0])
    perm = np.concatenate([basis.nodal_dofs, basis.edge_dofs], axis=1)  # (3, n_scalar)
    for a in range(3):
        v[perm[a]] = u[a::3][:n_scalar]
    e_ref = v @ (k_ref @ v)
    e_blk = u @ (fe.stiffness @ u)
    if abs(e_ref / e_blk - 1) > 1e-9:
        raise SystemExit(f"block and vector assembly differ: {e_ref} vs {e_blk}")
    return t_block, t_vec


def paper_table(modal) -> list[float]:
    out = []
    for label in PAPER_FREQUENCIES_HZ:
        hit = [m.frequency_hz for m in modal.elastic() if m.label.startswith(label)]
        out.append(hit[0] if hit else float("nan"))
    return out


def main() -> None:
    level = next((a for a in sys.argv[1:] if not a.startswith("--")), "medium")
    t0 = time.perf_counter()
    model = build_solid_wheelset(mesh=level)
    t1 = time.perf_counter()
    modal = solid_modal_analysis(model, 26)  # 6 rigid-body + 20 elastic modes
    t2 = time.perf_counter()
    sid = solid_wheelset_sid(model, modal)
    t3 = time.perf_counter()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # kB -> GiB (Linux)
    small = mesh_regions(cylinder_regions(1.0, 0.2, 0.05), 0.05, 8)
    t_block, t_vec = reference_assembly(small)
    freqs = paper_table(modal)
    print(f"solid ICE 1 wheelset, {level} mesh: {model.fe.n_dof} DOF")
    print(f"  mesh + assembly {t1 - t0:.2f} s, 20 modes {t2 - t1:.2f} s, SID {t3 - t2:.2f} s")
    for (label, (f_ref, _)), f in zip(PAPER_FREQUENCIES_HZ.items(), freqs, strict=True):
        print(f"  {label:<28s} paper {f_ref:7.1f} Hz  railmbs {f:8.2f} Hz  {f / f_ref - 1:+.2%}")
    print(f"  reference: block assembly {t_block:.2f} s vs vector form {t_vec:.2f} s (small mesh)")
    if "--convergence" in sys.argv:
        for lv in ("coarse", "medium", "fine"):
            m = build_solid_wheelset(mesh=lv)
            fs = paper_table(solid_modal_analysis(m, 26))
            print(f"  {lv:<7s} {m.fe.n_dof:7d} DOF: " + " ".join(f"{f:7.2f}" for f in fs))
    print(
        json.dumps(
            {
                "wall_s": round(t3 - t0, 3),
                "peak_rss_gib": round(rss, 3),
                "dofs": int(model.fe.n_dof),
                "mesh": level,
                "assembly_s": round(t1 - t0, 3),
                "modes_s": round(t2 - t1, 3),
                "sid_s": round(t3 - t2, 3),
                "sid_modes": int(sid.nq),
                "block_assembly_speedup": round(t_vec / t_block, 2),
                "paper_frequencies_hz": [round(f, 2) for f in freqs],
            }
        )
    )


if __name__ == "__main__":
    main()
