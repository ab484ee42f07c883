"""The tracked contact search (warm-started from the previous call) against the full search.

The full grid search (:func:`contact_points`) is the reference; the tracked search must give the
same records, except during the delay the tracked search allows itself before it notices a new
gap minimum (at most ``TRACK_REFRESH`` calls after the full search's set of minima changed).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.plugins.contact_kalker import geometry_record as R
from railmbs.plugins.contact_kalker.geometry import (
    M_COUNT,
    M_FULL,
    M_MARGIN,
    M_SLOPE_MARGIN,
    M_VALID,
    MAX_POINTS,
    N_GEOM,
    N_MEMORY,
    TRACK_REFRESH,
    contact_points,
    contact_points_tracked,
    placement_array,
    rotation_matrix,
    search,
)
from railmbs.plugins.profiles import WheelRailPair, s1002_profile, uic60_profile

_FIELDS = [R.PENETRATION_M, R.Y_WHEEL_M, R.Y_RAIL_M, R.ROLLING_RADIUS_M, R.X_M, R.Y_M, R.Z_M]


@pytest.fixture(scope="module")
def setup():
    pair = WheelRailPair(s1002_profile(), uic60_profile())
    wb, wc = pair.wheel.spline_arrays()
    rb, rc = pair.rail.spline_arrays()
    return pair, (wb, wc, rb, rc)


def _pose(pair, lateral, roll, yaw, vertical):
    pos = np.array([0.0, lateral, pair.nominal_radius_m + vertical])
    return pos, rotation_matrix(roll, yaw)


def _n_minima(arrays, side_sign, place, pos, rot, dr):
    out = np.zeros((MAX_POINTS, N_GEOM))
    wb, wc, rb, rc = arrays
    return search(wb, wc, rb, rc, side_sign, place, pos, rot, dr, 1.0, math.inf, out)


def _deepest(arrays, side_sign, place, pos, rot, dr):
    out = np.zeros((MAX_POINTS, N_GEOM))
    wb, wc, rb, rc = arrays
    n = search(wb, wc, rb, rc, side_sign, place, pos, rot, dr, 1.0, math.inf, out)
    return float(np.max(out[:n, R.PENETRATION_M]))


def _walk(setup, side, path, dr=0.0):
    """Tracked and full search along a path of poses (lateral, roll, yaw, penetration of the
    deepest point); returns per pose (n_full, n_tracked, max abs difference of the records, of
    the contact angles, number of all gap minima) and the number of full searches."""
    pair, arrays = setup
    wb, wc, rb, rc = arrays
    sign = 1.0 if side == "right" else -1.0
    place = placement_array(pair, side)
    mem = np.zeros(N_MEMORY)
    rows = []
    full = 0
    for lateral, roll, yaw, depth in path:
        pos, rot = _pose(pair, lateral, roll, yaw, 0.0)
        vertical = _deepest(arrays, sign, place, pos, rot, dr) - depth  # lower to that depth
        pos, rot = _pose(pair, lateral, roll, yaw, vertical)
        ref = np.zeros((MAX_POINTS, N_GEOM))
        got = np.zeros((MAX_POINTS, N_GEOM))
        n_ref = contact_points(wb, wc, rb, rc, sign, place, pos, rot, dr, ref)
        n_got = contact_points_tracked(wb, wc, rb, rc, sign, place, pos, rot, dr, mem, got)
        full += mem[M_COUNT] == 0.0
        diff = float(np.max(np.abs(ref[:, _FIELDS] - got[:, _FIELDS])))
        dang = float(np.max(np.abs(ref[:, R.CONTACT_ANGLE_RAD] - got[:, R.CONTACT_ANGLE_RAD])))
        rows.append((n_ref, n_got, diff, dang, _n_minima(arrays, sign, place, pos, rot, dr)))
    return rows, full


def _check(rows):
    """Equal records, except within TRACK_REFRESH calls of a change of the set of minima."""
    n_all = [r[4] for r in rows]
    bad = 0
    for i, (n_ref, n_got, diff, dang, _) in enumerate(rows):
        same = n_ref == n_got and diff < 1e-8 and dang < 1e-6
        if same:
            continue
        bad += 1
        lo = max(0, i - TRACK_REFRESH)
        assert len(set(n_all[lo : i + 1])) > 1, (
            f"pose {i}: tracked search differs (points {n_got} vs {n_ref}, records by {diff:.3g} m,"
            f" angles by {dang:.3g} rad) without a change of the gap minima before it"
        )
    return bad


def test_first_call_is_the_full_search(setup):
    pair, (wb, wc, rb, rc) = setup
    place = placement_array(pair, "right")
    pos, rot = _pose(pair, 0.003, 0.001, 0.002, -1e-5)
    ref = np.zeros((MAX_POINTS, N_GEOM))
    got = np.zeros((MAX_POINTS, N_GEOM))
    mem = np.zeros(N_MEMORY)
    n_ref = contact_points(wb, wc, rb, rc, 1.0, place, pos, rot, 1e-5, ref)
    n_got = contact_points_tracked(wb, wc, rb, rc, 1.0, place, pos, rot, 1e-5, mem, got)
    assert n_ref == n_got > 0
    np.testing.assert_array_equal(ref, got)  # bit for bit: the same code path
    assert mem[M_VALID] == 1.0 and mem[M_COUNT] == 0.0


def test_lateral_sweep_into_flange_contact(setup):
    """A slow sweep of the lateral shift from -3 mm to +9 mm (tread, then the flange closing in
    and two-point contact on the right wheel): every pose as the full search -- the onset of
    the flange contact (a new gap minimum) is not missed -- and most calls are tracked."""
    n = 3000
    lat = np.linspace(-0.003, 0.009, n)
    path = [(y, 1e-4 * math.sin(k / 50), 5e-4 * math.sin(k / 300), 2e-5) for k, y in enumerate(lat)]
    rows, full = _walk(setup, "right", path)
    bad = _check(rows)
    assert max(r[0] for r in rows) >= 2, "the sweep must reach two-point contact"
    assert bad == 0
    assert full < n / 10, full


def test_tread_oscillation_is_tracked(setup):
    """Small lateral oscillations on the tread (a wheelset running straight): the records as the
    full search's, with a full search for fewer than one call in ten."""
    n = 2000
    path = [
        (0.001 + 5e-4 * math.sin(k / 100), 1e-5 * math.sin(k / 50), 5e-5 * math.sin(k / 300), 2e-5)
        for k in range(n)
    ]
    rows, full = _walk(setup, "right", path)
    assert _check(rows) == 0
    assert full < n / 10, full


