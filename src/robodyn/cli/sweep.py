"""`robodyn sweep`: one simulation under many parameter sets, every run a Dask task.

    robodyn sweep FILE|NAME [simulate options] --param NAME=START:STOP:COUNT|NAME=V1,V2,..
        [--param ..] [--samples K --seed S] [--workers W | --scheduler tcp://HOST:PORT]
        [--trajectories] [--no-plots] -o OUT

Writes OUT/runs.csv (one row per run: parameters, status, errors, peak torque,
energy drift), OUT/runs/run_<k>.csv with --trajectories, OUT/sweep.png.
Bad input: exit status 2, one message, nothing written. Ctrl-C: the runs
finished so far are written (a whole table), exit status 130.
"""
from __future__ import annotations

import sys
from pathlib import Path

from .common import UserError, load_robot
from .simulate import _gains, add_simulate_options, build_controller, simulation_options


def register(subparsers) -> None:
    s = subparsers.add_parser(
        "sweep", help="simulate under many parameter sets (Dask); a table of the results",
        description="Run the simulation that the simulate options describe for every "
                    "combination of --param values, each run a Dask task, and write "
                    "OUT/runs.csv (one row per run) and OUT/sweep.png.")
    from . import helptext       # one wording of the shared help texts
    s.add_argument("robot", help=helptext.ROBOT)
    s.add_argument("-o", "--output", required=True, metavar="OUT", help="output folder")
    s.add_argument("--param", action="append", default=[], metavar="NAME=VALUES",
                   help="NAME=START:STOP:COUNT or NAME=V1,V2,..; NAME: kp, kd, ki, mass_scale, "
                        "q0_<joint>, target_<joint> or a robot parameter (repeatable)")
    s.add_argument("--samples", type=int, metavar="K",
                   help="K random draws (uniform in START:STOP, or one of the listed values) "
                        "instead of every combination")
    s.add_argument("--seed", type=int, default=0, metavar="S", help="seed of --samples")
    s.add_argument("--workers", type=int, default=2, metavar="W",
                   help="processes of the local Dask cluster (default 2)")
    s.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing dask.distributed scheduler (tcp://host:port) instead")
    s.add_argument("--trajectories", action="store_true",
                   help="also write every run's trajectory to OUT/runs/")
    s.add_argument("--no-plots", action="store_true", help="write the tables only")
    add_simulate_options(s)
    s.set_defaults(run=cmd_sweep)


def _params(items) -> dict:
    from ..sim.sweep import SweepError, parse_values
    out = {}
    for item in items:
        name, sep, spec = item.partition("=")
        name = name.strip()
        if not sep or not name or not spec.strip():
            raise UserError(f"--param {item!r}: expected NAME=START:STOP:COUNT or NAME=V1,V2,..")
        if name in out:
            raise UserError(f"--param {name}: given twice")
        try:
            parse_values(name, spec)
        except SweepError as exc:
            raise UserError(f"--param {exc}") from None
        out[name] = spec
    if not out:
        raise UserError("give at least one --param NAME=VALUES")
    return out


def base_config(args, robot) -> dict:
    """The simulate options as the mapping robodyn.sweep takes (checked like `simulate`)."""
    from .simulate import _models
    values, q0, qd0, torque_limits, limits = simulation_options(args, robot)
    numeric = _models(robot, values)
    build_controller(args, robot, numeric, values, q0)        # every option checked once here
    n = robot.n
    from .common import parse_numbers, parse_vector
    target = parse_vector("target", args.target, n, robot.joints)
    via = [parse_vector("via", v, n, robot.joints).tolist() for v in args.via] if args.via else None
    cfg = {"controller": args.controller, "gains": _gains(args.controller, args.gains, n),
           "trajectory": args.trajectory, "target": None if target is None else target.tolist(),
           "via": via, "via_times": args.via_times, "move_time": args.move_time,
           "mass_scale": args.mass_scale,
           "anti_windup": None if args.anti_windup == "none" else args.anti_windup,
           "torque": (None if args.torque is None
                      else parse_numbers("torque", args.torque, n).tolist()),
           "torque_limits": None if torque_limits is None else torque_limits.tolist(),
           "joint_limits": None if limits is None else limits.tolist(),
           "limit_mode": args.limit_mode, "friction": not args.no_friction,
           "friction_epsilon": args.friction_eps or None, "duration": args.duration,
           "rate": args.rate, "q0": q0.tolist(), "qd0": qd0.tolist(), "rtol": args.rtol,
           "atol": args.atol, "method": args.method, "values": values}
    cfg["gains"] = {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in cfg["gains"].items()}
    return cfg


def cmd_sweep(args) -> int:
    from ..sim.sweep import SweepError, check_parameter, combinations, sweep, write_outputs
    robot = load_robot(args.robot)
    params = _params(args.param)
    base = base_config(args, robot)
    try:
        for name in params:
            check_parameter(robot, name, base)
        combinations(params, args.samples, args.seed)
    except SweepError as exc:
        raise UserError(str(exc)) from None
    if args.scheduler is None and not 1 <= args.workers <= 256:
        raise UserError(f"--workers must be between 1 and 256, got {args.workers}")
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UserError(f"-o {out}: is a file; give a folder")
    try:
        table = sweep(robot, params, base=base, samples=args.samples, seed=args.seed,
                      workers=args.workers, scheduler=args.scheduler,
                      trajectories=args.trajectories)
    except SweepError as exc:
        raise UserError(str(exc)) from None
    except OSError as exc:
        raise UserError(f"--scheduler {args.scheduler}: cannot connect: {exc}") from None
    written = write_outputs(table, out, plots=not args.no_plots)
    failed = sum(r["status"] in ("error", "failed") for r in table.rows)
    print(f"{robot.name}: {len(table)} runs, {failed} failed"
          f"{' (interrupted)' if table.interrupted else ''}")
    for path in written[:3]:
        print(f"wrote {path}", file=sys.stderr)
    if len(written) > 3:
        print(f"wrote {len(written) - 3} more files under {out}", file=sys.stderr)
    return 130 if table.interrupted else 0


__all__ = ["register", "cmd_sweep", "base_config"]
