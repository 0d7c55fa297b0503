"""`robodyn check ROBOT ANSWERS`: which of a student's entries are right, and why not.

Exit status: 0 every entry right, 1 some entry wrong, 2 bad input (the key named).
"""
from __future__ import annotations

import json

from .common import UserError, derive_model, load_robot

EXIT_WRONG = 1


def register(sub) -> None:
    from . import helptext       # one wording of the shared help texts
    c = sub.add_parser(
        "check", help="check hand-derived D, C, G, tau (and the book's steps) entry by entry",
        description="ANSWERS is a YAML file of KEY: expression (D11, C1, N12, G1, b1, tau1, "
                    "h2 as a 4-vector, A1, B1, J1 as matrices, D_1 link 1's share of D, c1 the "
                    "coupling matrix of joint 1, c1_23, I1, T0_2, T1_2) in the robot file's "
                    "expression syntax (theta1_d, d3_dd); 'shorthand: true' reads c1, s2, c12.")
    c.add_argument("robot", help=helptext.ROBOT)
    c.add_argument("answers", help="YAML file of answers: KEY: expression, one per entry")
    c.add_argument("--lang", default="en", choices=["en", "tr"],
                   help="language of the verdicts and hints: en (English, default) or tr "
                        "(Turkish)")
    c.add_argument("--method", default="auto",
                   choices=["auto", "lagrange", "newton-euler"],
                   help="auto: Lagrange-Euler up to 3 joints (every step of the book), "
                        "expanded Newton-Euler beyond")
    c.add_argument("--shorthand", action="store_true",
                   help="read c1, s2, c12 as in the book (as 'shorthand: true' in the file)")
    c.add_argument("--json", action="store_true",
                   help='print {"robot", "entries": {KEY: {status, expected, given, '
                        'difference, hint}}, "right", "wrong"}')
    c.set_defaults(run=cmd_check)


def check_robot(robot, answers, lang: str = "en", method: str = "auto",
                shorthand: bool | None = None, source: str | None = None):
    """The CheckResult of `answers` (a path, YAML text or a mapping); UserError for bad input.

    Shared by the command and the web workbench (robodyn.web)."""
    from ..check import AnswerError, parse_answers
    from ..check import check as check_model
    try:
        parse_answers(robot, answers, source, shorthand)     # bad input before any derivation
    except AnswerError as exc:
        raise UserError(str(exc)) from None
    if method == "auto":
        method = "lagrange" if robot.n <= 3 else "newton-euler"
    model = derive_model(robot, method)
    try:
        return check_model(model, answers, lang=lang, shorthand=shorthand, source=source)
    except AnswerError as exc:
        raise UserError(str(exc)) from None


def cmd_check(args) -> int:
    robot = load_robot(args.robot)
    result = check_robot(robot, _answers_path(args.answers), args.lang, args.method,
                         True if args.shorthand else None)
    if args.json:
        print(json.dumps(result.to_json(args.lang), indent=2, ensure_ascii=False))
    else:
        print(result.text(args.lang))
    return 0 if result.all_right else EXIT_WRONG


def _answers_path(text: str):
    from pathlib import Path
    path = Path(text)
    if not path.is_file():
        raise UserError(f"{text}: no such answers file")
    return path
