"""SplineProfile and the compiled evaluator against closed forms and scipy."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

from railmbs.core.errors import InputError
from railmbs.plugins.profiles.spline import (
    SplineProfile,
    eval_spline,
    eval_spline_array,
    eval_spline_numpy,
)


def _arc(y, r):
    """Rail-like crown of radius r (z up, top at 0): closed form height, slope, z''."""
    q = np.sqrt(r * r - y * y)
    return q - r, -y / q, -r * r / q**3


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(-5.0, 5.0), min_size=4, max_size=4),
    st.integers(5, 40),
    st.integers(0, 10_000),
)
def test_cubic_reproduced_exactly(c, n, seed):
    """A not-a-knot cubic spline reproduces any cubic polynomial (de Boor 1978, ch. IV)."""
    rng = np.random.default_rng(seed)
    y = np.sort(rng.uniform(-0.05, 0.05, n))
    y = y[np.concatenate([[True], np.diff(y) > 1e-4])]
    if y.size < 4:
        return
    poly = np.polynomial.Polynomial(c)
    prof = SplineProfile.from_points(y, poly(y), name="cubic", kind="rail")
    yt = np.linspace(y[0], y[-1], 97)
    z, dz, ddz = prof.evaluate(yt)
    scale = 1.0 + np.abs(c).sum()
    assert np.allclose(z, poly(yt), atol=1e-10 * scale)
    assert np.allclose(dz, poly.deriv()(yt), atol=1e-8 * scale)
    assert np.allclose(ddz, poly.deriv(2)(yt), atol=1e-6 * scale)


@settings(max_examples=25, deadline=None)
@given(st.integers(4, 60), st.integers(0, 10_000))
def test_compiled_matches_scipy_and_numpy(n, seed):
    rng = np.random.default_rng(seed)
    y = np.cumsum(rng.uniform(1e-4, 2e-3, n))
    z = rng.normal(0.0, 1e-3, n)
    prof = SplineProfile.from_points(y, z, name="random", kind="wheel")
    ref = CubicSpline(y, z, bc_type="not-a-knot")
    b, c = prof.spline_arrays()
    yt = np.concatenate([y, rng.uniform(y[0], y[-1], 50)])
    zn, dzn, ddzn = eval_spline_numpy(b, c, yt)
    for k, v in enumerate(yt):
        zc, dzc, ddzc = eval_spline(b, c, v)
        assert zc == pytest.approx(ref(v), abs=1e-12)
        assert dzc == pytest.approx(ref(v, 1), rel=1e-9, abs=1e-9)
        assert ddzc == pytest.approx(ref(v, 2), rel=1e-7, abs=1e-6)
        assert zc == pytest.approx(zn[k], abs=1e-15)
        assert dzc == pytest.approx(dzn[k], rel=1e-12, abs=1e-12)
    za, dza, ddza = np.empty_like(yt), np.empty_like(yt), np.empty_like(yt)
    eval_spline_array(b, c, yt, za, dza, ddza)
    assert np.array_equal(za, np.array([eval_spline(b, c, v)[0] for v in yt]))


def test_c2_continuity_at_breakpoints():
    y = np.linspace(-0.03, 0.03, 41)
    z, _, _ = _arc(y, 0.3)
    prof = SplineProfile.from_points(y, z, name="arc", kind="rail")
    b, c = prof.spline_arrays()
    h = np.diff(b)[:-1]
    left = c[:-1]
    z_l = left[:, 0] + h * (left[:, 1] + h * (left[:, 2] + h * left[:, 3]))
    dz_l = left[:, 1] + h * (2 * left[:, 2] + 3 * h * left[:, 3])
    ddz_l = 2 * left[:, 2] + 6 * h * left[:, 3]
    assert np.allclose(z_l, c[1:, 0], atol=1e-15)
    assert np.allclose(dz_l, c[1:, 1], atol=1e-12)
    assert np.allclose(ddz_l, 2 * c[1:, 2], rtol=1e-8)


def test_circle_curvature_closed_form():
    """Crown R = 300 mm: curvature -1/R, slope -y/sqrt(R^2-y^2) (sampled every 0.5 mm)."""
    r = 0.3
    y = np.linspace(-0.03, 0.03, 121)
    prof = SplineProfile.from_points(y, _arc(y, r)[0], name="R300", kind="rail")
    yt = np.linspace(-0.029, 0.029, 501)
    z, dz, _ = _arc(yt, r)
    assert np.allclose(prof.height(yt), z, atol=1e-12)
    assert np.allclose(prof.slope(yt), dz, atol=1e-9)
    assert np.allclose(prof.curvature(yt), -1.0 / r, rtol=1e-5)


def test_linear_extrapolation_is_c1():
    y = np.linspace(0.0, 0.01, 11)
    prof = SplineProfile.from_points(y, np.sin(100 * y) * 1e-3, name="s", kind="rail")
    b, c = prof.spline_arrays()
    for end, step in ((b[0], -1e-9), (b[-1], 1e-9)):
        z0, dz0, _ = eval_spline(b, c, end)
        z1, dz1, ddz1 = eval_spline(b, c, end + step)
        assert z1 == pytest.approx(z0 + dz0 * step, abs=1e-15)
        assert dz1 == pytest.approx(dz0, rel=1e-6)
        assert ddz1 == 0.0
    far = prof.height(b[-1] + 0.01, extrapolate=True)
    z_end, dz_end, _ = eval_spline(b, c, b[-1])
    assert far == pytest.approx(z_end + 0.01 * dz_end, rel=1e-12)
    with pytest.raises(InputError, match="outside the valid range"):
        prof.height(b[-1] + 1e-4)


def test_smoothing_hits_noise_level_and_recovers_curvature():
    """Noisy R13 arc (like a gauge corner): RMS residual equals the requested noise level and
    the smoothed curvature is much closer to -1/R than the interpolating spline's."""
    r = 0.080
    rng = np.random.default_rng(1)
    y = np.linspace(-0.02, 0.02, 401)
    z_true, _, _ = _arc(y, r)
    sigma = 5e-6
    z = z_true + rng.normal(0.0, sigma, y.size)
    smooth = SplineProfile.from_points(y, z, name="noisy", kind="rail", smoothing_m=sigma)
    interp = SplineProfile.from_points(y, z, name="noisy", kind="rail")
    rms = np.sqrt(np.mean((smooth.height(y) - z) ** 2))
    assert rms == pytest.approx(sigma, rel=1e-3)
    yt = np.linspace(-0.015, 0.015, 301)
    err_s = np.abs(smooth.curvature(yt) + 1.0 / r).max()
    err_i = np.abs(interp.curvature(yt) + 1.0 / r).max()
    assert err_s < 0.02 * err_i
    assert err_s < 0.25 / r  # within 25 % of the true curvature everywhere inside
    assert smooth.meta["smoothing_lambda_m3"] > 0


