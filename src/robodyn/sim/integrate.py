"""Forward-dynamics simulation: D(q) q̈ = τ − C(q, q̇) − G(q) − b(q̇), integrated in C.

`simulate(robot, controller, duration, rate, ...)` integrates the state
(q, q̇, controller states) and samples it at `rate` Hz. The plant is the
robot's compiled model (`robot.compile(values)`, generated C); where no C
compiler exists, the NumPy kernels (`robot.numeric(values)`). Any
NumericDynamics can be given instead of a Robot.

Where the integration runs (`result.engine`):

- "c": the whole loop in C (robodyn/codegen/integrator.c, compiled into the
  model's library): methods "RK45" (Dormand-Prince 5(4), the default), "RK23"
  and "DOP853", with SciPy's tableaux and step-size control, dense output on
  the sample grid, joint-limit events located on the dense output. Used when
  the plant is compiled, the controller is a built-in one (ConstantTorque, PD,
  PDGravity, PID, ComputedTorque; their models compiled) whose reference is a
  Setpoint or a robodyn trajectory, and limit_mode is "stop" (or no limits).
- "scipy+c": SciPy's `solve_ivp` calling the C right-hand side (controller
  and plant in C, one ctypes call per evaluation): the stiff methods
  "Radau", "BDF", "LSODA" (SciPy's maintained implementations — an implicit
  method needs Jacobians and linear solves, and takes few steps where it
  pays, so the per-call overhead matters little).
- "scipy": `solve_ivp` with the controller in Python: controllers you write,
  and limit_mode="clamp" (the locked-joint dynamics below); the plant's
  functions are still the compiled ones.

Methods. "RK45" (default), "DOP853" (high order: use it with tight tolerances,
e.g. rtol = 1e-10 for energy checks), "RK23" are adaptive explicit Runge-Kutta
methods; "Radau", "BDF", "LSODA" are implicit/stiff ones, for stiff friction
(a small friction ε below) or stiff gains. engine="scipy" forces SciPy for
any method (the reference the C loop is tested against).

Friction. The joint friction is b(q̇) = F_v q̇ + F_c sign(q̇) (viscous and
Coulomb, from the robot file). sign() jumps at q̇ = 0, which an adaptive
integrator cannot step over efficiently (and the sticking it implies needs a
switching model), so the simulator smooths it:

    sign(q̇)  ->  tanh(q̇ / ε),     ε = friction_epsilon = 0.01 rad/s (m/s) by default.

For |q̇| ≥ 3ε the smoothed force is within 0.5 % of F_c; below, it acts like a
viscous friction F_c/ε (a joint "sticks" only approximately: it creeps at about
ε·(net torque)/F_c). Smaller ε is closer to the exact law but stiffer (time
constant ≈ ε·D_ii/F_c): use method="Radau" then. friction_epsilon=None uses the
exact sign (discontinuous). friction=False drops b(q̇) altogether.

Torque limits. |τ_i| ≤ torque_limits_i: the controller's torque is clipped
before it is applied, and the clipped (applied) torque is recorded.

Joint limits (joint_limits: (n, 2) lower/upper, or {joint name: (lo, hi)};
±inf for none) are integrator events, located exactly, with two behaviours:

- limit_mode="stop": the simulation ends at the first limit reached; the
  result's `status` is "joint limit", `message` names the joint and time,
  and the last sample is the state at that instant.
- limit_mode="clamp": the joint hits a hard stop. The impact is perfectly
  inelastic: the impulse that zeroes that joint's velocity also changes the
  other joints' velocities as the mass matrix couples them (generalised
  momentum conserved apart from the stop's impulse; kinetic energy is lost).
  The joint then stays locked at the limit (q̈_k = 0, the others move with the
  reduced dynamics) while the stop has to push on it; it is released as soon as
  the stop would have to pull (the constraint torque changes sign). Every
  hit and release is listed in `result.events`.

Energy. E = ½ q̇ᵀ D(q) q̇ + P(q), with P = −Σ m_i gᵀ h_i (g the gravity
acceleration vector, h_i the centres of mass from the forward kinematics).
Without torques, friction and limits it is conserved: the test suite checks it.

Progress. With progress=None a bar is drawn on stderr when stderr is a
terminal (True/False force it); the C loop draws none (it is done first).
"""
from __future__ import annotations

