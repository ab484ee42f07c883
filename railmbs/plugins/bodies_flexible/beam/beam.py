"""Beam-level finite-element model of a rotor (axle along the body x axis).

Elements
--------
* 3D Timoshenko beam elements with the interdependent interpolation of Friedman & Kosmatka
  (Computers & Structures 47 (1993) 473-481): exact cubic/quadratic shape functions for
  displacement and section rotation, consistent mass (translation + rotary inertia),
  shear coefficient of Cowper (J. Appl. Mech. 33 (1966) 335-340) for hollow circular sections.
* Rigid discs (wheels, brake discs) lumped at a node: mass, polar and diametral inertia.
* Web elements: the wheel rim is a separate rigid node tied to the hub node by axial, tilting,
  torsional and radial springs (stiffness from annular-plate theory, :mod:`.web`).
* Gyroscopic matrix ``G`` (per unit spin speed about +x) from the polar inertia of discs, rims
  and the shaft's distributed rotary inertia (Nelson, J. Mech. Des. 102 (1980) 793-803), such
  that ``M q'' + Omega G q' + K q = f`` in the inertial (non-rotating) frame.

Degrees of freedom per node: ``(ux, uy, uz, rx, ry, rz)`` in metres and radians; the bending
plane x-y uses ``(uy, rz)`` with ``rz = duy/dx``, the plane x-z uses ``(uz, ry)`` with
``ry = -duz/dx``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railmbs.core.errors import InputError

NDOF = 6  #: degrees of freedom per node

# 5-point Gauss-Legendre rule on [0, 1]: exact for the degree-6 integrands of the element.
_GX, _GW = np.polynomial.legendre.leggauss(5)
_GX = 0.5 * (_GX + 1.0)
_GW = 0.5 * _GW


def cowper_shear_coefficient(poisson: float, inner_over_outer: float) -> float:
    """Timoshenko shear coefficient of a hollow circular section (Cowper 1966, Table 1).

    Parameters
    ----------
    poisson : float
        Poisson ratio [-].
    inner_over_outer : float
        Ratio of inner to outer diameter ``m`` [-] (0 for a solid section).
    """
    nu = poisson
    m2 = inner_over_outer**2
    a = (1.0 + m2) ** 2
    return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2)


def _plane_shape(xi: float, length: float, phi: float) -> tuple[np.ndarray, ...]:
    """Interdependent Timoshenko shape functions (Friedman & Kosmatka 1993) at ``xi``.

    Returns ``N_w, dN_w/dx, N_theta, dN_theta/dx`` for the plane DOFs ``(w1, t1, w2, t2)``
    with ``t = dw/dx`` for a shear-rigid beam.
    """
    L = length
    mu = 1.0 / (1.0 + phi)
    x2, x3 = xi * xi, xi**3
    nw = mu * np.array(
        [
            2 * x3 - 3 * x2 - phi * xi + 1 + phi,
            L * (x3 - (2 + phi / 2) * x2 + (1 + phi / 2) * xi),
            -2 * x3 + 3 * x2 + phi * xi,
            L * (x3 - (1 - phi / 2) * x2 - (phi / 2) * xi),
        ]
    )
    dnw = (
        mu
        / L
        * np.array(
            [
                6 * x2 - 6 * xi - phi,
                L * (3 * x2 - (4 + phi) * xi + (1 + phi / 2)),
                -6 * x2 + 6 * xi + phi,
                L * (3 * x2 - (2 - phi) * xi - phi / 2),
            ]
        )
    )
    nt = mu * np.array(
        [
            6.0 / L * (x2 - xi),
            3 * x2 - (4 + phi) * xi + 1 + phi,
            -6.0 / L * (x2 - xi),
            3 * x2 - (2 - phi) * xi,
        ]
    )
    dnt = (
        mu
        / L
        * np.array(
            [
                6.0 / L * (2 * xi - 1),
                6 * xi - (4 + phi),
                -6.0 / L * (2 * xi - 1),
                6 * xi - (2 - phi),
            ]
        )
    )
    return nw, dnw, nt, dnt


def plane_matrices(
    length: float, ei: float, kga: float, rho_a: float, rho_i: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stiffness, translational mass and rotary-inertia matrices of one bending plane.

    Parameters
    ----------
    length : float
        Element length [m].
    ei : float
        Bending stiffness E I [N m^2].
    kga : float
        Shear stiffness kappa G A [N] (``inf`` for Euler-Bernoulli).
    rho_a, rho_i : float
        Mass per length rho A [kg/m] and rotary inertia per length rho I [kg m].

    Returns
    -------
    k, m_t, r : ndarray (4, 4)
        Stiffness, translational mass and the rotary matrix ``int N_theta^T N_theta dx`` [m]
        (multiply by rho I for the rotary mass).
    """
    phi = 0.0 if not np.isfinite(kga) else 12.0 * ei / (kga * length**2)
    k = np.zeros((4, 4))
    mt = np.zeros((4, 4))
    r = np.zeros((4, 4))
    for xi, w in zip(_GX, _GW, strict=True):
        nw, dnw, nt, dnt = _plane_shape(xi, length, phi)
        wl = w * length
        k += wl * ei * np.outer(dnt, dnt)
        if phi > 0.0:
            gam = dnw - nt
            k += wl * kga * np.outer(gam, gam)
        mt += wl * rho_a * np.outer(nw, nw)
        r += wl * np.outer(nt, nt)
    return k, mt, r


