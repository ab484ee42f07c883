"""Tilt of a rail head measured from the profile; warning for a cant applied twice."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from railmbs.plugins.profiles import s1002_profile, uic60_profile
from railmbs.plugins.profiles.formats import read_profile
from railmbs.plugins.profiles.pair import INCLINATION_1_40, RailTiltWarning, WheelRailPair
from railmbs.plugins.profiles.spline import SplineProfile
from railmbs.plugins.profiles.tilt import head_tilt_rad

DATA = Path(__file__).resolve().parents[3] / "railmbs" / "plugins" / "profiles" / "data"


def _rotated(profile, theta):
    """The profile rotated by ``theta`` (as a rail inclined towards its gauge side)."""
    y, z = profile.sample(801)
    keep = np.abs(y) <= 0.033  # the head without its near-vertical flanks (stays a graph)
    y, z = y[keep], z[keep]
    c, s = np.cos(theta), np.sin(theta)
    yr, zr = c * y - s * z, s * y + c * z
    order = np.argsort(yr)
    return SplineProfile.from_points(
        yr[order], zr[order] - zr.max(), name="rotated", kind="rail", source="rotated"
    )


def test_symmetric_standard_head_has_no_tilt():
    assert abs(head_tilt_rad(uic60_profile())) < 1e-4


@settings(max_examples=15, deadline=None)
@given(theta=st.floats(-0.05, 0.05))
@example(theta=0.049745255857219936)  # found by CI: a rotated helper curve that overshot
@example(theta=-0.05)
def test_tilt_of_a_rotated_head_is_the_rotation(theta):
    assert head_tilt_rad(_rotated(uic60_profile(), theta)) == pytest.approx(theta, abs=5e-4)


def test_manchester_rail_file_is_drawn_inclined_1_40():
    # the Manchester benchmark's rail files give the rail in its inclined position
    prr = read_profile(str(DATA / "MBench_UIC60_v3.prr"))
    assert head_tilt_rad(prr) == pytest.approx(INCLINATION_1_40, abs=5e-4)


def test_inclined_file_with_inclination_warns_once_naming_the_file():
    prr = read_profile(str(DATA / "MBench_UIC60_v3.prr"))
    with pytest.warns(RailTiltWarning, match=r"MBench_UIC60_v3\.prr.*1:40"):
        WheelRailPair(s1002_profile(), prr, INCLINATION_1_40)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        WheelRailPair(s1002_profile(), prr, 0.0)  # drawn inclined, not inclined again
        WheelRailPair(s1002_profile(), uic60_profile(), INCLINATION_1_40)
