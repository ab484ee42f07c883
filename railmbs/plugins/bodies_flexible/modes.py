"""Modal analysis of a beam-level rotor and automatic mode classification.

Classification from the mode shapes (M-normalised real modes at standstill):

* rigid-body modes: natural frequency below ``rigid_tol_hz``; on supports, modes whose
  strain energy sits mostly in the support springs are ``suspension`` modes;
* kind: kinetic-energy fractions of the DOF groups axial (ux), torsion (rx) and bending
  (uy, rz / uz, ry); an axial mode whose strain energy sits mostly in the web springs
  (rim moving axially relative to the hub) is an ``umbrella`` mode (paper §3.2);
* bending plane: ``xy`` (horizontal) or ``xz`` (vertical, z up in the wheelset frame);
  degenerate pairs are rotated within their subspace into the two planes;
* symmetry about the rotor mid-plane x = x_mid: the mirror map ``u_x(-x) = -u_x(x)``,
  ``u_y, u_z`` even, rotations ``r_x`` even, ``r_y, r_z`` odd (axial-vector rule); the
  M-weighted correlation of a mode with its mirror image is +1 (symmetric) or -1
  (anti-metric).

Spinning rotor: ``M q'' + Omega G q' + K q = 0`` in the inertial frame, solved in the basis of
the standstill modes (modal truncation at ``basis_hz``); whirl from the orbit sense of the
node translations and rotations (forward = same sense as the spin about +x).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from railmbs.plugins.bodies_flexible.beam.beam import NDOF, RotorFEModel
from railmbs.plugins.bodies_flexible.whirl import circularise_eigenvectors, whirl_label, whirl_value

#: The paper's mode selection (§3.2), the preprocessor's ``selection="paper"``: (kind,
#: symmetry, order) of the free-free rotor modes kept; bending ones are pairs (7 modes).
PAPER_MODE_SET = (
    ("torsion", "anti-metric", 1),
    ("bending", "symmetric", 1),
    ("bending", "anti-metric", 1),
    ("bending", "symmetric", 2),
)

_ORD = {1: "1st", 2: "2nd", 3: "3rd"}
_PLANE_NAME = {"xz": "vertical", "xy": "horizontal"}


def ordinal(n: int) -> str:
    """'1st', '2nd', '3rd', '4th', ..."""
    return _ORD.get(n, f"{n}th")


@dataclass
class Mode:
    """One mode: frequency [Hz], classification and (real or complex) shape."""

    frequency_hz: float
    kind: str  #: rigid, torsion, bending, umbrella, axial
    symmetry: str  #: symmetric, anti-metric, none
    plane: str  #: xy, xz, mixed or none
    whirl: str  #: forward, backward or none
    label: str
    order: int  #: ordinal within (kind, symmetry)
    shape: np.ndarray
    cluster: int = -1  #: index of the standstill cluster (degenerate group)

    def as_dict(self) -> dict:
        return {
            "frequency_hz": float(self.frequency_hz),
            "kind": self.kind,
            "symmetry": self.symmetry,
            "whirl": self.whirl,
            "label": self.label,
            "plane": self.plane,
        }


@dataclass
class ModalResult:
    """Standstill modes of a rotor FE model (all modes, rigid ones included)."""

    fe: RotorFEModel
    stiffness: np.ndarray  #: stiffness used (incl. supports)
    omega_rad_s: np.ndarray
    shapes: np.ndarray  #: (n, nmodes) M-normalised
    modes: list[Mode]
    clusters: list[list[int]]

    def elastic(self, fmax_hz: float | None = None) -> list[Mode]:
        return [
            m
            for m in self.modes
            if m.kind != "rigid" and (fmax_hz is None or m.frequency_hz <= fmax_hz)
        ]


def _dof_selector(n: int, comps: tuple[int, ...]) -> np.ndarray:
    sel = np.zeros(n, dtype=bool)
    for c in comps:
        sel[c::NDOF] = True
    return sel


def mirror_operator(fe: RotorFEModel, tol_m: float = 1e-7) -> np.ndarray | None:
    """Permutation-with-signs vector pair (index, sign) of the mid-plane mirror, or None."""
    x = fe.nodes_m[:, 0]
    axle = np.array([r == "axle" for r in fe.role])
    xa = x[axle]
    xmid = 0.5 * (xa.min() + xa.max())
    perm = np.empty(len(x), dtype=int)
    for i in range(len(x)):
        target = 2 * xmid - x[i]
        cand = [j for j in range(len(x)) if fe.role[j] == fe.role[i] and abs(x[j] - target) < tol_m]
        if len(cand) != 1:
            return None
        perm[i] = cand[0]
    signs = np.array([-1.0, 1.0, 1.0, 1.0, -1.0, -1.0])
    idx = (NDOF * perm[:, None] + np.arange(NDOF)[None, :]).ravel()
    return np.stack([idx, np.tile(signs, len(x))])


def apply_mirror(op: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Mirror image of DOF vectors ``v`` (n,) or (n, k)."""
    idx = op[0].astype(int)
    sg = op[1]
    out = np.empty_like(v)
    if v.ndim == 1:
        out[idx] = sg * v
    else:
        out[idx, :] = sg[:, None] * v
    return out


