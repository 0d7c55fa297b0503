"""`robodyn identify` and `robodyn excite`: parameters from measured motion, and motion to measure.

    robodyn identify ROBOT --base-parameters [--json] [--numeric-only] [--set NAME=VALUE]
    robodyn identify ROBOT DATA.csv -o OUT [--method ols|wls|feasible] [--cutoff HZ]
        [--com-bound R] [--exact] [--set NAME=VALUE]
    robodyn excite ROBOT -o traj.csv [--duration T] [--harmonics K] [--base-frequency F]
        [--lower Q ..] [--upper Q ..] [--velocity-limits V ..] [--rate HZ] [--maxiter N]
"""
from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path

from .common import UserError, load_robot, parse_numbers, parse_sets


def register(subparsers) -> None:
    from . import helptext       # one wording of the shared help texts
    s = subparsers.add_parser(
        "identify", help="base parameters; identify a physical robot file from measured motion",
        description="With --base-parameters: the identifiable combinations of the standard "
                    "inertial parameters. With DATA.csv (t, q_*, optional qd_*/qdd_*, tau_*): "
                    "least-squares base parameters with standard deviations and, by default, a "
                    "physically consistent robot file OUT/identified.yaml.")
    s.add_argument("robot", help=helptext.ROBOT)
    s.add_argument("data", nargs="?", help="measured motion, CSV in `simulate`'s format")
    s.add_argument("--base-parameters", action="store_true",
                   help="print the base parameters of ROBOT and exit")
    s.add_argument("--json", action="store_true", help="--base-parameters as JSON")
    s.add_argument("--numeric-only", action="store_true",
                   help="--base-parameters: skip the exact coefficients (faster)")
    s.add_argument("-o", "--output", metavar="OUT", help="output folder (created if missing)")
    s.add_argument("--method", default="feasible", choices=["ols", "wls", "feasible"],
                   help="least squares, weighted least squares, or a physically consistent "
                        "full set (default)")
    s.add_argument("--cutoff", type=float, metavar="HZ",
                   help="low-pass cutoff for differentiating q (default: from the data)")
    s.add_argument("--com-bound", type=float, metavar="R",
                   help="each link's mass within R metres of its frame origin (default: the "
                        "arm's reach)")
    s.add_argument("--exact", action="store_true",
                   help="base_parameters.csv with exact expressions (slower)")
    s.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helptext.SET)
    s.set_defaults(run=cmd_identify)

    e = subparsers.add_parser(
        "excite", help="design an exciting trajectory (Fourier series) for identification",
        description="A finite Fourier series trajectory minimising the condition number of the "
                    "base regressor within joint and velocity limits; written as simulate's CSV "
                    "(t, q_*, qd_*, tau_*, energy) with a PNG plot beside it.")
    e.add_argument("robot", help=helptext.ROBOT)
    e.add_argument("-o", "--output", required=True, metavar="traj.csv",
                   help="the trajectory CSV to write (its PNG plot goes beside it)")
    e.add_argument("--duration", type=float, default=10.0, metavar="T",
                   help="length of the trajectory in s (default 10)")
    e.add_argument("--harmonics", type=int, default=5, metavar="K", help="default 5")
    e.add_argument("--base-frequency", type=float, default=0.1, metavar="F",
                   help="Hz (default 0.1: one period in 10 s)")
    e.add_argument("--lower", nargs="+", metavar="Q",
                   help="lower joint limits, rad or m, one per joint ('none': no limit)")
    e.add_argument("--upper", nargs="+", metavar="Q",
                   help="upper joint limits, rad or m, one per joint ('none': no limit)")
    e.add_argument("--velocity-limits", nargs="+", metavar="V",
                   help="|q̇| limits: one value or one per joint (default 2 rad/s, 0.5 m/s)")
    e.add_argument("--rate", type=float, default=200.0, metavar="HZ",
                   help="samples per second in the CSV, Hz (default 200)")
    e.add_argument("--maxiter", type=int, default=40, metavar="N",
                   help="optimiser iterations (default 40)")
    e.add_argument("--seed", type=int, default=0,
                   help="seed of the optimiser's random start (default 0: reproducible)")
    e.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helptext.SET)
    e.add_argument("--no-plot", action="store_true", help="write the CSV only, no PNG plot")
    e.set_defaults(run=cmd_excite)


