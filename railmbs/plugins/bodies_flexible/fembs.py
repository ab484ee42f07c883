"""FEMBS-like preprocessor: FE mass/stiffness + node coordinates -> modes -> SID.

The role of FEMBS in the paper's Fig. 2 (Wallrapp, FEMBS user manual; shape integrals as in
Schwertassek & Wallrapp, Dynamik flexibler Mehrkörpersysteme, 1999, ch. 6):

* Terms linear in the mode shapes - mass, ``mdCM``, ``J0``, ``Ct``, ``Cr0``, ``Me``, ``K`` -
  are computed exactly from the consistent FE mass matrix through the rigid-body modes
  ``R`` (``Ct = T^T M R_t``, ``Cr = T^T M R_r``, ``J0 = R_r^T M R_r``).
* Terms quadratic in the shapes - ``J1``, ``Cr1``, ``Gr``, ``Ge``, ``Oe`` - use the lumped
  mass distribution (node masses ``m_k`` and nodal rotary inertias ``I_k``), as FEMBS does
  for general FE models; nodal rotary inertias (discs, rims) enter with their exact rigid-body
  gyroscopic and centrifugal terms.
* Geometric (centrifugal) stiffening: for each of the six products ``omega_a omega_b`` the
  static inertia-relief response ``u`` to the unit centrifugal load is solved and the
  geometric stiffness ``T^T K_G(u) T`` is added to ``Oe.M1`` (the first-order term), so that
  a spinning or tumbling body stiffens (Southwell effect).

FE models have 6 DOF per node (``ux, uy, uz, rx, ry, rz``) or 3 (solids); for 3-DOF nodes
the rotation of a marker is the least-squares rigid rotation of its neighbours.
:func:`tie_rigid` builds the wheel-rim centre point of the paper's §3.1 (rim DOFs tied
rigidly to a centre node, which then serves as the contact marker).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.sid import (
    SID,
    STRUCT_FULL,
    STRUCT_SYMMETRIC,
    SIDNode,
    Taylor,
    validate_sid,
)


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix ``v~`` with ``v~ w = v x w``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def unskew(s: np.ndarray) -> np.ndarray:
    """Vector of the skew-symmetric part of ``s``."""
    return 0.5 * np.array([s[2, 1] - s[1, 2], s[0, 2] - s[2, 0], s[1, 0] - s[0, 1]])


@dataclass
class FEModel:
    """A general FE model for the preprocessor.

    Attributes
    ----------
    nodes_m : ndarray (nn, 3)
        Node coordinates [m] in the body reference frame.
    mass, stiffness : ndarray (n, n)
        Consistent mass and stiffness matrices.
    dof_index : ndarray (nn, 6) of int
        DOF number of (ux, uy, uz, rx, ry, rz) per node, -1 where absent (3-DOF nodes).
    lumped_mass_kg, lumped_inertia_kg_m2 : ndarray, optional
        Node masses (nn,) and principal rotary inertias (nn, 3) for the quadratic integrals;
        default: row sums of the mass matrix.
    geometric_stiffness : callable, optional
        ``K_G(u)`` of a static displacement ``u`` (n,), for geometric stiffening.
    named_nodes : dict
        Name -> node index.
    """

    nodes_m: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    dof_index: np.ndarray
    lumped_mass_kg: np.ndarray | None = None
    lumped_inertia_kg_m2: np.ndarray | None = None
    geometric_stiffness: Callable[[np.ndarray], np.ndarray] | None = None
    named_nodes: dict[str, int] = field(default_factory=dict)

    @classmethod
    def six_dof(cls, nodes_m, mass, stiffness, **kw) -> FEModel:
        """Model with 6 DOF per node in node order."""
        nn = len(nodes_m)
        return cls(
            np.asarray(nodes_m, float),
            np.asarray(mass, float),
            np.asarray(stiffness, float),
            np.arange(6 * nn).reshape(nn, 6),
            **kw,
        )

    @classmethod
    def three_dof(cls, nodes_m, mass, stiffness, **kw) -> FEModel:
        """Model with 3 translational DOF per node (solid elements)."""
        nn = len(nodes_m)
        idx = -np.ones((nn, 6), dtype=int)
        idx[:, :3] = np.arange(3 * nn).reshape(nn, 3)
        return cls(
            np.asarray(nodes_m, float),
            np.asarray(mass, float),
            np.asarray(stiffness, float),
            idx,
            **kw,
        )

    @classmethod
    def from_rotor(cls, fe) -> FEModel:
        """Wrap a :class:`~.beam.RotorFEModel`."""
        return cls.six_dof(
            fe.nodes_m,
            fe.mass,
            fe.stiffness,
            lumped_mass_kg=fe.lumped_mass_kg,
            lumped_inertia_kg_m2=fe.lumped_inertia_kg_m2,
            geometric_stiffness=fe.geometric_stiffness,
            named_nodes=dict(fe.named_nodes),
        )

    @property
    def n_dof(self) -> int:
        return self.mass.shape[0]

    def lumped(self) -> tuple[np.ndarray, np.ndarray]:
        """Node masses (nn,) and rotary inertias (nn, 3)."""
        if self.lumped_mass_kg is not None and self.lumped_inertia_kg_m2 is not None:
            return self.lumped_mass_kg, self.lumped_inertia_kg_m2
        rows = self.mass.sum(axis=1)
        nn = len(self.nodes_m)
        m = np.zeros(nn)
        inert = np.zeros((nn, 3))
        for k in self.active_nodes():
            t = self.dof_index[k, :3]
            m[k] = rows[t].mean()
            r = self.dof_index[k, 3:]
            if np.all(r >= 0):
                inert[k] = np.diag(self.mass)[r]
        return m, inert

    def active_nodes(self) -> list[int]:
        """Nodes with translational DOFs (nodes tied into a centre point have none)."""
        return [k for k in range(len(self.nodes_m)) if np.all(self.dof_index[k, :3] >= 0)]

    def rigid_modes(self) -> np.ndarray:
        """(n, 6): unit translations and unit rotations about the body origin."""
        r = np.zeros((self.n_dof, 6))
        for k in self.active_nodes():
            c = self.nodes_m[k]
            t = self.dof_index[k, :3]
            r[t, :3] = np.eye(3)
            r[t, 3:] = skew(c).T
            rot = self.dof_index[k, 3:]
            if np.all(rot >= 0):
                r[rot, 3:] = np.eye(3)
        return r


@dataclass(frozen=True)
class CentrePoint:
    """A marker at ``position_m`` moving rigidly with the given nodes (paper §3.1, Fig. 3)."""

    name: str
    position_m: tuple[float, float, float]
    nodes: tuple[int, ...]


def tie_rigid(
    fe: FEModel, nodes: Sequence[int], centre_m: Sequence[float], name: str
) -> tuple[FEModel, np.ndarray]:
    """Tie ``nodes`` rigidly to a new 6-DOF centre node (rigid rim, paper §3.1).

    ``u_i = u_c + theta_c x (x_i - x_c)``, ``theta_i = theta_c``. Returns the reduced model
    (centre node appended, ``named_nodes[name]``) and the expansion ``T`` with
    ``u_full = T u_reduced``.
    """
    nodes = sorted(set(int(n) for n in nodes))
    c = np.asarray(centre_m, dtype=float)
    dep = sorted(int(d) for n in nodes for d in fe.dof_index[n] if d >= 0)
    keep = [d for d in range(fe.n_dof) if d not in set(dep)]
    n_red = len(keep) + 6
    t = np.zeros((fe.n_dof, n_red))
    t[keep, np.arange(len(keep))] = 1.0
    cc = len(keep)
    for n in nodes:
        d = fe.nodes_m[n] - c
        ti = fe.dof_index[n, :3]
        t[ti, cc : cc + 3] = np.eye(3)
        t[ti, cc + 3 : cc + 6] = skew(d).T
        ri = fe.dof_index[n, 3:]
        if np.all(ri >= 0):
            t[ri, cc + 3 : cc + 6] = np.eye(3)
    remap = -np.ones(fe.n_dof, dtype=int)
    remap[keep] = np.arange(len(keep))
    idx = np.where(fe.dof_index >= 0, remap[np.maximum(fe.dof_index, 0)], -1)
    idx = np.vstack([idx, cc + np.arange(6)])
    m_l, i_l = fe.lumped()
    m_new = np.append(m_l, 0.0)
    i_new = np.vstack([i_l, np.zeros(3)])
    for n in nodes:  # the tied nodes' lumped mass moves to the centre (parallel-axis rule)
        d = fe.nodes_m[n] - c
        m_new[-1] += m_l[n]
        i_new[-1] += i_l[n] + m_l[n] * (d @ d - d * d)
        m_new[n] = 0.0
        i_new[n] = 0.0
    named = dict(fe.named_nodes)
    named[name] = len(fe.nodes_m)
    kg = None
    if fe.geometric_stiffness is not None:

        def kg(u_red, _t=t, _f=fe.geometric_stiffness):
            return _t.T @ _f(_t @ u_red) @ _t

    red = FEModel(
        np.vstack([fe.nodes_m, c]),
        t.T @ fe.mass @ t,
        t.T @ fe.stiffness @ t,
        idx,
        m_new,
        i_new,
        kg,
        named,
    )
    return red, t


def free_modes(
    fe: FEModel, fixed_dofs: Sequence[int] = (), rigid_tol_hz: float = 1.0
) -> tuple[np.ndarray, np.ndarray, int]:
    """Eigen-frequencies [rad/s] and M-normalised modes (n, nm) with ``fixed_dofs`` clamped.

    Returns ``omega, shapes, n_rigid`` (rigid-body modes first).
    """
    free = np.setdiff1d(np.arange(fe.n_dof), np.asarray(fixed_dofs, dtype=int))
    lam, v = sla.eigh(fe.stiffness[np.ix_(free, free)], fe.mass[np.ix_(free, free)], driver="gvd")
    shapes = np.zeros((fe.n_dof, len(lam)))
    shapes[free] = v
    omega = np.sqrt(np.clip(lam, 0.0, None))
    return omega, shapes, int(np.sum(omega < 2 * np.pi * rigid_tol_hz))


def static_response(fe: FEModel, load: np.ndarray, fixed_dofs: Sequence[int] = ()) -> np.ndarray:
    """Static displacement; a free body is solved with inertia relief (rigid part removed)."""
    free = np.setdiff1d(np.arange(fe.n_dof), np.asarray(fixed_dofs, dtype=int))
    u = np.zeros(fe.n_dof)
    if len(free) < fe.n_dof:
        u[free] = np.linalg.solve(fe.stiffness[np.ix_(free, free)], load[free])
        return u
    r = fe.rigid_modes()
    mr = fe.mass @ r
    a = np.linalg.inv(r.T @ mr)
    p = load - mr @ (a @ (r.T @ load))
    k_reg = fe.stiffness + mr @ a @ mr.T * (
        np.abs(np.diag(fe.stiffness)).max() / np.abs(np.diag(fe.mass)).max()
    )
    u = np.linalg.solve(k_reg, p)
    return u - r @ (a @ (mr.T @ u))


def _polarise(fun: Callable[[np.ndarray], np.ndarray]) -> list[np.ndarray]:
    """Coefficients of a quadratic form f(w) in (wx^2, wy^2, wz^2, wx wy, wy wz, wx wz)."""
    e = np.eye(3)
    sq = [fun(e[a]) for a in range(3)]
    out = list(sq)
    for a, b in ((0, 1), (1, 2), (0, 2)):
        out.append(fun(e[a] + e[b]) - sq[a] - sq[b])
    return out


def marker_shapes(
    fe: FEModel, marker, shapes: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(origin (3,), Phi (3, nq), Psi (3, nq)) of a node index or :class:`CentrePoint`."""
    if isinstance(marker, CentrePoint):
        nodes, c = list(marker.nodes), np.asarray(marker.position_m, float)
    else:
        k = int(marker)
        c = fe.nodes_m[k]
        t = fe.dof_index[k, :3]
        r = fe.dof_index[k, 3:]
        if np.all(r >= 0):
            return c, shapes[t], shapes[r]
        d = np.linalg.norm(fe.nodes_m - c, axis=1)
        nodes = [k] + [int(j) for j in np.argsort(d)[1:9]]
    # least-squares rigid motion u_j = u_c + theta x (x_j - c) of the nodes
    # (nodes with rotational DOFs add theta_j = theta)
    rows, rhs = [], []
    for j in nodes:
        rows.append(np.hstack([np.eye(3), skew(fe.nodes_m[j] - c).T]))
        rhs.append(shapes[fe.dof_index[j, :3]])
        if np.all(fe.dof_index[j, 3:] >= 0):
            rows.append(np.hstack([np.zeros((3, 3)), np.eye(3)]))
            rhs.append(shapes[fe.dof_index[j, 3:]])
    a = np.vstack(rows)
    u = np.vstack(rhs)
    sol, *_ = np.linalg.lstsq(a, u, rcond=None)
    return c, sol[:3], sol[3:]


