"""Tilt of a rail head's symmetry axis, measured from the profile itself.

A rail profile file may already be drawn in the inclined position (e.g. the Manchester
benchmark's ``.prr``, tilted by about 1:40). Combined with a rail inclination in the
wheel-rail pair this applies the cant twice. :func:`head_tilt_rad` finds the rotation that
makes the upper part of the head mirror-symmetric (least squares over the rotation angle and
the axis position; the head of a rail is symmetric about its axis, EN 13674-1), so such a
combination can be detected and warned about.
"""

from __future__ import annotations

import hashlib

import numpy as np
from scipy.optimize import minimize_scalar

#: Tilts found so far, by a digest of the sampled shape and the depth [rad].
_TILT_BY_SHAPE: dict[tuple[str, float], float] = {}

#: Depth of the head region used [m]: the crown and the gauge corners, above the flanks.
HEAD_DEPTH_M = 0.012


def _asymmetry(y: np.ndarray, z: np.ndarray, theta: float, depth_m: float) -> tuple[float, float]:
    """Least mirror mismatch [m^2] of the head rotated by ``-theta`` and its axis [m]."""
    c, s = np.cos(theta), np.sin(theta)
    yr = c * y + s * z
    zr = -s * y + c * z
    keep = zr > zr.max() - depth_m
    yk, zk = yr[keep], zr[keep]
    order = np.argsort(yk)
    yk, zk = yk[order], zk[order]
    lo, hi = yk[0], yk[-1]
    half = 0.5 * (hi - lo)
    if half <= 0:
        return np.inf, 0.0

    def err(axis: float) -> float:
        w = min(axis - lo, hi - axis)
        if w <= 0.2 * half:
            return np.inf
        sv = np.linspace(0.0, w, 100)
        d = np.interp(axis + sv, yk, zk) - np.interp(axis - sv, yk, zk)
        return float(np.mean(d * d))

    # coarse grid, then a bounded refinement in the best bracket (the mismatch has local
    # minima where the compared window's ends cross features of the head)
    grid = np.linspace(lo + 0.3 * half, hi - 0.3 * half, 41)
    vals = [err(g) for g in grid]
    k = int(np.argmin(vals))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    res = minimize_scalar(err, bounds=(a, b), method="bounded", options={"xatol": 1e-7})
    if res.fun > vals[k]:
        return float(vals[k]), float(grid[k])
    return float(res.fun), float(res.x)


def head_tilt_rad(profile, depth_m: float = HEAD_DEPTH_M) -> float:
    """Tilt [rad] of the head's symmetry axis of a rail ``profile`` (positive: the head is
    rotated like a rail inclined towards negative y, i.e. towards its gauge side); found within
    +-0.065 rad.

    Parameters
    ----------
    profile : SplineProfile
        A rail profile (kind ``"rail"``), heights z(y) [m].
    depth_m : float
        Depth below the crown [m] of the region compared with its mirror image.
    """
    cached = getattr(profile, "_head_tilt_cache", None)
    if cached is not None and cached[0] == depth_m:
        return cached[1]
    y, z = profile.sample(801)
    key = (hashlib.sha1(y.tobytes() + z.tobytes()).hexdigest(), float(depth_m))
    if key in _TILT_BY_SHAPE:  # the same rail shape from another profile object
        profile._head_tilt_cache = (depth_m, _TILT_BY_SHAPE[key])
        return _TILT_BY_SHAPE[key]
    # tilts of practice are 0 ... 1:20 (0.05 rad); beyond +-0.065 rad other (flank) symmetries
    # appear
    grid = np.linspace(-0.065, 0.065, 27)
    errs = [_asymmetry(y, z, t, depth_m)[0] for t in grid]
    k = int(np.argmin(errs))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    res = minimize_scalar(
        lambda t: _asymmetry(y, z, t, depth_m)[0],
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-5},
    )
    _TILT_BY_SHAPE[key] = float(res.x)
    try:
        profile._head_tilt_cache = (depth_m, float(res.x))
    except AttributeError:  # a profile class with slots: no cache
        pass
    return float(res.x)
