"""Benchmark: cost of the compiled wheel-wear observer in a time step of a wheelset model.

Model (same run, built twice, with and without wear observers): a rigid wheelset (lateral,
vertical, roll, yaw and spin free) braked by a constant torque, two wheel-rail point contacts
(``bench_wheel_contact`` below: Hertz normal force from the penetration of the wheel's radius
map r0 + Δr(φ) into a flat rail, linear creep forces saturated at µN, one contact-patch record
per wheel), a rigid bogie frame (lateral, vertical, roll, pitch, yaw) on two primary and two
secondary six-axis spring-dampers, gravity on both bodies: 10 degrees of freedom, 9 force
elements. With wear: one ``wheel_wear.krause-poll`` observer per wheel (n_phi = 360, paper
§5). RK4 at 400 steps per wheel revolution (V0 = 71.1 m/s, r0 = 0.46 m: dt ≈ 1.0e-4 s).

``observer_overhead_pct`` is the end-to-end figure: minimum wall time per RK4 step over 40
alternating runs of 2000 steps of each model (also the median and the paired-ratio median, which
show the noise of a shared machine). ``observer_kernel_us_per_step`` times the generated observer
kernel alone inside compiled code (both wheels, patch angle advancing per call);
``observer_kernel_pct_of_step`` relates it to the step without observers.

Also checks the compiled observer against a plain numpy/Python reference (Krause–Poll's
Python ``mass_loss_rate`` and a closed-form trapezoid deposit written here) over one
revolution, and times that reference per step.

Last line: JSON ``{"observer_overhead_pct", "step_us_without", "step_us_with",
"observer_kernel_us_per_step", "observer_kernel_pct_of_step",
"reference_observer_us_per_step", "observer_max_rel_diff_vs_reference", ...}``.

Run: ``python benchmarks/wear.py``
"""

from __future__ import annotations

import json
import math
import sys
import time

import numpy as np
from numba import njit

import railmbs
from railmbs.core.hookspecs import hookimpl
from railmbs.core.interfaces import ForceElementType
from railmbs.rail import contact_patch as cp

V0 = 71.1  # 256 km/h, the paper's §6.2 speed [m/s]
R0 = 0.46  # nominal wheel radius [m]
N_PHI = 360
STEPS_PER_REV = 400
HERTZ = 1.0e11  # Hertz constant C in N = C pen^1.5 [N/m^1.5] (wheel on rail, Johnson 1985)
CREEP = 1.1e7  # linear creep coefficient G a b c11 [N] (Kalker 1990, a = 6 mm, b = 5 mm)
MU = 0.3
#: The rail's material moves at -V0 in the vehicle-following frame: slip adds +V0.
V0_REL = 1.0


