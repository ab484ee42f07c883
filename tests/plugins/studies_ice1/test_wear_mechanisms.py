"""Mechanisms of steady creepage in the ICE 1 model against hand calculations.

The freely rolling, centred wheelset has almost no steady creepage (docs/studies.md). Each
model option that supplies one is checked here against a hand calculation of its steady
creepage, force and frictional power, and the steady wear against the paper's eq. 18:

* prescribed spin: a viscous governor at Omega = V0 / r_ref; with the loaded rolling radius
  r_roll (measured as V0 / Omega_free of the free-rolling wheelset) the longitudinal creepage
  follows from the governor's moment balance d (Omega - omega) = 2 F_x r_roll and Kalker's
  linear theory F_lin = G a b c11 xi (Kalker 1967; Johnson, Contact Mechanics, 1985, §8.4),
  saturated by Shen, Hedrick & Elkins (1983): F = mu N (u - u^2/3 + u^3/27), u = F_lin/(mu N);
* braking torque T: F_x = T / (2 r_roll) per wheel (moment balance), xi from the same law;
* yaw misalignment psi: lateral creepage eta = psi_ws (kinematics of a yawed wheelset rolling
  straight, Wickens, Fundamentals of Rail Vehicle Dynamics, 2003, §2.3).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from railmbs.core.results import Result
from railmbs.core.runner import execute
from railmbs.core.statics import static_equilibrium
from railmbs.plugins.contact_kalker.element import patch_records
from railmbs.plugins.studies_ice1 import parameters as P
from railmbs.plugins.studies_ice1.scenarios import ice1
from railmbs.plugins.wear_frictional_power.deposit import DENSITY_KG_M3
from railmbs.plugins.wear_frictional_power.krause_poll import (
    K_MILD_KG_PER_J,
    K_SEVERE_KG_PER_J,
    THRESHOLD_W_M2,
)
from railmbs.rail import contact_patch as cp
from railmbs.rail.kalker import kalker_coefficients

sys.path.insert(0, str(Path(__file__).parent))  # the short-run helpers of test_ice1_model

WHEELS = ("wheel_left", "wheel_right")
T_SETTLE = 0.3  # s, a few time constants of the slowest creep/suspension transient
G_PA = P.STEEL_E_PA / (2 * (1 + P.STEEL_NU))


def _steady(**kw):
    scen = ice1(oor_amplitude_m=0.0, name="mechanism", **kw)
    model = scen.vehicle.compile()
    x = static_equilibrium(model, **scen.equilibrium)
    res = model.simulate(T_SETTLE, method="rk4", dt_s=1e-4, x0=x)
    xe = np.asarray(res.x[-1])
    model.rhs(T_SETTLE, xe)  # the records of the final state
    recs = {}
    for w in WHEELS:
        el = next(e for e in scen.vehicle.elements if e.name == f"contact_{w}")
        rec = patch_records(model, el)
        recs[w] = rec[int(np.argmax(rec[:, cp.NORMAL_FORCE_N]))].copy()
    return scen, model, xe, recs


def _she(f_lin, mu_n):
    """Shen-Hedrick-Elkins saturation of a linear creep force [N]."""
    u = f_lin / mu_n
    return mu_n * (u - u**2 / 3 + u**3 / 27) if u < 3.0 else mu_n


def _xi_of_force(f, c, mu_n):
    """Creepage [-] whose saturated force is ``f`` [N] (inverse of _she on its rising part)."""
    from scipy.optimize import brentq

    return brentq(lambda xi: _she(c * xi, mu_n) - f, 0.0, 3.0 * mu_n / c)


def _kalker_c11(rec):
    a, b = rec[cp.A_M], rec[cp.B_M]
    c11, _, _ = kalker_coefficients(a / b, P.STEEL_NU)
    return G_PA * a * b * c11


@pytest.fixture(scope="module")
def free():
    return _steady()


def test_free_rolling_has_almost_no_creepage(free):
    scen, model, x, recs = free
    for rec in recs.values():
        assert abs(rec[cp.XI]) < 1e-5
        assert rec[cp.FRICTIONAL_POWER_W] < 5.0  # W: the gap of the paper-wear issue


def test_prescribed_spin_creepage_by_hand(free):
    scen0, model0, x0, _ = free
    v0 = scen0.vehicle.speed_m_s
    r0 = P.WHEEL_RADIUS_M
    omega_free = x0[model0.index("wheelset.ry_dot")]
    r_roll = v0 / omega_free  # loaded rolling radius [m]
    assert 0.0 < r0 - r_roll < 1e-3  # the loaded wheel rolls on a slightly smaller radius
    d = 2.0e6
    scen, model, x, recs = _steady(spin="prescribed", spin_governor_damping_n_m_s_rad=d)
    omega_ref = v0 / r0
    c = np.mean([_kalker_c11(r) for r in recs.values()])
    mu_n = P.FRICTION_COEFFICIENT * np.mean([r[cp.NORMAL_FORCE_N] for r in recs.values()])
    from scipy.optimize import brentq

    # governor balance d (omega - Omega) = 2 r_roll F(xi), xi = 1 - omega r_roll / V0 > 0:
    # the wheel turns slower than it would roll, and the creep forces drive it
    def balance(om):
        xi = 1.0 - om * r_roll / v0
        return d * (om - omega_ref) - 2 * r_roll * _she(c * xi, mu_n)

    omega_hand = brentq(balance, omega_ref, v0 / r_roll)
    xi_hand = 1.0 - omega_hand * r_roll / v0
    omega = x[model.index("wheelset.ry_dot")]
    fx = np.array([recs[w][cp.FX_N] for w in WHEELS])
    for w in WHEELS:
        rec = recs[w]
        assert rec[cp.XI] == pytest.approx(xi_hand, rel=0.03)
        assert abs(rec[cp.FX_N]) == pytest.approx(_she(c * rec[cp.XI], mu_n), rel=0.03)
        # frictional power P_R = F . nu (paper eq. 14) by hand from the record
        p_hand = v0 * abs(rec[cp.FX_N] * rec[cp.XI] + rec[cp.FY_N] * rec[cp.ETA])
        assert rec[cp.FRICTIONAL_POWER_W] == pytest.approx(p_hand, rel=0.02)
        assert rec[cp.FRICTIONAL_POWER_W] > 50.0  # W: 100x the free-rolling wheelset
    # the governor's moment equals the creep moment of the two wheels
    assert d * (omega - omega_ref) == pytest.approx(np.sum(np.abs(fx)) * r_roll, rel=0.02)


def _braked_revolution(t_brake):
    """Records of both wheels at every step of one wheel revolution after settling under a
    braking torque ``t_brake`` [N m] (arrays ``fx``, ``xi`` per wheel)."""
    scen = ice1(oor_amplitude_m=0.0, name="mechanism", brake_torque_n_m=t_brake)
    model = scen.vehicle.compile()
    x = static_equilibrium(model, **scen.equilibrium)
    res = model.simulate(T_SETTLE, method="rk4", dt_s=1e-4, x0=x)
    x = np.asarray(res.x[-1])
    steps = int(round(2 * np.pi * P.WHEEL_RADIUS_M / scen.vehicle.speed_m_s / 1e-4))
    rev = model.simulate(steps * 1e-4, method="rk4", dt_s=1e-4, x0=x, output_dt_s=1e-4)
    els = {w: next(e for e in scen.vehicle.elements if e.name == f"contact_{w}") for w in WHEELS}
    out = {w: {"fx": [], "xi": []} for w in WHEELS}
    for t, xs in zip(rev.t_s[:-1], rev.x[:-1]):
        model.rhs(float(t), np.asarray(xs))
        for w, el in els.items():
            rec = patch_records(model, el)
            k = int(np.argmax(rec[:, cp.NORMAL_FORCE_N]))
            out[w]["fx"].append(rec[k, cp.FX_N])
            out[w]["xi"].append(rec[k, cp.XI])
    return scen, model, x, {w: {k: np.array(v) for k, v in d.items()} for w, d in out.items()}


@pytest.fixture(scope="module")
def braked():
    return _braked_revolution(1000.0)


def test_braking_torque_force_and_creepage_by_hand(free, braked):
    """The moment balance T = sum Fx r_roll and the saturated Kalker law over one revolution."""
    t_brake = 1000.0
    scen, model, x, rev = braked
    scen0, model0, x0, _ = free
    omega_free = x0[model0.index("wheelset.ry_dot")]
    assert x[model.index("wheelset.ry_dot")] < omega_free  # it brakes
    r_roll = scen.vehicle.speed_m_s / omega_free
    f_hand = t_brake / (2 * r_roll)
    _, _, _, recs = _steady(brake_torque_n_m=t_brake)
    for w in WHEELS:
        assert abs(np.mean(rev[w]["fx"])) == pytest.approx(f_hand, rel=0.02)
        rec = recs[w]
        mu_n = P.FRICTION_COEFFICIENT * rec[cp.NORMAL_FORCE_N]
        assert abs(np.mean(rev[w]["xi"])) == pytest.approx(
            _xi_of_force(f_hand, _kalker_c11(rec), mu_n), rel=0.05
        )


def test_braking_torque_gives_steady_rolling(braked):
    """A constant braking torque gives a steady creep force: within 5 % over a revolution
    (a moment as spring-damper preload on the spinning wheelset was scaled by cos of the spin
    angle, a torque with zero mean and a +-100 % creep force at one per revolution)."""
    _, _, _, rev = braked
    for w in WHEELS:
        fx = rev[w]["fx"]
        assert np.ptp(fx) < 0.05 * abs(np.mean(fx))


def test_yaw_misalignment_gives_lateral_creepage_of_the_yaw_angle():
    psi = 2.0e-4  # rad
    scen, model, x, recs = _steady(yaw_misalignment_rad=psi)
    psi_ws = x[model.index("wheelset.rz")]
    # the primary suspension holds the wheelset close to its seat's angle
    assert psi_ws == pytest.approx(psi, rel=0.15)
    for rec in recs.values():
        assert abs(rec[cp.ETA]) == pytest.approx(abs(psi_ws), rel=0.10)
        assert rec[cp.FRICTIONAL_POWER_W] > 5.0


def test_steady_wear_of_prescribed_spin_equals_eq_18_by_hand(tmp_path):
    """One window of the slow loop against eq. 18 with the steady frictional power."""
    scen = ice1(
        oor_amplitude_m=0.0,
        name="spin-wear",
        spin="prescribed",
        n_bar_revolutions=2.0,
        settle_s=T_SETTLE,
    )
    path = tmp_path / "spin.h5"
    execute(scen, path, windows=2)
    res = Result(path)
    model = scen.vehicle.compile()
    x = static_equilibrium(model, **scen.equilibrium)
    xe = np.asarray(model.simulate(T_SETTLE, method="rk4", dt_s=1e-4, x0=x).x[-1])
    model.rhs(T_SETTLE, xe)
    v0 = scen.vehicle.speed_m_s
    for w in WHEELS:
        el = next(e for e in scen.vehicle.elements if e.name == f"contact_{w}")
        rec = patch_records(model, el)
        rec = rec[int(np.argmax(rec[:, cp.NORMAL_FORCE_N]))]
        p = rec[cp.FRICTIONAL_POWER_W]
        area = np.pi * rec[cp.A_M] * rec[cp.B_M]
        k = K_SEVERE_KG_PER_J if p > THRESHOLD_W_M2 * area else K_MILD_KG_PER_J
        # eq. 18: radius loss per pass Δr = k P_R / (rho b_i V0), b_i = 2b the contact width;
        # one window rolls V0 * window_s, i.e. that / (2 pi r0) passes, scaled by c_w
        passes = v0 * scen.window_s / (2 * np.pi * P.WHEEL_RADIUS_M)
        dr_hand = scen.processes[0].c_w * passes * k * p / (DENSITY_KG_M3 * 2 * rec[cp.B_M] * v0)
        maps = res.slow(f"radius_deviation_m.{w}")
        dr = -(maps[-1] - maps[-2]).mean()
        assert dr == pytest.approx(dr_hand, rel=0.05)


# ----------------------------------------------------------------------- calibrated set
PAPER_REFERENCE = Path(__file__).with_name("data") / "paper_set_reference.json"
PAPER_SCENARIO = "ice1-paper-oor2"


def paper_short_summary(tmp_path, **overrides):
    """Short run of the calibrated order-2 scenario (the calibration's own figure)."""
    from test_ice1_model import _short_summary

    return _short_summary(PAPER_SCENARIO, tmp_path, **overrides)


def test_calibrated_set_matches_its_stored_reference(tmp_path):
    from test_ice1_model import _compare

    got = paper_short_summary(tmp_path)
    ref = json.loads(PAPER_REFERENCE.read_text())[PAPER_SCENARIO]
    _compare(got, ref, rtol=1e-4)
    assert all(got[w]["mass_loss_kg"] > 0 for w in WHEELS)


def test_reference_tolerance_catches_a_10_percent_change_of_the_calibrated_parameter(tmp_path):
    from test_ice1_model import _compare

    from railmbs.plugins.studies_ice1.scenarios import CALIBRATED_PARAMETER, CALIBRATIONS

    ref = json.loads(PAPER_REFERENCE.read_text())[PAPER_SCENARIO]
    key, value = CALIBRATED_PARAMETER, CALIBRATIONS["paper"][CALIBRATED_PARAMETER]
    got = paper_short_summary(tmp_path, **{key: 1.1 * value})
    with pytest.raises(AssertionError):
        _compare(got, ref, rtol=1e-4)


def test_rolling_governor_rate_follows_the_mean_worn_radius():
    """Kernel by hand: torque d (V0 / (r_ref + mean dr) - omega) with dr the two maps' mean."""
    from railmbs.plugins.bodies_flexible.spin_drive import MAX_MAPS, spin_drive_kernel

    v0, r_ref, d, omega = 70.0, 0.46, 2.0e6, 152.0
    n = 36
    slow = np.concatenate([np.full(n, -1.0e-4), np.linspace(-3e-4, -1e-4, n)])
    mean_dr = slow.mean()
    ei = np.array([[0, 1, 2, 0, 0, n, n, n]], dtype=np.int64)
    assert ei.shape[1] == 4 + 2 * MAX_MAPS
    ef = np.array([[0.0, d, 0.0, v0, r_ref]])
    mk_rot = np.eye(3)[None].copy()
    mk_omg = np.array([[0.0, omega, 0.0]])
    load = np.zeros((1, 6))
    aux = np.zeros(1)
    z = np.zeros((1, 3))
    spin_drive_kernel(0.0, ei, ef, z, mk_rot, z, mk_omg, load, slow, aux)
    assert load[0, 4] == pytest.approx(d * (v0 / (r_ref + mean_dr) - omega), rel=1e-12)
    # without maps the rate is V0 / r_ref
    ei0 = np.array([[0, 1, 2, 0, -1, 0, -1, 0]], dtype=np.int64)
    load[:] = 0.0
    spin_drive_kernel(0.0, ei0, ef, z, mk_rot, z, mk_omg, load, slow, aux)
    assert load[0, 4] == pytest.approx(d * (v0 / r_ref - omega), rel=1e-12)


# ----------------------------------------------------------------------- unbalance path
def _load_harmonics(layout):
    """First harmonic [N] (complex, at the spin frequency) of each wheel's normal load."""
    from test_hard_cases import _history, _normal

    scen, model, x, hist = _history(1.0, unbalance=layout, speed_km_h=264.0, calibration="paper")
    omega = scen.vehicle.speed_m_s / P.WHEEL_RADIUS_M
    t = (np.arange(len(hist)) + 1) * 1e-3
    sel = t > 0.5  # after the start transient
    out = {}
    for w in WHEELS:
        n = _normal(hist, w)[sel]
        a = np.column_stack([np.ones(sel.sum()), np.cos(omega * t[sel]), np.sin(omega * t[sel])])
        c, *_ = np.linalg.lstsq(a, n, rcond=None)
        out[w] = c[1] + 1j * c[2]
    return scen, omega, out


def _unbalances(scen, layout):
    from railmbs.plugins.bodies_flexible.unbalance import layout_unbalances

    return layout_unbalances(scen.vehicle.bodies[0], layout)


def test_static_unbalance_loads_both_wheels_in_phase_by_hand():
    """Rotating force Omega^2 sum(U_i n_i) (paper eq. 9), shared by the wheels in phase; the
    wheelset's bounce on the track (about 80 Hz) amplifies the 25 Hz excitation by <= 1.2."""
    scen, omega, h = _load_harmonics("db-limit-static")
    u = _unbalances(scen, "db-limit-static")
    u_net = abs(sum(x.unbalance_kg_m * np.exp(1j * x.angle_rad) for x in u))
    assert u_net == pytest.approx(2 * 0.050 - 4 * 0.016)  # wheels opposite the discs (Fig. 5)
    f_hand = omega**2 * u_net
    left, right = h["wheel_left"], h["wheel_right"]
    assert abs(left - right) < 1e-3 * abs(left)  # in phase, equal
    assert 1.0 <= abs(left + right) / f_hand <= 1.2


def test_dynamic_unbalance_loads_the_wheels_in_antiphase_by_hand():
    """The antisymmetric path: a couple unbalance sum(P_i) spinning at Omega needs the rotating
    moment Omega^2 sum(P_i n_i) (Euler; paper eq. 10-11); its roll component is carried by the
    two contacts, +-M / (2 l0) in antiphase (l0 = 0.7475 m, the wheel rim centres); the roll of
    the wheelset on the track (well above 25 Hz) amplifies it by <= 1.2."""
    scen, omega, h = _load_harmonics("db-limit-dynamic")
    p = _unbalances(scen, "db-limit-dynamic")
    p_net = abs(sum(x.product_kg_m2 * np.exp(1j * x.angle_rad) for x in p))
    dn_hand = omega**2 * p_net / (2 * 0.7475)
    left, right = h["wheel_left"], h["wheel_right"]
    assert abs(left + right) < 1e-3 * abs(left)  # antiphase, equal
    assert 1.0 <= abs(left) / dn_hand <= 1.2


def test_lateral_offset_longitudinal_creepage_equals_rolling_radius_difference():
    """Off centre, the wheels roll on radii r_i = r0 + z_w(y_i) of the S1002 profile at their
    contact points y_i; with one spin rate the longitudinal creepages differ by
    xi_L - xi_R = -omega (r_L - r_R) / V0 (kinematics; the elastic wheelset's rim tilt under
    load moves the points, so the points are read from the contact records, not from the
    rigid-wheelset contact table)."""
    from railmbs.plugins.profiles import s1002_profile

    scen, model, x, recs = _steady(lateral_offset_m=2.0e-3)
    y = x[model.index("wheelset.y")]
    omega = x[model.index("wheelset.ry_dot")]
    assert 1.0e-3 < y < 3.0e-3
    wheel = s1002_profile()
    r = {w: P.WHEEL_RADIUS_M + float(wheel.height(recs[w][cp.Y_WHEEL_M])) for w in WHEELS}
    assert r["wheel_left"] > r["wheel_right"]  # displaced to the left
    dxi = recs["wheel_left"][cp.XI] - recs["wheel_right"][cp.XI]
    v0 = scen.vehicle.speed_m_s
    assert dxi == pytest.approx(-omega * (r["wheel_left"] - r["wheel_right"]) / v0, rel=0.10)
