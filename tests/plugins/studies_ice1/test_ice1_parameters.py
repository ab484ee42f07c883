"""ICE 1 study parameters: hand calculations, consistency with the other plugins and the docs."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from railmbs.core.errors import InputError
from railmbs.plugins.studies_ice1 import parameters as P

DOCS = Path(__file__).resolve().parents[3] / "docs" / "studies.md"
UNIT_SUFFIXES = (
    "_m", "_kg", "_n", "_pa", "_rad", "_km", "_km_h", "_n_m", "_n_s_m", "_kg_m", "_kg_m2",
    "_kg_m3", "_m4", "_kg_per_j", "_w_m2", "_pa_m",
)  # fmt: skip
DIMENSIONLESS = {"c_w", "n_bar", "steel_nu", "friction_coefficient", "pad_loss_factor"}


def test_every_parameter_has_unit_source_and_unit_in_name():
    assert len(P.PARAMETERS) > 40
    for name, p in P.PARAMETERS.items():
        assert p.name == name and p.unit and p.source, name
        assert math.isfinite(p.value), name
        assert name in DIMENSIONLESS or name.endswith(UNIT_SUFFIXES), name
        if p.source.startswith("assumption"):
            assert len(p.note) > 20, f"assumption '{name}' needs a justification"


def test_paper_values():
    assert P.SPEED_OOR_M_S == pytest.approx(256 / 3.6) and P.SPEED_UNBALANCE_M_S == pytest.approx(
        264 / 3.6
    )
    assert P.OOR_ORDERS == (1, 2, 3, 5) and P.OOR_AMPLITUDE_M == 2e-5
    assert P.C_W == 1e4 and P.N_BAR == 10 and P.EQUIVALENT_DISTANCE_KM == 73_600
    assert P.U_WHEEL_KG_M == pytest.approx(0.050) and P.U_BRAKE_KG_M == pytest.approx(0.016)
    assert P.K_SEVERE_KG_PER_J == pytest.approx(3 * P.K_MILD_KG_PER_J)


def test_simulated_distance_and_time_hand_calculation():
    # 73 600 km / 10 000 = 7.36 km; at 256 km/h: 7360 m / 71.11 m/s = 103.5 s
    assert P.simulated_distance_m() == pytest.approx(7360.0)
    assert P.simulated_time_s() == pytest.approx(7360.0 / (256 / 3.6))
    assert P.simulated_time_s(P.SPEED_UNBALANCE_M_S) == pytest.approx(100.36, abs=0.01)
    # 7.36 km on a 0.46 m wheel: 2546 revolutions, i.e. 254 feedback updates at n-bar = 10
    assert P.wheel_revolutions(7360.0) == pytest.approx(7360 / (2 * math.pi * 0.46))
    with pytest.raises(InputError, match="field 'c_w'"):
        P.simulated_distance_m(73_600, 0.0)
    with pytest.raises(InputError, match="field 'speed_m_s'"):
        P.simulated_time_s(-1.0)


def test_axle_load_derivation_and_static_split():
    # (849 t - 2 power cars x 4 axles x 20 t) / (12 cars x 4 axles)
    assert P.TRAILER_EMPTY_AXLE_LOAD_KG == pytest.approx(689e3 / 48)
    assert P.TRAILER_EMPTY_AXLE_LOAD_KG < P.AXLE_LOAD_KG < P.POWER_CAR_AXLE_LOAD_KG
    assert P.STATIC_WHEEL_LOAD_N == pytest.approx(15e3 * 9.81 / 2)
    m_ws = 1850.0
    s = P.static_loads(m_ws)
    # vertical equilibrium of the wheelset: two axle-box loads + own weight = two wheel loads
    assert 2 * s.primary_load_per_axlebox_n + m_ws * P.G_M_S2 == pytest.approx(2 * s.wheel_load_n)
    # the bogie frame carries the car-body share of two wheelsets plus its own weight
    assert 2 * s.primary_load_per_axlebox_n == pytest.approx(
        (s.carbody_share_kg + P.BOGIE_FRAME_MASS_KG / 2) * P.G_M_S2
    )
    assert s.primary_deflection_m == pytest.approx(
        (15e3 - m_ws) * 9.81 / 2 / P.PRIMARY_STIFFNESS_N_M[2]
    )
    assert 0.02 < s.primary_deflection_m < 0.08  # coil-spring primary: a few centimetres
    with pytest.raises(InputError, match="field 'wheelset_mass_kg'"):
        P.static_loads(-1.0)
    with pytest.raises(InputError, match="field 'axle_load_kg'"):
        P.static_loads(1850.0, axle_load_kg=2000.0)


def test_couple_unbalance():
    assert P.couple_unbalance_product_kg_m2() == pytest.approx(2 * 0.05 * 0.7475)
    with pytest.raises(InputError, match="field 'unbalance_kg_m'"):
        P.couple_unbalance_product_kg_m2(-0.01)


def test_consistent_with_the_other_plugins():
    from railmbs.plugins.profiles import pair
    from railmbs.plugins.studies_ice1 import wheelset
    from railmbs.plugins.wear_frictional_power import krause_poll

    assert P.K_MILD_KG_PER_J == krause_poll.K_MILD_KG_PER_J
    assert P.K_SEVERE_KG_PER_J == krause_poll.K_SEVERE_KG_PER_J
    assert P.WEAR_THRESHOLD_W_M2 == krause_poll.THRESHOLD_W_M2
    assert P.RAIL_INCLINATION_RAD == pytest.approx(pair.INCLINATION_1_40)
    assert P.GAUGE_M == pair.GAUGE_STANDARD_M and P.FLANGE_BACK_M == pair.FLANGE_BACK_STANDARD_M
    assert P.WHEEL_RADIUS_M == pair.NOMINAL_RADIUS_M
    assert P.AXLEBOX_SPACING_M == pytest.approx(2 * wheelset.JOURNAL_X_M)
    assert (P.STEEL_E_PA, P.STEEL_NU, P.STEEL_DENSITY_KG_M3) == (
        wheelset.STEEL.e_pa,
        wheelset.STEEL.poisson,
        wheelset.STEEL.density_kg_m3,
    )


def test_docs_table_lists_every_parameter():
    text = DOCS.read_text(encoding="utf-8")
    rows = set(re.findall(r"^\|\s*`([a-z0-9_]+)`\s*\|", text, flags=re.M))
    missing = sorted(set(P.PARAMETERS) - rows)
    assert not missing, f"docs/studies.md lacks rows for {missing}"
