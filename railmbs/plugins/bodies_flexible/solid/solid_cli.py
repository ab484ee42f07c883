"""Command-line parts for solid FE models and FE import.

* ``railmbs modes --model ice1-ba14-solid [--mesh coarse|medium|fine] [--element hex20|hex8]
  [--json]``
* ``railmbs sid export --model ice1-ba14-solid [--mesh ...] -o ice.sid``
* ``railmbs sid from-fe --mass M.mtx --stiffness K.mtx --nodes nodes.csv -o out.sid``
* ``railmbs fe export-calculix --model ice1-ba14-solid [--mesh ...] -o model.inp
  [--run]``, ``railmbs fe export-matrices ... --format mtx|hb -o DIR``
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from railmbs.core.errors import InputError
from railmbs.core.interfaces import Command

SOLID_MODELS = ("ice1-ba14-solid",)


def add_solid_options(p: argparse.ArgumentParser) -> None:
    """``--mesh`` and ``--element`` for the solid models."""
    p.add_argument(
        "--mesh",
        default="medium",
        choices=("coarse", "medium", "fine"),
        help="mesh of a solid model (default medium)",
    )
    p.add_argument(
        "--element",
        default="hex20",
        choices=("hex20", "hex8"),
        help="solid element: 20-node (default) or 8-node hexahedra",
    )


def is_solid_model(args: argparse.Namespace) -> bool:
    return getattr(args, "model", None) in SOLID_MODELS


def _build(args: argparse.Namespace, tie_rims: bool = True):
    from railmbs.plugins.bodies_flexible.solid import require_scikit_fem

    require_scikit_fem("--model " + str(getattr(args, "model", "solid")))
    from railmbs.plugins.bodies_flexible.solid.solid_wheelset import build_solid_wheelset

    return build_solid_wheelset(
        mesh=getattr(args, "mesh", "medium"),
        element_type=getattr(args, "element", "hex20"),
        tie_rims=tie_rims,
        name=args.model,
    )


def _no_spin(args: argparse.Namespace) -> None:
    if getattr(args, "speed_rpm", 0.0):
        raise InputError(
            "--speed-rpm: solid models are analysed at standstill; export a SID "
            "(railmbs sid export --model ice1-ba14-solid) and use --sid FILE"
        )
    if getattr(args, "supported", False):
        raise InputError("--supported: solid models are analysed free-free")


def run_solid_modes(args: argparse.Namespace) -> int:
    """``railmbs modes --model ice1-ba14-solid``."""
    from railmbs.plugins.bodies_flexible.solid.solid_wheelset import solid_modal_analysis

    _no_spin(args)
    model = _build(args)
    modal = solid_modal_analysis(model)
    rows = [m.as_dict() for m in modal.elastic(args.fmax_hz)]
    if args.json:
        out = {
            "model": model.name,
            "mesh": args.mesh,
            "element": args.element,
            "dofs": int(model.fe.n_dof),
            "speed_rpm": 0.0,
            "supported": False,
            "modes": rows,
        }
        print(json.dumps(out, indent=2))
    else:
        print(
            f"modes of {model.name} ({args.mesh} mesh, {args.element}, {model.fe.n_dof} DOF, "
            "rims tied, free-free)"
        )
        for r in rows:
            print(f"  {r['frequency_hz']:9.2f} Hz  {r['label']}")
    return 0


def add_export_options(p: argparse.ArgumentParser) -> None:
    """Options of ``sid export`` for solid models."""
    add_solid_options(p)


def solid_sid_export(args: argparse.Namespace) -> int:
    """``railmbs sid export --model ice1-ba14-solid``."""
    from railmbs.plugins.bodies_flexible.solid.solid_wheelset import solid_wheelset_sid

    _no_spin(args)
    model = _build(args)
    sel = (
        args.modes
        if args.modes in ("paper", "all")
        else [s.strip() for s in args.modes.split(",") if s.strip()]
    )
    markers = None if not args.markers else [s.strip() for s in args.markers.split(",")]
    if not (np.isfinite(args.damping_ratio) and args.damping_ratio >= 0):
        raise InputError(f"--damping-ratio must be >= 0, got {args.damping_ratio!r}")
    sid = solid_wheelset_sid(model, None, sel, args.fmax_hz, markers, args.damping_ratio)
    _write_sid(sid, args.output)
    return 0


def _write_sid(sid, output: str) -> None:
    from railmbs.plugins.bodies_flexible.sid_ascii import write_sid
    from railmbs.plugins.bodies_flexible.sid_hdf5 import write_sid_hdf5

    out = Path(output)
    if out.suffix.lower() in (".h5", ".hdf5"):
        write_sid_hdf5(sid, out)
    else:
        write_sid(sid, out)
    print(f"wrote {out}: {sid.nq} modes, {len(sid.nodes)} nodes, mass {sid.mass:.3f} kg")


# ----------------------------------------------------------------------- sid from-fe
def add_from_fe_parser(sub) -> None:
    """The ``sid from-fe`` sub-command parser."""
    f = sub.add_parser("from-fe", help="SID from imported FE mass/stiffness matrices")
    f.add_argument("--mass", required=True, help="mass matrix (.mtx, Harwell-Boeing, Abaqus)")
    f.add_argument("--stiffness", required=True, help="stiffness matrix (same forms)")
    f.add_argument("--nodes", required=True, help="node table CSV (node, x_m, y_m, z_m, ...)")
    f.add_argument("-o", "--output", required=True, help="output SID (.sid ASCII, .h5 HDF5)")
    f.add_argument(
        "--modes",
        default="all",
        help="'all' (elastic modes below --fmax-hz), 'paper' (classified wheelset) or a "
        "comma list of numbers/labels",
    )
    f.add_argument("--fmax-hz", type=float, default=300.0)
    f.add_argument("--n-modes", type=int, default=26, help="modes computed (rigid included)")
    f.add_argument("--damping-ratio", type=float, default=0.0)


def run_sid_from_fe(args: argparse.Namespace) -> int:
    """``railmbs sid from-fe``."""
    from railmbs.plugins.bodies_flexible.solid.fe_import import imported_sid, load_fe_model

    model = load_fe_model(args.mass, args.stiffness, args.nodes)
    sel = (
        args.modes
        if args.modes in ("paper", "all")
        else [s.strip() for s in args.modes.split(",") if s.strip()]
    )
    sid = imported_sid(model, sel, args.fmax_hz, args.n_modes, args.damping_ratio)
    _write_sid(sid, args.output)
    return 0


# ---------------------------------------------------------------------------- fe ...
def _configure_fe(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="fe_command", metavar="{export-calculix,export-matrices}")
    c = sub.add_parser("export-calculix", help="CalculiX *FREQUENCY deck of a solid model")
    c.add_argument("--model", default=SOLID_MODELS[0], help=f"solid model ({SOLID_MODELS[0]})")
    add_solid_options(c)
    c.add_argument("-o", "--output", required=True, help="deck file (.inp)")
    c.add_argument("--n-modes", type=int, default=20, help="eigenfrequencies requested")
    c.add_argument("--run", action="store_true", help="run ccx and compare with railmbs")
    c.add_argument("--json", action="store_true")
    m = sub.add_parser("export-matrices", help="M, K and node table of a solid model")
    m.add_argument("--model", default=SOLID_MODELS[0], help=f"solid model ({SOLID_MODELS[0]})")
    add_solid_options(m)
    m.add_argument("--format", default="mtx", choices=("mtx", "hb"), help="Matrix Market or HB")
    m.add_argument("-o", "--output", required=True, help="output directory")


def _check_model(args: argparse.Namespace) -> None:
    if args.model not in SOLID_MODELS:
        raise InputError(
            f"--model: unknown solid model '{args.model}'; valid choices: {', '.join(SOLID_MODELS)}"
        )


def _run_fe(args: argparse.Namespace) -> int:
    if args.fe_command == "export-calculix":
        return _export_calculix(args)
    if args.fe_command == "export-matrices":
        return _export_matrices(args)
    raise InputError("fe: choose a sub-command: export-calculix or export-matrices")


def _export_calculix(args: argparse.Namespace) -> int:
    from railmbs.plugins.bodies_flexible.solid.solid_calculix import (
        run_calculix,
        write_calculix_deck,
    )
    from railmbs.plugins.bodies_flexible.solid.solid_fe import sparse_modes

    _check_model(args)
    model = _build(args, tie_rims=False)
    path = write_calculix_deck(model.solid, args.output, args.n_modes)
    if not args.run:
        print(
            f"wrote {path}: {len(model.solid.elements)} elements, {model.solid.n_nodes} nodes "
            "(free-free, rims not tied)"
        )
        return 0
    f_ccx = run_calculix(model.solid, args.n_modes)
    w, _ = sparse_modes(model.solid.stiffness, model.solid.mass, args.n_modes)
    f_rm = w / (2 * np.pi)
    n = min(len(f_ccx), len(f_rm))
    el = f_rm[:n] > 1.0
    dev = np.abs(f_ccx[:n][el] - f_rm[:n][el]) / f_rm[:n][el]
    res = {
        "deck": str(path),
        "dofs": int(model.solid.n_dof),
        "railmbs_hz": [float(v) for v in f_rm[:n]],
        "calculix_hz": [float(v) for v in f_ccx[:n]],
        "max_rel_deviation": float(dev.max()) if dev.size else 0.0,
    }
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        for a, b in zip(f_rm[:n], f_ccx[:n], strict=True):
            print(f"  railmbs {a:10.3f} Hz   CalculiX {b:10.3f} Hz")
        print(f"max relative deviation (elastic modes): {res['max_rel_deviation']:.2e}")
    return 0


def _export_matrices(args: argparse.Namespace) -> int:
    from railmbs.plugins.bodies_flexible.solid.fe_import import export_solid_model

    _check_model(args)
    model = _build(args, tie_rims=False)
    files = export_solid_model(model, args.output, args.format)
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


FE_COMMAND = Command(
    help="solid FE models: CalculiX deck (export-calculix), matrices (export-matrices)",
    configure=_configure_fe,
    run=_run_fe,
)
