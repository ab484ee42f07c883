"""One FASTSIM strip: the second-order march along x used by ``fastsim.fastsim_core``.

See the discretisation notes in :mod:`railmbs.plugins.contact_kalker.fastsim` and
docs/contact.md.

Kalker's simplified theory (Kalker 1982): stick cells carry the exact traction of the linear
rigid-slip increment; slip cells follow the traction bound with the traction direction relaxing
towards ``-q`` (rigid slip over flexibility) as in the continuous limit of Kalker's projection.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: LLVM floating-point flags of the FASTSIM kernels: fused multiply-add, reciprocals,
#: reassociation, no signed zeros -- but NaN and infinity keep their IEEE semantics (no
#: "nnan"/"ninf"), so the input guards stay valid. About 15 % faster; the accuracy study is
#: unchanged in its reported digits.
FASTMATH = {"contract", "arcp", "reassoc", "nsz"}

#: Field layout of the optional per-node output ``field[j, k, :]``
FIELD_X, FIELD_Y, FIELD_PX, FIELD_PY, FIELD_VX, FIELD_VY, FIELD_SLIP = range(7)
N_FIELD = 7


@njit(cache=True, error_model="numpy", inline="always")
def relaxed_direction(
    n0: float, d0: float, ek: float, tl: float, t1x: float, t1y: float
) -> tuple[float, float]:
    """Traction direction at the end of a slip step: the target t1 rotated by the remaining
    offset, whose half-angle tangent is (n0/d0) exp(-kh) combined with the lag tan ``tl``
    (n0 = t0 x e, d0 = 1 + t0 . e at the start; see :func:`_slip_step`)."""
    nn = n0 * ek - tl * d0
    dd = d0 + n0 * ek * tl
    r2 = nn * nn + dd * dd
    if r2 > 0.0:
        ir = 1.0 / r2
        c1 = (dd * dd - nn * nn) * ir
        s1 = 2.0 * nn * dd * ir
    else:
        c1 = 1.0
        s1 = 0.0
    return t1x * c1 - t1y * s1, t1x * s1 + t1y * c1


@njit(cache=True, error_model="numpy", inline="always")
def lag_tan(cr: float, dt: float, fac: float) -> float:
    """``tan(fac * atan2(cr, dt))`` for ``dt = 1 + cos(dpsi) >= 0``, ``cr = sin(dpsi)``: the
    tangent of the lag ``fac dpsi / 2`` of a slip step (see :func:`_slip_step`). Small turns
    (``dt > 1.6``) use ``fac tan(dpsi / 2)``; otherwise one-argument ``atan`` (``dt > 0``), which
    costs a fraction of ``atan2``."""
    if dt > 1.6:
        return cr / dt * fac
    if dt > 0.0:
        return math.tan(math.atan(cr / dt) * fac)
    return math.tan(math.copysign(0.5 * math.pi, cr) * fac)


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def _bound(x: float, c2: float, inv_a2: float, gmax: float, elliptic: bool) -> float:
    """Traction bound mu p_n at x on a strip with (a_j/a)^2 = c2 (parabolic or elliptic)."""
    u = c2 - x * x * inv_a2
    if u <= 0.0:
        return 0.0
    return gmax * (math.sqrt(u) if elliptic else u)


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def _slip_step(
    cx: float,
    cy: float,
    cabs: float,
    ex: float,
    ey: float,
    t0x: float,
    t0y: float,
    q0n: float,
    valid: bool,
    xc: float,
    xn: float,
    gn: float,
    y: float,
    qx: float,
    qy0: float,
    qs: float,
    gmax: float,
    aj: float,
    c2: float,
    inv_a2: float,
    elliptic: bool,
    a_m: float,
) -> tuple[float, float, float, float, float, bool, float, float, float, float]:
    """One slipping step from traction (cx, cy) at xc (direction e, relaxation target t0 and
    |q| there, ``valid`` if those are set) to xn, where the bound is gn.

    The traction magnitude follows the bound; its direction relaxes towards -q according to
    ``g de/ds = -(q - (q.e) e)``, the continuous limit of Kalker's projection, solved in
    closed form over the step: the offset from the target decays like
    ``tan(delta/2) ~ exp(-kh)``, ``kh = |q| ds / g`` (q and g at mid-step), and the target's own
    turn ``dpsi`` adds the lag ``-dpsi (1 - exp(-kh)) / kh``. Returns the new direction, the
    target and |q| at xn, the validity flag and the step's integrals of px, py, x py - y px
    (trapezoid plus the bound's curvature term) and of the slip work.
    """
    ls = xc - xn
    dqx = qx * ls
    dqy = (qy0 + qs * (0.5 * (xc + xn))) * ls
    tx = cx - dqx
    ty = cy - dqy
    q1y = qy0 + qs * xn
    q1n = math.sqrt(qx * qx + q1y * q1y)
    gm = 0.5 * (cabs + gn)
    if valid and qs == 0.0 and abs(t0x * ey - t0y * ex) < 1e-12:
        # no spin and already aligned with the (fixed) target: stays aligned
        e1x = t0x
        e1y = t0y
        t1x = t0x
        t1y = t0y
        ok = True
    elif cabs > 0.0 and q0n > 0.0 and q1n > 0.0 and gm > 0.0:
        iq = 1.0 / q1n
        t1x = -qx * iq
        t1y = -q1y * iq
        qmn = math.sqrt(dqx * dqx + dqy * dqy)
        kh = qmn / gm
        ek = math.exp(-kh) if kh < 40.0 else 0.0
        n0 = t0x * ey - t0y * ex
        d0 = 1.0 + t0x * ex + t0y * ey
        cr = t0x * t1y - t0y * t1x
        dt = 1.0 + t0x * t1x + t0y * t1y
        fac = (1.0 - ek) / kh if kh > 1e-8 else 1.0 - 0.5 * kh
        tl = lag_tan(cr, dt, fac)
        e1x, e1y = relaxed_direction(n0, d0, ek, tl, t1x, t1y)
        ok = True
    else:  # Kalker's projection
        tn = math.sqrt(tx * tx + ty * ty)
        if tn > 0.0:
            e1x = tx / tn
            e1y = ty / tn
        else:
            e1x = 0.0
            e1y = 0.0
        ex = e1x
        ey = e1y
        t1x = e1x
        t1y = e1y
        ok = False
    nxp = gn * e1x
    nyp = gn * e1y
    w1 = 0.5 * ls
    dfx = w1 * (cx + nxp)
    dfy = w1 * (cy + nyp)
    dmz = w1 * (xc * cy - y * cx + xn * nyp - y * nxp)
    emx = 0.5 * (ex + e1x)
    emy = 0.5 * (ey + e1y)
    if not elliptic:
        # curvature term of the parabolic bound: p'' = g'' e, g'' = -2 gmax / a^2
        cs = ls * ls * ls / 12.0 * (-2.0 * gmax * inv_a2)
        dfx -= cs * emx
        dfy -= cs * emy
        dmz -= cs * (0.5 * (xc + xn) * emy - y * emx)
        if ls > 0.0:
            dmz -= ls * ls / 6.0 * (cy - nyp)
    elif ls > 0.0:
        # elliptic bound: exact integral of g = gmax sqrt(a_j^2 - x^2)/a over the step minus
        # its trapezoid, applied along the mid direction
        gex = gmax / a_m * (_sqrt_area(xc, aj) - _sqrt_area(xn, aj))
        cs = gex - 0.5 * ls * (_bound(xc, c2, inv_a2, gmax, True) + gn)
        dfx += cs * emx
        dfy += cs * emy
        dmz += cs * (0.5 * (xc + xn) * emy - y * emx)
    # slip displacement over the step: the excess of the trial traction along the new
    # direction (Kalker's p_trial - p, without its small tangential part)
    exs = tx * e1x + ty * e1y - gn
    dpw = exs * 0.5 * (cabs + gn) if exs > 0.0 else 0.0
    return e1x, e1y, t1x, t1y, q1n, ok, dfx, dfy, dmz, dpw


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def _strip(
    y: float,
    c: float,
    a_m: float,
    nx: int,
    qx0: float,
    qy0: float,
    qs: float,
    gmax: float,
    inv_a2: float,
    elliptic: bool,
    field: np.ndarray,
    store: int,
) -> tuple[float, float, float, float, float]:
    """March one strip at lateral position y with half-length a_j = c a from x = a_j to -a_j.

    Slip cells whose relaxation target turns little take the closed-form step of
    :func:`_slip_step` inline; the decay factor and the lag are computed only for those.

    Returns the x-integrals of px, py, x py - y px [Pa m, Pa m^2], the slip work sum and the
    slip length [m]. Writes the nodes into ``field[store]`` when ``store >= 0``.
    """
    aj = a_m * c
    h = 2.0 * aj / nx
    c2 = c * c
    qx = qx0 - qs * y  # constant along the strip
    px = 0.0
    py = 0.0
    fprev = -1.0  # squared stick margin |p|^2 - g^2 at the previous node (< 0 stick, 0 slip)
    sfx = 0.0
    sfy = 0.0
    smz = 0.0
    spw = 0.0
    ssl = 0.0
    if store >= 0:
        field[store, 0, FIELD_X] = aj
        field[store, 0, FIELD_Y] = y
        for f in range(2, N_FIELD):
            field[store, 0, f] = 0.0
    xk = aj
    carried = False  # slip state (direction, target) carried over from the previous cell
    pabs = 0.0
    ex = ey = t0x = t0y = q0n = 0.0
    scor = 0.0  # stick cells: sums of h^3/12 and x_mid h^3/12 for the curvature terms
    sxm = 0.0
    # nodes: uniform in x (parabolic bound); x = a_j cos(pi k / nx) for the elliptic bound,
    # whose square-root edges need nodes clustered there
    dpk = math.pi / nx
    fast = not elliptic
    for k in range(1, nx + 1):
        if elliptic:
            xn = aj * math.cos(k * dpk)
            h = xk - xn
        else:
            xn = aj - k * h
        xm = xn + 0.5 * h
        dqx = qx * h  # exact integral of the (linear) rigid slip over the cell
        dqy = (qy0 + qs * xm) * h
        tx = px - dqx
        ty = py - dqy
        tn2 = tx * tx + ty * ty
        u = c2 - xn * xn * inv_a2
        if u < 0.0:
            u = 0.0
        gn = gmax * (math.sqrt(u) if elliptic else u)
        if tn2 <= gn * gn:
            # ---------------- stick at the new node: trapezoid (+ exact curvature term later)
            if fprev >= 0.0:  # slip -> stick: half a cell in slip
                ssl += 0.5 * h
            sfx += 0.5 * h * (px + tx)
            sfy += 0.5 * h * (py + ty)
            smz += 0.5 * h * (xk * py - y * px + xn * ty - y * tx)
            cor = h * h * h / 12.0
            scor += cor
            sxm += xm * cor
            carried = False
            fprev = tn2 - gn * gn
            if store >= 0:
                field[store, k, FIELD_VX] = 0.0
                field[store, k, FIELD_VY] = 0.0
            px = tx
            py = ty
        else:
            go = False
            if fast and carried and fprev >= 0.0:
                # slip -> slip: relaxation target -q/|q| at the new node and its turn
                if qs == 0.0:  # constant along the strip: the carried target
                    t1x = t0x
                    t1y = t0y
                    dt = 2.0
                    go = t0x != 0.0 or t0y != 0.0
                    qnk = 0.0
                else:
                    qyk = qy0 + qs * xn
                    qnk = math.sqrt(qx * qx + qyk * qyk)
                if qnk > 0.0:
                    iq = 1.0 / qnk
                    t1x = -qx * iq
                    t1y = -qyk * iq
                    dt = 1.0 + t0x * t1x + t0y * t1y
                    go = dt >= 1.75
            if go:
                # ---------------- slip -> slip, a turn of the target below ~41 degrees: the
                # closed-form step of _slip_step with q and g at mid-cell
                qmy = qy0 + qs * xm
                gm = 0.5 * (pabs + gn)
                kh = math.sqrt(qx * qx + qmy * qmy) * h / gm if gm > 0.0 else 40.0
                ek = math.exp(-kh) if kh < 40.0 else 0.0
                if qs == 0.0:
                    tl = 0.0  # the target does not turn
                elif kh > 1e-8:  # dt > 1.6: tan(lag/2) = tan(dpsi/2) (1 - exp(-kh)) / kh
                    tl = (t0x * t1y - t0y * t1x) * (1.0 - ek) / (dt * kh)
                else:
                    tl = (t0x * t1y - t0y * t1x) / dt * (1.0 - 0.5 * kh)
                n0 = t0x * ey - t0y * ex
                d0 = 1.0 + t0x * ex + t0y * ey
                e1x, e1y = relaxed_direction(n0, d0, ek, tl, t1x, t1y)
                nxp = gn * e1x
                nyp = gn * e1y
                w1 = 0.5 * h
                sfx += w1 * (px + nxp)
                sfy += w1 * (py + nyp)
                smz += w1 * (xk * py - y * px + xn * nyp - y * nxp)
                emx = 0.5 * (ex + e1x)
                emy = 0.5 * (ey + e1y)
                cs = h * h * h / 12.0 * (-2.0 * gmax * inv_a2)
                sfx -= cs * emx
                sfy -= cs * emy
                smz -= cs * (xm * emy - y * emx) + h * h / 6.0 * (py - nyp)
                exs = tx * e1x + ty * e1y - gn
                if exs > 0.0:
                    spw += exs * 0.5 * (pabs + gn)
                ssl += h
                ex = e1x
                ey = e1y
                t0x = t1x
                t0y = t1y
                pabs = gn
                if store >= 0:
                    field[store, k, FIELD_VX] = (nxp - tx) / h
                    field[store, k, FIELD_VY] = (nyp - ty) / h
                px = nxp
                py = nyp
            else:
                # ---------------- slip at the new node
                if fprev < 0.0:
                    # stick -> slip inside the cell: crossing of |p|^2 = g^2 on the stick line
                    # (linear interpolation of the squared margin, one regula-falsi refinement)
                    f1 = tn2 - gn * gn
                    t = fprev / (fprev - f1)
                    cx = px - t * dqx
                    cy = py - t * dqy
                    xc = xk - t * h
                    gc = _bound(xc, c2, inv_a2, gmax, elliptic)
                    fc = cx * cx + cy * cy - gc * gc
                    if fc < 0.0:
                        t = t + (1.0 - t) * (-fc) / (f1 - fc)
                    else:
                        t = t * fprev / (fprev - fc)
                    cx = px - t * dqx
                    cy = py - t * dqy
                    xc = xk - t * h
                    # stick part [x_c, x_k]: trapezoid + exact curvature term (p_y'' = phi/L3)
                    ls = t * h
                    w0 = 0.5 * ls
                    cs = ls * ls * ls / 12.0
                    xs = 0.5 * (xk + xc)
                    sfx += w0 * (px + cx)
                    sfy += w0 * (py + cy) - cs * qs
                    smz += w0 * (xk * py - y * px + xc * cy - y * cx) - cs * (
                        2.0 * (qy0 + qs * xs) + xs * qs
                    )
                    ssl += (1.0 - t) * h
                else:
                    t = 0.0
                    cx = px
                    cy = py
                    xc = xk
                    ssl += h
                # slip part [x_n, x_c], see _slip_step; sub-steps where the relaxation target
                # -q turns by more than ~40 degrees (next to the spin pole)
                ls = (1.0 - t) * h
                q0y = qy0 + qs * xc
                q0n = math.sqrt(qx * qx + q0y * q0y)
                if t > 0.0 or not carried:
                    if q0n > 0.0:
                        t0x = -qx / q0n
                        t0y = -q0y / q0n
                    cabs = math.sqrt(cx * cx + cy * cy)
                    if cabs > 0.0:
                        ex = cx / cabs
                        ey = cy / cabs
                else:
                    cabs = pabs
                nsub = 1
                if qs != 0.0 and q0n > 0.0:
                    q1y = qy0 + qs * xn
                    q1n = math.sqrt(qx * qx + q1y * q1y)
                    if q1n > 0.0:
                        cturn = -(t0x * qx + t0y * q1y) / q1n
                        if cturn < 0.75:
                            nsub = min(8, 2 + int(4.0 * (0.75 - cturn)))
                xa = xc
                ax = cx
                ay = cy
                aab = cabs
                ok = carried or t > 0.0
                for isub in range(1, nsub + 1):
                    if isub == nsub:  # the last (or only) sub-step ends on the node
                        xb = xn
                        gb = gn
                    else:
                        xb = xc - ls * isub / nsub
                        gb = _bound(xb, c2, inv_a2, gmax, elliptic)
                    e1x, e1y, t1x, t1y, q1n, ok, d1, d2, d3, d4 = _slip_step(
                        ax, ay, aab, ex, ey, t0x, t0y, q0n, ok, xa, xb, gb, y, qx, qy0, qs,
                        gmax, aj, c2, inv_a2, elliptic, a_m,
                    )  # fmt: skip
                    sfx += d1
                    sfy += d2
                    smz += d3
                    spw += d4
                    ax = gb * e1x
                    ay = gb * e1y
                    aab = gb
                    ex = e1x
                    ey = e1y
                    t0x = t1x
                    t0y = t1y
                    q0n = q1n
                    xa = xb
                carried = ok
                nxp = gn * e1x
                nyp = gn * e1y
                ex = e1x
                ey = e1y
                t0x = t1x
                t0y = t1y
                q0n = q1n
                pabs = gn
                fprev = 0.0
                if store >= 0:
                    vfac = 1.0 / h  # scaled by V L in the caller
                    field[store, k, FIELD_VX] = vfac * (nxp - tx)
                    field[store, k, FIELD_VY] = vfac * (nyp - ty)
                px = nxp
                py = nyp
        xk = xn
        if store >= 0:
            field[store, k, FIELD_X] = xn
            field[store, k, FIELD_Y] = y
            field[store, k, FIELD_PX] = px
            field[store, k, FIELD_PY] = py
            field[store, k, FIELD_SLIP] = 1.0 if fprev == 0.0 else 0.0
    # curvature terms of the stick cells (p_y'' = phi/L3, (x p_y)'' = 2 q_y + x phi/L3)
    sfy -= scor * qs
    smz -= 2.0 * (scor * qy0 + qs * sxm) + qs * sxm
    return sfx, sfy, smz, spw, ssl


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def _sqrt_area(x: float, r: float) -> float:
    """Antiderivative of sqrt(r^2 - x^2): (x sqrt(r^2 - x^2) + r^2 asin(x/r)) / 2."""
    u = min(max(x / r, -1.0), 1.0)
    return 0.5 * r * r * (u * math.sqrt(1.0 - u * u) + math.asin(u))
