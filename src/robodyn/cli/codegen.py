"""`robodyn codegen FILE|NAME --lang c|python|octave|julia -o DIR`: standalone source, op counts."""
from __future__ import annotations

import re
import sys
from pathlib import Path

from .common import UserError, load_robot, parse_sets, write_files

LANG_CHOICES = ("c", "python", "octave", "julia")


def register(subparsers) -> None:
    from . import helptext       # one wording of the shared help texts
    p = subparsers.add_parser(
        "codegen", help="generate standalone C, Python, Octave or Julia code of the dynamics",
        description="Write inverse dynamics, mass matrix, Coriolis matrix and vector, gravity, "
                    "friction and forward dynamics as standalone source (common subexpressions "
                    "shared, the robot's numbers folded in) and print the operation counts.")
    p.add_argument("robot", help=helptext.ROBOT)
    p.add_argument("--lang", default="c", choices=LANG_CHOICES,
                   help="target language: c (default; .h and .c), python, octave (one .m "
                        "per function) or julia")
    p.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="folder to write into (created if missing)")
    p.add_argument("--prefix", help="prefix of the function and file names "
                                    "(default: the model's name, e.g. puma560_)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helptext.SET)
    p.add_argument("--route", default="auto", choices=["auto", "recursive", "symbolic"],
                   help="recursive: trace Newton-Euler / CRBA / LDL^T; symbolic: also derive the "
                        "closed form (numbers substituted) and keep, per function, the cheaper; "
                        "auto: symbolic up to 3 joints")
    p.add_argument("--no-search", action="store_true",
                   help="trace one formulation only (faster, slightly more operations)")
    p.set_defaults(run=cmd_codegen)


def default_prefix(source: str) -> str:
    stem = Path(source).stem if ("/" in source or Path(source).suffix) else source
    s = re.sub(r"[^0-9a-zA-Z]+", "_", stem).strip("_").lower() or "robot"
    if s[0].isdigit():
        s = "r" + s
    return s + "_"


def cmd_codegen(args) -> int:
    from ..numeric import NumericError
    from ..codegen.codemodel import ALL_FUNCTIONS, generate
    from ..codegen.printers import sources

    robot = load_robot(args.robot)
    values = parse_sets(robot, args.set)
    prefix = args.prefix if args.prefix is not None else default_prefix(args.robot)
    if prefix and not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", prefix):
        raise UserError(f"--prefix {prefix!r}: use letters, digits and underscores, "
                        "not starting with a digit")
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UserError(f"-o {out}: is a file; give a folder")
    try:
        source = robot
        if args.route == "symbolic" or (args.route == "auto" and robot.n <= 3):
            from ..numeric.symbolic import parameter_table
            parameter_table(robot, values)             # fail early, naming what is missing
            source = robot.subs(values).derive(method="newton-euler")
        cm = generate(source, values=values, search=not args.no_search,
                      functions=tuple(ALL_FUNCTIONS))
    except NumericError as exc:
        raise UserError(str(exc)) from None
    files = sources(cm, args.lang, prefix)
    for name in files:
        if (out / name).exists() and not (out / name).is_file():
            raise UserError(f"-o {out}: {out / name} exists and is not a regular file")
    for path in write_files(out, files):             # all files or none
        print(f"wrote {path}", file=sys.stderr)
    print(f"{robot.name}: {robot.n} joints, {args.lang}")
    print(cm.op_table())
    closed = [f.name for f in cm.functions.values() if f.route == "symbolic"]
    if closed:
        print(f"from the closed-form model (cheaper than the recursions): {', '.join(closed)}")
    ident = cm.functions.get("inverse_dynamics")
    if ident is not None:
        print(f"inverse dynamics: {ident.ops['flops']} flops per state "
              f"(a generic {robot.n}-joint RNEA is about {150 * robot.n} flops)")
    return 0


__all__ = ["register", "cmd_codegen", "default_prefix"]
