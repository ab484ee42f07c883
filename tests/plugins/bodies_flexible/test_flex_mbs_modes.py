"""Linearised flexible wheelset: standstill frequencies of the SID and the speed-dependent
forward/backward split against the FE Campbell diagram (a second method)."""

from __future__ import annotations

import numpy as np
import pytest
from test_flex_mbs_body import ice_sid, standard_elements

import railmbs
from railmbs.core.linearize import modes
from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
from railmbs.plugins.bodies_flexible.beam.campbell import campbell_diagram, kmh_to_rad_s
from railmbs.plugins.bodies_flexible.flexible_body import add_flexible_body
from railmbs.plugins.studies_ice1.wheelset import ice1_ba14_geometry


def _frequencies(spin_rad_s: float, formulation: str = "sid") -> np.ndarray:
    """Damped frequencies [Hz] > 1 Hz of the free flexible wheelset spinning steadily
    (the unbounded spin angle frozen in the Jacobian), in the body (rotating) frame."""
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    ws = add_flexible_body(
        v,
        "ws",
        ice_sid(),
        sid_to_body="axle-x-to-y",
        formulation=formulation,
        angle_rates_rad_s=[0.0, 0.0, spin_rad_s],
    )
    standard_elements(v, ws)
    model = v.compile()
    frozen = np.zeros(2 * model.n_dof, dtype=bool)
    frozen[model.index("ws.ry")] = True
    m = modes(model, frozen=frozen)
    return np.sort(m.frequency_hz[m.frequency_hz > 1.0])


def test_standstill_frequencies_are_those_of_the_sid():
    sid = ice_sid()
    expect = np.sort(np.sqrt(np.diag(sid.k) / np.diag(sid.me)) / (2 * np.pi))
    got = _frequencies(0.0)
    assert got.size == 7
    assert np.allclose(got, expect, rtol=1e-6)
    # and those of the FE model (paper §3.2 values within the colleague's calibration)
    assert np.allclose(got, sid.frequencies_hz, rtol=1e-6)


@pytest.mark.parametrize("formulation", ["sid", "lagrange"])
def test_spinning_split_matches_fe_campbell(formulation):
    # 300 km/h: inertial-frame whirl frequencies of the FE rotor (Nelson's gyroscopic matrix)
    # seen from the spinning floating frame: forward f - F, backward f + F (F = spin [Hz])
    omega = float(kmh_to_rad_s(300.0, 0.46))
    spin_hz = omega / (2 * np.pi)
    tracks = campbell_diagram(build_fe_model(ice1_ba14_geometry()), [omega])
    got = _frequencies(omega, formulation)
    checked = 0
    for t in tracks:
        f = t.frequency_hz[0]
        if t.whirl == "forward":
            target = abs(f - spin_hz)
        elif t.whirl == "backward":
            target = f + spin_hz
        else:
            target = f
        err = np.min(np.abs(got - target)) / target
        assert err < 5e-3, (t.label, t.whirl, target, got)
        checked += t.kind == "bending"
    assert checked == 6
    # the gyroscopic rigid nutation of the free rotor is the only extra oscillation
    assert got.size == 8


def test_torsion_is_independent_of_speed():
    f0 = _frequencies(0.0)
    torsion0 = f0[np.argmin(np.abs(f0 - 82.35))]
    for kmh in (150.0, 300.0):
        f = _frequencies(float(kmh_to_rad_s(kmh, 0.46)))
        assert np.min(np.abs(f - torsion0)) < 1e-6 * torsion0
