"""Working memory of force-element kernels (ForceElementType.n_memory): kept from call to call
within one integration, zeroed at the start of every integration and Python evaluation."""

from __future__ import annotations

import types

import numpy as np
import pytest
from numba import njit

import railmbs
from railmbs.core.interfaces import ForceElementType

LOCK = ["x", "y", "rz", "rx", "ry"]


@njit(cache=True)
def counting_kernel(t, ei, ef, mk_pos, mk_rot, mk_vel, mk_omg, mk_load, slow, aux):
    """Writes the number of earlier calls (its memory) as its output, then counts this one."""
    for e in range(ei.shape[0]):
        a0 = ei[e, 2]
        n_out = ei[e, 3]
        aux[a0] = aux[a0 + n_out]
        aux[a0 + n_out] += 1.0


class CountingType(ForceElementType):
    name = "counting"
    kernel = counting_kernel
    n_markers = 2
    passive = True

    def n_aux(self, params):
        return int(params.get("outputs", 1))

    def n_memory(self, params):
        return 1

    def pack(self, params, markers, aux_offset, slow_offsets):
        ints = np.array([markers[0], markers[1], aux_offset, self.n_aux(params)], np.int64)
        return ints, np.zeros(1)


@pytest.fixture()
def counting_plugin():
    mod = types.ModuleType("counting_plugin")

    @railmbs.hookimpl
    def railmbs_force_elements():
        return {"counting": CountingType()}

    mod.railmbs_force_elements = railmbs_force_elements
    railmbs.register_plugin(mod, name="counting")
    yield
    railmbs.unregister_plugin("counting")


def _model(n_elements=1, outputs=1):
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    b = v.add_body("mass", mass_kg=1.0, inertia_kg_m2=[1, 1, 1], locked=LOCK)
    v.connect("point_spring", b.marker("origin"), v.track.marker("origin"), k=100.0, d=0.0)
    for i in range(n_elements):
        v.connect(
            "counting", b.marker("origin"), v.track.marker("origin"), name=f"c{i}", outputs=outputs
        )
    return v.compile()


def test_memory_follows_the_outputs_and_is_zeroed_per_evaluation(counting_plugin):
    model = _model(n_elements=2, outputs=3)
    a0, a1 = model.aux_offsets["c0"], model.aux_offsets["c1"]
    # each element: 3 outputs, then 1 float of memory, directly after them
    assert model.memory_ranges.tolist() == [[a0 + 3, 1], [a1 + 3, 1]]
    assert a1 == a0 + 4
    for _ in range(3):
        model.rhs(0.0, model.x0)
        # every Python evaluation starts from zeroed memory: no earlier call is seen
        assert model.aux[a0] == 0.0 and model.aux[a1] == 0.0
        assert model.aux[a0 + 3] == 1.0 and model.aux[a1 + 3] == 1.0


@pytest.mark.parametrize("method", ["rk4", "dopri5", "ros2"])
def test_memory_persists_within_an_integration_only(counting_plugin, method):
    model = _model()
    a0 = model.aux_offsets["c0"]
    x = model.x0.copy()
    x[model.n_dof :] = 0.3  # moving, so that the adaptive methods take steps
    opts = {"dt_s": 1e-3} if method == "rk4" else {}
    out = model.integrate(0.0, 0.01, x, method=method, **opts)
    first = model.aux[a0 + 1]
    assert first >= 2 * out.steps  # every right-hand side of the run counted
    assert model.aux[a0] == first - 1.0  # the last call saw all the earlier ones
    out2 = model.integrate(0.01, 0.02, x, method=method, **opts)
    # a second integration starts from zeroed memory (resume-safe): not first + ...
    assert model.aux[a0 + 1] < first + 2 * out2.steps
    if method == "rk4":
        assert model.aux[a0 + 1] == first == 4 * out.steps
