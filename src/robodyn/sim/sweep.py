"""Parameter sweeps: many simulations of one arm, every one a Dask task (`sweep`).

    >>> table = robodyn.sweep("puma560", {"kp": "50:200:4", "m3": [4.0, 5.0]},
    ...                       base={"controller": "computed-torque", "trajectory": "quintic",
    ...                             "target": [0.5, 0.2, 0, 0, 0, 0], "duration": 2.0},
    ...                       workers=2)
    >>> table.rows[0]["rms_error"], table.to_csv("runs.csv")

Parameters (one value list each; the runs are every combination, or `samples`
random draws with `seed`):
  kp, kd, ki              the controller's gains (every joint)
  any robot parameter     a symbol of the robot file (m2, l1, ...): the plant's value
  q0_<joint>, target_<joint>   initial or target position of one joint (name or 1-based index)
  mass_scale              computed-torque-wrong: the controller model's masses x S
A value list is "START:STOP:COUNT" (evenly spaced; random draws are uniform in
[START, STOP]), "V1,V2,..." or a sequence of numbers.

`base` holds the simulation (the `robodyn simulate` options as a mapping):
controller, gains, trajectory, target, via, via_times, move_time, mass_scale,
anti_windup, torque, torque_limits, joint_limits, limit_mode, friction,
friction_epsilon, duration, rate, q0, qd0, rtol, atol, method, values.

Every run gives one row: its index, its parameters, status ("done", "joint
limit", "failed", or "error" when the run raised: `error` says what), the
final and RMS tracking error (max over joints at the end; RMS over samples and
joints), the peak |τ|, the energy drift max |E − E(0)| and the time reached.
No timings: the same sweep gives the same table with any number of workers.
A run that fails is a row; Ctrl-C stops the sweep and the rows finished so far
are kept (`SweepTable.interrupted`), written whole by `to_csv`.
"""
from __future__ import annotations

import csv
import hashlib
import itertools
import os
import pickle
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

RESULT_COLUMNS = ("status", "final_error", "rms_error", "peak_torque", "energy_drift",
                  "t_end", "error")
MAX_RUNS = 100_000


class SweepError(ValueError):
    """A parameter or option of a sweep that cannot be used (one clear message)."""


@dataclass
class SweepTable:
    columns: list
    rows: list                                  # one dict per run, ordered by run index
    interrupted: bool = False
    trajectories: dict = field(default_factory=dict)     # run -> (header, table)

    def to_csv(self, path) -> Path:
        """Write the table atomically (a partial write never replaces a whole table)."""
        path = Path(path)
        tmp = path.with_name(path.name + ".part")
        with tmp.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(self.columns)
            for row in self.rows:
                w.writerow([_cell(row.get(c)) for c in self.columns])
        os.replace(tmp, path)
        return path

    def column(self, name) -> np.ndarray:
        return np.array([np.nan if r.get(name) is None else r[name] for r in self.rows],
                        dtype=float)

    def __len__(self):
        return len(self.rows)

    def __repr__(self):
        bad = sum(r["status"] not in ("done", "joint limit") for r in self.rows)
        return (f"<SweepTable {len(self.rows)} runs ({bad} failed)"
                f"{', interrupted' if self.interrupted else ''}>")


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


# -- parameters -------------------------------------------------------------------
def parse_values(name: str, spec):
    """(values, (lo, hi) or None): a value list from "a:b:k", "v1,v2,..." or numbers."""
    if isinstance(spec, str):
        text = spec.strip()
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise SweepError(f"parameter {name}: expected START:STOP:COUNT, got {spec!r}")
            try:
                lo, hi, count = float(parts[0]), float(parts[1]), int(parts[2])
            except ValueError:
                raise SweepError(f"parameter {name}: START:STOP:COUNT must be numbers "
                                 f"(COUNT an integer), got {spec!r}") from None
            if not (np.isfinite(lo) and np.isfinite(hi)) or count < 1 or count > MAX_RUNS:
                raise SweepError(f"parameter {name}: need finite START, STOP and 1 <= COUNT "
                                 f"<= {MAX_RUNS}, got {spec!r}")
            return [float(v) for v in np.linspace(lo, hi, count)], (lo, hi)
        items = [t for t in text.split(",") if t.strip()]
        try:
            values = [float(t) for t in items]
        except ValueError:
            raise SweepError(f"parameter {name}: values must be numbers, got {spec!r}") from None
    else:
        values = [float(v) for v in np.atleast_1d(np.asarray(spec, dtype=float))]
    if not values or not all(np.isfinite(values)):
        raise SweepError(f"parameter {name}: give at least one finite value")
    return values, None


