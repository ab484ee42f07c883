"""The ICE 1 wheelset model: static equilibrium, supported modes, round wheel, short runs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from railmbs.core.linearize import modes
from railmbs.core.results import Result
from railmbs.core.runner import execute
from railmbs.core.statics import static_equilibrium
from railmbs.plugins.studies_ice1 import parameters as P
from railmbs.plugins.studies_ice1.scenarios import _named, ice1
from railmbs.rail import contact_patch as cp

REFERENCE = Path(__file__).with_name("data") / "short_runs_reference.json"
#: short-run settings: 2 windows of 2 revolutions each (fast), everything else as in the files
# the step the stored figures were computed with (the scenarios default to 2e-4 s since)
SHORT = {"n_bar_revolutions": 2.0, "settle_s": 0.02, "dt_s": 1e-4}
SCENARIOS = (
    "ice1-oor1",
    "ice1-oor2",
    "ice1-oor3",
    "ice1-oor5",
    "ice1-static-unbalance",
    "ice1-dynamic-unbalance",
)


@pytest.fixture(scope="module")
def oor3():
    scen = _named("ice1-oor3", **SHORT)
    model = scen.vehicle.compile()
    x = static_equilibrium(model, **scen.equilibrium)
    return scen, model, x


def _element(scen, name):
    return next(e for e in scen.vehicle.elements if e.name == name)


def test_static_equilibrium_loads_and_penetration(oor3):
    scen, model, x = oor3
    from railmbs.plugins.contact_kalker.contact_table import solve_steps
    from railmbs.plugins.contact_kalker.element import contact_extras, patch_records
    from railmbs.plugins.profiles import s1002_profile, uic60_profile
    from railmbs.plugins.profiles.pair import WheelRailPair

    pair = WheelRailPair(
        s1002_profile(),
        uic60_profile(),
        P.RAIL_INCLINATION_RAD,
        P.GAUGE_M,
        P.FLANGE_BACK_M,
        P.WHEEL_RADIUS_M,
    )

    kin = model.kinematics(0.0, x)
    loads = P.static_loads(scen.vehicle.metadata["wheelset_mass_kg"])
    total = 0.0
    for w in ("wheel_left", "wheel_right"):
        el = _element(scen, f"contact_{w}")
        rec = patch_records(model, el)
        vertical = float(np.sum(rec[:, cp.NORMAL_FORCE_N] * np.cos(rec[:, cp.CONTACT_ANGLE_RAD])))
        total += vertical
        # hand calculation: half the axle load (the soft secondary stage takes a little as the
        # bogie settles by ~1 mm: k_s * 1 mm / Q ~ 0.3 %)
        assert vertical == pytest.approx(loads.wheel_load_n, rel=5e-3)
        # Hertz by hand from the patch (Johnson 1985, §4.2): p0 = 3N / (2 pi a b) and the
        # approach delta = p0 b K(e) / E*, b the smaller semi-axis, e^2 = 1 - b^2/a^2,
        # E* = E / (2 (1 - nu^2)) for two steel bodies
        from scipy.special import ellipk

        k = int(np.argmax(rec[:, cp.NORMAL_FORCE_N]))
        n_f, a, b, p0 = (rec[k, i] for i in (cp.NORMAL_FORCE_N, cp.A_M, cp.B_M, cp.PMAX_PA))
        assert p0 == pytest.approx(3 * n_f / (2 * np.pi * a * b), rel=1e-9)
        lo, hi = min(a, b), max(a, b)
        e_star = P.STEEL_E_PA / (2 * (1 - P.STEEL_NU**2))
        pen = contact_extras(model, el)["penetration_m"][k]
        assert pen == pytest.approx(p0 * lo * ellipk(1 - (lo / hi) ** 2) / e_star, rel=1e-3)
        # the rigid wheelset's contact table at the same load gives the same order (the elastic
        # wheel tilts slightly under load, which moves the contact point)
        steps = solve_steps(pair, [0.0], None, vertical)
        assert 0.5 < pen / steps.records[0, 0, :, 3].max() < 2.0
    # primary springs carry the axle load less the wheelset's weight, per axle box
    for side in ("left", "right"):
        i = model.marker_index[f"wheelset/axlebox_{side}"]
        assert -kin["load"][i, 2] == pytest.approx(loads.primary_load_per_axlebox_n, rel=5e-3)
    assert total == pytest.approx(2 * loads.wheel_load_n, rel=5e-3)


def test_supported_wheelset_modes_stay_close_to_free_free(oor3):
    scen, model, x = oor3
    frozen = np.zeros(x.size, dtype=bool)
    frozen[model.index("wheelset.ry")] = True
    md = modes(model, x, frozen=frozen)
    f = md.frequency_hz[md.damping_ratio < 0.3]
    sid_f = np.asarray(scen.vehicle.bodies[0].options["sid"].frequencies_hz)
    # every free-free elastic frequency has a supported mode within 15 % (suspension and
    # contact stiffen and spin splits the bending pairs; paper §3.1: rim and modes unchanged)
    for fs in sid_f:
        assert np.min(np.abs(f - fs) / fs) < 0.15, (fs, np.sort(f)[:30])


def test_round_wheel_on_ideal_track_stays_round(tmp_path):
    # Round wheels, no unbalance, no irregularity: the wear of each window is uniform around the
    # wheel except (i) where the wheel rolled a little more than n-bar revolutions in the window
    # (windows are whole time steps and the rolling radius is r0 - delta/2: a narrow band gets
    # one extra pass, at a different angle every window) and (ii) a decaying transient of the
    # elastic wheelset, which starts from a non-rotating static deflection. No order grows.
    scen = ice1(oor_amplitude_m=0.0, name="round", settle_s=1.0)
    execute(scen, tmp_path / "round.h5", windows=3)
    res = Result(tmp_path / "round.h5")
    for w in ("wheel_left", "wheel_right"):
        maps = res.slow(f"radius_deviation_m.{w}")
        spreads = []
        for k in range(1, maps.shape[0]):
            d = maps[k] - maps[k - 1]
            assert d.max() < 0  # every segment wears
            rel = d / np.median(d)
            band = int(np.argmax(rel))
            assert rel.max() < 1.0 + 0.2  # one extra pass over a narrow band at most
            mask = np.ones(d.size, dtype=bool)
            mask[np.arange(band - 8, band + 9) % d.size] = False
            spreads.append(np.ptp(rel[mask]))
        assert max(spreads) < 1e-3, spreads
        assert spreads[-1] <= spreads[0], spreads  # the transient decays
        # no spurious low-order growth: orders 1-5 of the accumulated map stay below 2e-3 of
        # the mean radius loss
        dr = maps[-1] - maps[0]
        amp = 2 * np.abs(np.fft.rfft(dr)[1:6]) / dr.size
        assert np.all(amp < 2e-3 * abs(dr.mean())), amp / abs(dr.mean())


def _short_summary(name, tmp_path, **overrides):
    params = dict(SHORT)
    params.update(overrides)
    scen = _named(name, **params)
    path = tmp_path / f"{name}.h5"
    execute(scen, path, windows=2)
    res = Result(path)
    out = {}
    for w in ("wheel_left", "wheel_right"):
        dr = res.slow(f"radius_deviation_m.{w}")[-1]
        spec = np.fft.rfft(dr) / dr.size
        mass = res.slow(f"wear_mass_loss_kg.{w}")[-1].sum()
        out[w] = {
            "mean_radius_loss_m": float(-dr.mean()),
            "order_amplitudes_m": (2 * np.abs(spec[1:8])).tolist(),
            "mass_loss_kg": float(mass),
        }
    return out


def _compare(a, b, rtol):
    for w in a:
        for key in ("mean_radius_loss_m", "mass_loss_kg"):
            assert a[w][key] == pytest.approx(b[w][key], rel=rtol), (w, key)
        assert np.allclose(
            a[w]["order_amplitudes_m"], b[w]["order_amplitudes_m"], rtol=rtol, atol=1e-12
        )


@pytest.mark.parametrize("name", SCENARIOS)
def test_short_runs_match_the_stored_reference(name, tmp_path):
    got = _short_summary(name, tmp_path)
    ref = json.loads(REFERENCE.read_text())[name]
    _compare(got, ref, rtol=1e-4)
    for w in got:  # wear happened and it is not negative
        assert got[w]["mass_loss_kg"] > 0 and got[w]["mean_radius_loss_m"] > 0


def test_reference_tolerance_catches_a_changed_wear_law(tmp_path):
    # Archard instead of Krause-Poll: the short-run figures must move far beyond the tolerance
    got = _short_summary("ice1-oor3", tmp_path, wear_law="archard")
    ref = json.loads(REFERENCE.read_text())["ice1-oor3"]
    with pytest.raises(AssertionError):
        _compare(got, ref, rtol=1e-4)


def test_scenario_file_errors_name_file_key_and_choices(tmp_path):
    import subprocess
    import sys

    src = Path(__file__).parents[3] / "railmbs/plugins/studies_ice1/scenarios/ice1-oor3.toml"
    cases = [
        (
            'wear_law = "krause-poll"',
            'wear_law = "krause"',
            ["unknown wear law 'krause'", "krause-poll"],
        ),
        ("speed_km_h = 256.0", "speed_km_h = -256.0", ["speed_km_h", "-256.0"]),
        ("speed_km_h = 256.0", "speed = 256.0", ["unknown parameter 'speed'", "speed_km_h"]),
    ]
    for old, new, words in cases:
        f = tmp_path / "bad.toml"
        f.write_text(src.read_text().replace(old, new))
        out = subprocess.run(
            [sys.executable, "-m", "railmbs.cli", "run", str(f), "-o", str(tmp_path / "x.h5")],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert out.returncode == 2, out.stderr
        assert "bad.toml" in out.stderr and all(w in out.stderr for w in words), out.stderr
        assert "Traceback" not in out.stderr
