"""Orientation coordinates: three successive rotations about body axes (Tait-Bryan angles).

``R = R_i(a1) R_j(a2) R_k(a3)`` for a sequence ``(i, j, k)`` of distinct axes (0 = x, 1 = y,
2 = z). The body-frame angular velocity is ``omega_b = H(a) a_dot``; ``H`` is singular only when
the middle angle ``a2 = +-pi/2``. The last angle ``a3`` may grow without bound (a wheelset's
spin about its axle): no term depends on it except through sines and cosines, so thousands of
revolutions cause neither a singularity nor a drift of orthogonality. The default sequence for a
wheelset spinning about its axle y is ``"zxy"`` (yaw, roll, spin), as in the rail-vehicle codes
(Schiehlen & Eberhard, *Technische Dynamik*, 2014, ch. 2; Wittenburg, *Dynamics of Multibody
Systems*, 2008, §2.3).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railmbs.core.errors import InputError

AXES = {"x": 0, "y": 1, "z": 2}


def parse_sequence(seq: str, where: str = "body") -> tuple[int, int, int]:
    """``"zxy"`` -> ``(2, 0, 1)`` with validation (Tait-Bryan: three distinct axes)."""
    s = str(seq).lower()
    if len(s) != 3 or any(c not in AXES for c in s) or len(set(s)) != 3:
        raise InputError(
            f"{where}: field 'rotation_sequence' must be three distinct axes out of x, y, z "
            f"(e.g. 'zxy'), got {seq!r}"
        )
    return AXES[s[0]], AXES[s[1]], AXES[s[2]]


@njit(cache=True, inline="always")
def axis_rotation_cs(axis, c, s, out):
    """Elementary rotation about ``axis`` from its cosine ``c`` and sine ``s``."""
    for i in range(3):
        for j in range(3):
            out[i, j] = 0.0
    a = axis
    b = (axis + 1) % 3
    d = (axis + 2) % 3
    out[a, a] = 1.0
    out[b, b] = c
    out[d, d] = c
    out[b, d] = -s
    out[d, b] = s


@njit(cache=True, inline="always")
def rot_t_vec_cs(axis, c, s, v, out):
    """out = R_axis^T v from cosine and sine of the angle."""
    a = axis
    b = (axis + 1) % 3
    d = (axis + 2) % 3
    va = v[a]
    vb = v[b]
    vd = v[d]
    out[a] = va
    out[b] = c * vb + s * vd
    out[d] = -s * vb + c * vd


@njit(cache=True, inline="always")
def kinematics_cs(i, j, k, cs, ad, R, H, hdot_ad, w):
    """R, H and H_dot a_dot from cos/sin of the three angles ``cs = [c1, s1, c2, s2, c3, s3]``.

    ``omega_b = H a_dot`` with the columns ``c1 = R_k(a3)^T R_j(a2)^T e_i``,
    ``c2 = R_k(a3)^T e_j``, ``c3 = e_k`` and their rates ``dc2/dt = -a3_dot e_k x c2``,
    ``dc1/dt = -a3_dot e_k x c1 + R_k^T(-a2_dot e_j x R_j^T e_i)``; six trigonometric
    evaluations in all (done by the caller). ``w`` is an (11, 3) scratch array.
    """
    w1 = w[0:3]
    w2 = w[3:6]
    # R = R_i R_j R_k
    axis_rotation_cs(i, cs[0], cs[1], R)
    axis_rotation_cs(j, cs[2], cs[3], w1)
    for r in range(3):
        for c in range(3):
            w2[r, c] = R[r, 0] * w1[0, c] + R[r, 1] * w1[1, c] + R[r, 2] * w1[2, c]
    axis_rotation_cs(k, cs[4], cs[5], w1)
    for r in range(3):
        for c in range(3):
            R[r, c] = w2[r, 0] * w1[0, c] + w2[r, 1] * w1[1, c] + w2[r, 2] * w1[2, c]
    e = w[6]
    t1 = w[7]
    c1 = w[8]
    c2 = w[9]
    v = w[10]
    e[0] = 0.0
    e[1] = 0.0
    e[2] = 0.0
    e[i] = 1.0
    rot_t_vec_cs(j, cs[2], cs[3], e, t1)  # R_j^T e_i
    rot_t_vec_cs(k, cs[4], cs[5], t1, c1)
    e[i] = 0.0
    e[j] = 1.0
    rot_t_vec_cs(k, cs[4], cs[5], e, c2)
    for r in range(3):
        H[r, 0] = c1[r]
        H[r, 1] = c2[r]
        H[r, 2] = 0.0
    H[k, 2] = 1.0
    # v = e_j x t1
    jj1 = (j + 1) % 3
    jj2 = (j + 2) % 3
    e[j] = 0.0
    e[jj1] = -t1[jj2]
    e[jj2] = t1[jj1]
    rot_t_vec_cs(k, cs[4], cs[5], e, v)  # R_k^T (e_j x R_j^T e_i)
    k1 = (k + 1) % 3
    k2 = (k + 2) % 3
    for r in range(3):
        hdot_ad[r] = -ad[1] * v[r] * ad[0]
    # -a3_dot e_k x (c1 a1_dot + c2 a2_dot)
    s1 = c1[k1] * ad[0] + c2[k1] * ad[1]
    s2 = c1[k2] * ad[0] + c2[k2] * ad[1]
    hdot_ad[k1] += ad[2] * s2
    hdot_ad[k2] += -ad[2] * s1


def rotation_matrix_py(seq: str, angles) -> np.ndarray:
    """Python convenience: rotation matrix for a sequence string and three angles [rad]."""
    i, j, k = parse_sequence(seq)
    a = np.asarray(angles, dtype=float)
    cs = np.array(
        [np.cos(a[0]), np.sin(a[0]), np.cos(a[1]), np.sin(a[1]), np.cos(a[2]), np.sin(a[2])]
    )
    out = np.empty((3, 3))
    kinematics_cs(i, j, k, cs, np.zeros(3), out, np.empty((3, 3)), np.empty(3), np.empty((11, 3)))
    return out


def angles_from_matrix(seq: str, R: np.ndarray) -> np.ndarray:
    """Angles [rad] of the sequence reproducing ``R`` (middle angle in (-pi/2, pi/2))."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(np.asarray(R, dtype=float)).as_euler(seq.upper())
