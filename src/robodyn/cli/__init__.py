"""The `robodyn` command: argument parsing and exit codes only; the work is in the library.

Exit status: 0 success, 2 bad input (message on stderr, no traceback, nothing written).
"""
from __future__ import annotations

import argparse
import importlib
import sys

from .common import EXIT_BAD_INPUT, UserError


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        return args.run(args)
    except UserError as exc:
        print(f"robodyn: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:
        return 0
    except OSError as exc:                  # an output path that cannot be written
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"robodyn: error: cannot write{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("robodyn: interrupted", file=sys.stderr)
        return 130


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="robodyn", description=(
        "Robot dynamics workbench: tau = D(q) qdd + C(q, qd) + G(q) + b(qd), "
        "derived in the textbook's notation, evaluated, reported."))
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return p


# each command module has register(subparsers); its commands raise UserError for bad input.
# The web front end, a layer above the command line, contributes its `serve` command by name.
COMMAND_MODULES = [
    "robodyn.cli.derive",
    "robodyn.cli.evaluate",
    "robodyn.cli.simulate",
    "robodyn.cli.sweep",
    "robodyn.cli.codegen",
    "robodyn.cli.urdf",
    "robodyn.cli.check",
    "robodyn.web.command",
]
