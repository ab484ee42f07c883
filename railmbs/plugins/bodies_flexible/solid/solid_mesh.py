"""2D quadrilateral mesh of the half cross-section and its revolution into 3D hexahedra.

The rectangles of :mod:`.solid_geometry` are cut by a tensor grid through all their edges
(conforming by construction), each interval subdivided to the element size. Revolving the
quads about the x axis in ``n_sectors`` equal sectors gives 8-node hexahedra (node order of
CalculiX/Abaqus C3D8: bottom face ``1-4``, top face ``5-8``; local axes x, r, theta, which is
right-handed). Quads touching the axis (solid axle, ``bore = 0``) give collapsed hexahedra
(wedge-shaped, their axis nodes merged), as the paper's ANSYS revolve does; their Jacobian is
positive at every Gauss point.

Straight-edged elements approximate each ring by an ``N``-gon whose volume is
``N sin(2 pi/N) / (2 pi)`` of the ring's (sector volume ``sin(dtheta) * int r dA``). All radii
are scaled by ``c = sqrt(2 pi / (N sin(2 pi / N)))`` so that the volume (mass) of every revolved
element equals that of its exact axisymmetric ring (area-equivalent polygon); the remaining
error in the second moments is ``O(N^-2)``. That scaling is for the straight-edged 8-node
elements; 20-node elements are built ``curved`` (mid-side nodes on the arcs, no scaling,
:meth:`SolidMesh.curved_edge_points`), which converges much faster in ``N``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.solid.solid_geometry import Region

#: Mesh levels: name -> (target element size in the section [m], number of sectors).
MESH_LEVELS = {"coarse": (0.150, 6), "medium": (0.150, 8), "fine": (0.060, 12)}

#: Reference coordinates (xi, eta, zeta in [-1, 1]) of the C3D8 corner nodes.
HEX8_REF = np.array(
    [
        [-1, -1, -1],
        [1, -1, -1],
        [1, 1, -1],
        [-1, 1, -1],
        [-1, -1, 1],
        [1, -1, 1],
        [1, 1, 1],
        [-1, 1, 1],
    ],
    dtype=float,
)


@dataclass
class SolidMesh:
    """A revolved hexahedral mesh.

    Attributes
    ----------
    points_m : ndarray (nn, 3)
        Node coordinates [m] (x along the axle).
    hexes : ndarray (ne, 8) of int
        Corner nodes of each element in C3D8 order.
    element_region : ndarray (ne,) of int
        Index into ``regions`` per element.
    regions : list of Region
        The section rectangles.
    n_sectors : int
        Number of sectors of the revolution.
    radial_scale : float
        Area-equivalence factor ``c`` applied to all radii.
    node_section_m : ndarray (nn, 2)
        Nominal section coordinates ``(x, r)`` of every node (before the scaling).
    """

    points_m: np.ndarray
    hexes: np.ndarray
    element_region: np.ndarray
    regions: list[Region]
    n_sectors: int
    radial_scale: float
    node_section_m: np.ndarray
    element_sector: np.ndarray | None = None  #: sector index k of each element
    curved: bool = False  #: 20-node elements get mid-side nodes on the arcs

    def curved_edge_points(self) -> np.ndarray:
        """(ne, 12, 3) exact mid-points of the element edges (C3D20 order 9..20).

        The exact map of a revolved element: ``x, r`` bilinear in the section quad,
        ``theta`` linear over the sector; circumferential edges get their arc mid-point.
        """
        from railmbs.plugins.bodies_flexible.solid.solid_fe import C3D20_EDGES

        sec = self.node_section_m[self.hexes]  # (ne, 8, 2) nominal (x, r)
        dth = 2 * math.pi / self.n_sectors
        th0 = self.element_sector * dth
        out = np.empty((self.n_elements, 12, 3))
        for e, (a, b) in enumerate(C3D20_EDGES):
            xr = 0.5 * (sec[:, a] + sec[:, b])
            za, zb = HEX8_REF[a, 2], HEX8_REF[b, 2]
            th = th0 + dth * (0.5 * (za + zb) + 1) / 2
            r = self.radial_scale * xr[:, 1]
            out[:, e] = np.column_stack([xr[:, 0], r * np.cos(th), r * np.sin(th)])
        return out

    @property
    def n_elements(self) -> int:
        return len(self.hexes)

    def elements_of_part(self, part: str) -> np.ndarray:
        """Element indices whose region belongs to ``part``."""
        ids = [i for i, r in enumerate(self.regions) if r.part == part]
        return np.flatnonzero(np.isin(self.element_region, ids))


def _breaks(values: Sequence[float], tol: float = 1e-9) -> np.ndarray:
    v = np.unique(np.round(np.asarray(values, float), 12))
    keep = [v[0]]
    for a in v[1:]:
        if a - keep[-1] > tol:
            keep.append(a)
    return np.array(keep)


def _subdivide(b: np.ndarray, h: float) -> np.ndarray:
    out = [b[0]]
    for a, c in zip(b[:-1], b[1:], strict=True):
        n = max(1, math.ceil((c - a) / h - 1e-9))
        out.extend(a + (c - a) * np.arange(1, n + 1) / n)
    return np.array(out)


def section_grid(
    regions: Sequence[Region], element_size_m: float, extra_x_m: Sequence[float] = ()
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Tensor grid of the section: ``xs``, ``rs``, cells ``(i, j)`` and their region index."""
    if not (element_size_m > 0 and math.isfinite(element_size_m)):
        raise InputError(f"mesh: element size must be > 0, got {element_size_m!r}")
    xb = _breaks([v for r in regions for v in (r.x0_m, r.x1_m)] + list(extra_x_m))
    rb = _breaks([v for r in regions for v in (r.r0_m, r.r1_m)])
    if rb[0] < 0:
        raise InputError(f"mesh: negative radius {rb[0]!r} in the section")
    # uniform subdivision of each interval: a mirror-symmetric set of regions gives a
    # mirror-symmetric grid (needed for the symmetry classification of the modes)
    xs = _subdivide(xb, element_size_m)
    rs = _subdivide(rb, element_size_m)
    xc = 0.5 * (xs[:-1] + xs[1:])
    rc = 0.5 * (rs[:-1] + rs[1:])
    cells, creg = [], []
    for j, r in enumerate(rc):
        for i, x in enumerate(xc):
            for k, reg in enumerate(regions):
                if reg.contains(x, r):
                    cells.append((i, j))
                    creg.append(k)
                    break
    if not cells:
        raise InputError("mesh: the section has no material")
    return xs, rs, np.array(cells, dtype=int), np.array(creg, dtype=int)


