"""The wear-law contract (testing.check_wear_law) for every built-in law, and that it fails
for broken laws."""

import numpy as np
import pytest
from numba import njit

import railmbs
from railmbs.plugins.wear_frictional_power.krause_poll import KrausePoll
from railmbs.plugins.wear_frictional_power.testing import check_wear_law, operating_point_patch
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


@pytest.mark.parametrize("name", ["krause-poll", "archard", "usfd"])
def test_builtin_laws_pass_the_contract(name):
    law = railmbs.registry().wear_laws[name]()
    check_wear_law(law, max_examples=30)


def test_local_power_variant_passes():
    check_wear_law(KrausePoll(power="local"), max_examples=15)


class _WrongReference(KrausePoll):
    def mass_loss_rate(self, patch):
        return 1.01 * super().mass_loss_rate(patch)


@njit(cache=True)
def _negative_kernel(patch, par):
    return -1e-9 * patch[cp.FRICTIONAL_POWER_W]


class _Negative(KrausePoll):
    kernel = staticmethod(_negative_kernel)

    def mass_loss_rate(self, patch):
        return -1e-9 * patch[cp.FRICTIONAL_POWER_W]


@njit(cache=True)
def _decreasing_kernel(patch, par):
    p = abs(patch[cp.FRICTIONAL_POWER_W])
    return 1e-9 * p if p < 1e3 else 1e-12 * p


class _Decreasing(KrausePoll):
    kernel = staticmethod(_decreasing_kernel)

    def mass_loss_rate(self, patch):
        p = abs(patch[cp.FRICTIONAL_POWER_W])
        return 1e-9 * p if p < 1e3 else 1e-12 * p


@pytest.mark.parametrize(
    "law, words",
    [
        (_WrongReference(), "reference"),
        (_Negative(), "rate"),
        (_Decreasing(power="record"), "monotone"),
    ],
)
def test_contract_catches_broken_laws(law, words):
    with pytest.raises(AssertionError, match=words):
        check_wear_law(law, max_examples=40, shrink=False)


def test_operating_point_is_consistent_for_every_power_definition():
    rec = operating_point_patch(8e4, 250.0, 1.2e-4, 0.02, 60.0, 1.1e9)
    for power in ("paper", "local", "record"):
        assert KrausePoll(power=power).frictional_power_w(rec) == pytest.approx(250.0, rel=1e-14)
    assert rec[cp.XI] == pytest.approx(0.02 / 60.0)
    assert rec[cp.PMAX_PA] == 1.1e9 and rec[cp.ACTIVE] == 1.0
    assert rec[cp.AREA_M2] == pytest.approx(np.pi * rec[cp.A_M] * rec[cp.B_M])
