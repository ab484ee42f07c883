"""The ``wheel_rail_contact`` force element: kinematics of the chain, balance, records, errors.

Each test evaluates the compiled model at given states (no time integration); closed forms as in
test_contact_creepage.py (Garg & Dukkipati 1984, ch. 5; Kalker 1990).
"""

from __future__ import annotations

import math
import types

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import railmbs
from railmbs.core.errors import InputError
from railmbs.core.hookspecs import hookimpl
from railmbs.core.registry import registry
from railmbs.plugins.contact_kalker import element as wrc
from railmbs.plugins.contact_kalker.geometry import ContactGeometry
from railmbs.plugins.profiles import s1002_profile, uic60_profile
from railmbs.plugins.profiles.pair import WheelRailPair
from railmbs.rail import contact_patch as cp
from railmbs.rail.kalker import kalker_coefficients

R0 = 0.46
G_STEEL = 2.1e11 / (2 * 1.28)
PAIR = WheelRailPair(s1002_profile(), uic60_profile())
GEOM = ContactGeometry(PAIR, near_gap_m=1.0)


@pytest.fixture(scope="module", autouse=True)
def element_type():
    """Register the element through a throw-away plugin unless the plugin provides it."""
    if "wheel_rail_contact" in registry().force_elements:
        yield
        return
    mod = types.ModuleType("wrc_test_plugin")
    mod.railmbs_force_elements = hookimpl(lambda: wrc.force_element_types())
    name = railmbs.register_plugin(mod, name="wrc_test_plugin")
    yield
    railmbs.unregister_plugin(name)


def touch_vertical(lateral_m, yaw_rad=0.0, roll_rad=0.0, pen_m=5e-5):
    """Vertical offset of a rigid wheelset pose at which the less loaded wheel penetrates by
    ``pen_m`` (rigid geometric search of the geometry module)."""
    vert = 0.0
    for _ in range(6):
        pens = [
            GEOM.search(side, lateral_m, vert, roll_rad, yaw_rad)[:, 3].max()
            for side in ("right", "left")
        ]
        vert += min(pens) - pen_m
    return vert


def wheelset_model(
    speed=30.0,
    lateral=0.0,
    vertical=None,
    yaw=0.0,
    roll=0.0,
    spin=0.0,
    spin_rate=None,
    velocity=(0.0, 0.0, 0.0),
    yaw_rate=0.0,
    rail_body=None,
    **contact,
):
    v = railmbs.Vehicle(speed_m_s=speed)
    if vertical is None:
        vertical = touch_vertical(lateral, yaw, roll)
    pos = np.array([0.0, lateral, R0 + vertical])
    vel = np.array(velocity, dtype=float)
    angles = [yaw, roll, spin]
    if rail_body is not None:  # the whole scene moved by the rail's rigid motion
        shift, psi_r = rail_body
        rz = np.array(
            [
                [math.cos(psi_r), -math.sin(psi_r), 0],
                [math.sin(psi_r), math.cos(psi_r), 0],
                [0, 0, 1],
            ]
        )
        pos = rz @ pos + np.asarray(shift)
        vel = rz @ vel
        angles[0] += psi_r
        rail = v.add_body(
            "rail",
            mass_kg=100.0,
            inertia_kg_m2=[1.0, 1.0, 1.0],
            position_m=shift,
            angles_rad=[psi_r, 0, 0],
            gravity=False,
        )
        rail_marker = rail.add_marker("top")
    else:
        rail_marker = v.track.marker("origin")
    ws = v.add_body(
        "ws",
        mass_kg=1800.0,
        inertia_kg_m2=[1100.0, 120.0, 1100.0],
        position_m=pos,
        angles_rad=angles,
        velocity_m_s=vel,
        angle_rates_rad_s=[yaw_rate, 0.0, speed / R0 if spin_rate is None else spin_rate],
        rotation_sequence="zxy",
    )
    wr = ws.add_marker("wheel_right", [0, -0.75, 0])
    wl = ws.add_marker("wheel_left", [0, 0.75, 0])
    er = v.connect("wheel_rail_contact", wr, rail_marker, side="right", name="right", **contact)
    el = v.connect("wheel_rail_contact", wl, rail_marker, side="left", name="left", **contact)
    model = v.compile()
    kin = model.kinematics(0.0, model.x0)
    return model, kin, er, el


def effective_radius(rec, vertical):
    """Axle height above the contact point p = p_rail - δ n / 2 (midway between the surfaces,
    the element's documented convention) for a wheelset without roll and yaw."""
    return R0 + vertical - (rec[2] - 0.5 * rec[3] * rec[14])


