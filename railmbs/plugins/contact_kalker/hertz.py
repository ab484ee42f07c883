"""Hertz normal contact of two elastic bodies with an elliptic contact patch.

Given the curvature sums ``A`` (in the rolling direction x) and ``B`` (lateral, y) of the gap
``h = A x^2 + B y^2`` and either the normal force or the penetration (approach), the contact
ellipse semi-axes ``a`` (along x) and ``b`` (along y), the approach and the maximum pressure follow
from Hertz's theory in the elliptic-integral formulation (Johnson, *Contact Mechanics*, 1985,
§4.2, eqs. 4.39-4.41; Hertz 1882). With ``e^2 = 1 - (minor/major)^2`` and the complete elliptic
integrals ``K(e)``, ``E(e)``::

    A_major / A_minor = (1 - e^2) (K - E) / (E - (1 - e^2) K)        (shape, load independent)
    major^3 = 3 P (K - E) / (2 pi E* A_major e^2)                   (size)
    delta   = 3 P K / (2 pi E* major)                               (approach)
    p0      = 3 P / (2 pi a b)                                      (maximum pressure)

where ``A_major`` is the smaller curvature sum (it belongs to the direction of the major axis)
and ``1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2``. The integrals are evaluated through Carlson's
symmetric forms ``R_F`` and ``R_D`` (Carlson, Numer. Algorithms 10, 1995), which stay accurate
for ``e -> 0`` because ``(K - E)/e^2 = R_D(0, 1 - e^2, 1)/3``. The compiled kernels here are the
hot path; :func:`semi_axis_ratio_scipy` is an independent route through
:mod:`scipy.special` (``ellipk``/``ellipkm1``, ``ellipe``) used for checking.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from railmbs.core.deep_stack import call_with_deep_stack
from railmbs.core.errors import InputError

#: Default elastic constants of wheel and rail steel: E = 210 GPa, nu = 0.28 (values commonly
#: used for wheel/rail contact, e.g. Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*,
#: CRC 2006, ch. 4; they give G = E / (2 (1 + nu)) = 82 GPa).
STEEL_E_PA = 2.1e11
STEEL_POISSON = 0.28

# ---------------------------------------------------------------------------------------------
# Carlson's symmetric elliptic integrals (duplication algorithm, Carlson 1995; tolerances as in
# Press et al., Numerical Recipes, 3rd ed., §6.12, giving about 1e-16 relative error).
# ---------------------------------------------------------------------------------------------


@njit(cache=True)
def carlson_rf(x: float, y: float, z: float) -> float:
    """Carlson's R_F(x, y, z) for x, y, z >= 0 (at most one zero)."""
    errtol = 0.0025
    xt, yt, zt = x, y, z
    ave = (xt + yt + zt) / 3.0
    delx = dely = delz = 1.0
    for _ in range(100):
        sx, sy, sz = math.sqrt(xt), math.sqrt(yt), math.sqrt(zt)
        alamb = sx * (sy + sz) + sy * sz
        xt = 0.25 * (xt + alamb)
        yt = 0.25 * (yt + alamb)
        zt = 0.25 * (zt + alamb)
        ave = (xt + yt + zt) / 3.0
        delx = (ave - xt) / ave
        dely = (ave - yt) / ave
        delz = (ave - zt) / ave
        if max(abs(delx), abs(dely), abs(delz)) <= errtol:
            break
    e2 = delx * dely - delz * delz
    e3 = delx * dely * delz
    return (1.0 + (e2 / 24.0 - 0.1 - 3.0 / 44.0 * e3) * e2 + e3 / 14.0) / math.sqrt(ave)


