"""Contract checks and hypothesis strategies for plugin authors.

Run them against your own contributions (they are what the built-ins pass)::

    from railmbs.testing import check_force_element
    def test_my_spring():
        check_force_element("my_spring", {"k": 1e5})

Also available as a pytest plugin (entry point ``pytest11``): the fixture ``railmbs_contracts``
returns this module.

Contracts
---------
``check_force_element``
    Loads on the two markers are equal and opposite (forces and moments about any point); a
    passive element never adds energy: P_loads + dV/dt <= 0.
``check_body_type``
    A free body without loads conserves energy, linear and angular momentum; its mass matrix is
    symmetric positive definite.
``check_tangential_model`` (from the ``contact_kalker`` plugin, which supplies Kalker's
    coefficients for the linear limit)
    Antisymmetric in creepage, frictional power >= 0, saturating models bounded by mu N, the
    linear (small-creepage) limit matched.
``check_wear_law`` (:mod:`railmbs.testing.wear_laws`)
    Non-negative, monotone in frictional power (or sliding), zero without slip, finite for every
    finite input, compiled kernel equal to the Python reference.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

__all__ = [
    "angles",
    "check_body_type",
    "check_force_element",
    "finite",
    "positions",
    "rates",
    "spring_damper_params",
    "two_body_vehicle",
]


def finite(lo: float, hi: float):
    """Finite floats in [lo, hi]."""
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def positions(scale_m: float = 1.0):
    """Positions [m] as 3-lists."""
    return st.lists(finite(-scale_m, scale_m), min_size=3, max_size=3)


def angles(max_rad: float = 1.0):
    """Three Tait-Bryan angles [rad], the middle one away from the singularity."""
    return st.tuples(
        finite(-max_rad, max_rad),
        finite(-min(max_rad, 1.2), min(max_rad, 1.2)),
        finite(-50.0, 50.0),
    ).map(list)


def rates(scale: float = 1.0):
    return st.lists(finite(-scale, scale), min_size=3, max_size=3)


@st.composite
def spring_damper_params(draw):
    """Symmetric positive semi-definite 6x6 stiffness and damping."""
    A = np.array(draw(st.lists(finite(-1.0, 1.0), min_size=36, max_size=36))).reshape(6, 6)
    B = np.array(draw(st.lists(finite(-1.0, 1.0), min_size=36, max_size=36))).reshape(6, 6)
    k = A @ A.T * 1e4
    d = B @ B.T * 1e2
    return {"k": k, "d": d}


@st.composite
def two_body_states(draw):
    return {
        "p1": draw(positions()),
        "p2": draw(positions()),
        "a1": draw(angles()),
        "a2": draw(angles()),
        "v1": draw(rates(2.0)),
        "v2": draw(rates(2.0)),
        "w1": draw(rates(3.0)),
        "w2": draw(rates(3.0)),
        "s1": draw(positions(0.5)),
        "s2": draw(positions(0.5)),
    }


def two_body_vehicle(type_name: str, params: Mapping[str, Any], s: Mapping[str, Any]):
    """Two free rigid bodies joined by one element of ``type_name`` at markers ``s1``/``s2``."""
    from railmbs.core.vehicle import Vehicle

    v = Vehicle(gravity_m_s2=0.0, name="contract")
    b1 = v.add_body(
        "b1",
        mass_kg=3.0,
        inertia_kg_m2=[1.0, 2.0, 2.5],
        position_m=s["p1"],
        angles_rad=s["a1"],
        velocity_m_s=s["v1"],
        angle_rates_rad_s=s["w1"],
    )
    b2 = v.add_body(
        "b2",
        mass_kg=2.0,
        inertia_kg_m2=[1.5, 1.0, 2.0],
        position_m=s["p2"],
        angles_rad=s["a2"],
        velocity_m_s=s["v2"],
        angle_rates_rad_s=s["w2"],
        rotation_sequence="xyz",
    )
    m1 = b1.add_marker("m", s["s1"])
    m2 = b2.add_marker("m", s["s2"])
    el = v.connect(type_name, m1, m2, **dict(params))
    return v, el


def _check_loads(model, el, x, passive: bool, tol: float) -> None:
    kin = model.kinematics(0.0, x)
    i, j = (model.marker_index[m.key] for m in el.markers)
    F = kin["load"][[i, j], :3]
    T = kin["load"][[i, j], 3:]
    p = kin["pos"][[i, j]]
    scale = max(1.0, np.abs(F).max(), np.abs(T).max())
    assert np.allclose(F[0] + F[1], 0.0, atol=tol * scale), f"forces not opposite: {F}"
    moment = T[0] + T[1] + np.cross(p[0], F[0]) + np.cross(p[1], F[1])
    assert np.allclose(moment, 0.0, atol=tol * scale * max(1.0, np.abs(p).max())), (
        f"moments do not balance: {moment}"
    )
    if passive:
        v = kin["vel"][[i, j]]
        w = kin["omg"][[i, j]]
        P = float(np.sum(F * v) + np.sum(T * w))
        xd = model.rhs(0.0, x)
        h = 1e-6
        etype = model._element_types[el.type_name]

        def V(xx):
            kk = model.kinematics(0.0, xx)
            sub = {key: kk[key][[i, j]] for key in ("pos", "rot", "vel", "omg")}
            return etype.potential_energy(el.params, sub)

        dV = (V(x + h * xd) - V(x - h * xd)) / (2 * h)
        assert P + dV <= 1e-6 * max(1.0, abs(P), abs(dV)), (
            f"passive element adds energy: P={P}, dV/dt={dV}"
        )


def check_force_element(
    type_name: str,
    params: Mapping[str, Any] | None = None,
    *,
    max_examples: int = 30,
    tol: float = 1e-9,
) -> None:
    """Hypothesis contract of a two-marker force element (see module docstring).

    ``params`` fixed parameters; for ``spring_damper`` random SPD stiffness/damping are drawn when
    ``params`` is None.
    """
    from railmbs.core.registry import registry

    etype = registry().get("force_elements", type_name)
    if etype.n_markers != 2:
        raise ValueError(
            f"check_force_element: '{type_name}' joins {etype.n_markers} marker(s), not 2"
        )
    param_strategy = (
        st.just(dict(params))
        if params is not None
        else (spring_damper_params() if type_name == "spring_damper" else st.just({}))
    )
    model_cache: dict[str, Any] = {}

    @settings(max_examples=max_examples, deadline=None, derandomize=True)
    @given(param_strategy, two_body_states())
    def run(prm, s):
        v, el = two_body_vehicle(type_name, prm, s)
        model = v.compile()
        model_cache["m"] = model
        _check_loads(model, el, model.x0.copy(), etype.passive, tol)

    run()


def check_body_type(type_name: str = "rigid", *, max_examples: int = 10) -> None:
    """Hypothesis contract of a body type: conservation without loads; SPD mass matrix."""
    from railmbs.core.vehicle import Vehicle

    @settings(max_examples=max_examples, deadline=None, derandomize=True)
    @given(angles(), rates(5.0), rates(1.0), positions(0.1))
    def run(a, w, vel, com):
        v = Vehicle(gravity_m_s2=0.0)
        v.add_body(
            "b",
            mass_kg=5.0,
            inertia_kg_m2=[2.0, 3.0, 4.0, 0.1, -0.2, 0.05],
            type=type_name,
            com_m=com,
            angles_rad=a,
            angle_rates_rad_s=w,
            velocity_m_s=vel,
        )
        model = v.compile()
        x0 = model.x0.copy()
        M = model.mass_matrix(0.0, x0)
        assert np.allclose(M, M.T, rtol=1e-9, atol=1e-9)
        assert np.linalg.eigvalsh(M).min() > 0
        res = model.simulate(0.2, method="dopri5", rtol=1e-11, atol=1e-12)
        x1 = res.x[-1]
        E0 = model.energy(0.0, x0)["total_j"]
        E1 = model.energy(0.2, x1)["total_j"]
        assert abs(E1 - E0) <= 1e-7 * max(1.0, abs(E0))
        L0 = model.angular_momentum(0.0, x0)
        L1 = model.angular_momentum(0.2, x1)
        assert np.allclose(L0, L1, atol=1e-7 * max(1.0, np.abs(L0).max()))
        P0 = model.momentum(0.0, x0)
        P1 = model.momentum(0.2, x1)
        assert np.allclose(P0, P1, atol=1e-8 * max(1.0, np.abs(P0).max()))

    run()


def __getattr__(name: str):
    if name in ("check_wear_law", "operating_point_patch"):
        from railmbs.testing import wear_laws

        return getattr(wear_laws, name)
    if name == "check_tangential_model":
        from railmbs.testing.tangential_models import check_tangential_model

        return check_tangential_model
    raise AttributeError(name)
