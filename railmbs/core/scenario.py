"""Scenarios: a vehicle, its slow processes and run settings, built by a named factory.

A plugin contributes ``name -> factory(**parameters) -> Scenario`` through
``railmbs_scenarios``. A scenario TOML file names a registered scenario and overrides its
parameters and run settings; every key carries its unit::

    scenario = "demo-wheel-wear"      # a registered scenario
    [parameters]                      # passed to the factory (its keyword arguments)
    speed_m_s = 30.0
    [run]
    windows = 20
    method = "rk4"                    # or "dopri5", "ros2" (stiff)
    dt_s = 1e-4
"""

from __future__ import annotations

import inspect
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from railmbs.core.errors import InputError
from railmbs.core.interfaces import SlowProcess
from railmbs.core.textfile import read_toml
from railmbs.core.vehicle import Vehicle

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

RUN_KEYS = {
    "settle_s": float,
    "windows": int,
    "window_s": float,
    "method": str,
    "dt_s": float,
    "rtol": float,
    "atol": float,
    "output_dt_s": float,
}


@dataclass
class Scenario:
    """Everything ``railmbs run`` needs.

    Attributes
    ----------
    name : str
        Registered scenario name.
    vehicle : Vehicle
    processes : list of SlowProcess
        Run once per window, in order; by default the vehicle's own
        (:attr:`railmbs.Vehicle.processes`, filled by builders such as ``"wheel_wear"``).
    window_s : float
        Length of one window of fast dynamics [s] (e.g. n-bar wheel revolutions).
    windows : int
        Number of windows of a full run.
    integrator : dict
        ``method`` (rk4 | dopri5 | ros2), ``dt_s`` or ``rtol``/``atol``.
    output_dt_s : float or None
        Interval of stored time-series outputs [s] (None: only window ends).
    parameters : dict
        The factory's keyword arguments (stored in results; used by ``resume``).
    distance_per_window_m : float
        Equivalent distance one window stands for [m] (progress and reports), 0 if none.
    report : callable or None
        ``report(result) -> dict`` summary printed at the end of a run.
    settle_s : float
        Time [s] integrated before window 0 (from ``-settle_s`` to 0) to let the initial
        transient decay; observers are reset afterwards and slow processes do not run.
    equilibrium : dict or None
        Keyword arguments of :func:`railmbs.core.statics.static_equilibrium`: when given, the
        run starts from the static (steady) equilibrium instead of the vehicle's initial state.
    """

    name: str
    vehicle: Vehicle
    processes: list[SlowProcess] = field(default_factory=list)
    window_s: float = 0.1
    windows: int = 10
    integrator: dict[str, Any] = field(default_factory=lambda: {"method": "rk4", "dt_s": 1e-4})
    output_dt_s: float | None = None
    parameters: dict[str, Any] = field(default_factory=dict)
    distance_per_window_m: float = 0.0
    report: Callable[[Any], dict[str, Any]] | None = None
    settle_s: float = 0.0
    equilibrium: dict[str, Any] | None = None

    def __post_init__(self) -> None:
        if not self.processes:
            self.processes = list(getattr(self.vehicle, "processes", []))

    def spec(self) -> dict[str, Any]:
        """JSON-serialisable recipe to rebuild this scenario (stored in results)."""
        return {
            "name": self.name,
            "parameters": self.parameters,
            "window_s": self.window_s,
            "windows": self.windows,
            "integrator": self.integrator,
            "output_dt_s": self.output_dt_s,
            "settle_s": self.settle_s,
            "equilibrium": self.equilibrium,
        }


def _check_parameter_types(
    sig: inspect.Signature, params: Mapping[str, Any], name: str, where: str
) -> None:
    """Numbers for parameters annotated ``int``/``float``: finite, whole for ``int``."""
    import math

    for key, value in params.items():
        p = sig.parameters.get(key)
        if p is None:
            continue
        ann = (
            p.annotation if isinstance(p.annotation, str) else getattr(p.annotation, "__name__", "")
        )
        kinds = {t.strip() for t in str(ann).split("|")}
        if not kinds & {"int", "float"} or value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            if "str" in kinds or "bool" in kinds:
                continue
            raise InputError(
                f"{where}: parameter '{key}' of scenario '{name}' must be a number, got {value!r}"
            )
        if not math.isfinite(value):
            raise InputError(
                f"{where}: parameter '{key}' of scenario '{name}' must be finite, got {value!r}"
            )
        if kinds & {"int"} and not kinds & {"float"} and value != int(value):
            raise InputError(
                f"{where}: parameter '{key}' of scenario '{name}' must be an integer, got {value!r}"
            )