def _joint_index(robot, text: str) -> int | None:
    names = [j.name for j in robot.joints]
    if text in names:
        return names.index(text)
    if text.isdigit() and 1 <= int(text) <= robot.n:
        return int(text) - 1
    return None


def check_parameter(robot, name: str, base: dict) -> None:
    """SweepError unless `name` is something a run can vary."""
    if name in ("kp", "kd", "ki"):
        ctl = base.get("controller", "none")
        allowed = {"none": (), "pd": ("kp", "kd"), "pd-gravity": ("kp", "kd"),
                   "pid": ("kp", "ki", "kd"), "computed-torque": ("kp", "kd"),
                   "computed-torque-wrong": ("kp", "kd")}.get(ctl, ())
        if name not in allowed:
            raise SweepError(f"parameter {name}: controller {ctl} has no gain {name}")
        return
    if name == "mass_scale":
        if base.get("controller") != "computed-torque-wrong":
            raise SweepError("parameter mass_scale: only for controller computed-torque-wrong")
        return
    for prefix in ("q0_", "target_"):
        if name.startswith(prefix):
            if _joint_index(robot, name[len(prefix):]) is None:
                raise SweepError(f"parameter {name}: no joint {name[len(prefix):]!r} (joints: "
                                 f"{', '.join(j.name for j in robot.joints)})")
            if prefix == "target_" and base.get("controller", "none") == "none":
                raise SweepError(f"parameter {name}: controller none has no target")
            return
    symbols = {s.name for s in robot.parameters} | {str(k) for k in robot.values}
    if name not in symbols:
        known = ", ".join(sorted(symbols)) or "none"
        raise SweepError(f"parameter {name!r}: not a gain (kp, kd, ki), mass_scale, q0_<joint>, "
                         f"target_<joint> or a parameter of the robot ({known})")


def combinations(params: dict, samples: int | None = None, seed: int = 0) -> list[dict]:
    """The runs' parameter sets: the full grid, or `samples` random draws."""
    names = list(params)
    parsed = {k: parse_values(k, v) for k, v in params.items()}
    if samples is None:
        total = int(np.prod([len(parsed[k][0]) for k in names], dtype=np.int64)) if names else 1
        if total > MAX_RUNS:
            raise SweepError(f"{total} combinations: at most {MAX_RUNS} runs per sweep")
        return [dict(zip(names, combo)) for combo in
                itertools.product(*[parsed[k][0] for k in names])]
    if not 1 <= samples <= MAX_RUNS:
        raise SweepError(f"samples must be between 1 and {MAX_RUNS}, got {samples}")
    rng = np.random.default_rng(seed)
    runs = []
    for _ in range(samples):
        run = {}
        for k in names:
            values, span = parsed[k]
            run[k] = (float(rng.uniform(*span)) if span is not None
                      else float(values[int(rng.integers(len(values)))]))
        runs.append(run)
    return runs


# -- one run (on a worker) --------------------------------------------------------------
_ROBOTS: dict = {}


def _robot(source):
    """The robot of a run, once per worker process (its compiled model is then cached too)."""
    key = (("path", str(source)) if isinstance(source, (str, Path))
           else ("robot", hashlib.sha256(pickle.dumps(source)).hexdigest()))
    if key not in _ROBOTS:
        if isinstance(source, (str, Path)):
            from .. import load
            _ROBOTS[key] = load(source)
        else:
            _ROBOTS[key] = source
    return _ROBOTS[key]


def run_case(source, base: dict, params: dict, index: int, keep_trajectory: bool = False):
    """One run: (row, trajectory or None). Never raises: an exception is the row's error."""
    row = {"run": index, **params}
    try:
        robot = _robot(source)
        result = _simulate_case(robot, base, params)
        row.update(_metrics(result))
        traj = result.columns() if keep_trajectory else None
    except Exception as exc:                   # a failing run is a row, never the sweep's end
        row.update({c: None for c in RESULT_COLUMNS})
        row["status"] = "error"
        row["error"] = f"{type(exc).__name__}: {exc}".replace("\n", " ")
        traj = None
    return row, traj