# selection of the plane DOFs (w1, t1, w2, t2) from the 12 element DOFs, with signs
_SY = np.zeros((4, 12))
_SY[0, 1], _SY[1, 5], _SY[2, 7], _SY[3, 11] = 1.0, 1.0, 1.0, 1.0
_SZ = np.zeros((4, 12))
_SZ[0, 2], _SZ[1, 4], _SZ[2, 8], _SZ[3, 10] = 1.0, -1.0, 1.0, -1.0


def beam_element(
    length: float,
    e_pa: float,
    g_pa: float,
    density: float,
    d_out: float,
    d_in: float,
    poisson: float,
    shear: bool = True,
    rotary_inertia: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stiffness, consistent mass and gyroscopic matrix (per rad/s) of a shaft element.

    Parameters
    ----------
    length : float
        Element length [m].
    e_pa, g_pa : float
        Young's and shear modulus [Pa].
    density : float
        Density [kg/m^3].
    d_out, d_in : float
        Outer and inner diameter [m].
    poisson : float
        Poisson ratio (for the shear coefficient).
    shear : bool
        Timoshenko (True) or Euler-Bernoulli (False) element.
    rotary_inertia : bool
        Include the section rotary inertia rho I in the mass matrix (False gives the classical
        Euler-Bernoulli beam; the gyroscopic matrix keeps it).

    Returns
    -------
    k, m, g : ndarray (12, 12)
    """
    area = np.pi / 4.0 * (d_out**2 - d_in**2)
    i_a = np.pi / 64.0 * (d_out**4 - d_in**4)
    j_p = 2.0 * i_a
    kappa = cowper_shear_coefficient(poisson, d_in / d_out)
    kga = kappa * g_pa * area if shear else np.inf
    kp, mp, rp = plane_matrices(length, e_pa * i_a, kga, density * area, density * i_a)
    k = _SY.T @ kp @ _SY + _SZ.T @ kp @ _SZ
    mr = mp + (density * i_a * rp if rotary_inertia else 0.0)
    m = _SY.T @ mr @ _SY + _SZ.T @ mr @ _SZ
    bar = np.array([[1.0, -1.0], [-1.0, 1.0]])
    bar_m = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    ax = [0, 6]
    tor = [3, 9]
    k[np.ix_(ax, ax)] += e_pa * area / length * bar
    k[np.ix_(tor, tor)] += g_pa * j_p / length * bar
    m[np.ix_(ax, ax)] += density * area * length * bar_m
    m[np.ix_(tor, tor)] += density * j_p * length * bar_m
    # rotations: rz = N_t S_y u, ry = -N_t S_z u; G = rho Ip int(N_ry^T N_rz - N_rz^T N_ry)
    g = density * j_p * (_SY.T @ rp @ _SZ - _SZ.T @ rp @ _SY)
    return k, m, g


def beam_geometric_stiffness(length: float, axial_force_n: float) -> np.ndarray:
    """Geometric (initial-stress) stiffness of a beam element under axial force [N/m].

    Cubic Hermite interpolation of the lateral deflection (Przemieniecki, Theory of Matrix
    Structural Analysis, 1968, §15); ``axial_force_n > 0`` is tension (stiffening).
    """
    L = length
    kg = (
        axial_force_n
        / (30.0 * L)
        * np.array(
            [
                [36.0, 3 * L, -36.0, 3 * L],
                [3 * L, 4 * L * L, -3 * L, -L * L],
                [-36.0, -3 * L, 36.0, -3 * L],
                [3 * L, -L * L, -3 * L, 4 * L * L],
            ]
        )
    )
    return _SY.T @ kg @ _SY + _SZ.T @ kg @ _SZ


def rigid_inertia_6(mass: float, polar: float, diametral: float) -> np.ndarray:
    """6x6 nodal mass matrix of an axisymmetric rigid body (axis x) at its centre."""
    return np.diag([mass, mass, mass, polar, diametral, diametral])


@dataclass
class RotorFEModel:
    """Assembled beam-level FE model of a rotor.

    Attributes
    ----------
    nodes_m : ndarray (nn, 3)
        Node coordinates [m] in the body frame (x = axle axis).
    mass, stiffness, gyro : ndarray (n, n)
        Mass [kg, kg m, kg m^2], stiffness [N/m, N, N m] and gyroscopic matrix per unit spin
        speed [kg m^2 / rad] (dense; n = 6 nn).
    role : list of str
        ``"axle"`` or ``"rim"`` per node.
    named_nodes : dict
        Name -> node index (discs at their hub node, ``<wheel>_rim`` rim centre points,
        ``<wheel>_hub``, ``journal_left/right``, ``centre``).
    web_springs : list of tuple
        ``(hub_node, rim_node, k6)`` with the six spring constants of each web element.
    elements : list of tuple
        ``(node_a, node_b, length_m, ea_n)`` of the beam elements (for geometric stiffness).
    lumped_mass_kg, lumped_inertia_kg_m2 : ndarray
        Row-sum lumping of translational mass (nn,) and nodal rotary inertia (nn, 3) used by
        the second-order shape integrals.
    """

    nodes_m: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    gyro: np.ndarray
    role: list[str]
    named_nodes: dict[str, int]
    web_springs: list[tuple[int, int, np.ndarray]] = field(default_factory=list)
    elements: list[tuple[int, int, float, float]] = field(default_factory=list)
    lumped_mass_kg: np.ndarray | None = None
    lumped_inertia_kg_m2: np.ndarray | None = None
    supports: list[tuple[int, np.ndarray]] = field(default_factory=list)
    wheel_radius_m: float = 0.46
    name: str = "rotor"

    @property
    def n_dof(self) -> int:
        return self.mass.shape[0]

    def support_stiffness(self) -> np.ndarray:
        """Stiffness matrix [N/m] of the support springs (zero if none defined)."""
        ks = np.zeros_like(self.stiffness)
        for node, k6 in self.supports:
            sl = slice(NDOF * node, NDOF * node + NDOF)
            ks[sl, sl] += np.diag(k6)
        return ks

    def geometric_stiffness(self, static_displacement: np.ndarray) -> np.ndarray:
        """Geometric stiffness [N/m] of the beam elements for a static displacement field.

        The axial force of each element is ``EA (ux_b - ux_a) / L``.
        """
        kg = np.zeros_like(self.stiffness)
        u = np.asarray(static_displacement, dtype=float)
        for a, b, length, ea in self.elements:
            force = ea * (u[NDOF * b] - u[NDOF * a]) / length
            ke = beam_geometric_stiffness(length, force)
            idx = np.r_[NDOF * a : NDOF * a + NDOF, NDOF * b : NDOF * b + NDOF]
            kg[np.ix_(idx, idx)] += ke
        return kg


def _check_positive(where: str, name: str, value: float, allow_zero: bool = False) -> None:
    if not np.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise InputError(f"{where}: field '{name}' must be {bound}, got {value!r}")


def build_fe_model(
    geometry, max_element_length_m: float = 0.05, shear: bool = True, rotary_inertia: bool = True
) -> RotorFEModel:
    """Assemble the FE model of a :class:`~.rotor_geometry.RotorGeometry`.

    Parameters
    ----------
    geometry : RotorGeometry
        Segments, discs (with optional web elements), material and supports.
    max_element_length_m : float
        Largest beam element [m]; nodes are always placed at segment ends and discs.
    shear : bool
        Timoshenko (True) or Euler-Bernoulli (False) beam elements.
    rotary_inertia : bool
        Section rotary inertia in the mass matrix (False: classical Euler-Bernoulli).
    """
    _check_positive("mesh", "max_element_length_m", max_element_length_m)
    mat = geometry.material
    g_pa = mat.e_pa / (2.0 * (1.0 + mat.poisson))
    segs = sorted(geometry.segments, key=lambda s: s.x_start_m)
    x0, x1 = segs[0].x_start_m, segs[-1].x_end_m
    breaks = {round(v, 12) for s in segs for v in (s.x_start_m, s.x_end_m)}
    breaks |= {round(d.x_m, 12) for d in geometry.discs}
    breaks |= {round(s.x_m, 12) for s in geometry.supports}
    breaks = np.array(sorted(breaks))
    xs = [breaks[0]]
    for a, b in zip(breaks[:-1], breaks[1:], strict=True):
        n = max(1, int(np.ceil((b - a) / max_element_length_m - 1e-9)))
        xs.extend(list(a + (b - a) * np.arange(1, n + 1) / n))
    xs = np.array(xs)
    n_axle = len(xs)
    wheels = [d for d in geometry.discs if d.web is not None]
    nn = n_axle + len(wheels)
    n = NDOF * nn
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    G = np.zeros((n, n))
    lumped_m = np.zeros(nn)
    lumped_i = np.zeros((nn, 3))
    elements = []
    for e in range(n_axle - 1):
        xm = 0.5 * (xs[e] + xs[e + 1])
        seg = next(s for s in segs if s.x_start_m - 1e-12 <= xm <= s.x_end_m + 1e-12)
        length = xs[e + 1] - xs[e]
        ke, me, ge = beam_element(
            length,
            mat.e_pa,
            g_pa,
            mat.density_kg_m3,
            seg.outer_diameter_m,
            seg.inner_diameter_m,
            mat.poisson,
            shear,
            rotary_inertia,
        )
        idx = np.r_[NDOF * e : NDOF * e + 2 * NDOF]
        K[np.ix_(idx, idx)] += ke
        M[np.ix_(idx, idx)] += me
        G[np.ix_(idx, idx)] += ge
        area = np.pi / 4 * (seg.outer_diameter_m**2 - seg.inner_diameter_m**2)
        i_a = np.pi / 64 * (seg.outer_diameter_m**4 - seg.inner_diameter_m**4)
        rho = mat.density_kg_m3
        half = 0.5 * rho * area * length
        # lumped inertia of each half element about its node (point-mass + section inertia)
        i_d = 0.5 * rho * i_a * length + half * (length / 2) ** 2 / 3.0
        for nd in (e, e + 1):
            lumped_m[nd] += half
            lumped_i[nd] += [rho * 2 * i_a * length / 2, i_d, i_d]
        elements.append((e, e + 1, length, mat.e_pa * area))
    nodes = np.zeros((nn, 3))
    nodes[:n_axle, 0] = xs
    role = ["axle"] * n_axle + ["rim"] * len(wheels)
    named: dict[str, int] = {}
    webs = []

    def node_at(x: float) -> int:
        return int(np.argmin(np.abs(xs - x)))

    def add_rigid(node: int, m: float, ip: float, idm: float) -> None:
        sl = slice(NDOF * node, NDOF * node + NDOF)
        M[sl, sl] += rigid_inertia_6(m, ip, idm)
        G[NDOF * node + 4, NDOF * node + 5] += ip
        G[NDOF * node + 5, NDOF * node + 4] -= ip
        lumped_m[node] += m
        lumped_i[node] += [ip, idm, idm]

    rim_node = n_axle
    for d in geometry.discs:
        hub = node_at(d.x_m)
        if d.web is None:
            add_rigid(hub, d.mass_kg, d.polar_inertia_kg_m2, d.diametral_inertia_kg_m2)
            named[d.name] = hub
            continue
        w = d.web
        add_rigid(
            hub,
            d.mass_kg - w.rim_mass_kg,
            d.polar_inertia_kg_m2 - w.rim_polar_inertia_kg_m2,
            d.diametral_inertia_kg_m2 - w.rim_diametral_inertia_kg_m2,
        )
        nodes[rim_node] = [xs[hub], 0.0, 0.0]
        add_rigid(rim_node, w.rim_mass_kg, w.rim_polar_inertia_kg_m2, w.rim_diametral_inertia_kg_m2)
        k6 = w.stiffness6()
        ia = np.r_[NDOF * hub : NDOF * hub + NDOF]
        ib = np.r_[NDOF * rim_node : NDOF * rim_node + NDOF]
        kd = np.diag(k6)
        K[np.ix_(ia, ia)] += kd
        K[np.ix_(ib, ib)] += kd
        K[np.ix_(ia, ib)] -= kd
        K[np.ix_(ib, ia)] -= kd
        webs.append((hub, rim_node, k6))
        named[d.name] = rim_node
        named[f"{d.name}_rim"] = rim_node
        named[f"{d.name}_hub"] = hub
        rim_node += 1
    named.setdefault("centre", node_at(0.5 * (x0 + x1)))
    named.setdefault("end_left", 0)
    named.setdefault("end_right", n_axle - 1)
    supports = []
    for i, s in enumerate(geometry.supports):
        nd = node_at(s.x_m)
        named.setdefault(s.name or f"support_{i + 1}", nd)
        supports.append((nd, np.array([s.kx_n_m, s.ky_n_m, s.kz_n_m, 0.0, 0.0, 0.0])))
    return RotorFEModel(
        nodes_m=nodes,
        mass=M,
        stiffness=K,
        gyro=G,
        role=role,
        named_nodes=named,
        web_springs=webs,
        elements=elements,
        lumped_mass_kg=lumped_m,
        lumped_inertia_kg_m2=lumped_i,
        supports=supports,
        wheel_radius_m=geometry.wheel_radius_m,
        name=geometry.name,
    )