import ctypes
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .control import ConstantTorque
from .native import C_METHODS, bind, native_system, tableau
from .plant import _Plant, _setup_models, friction_coefficients, plant_model  # noqa: F401

METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
LIMIT_MODES = ("stop", "clamp")
DEFAULT_FRICTION_EPSILON = 1e-2


@dataclass
class SimulationResult:
    """Samples of a simulation; arrays have time first (m samples) and joints last."""
    t: np.ndarray                       # (m,)
    q: np.ndarray                       # (m, n)
    qd: np.ndarray                      # (m, n)
    tau: np.ndarray                     # (m, n) applied (clipped) torques
    energy: np.ndarray                  # (m,) kinetic + potential
    kinetic: np.ndarray                 # (m,)
    potential: np.ndarray               # (m,)
    joint_names: list
    qref: np.ndarray | None = None      # (m, n) when the controller has a reference
    qdref: np.ndarray | None = None
    qddref: np.ndarray | None = None
    controller_state: np.ndarray | None = None   # (m, k) for controllers with states (PID)
    status: str = "done"                # "done", "joint limit" (stop mode), "failed"
    message: str = ""
    events: list = field(default_factory=list)
    controller: str = "none"
    robot_name: str = ""
    method: str = "RK45"
    engine: str = "c"                   # "c", "scipy+c" or "scipy" (see the module docstring)
    nfev: int = 0
    wall_time: float = 0.0

    @property
    def error(self) -> np.ndarray | None:
        """Tracking error q_ref − q (None without a reference)."""
        return None if self.qref is None else self.qref - self.q

    @property
    def n(self) -> int:
        return self.q.shape[1]

    def columns(self) -> tuple[list[str], np.ndarray]:
        """CSV header and table: t, q_*, qd_*, tau_*, energy, qref_* (when a reference exists)."""
        names = self.joint_names
        header = (["t"] + [f"q_{j}" for j in names] + [f"qd_{j}" for j in names]
                  + [f"tau_{j}" for j in names] + ["energy"])
        blocks = [self.t[:, None], self.q, self.qd, self.tau, self.energy[:, None]]
        if self.qref is not None:
            header += [f"qref_{j}" for j in names]
            blocks.append(self.qref)
        return header, np.hstack(blocks)

    def to_csv(self, path) -> Path:
        path = Path(path)
        header, table = self.columns()
        np.savetxt(path, table, delimiter=",", header=",".join(header), comments="",
                   fmt="%.12g")
        return path

    def __repr__(self):
        return (f"<SimulationResult {self.robot_name!r}, {self.controller}: {len(self.t)} samples, "
                f"t = {self.t[0]:g}..{self.t[-1]:g} s, {self.status}>")


def _joint_limits(joint_limits, names):
    n = len(names)
    lo, hi = np.full(n, -np.inf), np.full(n, np.inf)
    if joint_limits is None:
        return lo, hi
    if isinstance(joint_limits, dict):
        for key, (a, b) in joint_limits.items():
            if key not in names:
                raise ValueError(f"joint_limits: no joint {key!r} (joints: {', '.join(names)})")
            k = names.index(key)
            lo[k], hi[k] = float(a), float(b)
    else:
        arr = np.asarray(joint_limits, dtype=float)
        if arr.shape != (n, 2):
            raise ValueError(f"joint_limits: expected shape ({n}, 2) (lower, upper per joint), "
                             f"got {arr.shape}")
        lo, hi = arr[:, 0].copy(), arr[:, 1].copy()
    lo = np.where(np.isnan(lo), -np.inf, lo)
    hi = np.where(np.isnan(hi), np.inf, hi)
    if np.any(lo >= hi):
        k = int(np.argmax(lo >= hi))
        raise ValueError(f"joint_limits: joint {names[k]}: lower {lo[k]:g} is not below "
                         f"upper {hi[k]:g}")
    return lo, hi


