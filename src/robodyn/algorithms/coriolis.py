"""The Coriolis matrix N(q, q̇) and Ḋ(q, q̇), by forward-mode differentiation of RNEA and CRBA.

C(q, q̇) is a quadratic form in q̇, C_j = Σ_ki Γ_jki q̇_k q̇_i, with the
Christoffel symbols Γ_jki = ½(∂D_jk/∂q_i + ∂D_ji/∂q_k − ∂D_ki/∂q_j) symmetric
in k, i. So ½ ∂C_j/∂q̇_k = Σ_i Γ_jki q̇_i is exactly the Christoffel matrix:

    N = ½ ∂C/∂q̇      (C = N q̇, and Ḋ − 2N is skew-symmetric)

computed by running RNEA (q̈ = 0, no gravity) on dual numbers q̇ + ½ ε_k:
no Christoffel symbol and no derivative of D is formed. Ḋ = Σ_k ∂D/∂q_k q̇_k
is CRBA on the duals q + q̇ ε.
"""
from __future__ import annotations

from .crba import crba
from .rnea import rnea
from .scalars import Dual, tangents_of
from .vec3 import zeros


def coriolis_matrix(chain, q, qd):
    """N(q, q̇) as an n x n list of lists."""
    n = chain.n
    half = chain.half
    C = rnea(chain, q, Dual.seed(qd, scale=half), zeros(n), gravity=False)
    cols = [tangents_of(c, n) for c in C]          # cols[j][k] = ½ ∂C_j/∂q̇_k
    return [[cols[j][k] for k in range(n)] for j in range(n)]


def mass_matrix_dot(chain, q, qd):
    """Ḋ(q, q̇) = dD/dt along the motion, as an n x n list of lists."""
    n = chain.n
    D = crba(chain, [Dual(q[i], [qd[i]]) for i in range(n)])
    return [[tangents_of(x, 1)[0] for x in row] for row in D]
