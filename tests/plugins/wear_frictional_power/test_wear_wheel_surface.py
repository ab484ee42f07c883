"""Wheel-surface discretisation (paper Fig. 9, eq. 15–18): steady rolling against eq. 18, the
single pulse per revolution, mass balance, shift equivariance and the resolution warning."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.plugins.wear_frictional_power.deposit import (
    SegmentResolutionWarning,
    SurfaceAccumulator,
    deposit_patch,
    min_segments,
    radius_loss_m,
)
from railmbs.plugins.wear_frictional_power.krause_poll import KrausePoll
from railmbs.rail import contact_patch as cp

RHO = 7800.0
R = 0.46


def _steady_rolling(width_mode, band_width_m=0.03):
    """m revolutions at constant creepage: constant P_R, k and V0, patch a x b."""
    v0, a, b = 70.0, 6e-3, 5e-3
    n_phi, steps_per_rev, revolutions = 360, 720, 3
    dt = (2 * math.pi / steps_per_rev) * R / v0
    law = KrausePoll()
    rec = cp.make(
        normal_force_n=1e5,
        fx_n=-8000.0,
        xi=1e-3,
        speed_m_s=v0,
        area_m2=math.pi * a * b,
        a_m=a,
        b_m=b,
        active=1.0,
    )
    p_r = 8000.0 * 1e-3 * v0  # 560 W -> P/A = 5.9e6 W/m^2: severe
    rate = float(law.kernel(rec, law.parameters()))
    assert rate == pytest.approx(2.1e-9 * p_r, rel=1e-12)
    ws = SurfaceAccumulator(n_phi, R, band_width_m=band_width_m, width_mode=width_mode, a_m=a)
    for i in range(steps_per_rev * revolutions):
        rec[cp.WHEEL_ANGLE_RAD] = (i * 2 * math.pi / steps_per_rev) % (2 * math.pi)
        deposit_patch(rate * dt, rec, dt, R, 1.0, ws.y0_m, ws.dy_m, ws.seg_mass, ws.seg_mpw)
    return ws, revolutions * 2.1e-9 * p_r, v0, b, rate * dt * steps_per_rev * revolutions


@pytest.mark.parametrize("width_mode", ["contact", "band"])
def test_steady_rolling_is_uniform_and_matches_eq_18(width_mode):
    ws, kp_times_revs, v0, b, total_dm = _steady_rolling(width_mode)
    dr = ws.radius_loss_m()[:, 0]
    width = 2 * b if width_mode == "contact" else 0.03
    expected = kp_times_revs / (RHO * width * v0)  # eq. 18 per pass, times the passes
    assert np.max(np.abs(dr / expected - 1.0)) < 1e-9
    assert ws.total_mass_kg() == pytest.approx(total_dm, rel=1e-12)
    # conservation: rho * sum(dr) * segment area == sum(dm)
    seg_area = width * R * ws.dtheta_rad
    assert RHO * dr.sum() * seg_area == pytest.approx(total_dm, rel=1e-12)


def test_single_pulse_fills_the_swept_segments_with_trapezoid_shares():
    n_phi = 100
    dth = 2 * math.pi / n_phi
    ws = SurfaceAccumulator(n_phi, R, band_width_m=0.02)
    a = 1.5 * dth * R  # patch length 2a = 3 segments; moves by one segment per step
    phi0 = 10 * dth + 1.5 * dth  # support starts at the edge of segment 10
    dm = 2e-7
    for rev in range(1, 4):
        ws.deposit(dm, phi0 + 2 * math.pi * rev, phi0 + dth + 2 * math.pi * rev, a, 4e-3)
        m = ws.seg_mass[:, 0]
        # convolution of boxes of widths 1 and 3 segments: shares 1/6, 1/3, 1/3, 1/6
        assert m[10:14] == pytest.approx(rev * dm * np.array([1, 2, 2, 1]) / 6, rel=1e-9)
        others = np.delete(m, range(10, 14))
        assert np.all(np.abs(others) <= 1e-15 * dm)
    assert ws.total_mass_kg() == pytest.approx(3 * dm, rel=1e-14)


@settings(max_examples=40, deadline=None)
@given(
    st.integers(8, 400),
    st.floats(0, 2 * math.pi),
    st.floats(0, 0.2),
    st.floats(1e-4, 0.02),
    st.floats(1e-9, 1e-3),
)
def test_pulse_touches_only_segments_under_the_swept_support(n_phi, phi, dphi, a, dm):
    dth = 2 * math.pi / n_phi
    lo, hi = phi - a / R, phi + dphi + a / R
    edges_lo, edges_hi = lo / dth, hi / dth
    # skip supports that end within round-off of a segment edge
    if min(abs(edges_lo - round(edges_lo)), abs(edges_hi - round(edges_hi))) < 1e-6:
        return
    ws = SurfaceAccumulator(n_phi, R, band_width_m=0.02)
    ws.deposit(dm, phi, phi + dphi, a, 3e-3)
    touched = {int(j) % n_phi for j in range(math.floor(edges_lo), math.ceil(edges_hi))}
    m = ws.seg_mass[:, 0]
    for k in range(n_phi):
        if k in touched:
            assert m[k] > 0.0
        else:
            assert m[k] == 0.0
    assert m.sum() == pytest.approx(dm, rel=1e-13)


deposits = st.lists(
    st.tuples(
        st.floats(0.0, 1e-4),
        st.floats(-50.0, 50.0),
        st.floats(0.0, 0.5),
        st.floats(1e-4, 2e-2),
        st.floats(-0.03, 0.03),
        st.floats(0.0, 8e-3),
    ),
    min_size=1,
    max_size=25,
)


@settings(max_examples=40, deadline=None)
@given(deposits, st.integers(1, 300), st.integers(1, 6))
def test_mass_balance_and_monotone_accumulation(steps, n_phi, n_y):
    mode = "contact" if n_y == 1 else "band"
    ws = SurfaceAccumulator(n_phi, R, band_width_m=0.04, n_y=n_y, width_mode="band")
    total = 0.0
    for dm, phi, dphi, a, y, b in steps:
        before = ws.seg_mass.copy()
        ws.deposit(dm, phi, phi + dphi, a, b, y)
        total += dm
        assert np.all(ws.seg_mass >= before)  # mass loss never decreases
    assert np.all(ws.seg_mass >= 0.0)
    assert ws.total_mass_kg() == pytest.approx(total, rel=1e-12, abs=1e-300)
    dr = ws.radius_loss_m()
    assert np.all(dr >= 0.0)  # the radius never grows
    assert RHO * dr.sum() * ws.segment_area_m2 == pytest.approx(total, rel=1e-12, abs=1e-300)
    if mode == "contact":
        # paper eq. 17 with each deposit's own width 2b: conservative per deposit
        dr_c = radius_loss_m(ws.seg_mass, ws.seg_mpw, R, ws.dy_m, RHO, "contact")
        widths = [2 * b if 2 * b > 1e-9 else ws.dy_m for (_, _, _, _, _, b) in steps]
        if np.allclose(widths, widths[0]):
            area = widths[0] * R * ws.dtheta_rad
            assert RHO * dr_c.sum() * area == pytest.approx(total, rel=1e-12, abs=1e-300)


@settings(max_examples=30, deadline=None)
@given(
    st.integers(24, 240),
    st.integers(-300, 300),
    st.lists(st.floats(0.0, 2 * math.pi), min_size=1, max_size=6),
)
def test_shifting_the_pulses_shifts_the_map(n_phi, shift, angles):
    dth = 2 * math.pi / n_phi
    a, dphi = 2.3 * dth * R, 0.7 * dth
    base = SurfaceAccumulator(n_phi, R)
    moved = SurfaceAccumulator(n_phi, R)
    for i, phi in enumerate(angles):
        dm = 1e-6 * (1 + i)
        base.deposit(dm, phi, phi + dphi, a, 4e-3)
        moved.deposit(dm, phi + shift * dth, phi + shift * dth + dphi, a, 4e-3)
    expected = np.roll(base.seg_mass[:, 0], shift)
    assert np.allclose(moved.seg_mass[:, 0], expected, rtol=1e-9, atol=1e-9 * expected.max())


def test_lateral_strips_take_the_overlap_share():
    ws = SurfaceAccumulator(12, R, band_width_m=0.04, n_y=4, y0_m=-0.02, width_mode="band")
    # box [-0.005, 0.005] over strips [-0.01, 0) and [0, 0.01): half each
    ws.deposit(1.0, 0.1, 0.1, 1e-3, 5e-3, 0.0)
    assert ws.seg_mass.sum(axis=0) == pytest.approx([0.0, 0.5, 0.5, 0.0], abs=1e-15)
    # a patch hanging over the band edge: the outer part goes to the edge strip
    ws.reset()
    ws.deposit(1.0, 0.1, 0.1, 1e-3, 5e-3, 0.019)
    assert ws.seg_mass.sum(axis=0) == pytest.approx([0.0, 0.0, 0.0, 1.0], abs=1e-15)


def test_backwards_rolling_sweeps_decreasing_angles():
    n_phi = 50
    ws = SurfaceAccumulator(n_phi, R)
    rec = cp.make(wheel_angle_rad=0.5, speed_m_s=10.0, a_m=1e-3, b_m=4e-3)
    dt = 0.02  # |V0| dt / r = 0.435 rad
    deposit_patch(1.0, rec, dt, R, -1.0, ws.y0_m, ws.dy_m, ws.seg_mass, ws.seg_mpw)
    k = np.nonzero(ws.seg_mass[:, 0])[0]
    centres = (k + 0.5) * 2 * math.pi / n_phi
    # the sweep of 0.435 rad is centred on the record's angle (midpoint rule in time)
    seg = 2 * math.pi / n_phi
    assert centres.min() > 0.5 - 0.2175 - 1e-3 / R - seg
    assert centres.max() < 0.5 + 0.2175 + 1e-3 / R + seg
    # the mass is centred on the record's angle: first moment over the unwrapped angles
    m = ws.seg_mass[k, 0]
    assert np.sum(m * centres) / np.sum(m) == pytest.approx(0.5, abs=0.01 * seg)


def test_resolution_warning_names_the_minimum():
    assert min_segments(R, 6e-3) == 241  # ceil(pi * 0.46 / 0.006)
    with pytest.warns(SegmentResolutionWarning, match="n_phi >= 241"):
        SurfaceAccumulator(100, R, a_m=6e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        SurfaceAccumulator(241, R, a_m=6e-3)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"n_phi": 0}, "n_phi"),
        ({"n_phi": 10, "n_y": 0}, "n_y"),
        ({"n_phi": 10, "radius_m": -0.4}, "radius_m"),
        ({"n_phi": 10, "n_y": 3}, "width_mode"),
        ({"n_phi": 10, "width_mode": "strip"}, "width_mode"),
    ],
)
def test_bad_surface_parameters(kwargs, field):
    kw = {"radius_m": R, **kwargs}
    with pytest.raises(InputError, match=field):
        SurfaceAccumulator(**kw)


def test_negative_mass_rejected():
    with pytest.raises(InputError, match="dm_kg"):
        SurfaceAccumulator(10, R).deposit(-1.0, 0.0, 0.1, 1e-3, 1e-3)
