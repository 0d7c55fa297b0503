"""Derivatives of the dynamics by forward-mode differentiation of the same recursions.

RNEA run on dual numbers q + Σ_k e_k ε_k and q̇ + Σ_k e_k ε_{n+k} gives, in
one pass, ∂τ/∂q and ∂τ/∂q̇ (friction b(q̇) = F_v q̇ + F_c sign(q̇) included:
its q̇-derivative is F_v, the sign's is zero away from q̇ = 0). Forward
dynamics q̈ = D⁻¹(τ − C − G − b) has, with the inverse dynamics evaluated at
that q̈ (Carpentier & Mansard 2018),

    ∂q̈/∂q = −D⁻¹ ∂τ/∂q,     ∂q̈/∂q̇ = −D⁻¹ ∂τ/∂q̇,

with D⁻¹ from the LDLᵀ factor of CRBA's D.
"""
from __future__ import annotations

from .crba import crba
from .forward_dynamics import ldlt_apply, ldlt_factor
from .rnea import bias, friction, rnea
from .scalars import Dual, add, sub, tangents_of
from .vec3 import dot


def _split(values, n):
    """n Duals with 2n tangents -> (∂/∂q, ∂/∂q̇) as n x n lists of lists."""
    T = [tangents_of(v, 2 * n) for v in values]
    return [row[:n] for row in T], [row[n:] for row in T]


def inverse_dynamics_derivatives(chain, q, qd, qdd):
    """(∂τ/∂q, ∂τ/∂q̇) of τ = D q̈ + C + G + b, each an n x n list of lists ([i][k] = ∂τ_i/∂x_k)."""
    n = chain.n
    qx = Dual.seed(q, size=2 * n)
    qdx = Dual.seed(qd, k_of=lambda i: n + i, size=2 * n)
    tau = rnea(chain, qx, qdx, qdd)
    b = friction(chain, qdx)
    return _split([add(t, f) for t, f in zip(tau, b)], n)


def mass_matrix_inverse(chain, q, factor=None):
    """D(q)⁻¹ as an n x n list of lists (by n solves with the LDLᵀ factor)."""
    n = chain.n
    factor = factor or ldlt_factor(crba(chain, q))
    cols = [ldlt_apply(factor, [1 if j == k else 0 for j in range(n)]) for k in range(n)]
    return [[cols[k][i] for k in range(n)] for i in range(n)]


def forward_dynamics_derivatives(chain, q, qd, tau):
    """(∂q̈/∂q, ∂q̈/∂q̇, D⁻¹), each an n x n list of lists."""
    n = chain.n
    factor = ldlt_factor(crba(chain, q))
    h = bias(chain, q, qd)
    qdd = ldlt_apply(factor, [sub(tau[i], h[i]) for i in range(n)])
    dq, dqd = inverse_dynamics_derivatives(chain, q, qd, qdd)
    Minv = mass_matrix_inverse(chain, q, factor)

    def minus_minv_times(M):
        return [[-dot(Minv[i], [M[r][k] for r in range(n)]) for k in range(n)] for i in range(n)]
    return minus_minv_times(dq), minus_minv_times(dqd), Minv
