"""Numerically hard cases of the ICE 1 model run through without NaN and say what happened.

Wheel lift-off (a 2 mm first-order out-of-roundness at 300 km/h: the radial acceleration
A (V/r)^2 is about 7 g), flange and two-point contact (the bogie 10 mm off the track centre),
friction coefficient near zero, and very high creepage (a governor 2 % off the rolling speed).
Each test integrates in 1 ms chunks, reads the contact records after every chunk and asserts
finite states and records, plus the event it is about (lift-off time, number of points,
saturated force).
"""

from __future__ import annotations

import numpy as np
import pytest

from railmbs.core.statics import static_equilibrium
from railmbs.plugins.contact_kalker.element import patch_records
from railmbs.plugins.studies_ice1.scenarios import ice1
from railmbs.rail import contact_patch as cp

WHEELS = ("wheel_left", "wheel_right")
CHUNK_S = 1e-3
DT_S = 1e-4


def _history(t_end_s, **kw):
    scen = ice1(name="hard", **kw)
    model = scen.vehicle.compile()
    x = static_equilibrium(model, **scen.equilibrium)
    els = {w: next(e for e in scen.vehicle.elements if e.name == f"contact_{w}") for w in WHEELS}
    t = 0.0
    hist = []
    for _ in range(int(round(t_end_s / CHUNK_S))):
        out = model.integrate(t, t + CHUNK_S, x, method="rk4", dt_s=DT_S)
        assert out.status == 0, out.status
        t += CHUNK_S
        assert np.all(np.isfinite(x)), t
        model.rhs(t, x)
        hist.append({w: patch_records(model, els[w]).copy() for w in WHEELS})
    return scen, model, x, hist


def _normal(hist, w):
    return np.array([h[w][:, cp.NORMAL_FORCE_N].sum() for h in hist])


def test_wheel_lift_off_from_a_large_out_of_roundness():
    scen, model, x, hist = _history(0.3, oor_order=1, oor_amplitude_m=2.0e-3, speed_km_h=300.0)
    for h in hist:
        for rec in h.values():
            assert np.all(np.isfinite(rec))
    n_left = _normal(hist, "wheel_left")
    lifted = np.flatnonzero(n_left == 0.0)
    # the wheel leaves the rail once per revolution (every 2 pi r / V = 35 ms) at this size
    assert lifted.size > 0, n_left.min()
    first = (lifted[0] + 1) * CHUNK_S
    print(f"lift-off: first at t = {first:.3f} s, {lifted.size} of {len(n_left)} samples")
    # and comes back: the mean load equals the static load within 10 %
    assert n_left.mean() == pytest.approx(scen.vehicle.metadata["static_wheel_load_n"], rel=0.1)


def test_flange_and_two_point_contact_off_centre():
    scen, model, x, hist = _history(0.3, lateral_offset_m=0.01)
    npts = [int(np.sum(h["wheel_left"][:, cp.ACTIVE] > 0)) for h in hist] + [
        int(np.sum(h["wheel_right"][:, cp.ACTIVE] > 0)) for h in hist
    ]
    for h in hist:
        for rec in h.values():
            assert np.all(np.isfinite(rec))
    y = x[model.index("wheelset.y")]
    angles = [
        float(np.max(np.abs(h[w][:, cp.CONTACT_ANGLE_RAD] * (h[w][:, cp.ACTIVE] > 0))))
        for h in hist
        for w in WHEELS
    ]
    print(
        f"lateral position {1e3 * y:.2f} mm, points per wheel up to {max(npts)}, "
        f"largest contact angle {np.degrees(max(angles)):.1f} deg"
    )
    assert y > 0.004  # pulled towards the flange
    assert max(npts) >= 2 or max(angles) > np.radians(20.0)  # two-point or flange contact


def test_friction_near_zero_gives_no_tangential_force():
    scen, model, x, hist = _history(0.1, friction_coefficient=1e-6, spin="prescribed")
    for h in hist:
        for rec in h.values():
            assert np.all(np.isfinite(rec))
            n = rec[:, cp.NORMAL_FORCE_N]
            ft = np.hypot(rec[:, cp.FX_N], rec[:, cp.FY_N])
            assert np.all(ft <= 1e-6 * n * (1 + 1e-9) + 1e-9)


def test_very_high_creepage_saturates_at_mu_n():
    # governor 2 % above the rolling speed: creepage -0.02, fully sliding patch
    scen, model, x, hist = _history(0.1, spin="prescribed", spin_reference_radius_offset_m=-0.0095)
    rec = hist[-1]["wheel_left"]
    k = int(np.argmax(rec[:, cp.NORMAL_FORCE_N]))
    assert np.all(np.isfinite(rec))
    assert abs(rec[k, cp.XI]) > 0.01
    ft = np.hypot(rec[k, cp.FX_N], rec[k, cp.FY_N])
    assert ft == pytest.approx(rec[k, cp.MU] * rec[k, cp.NORMAL_FORCE_N], rel=0.02)
    assert rec[k, cp.SLIP_AREA_SHARE] > 0.95


def test_equilibrium_with_couple_unbalance_and_brake_torque():
    """The Newton direction of the first, nearly singular Jacobian gives no descent here; the
    Levenberg-Marquardt fallback reaches the equilibrium (zero accelerations)."""
    import numpy as np

    from railmbs.core.scenario import load
    from railmbs.core.statics import static_equilibrium

    sc = load("ice1-dynamic-unbalance", {"brake_torque_n_m": 1000.0})
    m = sc.vehicle.compile()
    x = static_equilibrium(m, m.x0.copy(), **sc.equilibrium)
    assert np.max(np.abs(m.rhs(0.0, x)[m.n_dof :])) < 1e-6
    # the brake torque is carried by the two contacts: the spin rate lies below V0 / r0
    assert x[m.index("wheelset.ry_dot")] != m.x0[m.index("wheelset.ry_dot")]
