"""Excitation: a periodic trajectory that makes the base regressor well-conditioned.

Each joint follows a finite Fourier series (Swevers et al. 1997) of base
angular frequency ω = 2π F and K harmonics,

    q_j(t) = q0_j + Σ_k  a_jk/(kω) sin(kωt) − b_jk/(kω) cos(kωt),

so q, q̇ and q̈ are linear in the coefficients z = (q0, a, b) and periodic:
identification can average periods and needs no start-up transient. The
design minimises log cond(W_b(z)), W_b the base regressor stacked over one
period, with SciPy's SLSQP under the position and velocity limits imposed on
a fine time grid (constraints linear in z, with exact Jacobians). The
objective's gradient comes from finite differences evaluated together: all
n(2K+1) perturbed trajectories go through the NumPy regressor as one batch.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import BaseParameters, base_parameters

DEFAULT_VELOCITY = (2.0, 0.5)       # rad/s revolute, m/s prismatic, where no limit is given
DEFAULT_RANGE = (np.pi, 0.5)        # ± rad revolute, ± m prismatic
GRID = 120                          # limit checks per period
MARGIN = 0.02                       # of each limit's range, kept free


class ExcitationError(ValueError):
    """Limits or options that leave no room for a trajectory."""


@dataclass
class FourierTrajectory:
    q0: np.ndarray          # (n,)
    a: np.ndarray           # (n, K)
    b: np.ndarray           # (n, K)
    frequency: float        # base frequency F, Hz

    @property
    def harmonics(self) -> int:
        return self.a.shape[1]

    def evaluate(self, t):
        """(q, q̇, q̈), each (m, n), at times t (m,)."""
        t = np.asarray(t, dtype=float)
        Aq, Av, Aa = basis(t, self.harmonics, self.frequency)
        return (_apply(Aq, self.q0, self.a, self.b), _apply(Av, None, self.a, self.b),
                _apply(Aa, None, self.a, self.b))


def basis(t, K: int, F: float):
    """(m, 1 + 2K) rows [1, sin/kω, −cos/kω], their first and second derivatives."""
    w = 2 * np.pi * F
    k = np.arange(1, K + 1)
    phase = np.outer(t, k * w)
    s, c = np.sin(phase), np.cos(phase)
    one, zero = np.ones((len(t), 1)), np.zeros((len(t), 1))
    Aq = np.hstack([one, s / (k * w), -c / (k * w)])
    Av = np.hstack([zero, c, s])
    Aa = np.hstack([zero, -s * (k * w), c * (k * w)])
    return Aq, Av, Aa


def pack(q0, a, b) -> np.ndarray:
    """z of shape (n, 1 + 2K): per joint [q0, a_1..a_K, b_1..b_K]."""
    return np.hstack([np.asarray(q0)[:, None], a, b])


def _apply(A, q0, a, b):
    n = a.shape[0]
    z = pack(np.zeros(n) if q0 is None else q0, a, b)
    return A @ z.T


def design(robot, duration: float, harmonics: int = 5, frequency: float = 0.1,
           lower=None, upper=None, velocity_limits=None, values=None, samples: int | None = None,
           maxiter: int = 60, seed: int = 0, base: BaseParameters | None = None):
    """(FourierTrajectory, condition number) minimising cond of the base regressor."""
    from scipy.optimize import minimize
    from ..numeric.recursive import RecursiveNumeric
    n, K = robot.n, int(harmonics)
    if K < 1 or frequency <= 0 or duration <= 0:
        raise ExcitationError("--harmonics must be ≥ 1, --base-frequency and --duration > 0")
    if duration * frequency < 1 - 1e-9:
        raise ExcitationError(f"--duration {duration:g} s is shorter than one period "
                              f"(1/{frequency:g} Hz = {1 / frequency:g} s)")
    revolute = np.array([j.type == "revolute" for j in robot.joints])
    lo, hi, vmax = _limits(revolute, lower, upper, velocity_limits)
    base = base or base_parameters(robot, values, exact=False)
    numeric = RecursiveNumeric(robot, values)
    period = 1.0 / frequency
    m = samples or max(40, 3 * base.count // n + 10)
    ts = np.linspace(0, period, m, endpoint=False)
    Aq, Av, Aa = basis(ts, K, frequency)
    grid = np.linspace(0, period, GRID, endpoint=False)
    Gq, Gv, _ = basis(grid, K, frequency)
    width = 1 + 2 * K

    def states(Z):               # Z (..., n, width) -> q, qd, qdd (..., m, n)
        return (np.einsum("sw,...nw->...sn", Aq, Z), np.einsum("sw,...nw->...sn", Av, Z),
                np.einsum("sw,...nw->...sn", Aa, Z))

    def log_cond(Z):
        Y = numeric.regressor(*states(Z))
        W = base.base_regressor(Y).reshape(*Z.shape[:-2], m * n, base.count)
        # σ² are the eigenvalues of Wᵀ W (r x r): far cheaper than an SVD of the tall W, and
        # exact enough for the condition numbers met here (a ratio of 1e8 in λ for 1e4 in σ)
        lam = np.linalg.eigvalsh(np.swapaxes(W, -1, -2) @ W)
        return 0.5 * np.log(lam[..., -1] / np.maximum(lam[..., 0], 1e-300 * lam[..., -1]))

    step = 1e-6

    def objective(z):
        Z = z.reshape(n, width)
        batch = np.broadcast_to(Z, (z.size + 1, n, width)).copy()
        h = step * np.maximum(1.0, np.abs(z))
        batch[1:].reshape(z.size, -1)[np.arange(z.size), np.arange(z.size)] += h
        values_ = log_cond(batch)
        return float(values_[0]), (values_[1:] - values_[0]) / h

    # limits as G z ≥ h (rows per joint, time and side), linear in z
    rows, rhs = [], []
    for j in range(n):
        for A, bound_lo, bound_hi in ((Gq, lo[j], hi[j]), (Gv, -vmax[j], vmax[j])):
            block = np.zeros((len(grid), n * width))
            block[:, j * width:(j + 1) * width] = A
            if np.isfinite(bound_lo):
                rows.append(block), rhs.append(np.full(len(grid), -bound_lo))
            if np.isfinite(bound_hi):
                rows.append(-block), rhs.append(np.full(len(grid), bound_hi))
    G, hvec = np.vstack(rows), np.concatenate(rhs)
    z0 = _start(n, K, frequency, lo, hi, vmax, seed)
    if np.any(G @ z0 + hvec < -1e-9):
        raise ExcitationError("the limits leave no room for a trajectory")
    constraint = {"type": "ineq", "fun": lambda z: G @ z + hvec, "jac": lambda z: G}
    result = minimize(objective, z0, jac=True, method="SLSQP", constraints=[constraint],
                      options={"maxiter": maxiter, "ftol": 1e-6})
    z = result.x if np.all(G @ result.x + hvec >= -1e-7) else z0
    Z = z.reshape(n, width)
    trajectory = FourierTrajectory(Z[:, 0].copy(), Z[:, 1:1 + K].copy(), Z[:, 1 + K:].copy(),
                                   float(frequency))
    return trajectory, float(np.exp(log_cond(Z)))


def _limits(revolute, lower, upper, velocity):
    n = len(revolute)
    rng = np.where(revolute, DEFAULT_RANGE[0], DEFAULT_RANGE[1])
    lo = -rng if lower is None else np.asarray(lower, float)
    hi = rng if upper is None else np.asarray(upper, float)
    v = np.where(revolute, DEFAULT_VELOCITY[0], DEFAULT_VELOCITY[1]) if velocity is None \
        else np.broadcast_to(np.asarray(velocity, float), (n,))
    lo, hi = np.where(np.isnan(lo), -np.inf, lo), np.where(np.isnan(hi), np.inf, hi)
    if np.any(hi <= lo):
        raise ExcitationError("--upper must exceed --lower for every joint")
    if np.any(~(v > 0)):
        raise ExcitationError("--velocity-limits must be positive")
    span = np.where(np.isfinite(hi - lo), hi - lo, 0.0)
    return lo + MARGIN * span, hi - MARGIN * span, v * (1 - MARGIN)


def _start(n, K, F, lo, hi, vmax, seed):
    """Random coefficients well inside the limits: the SLSQP starting point."""
    rng = np.random.default_rng(seed)
    centre = np.where(np.isfinite(lo) & np.isfinite(hi), (lo + hi) / 2,
                      np.where(np.isfinite(lo), lo + 1, np.where(np.isfinite(hi), hi - 1, 0.0)))
    half = np.where(np.isfinite(hi - lo), (hi - lo) / 2, 1.0)
    w = 2 * np.pi * F
    # |q − q0| ≤ Σ (|a|+|b|)/(kω), |q̇| ≤ Σ |a|+|b|: keep both under half the room
    raw = rng.uniform(-1, 1, (n, 2 * K))
    k = np.tile(np.arange(1, K + 1), 2)
    pos = np.sum(np.abs(raw) / (k * w), axis=1)
    vel = np.sum(np.abs(raw), axis=1)
    scale = 0.5 * np.minimum(half / pos, vmax / vel)
    coeff = raw * scale[:, None]
    return np.hstack([centre[:, None], coeff]).reshape(-1)


def sampled(robot, trajectory: FourierTrajectory, duration: float, rate: float, values=None):
    """A SimulationResult of the trajectory at `rate` Hz: t, q, q̇, τ (inverse dynamics with
    friction), energy: what `simulate` writes, and identify reads."""
    from ..numeric.recursive import RecursiveNumeric
    from ..sim.integrate import SimulationResult
    from ..sim.kinematics import Kinematics
    t = np.arange(0.0, duration + 0.5 / rate, 1.0 / rate)
    q, qd, qdd = trajectory.evaluate(t)
    numeric = RecursiveNumeric(robot, values)
    tau = numeric.inverse_dynamics(q, qd, qdd)
    D = numeric.mass_matrix(q)
    kinetic = 0.5 * np.einsum("mi,mij,mj->m", qd, D, qd)
    potential = Kinematics(robot, values).potential_energy(q)
    return SimulationResult(t=t, q=q, qd=qd, tau=tau, energy=kinetic + potential,
                            kinetic=kinetic, potential=potential,
                            joint_names=[j.name for j in robot.joints], qddref=qdd,
                            controller="excitation", robot_name=robot.name), qdd


__all__ = ["FourierTrajectory", "design", "sampled", "basis", "ExcitationError"]