def shape_integrals(
    fe: FEModel,
    shapes: np.ndarray,
    markers: Sequence = (),
    names: Sequence[str] | None = None,
    damping_ratio: float = 0.0,
    geometric_stiffening: bool = True,
    fixed_dofs: Sequence[int] = (),
    marker_names: Sequence[str] | None = None,
    comment: str = "",
) -> SID:
    """Compute the SID of ``fe`` for the mode matrix ``shapes`` (n, nq).

    Parameters
    ----------
    fe : FEModel
        FE model in the body reference frame.
    shapes : ndarray (n, nq)
        Selected mode shapes (any normalisation).
    markers : sequence of int or CentrePoint
        Node indices or centre points written as SID node frames.
    names : sequence of str
        ``ielastq`` names of the modes.
    damping_ratio : float
        Modal damping ratio for ``D = 2 zeta sqrt(K_ii Me_ii)`` on the diagonal.
    geometric_stiffening : bool
        Add the centrifugal geometric stiffness to ``Oe.M1`` (needs ``fe.geometric_stiffness``).
    fixed_dofs : sequence of int
        Clamped DOFs (constrained modes), for the static stiffening solutions.
    """
    t = np.asarray(shapes, dtype=float)
    if t.ndim != 2 or t.shape[0] != fe.n_dof or t.shape[1] < 1:
        raise InputError(f"preprocessor: mode matrix must be ({fe.n_dof}, nq), got {t.shape}")
    nq = t.shape[1]
    m_fe = fe.mass
    r = fe.rigid_modes()
    mrt = m_fe @ r
    mass = float(np.trace(r[:, :3].T @ mrt[:, :3]) / 3.0)
    md = unskew(r[:, 3:].T @ mrt[:, :3])
    j0 = r[:, 3:].T @ mrt[:, 3:]
    j0 = 0.5 * (j0 + j0.T)
    mt = m_fe @ t
    ct = mt.T @ r[:, :3]
    cr = mt.T @ r[:, 3:]
    me = t.T @ mt
    me = 0.5 * (me + me.T)
    kk = t.T @ fe.stiffness @ t
    kk = 0.5 * (kk + kk.T)
    dd = np.diag(2.0 * damping_ratio * np.sqrt(np.clip(np.diag(kk) * np.diag(me), 0, None)))
    m_l, i_l = fe.lumped()
    nn = len(fe.nodes_m)
    act = fe.active_nodes()
    phis, psis, inert = {}, {}, {}
    for k in act:
        ti = fe.dof_index[k, :3]
        ri = fe.dof_index[k, 3:]
        phis[k] = t[ti]
        psis[k] = t[ri] if np.all(ri >= 0) else np.zeros((3, nq))
        inert[k] = np.diag(i_l[k])
    j1 = np.zeros((3, 3, nq))
    cr1 = np.zeros((nq, 3, nq))
    gr = np.zeros((3, 3 * nq))
    ge = np.zeros((nq, 3 * nq))
    for k in act:
        mk, ck, ph, ps, ik = m_l[k], skew(fe.nodes_m[k]), phis[k], psis[k], inert[k]
        for j in range(nq):
            pj, sj = skew(ph[:, j]), skew(ps[:, j])
            rot = sj @ ik - ik @ sj
            j1[:, :, j] += -mk * (ck @ pj + pj @ ck) + rot
            cr1[:, :, j] += (mk * pj @ ph + rot @ ps).T
            g_rot = rot - skew(ik @ ps[:, j])
            gr[:, 3 * j : 3 * j + 3] += -2.0 * mk * ck @ pj + g_rot
            ge[:, 3 * j : 3 * j + 3] += -2.0 * mk * ph.T @ pj + ps.T @ g_rot

    def oe0(w):
        ww = skew(w) @ skew(w)
        return sum(
            m_l[k] * phis[k].T @ (ww @ fe.nodes_m[k]) + psis[k].T @ (skew(w) @ inert[k] @ w)
            for k in act
        )

    def oe1(w):
        wt = skew(w)
        return sum(
            m_l[k] * phis[k].T @ (wt @ wt) @ phis[k]
            + psis[k].T @ (wt @ inert[k] @ wt - wt @ skew(inert[k] @ w)) @ psis[k]
            for k in act
        )

    oe_m0 = np.column_stack(_polarise(oe0))
    oe_m1 = np.stack(_polarise(oe1), axis=1)
    if geometric_stiffening and fe.geometric_stiffness is not None:

        def load(w):  # d'Alembert centrifugal load of the lumped masses and inertias
            f = np.zeros(fe.n_dof)
            for k in act:
                f[fe.dof_index[k, :3]] -= m_l[k] * skew(w) @ skew(w) @ fe.nodes_m[k]
                ri = fe.dof_index[k, 3:]
                if np.all(ri >= 0):
                    f[ri] -= skew(w) @ inert[k] @ w
            return f

        for c, f in enumerate(_polarise(load)):
            if np.any(f):
                u = static_response(fe, f, fixed_dofs)
                oe_m1[:, c, :] += t.T @ fe.geometric_stiffness(u) @ t
    terms = {
        "mdCM": Taylor("mdCM", md.reshape(3, 1), ct.T.reshape(3, 1, nq).copy()),
        "J": Taylor("J", j0, 0.5 * (j1 + np.swapaxes(j1, 0, 1)), STRUCT_SYMMETRIC),
        "Ct": Taylor("Ct", ct, np.zeros((nq, 3, nq))),
        "Cr": Taylor("Cr", cr, cr1),
        "Me": Taylor("Me", me, None, STRUCT_SYMMETRIC),
        "Gr": Taylor("Gr", gr),
        "Ge": Taylor("Ge", ge),
        "Oe": Taylor("Oe", oe_m0, oe_m1),
        "ksigma": Taylor("ksigma", np.zeros((nq, 1)), np.zeros((nq, 1, nq))),
        "K": Taylor("K", kk, None, STRUCT_SYMMETRIC),
        "D": Taylor("D", dd, None, STRUCT_FULL),
    }
    nodes = []
    inv_named = {v: k for k, v in fe.named_nodes.items()}
    for i, mk in enumerate(markers):
        c, ph, ps = marker_shapes(fe, mk, t)
        if marker_names is not None:
            name = marker_names[i]
        elif isinstance(mk, CentrePoint):
            name = mk.name
        else:
            name = inv_named.get(int(mk), "")
        node_id = (nn + i + 1) if isinstance(mk, CentrePoint) else int(mk) + 1
        ap1 = np.stack([skew(ps[:, j]) for j in range(nq)], axis=2)
        nodes.append(
            SIDNode(
                node_id,
                Taylor("origin", c.reshape(3, 1), ph.reshape(3, 1, nq)),
                Taylor("phi", ph.copy()),
                Taylor("psi", ps.copy()),
                Taylor("AP", np.eye(3), ap1),
                None,
                name,
            )
        )
    if names is None:
        names = [f"Eigen Mode {j + 1:4d}" for j in range(nq)]
    sid = SID(mass, list(names), nodes, terms, comment)
    validate_sid(sid, "preprocessor")
    return sid