def _web_axial_energy(fe: RotorFEModel, phi: np.ndarray) -> float:
    e = 0.0
    for hub, rim, k6 in fe.web_springs:
        d = phi[NDOF * rim : NDOF * rim + NDOF] - phi[NDOF * hub : NDOF * hub + NDOF]
        e += 0.5 * k6[0] * d[0] ** 2
    return e


def classify_shape(
    fe: RotorFEModel,
    k_total: np.ndarray,
    phi: np.ndarray,
    omega: float,
    mirror: np.ndarray | None,
    supports: np.ndarray | None = None,
) -> tuple[str, str, str]:
    """(kind, symmetry, plane) of one real M-normalised mode shape.

    ``supports`` (support stiffness matrix) marks modes whose strain energy sits mostly in
    the support springs as ``suspension`` modes.
    """
    n = len(phi)
    mphi = fe.mass @ phi
    norm = float(phi @ mphi)
    frac = {}
    for name, comps in (("axial", (0,)), ("torsion", (3,)), ("y", (1, 5)), ("z", (2, 4))):
        sel = _dof_selector(n, comps)
        frac[name] = float(phi[sel] @ mphi[sel]) / norm
    bend = frac["y"] + frac["z"]
    kind = max(
        (("axial", frac["axial"]), ("torsion", frac["torsion"]), ("bending", bend)),
        key=lambda p: p[1],
    )[0]
    u_total = 0.5 * float(phi @ k_total @ phi)
    if kind == "axial" and omega > 0:
        if _web_axial_energy(fe, phi) > 0.5 * u_total:
            kind = "umbrella"
    if supports is not None and omega > 0:
        u_sup = 0.5 * float(phi @ supports @ phi)
        if u_sup > 0.5 * u_total:  # rigid-body motion on the suspension springs
            kind = "suspension"
    plane = "none"
    if kind in ("bending", "suspension") and bend > 0.5:
        plane = "xy" if frac["y"] > 0.9 * bend else "xz" if frac["z"] > 0.9 * bend else "mixed"
    symmetry = "none"
    if mirror is not None:
        s = float(apply_mirror(mirror, phi) @ mphi) / norm
        symmetry = "symmetric" if s > 0.9 else "anti-metric" if s < -0.9 else "none"
    return kind, symmetry, plane


def _clusters(freq: np.ndarray, rel_tol: float, abs_tol_hz: float) -> list[list[int]]:
    groups: list[list[int]] = []
    for i, f in enumerate(freq):
        if groups and abs(f - freq[groups[-1][-1]]) <= rel_tol * max(f, 1e-30) + abs_tol_hz:
            groups[-1].append(i)
        else:
            groups.append([i])
    return groups


def label_for(
    kind: str, symmetry: str, order: int, plane: str = "none", whirl: str = "none"
) -> str:
    """Human label, e.g. '1st symmetric bending (vertical)' or '1st anti-metric torsion'."""
    if kind == "rigid":
        return "rigid-body mode"
    sym = "" if symmetry == "none" else f"{symmetry} "
    text = f"{ordinal(order)} {sym}{kind}"
    if whirl in ("forward", "backward"):
        text += f" {whirl}"
    elif plane in _PLANE_NAME:
        text += f" ({_PLANE_NAME[plane]})"
    return text


def modal_analysis(
    fe: RotorFEModel,
    supported: bool = False,
    rigid_tol_hz: float = 1.0,
) -> ModalResult:
    """Real modes at standstill, classified and labelled.

    Parameters
    ----------
    fe : RotorFEModel
        Assembled model.
    supported : bool
        Add the support springs of the model (free-free otherwise).
    rigid_tol_hz : float
        Modes below this frequency [Hz] count as rigid-body modes (also when supported: a
        support without axial or torsional springs leaves those motions free).
    """
    k_sup = fe.support_stiffness() if supported else None
    k = fe.stiffness + (k_sup if supported else 0.0)
    lam, vec = sla.eigh(k, fe.mass, driver="gvd")
    omega = np.sqrt(np.clip(lam, 0.0, None))
    freq = omega / (2 * np.pi)
    clusters = _clusters(freq, 1e-6, 1e-4)
    ysel = _dof_selector(len(lam), (1, 5))
    my = fe.mass * ysel[:, None] * ysel[None, :]
    for c in clusters:
        if len(c) > 1 and freq[c[0]] >= rigid_tol_hz:
            vc = vec[:, c]
            _, rot = np.linalg.eigh(vc.T @ my @ vc)
            vec[:, c] = vc @ rot
    mirror = mirror_operator(fe)
    modes: list[Mode] = []
    counters: dict[tuple[str, str, str], int] = {}
    for ci, c in enumerate(clusters):
        for i in c:
            if freq[i] < rigid_tol_hz:
                modes.append(
                    Mode(
                        freq[i],
                        "rigid",
                        "none",
                        "none",
                        "none",
                        "rigid-body mode",
                        0,
                        vec[:, i],
                        ci,
                    )
                )
                continue
            kind, sym, plane = classify_shape(fe, k, vec[:, i], omega[i], mirror, k_sup)
            key = (kind, sym, plane if kind == "bending" else "none")
            counters[key] = counters.get(key, 0) + 1
            order = counters[key]
            modes.append(
                Mode(
                    freq[i],
                    kind,
                    sym,
                    plane,
                    "none",
                    label_for(kind, sym, order, plane),
                    order,
                    vec[:, i],
                    ci,
                )
            )
    return ModalResult(fe, k, omega, vec, modes, clusters)