def build(
    name: str, parameters: Mapping[str, Any] | None = None, where: str = "scenario"
) -> Scenario:
    """Build registered scenario ``name`` with ``parameters`` (validated against the factory)."""
    from railmbs.core.registry import registry

    factory = registry().get("scenarios", name)
    params = dict(parameters or {})
    sig = inspect.signature(factory)
    accepts_any = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in sig.parameters.values())
    if not accepts_any:
        valid = [p for p in sig.parameters]
        for key in params:
            if key not in valid:
                raise InputError(
                    f"{where}: unknown parameter '{key}' of scenario '{name}'; valid: {', '.join(valid)}"
                )
    _check_parameter_types(sig, params, name, where)
    scenario = factory(**params)
    if not isinstance(scenario, Scenario):
        raise InputError(
            f"scenario '{name}': factory returned {type(scenario).__name__}, not a Scenario"
        )
    scenario.parameters = params
    return scenario


def apply_run_settings(scenario: Scenario, run: Mapping[str, Any], where: str) -> None:
    """Override run settings from a ``[run]`` table (keys with units, see ``RUN_KEYS``)."""
    for key, value in run.items():
        if key not in RUN_KEYS:
            raise InputError(
                f"{where}: unknown key 'run.{key}'; valid: {', '.join(sorted(RUN_KEYS))}"
            )
        typ = RUN_KEYS[key]
        try:
            if typ in (int, float) and (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or value != value
                or value in (float("inf"), float("-inf"))
                or (typ is int and value != int(value))
            ):
                raise ValueError
            val = typ(value)
        except (TypeError, ValueError, OverflowError):
            raise InputError(
                f"{where}: key 'run.{key}' must be {typ.__name__}, got {value!r}"
            ) from None
        if typ in (int, float) and not val > 0:
            raise InputError(f"{where}: key 'run.{key}' must be > 0, got {value!r}")
        if key == "windows":
            scenario.windows = val
        elif key == "window_s":
            scenario.window_s = val
        elif key == "output_dt_s":
            scenario.output_dt_s = val
        elif key == "settle_s":
            scenario.settle_s = val
        else:
            if key == "method" and val not in ("rk4", "dopri5", "ros2"):
                raise InputError(
                    f"{where}: key 'run.method' must be 'rk4', 'dopri5' or 'ros2', got {value!r}"
                )
            scenario.integrator[key] = val


def parse_overrides(items: Sequence[str] | None, where: str = "run: --set") -> dict[str, Any]:
    """``KEY=VALUE`` strings to a parameter mapping; VALUE is read as a TOML value
    (``1e-4``, ``true``, ``"band"``), a bare word as a string."""
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, raw = str(item).partition("=")
        key = key.strip()
        if not sep or not key:
            raise InputError(f"{where}: expected KEY=VALUE, got {item!r}")
        try:
            value = tomllib.loads(f"v = {raw.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw.strip()
        out[key] = value
    return out


def load(name_or_file: str, overrides: Mapping[str, Any] | None = None) -> Scenario:
    """A scenario from a registered name or a TOML file; ``overrides`` replace parameters."""
    overrides = dict(overrides or {})
    path = Path(name_or_file)
    if path.suffix.lower() == ".toml" or path.exists():
        data = read_toml(path, "scenario file")
        allowed = {"scenario", "parameters", "run"}
        for key in data:
            if key not in allowed:
                raise InputError(
                    f"scenario file '{path}': unknown key '{key}'; valid: {', '.join(sorted(allowed))}"
                )
        if "scenario" not in data:
            raise InputError(
                f"scenario file '{path}': missing key 'scenario' (a registered scenario name)"
            )
        params = dict(data.get("parameters", {}))
        params.update(overrides)
        try:
            scen = build(str(data["scenario"]), params, where=f"scenario file '{path}'")
        except InputError as exc:  # name the file in errors raised by the factory too
            msg = str(exc)
            raise InputError(
                msg if str(path) in msg else f"scenario file '{path}': {msg}"
            ) from None
        apply_run_settings(scen, data.get("run", {}), f"scenario file '{path}'")
        scen.parameters = params
        scen.run_overrides = dict(data.get("run", {}))  # type: ignore[attr-defined]
        return scen
    return build(name_or_file, overrides, where=f"scenario '{name_or_file}'")


def rebuild(spec: Mapping[str, Any]) -> Scenario:
    """Rebuild a scenario from :meth:`Scenario.spec` (for ``resume``)."""
    scen = build(spec["name"], spec.get("parameters", {}), where="result file")
    scen.window_s = float(spec["window_s"])
    scen.windows = int(spec["windows"])
    scen.integrator = dict(spec["integrator"])
    scen.output_dt_s = spec.get("output_dt_s")
    if "settle_s" in spec:  # results written before settle_s was stored keep the factory's
        scen.settle_s = float(spec["settle_s"])
    if "equilibrium" in spec:
        scen.equilibrium = spec["equilibrium"]
    return scen
