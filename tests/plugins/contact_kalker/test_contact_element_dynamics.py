"""Simulations with the ``wheel_rail_contact`` element: static Hertz equilibrium against a hand
calculation, steady rolling, out-of-round excitation at n times the rotation frequency."""

from __future__ import annotations

import math
import types

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

import railmbs
from railmbs.core.hookspecs import hookimpl
from railmbs.core.registry import registry
from railmbs.plugins.contact_kalker import element as wrc
from railmbs.plugins.contact_kalker.geometry import ContactGeometry
from railmbs.plugins.profiles import s1002_profile, uic60_profile
from railmbs.plugins.profiles.pair import WheelRailPair
from railmbs.rail import contact_patch as cp
from railmbs.rail.wheel_surface import WheelSurface

R0 = 0.46
G = 9.81
MASS = 900.0  # half a wheelset's load on one wheel [kg]
E_PA, NU = 2.1e11, 0.28
PAIR = WheelRailPair(s1002_profile(), uic60_profile())
GEOM = ContactGeometry(PAIR, near_gap_m=1.0)
LATERAL = 0.002  # wheel 2 mm towards the field side: one contact point on the tread


@pytest.fixture(scope="module", autouse=True)
def element_type():
    if "wheel_rail_contact" in registry().force_elements:
        yield
        return
    mod = types.ModuleType("wrc_dyn_test_plugin")
    mod.railmbs_force_elements = hookimpl(lambda: wrc.force_element_types())
    name = railmbs.register_plugin(mod, name="wrc_dyn_test_plugin")
    yield
    railmbs.unregister_plugin(name)


def touch_vertical(pen_m=4e-5):
    vert = 0.0
    for _ in range(6):
        vert += GEOM.search("right", LATERAL, vert)[:, 3].max() - pen_m
    return vert


def wheel_model(speed, spin=True, oor=None, damping=30.0):
    """One right wheel (a body carrying MASS) on the right rail of the track frame."""
    v = railmbs.Vehicle(speed_m_s=speed)
    locked = ["x", "y", "rz", "rx"] + ([] if spin else ["ry"])
    w = v.add_body(
        "wheel",
        mass_kg=MASS,
        inertia_kg_m2=[50.0, 60.0, 50.0],
        position_m=[0.0, -0.75 + LATERAL, R0 + touch_vertical()],
        angle_rates_rad_s=[0.0, 0.0, speed / R0 if spin else 0.0],
        rotation_sequence="zxy",
        locked=locked,
    )
    params = {"side": "right", "normal_damping_s_m": damping}
    if oor is not None:
        n_phi, order, amp = oor
        params["wheel_surface"] = WheelSurface("wheel", n_phi, order=order, amplitude_m=amp)
    el = v.connect("wheel_rail_contact", w.marker("origin"), v.track.marker("origin"), **params)
    return v.compile(), el


def hertz_hand(a_sum, b_sum, force_n):
    """Hertz (Johnson 1985, §4.2) through scipy's complete elliptic integrals: semi-axes along
    the curvature sums A (x) and B (y) and the approach, for normal force P."""
    e_star = E_PA / (2.0 * (1.0 - NU**2))
    a_maj, a_min = min(a_sum, b_sum), max(a_sum, b_sum)

    def shape(m):  # A_major/A_minor - ratio, m = e^2
        k, e = ellipk(m), ellipe(m)
        return (1.0 - m) * (k - e) / (e - (1.0 - m) * k) - a_maj / a_min

    m = brentq(shape, 1e-12, 1.0 - 1e-12, xtol=1e-15)
    k, e = ellipk(m), ellipe(m)
    major = (3.0 * force_n * (k - e) / (2.0 * math.pi * e_star * a_maj * m)) ** (1.0 / 3.0)
    minor = major * math.sqrt(1.0 - m)
    delta = 3.0 * force_n * k / (2.0 * math.pi * e_star * major)
    a_x, b_y = (major, minor) if a_sum <= b_sum else (minor, major)
    return a_x, b_y, delta


