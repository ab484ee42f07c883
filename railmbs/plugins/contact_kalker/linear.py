"""Kalker's linear theory of rolling contact (no saturation).

Forces on the wheel for small creepages (Kalker 1967, *On the rolling contact of two elastic
bodies in the presence of dry friction*, thesis, Delft; coefficients from Kalker 1990,
Table E.3)::

    Fx = -G a b C11 xi
    Fy = -G a b C22 eta - G (a b)^(3/2) C23 phi

The spin moment needs C33, which the shipped table does not contain. ``Mz`` is therefore the
linear limit of Kalker's simplified theory with the FASTSIM flexibilities (Kalker 1982), i.e.
the exact small-creepage limit of the ``fastsim`` model::

    Mz = (pi/4) a^3 b eta / L2 - 8 a^2 b^3 phi / (15 L3)

The frictional power reported is the rate of work of the creep forces
``-V (Fx xi + Fy eta + Mz phi) >= 0`` (a positive-definite quadratic form of the creepages).
Sign conventions: :mod:`railmbs.plugins.contact_kalker.tangential`.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from numba import njit

from railmbs.rail.contracts import TangentialContactModel
from railmbs.rail.kalker import kalker_c_nb

from .tangential import validate_tangential_inputs


@njit(cache=True)
def linear_kernel(
    a_m: float,
    b_m: float,
    xi: float,
    eta: float,
    phi: float,
    normal_force_n: float,
    shear_modulus_pa: float,
    poisson: float,
    speed_m_s: float,
) -> tuple[float, float, float, float]:
    """Kalker's linear theory, compiled: ``(fx_n, fy_n, mz_n_m, frictional_power_w)``.

    Zero normal force (lifted wheel) gives zero forces.
    """
    if not (normal_force_n > 0.0):
        return 0.0, 0.0, 0.0, 0.0
    g = shear_modulus_pa
    c11, c22, c23 = kalker_c_nb(a_m / b_m, poisson)
    ab = a_m * b_m
    fx = -g * ab * c11 * xi
    fy = -g * ab * c22 * eta - g * ab * math.sqrt(ab) * c23 * phi
    # simplified-theory moment with L2 = 8a/(3 C22 G), L3 = pi a sqrt(a/b)/(4 C23 G)
    l2 = 8.0 * a_m / (3.0 * c22 * g)
    l3 = math.pi * a_m * math.sqrt(a_m / b_m) / (4.0 * c23 * g)
    mz = 0.25 * math.pi * a_m**3 * b_m * eta / l2 - 8.0 * a_m**2 * b_m**3 * phi / (15.0 * l3)
    power = -speed_m_s * (fx * xi + fy * eta + mz * phi)
    return fx, fy, mz, power


@njit(cache=True)
def linear_contact_kernel(
    a_m, b_m, xi, eta, phi, normal_force_n, mu, shear_modulus_pa, poisson, speed_m_s, par
):
    """:func:`linear_kernel` under the compiled tangential-model contract
    (:class:`railmbs.rail.contracts.TangentialContactModel`; no parameters, ``mu`` unused,
    slip-area share 0)."""
    fx, fy, mz, pw = linear_kernel(
        a_m, b_m, xi, eta, phi, normal_force_n, shear_modulus_pa, poisson, speed_m_s
    )
    return fx, fy, mz, pw, 0.0


class LinearKalker(TangentialContactModel):
    """Kalker's linear creep-force law (Kalker 1967, 1990) as a tangential contact model."""

    name: ClassVar[str] = "linear"
    saturating: ClassVar[bool] = False
    provides_spin_moment: ClassVar[bool] = True
    kernel = linear_contact_kernel

    def parameters(self) -> np.ndarray:
        """No parameters (an empty array)."""
        return np.zeros(0)

    def solve(
        self,
        a_m: float,
        b_m: float,
        xi: float,
        eta: float,
        phi_per_m: float,
        normal_force_n: float,
        mu: float,
        shear_modulus_pa: float,
        poisson: float,
        speed_m_s: float,
    ) -> dict[str, float]:
        """Creep forces on the wheel [N], spin moment [N m], frictional power [W].

        ``mu`` is checked but does not enter (no saturation). ``slip_area_share`` is 0.
        """
        a, b, xi_, eta_, phi, fn, _mu, g, nu, v = validate_tangential_inputs(
            "linear", a_m, b_m, xi, eta, phi_per_m,
            normal_force_n, mu, shear_modulus_pa, poisson, speed_m_s,
        )  # fmt: skip
        fx, fy, mz, pw = linear_kernel(a, b, xi_, eta_, phi, fn, g, nu, v)
        return {
            "fx_n": fx,
            "fy_n": fy,
            "mz_n_m": mz,
            "frictional_power_w": pw,
            "creep_power_w": pw,
            "slip_area_share": 0.0,
        }
