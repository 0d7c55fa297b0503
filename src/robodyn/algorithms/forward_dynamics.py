"""Forward dynamics: q̈ from D(q) q̈ = τ − (C + G + b), by an unrolled LDLᵀ solve.

D from CRBA, the bias C + G + b from one RNEA pass with q̈ = 0; then
D = L diag(d) Lᵀ (L unit lower triangular) and two triangular solves, with one
division per joint. The pivots d_j are returned as well: D > 0 exactly when
every d_j > 0, which is how numeric callers recognise a singular D.
"""
from __future__ import annotations

from .crba import crba
from .rnea import bias
from .scalars import is_zero, mul, sub


class SingularMassMatrix(ValueError):
    """A pivot of LDLᵀ is an exact zero for every q: forward dynamics is undefined."""

    def __init__(self, j: int):
        self.joint = j
        super().__init__(f"the mass matrix is singular for every q (LDL^T pivot {j + 1} is "
                         f"identically 0: joint {j + 1} moves no mass or inertia that the other "
                         "joints do not; give the links inertia or the joint an armature)")


def ldlt_factor(D, pivots: list | None = None):
    """D = L diag(d) Lᵀ unrolled: (L unit lower, 1/d). `pivots`, if given, receives d_1..d_n."""
    n = len(D)
    L = [[0] * n for _ in range(n)]
    E = [[0] * n for _ in range(n)]         # E_jk = L_jk d_k
    inv = [0] * n
    for j in range(n):
        for i in range(j):
            e = D[j][i]
            for k in range(i):
                e = sub(e, mul(E[j][k], L[i][k]))
            E[j][i] = e
            L[j][i] = mul(e, inv[i])
        d = D[j][j]
        for k in range(j):
            d = sub(d, mul(E[j][k], L[j][k]))
        if is_zero(d):
            raise SingularMassMatrix(j)
        if pivots is not None:
            pivots.append(d)
        inv[j] = 1 / d
    return L, inv


def ldlt_apply(factor, b):
    """x with L diag(d) Lᵀ x = b, for the factor of `ldlt_factor`."""
    L, inv = factor
    n = len(b)
    y = [0] * n
    for j in range(n):
        s = b[j]
        for k in range(j):
            s = sub(s, mul(L[j][k], y[k]))
        y[j] = s
    x = [0] * n
    for j in range(n - 1, -1, -1):
        s = mul(y[j], inv[j])
        for k in range(j + 1, n):
            s = sub(s, mul(L[k][j], x[k]))
        x[j] = s
    return x


def ldlt_solve(D, b, pivots: list | None = None):
    """x with D x = b (one factorisation, two triangular solves)."""
    return ldlt_apply(ldlt_factor(D, pivots), b)


def forward_dynamics(chain, q, qd, tau, pivots: list | None = None):
    """q̈ with D(q) q̈ + C(q, q̇) + G(q) + b(q̇) = τ."""
    D = crba(chain, q)
    h = bias(chain, q, qd)
    return ldlt_solve(D, [sub(tau[i], h[i]) for i in range(chain.n)], pivots)