@njit(cache=True)
def carlson_rd(x: float, y: float, z: float) -> float:
    """Carlson's R_D(x, y, z) for x, y >= 0 (at most one zero), z > 0."""
    errtol = 0.0015
    c1, c2, c3, c4 = 3.0 / 14.0, 1.0 / 6.0, 9.0 / 22.0, 3.0 / 26.0
    c5, c6 = 0.25 * c3, 1.5 * c4
    xt, yt, zt = x, y, z
    total = 0.0
    fac = 1.0
    ave = 0.2 * (xt + yt + 3.0 * zt)
    delx = dely = delz = 1.0
    for _ in range(100):
        sx, sy, sz = math.sqrt(xt), math.sqrt(yt), math.sqrt(zt)
        alamb = sx * (sy + sz) + sy * sz
        total += fac / (sz * (zt + alamb))
        fac *= 0.25
        xt = 0.25 * (xt + alamb)
        yt = 0.25 * (yt + alamb)
        zt = 0.25 * (zt + alamb)
        ave = 0.2 * (xt + yt + 3.0 * zt)
        delx = (ave - xt) / ave
        dely = (ave - yt) / ave
        delz = (ave - zt) / ave
        if max(abs(delx), abs(dely), abs(delz)) <= errtol:
            break
    ea = delx * dely
    eb = delz * delz
    ec = ea - eb
    ed = ea - 6.0 * eb
    ee = ed + ec + ec
    series = (
        1.0
        + ed * (-c1 + c5 * ed - c6 * delz * ee)
        + delz * (c2 * ee + delz * (-c3 * ec + delz * c4 * ea))
    )
    return 3.0 * total + fac * series / (ave * math.sqrt(ave))


@njit(cache=True)
def elliptic_kd(m: float) -> tuple[float, float]:
    """Complete elliptic integral K(m) and D(m) = (K - E)/m of parameter m = e^2 in [0, 1)."""
    q = 1.0 - m
    return carlson_rf(0.0, q, 1.0), carlson_rd(0.0, q, 1.0) / 3.0


@njit(cache=True)
def elliptic_ke(m: float) -> tuple[float, float]:
    """Complete elliptic integrals K(m), E(m) of parameter m = e^2 in [0, 1)."""
    k, d = elliptic_kd(m)
    return k, k - m * d


@njit(cache=True)
def _shape_ratio(g: float) -> float:
    """Curvature-sum ratio A_major/A_minor for the axis ratio g = minor/major in (0, 1]."""
    m = 1.0 - g * g
    k, d = elliptic_kd(m)
    return g * g * d / (k - d)


@njit(cache=True)
def axis_ratio_from_curvature_ratio(r: float) -> float:
    """Axis ratio g = minor/major of the Hertz ellipse for r = min(A, B) / max(A, B) in (0, 1].

    Solves the shape equation ``ln ratio(g) = ln r`` by a secant iteration on ``u = ln g``; the
    function is smooth and monotone with slope between 1.5 (g -> 1) and 2 (g -> 0).
    """
    if r >= 1.0:
        return 1.0
    if r < 1e-12:
        r = 1e-12
    lr = math.log(r)
    u0 = lr / 1.5
    f0 = math.log(_shape_ratio(math.exp(u0))) - lr
    u1 = lr / 1.7
    for _ in range(60):
        f1 = math.log(_shape_ratio(math.exp(u1))) - lr
        if f1 == 0.0 or f1 == f0:
            break
        u2 = u1 - f1 * (u1 - u0) / (f1 - f0)
        if u2 > 0.0:
            u2 = 0.5 * u1
        u0, f0 = u1, f1
        if abs(u2 - u1) < 1e-14 * (1.0 + abs(u1)):
            u1 = u2
            break
        u1 = u2
    return math.exp(u1)


@njit(cache=True)
def hertz_kernel(
    a_curv: float, b_curv: float, value: float, from_penetration: bool, e_star: float
) -> tuple[float, float, float, float, float]:
    """Hertz contact from curvature sums [1/m], compiled.

    Parameters
    ----------
    a_curv, b_curv : float
        Curvature sums A (rolling direction x) and B (lateral y) [1/m], both > 0.
    value : float
        Normal force [N] (``from_penetration`` false) or penetration [m] (true).
    from_penetration : bool
        Interpret ``value`` as penetration.
    e_star : float
        Effective modulus E* [Pa].

    Returns
    -------
    tuple
        ``(a_m, b_m, penetration_m, normal_force_n, pmax_pa)``; all zero for ``value <= 0``,
        all NaN for non-positive curvature sums.
    """
    return _hertz(a_curv, b_curv, value, from_penetration, e_star, False)


