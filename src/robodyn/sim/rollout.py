"""Many simulations at once: `rollout`, N initial states integrated with fixed steps in C.

    >>> res = robodyn.rollout(robot, q0s, steps=1000, dt=1e-3)            # q0s: (N, n)
    >>> res.q.shape                                                       # (N, 1001, n)
    >>> robodyn.rollout(robot, q0s, steps=500, dt=2e-3, controller={
    ...     "kind": "pd-gravity", "kp": kps, "kd": 20, "target": goals})   # per-rollout gains

The loop is integrator.c's `rd_rollout`, compiled into the model's library:
OpenMP threads take groups of rollouts, and every Runge-Kutta stage of a group
is one call of the model's batched (SIMD) forward dynamics.

Methods: "rk4" (classical Runge-Kutta, 4 evaluations a step) and "euler"
(semi-implicit, symplectic Euler: q̇ += dt q̈(q, q̇); q += dt q̇).

Torques: `tau` constant per rollout (n,) or (N, n), or per step (N, steps, n).
A built-in `controller` adds to it: a mapping with "kind" ("pd", "pd-gravity",
"computed-torque"), "kp", "kd" (a number, (n,) or (N, n): per-joint gains of
each rollout, diagonal) and "target" ((n,) or (N, n) set-points, q̇_ref = 0):

    pd               τ = Kp (q* − q) − Kd q̇
    pd-gravity       τ = Kp (q* − q) − Kd q̇ + G(q)
    computed-torque  τ = ID(q, q̇, Kp (q* − q) − Kd q̇)   (the plant's own model; 1/s², 1/s)

The torque of a step is computed from the state at its start and held over the
step (zero-order hold, as a digital controller and MuJoCo's controls are);
`torque_limits` clip it. `result.tau[:, k]` is what step k applied.

Friction is the plant's (viscous and Coulomb), with sign(q̇) smoothed to
tanh(q̇/ε) as in `simulate` (friction_epsilon; None: the exact sign).

Without a C compiler the same loop runs in NumPy on the batched kernels.
"""
from __future__ import annotations

import ctypes
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..numeric.base import NumericDynamics
from .integrate import DEFAULT_FRICTION_EPSILON
from .plant import friction_coefficients, plant_model
from .native import KIND, Keep, RdRollout, bind, is_native, model_friction

METHODS = ("rk4", "euler")
CONTROLLERS = ("pd", "pd-gravity", "computed-torque")


@dataclass
class RolloutResult:
    t: np.ndarray          # (steps + 1,)
    q: np.ndarray          # (N, steps + 1, n)
    qd: np.ndarray         # (N, steps + 1, n)
    tau: np.ndarray        # (N, steps, n): the torque each step applied
    method: str = "rk4"
    engine: str = "c"

    def __repr__(self):
        N, m, n = self.q.shape
        return (f"<RolloutResult {N} rollouts x {m - 1} steps, {n} joints, {self.method}, "
                f"{self.engine}>")


def _plant(robot, values):
    if isinstance(robot, NumericDynamics):
        return robot
    if isinstance(robot, (str, Path)):
        from .. import load
        robot = load(robot)
    return plant_model(robot, values)


def _per_rollout(x, N, n, name):
    a = np.asarray(x, dtype=float)
    if a.ndim == 0 or a.shape == (n,) or a.shape == (N, n):
        out = np.ascontiguousarray(np.broadcast_to(a, (N, n)), dtype=np.float64)
        if not np.all(np.isfinite(out)):
            raise ValueError(f"{name}: values must be finite")
        return out
    raise ValueError(f"{name}: expected a number, {n} values or shape ({N}, {n}), got {a.shape}")


