"""The `robodyn` command: argument parsing and exit codes only; the work is in the library.

Exit status: 0 success, 1 a simulation that failed or a check with wrong answers, 2 bad
input (message on stderr, no traceback, nothing written), 130 interrupted.
"""
from __future__ import annotations

import argparse
import importlib
import re
import sys

import numpy as np

from .common import EXIT_BAD_INPUT, OutputError, UserError


# packages of the optional extras (pyproject.toml) a command may need: module -> extra
OPTIONAL_EXTRAS = {"starlette": "web", "uvicorn": "web", "multipart": "web", "dask": "dask",
                   "distributed": "dask", "cvxpy": "identify", "clarabel": "identify",
                   "casadi": "casadi", "jax": "jax", "jaxlib": "jax"}


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        # overflow and 0/0 are reported by the checks at the boundaries, as errors naming
        # what overflowed; NumPy's own warnings would only precede them as noise
        with np.errstate(all="ignore"):
            return args.run(args)
    except (UserError, OutputError) as exc:
        print(f"robodyn: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except _user_facing_errors() as exc:      # a library's own report of bad input
        print(f"robodyn: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ModuleNotFoundError as exc:      # an optional extra that is not installed
        extra = OPTIONAL_EXTRAS.get((exc.name or "").split(".")[0])
        if extra is None:
            raise
        print(f"robodyn: error: this needs the optional package {exc.name}: "
              f"pip install 'robodyn[{extra}]'", file=sys.stderr)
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


def _user_facing_errors() -> tuple:
    """Errors the library raises for bad input (files, expressions, numbers): a command
    that forgot to translate one still exits 2 with its one-line message."""
    from ..numeric.base import NumericError
    from ..robot.expr import ExpressionError
    from ..robot.parse import RobotFileError
    return (NumericError, ExpressionError, RobotFileError)


# a value that starts with "-" but is a number or an expression, never an option:
# -1, -1e6, -2.5E-3, -.5, -pi/2, -(1+2), -sqrt(2), -inf
NEGATIVE_VALUE = re.compile(r"-(\d|\.\d|\(|pi\b|inf\b|[a-z]\w*\()", re.IGNORECASE)


class Parser(argparse.ArgumentParser):
    """argparse reads `--q -1e6` as an unknown option -1e6; here such words are values."""

    def _parse_optional(self, arg_string):
        if NEGATIVE_VALUE.match(arg_string) and arg_string not in self._option_string_actions:
            return None                     # a positional word: the value of a list option
        return super()._parse_optional(arg_string)


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__
    p = Parser(prog="robodyn", description=(
        "Robot dynamics workbench: tau = D(q) qdd + C(q, qd) + G(q) + b(qd), "
        "derived in the textbook's notation, evaluated, reported. Units are SI: "
        "rad or m per joint type, rad/s, N·m or N, s, kg."),
        epilog="Exit status: 0 success, 1 a simulation that failed or a check with wrong "
               "answers, 2 bad input, 130 interrupted. `robodyn COMMAND --help` describes "
               "each command; the repository's docs/cli.md describes all of them.")
    p.add_argument("--version", action="version", version=f"robodyn {__version__}",
                   help="print the version and exit")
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
    "robodyn.cli.identify",
    "robodyn.web.command",
]
