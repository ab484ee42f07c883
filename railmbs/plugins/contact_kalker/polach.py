"""Polach's method for wheel-rail creep forces.

O. Polach, "A fast wheel-rail forces calculation computer code", Vehicle System Dynamics
Suppl. 33 (1999) 728-739, with the extension for large creepages of O. Polach, "Creep forces in
simulations of traction vehicles running on adhesion limit", Wear 258 (2005) 992-1000.

With ``s = sqrt(xi^2 + eta^2)``, the spin-corrected creepage ``s_C = sqrt(xi^2 + eta_C^2)``
(``eta_C = eta + phi a`` if that exceeds ``|eta|``, else ``eta``) and the Kalker-weighted
coefficient ``C_jj = sqrt((C11 xi/s)^2 + (C22 eta/s)^2)``::

    eps = G pi a b C_jj s_C / (4 Q mu)
    F   = -(2 Q mu / pi) (kA eps / (1 + (kA eps)^2) + arctan(kS eps))
    Fx  = F xi / s_C,   Fy = F eta / s_C + F_yS phi / s_C

and the spin part (Polach 1999, eqs. 21-24), with ``k = 1 + 6.3 (1 - exp(-a/b))``::

    eps_M = 8 G b sqrt(ab) C23 s_C / (3 Q mu k)
    delta = (eps_M^2 - 1) / (eps_M^2 + 1)
    K_M   = |eps_M| (delta^3/3 - delta^2/2 + 1/6) - sqrt((1 - delta^2)^3) / 3      (<= 0)
    F_yS  = (9/16) a Q mu K_M k

Signs follow this plugin's convention (forces on the wheel oppose creepage), so that the
small-creepage limits are Kalker's ``-G ab C11 xi``, ``-G ab C22 eta`` and
``-G (ab)^(3/2) C23 phi``. The friction coefficient may fall with the slip velocity
``w = V s_C`` as ``mu = mu0 ((1 - A) exp(-B w) + A)`` (Polach 2005); the defaults
``kA = kS = A = 1, B = 0`` give Polach 1999. The resultant is limited to ``mu Q`` (the spin
part can otherwise push it slightly above). Polach's method gives no spin moment (``Mz = 0``).
The frictional power is the rate of work of the creep part, ``-V (Fx xi + F eta^2 / s_C)``
(>= 0); like the antisymmetric ``C23`` coupling of the linear theory, the spin-induced lateral
force is counted as non-working.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from numba import njit

from railmbs.core.errors import InputError
from railmbs.rail.contracts import TangentialContactModel
from railmbs.rail.kalker import kalker_c_nb

from .tangential import creep_power_w, validate_tangential_inputs


@njit(cache=True)
def polach_kernel(
    a_m: float,
    b_m: float,
    xi: float,
    eta: float,
    phi: float,
    normal_force_n: float,
    mu0: float,
    shear_modulus_pa: float,
    poisson: float,
    speed_m_s: float,
    k_a: float,
    k_s: float,
    friction_a: float,
    friction_b_s_m: float,
) -> tuple[float, float, float, float]:
    """Polach's creep forces, compiled: ``(fx_n, fy_n, mz_n_m, frictional_power_w)``."""
    q = normal_force_n
    if not (q > 0.0):
        return 0.0, 0.0, 0.0, 0.0
    g = shear_modulus_pa
    c11, c22, c23 = kalker_c_nb(a_m / b_m, poisson)
    eta_c = eta + phi * a_m
    if abs(eta_c) <= abs(eta):
        eta_c = eta
    s_c = math.sqrt(xi * xi + eta_c * eta_c)
    if s_c == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    mu = mu0 * ((1.0 - friction_a) * math.exp(-friction_b_s_m * speed_m_s * s_c) + friction_a)
    s = math.sqrt(xi * xi + eta * eta)
    fx = 0.0
    fyc = 0.0
    if s > 0.0:
        cjj = math.sqrt((c11 * xi / s) ** 2 + (c22 * eta / s) ** 2)
        eps = g * math.pi * a_m * b_m * cjj * s_c / (4.0 * q * mu)
        ka = k_a * eps
        f = -(2.0 * q * mu / math.pi) * (ka / (1.0 + ka * ka) + math.atan(k_s * eps))
        fx = f * xi / s_c
        fyc = f * eta / s_c
    fys = 0.0
    if phi != 0.0:
        k = 1.0 + 6.3 * (1.0 - math.exp(-a_m / b_m))
        eps_m = 8.0 * g * b_m * math.sqrt(a_m * b_m) * c23 * s_c / (3.0 * q * mu * k)
        e2 = eps_m * eps_m
        delta = (e2 - 1.0) / (e2 + 1.0)
        km = (
            abs(eps_m) * (delta**3 / 3.0 - delta * delta / 2.0 + 1.0 / 6.0)
            - math.sqrt(max(0.0, 1.0 - delta * delta) ** 3) / 3.0
        )
        fys = (9.0 / 16.0) * a_m * q * mu * km * k * phi / s_c
    fy = fyc + fys
    ft = math.sqrt(fx * fx + fy * fy)
    if ft > mu * q:
        scale = mu * q / ft
        fx *= scale
        fy *= scale
        fyc *= scale
    power = -speed_m_s * (fx * xi + fyc * eta)
    return fx, fy, 0.0, power


