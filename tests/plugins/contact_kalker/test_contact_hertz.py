"""Hertz normal contact: closed forms, an independent integral formulation, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.special import ellipe, ellipk

from railmbs.core.errors import InputError
from railmbs.plugins.contact_kalker import hertz

STEEL = hertz.ElasticMaterials()
E_STAR = STEEL.effective_modulus_pa


def test_default_steel_constants():
    assert STEEL.e1_pa == 2.1e11 and STEEL.nu1 == 0.28
    # G = E / (2 (1 + nu)) = 82 GPa for steel on steel
    assert STEEL.shear_modulus_pa == pytest.approx(2.1e11 / 2.56, rel=1e-12)
    assert STEEL.poisson == pytest.approx(0.28, rel=1e-12)
    assert E_STAR == pytest.approx(2.1e11 / (2 * (1 - 0.28**2)), rel=1e-12)


@pytest.mark.parametrize("m", [0.0, 1e-10, 0.1, 0.5, 0.9, 0.99, 0.999999])
def test_carlson_integrals_against_scipy(m):
    k, e = hertz.elliptic_ke(m)
    assert k == pytest.approx(ellipk(m), rel=1e-13)
    assert e == pytest.approx(ellipe(m), rel=1e-13)


@pytest.mark.parametrize("radius_m", [0.01, 0.46, 2.0])
@pytest.mark.parametrize("force_n", [10.0, 1e5])
def test_sphere_on_plane_closed_form(radius_m, force_n):
    # Hertz (Johnson 1985, eq. 4.22): a^3 = 3 P R / (4 E*), delta = a^2 / R, p0 = 3P/(2 pi a^2)
    a_ref = (3.0 * force_n * radius_m / (4.0 * E_STAR)) ** (1.0 / 3.0)
    curv = 1.0 / (2.0 * radius_m)
    r = hertz.hertz_from_load(curv, curv, force_n)
    assert r.a_m == pytest.approx(a_ref, rel=1e-3) and r.b_m == pytest.approx(a_ref, rel=1e-3)
    assert r.penetration_m == pytest.approx(a_ref**2 / radius_m, rel=1e-3)
    assert r.pmax_pa == pytest.approx(3.0 * force_n / (2.0 * math.pi * a_ref**2), rel=1e-3)
    back = hertz.hertz_from_penetration(curv, curv, r.penetration_m)
    assert back.normal_force_n == pytest.approx(force_n, rel=1e-3)


def test_crossed_cylinders_closed_form():
    # two equal cylinders of radius R crossed at right angles behave like a sphere of radius R
    # on a plane (Johnson 1985, §4.2): circular contact, a^3 = 3 P R / (4 E*)
    radius, force = 0.3, 2.0e4
    mats = hertz.ElasticMaterials(2.1e11, 0.28, 1.1e11, 0.33)  # steel on a softer cylinder
    e_star = 1.0 / ((1 - 0.28**2) / 2.1e11 + (1 - 0.33**2) / 1.1e11)
    a_curv, b_curv = hertz.curvature_sums(1.0 / radius, 0.0, 0.0, 1.0 / radius)
    r = hertz.hertz_from_load(a_curv, b_curv, force, mats)
    a_ref = (3.0 * force * radius / (4.0 * e_star)) ** (1.0 / 3.0)
    assert r.a_m == pytest.approx(a_ref, rel=1e-3) and r.b_m == pytest.approx(a_ref, rel=1e-3)
    assert r.penetration_m == pytest.approx(a_ref**2 / radius, rel=1e-3)


def _hertz_integrals(a_m: float, b_m: float, force_n: float) -> tuple[float, float, float]:
    """Curvature sums and approach of an ellipsoidal Hertz pressure with semi-axes a (x), b (y),
    from the potential-theory integrals (Hertz 1882; Johnson 1985, eqs. 3.39-3.41), without
    elliptic integrals: A = 3P/(4 pi E*) ∫ dw / ((a^2+w)^1.5 (b^2+w)^0.5 w^0.5), etc."""
    k = 3.0 * force_n / (4.0 * math.pi * E_STAR)

    def integral(pa, pb):
        f = lambda t: 1.0 / ((a_m**2 + t * t) ** pa * (b_m**2 + t * t) ** pb)  # noqa: E731
        return 2.0 * quad(f, 0.0, np.inf, epsabs=0.0, epsrel=1e-12, limit=200)[0]  # w = t^2

    return k * integral(1.5, 0.5), k * integral(0.5, 1.5), k * integral(0.5, 0.5)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.05, 20.0), st.floats(1e-3, 1e-2), st.floats(1e2, 2e5))
def test_semi_axes_against_hertz_integral_form(ratio_a_over_b, c_m, force_n):
    a_m = c_m * math.sqrt(ratio_a_over_b)
    b_m = c_m / math.sqrt(ratio_a_over_b)
    a_curv, b_curv, delta = _hertz_integrals(a_m, b_m, force_n)
    r = hertz.hertz_from_load(a_curv, b_curv, force_n)
    assert r.a_m == pytest.approx(a_m, rel=1e-6)
    assert r.b_m == pytest.approx(b_m, rel=1e-6)
    assert r.penetration_m == pytest.approx(delta, rel=1e-6)
    assert r.pmax_pa == pytest.approx(3 * force_n / (2 * math.pi * a_m * b_m), rel=1e-6)


@settings(max_examples=40, deadline=None)
@given(st.floats(1e-6, 1.0))
def test_axis_ratio_against_transcendental_equation(curvature_ratio):
    # compiled secant solve (Carlson integrals) vs scipy.special ellipk/ellipe + brentq
    g = hertz.axis_ratio_from_curvature_ratio(curvature_ratio)
    assert g == pytest.approx(hertz.semi_axis_ratio_scipy(curvature_ratio), rel=1e-9)
    # residual of Hertz's equation A/B = (1 - e^2)(K - E)/(E - (1 - e^2) K), e^2 = 1 - g^2
    m = 1.0 - g * g
    k, e = ellipk(m), ellipe(m)
    if m > 1e-6:
        assert (1 - m) * (k - e) / (e - (1 - m) * k) == pytest.approx(curvature_ratio, rel=1e-8)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.2, 20.0), st.floats(0.2, 20.0), st.floats(1.0, 3e5))
def test_load_penetration_round_trip_and_scaling(a_curv, b_curv, force_n):
    r = hertz.hertz_from_load(a_curv, b_curv, force_n)
    back = hertz.hertz_from_penetration(a_curv, b_curv, r.penetration_m)
    assert back.normal_force_n == pytest.approx(force_n, rel=1e-9)
    assert back.a_m == pytest.approx(r.a_m, rel=1e-9) and back.b_m == pytest.approx(r.b_m, rel=1e-9)
    # Hertz: delta ~ P^(2/3), semi-axes ~ P^(1/3); the major axis lies along the smaller sum
    r8 = hertz.hertz_from_load(a_curv, b_curv, 8.0 * force_n)
    assert r8.penetration_m == pytest.approx(4.0 * r.penetration_m, rel=1e-9)
    assert r8.a_m == pytest.approx(2.0 * r.a_m, rel=1e-9)
    assert (r.a_m >= r.b_m) == (a_curv <= b_curv)
    # force balance: the ellipsoidal pressure integrates to P
    assert 2.0 / 3.0 * r.pmax_pa * math.pi * r.a_m * r.b_m == pytest.approx(force_n, rel=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    st.floats(-2.0, 3.5),
    st.floats(-2.0, 3.5),
    st.floats(-8.0, -3.0),
    st.booleans(),
)
def test_tabulated_shape_equals_the_solve(log_a, log_b, log_value, from_penetration):
    """The hot path's tabulated ellipse shape (hertz_tabulated_kernel) against the secant solve
    of the shape equation (hertz_kernel): every result within 1e-10 relative, for curvature
    ratios 1e-5.5 .. 1 both ways round, from penetration and from load."""
    a, b = 10.0**log_a, 10.0**log_b
    value = 10.0**log_value if from_penetration else 10.0 ** (log_value + 9.0)
    exact = np.array(hertz.hertz_kernel(a, b, value, from_penetration, E_STAR))
    table = np.array(hertz.hertz_tabulated_kernel(a, b, value, from_penetration, E_STAR))
    np.testing.assert_allclose(table, exact, rtol=1e-10)


@pytest.mark.parametrize("ratio", [1.0, 1.0 - 1e-12, 0.3, 1e-5, 1e-7])
def test_tabulated_shape_edges(ratio):
    """Circular patch, the table's end nodes and the solve below the table (r < 6e-6)."""
    exact = np.array(hertz.hertz_kernel(ratio, 1.0, 1e-5, True, E_STAR))
    table = np.array(hertz.hertz_tabulated_kernel(ratio, 1.0, 1e-5, True, E_STAR))
    np.testing.assert_allclose(table, exact, rtol=1e-10)
    g_ref = hertz.semi_axis_ratio_scipy(ratio)  # independent route through scipy
    assert table[1] / table[0] == pytest.approx(g_ref, rel=1e-8)


def test_no_contact_gives_zeros():
    for r in (hertz.hertz_from_load(1.0, 2.0, 0.0), hertz.hertz_from_penetration(1.0, 2.0, -1e-5)):
        assert (r.a_m, r.b_m, r.normal_force_n, r.pmax_pa) == (0.0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize(
    "args, field",
    [
        ((0.0, 1.0, 1e4), "curvature_sum_a_per_m"),
        ((1.0, -2.0, 1e4), "curvature_sum_b_per_m"),
        ((float("nan"), 1.0, 1e4), "curvature_sum_a_per_m"),
        ((1.0, 1.0, -5.0), "normal_force_n"),
        ((1.0, 1.0, float("nan")), "normal_force_n"),
    ],
)
def test_bad_input(args, field):
    with pytest.raises(InputError, match=field):
        hertz.hertz_from_load(*args)


def test_bad_materials():
    with pytest.raises(InputError, match="nu1"):
        hertz.ElasticMaterials(nu1=0.5)
    with pytest.raises(InputError, match="e2_pa"):
        hertz.ElasticMaterials(e2_pa=-1.0)
