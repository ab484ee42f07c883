"""Parameter schemas (railmbs.core.schema): one validator per type, one-line errors."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.core.schema import REQUIRED, Field, Schema

S = Schema(
    [
        Field("side", "choice", REQUIRED, choices=("right", "left")),
        Field("mu", default=0.3, lo=0.0, lo_open=True),
        Field("poisson", default=0.28, lo=0.0, hi=0.5, hi_open=True),
        Field("n", "int", 4, lo=1),
        Field("flag", "bool", False),
        Field("speed_m_s", default=REQUIRED, unit="m/s", doc="the vehicle speed"),
    ],
    extra=("alias",),
)


def test_defaults_context_and_extras():
    out = S.validate({"side": "left", "alias": 3}, "item", speed_m_s=10.0)
    assert out == {
        "side": "left", "mu": 0.3, "poisson": 0.28, "n": 4, "flag": False,
        "speed_m_s": 10.0, "alias": 3,
    }  # fmt: skip
    assert "alias" not in S.validate({"side": "left", "speed_m_s": 1}, "item")


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"side": "middle", "speed_m_s": 1}, "field 'side' must be 'right' or 'left'"),
        ({"speed_m_s": 1}, "missing field 'side'"),
        ({"side": "left"}, r"missing field 'speed_m_s' \(the vehicle speed\)"),
        ({"side": "left", "speed_m_s": 1, "mu": 0.0}, r"field 'mu' must be in \(0, inf\)"),
        ({"side": "left", "speed_m_s": 1, "poisson": 0.5}, r"'poisson' must be in \[0, 0.5\)"),
        ({"side": "left", "speed_m_s": 1, "n": 2.5}, "field 'n' must be an integer"),
        ({"side": "left", "speed_m_s": 1, "n": True}, "field 'n' must be a number"),
        ({"side": "left", "speed_m_s": 1, "flag": 1}, "field 'flag' must be true or false"),
        ({"side": "left", "speed_m_s": math.nan}, "field 'speed_m_s' must be finite"),
        ({"side": "left", "speed_m_s": 1, "colour": "red"}, "unknown field 'colour'; valid"),
    ],
)
def test_bad_input_is_one_line_naming_item_field_and_value(params, match):
    with pytest.raises(InputError, match=match) as exc:
        S.validate(params, "element 'c'")
    assert str(exc.value).startswith("element 'c': ") and "\n" not in str(exc.value)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_a_number_passes_exactly_when_it_lies_in_the_range(x):
    params = {"side": "right", "speed_m_s": 1.0, "poisson": x}
    if 0.0 <= x < 0.5:
        assert S.validate(params, "item")["poisson"] == x
    else:
        with pytest.raises(InputError, match="'poisson'"):
            S.validate(params, "item")
