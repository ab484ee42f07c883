"""Wheel radius deviation map Δr(φ): the slow state the contact element reads (paper §4.2).

The paper's contact module takes the wheel radius ``r_j(φ)`` at the current angular position
of the contact as an input; changing it shifts the whole wheel profile radially in its local
frame ``C_j`` (Fig. 7). railmbs keeps ``Δr(φ) = r(φ) - r0`` of each wheel as a *slow state*
(written by wear, :mod:`railmbs.plugins.wear_frictional_power`) and the contact element
interpolates it at the wheel-fixed angle of each contact point.

Convention (shared with the wear plugin)
----------------------------------------
* name ``radius_deviation_m.<wheel>`` (:func:`radius_map_name`);
* ``n_phi * n_y`` floats, row-major ``(n_phi, n_y)``: segment ``k`` around the wheel is centred
  at ``φ_k = (k + 1/2) 2π / n_phi``; strip ``s`` across the wheel at
  ``y_0 + (s + 1/2) Δy`` in the wheel-profile frame (``n_y = 1``: one value per angle, the
  paper's case);
* ``φ`` is the wheel-fixed angle of a material point, measured about the axle (wheel marker y)
  from the marker's ``-z`` axis towards its ``+x`` axis; rolling forward (``+x``) makes the
  angle of the point in contact grow.

Interpolation: periodic cubic Hermite with Catmull-Rom slopes (Catmull & Rom 1974; Keys,
IEEE Trans. ASSP 29, 1981) in ``φ`` — interpolating (exact at the samples), periodic,
continuously differentiable, third-order accurate, and local (four samples), so a map that wear
rewrites between windows needs no precomputation. Across the strips (``n_y > 1``): linear
between strip centres, constant beyond the outer centres.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit

from railmbs.core.errors import InputError

TWO_PI = 2.0 * math.pi
#: Prefix of the slow-state name of a wheel's radius map (``radius_deviation_m.<wheel>``).
MAP_PREFIX = "radius_deviation_m."


def radius_map_name(wheel: str) -> str:
    """Slow-state name ``radius_deviation_m.<wheel>`` of a wheel's radius map."""
    if not isinstance(wheel, str) or not wheel or "/" in wheel:
        raise InputError(
            f"radius map: field 'wheel' must be a non-empty name without '/', got {wheel!r}"
        )
    return MAP_PREFIX + wheel


def segment_centres_rad(n_phi: int) -> np.ndarray:
    """Angles [rad] of the map samples: ``(k + 1/2) 2π / n_phi``."""
    return (np.arange(int(n_phi)) + 0.5) * (TWO_PI / int(n_phi))


def _check_n(n_phi: int, n_y: int) -> tuple[int, int]:
    for field, value, lo in (("n_phi", n_phi, 1), ("n_y", n_y, 1)):
        if int(value) != value or value < lo:
            raise InputError(
                f"radius map: field '{field}' must be an integer >= {lo}, got {value!r}"
            )
    return int(n_phi), int(n_y)


def round_map(n_phi: int, n_y: int = 1) -> np.ndarray:
    """A round wheel: ``n_phi * n_y`` zeros [m]."""
    n_phi, n_y = _check_n(n_phi, n_y)
    return np.zeros(n_phi * n_y)


def out_of_round_map(
    n_phi: int, order: int, amplitude_m: float, phase_rad: float = 0.0, n_y: int = 1
) -> np.ndarray:
    """Initial out-of-roundness ``Δr(φ) = A cos(n φ + ψ)`` [m] at the segment centres.

    Parameters
    ----------
    n_phi : int
        Number of samples around the wheel.
    order : int
        Order ``n`` (waves per revolution), ``0 <= 2 n < n_phi`` (Nyquist).
    amplitude_m : float
        Zero-to-peak amplitude ``A`` [m].
    phase_rad : float
        Phase ``ψ`` [rad].
    n_y : int
        Lateral strips (the same shape on every strip).
    """
    n_phi, n_y = _check_n(n_phi, n_y)
    if int(order) != order or order < 0 or 2 * order >= n_phi:
        raise InputError(
            f"radius map: field 'order' must be an integer in 0..{(n_phi - 1) // 2} for "
            f"n_phi = {n_phi}, got {order!r}"
        )
    for field, value in (("amplitude_m", amplitude_m), ("phase_rad", phase_rad)):
        if not math.isfinite(float(value)):
            raise InputError(f"radius map: field '{field}' must be finite, got {value!r}")
    if abs(amplitude_m) > 0.01:
        raise InputError(
            f"radius map: field 'amplitude_m' must be below 0.01 m (a radius deviation), got "
            f"{amplitude_m!r}"
        )
    shape = float(amplitude_m) * np.cos(int(order) * segment_centres_rad(n_phi) + float(phase_rad))
    return np.repeat(shape, n_y)


