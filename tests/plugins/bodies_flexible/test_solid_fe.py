"""Solid FE model: geometry checks, mesh, assembly against closed forms (cylinder)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.solid.solid_fe import (
    assemble_solid,
    mass_properties,
    rigid_body_modes,
    sparse_modes,
)
from railmbs.plugins.bodies_flexible.solid.solid_geometry import (
    WheelsetSection,
    cylinder_regions,
    section_mass_properties,
)
from railmbs.plugins.bodies_flexible.solid.solid_mesh import (
    check_hexes,
    mesh_level,
    mesh_regions,
)
from railmbs.plugins.bodies_flexible.solid.solid_modes import classify_solid_modes

E, NU, RHO = 2.1e11, 0.3, 7850.0


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "kw, name",
    [
        ({"web_thickness_m": 0.2}, "web_thickness_m"),  # web thicker than the rim
        ({"bore_diameter_m": -0.01}, "bore_diameter_m"),  # negative radius
        ({"rim_inner_diameter_m": 0.25}, "rim_inner_diameter_m"),  # rim inside the hub
        ({"disc_inner_x_m": 0.48}, "disc_outer_x_m"),  # discs overlap
        ({"disc_inner_x_m": 0.03}, "disc_inner_x_m"),  # discs overlap at the centre
        ({"journal_inner_x_m": 0.8}, "journal_inner_x_m"),  # journal over the seat
    ],
)
def test_degenerate_section_names_parameter(kw, name):
    with pytest.raises(InputError, match=name):
        WheelsetSection().replace(**kw).regions()


def test_unknown_parameter():
    with pytest.raises(InputError, match="unknown parameter"):
        WheelsetSection().replace(web_m=0.1)


def test_inverted_element_is_an_error():
    m = mesh_regions(cylinder_regions(1.0, 0.2, 0.05), 0.1, 8)
    bad = m.hexes.copy()
    bad[3] = bad[3][[4, 5, 6, 7, 0, 1, 2, 3]]  # top and bottom faces swapped
    with pytest.raises(InputError, match="element 4 is inverted"):
        check_hexes(m.points_m, bad)


def test_disconnected_section_is_an_error():
    from railmbs.plugins.bodies_flexible.solid.solid_geometry import Region

    regs = [Region("a", "axle", 0, 1, 0.0, 0.1), Region("b", "axle", 2, 3, 0.0, 0.1)]
    with pytest.raises(InputError, match="unconnected"):
        mesh_regions(regs, 0.1, 8)


# ------------------------------------------------- exact volume of the revolution
@settings(max_examples=8, deadline=None)
@given(
    n=st.sampled_from([6, 8, 12]),
    bore=st.sampled_from([0.0, 0.03, 0.08]),
    length=st.floats(0.2, 1.0),
)
def test_area_equivalent_revolution_gives_exact_mass(n, bore, length):
    regs = cylinder_regions(length, 0.2, bore)
    fe = assemble_solid(mesh_regions(regs, 0.1, n), "hex8")
    m, c, j = mass_properties(fe.mass, rigid_body_modes(fe.nodes_m))
    m_exact, ixx, iyy = section_mass_properties(regs, RHO)
    assert m == pytest.approx(m_exact, rel=1e-10)
    assert np.allclose(c, 0.0, atol=1e-12)
    # second moments: polygon error O(N^-4) (closed form of the N-gon ring, below)
    assert j[0, 0] == pytest.approx(ixx, rel=0.02 if n == 6 else 6e-3)


def test_wheelset_mass_matches_section_closed_form():
    sec = WheelsetSection()
    regs = sec.regions()
    fe = assemble_solid(mesh_regions(regs, 0.3, 8), "hex8")
    m, _, j = mass_properties(fe.mass, rigid_body_modes(fe.nodes_m))
    m_exact, ixx, iyy = section_mass_properties(regs, RHO)
    assert m == pytest.approx(m_exact, rel=1e-10)
    assert j[0, 0] == pytest.approx(ixx, rel=3e-3)
    assert j[1, 1] == pytest.approx(iyy, rel=3e-3)


@pytest.mark.parametrize("n, tol", [(6, 3e-3), (8, 1e-3), (12, 2e-4)])
def test_curved_20_node_rings_converge_to_the_exact_mass(n, tol):
    """Mid-side nodes on the arcs: volume error O(N^-4), no radial scaling."""
    regs = cylinder_regions(0.5, 0.3, 0.1)
    fe = assemble_solid(mesh_regions(regs, 0.1, n, curved=True), "hex20")
    m, _, j = mass_properties(fe.mass, rigid_body_modes(fe.nodes_m))
    m_exact, ixx, _ = section_mass_properties(regs, RHO)
    assert abs(m / m_exact - 1) < tol
    assert abs(j[0, 0] / ixx - 1) < 2 * tol


def test_rigid_modes_have_zero_strain_energy():
    fe = assemble_solid(mesh_regions(cylinder_regions(1.0, 0.2, 0.0), 0.1, 8), "hex20")
    r = rigid_body_modes(fe.nodes_m)
    k = fe.stiffness
    assert np.abs(r.T @ (k @ r)).max() < 1e-6 * abs(k.diagonal()).max()
    assert abs(k - k.T).max() < 1e-9 * abs(k).max()


# ------------------------------------------------------ cylinder vs Timoshenko
def timoshenko_free_free_hz(length, diameter, e, nu, rho, n_roots=1):
    """Free-free bending frequencies of a Timoshenko beam (exact, transfer matrix).

    y = (w, psi, M, V): w' = psi + V/(k G A), psi' = M/(E I), M' = -V - rho I w^2 psi,
    V' = -rho A w^2 w; free ends M = V = 0 (Timoshenko 1921; shear coefficient of a
    solid circle, Cowper 1966: k = 6(1 + nu)/(7 + 6 nu)).
    """
    from scipy.optimize import brentq

    a = math.pi * diameter**2 / 4
    i = math.pi * diameter**4 / 64
    g = e / (2 * (1 + nu))
    kap = 6 * (1 + nu) / (7 + 6 * nu)

    def det(f):
        w2 = (2 * math.pi * f) ** 2
        m = np.array(
            [
                [0, 1, 0, 1 / (kap * g * a)],
                [0, 0, 1 / (e * i), 0],
                [0, -rho * i * w2, 0, -1],
                [-rho * a * w2, 0, 0, 0],
            ]
        )
        t = sla.expm(m * length)
        return np.linalg.det(t[2:4, 0:2])

    fs = np.linspace(1.0, 5000.0, 5000)
    vals = [det(f) for f in fs]
    roots = []
    for k in range(len(fs) - 1):
        if np.sign(vals[k]) != np.sign(vals[k + 1]):
            roots.append(brentq(det, fs[k], fs[k + 1]))
            if len(roots) == n_roots:
                break
    return roots


def test_solid_cylinder_torsion_and_bending_against_closed_form():
    length, diameter = 2.0, 0.18
    h, nsec = mesh_level("medium")
    mesh = mesh_regions(cylinder_regions(length, diameter), h, nsec, curved=True)
    fe = assemble_solid(mesh, "hex20")
    omega, shapes = sparse_modes(fe.stiffness, fe.mass, 14)
    res = classify_solid_modes(omega, shapes, fe.nodes_m, fe.mass, fe.stiffness, fe.lumped_mass_kg)
    torsion = [m.frequency_hz for m in res.elastic() if m.kind == "torsion"][0]
    bending = [m.frequency_hz for m in res.elastic() if m.kind == "bending"][0]
    g = E / (2 * (1 + NU))
    f_t = math.sqrt(g / RHO) / (2 * length)  # free-free shaft, St Venant torsion
    f_b = timoshenko_free_free_hz(length, diameter, E, NU, RHO)[0]
    print(f"\ncylinder torsion {torsion:.2f} Hz vs {f_t:.2f}; bending {bending:.2f} vs {f_b:.2f}")
    assert torsion == pytest.approx(f_t, rel=0.01)
    assert bending == pytest.approx(f_b, rel=0.01)
    # Euler-Bernoulli would be 4.73^2/(2 pi L^2) sqrt(EI/(rho A)): shear matters here
    f_eb = 4.7300407**2 / (2 * math.pi * length**2) * math.sqrt(E * diameter**2 / 16 / RHO)
    assert f_b < f_eb * 0.99


def test_hex8_locks_in_bending_hex20_does_not():
    """Full-integration 8-node bricks are too stiff in bending (Cook et al. §6.13)."""
    length, diameter = 2.0, 0.18
    f_b = timoshenko_free_free_hz(length, diameter, E, NU, RHO)[0]
    mesh = mesh_regions(cylinder_regions(length, diameter), 0.09, 8)
    out = {}
    for et in ("hex8", "hex20"):
        fe = assemble_solid(mesh, et)
        w, _ = sparse_modes(fe.stiffness, fe.mass, 8)
        out[et] = w[6] / (2 * math.pi)
    assert out["hex8"] > 1.03 * f_b
    assert abs(out["hex20"] / f_b - 1) < 0.01