def rollout(robot, q0, qd0=None, *, steps: int, dt: float, tau=None, controller=None,
            method: str = "rk4", values=None, friction: bool = True,
            friction_epsilon: float | None = DEFAULT_FRICTION_EPSILON, torque_limits=None,
            threads: int | None = None) -> RolloutResult:
    """Integrate N initial states (q0, qd0: (N, n), or (n,) for one) for `steps` steps of `dt`.

    robot: a Robot, a robot file or shipped name, or a NumericDynamics (a compiled
    model runs in C). Returns t (steps + 1,), q and qd (N, steps + 1, n), tau (N, steps, n).
    """
    plant = _plant(robot, values)
    n = plant.n
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    steps = int(steps)
    if steps < 1 or steps > 10**8:
        raise ValueError(f"steps must be between 1 and 1e8, got {steps}")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be positive, got {dt}")
    q0 = np.atleast_2d(np.asarray(q0, dtype=float))
    if q0.ndim != 2 or q0.shape[1] != n:
        raise ValueError(f"q0: expected shape (N, {n}), got {np.shape(q0)}")
    N = q0.shape[0]
    if N * (steps + 1) * n > 2 * 10**8:
        raise ValueError(f"{N} rollouts x {steps} steps x {n} joints: the result would not fit "
                         f"in memory (at most 2e8 numbers per array)")
    q0 = np.ascontiguousarray(q0)
    qd0 = np.zeros_like(q0) if qd0 is None else _per_rollout(qd0, N, n, "qd0")
    tau_mode, tau_arr = 0, None
    if tau is not None:
        t_ = np.asarray(tau, dtype=float)
        if t_.shape == (N, steps, n):
            tau_mode, tau_arr = 2, np.ascontiguousarray(t_)
        else:
            tau_mode, tau_arr = 1, _per_rollout(t_, N, n, "tau")
    kind, kp, kd, target = 0, None, None, None
    if controller is not None:
        spec = dict(controller)
        name = spec.pop("kind", None)
        if name not in CONTROLLERS:
            raise ValueError(f"controller kind must be one of {', '.join(CONTROLLERS)}, "
                             f"got {name!r}")
        kind = KIND[name]
        if "kp" not in spec or "kd" not in spec:
            raise ValueError(f"controller {name}: give its gains kp and kd")
        kp = _per_rollout(spec.pop("kp"), N, n, "kp")
        kd = _per_rollout(spec.pop("kd"), N, n, "kd")
        target = _per_rollout(spec.pop("target", np.zeros(n)), N, n, "target")
        if spec:
            raise ValueError(f"controller: unknown keys {', '.join(sorted(spec))}")
    tau_max = None
    if torque_limits is not None:
        limits = np.abs(np.asarray(torque_limits, dtype=float))
        tau_max = np.ascontiguousarray(np.broadcast_to(limits, (n,)))
    Fv, Fc = friction_coefficients(plant) if friction else (np.zeros(n), np.zeros(n))
    model_b = bool(np.any(friction_coefficients(plant)[0] != 0)
                   or np.any(friction_coefficients(plant)[1] != 0))
    eps = float(friction_epsilon or 0.0)
    t = np.arange(steps + 1) * float(dt)
    if is_native(plant):
        q, qd, applied = _rollout_c(plant, N, n, steps, dt, method, q0, qd0, tau_mode, tau_arr,
                                    kind, kp, kd, target, tau_max, Fv, Fc, eps, model_b, threads)
        return RolloutResult(t, q, qd, applied, method, "c")
    q, qd, applied = _rollout_numpy(plant, N, n, steps, dt, method, q0, qd0, tau_mode, tau_arr,
                                    kind, kp, kd, target, tau_max, Fv, Fc, eps, model_b)
    return RolloutResult(t, q, qd, applied, method, "numpy")


