"""Build-time generation of the compiled step functions for a set of element types.

The right-hand side, the observers and the integrators (RK4, Dormand-Prince 5(4), the
linearly implicit Rosenbrock ROS2 for stiff systems) are emitted
as Python source that calls the module-level ``@njit`` kernels of the body, force-element and
observer types present in a model, written to a cache directory keyed by a hash of the source,
imported and compiled with ``cache=True``. A model with the same set of types reuses the
compiled code in every later process (no closures over compiled functions; numba issues #2065,
#6264). Nothing in a time step calls back into Python.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

_TEMPLATE_INTEGRATORS = '''
@njit(cache=True)
def _clipped_step(t, h, t0, t1, out_dt, kout):
    """Step from t [s] of size h clipped to land on the next output time t0 + kout * out_dt
    and on t1: (step, target time, clipped?, target is an output time?)."""
    target = t1
    is_out = False
    if out_dt > 0.0:
        tk = t0 + kout * out_dt
        if tk <= t1 * (1.0 + 1e-14):
            target = min(tk, t1)
            is_out = True
    hs = h
    last = False
    if t + hs >= target - 1e-12 * abs(target):
        hs = target - t
        last = True
    return hs, target, last, is_out


@njit(cache=True)
def _new_step_size(hs, h, err, clipped, expo):
    """Next step size after an accepted step hs with scaled error err <= 1 (safety 0.9, growth
    in [0.2, 5], exponent 1/(q+1) for an error estimate of order q); a step clipped to an output
    time or window end keeps the controller's size h."""
    fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err**-expo))
    hnew = hs * fac
    if clipped:
        hnew = max(h, hnew)
    return hnew


@njit(cache=True)
def _store_output(t, x, out_t, out_x, nout):
    """Write (t, x) as output row nout if there is room; returns the new row count."""
    if nout < out_t.shape[0]:
        out_t[nout] = t
        for i in range(x.shape[0]):
            out_x[nout, i] = x[i]
        nout += 1
    return nout


@njit(cache=True)
def _reset_memory(aux, memr):
    """Zero the kernels' working memory (ForceElementType.n_memory): no warm start from calls
    before this integration or evaluation."""
    for r in range(memr.shape[0]):
        for i in range(memr[r, 0], memr[r, 0] + memr[r, 1]):
            aux[i] = 0.0


@njit(cache=True)
def _finite(x):
    for i in range(x.shape[0]):
        v = x[i]
        if not (v == v) or v == np.inf or v == -np.inf:
            return False
    return True


@njit(cache=True)
def run_rk4(t0, dt, nsteps, x, out_every, out_t, out_x, obs, {ARGS}):
    """Classical RK4 with fixed step dt [s]. Returns (status, steps done, outputs written).

    Also the one compiled entry point for Python's single calls (``evaluate``, ``observe``
    below), so that the right-hand side, inlined here, is compiled once and not again in a
    driver of its own: ``nsteps == -1`` evaluates x' = f(t0, x) into ``out_x[0]``,
    ``nsteps == -2`` runs the observers once into ``obs``.
    """
    if nsteps == -2:
        observe(t0, dt, x, aux, slow, obs, {OARGS})
        return 0, 0, 0
    _reset_memory(aux, memr)
    if nsteps == -1:
        rhs(t0, x, out_x[0], {ARGS})
        return 0, 0, 0
    n2 = x.shape[0]
    k1 = np.empty(n2)
    k2 = np.empty(n2)
    k3 = np.empty(n2)
    k4 = np.empty(n2)
    xt = np.empty(n2)
    nout = 0
    t = t0
    for s in range(nsteps):
        if out_every > 0 and s % out_every == 0 and nout < out_t.shape[0]:
            out_t[nout] = t
            for i in range(n2):
                out_x[nout, i] = x[i]
            nout += 1
        rhs(t, x, k1, {ARGS})
        observe(t, dt, x, aux, slow, obs, {OARGS})
        for i in range(n2):
            xt[i] = x[i] + 0.5 * dt * k1[i]
        rhs(t + 0.5 * dt, xt, k2, {ARGS})
        for i in range(n2):
            xt[i] = x[i] + 0.5 * dt * k2[i]
        rhs(t + 0.5 * dt, xt, k3, {ARGS})
        for i in range(n2):
            xt[i] = x[i] + dt * k3[i]
        rhs(t + dt, xt, k4, {ARGS})
        for i in range(n2):
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        t = t0 + (s + 1) * dt
        if not _finite(x):
            return 1, s + 1, nout
    if out_every > 0 and nsteps % out_every == 0 and nout < out_t.shape[0]:
        out_t[nout] = t
        for i in range(n2):
            out_x[nout, i] = x[i]
        nout += 1
    return 0, nsteps, nout


