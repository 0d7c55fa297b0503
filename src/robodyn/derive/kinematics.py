"""Symbolic kinematics shared by every method: 0_iT chains and link Jacobians A_i, B_i.

Notation follows the book: i-1_iT (local), 0_iT (base), Δh_i (COM in frame i),
h_i = 0_iT Δh_i, I_i = 0_iR I_mi 0_iR^T, z^i the joint axis, ξ_i the joint type,
J_i = [A_i; B_i] with A_i = ∂h_i/∂q and B_i columns ξ_j z^j (zero beyond i).

Everything is computed as exact trigonometric polynomials (trigpoly.py);
`to_sympy` turns any of it into the compact SymPy form for recording.
"""
from __future__ import annotations

from dataclasses import dataclass

from fractions import Fraction

import sympy as sp

from ..algorithms import kinematics as fk
from ..algorithms.chain import Chain, ScalarKind
from ..robot.frames import link_transform, tool_transform
from ..robot.model import REVOLUTE, Robot
from .trigpoly import Context, TrigPoly, matmul, matrix, transpose

TMatrix = list[list[TrigPoly]]


@dataclass
class Kinematics:
    ctx: Context
    local: list[TMatrix]          # i-1_iT, i = 1..n
    base: list[TMatrix]           # 0_iT, i = 0..n (base[0] = identity)
    com_local: list[sp.Matrix]    # Δh_i, homogeneous 4x1 (as given)
    com_base: list[TMatrix]       # h_i, homogeneous 4x1
    inertia_base: list[TMatrix]   # I_i
    axes: list[TMatrix]           # z^i of joint i in base axes (3x1)
    A: list[TMatrix]              # 3xn
    B: list[TMatrix]              # 3xn
    tool: TMatrix                 # 0_toolT


def context_for(robot: Robot) -> Context:
    """Angles: the revolute joint variables and any symbol inside a DH or tool angle."""
    angles = [q for q, j in zip(robot.q, robot.joints) if j.type == REVOLUTE]
    extra = set()
    for e in robot.expressions():
        for f in sp.sympify(e).atoms(sp.sin, sp.cos):
            extra |= f.args[0].free_symbols
    for j in robot.joints:
        extra |= sp.sympify(j.alpha).free_symbols
        extra |= sp.sympify(j.offset if j.type == REVOLUTE else j.theta).free_symbols
    if robot.tool is not None:
        for e in robot.tool.rpy:
            extra |= sp.sympify(e).free_symbols
    angles += sorted(extra - set(angles), key=lambda s: s.name)
    floats = any(sp.sympify(e).has(sp.Float) for e in robot.expressions())
    variables = [q for q, j in zip(robot.q, robot.joints) if j.type == REVOLUTE]
    return Context(angles, floats=floats, variables=variables)


def trigpoly_kind(robot: Robot, ctx: Context) -> ScalarKind:
    """Exact trigonometric polynomials as a scalar kind: numbers stay numbers."""
    sincos = {i: (ctx.poly(sp.sin(qi)), ctx.poly(sp.cos(qi)))
              for i, (qi, j) in enumerate(zip(robot.q, robot.joints)) if j.type == REVOLUTE}

    def constant(e):
        e = sp.sympify(e)
        if e.is_Rational:
            x = Fraction(int(e.p), int(e.q))
            return float(x) if ctx.floats else (x.numerator if x.denominator == 1 else x)
        if e.is_Float:
            return float(e)
        return ctx.poly(e)

    def sign(x):
        """sign(q̇_i) of a velocity generator, kept as a symbol of its own."""
        return ctx.poly(sp.sign(x.to_sympy() if isinstance(x, TrigPoly) else x))

    return ScalarKind("trigpoly", constant, lambda i, x: sincos[i], sign)


def block(m: TMatrix, rows: slice, cols: slice) -> TMatrix:
    return [row[cols] for row in m[rows]]


def kinematics(robot: Robot, ctx: Context | None = None) -> Kinematics:
    ctx = ctx or context_for(robot)
    n, q = robot.n, robot.q
    zero = TrigPoly(ctx)

    def poly(x):
        return x if isinstance(x, TrigPoly) else ctx.poly(x)

    def homogeneous(R, p):
        return [[poly(R[r][c]) for c in range(3)] + [poly(p[r])] for r in range(3)] + \
            [[ctx.poly(0), ctx.poly(0), ctx.poly(0), ctx.poly(1)]]

    # the book's link transforms i-1_iT as printed, and 0_iT by the one forward-kinematics
    # recursion of robodyn.algorithms on exact polynomials (a revolute joint's variable enters
    # only through the chain's sin and cos of it)
    local = [matrix(ctx, link_transform(joint, qi, robot.convention))
             for joint, qi in zip(robot.joints, q)]
    chain = Chain.from_robot(robot).cast(trigpoly_kind(robot, ctx))
    qs = [0 if j.type == REVOLUTE else ctx.poly(v) for v, j in zip(q, robot.joints)]
    joints = fk.joint_frames(chain, qs)
    base = [matrix(ctx, sp.eye(4))] + [homogeneous(R, p) for R, p in fk.link_frames(chain, qs,
                                                                                    joints)]

    # joint axes z^i: the z column of the joint frame each joint turns about or slides along
    axes = [[[poly(x)] for x in z] for z in fk.axes(joints)]

    com_local, com_base, inertia_base, A, B = [], [], [], [], []
    for i, joint in enumerate(robot.joints):
        # centre of mass in base coordinates, h_i = 0_iT Δh_i
        dh = sp.Matrix([*joint.link.com, 1])
        h = matmul(base[i + 1], matrix(ctx, dh))
        com_local.append(dh)
        com_base.append(h)

        # inertia about the COM in base axes, I_i = 0_iR I_mi 0_iR^T
        r = block(base[i + 1], slice(0, 3), slice(0, 3))
        inertia_base.append(matmul(matmul(r, matrix(ctx, joint.link.inertia)), transpose(r)))

        # link Jacobian: A_i = ∂h_i/∂q, B_i = [ξ_1 z^1 ... ξ_i z^i 0 ...]
        A.append([[h[row][0].diff(qj) for qj in q] for row in range(3)])
        B.append([[axes[j][row][0] if (j <= i and robot.joints[j].xi) else zero
                   for j in range(n)] for row in range(3)])

    tool = matmul(base[-1], matrix(ctx, tool_transform(robot.tool)))
    return Kinematics(ctx, local, base, com_local, com_base, inertia_base, axes, A, B, tool)
