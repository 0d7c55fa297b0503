"""Composite rigid bodies (Walker & Orin; Featherstone): the mass matrix D(q), over any scalar kind.

In the joint frames of `chain`, the composite body of links i..n — mass m,
first moment h, inertia I about the origin of J_i — is carried to J_{i-1} by

    h' = R h,   I' = R I Rᵀ,   u = h' + ½ m p,
    h ← h_{i-1} + h' + m p,    I ← I_{i-1} + I' + 2 (u·p) 1 − (u pᵀ + p uᵀ)

(the parallel-axis shift of I' by p, written so that it costs little).
D_ii = I_zz (revolute) or m (prismatic), + armature_i; the composite's force
on its own axis, (n, f) = (I z, z × h) for a revolute joint or (h × z, m z)
for a prismatic one, is carried inwards like a wrench (f ← R f, n ← R n + p × R f)
and D_ji = n_z or f_z on the way (j < i).
"""
from __future__ import annotations

from .scalars import add, mul, sub
from .vec3 import cross, dot, vadd, vscale


def crba(chain, q):
    """D(q) as an n x n list of lists (symmetric, armature on the diagonal)."""
    n = chain.n
    joints = chain.transforms(q)
    D = [[0] * n for _ in range(n)]
    mc = hc = Ic = None
    for i in range(n - 1, -1, -1):
        m, h, I = chain.mass[i], list(chain.h[i]), [row[:] for row in chain.I[i]]
        if mc is not None:
            # add the composite of links i+1..n, carried from J_{i+1} to J_i
            J = joints[i + 1]
            p = J.p
            h1, I1 = J.rot(hc), J.rot_sym(Ic)
            u = vadd(h1, vscale(mul(chain.half, mc), p))
            up = mul(2, dot(u, p))
            h = vadd(h, h1, vscale(mc, p))
            for r in range(3):
                for c in range(r, 3):
                    e = sub(I1[r][c], add(mul(u[r], p[c]), mul(p[r], u[c])))
                    if r == c:
                        e = add(e, up)
                    I[r][c] = I[c][r] = add(I[r][c], e)
            m = add(m, mc)
        mc, hc, Ic = m, h, I
        # the composite's own entry, and its force on joint i's axis carried inwards
        if joints[i].revolute:
            D[i][i] = add(Ic[2][2], chain.armature[i])
            nf, ff = [Ic[0][2], Ic[1][2], Ic[2][2]], [-hc[1], hc[0], 0]
        else:
            D[i][i] = add(mc, chain.armature[i])
            nf, ff = [hc[1], -hc[0], 0], [0, 0, mc]
        for j in range(i - 1, -1, -1):
            J = joints[j + 1]
            fr = J.rot(ff)
            nf = vadd(J.rot(nf), cross(J.p, fr))
            ff = fr
            D[j][i] = D[i][j] = nf[2] if joints[j].revolute else ff[2]
    return D