@njit(cache=True)
def polach_contact_kernel(
    a_m, b_m, xi, eta, phi, normal_force_n, mu, shear_modulus_pa, poisson, speed_m_s, par
):
    """:func:`polach_kernel` under the compiled tangential-model contract
    (:class:`railmbs.rail.contracts.TangentialContactModel`): ``par = [k_a, k_s, friction_a,
    friction_b_s_m]`` (:meth:`Polach.parameters`); slip-area share 0 (not computed)."""
    fx, fy, mz, pw = polach_kernel(
        a_m, b_m, xi, eta, phi, normal_force_n, mu, shear_modulus_pa, poisson, speed_m_s,
        par[0], par[1], par[2], par[3],
    )  # fmt: skip
    return fx, fy, mz, pw, 0.0


class Polach(TangentialContactModel):
    """Polach's creep-force method (Polach 1999, 2005) as a tangential contact model.

    Parameters
    ----------
    k_a, k_s : float
        Reduction factors in the areas of adhesion and slip (Polach 2005), ``0 < k_s <= k_a
        <= 1``; 1 (default) for Polach 1999.
    friction_a : float
        Ratio of the friction coefficient at infinite slip velocity to ``mu`` (default 1).
    friction_b_s_m : float
        Exponential friction decrease rate B [s/m] (default 0: constant friction).
    """

    name: ClassVar[str] = "polach"
    saturating: ClassVar[bool] = True
    provides_spin_moment: ClassVar[bool] = False
    kernel = polach_contact_kernel

    def __init__(
        self,
        k_a: float = 1.0,
        k_s: float = 1.0,
        friction_a: float = 1.0,
        friction_b_s_m: float = 0.0,
    ):
        for field, value in (("k_a", k_a), ("k_s", k_s), ("friction_a", friction_a)):
            if not (math.isfinite(value) and 0.0 < value <= 1.0):
                raise InputError(f"polach: field '{field}' must be in (0, 1], got {value!r}")
        if not (math.isfinite(friction_b_s_m) and friction_b_s_m >= 0.0):
            raise InputError(f"polach: field 'friction_b_s_m' must be >= 0, got {friction_b_s_m!r}")
        self.k_a = float(k_a)
        self.k_s = float(k_s)
        self.friction_a = float(friction_a)
        self.friction_b_s_m = float(friction_b_s_m)

    def parameters(self) -> np.ndarray:
        """``[k_a, k_s, friction_a, friction_b_s_m]`` for :func:`polach_contact_kernel`."""
        return np.array([self.k_a, self.k_s, self.friction_a, self.friction_b_s_m])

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
        """Creep forces on the wheel [N] (``mz_n_m`` = 0) and frictional power [W]."""
        a, b, xi_, eta_, phi, fn, mu_, g, nu, v = validate_tangential_inputs(
            "polach", a_m, b_m, xi, eta, phi_per_m,
            normal_force_n, mu, shear_modulus_pa, poisson, speed_m_s,
        )  # fmt: skip
        fx, fy, mz, pw = polach_kernel(
            a,
            b,
            xi_,
            eta_,
            phi,
            fn,
            mu_,
            g,
            nu,
            v,
            self.k_a,
            self.k_s,
            self.friction_a,
            self.friction_b_s_m,
        )
        return {
            "fx_n": fx,
            "fy_n": fy,
            "mz_n_m": mz,
            "frictional_power_w": pw,
            "creep_power_w": creep_power_w(fx, fy, mz, xi, eta, phi_per_m, speed_m_s),
            "slip_area_share": float("nan"),
        }
