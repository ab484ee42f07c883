"""The linearly implicit Rosenbrock integrator ``ros2`` on stiff and non-stiff problems.

Second methods: the closed-form SDOF response, and the matrix exponential of the linear
state matrix of a stiff two-mass chain (scipy.linalg.expm)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm
from test_sdof import closed_form, sdof

import railmbs
from railmbs.core.errors import InputError

LOCK = ["x", "y", "rz", "rx", "ry"]


def test_ros2_sdof_free_response():
    m, k, d, z0, v0 = 2.0, 800.0, 4.0, 0.01, -0.3
    v = sdof(m, k, d, z0, v0)
    v.elements[-1].params["length0_m"] = 0.05
    mm = v.compile()
    mm.x0[0] = 0.05 + z0
    res = mm.simulate(2.0, method="ros2", rtol=1e-9, atol=1e-12, output_dt_s=0.01, x0=mm.x0)
    ref = 0.05 + closed_form(res.t_s, m, k, d, z0, v0)
    assert res.t_s[-1] == pytest.approx(2.0)
    assert np.max(np.abs(res["mass.z"] - ref)) / z0 < 2e-5


def test_ros2_error_follows_tolerance():
    # a second-order method under local error control: the global error shrinks with rtol
    m, k, d, z0, v0 = 2.0, 800.0, 4.0, 0.01, -0.3
    v = sdof(m, k, d, z0, v0)
    mm = v.compile()
    errors = []
    for rtol in (1e-5, 1e-7, 1e-9):
        res = mm.simulate(1.0, method="ros2", rtol=rtol, atol=rtol * 1e-3, output_dt_s=0.01)
        ref = closed_form(res.t_s, m, k, d, z0, v0)
        errors.append(np.max(np.abs(res["mass.z"] - ref)) / z0)
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < errors[0] / 30.0, errors


def stiff_chain(k_stiff=1e8, m_small=1e-3, d_stiff=200.0):
    """Mass 1 kg on a soft spring (400 N/m) to the track; a 1 g mass on it through a stiff
    spring-damper (1e8 N/m, 200 N s/m): modes at 3.2 Hz and ~5e4 Hz (damping ratio 0.32),
    at rest in the unloaded configuration z_b = z_a + 0.1 m."""
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    a = v.add_body("a", mass_kg=1.0, inertia_kg_m2=[1, 1, 1], locked=LOCK, position_m=[0, 0, 0.012])
    b = v.add_body(
        "b", mass_kg=m_small, inertia_kg_m2=[1e-3] * 3, locked=LOCK, position_m=[0, 0, 0.112]
    )
    v.connect("point_spring", a.marker("origin"), v.track.marker("origin"), k=400.0, d=0.0,
              length0_m=0.0)  # fmt: skip
    v.connect("point_spring", b.marker("origin"), a.marker("origin"), k=k_stiff, d=d_stiff,
              length0_m=0.1)  # fmt: skip
    return v


def test_ros2_handles_a_stiff_chain_with_large_steps():
    v = stiff_chain()
    mm = v.compile()
    x0 = mm.x0.copy()
    x0[1] += 1e-4  # stretch the stiff spring by 0.1 mm: a fast transient
    t_end = 0.5
    res = mm.simulate(t_end, method="ros2", rtol=1e-4, atol=1e-8, output_dt_s=0.01, x0=x0)
    # linear reference: x' = A x about the unstretched configuration (z_a = 0, z_b = 0.1)
    m1, m2, k1, k2, d2 = 1.0, 1e-3, 400.0, 1e8, 200.0
    mmat = np.diag([m1, m2])
    kmat = np.array([[k1 + k2, -k2], [-k2, k2]])
    dmat = np.array([[d2, -d2], [-d2, d2]])
    amat = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(mmat, kmat),
                     -np.linalg.solve(mmat, dmat)]])  # fmt: skip
    s0 = np.array([x0[0], x0[1] - 0.1, 0.0, 0.0])
    ref = np.array([expm(amat * t) @ s0 for t in res.t_s])
    za = res["a.z"]
    zb = res["b.z"] - 0.1
    # global error 8e-4 of the amplitude at rtol 1e-4 over 1.6 periods of the soft mode
    assert np.max(np.abs(za - ref[:, 0])) < 2e-3 * 0.012
    assert np.max(np.abs(zb - ref[:, 1])) < 2e-3 * 0.012
    # far fewer steps than an explicit method at the same tolerance, whose step is bounded
    # by the stability of the stiff mode (h < 3.3 / 3.2e5 s)
    explicit = mm.simulate(t_end, method="dopri5", rtol=1e-4, atol=1e-8, x0=x0)
    assert explicit.steps > 5 * res.steps, (explicit.steps, res.steps)


def test_unknown_method_is_a_clear_error():
    mm = sdof().compile()
    with pytest.raises(InputError, match="valid: rk4, dopri5, ros2"):
        mm.simulate(0.1, method="radau")
