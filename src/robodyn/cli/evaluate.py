"""`robodyn eval`: the model on numbers, forward dynamics, the torques of a tool wrench."""
from __future__ import annotations

import json

import numpy as np

from .common import (UserError, derive_model, finite_result, load_robot, parse_force, parse_sets,
                     parse_vector)


def register(sub) -> None:
    from . import helptext       # one wording of the shared help texts
    e = sub.add_parser(
        "eval", help="evaluate the model on numbers",
        description="Evaluate tau, D, C, G and friction at one state with the file's values "
                    "(overridden by --set); with --tau, solve forward dynamics for qdd.")
    e.add_argument("robot", help=helptext.ROBOT)
    e.add_argument("--q", nargs="+", required=True, metavar="Q", help=helptext.Q)
    e.add_argument("--qd", nargs="+", metavar="QD", help=helptext.QD)
    acc = e.add_mutually_exclusive_group()
    acc.add_argument("--qdd", nargs="+", metavar="QDD", help=helptext.QDD)
    acc.add_argument("--tau", nargs="+", metavar="TAU",
                     help=helptext.TAU + ": solve forward dynamics for qdd (instead of --qdd)")
    e.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helptext.SET)
    e.add_argument("--force", nargs="+", metavar="F",
                   help=helptext.FORCE + "; also report tau_force = J(q)^T F")
    e.add_argument("--force-order", default="book", choices=["book", "conventional"],
                   help=helptext.FORCE_ORDER)
    e.add_argument("--route", default="auto", choices=["auto", "symbolic", "rnea"],
                   help="symbolic: the closed-form model compiled to NumPy; rnea: numeric "
                        "recursive Newton-Euler; auto (default): symbolic up to 3 joints")
    e.add_argument("--json", action="store_true", help=helptext.JSON)
    e.set_defaults(run=cmd_eval)

    w = sub.add_parser(
        "wrench", help="joint torques tau = J^T F of a tool wrench",
        description="tau = J(q)^T F with J the geometric Jacobian of the tool frame (base "
                    "coordinates). F = [tx ty tz fx fy fz] (book order, moment first) or "
                    "[fx fy fz tx ty tz] (--force-order conventional).")
    w.add_argument("robot", help=helptext.ROBOT)
    w.add_argument("--q", nargs="+", required=True, metavar="Q", help=helptext.Q)
    w.add_argument("--force", nargs="+", required=True, metavar="F", help=helptext.FORCE)
    w.add_argument("--force-order", dest="order", default="book",
                   choices=["book", "conventional"], help=helptext.FORCE_ORDER)
    w.add_argument("--order", dest="order", action=helptext.DeprecatedAlias,
                   replacement="--force-order", choices=["book", "conventional"])
    w.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helptext.SET)
    w.add_argument("--json", action="store_true", help=helptext.JSON)
    w.set_defaults(run=cmd_wrench)


def cmd_eval(args) -> int:
    from ..numeric import NumericError
    robot = load_robot(args.robot)
    n = robot.n
    values = parse_sets(robot, args.set)
    q = parse_vector("q", args.q, n, robot.joints)
    qd = parse_vector("qd", args.qd, n, robot.joints)
    qdd = parse_vector("qdd", args.qdd, n, robot.joints)
    tau = parse_vector("tau", args.tau, n, robot.joints)
    qd = np.zeros(n) if qd is None else qd
    route = args.route if args.route != "auto" else ("symbolic" if n <= 3 else "rnea")
    try:
        num = numeric_model(robot, route, values)
        if tau is not None:
            qdd = num.forward_dynamics(q, qd, tau)
        result = num.evaluate(q, qd, qdd)
    except NumericError as exc:
        raise UserError(str(exc)) from None
    finite_result("eval", result)
    # round-off of exact cancellations (7e-15 where the model has 0) snapped to 0, relative
    # to each row's largest entry; every number stays within 1e-13 of that entry's size
    out = {k: (np.asarray(v) if k in ("q", "qd") else snap(np.asarray(v), JSON_SNAP)).tolist()
           for k, v in result.items()}
    if tau is not None:
        out["tau"] = tau.tolist()
    out["route"] = route
    if args.force is not None:
        from ..sim.cartesian import wrench_report
        wrench = wrench_report(robot, q, parse_force(args.force, args.force_order),
                               args.force_order, values)
        out.update(force=wrench["force"], force_order=args.force_order,
                   tau_force=wrench["tau"], jacobian=wrench["jacobian"])
        finite_result("eval --force", {"tau_force": out["tau_force"]})
    if args.json:
        print(json.dumps(out, allow_nan=False))
    else:
        print(eval_text(robot, out))
    return 0