def cmd_identify(args) -> int:
    from ..identify import (BaseParameterError, DataError, IdentificationError, base_parameters,
                            identify)
    robot = load_robot(args.robot)
    values = parse_sets(robot, args.set)
    try:
        if args.base_parameters or args.data is None:
            if args.data is not None:
                raise UserError("--base-parameters takes no DATA file")
            if not args.base_parameters:
                raise UserError("give DATA.csv to identify, or --base-parameters")
            base = base_parameters(robot, values, exact=not args.numeric_only)
            _print_base(base, args.json)
            return 0
        if not args.output:
            raise UserError("identify DATA.csv needs -o OUT (a folder)")
        if args.cutoff is not None and not args.cutoff > 0:
            raise UserError(f"--cutoff {args.cutoff:g}: must be a positive frequency in Hz")
        if args.com_bound is not None and not args.com_bound > 0:
            raise UserError(f"--com-bound {args.com_bound:g}: must be positive (metres)")
        result = identify(robot, args.data, method=args.method, cutoff=args.cutoff,
                          values=values, com_bound=args.com_bound, exact=args.exact)
    except (BaseParameterError, DataError, IdentificationError) as exc:
        raise UserError(str(exc)) from None
    from ..identify.output import write_identification
    header = (f"{robot.name} identified by robodyn from {args.data} ({args.method}; "
              f"relative torque error {result.relative_error():.3g})")
    written = write_identification(result, args.output, str(args.data),
                                   [j.name for j in robot.joints], header=header)
    print(f"{result.base.count} base parameters, relative torque error "
          f"{result.relative_error():.3g}, {result.wall_time:.1f} s")
    for path in written:
        print(f"  {path}")
    return 0


def _print_base(base, as_json: bool) -> None:
    data = base.to_dict()
    if as_json:
        print(json.dumps(data, indent=2))
        return
    print(f"{base.robot_name}: {base.count} base parameters of {len(base.standard_names)} "
          f"standard ({'exact' if base.exact else 'numeric'} coefficients)")
    width = max(len(r["name"]) for r in data["base_parameters"])
    for row in data["base_parameters"]:
        value = "" if row["value"] is None else f"  [{row['value']:.6g}]"
        print(f"  {row['name']:<{width}} = {row['expression']}{value}")


def cmd_excite(args) -> int:
    from ..identify import BaseParameterError
    from ..identify.excitation import ExcitationError, design, sampled
    robot = load_robot(args.robot)
    values = parse_sets(robot, args.set) or None
    n = robot.n
    lower = parse_numbers("lower", args.lower, n)
    upper = parse_numbers("upper", args.upper, n)
    vel = parse_numbers("velocity-limits", args.velocity_limits, (1, n))
    for name, x in (("duration", args.duration), ("base-frequency", args.base_frequency),
                    ("rate", args.rate)):
        if not x > 0:
            raise UserError(f"--{name} {x:g}: must be positive")
    if args.harmonics < 1 or args.harmonics > 50:
        raise UserError(f"--harmonics {args.harmonics}: expected 1 to 50")
    if args.duration * args.rate > 2_000_000:
        raise UserError("--duration x --rate: more than 2 000 000 samples")
    out = Path(args.output)
    try:
        trajectory, cond = design(robot, args.duration, args.harmonics, args.base_frequency,
                                  lower, upper, vel, values=values, maxiter=args.maxiter,
                                  seed=args.seed)
        result, _ = sampled(robot, trajectory, args.duration, args.rate, values)
    except (ExcitationError, BaseParameterError) as exc:
        raise UserError(str(exc)) from None
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent)
    os.close(fd)
    try:
        result.to_csv(tmp)
        plot = None
        if not args.no_plot:
            plot = out.with_suffix(".png")
            _plot(result, cond, tmp + ".png")
            os.replace(tmp + ".png", plot)
        os.replace(tmp, out)
    finally:
        for leftover in (tmp, tmp + ".png"):
            if os.path.exists(leftover):
                os.unlink(leftover)
    print(f"condition number of the base regressor: {cond:.4g}")
    print(f"  {out}" + (f"\n  {plot}" if plot else ""), file=sys.stdout)
    return 0


def _plot(result, cond, path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for j, name in enumerate(result.joint_names):
        axes[0].plot(result.t, result.q[:, j], lw=1, label=name)
        axes[1].plot(result.t, result.qd[:, j], lw=1)
    axes[0].set_ylabel("q"), axes[1].set_ylabel("q̇"), axes[1].set_xlabel("t [s]")
    axes[0].set_title(f"{result.robot_name}: excitation, cond(W_b) = {cond:.4g}")
    axes[0].legend(fontsize=7, ncol=min(len(result.joint_names), 7))
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")
    plt.close(fig)
