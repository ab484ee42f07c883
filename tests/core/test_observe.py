"""CompiledModel.observe: one observer pass on the last right-hand side's records."""

from __future__ import annotations

import pytest


def test_observe_once_leaves_the_model_accumulators_alone():
    """``CompiledModel.observe`` runs the observers on the last right-hand side's records:
    the mass deposited by the demo's wear observer is proportional to the step length, and
    the model's own accumulators stay untouched."""
    import numpy as np

    from railmbs.core.scenario import load

    model = load("demo-wheel-wear").vehicle.compile()
    x = model.x0.copy()
    model.rhs(0.0, x)
    before = model.obs.copy()
    one = model.observe(0.0, 1e-5, x)
    two = model.observe(0.0, 2e-5, x)
    assert one.sum() > 0
    assert two.sum() == pytest.approx(2.0 * one.sum(), rel=1e-12)
    assert np.array_equal(model.obs, before)