class _Progress:
    def __init__(self, duration, enabled, stream=None):
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.duration = duration
        self.last = 0.0
        self.t0 = time.perf_counter()
        self.shown = False

    def update(self, t):
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self.last < 0.1:
            return
        self.last = now
        frac = min(max(t / self.duration, 0.0), 1.0)
        width = 30
        fill = int(round(frac * width))
        self.stream.write(f"\r  simulate [{'#' * fill}{'.' * (width - fill)}] {100 * frac:5.1f} %"
                          f"  t = {t:8.3f} s  ({now - self.t0:5.1f} s)")
        self.stream.flush()
        self.shown = True

    def close(self):
        if self.enabled and self.shown:
            self.last = 0.0
            self.update(self.duration)
            self.stream.write("\n")
            self.stream.flush()


# -- the simulation ---------------------------------------------------------------
def simulate(robot_or_numeric, controller=None, duration: float = 1.0, rate: float = 100.0,
             q0=None, qd0=None, rtol: float = 1e-6, atol: float = 1e-8, method: str = "RK45",
             torque_limits=None, joint_limits=None, limit_mode: str = "stop",
             friction: bool = True, friction_epsilon: float | None = DEFAULT_FRICTION_EPSILON,
             values=None, progress: bool | None = None, max_step: float = np.inf,
             max_events: int = 1000, engine: str = "auto") -> SimulationResult:
    """Integrate the arm's motion under `controller` for `duration` seconds.

    robot_or_numeric: a Robot (numeric values from the file, overridden by
      `values`) or a NumericDynamics model.
    controller: an object with `torque(t, q, qd) -> tau` (see robodyn.sim.control);
      None = no torque (free motion).
    rate: output samples per second (t = 0, 1/rate, ..., duration).
    q0, qd0: initial state (default zeros). rtol, atol, method: for solve_ivp
      (see the module docstring for the choice of method).
    torque_limits: |τ_i| ≤ limit (one number or one per joint).
    joint_limits, limit_mode ("stop" | "clamp"), friction, friction_epsilon,
      progress: see the module docstring.
    engine: "auto" (C where it can, see the module docstring) or "scipy" (solve_ivp
      with the controller in Python, whatever the plant).
    """
    wall0 = time.perf_counter()
    numeric, kin = _setup_models(robot_or_numeric, values)
    plant = _Plant(numeric)
    n = numeric.n
    names = list(kin.names)
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if limit_mode not in LIMIT_MODES:
        raise ValueError(f"limit_mode must be 'stop' or 'clamp', got {limit_mode!r}")
    if engine not in ("auto", "scipy"):
        raise ValueError(f"engine must be 'auto' or 'scipy', got {engine!r}")
    duration, rate = float(duration), float(rate)
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive, got {duration}")
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"rate must be positive, got {rate}")
    if not (rtol > 0 and atol > 0):
        raise ValueError(f"rtol and atol must be positive, got {rtol}, {atol}")

    def vec(x, name):
        if x is None:
            return np.zeros(n)
        a = np.asarray(x, dtype=float).reshape(-1)
        if a.shape != (n,):
            raise ValueError(f"{name}: expected {n} values (joints {', '.join(names)}), "
                             f"got {a.size}")
        return a.copy()

    q0, qd0 = vec(q0, "q0"), vec(qd0, "qd0")
    controller = ConstantTorque(n) if controller is None else controller
    if not hasattr(controller, "torque"):
        raise TypeError("controller needs a method torque(t, q, qd) -> tau")
    nz = int(getattr(controller, "n_states", 0) or 0)
    z0 = (np.asarray(controller.initial_state(), dtype=float).reshape(nz) if nz
          else np.zeros(0))
    tau_max = None
    if torque_limits is not None:
        tau_max = np.broadcast_to(np.abs(np.asarray(torque_limits, dtype=float)), (n,)).copy()
    lo, hi = _joint_limits(joint_limits, names)
    outside = (q0 < lo) | (q0 > hi)
    if np.any(outside):
        k = int(np.argmax(outside))
        raise ValueError(f"q0: joint {names[k]} = {q0[k]:g} is outside its limits "
                         f"[{lo[k]:g}, {hi[k]:g}]")

    # a mass matrix singular at the start (a link that moves no mass, as the published UR5)
    # would make the integrator creep forever: refuse, as forward dynamics does
    D0, _ = plant.terms(q0, np.zeros(n))
    eig = np.linalg.eigvalsh(D0)
    if eig[0] <= 1e-12 * abs(eig[-1]):
        from ..numeric.base import check_forward
        check_forward(np.full(n, np.nan), D0)

    # friction, smoothed
    if friction:
        Fv, Fc = friction_coefficients(numeric)
    else:
        Fv, Fc = np.zeros(n), np.zeros(n)
    has_coulomb = bool(np.any(Fc != 0))
    eps = friction_epsilon

    def b_smooth(qd):
        b = Fv * qd
        if has_coulomb:
            b = b + Fc * (np.tanh(qd / eps) if eps else np.sign(qd))
        return b

    def applied_torque(t, q, qd):
        tau = np.asarray(controller.torque(t, q, qd), dtype=float).reshape(n)
        if tau_max is not None:
            tau = np.clip(tau, -tau_max, tau_max)
        return tau

    # the C loops: the whole integration (explicit methods, no clamped joints), or the
    # right-hand side for SciPy's stiff methods; None where something runs in Python
    system = keep = None
    if engine == "auto":
        system, keep, _ = native_system(numeric, controller, tau_max=tau_max, lo=lo, hi=hi,
                                        Fv=Fv, Fc=Fc, eps=eps)
    clamps = limit_mode == "clamp" and bool(np.any(np.isfinite(lo)) or np.any(np.isfinite(hi)))
    grid = np.arange(int(np.floor(duration * rate + 1e-9)) + 1) / rate
    grid = grid[grid <= duration * (1 + 1e-12)]
    progress_bar = _Progress(duration, sys.stderr.isatty() if progress is None else progress)
    if system is not None and method in C_METHODS and not clamps:
        lib = bind(numeric.c_library)
        t, Y, status, message, events, nfev = _run_native(
            lib, system, method, grid, np.concatenate((q0, qd0, z0)), duration, rtol, atol,
            max_step, names, lo, hi)
        progress_bar.update(float(t[-1]) if len(t) else 0.0)   # one bar: the loop is done
        progress_bar.close()
        tau = np.empty((len(t), n))
        if len(t):
            lib.rd_torque(ctypes.byref(system), len(t), t.ctypes.data, Y.ctypes.data,
                          tau.ctypes.data)
        return _result(numeric, kin, controller, t, Y, tau, n, nz, names, status, message,
                       events, method, "c", nfev, wall0)
    c_rhs = None
    if system is not None:
        lib = bind(numeric.c_library)
        sys_ref = ctypes.byref(system)

        def c_rhs(t, y):
            y = np.ascontiguousarray(y, dtype=np.float64)
            out = np.empty_like(y)
            lib.rd_rhs(sys_ref, t, y.ctypes.data, out.ctypes.data)
            return out

    from scipy.integrate import solve_ivp          # only here: its import takes a while
    locked: dict[int, float] = {}          # joint -> side (+1 upper, -1 lower)

    def accelerations(t, y):
        q, qd = y[:n], y[n:2 * n]
        if nz:
            controller.state = y[2 * n:]
        tau = applied_torque(t, q, qd)
        D, bias = plant.terms(q, qd)
        f = tau - bias - b_smooth(qd)
        if not locked:
            return np.linalg.solve(D, f), None, f, D
        L = np.array(sorted(locked))
        F = np.array([k for k in range(n) if k not in locked], dtype=int)
        qdd = np.zeros(n)
        if F.size:
            qdd[F] = np.linalg.solve(D[np.ix_(F, F)], f[F])
        lam = D[np.ix_(L, F)] @ qdd[F] - f[L]          # torque the stops exert
        return qdd, dict(zip(L.tolist(), lam.tolist())), f, D

    def rhs(t, y):
        if c_rhs is not None and not locked:
            progress_bar.update(t)
            return c_rhs(t, y)
        qdd, _, _, _ = accelerations(t, y)
        qd = y[n:2 * n]
        if locked:
            qd = qd.copy()
            qd[list(locked)] = 0.0
        out = np.empty_like(y)
        out[:n] = qd
        out[n:2 * n] = qdd
        if nz:
            out[2 * n:] = np.asarray(controller.state_derivative(t, y[:n], y[n:2 * n]),
                                     dtype=float).reshape(nz)
        if not math.isfinite(sum(y.tolist()) + sum(out.tolist())):
            _blown_up(t, y, out, names)         # the state overflowed: give up, say where
        progress_bar.update(t)
        return out

    def make_events():
        evs = []
        for k in range(n):
            if k in locked:
                side = locked[k]

                def release(t, y, k=k, side=side):
                    _, lam, _, _ = accelerations(t, y)
                    return -side * lam[k]                   # >= 0 while the stop pushes
                release.terminal, release.direction = True, -1
                release.info = ("release", k)
                evs.append(release)
                continue
            if np.isfinite(lo[k]):
                def lower(t, y, k=k):
                    return y[k] - lo[k]
                lower.terminal, lower.direction = True, -1
                lower.info = ("lower", k)
                evs.append(lower)
            if np.isfinite(hi[k]):
                def upper(t, y, k=k):
                    return hi[k] - y[k]
                upper.terminal, upper.direction = True, -1
                upper.info = ("upper", k)
                evs.append(upper)
        return evs

    ts, ys = [], []
    status, message, events, nfev = "done", "", [], 0
    t_now, y = 0.0, np.concatenate((q0, qd0, z0))
    zero_length = 0
    try:
        while True:
            evs = make_events()
            t_eval = grid[(grid >= t_now) & (grid <= duration)]
            if ts:
                t_eval = t_eval[t_eval > ts[-1][-1]]
            sol = solve_ivp(rhs, (t_now, duration), y, method=method, t_eval=t_eval, rtol=rtol,
                            atol=atol, events=evs or None, max_step=max_step)
            nfev += sol.nfev
            if sol.t.size:
                ts.append(sol.t)
                ys.append(sol.y.T)
            if sol.status == -1:
                t_fail = sol.t[-1] if sol.t.size else t_now
                status, message = "failed", f"integration failed at t = {t_fail:g} s: {sol.message}"
                break
            if sol.status != 1:
                break
            # the earliest terminal event
            fired = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
            t_e, i = min(fired)
            y_e = np.array(sol.y_events[i][0], dtype=float)
            kind, k = evs[i].info
            zero_length = zero_length + 1 if t_e - t_now <= 1e-12 * max(1.0, duration) else 0
            if zero_length > 50 or len(events) >= max_events:
                status = "failed"
                message = (f"too many joint-limit events around t = {t_e:g} s "
                           f"(joint {names[k]} chatters at its limit)")
                break
            if kind == "release":
                side = locked.pop(k)
                events.append({"t": float(t_e), "joint": names[k], "event": "release",
                               "limit": "upper" if side > 0 else "lower"})
            else:
                side = 1.0 if kind == "upper" else -1.0
                limit = hi[k] if side > 0 else lo[k]
                events.append({"t": float(t_e), "joint": names[k], "event": "hit",
                               "limit": kind, "q": float(limit),
                               "qd": float(y_e[n + k])})
                if limit_mode == "stop":
                    if not ts or t_e > ts[-1][-1]:
                        ts.append(np.array([t_e]))
                        ys.append(y_e[None, :])
                    status = "joint limit"
                    message = (f"joint {names[k]} reached its {kind} limit {limit:g} at "
                               f"t = {t_e:.6g} s")
                    break
                y_e[k] = limit
                qd_before = y_e[n:2 * n].copy()
                y_e = _inelastic_stop(plant, y_e, n, list(locked) + [k])
                events[-1]["q_all"] = y_e[:n].tolist()
                events[-1]["qd_before"] = qd_before.tolist()
                events[-1]["qd_after"] = y_e[n:2 * n].tolist()
                locked[k] = side
                # lock only if the stop has to push; otherwise the joint leaves the limit
                _, lam, _, _ = accelerations(t_e, y_e)
                if -side * lam[k] < 0:
                    locked.pop(k)
                else:
                    events[-1]["event"] = "hit (locked)"
            t_now, y = float(t_e), y_e
            if t_now >= duration:
                break
    finally:
        progress_bar.close()

    t = np.concatenate(ts) if ts else np.array([0.0])
    Y = np.vstack(ys) if ys else np.concatenate((q0, qd0, z0))[None, :]
    tau = np.empty((len(t), n))
    for m_ in range(len(t)):
        if nz:
            controller.state = Y[m_, 2 * n:]
        tau[m_] = applied_torque(t[m_], Y[m_, :n], Y[m_, n:2 * n])
    return _result(numeric, kin, controller, t, Y, tau, n, nz, names, status, message, events,
                   method, "scipy+c" if c_rhs is not None else "scipy", nfev, wall0)


