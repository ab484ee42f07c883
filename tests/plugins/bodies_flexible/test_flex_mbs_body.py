"""Floating-frame flexible body in the MBS: compiled RHS against a numpy reference,
conservation laws of a free spinning body, marker kinematics and bad input."""

from __future__ import annotations

import functools
import importlib.util
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hst

import railmbs
from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
from railmbs.plugins.bodies_flexible.fembs import rotor_to_sid
from railmbs.plugins.bodies_flexible.flexible_body import (
    add_flexible_body,
    add_node_marker,
    momenta,
    prepare,
    total_energy,
)
from railmbs.plugins.bodies_flexible.unbalance import add_unbalances
from railmbs.plugins.studies_ice1.wheelset import ice1_ba14_geometry

ROOT = Path(__file__).resolve().parents[3]


@functools.lru_cache(maxsize=1)
def ice_sid():
    """The ICE 1 BA 14 wheelset SID (paper's 7 modes, all named nodes)."""
    return rotor_to_sid(build_fe_model(ice1_ba14_geometry()))


@functools.lru_cache(maxsize=1)
def reference_module():
    spec = importlib.util.spec_from_file_location(
        "bench_flexible", ROOT / "benchmarks" / "flexible.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def standard_elements(v, body):
    """Zero-effect elements so that every test model has the same element-type set
    (gravity, spring_damper, spin_drive: one generated module, compiled once)."""
    v.connect("gravity", body.marker("cm"), mass_kg=0.0, g_m_s2=[0.0, 0.0, 0.0], name="g0")
    v.connect("spring_damper", v.track.marker("origin"), body.marker("origin"), k=0.0, name="sd0")
    v.connect("spin_drive", body.marker("origin"), axis="y", k_n_m_rad=0.0, name="drive0")


def wheelset(formulation="sid", supports=True, gravity=True, **kw):
    """Free flexible ICE wheelset (axle along y) with journals on springs, rims as markers."""
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    ws = add_flexible_body(
        v, "ws", ice_sid(), sid_to_body="axle-x-to-y", formulation=formulation, **kw
    )
    standard_elements(v, ws)
    if gravity:
        v.connect(
            "gravity", ws.marker("cm"), mass_kg=ws.mass_kg, g_m_s2=[0, 0, -9.81], name="gravity_ws"
        )
    for side in ("left", "right"):
        mk = add_node_marker(ws, f"journal_{side}", f"journal_{side}")
        ws.add_marker(f"wheel_{side}_rim")
        if supports:
            top = v.track.add_marker(f"box_{side}", mk.position_m + [0.0, 0.0, 0.3])
            k = np.diag([3.1e7, 3.9e6, 1.2e6, 1e4, 2e4, 3e4])
            v.connect("spring_damper", top, mk, k=k, d=0.01 * k, name=f"primary_{side}")
    return v, ws


@settings(max_examples=12, deadline=None, derandomize=True)
@given(
    hst.sampled_from(["sid", "lagrange"]),
    hst.lists(hst.floats(-1, 1), min_size=26, max_size=26),
    hst.booleans(),
)
def test_compiled_rhs_equals_numpy_reference(formulation, u, unbalanced):
    v, ws = wheelset(formulation, angle_rates_rad_s=[0.2, -0.1, 150.0], position_m=[0, 0, 0.1])
    if unbalanced:
        add_unbalances(v, ws, "db-limit-static")
        add_unbalances(v, ws, "db-limit-dynamic", scale=3.0)
    model = v.compile()
    n = model.n_dof
    x = model.x0.copy()
    u = np.asarray(u)
    x[:n] += np.r_[0.01 * u[:6], 0.02 * u[6:13]]
    x[n:] += np.r_[0.5 * u[13:19], 5.0 * u[19:]]
    ref = reference_module().reference_rhs(model, v, x)
    got = model.rhs(0.0, x)
    assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_locked_coordinates_and_frames():
    # locked translations and yaw: the reference must see the same projected equations
    v, ws = wheelset(
        "lagrange", locked=["x", "rz"], angles_rad=[0.02, 0.03, 1.0], angle_rates_rad_s=[0, 0, 80.0]
    )
    model = v.compile()
    assert model.state_names[:5] == ["ws.y", "ws.z", "ws.rx", "ws.ry", "ws.q1"]
    x = model.x0.copy()
    x[model.n_dof :] += 0.3
    x[4 : model.n_dof] += 0.01
    ref = reference_module().reference_rhs(model, v, x)
    assert np.allclose(model.rhs(0.0, x), ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_marker_kinematics_follow_the_mode_shapes():
    v, ws = wheelset(supports=False, gravity=False)
    model = v.compile()
    prep = prepare(ws)
    x = model.x0.copy()
    iq = model.index("ws.q2")  # 1st symmetric bending (vertical): the rims move in z
    x[iq] = 0.01
    kin = model.kinematics(0.0, x)
    n = prep["node_names"].index("wheel_left_rim")
    k = model.marker_index["ws/wheel_left_rim"]
    expect = prep["node_origin"][n] + prep["node_phi"][n][:, 1] * 0.01
    assert np.allclose(kin["pos"][k], expect, atol=1e-15)
    # orientation (I + (Psi q)~) and angular velocity Psi q'
    th = prep["node_psi"][n][:, 1] * 0.01
    skew = np.array([[0, -th[2], th[1]], [th[2], 0, -th[0]], [-th[1], th[0], 0]])
    assert np.allclose(kin["rot"][k], np.eye(3) + skew, atol=1e-15)
    x[model.n_dof + iq] = 2.0
    kin = model.kinematics(0.0, x)
    assert np.allclose(kin["vel"][k], prep["node_phi"][n][:, 1] * 2.0, atol=1e-14)
    assert np.allclose(kin["omg"][k], prep["node_psi"][n][:, 1] * 2.0, atol=1e-14)
    # mass matrix of the kinetic energy: SPD, rigid block = SID mass and inertia
    M = model.mass_matrix(0.0, model.x0)
    assert np.allclose(M, M.T, atol=1e-9) and np.linalg.eigvalsh(M).min() > 0
    assert np.allclose(np.diag(M)[:3], ice_sid().mass, rtol=1e-12)


@pytest.mark.parametrize("formulation", ["lagrange"])
def test_free_spinning_body_conserves_energy_and_momentum(formulation):
    # undamped, no gravity, no supports: T + V and the momenta are invariants of the exact
    # Lagrange equations (five revolutions, dopri5 at tight tolerance)
    v, ws = wheelset(
        formulation,
        supports=False,
        gravity=False,
        angles_rad=[0.1, 0.05, 0.0],
        velocity_m_s=[0.1, 0.2, 0.3],
        angle_rates_rad_s=[0.3, 0.2, 60.0],
        q0=0.01 * np.arange(1, 8),
        qd0=np.ones(7),
    )
    model = v.compile()
    x0 = model.x0.copy()
    res = model.simulate(0.5, rtol=1e-11, atol=1e-12)
    x1 = res.x[-1]
    assert x1[model.index("ws.ry")] > 4 * 2 * np.pi  # a few revolutions
    e0, e1 = total_energy(model, x0), total_energy(model, x1)
    p0, l0 = momenta(model, x0)
    p1, l1 = momenta(model, x1)
    assert abs(e1 - e0) < 1e-8 * e0
    assert np.abs(l1 - l0).max() < 1e-8 * np.abs(l0).max()
    assert np.abs(p1 - p0).max() < 1e-10 * np.abs(p0).max()
    # the elastic energy is a real part of the budget (not a trivially rigid motion)
    assert total_energy(model, x0) - model.energy(0.0, x0)["total_j"] > 1.0


def test_sid_formulation_drift_scales_with_elastic_energy():
    # the SID terms as given (lumped Gr/Ge next to consistent-mass Cr0, first-order Cr1) are
    # not exactly those of one T(q): the energy error is bilinear in q, q' (~ amplitude^2)
    drift = []
    for amp in (0.01, 0.005):
        v, ws = wheelset(
            "sid",
            supports=False,
            gravity=False,
            angle_rates_rad_s=[0.3, 0.2, 60.0],
            q0=amp * np.arange(1, 8),
            qd0=50 * amp * np.ones(7),
        )
        model = v.compile()
        res = model.simulate(0.2, rtol=1e-11, atol=1e-12, output_dt_s=0.01)
        e = np.array([total_energy(model, x) for x in res.x])
        drift.append(np.abs(e - e[0]).max() / e[0])
    assert drift[0] < 2e-4
    assert 3.0 < drift[0] / drift[1] < 5.0


def test_gravity_at_cm_is_the_distributed_weight():
    # weight at the cm marker (Phi = Ct^T / m) = int g . Phi dm on the elastic coordinates
    v, ws = wheelset(gravity=True, supports=False)
    add_unbalances(v, ws, "db-limit-static", scale=100.0)
    model = v.compile()
    prep = prepare(ws)
    xd = model.rhs(0.0, model.x0)
    n = model.n_dof
    mm = model.mass_matrix(0.0, model.x0)
    q_force = mm @ xd[n:]
    g = np.array([0.0, 0.0, -9.81])
    assert np.allclose(q_force[:3], prep["mass"][0] * g, rtol=1e-12)
    assert np.allclose(q_force[6:], prep["Ct"] @ g, atol=1e-9 * prep["mass"][0])


def test_bad_input():
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    with pytest.raises(InputError, match="sid_to_body"):
        add_flexible_body(v, "a", ice_sid(), sid_to_body=np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(InputError, match="modes"):
        add_flexible_body(v, "b", ice_sid(), modes=["umbrella"])
    with pytest.raises(InputError, match="formulation"):
        add_flexible_body(v, "c", ice_sid(), formulation="exact")
    ws = add_flexible_body(v, "d", ice_sid())
    with pytest.raises(InputError, match="unknown SID node"):
        add_node_marker(ws, "x", "no_such_node")
    ws.add_marker("arbitrary", [0.1, 0.0, 0.0])
    with pytest.raises(InputError, match="not a SID node"):
        v.compile()
    v2 = railmbs.Vehicle(gravity_m_s2=0.0)
    v2.add_body("e", mass_kg=1.0, inertia_kg_m2=[1, 1, 1], type="flexible", sid=ice_sid())
    with pytest.raises(InputError, match="mass_kg"):
        v2.compile()
    with pytest.raises(InputError, match="file not found"):
        railmbs.Vehicle().add_body(
            "f", mass_kg=1.0, inertia_kg_m2=[1, 1, 1], type="flexible", sid="/nonexistent.sid"
        ).vehicle.compile()
    with pytest.raises(InputError, match="unbalance_kg_m"):
        add_unbalances(v, ws, [{"node": "centre", "unbalance_kg_m": -1.0}])


def test_paper_modes_selectable_by_name():
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    ws = add_flexible_body(v, "ws", ice_sid(), modes=["torsion", "2nd symmetric bending"])
    names = prepare(ws)["names"]
    assert len(names) == 3 and "torsion" in names[0] and "2nd symmetric" in names[2]
    ws2 = add_flexible_body(v, "ws2", ice_sid(), modes="paper")
    assert len(prepare(ws2)["names"]) == 7


def test_sid_file_gives_the_same_body(tmp_path):
    from railmbs.plugins.bodies_flexible.sid_ascii import write_sid

    path = tmp_path / "ice.sid"
    write_sid(ice_sid(), path)
    rhs = []
    for sid in (ice_sid(), str(path)):
        v = railmbs.Vehicle(gravity_m_s2=0.0)
        ws = add_flexible_body(
            v,
            "ws",
            sid,
            modes=[1, 2, 3],
            sid_to_body="axle-x-to-y",
            angle_rates_rad_s=[0, 0, 50.0],
            q0=[1e-3, 2e-3, 3e-3],
        )
        standard_elements(v, ws)
        add_node_marker(ws, "j", "journal_left")
        model = v.compile()
        rhs.append(model.rhs(0.0, model.x0))
    assert np.array_equal(rhs[0], rhs[1])


def test_more_bad_input():
    v = railmbs.Vehicle(gravity_m_s2=0.0)
    ws = add_flexible_body(v, "ws", ice_sid(), sid_to_body="axle-x-to-y")
    ws.add_marker("journal_left", [0.0, 0.5, 0.0])  # a node name at the wrong place
    with pytest.raises(InputError, match="not the SID node position"):
        v.compile()
    with pytest.raises(InputError, match="profile"):
        v.connect("spin_drive", ws.marker("origin"), k_n_m_rad=1.0, profile="ramp")
    with pytest.raises(InputError, match="axis"):
        v.connect("spin_drive", ws.marker("origin"), k_n_m_rad=1.0, axis="w")
    with pytest.raises(InputError, match="layout"):
        add_unbalances(v, ws, "iso-1940")
    with pytest.raises(InputError, match="radius_m"):
        add_unbalances(v, ws, [{"node": "centre", "unbalance_kg_m": 0.01, "radius_m": 0.0}])
    with pytest.raises(InputError, match="modes"):
        add_flexible_body(v, "b", ice_sid(), modes=[0])
    with pytest.raises(InputError, match="q0"):
        v2 = railmbs.Vehicle(gravity_m_s2=0.0)
        add_flexible_body(v2, "c", ice_sid(), q0=[1.0, 2.0]).vehicle.compile()
