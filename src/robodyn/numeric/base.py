"""The interface every numeric evaluator offers, for one state or a batch (leading axes)."""
from __future__ import annotations

import functools
import math

import numpy as np


class NumericError(ValueError):
    """A numeric evaluation that cannot run (a parameter without a value, a bad shape)."""


def check_forward(qdd, D):
    """Forward dynamics needs D > 0: say so instead of returning NaN or inf."""
    if np.all(np.isfinite(qdd)):
        return qdd
    raise NumericError("forward dynamics: the mass matrix D(q) is singular at this state "
                       "(a link without inertia about a joint axis? give it inertia or armature)")


def all_finite(a) -> bool:
    """Every entry finite; a sum first for small arrays (a quarter of isfinite's cost)."""
    if type(a) is np.ndarray and a.ndim == 1 and a.size <= 64:
        try:
            if math.isfinite(sum(a.tolist())):     # one state: a Python sum is cheapest
                return True
        except TypeError:
            pass
    return bool(np.all(np.isfinite(np.asarray(a))))


def _inputs_problem(names, arrays) -> str | None:
    for name, a in zip(names, arrays):
        if a is not None and not all_finite(np.asarray(a, dtype=float)):
            return f"{name} holds a value that is not a finite number"
    return None


def _checked(kind: str, method):
    """Wrap a public method so that its result is finite or a NumericError says why."""
    if getattr(method, "_finite_checked", False):
        return method
    names = ("q", "qd", "tau") if kind == "forward" else ("q", "qd", "qdd")

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        result = method(self, *args, **kwargs)
        # one state (the common call in loops): a Python sum of the few values is the
        # cheapest test (~0.3 µs); batches: isfinite over the array
        if getattr(result, "ndim", 0) == 1 and math.isfinite(sum(result.tolist())):
            return result
        if all_finite(result):
            return result
        given = list(args) + [kwargs.get(n) for n in names[len(args):]]
        problem = _inputs_problem(names, given[:3])
        if problem:
            raise NumericError(f"{'forward' if kind == 'forward' else 'inverse'} dynamics: "
                               f"{problem}")
        if kind == "forward":
            with np.errstate(all="ignore"):
                D = np.asarray(self.mass_matrix(given[0]), dtype=float)
            if not all_finite(D):
                raise NumericError("forward dynamics: the mass matrix D(q) overflows double "
                                   "precision at this state")
            eig = np.linalg.eigvalsh(D)
            if np.any(eig[..., 0] <= 1e-12 * np.abs(eig[..., -1])):
                check_forward(np.full(np.shape(result), np.nan), D)
            raise NumericError("forward dynamics: q̈ overflows double precision at this state "
                               "(velocities or torques too large?)")
        raise NumericError("inverse dynamics: τ overflows double precision at this state "
                           "(velocities or accelerations too large?)")
    wrapper._finite_checked = True
    return wrapper


class NumericDynamics:
    """τ = D(q) q̈ + C(q, q̇) + G(q) + b(q̇) on numbers.

    Arrays have the joint axis last: shape (n,) for one state, (..., n) for many.
    Subclasses implement mass_matrix, coriolis, gravity, friction and may
    override inverse_dynamics with something faster.
    """
    n: int
    route: str = "?"

    def __init_subclass__(cls, **kwargs):
        # every evaluator's forward and inverse dynamics give finite numbers or a
        # NumericError: checked here, at the boundary, not inside each kernel
        super().__init_subclass__(**kwargs)
        for name, kind in (("forward_dynamics", "forward"), ("inverse_dynamics", "inverse")):
            if name in cls.__dict__:
                setattr(cls, name, _checked(kind, cls.__dict__[name]))

    # -- to implement ------------------------------------------------------
    def mass_matrix(self, q):
        raise NotImplementedError

    def coriolis(self, q, qd):
        """C(q, q̇), the Coriolis/centrifugal vector."""
        raise NotImplementedError

    def gravity(self, q):
        raise NotImplementedError

    def friction(self, qd):
        raise NotImplementedError

    # -- built on the above ------------------------------------------------
    def inverse_dynamics(self, q, qd=None, qdd=None):
        q, qd, qdd = self._states(q, qd, qdd)
        D = self.mass_matrix(q)
        return (np.einsum("...ij,...j->...i", D, qdd) + self.coriolis(q, qd)
                + self.gravity(q) + self.friction(qd))

    def forward_dynamics(self, q, qd, tau):
        """q̈ = D⁻¹ (τ − C − G − b), solved (not inverted) per state."""
        q, qd, tau = self._states(q, qd, tau)
        rhs = tau - self.coriolis(q, qd) - self.gravity(q) - self.friction(qd)
        D = self.mass_matrix(q)
        eig = np.linalg.eigvalsh(D)
        if np.any(eig[..., 0] <= 1e-12 * np.abs(eig[..., -1])):   # D must be positive definite
            return check_forward(np.full(rhs.shape, np.nan), D)
        return np.linalg.solve(D, rhs[..., None])[..., 0]

    def evaluate(self, q, qd=None, qdd=None) -> dict:
        """Every term at once (what `robodyn eval` prints)."""
        q, qd, qdd = self._states(q, qd, qdd)
        D, C, G, b = self.mass_matrix(q), self.coriolis(q, qd), self.gravity(q), self.friction(qd)
        tau = np.einsum("...ij,...j->...i", D, qdd) + C + G + b
        return {"q": q, "qd": qd, "qdd": qdd, "tau": tau, "D": D, "C": C, "G": G, "friction": b}

    # -- helpers -----------------------------------------------------------
    def _states(self, *arrays):
        out = []
        ref = None
        for a in arrays:
            if a is None:
                a = np.zeros_like(ref) if ref is not None else None
            else:
                a = np.asarray(a, dtype=float)
                if a.ndim == 0 or a.shape[-1] != self.n:
                    raise NumericError(f"expected arrays with last axis {self.n} "
                                       f"(one value per joint), got shape {a.shape}")
            ref = a if ref is None else ref
            out.append(a)
        shape = out[0].shape
        if all(a.shape == shape for a in out):          # the common case: nothing to broadcast
            return tuple(out)
        shape = np.broadcast_shapes(*(a.shape for a in out))
        return tuple(np.broadcast_to(a, shape) for a in out)


NumericDynamics.forward_dynamics = _checked("forward", NumericDynamics.forward_dynamics)
NumericDynamics.inverse_dynamics = _checked("inverse", NumericDynamics.inverse_dynamics)