_C_STATUS = {-1: "the step size became too small", -2: "the state is no longer finite",
             -3: "too many steps", -4: "out of memory"}


def _run_native(lib, system, method, grid, y0, duration, rtol, atol, max_step, names, lo, hi):
    """The integration in C: (t, Y, status, message, events, nfev)."""
    dim = y0.size
    n = len(names)
    tb, _ = tableau(method)
    m = len(grid)
    Y = np.empty((m + 1, dim))
    count, nfev = ctypes.c_long(0), ctypes.c_long(0)
    which, reached = ctypes.c_int(-1), ctypes.c_double(0.0)
    event = np.empty(dim + 1)
    y0 = np.ascontiguousarray(y0, dtype=np.float64)
    grid = np.ascontiguousarray(grid, dtype=np.float64)
    max_steps = 10_000_000                   # bounded work whatever the tolerances
    code = lib.rd_integrate(ctypes.byref(system), ctypes.byref(tb), 0.0, duration,
                            y0.ctypes.data, rtol, atol,
                            float(max_step) if np.isfinite(max_step) else 1e300, max_steps, m,
                            grid.ctypes.data, Y.ctypes.data, ctypes.byref(count),
                            event.ctypes.data, ctypes.byref(which), ctypes.byref(nfev),
                            ctypes.byref(reached))
    k = count.value
    t = grid[:k].copy()
    status, message, events = "done", "", []
    if code == 1:
        j, side = divmod(which.value, 2)
        kind = "upper" if side else "lower"
        limit = hi[j] if side else lo[j]
        t_e = float(event[0])
        events.append({"t": t_e, "joint": names[j], "event": "hit", "limit": kind,
                       "q": float(limit), "qd": float(event[1 + n + j])})
        if not k or t_e > t[-1]:
            t = np.append(t, t_e)
            Y[k] = event[1:]
            k += 1
        status = "joint limit"
        message = f"joint {names[j]} reached its {kind} limit {limit:g} at t = {t_e:.6g} s"
    elif code < 0:
        if code in (-1, -2, -3):
            y_last = np.ascontiguousarray(event[1:])
            dy = np.empty_like(y_last)
            lib.rd_rhs(ctypes.byref(system), float(event[0]), y_last.ctypes.data,
                       dy.ctypes.data)
            if not (np.all(np.isfinite(y_last)) and np.all(np.isfinite(dy))):
                _blown_up(float(event[0]), y_last, dy, names)   # overflowed: say where
        status = "failed"
        message = (f"integration failed at t = {reached.value:g} s: "
                   f"{_C_STATUS.get(code, f'error {code}')}")
    return t, Y[:k].copy(), status, message, events, nfev.value


