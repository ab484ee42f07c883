"""Creepages from wheel/rail kinematics against textbook closed forms; radius-map interpolation.

Closed forms: Garg & Dukkipati, *Dynamics of Railway Vehicle Systems* (1984), ch. 5;
Kalker (1990), §1.2: ``ξ = (V - Ω r)/V``, ``η = (ẏ/V - ψ)/cos δ`` for a wheel following the
surface, ``φ = ψ̇ cos δ / V ± Ω sin δ / V``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.plugins.contact_kalker.creepage import creepages
from railmbs.rail.wheel_surface import (
    add_radius_map,
    out_of_round_map,
    radius_deviation,
    radius_map_name,
    segment_centres_rad,
)

fl = st.floats


def _wheel(delta, side, r, psi=0.0, lateral_m=0.0):
    """Contact at the lowest point of a wheel (axle yawed by psi) with contact angle delta.

    ``side`` +1 right (normal tilted to +y, towards the track centre), -1 left.
    """
    axle = np.array([-math.sin(psi), math.cos(psi), 0.0])
    fwd = np.array([math.cos(psi), math.sin(psi), 0.0])
    c = np.array([0.0, -side * 0.75 + lateral_m, r])
    p = c + np.array([0.0, 0.0, -r])
    n = math.cos(delta) * np.array([0.0, 0.0, 1.0]) + side * math.sin(delta) * axle
    return c, p, n, axle, fwd


@settings(max_examples=30, deadline=None)
@given(
    fl(-0.9, 0.9),
    st.sampled_from([1, -1]),
    fl(0.3, 0.6),
    fl(1.0, 90.0),
    fl(-2.0, 2.0),
)
def test_pure_rolling_zero_longitudinal_lateral_and_spin_term(delta, side, r, v0, psi_dot):
    c, p, n, axle, _ = _wheel(delta, side, r)
    omega = v0 / r
    out = creepages(
        p, n, axle, c, [0, 0, 0], omega * axle + np.array([0, 0, psi_dot]), rail_speed_m_s=v0
    )
    assert abs(out["xi"]) < 1e-12
    assert abs(out["eta"]) < 1e-12
    assert out["speed_m_s"] == pytest.approx(v0, rel=1e-12)
    # phi = psi_dot cos(delta)/V + side * sin(delta)/r  (the geometric spin of a cone)
    ref = psi_dot * math.cos(delta) / v0 + side * math.sin(delta) / r
    assert out["phi_per_m"] == pytest.approx(ref, rel=1e-10, abs=1e-12)


@settings(max_examples=30, deadline=None)
@given(fl(1.0, 80.0), fl(-0.05, 0.05), fl(0.0, 0.8), st.sampled_from([1, -1]))
def test_longitudinal_slip_is_dv_over_v(v0, slip, delta, side):
    r = 0.46
    c, p, n, axle, _ = _wheel(delta, side, r)
    dv = slip * v0
    omega = (v0 - dv) / r  # braking for dv > 0: the wheel surface is slower than the rail
    out = creepages(p, n, axle, c, [0, 0, 0], omega * axle, rail_speed_m_s=v0)
    assert out["xi"] == pytest.approx(dv / v0, rel=1e-10, abs=1e-14)
    assert abs(out["eta"]) < 1e-12


@settings(max_examples=30, deadline=None)
@given(fl(5.0, 80.0), fl(-0.01, 0.01), fl(-0.5, 0.5), fl(0.0, 0.7), st.sampled_from([1, -1]))
def test_lateral_creepage_of_a_yawed_wheel_following_the_surface(v0, psi, y_dot, delta, side):
    """Rolling wheel (Ω r = V0) with yaw ψ and lateral velocity ẏ; the vertical velocity keeps
    the relative velocity tangent to the contact plane. Exact result of the derivation in the
    module docstring: η = (ẏ cos ψ - V0 sin ψ) / ((V0 cos ψ + ẏ sin ψ) cos δ); to first order
    the textbook (ẏ/V - ψ)/cos δ."""
    r = 0.46
    c, p, n, axle, fwd = _wheel(delta, side, r, psi)
    omega = v0 / r
    q = math.cos(psi) * y_dot - v0 * math.sin(psi)
    z_dot = -side * math.tan(delta) * q
    v_w = np.array([0.0, y_dot, z_dot])
    out = creepages(p, n, axle, c, v_w, omega * axle, rail_speed_m_s=v0)
    assert abs(out["normal_velocity_m_s"]) < 1e-9 * v0
    speed = v0 * math.cos(psi) + y_dot * math.sin(psi)
    assert out["speed_m_s"] == pytest.approx(speed, rel=1e-10)
    exact = q / (speed * math.cos(delta))
    assert out["eta"] == pytest.approx(exact, rel=1e-9, abs=1e-13)
    textbook = (y_dot / v0 - psi) / math.cos(delta)
    # second-order remainder of (u - t)/(1 + u t) with u = y_dot/V0, t = tan(psi)
    u, t = y_dot / v0, math.tan(psi)
    bound = (1.01 * (abs(u) + abs(t)) * abs(u * t) + abs(psi) ** 3) / math.cos(delta)
    assert abs(out["eta"] - textbook) <= bound + 1e-15


def test_elastic_wheel_motion_enters_through_the_marker():
    """A wheel marker with an extra angular velocity about x (bending of an elastic axle)
    moves the contact point laterally by r ω_x: η = r ω_x cos δ / V."""
    r, v0, delta, wx = 0.46, 30.0, 0.2, 0.5
    c, p, n, axle, _ = _wheel(delta, 1, r)
    out = creepages(
        p, n, axle, c, [0, 0, 0], v0 / r * axle + np.array([wx, 0, 0]), rail_speed_m_s=v0
    )
    assert out["eta"] == pytest.approx(r * wx * math.cos(delta) / v0, rel=1e-12)


@settings(max_examples=20, deadline=None)
@given(st.lists(fl(-1.0, 1.0), min_size=3, max_size=3), fl(-3.0, 3.0), fl(0.0, 0.6))
def test_creepages_are_frame_invariant(axis, angle, delta):
    """Rotating and translating the whole scene leaves the creepages unchanged."""
    ax = np.array(axis) + np.array([1e-3, 0, 0])
    ax /= np.linalg.norm(ax)
    k = np.array([[0, -ax[2], ax[1]], [ax[2], 0, -ax[0]], [-ax[1], ax[0], 0]])
    rot = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k
    shift = np.array([0.3, -2.0, 1.5])
    c, p, n, axle, _ = _wheel(delta, -1, 0.45, psi=0.004)
    vw = np.array([0.1, 0.2, -0.05])
    ww = 62.0 * axle + np.array([0.3, -0.1, 0.2])
    vr = np.array([0.0, 0.01, 0.02])
    wr = np.array([0.01, 0.0, -0.02])
    base = creepages(p, n, axle, c, vw, ww, [0, 0, 0], vr, wr, [1, 0, 0], 28.0)
    moved = creepages(
        rot @ p + shift,
        rot @ n,
        rot @ axle,
        rot @ c + shift,
        rot @ vw,
        rot @ ww,
        shift,
        rot @ vr,
        rot @ wr,
        rot @ np.array([1.0, 0, 0]),
        28.0,
    )
    for key in ("xi", "eta", "phi_per_m", "speed_m_s", "normal_velocity_m_s"):
        assert moved[key] == pytest.approx(base[key], rel=1e-10, abs=1e-13)


def test_running_backwards_flips_the_rolling_direction():
    r, v0 = 0.46, 20.0
    c, p, n, axle, _ = _wheel(0.1, 1, r)
    fwd = creepages(p, n, axle, c, [0, 0, 0], 0.99 * v0 / r * axle, rail_speed_m_s=v0)
    back = creepages(p, n, axle, c, [0, 0, 0], -0.99 * v0 / r * axle, rail_speed_m_s=-v0)
    assert back["tx"][0] == pytest.approx(-1.0)
    assert back["xi"] == pytest.approx(fwd["xi"], rel=1e-12)
    assert back["speed_m_s"] == pytest.approx(v0)


def test_standstill_is_finite():
    c, p, n, axle, _ = _wheel(0.1, 1, 0.46)
    out = creepages(p, n, axle, c, [0, 0.01, 0], [0, 0, 0], rail_speed_m_s=0.0, min_speed_m_s=0.1)
    assert all(np.isfinite([out["xi"], out["eta"], out["phi_per_m"]]))
    assert out["eta"] == pytest.approx(0.01 * math.cos(0.1) / 0.1, rel=1e-12)


# ------------------------------------------------------------------------------ radius map


@settings(max_examples=25, deadline=None)
@given(st.integers(4, 400), st.integers(0, 2**31 - 1))
def test_radius_map_exact_at_samples_and_periodic(n_phi, seed):
    rng = np.random.default_rng(seed)
    samples = rng.normal(0.0, 1e-4, n_phi)
    centres = segment_centres_rad(n_phi)
    val, _ = radius_deviation(samples, centres)
    np.testing.assert_allclose(val, samples, rtol=0, atol=1e-15)  # 1e-11 of the amplitude
    phi = rng.uniform(0, 2 * math.pi, 20)
    a, da = radius_deviation(samples, phi)
    for turns in (-3, 1, 7):
        b, db = radius_deviation(samples, phi + 2 * math.pi * turns)
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-16)
        np.testing.assert_allclose(db, da, rtol=1e-7, atol=1e-12)


def test_radius_map_smooth_and_accurate_for_a_harmonic():
    """Order-n shape on 360 samples: interpolation error O((n h)^3) relative, C1 continuous,
    derivative equal to the analytic one."""
    n_phi, order, amp = 360, 8, 1e-4
    samples = out_of_round_map(n_phi, order, amp, phase_rad=0.3)
    phi = np.linspace(0, 2 * math.pi, 3001)
    val, der = radius_deviation(samples, phi)
    exact = amp * np.cos(order * phi + 0.3)
    h = 2 * math.pi / n_phi
    assert np.max(np.abs(val - exact)) < amp * (order * h) ** 3
    dexact = -amp * order * np.sin(order * phi + 0.3)
    assert np.max(np.abs(der - dexact)) < amp * order * (order * h) ** 2
    # C1 across a sample: one-sided derivatives agree
    c = segment_centres_rad(n_phi)[17]
    _, dl = radius_deviation(samples, c - 1e-9)
    _, dr = radius_deviation(samples, c + 1e-9)
    assert float(dl) == pytest.approx(float(dr), rel=1e-5)


def test_radius_map_strips_interpolate_laterally():
    n_phi, n_y = 8, 3
    samples = np.zeros((n_phi, n_y))
    samples[:, 0] = 1e-5
    samples[:, 2] = -1e-5
    kw = {"n_y": n_y, "y0_m": -0.015, "dy_m": 0.01}
    phi = segment_centres_rad(n_phi)[2]
    assert float(radius_deviation(samples, phi, -0.010, **kw)[0]) == pytest.approx(1e-5)
    assert float(radius_deviation(samples, phi, -0.005, **kw)[0]) == pytest.approx(0.5e-5)
    assert float(radius_deviation(samples, phi, 0.0, **kw)[0]) == pytest.approx(0.0, abs=1e-20)
    assert float(radius_deviation(samples, phi, 0.3, **kw)[0]) == pytest.approx(-1e-5)


def test_radius_map_helpers_and_errors():
    import railmbs

    v = railmbs.Vehicle()
    ws = add_radius_map(v, "w1", n_phi=36, order=3, amplitude_m=2e-5, phase_rad=0.1)
    name = ws.state_name
    assert name == "radius_deviation_m.w1" == radius_map_name("w1")
    assert ws.declare(v) is v.slow_states[name]  # the same surface again: no new state
    np.testing.assert_allclose(
        v.slow_states[name], 2e-5 * np.cos(3 * segment_centres_rad(36) + 0.1)
    )
    with pytest.raises(InputError, match="declared already by WheelSurface"):
        add_radius_map(v, "w1")
    with pytest.raises(InputError, match="'order'"):
        out_of_round_map(10, 5, 1e-5)
    with pytest.raises(InputError, match="'amplitude_m'"):
        out_of_round_map(10, 1, 0.5)
    with pytest.raises(InputError, match="'wheel'"):
        radius_map_name("a/b")
    with pytest.raises(InputError, match="'samples_m'"):
        radius_deviation([1.0, float("nan")], 0.0)