def _rollout_c(plant, N, n, steps, dt, method, q0, qd0, tau_mode, tau_arr, kind, kp, kd, target,
               tau_max, Fv, Fc, eps, model_b, threads):
    lib = bind(plant.c_library)
    keep = Keep()
    a = RdRollout()
    a.N, a.steps, a.n, a.method, a.dt = N, steps, n, METHODS.index(method), float(dt)
    a.q0, a.qd0 = keep(q0), keep(qd0)
    a.tau_mode, a.tau = tau_mode, keep(tau_arr)
    a.kind, a.kp, a.kd, a.target = kind, keep(kp), keep(kd), keep(target)
    a.tau_max = keep(tau_max)
    if np.any(Fv != 0) or np.any(Fc != 0):
        a.Fv, a.Fc = keep(Fv), keep(Fc)
    a.eps = eps
    a.fd = plant.c_function("forward_dynamics", batch=True)
    a.id = plant.c_function("inverse_dynamics", batch=True)
    a.gravity = plant.c_function("gravity", batch=True)
    Fvm, Fcm = model_friction(plant)
    if Fvm is not None:
        a.Fvm, a.Fcm = keep(Fvm), keep(Fcm)
    if (kind == KIND["computed-torque"] and not a.id) or (kind == KIND["pd-gravity"]
                                                         and not a.gravity):
        raise ValueError("the compiled model lacks the controller's function")
    q = np.empty((N, steps + 1, n))
    qd = np.empty((N, steps + 1, n))
    applied = np.empty((N, steps, n))
    a.q_out, a.qd_out, a.tau_out = q.ctypes.data, qd.ctypes.data, applied.ctypes.data
    a.threads = int(threads if threads is not None else plant.threads)
    a.group = 16 if N >= 16 * a.threads else max(1, -(-N // max(1, a.threads)))
    if lib.rd_rollout(ctypes.byref(a)) != 0:
        raise MemoryError("rollout: out of memory in the C loop")
    return q, qd, applied


def _rollout_numpy(plant, N, n, steps, dt, method, q0, qd0, tau_mode, tau_arr, kind, kp, kd,
                   target, tau_max, Fv, Fc, eps, model_b):
    """The same loop on a batched NumPy model (no C compiler)."""
    def accel(q, qd, tau):
        f = tau
        if model_b:
            f = f + plant.friction(qd)
        if np.any(Fv != 0) or np.any(Fc != 0):
            f = f - Fv * qd - Fc * (np.tanh(qd / eps) if eps > 0 else np.sign(qd))
        return plant.forward_dynamics(q, qd, f)

    q_out = np.empty((N, steps + 1, n))
    qd_out = np.empty((N, steps + 1, n))
    applied = np.empty((N, steps, n))
    q, qd = q0.copy(), qd0.copy()
    q_out[:, 0], qd_out[:, 0] = q, qd
    for k in range(steps):
        tau = np.zeros((N, n)) if tau_mode == 0 else (tau_arr if tau_mode == 1 else tau_arr[:, k])
        if kind:
            v = kp * (target - q) - kd * qd
            if kind == KIND["computed-torque"]:
                tau = tau + plant.inverse_dynamics(q, qd, v)
            elif kind == KIND["pd-gravity"]:
                tau = tau + v + plant.gravity(q)
            else:
                tau = tau + v
        if tau_max is not None:
            tau = np.clip(tau, -tau_max, tau_max)
        if method == "euler":
            qd = qd + dt * accel(q, qd, tau)
            q = q + dt * qd
        else:
            a1 = accel(q, qd, tau)
            v2, a2 = qd + dt / 2 * a1, accel(q + dt / 2 * qd, qd + dt / 2 * a1, tau)
            v3, a3 = qd + dt / 2 * a2, accel(q + dt / 2 * v2, qd + dt / 2 * a2, tau)
            v4, a4 = qd + dt * a3, accel(q + dt * v3, qd + dt * a3, tau)
            q = q + dt / 6 * (qd + 2 * v2 + 2 * v3 + v4)
            qd = qd + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        q_out[:, k + 1], qd_out[:, k + 1], applied[:, k] = q, qd, tau
    return q_out, qd_out, applied


__all__ = ["rollout", "RolloutResult", "METHODS", "CONTROLLERS"]
