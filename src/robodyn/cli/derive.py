"""`robodyn derive`, `robodyn report` and `robodyn models`: the closed-form model and its report."""
from __future__ import annotations

import json
import sys
from pathlib import Path

from .common import UserError, derive_model, load_robot, parse_sets, write_files


def register(sub) -> None:
    from . import helptext       # one wording of the shared help texts
    d = sub.add_parser(
        "derive", help="derive the closed-form dynamic model",
        description="Derive tau = D(q) qdd + C(q, qd) + G(q) + b(qd) in closed form and print "
                    "D, C and G (or, with --json, every term as SymPy-readable text).")
    d.add_argument("robot", help=helptext.ROBOT)
    d.add_argument("--method", default="auto",
                   choices=["auto", "lagrange", "newton-euler", "recursive"],
                   help=helptext.METHOD)
    d.add_argument("--json", action="store_true",
                   help="print one JSON object: q, qd, qdd, parameters, form, D, C, "
                        "coriolis_matrix, G, friction, tau (see docs/cli.md)")
    d.add_argument("--lang", choices=["en", "tr"],
                   help="the robot's name in this language where the file gives one per language")
    d.add_argument("--numeric", action="store_true",
                   help="substitute the file's values (and --set) before deriving")
    d.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help=helptext.SET + "; needs --numeric")
    d.set_defaults(run=cmd_derive)

    r = sub.add_parser(
        "report", help="write the step-by-step derivation",
        description="The derivation in the textbook's order and notation, as Markdown, "
                    "LaTeX or a self-contained HTML page, in English or Turkish.")
    r.add_argument("robot", help=helptext.ROBOT)
    r.add_argument("--lang", default="en", choices=["en", "tr"],
                   help="language of the text: en (English, default) or tr (Turkish)")
    r.add_argument("--format", default="md", choices=["md", "tex", "html"],
                   help="md (Markdown, default), tex (LaTeX document) or html "
                        "(self-contained page, MathML)")
    r.add_argument("--method", default="auto",
                   choices=["auto", "lagrange", "newton-euler", "recursive"],
                   help="auto (default): the textbook's Lagrange-Euler steps up to 3 joints, "
                        "the recursive form beyond; or lagrange, newton-euler, recursive")
    r.add_argument("-o", "--output", metavar="FILE",
                   help="output file (default: standard output)")
    r.set_defaults(run=cmd_report)

    m = sub.add_parser("models", help="list the shipped robot models",
                       description="One line per shipped model: name, joints, joint types, title.")
    m.set_defaults(run=cmd_models)


def cmd_derive(args) -> int:
    robot = load_robot(args.robot)
    if args.set and not args.numeric:
        raise UserError("--set needs --numeric (derive keeps symbols unless asked)")
    if args.numeric:
        overrides = parse_sets(robot, args.set)
        missing = [p for p in robot.missing_values() if p not in overrides]
        robot = robot.subs(overrides)
        if missing:
            print(f"robodyn: note: no value for {', '.join(missing)}; kept as symbols",
                  file=sys.stderr)
    model = derive_model(robot, args.method)
    if args.json:
        print(json.dumps(model.to_json(args.lang), indent=2, ensure_ascii=False))
    else:
        print(model)
    return 0


def cmd_report(args) -> int:
    from ..report.render import render
    robot = load_robot(args.robot)
    method = args.method
    if method == "auto":
        # the book's steps up to 3 joints; beyond, a report of expanded 6-joint closed forms
        # would run to megabytes (and minutes): the recursive form reads as the recursion
        from ..derive import AUTO_LAGRANGE_MAX_JOINTS
        method = "lagrange" if robot.n <= AUTO_LAGRANGE_MAX_JOINTS else "recursive"
    elif method in ("lagrange", "newton-euler") and robot.n > 3:
        print(f"robodyn: note: {method} on {robot.n} joints expands every entry (thousands of "
              "terms each; this takes a while and the report is long); --method auto shows "
              "the recursive form and the closed forms small enough to read", file=sys.stderr)
    model = derive_model(robot, method)
    text = render(model, lang=args.lang, fmt=args.format)
    if not args.output:
        sys.stdout.write(text)
        return 0
    out = Path(args.output)
    if out.is_dir():
        raise UserError(f"-o {out}: is a directory; give a file name")
    if out.exists() and not out.is_file():
        raise UserError(f"-o {out}: exists and is not a regular file")
    write_files(out.parent, {out.name: text})          # all or nothing
    print(f"wrote {out}", file=sys.stderr)
    return 0


def cmd_models(args) -> int:
    from ..robot.library import HERE, names
    from ..robot.parse import load_file
    for name in names():
        robot = load_file(HERE / f"{name}.yaml")
        kinds = "".join("R" if j.type == "revolute" else "P" for j in robot.joints)
        print(f"{name:<18} {robot.n} joints {kinds:<8} {robot.name}")
    return 0
