"""Specialised kernels (railmbs.core.specialise): a kernel's global callee rebound at build time."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from railmbs.core.errors import InputError
from railmbs.core.specialise import binding_key, specialise, specialised_source


@njit(cache=True)
def square(x):
    return x * x


@njit(cache=True)
def cube(x):
    return x * x * x


_callee = square
OFFSET = 1.5


@njit(cache=True)
def base(x):
    acc = 0.0
    for i in range(x.shape[0]):
        acc += _callee(x[i]) + OFFSET
    return acc


def test_rebound_callee_is_called_and_the_original_is_unchanged():
    x = np.array([1.0, 2.0, 3.0])
    spec = specialise(base, {"_callee": cube})
    assert spec is not base
    assert spec(x) == pytest.approx(np.sum(x**3) + 3 * OFFSET, rel=1e-15)
    assert base(x) == pytest.approx(np.sum(x**2) + 3 * OFFSET, rel=1e-15)
    # the same binding gives the same compiled function (one generated module per source)
    assert specialise(base, {"_callee": cube}) is spec


def test_default_binding_returns_the_kernel_itself():
    assert specialise(base, {"_callee": square}) is base
    assert specialise(base, {}) is base
    assert binding_key({"_callee": square}, base) == ""
    assert binding_key({"_callee": cube}, base) == f"[_callee={__name__}.cube]"


def test_generated_source_imports_the_globals_by_name():
    src = specialised_source(base, {"_callee": cube})
    assert f"from {__name__} import OFFSET" in src
    assert f"from {__name__} import cube as _callee" in src
    assert "def base(x):" in src and "@njit(cache=True)" in src


def test_bad_bindings_are_named():
    with pytest.raises(InputError, match="reads no global '_other'"):
        specialise(base, {"_other": cube}, where="test kernel")

    def local(x):
        return x

    with pytest.raises(InputError, match="module-level @njit"):
        specialise(base, {"_callee": local}, where="test kernel")
    closure = njit(lambda x: x)
    with pytest.raises(InputError, match="module-level @njit"):
        specialise(base, {"_callee": closure}, where="test kernel")