@njit  # compiled fresh: a cached loop would keep stale inlined library kernels
def bench_contact_kernel(t, ei, ef, mk_pos, mk_rot, mk_vel, mk_omg, mk_load, slow, aux):
    """Point contact of a wheel (marker at its centre) on a flat rail (z = 0).

    ei row: wheel marker, rail marker, aux offset, slow offset of the radius map, n_phi.
    ef row: r0 [m], Hertz C [N/m^1.5], damping [N s/m], creep coefficient [N], mu, V0 [m/s].
    """
    for n in range(ei.shape[0]):
        w = ei[n, 0]
        rail = ei[n, 1]
        R = mk_rot[w]
        # contact direction -z in wheel axes: -R^T e_z; wheel angle measured from -z_w to x_w
        dx = -R[2, 0]
        dz = -R[2, 2]
        phi = np.arctan2(dx, -dz)
        if phi < 0.0:
            phi += 2.0 * np.pi
        nphi = ei[n, 4]
        off = ei[n, 3]
        u = phi / (2.0 * np.pi) * nphi - 0.5
        k0 = int(np.floor(u))
        fr = u - k0
        dr = (1.0 - fr) * slow[off + k0 % nphi] + fr * slow[off + (k0 + 1) % nphi]
        r = ef[n, 0] + dr
        pen = mk_pos[rail, 2] - (mk_pos[w, 2] - r)
        v0 = ef[n, 5]
        om = mk_omg[w]
        # velocity of the wheel material at the contact point: v + omega x (-r e_z)
        vcx = mk_vel[w, 0] - om[1] * r + V0_REL * v0
        vcy = mk_vel[w, 1] + om[0] * r
        xi = vcx / v0
        eta = vcy / v0
        nf = 0.0
        if pen > 0.0:
            nf = ef[n, 1] * pen**1.5 - ef[n, 2] * mk_vel[w, 2]
            if nf < 0.0:
                nf = 0.0
        fx = -ef[n, 3] * xi
        fy = -ef[n, 3] * eta
        ft = np.sqrt(fx * fx + fy * fy)
        cap = ef[n, 4] * nf
        if ft > 0.0:
            s = cap * np.tanh(ft / cap) / ft if cap > 0.0 else 0.0
            fx *= s
            fy *= s
        # load on the wheel at the contact point (-r e_z from the centre)
        mk_load[w, 0] += fx
        mk_load[w, 1] += fy
        mk_load[w, 2] += nf
        mk_load[w, 3] += r * fy  # (-r e_z) x F
        mk_load[w, 4] += -r * fx
        mk_load[rail, 0] -= fx
        mk_load[rail, 1] -= fy
        mk_load[rail, 2] -= nf
        # Hertz semi-axes scale with N^(1/3) (Johnson 1985, §4.2): a = 6 mm at 80 kN
        a = 6e-3 * (nf / 8e4) ** (1.0 / 3.0) if nf > 0.0 else 0.0
        b = 0.8 * a
        o = ei[n, 2]
        aux[o + cp.NORMAL_FORCE_N] = nf
        aux[o + cp.FX_N] = fx
        aux[o + cp.FY_N] = fy
        aux[o + cp.MZ_NM] = 0.0
        aux[o + cp.XI] = xi
        aux[o + cp.ETA] = eta
        aux[o + cp.PHI_PER_M] = 0.0
        aux[o + cp.SLIP_VELOCITY_M_S] = v0 * np.sqrt(xi * xi + eta * eta)
        aux[o + cp.FRICTIONAL_POWER_W] = abs(v0 * (fx * xi + fy * eta))
        aux[o + cp.AREA_M2] = np.pi * a * b
        aux[o + cp.A_M] = a
        aux[o + cp.B_M] = b
        aux[o + cp.PMAX_PA] = 1.5 * nf / (np.pi * a * b) if a > 0.0 else 0.0
        aux[o + cp.SPEED_M_S] = v0
        aux[o + cp.WHEEL_ANGLE_RAD] = phi
        aux[o + cp.Y_WHEEL_M] = 0.0
        aux[o + cp.CONTACT_ANGLE_RAD] = 0.0
        aux[o + cp.MU] = ef[n, 4]
        aux[o + cp.FRICTIONAL_POWER_LOCAL_W] = aux[o + cp.FRICTIONAL_POWER_W]
        aux[o + cp.SLIP_AREA_SHARE] = 0.0
        aux[o + cp.ACTIVE] = 1.0 if nf > 0.0 else 0.0


class BenchContactType(ForceElementType):
    name = "bench_wheel_contact"
    kernel = bench_contact_kernel
    n_markers = 2

    def n_aux(self, params):
        return cp.N_FIELDS

    def pack(self, params, markers, aux_offset, slow_offsets):
        ints = np.array(
            [
                markers[0],
                markers[1],
                aux_offset,
                slow_offsets[params["wheel_surface"].state_name],
                N_PHI,
            ],
            dtype=np.int64,
        )
        return ints, np.array([R0, HERTZ, 2e4, CREEP, MU, V0])


class _Plugin:
    @hookimpl
    def railmbs_force_elements(self):
        return {"bench_wheel_contact": BenchContactType()}