# ---------------------------------------------------------------------------------------------
# Tabulated shape functions for the hot path
# ---------------------------------------------------------------------------------------------

#: The shape of the Hertz ellipse depends on the curvature ratio r = A_major/A_minor only:
#: ln g, ln K and ln D (g = minor/major, K and D = (K - E)/e^2 at m = 1 - g^2) are tabulated
#: over u = ln r in [TABLE_U0, 0] with step 1/TABLE_PER_UNIT and read by four-point (cubic)
#: Lagrange interpolation: relative error below 1e-10 (test_contact_hertz.py), ~30 ns instead
#: of the ~2 us of the secant solve. Outside the table (r < 6e-6) the solve is used.
TABLE_U0 = -12.0
TABLE_PER_UNIT = 256
_TABLE_N = int(-TABLE_U0 * TABLE_PER_UNIT) + 1


@njit(cache=True)
def _shape_table(u0: float, h: float, n: int) -> np.ndarray:
    """Rows (ln g, ln K, ln D) at u = u0 + j h, j = 0 .. n - 1 (the last at u = 0)."""
    out = np.empty((n, 3))
    for j in range(n):
        u = min(u0 + j * h, 0.0)
        g = axis_ratio_from_curvature_ratio(math.exp(u))
        k, d = elliptic_kd(1.0 - g * g)
        out[j, 0] = math.log(g)
        out[j, 1] = math.log(k)
        out[j, 2] = math.log(d)
    return out


_SHAPE_TABLE = call_with_deep_stack(_shape_table, TABLE_U0, 1.0 / TABLE_PER_UNIT, _TABLE_N)


@njit(cache=True, inline="always")
def _shape_lookup(r: float) -> tuple[float, float, float]:
    """(g, K, D) for the curvature ratio r in (0, 1]: table, or the secant solve below it."""
    x = (math.log(r) - TABLE_U0) * TABLE_PER_UNIT
    if not x >= 0.0:
        g = axis_ratio_from_curvature_ratio(r)
        k, d = elliptic_kd(1.0 - g * g)
        return g, k, d
    i = min(max(int(x) - 1, 0), _TABLE_N - 4)  # stencil: nodes i .. i + 3
    t = x - i
    w0 = -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0
    w1 = t * (t - 2.0) * (t - 3.0) / 2.0
    w2 = -t * (t - 1.0) * (t - 3.0) / 2.0
    w3 = t * (t - 1.0) * (t - 2.0) / 6.0
    tab = _SHAPE_TABLE
    lg = w0 * tab[i, 0] + w1 * tab[i + 1, 0] + w2 * tab[i + 2, 0] + w3 * tab[i + 3, 0]
    lk = w0 * tab[i, 1] + w1 * tab[i + 1, 1] + w2 * tab[i + 2, 1] + w3 * tab[i + 3, 1]
    ld = w0 * tab[i, 2] + w1 * tab[i + 1, 2] + w2 * tab[i + 2, 2] + w3 * tab[i + 3, 2]
    return math.exp(lg), math.exp(lk), math.exp(ld)


@njit(cache=True)
def hertz_tabulated_kernel(
    a_curv: float, b_curv: float, value: float, from_penetration: bool, e_star: float
) -> tuple[float, float, float, float, float]:
    """:func:`hertz_kernel` with the ellipse shape from the table (the contact element's hot
    path); same arguments and results, relative difference below 1e-10."""
    return _hertz(a_curv, b_curv, value, from_penetration, e_star, True)


