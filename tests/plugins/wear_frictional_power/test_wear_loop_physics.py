"""Wear feedback loop (paper §5.2): observer -> slow process -> radius map, on a spinning rigid
wheelset with a test contact element that writes prescribed contact-patch records.

Checks against independent hand calculations: eq. 18 for steady rolling, the trapezoid of one
swept patch, mass balance, the explicit-Euler closed form of the n-bar feedback and its
convergence to the continuous solution.
"""

from __future__ import annotations

import math
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

import railmbs
from railmbs.core.hookspecs import hookimpl
from railmbs.core.interfaces import ForceElementType, SlowProcess
from railmbs.core.scenario import Scenario
from railmbs.core.vehicle import Vehicle
from railmbs.plugins.wear_frictional_power.process import add_wheel_wear, wear_window_s
from railmbs.rail import contact_patch as cp
from railmbs.rail.contracts import WearLaw
from railmbs.rail.wheel_surface import WheelSurface

TWO_PI = 2.0 * math.pi
R0 = 0.46  # nominal wheel radius [m]
V0 = 50.0  # speed [m/s]
RHO = 7800.0
K_MILD = 7e-10  # Krause-Poll mild factor [kg/J] (paper eq. 13)

# table entry fields of the test element
T_N, T_FX, T_FY, T_XI, T_ETA, T_A, T_B, T_Y, T_ACTIVE = range(9)
T_FIELDS = 9
# float-row header of the test element
H_V0, H_DT, H_BETA, H_OFFSET, H_GATE_LO, H_GATE_HI, H_R0 = range(7)
N_HEAD = 7


@njit(cache=True)
def table_patch_kernel(t, ei, ef, mk_pos, mk_rot, mk_vel, mk_omg, mk_load, slow, aux):
    """Test contact element: prescribed patch records of a spinning wheel.

    ei row: wheel marker, rail marker, aux offset, patches per wheel, table length L, slow offset
    of the radius map (-1: none), n_phi. ef row: V0, table time step, feedback beta [1/m],
    angle offset between patches, gate [lo, hi) on the wheel angle, r0, then L entries of
    (N, Fx, Fy, xi, eta, a, b, y, active). Entry ``round(t / dt) mod L`` is written, with the
    tangential force scaled by ``1 + beta * dr(phi)`` (dr: the radius map interpolated at the
    patch angle, segment centres at (k + 1/2) 2 pi / n_phi) and zeroed outside the gate. The
    patch angle is the wheel's spin angle from the marker rotation (about y).
    """
    for n in range(ei.shape[0]):
        w = ei[n, 0]
        R = mk_rot[w]
        theta = np.arctan2(R[0, 2], R[0, 0])
        if theta < 0.0:
            theta += 2.0 * np.pi
        L = ei[n, 4]
        i = int(np.floor(t / ef[n, H_DT] + 0.5)) % L
        for p in range(ei[n, 3]):
            phi = (theta + p * ef[n, H_OFFSET]) % (2.0 * np.pi)
            e = N_HEAD + T_FIELDS * ((i + p) % L)
            scale = 1.0
            moff = ei[n, 5]
            if moff >= 0:
                nphi = ei[n, 6]
                u = phi / (2.0 * np.pi) * nphi - 0.5
                k0 = int(np.floor(u))
                fr = u - k0
                dr = (1.0 - fr) * slow[moff + k0 % nphi] + fr * slow[moff + (k0 + 1) % nphi]
                scale = 1.0 + ef[n, H_BETA] * dr
            if not (phi >= ef[n, H_GATE_LO] and phi < ef[n, H_GATE_HI]):
                scale = 0.0
            a = ei[n, 2] + p * cp.N_FIELDS
            nf = ef[n, e + T_N]
            fx = ef[n, e + T_FX] * scale
            fy = ef[n, e + T_FY] * scale
            xi = ef[n, e + T_XI]
            eta = ef[n, e + T_ETA]
            am = ef[n, e + T_A]
            bm = ef[n, e + T_B]
            v0 = ef[n, H_V0]
            area = np.pi * am * bm
            aux[a + cp.NORMAL_FORCE_N] = nf
            aux[a + cp.FX_N] = fx
            aux[a + cp.FY_N] = fy
            aux[a + cp.MZ_NM] = 0.0
            aux[a + cp.XI] = xi
            aux[a + cp.ETA] = eta
            aux[a + cp.PHI_PER_M] = 0.0
            aux[a + cp.SLIP_VELOCITY_M_S] = v0 * np.sqrt(xi * xi + eta * eta)
            aux[a + cp.FRICTIONAL_POWER_W] = abs(v0 * (fx * xi + fy * eta))
            aux[a + cp.AREA_M2] = area
            aux[a + cp.A_M] = am
            aux[a + cp.B_M] = bm
            aux[a + cp.PMAX_PA] = 1.5 * nf / area if area > 0.0 else 0.0
            aux[a + cp.SPEED_M_S] = v0
            aux[a + cp.WHEEL_ANGLE_RAD] = phi
            aux[a + cp.Y_WHEEL_M] = ef[n, e + T_Y]
            aux[a + cp.CONTACT_ANGLE_RAD] = 0.0
            aux[a + cp.MU] = abs(fx) / nf if nf > 0.0 else 0.0
            aux[a + cp.FRICTIONAL_POWER_LOCAL_W] = aux[a + cp.FRICTIONAL_POWER_W]
            aux[a + cp.SLIP_AREA_SHARE] = 1.0
            aux[a + cp.ACTIVE] = ef[n, e + T_ACTIVE] if nf > 0.0 else 0.0


