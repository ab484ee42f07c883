"""Linear critical speed of a sprung wheelset with linear creep against Wickens' closed form.

Wickens' two-degree-of-freedom wheelset (lateral y, yaw psi; Wickens 1965; Wickens,
Fundamentals of Rail Vehicle Dynamics, 2003, §2; Iwnicki, Handbook of Railway Vehicle Dynamics,
2006, ch. 7) with lateral and yaw suspension stiffnesses ky, kpsi::

    m y''   + 2 f22/V y'        + ky y   - 2 f22 psi = 0
    I psi'' + 2 f11 l0^2/V psi' + kpsi psi + 2 f11 l0 lam / r0 y = 0

has the characteristic quartic a0 s^4 + a1 s^3 + a2 s^2 + a3 s + a4 whose Hurwitz determinant
H = a1 a2 a3 - a0 a3^2 - a1^2 a4 changes sign at the critical speed (Routh-Hurwitz): a root
of H(V) by Brent's method is the closed-form value that the MBS (rigid body, the element
``linear_wheelset_contact``, a spring-damper, numerical linearisation, eigenvalues over speed)
must meet to 0.5 %.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import brentq

import railmbs
from railmbs.core.errors import InputError

# a wheelset of a passenger coach (Iwnicki 2006, Table 7.1 order of magnitude)
M, IZ = 1250.0, 700.0  # kg, kg m^2
L0, R0, LAM = 0.75, 0.45, 0.15  # m, m, -
F11, F22 = 8.0e6, 7.0e6  # N
KY, KPSI = 1.2e6, 4.0e6  # N/m, N m/rad


def hurwitz(v):
    c1 = 2 * F22 / v
    c2 = 2 * F11 * L0**2 / v
    a0 = M * IZ
    a1 = M * c2 + IZ * c1
    a2 = M * KPSI + IZ * KY + c1 * c2
    a3 = c1 * KPSI + c2 * KY
    a4 = KY * KPSI + 4 * F11 * F22 * L0 * LAM / R0
    return a1 * a2 * a3 - a0 * a3**2 - a1**2 * a4


def wheelset(speed_m_s, ky=KY, kpsi=KPSI):
    v = railmbs.Vehicle(speed_m_s=speed_m_s, gravity_m_s2=0.0, name="wickens")
    ws = v.add_body(
        "wheelset", mass_kg=M, inertia_kg_m2=[IZ, 100.0, IZ], position_m=[0, 0, R0],
        locked=["x", "z", "rx", "ry"],
    )  # fmt: skip
    v.connect(
        "linear_wheelset_contact", ws.marker("origin"), v.track.marker("origin"),
        conicity=LAM, rolling_radius_m=R0, half_gauge_m=L0, f11_n=F11, f22_n=F22,
    )  # fmt: skip
    v.connect(
        "spring_damper", v.track.add_marker("seat", [0, 0, R0]), ws.marker("origin"),
        k=[0, ky, 0, 0, 0, kpsi],
    )  # fmt: skip
    return v


def test_critical_speed_equals_the_routh_hurwitz_closed_form():
    v_closed = brentq(hurwitz, 5.0, 400.0, rtol=1e-12)
    assert hurwitz(0.9 * v_closed) > 0 > hurwitz(1.1 * v_closed)  # stable below, unstable above
    res = railmbs.linear_critical_speed(wheelset, 0.5 * v_closed, 1.5 * v_closed, n_speeds=9)
    assert res.critical_speed_m_s == pytest.approx(v_closed, rel=5e-3)
    # the mode that goes unstable is the coupled lateral/yaw (hunting) mode
    assert set(res.mode) <= {"wheelset.y", "wheelset.rz"} and len(res.mode) == 2
    # its frequency: the imaginary root s = i w of the quartic at the critical speed
    c1, c2 = 2 * F22 / v_closed, 2 * F11 * L0**2 / v_closed
    a1, a3 = M * c2 + IZ * c1, c1 * KPSI + c2 * KY
    assert res.frequency_hz == pytest.approx(math.sqrt(a3 / a1) / (2 * math.pi), rel=1e-2)


def test_unsprung_wheelset_oscillates_at_klingel_frequency():
    """Without suspension a coned wheelset's kinematic oscillation has the wavelength
    2 pi sqrt(r0 l0 / lam) (Klingel 1883): frequency V / wavelength at low speed."""
    v0 = 10.0
    model = wheelset(v0, ky=0.0, kpsi=0.0).compile()
    from railmbs.core.linearize import modes

    m = modes(model, model.x0)
    osc = m.frequency_hz[m.frequency_hz > 1e-6]
    klingel = v0 / (2 * math.pi * math.sqrt(R0 * L0 / LAM))
    assert np.min(np.abs(osc - klingel)) < 0.02 * klingel


def test_stable_range_and_bad_range():
    res = railmbs.linear_critical_speed(wheelset, 1.0, 5.0, n_speeds=3)
    assert res.critical_speed_m_s is None and len(res.eigenvalues) == 3
    with pytest.raises(InputError, match="'v_max_m_s' must exceed"):
        railmbs.linear_critical_speed(wheelset, 5.0, 1.0)


VEHICLE = f"""
name = "wickens-wheelset"
gravity_m_s2 = 0.0
[analysis]
v_min_m_s = 20.0
v_max_m_s = 200.0
n_speeds = 10
[[bodies]]
name = "wheelset"
mass_kg = {M}
inertia_kg_m2 = [{IZ}, 100.0, {IZ}]
position_m = [0.0, 0.0, {R0}]
locked = ["x", "z", "rx", "ry"]
[[bodies]]
name = "seat"
mass_kg = 1.0
inertia_kg_m2 = [1.0, 1.0, 1.0]
position_m = [0.0, 0.0, {R0}]
locked = ["x", "y", "z", "rx", "ry", "rz"]
[[elements]]
type = "linear_wheelset_contact"
markers = ["wheelset/origin", "track/origin"]
conicity = {LAM}
rolling_radius_m = {R0}
half_gauge_m = {L0}
f11_n = {F11}
f22_n = {F22}
[[elements]]
type = "spring_damper"
markers = ["seat/origin", "wheelset/origin"]
k = [0.0, {KY}, 0.0, 0.0, 0.0, {KPSI}]
"""


def test_cli_critical_speed_of_a_vehicle_file(tmp_path):
    path = tmp_path / "wheelset.toml"
    path.write_text(VEHICLE)
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", "critical-speed", str(path), "--json",
         "--plot", str(tmp_path / "locus.png")],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    v_closed = brentq(hurwitz, 5.0, 400.0, rtol=1e-12)
    assert data["critical_speed_m_s"] == pytest.approx(v_closed, rel=5e-3)
    assert (tmp_path / "locus.png").stat().st_size > 1000


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (('type = "linear_wheelset_contact"', 'type = "magic_contact"'), "unknown force element"),
        (
            ('markers = ["seat/origin"', 'markers = ["seat/nowhere"'),
            "unknown marker 'seat/nowhere'",
        ),
        (("conicity = 0.15", "conicity = -0.1"), "field 'conicity'"),
        (("mass_kg = 1.0", "mass_kg = -1.0"), "field 'mass_kg'"),
    ],
)
def test_bad_vehicle_files_name_file_key_and_value(tmp_path, edit, match):
    path = tmp_path / "bad.toml"
    assert edit[0] in VEHICLE
    path.write_text(VEHICLE.replace(edit[0], edit[1], 1))
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", "critical-speed", str(path)],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert out.returncode == 2, out.stderr
    assert match in out.stderr and str(path) in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