def _result(numeric, kin, controller, t, Y, tau, n, nz, names, status, message, events, method,
            engine, nfev, wall0):
    q, qd = Y[:, :n], Y[:, n:2 * n]
    if nz:
        controller.state = Y[-1, 2 * n:].copy()      # as the Python path leaves it: the end
    D = np.asarray(numeric.mass_matrix(q), dtype=float)
    kinetic = 0.5 * np.einsum("mi,mij,mj->m", qd, D, qd)
    potential = kin.potential_energy(q)
    ref = getattr(controller, "reference", None)
    qref = qdref = qddref = None
    if ref is not None:
        qref, qdref, qddref = (np.asarray(a, dtype=float) for a in ref.evaluate(t))
    return SimulationResult(
        t=t, q=q, qd=qd, tau=tau, energy=kinetic + potential, kinetic=kinetic,
        potential=potential, joint_names=names, qref=qref, qdref=qdref, qddref=qddref,
        controller_state=Y[:, 2 * n:].copy() if nz else None, status=status, message=message,
        events=events,
        controller=getattr(controller, "name", type(controller).__name__),
        robot_name=kin.robot.name, method=method, engine=engine, nfev=nfev,
        wall_time=time.perf_counter() - wall0)


def _blown_up(t, y, dy, names):
    """NumericError naming the first non-finite (or overflowing) state or derivative."""
    from ..numeric.base import NumericError
    n = len(names)
    labels = ([f"q_{m}" for m in names] + [f"qd_{m}" for m in names]
              + [f"controller state {k + 1}" for k in range(len(y) - 2 * n)])
    d_labels = [f"qd_{m}" for m in names] + [f"qdd_{m}" for m in names] + labels[2 * n:]
    bad = next((labels[k] for k, v in enumerate(y) if not np.isfinite(v)), None)
    bad = bad or next((d_labels[k] for k, v in enumerate(dy) if not np.isfinite(v)), "the state")
    raise NumericError(f"the simulation blew up at t = {t:.6g} s: {bad} overflows double "
                       "precision (initial velocities or torques too large?); giving up")


def _inelastic_stop(plant, y, n, stopped):
    """Velocities after a perfectly inelastic impact zeroing the joints `stopped`.

    D (q̇⁺ − q̇⁻) = E ι (impulses ι on the stopped joints only), with q̇⁺_S = 0:
    (Eᵀ D⁻¹ E) ι = −q̇⁻_S.
    """
    q, qd = y[:n], y[n:2 * n]
    D, _ = plant.terms(q, qd)
    S = np.array(sorted(set(stopped)), dtype=int)
    Dinv_E = np.linalg.solve(D, np.eye(n)[:, S])
    iota = np.linalg.solve(Dinv_E[S, :], -qd[S])
    out = y.copy()
    out[n:2 * n] = qd + Dinv_E @ iota
    out[n + S] = 0.0
    return out


__all__ = ["simulate", "SimulationResult", "METHODS", "LIMIT_MODES", "DEFAULT_FRICTION_EPSILON"]