class TablePatchType(ForceElementType):
    """Test-only element writing prescribed contact-patch records (no loads)."""

    name = "test_table_patch"
    kernel = table_patch_kernel
    n_markers = 2
    passive = True

    def validate(self, params, where):
        return dict(params)

    def n_aux(self, params):
        return cp.N_FIELDS * int(params["n_patches"])

    def pack(self, params, markers, aux_offset, slow_offsets):
        table = np.asarray(params["table"], dtype=float).reshape(-1, T_FIELDS)
        surface = params.get("wheel_surface")
        moff = slow_offsets[surface.state_name] if surface is not None else -1
        ints = np.array(
            [
                markers[0],
                markers[1],
                aux_offset,
                int(params["n_patches"]),
                table.shape[0],
                moff,
                int(params.get("n_phi", 1)),
            ],
            dtype=np.int64,
        )
        head = np.zeros(N_HEAD)
        head[H_V0] = params["speed_m_s"]
        head[H_DT] = params["table_dt_s"]
        head[H_BETA] = params.get("beta_per_m", 0.0)
        head[H_OFFSET] = params.get("patch_offset_rad", 0.0)
        head[H_GATE_LO] = params.get("gate_lo_rad", -1.0)
        head[H_GATE_HI] = params.get("gate_hi_rad", 10.0)
        head[H_R0] = R0
        return ints, np.concatenate((head, table.ravel()))


@njit(cache=True)
def linear_law_kernel(patch, par):
    """Test wear law of another plugin: k * record frictional power [kg/s]."""
    if patch[cp.ACTIVE] <= 0.0:
        return 0.0
    return par[0] * patch[cp.FRICTIONAL_POWER_W]


@njit(cache=True)
def negative_law_kernel(patch, par):
    """A broken wear law (negative rate) for the error path."""
    return -1e-9


@njit(cache=True)
def zero_regime(patch, par):
    return 0


class LinearLaw(WearLaw):
    name = "test-linear"
    kernel = staticmethod(linear_law_kernel)
    regime_kernel = staticmethod(zero_regime)
    regimes = ("linear",)

    def __init__(self, k_kg_per_j=1e-9):
        self.k = k_kg_per_j

    def parameters(self):
        return np.array([self.k])

    def mass_loss_rate(self, patch):
        return self.k * patch[cp.FRICTIONAL_POWER_W] if patch[cp.ACTIVE] > 0 else 0.0


class NegativeLaw(LinearLaw):
    name = "test-negative"
    kernel = staticmethod(negative_law_kernel)


def wear_scenario(
    n_bar: float = 4.0,
    windows: int = 6,
    c_w: float = 1e4,
    law: str = "krause-poll",
    initial_amplitude_m: float = 2e-5,
    beta_per_m: float = 0.0,
):
    """Registered test scenario (used by execute/resume): constant creep, order-3 initial
    out-of-roundness, windows of one revolution."""
    return build_model(
        [entry()],
        n_bar=n_bar,
        windows=windows,
        c_w=c_w,
        law=law,
        initial_order=3,
        initial_amplitude_m=initial_amplitude_m,
        beta_per_m=beta_per_m,
    )


