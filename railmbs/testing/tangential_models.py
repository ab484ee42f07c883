"""Contract check of tangential contact models (:func:`railmbs.testing.check_tangential_model`).

:func:`check_tangential_model` runs hypothesis-based properties that every model registered
through ``railmbs_contact_models`` as a :class:`~railmbs.rail.contracts.TangentialContactModel`
must satisfy (sign convention: forces on the wheel oppose creepage):

1. antisymmetry: reversing all creepages reverses ``fx_n``, ``fy_n``, ``mz_n_m`` and keeps
   ``frictional_power_w``;
2. the frictional power is finite and ``>= 0``;
3. saturating models (``model.saturating``): ``hypot(fx, fy) <= mu N``;
4. the linear limit: for small pure longitudinal, lateral and spin creepage the forces match
   Kalker's linear theory ``Fx = -G ab C11 xi``, ``Fy = -G ab C22 eta - G (ab)^1.5 C23 phi``
   (Kalker 1967, coefficients of Kalker 1990) within ``rtol_linear``;
5. zero normal force (lifted wheel) gives zero forces, not NaN; zero creepage gives zero forces;
6. the compiled face: ``type(model).kernel`` is a module-level ``@njit`` function (the contact
   element calls it in the compiled loop) and returns what ``solve`` returns for the same inputs
   with ``model.parameters()``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from railmbs.rail.kalker import kalker_coefficients

_KEYS = ("fx_n", "fy_n", "mz_n_m", "frictional_power_w")


def _solve(model: Any, a, b, xi, eta, phi, n, mu, g, nu, v) -> dict[str, float]:
    out = model.solve(a, b, xi, eta, phi, n, mu, g, nu, v)
    for key in _KEYS:
        if key not in out:
            raise AssertionError(f"{type(model).__name__}.solve lacks key '{key}'")
    return out


def check_tangential_model(
    model: Any, max_examples: int = 40, rtol_linear: float = 0.02, atol_rel: float = 1e-9
) -> None:
    """Run the tangential-model contract on ``model`` (raises ``AssertionError`` on failure).

    Parameters
    ----------
    model : TangentialContactModel
        An instance with ``solve(a_m, b_m, xi, eta, phi_per_m, normal_force_n, mu,
        shear_modulus_pa, poisson, speed_m_s)``.
    max_examples : int
        Hypothesis examples per property.
    rtol_linear : float
        Relative tolerance of the small-creepage limit against Kalker's linear theory.
    atol_rel : float
        Absolute tolerance relative to ``mu N`` for the antisymmetry and saturation checks.
    """
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    cfg = settings(
        max_examples=max_examples,
        deadline=None,
        derandomize=True,
        suppress_health_check=list(HealthCheck),
    )
    geometry = st.tuples(
        st.floats(0.3, 3.3),  # a/b
        st.floats(3e-3, 9e-3),  # sqrt(ab) [m]
        st.floats(1e3, 1.5e5),  # N [N]
        st.floats(0.05, 0.6),  # mu
        st.floats(0.0, 0.5),  # poisson
    )
    g_pa = 8.2e10
    speed = 25.0

    def patch(geo):
        ratio, c, n, mu, nu = geo
        return c * math.sqrt(ratio), c / math.sqrt(ratio), n, mu, nu

    def normalised(geo, xn, en, pn):
        """Creepages from saturation-normalised values (1 ~ full slip in the linear law)."""
        a, b, n, mu, nu = patch(geo)
        c11, c22, c23 = kalker_coefficients(a / b, nu)
        xi = xn * mu * n / (g_pa * a * b * c11)
        eta = en * mu * n / (g_pa * a * b * c22)
        phi = pn * mu * n / (g_pa * (a * b) ** 1.5 * c23)
        return a, b, n, mu, nu, xi, eta, phi

    creep = st.floats(-5.0, 5.0)

    @cfg
    @given(geometry, creep, creep, creep)
    def antisymmetric_and_dissipative(geo, xn, en, pn):
        a, b, n, mu, nu, xi, eta, phi = normalised(geo, xn, en, pn)
        p = _solve(model, a, b, xi, eta, phi, n, mu, g_pa, nu, speed)
        m = _solve(model, a, b, -xi, -eta, -phi, n, mu, g_pa, nu, speed)
        scale = mu * n
        for key in ("fx_n", "fy_n"):
            assert abs(p[key] + m[key]) <= 1e-6 * scale + atol_rel * scale, (key, p, m)
        assert abs(p["mz_n_m"] + m["mz_n_m"]) <= 1e-6 * scale * math.sqrt(a * b), (p, m)
        pw = p["frictional_power_w"]
        assert math.isfinite(pw) and pw >= 0.0, p
        assert abs(pw - m["frictional_power_w"]) <= 1e-6 * max(pw, 1e-12) + 1e-9, (p, m)
        for key in _KEYS:
            assert math.isfinite(p[key]), (key, p)
        if getattr(model, "saturating", True):
            assert math.hypot(p["fx_n"], p["fy_n"]) <= scale * (1.0 + 1e-9), p

    @cfg
    @given(
        geometry,
        st.sampled_from(("xi", "eta", "phi")),
        st.floats(1e-5, 1e-3),
        st.sampled_from((-1.0, 1.0)),
    )
    def linear_limit(geo, which, size, sign):
        xn, en, pn = (sign * size if which == k else 0.0 for k in ("xi", "eta", "phi"))
        a, b, n, mu, nu, xi, eta, phi = normalised(geo, xn, en, pn)
        c11, c22, c23 = kalker_coefficients(a / b, nu)
        fx_lin = -g_pa * a * b * c11 * xi
        fy_lin = -g_pa * a * b * c22 * eta - g_pa * (a * b) ** 1.5 * c23 * phi
        p = _solve(model, a, b, xi, eta, phi, n, mu, g_pa, nu, speed)
        ref = math.hypot(fx_lin, fy_lin)
        err = math.hypot(p["fx_n"] - fx_lin, p["fy_n"] - fy_lin)
        assert err <= rtol_linear * ref, (which, p, fx_lin, fy_lin)

    @cfg
    @given(geometry, creep, creep, creep)
    def lifted_wheel(geo, xn, en, pn):
        a, b, n, mu, nu, xi, eta, phi = normalised(geo, xn, en, pn)
        p = _solve(model, a, b, xi, eta, phi, 0.0, mu, g_pa, nu, speed)
        assert all(p[k] == 0.0 for k in _KEYS), p
        z = _solve(model, a, b, 0.0, 0.0, 0.0, n, mu, g_pa, nu, speed)
        assert all(abs(z[k]) <= 1e-12 * mu * n for k in ("fx_n", "fy_n")), z
        assert np.isfinite([z[k] for k in _KEYS]).all(), z

    @cfg
    @given(geometry, creep, creep, creep)
    def compiled_equals_python(geo, xn, en, pn):
        a, b, n, mu, nu, xi, eta, phi = normalised(geo, xn, en, pn)
        p = _solve(model, a, b, xi, eta, phi, n, mu, g_pa, nu, speed)
        out = kernel(a, b, xi, eta, phi, n, mu, g_pa, nu, speed, par)
        assert len(out) == 5, f"{name}.kernel must return 5 values, got {len(out)}"
        for key, value in zip(_KEYS, out[:4]):
            assert math.isclose(value, p[key], rel_tol=1e-9, abs_tol=1e-9 * mu * n), (key, p, out)

    from railmbs.core.specialise import kernel_location

    name = type(model).__name__
    kernel = getattr(type(model), "kernel", None)
    if kernel is None:
        raise AssertionError(f"{name} has no compiled kernel (class attribute 'kernel')")
    kernel_location(kernel, f"tangential model {name}")
    par = np.asarray(model.parameters(), dtype=np.float64).reshape(-1)
    antisymmetric_and_dissipative()
    linear_limit()
    lifted_wheel()
    compiled_equals_python()