def active(model, element):
    rec = wrc.patch_records(model, element)
    return rec[rec[:, cp.ACTIVE] > 0.5]


# --------------------------------------------------------------------------------- kinematics


def test_pure_rolling_of_a_wheelset_has_zero_creepage():
    """At Ω = V0/r_e both creepages vanish and no longitudinal force acts; r_e = r - δ/2, the
    geometric rolling radius less half the penetration (the contact point lies midway between
    the surfaces); the spin is the cone term Ω sin δ / V = sin δ / r_e (+right, -left)."""
    lateral = 0.002  # one contact point per wheel
    vert = touch_vertical(lateral)
    for side, sign in (("right", 1), ("left", -1)):
        geo = GEOM.search(side, lateral, vert)
        radius, delta = effective_radius(geo[0], vert), geo[0, 4]
        assert radius == pytest.approx(geo[0, 5] - 0.5 * geo[0, 3], abs=1e-6)
        model, _, er, el = wheelset_model(lateral=lateral, vertical=vert, spin_rate=30.0 / radius)
        p = active(model, er if side == "right" else el)
        assert p.shape[0] == 1
        assert abs(p[0, cp.XI]) < 1e-12
        assert abs(p[0, cp.ETA]) < 1e-9
        assert p[0, cp.CONTACT_ANGLE_RAD] == pytest.approx(delta, rel=1e-9)
        assert p[0, cp.PHI_PER_M] == pytest.approx(sign * math.sin(delta) / radius, rel=1e-6)
        assert abs(p[0, cp.FX_N]) < 1e-5 * p[0, cp.NORMAL_FORCE_N]
        # pure spin: Fy = -G (ab)^1.5 C23 φ (Kalker 1967), towards the field side on both wheels
        assert p[0, cp.FY_N] * sign < 0.0


@pytest.mark.parametrize("slip", [1e-5, -2e-3])
def test_prescribed_longitudinal_slip(slip):
    """Ω r_e = V0 (1 - ξ): ξ = Δv/V0 on both wheels. The tangential model receives the
    element's a, b, ξ, η, φ and N: the linear model gives Kalker's Fx = -G a b C11 ξ
    (Kalker 1967) exactly, FASTSIM equals a direct call of the model."""
    from railmbs.plugins.contact_kalker.fastsim import Fastsim

    lateral = 0.002
    vert = touch_vertical(lateral)
    radii = {s: effective_radius(GEOM.search(s, lateral, vert)[0], vert) for s in ("right", "left")}
    for side in ("right", "left"):
        spin = 30.0 * (1.0 - slip) / radii[side]
        for tangential in ("fastsim", "linear"):
            model, kin, er, el = wheelset_model(
                lateral=lateral, vertical=vert, spin_rate=spin, tangential=tangential
            )
            p = active(model, er if side == "right" else el)[0]
            assert p[cp.XI] == pytest.approx(slip, rel=1e-6)
            assert abs(p[cp.ETA]) < 1e-12
            a, b, n = p[cp.A_M], p[cp.B_M], p[cp.NORMAL_FORCE_N]
            if tangential == "linear":
                c11 = kalker_coefficients(a / b, 0.28)[0]
                assert p[cp.FX_N] == pytest.approx(-G_STEEL * a * b * c11 * slip, rel=1e-9)
            else:
                ref = Fastsim().solve(
                    a, b, p[cp.XI], p[cp.ETA], p[cp.PHI_PER_M], n, 0.3, G_STEEL, 0.28, 30.0
                )
                assert p[cp.FX_N] == pytest.approx(ref["fx_n"], rel=1e-9)
                assert p[cp.FY_N] == pytest.approx(ref["fy_n"], rel=1e-9)
                assert p[cp.MZ_NM] == pytest.approx(ref["mz_n_m"], rel=1e-9)
                assert p[cp.FRICTIONAL_POWER_LOCAL_W] == pytest.approx(
                    ref["frictional_power_w"], rel=1e-9
                )
            assert p[cp.FX_N] * slip < 0.0  # braking (slip > 0): force on the wheel backwards


