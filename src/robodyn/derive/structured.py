"""Recursive Newton-Euler kept as named subexpressions, for models too large to expand.

A 7-joint arm with full inertia tensors expands to hundreds of thousands of
terms per torque; its recursion has a few thousand small steps. Here every
step of the recursion becomes a subexpression `x_k = (small expression of
earlier names)`, so D, C, N, G are short expressions of shared names — the
form the JSON contract calls "subexpressions" and that code generation wants.

    G      = τ(q, q̇ = 0, q̈ = 0)            with gravity
    C      = τ(q, q̇, q̈ = 0)                without gravity
    D e_j  = τ(q, q̇ = 0, q̈ = e_j)          without gravity (+ armature on the diagonal)
    N_ij   = ½ Σ_k (∂D_ij/∂q_k + ∂D_ik/∂q_j − ∂D_jk/∂q_i) q̇_k
             the derivatives by forward-mode differentiation along the subexpressions

The Newton-Euler equations are those of newton_euler.py (joint frames J_i,
{i-1} -> {i} = before_i · motion_i(q_i) · after_i, Craig ch. 6).
"""
from __future__ import annotations

import sympy as sp

from ..robot.frames import split_transform
from ..robot.model import REVOLUTE, Robot
from .export import subexpression_prefix
from .model import DynamicModel, friction_vector
from .steps import Derivation


class Tape:
    """Subexpressions in evaluation order, shared where equal (hash-consing)."""

    def __init__(self, prefix: str = "x"):
        self.prefix = prefix
        self.items: list[tuple[sp.Symbol, sp.Expr]] = []
        self.index: dict[sp.Expr, sp.Symbol] = {}
        self.defs: dict[sp.Symbol, sp.Expr] = {}

    def __call__(self, e) -> sp.Expr:
        e = sp.sympify(e)
        if e.is_Atom or (e.is_Mul and len(e.args) == 2 and e.args[0].is_Number
                         and e.args[1].is_Atom):
            return e
        if e in self.index:
            return self.index[e]
        neg = -e
        if neg in self.index:
            return -self.index[neg]
        s = sp.Symbol(f"{self.prefix}{len(self.items)}")
        self.items.append((s, e))
        self.index[e] = s
        self.defs[s] = e
        return s


def _rows(m: sp.Matrix):
    return [[m[i, j] for j in range(m.shape[1])] for i in range(m.shape[0])]


