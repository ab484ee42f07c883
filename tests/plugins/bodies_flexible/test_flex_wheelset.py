"""ICE 1 BA 14-like wheelset: calibration against the paper and geometry-file errors."""

from __future__ import annotations

import numpy as np
import pytest

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
from railmbs.plugins.bodies_flexible.beam.campbell import campbell_diagram, kmh_to_rad_s
from railmbs.plugins.bodies_flexible.beam.rotor_geometry import load_geometry
from railmbs.plugins.bodies_flexible.modes import modal_analysis
from railmbs.plugins.studies_ice1.wheelset import ice1_ba14_geometry

# Paper §3.2 (free-free FE model, ANSYS SOLID73): frequency [Hz], multiplicity, tolerance
PAPER = [
    ("torsion", "anti-metric", 1, 82.5, 1, 0.03),
    ("bending", "symmetric", 1, 84.6, 2, 0.03),
    ("bending", "anti-metric", 1, 131.8, 2, 0.03),
    ("bending", "symmetric", 2, 188.5, 2, 0.03),
    ("umbrella", "symmetric", 1, 235.0, 1, 0.08),
    ("torsion", "symmetric", 1, 261.0, 1, 0.08),
    ("umbrella", "anti-metric", 1, 296.1, 1, 0.08),
]


@pytest.fixture(scope="module")
def ice_modes():
    return modal_analysis(build_fe_model(ice1_ba14_geometry()))


def test_ice1_free_free_frequencies_match_paper(ice_modes):
    elastic = ice_modes.elastic(300.0)
    for kind, sym, order, f_paper, mult, tol in PAPER:
        found = [m for m in elastic if (m.kind, m.symmetry, m.order) == (kind, sym, order)]
        assert len(found) == mult, (kind, sym, order, [m.label for m in elastic])
        for m in found:
            assert abs(m.frequency_hz / f_paper - 1) < tol, (m.label, m.frequency_hz)
        if mult == 2:
            assert {m.plane for m in found} == {"xy", "xz"}


def test_ice1_mode_order_and_rigid_modes(ice_modes):
    # the paper's order below 300 Hz, and exactly 6 rigid-body modes
    assert sum(m.kind == "rigid" for m in ice_modes.modes) == 6
    seq = []
    for m in ice_modes.elastic(300.0):
        key = (m.kind, m.symmetry, m.order)
        if not seq or seq[-1] != key:
            seq.append(key)
    assert seq == [p[:3] for p in PAPER]


def test_ice1_mass_plausible():
    geo = ice1_ba14_geometry()
    fe = build_fe_model(geo)
    m = float(np.sum(fe.mass[0::6, 0::6]))  # x-translation block times ones
    assert m == pytest.approx(geo.total_mass_kg(), rel=1e-12)
    assert 1400.0 < m < 2200.0


def test_ice1_campbell_split_at_300kmh():
    fe = build_fe_model(ice1_ba14_geometry())
    tracks = campbell_diagram(fe, kmh_to_rad_s([0.0, 150.0, 300.0], 0.46))
    assert len(tracks) == 7
    labels = {t.label for t in tracks}
    assert "1st symmetric bending forward" in labels and "1st symmetric bending backward" in labels
    pairs: dict[str, dict[str, list[float]]] = {}
    for t in tracks:
        if t.kind == "bending":
            base = t.label.replace(" forward", "").replace(" backward", "")
            pairs.setdefault(base, {})[t.whirl] = t.frequency_hz
    assert len(pairs) == 3
    for fb in pairs.values():
        assert fb["forward"][0] == pytest.approx(fb["backward"][0], rel=1e-9)
        assert fb["forward"][2] > fb["forward"][0] > fb["backward"][2]


BASE = """
[material]
E_pa = 2.1e11
poisson = 0.3
density_kg_m3 = 7850.0
[[segment]]
x_start_m = 0.0
x_end_m = 1.0
outer_diameter_m = 0.18
inner_diameter_m = 0.0
[[segment]]
x_start_m = {s2}
x_end_m = 2.0
outer_diameter_m = {d2}
[[disc]]
name = "wheel"
x_m = {xd}
mass_kg = 300.0
polar_inertia_kg_m2 = 35.0
diametral_inertia_kg_m2 = 18.0
"""


def write(tmp_path, **kw):
    vals = {"s2": 1.0, "d2": 0.18, "xd": 0.25}
    vals.update(kw)
    p = tmp_path / "rotor.toml"
    p.write_text(BASE.format(**vals))
    return p


def test_geometry_file_ok(tmp_path):
    geo = load_geometry(write(tmp_path))
    assert len(geo.segments) == 2 and geo.discs[0].name == "wheel"


@pytest.mark.parametrize(
    "kw, words",
    [
        ({"s2": 0.9}, ["segment", "x_start_m", "0.9", "overlaps"]),
        ({"xd": 2.5}, ["disc", "x_m", "2.5", "off the axle"]),
        ({"d2": -0.1}, ["segment", "outer_diameter_m", "-0.1"]),
    ],
)
def test_geometry_file_errors(tmp_path, kw, words):
    p = write(tmp_path, **kw)
    with pytest.raises(InputError) as exc:
        load_geometry(p)
    msg = str(exc.value)
    assert str(p) in msg and "\n" not in msg
    for w in words:
        assert w in msg


def test_geometry_missing_field(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(BASE.format(s2=1.0, d2=0.18, xd=0.25).replace("mass_kg = 300.0\n", ""))
    with pytest.raises(InputError, match=r"bad.toml: \[\[disc\]\] 1: missing field 'mass_kg'"):
        load_geometry(p)


def test_packaged_geometry_file_matches_builtin(ice_modes):
    from importlib.resources import files

    path = files("railmbs.plugins.studies_ice1") / "data" / "ice1_ba14.toml"
    modal = modal_analysis(build_fe_model(load_geometry(str(path))))
    a = [m.frequency_hz for m in modal.elastic(300.0)]
    b = [m.frequency_hz for m in ice_modes.elastic(300.0)]
    assert np.allclose(a, b, rtol=1e-9)