def test_static_wheel_has_the_hand_calculated_hertz_penetration():
    """A wheel at rest under its weight: N = m g / cos δ and the penetration, a and b of a hand
    calculation with curvatures taken from the profile objects."""
    model, el = wheel_model(0.0, spin=False)
    res = model.simulate(0.4, method="dopri5", rtol=1e-9, atol=1e-12)
    x = res.x[-1]
    assert abs(res["wheel.z_dot"][-1]) < 1e-6
    model.kinematics(res.t_s[-1], x)
    rec = wrc.patch_records(model, el)
    ex = wrc.contact_extras(model, el)
    assert ex["n_points"] == 1 and rec[0, cp.ACTIVE] == 1.0
    delta = rec[0, cp.CONTACT_ANGLE_RAD]
    n = rec[0, cp.NORMAL_FORCE_N]
    assert n == pytest.approx(MASS * G / math.cos(delta), rel=1e-6)
    # curvatures from the profiles (independent Python evaluation)
    y_w = rec[0, cp.Y_WHEEL_M]
    geo = GEOM.search("right", LATERAL, x[model.index("wheel.z")] - R0)[0]
    y_r = geo[7]
    wheel, rail = PAIR.wheel, PAIR.rail
    slope_w = float(wheel.slope(y_w))
    radius = R0 + float(wheel.height(y_w))
    k_wx = math.cos(math.atan(slope_w)) / radius
    k_wy = -float(wheel.curvature(y_w))
    k_ry = -float(rail.curvature(y_r))
    a_x, b_y, pen = hertz_hand(0.5 * k_wx, 0.5 * (k_wy + k_ry), n)
    assert ex["penetration_m"][0] == pytest.approx(pen, rel=2e-3)
    assert rec[0, cp.A_M] == pytest.approx(a_x, rel=2e-3)
    assert rec[0, cp.B_M] == pytest.approx(b_y, rel=2e-3)
    assert rec[0, cp.PMAX_PA] == pytest.approx(1.5 * n / (math.pi * a_x * b_y), rel=5e-3)
    assert 10e-6 < pen < 100e-6  # plausible order for 9 kN on S1002/UIC60


def test_round_wheel_rolls_steadily_without_longitudinal_force():
    """Spin free: the wheel settles at Ω = V/r_e, ξ and η vanish, the longitudinal force
    vanishes (up to the spin moment's small component about the axle), and the lateral force is
    the pure-spin force of the tangential model."""
    from railmbs.plugins.contact_kalker.fastsim import Fastsim

    speed = 30.0
    model, el = wheel_model(speed)
    out = model.integrate(0.0, 0.2, model.x0.copy(), method="dopri5", rtol=1e-8, atol=1e-11)
    x1 = out.x.copy()
    model.kinematics(0.2, x1)
    rec0 = wrc.patch_records(model, el)[0].copy()
    out2 = model.integrate(0.2, 0.3, x1, method="dopri5", rtol=1e-8, atol=1e-11, output_dt_s=0.01)
    omega = out2.out_x[:, model.index("wheel.ry_dot")]
    z = out2.out_x[:, model.index("wheel.z")]
    assert np.ptp(omega) < 1e-6 * omega.mean()
    assert np.ptp(z) < 1e-9
    xd = model.rhs(0.3, out2.x)
    assert np.max(np.abs(xd[model.n_dof :])) < 1e-4
    rec = wrc.patch_records(model, el)[0]
    assert rec[cp.ACTIVE] == 1.0
    same = [k for k in range(cp.N_FIELDS) if k != cp.WHEEL_ANGLE_RAD]  # the wheel turns on
    np.testing.assert_allclose(rec[same], rec0[same], rtol=1e-5, atol=1e-3)
    assert abs(rec[cp.XI]) < 1e-6
    assert abs(rec[cp.ETA]) < 1e-9
    n = rec[cp.NORMAL_FORCE_N]
    assert abs(rec[cp.FX_N]) < 1e-4 * n
    # torque balance about the axle: Fx r = -Mz n_y
    assert abs(rec[cp.FX_N]) < 2.0 * abs(rec[cp.MZ_NM]) / R0 + 1e-6
    ref = Fastsim().solve(
        rec[cp.A_M], rec[cp.B_M], 0.0, 0.0, rec[cp.PHI_PER_M], n, 0.3, E_PA / 2.56, NU, speed
    )
    assert rec[cp.FY_N] == pytest.approx(ref["fy_n"], rel=1e-3)
    z_end = z[-1]
    geo = GEOM.search("right", LATERAL, z_end - R0)[0]
    r_e = z_end - (geo[2] - 0.5 * geo[3] * geo[14])  # axle height above the contact point
    assert omega[-1] == pytest.approx(speed / r_e, rel=2e-6)


