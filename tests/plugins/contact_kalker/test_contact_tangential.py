"""Tangential contact models: the shared contract, linear theory, Polach, the creep CLI."""

from __future__ import annotations

import json
import math

import pytest

from railmbs.cli import main
from railmbs.core.errors import InputError
from railmbs.core.registry import registry
from railmbs.plugins.contact_kalker.fastsim import Fastsim
from railmbs.plugins.contact_kalker.linear import LinearKalker
from railmbs.plugins.contact_kalker.polach import Polach
from railmbs.rail.contracts import TangentialContactModel
from railmbs.rail.kalker import flexibilities, kalker_coefficients
from railmbs.testing.tangential_models import check_tangential_model

CLI = [
    "creep",
    "--a-mm",
    "8",
    "--b-mm",
    "4",
    "--normal-force-n",
    "82000",
    "--mu",
    "0.3",
    "--xi",
    "0",
    "--eta",
    "-0.000625",
    "--phi-per-m",
    "0.625",
    "--shear-modulus-pa",
    "82e9",
    "--poisson",
    "0.28",
    "--speed-m-s",
    "30",
]


@pytest.mark.parametrize("name", ["fastsim", "linear", "polach"])
def test_registered_models_follow_the_contract(name):
    cls = registry().get("contact_models", name)
    assert issubclass(cls, TangentialContactModel) and cls.name == name
    check_tangential_model(cls(), max_examples=25)


def test_contract_detects_a_broken_model():
    class WrongSign(LinearKalker):
        def solve(self, *args):
            out = super().solve(*args)
            return {**out, "fx_n": -out["fx_n"]}

    with pytest.raises(AssertionError):
        check_tangential_model(WrongSign(), max_examples=10)


def test_linear_theory_closed_form():
    a, b, g, nu = 8e-3, 4e-3, 8.2e10, 0.28
    c11, c22, c23 = kalker_coefficients(a / b, nu)
    out = LinearKalker().solve(a, b, 1e-3, -2e-3, 0.5, 5e4, 0.3, g, nu, 20.0)
    assert out["fx_n"] == pytest.approx(-g * a * b * c11 * 1e-3)
    assert out["fy_n"] == pytest.approx(-g * a * b * c22 * -2e-3 - g * (a * b) ** 1.5 * c23 * 0.5)
    # Mz: linear limit of the simplified theory, Mz = pi a^3 b eta/(4 L2) - 8 a^2 b^3 phi/(15 L3)
    _, l2, l3 = flexibilities(a, b, g, nu)
    mz = math.pi * a**3 * b * -2e-3 / (4 * l2) - 8 * a**2 * b**3 * 0.5 / (15 * l3)
    assert out["mz_n_m"] == pytest.approx(mz)
    work = -20.0 * (out["fx_n"] * 1e-3 + out["fy_n"] * -2e-3 + out["mz_n_m"] * 0.5)
    assert out["frictional_power_w"] == pytest.approx(work) and work > 0.0


def test_fastsim_tends_to_linear_theory_including_spin_moment():
    a, b, g, nu = 6e-3, 5e-3, 8.2e10, 0.28
    for creep in ((2e-6, 0.0, 0.0), (0.0, 2e-6, 0.0), (0.0, 0.0, 2e-3), (1e-6, -1e-6, 1e-3)):
        lin = LinearKalker().solve(a, b, *creep, 5e4, 0.3, g, nu, 20.0)
        fs = Fastsim().solve(a, b, *creep, 5e4, 0.3, g, nu, 20.0)
        scale = math.hypot(lin["fx_n"], lin["fy_n"])
        assert math.hypot(fs["fx_n"] - lin["fx_n"], fs["fy_n"] - lin["fy_n"]) < 0.02 * scale
        assert fs["mz_n_m"] == pytest.approx(lin["mz_n_m"], rel=0.02, abs=1e-9)


