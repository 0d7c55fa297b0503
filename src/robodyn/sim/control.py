"""Joint-space controllers: small classes with one method, `torque(t, q, qd) -> tau`.

Write your own by subclassing `Controller` (or any object with that method):

    class Spring(Controller):
        def torque(self, t, q, qd):
            return -50.0 * q - 5.0 * qd

    robodyn.simulate(robot, Spring(), duration=2.0)

`simulate` calls `torque` at the integrator's trial points (also rejected
steps and, afterwards, the output times), so it must be a function of its
arguments. A controller with internal dynamics (the PID's integral) declares
`n_states`; its state then lives in the integrated state vector: `simulate`
sets `controller.state` before every call and integrates
`state_derivative(t, q, qd)`.

Gains `kp`, `kd`, `ki` are a number (every joint), one number per joint, or a
full n×n matrix. The error is e = q_ref − q (and ė = q̇_ref − q̇).

| name (`--controller`) | class | torque |
|---|---|---|
| none        | `ConstantTorque` | τ = τ₀ (0: free motion) |
| pd          | `PD`             | τ = Kp e + Kd ė |
| pd-gravity  | `PDGravity`      | τ = Kp e + Kd ė + G(q) |
| pid         | `PID`            | τ = Kp e + Kd ė + Ki ∫e, with anti-windup |
| computed-torque | `ComputedTorque` | τ = D(q)(q̈_ref + Kd ė + Kp e) + C + G + b |
| computed-torque-wrong | `ComputedTorque` of `scaled_model(robot, s)` | the same with every link's mass and inertia × s |

With the PD controller alone the arm settles where Kp (q_ref − q) = G(q): the
steady-state error is e = Kp⁻¹ G(q) at the final pose q (the test suite solves
this fixed point). With computed torque and an exact model the error obeys
ë + Kd ė + Kp e = 0 (gains in 1/s² and 1/s: Kp = ω², Kd = 2ζω).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import sympy as sp

from .trajectory import Setpoint, Trajectory


def gain_matrix(k, n: int, name: str = "gain") -> np.ndarray:
    """A number, n numbers (diagonal) or an n×n matrix, as an n×n matrix."""
    k = np.asarray(k, dtype=float)
    if k.ndim == 0:
        return float(k) * np.eye(n)
    if k.shape == (n,):
        return np.diag(k)
    if k.shape == (n, n):
        return k.copy()
    raise ValueError(f"{name}: expected a number, {n} numbers or an {n}x{n} matrix, "
                     f"got shape {k.shape}")


def as_reference(reference, n: int | None = None) -> Trajectory | None:
    """A Trajectory from a Trajectory, a constant joint vector, or None."""
    if reference is None or isinstance(reference, Trajectory):
        return reference
    if hasattr(reference, "evaluate"):
        return reference
    ref = Setpoint(reference)
    if n is not None and ref.n != n:
        raise ValueError(f"reference: expected {n} joint values, got {ref.n}")
    return ref


class Controller:
    """Base class. `reference` (a Trajectory or None) is what `simulate` records as q_ref."""
    name = "controller"
    n_states = 0
    reference: Trajectory | None = None

    def torque(self, t, q, qd):
        raise NotImplementedError

    # controllers with internal dynamics -------------------------------------
    state: np.ndarray = np.zeros(0)

    def initial_state(self) -> np.ndarray:
        return np.zeros(self.n_states)

    def state_derivative(self, t, q, qd) -> np.ndarray:
        return np.zeros(self.n_states)

    def _errors(self, t, q, qd):
        qr, qdr, qddr = self.reference.evaluate(t)
        return qr - q, qdr - qd, qddr

    def __repr__(self):
        return f"<{type(self).__name__} {self.name}>"


class ConstantTorque(Controller):
    """τ = τ₀ at all times; τ₀ = 0 (the default) is free, unforced motion."""
    name = "none"

    def __init__(self, n: int, tau=None):
        self.n = n
        self.tau0 = np.zeros(n) if tau is None else np.broadcast_to(
            np.asarray(tau, dtype=float), (n,)).copy()

    def torque(self, t, q, qd):
        return self.tau0.copy()


class PD(Controller):
    """τ = Kp (q_ref − q) + Kd (q̇_ref − q̇). Gains in N m/rad and N m s/rad (N/m, N s/m)."""
    name = "pd"

    def __init__(self, kp, kd, reference, n: int | None = None):
        self.reference = as_reference(reference, n)
        self.n = self.reference.n
        self.Kp = gain_matrix(kp, self.n, "kp")
        self.Kd = gain_matrix(kd, self.n, "kd")

    def torque(self, t, q, qd):
        e, ed, _ = self._errors(t, q, qd)
        return self.Kp @ e + self.Kd @ ed


class PDGravity(PD):
    """τ = Kp e + Kd ė + G(q): PD plus gravity compensation from a model (`numeric`)."""
    name = "pd-gravity"

    def __init__(self, numeric, kp, kd, reference):
        super().__init__(kp, kd, reference, numeric.n)
        self.model = numeric

    def torque(self, t, q, qd):
        return super().torque(t, q, qd) + self.model.gravity(q)


class PID(Controller):
    """τ = Kp e + Kd ė + I, İ = Ki e, with anti-windup of the integral term I.

    The integral term I (a torque, one per joint) is the controller's state.
    anti_windup:
      "clamp" (integral clamping / conditional integration): |I_i| ≤ i_limit_i;
          the integral stops growing while it is at the limit and the error
          pushes it further, and restarts as soon as the error reverses (the
          state may pass the limit by the integration error; the value used is
          clipped to it).
      "back-calculation": İ = Ki e + (sat(τ) − τ) / t_track, which bleeds the
          integral off while the actuator saturates (needs `torque_limits`;
          t_track defaults to √(Ti Td) or Ti, Ti = Kp/Ki, Td = Kd/Kp, as
          Åström & Hägglund recommend).
      None: no protection.
    `torque_limits` (|τ_i| ≤ limit) are also applied to the returned torque.
    """
    name = "pid"

    def __init__(self, kp, ki, kd, reference, n: int | None = None, anti_windup="clamp",
                 i_limit=None, torque_limits=None, t_track=None, gravity_model=None):
        self.reference = as_reference(reference, n)
        self.n = n = self.reference.n
        self.n_states = n
        self.Kp, self.Ki, self.Kd = (gain_matrix(k, n, nm) for k, nm in
                                     ((kp, "kp"), (ki, "ki"), (kd, "kd")))
        if anti_windup not in ("clamp", "back-calculation", None):
            raise ValueError(f"anti_windup: use 'clamp', 'back-calculation' or None, "
                             f"got {anti_windup!r}")
        self.anti_windup = anti_windup
        self.torque_limits = None
        if torque_limits is not None:
            limits = np.abs(np.asarray(torque_limits, dtype=float))
            self.torque_limits = np.broadcast_to(limits, (n,)).copy()
        if i_limit is None:
            i_limit = self.torque_limits if self.torque_limits is not None else np.inf
        self.i_limit = np.broadcast_to(np.abs(np.asarray(i_limit, dtype=float)), (n,)).copy()
        if anti_windup == "back-calculation":
            if self.torque_limits is None:
                raise ValueError("back-calculation anti-windup needs torque_limits")
            if t_track is None:
                kp_, ki_, kd_ = np.diag(self.Kp), np.diag(self.Ki), np.diag(self.Kd)
                with np.errstate(divide="ignore", invalid="ignore"):
                    Ti = np.where(ki_ > 0, kp_ / ki_, 1.0)
                    Td = np.where(kp_ > 0, kd_ / kp_, 0.0)
                t_track = np.where(Td > 0, np.sqrt(Ti * Td), Ti)
            self.t_track = np.broadcast_to(np.asarray(t_track, dtype=float), (n,)).copy()
        self.gravity_model = gravity_model
        self.state = np.zeros(n)

    def _raw(self, t, q, qd):
        e, ed, _ = self._errors(t, q, qd)
        integral = np.clip(self.state, -self.i_limit, self.i_limit)
        tau = self.Kp @ e + self.Kd @ ed + integral
        if self.gravity_model is not None:
            tau = tau + self.gravity_model.gravity(q)
        return tau, e

    def _saturate(self, tau):
        if self.torque_limits is None:
            return tau
        return np.clip(tau, -self.torque_limits, self.torque_limits)

    def torque(self, t, q, qd):
        return self._saturate(self._raw(t, q, qd)[0])

    def state_derivative(self, t, q, qd):
        tau, e = self._raw(t, q, qd)
        rate = self.Ki @ e
        if self.anti_windup == "clamp":
            at_limit = np.abs(self.state) >= self.i_limit
            rate = np.where(at_limit & (np.sign(rate) == np.sign(self.state)), 0.0, rate)
        elif self.anti_windup == "back-calculation":
            rate = rate + (self._saturate(tau) - tau) / self.t_track
        return rate


class ComputedTorque(Controller):
    """τ = D(q)(q̈_ref + Kd ė + Kp e) + C(q, q̇) + G(q) + b(q̇) from a model (`numeric`).

    kp, kd are the gains of the error dynamics ë + Kd ė + Kp e = 0 (1/s², 1/s).
    With the plant's own model the tracking is exact up to the integration
    error; with a wrong one (`scaled_model`) the error stays bounded for
    moderate mismatches — the robustness the textbook's control chapter shows.
    b(q̇) is the model's own friction law, with the exact sign(q̇); the
    simulator's plant smooths Coulomb friction (see robodyn.sim.integrate), so
    near q̇ = 0 the two differ by up to F_c.
    """
    name = "computed-torque"

    def __init__(self, numeric, kp, kd, reference):
        self.model = numeric
        self.reference = as_reference(reference, numeric.n)
        self.n = numeric.n
        self.Kp = gain_matrix(kp, self.n, "kp")
        self.Kd = gain_matrix(kd, self.n, "kd")

    def torque(self, t, q, qd):
        e, ed, qddr = self._errors(t, q, qd)
        v = qddr + self.Kd @ ed + self.Kp @ e
        return self.model.inverse_dynamics(q, qd, v)


def scaled_model(robot, mass_scale: float = 1.2, inertia: bool = True):
    """A copy of `robot` whose link masses (and inertia tensors) are multiplied by mass_scale.

    What a controller with a wrong model uses: the same geometry, every link
    `mass_scale` times as heavy (inertia=True keeps each link's shape, so its
    inertia scales too; inertia=False changes the masses only).
    """
    s = sp.Float(mass_scale)
    joints = []
    for j in robot.joints:
        link = j.link
        new = replace(link, mass=link.mass * s,
                      inertia=sp.ImmutableMatrix(link.inertia * s) if inertia else link.inertia)
        joints.append(replace(j, link=new))
    return replace(robot, joints=tuple(joints), name=f"{robot.name} (masses x{mass_scale:g})")


def wrong_model_computed_torque(robot, kp, kd, reference, mass_scale: float = 1.2,
                                values=None, inertia: bool = True) -> ComputedTorque:
    """Computed torque whose model has every link's mass scaled by `mass_scale`.

    The model is the scaled robot compiled (the NumPy kernels without a compiler).
    """
    from .plant import plant_model
    ctl = ComputedTorque(plant_model(scaled_model(robot, mass_scale, inertia), values),
                         kp, kd, reference)
    ctl.name = "computed-torque-wrong"
    ctl.mass_scale = mass_scale
    return ctl


CONTROLLERS = ("none", "pd", "pd-gravity", "pid", "computed-torque", "computed-torque-wrong")

__all__ = ["Controller", "ConstantTorque", "PD", "PDGravity", "PID", "ComputedTorque",
           "scaled_model", "wrong_model_computed_torque", "gain_matrix", "as_reference",
           "CONTROLLERS"]