@njit(cache=True)
def _hertz(a_curv, b_curv, value, from_penetration, e_star, tabulated):
    """Both Hertz kernels: the shape from the table (``tabulated``) or the secant solve."""
    if not (a_curv > 0.0 and b_curv > 0.0 and e_star > 0.0):
        nan = math.nan
        return nan, nan, nan, nan, nan
    if not value > 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    if a_curv <= b_curv:
        a_major, r = a_curv, a_curv / b_curv
    else:
        a_major, r = b_curv, b_curv / a_curv
    if tabulated:
        g, k, d = _shape_lookup(r)
    else:
        g = axis_ratio_from_curvature_ratio(r)
        k, d = elliptic_kd(1.0 - g * g)
    if from_penetration:
        delta = value
        force = (2.0 * math.pi * e_star / 3.0) * (delta / k) ** 1.5 * math.sqrt(d / a_major)
    else:
        force = value
    major = (3.0 * force * d / (2.0 * math.pi * e_star * a_major)) ** (1.0 / 3.0)
    minor = major * g
    if not from_penetration:
        delta = 3.0 * force * k / (2.0 * math.pi * e_star * major)
    p0 = 3.0 * force / (2.0 * math.pi * major * minor)
    if a_curv <= b_curv:
        return major, minor, delta, force, p0
    return minor, major, delta, force, p0


# ---------------------------------------------------------------------------------------------
# Python API
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ElasticMaterials:
    """Elastic constants of the two bodies in contact (default: steel on steel).

    Attributes
    ----------
    e1_pa, e2_pa : float
        Young's moduli [Pa] of body 1 (wheel) and body 2 (rail).
    nu1, nu2 : float
        Poisson ratios [-], in [0, 0.5).
    """

    e1_pa: float = STEEL_E_PA
    nu1: float = STEEL_POISSON
    e2_pa: float = STEEL_E_PA
    nu2: float = STEEL_POISSON

    def __post_init__(self) -> None:
        for field, value in (("e1_pa", self.e1_pa), ("e2_pa", self.e2_pa)):
            if not (np.isfinite(value) and value > 0):
                raise InputError(f"contact materials: field '{field}' must be > 0, got {value!r}")
        for field, value in (("nu1", self.nu1), ("nu2", self.nu2)):
            if not (np.isfinite(value) and 0.0 <= value < 0.5):
                raise InputError(
                    f"contact materials: field '{field}' must be in [0, 0.5), got {value!r}"
                )

    @property
    def effective_modulus_pa(self) -> float:
        """E* with 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 [Pa] (Johnson 1985, eq. 4.22)."""
        return 1.0 / ((1.0 - self.nu1**2) / self.e1_pa + (1.0 - self.nu2**2) / self.e2_pa)

    @property
    def shear_modulus_pa(self) -> float:
        """Combined shear modulus G with 2/G = 1/G1 + 1/G2 [Pa] (Kalker 1990, §1.6)."""
        g1 = self.e1_pa / (2.0 * (1.0 + self.nu1))
        g2 = self.e2_pa / (2.0 * (1.0 + self.nu2))
        return 2.0 / (1.0 / g1 + 1.0 / g2)

    @property
    def poisson(self) -> float:
        """Combined Poisson ratio nu with nu/G = (nu1/G1 + nu2/G2)/2 (Kalker 1990, §1.6)."""
        g1 = self.e1_pa / (2.0 * (1.0 + self.nu1))
        g2 = self.e2_pa / (2.0 * (1.0 + self.nu2))
        return self.shear_modulus_pa * 0.5 * (self.nu1 / g1 + self.nu2 / g2)


@dataclass(frozen=True)
class HertzResult:
    """Result of a Hertz contact (SI units): semi-axes ``a_m`` (rolling direction), ``b_m``
    (lateral), ``penetration_m`` (approach), ``normal_force_n`` and ``pmax_pa``."""

    a_m: float
    b_m: float
    penetration_m: float
    normal_force_n: float
    pmax_pa: float

    @property
    def area_m2(self) -> float:
        """Contact area pi a b [m^2]."""
        return math.pi * self.a_m * self.b_m


