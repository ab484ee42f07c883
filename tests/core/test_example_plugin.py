"""The example third-party plugin installs, is discovered through its entry point and works."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    target = tmp_path_factory.mktemp("site")
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(target),
            str(ROOT / "examples" / "plugin_example"),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    if out.returncode != 0:
        pytest.fail(f"pip install of the example plugin failed: {out.stderr[-2000:]}")
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(target), os.environ.get("PYTHONPATH", "")]),
    }
    return env


def test_example_plugin_is_discovered_and_usable(installed, tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", "plugins", "--json"],
        capture_output=True,
        text=True,
        env=installed,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    plugins = {p["name"]: p for p in json.loads(out.stdout)["plugins"]}
    assert plugins["example"]["provides"]["force_elements"] == ["cubic_spring"]
    assert plugins["example"]["version"] == "0.1.0"
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "railmbs.cli",
            "run",
            "example-cubic-oscillator",
            "-o",
            str(tmp_path / "c.h5"),
            "--quiet",
            "--json",
        ],
        capture_output=True,
        text=True,
        env=installed,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["windows_complete"] == 2


def test_example_plugin_passes_the_contract_suite(installed):
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            str(ROOT / "examples" / "plugin_example" / "tests"),
        ],
        capture_output=True,
        text=True,
        env=installed,
        timeout=600,
    )
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
    assert "3 passed" in out.stdout


#: evaluates the contact-patch records of a scenario at the last state of a result file
_RECORDS = """
import json, sys
from railmbs.core.results import Result
from railmbs.core.scenario import load
from railmbs.rail import contact_patch as cp
sc = load(sys.argv[1])
model = sc.vehicle.compile()
res = Result(sys.argv[2])
model.rhs(float(res.window("t_end_s")[-1]), res.window("state")[-1])
out = {}
for el in sc.vehicle.elements:
    if el.type_name == "wheel_rail_contact":
        a = model.aux_offsets[el.name]
        out[el.name] = dict(zip(cp.FIELD_NAMES, model.aux[a : a + cp.N_FIELDS].tolist()))
print(json.dumps({"records": out, "window_s": sc.window_s}))
"""


def test_third_party_wear_law_and_contact_model_run_compiled(installed, tmp_path):
    """A copy of ice1-oor3.toml with the plugin's wear law and tangential model, two windows.

    Hand calculation of the steady wear rate: with the spin held by the governor (a steady
    longitudinal creepage; round wheels, so the rolling is steady) Kalker's linear theory gives
    ``Fx = -G a b C11 xi`` on each wheel (the example model, unsaturated; FASTSIM would give a
    force 17 % lower here), ``P_R = V |Fx xi + Fy eta|`` (paper eq. 14) and the wear law
    ``dm/dt = k P_R``, so the cumulative mass after two windows is ``c_w k P_R 2 T_w``.
    """
    import h5py

    from railmbs.rail.kalker import kalker_coefficients

    src = (ROOT / "railmbs/plugins/studies_ice1/scenarios/ice1-oor3.toml").read_text()
    k = 1.0e-9
    src = src.replace('wear_law = "krause-poll"', 'wear_law = "example-linear"')
    src = src.replace("oor_amplitude_m = 2.0e-5", "oor_amplitude_m = 0.0")
    src = src.replace("dt_s = 2.0e-4", "dt_s = 1.0e-4")  # the governor needs 1e-4 s
    # c_w = 1: the wear of two windows leaves the creepage as it was (with c_w = 1e4 the worn
    # radius changes the steady creepage by about 10 % within the two windows)
    src = src.replace("c_w = 10000.0", "c_w = 1.0")
    assert 'wear_law = "example-linear"' in src and "dt_s = 1.0e-4" in src
    assert "c_w = 1.0" in src
    src += (
        'tangential_model = "example-linear-creep"\n'
        f"wear_law_parameters = {{ k_kg_per_j = {k!r} }}\n"
        "tangential_parameters = { scale = 1.0 }\n"
        'spin = "prescribed"\n'
        "spin_reference_radius_offset_m = 2.0e-4\n"
    )
    toml = tmp_path / "example.toml"
    toml.write_text(src)
    h5 = tmp_path / "example.h5"
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", "run", str(toml), "--windows", "2", "-o", str(h5)]
        + ["--quiet", "--json"],
        capture_output=True,
        text=True,
        env=installed,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert json.loads(out.stdout)["windows_complete"] == 2
    script = tmp_path / "records.py"
    script.write_text(_RECORDS)
    out = subprocess.run(
        [sys.executable, str(script), str(toml), str(h5)],
        capture_output=True,
        text=True,
        env=installed,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    data = json.loads(out.stdout)
    nu = 0.3  # the ICE 1 study's steel (EN 13261/13262 nominal, studies_ice1/parameters.py)
    g_pa = 2.1e11 / (2 * (1 + nu))
    with h5py.File(h5, "r") as f:
        model = json.loads(f.attrs["model"]) if "model" in f.attrs else {}
        masses = {
            w: f[f"slow/wear_mass_loss_kg.{w}"][-1].sum() for w in ("wheel_left", "wheel_right")
        }
    assert not model or "example-linear" in json.dumps(model)
    for wheel, mass in masses.items():
        rec = data["records"][f"contact_{wheel}"]
        a, b, xi = rec["a_m"], rec["b_m"], rec["xi"]
        c11, _, _ = kalker_coefficients(a / b, nu)
        assert xi > 5e-4  # the governor holds a steady longitudinal creepage
        assert rec["fx_n"] == pytest.approx(-g_pa * a * b * c11 * xi, rel=1e-9)
        assert abs(rec["fx_n"]) < rec["mu"] * rec["normal_force_n"]  # below the clip
        p_r = rec["speed_m_s"] * abs(rec["fx_n"] * xi + rec["fy_n"] * rec["eta"])
        assert rec["frictional_power_w"] == pytest.approx(p_r, rel=1e-9)
        expected = 1.0 * k * p_r * 2 * data["window_s"]  # c_w k P_R t
        print(f"{wheel}: mass {mass:.6e} kg, hand {expected:.6e} kg, {mass / expected - 1:+.2e}")
        assert mass == pytest.approx(expected, rel=1e-3), (wheel, mass, expected)