def test_lateral_creepage_of_a_yawed_wheelset():
    """Yaw ψ at rolling: η = -ψ / cos δ to first order (the geometry shifts the contact point
    forward, which keeps the relative velocity tangent)."""
    lateral, yaw = 0.002, 2e-3
    vert = touch_vertical(lateral, yaw)
    radii = {}
    for s in ("right", "left"):
        g = GEOM.search(s, lateral, vert, 0.0, yaw)[0]
        radii[s] = g[5] - 0.5 * g[3]
    for side in ("right", "left"):
        model, kin, er, el = wheelset_model(
            lateral=lateral, vertical=vert, yaw=yaw, spin_rate=30.0 / radii[side]
        )
        p = active(model, er if side == "right" else el)[0]
        delta = p[cp.CONTACT_ANGLE_RAD]
        assert p[cp.ETA] == pytest.approx(-yaw / math.cos(delta), rel=0.01)
        # rolling at Ω r = V0 leaves a longitudinal creepage of second order in ψ only (the
        # wheel runs along its own direction, the rail along the track)
        assert abs(p[cp.XI]) < yaw**2
        assert p[cp.FY_N] > 0.0  # opposes the creepage


def test_lateral_velocity_and_yaw_rate():
    """ẏ and ψ̇ at zero yaw: the wheel does not follow the surface vertically, so
    η = ẏ cos δ / V and φ = ψ̇ cos δ / V ± Ω sin δ / V (pure rolling otherwise), where the
    wheel centre travels at V = V0 - ψ̇ y_w over the rail."""
    lateral, y_dot, psi_dot = 0.002, 0.05, 0.3
    vert = touch_vertical(lateral)
    geo = GEOM.search("left", lateral, vert)[0]
    model, kin, er, el = wheelset_model(
        lateral=lateral,
        vertical=vert,
        spin_rate=30.0 / effective_radius(geo, vert),
        velocity=(0.0, y_dot, 0.0),
        yaw_rate=psi_dot,
    )
    p = active(model, el)[0]
    delta = geo[4]  # left wheel: contact angle positive towards the flange
    # the yaw rate moves the left wheel (marker at y_w) backwards by psi_dot y_w: it travels
    # over the rail at V = V0 - psi_dot y_w, and the wheel surface slips by -psi_dot y_w
    y_w = 0.75  # marker position relative to the wheelset's reference point
    speed = 30.0 - psi_dot * y_w
    assert p[cp.SPEED_M_S] == pytest.approx(speed, rel=1e-9)
    assert p[cp.ETA] == pytest.approx(y_dot * math.cos(delta) / speed, rel=1e-6)
    # the surface point in contact (at y_p, midway between the surfaces) runs backwards by
    # psi_dot (y_p - y_ws)
    y_p = geo[1] - 0.5 * geo[3] * geo[13]
    assert p[cp.XI] == pytest.approx(-psi_dot * (y_p - lateral) / speed, rel=1e-7)
    spin_ref = (
        psi_dot * math.cos(delta) / speed
        - math.sin(delta) * (30.0 / effective_radius(geo, vert)) / speed
    )
    assert p[cp.PHI_PER_M] == pytest.approx(spin_ref, rel=2e-3)


def test_wheel_angle_from_the_marker_rotation():
    """WHEEL_ANGLE = spin angle of the wheel (mod 2π) plus the point's angle θ (0 without yaw)."""
    for spin in (1.0, 7.5, -2.0):
        model, kin, er, el = wheelset_model(lateral=0.002, spin=spin)
        for elem in (er, el):
            p = active(model, elem)[0]
            assert p[cp.WHEEL_ANGLE_RAD] == pytest.approx(spin % (2 * math.pi), abs=1e-9)


def test_record_fields_are_consistent():
    model, kin, er, el = wheelset_model(lateral=-0.003, yaw=1e-3, spin_rate=30.0 / 0.461)
    for elem in (er, el):
        for p in active(model, elem):
            n, a, b = p[cp.NORMAL_FORCE_N], p[cp.A_M], p[cp.B_M]
            assert p[cp.AREA_M2] == pytest.approx(math.pi * a * b, rel=1e-12)
            assert p[cp.PMAX_PA] == pytest.approx(1.5 * n / (math.pi * a * b), rel=1e-12)
            v = p[cp.SPEED_M_S]
            assert v == pytest.approx(30.0, rel=1e-3)
            power = abs(v * (p[cp.FX_N] * p[cp.XI] + p[cp.FY_N] * p[cp.ETA]))
            assert p[cp.FRICTIONAL_POWER_W] == pytest.approx(power, rel=1e-12)
            assert p[cp.FRICTIONAL_POWER_LOCAL_W] >= 0.0
            assert math.hypot(p[cp.FX_N], p[cp.FY_N]) <= 0.3 * n * (1 + 1e-9)
            assert p[cp.MU] == 0.3
            assert 0.0 <= p[cp.SLIP_AREA_SHARE] <= 1.0


# --------------------------------------------------------------------------------- balance