@njit(cache=True)
def run_dopri5(t0, t1, h0, rtol, atol, hmin, max_steps, x, out_dt, out_t, out_x, obs, {ARGS}):
    """Dormand-Prince 5(4) with error control (Hairer, Norsett & Wanner, Solving ODEs I, 1993,
    II.4-5), FSAL, steps clipped to land on the output grid t0 + k*out_dt and on t1.
    Returns (status, accepted steps, outputs written, next step size, time reached, rejected)."""
    _reset_memory(aux, memr)
    c2 = 1.0 / 5.0
    c3 = 3.0 / 10.0
    c4 = 4.0 / 5.0
    c5 = 8.0 / 9.0
    a21 = 1.0 / 5.0
    a31 = 3.0 / 40.0
    a32 = 9.0 / 40.0
    a41 = 44.0 / 45.0
    a42 = -56.0 / 15.0
    a43 = 32.0 / 9.0
    a51 = 19372.0 / 6561.0
    a52 = -25360.0 / 2187.0
    a53 = 64448.0 / 6561.0
    a54 = -212.0 / 729.0
    a61 = 9017.0 / 3168.0
    a62 = -355.0 / 33.0
    a63 = 46732.0 / 5247.0
    a64 = 49.0 / 176.0
    a65 = -5103.0 / 18656.0
    a71 = 35.0 / 384.0
    a73 = 500.0 / 1113.0
    a74 = 125.0 / 192.0
    a75 = -2187.0 / 6784.0
    a76 = 11.0 / 84.0
    e1 = 71.0 / 57600.0
    e3 = -71.0 / 16695.0
    e4 = 71.0 / 1920.0
    e5 = -17253.0 / 339200.0
    e6 = 22.0 / 525.0
    e7 = -1.0 / 40.0
    n2 = x.shape[0]
    k1 = np.empty(n2)
    k2 = np.empty(n2)
    k3 = np.empty(n2)
    k4 = np.empty(n2)
    k5 = np.empty(n2)
    k6 = np.empty(n2)
    k7 = np.empty(n2)
    xt = np.empty(n2)
    xn = np.empty(n2)
    aux0 = np.empty(aux.shape[0])
    t = t0
    h = h0
    nacc = 0
    nrej = 0
    nout = 0
    kout = 0
    if out_dt > 0.0:
        nout = _store_output(t, x, out_t, out_x, 0)
        kout = 1
    rhs(t, x, k1, {ARGS})
    for i in range(aux.shape[0]):
        aux0[i] = aux[i]
    while t < t1:
        if nacc + nrej >= max_steps:
            return 3, nacc, nout, h, t, nrej
        hs, target, last, is_out = _clipped_step(t, h, t0, t1, out_dt, kout)
        if hs < hmin:
            return 2, nacc, nout, h, t, nrej
        for i in range(n2):
            xt[i] = x[i] + hs * a21 * k1[i]
        rhs(t + c2 * hs, xt, k2, {ARGS})
        for i in range(n2):
            xt[i] = x[i] + hs * (a31 * k1[i] + a32 * k2[i])
        rhs(t + c3 * hs, xt, k3, {ARGS})
        for i in range(n2):
            xt[i] = x[i] + hs * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i])
        rhs(t + c4 * hs, xt, k4, {ARGS})
        for i in range(n2):
            xt[i] = x[i] + hs * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i])
        rhs(t + c5 * hs, xt, k5, {ARGS})
        for i in range(n2):
            xt[i] = x[i] + hs * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i])
        rhs(t + hs, xt, k6, {ARGS})
        for i in range(n2):
            xn[i] = x[i] + hs * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i])
        rhs(t + hs, xn, k7, {ARGS})
        err = 0.0
        for i in range(n2):
            sc = atol + rtol * max(abs(x[i]), abs(xn[i]))
            ei = hs * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]) / sc
            err += ei * ei
        err = (err / n2) ** 0.5
        if not (err == err):
            err = 1e10
        if err <= 1.0:
            observe(t, hs, x, aux0, slow, obs, {OARGS})
            for i in range(n2):
                x[i] = xn[i]
                k1[i] = k7[i]
            for i in range(aux.shape[0]):
                aux0[i] = aux[i]
            if last:
                t = target
            else:
                t = t + hs
            nacc += 1
            if not _finite(x):
                return 1, nacc, nout, h, t, nrej
            h = _new_step_size(hs, h, err, last, 0.2)
            if last and is_out:
                nout = _store_output(t, x, out_t, out_x, nout)
                kout += 1
        else:
            nrej += 1
            h = hs * max(0.2, 0.9 * err ** -0.2)  # rejected: shrink
    return 0, nacc, nout, h, t, nrej