def select_rotor_modes(modal, selection="paper", fmax_hz: float = 300.0) -> list:
    """Standstill modes of a :class:`~.modes.ModalResult` by selection.

    ``selection``: ``"paper"`` (the paper's 7 modes, §3.2), ``"all"`` (every elastic mode up
    to ``fmax_hz``), or a sequence of 1-based elastic mode numbers (int) and/or labels
    (str, matched at the start, e.g. ``"1st symmetric bending"`` selects both planes).
    """
    from railmbs.plugins.bodies_flexible.modes import PAPER_MODE_SET

    elastic = modal.elastic()
    if isinstance(selection, str) and selection == "paper":
        chosen = [m for m in elastic if (m.kind, m.symmetry, m.order) in PAPER_MODE_SET]
    elif isinstance(selection, str) and selection == "all":
        chosen = [m for m in elastic if m.frequency_hz <= fmax_hz]
    else:
        chosen = []
        for item in selection:
            if isinstance(item, (int, np.integer)) or (isinstance(item, str) and item.isdigit()):
                i = int(item)
                if not 1 <= i <= len(elastic):
                    raise InputError(f"mode selection: number {i} outside 1..{len(elastic)}")
                hit = [elastic[i - 1]]
            else:
                hit = [m for m in elastic if m.label.startswith(str(item))]
                if not hit:
                    raise InputError(
                        f"mode selection: no mode labelled {item!r}; e.g. {elastic[0].label!r}"
                    )
            chosen += [m for m in hit if m not in chosen]
        chosen.sort(key=lambda m: m.frequency_hz)
    if not chosen:
        raise InputError(f"mode selection {selection!r} selects no mode")
    return chosen


