"""The integrators module (railmbs.core.integrators): drivers specialised per model.

A mass on a linear spring (gravity off), ``m z'' = -k z``, has the exact solution
``z = z0 cos(w t)``, ``w = sqrt(k/m)``: RK4 converges at fourth order, Dormand-Prince meets
its tolerance, ROS2 at second order, and the single-evaluation modes of ``run_rk4`` equal the
right-hand side.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import railmbs
from railmbs.core import integrators

K, M, Z0 = 400.0, 1.0, 0.01  # N/m, kg, m
W = math.sqrt(K / M)


@pytest.fixture(scope="module")
def model():
    v = railmbs.Vehicle(gravity_m_s2=0.0, name="sdof")
    b = v.add_body(
        "m",
        mass_kg=M,
        inertia_kg_m2=[1, 1, 1],
        position_m=[0, 0, Z0],
        locked=["x", "y", "rz", "rx", "ry"],
    )
    v.connect("spring_damper", v.track.marker("origin"), b.marker("origin"), k=[0, 0, K, 0, 0, 0])
    return v.compile()


def _z_end(model, method, **kw):
    x = model.x0.copy()
    out = model.integrate(0.0, 1.0, x, method=method, **kw)
    return out.x[model.state_names.index("m.z")]


def test_rk4_converges_at_fourth_order(model):
    exact = Z0 * math.cos(W)
    e1 = abs(_z_end(model, "rk4", dt_s=1e-2) - exact)
    e2 = abs(_z_end(model, "rk4", dt_s=5e-3) - exact)
    assert 14.0 < e1 / e2 < 18.0  # 2^4 = 16


def test_dopri5_meets_its_tolerance(model):
    exact = Z0 * math.cos(W)
    assert _z_end(model, "dopri5", rtol=1e-10, atol=1e-13) == pytest.approx(exact, abs=1e-9)


def test_ros2_converges_at_second_order(model):
    exact = Z0 * math.cos(W)
    e1 = abs(_z_end(model, "ros2", rtol=1e-5, atol=1e-8) - exact)
    e2 = abs(_z_end(model, "ros2", rtol=1e-7, atol=1e-10) - exact)
    assert e2 < e1 and e2 < 1e-6


def test_single_evaluation_mode_equals_the_right_hand_side(model):
    x = model.x0.copy()
    x[model.state_names.index("m.z_dot")] = 0.3
    xd = np.zeros_like(x)
    integrators.evaluate(model.drivers["run_rk4"], 0.0, x, xd, model._args)
    zi = model.state_names.index("m.z")
    assert xd[zi] == pytest.approx(0.3)
    assert xd[model.state_names.index("m.z_dot")] == pytest.approx(-K / M * x[zi], rel=1e-12)
    np.testing.assert_array_equal(model.rhs(0.0, x), xd)


def test_drivers_are_specialised_copies_of_the_module_functions(model):
    for name in integrators.DRIVERS:
        drv = model.drivers[name]
        assert drv is not getattr(integrators, name)
        assert drv.__module__.startswith("railmbs_generated_")
        assert drv.py_func.__code__.co_code == getattr(integrators, name).py_func.__code__.co_code


def test_profiling_build_counts_cycles_in_the_bound_hooks():
    v = railmbs.Vehicle(gravity_m_s2=0.0, name="sdof-profiled")
    b = v.add_body(
        "m", mass_kg=M, inertia_kg_m2=[1, 1, 1], position_m=[0, 0, Z0],
        locked=["x", "y", "rz", "rx", "ry"],
    )  # fmt: skip
    v.connect("spring_damper", v.track.marker("origin"), b.marker("origin"), k=[0, 0, K, 0, 0, 0])
    model = v.compile(profile=True)
    model.profile[:] = 0.0
    x = model.x0.copy()
    model.integrate(0.0, 0.01, x, method="rk4", dt_s=1e-3)
    prof = dict(zip(model.profile_slots, model.profile))
    assert prof["total"] > 0 and prof["force:spring_damper"] > 0
    assert prof["total"] >= prof["force:spring_damper"]
    # the adaptive drivers of a profiling build run too (their own counters are not read)
    out = model.integrate(0.0, 0.01, model.x0.copy(), method="dopri5", rtol=1e-8, atol=1e-11)
    assert out.x[model.state_names.index("m.z")] == pytest.approx(Z0 * math.cos(W * 0.01), abs=1e-9)
