"""Contract checks for wear laws and a builder of consistent contact-patch records.

:func:`check_wear_law` verifies that a :class:`~railmbs.rail.contracts.WearLaw` behaves as the
slow-time-scale loop assumes:

* the compiled ``kernel`` and ``regime_kernel`` run on a record and the packed parameters;
* no slip (zero creepage, slip velocity and frictional power) gives zero mass loss;
* the rate is finite and non-negative for every finite record (also inconsistent, signed ones)
  and agrees with the Python reference ``mass_loss_rate`` (relative 1e-9);
* the rate is monotone non-decreasing in the load (normal force, tangential force, frictional
  power and pressure scaled together at fixed slip) and in frictional power at fixed normal
  force and slip; and in sliding (slip velocity and frictional power scaled together at fixed
  forces) unless the law declares ``monotone_in_sliding = False`` (e.g. the KTH Archard map).

Properties are checked with hypothesis (modest ``max_examples``, no deadline).
"""

from __future__ import annotations

import math

import numpy as np

from railmbs.core.errors import InputError
from railmbs.rail import contact_patch as cp

_REL = 1e-9


def operating_point_patch(
    normal_force_n: float,
    frictional_power_w: float,
    contact_area_m2: float,
    slip_velocity_m_s: float,
    speed_m_s: float,
    pressure_pa: float | None = None,
    item: str = "operating point",
) -> np.ndarray:
    """A consistent contact-patch record for one operating point.

    The slip is longitudinal: ``xi = v / V0``, ``eta = 0``, ``Fx = -P_R / v`` (force on the wheel
    opposing slip), so the paper's ``|V0 (Fx xi + Fy eta)|``, the record's frictional power and
    the FASTSIM-local power all equal ``P_R``. The patch is circular (``a = b = sqrt(A / pi)``);
    the pressure defaults to the Hertz maximum ``1.5 N / A``.

    Parameters
    ----------
    normal_force_n, frictional_power_w, contact_area_m2, slip_velocity_m_s, speed_m_s : float
        Normal force [N], frictional power [W], contact area [m^2], slip velocity [m/s] and
        rolling speed [m/s]; all finite and >= 0, speed > 0, slip > 0 when power > 0.
    pressure_pa : float, optional
        Contact pressure [Pa] for the record's ``PMAX_PA``.
    item : str
        Name used in error messages.
    """
    values = {
        "normal_force_n": normal_force_n,
        "frictional_power_w": frictional_power_w,
        "contact_area_m2": contact_area_m2,
        "slip_velocity_m_s": slip_velocity_m_s,
        "speed_m_s": speed_m_s,
    }
    if pressure_pa is not None:
        values["pressure_pa"] = pressure_pa
    for field, value in values.items():
        if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value)) or value < 0:
            raise InputError(f"{item}: field '{field}' must be a finite number >= 0, got {value!r}")
    if speed_m_s <= 0:
        raise InputError(f"{item}: field 'speed_m_s' must be > 0, got {speed_m_s!r}")
    if frictional_power_w > 0 and slip_velocity_m_s <= 0:
        raise InputError(
            f"{item}: field 'slip_velocity_m_s' must be > 0 when frictional power "
            f"is > 0 (frictional power needs slip), got {slip_velocity_m_s!r}"
        )
    if pressure_pa is None:
        pressure_pa = 1.5 * normal_force_n / contact_area_m2 if contact_area_m2 > 0 else 0.0
    semi = math.sqrt(contact_area_m2 / math.pi)
    fx = -frictional_power_w / slip_velocity_m_s if slip_velocity_m_s > 0 else 0.0
    return cp.make(
        normal_force_n=normal_force_n,
        fx_n=fx,
        fy_n=0.0,
        xi=slip_velocity_m_s / speed_m_s,
        eta=0.0,
        slip_velocity_m_s=slip_velocity_m_s,
        frictional_power_w=frictional_power_w,
        frictional_power_local_w=frictional_power_w,
        area_m2=contact_area_m2,
        a_m=semi,
        b_m=semi,
        pmax_pa=pressure_pa,
        speed_m_s=speed_m_s,
        mu=abs(fx) / normal_force_n if normal_force_n > 0 else 0.0,
        slip_area_share=1.0 if slip_velocity_m_s > 0 else 0.0,
        active=1.0 if normal_force_n > 0 else 0.0,
    )


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= _REL * max(abs(a), abs(b)) + 1e-300