def test_polach_saturation_curve():
    # pure longitudinal creepage: F = -(2 Q mu / pi)(eps / (1 + eps^2) + atan eps) (Polach 1999)
    a, b, g, nu, q, mu = 6e-3, 5e-3, 8.2e10, 0.28, 5e4, 0.3
    c11 = kalker_coefficients(a / b, nu)[0]
    for xi in (1e-4, 1e-3, 1e-2, 0.2):
        eps = g * math.pi * a * b * c11 * xi / (4 * q * mu)
        ref = -(2 * q * mu / math.pi) * (eps / (1 + eps**2) + math.atan(eps))
        assert Polach().solve(a, b, xi, 0, 0, q, mu, g, nu, 20.0)["fx_n"] == pytest.approx(ref)
    big = Polach().solve(a, b, 0.5, 0.0, 0.0, q, mu, g, nu, 20.0)["fx_n"]
    assert -mu * q <= big < -0.99 * mu * q


def test_polach_close_to_fastsim_for_pure_creepage():
    # both approximate Kalker's theory; for pure longitudinal creepage they agree within ~10 %
    # over the whole creep curve (Polach 1999, Fig. 3 shows the same against FASTSIM)
    a, b, g, nu, q, mu = 6e-3, 5e-3, 8.2e10, 0.28, 5e4, 0.3
    for xi in (2e-4, 1e-3, 3e-3, 1e-2):
        p = Polach().solve(a, b, xi, 0, 0, q, mu, g, nu, 20.0)["fx_n"]
        f = Fastsim().solve(a, b, xi, 0, 0, q, mu, g, nu, 20.0)["fx_n"]
        assert p == pytest.approx(f, rel=0.10)


def test_polach_friction_decrease_and_reduction_factors():
    a, b, g, nu, q, mu = 6e-3, 5e-3, 8.2e10, 0.28, 5e4, 0.3
    base = Polach().solve(a, b, 0.05, 0, 0, q, mu, g, nu, 30.0)["fx_n"]
    falling = Polach(friction_a=0.4, friction_b_s_m=0.6).solve(
        a, b, 0.05, 0, 0, q, mu, g, nu, 30.0
    )["fx_n"]
    assert abs(falling) < abs(base)
    reduced = Polach(k_a=0.5, k_s=0.2).solve(a, b, 1e-4, 0, 0, q, mu, g, nu, 30.0)["fx_n"]
    lin = Polach().solve(a, b, 1e-4, 0, 0, q, mu, g, nu, 30.0)["fx_n"]
    assert reduced == pytest.approx(lin * (0.5 + 0.2) / 2.0, rel=0.01)  # initial slope kA + kS
    with pytest.raises(InputError, match="k_a"):
        Polach(k_a=0.0)


def _run_cli(capsys, argv):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("model", ["fastsim", "linear", "polach"])
def test_creep_cli_json(capsys, model):
    code, out, _ = _run_cli(capsys, [*CLI, "--model", model, "--json"])
    assert code == 0
    data = json.loads(out)
    for key in ("fx_n", "fy_n", "mz_n_m", "frictional_power_w", "slip_area_share"):
        assert key in data
    assert data["fy_n"] < 0.0  # opposes the positive lateral contribution of spin
    assert data["frictional_power_w"] >= 0.0


def test_creep_cli_default_grid_within_two_percent_of_converged(capsys):
    _, out, _ = _run_cli(capsys, [*CLI, "--json"])
    default = json.loads(out)
    _, out, _ = _run_cli(capsys, [*CLI, "--grid", "400", "400", "--json"])
    fine = json.loads(out)
    for key in ("fy_n", "mz_n_m", "frictional_power_w", "slip_area_share"):
        assert default[key] == pytest.approx(fine[key], rel=0.02), key


@pytest.mark.parametrize(
    "extra, field",
    [
        (["--mu", "0"], "mu"),
        (["--a-mm", "-1"], "a_m"),
        (["--eta", "nan"], "eta"),
        (["--model", "nope"], "nope"),
        (["--model", "linear", "--grid", "4", "4"], "grid"),
    ],
)
def test_creep_cli_bad_input(capsys, extra, field):
    code, _, err = _run_cli(capsys, [*CLI, *extra])
    assert code == 2
    assert field in err and err.count("\n") == 1


def test_creep_cli_lifted_wheel(capsys):
    argv = [*CLI, "--json"]
    argv[argv.index("--normal-force-n") + 1] = "0"
    code, out, _ = _run_cli(capsys, argv)
    data = json.loads(out)
    assert code == 0 and data["fx_n"] == data["fy_n"] == data["frictional_power_w"] == 0.0
