"""Kalker's creepage coefficients: table lookup and interpolation (Kalker 1990, Table E.3)."""

from __future__ import annotations

import csv
import math
from importlib import resources

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from railmbs.core.errors import InputError
from railmbs.rail import kalker as kc


def _rows():
    text = resources.files("railmbs.rail").joinpath("data/kalker_coefficients.csv").read_text()
    lines = [line for line in text.splitlines() if not line.startswith("#")]
    return list(csv.DictReader(lines))


ROWS = _rows()


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r['ratio_kind']}={r['g']}")
def test_table_nodes_reproduced(row):
    g = float(row["g"])
    ratio = g if row["ratio_kind"] == "a/b" else 1.0 / g
    for nu, tag in ((0.0, "nu0"), (0.25, "nu025"), (0.5, "nu05")):
        c = kc.kalker_coefficients(ratio, nu)
        expected = [float(row[f"{name}_{tag}"]) for name in ("C11", "C22", "C23")]
        assert c == pytest.approx(expected, rel=1e-12)


def test_poisson_interpolation_on_inverse_coefficients():
    # quadratic Lagrange interpolation of 1/C through nu = 0, 0.25, 0.5 (README of the table)
    for ratio in (0.3, 1.0, 3.0):
        nodes = np.array([kc.kalker_coefficients(ratio, nu) for nu in (0.0, 0.25, 0.5)])
        for nu in (0.1, 0.28, 0.4):
            inv = [
                np.polyval(np.polyfit([0.0, 0.25, 0.5], 1.0 / nodes[:, k], 2), nu) for k in range(3)
            ]
            assert kc.kalker_coefficients(ratio, nu) == pytest.approx(
                1.0 / np.array(inv), rel=1e-12
            )


def test_interpolation_in_axis_ratio_against_spline():
    # between nodes the power-law interpolation stays within 2 % of a cubic spline through the
    # tabulated points in (ln a/b, ln C), an independent smooth interpolant
    ratios = kc.TABLE_A_OVER_B
    t = np.log(ratios)
    for k in range(3):
        for n, nu in enumerate((0.0, 0.25, 0.5)):
            spline = CubicSpline(t, np.log(kc.TABLE_C[k, n]))
            mids = 0.5 * (t[:-1] + t[1:])
            ours = np.array([kc.kalker_coefficients(math.exp(x), nu)[k] for x in mids])
            assert np.allclose(ours, np.exp(spline(mids)), rtol=0.02), (k, nu)


def test_symmetries_of_the_table():
    # at nu = 0, C11 = C22 (Kalker 1990); coefficients grow with nu for C11 and C23
    for ratio in (0.15, 0.5, 1.0, 2.0, 7.0):
        c0 = kc.kalker_coefficients(ratio, 0.0)
        assert c0[0] == pytest.approx(c0[1], rel=1e-12)
        c1 = kc.kalker_coefficients(ratio, 0.45)
        assert c1[0] > c0[0] and c1[2] > c0[2]


def test_outside_table_is_bounded_and_monotone():
    small = [kc.kalker_coefficients(r, 0.28) for r in (0.1, 0.05, 0.02, 0.01, 0.001)]
    # a/b -> 0: C11, C22 tend to constants pi^2/(4(1-nu)), pi^2/4 (Kalker 1990), C23 -> 0
    assert small[3][0] == pytest.approx(math.pi**2 / (4 * 0.72), rel=0.1)
    assert small[3][1] == pytest.approx(math.pi**2 / 4, rel=0.1)
    assert small[-1] == small[-2]  # clamped at a/b = 0.01
    c23 = [c[2] for c in small]
    assert all(x > y for x, y in zip(c23, c23[1:-1]))


def test_flexibilities_formula():
    a, b, g, nu = 6e-3, 4e-3, 8.2e10, 0.28
    c11, c22, c23 = kc.kalker_coefficients(a / b, nu)
    l1, l2, l3 = kc.flexibilities(a, b, g, nu)
    assert l1 == pytest.approx(8 * a / (3 * c11 * g), rel=1e-12)
    assert l2 == pytest.approx(8 * a / (3 * c22 * g), rel=1e-12)
    assert l3 == pytest.approx(math.pi * a * math.sqrt(a / b) / (4 * c23 * g), rel=1e-12)


@pytest.mark.parametrize(
    "ratio, nu, field",
    [
        (0.0, 0.28, "a_over_b"),
        (float("nan"), 0.28, "a_over_b"),
        (1.0, 0.6, "poisson"),
        (1.0, -0.1, "poisson"),
    ],
)
def test_bad_input(ratio, nu, field):
    with pytest.raises(InputError, match=field):
        kc.kalker_coefficients(ratio, nu)
