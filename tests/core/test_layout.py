"""Declared row layouts (railmbs.core.layout) and the layouts built on them."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.core.layout import Layout


@given(st.lists(st.integers(1, 5), min_size=1, max_size=12))
def test_slots_are_consecutive_and_pack_round_trips(sizes):
    lay = Layout("test row", [(f"f{i}", n) for i, n in enumerate(sizes)])
    assert lay.width == sum(sizes)
    starts = [getattr(lay, f"f{i}") for i in range(len(sizes))]
    assert starts == list(np.cumsum([0] + sizes[:-1]))
    values = {f"f{i}": np.arange(n) + 10.0 * i for i, n in enumerate(sizes)}
    row = lay.pack(**values)
    back = lay.unpack(row)
    for i in range(len(sizes)):
        np.testing.assert_array_equal(np.atleast_1d(back[f"f{i}"]), values[f"f{i}"])


def test_bad_packing_is_named():
    lay = Layout("test row", [("a", 1), ("b", 2)])
    with pytest.raises(InputError, match="field 'b' is not set"):
        lay.pack(a=1.0)
    with pytest.raises(InputError, match="unknown field 'c'"):
        lay.pack(a=1.0, b=[1, 2], c=3)
    with pytest.raises(InputError, match="field 'b' needs 2 values, got 3"):
        lay.pack(a=1.0, b=[1, 2, 3])
    with pytest.raises(ValueError):
        Layout("bad", [("a", 1), ("a", 1)])


def test_contact_patch_record_constants_come_from_its_layout():
    from railmbs.rail import contact_patch as cp

    assert cp.N_FIELDS == cp.RECORD.width == len(cp.FIELD_NAMES)
    for name, slot in cp.RECORD.constants().items():
        alias = {"MZ_N_M": "MZ_NM"}.get(name, name)
        assert getattr(cp, alias) == slot


def test_contact_element_rows_come_from_their_layouts():
    from railmbs.plugins.contact_kalker import element as e

    for name, slot in e.HEAD.constants("H_").items():
        assert getattr(e, name) == slot
    for name, slot in e.ROW.constants("I_").items():
        assert getattr(e, name) == slot
    assert e.N_HEAD == e.HEAD.width