def build(with_wear: bool):
    """The wheelset model; with ``with_wear`` one wear observer per wheel."""
    from railmbs.plugins.wear_frictional_power.process import add_wheel_wear

    g = 9.81
    m_ws, m_bo, m_body = 1800.0, 2600.0, 8000.0  # wheelset, bogie frame, car-body share [kg]
    v = railmbs.Vehicle(speed_m_s=V0, gravity_m_s2=g, name="bench-wheelset")
    load = (m_ws + m_bo + m_body) * g / 2  # static wheel load [N]
    pen0 = (load / HERTZ) ** (2.0 / 3.0)
    ws = v.add_body(
        "wheelset",
        mass_kg=m_ws,
        inertia_kg_m2=[1100.0, 120.0, 1100.0],
        position_m=[0, 0, R0 - pen0],
        angle_rates_rad_s=[0, 0, V0 / R0 * (1 + 2e-4)],
        rotation_sequence="zxy",
        locked=["x"],
    )
    bogie = v.add_body(
        "bogie",
        mass_kg=m_bo,
        inertia_kg_m2=[1800.0, 2000.0, 3000.0],
        position_m=[0, 0, R0 + 0.3],
        locked=["x"],
    )
    k_p = np.array([1.2e6, 1e6, 1.2e6, 0.0, 0.0, 0.0])  # primary [N/m]
    d_p = np.array([1e4, 1e4, 1e4, 0.0, 0.0, 0.0])
    k_s = np.array([3e5, 3e5, 4e5, 1e5, 1e5, 1e5])  # secondary [N/m, N m/rad]
    d_s = np.array([5e3, 5e3, 5e3, 5e2, 5e2, 5e2])
    maps = []
    for side, y in (("left", 0.75), ("right", -0.75)):
        wm = ws.add_marker(f"wheel_{side}", [0, y, 0])
        rail = v.track.add_marker(f"rail_{side}", [0, y, 0])
        ys = 1.0 if y > 0 else -1.0
        ab = ws.add_marker(f"axlebox_{side}", [0, ys, 0])
        bm = bogie.add_marker(f"primary_{side}", [0, ys, -0.3])
        # i = bogie (not spinning), j = axle box on the spinning wheelset: translational
        # stiffness only, isotropic in x-z so the spin of marker j does not matter
        v.connect(
            "spring_damper",
            bm,
            ab,
            k=k_p,
            d=d_p,
            deflection0=[0, 0, -pen0, 0, 0, 0],
            preload=[0, 0, -(m_bo + m_body) * g / 2, 0, 0, 0],
        )
        sm = v.track.add_marker(f"secondary_{side}", [0, ys, R0 + 0.8])
        bs = bogie.add_marker(f"secondary_{side}", [0, ys, 0.0])
        v.connect(
            "spring_damper",
            bs,
            sm,
            k=k_s,
            d=d_s,
            deflection0=[0, 0, 0.5, 0, 0, 0],
            preload=[0, 0, m_body * g / 2, 0, 0, 0],
        )
        surface = railmbs.WheelSurface(side, N_PHI, radius_m=R0, order=3, amplitude_m=2e-5)
        c = v.connect(
            "bench_wheel_contact", wm, rail, wheel_surface=surface, name=f"contact_{side}"
        )
        maps.append((side, c))
    # braking torque about y on the wheelset (creepage ~ 1e-3)
    v.connect(
        "external_force",
        ws.marker("cm"),
        time_s=[0.0],
        load=[[0, 0, 0, 0, -2 * CREEP * 1e-3 * R0, 0]],
        name="brake",
    )
    if with_wear:
        for side, c in maps:
            add_wheel_wear(v, c, side, "krause-poll", patch_semi_axis_m=None)
    return v


def _g(s, h):
    """Antiderivative of clip(t, 0, 2h) from -inf to s."""
    s = np.asarray(s, dtype=float)
    return np.where(s < 0, 0.0, np.where(s <= 2 * h, 0.5 * s * s, 2 * h * h + 2 * h * (s - 2 * h)))


def reference_deposit(dm, phi0, dphi, a, b, n_phi, seg_mass, seg_mpw):
    """Plain numpy deposit of one step: mass left of edge e is proportional to
    int_{p0}^{p1} clip(e - c + h, 0, 2h) dc = G(e - p0 + h) - G(e - p1 + h) (h = a / r)."""
    h = a / R0
    p0, p1 = phi0, phi0 + dphi
    dth = 2 * np.pi / n_phi
    j0 = int(np.floor((p0 - h) / dth))
    j1 = int(np.ceil((p1 + h) / dth))
    edges = np.arange(j0, j1 + 1) * dth
    cdf = (_g(edges - p0 + h, h) - _g(edges - p1 + h, h)) / (2 * h * dphi)
    share = np.diff(cdf)
    share[-1] += 1.0 - cdf[-1]  # the support ends inside the last segment
    np.add.at(seg_mass, np.arange(j0, j1) % n_phi, dm * share)
    np.add.at(seg_mpw, np.arange(j0, j1) % n_phi, dm * share / (2 * b))


def _time_observer_kernel(model, calls: int = 200_000) -> float:
    """Time [us] of one call of the generated observer kernel (both wheels, one group) inside
    compiled code, on the model's contact records with the patch angle advancing per call."""
    from railmbs.core.codegen import load_generated
    from railmbs.core.registry import registry

    model.rhs(0.0, model.x0)  # fill aux with the contact records of the initial state
    rows_i, rows_f = [], []
    for ob in model.vehicle.observers:
        otype = registry().get("observers", ob.type_name)
        o, _ = model.obs_offsets[ob.name]
        ints, floats = otype.pack(
            ob.params, [model.aux_offsets[s.name] for s in ob.sources], o, model.slow_offsets
        )
        rows_i.append(ints)
        rows_f.append(floats)
        kern = otype.kernel
    oi = np.array(rows_i, dtype=np.int64)
    of = np.array(rows_f)
    src = (
        "from numba import njit\n"
        f"from {kern.__module__} import observe as _observe\n\n\n"
        "@njit(cache=True)\n"
        "def loop(n, dt, oi, of, aux, slow, obs, angle_index, n_fields):\n"
        "    for k in range(n):\n"
        "        for r in range(oi.shape[0]):\n"
        "            i = oi[r, 0] + angle_index\n"
        "            aux[i] = (aux[i] + 0.0157) % 6.283185307179586\n"
        "        _observe(k * dt, dt, oi, of, aux, slow, obs)\n"
    )
    loop = load_generated(src).loop
    aux = model.aux.copy()
    obs = np.zeros_like(model.obs)
    dt = 2 * math.pi * R0 / V0 / STEPS_PER_REV
    loop(10, dt, oi, of, aux, model.slow, obs, cp.WHEEL_ANGLE_RAD, cp.N_FIELDS)
    best = math.inf
    for _ in range(5):
        w0 = time.perf_counter()
        loop(calls, dt, oi, of, aux, model.slow, obs, cp.WHEEL_ANGLE_RAD, cp.N_FIELDS)
        best = min(best, time.perf_counter() - w0)
    return 1e6 * best / calls


