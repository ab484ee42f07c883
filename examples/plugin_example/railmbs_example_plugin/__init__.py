"""An example third-party railmbs plugin, written against the public API only (``railmbs``).

Contributes, each through its hook:

* a force element ``cubic_spring`` (hardening point-to-point spring,
  F = -(k1 dL + k3 dL^3) - d dL/dt) and a scenario ``example-cubic-oscillator``;
* a wear law ``example-linear``: mass-loss rate ``k P_R`` [kg/s] with the frictional power
  ``P_R`` of the contact-patch record (paper eq. 12 and 14 with one wear factor ``k``);
* a tangential contact model ``example-linear-creep``: Kalker's linear theory (Kalker 1967,
  coefficients of Kalker 1990 Table E.3 through ``railmbs.kalker_c_nb``) with the creep forces
  clipped at ``mu N``.

The wear law and the contact model run compiled in the time-stepping loop: ``railmbs run`` of a
scenario with ``wear_law = "example-linear"`` and ``tangential_model = "example-linear-creep"``
binds their kernels into the wheel-wear observer and the contact element. Install with
``pip install examples/plugin_example``; railmbs finds it through the ``railmbs`` entry point.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

import railmbs
from railmbs import InputError
from railmbs import contact_patch as cp

__version__ = "0.1.0"


@njit(cache=True)
def cubic_spring_kernel(t, ei, ef, mk_pos, mk_rot, mk_vel, mk_omg, mk_load, slow, aux):
    """Group kernel: ef row = k1 [N/m], k3 [N/m^3], d [N s/m], L0 [m]."""
    for n in range(ei.shape[0]):
        i = ei[n, 0]
        j = ei[n, 1]
        dx = mk_pos[j, 0] - mk_pos[i, 0]
        dy = mk_pos[j, 1] - mk_pos[i, 1]
        dz = mk_pos[j, 2] - mk_pos[i, 2]
        L = (dx * dx + dy * dy + dz * dz) ** 0.5
        if L < 1e-12:
            continue
        u0, u1, u2 = dx / L, dy / L, dz / L
        Ld = (
            u0 * (mk_vel[j, 0] - mk_vel[i, 0])
            + u1 * (mk_vel[j, 1] - mk_vel[i, 1])
            + u2 * (mk_vel[j, 2] - mk_vel[i, 2])
        )
        e = L - ef[n, 3]
        s = -(ef[n, 0] * e + ef[n, 1] * e**3 + ef[n, 2] * Ld)
        mk_load[j, 0] += s * u0
        mk_load[j, 1] += s * u1
        mk_load[j, 2] += s * u2
        mk_load[i, 0] -= s * u0
        mk_load[i, 1] -= s * u1
        mk_load[i, 2] -= s * u2


class CubicSpringType(railmbs.ForceElementType):
    """Hardening spring: ``k1_n_m``, ``k3_n_m3``, ``d_n_s_m``, ``length0_m``."""

    name = "cubic_spring"
    kernel = cubic_spring_kernel
    n_markers = 2
    passive = True

    def validate(self, params, where):
        out = {}
        for key in ("k1_n_m", "k3_n_m3", "d_n_s_m", "length0_m"):
            val = float(params.get(key, 0.0))
            if not np.isfinite(val) or val < 0:
                raise InputError(
                    f"{where}: field '{key}' must be finite and >= 0, got {params.get(key)!r}"
                )
            out[key] = val
        return out

    def pack(self, params, markers, aux_offset, slow_offsets):
        return np.array(markers, dtype=np.int64), np.array(
            [params["k1_n_m"], params["k3_n_m3"], params["d_n_s_m"], params["length0_m"]]
        )

    def potential_energy(self, params, kin):
        e = np.linalg.norm(kin["pos"][1] - kin["pos"][0]) - params["length0_m"]
        return 0.5 * params["k1_n_m"] * e**2 + 0.25 * params["k3_n_m3"] * e**4


def cubic_oscillator(amplitude_m: float = 0.05, windows: int = 2) -> railmbs.Scenario:
    v = railmbs.Vehicle(gravity_m_s2=0.0, name="cubic-oscillator")
    b = v.add_body(
        "mass",
        mass_kg=1.0,
        inertia_kg_m2=[1, 1, 1],
        locked=["x", "y", "rz", "rx", "ry"],
        position_m=[0, 0, 0.5 + amplitude_m],
    )
    v.connect(
        "cubic_spring",
        v.track.marker("origin"),
        b.marker("origin"),
        k1_n_m=100.0,
        k3_n_m3=1e5,
        length0_m=0.5,
    )
    return railmbs.Scenario(
        "example-cubic-oscillator",
        v,
        window_s=0.5,
        windows=windows,
        integrator={"method": "rk4", "dt_s": 1e-4},
    )


# ------------------------------------------------------------------------------ wear law


@njit(cache=True)
def linear_wear_kernel(patch, par):
    """Mass-loss rate ``k P_R`` [kg/s] of one contact-patch record; ``par = [k kg/J]``."""
    if patch[cp.ACTIVE] <= 0.0 or patch[cp.NORMAL_FORCE_N] <= 0.0:
        return 0.0
    return par[0] * abs(patch[cp.FRICTIONAL_POWER_W])


@njit(cache=True)
def linear_wear_regime(patch, par):
    """One regime only."""
    return 0


class LinearWear(railmbs.WearLaw):
    """Wear law ``example-linear``: ``dm/dt = k P_R`` (paper eq. 12, one wear factor).

    Parameters
    ----------
    k_kg_per_j : float
        Wear factor k [kg/J] (>= 0; default 1e-9, between the paper's mild and severe values).
    """

    name = "example-linear"
    kernel = staticmethod(linear_wear_kernel)
    regime_kernel = staticmethod(linear_wear_regime)
    regimes = ("linear",)

    def __init__(self, k_kg_per_j: float = 1.0e-9):
        if isinstance(k_kg_per_j, bool) or not isinstance(k_kg_per_j, (int, float)):
            raise InputError(
                f"wear law 'example-linear': field 'k_kg_per_j' must be a number, got "
                f"{k_kg_per_j!r}"
            )
        if not (math.isfinite(k_kg_per_j) and k_kg_per_j >= 0.0):
            raise InputError(
                f"wear law 'example-linear': field 'k_kg_per_j' must be >= 0, got {k_kg_per_j!r}"
            )
        self.k_kg_per_j = float(k_kg_per_j)

    def parameters(self) -> np.ndarray:
        """``[k kg/J]``."""
        return np.array([self.k_kg_per_j])

    def mass_loss_rate(self, patch: np.ndarray) -> float:
        """Python reference [kg/s]."""
        if patch[cp.ACTIVE] <= 0.0 or patch[cp.NORMAL_FORCE_N] <= 0.0:
            return 0.0
        return self.k_kg_per_j * abs(float(patch[cp.FRICTIONAL_POWER_W]))


# ------------------------------------------------------------------------------ contact model


@njit(cache=True)
def linear_creep_kernel(
    a_m, b_m, xi, eta, phi, normal_force_n, mu, shear_modulus_pa, poisson, speed_m_s, par
):
    """Kalker's linear theory clipped at ``mu N`` (contract of
    :class:`railmbs.TangentialContactModel`); ``par = [scale]`` multiplies the coefficients.

    ``Fx = -G ab C11 xi``, ``Fy = -G ab C22 eta - G (ab)^1.5 C23 phi`` (Kalker 1967) and the
    spin moment of the simplified theory's small-creepage limit, ``Mz = (pi/4) a^3 b eta / L2 -
    8 a^2 b^3 phi / (15 L3)`` with ``L2 = 8a / (3 C22 G)``, ``L3 = pi a sqrt(a/b) / (4 C23 G)``
    (Kalker 1982); forces and moment scaled together by ``min(1, mu N / |F|)``. Frictional
    power ``-V (Fx xi + Fy eta + Mz phi)`` [W]; slip-area share 0 (not computed).
    """
    if not (normal_force_n > 0.0):
        return 0.0, 0.0, 0.0, 0.0, 0.0
    g = shear_modulus_pa * par[0]
    c11, c22, c23 = railmbs.kalker_c_nb(a_m / b_m, poisson)
    ab = a_m * b_m
    fx = -g * ab * c11 * xi
    fy = -g * ab * c22 * eta - g * ab * math.sqrt(ab) * c23 * phi
    l2 = 8.0 * a_m / (3.0 * c22 * g)
    l3 = math.pi * a_m * math.sqrt(a_m / b_m) / (4.0 * c23 * g)
    mz = 0.25 * math.pi * a_m**3 * b_m * eta / l2 - 8.0 * a_m**2 * b_m**3 * phi / (15.0 * l3)
    ft = math.sqrt(fx * fx + fy * fy)
    limit = mu * normal_force_n
    if ft > limit:
        s = limit / ft
        fx *= s
        fy *= s
        mz *= s
    power = -speed_m_s * (fx * xi + fy * eta + mz * phi)
    return fx, fy, mz, power, 0.0


class LinearCreep(railmbs.TangentialContactModel):
    """Tangential model ``example-linear-creep``: Kalker's linear theory clipped at ``mu N``.

    Parameters
    ----------
    scale : float
        Factor on Kalker's coefficients (> 0; default 1, Kalker's values).
    """

    name = "example-linear-creep"
    saturating = True
    kernel = linear_creep_kernel

    def __init__(self, scale: float = 1.0):
        if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not scale > 0:
            raise InputError(
                f"tangential model 'example-linear-creep': field 'scale' must be > 0, got {scale!r}"
            )
        self.scale = float(scale)

    def parameters(self) -> np.ndarray:
        """``[scale]``."""
        return np.array([self.scale])

    def solve(
        self, a_m, b_m, xi, eta, phi_per_m, normal_force_n, mu, shear_modulus_pa, poisson,
        speed_m_s,
    ) -> dict[str, float]:  # fmt: skip
        """Forces on the wheel [N], spin moment [N m] and frictional power [W] of one patch."""
        fx, fy, mz, pw, share = linear_creep_kernel(
            float(a_m), float(b_m), float(xi), float(eta), float(phi_per_m),
            float(normal_force_n), float(mu), float(shear_modulus_pa), float(poisson),
            float(speed_m_s), self.parameters(),
        )  # fmt: skip
        return {"fx_n": fx, "fy_n": fy, "mz_n_m": mz, "frictional_power_w": pw}


# ------------------------------------------------------------------------------ hooks


@railmbs.hookimpl
def railmbs_wear_laws():
    return {"example-linear": LinearWear}


@railmbs.hookimpl
def railmbs_contact_models():
    return {"example-linear-creep": LinearCreep}


@railmbs.hookimpl
def railmbs_force_elements():
    return {"cubic_spring": CubicSpringType()}


@railmbs.hookimpl
def railmbs_scenarios():
    return {"example-cubic-oscillator": cubic_oscillator}
