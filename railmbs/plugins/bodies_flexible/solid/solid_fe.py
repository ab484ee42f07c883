"""Solid FE model: sparse stiffness and consistent mass of a hexahedral mesh (scikit-fem).

Linear isotropic elasticity (Hooke's law with Lame constants) and the consistent mass matrix
``int rho N^T N dV``, assembled with scikit-fem (Gustafsson & McBain, JOSS 5 (2020) 2369) from
its scalar hexahedral elements: ``ElementHex1`` (8 nodes, trilinear; the element of CalculiX
C3D8) or ``ElementHexS2`` (20-node serendipity; CalculiX C3D20), full Gauss integration
(2x2x2 and 3x3x3, as C3D8 and C3D20). The nine component blocks
``K_ab = int lambda d_a N d_b N^T + mu (d_b N d_a N^T + delta_ab grad N . grad N^T)`` are
assembled as scalar bilinear forms and interleaved into 3 DOF per node, node-major:
``(ux, uy, uz)`` of node ``k`` are DOFs ``3k .. 3k+2``.

Why 20-node elements by default: full-integration trilinear hexahedra lock in bending (Cook
et al., Concepts and Applications of FEA, 4th ed., §6.13); with one or two elements through
the 28 mm wheel web the umbrella modes come out tens of percent too stiff, while the
serendipity element represents the plate bending of the web with one element through it.

Curved 20-node meshes (mid-side nodes on the arcs) are given to scikit-fem as ``MeshHex2``
whose triquadratic map equals the serendipity map of C3D20 (:func:`_curved_mesh`).

Nodes that coincide (collapsed elements on the axis of a solid axle) are merged after the
assembly, so that the displacement there is single-valued.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.solid.solid_mesh import HEX8_REF, SolidMesh

#: Steel (EN 13261 EA4T axles, EN 13262 ER7 wheels, nominal), the beam model's values.
STEEL_E_PA = 2.1e11
STEEL_POISSON = 0.3
STEEL_DENSITY_KG_M3 = 7850.0

#: C3D20 mid-side nodes 9..20 as pairs of C3D8 corners (0-based), CalculiX manual §6.2.
C3D20_EDGES = (
    (0, 1), (1, 2), (2, 3), (3, 0),
    (4, 5), (5, 6), (6, 7), (7, 4),
    (0, 4), (1, 5), (2, 6), (3, 7),
)  # fmt: skip

ELEMENT_TYPES = {"hex20": 2, "hex8": 1}


@dataclass
class SolidFE:
    """Assembled solid model, 3 translational DOF per node (node-major).

    Attributes
    ----------
    nodes_m : ndarray (nn, 3)
        Node coordinates [m] (corner nodes, then mid-side nodes for ``hex20``).
    elements : ndarray (ne, 8 or 20)
        Element nodes in CalculiX order (C3D8 / C3D20).
    stiffness, mass : scipy.sparse.csr_matrix (3 nn, 3 nn)
        Stiffness [N/m] and consistent mass [kg] matrices.
    part_stiffness : dict
        Stiffness of the elements of a part (``"wheel_web"``) for energy shares.
    lumped_mass_kg : ndarray (nn,)
        Diagonally scaled (HRZ) node masses, Hinton, Rock & Zienkiewicz, Earthquake Eng.
        Struct. Dyn. 4 (1976) 245.
    """

    mesh: SolidMesh
    element_type: str
    nodes_m: np.ndarray
    elements: np.ndarray
    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    lumped_mass_kg: np.ndarray
    e_pa: float
    poisson: float
    density_kg_m3: float
    part_stiffness: dict[str, sp.csr_matrix] = field(default_factory=dict)
    element_factors: np.ndarray | None = None  #: (ne, 2) stiffness, density factors

    @property
    def n_dof(self) -> int:
        return 3 * len(self.nodes_m)

    @property
    def n_nodes(self) -> int:
        return len(self.nodes_m)

    def total_mass_kg(self) -> float:
        return float(self.lumped_mass_kg.sum())


def _skfem_permutation() -> np.ndarray:
    """perm with ``t_skfem[i] = t_ccx[perm[i]]`` (scikit-fem RefHex vertex order)."""
    from skfem.refdom import RefHex

    ref01 = (HEX8_REF + 1) / 2
    perm = []
    for i in range(8):
        hit = np.flatnonzero(np.all(np.isclose(ref01, RefHex.p[:, i]), axis=1))
        perm.append(int(hit[0]))
    return np.array(perm)


def _curved_mesh(mesh: SolidMesh, perm: np.ndarray):
    """scikit-fem ``MeshHex2`` whose triquadratic map equals the 20-node serendipity map.

    Corner and mid-side nodes on the exact revolved geometry (arcs); face and centre nodes
    where the serendipity interpolation of the 20 nodes puts them (``-1/4`` corners
    ``+ 1/2`` face mid-sides; centre ``-1/4`` corners ``+ 1/4`` mid-sides), so that the
    geometry is the one of CalculiX C3D20 (the serendipity space lies in the triquadratic).
    """
    from skfem import MeshHex2
    from skfem.refdom import RefHex

    ne, nn = mesh.n_elements, len(mesh.points_m)
    corners = mesh.points_m[mesh.hexes]  # (ne, 8, 3) ccx order
    mids = mesh.curved_edge_points()  # (ne, 12, 3) C3D20 order
    edge_of = {frozenset(e): k for k, e in enumerate(C3D20_EDGES)}
    # scikit-fem local vertex i is ccx corner perm[i]
    sk_edges = [edge_of[frozenset((int(perm[a]), int(perm[b])))] for a, b in RefHex.edges]
    faces = []
    for f in RefHex.facets:
        cc = [int(perm[v]) for v in f]
        fe = [k for k, (a, b) in enumerate(C3D20_EDGES) if a in cc and b in cc]
        faces.append(-0.25 * corners[:, cc].sum(axis=1) + 0.5 * mids[:, fe].sum(axis=1))
    centre = -0.25 * corners.sum(axis=1) + 0.25 * mids.sum(axis=1)
    pts = np.vstack(
        [mesh.points_m, mids[:, sk_edges].reshape(-1, 3), np.stack(faces, 1).reshape(-1, 3), centre]
    )
    base_e, base_f, base_c = nn, nn + 12 * ne, nn + 18 * ne
    el = np.arange(ne)
    t = np.vstack(
        [
            mesh.hexes[:, perm].T,
            (base_e + 12 * el[None, :] + np.arange(12)[:, None]),
            (base_f + 6 * el[None, :] + np.arange(6)[:, None]),
            (base_c + el)[None, :],
        ]
    )
    return MeshHex2(pts.T.copy(), t.astype(np.int64))


def _block_forms():
    from skfem import BilinearForm

    forms = {}
    for a in range(3):
        for b in range(a, 3):
            if a == b:

                def f(u, v, w, a=a):
                    g = u.grad[0] * v.grad[0] + u.grad[1] * v.grad[1] + u.grad[2] * v.grad[2]
                    return w.ef * ((w.lam + w.mu) * u.grad[a] * v.grad[a] + w.mu * g)

            else:

                def f(u, v, w, a=a, b=b):
                    # row component a (test v), column component b (trial u)
                    return w.ef * (w.lam * u.grad[b] * v.grad[a] + w.mu * u.grad[a] * v.grad[b])

            forms[a, b] = BilinearForm(f)
    mass = BilinearForm(lambda u, v, w: w.rf * w.rho * u * v)
    return forms, mass


def _assemble_vector(basis, forms, ef, lam, mu) -> sp.csr_matrix:
    n = basis.N
    total = None
    nqp = basis.X.shape[1]
    kw = dict(ef=np.repeat(ef[:, None], nqp, axis=1), lam=lam, mu=mu)
    for (a, b), form in forms.items():
        blk = form.assemble(basis, **kw).tocoo()
        parts = [(a, b, blk)]
        if a != b:
            parts.append((b, a, blk.T.tocoo()))
        for ra, cb, m in parts:
            coo = sp.coo_matrix((m.data, (3 * m.row + ra, 3 * m.col + cb)), shape=(3 * n, 3 * n))
            total = coo if total is None else total + coo
    return total.tocsr()


def assemble_solid(
    mesh: SolidMesh,
    element_type: str = "hex20",
    e_pa: float = STEEL_E_PA,
    poisson: float = STEEL_POISSON,
    density_kg_m3: float = STEEL_DENSITY_KG_M3,
    parts_energy: tuple[str, ...] = ("wheel_web",),
) -> SolidFE:
    """Assemble stiffness and consistent mass of ``mesh`` with scikit-fem.

    Parameters
    ----------
    mesh : SolidMesh
        Revolved mesh; element material = steel scaled by the region factors.
    element_type : {"hex20", "hex8"}
        20-node serendipity (C3D20) or 8-node trilinear (C3D8) hexahedra.
    e_pa, poisson, density_kg_m3 : float
        Young's modulus [Pa], Poisson's ratio, density [kg/m^3].
    parts_energy : tuple of str
        Parts whose stiffness is also kept separately (strain-energy shares).
    """
    from skfem import Basis, ElementHex1, ElementHexS2, MeshHex1

    if element_type not in ELEMENT_TYPES:
        raise InputError(f"solid FE: unknown element type {element_type!r}; choose hex20 or hex8")
    if not (e_pa > 0 and -1.0 < poisson < 0.5 and density_kg_m3 > 0):
        raise InputError(
            f"solid FE: need E > 0, -1 < nu < 0.5, rho > 0, got {e_pa!r}, {poisson!r}, "
            f"{density_kg_m3!r}"
        )
    order = ELEMENT_TYPES[element_type]
    perm = _skfem_permutation()
    if order == 2 and mesh.curved:
        skm = _curved_mesh(mesh, perm)
    else:
        skm = MeshHex1(mesh.points_m.T.copy(), mesh.hexes[:, perm].T.copy())
    elem = ElementHexS2() if order == 2 else ElementHex1()
    basis = Basis(skm, elem, intorder=4 if order == 2 else 2)
    lam = e_pa * poisson / ((1 + poisson) * (1 - 2 * poisson))
    mu = e_pa / (2 * (1 + poisson))
    regs = mesh.regions
    ef = np.array([regs[r].stiffness_factor for r in mesh.element_region])
    rf = np.array([regs[r].density_factor for r in mesh.element_region])

    forms, mform = _block_forms()
    k_full = _assemble_vector(basis, forms, ef, lam, mu)
    nqp = basis.X.shape[1]
    ms = mform.assemble(basis, rf=np.repeat(rf[:, None], nqp, axis=1), rho=density_kg_m3).tocsr()
    part_k = {}
    for part in parts_energy:
        sel = mesh.elements_of_part(part)
        if len(sel):
            sub = np.zeros_like(ef)
            sub[sel] = ef[sel]
            part_k[part] = _assemble_vector(basis, forms, sub, lam, mu)
    # element connectivity in CalculiX order (scalar DOF numbers = node numbers)
    dofs = basis.element_dofs  # (nbfun, ne): vertex dofs in skfem local order, then edges
    inv = np.argsort(perm)  # ccx local corner -> skfem local vertex
    corners = dofs[inv, :].T
    if order == 2:
        from skfem.refdom import RefHex

        edge_of = {frozenset(e): k for k, e in enumerate(RefHex.edges)}
        mids = np.stack(
            [dofs[8 + edge_of[frozenset((int(inv[a]), int(inv[b])))], :] for a, b in C3D20_EDGES],
            axis=1,
        )
        conn = np.hstack([corners, mids])
    else:
        conn = corners
    locs = basis.doflocs.T.copy()
    # merge coincident nodes (collapsed elements on the axis)
    scale = max(float(np.ptp(locs, axis=0).max()), 1.0)
    key = np.round(locs / scale, 10)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    n_old = len(locs)
    if len(first) < n_old:
        # keep first-occurrence order stable
        order_new = np.argsort(first)
        rank = np.empty_like(order_new)
        rank[order_new] = np.arange(len(order_new))
        new_of_old = rank[inverse]
        nn = len(first)
        p1 = sp.csr_matrix((np.ones(n_old), (np.arange(n_old), new_of_old)), shape=(n_old, nn))
        p3 = sp.kron(p1, sp.identity(3), format="csr")
        k_full = (p3.T @ k_full @ p3).tocsr()
        ms = (p1.T @ ms @ p1).tocsr()
        part_k = {k: (p3.T @ v @ p3).tocsr() for k, v in part_k.items()}
        locs = locs[first[order_new]]
        conn = new_of_old[conn]
    mass = sp.kron(ms, sp.identity(3), format="csr")
    d = ms.diagonal()
    total = float(ms.sum())
    lumped = d * (total / d.sum())
    return SolidFE(
        mesh,
        element_type,
        locs,
        conn.astype(np.int64),
        k_full,
        mass,
        lumped,
        e_pa,
        poisson,
        density_kg_m3,
        part_k,
        np.column_stack([ef, rf]),
    )


def rigid_body_modes(nodes_m: np.ndarray) -> np.ndarray:
    """(3 nn, 6) unit translations and rotations about the origin of 3-DOF nodes."""
    nn = len(nodes_m)
    r = np.zeros((3 * nn, 6))
    for a in range(3):
        r[a::3, a] = 1.0
    x, y, z = nodes_m.T
    # rotation theta: u = theta x p
    r[1::3, 3], r[2::3, 3] = -z, y
    r[0::3, 4], r[2::3, 4] = z, -x
    r[0::3, 5], r[1::3, 5] = -y, x
    return r


def mass_properties(mass: sp.spmatrix, rigid: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass [kg], centre of mass [m] and inertia tensor about the origin [kg m^2]."""
    mr = mass @ rigid
    g = rigid.T @ mr
    m = float(np.trace(g[:3, :3]) / 3)
    # g[:3, 3:] = m * skew(c)^T
    s = g[:3, 3:] / m
    c = 0.5 * np.array([s[1, 2] - s[2, 1], s[2, 0] - s[0, 2], s[0, 1] - s[1, 0]])
    j = 0.5 * (g[3:, 3:] + g[3:, 3:].T)
    return m, c, j