def newton_euler_structured(robot: Robot, progress=None) -> DynamicModel:
    n, q, qd = robot.n, robot.q, robot.qd
    tape = Tape(prefix=subexpression_prefix(robot))
    tick = progress or (lambda *_: None)
    rec = Derivation(robot, "newton-euler")
    zero3 = [sp.S.Zero] * 3

    def matvec(R, v):
        return [tape(sum((R[r][c] * v[c] for c in range(3)), sp.S.Zero)) for r in range(3)]

    def matTvec(R, v):
        return [tape(sum((R[c][r] * v[c] for c in range(3)), sp.S.Zero)) for r in range(3)]

    def cross(a, b):
        return [tape(a[1] * b[2] - a[2] * b[1]), tape(a[2] * b[0] - a[0] * b[2]),
                tape(a[0] * b[1] - a[1] * b[0])]

    def add(*vs):
        return [tape(sum((v[r] for v in vs), sp.S.Zero)) for r in range(3)]

    def scale(k, v):
        return [tape(k * x) for x in v]

    # joint-frame placements J_{i-1} -> J_i = P_i · motion_i(q_i), P_i = after_{i-1} · before_i
    with rec.timed("kinematics"):
        R, p, com, inertia = [], [], [], []
        after_prev = sp.eye(4)
        for joint, qi in zip(robot.joints, q):
            before, after = split_transform(joint, robot.convention)
            P = after_prev * before
            Pr = _rows(P[:3, :3])
            if joint.type == REVOLUTE:
                c, s = tape(sp.cos(qi)), tape(sp.sin(qi))
                Rz = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
                R.append([[tape(sum(Pr[r][k] * Rz[k][col] for k in range(3)))
                           for col in range(3)] for r in range(3)])
                p.append([tape(P[r, 3]) for r in range(3)])
            else:
                R.append([[tape(Pr[r][col]) for col in range(3)] for r in range(3)])
                p.append([tape(P[r, 3] + Pr[r][2] * qi) for r in range(3)])
            # COM and inertia of the link in its joint frame: {i} = J_i · after_i
            a = after
            c_link = a * sp.Matrix([*joint.link.com, 1])
            com.append([tape(c_link[r]) for r in range(3)])
            Ia = a[:3, :3] * joint.link.inertia * a[:3, :3].T
            inertia.append([[tape(Ia[r, col]) for col in range(3)] for r in range(3)])
            after_prev = after
    tick("kinematics")

    def rnea(velocity, acceleration, gravity):
        """τ for one choice of q̇, q̈ and gravity (symbolic or zero), as tape names."""
        w, wd = zero3, zero3
        vd = [tape(-x) for x in gravity]
        F, Nm = [], []
        for i, joint in enumerate(robot.joints):
            Ri = R[i]
            w_in, wd_in = matTvec(Ri, w), matTvec(Ri, wd)
            lin = matTvec(Ri, add(cross(wd, p[i]), cross(w, cross(w, p[i])), vd))
            z = [0, 0, velocity[i]]
            zdd = [0, 0, acceleration[i]]
            if joint.type == REVOLUTE:
                w = add(w_in, z)
                wd = add(wd_in, cross(w_in, z), zdd)
                vd = lin
            else:
                w, wd = w_in, wd_in
                vd = add(lin, scale(2, cross(w, z)), zdd)
            vdc = add(cross(wd, com[i]), cross(w, cross(w, com[i])), vd)
            F.append(scale(joint.link.mass, vdc))
            Iw = [tape(sum(inertia[i][r][c] * wd[c] for c in range(3))) for r in range(3)]
            Iom = [tape(sum(inertia[i][r][c] * w[c] for c in range(3))) for r in range(3)]
            Nm.append(add(Iw, cross(w, Iom)))
        f, nm = zero3, zero3
        tau = [sp.S.Zero] * n
        for i in reversed(range(n)):
            if i + 1 < n:
                Rf = matvec(R[i + 1], f)
                nm = add(Nm[i], matvec(R[i + 1], nm), cross(com[i], F[i]), cross(p[i + 1], Rf))
                f = add(Rf, F[i])
            else:
                f, nm = F[i], add(Nm[i], cross(com[i], F[i]))
            tau[i] = (nm if robot.joints[i].type == REVOLUTE else f)[2]
        return tau

    zeros = [sp.S.Zero] * n
    with rec.timed("gravity"):
        G = rnea(zeros, zeros, list(robot.gravity))
    with rec.timed("coriolis vector"):
        C = rnea(list(qd), zeros, zero3)
    tick("gravity and Coriolis")
    with rec.timed("mass matrix"):
        D = [[sp.S.Zero] * n for _ in range(n)]
        for j in range(n):
            col = rnea(zeros, [1 if k == j else 0 for k in range(n)], zero3)
            for i in range(j + 1):              # the upper triangle; D is symmetric
                D[i][j] = D[j][i] = col[i]
            D[j][j] = tape(D[j][j] + robot.joints[j].armature)
    tick("mass matrix")

    with rec.timed("coriolis matrix"):
        dD = _derivatives(tape, D, q)          # dD[k][i][j] = ∂D_ij/∂q_k
        N = [[tape(sum(((dD[k][i][j] + dD[j][i][k] - dD[i][j][k]) * qd[k] for k in range(n)),
                       sp.S.Zero) / 2) for j in range(n)] for i in range(n)]
    tick("coriolis matrix")

    D_m, C_m, N_m, G_m = (sp.ImmutableMatrix(x) for x in (D, C, N, G))
    b = friction_vector(robot)
    rec.add("subexpressions", (), len(tape.items))
    for kind, value in (("mass_matrix", D_m), ("coriolis_vector", C_m),
                        ("coriolis_matrix", N_m), ("gravity", G_m), ("friction", b)):
        rec.add(kind, (), value)
    model = DynamicModel(robot, "newton-euler", D_m, C_m, N_m, G_m, b, derivation=rec,
                         subexpressions=_prune(tape, [D_m, C_m, N_m, G_m]))
    for i in range(n):
        rec.add("torque", i + 1, model.tau[i])
    tick("done")
    return model


def _derivatives(tape: Tape, D, q):
    """Forward-mode ∂/∂q_k of every D entry, along the subexpressions in evaluation order."""
    n = len(D)
    needed = {s for s, _ in _prune(tape, [sp.Matrix(D)])}
    deriv: list[dict] = [dict() for _ in range(n)]     # deriv[k][name] = ∂name/∂q_k

    def of(e, k):
        out = sp.S.Zero
        for f in sp.sympify(e).free_symbols:
            df = sp.S.One if f == q[k] else deriv[k].get(f, sp.S.Zero)
            if df != 0:
                out += sp.diff(e, f) * df
        return tape(out) if out != 0 else sp.S.Zero

    for s, e in list(tape.items):                   # the tape grows as derivatives are added
        if s in needed:
            for k in range(n):
                ds = of(e, k)
                if ds != 0:
                    deriv[k][s] = ds
    return [[[of(D[i][j], k) for j in range(n)] for i in range(n)] for k in range(n)]


def _prune(tape: Tape, outputs) -> list[tuple[sp.Symbol, sp.Expr]]:
    """Only the subexpressions the outputs need, in evaluation order."""
    needed: set = set()
    stack = [s for m in outputs for e in m for s in sp.sympify(e).free_symbols if s in tape.defs]
    while stack:
        s = stack.pop()
        if s in needed:
            continue
        needed.add(s)
        stack.extend(t for t in tape.defs[s].free_symbols if t in tape.defs and t not in needed)
    return [(s, e) for s, e in tape.items if s in needed]
