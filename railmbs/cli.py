"""The ``railmbs`` command line.

Core commands: ``plugins``, ``run``, ``resume``, ``sweep``. Plugins add sub-commands through the
``railmbs_cli_commands`` hook. Errors meant for users print one line and exit with code 2;
``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from railmbs.core.errors import NumericalInstabilityError, RailmbsError


def _cmd_plugins(args: argparse.Namespace) -> int:
    from railmbs.core.registry import registry

    reg = registry()
    data = {"plugins": [p.as_dict() for p in reg.plugins]}
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        for p in reg.plugins:
            print(f"{p.name} {p.version}")
            for kind, names in sorted(p.provides.items()):
                print(f"    {kind}: {', '.join(names)}")
    return 0


def _configure_run(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "scenario",
        nargs="?",
        default=None,
        help="scenario name (see 'railmbs plugins') or a scenario TOML file; "
        "default: the built-in default scenario",
    )
    parser.add_argument(
        "-o", "--output", default=None, help="result HDF5 file (default: <scenario>.h5)"
    )
    parser.add_argument(
        "--windows", type=int, default=None, help="number of slow-loop windows to run"
    )
    parser.add_argument(
        "--distance-km",
        type=float,
        default=None,
        help="equivalent distance to cover [km] (scenarios that define it)",
    )
    parser.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        default=None,
        help="override a scenario parameter (repeatable; VALUE as in TOML, e.g. "
        "spin=prescribed, brake_torque_n_m=2000)",
    )
    parser.add_argument("--overwrite", action="store_true", help="replace an existing result file")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def _cmd_run(args: argparse.Namespace) -> int:
    from railmbs.core.runner import run_command

    return run_command(args)


def _configure_resume(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("result", help="result HDF5 file of an interrupted or finished run")
    parser.add_argument(
        "--windows",
        type=int,
        default=None,
        help="total number of windows to reach (default: the run's own)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def _cmd_resume(args: argparse.Namespace) -> int:
    from railmbs.core.runner import resume_command

    return resume_command(args)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with core and plugin commands."""
    from railmbs import __version__
    from railmbs.core.registry import registry

    parser = argparse.ArgumentParser(
        prog="railmbs",
        description="Rail-vehicle dynamics with flexible wheelsets, wheel-rail contact and wear.",
    )
    parser.add_argument("--version", action="version", version=f"railmbs {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("plugins", help="list plugins, their versions and what they provide")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_plugins)

    p = sub.add_parser("run", help="run a scenario (slow-time-scale loop) into an HDF5 result")
    _configure_run(p)
    p.set_defaults(func=_cmd_run)

    p = sub.add_parser("resume", help="continue a run from its last finished window")
    _configure_resume(p)
    p.set_defaults(func=_cmd_resume)

    p = sub.add_parser(
        "sweep", help="parameter sweep or Monte Carlo study of a scenario (Dask or local processes)"
    )
    from railmbs.core import sweep

    sweep.configure(p)
    p.set_defaults(func=sweep.command)

    for name, command in sorted(registry().cli_commands.items()):
        p = sub.add_parser(name, help=command.help, description=command.help)
        command.configure(p)
        p.set_defaults(func=command.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``railmbs`` console script."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    if not debug:
        import warnings

        # warnings as one line each, naming what they are about (no source excerpt)
        warnings.formatwarning = lambda msg, cat, *a, **k: f"railmbs: warning: {msg}\n"
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return 2
        return int(args.func(args) or 0)
    except NumericalInstabilityError as exc:
        if debug:
            raise
        print(f"railmbs: error: {exc}", file=sys.stderr)
        return 3
    except RailmbsError as exc:
        if debug:
            raise
        print(f"railmbs: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("railmbs: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