@settings(max_examples=15, deadline=None)
@given(
    side=st.sampled_from(["right", "left"]),
    y0=st.floats(-0.006, 0.006),
    amp=st.floats(0.0, 0.003),
    freq=st.floats(0.5, 4.0),
    roll=st.floats(-2e-3, 2e-3),
    yaw=st.floats(-4e-3, 4e-3),
    dr=st.floats(-1e-4, 1e-4),
)
def test_random_smooth_paths(setup, side, y0, amp, freq, roll, yaw, dr):
    """Hypothesis: smooth lateral oscillations with roll and yaw, either wheel, with a radius
    deviation: the records of the tracked search equal the full search's."""
    n = 400
    s = np.linspace(0.0, 1.0, n)
    path = [
        (
            y0 + amp * math.sin(2 * math.pi * freq * u),
            roll * math.cos(2 * math.pi * freq * u),
            yaw * math.sin(math.pi * freq * u),
            5e-5 * math.sin(7 * u),  # in and out of contact
        )
        for u in s
    ]
    rows, _ = _walk(setup, side, path, dr)
    bad = _check(rows)  # each difference follows a change of the set of minima ...
    changes = sum(rows[i][4] != rows[i - 1][4] for i in range(1, len(rows)))
    assert bad <= TRACK_REFRESH * changes  # ... and lasts at most TRACK_REFRESH calls


def test_jump_makes_a_full_search(setup):
    """A pose far from the last full search is never tracked: the result is the full search's."""
    pair, (wb, wc, rb, rc) = setup
    place = placement_array(pair, "right")
    mem = np.zeros(N_MEMORY)
    out = np.zeros((MAX_POINTS, N_GEOM))
    pos, rot = _pose(pair, 0.0, 0.0, 0.0, -2e-5)
    contact_points_tracked(wb, wc, rb, rc, 1.0, place, pos, rot, 0.0, mem, out)
    pos, rot = _pose(pair, 0.0075, 0.0, 0.0, -2e-5)  # into the flange
    ref = np.zeros((MAX_POINTS, N_GEOM))
    n_ref = contact_points(wb, wc, rb, rc, 1.0, place, pos, rot, 0.0, ref)
    n_got = contact_points_tracked(wb, wc, rb, rc, 1.0, place, pos, rot, 0.0, mem, out)
    assert n_got == n_ref
    np.testing.assert_array_equal(out, ref)
    assert mem[M_COUNT] == 0.0  # the memory was renewed


def test_no_margin_no_tracking(setup):
    """A wheel whose profile lies beside the rail (no grid to sample): the search records no
    margin, so the next call searches in full again instead of trusting the empty result."""
    pair, (wb, wc, rb, rc) = setup
    place = placement_array(pair, "right")
    mem = np.zeros(N_MEMORY)
    out = np.zeros((MAX_POINTS, N_GEOM))
    pos, rot = _pose(pair, 0.3, 0.0, 0.0, 0.0)  # 30 cm to the side
    for _ in range(3):
        assert contact_points_tracked(wb, wc, rb, rc, 1.0, place, pos, rot, 0.0, mem, out) == 0
    assert mem[M_MARGIN] == 0.0 and mem[M_SLOPE_MARGIN] == 0.0
    assert mem[M_FULL] == 3.0  # every call a full search
    # on the rail the margins are finite and positive
    pos, rot = _pose(pair, 0.001, 0.0, 0.0, -2e-5)
    contact_points_tracked(wb, wc, rb, rc, 1.0, place, pos, rot, 0.0, mem, out)
    assert 0.0 < mem[M_MARGIN] < 1.0 and 0.0 < mem[M_SLOPE_MARGIN] < 1.0