def numeric_model(robot, route: str, values: dict):
    from ..numeric.symbolic import parameter_table
    parameter_table(robot, values)          # fail early, naming what is missing
    if route == "symbolic":
        return derive_model(robot.subs(values), "lagrange").numeric(values)
    from ..numeric.recursive import RecursiveNumeric
    return RecursiveNumeric(robot, values)


JSON_SNAP = 1e-13     # relative to the row: far below any physical digit, far above round-off
TEXT_SNAP = 1e-12     # the text shows 6 digits: snapping changes nothing it would show but -0, 7e-15


def snap(a: np.ndarray, rel: float) -> np.ndarray:
    """Entries below `rel` times their row's largest magnitude set to 0 (and -0 to 0)."""
    a = np.array(a, dtype=float)
    if a.ndim == 0 or a.size == 0:
        return a + 0.0
    scale = np.max(np.abs(a), axis=-1, keepdims=True)
    a = np.where(np.abs(a) <= rel * scale, 0.0, a)
    return a + 0.0                                  # -0.0 + 0.0 is 0.0


def _number(x: float) -> str:
    """6 significant digits, as a person writes them: 0.108, 12.5, -3, 1.2e-05; no -0."""
    return "0" if x == 0 else f"{x:.6g}"


def eval_text(robot, out: dict) -> str:
    names = [j.name for j in robot.joints]
    row = lambda v, rel=TEXT_SNAP: "".join(f"{_number(x):>14}" for x in snap(v, rel))  # noqa: E731
    lines = [f"{robot.name}  (route: {out['route']})",
             f"{'':10}" + "".join(f"{n:>14}" for n in names)]
    for key in ("q", "qd", "qdd", "tau", "C", "G", "friction", "tau_force"):
        if key in out:      # the given positions and velocities are shown as given
            lines.append(f"{key:>10}" + row(out[key], 0.0 if key in ("q", "qd") else TEXT_SNAP))
    lines.append("D =")
    lines += [f"{'':10}" + row(r) for r in out["D"]]
    return "\n".join(lines)


def cmd_wrench(args) -> int:
    from ..numeric.base import NumericError
    from ..sim.cartesian import wrench_report
    robot = load_robot(args.robot)
    values = parse_sets(robot, args.set)
    q = parse_vector("q", args.q, robot.n, robot.joints)
    force = parse_force(args.force, args.order)
    try:
        out = wrench_report(robot, q, force, args.order, values)
    except NumericError as exc:
        raise UserError(str(exc)) from None
    finite_result("wrench", {k: out[k] for k in ("tau", "jacobian") if k in out})
    if args.json:
        print(json.dumps(out, allow_nan=False))
        return 0
    names = [j.name for j in robot.joints]
    rows = (("tx", "ty", "tz", "fx", "fy", "fz") if args.order == "book"
            else ("fx", "fy", "fz", "tx", "ty", "tz"))
    lines = [f"{robot.name}: tau = J^T F  ({args.order} order: F = [{' '.join(rows)}])",
             f"{'':8}" + "".join(f"{nm:>12}" for nm in names),
             f"{'q':>8}" + "".join(f"{v:12.6g}" for v in out["q"]),
             f"{'tau':>8}" + "".join(f"{v:12.6g}" for v in out["tau"]),
             "J (base frame, rows " + " ".join(rows) + "):"]
    for r, row in zip(rows, out["jacobian"]):
        lines.append(f"{r:>8}" + "".join(f"{v:12.6g}" for v in row))
    p = np.array(out["tool"])[:3, 3]
    lines.append(f"tool point: {p[0]:.6g} {p[1]:.6g} {p[2]:.6g}")
    print("\n".join(lines))
    return 0