def add_radius_map(
    vehicle,
    wheel: str,
    n_phi: int = 360,
    order: int = 0,
    amplitude_m: float = 0.0,
    phase_rad: float = 0.0,
    n_y: int = 1,
) -> str:
    """Declare wheel ``wheel``'s radius map as a slow state of ``vehicle``; return its name.

    Round (``amplitude_m = 0``) or with an initial out-of-roundness ``A cos(n φ + ψ)``.
    """
    name = radius_map_name(wheel)
    if name in vehicle.slow_states:
        raise InputError(f"radius map: slow state '{name}' exists already")
    vehicle.add_slow_state(name, out_of_round_map(n_phi, order, amplitude_m, phase_rad, n_y))
    return name


# ------------------------------------------------------------------------------ compiled


@njit(cache=True, inline="always")
def _catmull_rom(slow, off, n_phi, n_y, s, phi):
    """Value and d/dφ of strip ``s`` at ``φ`` (periodic Catmull-Rom Hermite)."""
    u = (phi % TWO_PI) * (n_phi / TWO_PI) - 0.5
    k0 = int(math.floor(u))
    t = u - k0
    km = (k0 - 1) % n_phi
    k1 = (k0 + 1) % n_phi
    k2 = (k0 + 2) % n_phi
    k0 = k0 % n_phi
    pm = slow[off + km * n_y + s]
    p0 = slow[off + k0 * n_y + s]
    p1 = slow[off + k1 * n_y + s]
    p2 = slow[off + k2 * n_y + s]
    m0 = 0.5 * (p1 - pm)
    m1 = 0.5 * (p2 - p0)
    t2 = t * t
    t3 = t2 * t
    val = (
        (2.0 * t3 - 3.0 * t2 + 1.0) * p0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * p1
        + (t3 - t2) * m1
    )
    der = (
        (6.0 * t2 - 6.0 * t) * p0
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) * p1
        + (3.0 * t2 - 2.0 * t) * m1
    )
    return val, der * (n_phi / TWO_PI)


@njit(cache=True)
def radius_deviation_nb(slow, off, n_phi, n_y, y0_m, dy_m, phi_rad, y_wheel_m):
    """Radius deviation Δr [m] and dΔr/dφ [m/rad] at angle ``phi_rad`` and lateral position
    ``y_wheel_m`` (wheel-profile frame) from the map at ``slow[off:off + n_phi * n_y]``.

    ``off < 0`` (no map) gives ``(0, 0)``. Strips are interpolated linearly between their
    centres ``y0_m + (s + 1/2) dy_m`` and held constant beyond the outer ones.
    """
    if off < 0 or n_phi < 1:
        return 0.0, 0.0
    if n_y <= 1:
        return _catmull_rom(slow, off, n_phi, 1, 0, phi_rad)
    v = (y_wheel_m - y0_m) / dy_m - 0.5
    if v <= 0.0:
        return _catmull_rom(slow, off, n_phi, n_y, 0, phi_rad)
    if v >= n_y - 1:
        return _catmull_rom(slow, off, n_phi, n_y, n_y - 1, phi_rad)
    s0 = int(math.floor(v))
    w = v - s0
    a0, d0 = _catmull_rom(slow, off, n_phi, n_y, s0, phi_rad)
    a1, d1 = _catmull_rom(slow, off, n_phi, n_y, s0 + 1, phi_rad)
    return (1.0 - w) * a0 + w * a1, (1.0 - w) * d0 + w * d1


def radius_deviation(
    samples_m: Sequence[float] | np.ndarray,
    phi_rad,
    y_wheel_m: float = 0.0,
    n_y: int = 1,
    y0_m: float = -0.01,
    dy_m: float = 0.02,
):
    """Interpolated Δr [m] (and dΔr/dφ [m/rad]) of a map at angles ``phi_rad`` (Python API).

    Returns ``(dr_m, ddr_dphi_m)`` arrays shaped like ``phi_rad``.
    """
    arr = np.ascontiguousarray(samples_m, dtype=float).reshape(-1)
    if arr.size == 0 or arr.size % int(n_y):
        raise InputError(
            f"radius map: field 'samples_m' must have n_phi * n_y entries (n_y = {n_y}), got "
            f"{arr.size}"
        )
    if not np.all(np.isfinite(arr)):
        raise InputError("radius map: field 'samples_m' must be finite")
    n_phi = arr.size // int(n_y)
    phis = np.asarray(phi_rad, dtype=float)
    flat = phis.reshape(-1)
    dr = np.empty(flat.size)
    dd = np.empty(flat.size)
    for i, p in enumerate(flat):
        dr[i], dd[i] = radius_deviation_nb(
            arr, 0, n_phi, int(n_y), float(y0_m), float(dy_m), float(p), float(y_wheel_m)
        )
    return dr.reshape(phis.shape), dd.reshape(phis.shape)


__all__ = [
    "MAP_PREFIX",
    "add_radius_map",
    "out_of_round_map",
    "radius_deviation",
    "radius_deviation_nb",
    "radius_map_name",
    "round_map",
    "segment_centres_rad",
]
