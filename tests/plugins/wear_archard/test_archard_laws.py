"""Archard law with the KTH map (Jendel 2002) and the USFD law (Lewis & Dwyer-Joyce 2004;
Braghin et al. 2006): hand calculations in every regime, band edges, the per-cell variant and
bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.plugins.wear_archard.archard import Archard, cell_mass_rate
from railmbs.plugins.wear_archard.kth_map import KTH_RANGES, WearMap
from railmbs.plugins.wear_archard.usfd import USFD
from railmbs.plugins.wear_frictional_power.testing import check_wear_law, operating_point_patch
from railmbs.rail import contact_patch as cp

H, RHO, N = 2.8e9, 7800.0, 1e5


def _rate(law, rec):
    return float(law.kernel(rec, law.parameters()))


def _regime(law, rec):
    return law.regimes[int(law.regime_kernel(rec, law.parameters()))]


@pytest.mark.parametrize(
    "v, p, k, regime",
    [
        (0.1, 1.2e9, 5.5e-4, "mild"),  # region A: v < 0.2, p < 0.8 H
        (0.2, 1.2e9, 35e-4, "severe"),  # region B starts at 0.2 m/s
        (0.5, 1.2e9, 35e-4, "severe"),
        (0.7, 1.2e9, 35e-4, "severe"),  # ... and includes 0.7 m/s
        (0.71, 1.2e9, 5.5e-4, "mild-high-sliding"),  # region C: v > 0.7
        (0.1, 0.8 * 2.8e9, 350e-4, "catastrophic"),  # region D: p >= 0.8 H
        (1.5, 3.0e9, 350e-4, "catastrophic"),
    ],
)
def test_kth_archard_hand_calculation(v, p, k, regime):
    law = Archard()
    rec = operating_point_patch(N, 100.0, 1e-4, v, 60.0, p)
    expected = RHO * k * N * v / H  # rho * k * N * s' / H
    assert _rate(law, rec) == pytest.approx(expected, rel=1e-12)
    assert law.mass_loss_rate(rec) == pytest.approx(expected, rel=1e-12)
    assert _regime(law, rec) == regime == law.regime(rec)


def test_default_coefficients_lie_in_the_published_ranges():
    # Jendel (2002): A, C 1-10e-4; B 30-40e-4; D 300-400e-4
    assert KTH_RANGES == {
        "A": (1e-4, 1e-3),
        "B": (3e-3, 4e-3),
        "C": (1e-4, 1e-3),
        "D": (3e-2, 4e-2),
    }
    k = np.array(WearMap().coefficients)
    assert 1e-4 <= k[0, 0] <= 1e-3 and 3e-3 <= k[0, 1] <= 4e-3 and 1e-4 <= k[0, 2] <= 1e-3
    assert np.all((3e-2 <= k[1]) & (k[1] <= 4e-2))


def test_kth_map_is_not_monotone_in_sliding_velocity():
    law = Archard()
    assert law.monotone_in_sliding is False
    at_b = _rate(law, operating_point_patch(N, 0.0, 1e-4, 0.70, 60.0, 1e9))
    at_c = _rate(law, operating_point_patch(N, 0.0, 1e-4, 0.75, 60.0, 1e9))
    assert at_c < at_b  # 5.5e-4 * 0.75 < 35e-4 * 0.70
    assert at_b / at_c == pytest.approx(35e-4 * 0.70 / (5.5e-4 * 0.75), rel=1e-12)
    assert Archard(coefficient=1e-4).monotone_in_sliding is True


def test_mean_pressure_mode_uses_normal_force_over_area():
    law = Archard(pressure="mean")
    # N / A = 2.5e9 Pa >= 0.8 H although the record's pmax is low
    rec = operating_point_patch(N, 100.0, 4e-5, 0.1, 60.0, 1e9)
    assert _rate(law, rec) == pytest.approx(RHO * 350e-4 * N * 0.1 / H, rel=1e-12)
    assert _rate(Archard(), rec) == pytest.approx(RHO * 5.5e-4 * N * 0.1 / H, rel=1e-12)


def _hertz_cells(a, b, n, p0, nx):
    x = (np.arange(nx) + 0.5) / nx * 2 - 1
    xx, yy = np.meshgrid(x * a, x * b)
    inside = 1 - (xx / a) ** 2 - (yy / b) ** 2
    p = np.where(inside > 0, p0 * np.sqrt(np.clip(inside, 0, None)), 0.0).ravel()
    area = np.full(p.size, (2 * a / nx) * (2 * b / nx))
    return p, area


def test_cell_variant_integrates_a_hertz_field_to_the_patch_law():
    a, b, n = 7e-3, 5e-3, 1e5
    p0 = 1.5 * n / (math.pi * a * b)  # 1.36 GPa < 0.8 H
    law = Archard()
    par = law.parameters()
    errors = []
    for nx in (40, 80, 160):
        p, area = _hertz_cells(a, b, n, p0, nx)
        v = np.full(p.size, 0.1)
        out = np.empty(p.size)
        total = cell_mass_rate(p, v, area, par, out)
        assert out.sum() == pytest.approx(total, rel=1e-12)
        errors.append(abs(total / (RHO * 5.5e-4 * n * 0.1 / H) - 1))
    # sum p dA -> N: the cell sum converges to rho k N v / H
    assert errors[-1] < 1e-4 and errors[2] < errors[1] < errors[0]


@settings(max_examples=30, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-1e8, 3.5e9), st.floats(-2.0, 2.0), st.floats(0, 1e-6)),
        min_size=1,
        max_size=40,
    )
)
def test_cell_variant_matches_numpy_reference(cells):
    law = Archard()
    p, v, area = (np.array(c, dtype=float) for c in zip(*cells, strict=True))
    out = np.empty(p.size)
    total = cell_mass_rate(p, v, area, law.parameters(), out)
    ref = law.cell_mass_rate_reference(p, v, area)
    assert np.allclose(out, ref, rtol=1e-12, atol=0.0)
    assert np.all(out >= 0.0)
    assert total == pytest.approx(ref.sum(), rel=1e-12, abs=1e-300)


def test_constant_coefficient_archard_passes_the_contract_including_sliding():
    check_wear_law(Archard(coefficient=2e-4), max_examples=20)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"hardness_pa": -1.0}, "hardness_pa"),
        ({"density_kg_m3": 0.0}, "density_kg_m3"),
        ({"pressure": "peak"}, "pressure"),
        ({"coefficient": -1e-4}, "coefficient"),
    ],
)
def test_archard_bad_parameters(kwargs, field):
    with pytest.raises(InputError, match=field) as exc:
        Archard(**kwargs)
    assert "archard" in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"coefficients": ((1e-4, -1e-4, 1e-4), (1e-2, 1e-2, 1e-2))}, "coefficients"),
        ({"velocity_edges_m_s": (0.7, 0.2)}, "velocity_edges_m_s"),
        ({"pressure_edges_h": (0.8, 0.9)}, "coefficients"),  # shape no longer matches
    ],
)
def test_wear_map_bad_fields(kwargs, field):
    with pytest.raises(InputError, match=field):
        WearMap(**kwargs)


def test_archard_from_mapping_with_custom_map():
    law = Archard.from_mapping(
        {
            "wear_map": {
                "pressure_edges_h": [0.8],
                "velocity_edges_m_s": [0.5],
                "coefficients": [[1e-4, 2e-4], [1e-2, 1e-2]],
                "regime_index": [[0, 1], [2, 2]],
                "regimes": ["low", "high", "seizure"],
            }
        }
    )
    rec = operating_point_patch(N, 10.0, 1e-4, 0.6, 50.0, 1e9)
    assert _rate(law, rec) == pytest.approx(RHO * 2e-4 * N * 0.6 / H, rel=1e-12)
    assert _regime(law, rec) == "high"
    with pytest.raises(InputError, match="hardnes"):
        Archard.from_mapping({"hardnes_pa": 1e9})


# --- USFD -------------------------------------------------------------------------------------
V0, AREA = 50.0, 1e-4  # 100 mm^2


def _usfd_point(x_n_mm2):
    """Operating point with T gamma / A = x [N/mm^2]: P_R = x * V0 * A_mm2."""
    return operating_point_patch(N, x_n_mm2 * V0 * AREA * 1e6, AREA, 0.05, V0)


@pytest.mark.parametrize(
    "x, w, regime",
    [
        (5.0, 5.3 * 5.0, "mild"),
        (50.0, 55.0, "severe"),
        (100.0, 61.9 * 100.0 - 4778.7, "catastrophic"),
    ],
)
@pytest.mark.parametrize("form", ["continuous", "published"])
def test_usfd_hand_calculation(x, w, regime, form):
    law = USFD(form=form)
    rec = _usfd_point(x)
    # w [ug/(m mm^2)] * 1e-9 kg/ug * V0 [m/s] * 100 mm^2
    expected = w * 1e-9 * V0 * 100.0
    assert law.wear_number_n_mm2(rec) == pytest.approx(x, rel=1e-12)
    assert _rate(law, rec) == pytest.approx(expected, rel=1e-11)
    assert law.mass_loss_rate(rec) == pytest.approx(expected, rel=1e-11)
    assert _regime(law, rec) == regime == law.regime(rec)


def test_usfd_mild_band_is_a_pure_frictional_power_law():
    # 5.3 ug/(m mm^2) per N/mm^2 == 5.3e-9 kg/J, independent of speed and area
    for v0, area in ((10.0, 5e-5), (80.0, 2e-4)):
        rec = operating_point_patch(N, 200.0, area, 0.05, v0)
        assert _rate(USFD(), rec) == pytest.approx(5.3e-9 * 200.0, rel=1e-12)


def test_usfd_band_edges_of_the_published_form():
    published = USFD(form="published")
    eps = 1e-9
    left_1 = published.wear_rate_ug_m_mm2(10.4 - eps)
    right_1 = published.wear_rate_ug_m_mm2(10.4)
    assert left_1 == pytest.approx(5.3 * 10.4, rel=1e-9) and right_1 == 55.0  # 55.12 -> 55.0
    assert 61.9 * 77.2 - 4778.7 == pytest.approx(-0.02, abs=1e-9)
    assert published.wear_rate_ug_m_mm2(77.2) == 55.0
    assert published.wear_rate_ug_m_mm2(77.2 + eps) == 0.0  # drops to (clipped) zero
    assert published.wear_rate_ug_m_mm2(78.0) < 55.0
    # rate drops across 77.2 in the compiled kernel too
    assert _rate(published, _usfd_point(77.3)) < _rate(published, _usfd_point(77.1))
    assert published.monotone_in_sliding is False


def test_usfd_continuous_envelope_is_continuous_and_monotone():
    law = USFD()
    x = np.linspace(0.0, 150.0, 150001)
    w = np.array([law.wear_rate_ug_m_mm2(xi) for xi in x])
    assert np.all(np.diff(w) >= 0.0)
    assert np.max(np.abs(np.diff(w))) < 61.9 * (x[1] - x[0]) * 1.0001  # Lipschitz: no jumps
    x_cat = (55.0 + 4778.7) / 61.9  # 78.09: where the catastrophic line regains 55
    assert law.wear_rate_ug_m_mm2(x_cat - 1e-6) == 55.0
    assert law.wear_rate_ug_m_mm2(x_cat + 1e-3) > 55.0
    assert law.wear_rate_ug_m_mm2(55.0 / 5.3 - 1e-6) < 55.0


def test_usfd_zero_speed_area_limit_is_finite():
    rec = cp.make(
        normal_force_n=N,
        fx_n=-100.0,
        xi=0.01,
        speed_m_s=0.0,
        area_m2=1e-4,
        frictional_power_w=300.0,
        active=1.0,
    )
    law = USFD(power="record")
    assert _rate(law, rec) == pytest.approx(61.9e-9 * 300.0, rel=1e-12)
    assert law.mass_loss_rate(rec) == pytest.approx(61.9e-9 * 300.0, rel=1e-12)
    assert _regime(law, rec) == "catastrophic"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"form": "smooth"}, "form"),
        ({"power": "tgamma"}, "power"),
        ({"k1": -5.3}, "k1"),
        ({"x2_n_mm2": 5.0}, "x2_n_mm2"),
    ],
)
def test_usfd_bad_parameters(kwargs, field):
    with pytest.raises(InputError, match=field):
        USFD(**kwargs)