def sparse_modes(
    stiffness: sp.spmatrix,
    mass: sp.spmatrix,
    n_modes: int,
    shift_hz: float = -5.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``n_modes`` eigenpairs by shift-invert Lanczos (ARPACK via ``eigsh``).

    ``(K - sigma M)`` with ``sigma = -(2 pi shift_hz)^2`` (negative: positive definite also
    for a free-free body) is factorised once with SuperLU (minimum-degree ordering of A^T + A, symmetric mode).
    Returns ``omega`` [rad/s] (ascending, rigid modes ~0) and M-normalised shapes.
    """
    n = stiffness.shape[0]
    if not 0 < n_modes < n - 1:
        raise InputError(f"solid FE: cannot compute {n_modes} modes of a {n}-DOF model")
    sigma = -math.copysign((2 * math.pi * shift_hz) ** 2, shift_hz)
    a = (stiffness - sigma * mass).tocsc()
    lu = sla.splu(
        a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
    )
    op = sla.LinearOperator(a.shape, lu.solve, dtype=float)
    rng = np.random.default_rng(1)
    lam, vec = sla.eigsh(
        stiffness, k=n_modes, M=mass, sigma=sigma, OPinv=op, v0=rng.standard_normal(n)
    )
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    norm = np.sqrt(np.einsum("ij,ij->j", vec, mass @ vec))
    vec = vec / norm
    return np.sqrt(np.clip(lam, 0.0, None)), vec


def complete_modes(
    stiffness: sp.spmatrix, mass: sp.spmatrix, n_modes: int
) -> tuple[np.ndarray, np.ndarray]:
    """At least ``n_modes`` eigenpairs without a split degenerate group at the top.

    Computes ``n_modes + 4`` and drops the highest group of equal frequencies (rel. 1e-4),
    which may be one half of a pair.
    """
    omega, shapes = sparse_modes(stiffness, mass, n_modes + 4)
    f = omega / (2 * math.pi)
    keep = len(f) - 1
    while keep > n_modes and abs(f[keep - 1] - f[-1]) <= 1e-4 * f[-1]:
        keep -= 1
    return omega[:keep], shapes[:, :keep]