def _simulate_case(robot, base: dict, params: dict):
    from .control import PD, PID, ComputedTorque, ConstantTorque, PDGravity, scaled_model
    from .integrate import simulate
    from .plant import plant_model
    from .trajectory import Setpoint, make_trajectory
    n = robot.n
    cfg = dict(base)
    values = dict(cfg.get("values") or {})
    gains = dict(cfg.get("gains") or {})
    q0 = np.array(cfg.get("q0") if cfg.get("q0") is not None else np.zeros(n), dtype=float)
    target = None if cfg.get("target") is None else np.array(cfg["target"], dtype=float)
    mass_scale = float(cfg.get("mass_scale", 1.2))
    for name, v in params.items():
        if name in ("kp", "kd", "ki"):
            gains[name] = v
        elif name == "mass_scale":
            mass_scale = v
        elif name.startswith("q0_"):
            q0[_joint_index(robot, name[3:])] = v
        elif name.startswith("target_"):
            if target is None:
                target = q0.copy()
            target[_joint_index(robot, name[7:])] = v
        else:
            values[name] = v
    plant = plant_model(robot, values or None)
    kind = cfg.get("controller", "none")
    if kind == "none":
        ctl = ConstantTorque(n, cfg.get("torque"))
    else:
        if cfg.get("trajectory"):
            move = cfg.get("move_time") or 0.75 * float(cfg.get("duration", 2.0))
            ref = make_trajectory(cfg["trajectory"], q0, target if target is not None else q0,
                                  move, via=cfg.get("via"), via_times=cfg.get("via_times"))
        else:
            ref = Setpoint(q0 if target is None else target)
        w = 10.0                                   # rad/s: the default gains, as `simulate`
        if kind.startswith("computed-torque"):
            kp, kd = gains.get("kp", w * w), gains.get("kd", 2 * w)
            model = plant if kind == "computed-torque" else plant_model(
                scaled_model(robot, mass_scale), values or None)
            ctl = ComputedTorque(model, kp, kd, ref)
        else:
            d = np.diag(plant.mass_matrix(q0))
            if kind == "pid":
                ctl = PID(gains.get("kp", 3 * w * w * d), gains.get("ki", w ** 3 * d),
                          gains.get("kd", 3 * w * d), ref, n=n,
                          anti_windup=cfg.get("anti_windup", "clamp"),
                          torque_limits=cfg.get("torque_limits"))
            elif kind == "pd":
                ctl = PD(gains.get("kp", w * w * d), gains.get("kd", 2 * w * d), ref, n=n)
            elif kind == "pd-gravity":
                ctl = PDGravity(plant, gains.get("kp", w * w * d), gains.get("kd", 2 * w * d), ref)
            else:
                raise SweepError(f"unknown controller {kind!r}")
    keys = ("duration", "rate", "qd0", "rtol", "atol", "method", "torque_limits", "joint_limits",
            "limit_mode", "friction", "friction_epsilon")
    options = {k: cfg[k] for k in keys if k in cfg}
    return simulate(plant, ctl, q0=q0, progress=False, **options)


def _metrics(result) -> dict:
    err = result.error
    drift = result.energy - result.energy[0]
    return {"status": result.status,
            "final_error": None if err is None else float(np.abs(err[-1]).max()),
            "rms_error": None if err is None else float(np.sqrt(np.mean(err ** 2))),
            "peak_torque": float(np.abs(result.tau).max()),
            "energy_drift": float(np.abs(drift).max()),
            "t_end": float(result.t[-1]),
            "error": result.message or None}


