"""``railmbs report RESULT.h5 [--json] [--plots DIR]``: wheel out-of-roundness of a result.

Wheels are found by the slow-state naming convention of
:mod:`~railmbs.plugins.wear_frictional_power.process`: every slow state
``radius_deviation_m.<wheel>`` is a wheel's radius map (a bare ``radius_deviation_m``, as in the
demo scenario, is reported as wheel ``wheel``). With ``wear_info.<wheel>`` present the history is
given over the equivalent distance (simulated distance × c_w, paper §5.2); without it the
simulated distance ``V0 t`` is used and ``c_w`` is reported as null.

JSON (``--json``)::

    {"result": ..., "scenario": ..., "windows_complete": k,
     "wheels": {"<wheel>": {"mean_radius_loss_mm", "peak_to_peak_mm",
                            "order_amplitudes_mm" (orders 1..20, last window),
                            "order_phases_rad", "dominant_order", "largest_order_amplitude_mm",
                            "equivalent_distance_km", "c_w", "n_phi", "n_y", "mass_loss_kg",
                            "history": {"equivalent_distance_km": [...], "mean_radius_loss_mm",
                                        "peak_to_peak_mm", "dominant_order",
                                        "order_amplitudes_mm": [[...], ...]}}},
     "plots": [paths]}

The history has one entry per stored map: the initial map (row 0, distance 0) and the map after
each finished window.
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from railmbs.core.errors import InputError
from railmbs.plugins.wear_frictional_power.out_of_roundness import (
    MAX_ORDER,
    order_spectrum,
    plot_wear_development,
)
from railmbs.plugins.wear_frictional_power.process import (
    INFO_C_W,
    INFO_EQUIVALENT_DISTANCE_M,
    INFO_N_PHI,
    INFO_N_Y,
    INFO_PREFIX,
    INFO_UPDATES,
    MAP_PREFIX,
    MASS_PREFIX,
)

#: Slow-state name of a single, unnamed wheel's map (e.g. the demo scenario).
BARE_MAP = "radius_deviation_m"


def wheel_maps(result) -> dict[str, str]:
    """Wheel name -> slow-state name of its radius map in ``result``."""
    out: dict[str, str] = {}
    for name in sorted(result.slow_names()):
        if name.startswith(MAP_PREFIX) and len(name) > len(MAP_PREFIX):
            out[name[len(MAP_PREFIX) :]] = name
        elif name == BARE_MAP:
            out.setdefault("wheel", name)
    return out


def wheel_report(result, wheel: str, map_name: str) -> dict[str, Any]:
    """Report of one wheel (see module docstring); all lengths in mm, distances in km."""
    maps = np.asarray(result.slow(map_name), dtype=float)
    names = set(result.slow_names())
    info_name = INFO_PREFIX + wheel
    rows = maps.shape[0]
    if info_name in names:
        info = np.asarray(result.slow(info_name), dtype=float)
        n_phi, n_y = int(info[0, INFO_N_PHI]), int(info[0, INFO_N_Y])
        c_w: float | None = float(info[0, INFO_C_W])
        distance_m = info[:, INFO_EQUIVALENT_DISTANCE_M]
        updates: int | None = int(info[-1, INFO_UPDATES])
    else:
        n_phi, n_y = maps.shape[1], 1
        c_w, updates = None, None
        speed = float(result.model.get("speed_m_s", 0.0))
        t_end = result.window("t_end_s") if result.n_windows else np.zeros(0)
        distance_m = np.concatenate(([0.0], speed * np.asarray(t_end, dtype=float)))
    if n_phi * n_y != maps.shape[1] or n_phi < 3:
        raise InputError(
            f"result file '{result.path}': slow state '{map_name}' has {maps.shape[1]} entries, "
            f"not n_phi * n_y = {n_phi} * {n_y} with n_phi >= 3"
        )
    max_order = min(MAX_ORDER, (n_phi - 1) // 2)
    maps = maps.reshape(rows, n_phi, n_y).mean(axis=2)
    spectra = [order_spectrum(m, max_order) for m in maps]
    last = spectra[-1]
    mass_name = MASS_PREFIX + wheel
    mass = float(result.slow(mass_name)[-1].sum()) if mass_name in names else None
    out = last.as_dict()
    out.update(
        {
            "largest_order_amplitude_mm": 1e3 * float(last.amplitude_m.max()),
            "equivalent_distance_km": 1e-3 * float(distance_m[-1]),
            "c_w": c_w,
            "n_phi": n_phi,
            "n_y": n_y,
            "map_slow_state": map_name,
            "mass_loss_kg": mass,
            "updates": updates,
            "history": {
                "equivalent_distance_km": [1e-3 * float(d) for d in distance_m],
                "mean_radius_loss_mm": [1e3 * s.mean_radius_loss_m for s in spectra],
                "peak_to_peak_mm": [1e3 * s.peak_to_peak_m for s in spectra],
                "dominant_order": [int(s.dominant_order) for s in spectra],
                "order_amplitudes_mm": [[1e3 * float(a) for a in s.amplitude_m] for s in spectra],
            },
        }
    )
    return out


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def build_report(path: str | Path, plots_dir: str | Path | None = None) -> dict[str, Any]:
    """Report of every wheel in result file ``path``; plots into ``plots_dir`` if given."""
    from railmbs.core.results import Result

    result = Result(path)
    maps = wheel_maps(result)
    if not maps:
        raise InputError(
            f"result file '{path}': no radius maps (slow states '{MAP_PREFIX}<wheel>'); "
            "was the run made with wheel wear?"
        )
    wheels = {w: wheel_report(result, w, name) for w, name in maps.items()}
    plots: list[str] = []
    if plots_dir is not None:
        out_dir = Path(plots_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        for w, name in maps.items():
            rep = wheels[w]
            raw = np.asarray(result.slow(name), dtype=float)
            raw = raw.reshape(raw.shape[0], rep["n_phi"], rep["n_y"])
            target = out_dir / f"wear_{_safe(w)}.png"
            label = f"c_w = {rep['c_w']:g}" if rep["c_w"] is not None else "c_w unknown"
            fig = plot_wear_development(
                rep["history"]["equivalent_distance_km"],
                raw,
                path=target,
                title=f"wheel {w}: wear development ({label})",
            )
            del fig
            plots.append(str(target))
    return {
        "result": str(path),
        "scenario": result.scenario.get("name"),
        "windows_complete": result.n_windows,
        "wheels": wheels,
        "plots": plots,
    }


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``railmbs report``."""
    parser.add_argument("result", help="result HDF5 file of a run with wheel wear")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.add_argument(
        "--plots",
        metavar="DIR",
        default=None,
        help="write wear-development plots (polar shape, order amplitudes) into DIR",
    )