def test_out_of_round_wheel_excites_n_times_the_rotation_frequency():
    """Δr = A cos(n φ): the normal force oscillates at n Ω / 2π with the amplitude of the
    linearised contact (mass on the Hertz spring and damper, base excitation A):
    |F| = m ω² A |k + i c ω| / |k - m ω² + i c ω|."""
    speed, order, amp, n_phi, damping = 20.0, 5, 4e-6, 180, 10.0
    model, el = wheel_model(speed, oor=(n_phi, order, amp), damping=damping)
    dt = 5e-5
    out = model.integrate(0.0, 0.4, model.x0.copy(), method="rk4", dt_s=dt, output_dt_s=5e-4)
    keep = out.out_t_s >= 0.15
    forces, pens = [], []
    for t, x in zip(out.out_t_s[keep], out.out_x[keep]):
        model.kinematics(t, x)
        forces.append(wrc.patch_records(model, el)[0, cp.NORMAL_FORCE_N])
        pens.append(wrc.contact_extras(model, el)["penetration_m"][0])
    f = np.array(forces)
    t = out.out_t_s[keep]
    omega = out.out_x[keep, model.index("wheel.ry_dot")].mean()
    f_exc = order * omega / (2 * math.pi)
    spec = np.abs(np.fft.rfft((f - f.mean()) * np.hanning(f.size)))
    freqs = np.fft.rfftfreq(f.size, t[1] - t[0])
    peak = freqs[np.argmax(spec[1:]) + 1]
    assert peak == pytest.approx(f_exc, abs=1.5 * (freqs[1] - freqs[0]))
    # amplitude at the excitation frequency (least squares) against the linearised contact
    w = 2 * math.pi * f_exc
    basis = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, f, rcond=None)
    amp_f = math.hypot(coef[0], coef[1])
    n0 = coef[2]
    k = 1.5 * n0 / float(np.mean(pens))  # dN/dδ of N ~ δ^1.5
    c = damping * n0
    m = MASS
    ref = m * w**2 * amp * abs(complex(k, c * w)) / abs(complex(k - m * w**2, c * w))
    assert amp_f == pytest.approx(ref, rel=0.02)
    assert f.min() > 0.0


def test_wheelset_dropped_onto_the_track_settles_without_nan():
    """A free wheelset (x locked) dropped from 1 mm above the rails: contact opens and closes
    (lift-off gives zero force), no NaN, and it comes to rest on both rails with the weight
    carried by the contacts."""
    v = railmbs.Vehicle(speed_m_s=10.0)
    ws = v.add_body(
        "ws",
        mass_kg=1800.0,
        inertia_kg_m2=[1100.0, 120.0, 1100.0],
        position_m=[0.0, 0.0, R0 + 0.001],
        angle_rates_rad_s=[0.0, 0.0, 10.0 / R0],
        rotation_sequence="zxy",
        locked=["x", "y", "rz"],
    )
    els = [
        v.connect(
            "wheel_rail_contact",
            ws.add_marker(f"wheel_{side}", [0, sign * 0.75, 0]),
            v.track.marker("origin"),
            side=side,
            normal_damping_s_m=30.0,
            name=side,
        )
        for side, sign in (("right", -1.0), ("left", 1.0))
    ]
    model = v.compile()
    res = model.simulate(0.5, method="dopri5", rtol=1e-7, atol=1e-10, output_dt_s=0.005)
    assert np.all(np.isfinite(res.x))
    kin = model.kinematics(res.t_s[-1], res.x[-1])
    assert np.all(np.isfinite(model.aux))
    fz = sum(kin["load"][model.marker_index[e.markers[0].key], 2] for e in els)
    assert fz == pytest.approx(1800.0 * G, rel=1e-3)
    # it was in flight at first: the first outputs carry no contact force
    model.kinematics(0.0, model.x0)
    for e in els:
        assert np.all(wrc.patch_records(model, e)[:, cp.ACTIVE] == 0.0)