@njit(cache=True)
def run_ros2(t0, t1, h0, rtol, atol, hmin, max_steps, x, out_dt, out_t, out_x, obs, {ARGS}):
    """Linearly implicit Rosenbrock method ROS2 for stiff systems (Verwer, Spee, Blom &
    Hundsdorfer, SIAM J. Sci. Comput. 20 (1999) 1456-1480): second order, L-stable,
    gamma = 1 + 1/sqrt(2); the time is treated as a state (non-autonomous form, Hairer &
    Wanner, Solving ODEs II, 1996, IV.7). The Jacobian is formed by forward differences once
    per step (n + 1 right-hand sides) and W = I - gamma h J is inverted once per step; the
    embedded first-order solution x + h k1 controls the step. Steps are clipped to the output
    grid and to t1 like run_dopri5. Returns (status, accepted steps, outputs written, next step
    size, time reached, rejected)."""
    _reset_memory(aux, memr)
    gam = 1.0 + 1.0 / np.sqrt(2.0)
    n2 = x.shape[0]
    f0 = np.empty(n2)
    f1 = np.empty(n2)
    ft = np.empty(n2)
    k1 = np.empty(n2)
    k2 = np.empty(n2)
    xt = np.empty(n2)
    xn = np.empty(n2)
    jac = np.empty((n2, n2))
    wmat = np.empty((n2, n2))
    aux0 = np.empty(aux.shape[0])
    t = t0
    h = h0
    nacc = 0
    nrej = 0
    nout = 0
    kout = 0
    if out_dt > 0.0:
        nout = _store_output(t, x, out_t, out_x, 0)
        kout = 1
    fresh = False  # Jacobian at the current (t, x) available
    while t < t1:
        if nacc + nrej >= max_steps:
            return 3, nacc, nout, h, t, nrej
        hs, target, last, is_out = _clipped_step(t, h, t0, t1, out_dt, kout)
        if hs < hmin:
            return 2, nacc, nout, h, t, nrej
        if not fresh:
            rhs(t, x, f0, {ARGS})
            for i in range(aux.shape[0]):
                aux0[i] = aux[i]
            for j in range(n2):
                dj = 1.4901161193847656e-08 * max(abs(x[j]), 1e-3)
                for i in range(n2):
                    xt[i] = x[i]
                xt[j] = x[j] + dj
                rhs(t, xt, f1, {ARGS})
                for i in range(n2):
                    jac[i, j] = (f1[i] - f0[i]) / dj
            dt_ = 1.4901161193847656e-08 * max(abs(t), 1e-3)
            rhs(t + dt_, x, f1, {ARGS})
            for i in range(n2):
                ft[i] = (f1[i] - f0[i]) / dt_
            fresh = True
        for i in range(n2):
            for j in range(n2):
                wmat[i, j] = -gam * hs * jac[i, j]
            wmat[i, i] += 1.0
        winv = np.linalg.inv(wmat)
        # stage 1: W k1 = f(t, x) + gamma h f_t
        for i in range(n2):
            xt[i] = f0[i] + gam * hs * ft[i]
        for i in range(n2):
            acc = 0.0
            for j in range(n2):
                acc += winv[i, j] * xt[j]
            k1[i] = acc
        # stage 2: W k2 = f(t + h, x + h k1) - 2 k1 - gamma h f_t
        for i in range(n2):
            xt[i] = x[i] + hs * k1[i]
        rhs(t + hs, xt, f1, {ARGS})
        for i in range(n2):
            f1[i] = f1[i] - 2.0 * k1[i] - gam * hs * ft[i]
        for i in range(n2):
            acc = 0.0
            for j in range(n2):
                acc += winv[i, j] * f1[j]
            k2[i] = acc
        # error estimate x_new - (x + h k1), filtered by W^-1 so that decayed stiff components
        # do not limit the step (Shampine, "Implementation of Rosenbrock methods", ACM TOMS 8
        # (1982) 93-113; as in Hairer & Wanner's RADAU5)
        for i in range(n2):
            xn[i] = x[i] + hs * (1.5 * k1[i] + 0.5 * k2[i])
            f1[i] = 0.5 * hs * (k1[i] + k2[i])
        err = 0.0
        for i in range(n2):
            acc = 0.0
            for j in range(n2):
                acc += winv[i, j] * f1[j]
            sc = atol + rtol * max(abs(x[i]), abs(xn[i]))
            ei = acc / sc
            err += ei * ei
        err = (err / n2) ** 0.5
        if not (err == err):
            err = 1e10
        if err <= 1.0:
            observe(t, hs, x, aux0, slow, obs, {OARGS})
            for i in range(n2):
                x[i] = xn[i]
            fresh = False
            if last:
                t = target
            else:
                t = t + hs
            nacc += 1
            if not _finite(x):
                return 1, nacc, nout, h, t, nrej
            h = _new_step_size(hs, h, err, last, 0.5)
            if last and is_out:
                nout = _store_output(t, x, out_t, out_x, nout)
                kout += 1
        else:
            nrej += 1
            h = hs * max(0.2, 0.9 * err ** -0.5)  # rejected: shrink
    return 0, nacc, nout, h, t, nrej


