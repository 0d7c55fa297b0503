"""The recursive algorithms on numbers: one state as Python floats, a batch as NumPy arrays.

`RecursiveNumeric(robot, values)` needs no symbolic derivation: the robot's
parameters are substituted once into the chain's constants (`kinds.numeric_chain`)
and the algorithms of `robodyn.algorithms` run on them — the same code that the
derivation runs on exact polynomials and the code generator on traced values.
Arrays have the joint axis last: (n,) for one state, (..., n) for many.
"""
from __future__ import annotations

import numpy as np

from .. import algorithms as alg
from ..algorithms import derivatives
from ..algorithms.chain import CastChain
from ..algorithms.regressor import regressor as _regressor
from ..algorithms.regressor import standard_parameters
from ..registry import provides
from .base import NumericDynamics, NumericError
from .kinds import numeric_chain

SINGULAR = 1e-12       # an LDLᵀ pivot below this fraction of the largest: D is singular


def as_scalars(a: np.ndarray) -> list:
    """(..., n) array -> n scalars: Python floats for one state, arrays (...) for a batch."""
    if a.ndim == 1:
        return a.tolist()
    return [a[..., i] for i in range(a.shape[-1])]


def stack(values, batch: tuple) -> np.ndarray:
    """n scalars (numbers or arrays of shape `batch`) -> array (..., n)."""
    return np.stack([np.broadcast_to(np.asarray(v, dtype=float), batch) for v in values], axis=-1)


def stack_matrix(rows, batch: tuple) -> np.ndarray:
    return np.stack([stack(r, batch) for r in rows], axis=-2)


class RecursiveNumeric(NumericDynamics):
    """RNEA, CRBA, the Coriolis matrix (½ ∂C/∂q̇), LDLᵀ forward dynamics and the regressor."""
    route = "rnea"

    def __init__(self, robot, values=None):
        self.robot = robot
        self.values = values
        self.chain = numeric_chain(robot, values)
        self.n = robot.n

    def _run(self, fn, *arrays, matrix=False):
        arrays = self._states(*arrays)
        batch = arrays[0].shape[:-1]
        out = fn(self.chain, *[as_scalars(a) for a in arrays])
        return stack_matrix(out, batch) if matrix else stack(out, batch)

    # -- the terms ---------------------------------------------------------
    def mass_matrix(self, q):
        return self._run(alg.crba, q, matrix=True)

    def coriolis(self, q, qd):
        return self._run(alg.coriolis, q, qd)

    def gravity(self, q):
        return self._run(alg.gravity, q)

    def friction(self, qd):
        return self._run(alg.friction, qd)

    def coriolis_matrix(self, q, qd):
        """N(q, q̇) of the Christoffel symbols: C = N q̇ and Ḋ − 2N skew-symmetric."""
        return self._run(alg.coriolis_matrix, q, qd, matrix=True)

    def mass_matrix_rnea(self, q):
        """D from n RNEA passes with unit accelerations (a check on CRBA)."""
        return mass_matrix_rnea(self, q)

    def mass_matrix_dot(self, q, qd):
        """Ḋ(q, q̇) = Σ_k ∂D/∂q_k q̇_k, exactly."""
        return self._run(alg.mass_matrix_dot, q, qd, matrix=True)

    def inverse_dynamics(self, q, qd=None, qdd=None):
        return self._run(alg.inverse_dynamics, q, qd, qdd)

    def forward_dynamics(self, q, qd, tau):
        """q̈ by CRBA and an LDLᵀ solve; a singular D is a NumericError, never NaN."""
        q, qd, tau = self._states(q, qd, tau)
        batch = q.shape[:-1]
        pivots: list = []
        try:
            qdd = alg.forward_dynamics(self.chain, as_scalars(q), as_scalars(qd), as_scalars(tau),
                                       pivots)
        except alg.SingularMassMatrix as exc:
            raise NumericError(f"forward dynamics: {exc}") from None
        d = stack(pivots, batch)
        with np.errstate(invalid="ignore"):
            singular = d <= SINGULAR * np.abs(d).max(axis=-1, keepdims=True)
        if np.any(singular) or not np.all(np.isfinite(d)):
            from .base import check_forward
            check_forward(np.full(d.shape, np.nan), None)
        return stack(qdd, batch)

    def inverse_dynamics_derivatives(self, q, qd, qdd):
        """(∂τ/∂q, ∂τ/∂q̇), each (..., n, n) with [..., i, k] = ∂τ_i/∂x_k (friction included)."""
        q, qd, qdd = self._states(q, qd, qdd)
        batch = q.shape[:-1]
        dq, dqd = derivatives.inverse_dynamics_derivatives(
            self.chain, as_scalars(q), as_scalars(qd), as_scalars(qdd))
        return stack_matrix(dq, batch), stack_matrix(dqd, batch)

    def forward_dynamics_derivatives(self, q, qd, tau):
        """(∂q̈/∂q, ∂q̈/∂q̇, D⁻¹), each (..., n, n)."""
        self.forward_dynamics(q, qd, tau)            # a singular D is an error, not NaN
        q, qd, tau = self._states(q, qd, tau)
        batch = q.shape[:-1]
        out = derivatives.forward_dynamics_derivatives(
            self.chain, as_scalars(q), as_scalars(qd), as_scalars(tau))
        return tuple(stack_matrix(m, batch) for m in out)

    def regressor(self, q, qd=None, qdd=None):
        """Y(q, q̇, q̈) with τ = Y π, π = standard_parameters(); shape (..., n, p)."""
        q, qd, qdd = self._states(q, qd, qdd)
        batch = q.shape[:-1]
        Y = _regressor(self.chain, as_scalars(q), as_scalars(qd), as_scalars(qdd))
        return stack_matrix(Y, batch)

    def standard_parameters(self):
        """(names, values) of the regressor's parameters for this robot's numbers."""
        return standard_parameters(self.robot, self.values)

    def __repr__(self):
        return f"<RecursiveNumeric of {self.robot.name!r}: {self.n} joints>"