@settings(max_examples=12, deadline=None, derandomize=True)
@given(
    st.floats(-0.008, 0.006),
    st.floats(-0.006, 0.006),
    st.floats(-1e-4, 1e-4),
    st.floats(-0.2, 0.2),
    st.floats(-0.3, 0.3),
    st.floats(60.0, 70.0),
    st.sampled_from(["fastsim", "linear", "polach"]),
)
def test_loads_are_equal_and_opposite(lateral, yaw, roll, y_dot, yaw_rate, spin_rate, model_name):
    """Forces sum to zero and moments about the origin balance (railmbs.testing contract)."""
    vert = touch_vertical(lateral, yaw, roll, pen_m=8e-5)
    model, kin, er, el = wheelset_model(
        lateral=lateral,
        vertical=vert,
        yaw=yaw,
        roll=roll,
        velocity=(0.0, y_dot, 0.01),
        yaw_rate=yaw_rate,
        spin_rate=spin_rate,
        rail_body=((0.0, 0.01, -0.002), 0.01),
        tangential=model_name,
    )
    loaded = 0
    for elem in (er, el):
        i, j = (model.marker_index[m.key] for m in elem.markers)
        # loads of this element alone: the two elements share the rail marker
        f_w = kin["load"][i]
        loaded += active(model, elem).shape[0]
        assert np.all(np.isfinite(f_w))
    i_r = model.marker_index[er.markers[0].key]
    i_l = model.marker_index[el.markers[0].key]
    j = model.marker_index[er.markers[1].key]
    F = kin["load"][[i_r, i_l, j], :3]
    T = kin["load"][[i_r, i_l, j], 3:]
    p = kin["pos"][[i_r, i_l, j]]
    scale = max(1.0, np.abs(F).max())
    assert loaded >= 2 and np.abs(F[:2]).max() > 1e3
    np.testing.assert_allclose(F.sum(axis=0), 0.0, atol=1e-9 * scale)
    moment = T.sum(axis=0) + np.cross(p, F).sum(axis=0)
    np.testing.assert_allclose(moment, 0.0, atol=1e-9 * scale * 2.0)


def test_rigid_motion_of_rail_and_wheelset_changes_nothing():
    """Moving the rail body and the wheelset by the same rigid motion (rail frame convention)
    leaves every patch record unchanged."""
    args = {"lateral": 0.003, "yaw": 1e-3, "spin_rate": 64.0, "velocity": (0.0, 0.02, 0.0)}
    vert = touch_vertical(0.003, 1e-3)
    m0, _, er0, el0 = wheelset_model(vertical=vert, rail_body=((0, 0, 0), 0.0), **args)
    m1, _, er1, el1 = wheelset_model(vertical=vert, rail_body=((0.1, 0.004, -0.003), 0.02), **args)
    for a, b in ((er0, er1), (el0, el1)):
        np.testing.assert_allclose(
            wrc.patch_records(m1, b), wrc.patch_records(m0, a), rtol=1e-7, atol=1e-9
        )


# --------------------------------------------------------------------------------- lift-off


def test_lift_off_gives_zero_force_not_nan():
    model, kin, er, el = wheelset_model(vertical=0.004)
    assert np.all(np.isfinite(model.aux))
    for elem in (er, el):
        assert np.all(wrc.patch_records(model, elem)[:, cp.ACTIVE] == 0.0)
        assert np.all(wrc.patch_records(model, elem)[:, cp.NORMAL_FORCE_N] == 0.0)
        i = model.marker_index[elem.markers[0].key]
        assert np.all(kin["load"][i] == 0.0)
        assert wrc.contact_extras(model, elem)["status"] == 0
    wrc.check_status(model, er)


def test_implausible_penetration_is_reported():
    model, kin, er, el = wheelset_model(vertical=-0.008)
    ex = wrc.contact_extras(model, er)
    assert ex["status"] == -2
    with pytest.raises(InputError, match="implausible penetration"):
        wrc.check_status(model, er)


# --------------------------------------------------------------------------------- bad input


