"""Frequency-domain wear stability (railmbs.plugins.wear_frictional_power.stability).

Checked against (1) the closed form of two wheels on spring-mass rails with a linear and a
quadratic wear law, (2) the time-domain wear loop of the ICE 1 scenarios (free rolling and the
calibrated set), (3) the left/right symmetry of the ICE 1 wheelset.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.plugins.wear_frictional_power import stability as ws


# ------------------------------------------------------------------ closed-form model
class TwoWheelsOnRails(ws.WearPlant):
    """Two wheels (mass m_w) on Hertz-linearised contact springs k_c, each on a rail mass m_t
    with foundation k_t, c_t; the rails coupled by k_x. Wear rate ``W = κ N + β/2 (N - N0)²``
    (a linear law with a steady creepage, plus a quadratic term)."""

    def __init__(self, p, order_footprint_m=0.0):
        self.p = p
        self.wheels = ["left", "right"]
        J = 6
        self.omega_rad_s = p["omega"]
        self.spin_sense = p["sense"]
        self.speed_m_s = p["V"]
        self.n_phi = 400
        self.t_s = np.arange(J) * (2 * np.pi / self.omega_rad_s) / J
        self.x = np.zeros((J, 8))
        phi = p["phi0"] + self.spin_sense * self.omega_rad_s * self.t_s
        self.phi_contact_rad = np.stack([phi, phi + p["offset_right"]], axis=1)
        self.a_m = order_footprint_m

    def evaluate(self, j, x, order, coeff):
        p = self.p
        uw = np.array([x[0], x[2]])
        ut = np.array([x[1], x[3]])
        vt = np.array([x[5], x[7]])
        dr = np.zeros(2)
        if coeff is not None:
            dr = np.real(coeff * np.exp(1j * order * self.phi_contact_rad[j]))
        dN = p["kc"] * (uw - ut + dr)
        acc_w = -dN / p["mw"]
        coupling = -p["kx"] * (ut - ut[::-1])
        acc_t = (dN - p["kt"] * ut - p["ct"] * vt + coupling) / p["mt"]
        f = np.concatenate([x[4:], [acc_w[0], acc_t[0], acc_w[1], acc_t[1]]])
        W = p["kappa"] * (p["N0"] + dN) + 0.5 * p["beta"] * dN**2
        return f, W

    def state_steps(self, x):
        return np.full_like(x, 1e-9)

    def footprint(self, j, order):
        u = order * self.a_m / 0.46
        return np.full(2, 1.0 if u == 0 else math.sin(u) / u, dtype=complex)


def closed_form(p, n, pattern, a_m=0.0):
    """Growth rate [1/m], transfer to 2n [1/m^2] and extra mean wear [1/m^2] of a pattern."""
    w = n * p["sense"] * p["omega"]
    kt = p["kt"] + (0.0 if pattern > 0 else 2.0 * p["kx"])
    K = np.array(
        [
            [p["kc"] - w**2 * p["mw"], -p["kc"]],
            [-p["kc"], p["kc"] + kt + 1j * w * p["ct"] - w**2 * p["mt"]],
        ]
    )
    Uw, Ut = np.linalg.solve(K, np.array([-p["kc"], p["kc"]], dtype=complex))
    D = p["kc"] * (Uw - Ut + 1.0)

    def G(m):
        u = m * a_m / 0.46
        return 1.0 if u == 0 else math.sin(u) / u

    lam = -G(n) * p["kappa"] * D / (2 * np.pi * p["V"])
    T = -G(2 * n) * 0.25 * p["beta"] * D**2 / (2 * np.pi * p["V"])
    M = 0.25 * p["beta"] * abs(D) ** 2 / (2 * np.pi * p["V"])
    return lam, T, M


BASE = {
    "omega": 150.0,
    "sense": 1,
    "V": 69.0,
    "phi0": 0.3,
    "offset_right": 0.0,
    "mw": 600.0,
    "mt": 150.0,
    "kc": 1.4e9,
    "kt": 2.0e8,
    "ct": 6.0e4,
    "kx": 3.0e7,
    "kappa": 2.0e-12,
    "N0": 1.1e5,
    "beta": 3.0e-19,
}


@settings(max_examples=25, deadline=None)
@given(
    order=st.integers(1, 30),
    omega=st.floats(60.0, 190.0),
    sense=st.sampled_from([1, -1]),
    kx=st.floats(0.0, 2e8),
    offset=st.floats(-3.0, 3.0),
    a_m=st.sampled_from([0.0, 0.006]),
)
def test_closed_form_growth_patterns_transfer(order, omega, sense, kx, offset, a_m):
    p = dict(BASE, omega=omega, sense=sense, kx=kx, offset_right=offset)
    plant = TwoWheelsOnRails(p, a_m)
    res = ws.analyse_plant(plant, [order], harmonics=1, map_step_m=1e-7, amplitude_m=1e-6)
    o = res.orders[0]
    expect = {pat: closed_form(p, order, pat, a_m) for pat in (+1, -1)}
    got = dict(zip(o.pattern, range(2)))
    split = abs(expect[1][0] - expect[-1][0]) / abs(expect[1][0])
    if kx == 0.0 or split < 1e-4:
        # (nearly) repeated eigenvalue: every pattern is (nearly) an eigenvector, compare the
        # rates only, within the split of the two closed-form rates
        for k in range(2):
            assert o.growth_rate_per_10000_km[k] == pytest.approx(
                expect[1][0].real * 1e7, rel=1e-5 + 2 * split
            )
        return
    assert set(got) == {"in-phase", "anti-phase"}, o.pattern
    for name, pat in (("in-phase", +1), ("anti-phase", -1)):
        lam, T, M = expect[pat]
        k = got[name]
        assert o.growth_rate_per_10000_km[k] == pytest.approx(lam.real * 1e7, rel=1e-5, abs=1e-9)
        # the polygon rotates by -Im(lambda)/n per metre
        assert o.drift_rad_per_10000_km[k] == pytest.approx(
            -lam.imag * 1e7 / order, rel=1e-5, abs=1e-9
        )
        assert o.transfer_to_2n[k] == pytest.approx(1e4 * abs(T), rel=1e-3)
        assert o.mean_loss_per_amplitude2[k] == pytest.approx(1e4 * M, rel=1e-3)


def test_closed_form_mean_wear_rate():
    plant = TwoWheelsOnRails(dict(BASE))
    res = ws.analyse_plant(plant, [2], second_order=False)
    expect = BASE["kappa"] * BASE["N0"] / (2 * np.pi * BASE["V"]) * 1e3 * 1e7
    assert res.mean_radius_loss_mm_per_10000_km == pytest.approx([expect, expect], rel=1e-12)


def test_wrong_carrier_would_fail():
    """The analysis is sensitive to the spin sense: the other sense gives other rates here."""
    p = dict(BASE, kx=5e7)
    plant = TwoWheelsOnRails(p)
    plant.spin_sense = -plant.spin_sense  # lie about the sense of rotation
    o = ws.analyse_plant(plant, [7], harmonics=1, second_order=False).orders[0]
    lam, _, _ = closed_form(p, 7, +1)
    assert not np.isclose(max(o.growth_rate_per_10000_km), lam.real * 1e7, rtol=1e-3) or (
        not np.isclose(max(o.drift_rad_per_10000_km), -lam.imag * 1e7 / 7, rtol=1e-3)
    )


# ------------------------------------------------------------------ input checks
@pytest.mark.parametrize(
    "text, field",
    [("0:5", "orders"), ("-1", "orders"), ("1:200", "orders")],
)
def test_bad_orders(text, field):
    with pytest.raises(InputError, match=field):
        ws.check_orders(ws.parse_orders(text), 360)


@pytest.mark.parametrize("text", ["-50:100:10", "0:300:10", "100:50:10", "100:300:0", "a:b:c"])
def test_bad_speeds(text):
    with pytest.raises(InputError, match="speeds-km-h"):
        ws.parse_speeds(text)


def test_speed_ranges():
    assert ws.parse_speeds("100:300:100") == [100.0, 200.0, 300.0]
    assert ws.parse_speeds("256") == [256.0]
    assert ws.parse_orders("1:4") == [1, 2, 3, 4]
    assert ws.parse_orders("2,5") == [2, 5]


def test_scenario_without_wear_law():
    from railmbs.core.scenario import load

    sc = load("ice1-oor2")
    sc.processes = []
    with pytest.raises(InputError, match="no wear law"):
        ws.wear_stability(sc, [1])


# ------------------------------------------------------------------ ICE 1
@pytest.fixture(scope="module")
def ice1_free():
    return ws.wear_stability("ice1-oor2", [1, 2, 3, 5])


def test_ice1_symmetry(ice1_free):
    """A left/right symmetric wheelset: pure in-phase and anti-phase patterns; mirroring
    (swapping the wheels) leaves the growth matrix unchanged."""
    for o in ice1_free.analyses[0].orders:
        assert sorted(o.pattern) == ["anti-phase", "in-phase"], o.pattern
        L = o.matrix_per_m
        scale = np.abs(L).max()
        assert abs(L[0, 0] - L[1, 1]) < 1e-3 * scale
        assert abs(L[0, 1] - L[1, 0]) < 1e-3 * scale
        for k in range(2):
            v = o.eigenvectors[:, k]
            assert abs(abs(v[1] / v[0]) - 1.0) < 1e-3


def _time_domain_growth(name, order, windows, c_w, tmp_path):
    """Growth rate [1/10^4 km] of the initial order in a short time-domain run (right wheel)."""
    from railmbs.core.results import Result
    from railmbs.core.runner import execute
    from railmbs.core.scenario import load
    from railmbs.plugins.wear_frictional_power.report import wheel_report

    sc = load(name, {"c_w": c_w})
    out = tmp_path / f"{name}.h5"
    execute(sc, out, windows=windows)
    hist = wheel_report(Result(out), "wheel_right", "radius_deviation_m.wheel_right")["history"]
    amps = np.array(hist["order_amplitudes_mm"])[:, order - 1]
    return math.log(amps[-1] / amps[0]) / hist["equivalent_distance_km"][-1] * 1e4


@pytest.mark.parametrize(
    "name, order, windows",
    [("ice1-oor2", 2, 12), ("ice1-paper-oor2", 2, 8)],
)
def test_ice1_against_time_domain(name, order, windows, tmp_path):
    """Free rolling and the calibrated set: the in-phase rate of the initial order (the shape
    is the same on both wheels) against a time-domain run with a larger c_w (1e5)."""
    fd = ws.wear_stability(name, [order], second_order=False).analyses[0].orders[0]
    rate = fd.growth_rate_per_10000_km[fd.pattern.index("in-phase")]
    td = _time_domain_growth(name, order, windows, 1e5, tmp_path)
    assert abs(rate) >= 0.02
    assert np.sign(td) == np.sign(rate)
    assert td == pytest.approx(rate, rel=0.25)


def test_cli_json_and_plot(tmp_path):
    """``railmbs wear-stability`` prints the documented JSON as its last line and the plots."""
    import json
    import subprocess
    import sys

    plot = tmp_path / "ws.png"
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "railmbs.cli",
            "wear-stability",
            "ice1-oor3",
            "--orders",
            "2:3",
            "--speeds-km-h",
            "240:256:16",
            "--json",
            "--quiet",
            "--plot",
            str(plot),
        ],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout.strip().splitlines()[-1])
    assert data["speeds_km_h"] == [240.0, 256.0]
    assert len(data["orders"]) == 4
    for o in data["orders"]:
        assert set(o) >= {
            "order",
            "speed_km_h",
            "growth_rate_per_10000_km",
            "drift_rad_per_10000_km",
            "pattern",
            "transfer_to_2n",
        }
        assert len(o["growth_rate_per_10000_km"]) == 2
    assert plot.exists() and (tmp_path / "ws_map.png").exists()
    bad = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", "wear-stability", "ice1-oor3", "--orders", "0:3"],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "orders" in bad.stderr and "Traceback" not in bad.stderr