def check_wear_law(law, max_examples: int = 40, shrink: bool = True) -> None:
    """Run the wear-law contract on ``law`` (an instance); raise AssertionError on a violation.

    Parameters
    ----------
    law : WearLaw
        Instance with ``kernel``, ``regime_kernel``, ``regimes``, ``parameters()`` and
        ``mass_loss_rate(patch)``.
    max_examples : int
        Hypothesis examples per property.
    shrink : bool
        Let hypothesis shrink a failing example (slower, clearer message).
    """
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import strategies as st

    name = getattr(law, "name", type(law).__name__)
    par = np.asarray(law.parameters(), dtype=np.float64)
    assert par.ndim == 1, f"{name}: parameters() must be a 1-D float array"
    kern, regk = law.kernel, law.regime_kernel
    assert kern is not None and regk is not None, f"{name}: kernel and regime_kernel required"
    n_regimes = len(law.regimes)
    sliding = bool(getattr(law, "monotone_in_sliding", True))
    phases = [Phase.explicit, Phase.reuse, Phase.generate] + ([Phase.shrink] if shrink else [])
    cfg = settings(
        max_examples=max_examples,
        deadline=None,
        derandomize=True,
        phases=phases,
        suppress_health_check=list(HealthCheck),
    )

    def rate(rec):
        return float(kern(rec, par))

    def point(n, p, area, v, v0, pressure):
        return operating_point_patch(n, p, area, v, v0, pressure)

    force = st.floats(0.0, 3e5)
    power = st.floats(0.0, 2e5)
    area = st.floats(1e-6, 1e-3)
    slip = st.floats(1e-6, 10.0)
    speed = st.floats(0.1, 130.0)
    pressure = st.floats(0.0, 6e9)
    scale = st.floats(0.0, 50.0)

    @cfg
    @given(force, area, speed, pressure)
    def no_slip(n, a, v0, pr):
        rec = point(n, 0.0, a, 0.0, v0, pr)
        assert rate(rec) == 0.0, f"{name}: mass loss {rate(rec)!r} without slip"
        assert law.mass_loss_rate(rec) == 0.0, f"{name}: reference non-zero without slip"

    @cfg
    @given(force, power, area, slip, speed, pressure)
    def consistent(n, p, a, v, v0, pr):
        rec = point(n, p, a, v, v0, pr)
        r, ref = rate(rec), float(law.mass_loss_rate(rec))
        assert math.isfinite(r) and r >= 0.0, f"{name}: rate {r!r} at {rec.tolist()}"
        assert _close(r, ref), f"{name}: kernel {r!r} != reference {ref!r} at {rec.tolist()}"
        reg = int(regk(rec, par))
        assert 0 <= reg < n_regimes, f"{name}: regime index {reg} outside 0..{n_regimes - 1}"

    field = st.floats(-1e6, 1e6)
    positive = st.floats(0.0, 1e6)

    @cfg
    @given(
        st.lists(field, min_size=cp.N_FIELDS, max_size=cp.N_FIELDS),
        positive,
        positive,
        st.sampled_from([0.0, 1.0]),
    )
    def raw(values, n, a, active):
        rec = np.array(values, dtype=float)
        rec[cp.NORMAL_FORCE_N] = n
        rec[cp.AREA_M2] = a * 1e-8
        rec[cp.ACTIVE] = active
        r, ref = rate(rec), float(law.mass_loss_rate(rec))
        assert math.isfinite(r) and r >= 0.0, f"{name}: rate {r!r} for record {rec.tolist()}"
        assert _close(r, ref), f"{name}: kernel {r!r} != reference {ref!r} at {rec.tolist()}"

    @cfg
    @given(force, power, area, slip, speed, pressure, scale, scale)
    def monotone_load(n, p, a, v, v0, pr, s1, s2):
        lo, hi = sorted((s1, s2))
        r_lo = rate(point(n * lo, p * lo, a, v, v0, pr * lo))
        r_hi = rate(point(n * hi, p * hi, a, v, v0, pr * hi))
        assert r_hi >= r_lo * (1 - 1e-12), f"{name}: not monotone in load: {r_lo!r} -> {r_hi!r}"

    @cfg
    @given(force, power, area, slip, speed, pressure, scale, scale)
    def monotone_power(n, p, a, v, v0, pr, s1, s2):
        lo, hi = sorted((s1, s2))
        r_lo = rate(point(n, p * lo, a, v, v0, pr))
        r_hi = rate(point(n, p * hi, a, v, v0, pr))
        assert r_hi >= r_lo * (1 - 1e-12), f"{name}: not monotone in power: {r_lo!r} -> {r_hi!r}"

    @cfg
    @given(force, power, area, slip, speed, pressure, scale, scale)
    def monotone_sliding(n, p, a, v, v0, pr, s1, s2):
        lo, hi = sorted((s1, s2))
        lo = max(lo, 1e-3)
        hi = max(hi, lo)
        r_lo = rate(point(n, p * lo, a, v * lo, v0, pr))
        r_hi = rate(point(n, p * hi, a, v * hi, v0, pr))
        assert r_hi >= r_lo * (1 - 1e-12), f"{name}: not monotone in sliding: {r_lo!r} -> {r_hi!r}"

    no_slip()
    consistent()
    raw()
    # deterministic grid: monotonicity along fixed log grids at fixed operating points,
    # independent of which examples hypothesis happens to draw
    grid = np.concatenate([[0.0], np.logspace(-3, 0, 25)])
    for n0, p0, a0, v0_, sp, pr0 in [
        (n_, p_, a_, 0.05, sp_, 1.2e9)
        for n_ in (1e4, 8e4)
        for p_ in (1e2, 1e4, 2e5)
        for a_ in (2e-5, 1.5e-4)
        for sp_ in (30.0, 71.0)
    ][:16]:
        r_p = [rate(point(n0, p0 * g, a0, v0_, sp, pr0)) for g in grid]
        assert all(b >= a * (1 - 1e-12) for a, b in zip(r_p, r_p[1:])), (
            f"{name}: not monotone in power at N={n0}, A={a0}: {r_p}"
        )
        r_l = [rate(point(n0 * g * 50, p0 * g * 50, a0, v0_, sp, pr0 * g * 50)) for g in grid]
        assert all(b >= a * (1 - 1e-12) for a, b in zip(r_l, r_l[1:])), (
            f"{name}: not monotone in load at N={n0}, A={a0}: {r_l}"
        )

    monotone_load()
    monotone_power()
    if sliding:
        monotone_sliding()