@pytest.mark.parametrize(
    ("y", "z", "kw", "match"),
    [
        ([0, 1e-3, 2e-3], [0, 0, 0], {}, "at least 4 points"),
        ([0, 1e-3, 2e-3, 3e-3], [0, np.nan, 0, 0], {}, "'z_m' must be finite, got nan at point 1"),
        ([0, 2e-3, 1e-3, 3e-3], [0, 0, 0, 0], {}, "non-monotone"),
        ([0, 1e-3, 2e-3, 3e-3], [0, 0, 0, 0], {"smoothing_m": -1.0}, "'smoothing_m' must be >= 0"),
        ([0, 1e-3, 2e-3, 3e-3], [0, 0, 0, 0], {"kind": "tyre"}, "'kind' must be 'wheel' or 'rail'"),
    ],
)
def test_bad_points_raise_input_error(y, z, kw, match):
    kind = kw.pop("kind", "rail")
    with pytest.raises(InputError, match=match):
        SplineProfile.from_points(
            np.array(y, float), np.array(z, float), name="bad", kind=kind, **kw
        )


def test_spline_arrays_are_read_only_and_interface():
    from railmbs.rail.contracts import Profile

    y = np.linspace(0, 0.01, 6)
    prof = SplineProfile.from_points(y, y**2, name="p", kind="wheel")
    assert isinstance(prof, Profile)
    b, c = prof.spline_arrays()
    assert c.shape == (b.size - 1, 4) and c.flags.c_contiguous
    with pytest.raises(ValueError):
        c[0, 0] = 1.0
    assert prof.y_range_m == (0.0, 0.01)
    assert isinstance(prof.height(0.005), float)


def test_callable_from_compiled_code_with_read_only_arrays():
    """The contact geometry calls eval_spline inside its own @njit kernels."""
    from numba import njit

    @njit
    def lowest_gap(breaks, coefs, y0, y1, n):
        best = 1e30
        for k in range(n):
            y = y0 + (y1 - y0) * k / (n - 1)
            z, dz, ddz = eval_spline(breaks, coefs, y)
            best = min(best, z)
        return best

    y = np.linspace(-0.02, 0.02, 81)
    prof = SplineProfile.from_points(y, y * y, name="parabola", kind="wheel")
    b, c = prof.spline_arrays()
    assert not b.flags.writeable
    assert lowest_gap(b, c, -0.02, 0.02, 401) == pytest.approx(0.0, abs=1e-15)


def test_smoothing_larger_than_scatter_rejected():
    y = np.linspace(0.0, 0.01, 50)
    z = 1e-3 * np.sin(300 * y)
    with pytest.raises(InputError, match="'smoothing_m' = 1.0 exceeds the scatter"):
        SplineProfile.from_points(y, z, name="x", kind="rail", smoothing_m=1.0)
