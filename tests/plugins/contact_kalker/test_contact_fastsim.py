"""FASTSIM (Kalker 1982): linear limit, saturation, antisymmetry, convergence, accuracy of the
in-loop grid against the converged solution, power balance, field output, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.plugins.contact_kalker.fastsim import (
    DEFAULT_NX,
    DEFAULT_NY,
    Fastsim,
    fastsim_core,
    fastsim_kernel,
)
from railmbs.plugins.contact_kalker.fastsim_reference import (
    classic_fastsim_core,
    classic_fastsim_numpy,
)
from railmbs.rail.kalker import flexibilities, kalker_coefficients

G, NU, N, MU, V = 8.2e10, 0.28, 8.0e4, 0.3, 30.0
EMPTY = np.zeros((0, 0, 7))


def patch(ratio, c=6e-3):
    return c * math.sqrt(ratio), c / math.sqrt(ratio)


def creepages(a, b, xn, en, pn, nu=NU):
    """Creepages from values normalised by the linear-theory saturation (1 ~ mu N)."""
    c11, c22, c23 = kalker_coefficients(a / b, nu)
    return (
        xn * MU * N / (G * a * b * c11),
        en * MU * N / (G * a * b * c22),
        pn * MU * N / (G * (a * b) ** 1.5 * c23),
    )


def run(a, b, xi, eta, phi, nx, ny, elliptic=False, nu=NU, field=EMPTY):
    l1, l2, l3 = flexibilities(a, b, G, nu)
    return np.array(fastsim_core(a, b, xi, eta, phi, N, MU, l1, l2, l3, V, nx, ny, elliptic, field))


ratios = st.floats(0.3, 3.3)
normalised = st.floats(-5.0, 5.0)


@settings(max_examples=30, deadline=None)
@given(
    ratios,
    st.floats(0.0, 0.5),
    st.sampled_from(("xi", "eta", "phi")),
    st.floats(1e-4, 2e-3),
    st.sampled_from((-1.0, 1.0)),
)
def test_linear_limit_small_creepage(ratio, nu, which, size, sign):
    # Kalker's linear theory: Fx = -G ab C11 xi, Fy = -G ab C22 eta - G (ab)^1.5 C23 phi
    a, b = patch(ratio)
    xn, en, pn = (sign * size if which == k else 0.0 for k in ("xi", "eta", "phi"))
    xi, eta, phi = creepages(a, b, xn, en, pn, nu)
    c11, c22, c23 = kalker_coefficients(a / b, nu)
    fx, fy, mz, pw, share = run(a, b, xi, eta, phi, DEFAULT_NX, DEFAULT_NY, nu=nu)
    fx_lin = -G * a * b * c11 * xi
    fy_lin = -G * a * b * c22 * eta - G * (a * b) ** 1.5 * c23 * phi
    assert math.hypot(fx - fx_lin, fy - fy_lin) <= 0.02 * math.hypot(fx_lin, fy_lin)
    assert share < 0.05


@pytest.mark.parametrize("ratio", [0.3, 1.0, 3.0])
@pytest.mark.parametrize("elliptic", [False, True])
def test_saturation_at_mu_n(ratio, elliptic):
    a, b = patch(ratio)
    for direction in ((1.0, 0.0), (0.6, -0.8)):
        xi, eta = 0.5 * direction[0], 0.5 * direction[1]  # far beyond saturation
        fx, fy, mz, pw, share = run(a, b, xi, eta, 0.0, DEFAULT_NX, DEFAULT_NY, elliptic)
        assert math.hypot(fx, fy) == pytest.approx(MU * N, rel=2e-3)
        assert share == pytest.approx(1.0, abs=1e-6)
        # full sliding: the traction opposes q = (xi/L1, eta/L2), the rigid slip divided by the
        # flexibilities (Kalker 1982)
        l1, l2, _ = flexibilities(a, b, G, NU)
        qx, qy = xi / l1, eta / l2
        assert fx * qy - fy * qx == pytest.approx(0.0, abs=2e-3 * MU * N * math.hypot(qx, qy))
        assert fx * qx + fy * qy < 0.0


@settings(max_examples=30, deadline=None)
@given(ratios, normalised, normalised, normalised, st.booleans())
def test_antisymmetry_power_and_bound(ratio, xn, en, pn, elliptic):
    a, b = patch(ratio)
    xi, eta, phi = creepages(a, b, xn, en, pn)
    p = run(a, b, xi, eta, phi, DEFAULT_NX, DEFAULT_NY, elliptic)
    m = run(a, b, -xi, -eta, -phi, DEFAULT_NX, DEFAULT_NY, elliptic)
    assert np.allclose(p[:3], -m[:3], rtol=1e-9, atol=1e-9 * MU * N)
    assert p[3] == pytest.approx(m[3], rel=1e-9, abs=1e-9)
    assert p[3] >= 0.0 and np.isfinite(p).all()
    assert math.hypot(p[0], p[1]) <= MU * N * (1 + 1e-9)
    assert 0.0 <= p[4] <= 1.0


def test_converges_to_kalkers_discretisation():
    # the second-order kernel and Kalker's original grid (first order, Richardson-extrapolated
    # from 400 and 800 cells) converge to the same solution of the simplified theory
    cases = [
        (0.5, 0.5, 0.2, 0.0),
        (1.0, 0.2, 0.3, 0.0),
        (2.0, 0.0, 0.1, 1.0),
        (0.7, 0.3, -0.2, 2.0),
        (1.3, 2.0, 0.0, 0.5),
        (0.4, 0.0, 0.0, 3.0),
    ]
    for ratio, xn, en, pn in cases:
        a, b = patch(ratio)
        xi, eta, phi = creepages(a, b, xn, en, pn)
        l1, l2, l3 = flexibilities(a, b, G, NU)
        c1 = np.array(classic_fastsim_core(a, b, xi, eta, phi, N, MU, l1, l2, l3, V, 400, 400))
        c2 = np.array(classic_fastsim_core(a, b, xi, eta, phi, N, MU, l1, l2, l3, V, 800, 800))
        ref = 2.0 * c2 - c1
        new = run(a, b, xi, eta, phi, 200, 200)
        f = math.hypot(ref[0], ref[1])
        assert math.hypot(new[0] - ref[0], new[1] - ref[1]) <= 3e-3 * f
        assert abs(new[2] - ref[2]) <= 1e-2 * max(abs(ref[2]), 0.1 * MU * N * math.sqrt(a * b))
        assert new[3] == pytest.approx(ref[3], rel=5e-3)


def test_error_decreases_with_refinement():
    a, b = patch(0.8)
    xi, eta, phi = creepages(a, b, 0.3, -0.4, 1.2)
    ref = run(a, b, xi, eta, phi, 320, 320)
    errors = []
    for nx, ny in ((7, 5), (14, 10), (28, 20), (56, 40)):
        r = run(a, b, xi, eta, phi, nx, ny)
        errors.append(
            max(math.hypot(*(r[:2] - ref[:2])) / math.hypot(*ref[:2]), abs(r[3] - ref[3]) / ref[3])
        )
    assert all(e2 < e1 for e1, e2 in zip(errors, errors[1:])), errors
    assert errors[-1] < errors[0] / 8.0  # at least first order over an 8x refinement
    # and far more accurate than Kalker's first-order grid with 11 times as many cells
    l1, l2, l3 = flexibilities(a, b, G, NU)
    c = np.array(classic_fastsim_core(a, b, xi, eta, phi, N, MU, l1, l2, l3, V, 40, 40))
    classic_err = max(
        math.hypot(*(c[:2] - ref[:2])) / math.hypot(*ref[:2]), abs(c[3] - ref[3]) / ref[3]
    )
    assert errors[1] < classic_err, (errors, classic_err)


@settings(max_examples=40, deadline=None)
@given(ratios, normalised, normalised, normalised, st.booleans())
def test_default_grid_within_five_percent_of_converged(ratio, xn, en, pn, spin_dominated):
    # in-loop default grid vs the converged solution (300 x 300), errors as documented in
    # docs/contact.md: force vector relative to max(|F|, 0.2 mu N) (residual forces of
    # cancelling creepage and spin are judged against 1 % of mu N), Mz relative to
    # max(|Mz|, 0.1 mu N sqrt(ab)), frictional power relative
    if spin_dominated:
        xn, en = 0.05 * xn, 0.05 * en
    a, b = patch(ratio)
    xi, eta, phi = creepages(a, b, xn, en, pn)
    if xi == eta == phi == 0.0:
        return
    ref = run(a, b, xi, eta, phi, 300, 300)
    r = run(a, b, xi, eta, phi, DEFAULT_NX, DEFAULT_NY)
    f = math.hypot(ref[0], ref[1])
    assert math.hypot(r[0] - ref[0], r[1] - ref[1]) <= 0.05 * max(f, 0.2 * MU * N)
    assert abs(r[2] - ref[2]) <= 0.05 * max(abs(ref[2]), 0.1 * MU * N * math.sqrt(a * b))
    assert abs(r[3] - ref[3]) <= 0.05 * ref[3] + 1e-9


@settings(max_examples=25, deadline=None)
@given(ratios, normalised, normalised, normalised)
def test_power_balance_with_one_flexibility(ratio, xn, en, pn):
    # with L1 = L2 = L3 the elastic energy stored at the leading edge is released in the slip
    # zone and the traction vanishes at both edges, so Σ traction x slip velocity equals the
    # rate of work of the creep forces -V (Fx xi + Fy eta + Mz phi) (energy conservation)
    a, b = patch(ratio)
    xi, eta, phi = creepages(a, b, xn, en, pn)
    ll = flexibilities(a, b, G, NU)[0]
    fx, fy, mz, pw, share = fastsim_core(
        a, b, xi, eta, phi, N, MU, ll, ll, ll, V, 80, 60, False, EMPTY
    )
    work = -V * (fx * xi + fy * eta + mz * phi)
    assert pw == pytest.approx(work, rel=0.02, abs=1e-6 * MU * N * V * 1e-4)


def test_numpy_reference_matches_compiled_classic():
    a, b = patch(1.7)
    xi, eta, phi = creepages(a, b, 0.4, -0.3, 0.8)
    l1, l2, l3 = flexibilities(a, b, G, NU)
    c = classic_fastsim_core(a, b, xi, eta, phi, N, MU, l1, l2, l3, V, 20, 15)
    p = classic_fastsim_numpy(a, b, xi, eta, phi, N, MU, l1, l2, l3, V, 20, 15)
    assert np.allclose(c, p, rtol=1e-12, atol=1e-9)


def test_field_output_consistency():
    a, b = 8e-3, 4e-3
    model = Fastsim(nx=20, ny=16)
    fld = model.field(a, b, 0.0, -0.000625, 0.625, 82000.0, 0.3, 8.2e10, 0.28, 30.0)
    assert fld["px_pa"].shape == (16, 21)
    # traction within the parabolic bound mu p(x, y) (Kalker 1982)
    bound = (
        0.3
        * 2
        * 82000.0
        / (math.pi * a * b)
        * np.clip(1 - (fld["x_m"] / a) ** 2 - (fld["y_m"] / b) ** 2, 0, None)
    )
    assert (np.hypot(fld["px_pa"], fld["py_pa"]) <= bound * (1 + 1e-9) + 1e-6).all()
    # stick: no slip velocity; slip: slip velocity opposes the traction
    v = np.hypot(fld["vx_m_s"], fld["vy_m_s"])
    assert (v[~fld["slip"]] == 0.0).all()
    dot = fld["px_pa"] * fld["vx_m_s"] + fld["py_pa"] * fld["vy_m_s"]
    assert (dot <= 1e-9 * np.abs(fld["px_pa"]).max()).all()
    assert fld["slip"].any() and (~fld["slip"]).any()


def test_model_solve_and_lifted_wheel():
    model = Fastsim()
    out = model.solve(8e-3, 4e-3, 1e-3, 0.0, 0.0, 82000.0, 0.3, 8.2e10, 0.28, 30.0)
    k = fastsim_kernel(
        8e-3, 4e-3, 1e-3, 0.0, 0.0, 82000.0, 0.3, 8.2e10, 0.28, 30.0, DEFAULT_NX, DEFAULT_NY, False
    )
    assert out["fx_n"] == k[0] < 0.0  # opposes positive creepage
    assert out["creep_power_w"] == pytest.approx(-30.0 * out["fx_n"] * 1e-3)
    zero = model.solve(8e-3, 4e-3, 1e-3, 0.0, 0.5, 0.0, 0.3, 8.2e10, 0.28, 30.0)
    assert all(zero[key] == 0.0 for key in ("fx_n", "fy_n", "mz_n_m", "frictional_power_w"))


@pytest.mark.parametrize(
    "field, kwargs",
    [
        ("mu", {"mu": 0.0}),
        ("mu", {"mu": -0.1}),
        ("a_m", {"a_m": 0.0}),
        ("b_m", {"b_m": -1e-3}),
        ("eta", {"eta": float("nan")}),
        ("normal_force_n", {"normal_force_n": -1.0}),
        ("poisson", {"poisson": 0.7}),
    ],
)
def test_bad_input(field, kwargs):
    args = dict(
        a_m=8e-3,
        b_m=4e-3,
        xi=0.0,
        eta=1e-3,
        phi_per_m=0.0,
        normal_force_n=1e4,
        mu=0.3,
        shear_modulus_pa=8.2e10,
        poisson=0.28,
        speed_m_s=30.0,
    )
    args.update(kwargs)
    with pytest.raises(InputError, match=field):
        Fastsim().solve(**args)


def test_bad_grid():
    with pytest.raises(InputError, match="nx"):
        Fastsim(nx=0)