@provides("robot.numeric")
def robot_numeric(robot, values=None) -> RecursiveNumeric:
    return RecursiveNumeric(robot, values)


@provides("robot.standard_parameters")
def robot_standard_parameters(robot, values=None, numeric: bool = True):
    return standard_parameters(robot, values, numeric=numeric)


def _numeric(source) -> RecursiveNumeric:
    """A RecursiveNumeric of a numeric Robot, a RecursiveNumeric, or a float chain."""
    if isinstance(source, RecursiveNumeric):
        return source
    if isinstance(source, CastChain):
        num = RecursiveNumeric.__new__(RecursiveNumeric)
        num.robot, num.values, num.chain, num.n = source.exact.robot, None, source, source.n
        return num
    return RecursiveNumeric(source)


def rnea(source, q, qd, qdd, gravity=True):
    """τ = D q̈ + C + G (armature included, friction not), batched; gravity True/False/3-vector."""
    return _numeric(source)._run(lambda ch, a, b, c: alg.rnea(ch, a, b, c, gravity=gravity),
                                 q, qd, qdd)


def mass_matrix_rnea(source, q):
    """D(q) column by column: RNEA with q̇ = 0, q̈ = e_k and no gravity (a check on CRBA)."""
    num = _numeric(source)
    (q,) = num._states(q)
    n = num.n
    cols = [rnea(num, q, np.zeros_like(q), np.broadcast_to(np.eye(n)[k], q.shape), gravity=False)
            for k in range(n)]
    D = np.stack(cols, axis=-1)
    return (D + np.swapaxes(D, -1, -2)) / 2


__all__ = ["RecursiveNumeric", "rnea", "mass_matrix_rnea", "as_scalars", "stack", "stack_matrix", "NumericError"]
