"""Rigid bodies with six coordinates relative to the track-following reference frame.

Coordinates ``(x, y, z, a1, a2, a3)``: position [m] of the body reference point in the track
frame and three Tait-Bryan angles [rad] (:mod:`railmbs.core.rotations`). Any subset can be
*locked* (held at its initial value: prescribed motion relative to the reference frame, e.g. the
longitudinal coordinate of a wheelset that the reference frame carries at V0). The free
coordinates y and their rates y' are the minimal coordinates of the body; the equations of
motion are the projection of Newton-Euler's equations (Schiehlen, *Multibody System Dynamics:
Roots and Perspectives*, MSD 1 (1997) 149-188; paper eq. 7):

    J^T M6 J y'' + J^T (M6 [0; H' a'] + b) = J^T w          (M(y) y'' + k_c = q_f)

with ``M6 = [[m I, -m R c~], [m c~ R^T, I_O]]`` acting on ``[a_O; alpha_b]``, gyroscopic bias
``b = [m R (w_b x (w_b x c)), w_b x I_O w_b]`` and applied wrench ``w = [F; R^T T_O]`` at the
reference point. The track frame moves at constant speed V0, so it is an inertial frame.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numba import njit

from railmbs.core.interfaces import BodyType
from railmbs.core.linalg import cholesky_solve
from railmbs.core.rotations import kinematics_cs
from railmbs.core.scratch import carray, stack_f8, stack_i8

# int row: offset, n_free, axis_i, axis_j, axis_k, first marker, n markers, free flags (6)
BI_OFF, BI_NF, BI_AX, BI_MK0, BI_NMK, BI_FREE = 0, 1, 2, 5, 6, 7
N_INT = 13
# float row: mass, inertia about the reference point O (9), centre of mass (3), locked values
# (6), then work slots that the kinematics kernel writes and the dynamics kernel of the same
# right-hand-side evaluation reads: R (9), H (9), H' a' (3), omega_b (3)
BF_M, BF_I, BF_C, BF_Q, BF_W = 0, 1, 10, 13, 19
N_FLOAT = 43

COORDINATES = ("x", "y", "z")


@njit(cache=True, inline="always")
def _coords(y, yd, bi, bf, b, q, qd):
    # (row index b instead of row views: a view costs a reference-count update per use)
    off = bi[b, BI_OFF]
    n = 0
    for c in range(6):
        if bi[b, BI_FREE + c] == 1:
            q[c] = y[off + n]
            qd[c] = yd[off + n]
            n += 1
        else:
            q[c] = bf[b, BF_Q + c]
            qd[c] = 0.0


@njit(cache=True)
def rigid_kin(t, y, yd, bi, bf, mk_par, mk_pos, mk_rot, mk_vel, mk_omg):
    """Marker kinematics of all rigid bodies of a group (fills the work slots of ``bf``)."""
    q = carray(stack_f8(6), 6)
    qd = carray(stack_f8(6), 6)
    cs = carray(stack_f8(6), 6)
    R = carray(stack_f8(9), (3, 3))
    H = carray(stack_f8(9), (3, 3))
    hd = carray(stack_f8(3), 3)
    w = carray(stack_f8(33), (11, 3))
    omb = carray(stack_f8(3), 3)
    om = carray(stack_f8(3), 3)
    rs = carray(stack_f8(3), 3)
    ad = carray(stack_f8(3), 3)
    for b in range(bi.shape[0]):
        _coords(y, yd, bi, bf, b, q, qd)
        for r in range(3):
            cs[2 * r] = np.cos(q[3 + r])
            cs[2 * r + 1] = np.sin(q[3 + r])
            ad[r] = qd[3 + r]
        kinematics_cs(bi[b, BI_AX], bi[b, BI_AX + 1], bi[b, BI_AX + 2], cs, ad, R, H, hd, w)
        for r in range(3):
            omb[r] = H[r, 0] * qd[3] + H[r, 1] * qd[4] + H[r, 2] * qd[5]
        for r in range(3):
            om[r] = R[r, 0] * omb[0] + R[r, 1] * omb[1] + R[r, 2] * omb[2]
            for c in range(3):
                bf[b, BF_W + 3 * r + c] = R[r, c]
                bf[b, BF_W + 9 + 3 * r + c] = H[r, c]
            bf[b, BF_W + 18 + r] = hd[r]
            bf[b, BF_W + 21 + r] = omb[r]
        m0 = bi[b, BI_MK0]
        for m in range(m0, m0 + bi[b, BI_NMK]):
            for r in range(3):
                rs[r] = R[r, 0] * mk_par[m, 0] + R[r, 1] * mk_par[m, 1] + R[r, 2] * mk_par[m, 2]
                mk_pos[m, r] = q[r] + rs[r]
                mk_omg[m, r] = om[r]
            if (
                mk_par[m, 3] == 1.0
                and mk_par[m, 7] == 1.0
                and mk_par[m, 11] == 1.0
                and mk_par[m, 4] == 0.0
                and mk_par[m, 5] == 0.0
                and mk_par[m, 6] == 0.0
                and mk_par[m, 8] == 0.0
                and mk_par[m, 9] == 0.0
                and mk_par[m, 10] == 0.0
            ):
                # marker axes exactly parallel to the body axes: R_m = R
                for r in range(3):
                    for c in range(3):
                        mk_rot[m, r, c] = R[r, c]
            else:
                for r in range(3):
                    for c in range(3):
                        mk_rot[m, r, c] = (
                            R[r, 0] * mk_par[m, 3 + c]
                            + R[r, 1] * mk_par[m, 6 + c]
                            + R[r, 2] * mk_par[m, 9 + c]
                        )
            mk_vel[m, 0] = qd[0] + om[1] * rs[2] - om[2] * rs[1]
            mk_vel[m, 1] = qd[1] + om[2] * rs[0] - om[0] * rs[2]
            mk_vel[m, 2] = qd[2] + om[0] * rs[1] - om[1] * rs[0]


@njit(cache=True)
def rigid_dyn(t, y, yd, bi, bf, mk_par, mk_pos, mk_rot, mk_load, ydd):
    """Solve each rigid body's block of M(y) y'' + k_c = q_f for y''.

    Uses the block structure of ``M6`` and ``J = diag(I, H)``: with ``K = -m R c~``,
    ``J^T M6 J = [[m I, K H], [H^T K^T, H^T I_O H]]`` restricted to the free coordinates, solved
    through the Schur complement of the diagonal translational block.
    """
    q = carray(stack_f8(3), 3)
    R = carray(stack_f8(9), (3, 3))
    H = carray(stack_f8(9), (3, 3))
    hd = carray(stack_f8(3), 3)
    omb = carray(stack_f8(3), 3)
    IO = carray(stack_f8(9), (3, 3))
    K = carray(stack_f8(9), (3, 3))
    KH = carray(stack_f8(9), (3, 3))
    IOH = carray(stack_f8(9), (3, 3))
    C3 = carray(stack_f8(9), (3, 3))
    A = carray(stack_f8(36), (6, 6))
    g = carray(stack_f8(6), 6)
    g6 = carray(stack_f8(6), 6)
    rhs6 = carray(stack_f8(6), 6)
    c = carray(stack_f8(3), 3)
    tmp = carray(stack_f8(3), 3)
    Iw = carray(stack_f8(3), 3)
    idx = carray(stack_i8(6), 6)
    for b in range(bi.shape[0]):
        off = bi[b, BI_OFF]
        n = 0
        for cidx in range(3):
            if bi[b, BI_FREE + cidx] == 1:
                q[cidx] = y[off + n]
                n += 1
            else:
                q[cidx] = bf[b, BF_Q + cidx]
        for r in range(3):
            for jj in range(3):
                R[r, jj] = bf[b, BF_W + 3 * r + jj]
                H[r, jj] = bf[b, BF_W + 9 + 3 * r + jj]
            hd[r] = bf[b, BF_W + 18 + r]
            omb[r] = bf[b, BF_W + 21 + r]
        m = bf[b, BF_M]
        c[0] = bf[b, BF_C]
        c[1] = bf[b, BF_C + 1]
        c[2] = bf[b, BF_C + 2]
        for r in range(3):
            for jj in range(3):
                IO[r, jj] = bf[b, BF_I + 3 * r + jj]
        # K = -m R c~
        for r in range(3):
            K[r, 0] = -m * (R[r, 1] * c[2] - R[r, 2] * c[1])
            K[r, 1] = -m * (-R[r, 0] * c[2] + R[r, 2] * c[0])
            K[r, 2] = -m * (R[r, 0] * c[1] - R[r, 1] * c[0])
        # applied wrench at the reference point: force (track frame) and torque
        for r in range(6):
            g[r] = 0.0
        m0 = bi[b, BI_MK0]
        for mk in range(m0, m0 + bi[b, BI_NMK]):
            dx = mk_pos[mk, 0] - q[0]
            dy = mk_pos[mk, 1] - q[1]
            dz = mk_pos[mk, 2] - q[2]
            L0 = mk_load[mk, 0]
            L1 = mk_load[mk, 1]
            L2 = mk_load[mk, 2]
            g[0] += L0
            g[1] += L1
            g[2] += L2
            g[3] += mk_load[mk, 3] + dy * L2 - dz * L1
            g[4] += mk_load[mk, 4] + dz * L0 - dx * L2
            g[5] += mk_load[mk, 5] + dx * L1 - dy * L0
        for r in range(3):
            tmp[r] = R[0, r] * g[3] + R[1, r] * g[4] + R[2, r] * g[5]
        # translational: F - m R (w x (w x c)) - K hd
        wc0 = omb[1] * c[2] - omb[2] * c[1]
        wc1 = omb[2] * c[0] - omb[0] * c[2]
        wc2 = omb[0] * c[1] - omb[1] * c[0]
        ww0 = omb[1] * wc2 - omb[2] * wc1
        ww1 = omb[2] * wc0 - omb[0] * wc2
        ww2 = omb[0] * wc1 - omb[1] * wc0
        for r in range(3):
            g6[r] = (
                g[r]
                - m * (R[r, 0] * ww0 + R[r, 1] * ww1 + R[r, 2] * ww2)
                - (K[r, 0] * hd[0] + K[r, 1] * hd[1] + K[r, 2] * hd[2])
            )
        # rotational (body frame): T - w x I_O w - K^T a... (coupling of the bias) - I_O hd
        for r in range(3):
            Iw[r] = IO[r, 0] * omb[0] + IO[r, 1] * omb[1] + IO[r, 2] * omb[2]
        g6[3] = tmp[0] - (omb[1] * Iw[2] - omb[2] * Iw[1])
        g6[4] = tmp[1] - (omb[2] * Iw[0] - omb[0] * Iw[2])
        g6[5] = tmp[2] - (omb[0] * Iw[1] - omb[1] * Iw[0])
        for r in range(3):
            g6[3 + r] -= IO[r, 0] * hd[0] + IO[r, 1] * hd[1] + IO[r, 2] * hd[2]
        # generalised right-hand side [g_t; H^T g_r] and matrix blocks
        for r in range(3):
            for jj in range(3):
                KH[r, jj] = K[r, 0] * H[0, jj] + K[r, 1] * H[1, jj] + K[r, 2] * H[2, jj]
                IOH[r, jj] = IO[r, 0] * H[0, jj] + IO[r, 1] * H[1, jj] + IO[r, 2] * H[2, jj]
        # rotational block H^T I_O H and generalised rotational force H^T g_r
        for r in range(3):
            for jj in range(3):
                C3[r, jj] = H[0, r] * IOH[0, jj] + H[1, r] * IOH[1, jj] + H[2, r] * IOH[2, jj]
        for r in range(3):
            tmp[r] = H[0, r] * g6[3] + H[1, r] * g6[4] + H[2, r] * g6[5]
        # Schur complement on the diagonal translational block m I:
        # S = C - B^T B / m,  S ar = gr - B^T gt / m,  at = (gt - B ar) / m
        nt = 0
        nr = 0
        for cidx in range(3):
            if bi[b, BI_FREE + cidx] == 1:
                idx[nt] = cidx
                nt += 1
        for cidx in range(3):
            if bi[b, BI_FREE + 3 + cidx] == 1:
                idx[3 + nr] = cidx
                nr += 1
        inv_m = 1.0 / m
        for r in range(nr):
            rr = idx[3 + r]
            acc = tmp[rr]
            for kt in range(nt):
                acc -= KH[idx[kt], rr] * g6[idx[kt]] * inv_m
            rhs6[r] = acc
            for jj in range(nr):
                cj = idx[3 + jj]
                acc2 = C3[rr, cj]
                for kt in range(nt):
                    acc2 -= KH[idx[kt], rr] * KH[idx[kt], cj] * inv_m
                A[r, jj] = acc2
        if nr > 0 and not cholesky_solve(A, rhs6, nr):
            for r in range(nr):
                rhs6[r] = np.nan
        # translational accelerations, then rotational, in coordinate order
        for kt in range(nt):
            ct = idx[kt]
            acc = g6[ct]
            for r in range(nr):
                acc -= KH[ct, idx[3 + r]] * rhs6[r]
            ydd[off + kt] = acc * inv_m
        for r in range(nr):
            ydd[off + nt + r] = rhs6[r]


class RigidBodyType(BodyType):
    """Rigid body with mass, inertia tensor (products included) and an offset centre of mass."""

    name = "rigid"
    kin_kernel = rigid_kin
    dyn_kernel = rigid_dyn
    n_int = N_INT
    n_float = N_FLOAT

    def coordinate_names(self, body: Any) -> list[str]:
        names = list(COORDINATES) + [f"r{a}" for a in body.rotation_sequence]
        return [n for n, f in zip(names, body.free_mask) if f]

    def pack(
        self, body: Any, offset: int, marker_index: Mapping[str, int]
    ) -> tuple[np.ndarray, np.ndarray]:
        from railmbs.core.rotations import parse_sequence

        ax = parse_sequence(body.rotation_sequence, f"body '{body.name}'")
        first = marker_index[body.markers[0].key]
        ints = np.zeros(N_INT, dtype=np.int64)
        ints[BI_OFF] = offset
        ints[BI_NF] = int(sum(body.free_mask))
        ints[BI_AX : BI_AX + 3] = ax
        ints[BI_MK0] = first
        ints[BI_NMK] = len(body.markers)
        ints[BI_FREE : BI_FREE + 6] = [1 if f else 0 for f in body.free_mask]
        fl = np.zeros(N_FLOAT)
        fl[BF_M] = body.mass_kg
        # inertia about the reference point O (parallel-axis theorem; constant, so packed once)
        ic = np.asarray(body.inertia_kg_m2, dtype=float).reshape(3, 3)
        c = np.asarray(body.com_m, dtype=float)
        fl[BF_I : BF_I + 9] = (ic + body.mass_kg * (c @ c * np.eye(3) - np.outer(c, c))).ravel()
        fl[BF_C : BF_C + 3] = body.com_m
        fl[BF_Q : BF_Q + 6] = body.q0
        return ints, fl

    def initial_state(self, body: Any) -> tuple[np.ndarray, np.ndarray]:
        mask = np.asarray(body.free_mask, dtype=bool)
        return np.asarray(body.q0, dtype=float)[mask], np.asarray(body.qd0, dtype=float)[mask]

    def marker_local(self, body: Any, marker: Any) -> np.ndarray:
        row = np.zeros(12)
        row[:3] = marker.position_m
        row[3:] = np.asarray(marker.orientation, dtype=float).ravel()
        return row