def _check_connected(cells: np.ndarray) -> None:
    key = {(int(i), int(j)): n for n, (i, j) in enumerate(cells)}
    rows, cols = [], []
    for n, (i, j) in enumerate(cells):
        for di, dj in ((1, 0), (0, 1)):
            m = key.get((int(i) + di, int(j) + dj))
            if m is not None:
                rows.append(n)
                cols.append(m)
    g = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(cells), len(cells)))
    ncomp, _ = connected_components(g, directed=False)
    if ncomp != 1:
        raise InputError(f"mesh: the section falls apart into {ncomp} unconnected pieces")


def revolve(
    xs: np.ndarray, rs: np.ndarray, cells: np.ndarray, n_sectors: int, scale: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Revolve the section cells: points (nn, 3), hexes (ne, 8), node (x, r), radial scale."""
    if n_sectors < 3:
        raise InputError(f"mesh: need at least 3 sectors, got {n_sectors!r}")
    nsec = int(n_sectors)
    c = math.sqrt(2 * math.pi / (nsec * math.sin(2 * math.pi / nsec))) if scale else 1.0

    used = np.zeros((len(xs), len(rs)), dtype=bool)
    for di in (0, 1):
        for dj in (0, 1):
            used[cells[:, 0] + di, cells[:, 1] + dj] = True
    index = -np.ones((len(xs), len(rs), nsec), dtype=int)
    th = 2 * math.pi * np.arange(nsec) / nsec
    pts, sec = [], []
    n = 0
    for i, j in zip(*np.nonzero(used), strict=True):
        if rs[j] <= 0.0:
            index[i, j, :] = n
            pts.append((xs[i], 0.0, 0.0))
            sec.append((xs[i], 0.0))
            n += 1
            continue
        index[i, j, :] = n + np.arange(nsec)
        rr = c * rs[j]
        for t in th:
            pts.append((xs[i], rr * math.cos(t), rr * math.sin(t)))
            sec.append((xs[i], rs[j]))
        n += nsec
    i, j = cells[:, 0], cells[:, 1]
    k = np.arange(nsec)
    ii, kk = np.repeat(i, nsec), np.tile(k, len(cells))
    jj = np.repeat(j, nsec)
    kp = (kk + 1) % nsec
    hexes = np.stack(
        [
            index[ii, jj, kk],
            index[ii + 1, jj, kk],
            index[ii + 1, jj + 1, kk],
            index[ii, jj + 1, kk],
            index[ii, jj, kp],
            index[ii + 1, jj, kp],
            index[ii + 1, jj + 1, kp],
            index[ii, jj + 1, kp],
        ],
        axis=1,
    )
    return np.array(pts), hexes, np.array(sec), c


def hex8_jacobians(points_m: np.ndarray, hexes: np.ndarray) -> np.ndarray:
    """det J (ne, 8) of the trilinear map at the 2x2x2 Gauss points."""
    g = 1 / math.sqrt(3)
    x = points_m[hexes]  # (ne, 8, 3)
    dets = []
    for q in HEX8_REF * g:
        dn = np.empty((8, 3))
        for a, (s0, s1, s2) in enumerate(HEX8_REF):
            f = (1 + s0 * q[0], 1 + s1 * q[1], 1 + s2 * q[2])
            dn[a] = (s0 * f[1] * f[2], f[0] * s1 * f[2], f[0] * f[1] * s2)
        dn /= 8
        jac = np.einsum("eai,aj->eij", x, dn)
        dets.append(np.linalg.det(jac))
    return np.stack(dets, axis=1)


def check_hexes(points_m: np.ndarray, hexes: np.ndarray, what: str = "mesh") -> None:
    """Raise InputError if an element is inverted or degenerate at a Gauss point."""
    det = hex8_jacobians(points_m, hexes)
    size = np.ptp(points_m[hexes], axis=1).max(axis=1)
    bad = np.flatnonzero((det <= 1e-9 * size[:, None] ** 3).any(axis=1))
    if len(bad):
        e = int(bad[0])
        raise InputError(
            f"{what}: element {e + 1} is inverted or degenerate (det J = "
            f"{det[e].min():.3e} at a Gauss point); {len(bad)} such element(s)"
        )


def mesh_regions(
    regions: Sequence[Region],
    element_size_m: float,
    n_sectors: int,
    extra_x_m: Sequence[float] = (),
    curved: bool = False,
) -> SolidMesh:
    """Mesh the section given by ``regions`` and revolve it into hexahedra.

    ``curved``: for 20-node elements with mid-side nodes on the arcs (no radial scaling:
    the quadratic arcs represent the rings to O(N^-4) in volume).
    """
    xs, rs, cells, creg = section_grid(regions, element_size_m, extra_x_m)
    _check_connected(cells)
    pts, hexes, sec, c = revolve(xs, rs, cells, n_sectors, scale=not curved)
    check_hexes(pts, hexes)
    nsec = int(n_sectors)
    return SolidMesh(
        pts,
        hexes,
        np.repeat(creg, nsec),
        list(regions),
        nsec,
        c,
        sec,
        np.tile(np.arange(nsec), len(cells)),
        curved,
    )


def mesh_level(level: str) -> tuple[float, int]:
    """(element size [m], sectors) of a named mesh level."""
    if level not in MESH_LEVELS:
        raise InputError(f"--mesh: unknown mesh '{level}'; choose from {', '.join(MESH_LEVELS)}")
    return MESH_LEVELS[level]