def rotor_to_sid(
    fe,
    selection="paper",
    fmax_hz: float = 300.0,
    markers=None,
    supported: bool = False,
    damping_ratio: float = 0.0,
    geometric_stiffening: bool = True,
) -> SID:
    """SID of a beam-level rotor (:class:`~.beam.RotorFEModel`) for the selected modes.

    Default markers: every named node (wheel-rim centre points, hubs, brake discs, journals,
    centre, axle ends). Mode names carry the frequency and the classification label.
    """
    from railmbs.plugins.bodies_flexible.modes import modal_analysis

    modal = modal_analysis(fe, supported=supported)
    chosen = select_rotor_modes(modal, selection, fmax_hz)
    elastic = modal.elastic()
    shapes = np.column_stack([m.shape for m in chosen])
    names = [
        f"Eigen Mode {elastic.index(m) + 1:4d} : {m.frequency_hz:12.6f} Hz {m.label}"
        for m in chosen
    ]
    gen = FEModel.from_rotor(fe)
    if supported:
        gen.stiffness = fe.stiffness + fe.support_stiffness()
    if markers is None:
        by_node: dict[int, str] = {}
        for name, node in sorted(fe.named_nodes.items(), key=lambda p: p[1]):
            if node not in by_node or name.endswith("_rim"):
                by_node[node] = name
        markers, mnames = list(by_node), list(by_node.values())
    else:
        idx = []
        for mk in markers:
            if isinstance(mk, str):
                if mk not in fe.named_nodes:
                    raise InputError(
                        f"SID export: unknown marker {mk!r}; choose from "
                        f"{', '.join(sorted(fe.named_nodes))}"
                    )
                idx.append(fe.named_nodes[mk])
            else:
                idx.append(int(mk))
        mnames = [m if isinstance(m, str) else "" for m in markers]
        markers = idx
    sid = shape_integrals(
        gen,
        shapes,
        markers,
        names,
        damping_ratio,
        geometric_stiffening,
        marker_names=mnames,
        comment=f"railmbs beam model '{fe.name}'",
    )
    sid.frequencies_hz = np.array([m.frequency_hz for m in chosen])
    return sid
