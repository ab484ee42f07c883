"""Modes of a revolved solid model and their automatic classification.

The beam-level rules of :mod:`.modes` carried over to 3 DOF solid nodes:

* circumferential harmonic ``n`` from a discrete Fourier transform of the cylindrical
  displacement components ``(u_x, u_r, u_theta)`` around every node ring (a revolved mesh is
  cyclically symmetric, so every mode belongs to one harmonic; Thomas, Int. J. Numer. Meth.
  Eng. 14 (1979) 81): ``n = 0`` torsion (``u_theta`` dominant) or axial, ``n = 1``
  bending, ``n >= 2`` diametral modes of wheels or discs (``n`` nodal diameters);
* an ``n = 0`` axial mode whose strain energy lies mostly in the wheel webs is an
  *umbrella* mode (paper §3.2), as in the beam model;
* bending plane ``xy``/``xz`` from the kinetic energy of ``u_y``/``u_z``; degenerate pairs
  rotated within their subspace into the planes;
* symmetry about ``x = 0``: mirror ``u_x(-x) = -u_x(x)``, ``u_y, u_z`` even.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from railmbs.plugins.bodies_flexible.modes import Mode, label_for


@dataclass
class SolidModalResult:
    """Standstill modes of a solid model (rigid ones included), classified."""

    omega_rad_s: np.ndarray
    shapes: np.ndarray  #: (n, nmodes) M-normalised, in the DOFs of the solved model
    modes: list[Mode]
    harmonic: list[int]

    def elastic(self, fmax_hz: float | None = None) -> list[Mode]:
        return [
            m
            for m in self.modes
            if m.kind != "rigid" and (fmax_hz is None or m.frequency_hz <= fmax_hz)
        ]


class RingTransform:
    """Node rings of a revolved mesh for the harmonic decomposition and the mirror map."""

    def __init__(self, nodes_m: np.ndarray, weights: np.ndarray, tol_m: float = 1e-7):
        self.nodes = nodes_m
        self.w = weights
        x, y, z = nodes_m.T
        r = np.hypot(y, z)
        self.theta = np.arctan2(z, y)
        self.axis = r < tol_m
        key = np.round(np.column_stack([x, r]) / tol_m).astype(np.int64)
        _, self.ring = np.unique(key, axis=0, return_inverse=True)
        self.ring = self.ring.ravel()
        self.ring_size = np.bincount(self.ring)
        mk = np.round(np.column_stack([-x, y, z]) / tol_m).astype(np.int64)
        k0 = np.round(nodes_m / tol_m).astype(np.int64)
        lookup = {tuple(v): i for i, v in enumerate(k0)}
        perm = np.array([lookup.get(tuple(v), -1) for v in mk])
        self.mirror = perm if np.all(perm >= 0) else None

    def harmonic_energy(self, u: np.ndarray, nmax: int = 8) -> np.ndarray:
        """Weighted squared amplitude per harmonic ``0..nmax`` (rows) of u (3 nn,)."""
        ux, uy, uz = u[0::3], u[1::3], u[2::3]
        c, s = np.cos(self.theta), np.sin(self.theta)
        ur, ut = uy * c + uz * s, -uy * s + uz * c
        out = np.zeros(nmax + 1)
        ring = ~self.axis
        nr = self.ring.max() + 1
        for n in range(nmax + 1):
            e = np.exp(-1j * n * self.theta[ring])
            tot = 0.0
            for comp in (ux, ur, ut):
                amp = np.bincount(self.ring[ring], comp[ring] * e.real, nr) + 1j * np.bincount(
                    self.ring[ring], comp[ring] * e.imag, nr
                )
                size = np.maximum(self.ring_size, 1)
                wring = np.bincount(self.ring[ring], self.w[ring], nr) / size
                fac = 1.0 if n == 0 else 2.0
                tot += float(np.sum(wring * fac * np.abs(amp) ** 2 / size))
            out[n] = tot
        # axis nodes carry n = 0 (u_x) and n = 1 (u_y, u_z)
        wa = self.w[self.axis]
        out[0] += float(np.sum(wa * ux[self.axis] ** 2))
        out[1] += float(np.sum(wa * (uy[self.axis] ** 2 + uz[self.axis] ** 2)))
        return out

    def torsion_share(self, u: np.ndarray) -> float:
        """Share of u_theta in the n = 0 ring averages (weighted)."""
        ux, uy, uz = u[0::3], u[1::3], u[2::3]
        c, s = np.cos(self.theta), np.sin(self.theta)
        comps = (ux, uy * c + uz * s, -uy * s + uz * c)
        nr = self.ring.max() + 1
        size = np.maximum(self.ring_size, 1)
        wring = np.bincount(self.ring, self.w, nr) / size
        e = [float(np.sum(wring * np.bincount(self.ring, v, nr) ** 2 / size)) for v in comps]
        return e[2] / max(sum(e), 1e-300)

    def mirror_vector(self, u: np.ndarray) -> np.ndarray | None:
        if self.mirror is None:
            return None
        v = u.reshape(-1, 3)
        out = np.empty_like(v)
        out[self.mirror] = v * np.array([-1.0, 1.0, 1.0])
        return out.ravel()


def _clusters(freq: np.ndarray, rel_tol: float = 1e-4) -> list[list[int]]:
    groups: list[list[int]] = []
    for i, f in enumerate(freq):
        if groups and abs(f - freq[groups[-1][-1]]) <= rel_tol * max(f, 1.0):
            groups[-1].append(i)
        else:
            groups.append([i])
    return groups


def classify_solid_modes(
    omega: np.ndarray,
    shapes: np.ndarray,
    nodes_m: np.ndarray,
    mass: sp.spmatrix,
    stiffness: sp.spmatrix,
    weights: np.ndarray,
    web_stiffness: sp.spmatrix | None = None,
    expand: sp.spmatrix | None = None,
    rigid_tol_hz: float = 1.0,
) -> SolidModalResult:
    """Classify M-normalised modes of a revolved solid model.

    ``shapes`` live in the solved model's DOFs; ``expand`` (sparse, optional) maps them to
    the 3-DOF nodes of ``nodes_m`` (e.g. a rim tie); ``mass``, ``stiffness`` and
    ``web_stiffness`` are matrices of the full (expanded) model; ``weights`` node masses.
    """
    freq = omega / (2 * np.pi)
    rt = RingTransform(nodes_m, weights)
    # harmonics n and N - n alias on a ring of N nodes: resolve up to N / 2
    nmax = int(min(8, rt.ring_size[rt.ring_size > 1].min() // 2))
    full = shapes if expand is None else expand @ shapes
    ysel = np.zeros(full.shape[0])
    ysel[1::3] = 1.0
    clusters = _clusters(freq)
    for c in clusters:
        if len(c) > 1 and freq[c[0]] >= rigid_tol_hz:
            vc = full[:, c]
            gram = vc.T @ (ysel[:, None] * (mass @ vc))
            _, rot = np.linalg.eigh(0.5 * (gram + gram.T))
            full[:, c] = vc @ rot
            shapes[:, c] = shapes[:, c] @ rot
    modes: list[Mode] = []
    harmonics: list[int] = []
    counters: dict[tuple, tuple[int, int]] = {}
    for ci, c in enumerate(clusters):
        for i in c:
            phi = full[:, i]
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
                        shapes[:, i],
                        ci,
                    )
                )
                harmonics.append(-1)
                continue
            he = rt.harmonic_energy(phi, nmax)
            n = int(np.argmax(he))
            mphi = mass @ phi
            norm = float(phi @ mphi)
            plane = "none"
            if n == 0:
                kind = "torsion" if rt.torsion_share(phi) > 0.5 else "axial"
                if kind == "axial" and web_stiffness is not None:
                    u_web = float(phi @ (web_stiffness @ phi))
                    if u_web > 0.5 * float(phi @ (stiffness @ phi)):
                        kind = "umbrella"
            elif n == 1:
                kind = "bending"
                ey = float(phi[1::3] @ mphi[1::3])
                ez = float(phi[2::3] @ mphi[2::3])
                bend = ey + ez
                plane = "xy" if ey > 0.9 * bend else "xz" if ez > 0.9 * bend else "mixed"
            else:
                kind = "diametral"
            sym = "none"
            mv = rt.mirror_vector(phi)
            if mv is not None:
                s = float(mv @ mphi) / norm
                sym = "symmetric" if s > 0.9 else "anti-metric" if s < -0.9 else "none"
            key = (kind, sym, plane if kind == "bending" else "none", n if n >= 2 else 0)
            prev = counters.get(key)
            if prev is not None and prev[1] == ci:  # other member of a degenerate pair
                order = prev[0]
            else:
                order = 1 if prev is None else prev[0] + 1
            counters[key] = (order, ci)
            label = label_for(kind, sym, order, plane)
            if kind == "diametral":
                label += f" (n={n})"
            modes.append(Mode(freq[i], kind, sym, plane, "none", label, order, shapes[:, i], ci))
            harmonics.append(n)
    return SolidModalResult(omega, shapes, modes, harmonics)