def _connect(**kw):
    v = railmbs.Vehicle(speed_m_s=10.0)
    ws = v.add_body("ws", mass_kg=10.0, inertia_kg_m2=[1.0, 1.0, 1.0])
    m = ws.add_marker("w", [0, 0.75, 0])
    params = {"side": "left", **kw}
    return v, v.connect("wheel_rail_contact", m, v.track.marker("origin"), **params)


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"side": "middle"}, "'side'"),
        ({"mu": 0.0}, "'mu'"),
        ({"mu": float("nan")}, "'mu'"),
        ({"tangential": "magic"}, "'tangential'"),
        ({"poisson": 0.7}, "'poisson'"),
        ({"wheel_profile": "UIC60"}, "'wheel_profile'"),
        ({"rail_profile": "nope"}, "'rail_profile'"),
        ({"gauge_m": 0.1}, "'gauge_m'"),
        ({"colour": "red"}, "'colour'"),
        ({"wheel_surface": "radius_deviation_m.w"}, "'wheel_surface'"),
        ({"tangential_parameters": {"nx": 0}}, "'nx'"),
        ({"tangential_parameters": {"colour": 1}}, "'tangential_parameters'"),
        ({"tangential": "linear", "fastsim_nx": 10}, "'fastsim_nx'"),
        ({"normal_damping_s_m": -1.0}, "'normal_damping_s_m'"),
    ],
)
def test_bad_parameters_name_the_field(kw, field):
    with pytest.raises(InputError, match=field):
        _connect(**kw)


def test_speed_comes_from_the_vehicle():
    v, el = _connect()
    assert el.params["speed_m_s"] == v.speed_m_s


def test_a_second_surface_of_the_same_wheel_is_refused():
    v, el = _connect(wheel_surface=railmbs.WheelSurface("w", 36))
    m = v.body("ws").add_marker("other", [0, 0.75, 0])
    with pytest.raises(InputError, match=r"declared already by WheelSurface\(wheel='w'"):
        v.connect(
            "wheel_rail_contact",
            m,
            v.track.marker("origin"),
            side="left",
            wheel_surface=railmbs.WheelSurface("w", 72),
        )


def test_force_element_types_hook():
    types_ = wrc.force_element_types()
    assert set(types_) == {"wheel_rail_contact"}
    assert types_["wheel_rail_contact"].n_aux({}) == wrc.N_AUX
    assert wrc.N_AUX == wrc.MAX_POINTS * cp.N_FIELDS + wrc.N_EXTRA


# --------------------------------------------------------------------------------- radius map


def _map_model(samples, **kw):
    v = railmbs.Vehicle(speed_m_s=30.0)
    lateral = 0.002
    vert = touch_vertical(lateral)
    ws = v.add_body(
        "ws",
        mass_kg=1800.0,
        inertia_kg_m2=[1100.0, 120.0, 1100.0],
        position_m=[0.0, lateral, R0 + vert],
        angle_rates_rad_s=[0.0, 0.0, 65.0],
        rotation_sequence="zxy",
    )
    m = ws.add_marker("wheel_right", [0, -0.75, 0])
    extra = {}
    if samples is not None:
        n_y = kw.pop("n_y", 1)
        extra["wheel_surface"] = railmbs.WheelSurface(
            "wr", len(samples) // n_y, n_y, initial_m=samples, **kw
        )
    el = v.connect(
        "wheel_rail_contact", m, v.track.marker("origin"), side="right", name="c", **extra
    )
    model = v.compile()
    model.kinematics(0.0, model.x0)
    return model, el


def test_radius_map_shifts_the_profile_radially():
    """A uniform Δr raises the penetration by Δr cos δ_r (the profile moved as a whole, paper
    Fig. 7); with two lateral strips the shift is interpolated at the point's y_wheel."""
    m0, e0 = _map_model(None)
    pen0 = wrc.contact_extras(m0, e0)["penetration_m"][0]
    rec0 = wrc.patch_records(m0, e0)[0]
    normal_angle = rec0[cp.CONTACT_ANGLE_RAD] + PAIR.inclination_rad  # in the rail frame
    d = 1e-5
    m1, e1 = _map_model(np.full(36, d))
    pen1 = wrc.contact_extras(m1, e1)["penetration_m"][0]
    assert pen1 - pen0 == pytest.approx(d * math.cos(normal_angle), rel=1e-3)
    assert wrc.patch_records(m1, e1)[0, cp.NORMAL_FORCE_N] > rec0[cp.NORMAL_FORCE_N]
    # two strips centred at -10 mm and +10 mm of the wheel profile: linear in between
    strips = np.tile([0.0, 2e-5], 36)
    m2, e2 = _map_model(strips, n_y=2, band_width_m=0.04)
    y_w = rec0[cp.Y_WHEEL_M]
    dr = 2e-5 * min(max((y_w + 0.02) / 0.02 - 0.5, 0.0), 1.0)
    pen2 = wrc.contact_extras(m2, e2)["penetration_m"][0]
    assert pen2 - pen0 == pytest.approx(dr * math.cos(normal_angle), rel=2e-3)
