"""Recursive Newton-Euler (Luh, Walker & Paul 1980): τ from q, q̇, q̈, over any scalar kind.

Written in the joint frames of `chain` (J_i: z is joint i's axis), with the
forces about the frame origins so that a link enters only through its
constants m_i, h_i = m_i c_i and I_i (about the origin) — the form that is
linear in the inertial parameters (see `regressor`). z = (0, 0, 1):

  outward, i = 1..n                (ω_0 = ω̇_0 = 0, a_0 = −g: gravity as a base acceleration)
    ω_i = R_iᵀ ω_{i-1} (+ q̇_i z)
    ω̇_i = R_iᵀ ω̇_{i-1} (+ (R_iᵀ ω_{i-1}) × q̇_i z + q̈_i z)           revolute
    a_i = R_iᵀ (a_{i-1} + U_{i-1} p_i)  (+ 2 ω_i × q̇_i z + q̈_i z)      prismatic
    U_i = [ω̇_i]× + [ω_i]×²
    F_i = m_i a_i + U_i h_i,    M_i = I_i ω̇_i + ω_i × I_i ω_i + h_i × a_i
  inward, i = n..1
    f_i = F_i + R_{i+1} f_{i+1},   n_i = M_i + R_{i+1} n_{i+1} + p_{i+1} × R_{i+1} f_{i+1}
    τ_i = n_i · z (revolute) or f_i · z (prismatic), + armature_i q̈_i

`data` (a dict, optional) receives every link's ω, ω̇, a, F, M, f, n: the
recorded steps of the Newton-Euler derivation read them.
"""
from __future__ import annotations

from .scalars import add, is_zero, mul, sub, value_of
from .vec3 import cross, matvec, vadd, vscale, zeros


def _u_matrix(w, wd):
    """[ω̇]× + [ω]×[ω]×."""
    xx, yy, zz = mul(w[0], w[0]), mul(w[1], w[1]), mul(w[2], w[2])
    xy, xz, yz = mul(w[0], w[1]), mul(w[0], w[2]), mul(w[1], w[2])
    return [[-add(yy, zz), sub(xy, wd[2]), add(xz, wd[1])],
            [add(xy, wd[2]), -add(xx, zz), sub(yz, wd[0])],
            [sub(xz, wd[1]), add(yz, wd[0]), -add(xx, yy)]]


def rnea(chain, q, qd, qdd, gravity=True, data: dict | None = None):
    """τ = D(q) q̈ + C(q, q̇) + G(q) (armature included, friction not), a list of n scalars.

    gravity: True (the chain's), False (none) or a 3-vector acceleration.
    """
    n = chain.n
    joints = chain.transforms(q)
    g = chain.gravity if gravity is True else (zeros(3) if gravity is False else list(gravity))
    w, wd, a = zeros(3), zeros(3), [-x for x in g]
    U = None
    F, M = [], []
    for i, J in enumerate(joints):
        # velocity and acceleration of J_i, from those of J_{i-1}
        p = J.p
        acc = vadd(a, matvec(U, p)) if U is not None else vadd(a, cross(wd, p), cross(w, cross(w, p)))
        a = J.rot_t(acc)
        w_in = J.rot_t(w)
        wd = J.rot_t(wd)
        if J.revolute:
            w = [w_in[0], w_in[1], add(w_in[2], qd[i])]
            wd = [add(wd[0], mul(w_in[1], qd[i])), sub(wd[1], mul(w_in[0], qd[i])),
                  add(wd[2], qdd[i])]
        else:
            w = w_in
            a = [add(a[0], mul(2, mul(w[1], qd[i]))), sub(a[1], mul(2, mul(w[0], qd[i]))),
                 add(a[2], qdd[i])]
        # the link's inertial force and moment about the origin of J_i
        h, I, m = chain.h[i], chain.I[i], chain.mass[i]
        if chain.options.u_matrix:
            U = _u_matrix(w, wd)
            Fi = vadd(vscale(m, a), matvec(U, h))
        else:
            U = None
            Fi = vadd(vscale(m, a), cross(wd, h), cross(w, cross(w, h)))
        Mi = vadd(matvec(I, wd), cross(w, matvec(I, w)), cross(h, a))
        F.append(Fi)
        M.append(Mi)
        if data is not None:
            data.setdefault("angular_velocity", []).append(w)
            data.setdefault("angular_acceleration", []).append(wd)
            data.setdefault("linear_acceleration", []).append(a)
            data.setdefault("inertial_force", []).append(Fi)
            data.setdefault("inertial_moment", []).append(Mi)

    # forces and moments each link receives from the one before it, from the tip inwards
    tau = [0] * n
    f, nn = F[-1], M[-1]
    forces, moments = [None] * n, [None] * n
    for i in range(n - 1, -1, -1):
        forces[i], moments[i] = f, nn
        tau[i] = add(nn[2] if joints[i].revolute else f[2], mul(chain.armature[i], qdd[i]))
        if i == 0:
            break
        fr = joints[i].rot(f)
        nr = vadd(joints[i].rot(nn), cross(joints[i].p, fr))
        f = vadd(F[i - 1], fr)
        nn = vadd(M[i - 1], nr)
    if data is not None:
        data["force"], data["moment"] = forces, moments
    return tau


def friction(chain, qd):
    """b(q̇) = viscous q̇ + coulomb sign(q̇) (sign' = 0: a dual q̇ differentiates only the first)."""
    sign = chain.kind.sign
    return [add(mul(chain.viscous[i], qd[i]),
                0 if is_zero(chain.coulomb[i]) else mul(chain.coulomb[i], sign(value_of(qd[i]))))
            for i in range(chain.n)]


def inverse_dynamics(chain, q, qd, qdd):
    """τ = D q̈ + C + G + b (armature and friction included)."""
    tau, b = rnea(chain, q, qd, qdd), friction(chain, qd)
    return [add(t, x) for t, x in zip(tau, b)]


def gravity(chain, q):
    z = zeros(chain.n)
    return rnea(chain, q, z, z, gravity=True)


def coriolis(chain, q, qd):
    """C(q, q̇), the Coriolis and centrifugal torques."""
    return rnea(chain, q, qd, zeros(chain.n), gravity=False)


def bias(chain, q, qd):
    """C + G + b: what τ must overcome at q̈ = 0."""
    h, b = rnea(chain, q, qd, zeros(chain.n), gravity=True), friction(chain, qd)
    return [add(x, y) for x, y in zip(h, b)]
