"""3-vectors and 3x3 matrices as Python lists of scalars, skipping exact zeros and ones."""
from __future__ import annotations

from .scalars import add, mul, sub


def vadd(*vs):
    out = list(vs[0])
    for v in vs[1:]:
        out = [add(a, b) for a, b in zip(out, v)]
    return out


def vsub(a, b):
    return [sub(x, y) for x, y in zip(a, b)]


def vscale(c, a):
    return [mul(c, x) for x in a]


def dot(a, b):
    s = 0
    for x, y in zip(a, b):
        s = add(s, mul(x, y))
    return s


def cross(a, b):
    return [sub(mul(a[1], b[2]), mul(a[2], b[1])),
            sub(mul(a[2], b[0]), mul(a[0], b[2])),
            sub(mul(a[0], b[1]), mul(a[1], b[0]))]


def matvec(M, v):
    """M v."""
    return [dot(row, v) for row in M]


def mattvec(M, v):
    """Mᵀ v."""
    return [dot([M[k][j] for k in range(3)], v) for j in range(3)]


def congruence(R, I):
    """R I Rᵀ for a symmetric I (upper triangle computed, mirrored)."""
    RI = [[dot(R[r], [I[k][c] for k in range(3)]) for c in range(3)] for r in range(3)]
    out = [[0] * 3 for _ in range(3)]
    for r in range(3):
        for c in range(r, 3):
            out[r][c] = out[c][r] = dot(RI[r], R[c])
    return out


def skew_squared(c):
    """[c]×² = c cᵀ − |c|² 1."""
    n2 = dot(c, c)
    return [[sub(mul(c[r], c[k]), n2 if r == k else 0) for k in range(3)] for r in range(3)]


def zeros(n: int) -> list:
    return [0] * n
