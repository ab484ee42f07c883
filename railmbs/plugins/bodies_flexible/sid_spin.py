"""Modes and whirl of a spinning flexible body described by its SID (floating frame).

In the reference frame spinning with ``Omega`` about the body x axis the elastic equations of
the SID reduce to (``omega = Omega e_x``, no rigid-body motion)::

    Me q'' + Omega Ge_x q' + (K + Omega^2 Oe1_xx) q = 0,

``Ge_x = Ge[:, 0::3]`` and ``Oe1_xx = Oe.M1[:, 0, :]`` (centrifugal softening, rotary-inertia
terms and geometric stiffening). A mode whirling with rotating-frame frequency ``f_r`` and
sense ``s = +-1`` (from the node orbits) is seen at ``s f_r + Omega/2pi`` in the inertial
frame; its sign gives the inertial whirl sense. Mode kind and symmetry are read from the
``ielastq`` names written by :func:`~.fembs.rotor_to_sid` (``unknown`` otherwise).
"""

from __future__ import annotations

import re

import numpy as np
import scipy.linalg as sla

from railmbs.plugins.bodies_flexible.sid import SID
from railmbs.plugins.bodies_flexible.whirl import circularise_eigenvectors, whirl_value

_KINDS = ("torsion", "bending", "umbrella", "axial")


def parse_mode_name(name: str) -> dict:
    """Kind, symmetry, plane and order from an ``ielastq`` name (``unknown`` if absent)."""
    low = name.lower()
    kind = next((k for k in _KINDS if k in low), "unknown")
    sym = "anti-metric" if "anti-metric" in low else "symmetric" if "symmetric" in low else "none"
    plane = "xz" if "vertical" in low else "xy" if "horizontal" in low else "none"
    m = re.search(r"(\d+)(st|nd|rd|th)\s", low)
    return {"kind": kind, "symmetry": sym, "plane": plane, "order": int(m[1]) if m else 0}


def sid_orbit(sid: SID):
    """Orbit function of a modal-coordinate vector of ``sid`` (see :mod:`.whirl`).

    Pairs (y, z) of the node translations and of the node rotations, unit weights.
    """
    phi = sid.node_phi  # (nn, 3, nq)
    psi = sid.node_psi
    ones = np.ones(phi.shape[0])

    def orbit(eta: np.ndarray):
        out = []
        for arr in (phi, psi):
            x = arr @ eta  # (nn, 3) complex
            out.append((x[:, 1], x[:, 2], ones))
        return out

    return orbit


def _whirl_sign(sid: SID, eta: np.ndarray) -> float:
    return whirl_value(sid_orbit(sid), eta)


def sid_spinning_modes(sid: SID, speed_rad_s: float) -> list[dict]:
    """Modes of the spinning SID body; frequencies [Hz] in the inertial frame."""
    nq = sid.nq
    info = [parse_mode_name(n) for n in sid.ielastq]
    if speed_rad_s == 0.0:
        lam, v = sla.eigh(sid.k, sid.me)
        out = []
        for j in range(nq):
            i = int(np.argmax(np.abs(v[:, j]) * np.sqrt(np.diag(sid.me))))
            out.append(
                {
                    "frequency_hz": float(np.sqrt(max(lam[j], 0.0)) / (2 * np.pi)),
                    **info[i],
                    "whirl": "none",
                    "shape": v[:, j].astype(complex),
                }
            )
        return out
    ge_x = sid.ge[:, 0::3]
    k_eff = sid.k + speed_rad_s**2 * sid.oe1[:, 0, :]
    minv = np.linalg.inv(sid.me)
    a = np.block([[np.zeros((nq, nq)), np.eye(nq)], [-minv @ k_eff, -speed_rad_s * minv @ ge_x]])
    lam, z = np.linalg.eig(a)
    # repeated eigenvalues: classify their forward/backward combinations (see .whirl)
    z = circularise_eigenvectors(a, lam, z, sid_orbit(sid), nq)
    out = []
    f_spin = speed_rad_s / (2 * np.pi)
    for j in np.argsort(lam.imag):
        if lam[j].imag <= 1e-9:
            continue
        eta = z[:nq, j]
        i = int(np.argmax(np.abs(eta) * np.sqrt(np.diag(sid.me))))
        f_rot = lam[j].imag / (2 * np.pi)
        w = _whirl_sign(sid, eta)
        s = 1.0 if w > 0.3 else -1.0 if w < -0.3 else 0.0
        if s == 0.0 or info[i]["kind"] in ("torsion", "umbrella", "axial"):
            f_in, whirl = f_rot, "none"
        else:
            f_signed = s * f_rot + f_spin
            f_in, whirl = abs(f_signed), ("forward" if f_signed > 0 else "backward")
        out.append({"frequency_hz": float(f_in), **info[i], "whirl": whirl, "shape": eta})
    out.sort(key=lambda m: m["frequency_hz"])
    return out
