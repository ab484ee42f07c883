"""Large sparse FE models in the FEMBS-like preprocessor: rigid ties, markers, SID.

:func:`~.fembs.tie_rigid` and :func:`~.fembs.shape_integrals` work on dense matrices; solid
models have 10^4-10^5 DOF, so this module builds the same :class:`~.fembs.FEModel` with
``scipy.sparse`` mass and stiffness matrices (the preprocessor only multiplies them) and ties
the wheel rims with a sparse expansion matrix. Same construction as the paper's §3.1: the rim
DOFs are constrained to a 6-DOF centre node in the middle of the wheel, which then is the
contact marker.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.fembs import CentrePoint, FEModel, shape_integrals
from railmbs.plugins.bodies_flexible.sid import SID


def sparse_fe_model(
    nodes_m: np.ndarray,
    mass: sp.spmatrix,
    stiffness: sp.spmatrix,
    dof_index: np.ndarray,
    lumped_mass_kg: np.ndarray,
    named_nodes: dict[str, int] | None = None,
) -> FEModel:
    """FEModel with sparse matrices and given node masses (no nodal rotary inertia)."""
    nn = len(nodes_m)
    return FEModel(
        np.asarray(nodes_m, float),
        sp.csr_matrix(mass),
        sp.csr_matrix(stiffness),
        np.asarray(dof_index, dtype=int),
        np.asarray(lumped_mass_kg, float),
        np.zeros((nn, 3)),
        None,
        dict(named_nodes or {}),
    )


def tie_rigid_sparse(
    fe: FEModel, nodes: Sequence[int], centre_m: Sequence[float], name: str
) -> tuple[FEModel, sp.csr_matrix]:
    """Sparse :func:`~.fembs.tie_rigid`: ``u_i = u_c + theta_c x (x_i - x_c)``.

    Returns the reduced model (centre node appended as ``named_nodes[name]``) and the sparse
    expansion ``T`` with ``u_full = T u_reduced``.
    """
    nodes = np.array(sorted(set(int(n) for n in nodes)), dtype=int)
    if len(nodes) < 3:
        raise InputError(f"rim tie '{name}': need at least 3 nodes, got {len(nodes)}")
    c = np.asarray(centre_m, dtype=float)
    dep_mask = np.zeros(fe.n_dof, dtype=bool)
    di = fe.dof_index[nodes]
    dep_mask[di[di >= 0]] = True
    keep = np.flatnonzero(~dep_mask)
    cc = len(keep)
    rows = list(keep)
    cols = list(range(cc))
    vals = [1.0] * cc
    for n in nodes:
        d = fe.nodes_m[n] - c
        t = fe.dof_index[n, :3]
        # translation part
        for a in range(3):
            rows.append(t[a])
            cols.append(cc + a)
            vals.append(1.0)
        # rotation part: u += theta x d  ->  skew(d)^T theta
        sk = np.array([[0.0, d[2], -d[1]], [-d[2], 0.0, d[0]], [d[1], -d[0], 0.0]])
        for a in range(3):
            for b in range(3):
                if sk[a, b] != 0.0:
                    rows.append(t[a])
                    cols.append(cc + 3 + b)
                    vals.append(sk[a, b])
        r = fe.dof_index[n, 3:]
        if np.all(r >= 0):
            for a in range(3):
                rows.append(r[a])
                cols.append(cc + 3 + a)
                vals.append(1.0)
    tmat = sp.csr_matrix((vals, (rows, cols)), shape=(fe.n_dof, cc + 6))
    remap = -np.ones(fe.n_dof, dtype=int)
    remap[keep] = np.arange(cc)
    idx = np.where(fe.dof_index >= 0, remap[np.maximum(fe.dof_index, 0)], -1)
    idx = np.vstack([idx, cc + np.arange(6)])
    m_l, i_l = fe.lumped()
    m_new = np.append(m_l, 0.0)
    i_new = np.vstack([i_l, np.zeros(3)])
    d = fe.nodes_m[nodes] - c
    m_new[-1] = m_l[nodes].sum()
    i_new[-1] = i_l[nodes].sum(axis=0) + np.sum(
        m_l[nodes, None] * (np.sum(d * d, axis=1)[:, None] - d * d), axis=0
    )
    m_new[nodes] = 0.0
    i_new[nodes] = 0.0
    named = dict(fe.named_nodes)
    named[name] = len(fe.nodes_m)
    red = FEModel(
        np.vstack([fe.nodes_m, c]),
        (tmat.T @ fe.mass @ tmat).tocsr(),
        (tmat.T @ fe.stiffness @ tmat).tocsr(),
        idx,
        m_new,
        i_new,
        None,
        named,
    )
    return red, tmat


def centre_line_marker(
    nodes_m: np.ndarray, x_m: float, name: str, active: np.ndarray | None = None
) -> CentrePoint:
    """Marker on the axis at ``x_m`` fitted (least squares, rigid) to the innermost node ring.

    Uses the nodes of the mesh plane nearest to ``x_m`` up to the first vertex ring off the
    axis (the bore surface of a hollow axle; the axis node and first ring of a solid one).
    """
    ok = np.ones(len(nodes_m), bool) if active is None else np.asarray(active, bool)
    x = nodes_m[:, 0]
    xs = np.unique(np.round(x[ok], 9))
    xp = xs[np.argmin(np.abs(xs - x_m))]
    plane = np.flatnonzero(ok & (np.abs(x - xp) < 1e-7))
    r = np.hypot(nodes_m[plane, 1], nodes_m[plane, 2])
    radii = np.unique(np.round(r, 9))
    pos = radii[radii > 1e-9]
    if len(pos) == 0:
        raise InputError(f"marker '{name}': no nodes off the axis at x = {x_m!r} m")
    # the innermost ring and, for a revolved 20-node mesh, its chord mid-nodes, which lie
    # inside it by cos(pi / N) >= 0.92 (N >= 8 sectors); extra nodes do no harm to the fit
    sel = plane[r <= 1.1 * pos[0]]
    if len(sel) < 3:
        raise InputError(f"marker '{name}': fewer than 3 nodes near the axis at x = {x_m!r} m")
    return CentrePoint(name, (float(xp), 0.0, 0.0), tuple(int(i) for i in sel))


def modal_sid(
    fe: FEModel,
    modal,
    selection="paper",
    fmax_hz: float = 300.0,
    markers: Sequence = (),
    marker_names: Sequence[str] | None = None,
    damping_ratio: float = 0.0,
    comment: str = "",
) -> SID:
    """SID of ``fe`` for the modes of ``modal`` chosen by ``selection``.

    Same mode selection and names as :func:`~.fembs.rotor_to_sid`
    (``"Eigen Mode k : f Hz label"``); geometric stiffening is not computed for solid models.
    """
    from railmbs.plugins.bodies_flexible.fembs import select_rotor_modes

    chosen = select_rotor_modes(modal, selection, fmax_hz)
    elastic = modal.elastic()
    shapes = np.column_stack([m.shape for m in chosen])
    names = [
        f"Eigen Mode {elastic.index(m) + 1:4d} : {m.frequency_hz:12.6f} Hz {m.label}"
        for m in chosen
    ]
    sid = shape_integrals(
        fe,
        shapes,
        list(markers),
        names,
        damping_ratio,
        geometric_stiffening=False,
        marker_names=marker_names,
        comment=comment,
    )
    sid.frequencies_hz = np.array([m.frequency_hz for m in chosen])
    return sid