def main() -> None:
    railmbs.register_plugin(_Plugin(), name="bench_wear")
    dt = 2 * math.pi * R0 / V0 / STEPS_PER_REV
    t0 = time.perf_counter()
    models = {flag: build(flag).compile() for flag in (False, True)}
    compile_s = time.perf_counter() - t0
    # warm-up, then many short runs alternating between the two models; the minimum of each
    # is robust against other load on the machine
    nsteps = 5 * STEPS_PER_REV
    span = nsteps * dt
    for model in models.values():
        model.integrate(0.0, span, model.x0.copy(), method="rk4", dt_s=dt)
    times: dict[bool, list[float]] = {False: [], True: []}
    for _ in range(40):
        for flag, model in models.items():
            x = model.x0.copy()
            w0 = time.perf_counter()
            out = model.integrate(0.0, span, x, method="rk4", dt_s=dt)
            times[flag].append(time.perf_counter() - w0)
            assert out.status == 0, "unstable benchmark model"
    us = {flag: 1e6 * min(t) / nsteps for flag, t in times.items()}
    ratios = [w / wo for w, wo in zip(times[True], times[False], strict=True)]
    kernel_us = _time_observer_kernel(models[True])
    us_median = {flag: 1e6 * float(np.median(t)) / nsteps for flag, t in times.items()}
    overhead = 100.0 * (us[True] - us[False]) / us[False]

    # compiled observer vs plain reference over one revolution
    from railmbs.plugins.wear_frictional_power.krause_poll import KrausePoll

    model = models[True]
    model.obs[:] = 0.0
    x = model.x0.copy()
    out = model.integrate(0.0, STEPS_PER_REV * dt, x, method="rk4", dt_s=dt, output_dt_s=dt)
    law = KrausePoll()
    ref = {s: (np.zeros(N_PHI), np.zeros(N_PHI)) for s in ("left", "right")}
    wall = 0.0
    for k in range(STEPS_PER_REV):
        kin = model.kinematics(out.out_t_s[k], out.out_x[k])
        w0 = time.perf_counter()
        for side in ("left", "right"):
            o = model.aux_offsets[f"contact_{side}"]
            rec = kin["aux"][o : o + cp.N_FIELDS]
            dm = law.mass_loss_rate(rec) * dt
            if dm > 0:
                dphi = rec[cp.SPEED_M_S] * dt / R0
                reference_deposit(
                    dm, rec[cp.WHEEL_ANGLE_RAD], dphi, rec[cp.A_M], rec[cp.B_M], N_PHI, *ref[side]
                )
        wall += time.perf_counter() - w0
    diff = 0.0
    total = 0.0
    for side in ("left", "right"):
        comp = model.observer(f"wheel_wear.{side}")
        mass = np.concatenate(ref[side])
        diff = max(diff, float(np.abs(comp - mass).max() / np.abs(comp).max()))
        total += float(comp[:N_PHI].sum())
    result = {
        "observer_overhead_pct": round(overhead, 2),
        "step_us_without": round(us[False], 3),
        "step_us_with": round(us[True], 3),
        "observer_overhead_pct_median": round(
            100.0 * (us_median[True] - us_median[False]) / us_median[False], 2
        ),
        "observer_overhead_pct_paired_median": round(100.0 * (float(np.median(ratios)) - 1), 2),
        "observer_kernel_us_per_step": round(kernel_us, 4),
        "observer_kernel_pct_of_step": round(100.0 * kernel_us / us[False], 2),
        "reference_observer_us_per_step": round(1e6 * wall / STEPS_PER_REV, 1),
        "observer_max_rel_diff_vs_reference": diff,
        "mass_loss_per_revolution_kg": total,
        "n_dof": models[True].n_dof,
        "steps_per_run": nsteps,
        "runs": len(times[True]),
        "compile_s": round(compile_s, 2),
    }
    print(
        f"wheelset model ({models[True].n_dof} dof, 2 contacts, 2 wear observers, n_phi = "
        f"{N_PHI}): {us[False]:.2f} us/step without, {us[True]:.2f} us/step with observers",
        file=sys.stderr,
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
