"""Wear loop through the runner: HDF5 result -> `railmbs report` -> resume; bad input."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest
from test_wear_loop_physics import (  # the test element, law and scenario plugin
    K_MILD,
    R0,
    RHO,
    V0,
    _wear_loop_plugin,  # noqa: F401  (module-scoped autouse fixture)
    build_model,
    entry,
)

from railmbs.cli import main
from railmbs.core.errors import InputError, NumericalInstabilityError
from railmbs.core.results import Result, ResultWriter
from railmbs.core.scenario import build
from railmbs.core.vehicle import Vehicle
from railmbs.plugins.wear_frictional_power.deposit import SegmentResolutionWarning
from railmbs.plugins.wear_frictional_power.process import add_wheel_wear


def execute(*args, **kwargs):
    from railmbs.core.runner import execute as run  # lazy (see test_wear_loop_physics)

    return run(*args, **kwargs)


def resume(*args, **kwargs):
    from railmbs.core.runner import resume as run

    return run(*args, **kwargs)


def _eq18_per_rev(fx=-4000.0, xi=1e-3, b=5e-3, c_w=1e4):
    return c_w * K_MILD * abs(V0 * fx * xi) / (RHO * 2 * b * V0)


def test_execute_report_and_resume(tmp_path, capsys):
    """A run written by the runner is reported (JSON against hand calculations) and a run
    stopped after 3 windows and resumed equals the uninterrupted run bit for bit (the pending
    wear of an unfinished n-bar period lives in slow states)."""
    params = {"n_bar": 4.0, "beta_per_m": 2e4}
    full = tmp_path / "full.h5"
    execute(build("test-wear-loop", params), full, windows=6)
    part = tmp_path / "part.h5"
    execute(build("test-wear-loop", params), part, windows=3)
    assert Result(part).n_windows == 3
    resume(part, windows=6)
    a, b = Result(full), Result(part)
    assert a.n_windows == b.n_windows == 6
    for name in a.slow_names():
        assert np.array_equal(a.slow(name), b.slow(name)), name
    assert np.array_equal(a.window("state"), b.window("state"))

    # report of a run without feedback: uniform wear on the order-3 shape (hand calculation)
    plain = tmp_path / "plain.h5"
    execute(build("test-wear-loop", {"n_bar": 2.0}), plain, windows=6)
    plots = tmp_path / "plots"
    assert main(["report", str(plain), "--json", "--plots", str(plots)]) == 0
    rep = json.loads(capsys.readouterr().out)
    wheel = rep["wheels"]["left"]
    assert rep["windows_complete"] == 6
    assert wheel["mean_radius_loss_mm"] == pytest.approx(1e3 * 6 * _eq18_per_rev(), rel=1e-9)
    assert wheel["dominant_order"] == 3
    amps = wheel["order_amplitudes_mm"]
    assert len(amps) == 20
    assert amps[2] == pytest.approx(0.02, rel=1e-9)
    assert max(amps[:2] + amps[3:]) < 1e-12
    # segment centres (k + 1/2) deg: the extremes of cos(3 phi) are sampled 1.5 deg off
    assert wheel["peak_to_peak_mm"] == pytest.approx(0.04 * math.cos(math.radians(1.5)), rel=1e-9)
    hist = wheel["history"]
    window_s = Result(plain).meta["window_s"]
    km = [1e4 * V0 * window_s * k / 1e3 for k in range(7)]
    np.testing.assert_allclose(hist["equivalent_distance_km"], km, rtol=1e-12)
    assert wheel["equivalent_distance_km"] == pytest.approx(km[-1], rel=1e-12)
    # the map changes every n-bar = 2 windows only
    losses = hist["mean_radius_loss_mm"]
    assert losses[1] == pytest.approx(losses[0], abs=1e-15) and losses[2] > losses[1]
    assert wheel["c_w"] == 1e4 and wheel["updates"] == 3
    assert (plots / "wear_left.png").stat().st_size > 1000
    assert rep["plots"] == [str(plots / "wear_left.png")]
    assert main(["report", str(plain)]) == 0
    assert "dominant order 3" in capsys.readouterr().out


def test_diagnostics_carry_the_progress_value(tmp_path):
    out = tmp_path / "r.h5"
    execute(build("test-wear-loop", {"n_bar": 1.0}), out, windows=2)
    diag = Result(out).diagnostics()
    key = "wear.left.largest_order_amplitude_mm.progress_value"
    assert key in diag and diag[key][-1] == pytest.approx(0.02, rel=1e-9)
    mass = diag["wear.left.mass_loss_kg"]
    assert np.all(np.diff(mass) > 0)


def test_report_bad_files(tmp_path, capsys):
    assert main(["report", str(tmp_path / "missing.h5")]) == 2
    assert "does not exist" in capsys.readouterr().err
    empty = tmp_path / "empty.h5"
    ResultWriter(empty).create(
        scenario={"name": "x"},
        model={},
        plugins={},
        integrator={},
        window_s=1.0,
        n_windows=1,
        state_names=[],
        slow0={},
    )
    assert main(["report", str(empty), "--json"]) == 2
    assert "no radius maps" in capsys.readouterr().err


def _vehicle_and_contact():
    v = Vehicle(speed_m_s=V0, gravity_m_s2=0.0)
    ws = v.add_body(
        "ws", mass_kg=1.0, inertia_kg_m2=[1.0, 1.0, 1.0], locked=["x", "y", "z", "rz", "rx"]
    )
    c = v.connect(
        "test_table_patch",
        ws.marker("origin"),
        v.track.marker("origin"),
        table=np.array([entry()]),
        n_patches=1,
        speed_m_s=V0,
        table_dt_s=1e-4,
    )
    return v, c


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"c_w": 0.0}, "field 'c_w' must be > 0, got 0.0"),
        ({"c_w": -5.0}, "field 'c_w'"),
        ({"revolutions_per_update": 0.5}, "field 'revolutions_per_update'"),
        ({"law_parameters": {"k_mild_kg_per_j": -1e-10}}, "k_mild_kg_per_j"),
        ({"law": "archard", "law_parameters": {"coefficient": -1.0}}, "coefficient"),
        ({"law": "no-such-law"}, "unknown wear law 'no-such-law'"),
        ({"n_phi": 2}, "field 'n_phi'"),
        ({"smoothing_segments": 4}, "smoothing_segments"),
        ({"width_mode": "contact", "n_y": 3}, "n_y"),
        ({"density_kg_m3": -1.0}, "density_kg_m3"),
    ],
)
def test_bad_input(kwargs, match):
    v, c = _vehicle_and_contact()
    with pytest.raises(InputError, match=match) as exc:
        add_wheel_wear(v, c, "left", **kwargs)
    assert "\n" not in str(exc.value)


def test_too_few_segments_warn_with_the_minimum():
    v, c = _vehicle_and_contact()
    with pytest.warns(SegmentResolutionWarning, match=r"n_phi >= 241"):
        add_wheel_wear(v, c, "left", n_phi=100, patch_semi_axis_m=6e-3)
    assert math.ceil(math.pi * R0 / 6e-3) == 241


def test_negative_rate_of_a_broken_law_stops_the_run(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = build_model([entry()], law="test-negative", windows=2)
    with pytest.raises(NumericalInstabilityError, match="test-negative"):
        execute(sc, tmp_path / "bad.h5")
    assert Result(tmp_path / "bad.h5").n_windows == 0


def test_smoothing_conserves_mass_and_flattens_a_pulse():
    """Smoothing (off by default) spreads each update over neighbours, keeping the mass."""
    from test_wear_loop_physics import TWO_PI, run

    dphi = TWO_PI / 360
    res = {}
    for width in (0, 5):
        sc = build_model([entry()], gate=(100.5 * dphi, 101.5 * dphi), n_bar=1.0, windows=2)
        sc.processes[0].smoothing_segments = width
        model, rec, map0 = run(sc)
        res[width] = map0 - rec.maps[-1]
    assert res[5].sum() == pytest.approx(res[0].sum(), rel=1e-12)
    assert res[5].max() < res[0].max() and np.count_nonzero(res[5]) > np.count_nonzero(res[0])


def _contact_with_surface(surface):
    import railmbs

    v = railmbs.Vehicle(speed_m_s=V0)
    ws = v.add_body("ws", mass_kg=1800.0, inertia_kg_m2=[1100.0, 120.0, 1100.0])
    m = ws.add_marker("wheel_left", [0, 0.75, 0])
    c = v.connect(
        "wheel_rail_contact", m, v.track.marker("origin"), side="left", wheel_surface=surface
    )
    return v, c


def test_wear_on_another_wheel_surface_than_the_contact_cannot_be_built():
    import railmbs

    own = railmbs.WheelSurface("left", 360)
    other = railmbs.WheelSurface("left", 180, band_width_m=0.04)
    v, c = _contact_with_surface(own)
    with pytest.raises(InputError) as exc:
        v.add("wheel_wear", c, wheel_surface=other)
    msg = str(exc.value)
    assert "n_phi=360" in msg and "n_phi=180" in msg and "\n" not in msg
    with pytest.raises(InputError, match="'n_phi': the layout comes from contact element"):
        v.add("wheel_wear", c, n_phi=180)
    # the contact's own surface: built, and the process belongs to the vehicle
    proc = v.add("wheel_wear", c, wheel_surface=own, patch_semi_axis_m=None)
    assert v.processes == [proc]
    assert v.observers[-1].params["n_phi"] == own.n_phi
