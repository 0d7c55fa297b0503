"""Estimation: base parameters by least squares, then a physically consistent full set.

With the base regressor stacked over the samples, W_b π_b = τ:
- ols: π̂_b = argmin |W_b π_b − τ|², cov = σ² (W_bᵀ W_b)⁻¹, σ² = |r|² / (N − r);
- wls: each joint's rows weighted by 1/σ_j, σ_j from that joint's OLS residuals;
- feasible (default): a full standard set π whose base part Kπ fits the data
  as well as possible while every link is a physical body. Link i's
  pseudo-inertia (Wensing, Kim & Slotine, RA-L 2018)

      J_i = [ ½ tr(I) 1 − I   h ]        (I about the frame origin, h = m c)
            [ hᵀ              m ]

  is positive definite exactly when the mass is positive and the inertia
  about the COM is positive definite with the triangle inequality; the mass
  inside a sphere of radius R about the frame origin is tr(J diag(−1,−1,−1,R²)) ≥ 0,
  which keeps the COM within R. Armature and friction coefficients are ≥ 0.
  The fit is the WLS objective written with R_w of W_b's QR (|R_w (Kπ − π̂_b)|²:
  the same function of π, r x r instead of N x r). The directions the data
  cannot see are taken closest to the input robot's own parameters (a
  regulariser 1e-6 times smaller than the fit). When the WLS estimate is itself
  physical, π is found with Kπ = π̂_b exactly. CVXPY with Clarabel solves it.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
import sympy as sp

from ..algorithms.chain import Chain
from ..algorithms.regressor import parameter_layout
from ..robot.model import Link
from .base import BaseParameters, base_parameters, kinematic_symbols
from .data import Motion, motion_from

METHODS = ("ols", "wls", "feasible")
REGULARISER = 1e-6
MASS_FLOOR = 1e-6           # J_i ⪰ ε diag(L², L², L², 1)·M: strictly positive masses


class IdentificationError(ValueError):
    """The data cannot identify the robot (too few samples, no excitation, solver failure)."""


@dataclass
class Identification:
    """What `identify` found: base estimates with standard deviations, a full physical set,
    the identified robot and the torques it predicts on the data."""
    robot: object                     # the identified Robot
    base: BaseParameters
    method: str
    base_values: np.ndarray           # (r,) the method's estimate of π_b
    base_std: np.ndarray              # (r,) standard deviations of the (W)LS estimate
    standard_values: np.ndarray | None   # (p,) full set (feasible), None for ols/wls
    motion: Motion
    tau_predicted: np.ndarray         # (m, n)
    wall_time: float = 0.0
    notes: list = field(default_factory=list)

    @property
    def t(self) -> np.ndarray:
        return self.motion.samples[0]

    @property
    def tau_measured(self) -> np.ndarray:
        """The torques fitted (filtered alike with the regressor when differentiated)."""
        return self.motion.samples[1]

    @property
    def residual(self) -> np.ndarray:
        return self.tau_measured - self.tau_predicted

    def relative_error(self) -> float:
        """|τ − τ̂| / |τ| over all samples and joints."""
        return float(np.linalg.norm(self.residual) / np.linalg.norm(self.tau_measured))

    def rms_per_joint(self) -> np.ndarray:
        return np.sqrt(np.mean(self.residual ** 2, axis=0))


def stacked(base: BaseParameters, numeric, motion: Motion):
    """(W_b (m·n, r), τ (m·n,)) of the samples, the joint axis fastest."""
    Y = motion.filtered(base.base_regressor(numeric.regressor(motion.q, motion.qd, motion.qdd)))
    return Y.reshape(-1, base.count), motion.samples[1].reshape(-1)


def least_squares(Wb, tau, n: int, weighted: bool, bandwidth: float = 1.0):
    """(π̂_b, std, row weights) by OLS or WLS (per-joint noise levels from OLS residuals).

    bandwidth: the fraction of the Nyquist band the data kept (2·cutoff/rate after
    low-pass filtering); filtered residuals are correlated over ~1/bandwidth samples, so
    the covariance of white-noise theory is scaled up by 1/bandwidth (fewer independent
    samples than rows)."""
    N, r = Wb.shape
    if N <= r:
        raise IdentificationError(f"{N // n} samples give {N} equations for {r} base parameters")
    cond = np.linalg.cond(Wb)
    if not np.isfinite(cond) or cond > 1e12:
        raise IdentificationError(f"the trajectory does not excite every base parameter "
                                  f"(condition number {cond:.3g}); use `robodyn excite`")
    x, *_ = np.linalg.lstsq(Wb, tau, rcond=None)
    weights = np.ones(N)
    if weighted:
        res = (tau - Wb @ x).reshape(-1, n)
        sigma = np.sqrt(np.sum(res ** 2, axis=0) / max(len(res) - r / n, 1))
        sigma = np.maximum(sigma, 1e-12 * max(sigma.max(), 1e-300))
        weights = np.tile(1.0 / sigma, N // n)
        x, *_ = np.linalg.lstsq(Wb * weights[:, None], tau * weights, rcond=None)
    Ww = Wb * weights[:, None]
    res = (tau - Wb @ x) * weights
    s2 = float(res @ res) / (N - r)
    cov = s2 * np.linalg.inv(Ww.T @ Ww) / min(max(bandwidth, 1e-6), 1.0)
    return x, np.sqrt(np.maximum(np.diag(cov), 0.0)), weights


# -- the physical full set --------------------------------------------------------------
def _scales(robot, prior: np.ndarray | None, names: list):
    """(mass M, length L) of the arm: for units in the constraints and the regulariser."""
    lengths = []
    num = robot.subs()
    for j in num.joints:
        for e in (j.a, j.d):
            try:
                lengths.append(abs(float(e)))
            except TypeError:
                pass
    if num.tool is not None:
        lengths += [abs(float(x)) for x in num.tool.xyz if sp.sympify(x).is_number]
    L = max(sum(lengths), 0.1)
    masses = [prior[k] for k, nm in enumerate(names) if nm.startswith("m") and nm[1:].isdigit()] \
        if prior is not None else []
    M = max(sum(max(m, 0) for m in masses), 1.0) / max(robot.n, 1)
    return M, L


def feasible_set(robot, base: BaseParameters, pi_b, Rw, prior, com_bound: float | None = None):
    """(π, exact_fit) a physically consistent full set with base part close to π̂_b."""
    import cvxpy as cp
    layout = parameter_layout(Chain.from_robot(robot))
    p = len(layout)
    names = base.standard_names
    M, L = _scales(robot, prior, names)
    R = com_bound if com_bound is not None else L
    x = cp.Variable(p)
    index = {(i, kind): k for k, (_, i, kind) in enumerate(layout)}
    constraints = []
    for i in range(robot.n):
        J = cp.reshape(pseudo_inertia_map(index, i, p) @ x, (4, 4), order="C")
        floor = MASS_FLOOR * M * np.diag([L * L, L * L, L * L, 1.0])
        constraints.append(J - floor >> 0)
        # the mass within the sphere of radius R: tr(J diag(-1, -1, -1, R²)) ≥ 0
        constraints.append(np.diag([-1.0, -1.0, -1.0, R * R]).reshape(-1)
                           @ (pseudo_inertia_map(index, i, p) @ x) >= 0)
    for k, (_, _, kind) in enumerate(layout):
        if kind in ("armature", "viscous", "coulomb"):
            constraints.append(x[k] >= 0)
    scale = np.array([_unit(kind, M, L) for _, _, kind in layout])
    centre = prior if prior is not None else np.zeros(p)
    centre = np.where(np.isfinite(centre), centre, 0.0)
    regulariser = cp.sum_squares(cp.multiply(1.0 / scale, x - centre)) / p
    K = base.K
    # 1. the (W)LS estimate itself, when a physical set has it as its base part
    fit_scale = max(float(np.linalg.norm(Rw @ pi_b)), 1e-300)
    problem = cp.Problem(cp.Minimize(regulariser),
                         constraints + [(Rw / fit_scale) @ (K @ x - pi_b) == 0])
    if _solve(problem) and x.value is not None and \
            np.linalg.norm(Rw @ (K @ x.value - pi_b)) <= 1e-8 * fit_scale:
        return np.array(x.value), True
    # 2. otherwise the closest fit among physical sets
    fit = cp.sum_squares(Rw @ (K @ x - pi_b)) / fit_scale ** 2
    problem = cp.Problem(cp.Minimize(fit + REGULARISER * regulariser), constraints)
    if not _solve(problem) or x.value is None:
        raise IdentificationError(f"the conic solver found no physical parameter set "
                                  f"({problem.status})")
    return np.array(x.value), False


def pseudo_inertia_map(index: dict, i: int, p: int) -> np.ndarray:
    """T (16, p) with vec(J_i) = T π, row-major: J = [[½ tr(I) 1 − I, h], [hᵀ, m]]."""
    T = np.zeros((4, 4, p))
    inertia = {(0, 0): "Ixx", (0, 1): "Ixy", (1, 1): "Iyy", (0, 2): "Ixz", (1, 2): "Iyz",
               (2, 2): "Izz"}
    for (r, c), kind in inertia.items():
        k = index[(i, kind)]
        if r == c:
            T[[0, 1, 2], [0, 1, 2], k] += 0.5        # ½ tr(I) on the diagonal
        T[r, c, k] -= 1.0
        if r != c:
            T[c, r, k] -= 1.0
    for axis, kind in enumerate(("mx", "my", "mz")):
        T[axis, 3, index[(i, kind)]] = T[3, axis, index[(i, kind)]] = 1.0
    T[3, 3, index[(i, "m")]] = 1.0
    return T.reshape(16, p)


def _unit(kind: str, M: float, L: float) -> float:
    if kind == "m":
        return M
    if kind in ("mx", "my", "mz"):
        return M * L
    if kind.startswith("I") or kind == "armature":
        return M * L * L
    return M * L          # friction: N m s/rad and N m, sized like a gravity torque


def _solve(problem) -> bool:
    import cvxpy as cp
    try:
        problem.solve(solver=cp.CLARABEL)
    except cp.error.SolverError:
        return False
    return problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE)


def _fits(a, b) -> bool:
    return bool(np.all(np.abs(a - b) <= 1e-7 * np.abs(b) + 1e-9 * np.abs(b).max()))


def robot_with(robot, base: BaseParameters, pi: np.ndarray):
    """The input robot with the links, armature and friction of the standard set π."""
    layout = parameter_layout(Chain.from_robot(robot))
    value = {(i, kind): float(pi[k]) for k, (_, i, kind) in enumerate(layout)}
    joints = []
    for i, j in enumerate(robot.joints):
        m = value[(i, "m")]
        c = np.array([value[(i, "mx")], value[(i, "my")], value[(i, "mz")]]) / m
        Io = np.array([[value[(i, "Ixx")], value[(i, "Ixy")], value[(i, "Ixz")]],
                       [value[(i, "Ixy")], value[(i, "Iyy")], value[(i, "Iyz")]],
                       [value[(i, "Ixz")], value[(i, "Iyz")], value[(i, "Izz")]]])
        Ic = Io + m * (np.outer(c, c) - (c @ c) * np.eye(3))      # I_c = I_o + m [c]×²
        Ic = (Ic + Ic.T) / 2
        link = Link(sp.Float(m), sp.ImmutableMatrix([sp.Float(x) for x in c]),
                    sp.ImmutableMatrix(3, 3, [sp.Float(x) for x in Ic.reshape(-1)]))
        extra = {key: sp.Float(value[(i, key)]) for key in ("armature", "viscous", "coulomb")
                 if (i, key) in value}
        joints.append(replace(j, link=link, **extra))
    keep = kinematic_symbols(robot) | {s for j in joints for e in (j.viscous, j.coulomb, j.armature)
                                       for s in sp.sympify(e).free_symbols}
    values = {k: v for k, v in robot.values.items() if k in keep}
    validate = {k: v for k, v in robot.validate.items() if k != "triangle_inequality"}
    return replace(robot, joints=tuple(joints), values=values, validate=validate,
                   name=f"{robot.name} (identified)")


def identify(robot, data, method: str = "feasible", cutoff: float | None = None,
             values=None, com_bound: float | None = None, exact: bool = False,
             base: BaseParameters | None = None) -> Identification:
    """Identify `robot`'s parameters from measured motion.

    data: a CSV path (t, q_*, optional qd_*/qdd_*, tau_*), a dict of arrays or a
    SimulationResult. Missing velocities and accelerations (or any, when a cutoff
    is given) come from zero-phase filtering. Returns an Identification whose
    `.robot` is the identified robot (physically consistent for method 'feasible').
    """
    from ..numeric.recursive import RecursiveNumeric
    if method not in METHODS:
        raise ValueError(f"method {method!r}: expected one of {', '.join(METHODS)}")
    start = time.perf_counter()
    motion = motion_from(data, [j.name for j in robot.joints], cutoff)
    base = base or base_parameters(robot, values, exact=exact)
    numeric = RecursiveNumeric(robot, _kinematic_values(robot, values))
    Wb, tau = stacked(base, numeric, motion)
    bandwidth = 1.0
    if motion.differentiated:
        bandwidth = 2 * motion.cutoff * float(np.median(np.diff(motion.t)))
    x, std, weights = least_squares(Wb, tau, robot.n, weighted=method in ("wls", "feasible"),
                                    bandwidth=bandwidth)
    notes, full = [], None
    if method == "feasible":
        Rw = np.linalg.qr(Wb * weights[:, None], mode="r")
        full, exact_fit = feasible_set(robot, base, x, Rw, base.standard_values, com_bound)
        notes.append("the WLS estimate is physical: the full set has it as its base part"
                     if exact_fit else "the WLS estimate is not physical: the closest "
                     "physical fit was taken")
        x_method = base.K @ full
        identified = robot_with(robot, base, full)
    else:
        x_method, identified = x, None
        notes.append("least squares gives base parameters only; use --method feasible for a "
                     "robot file")
    tau_hat = (Wb @ x_method).reshape(-1, robot.n)
    return Identification(identified, base, method, x_method, std, full, motion, tau_hat,
                          time.perf_counter() - start, notes)


def _kinematic_values(robot, values):
    """Numbers for the regressor: the file's values, `values`, zeros for missing inertias."""
    table = {k: float(v) for k, v in robot.values.items()}
    for k, v in (values or {}).items():
        table[robot.symbol(k) if isinstance(k, str) else k] = float(v)
    for s in robot.parameters:
        table.setdefault(s, 0.0)            # inertial symbols: replaced in the regressor
    return table


__all__ = ["identify", "Identification", "IdentificationError", "METHODS", "least_squares",
           "feasible_set", "robot_with"]