def beam_orbit(fe: RotorFEModel):
    """Orbit function of a beam-model displacement vector (see :mod:`.whirl`).

    Pairs (uy, uz) weighted by the lumped masses [kg] and (ry, rz) by the lumped diametral
    inertias [kg m^2].
    """
    m = fe.lumped_mass_kg
    i_d = fe.lumped_inertia_kg_m2[:, 1]

    def orbit(x: np.ndarray):
        return ((x[1::NDOF], x[2::NDOF], m), (x[4::NDOF], x[5::NDOF], i_d))

    return orbit


def whirl_measure(fe: RotorFEModel, x: np.ndarray) -> float:
    """Signed orbit measure in [-1, 1] of a complex shape (+1 pure forward whirl).

    Sum over nodes of ``2 Im(a conj(b))`` for the pairs (uy, uz) and (ry, rz), weighted by
    the lumped masses / diametral inertias, over the sum of ``|a|^2 + |b|^2``.
    """
    return whirl_value(beam_orbit(fe), x)


@dataclass
class SpinBasis:
    """Reduced modal basis for spinning analyses (standstill modes up to ``basis_hz``)."""

    modal: ModalResult
    vectors: np.ndarray  #: (n, r)
    omega2: np.ndarray  #: (r,)
    gyro_r: np.ndarray  #: (r, r) V^T G V
    cluster_of: np.ndarray  #: standstill cluster index per basis vector


def spin_basis(modal: ModalResult, basis_hz: float = 4000.0) -> SpinBasis:
    """Truncated basis of standstill modes (all below ``basis_hz``, at least 30)."""
    freq = modal.omega_rad_s / (2 * np.pi)
    r = max(int(np.searchsorted(freq, basis_hz)), min(30, len(freq)))
    v = modal.shapes[:, :r]
    cl = np.empty(r, dtype=int)
    for ci, c in enumerate(modal.clusters):
        for i in c:
            if i < r:
                cl[i] = ci
    return SpinBasis(modal, v, modal.omega_rad_s[:r] ** 2, v.T @ modal.fe.gyro @ v, cl)


def spinning_modes(
    basis: SpinBasis, speed_rad_s: float, fmax_hz: float | None = None
) -> list[Mode]:
    """Complex modes of the spinning rotor at ``speed_rad_s``, frequencies in the inertial frame.

    Each mode is attributed to the standstill cluster onto which its shape projects most and
    inherits that cluster's kind, symmetry and order; the whirl sense comes from the shape.
    """
    r = len(basis.omega2)
    a = np.zeros((2 * r, 2 * r))
    a[:r, r:] = np.eye(r)
    a[r:, :r] = -np.diag(basis.omega2)
    a[r:, r:] = -speed_rad_s * basis.gyro_r
    lam, z = np.linalg.eig(a)
    keep = lam.imag > -1e-9
    lam, z = lam[keep], z[:, keep]
    if speed_rad_s != 0.0:
        # a repeated eigenvalue (a pair that does not split) has no preferred basis: rotate it
        # to its forward/backward combinations before classifying (see .whirl)
        orbit = beam_orbit(basis.modal.fe)
        vecs = basis.vectors

        def orbit_eta(eta: np.ndarray):
            return orbit(vecs @ eta)

        z = circularise_eigenvectors(a, lam, z, orbit_eta, r)
    z = z[:r]
    order = np.argsort(lam.imag)
    modal = basis.modal
    fe = modal.fe
    out = []
    for j in order:
        f = lam[j].imag / (2 * np.pi)
        if fmax_hz is not None and f > fmax_hz:
            continue
        eta = z[:, j]
        w = np.abs(eta) ** 2
        cl_weight = np.bincount(basis.cluster_of, weights=w, minlength=len(modal.clusters))
        ci = int(np.argmax(cl_weight))
        ref = modal.modes[modal.clusters[ci][0]]
        phys = basis.vectors @ eta
        whirl = "none"
        if ref.kind in ("bending", "rigid", "suspension") and speed_rad_s != 0.0:
            whirl = whirl_label(whirl_measure(fe, phys))
        if ref.kind == "rigid" and f < 1.0:
            whirl = "none"
        label = label_for(ref.kind, ref.symmetry, ref.order, "none", whirl)
        if ref.kind in ("bending", "suspension") and whirl == "none":
            label = label_for(ref.kind, ref.symmetry, ref.order, ref.plane)
        out.append(
            Mode(
                f,
                ref.kind,
                ref.symmetry,
                "none" if whirl != "none" else ref.plane,
                whirl,
                label,
                ref.order,
                eta,
                ci,
            )
        )
    return out