_NO_T = np.zeros(1)


def evaluate(t, x, xd, {ARGS}):
    """One right-hand-side evaluation into ``xd`` (for Python callers: linearisation, tests)."""
    run_rk4(t, 0.0, -1, x, 0, _NO_T, xd.reshape((1, xd.shape[0])), _NO_T, {ARGS})


def observe_once(t, dt, x, obs, {ARGS}):
    """One observer pass into ``obs`` (reads the records of the last evaluation)."""
    run_rk4(t, dt, -2, x, 0, _NO_T, x.reshape((1, x.shape[0])), obs, {ARGS})
'''


def profile_slots(body_types: Sequence[str], force_types: Sequence[str]) -> list[str]:
    """Names of the cycle counters of a profiling build (``generate_source(profile=True)``), in
    the order of ``prof``: per body group (type name) its kinematics and dynamics, per
    force-element group, the observers, the RK4 driver in all; ``prof[i]`` accumulates cycles
    (:mod:`railmbs.core.cycles`)."""
    out = [f"body_kin:{b}" for b in body_types] + [f"body_dyn:{b}" for b in body_types]
    return out + [f"force:{f}" for f in force_types] + ["observe", "total"]


def generate_source(
    body_groups: Sequence[tuple[str, str, str, str]],
    force_groups: Sequence[tuple[str, str]],
    observer_groups: Sequence[tuple[str, str]],
    profile: bool = False,
) -> str:
    """Source of the generated module.

    Parameters
    ----------
    body_groups : list of (kin_module, kin_name, dyn_module, dyn_name)
    force_groups : list of (module, name)
    observer_groups : list of (module, name)
    profile : bool
        Profiling build: the drivers take a ``prof`` array after ``memr`` and accumulate the
        cycles of each group in it (:func:`profile_slots`); the step budget of
        ``benchmarks/longterm.py``. Otherwise no counter is read.
    """
    lines = [
        "# generated by railmbs.core.codegen; do not edit",
        "import numpy as np",
        "from numba import njit",
        "",
    ]
    if profile:
        lines.insert(3, "from railmbs.core.cycles import cycles as _cyc")
    nb, nf = len(body_groups), len(force_groups)
    # counter index of each group (the order of profile_slots)
    slot = {f"body_kin:{g}": g for g in range(nb)} | {f"body_dyn:{g}": nb + g for g in range(nb)}
    slot |= {f"force:{g}": 2 * nb + g for g in range(nf)}
    slot |= {"observe": 2 * nb + nf, "total": 2 * nb + nf + 1}

    def tick(name: str) -> list[str]:
        if not profile:
            return []
        return [
            "    _c1 = _cyc()",
            f"    prof[{slot[name]}] += _c1 - _c0",
            "    _c0 = _c1",
        ]

    for g, (km, kn, dm, dn) in enumerate(body_groups):
        lines.append(f"from {km} import {kn} as _bk{g}")
        lines.append(f"from {dm} import {dn} as _bd{g}")
    for g, (m, n) in enumerate(force_groups):
        lines.append(f"from {m} import {n} as _fk{g}")
    for g, (m, n) in enumerate(observer_groups):
        lines.append(f"from {m} import {n} as _ok{g}")
    bargs = [f"B{g}I, B{g}F" for g in range(len(body_groups))]
    fargs = [f"F{g}I, F{g}F" for g in range(len(force_groups))]
    oargs = [f"O{g}I, O{g}F" for g in range(len(observer_groups))]
    head = "mk_par, mk_pos, mk_rot, mk_vel, mk_omg, mk_load, slow, aux, memr"
    if profile:
        head += ", prof"
    args = ", ".join([head] + bargs + fargs + oargs)
    oargs_s = ", ".join(oargs) if oargs else "_none=0"
    oargs_call = ", ".join(oargs) if oargs else "0"
    # the kernel calls (name, arguments), written once: the right-hand side and the observers
    # below, and kernel_jobs (the precompile list) take the same argument expressions
    kin = [
        (f"_bk{g}", f"t, y, yd, B{g}I, B{g}F, mk_par, mk_pos, mk_rot, mk_vel, mk_omg")
        for g in range(nb)
    ]
    force = [
        (f"_fk{g}", f"t, F{g}I, F{g}F, mk_pos, mk_rot, mk_vel, mk_omg, mk_load, slow, aux")
        for g in range(nf)
    ]
    dyn = [
        (f"_bd{g}", f"t, y, yd, B{g}I, B{g}F, mk_par, mk_pos, mk_rot, mk_load, ydd")
        for g in range(nb)
    ]
    obs_calls = [
        (f"_ok{g}", f"t, dt, O{g}I, O{g}F, aux, slow, obs") for g in range(len(observer_groups))
    ]
    lines += [
        "",
        "",
        "# inlined into the drivers (numba IR): compiled only as part of them",
        '@njit(cache=True, inline="always")',
        f"def rhs(t, x, xd, {args}):",
        "    n = x.shape[0] // 2",
        "    y = x[:n]",
        "    yd = x[n:]",
        "    ydd = xd[n:]",
    ]
    if profile:
        lines.append("    _c0 = _cyc()")
    for g, (fn, a) in enumerate(kin):
        lines += [f"    {fn}({a})"] + tick(f"body_kin:{g}")
    lines.append("    mk_load[:, :] = 0.0")
    for g, (fn, a) in enumerate(force):
        lines += [f"    {fn}({a})"] + tick(f"force:{g}")
    for g, (fn, a) in enumerate(dyn):
        lines += [f"    {fn}({a})"] + tick(f"body_dyn:{g}")
    lines += ["    for i in range(n):", "        xd[i] = yd[i]", ""]
    lines += [
        "",
        '@njit(cache=True, inline="always")',
        f"def observe(t, dt, x, aux, slow, obs, {oargs_s}):",
    ]
    lines += [f"    {fn}({a})" for fn, a in obs_calls] or ["    return"]
    lines += [
        "",
        "",
        f"def kernel_jobs(t, dt, x, xd, obs, {args}):",
        '    """(kernel, arguments) of every kernel call of the drivers, for',
        '    railmbs.core.precompile: the argument types the drivers will pass."""',
        "    n = x.shape[0] // 2",
        "    y = x[:n]",
        "    yd = x[n:]",
        "    ydd = xd[n:]",
        "    return [",
    ]
    lines += [f"        ({fn}, ({a},))," for fn, a in kin + force + dyn + obs_calls]
    lines += ["    ]"]
    src = "\n".join(lines) + "\n"
    integrators = _TEMPLATE_INTEGRATORS
    if profile:
        total, obs = slot["total"], slot["observe"]
        integrators = integrators.replace(
            "        return 0, 0, 0\n    n2 = x.shape[0]\n",
            "        return 0, 0, 0\n    _t0 = _cyc()\n    n2 = x.shape[0]\n",
            1,
        )
        integrators = integrators.replace(
            "        observe(t, dt, x, aux, slow, obs, {OARGS})\n        for i in range(n2):\n"
            "            xt[i] = x[i] + 0.5 * dt * k1[i]\n",
            "        _o0 = _cyc()\n        observe(t, dt, x, aux, slow, obs, {OARGS})\n"
            f"        prof[{obs}] += _cyc() - _o0\n        for i in range(n2):\n"
            "            xt[i] = x[i] + 0.5 * dt * k1[i]\n",
            1,
        )
        integrators = integrators.replace(
            "        out_x[nout, i] = x[i]\n        nout += 1\n    return 0, nsteps, nout\n",
            "        out_x[nout, i] = x[i]\n        nout += 1\n"
            f"    prof[{total}] += _cyc() - _t0\n    return 0, nsteps, nout\n",
            1,
        )
        assert integrators.count("_cyc()") == 4, "profiling build: template changed"
    src += integrators.replace("{ARGS}", args).replace("{OARGS}", oargs_call)
    return src


def cache_dir() -> Path:
    """Directory of generated modules: ``$RAILMBS_CACHE_DIR`` or ``~/.cache/railmbs/kernels``."""
    env = os.environ.get("RAILMBS_CACHE_DIR")
    base = Path(env) if env else Path.home() / ".cache" / "railmbs" / "kernels"
    try:
        base.mkdir(parents=True, exist_ok=True)
        probe = base / ".write-test"
        probe.write_text("ok")
        probe.unlink()
    except OSError:
        base = Path(tempfile.gettempdir()) / "railmbs-kernels"
        base.mkdir(parents=True, exist_ok=True)
    return base


def _dependency_digest(source: str) -> str:
    """Hash of the files of the modules that ``source`` imports and, transitively, of their
    imports from the same top-level package: the generated module gets a new name (and is
    compiled anew) whenever one of them changes. numba checks only the timestamp of the file
    that defines a cached function, not of its callees, so the kernels it links may still come
    from their own stale caches after an edit of a callee in another file (docs/core.md)."""
    import re

    names = set(re.findall(r"^from ([\w.]+) import", source, flags=re.M))
    names.discard("numba")
    names.discard("numpy")
    # transitive closure within each kernel's top-level package: a kernel inlines its callees,
    # which may live in other modules (e.g. FASTSIM's strip march called by the contact element)
    seen: set[str] = set()
    todo = sorted(names)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        mod = sys.modules.get(name) or importlib.import_module(name)
        top = name.split(".")[0]
        for value in vars(mod).values():
            dep = (
                value.__name__
                if isinstance(value, ModuleType)
                else getattr(value, "__module__", None)
            )
            if isinstance(dep, str) and dep.split(".")[0] == top and dep not in seen:
                if dep in sys.modules:
                    todo.append(dep)
    h = hashlib.sha1()
    for dep in sorted(seen):
        path = getattr(sys.modules.get(dep), "__file__", None)
        if path and os.path.exists(path):
            h.update(dep.encode())
            h.update(Path(path).read_bytes())
    return h.hexdigest()


def load_generated(source: str) -> ModuleType:
    """Write ``source`` to the cache (name = hash of source and of its dependencies) and import it."""
    from railmbs import __version__

    digest = hashlib.sha1((__version__ + source + _dependency_digest(source)).encode()).hexdigest()[
        :16
    ]
    modname = f"railmbs_generated_{digest}"
    if modname in sys.modules:
        return sys.modules[modname]
    path = cache_dir() / f"{modname}.py"
    if not path.exists() or path.read_text() != source:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(source)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(modname, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[modname] = module
    spec.loader.exec_module(module)
    return module
