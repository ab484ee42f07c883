"""Whirl classification does not depend on the basis LAPACK returns for a repeated eigenvalue.

The cylindrical mode of a disc at the centre of a symmetric shaft has no gyroscopic coupling,
so its pair does not split with speed (Genta, Dynamics of Rotating Systems, 2005, §4.4): any
basis of the two-dimensional eigenspace is valid. A planar basis (what one LAPACK build
returned) must still be classified as one forward and one backward circular whirl.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railmbs.plugins.bodies_flexible import modes as modes_mod
from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
from railmbs.plugins.bodies_flexible.beam.rotor_geometry import (
    Disc,
    Material,
    RotorGeometry,
    Segment,
    Support,
)
from railmbs.plugins.bodies_flexible.modes import (
    beam_orbit,
    modal_analysis,
    spin_basis,
    spinning_modes,
    whirl_measure,
)
from railmbs.plugins.bodies_flexible.whirl import (
    circular_basis,
    circularise_eigenvectors,
    eigen_clusters,
    whirl_value,
)

OMEGA = 600.0  # rad/s


def _disc_rotor():
    mat = Material(2.1e11, 0.3, 1.0)
    k = 1e7
    geo = RotorGeometry(
        mat,
        [Segment(0.0, 1.0, 0.1, 0.0)],
        [Disc("disc", 0.5, 100.0, 4.0, 2.5)],
        [Support("a", 0.0, 0.0, k, k), Support("b", 1.0, 0.0, k, k)],
    )
    return build_fe_model(geo, max_element_length_m=0.05)


@pytest.fixture(scope="module")
def disc_basis():
    return spin_basis(modal_analysis(_disc_rotor(), supported=True))


def _state_matrix(basis, speed):
    r = len(basis.omega2)
    a = np.zeros((2 * r, 2 * r))
    a[:r, r:] = np.eye(r)
    a[r:, :r] = -np.diag(basis.omega2)
    a[r:, r:] = -speed * basis.gyro_r
    return a


def _unitary(theta, phi, psi):
    """A general 2x2 unitary (up to a global phase)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array(
        [
            [c * np.exp(1j * phi), -s * np.exp(-1j * psi)],
            [s * np.exp(1j * psi), c * np.exp(-1j * phi)],
        ]
    )


def _cylindrical_cluster(basis, lam):
    ktr = 2e7 / (1 + 1e7 * (0.5**3 / (3 * 2.1e11 * np.pi * 0.1**4 / 64)))
    f_cyl_rough = np.sqrt(ktr / 100.0) / (2 * np.pi)
    for g in eigen_clusters(lam):
        if len(g) == 2 and abs(lam[g[0]].imag / (2 * np.pi) / f_cyl_rough - 1) < 0.05:
            return g
    raise AssertionError("no repeated cylindrical pair found")


angles = st.floats(0.0, 2 * np.pi, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(theta=angles, phi=angles, psi=angles)
def test_mixed_basis_of_repeated_pair_is_circularised(disc_basis, theta, phi, psi):
    a = _state_matrix(disc_basis, OMEGA)
    lam, z = np.linalg.eig(a)
    r = len(disc_basis.omega2)
    g = _cylindrical_cluster(disc_basis, lam)
    z_mixed = z.copy()
    z_mixed[:, g] = z[:, g] @ _unitary(theta, phi, psi)
    fe = disc_basis.modal.fe
    orbit = beam_orbit(fe)

    def orbit_eta(eta):
        return orbit(disc_basis.vectors @ eta)

    z_c = circularise_eigenvectors(a, lam, z_mixed, orbit_eta, r)
    w = sorted(whirl_measure(fe, disc_basis.vectors @ z_c[:r, j]) for j in g)
    # a cylindrical orbit is exactly circular in the circular basis
    assert w[0] == pytest.approx(-1.0, abs=1e-6)
    assert w[1] == pytest.approx(1.0, abs=1e-6)
    # the columns stay eigenvectors up to the (tiny) split of the pair: the shaft's own rotary
    # inertia couples the cylindrical motion weakly, so the pair is nearly, not exactly, repeated
    spread = abs(lam[g[0]] - lam[g[1]])
    assert spread <= 1e-6 * abs(lam[g[0]])
    for j in g:
        res = a @ z_c[:, j] - lam[j] * z_c[:, j]
        assert np.linalg.norm(res) <= (1e-8 * abs(lam[j]) + spread) * np.linalg.norm(z_c[:, j])


@settings(max_examples=15, deadline=None)
@given(theta=angles, phi=angles, psi=angles)
def test_spinning_modes_label_pair_whatever_basis_lapack_returns(disc_basis, theta, phi, psi):
    """spinning_modes sees a deliberately mixed (planar-capable) basis from the solver."""
    true_eig = np.linalg.eig

    def mixing_eig(a):
        lam, z = true_eig(a)
        z = z.copy()
        for g in eigen_clusters(lam):
            if len(g) == 2:
                z[:, g] = z[:, g] @ _unitary(theta, phi, psi)
        return lam, z

    with pytest.MonkeyPatch.context() as m:
        m.setattr(modes_mod.np.linalg, "eig", mixing_eig)
        ms = spinning_modes(disc_basis, OMEGA)
    ms = [x for x in ms if 0.5 < x.frequency_hz < 1000.0]
    mat_e = 2.1e11
    d = 0.1
    ei = mat_e * np.pi * d**4 / 64
    kga = 6 * 1.3 / (7 + 6 * 0.3) * mat_e / 2.6 * np.pi * d**2 / 4
    flex = 0.5**3 / (3 * ei) + 0.5 / kga
    cyl = np.sqrt(2e7 / (1 + 1e7 * flex) / 100.0) / (2 * np.pi)
    pair = sorted(x.whirl for x in ms if abs(x.frequency_hz / cyl - 1) < 2e-4)
    assert pair == ["backward", "forward"]


@settings(max_examples=50, deadline=None)
@given(
    theta=angles,
    phi=angles,
    psi=angles,
    amp=st.lists(st.floats(0.1, 10.0), min_size=5, max_size=5),
)
def test_circular_basis_extremises_measure(theta, phi, psi, amp):
    """Closed form: the planar pair (x, i x) of a 1-node orbit rotates to w = -1 and +1."""
    n = 5
    w_node = np.asarray(amp)

    def orbit(x):
        return ((x[:n], x[n:], w_node),)

    ey = np.concatenate([np.linspace(1, 2, n), np.zeros(n)])
    ez = np.concatenate([np.zeros(n), np.linspace(1, 2, n)])
    z = np.stack([ey, ez], axis=1).astype(complex) @ _unitary(theta, phi, psi)
    z_c, vals = circular_basis(orbit, z)
    assert vals == pytest.approx([-1.0, 1.0], abs=1e-9)
    assert [whirl_value(orbit, z_c[:, j]) for j in range(2)] == pytest.approx(vals, abs=1e-9)
    # the same column space
    proj = z @ np.linalg.pinv(z)
    assert np.allclose(proj @ z_c, z_c, atol=1e-9)
