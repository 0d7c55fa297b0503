"""`robodyn simulate` and `robodyn animate`: the arm moving under a controller, and pictures.

Bad input raises UserError (exit status 2, one message, nothing written).

    robodyn simulate FILE|NAME -o DIR [--duration T] [--rate HZ] [--q0 ..] [--qd0 ..]
        [--rtol R] [--atol A] [--method RK45|DOP853|Radau|..]
        [--controller none|pd|pd-gravity|pid|computed-torque|computed-torque-wrong]
        [--trajectory cubic|quintic|lspb] [--target Q1 Q2 ..] [--via Q1 Q2 .. (repeat)]
        [--via-times T ..] [--move-time T] [--gains kp=.. kd=.. ki=..] [--mass-scale S]
        [--torque T ..] [--torque-limits T ..] [--lower Q ..] [--upper Q ..]
        [--limit-mode stop|clamp] [--friction-eps E] [--no-friction] [--set NAME=VALUE]
        [--no-plots] [--animate [--frames N]]
    robodyn animate FILE|NAME --q Q1 .. -o out.png|out.gif [--to Q1 ..] [--duration T]
        [--csv trajectory.csv] [--frames N]
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from ..sim.control import CONTROLLERS
from ..sim.integrate import DEFAULT_FRICTION_EPSILON, METHODS
from ..sim.trajectory import KINDS
from .common import (UserError, load_robot, parse_numbers, parse_sets, parse_vector,
                     staged_outputs)

STILL_SUFFIXES = (".png", ".jpg", ".jpeg", ".pdf", ".svg")
GAIN_KEYS = {"none": (), "pd": ("kp", "kd"), "pd-gravity": ("kp", "kd"),
             "pid": ("kp", "ki", "kd"), "computed-torque": ("kp", "kd"),
             "computed-torque-wrong": ("kp", "kd")}
NATURAL_FREQUENCY = 10.0        # rad/s, for the default gains


def add_simulate_options(p) -> None:
    """The options that describe one simulation (shared with `robodyn sweep`)."""
    from . import helptext       # one wording of the shared help texts
    p.add_argument("--duration", type=float, default=2.0, metavar="T",
                   help="simulated time in s (default 2)")
    p.add_argument("--rate", type=float, default=100.0, metavar="HZ",
                   help="output samples per second, Hz (default 100)")
    p.add_argument("--q0", nargs="+", metavar="Q",
                   help="initial positions, one per joint: rad or m (default 0)")
    p.add_argument("--qd0", nargs="+", metavar="QD",
                   help="initial velocities, one per joint: rad/s or m/s (default 0)")
    p.add_argument("--rtol", type=float, default=1e-6, metavar="R",
                   help="relative tolerance of the integrator (default 1e-6)")
    p.add_argument("--atol", type=float, default=1e-8, metavar="A",
                   help="absolute tolerance of the integrator, in the state's units "
                        "(rad, m, rad/s, m/s; default 1e-8)")
    p.add_argument("--method", default="RK45", choices=METHODS,
                   help="RK45, RK23, DOP853 run in C; Radau/BDF/LSODA (stiff friction) in "
                        "SciPy on the C right-hand side")
    p.add_argument("--controller", default="none", choices=CONTROLLERS,
                   help="none (default: --torque or free motion), pd, pd-gravity (PD + G(q)), "
                        "pid, computed-torque, computed-torque-wrong (model masses x "
                        "--mass-scale)")
    p.add_argument("--trajectory", choices=KINDS, help="reference from q0 to --target")
    p.add_argument("--target", nargs="+", metavar="Q", help="goal positions, rad or m (a set-point "
                   "without --trajectory)")
    p.add_argument("--via", nargs="+", action="append", metavar="Q",
                   help="a via point, one value per joint (rad or m); repeat for more")
    p.add_argument("--via-times", nargs="+", type=float, metavar="T",
                   help="times of the via points in s (default: equally spaced)")
    p.add_argument("--move-time", type=float, metavar="T",
                   help="duration of the move in s (default: 3/4 of --duration)")
    p.add_argument("--gains", nargs="+", metavar="K=V",
                   help="kp=.. kd=.. ki=..: one number or comma-separated per joint. "
                        "computed torque: 1/s^2, 1/s (default kp=100 kd=20); PD/PID: torque "
                        "per rad (default from D(q0) for a 10 rad/s response)")
    p.add_argument("--mass-scale", type=float, default=1.2, metavar="S",
                   help="computed-torque-wrong: the model's masses x S (default 1.2)")
    p.add_argument("--anti-windup", default="clamp", choices=["clamp", "back-calculation", "none"],
                   help="PID integral protection (default clamp)")
    p.add_argument("--torque", nargs="+", metavar="TAU",
                   help="constant joint torques for --controller none: N·m or N per joint "
                        "(default 0)")
    p.add_argument("--torque-limits", nargs="+", metavar="T",
                   help="|tau| limits in N·m or N: one value or one per joint")
    p.add_argument("--lower", nargs="+", metavar="Q",
                   help="lower joint limits, rad or m, one per joint ('none' for no limit)")
    p.add_argument("--upper", nargs="+", metavar="Q",
                   help="upper joint limits, rad or m, one per joint ('none' for no limit)")
    p.add_argument("--limit-mode", default="stop", choices=["stop", "clamp"],
                   help="at a joint limit: end the simulation, or stop the joint there")
    p.add_argument("--friction-eps", type=float, default=DEFAULT_FRICTION_EPSILON, metavar="E",
                   help="Coulomb friction sign(qd) ~ tanh(qd/E), E in rad/s or m/s "
                        "(default 0.01; 0: exact sign)")
    p.add_argument("--no-friction", action="store_true", help="ignore the file's friction")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helptext.SET)


def register(subparsers) -> None:
    from . import helptext       # one wording of the shared help texts
    s = subparsers.add_parser(
        "simulate", help="simulate the arm under a controller; CSV and PNG plots",
        description="Integrate D(q) qdd = tau - C - G - b(qd) under a controller and write "
                    "DIR/trajectory.csv (t, q_*, qd_*, tau_*, energy, qref_*) and PNG plots.")
    s.add_argument("robot", help=helptext.ROBOT)
    s.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="output folder (created if missing)")
    add_simulate_options(s)
    s.add_argument("--no-plots", action="store_true", help="write trajectory.csv only")
    s.add_argument("--animate", action="store_true", help="also write DIR/animation.gif")
    s.add_argument("--frames", type=int, default=60, metavar="N",
                   help="frames of the GIF (default 60; each takes ~0.2 s)")
    s.set_defaults(run=cmd_simulate)

    a = subparsers.add_parser(
        "animate", help="picture of the arm (PNG) or a GIF of it moving",
        description="out.png: the arm at --q. out.gif: the arm moving from --q to --to "
                    "(quintic), along a simulation's --csv, or falling freely from --q.")
    a.add_argument("robot", help=helptext.ROBOT)
    a.add_argument("--q", nargs="+", metavar="Q",
                   help="configuration (the start of a GIF), one per joint: rad or m")
    a.add_argument("--to", nargs="+", metavar="Q",
                   help="GIF: move to this configuration (rad or m per joint)")
    a.add_argument("--csv", metavar="FILE", help="GIF: the q_* columns of a trajectory.csv")
    a.add_argument("--duration", type=float, default=2.0, metavar="T",
                   help="GIF length in s for --to or free motion (default 2)")
    a.add_argument("--frames", type=int, default=40, metavar="N", help="GIF frames (default 40)")
    a.add_argument("--no-frames", action="store_true", help="do not draw the link frames")
    a.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helptext.SET)
    a.add_argument("-o", "--output", required=True, metavar="FILE",
                   help="out.png (or .jpg, .pdf, .svg: a still image) or out.gif (an animation)")
    a.set_defaults(run=cmd_animate)


# -- helpers ------------------------------------------------------------------------
def _gains(controller: str, items, n: int) -> dict:
    allowed = GAIN_KEYS[controller]
    out = {}
    for item in items or []:
        key, sep, text = item.partition("=")
        key = key.strip().lower()
        if not sep or not key:
            raise UserError(f"--gains {item!r}: expected NAME=VALUE (e.g. kp=100 or kp=100,50)")
        if key not in allowed:
            what = ", ".join(allowed) if allowed else "none"
            raise UserError(f"--gains {item!r}: controller {controller} takes gains {what}")
        values = parse_numbers(f"gains {key}", [t for t in text.split(",") if t.strip()], (1, n))
        if np.any(values < 0) or not np.all(np.isfinite(values)):
            raise UserError(f"--gains {item!r}: gains must be finite and not negative")
        out[key] = values[0] if values.size == 1 else values
    return out


def _out_dir(path: str) -> Path:
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UserError(f"-o {out}: is a file; give a folder")
    return out


def _models(robot, values):
    """The plant (compiled C, or the NumPy kernels without a compiler)."""
    from ..numeric.base import NumericError
    from ..sim.plant import plant_model
    try:
        return plant_model(robot, values)
    except (NumericError, ValueError) as exc:
        raise UserError(str(exc)) from None


def _kinematics(robot, values):
    from ..sim.kinematics import Kinematics
    return Kinematics(robot, values)


# -- simulate ----------------------------------------------------------------------
def build_controller(args, robot, numeric, values, q0):
    """The controller (and its reference) the simulate options describe."""
    from ..sim import control
    from ..sim.trajectory import Setpoint, make_trajectory
    n = robot.n
    name = args.controller
    gains = _gains(name, args.gains, n)
    target = parse_vector("target", args.target, n, robot.joints)
    via = ([parse_vector("via", v, n, robot.joints) for v in args.via] if args.via else None)
    if args.trajectory and target is None:
        raise UserError(f"--trajectory {args.trajectory} needs --target (one value per joint)")
    if via is not None and not args.trajectory:
        raise UserError("--via needs --trajectory cubic|quintic|lspb")
    if args.via_times is not None and via is None:
        raise UserError("--via-times needs --via")
    if args.torque is not None and name != "none":
        raise UserError("--torque is the constant torque of --controller none")
    if name == "none":
        if target is not None or args.trajectory:
            raise UserError("--controller none follows no reference; drop --target/--trajectory "
                            "or choose a controller (pd, pd-gravity, pid, computed-torque, ...)")
        tau = None if args.torque is None else parse_numbers("torque", args.torque, n)
        return control.ConstantTorque(n, tau), None
    # the reference
    if args.trajectory:
        move = args.move_time if args.move_time is not None else 0.75 * args.duration
        if not move > 0:
            raise UserError(f"--move-time must be positive, got {move}")
        if args.via_times is not None and len(args.via_times) != len(via):
            raise UserError(f"--via-times: expected {len(via)} times (one per --via), "
                            f"got {len(args.via_times)}")
        if args.via_times is not None and not np.all(np.diff([0.0, *args.via_times, move]) > 0):
            raise UserError("--via-times must increase strictly between 0 and the move "
                            f"time {move:g}")
        try:
            ref = make_trajectory(args.trajectory, q0, target, move, via=via,
                                  via_times=args.via_times)
        except ValueError as exc:
            raise UserError(f"--trajectory {args.trajectory}: {exc}") from None
    else:
        ref = Setpoint(q0 if target is None else target)
    # gains
    w = NATURAL_FREQUENCY
    if name.startswith("computed-torque"):
        kp, kd = gains.get("kp", w * w), gains.get("kd", 2 * w)
        if name == "computed-torque":
            return control.ComputedTorque(numeric, kp, kd, ref), ref
        if not args.mass_scale > 0:
            raise UserError(f"--mass-scale must be positive, got {args.mass_scale}")
        return control.wrong_model_computed_torque(robot, kp, kd, ref, args.mass_scale,
                                                   values), ref
    d = np.diag(numeric.mass_matrix(q0))                 # effective inertia per joint
    if name == "pid":
        kp = gains.get("kp", 3 * w * w * d)
        ki = gains.get("ki", w ** 3 * d)
        kd = gains.get("kd", 3 * w * d)
        limits = None if args.torque_limits is None else parse_numbers("torque-limits",
                                                                  args.torque_limits, (1, n))
        aw = None if args.anti_windup == "none" else args.anti_windup
        if aw == "back-calculation" and limits is None:
            raise UserError("--anti-windup back-calculation needs --torque-limits")
        return control.PID(kp, ki, kd, ref, n=n, anti_windup=aw, torque_limits=limits), ref
    kp, kd = gains.get("kp", w * w * d), gains.get("kd", 2 * w * d)
    if name == "pd":
        return control.PD(kp, kd, ref, n=n), ref
    return control.PDGravity(numeric, kp, kd, ref), ref


def simulation_options(args, robot):
    """(values, q0, qd0, torque_limits, joint_limits) of the simulate options, checked."""
    n = robot.n
    values = parse_sets(robot, args.set)
    q0 = parse_vector("q0", args.q0, n, robot.joints)
    qd0 = parse_vector("qd0", args.qd0, n, robot.joints)
    q0 = np.zeros(n) if q0 is None else q0
    qd0 = np.zeros(n) if qd0 is None else qd0
    for option, v in (("duration", args.duration), ("rate", args.rate), ("rtol", args.rtol),
                      ("atol", args.atol)):
        if not (np.isfinite(v) and v > 0):
            raise UserError(f"--{option} must be a positive number, got {v:g}")
    if args.duration * args.rate > 1e6:
        raise UserError(f"--duration x --rate = {args.duration * args.rate:g} samples; at most 1e6")
    if args.friction_eps < 0:
        raise UserError(f"--friction-eps must not be negative, got {args.friction_eps:g}")
    torque_limits = (None if args.torque_limits is None
                     else parse_numbers("torque-limits", args.torque_limits, (1, n)))
    if torque_limits is not None and np.any(torque_limits <= 0):
        raise UserError("--torque-limits must be positive")
    lower = parse_numbers("lower", args.lower, n)
    upper = parse_numbers("upper", args.upper, n)
    limits = None
    if lower is not None or upper is not None:
        lower = np.full(n, -np.inf) if lower is None else np.where(np.isnan(lower), -np.inf, lower)
        upper = np.full(n, np.inf) if upper is None else np.where(np.isnan(upper), np.inf, upper)
        bad = np.nonzero(lower >= upper)[0]
        if bad.size:
            k = bad[0]
            raise UserError(f"joint {robot.joints[k].name}: --lower {lower[k]:g} is not below "
                            f"--upper {upper[k]:g}")
        outside = np.nonzero((q0 < lower) | (q0 > upper))[0]
        if outside.size:
            k = outside[0]
            raise UserError(f"--q0: joint {robot.joints[k].name} = {q0[k]:g} is outside "
                            f"[{lower[k]:g}, {upper[k]:g}]")
        limits = np.column_stack((lower, upper))
    return values, q0, qd0, torque_limits, limits


def cmd_simulate(args) -> int:
    from ..sim.integrate import simulate
    robot = load_robot(args.robot)
    values, q0, qd0, torque_limits, limits = simulation_options(args, robot)
    numeric = _models(robot, values)
    if args.animate and args.frames < 2:
        raise UserError(f"--frames must be at least 2, got {args.frames}")
    controller, ref = build_controller(args, robot, numeric, values, q0)
    out = _out_dir(args.output)
    # every file this run writes, checked before anything is written (nothing half-written)
    targets = ["trajectory.csv"] + ([] if args.no_plots else
                                    ["positions.png", "error.png", "torques.png", "energy.png"])
    targets += ["animation.gif"] if args.animate else []
    for name in targets:
        if (out / name).exists() and not (out / name).is_file():
            raise UserError(f"-o {out}: {out / name} exists and is not a regular file")

    try:
        result = simulate(numeric, controller, duration=args.duration, rate=args.rate, q0=q0,
                          qd0=qd0, rtol=args.rtol, atol=args.atol, method=args.method,
                          torque_limits=torque_limits, joint_limits=limits,
                          limit_mode=args.limit_mode, friction=not args.no_friction,
                          friction_epsilon=args.friction_eps or None)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    from ..sim.plots import save_plots
    outputs = staged_outputs(out)                   # the csv, the plots, the GIF: all or none
    with outputs as stage:
        result.to_csv(stage.path("trajectory.csv"))
        if not args.no_plots:
            save_plots(result, stage.dir, robot=robot)
        if args.animate:
            from ..sim.animate import animate
            animate(_kinematics(robot, values), result.t, result.q,
                    stage.path("animation.gif"), max_frames=args.frames)
    print(summary(result), file=sys.stdout)
    for path in outputs.written:
        print(f"wrote {path}", file=sys.stderr)
    return 0 if result.status != "failed" else 1


def summary(result) -> str:
    lines = [f"{result.robot_name}: {result.controller}, {len(result.t)} samples over "
             f"{result.t[-1]:g} s ({result.method} in {result.engine}, {result.nfev} evaluations, "
             f"{result.wall_time:.2f} s)"]
    if result.status != "done":
        lines.append(f"  {result.status}: {result.message}")
    for e in result.events:
        lines.append(f"  t = {e['t']:.6g} s: joint {e['joint']} {e['event']} ({e['limit']} limit)")
    if result.error is not None:
        err = np.abs(result.error)
        lines.append("  max |q_ref - q|: " + "  ".join(
            f"{nm} {v:.3g}" for nm, v in zip(result.joint_names, err.max(axis=0))))
        lines.append("  final |q_ref - q|: " + "  ".join(
            f"{nm} {v:.3g}" for nm, v in zip(result.joint_names, err[-1])))
    drift = result.energy - result.energy[0]
    lines.append(f"  energy: {result.energy[0]:.6g} J at t = 0, {result.energy[-1]:.6g} J at the "
                 f"end (max |E - E(0)| = {np.abs(drift).max():.3g} J)")
    return "\n".join(lines)


# -- animate -----------------------------------------------------------------------
def _read_csv(path: Path, names) -> tuple[np.ndarray, np.ndarray]:
    if not path.is_file():
        raise UserError(f"--csv {path}: no such file")
    with path.open(encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
    want = ["t"] + [f"q_{j}" for j in names]
    missing = [c for c in want if c not in header]
    if missing:
        raise UserError(f"--csv {path}: no column {missing[0]!r} (expected t and q_<joint> for "
                        f"joints {', '.join(names)})")
    try:
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as exc:
        raise UserError(f"--csv {path}: {exc}") from None
    if table.shape[0] == 0:
        raise UserError(f"--csv {path}: no rows")
    cols = [header.index(c) for c in want]
    return table[:, cols[0]], table[:, cols[1:]]


def cmd_animate(args) -> int:
    from ..sim.animate import animate, still
    robot = load_robot(args.robot)
    n = robot.n
    values = parse_sets(robot, args.set)
    kin = _kinematics(robot, values)
    out = Path(args.output)
    suffix = out.suffix.lower()
    if suffix not in STILL_SUFFIXES + (".gif",):
        raise UserError(f"-o {out}: give a .png (still image) or .gif (animation) file name")
    if out.is_dir():
        raise UserError(f"-o {out}: is a directory; give a file name")
    if not out.parent.exists():
        raise UserError(f"-o {out}: folder {out.parent} does not exist")
    q = parse_vector("q", args.q, n, robot.joints)
    to = parse_vector("to", args.to, n, robot.joints)
    if suffix != ".gif":
        if q is None:
            raise UserError("a still image needs --q (one value per joint)")
        if to is not None or args.csv:
            raise UserError("--to and --csv make a GIF: use -o out.gif")
        with staged_outputs(out.parent) as stage:
            still(kin, q, stage.path(out.name), frames=not args.no_frames)
        print(f"wrote {out}", file=sys.stderr)
        return 0
    if not args.frames >= 2:
        raise UserError(f"--frames must be at least 2, got {args.frames}")
    if not (np.isfinite(args.duration) and args.duration > 0):
        raise UserError(f"--duration must be positive, got {args.duration:g}")
    if args.csv:
        if q is not None or to is not None:
            raise UserError("--csv gives the motion; drop --q/--to")
        t, qs = _read_csv(Path(args.csv), kin.names)
    elif q is None:
        raise UserError("a GIF needs --q (the start), and --to or --csv, or nothing more for "
                        "free motion from --q")
    elif to is not None:
        from ..sim.trajectory import quintic
        t = np.linspace(0.0, args.duration, args.frames)
        qs = quintic(q, to, args.duration).evaluate(t)[0]
    else:
        from ..sim.integrate import simulate
        try:
            result = simulate(_models(robot, values), None, duration=args.duration,
                              rate=(args.frames - 1) / args.duration, q0=q)
        except ValueError as exc:               # a singular D, a state that blew up
            raise UserError(str(exc)) from None
        t, qs = result.t, result.q
    with staged_outputs(out.parent) as stage:
        animate(kin, t, qs, stage.path(out.name), frames=not args.no_frames,
                max_frames=args.frames)
    print(f"wrote {out}", file=sys.stderr)
    return 0


__all__ = ["register", "cmd_simulate", "cmd_animate", "build_controller", "summary",
           "add_simulate_options", "simulation_options"]