@hookimpl
def railmbs_force_elements():
    return {"test_table_patch": TablePatchType()}


@hookimpl
def railmbs_wear_laws():
    return {"test-linear": LinearLaw, "test-negative": NegativeLaw}


@hookimpl
def railmbs_scenarios():
    return {"test-wear-loop": wear_scenario}


def entry(n=1e5, fx=-4000.0, fy=0.0, xi=1e-3, eta=0.0, a=6e-3, b=5e-3, y=0.0, active=1.0):
    """One table entry (see :func:`table_patch_kernel`)."""
    return [n, fx, fy, xi, eta, a, b, y, active]


def build_model(
    table,
    *,
    steps_per_rev=360,
    revs_per_window=1.0,
    n_phi=360,
    law="krause-poll",
    law_parameters=None,
    c_w=1e4,
    n_bar=1.0,
    n_patches=1,
    beta_per_m=0.0,
    initial_order=0,
    initial_amplitude_m=0.0,
    width_mode="contact",
    band_width_m=0.02,
    gate=(-1.0, 10.0),
    patch_offset_rad=0.0,
    windows=4,
):
    """A spinning rigid wheelset (spin free, rest locked) with the test patch element and
    wheel wear; returns a Scenario. The time step is 1/steps_per_rev of a revolution."""
    dt = TWO_PI * R0 / V0 / steps_per_rev
    v = Vehicle(speed_m_s=V0, gravity_m_s2=0.0, name="test-wear-wheel")
    ws = v.add_body(
        "wheelset",
        mass_kg=1500.0,
        inertia_kg_m2=[800.0, 120.0, 800.0],
        position_m=[0, 0, R0],
        angle_rates_rad_s=[0, 0, V0 / R0],
        rotation_sequence="zxy",
        locked=["x", "y", "z", "rz", "rx"],
    )
    surface = WheelSurface(
        "left",
        n_phi,
        radius_m=R0,
        band_width_m=band_width_m,
        order=initial_order,
        amplitude_m=initial_amplitude_m,
    )
    contact = v.connect(
        "test_table_patch",
        ws.marker("origin"),
        v.track.marker("origin"),
        name="contact",
        table=np.asarray(table, dtype=float),
        n_patches=n_patches,
        speed_m_s=V0,
        table_dt_s=dt,
        beta_per_m=beta_per_m,
        wheel_surface=surface if beta_per_m else None,
        n_phi=n_phi,
        gate_lo_rad=gate[0],
        gate_hi_rad=gate[1],
        patch_offset_rad=patch_offset_rad,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _, proc = add_wheel_wear(
            v,
            contact,
            "left",
            law,
            law_parameters=law_parameters,
            wheel_surface=surface,
            width_mode=width_mode,
            c_w=c_w,
            revolutions_per_update=n_bar,
            n_patches=n_patches,
        )
    window_s = wear_window_s(R0, V0, revs_per_window, dt)
    return Scenario(
        name="test-wear-loop",
        vehicle=v,
        processes=[proc],
        window_s=window_s,
        windows=windows,
        integrator={"method": "rk4", "dt_s": dt},
        distance_per_window_m=c_w * V0 * window_s,
    )


class Recorder(SlowProcess):
    """Copies the observer's window accumulators and the map after each window."""

    name = "recorder"

    def __init__(self):
        self.obs = []
        self.maps = []
        self.mass = []

    def update(self, window, observers, slow_states, context):
        self.obs.append(observers["wheel_wear.left"].copy())
        self.maps.append(slow_states["radius_deviation_m.left"].copy())
        self.mass.append(slow_states["wear_mass_loss_kg.left"].copy())
        return {}


def run(scenario):
    """Run all windows in memory; returns (model, recorder, initial map)."""
    from railmbs.core.slow_loop import LoopState, SlowLoop  # lazy, see _lazy_imports_note

    rec = Recorder()
    scenario.processes.append(rec)
    model = scenario.vehicle.compile()
    map0 = model.slow_state("radius_deviation_m.left").copy()
    SlowLoop(scenario, model).run(LoopState(0, model.x0.copy(), 0.0), scenario.windows)
    return model, rec, map0


# _lazy_imports_note: the compiled-model modules are imported inside the tests, not at
# collection: hypothesis draws constants from the source of the modules loaded when a test
# starts, so importing them here would change the examples of other modules' property tests.


@pytest.fixture(scope="module", autouse=True)
def _wear_loop_plugin():
    mod = sys.modules[__name__]
    name = railmbs.register_plugin(mod, name="test_wear_loop")
    yield name
    railmbs.unregister_plugin(name)


# ------------------------------------------------------------------------------ (a) eq. 18
@pytest.mark.parametrize("law_name", ["krause-poll", "usfd"])
def test_steady_rolling_round_wheel_matches_eq_18(law_name):
    """Constant creep: uniform wear, equal to c_w * revolutions * k P_R / (rho 2b V0)."""
    fx, xi, a, b = -4000.0, 1e-3, 6e-3, 5e-3
    p_r = abs(V0 * fx * xi)  # 200 W; P/A = 2.1e6 W/m^2: mild (Krause-Poll), x < 10.4 (USFD)
    k = K_MILD if law_name == "krause-poll" else 5.3e-9  # USFD mild band: 5.3e-9 kg/J
    sc = build_model(
        [entry(fx=fx, xi=xi, a=a, b=b)], law=law_name, revs_per_window=2.0, n_bar=4.0, windows=6
    )
    model, rec, map0 = run(sc)
    c_w, revs = 1e4, 12
    expected = c_w * revs * k * p_r / (RHO * 2 * b * V0)  # paper eq. 18 per pass x passes
    loss = map0 - rec.maps[-1]
    assert np.max(np.abs(loss / expected - 1.0)) < 1e-9
    # updates only after n-bar = 4 revolutions (every second window)
    assert np.array_equal(rec.maps[0], map0) and not np.array_equal(rec.maps[1], map0)
    assert np.array_equal(rec.maps[2], rec.maps[1])


# ------------------------------------------------------------------------------ (b) pulse
def test_single_pulse_per_revolution_grows_only_swept_segments():
    """One step per revolution carries frictional power: its segment and the neighbours the
    patch (2a) sweeps wear, by the trapezoid shares of the swept patch; the rest stays."""
    steps, n_phi, a, b = 720, 360, 6e-3, 5e-3
    dphi = TWO_PI / steps
    s0 = 301  # the pulse step: patch angle s0 * dphi = 150.5 deg (middle of segment 150)
    gate = ((s0 - 0.5) * dphi, (s0 + 0.5) * dphi)
    fx, xi = -4000.0, 1e-3
    revs = 3
    sc = build_model(
        [entry(fx=fx, xi=xi, a=a, b=b)],
        steps_per_rev=steps,
        n_phi=n_phi,
        gate=gate,
        windows=revs,
        n_bar=1.0,
    )
    model, rec, map0 = run(sc)
    loss = map0 - rec.maps[-1]
    dt = sc.integrator["dt_s"]
    dm = revs * K_MILD * abs(V0 * fx * xi) * dt * 1e4  # scaled mass of the pulses
    # independent hand calculation: a material point at angle x is worn while inside the
    # patch [c - h, c + h] that moves by dphi centred on the record's angle c (midpoint rule):
    # time share = overlap of [x - dphi/2, x + dphi/2] with it
    c, h = s0 * dphi, a / R0
    th = np.linspace(c - h - dphi / 2, c + h + dphi / 2, 400001)
    dens = np.clip(np.minimum(th + dphi / 2, c + h) - np.maximum(th - dphi / 2, c - h), 0.0, None)
    dth = TWO_PI / n_phi
    seg = np.floor(th / dth).astype(int)
    share = np.bincount(seg, weights=dens, minlength=n_phi)[:n_phi]
    share /= share.sum()
    expected = dm * share / (RHO * 2 * b * R0 * dth)
    touched = np.nonzero(share)[0]
    assert list(touched) == [149, 150, 151]  # the pulse segment and its two neighbours
    assert np.all(loss[np.setdiff1d(np.arange(n_phi), touched)] == 0.0)
    np.testing.assert_allclose(loss[touched], expected[touched], rtol=1e-5)
    assert loss[150] > loss[149] > 0 and loss[150] > loss[151] > 0


# ------------------------------------------------------------------------------ (c) balance
record = st.tuples(
    st.floats(0.0, 1.5e5),  # N
    st.floats(-1e4, 1e4),  # Fx
    st.floats(-5e3, 5e3),  # Fy
    st.floats(-3e-3, 3e-3),  # xi
    st.floats(-3e-3, 3e-3),  # eta
    st.floats(3e-3, 9e-3),  # a
    st.floats(3e-3, 9e-3),  # b
    st.floats(-8e-3, 8e-3),  # y
    st.sampled_from([0.0, 1.0, 1.0]),
)


@settings(max_examples=8, deadline=None)
@given(
    table=st.lists(record, min_size=1, max_size=7),
    n_patches=st.integers(1, 2),
    law=st.sampled_from(["krause-poll", "archard"]),
    n_bar=st.sampled_from([1.0, 2.0]),
)
def test_mass_balance_and_monotone_wear(table, n_patches, law, n_bar):
    """rho * sum(dr) * segment area == c_w * sum(dm) to 1e-12; mass loss >= 0 and never
    decreasing; the radius never grows. Fixed band width, so the segment area is constant."""
    n_phi, band = 180, 0.03
    sc = build_model(
        table,
        n_phi=n_phi,
        n_patches=n_patches,
        law=law,
        n_bar=n_bar,
        width_mode="band",
        band_width_m=band,
        windows=4,
        steps_per_rev=180,
        patch_offset_rad=2.0,
    )
    model, rec, map0 = run(sc)
    area = band * R0 * TWO_PI / n_phi
    m = n_phi
    total_dm = 1e4 * sum(float(o[:m].sum()) for o in rec.obs)
    assert all(np.all(o >= 0.0) for o in rec.obs)
    removed = RHO * float((map0 - rec.maps[-1]).sum()) * area
    applied = 1e4 * sum(float(o[:m].sum()) for o in rec.obs[: int(len(rec.obs) // n_bar * n_bar)])
    assert removed == pytest.approx(applied, rel=1e-12, abs=1e-300)
    assert rec.mass[-1].sum() == pytest.approx(applied, rel=1e-12, abs=1e-300)
    assert total_dm >= applied
    prev_map, prev_mass = map0, np.zeros(m)
    for mp, ms in zip(rec.maps, rec.mass, strict=True):
        assert np.all(mp <= prev_map) and np.all(ms >= prev_mass)
        prev_map, prev_mass = mp, ms


# ------------------------------------------------------------------------------ (d) n-bar
ALPHA_BETA = 0.01  # relative wear per revolution times feedback gain


def _feedback_case(n_bar, steps_per_rev=180, revs=40, initial_amplitude_m=0.0, n_phi=180):
    fx, xi, b = -4000.0, 1e-3, 5e-3
    alpha = 1e4 * K_MILD * abs(V0 * fx * xi) / (RHO * 2 * b * V0)  # radius loss / rev [m]
    beta = ALPHA_BETA / alpha
    sc = build_model(
        [entry(fx=fx, xi=xi, b=b, a=9e-3)],
        steps_per_rev=steps_per_rev,
        n_phi=n_phi,
        n_bar=float(n_bar),
        beta_per_m=beta,
        windows=revs,
        initial_order=3 if initial_amplitude_m else 0,
        initial_amplitude_m=initial_amplitude_m,
    )
    model, rec, map0 = run(sc)
    return rec.maps[-1], alpha, beta


def test_feedback_is_explicit_euler_in_n_bar_and_converges():
    """Round wheel, frictional power proportional to 1 + beta dr: with the map updated every
    n-bar revolutions dr follows explicit Euler, 1 + beta dr = (1 - n-bar alpha beta)^(N/n-bar)
    (hand calculation, 1e-9), and converges to the continuous exp(-alpha beta N) at first order
    in n-bar (stated tolerance: error <= 0.6 n-bar alpha beta |dr|; measured 0.4, 2.1 and 4.3 %
    of the wear at n-bar = 1, 5, 10 for alpha beta = 0.01 per revolution)."""
    revs = 40
    cont = None
    errs = {}
    for n_bar in (1, 5, 10):
        dr, alpha, beta = _feedback_case(n_bar, revs=revs)
        euler = ((1.0 - n_bar * ALPHA_BETA) ** (revs // n_bar) - 1.0) / beta
        assert np.max(np.abs(dr / euler - 1.0)) < 1e-9
        cont = (math.exp(-ALPHA_BETA * revs) - 1.0) / beta
        errs[n_bar] = abs(dr.mean() - cont)
        assert errs[n_bar] <= 0.6 * n_bar * ALPHA_BETA * abs(cont)
    assert 1.8 < errs[10] / errs[5] < 2.3  # first order in n-bar
    assert errs[1] < errs[5] < errs[10]


def test_time_step_convergence_with_out_of_roundness():
    """Order-3 initial out-of-roundness with feedback: the observer samples the patch at the
    step start (left-point rule), so the map converges at first order in the time step.
    Halving the step shrinks the change by at least 0.6 each time, and at 240 steps per
    revolution the map is within 1 % of the wear depth of the half-step result (stated
    tolerance; the paper's 1e-4 s at 256 km/h is about 400 steps per revolution)."""
    maps = {}
    for steps in (120, 240, 480):
        dr, alpha, beta = _feedback_case(2, steps_per_rev=steps, revs=10, initial_amplitude_m=2e-5)
        maps[steps] = dr
    from railmbs.plugins.wear_frictional_power.out_of_roundness import harmonic_shape

    depth = float(np.max(harmonic_shape(180, 3, 2e-5) - maps[480]))
    d1 = float(np.abs(maps[120] - maps[240]).max())
    d2 = float(np.abs(maps[240] - maps[480]).max())
    assert d2 < 0.6 * d1
    assert d2 < 1e-2 * depth


# ------------------------------------------------------------------------------ equivariance
@settings(max_examples=4, deadline=None)
@given(shift=st.integers(1, 179))
def test_shifting_initial_out_of_roundness_shifts_the_wear_map(shift):
    """With feedback, an initial shape rotated by j segments gives the map rotated by j
    segments (the step grid is invariant: 2 steps per segment)."""
    n_phi = 180
    dth = TWO_PI / n_phi
    out = []
    for phase in (0.0, -3 * shift * dth):  # A cos(3 (phi - j dth)) = A cos(3 phi - 3 j dth)
        fx, xi, b = -4000.0, 1e-3, 5e-3
        sc = build_model(
            [entry(fx=fx, xi=xi, b=b, a=9e-3)],
            steps_per_rev=360,
            n_phi=n_phi,
            n_bar=2.0,
            beta_per_m=3e4,
            windows=6,
            initial_order=3,
            initial_amplitude_m=2e-5,
        )
        dmap = sc.vehicle.slow_states["radius_deviation_m.left"]
        from railmbs.plugins.wear_frictional_power.out_of_roundness import harmonic_shape

        dmap[:] = harmonic_shape(n_phi, 3, 2e-5, phase)
        model, rec, map0 = run(sc)
        out.append(map0 - rec.maps[-1])
    wear = out[0]
    np.testing.assert_allclose(np.roll(wear, shift), out[1], rtol=0, atol=1e-9 * wear.max())


def test_law_of_another_plugin_is_wired_by_name():
    """A law registered by another plugin ('test-linear') runs in the compiled observer (a
    copy of the observer kernel bound to the law's kernel); steady rolling matches eq. 18
    with its k."""
    fx, xi, b = -4000.0, 1e-3, 5e-3
    sc = build_model(
        [entry(fx=fx, xi=xi, b=b)],
        law="test-linear",
        law_parameters={"k_kg_per_j": 3e-9},
        n_bar=2.0,
        windows=4,
    )
    model, rec, map0 = run(sc)
    expected = 1e4 * 4 * 3e-9 * abs(V0 * fx * xi) / (RHO * 2 * b * V0)
    assert np.max(np.abs((map0 - rec.maps[-1]) / expected - 1.0)) < 1e-9
    group = [k for k in model.source.splitlines() if "import observe as _ok" in k]
    assert len(group) == 1 and "railmbs_generated_" in group[0], group
