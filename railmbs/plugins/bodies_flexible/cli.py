"""Command-line commands ``railmbs modes``, ``railmbs campbell`` and ``railmbs sid``."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from railmbs.core.errors import InputError
from railmbs.core.interfaces import Command

DEFAULT_MODEL = "ice1-ba14"
#: Axle-box springs [N/m] (x, y, z) of ``--supported`` for a geometry without supports: those of
#: the ICE 1 model of the paper (§3.1, studies_ice1/parameters.py).
DEFAULT_AXLEBOX_STIFFNESS_N_M = (3.884e6, 31.391e6, 1.22e6)


def _beam_models() -> dict:
    """Registered rotor models that are beam-level geometries (``railmbs_rotor_models``)."""
    from railmbs.core.registry import registry

    return {k: v for k, v in registry().rotor_models.items() if not k.endswith("-solid")}


def _model_options(p: argparse.ArgumentParser, sid: bool = True) -> None:
    BUILTIN_MODELS = _beam_models()  # noqa: N806

    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--model",
        default=None,
        help=f"built-in model ({', '.join(BUILTIN_MODELS)}; default {DEFAULT_MODEL})",
    )
    g.add_argument("--geometry", metavar="FILE.toml", help="rotor geometry TOML file")
    if sid:
        g.add_argument("--sid", metavar="FILE", help="SID file (ASCII or HDF5)")
    p.add_argument(
        "--supported",
        action="store_true",
        help="add the support springs (axle boxes) instead of free-free",
    )
    p.add_argument(
        "--element-length-m",
        type=float,
        default=0.05,
        help="largest beam element [m] (default 0.05)",
    )
    p.add_argument(
        "--wheel-radius-m",
        type=float,
        default=None,
        help="wheel radius for km/h -> rpm [m] (default: the model's, 0.46)",
    )


def load_fe(args: argparse.Namespace):
    """The RotorFEModel selected by ``--model`` / ``--geometry``."""
    from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
    from railmbs.plugins.bodies_flexible.beam.rotor_geometry import load_geometry

    BUILTIN_MODELS = _beam_models()  # noqa: N806

    if getattr(args, "geometry", None):
        geo = load_geometry(args.geometry)
    else:
        name = args.model or DEFAULT_MODEL
        if name not in BUILTIN_MODELS:
            raise InputError(
                f"--model: unknown model '{name}'; valid choices: "
                f"{', '.join(sorted(BUILTIN_MODELS))}"
            )
        geo = BUILTIN_MODELS[name]()
    if args.wheel_radius_m is not None:
        if not args.wheel_radius_m > 0:
            raise InputError(f"--wheel-radius-m must be > 0, got {args.wheel_radius_m!r}")
        geo.wheel_radius_m = args.wheel_radius_m
    fe = build_fe_model(geo, max_element_length_m=args.element_length_m)
    if args.supported and not fe.supports:
        # geometry without [[support]]: axle-box springs at both axle ends
        k6 = np.array([*DEFAULT_AXLEBOX_STIFFNESS_N_M, 0.0, 0.0, 0.0])
        fe.supports = [(fe.named_nodes["end_left"], k6), (fe.named_nodes["end_right"], k6)]
    return fe


def _mode_rows_fe(fe, speed_rad_s: float, supported: bool, fmax_hz: float) -> list[dict]:
    from railmbs.plugins.bodies_flexible.modes import modal_analysis, spin_basis, spinning_modes

    modal = modal_analysis(fe, supported=supported)
    if speed_rad_s == 0.0:
        modes = modal.elastic(fmax_hz)
    else:
        modes = [
            m for m in spinning_modes(spin_basis(modal), speed_rad_s, fmax_hz) if m.kind != "rigid"
        ]
    return [m.as_dict() for m in modes]


def _mode_rows_sid(path: str, speed_rad_s: float, fmax_hz: float) -> list[dict]:
    from railmbs.plugins.bodies_flexible.modes import label_for
    from railmbs.plugins.bodies_flexible.sid_ascii import read_sid
    from railmbs.plugins.bodies_flexible.sid_spin import sid_spinning_modes

    sid = read_sid(path)
    rows = []
    for m in sid_spinning_modes(sid, speed_rad_s):
        if m["frequency_hz"] > fmax_hz:
            continue
        label = (
            label_for(m["kind"], m["symmetry"], m["order"], m["plane"], m["whirl"])
            if m["kind"] != "unknown"
            else "mode"
        )
        rows.append(
            {
                "frequency_hz": m["frequency_hz"],
                "kind": m["kind"],
                "symmetry": m["symmetry"],
                "whirl": m["whirl"],
                "label": label,
                "plane": m["plane"] if m["whirl"] == "none" else "none",
            }
        )
    return rows


def _configure_modes(p: argparse.ArgumentParser) -> None:
    from railmbs.plugins.bodies_flexible.solid.solid_cli import add_solid_options

    _model_options(p)
    add_solid_options(p)  # --mesh, --element of the solid models (solid_cli.py)
    p.add_argument("--speed-rpm", type=float, default=0.0, help="spin speed [rpm] (default 0)")
    p.add_argument("--fmax-hz", type=float, default=300.0, help="list modes up to [Hz]")
    p.add_argument("--json", action="store_true", help="print JSON")


def _run_modes(args: argparse.Namespace) -> int:
    from railmbs.plugins.bodies_flexible.beam.campbell import rpm_to_rad_s
    from railmbs.plugins.bodies_flexible.solid.solid_cli import is_solid_model, run_solid_modes

    if is_solid_model(args):  # --model ice1-ba14-solid (solid_cli.py)
        return run_solid_modes(args)

    if not np.isfinite(args.speed_rpm) or args.speed_rpm < 0:
        raise InputError(f"--speed-rpm must be >= 0, got {args.speed_rpm!r}")
    omega = float(rpm_to_rad_s(args.speed_rpm))
    if args.sid:
        rows, name = _mode_rows_sid(args.sid, omega, args.fmax_hz), args.sid
    else:
        fe = load_fe(args)
        rows, name = _mode_rows_fe(fe, omega, args.supported, args.fmax_hz), fe.name
    if args.json:
        print(
            json.dumps(
                {
                    "model": name,
                    "speed_rpm": args.speed_rpm,
                    "supported": bool(args.supported),
                    "modes": rows,
                },
                indent=2,
            )
        )
    else:
        print(
            f"modes of {name} at {args.speed_rpm:g} rpm "
            f"({'supported' if args.supported else 'free-free'})"
        )
        for r in rows:
            print(f"  {r['frequency_hz']:9.2f} Hz  {r['label']}")
    return 0


def _configure_campbell(p: argparse.ArgumentParser) -> None:
    _model_options(p)
    sp = p.add_mutually_exclusive_group()
    sp.add_argument("--speed-kmh", default=None, help="START:STOP:STEP [km/h] (default 0:300:10)")
    sp.add_argument("--speed-rpm", default=None, help="START:STOP:STEP [rpm]")
    p.add_argument(
        "--all",
        action="store_true",
        help="all elastic modes below --fmax-hz instead of the paper's 7",
    )
    p.add_argument("--fmax-hz", type=float, default=300.0, help="upper frequency [Hz]")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="OUT.png", default=None, help="write the diagram")


def _run_campbell(args: argparse.Namespace) -> int:
    from railmbs.plugins.bodies_flexible.beam.campbell import (
        campbell_diagram,
        parse_range,
        plot_campbell,
        rpm_to_rad_s,
    )

    radius = args.wheel_radius_m
    fe = None
    if not args.sid:
        fe = load_fe(args)
        radius = fe.wheel_radius_m
    radius = radius or 0.46
    if args.speed_rpm is not None:
        rpm = parse_range(args.speed_rpm, "--speed-rpm")
        kmh = rpm_to_rad_s(rpm) * radius * 3.6
    else:
        kmh = parse_range(args.speed_kmh or "0:300:10", "--speed-kmh")
        rpm = kmh / 3.6 / radius * 60.0 / (2 * np.pi)
    if np.any(kmh < 0):
        raise InputError("campbell: speeds must be >= 0")
    omega = rpm_to_rad_s(rpm)
    if args.sid:
        modes, name = _sid_campbell(args.sid, omega, args.fmax_hz), args.sid
    else:
        tracks = campbell_diagram(
            fe,
            omega,
            supported=args.supported,
            mode_set="all" if args.all else "paper",
            fmax_hz=args.fmax_hz,
        )
        modes, name = [t.as_dict() for t in tracks], fe.name
    result = {
        "model": name,
        "wheel_radius_m": radius,
        "supported": bool(args.supported),
        "speed_rpm": [float(v) for v in rpm],
        "speed_kmh": [float(v) for v in kmh],
        "modes": modes,
    }
    if args.plot:
        plot_campbell(result, args.plot, f"Campbell diagram, {name}")
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"Campbell diagram of {name}: {len(rpm)} speeds, {rpm[0]:.0f}-{rpm[-1]:.0f} rpm")
        for m in modes:
            f = m["frequency_hz"]
            print(f"  {m['label']:<40s} {f[0]:8.2f} -> {f[-1]:8.2f} Hz")
        if args.plot:
            print(f"plot written to {args.plot}")
    return 0


def _sid_campbell(path: str, omega: np.ndarray, fmax_hz: float) -> list[dict]:
    from scipy.optimize import linear_sum_assignment

    from railmbs.plugins.bodies_flexible.beam.campbell import mac
    from railmbs.plugins.bodies_flexible.modes import label_for
    from railmbs.plugins.bodies_flexible.sid_ascii import read_sid
    from railmbs.plugins.bodies_flexible.sid_spin import sid_spinning_modes

    sid = read_sid(path)
    tracks = None
    for w in omega:
        cand = sid_spinning_modes(sid, float(w) if w > 0 else 1e-2)
        if tracks is None:
            tracks = [
                dict(m, frequency_hz=[m["frequency_hz"]])
                for m in cand
                if m["frequency_hz"] <= fmax_hz
            ]
            continue
        cost = 1 - mac(
            np.column_stack([t["shape"] for t in tracks]),
            np.column_stack([m["shape"] for m in cand]),
        )
        for r, c in zip(*linear_sum_assignment(cost), strict=True):
            tracks[r]["frequency_hz"].append(cand[c]["frequency_hz"])
            tracks[r]["shape"] = cand[c]["shape"]
    return [
        {
            "label": label_for(t["kind"], t["symmetry"], t["order"], "none", t["whirl"]),
            "kind": t["kind"],
            "symmetry": t["symmetry"],
            "whirl": t["whirl"],
            "frequency_hz": t["frequency_hz"],
        }
        for t in tracks
    ]


def _configure_sid(p: argparse.ArgumentParser) -> None:
    from railmbs.plugins.bodies_flexible.solid.solid_cli import (
        add_export_options,
        add_from_fe_parser,
    )

    sub = p.add_subparsers(dest="sid_command", metavar="{export,show,from-fe}")
    e = sub.add_parser("export", help="write the SID of a beam-level rotor model")
    _model_options(e, sid=False)
    e.add_argument("-o", "--output", required=True, help="output file (.sid ASCII, .h5 HDF5)")
    e.add_argument(
        "--modes",
        default="paper",
        help="'paper' (7 modes), 'all' (below --fmax-hz) or comma list of numbers/labels",
    )
    e.add_argument("--fmax-hz", type=float, default=300.0)
    e.add_argument("--markers", default=None, help="comma list of node names (default: all)")
    e.add_argument("--damping-ratio", type=float, default=0.0, help="modal damping ratio")
    e.add_argument("--no-geometric-stiffening", action="store_true")
    add_export_options(e)  # --mesh, --element for --model ice1-ba14-solid (solid_cli.py)
    s = sub.add_parser("show", help="summarise a SID file")
    s.add_argument("file")
    s.add_argument("--json", action="store_true")
    add_from_fe_parser(sub)  # sid from-fe (solid_cli.py)


def _run_sid(args: argparse.Namespace) -> int:
    from railmbs.plugins.bodies_flexible.solid.solid_cli import run_sid_from_fe

    if args.sid_command == "export":
        return _sid_export(args)
    if args.sid_command == "show":
        return _sid_show(args)
    if args.sid_command == "from-fe":
        return run_sid_from_fe(args)
    raise InputError("sid: choose a sub-command: export, show or from-fe")


def _sid_export(args: argparse.Namespace) -> int:
    from railmbs.plugins.bodies_flexible.fembs import rotor_to_sid
    from railmbs.plugins.bodies_flexible.sid_ascii import write_sid
    from railmbs.plugins.bodies_flexible.sid_hdf5 import write_sid_hdf5
    from railmbs.plugins.bodies_flexible.solid.solid_cli import is_solid_model, solid_sid_export

    if is_solid_model(args):  # --model ice1-ba14-solid (solid_cli.py)
        return solid_sid_export(args)
    fe = load_fe(args)
    sel = (
        args.modes
        if args.modes in ("paper", "all")
        else [s.strip() for s in args.modes.split(",") if s.strip()]
    )
    markers = None if not args.markers else [s.strip() for s in args.markers.split(",")]
    if not (np.isfinite(args.damping_ratio) and args.damping_ratio >= 0):
        raise InputError(f"--damping-ratio must be >= 0, got {args.damping_ratio!r}")
    sid = rotor_to_sid(
        fe,
        sel,
        args.fmax_hz,
        markers,
        args.supported,
        args.damping_ratio,
        not args.no_geometric_stiffening,
    )
    out = Path(args.output)
    if out.suffix.lower() in (".h5", ".hdf5"):
        write_sid_hdf5(sid, out)
    else:
        write_sid(sid, out)
    print(f"wrote {out}: {sid.nq} modes, {len(sid.nodes)} nodes, mass {sid.mass:.3f} kg")
    return 0


def sid_summary(sid) -> dict:
    """Mass, inertia, modes and nodes of a SID as plain data."""
    with np.errstate(invalid="ignore"):
        f = np.sqrt(np.diag(sid.k) / np.diag(sid.me)) / (2 * np.pi)
    return {
        "mass_kg": sid.mass,
        "nelastq": sid.nq,
        "md_cm_kg_m": sid.md_cm.tolist(),
        "inertia_kg_m2": sid.inertia.tolist(),
        "modes": [
            {"name": n, "frequency_hz": float(fi)} for n, fi in zip(sid.ielastq, f, strict=True)
        ],
        "nodes": [
            {"id": n.node_id, "name": n.name, "origin_m": n.origin.m0[:, 0].tolist()}
            for n in sid.nodes
        ],
        "blocks": sorted(sid.terms),
    }


def _sid_show(args: argparse.Namespace) -> int:
    from railmbs.plugins.bodies_flexible.sid_ascii import read_sid

    s = sid_summary(read_sid(args.file))
    if args.json:
        print(json.dumps(s, indent=2))
        return 0
    print(f"{args.file}: mass {s['mass_kg']:.4f} kg, {s['nelastq']} elastic coordinates")
    print(
        "  J0 diagonal [kg m^2]: "
        + ", ".join(f"{v[i]:.4f}" for i, v in enumerate(s["inertia_kg_m2"]))
    )
    for m in s["modes"]:
        print(f"  q: {m['frequency_hz']:9.3f} Hz  {m['name']}")
    for n in s["nodes"]:
        x = ", ".join(f"{v:.4f}" for v in n["origin_m"])
        print(f"  node {n['id']:4d} {n['name']:<20s} ({x}) m")
    print("  blocks: " + " ".join(s["blocks"]))
    return 0


COMMANDS = {
    "modes": Command(
        help="eigenmodes of a flexible wheelset/rotor (free or supported, spinning)",
        configure=_configure_modes,
        run=_run_modes,
    ),
    "campbell": Command(
        help="Campbell diagram (whirl frequencies over speed) of a rotor",
        configure=_configure_campbell,
        run=_run_campbell,
    ),
    "sid": Command(
        help="write (export) or inspect (show) SID files of flexible bodies",
        configure=_configure_sid,
        run=_run_sid,
    ),
}


def _solid_commands() -> dict:
    """``railmbs fe`` (solid models: CalculiX deck, matrix export), see solid_cli.py."""
    from railmbs.plugins.bodies_flexible.solid.solid_cli import FE_COMMAND

    return {"fe": FE_COMMAND}


COMMANDS.update(_solid_commands())