# -- the sweep ---------------------------------------------------------------------------
def sweep(robot, params: dict, *, base: dict | None = None, samples: int | None = None,
          seed: int = 0, workers: int = 2, scheduler: str | None = None, client=None,
          progress: bool | None = None, trajectories: bool = False) -> SweepTable:
    """Run every combination of `params` (see the module docstring) as a Dask task.

    robot: a Robot, a robot file or a shipped model's name. The tasks go to `client`
    (a dask.distributed Client), else to the scheduler at `scheduler`
    ("tcp://host:port"), else to a LocalCluster of `workers` processes started and
    closed here. progress: a bar on stderr (default: when stderr is a terminal).
    """
    base = dict(base or {})
    if isinstance(robot, (str, Path)):
        from .. import load
        robot_obj = load(robot)
        # a shipped name travels as text; a file as the robot (workers may be elsewhere)
        source = robot_obj if Path(robot).exists() else str(robot)
    else:
        robot_obj, source = robot, robot
    for name in params:
        check_parameter(robot_obj, name, base)
    runs = combinations(params, samples, seed)
    columns = ["run", *params, *RESULT_COLUMNS]
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise SweepError("robodyn sweep needs Dask: pip install 'robodyn[dask]'") from None
    own_cluster = own_client = None
    if client is None:
        if scheduler:
            client = own_client = Client(scheduler, timeout="30s")
        else:
            if not 1 <= int(workers) <= 256:
                raise SweepError(f"workers must be between 1 and 256, got {workers}")
            own_cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1,
                                       processes=True, dashboard_address=":0")
            client = own_client = Client(own_cluster)
    bar = _Bar(len(runs), sys.stderr.isatty() if progress is None else progress)
    rows, trajs, interrupted = {}, {}, False
    futures = []
    try:
        futures = [client.submit(run_case, source, base, run, i, trajectories, pure=False,
                                 key=f"robodyn-sweep-{os.getpid()}-{time.time_ns()}-{i}")
                   for i, run in enumerate(runs)]
        for fut in as_completed(futures):
            try:
                row, traj = fut.result()
            except Exception as exc:           # the worker itself died: still a row
                i = futures.index(fut)
                row = {"run": i, **runs[i], **{c: None for c in RESULT_COLUMNS},
                       "status": "error", "error": f"{type(exc).__name__}: {exc}"}
                traj = None
            rows[row["run"]] = row
            if traj is not None:
                trajs[row["run"]] = traj
            bar.update(len(rows))
    except KeyboardInterrupt:
        interrupted = True
        for fut in futures:
            fut.cancel()
    finally:
        bar.close()
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    table = SweepTable(columns, [rows[i] for i in sorted(rows)], interrupted, trajs)
    return table


class _Bar:
    def __init__(self, total, enabled):
        self.total, self.enabled, self.shown, self.t0 = total, enabled, False, time.perf_counter()

    def update(self, done):
        if not self.enabled:
            return
        width = 30
        fill = int(round(width * done / max(self.total, 1)))
        sys.stderr.write(f"\r  sweep [{'#' * fill}{'.' * (width - fill)}] {done}/{self.total} runs"
                         f"  ({time.perf_counter() - self.t0:5.1f} s)")
        sys.stderr.flush()
        self.shown = True

    def close(self):
        if self.enabled and self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def write_outputs(table: SweepTable, out: Path, plots: bool = True) -> list[Path]:
    """OUT/runs.csv, OUT/runs/run_<k>.csv (when kept) and OUT/sweep.png."""
    out.mkdir(parents=True, exist_ok=True)
    written = [table.to_csv(out / "runs.csv")]
    if table.trajectories:
        folder = out / "runs"
        folder.mkdir(exist_ok=True)
        width = len(str(max(table.trajectories)))
        for k, (header, data) in sorted(table.trajectories.items()):
            path = folder / f"run_{k:0{width}d}.csv"
            tmp = path.with_name(path.name + ".part")
            np.savetxt(tmp, data, delimiter=",", header=",".join(header), comments="",
                       fmt="%.12g")
            os.replace(tmp, path)
            written.append(path)
    if plots and table.rows:
        written.append(plot_table(table, out / "sweep.png"))
    return written


def plot_table(table: SweepTable, path: Path) -> Path:
    """One panel per swept parameter (up to four): RMS error and peak torque against it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    params = [c for c in table.columns if c not in ("run", *RESULT_COLUMNS)][:4] or ["run"]
    fig = Figure(figsize=(4.2 * len(params), 3.4), layout="constrained")
    FigureCanvasAgg(fig)
    ok = np.array([r["status"] in ("done", "joint limit") for r in table.rows])
    for k, name in enumerate(params):
        ax = fig.add_subplot(1, len(params), k + 1)
        x = table.column(name)
        for metric, marker in (("rms_error", "o"), ("peak_torque", "s")):
            y = table.column(metric)
            if np.all(np.isnan(y[ok])) if ok.any() else True:
                continue
            axis = ax if metric == "rms_error" else ax.twinx()
            axis.plot(x[ok], y[ok], marker, ms=4, alpha=0.7, label=metric,
                      color="C0" if metric == "rms_error" else "C1")
            axis.set_ylabel(metric.replace("_", " "))
        if (~ok).any():
            ax.plot(x[~ok], np.zeros((~ok).sum()), "x", color="C3", label="failed")
        ax.set_xlabel(name)
    tmp = path.with_name(path.stem + ".part.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)
    return path


__all__ = ["sweep", "SweepTable", "SweepError", "combinations", "parse_values", "run_case",
           "write_outputs", "plot_table", "RESULT_COLUMNS"]
