"""Wheel web as an annular plate between a rigid hub and a rigid rim.

The web of a monobloc wheel connects the hub (radius ``b``) with the rim (radius ``a``). Seen
from the rim as a rigid body, the web acts as a set of springs:

* axial ("umbrella") stiffness: axisymmetric Kirchhoff bending of an annular plate clamped at
  both edges, the outer edge displaced axially by ``delta`` (Timoshenko & Woinowsky-Krieger,
  Theory of Plates and Shells, 2nd ed. 1959, §18 eqs. (90)-(93); Roark's Formulas for Stress
  and Strain, 7th ed., Table 11.2 case 2l gives the same boundary-value problem),
* tilting (bending) stiffness: the unsymmetrical n = 1 solution ``w = f(r) cos(theta)``,
  ``f = C1 r + C2 r^3 + C3/r + C4 r ln r`` (Timoshenko & Woinowsky-Krieger §31, eq. (187)),
  outer edge rotated rigidly by ``beta`` about a diameter,
* torsional stiffness: in-plane shear of the annulus, ``k = 4 pi G t / (1/b^2 - 1/a^2)``
  (equilibrium ``tau = T / (2 pi r^2 t)``, Timoshenko & Goodier, Theory of Elasticity, §32),
* radial stiffness: lower bound ``2 pi G t / ln(a/b)`` (anti-plane shear analogue; the true
  plane-stress value is larger, the in-plane web modes stay far above 300 Hz either way).

The plate stiffnesses are computed from the strain energy of the exact solution,
``k = 2 U / delta^2``, integrated by Gauss quadrature.
"""

from __future__ import annotations

import numpy as np

from railmbs.core.errors import InputError

_GX, _GW = np.polynomial.legendre.leggauss(48)


def plate_rigidity(e_pa: float, poisson: float, thickness_m: float) -> float:
    """Flexural rigidity D = E t^3 / (12 (1 - nu^2)) [N m]."""
    return e_pa * thickness_m**3 / (12.0 * (1.0 - poisson**2))


def _check(inner_radius_m: float, outer_radius_m: float, thickness_m: float) -> None:
    if not (0.0 < inner_radius_m < outer_radius_m) or not thickness_m > 0.0:
        raise InputError(
            f"web: need 0 < inner_radius_m < outer_radius_m and thickness_m > 0, got "
            f"{inner_radius_m!r}, {outer_radius_m!r}, {thickness_m!r}"
        )


def _quad(b: float, a: float) -> tuple[np.ndarray, np.ndarray]:
    r = 0.5 * (a - b) * _GX + 0.5 * (a + b)
    return r, 0.5 * (a - b) * _GW


def annular_plate_axial_stiffness(
    inner_radius_m: float, outer_radius_m: float, thickness_m: float, e_pa: float, poisson: float
) -> float:
    """Axial stiffness [N/m] of an annular plate clamped at both edges (rigid hub and rim)."""
    _check(inner_radius_m, outer_radius_m, thickness_m)
    b, a = inner_radius_m, outer_radius_m
    d = plate_rigidity(e_pa, poisson, thickness_m)

    def row(r: float) -> tuple[list[float], list[float]]:
        w = [1.0, r * r, np.log(r), r * r * np.log(r)]
        dw = [0.0, 2 * r, 1.0 / r, 2 * r * np.log(r) + r]
        return w, dw

    wb, dwb = row(b)
    wa, dwa = row(a)
    c = np.linalg.solve(np.array([wb, dwb, wa, dwa]), np.array([0.0, 0.0, 1.0, 0.0]))
    r, w = _quad(b, a)
    lr = np.log(r)
    d1 = 2 * c[1] * r + c[2] / r + c[3] * (2 * r * lr + r)
    d2 = 2 * c[1] - c[2] / r**2 + c[3] * (2 * lr + 3.0)
    dens = (d2 + d1 / r) ** 2 - 2 * (1 - poisson) * d2 * d1 / r
    energy = d * np.pi * np.sum(w * dens * r)
    return 2.0 * energy


def annular_plate_tilt_stiffness(
    inner_radius_m: float, outer_radius_m: float, thickness_m: float, e_pa: float, poisson: float
) -> float:
    """Tilting stiffness [N m/rad] of the rim (rigid, rotated about a diameter) on the web."""
    _check(inner_radius_m, outer_radius_m, thickness_m)
    b, a = inner_radius_m, outer_radius_m
    d = plate_rigidity(e_pa, poisson, thickness_m)

    def row(r: float) -> tuple[list[float], list[float]]:
        f = [r, r**3, 1.0 / r, r * np.log(r)]
        df = [1.0, 3 * r * r, -1.0 / r**2, np.log(r) + 1.0]
        return f, df

    fb, dfb = row(b)
    fa, dfa = row(a)
    c = np.linalg.solve(np.array([fb, dfb, fa, dfa]), np.array([0.0, 0.0, a, 1.0]))
    r, w = _quad(b, a)
    f = c[0] * r + c[1] * r**3 + c[2] / r + c[3] * r * np.log(r)
    d1 = c[0] + 3 * c[1] * r * r - c[2] / r**2 + c[3] * (np.log(r) + 1.0)
    d2 = 6 * c[1] * r + 2 * c[2] / r**3 + c[3] / r
    g = d1 / r - f / r**2
    dens = (d2 + g) ** 2 - 2 * (1 - poisson) * (d2 * g - g * g)
    energy = 0.5 * d * np.pi * np.sum(w * dens * r)
    return 2.0 * energy


def annular_plate_torsional_stiffness(
    inner_radius_m: float, outer_radius_m: float, thickness_m: float, shear_modulus_pa: float
) -> float:
    """In-plane torsional stiffness [N m/rad] of the annulus (rim turning about the axle)."""
    _check(inner_radius_m, outer_radius_m, thickness_m)
    b, a = inner_radius_m, outer_radius_m
    return 4.0 * np.pi * shear_modulus_pa * thickness_m / (1.0 / b**2 - 1.0 / a**2)


def annular_plate_radial_stiffness(
    inner_radius_m: float, outer_radius_m: float, thickness_m: float, shear_modulus_pa: float
) -> float:
    """Lower-bound in-plane translational stiffness [N/m] of the rim relative to the hub."""
    _check(inner_radius_m, outer_radius_m, thickness_m)
    return 2.0 * np.pi * shear_modulus_pa * thickness_m / np.log(outer_radius_m / inner_radius_m)