def run(args: argparse.Namespace) -> int:
    """Print the report."""
    rep = build_report(args.result, args.plots)
    if args.json:
        print(json.dumps(rep))
        return 0
    print(f"result {rep['result']} (scenario {rep['scenario']}): {rep['windows_complete']} windows")
    for w, r in rep["wheels"].items():
        amps = r["order_amplitudes_mm"]
        top = np.argsort(amps)[::-1][:3]
        orders = ", ".join(f"{i + 1}: {amps[i]:.4g}" for i in top)
        what = "equivalent" if r["c_w"] is not None else "simulated (c_w unknown)"
        print(f"  wheel {w}: {r['equivalent_distance_km']:.6g} km {what}")
        print(
            f"    mean radius loss {r['mean_radius_loss_mm']:.6g} mm, peak-to-peak "
            f"{r['peak_to_peak_mm']:.6g} mm, dominant order {r['dominant_order']}"
        )
        print(f"    largest order amplitudes [mm]: {orders}")
    for p in rep["plots"]:
        print(f"  plot: {p}")
    return 0


def result_metrics(result) -> dict[str, Any]:
    """Per-wheel wear figures of a result for sweep summaries (``railmbs_result_metrics``).

    ``<wheel>.mean_radius_loss_mm``, ``.peak_to_peak_mm``, ``.dominant_order``,
    ``.order_amplitudes_mm`` (orders 1..20, last window), ``.equivalent_distance_km``, and for
    the largest initial order ``.initial_order`` and ``.initial_order_growth_per_10000_km``
    (``ln(a_end / a_0)`` per 10^4 km equivalent distance).
    """
    out: dict[str, Any] = {}
    for wheel, map_name in wheel_maps(result).items():
        rep = wheel_report(result, wheel, map_name)
        h = rep["history"]
        out[f"{wheel}.mean_radius_loss_mm"] = rep["mean_radius_loss_mm"]
        out[f"{wheel}.peak_to_peak_mm"] = rep["peak_to_peak_mm"]
        out[f"{wheel}.dominant_order"] = rep["dominant_order"]
        out[f"{wheel}.order_amplitudes_mm"] = h["order_amplitudes_mm"][-1]
        out[f"{wheel}.equivalent_distance_km"] = rep["equivalent_distance_km"]
        if rep["equivalent_distance_km"] > 0:
            out[f"{wheel}.mean_radius_loss_mm_per_10000_km"] = (
                rep["mean_radius_loss_mm"] / rep["equivalent_distance_km"] * 1e4
            )
        a0 = np.array(h["order_amplitudes_mm"][0])
        dist = h["equivalent_distance_km"][-1]
        if a0.size and a0.max() > 1e-6 and dist > 0:
            n0 = int(np.argmax(a0)) + 1
            a1 = h["order_amplitudes_mm"][-1][n0 - 1]
            out[f"{wheel}.initial_order"] = n0
            out[f"{wheel}.initial_order_growth_per_10000_km"] = float(
                np.log(a1 / a0[n0 - 1]) / dist * 1e4
            )
    return out
