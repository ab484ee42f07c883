"""Krause–Poll law (paper eq. 12–14): hand calculations, the factor-3 jump, power definitions,
the threshold plausibility calculation and bad input."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

import railmbs
from railmbs.core.errors import InputError
from railmbs.plugins.wear_frictional_power.krause_poll import KrausePoll
from railmbs.plugins.wear_frictional_power.testing import operating_point_patch
from railmbs.rail import contact_patch as cp


@pytest.fixture(autouse=True)
def _only_wear_plugins(monkeypatch):
    """Registry with the two wear plugins only, so these tests do not depend on the state of
    other plugins."""
    from importlib.metadata import entry_points

    from railmbs.core import registry as reg

    keep = {"wear_frictional_power", "wear_archard"}
    others = [ep.name for ep in entry_points(group="railmbs") if ep.name not in keep]
    monkeypatch.setenv("RAILMBS_DISABLE_PLUGINS", ",".join(others))
    reg.reset()
    yield
    reg.reset()


def _rate(law, rec):
    return float(law.kernel(rec, law.parameters()))


def test_registered_under_its_name():
    reg = railmbs.registry()
    assert reg.wear_laws["krause-poll"] is KrausePoll
    assert reg.owner("wear_laws", "krause-poll") == "wear_frictional_power"


@pytest.mark.parametrize(
    "power_w, expected_kg_s, regime",
    [
        (300.0, 7e-10 * 300.0, "mild"),  # P/A = 3e6 W/m^2 <= 4e6
        (400.0, 7e-10 * 400.0, "mild"),  # exactly at the threshold: mild (eq. 13 uses <=)
        (500.0, 2.1e-9 * 500.0, "severe"),  # P/A = 5e6 W/m^2
    ],
)
def test_hand_calculation(power_w, expected_kg_s, regime):
    law = KrausePoll()
    rec = operating_point_patch(1e5, power_w, 1e-4, 0.05, 70.0)
    assert _rate(law, rec) == pytest.approx(expected_kg_s, rel=1e-12)
    assert law.regimes[int(law.regime_kernel(rec, law.parameters()))] == regime
    assert law.regime(rec) == regime


def test_factor_three_jump_at_threshold():
    law = KrausePoll()
    area = 1.3e-4
    below = operating_point_patch(1e5, 4e6 * area * (1 - 1e-9), area, 0.05, 70.0)
    above = operating_point_patch(1e5, 4e6 * area * (1 + 1e-9), area, 0.05, 70.0)
    assert _rate(law, above) / _rate(law, below) == pytest.approx(3.0, rel=1e-8)


def test_paper_power_uses_forces_times_rigid_slip_without_spin():
    law = KrausePoll()
    rec = cp.make(
        normal_force_n=1e5,
        fx_n=-2000.0,
        fy_n=-1000.0,
        xi=1e-3,
        eta=5e-4,
        phi_per_m=0.5,
        mz_n_m=-30.0,
        speed_m_s=50.0,
        area_m2=1e-4,
        frictional_power_w=999.0,
        frictional_power_local_w=200.0,
        active=1.0,
    )
    # |V0 (Fx xi + Fy eta)| = 50 * (2 + 0.5) = 125 W; spin and Mz do not enter
    assert law.frictional_power_w(rec) == pytest.approx(125.0, rel=1e-14)
    assert _rate(law, rec) == pytest.approx(7e-10 * 125.0, rel=1e-12)
    local = KrausePoll(power="local")
    assert _rate(local, rec) == pytest.approx(7e-10 * 200.0, rel=1e-12)
    record = KrausePoll(power="record")
    # 999 W / 1e-4 m^2 = 9.99e6 W/m^2 > 4e6: severe
    assert _rate(record, rec) == pytest.approx(2.1e-9 * 999.0, rel=1e-12)


def test_inactive_patch_does_not_wear():
    law = KrausePoll()
    rec = operating_point_patch(1e5, 500.0, 1e-4, 0.05, 70.0)
    rec[cp.ACTIVE] = 0.0
    assert _rate(law, rec) == 0.0 and law.mass_loss_rate(rec) == 0.0


def _hertz_semi_axes(normal_force_n, a_curv, b_curv, e_pa, nu):
    """Hertz semi-axes (Johnson 1985, eq. 4.39): a along x with curvature sum a_curv < b_curv."""

    def ratio(m):  # B/A as a function of e^2 = m
        return (ellipe(m) / (1 - m) - ellipk(m)) / (ellipk(m) - ellipe(m))

    m = brentq(lambda m: ratio(m) - b_curv / a_curv, 1e-9, 1 - 1e-12)
    e_star = e_pa / (2 * (1 - nu**2))
    a = (3 * normal_force_n * (ellipk(m) - ellipe(m)) / (2 * math.pi * e_star * m * a_curv)) ** (
        1 / 3
    )
    return a, a * math.sqrt(1 - m)


def test_threshold_plausibility_rolling_contact_at_250_kmh():
    """P_R/A of a rolling contact at 250 km/h lies around 1e5..1e7 W/m^2 for creepages
    1e-4..1e-3, so 4e6 W/m^2 separates mild and severe wear while the printed 4e-6 W/m^2 would
    make every rolling contact severe (docs/wear.md)."""
    v0 = 250 / 3.6
    n = 1e5  # wheel load of a high-speed wheelset [N]
    e_pa, nu, mu = 2.1e11, 0.3, 0.3
    g = e_pa / (2 * (1 + nu))
    r_wheel, r_rail = 0.46, 0.30  # wheel rolling radius, UIC60 crown radius [m]
    a, b = _hertz_semi_axes(n, 1 / (2 * r_wheel), 1 / (2 * r_rail), e_pa, nu)
    assert 5e-3 < a < 9e-3 and 3e-3 < b < a
    area = math.pi * a * b
    # Kalker C11 for b/a ~ 0.75 between nu = 0.25 (4.45) and 0.5 (5.50) (Kalker 1990, Table E.3)
    c11 = 4.45 + (5.50 - 4.45) * (0.3 - 0.25) / 0.25
    densities = []
    for xi in (1e-4, 1e-3):
        u = g * a * b * c11 * xi / (mu * n)
        fx = mu * n * (u - u**2 / 3 + u**3 / 27)  # Johnson–Vermeulen saturation (u < 3)
        p = fx * xi * v0
        densities.append(p / area)
        rec = cp.make(normal_force_n=n, fx_n=-fx, xi=xi, speed_m_s=v0, area_m2=area, active=1.0)
        assert KrausePoll().frictional_power_w(rec) == pytest.approx(p, rel=1e-12)
    lo, hi = densities
    assert 5e4 < lo < 1.5e5, lo  # ~8e4 W/m^2 at xi = 1e-4
    assert 3e6 < hi < 1e7, hi  # ~7e6 W/m^2 at xi = 1e-3
    assert lo < 4e6 < hi  # the default threshold lies inside the rolling range
    assert lo / 4e-6 > 1e10  # the printed value is >10 orders of magnitude below
    law = KrausePoll()
    regimes = []
    for xi, dens in zip((1e-4, 1e-3), densities, strict=True):
        rec = cp.make(
            normal_force_n=n,
            fx_n=-dens * area / (xi * v0),
            xi=xi,
            speed_m_s=v0,
            area_m2=area,
            active=1.0,
        )
        regimes.append(law.regime(rec))
        printed = KrausePoll(threshold_w_m2=4e-6)
        assert printed.regime(rec) == "severe"
    assert regimes == ["mild", "severe"]


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"k_mild_kg_per_j": -1e-10}, "k_mild_kg_per_j"),
        ({"k_severe_kg_per_j": 1e-10}, "k_severe_kg_per_j"),
        ({"threshold_w_m2": float("nan")}, "threshold_w_m2"),
        ({"power": "spin"}, "power"),
    ],
)
def test_bad_parameters(kwargs, field):
    with pytest.raises(InputError) as exc:
        KrausePoll(**kwargs)
    msg = str(exc.value)
    assert "krause-poll" in msg and field in msg and "\n" not in msg


def test_from_mapping_rejects_unknown_field():
    with pytest.raises(InputError, match="threshold"):
        KrausePoll.from_mapping({"treshold_w_m2": 1.0}, where="scenario.toml [wear]")
    law = KrausePoll.from_mapping({"threshold_w_m2": 1e5, "power": "local"})
    assert np.array_equal(law.parameters(), [7e-10, 2.1e-9, 1e5, 1.0])