def curvature_sums(
    wheel_rx_per_m: float, wheel_ry_per_m: float, rail_rx_per_m: float, rail_ry_per_m: float
) -> tuple[float, float]:
    """Curvature sums A, B [1/m] from principal curvatures of both bodies (Johnson 1985, §4.2).

    Curvatures are positive for convex surfaces, in the rolling direction (x) and laterally (y);
    the principal directions of both bodies are assumed aligned. ``A = (k1x + k2x)/2``,
    ``B = (k1y + k2y)/2``.
    """
    return 0.5 * (wheel_rx_per_m + rail_rx_per_m), 0.5 * (wheel_ry_per_m + rail_ry_per_m)


def _check_inputs(item: str, a_curv: float, b_curv: float) -> None:
    for field, value in (("curvature_sum_a_per_m", a_curv), ("curvature_sum_b_per_m", b_curv)):
        if not (np.isfinite(value) and value > 0):
            raise InputError(f"{item}: field '{field}' must be finite and > 0, got {value!r}")


def hertz_from_load(
    a_curv_per_m: float,
    b_curv_per_m: float,
    normal_force_n: float,
    materials: ElasticMaterials | None = None,
) -> HertzResult:
    """Hertz contact for a given normal force.

    Parameters
    ----------
    a_curv_per_m, b_curv_per_m : float
        Curvature sums A (rolling direction) and B (lateral) [1/m].
    normal_force_n : float
        Normal force [N] (>= 0; zero gives a zero patch).
    materials : ElasticMaterials, optional
        Elastic constants; default steel on steel.
    """
    _check_inputs("hertz", a_curv_per_m, b_curv_per_m)
    if not (np.isfinite(normal_force_n) and normal_force_n >= 0):
        raise InputError(f"hertz: field 'normal_force_n' must be >= 0, got {normal_force_n!r}")
    mat = materials or ElasticMaterials()
    out = hertz_kernel(
        float(a_curv_per_m),
        float(b_curv_per_m),
        float(normal_force_n),
        False,
        mat.effective_modulus_pa,
    )
    return HertzResult(*out)


def hertz_from_penetration(
    a_curv_per_m: float,
    b_curv_per_m: float,
    penetration_m: float,
    materials: ElasticMaterials | None = None,
) -> HertzResult:
    """Hertz contact for a given penetration (approach) [m]; negative or zero gives no contact."""
    _check_inputs("hertz", a_curv_per_m, b_curv_per_m)
    if not np.isfinite(penetration_m):
        raise InputError(f"hertz: field 'penetration_m' must be finite, got {penetration_m!r}")
    mat = materials or ElasticMaterials()
    out = hertz_kernel(
        float(a_curv_per_m),
        float(b_curv_per_m),
        float(penetration_m),
        True,
        mat.effective_modulus_pa,
    )
    return HertzResult(*out)


def semi_axis_ratio_scipy(curvature_ratio: float) -> float:
    """Axis ratio minor/major for ``curvature_ratio = min(A,B)/max(A,B)`` using SciPy.

    Solves the transcendental shape equation of the README/Johnson (4.39) with
    :func:`scipy.special.ellipkm1` (K), :func:`scipy.special.ellipe` and :func:`scipy.optimize.brentq`;
    a reference for the compiled kernel.
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipkm1

    if not (0.0 < curvature_ratio <= 1.0):
        raise InputError(
            f"hertz: field 'curvature_ratio' must be in (0, 1], got {curvature_ratio!r}"
        )
    if curvature_ratio == 1.0:
        return 1.0
    if curvature_ratio > 1.0 - 1e-6:
        # near-circular: the equation cancels badly in double precision; g = r^(2/3) holds to
        # O((1 - r)^2) there (expansion of the shape equation about e = 0)
        return curvature_ratio ** (2.0 / 3.0)

    def f(lng: float) -> float:
        g = math.exp(lng)
        m = 1.0 - g * g  # k^2
        kk, ee = ellipkm1(g * g), ellipe(m)  # K(m) = ellipkm1(1 - m), precise for m -> 1
        return math.log((1.0 - m) * (kk - ee) / (ee - (1.0 - m) * kk)) - math.log(curvature_ratio)

    return math.exp(brentq(f, -14.0, -1e-12, xtol=1e-15, rtol=1e-15, maxiter=200))
