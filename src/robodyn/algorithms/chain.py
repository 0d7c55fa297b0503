"""A serial chain's constants in joint frames, computed once, cast to any scalar kind.

Every DH joint splits as in `robot.frames`:

    {i-1} -> {i}  =  before_i · motion_i(q_i) · after_i

The *joint frame* J_i sits right after the motion (before `after_i`); its z
axis is the joint axis. Between consecutive joint frames one constant
placement remains,

    J_{i-1} -> J_i  =  X_i · motion_i(q_i),    X_i = after_{i-1} · before_i  (after_0 = I),

so with R_i, p_i the rotation and origin of J_i in J_{i-1}

    revolute:   R_i = X_R,i Rz(q_i),   p_i = X_p,i
    prismatic:  R_i = X_R,i,           p_i = X_p,i + q_i X_R,i z

and link i is rigid in J_i: its mass m_i, first moment h_i = m_i c_i and
inertia I_i about the origin of J_i are constants. `Chain.from_robot` computes
them exactly (SymPy) once — the counterpart of Pinocchio's `Model`; `cast`
turns them into the scalars of one kind (floats, trigonometric polynomials,
traced values, CasADi, JAX) together with that kind's sine and cosine of the
joint variables: a `CastChain`, which is what the algorithms read.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import sympy as sp

from ..robot.frames import split_transform, tool_transform
from ..robot.model import REVOLUTE, Robot
from .scalars import add, dual_sincos, mul, sub
from .vec3 import congruence, matvec, mattvec, skew_squared


@dataclass(frozen=True)
class ScalarKind:
    """How one kind of scalar enters the algorithms.

    constant(e): a robot constant (an exact SymPy expression) as this kind;
    sincos(i, q): (sin q, cos q) of joint i's variable at the value q;
    sign(x): the sign function (Coulomb friction).
    """
    name: str
    constant: Callable[[sp.Expr], Any]
    sincos: Callable[[int, Any], tuple]
    sign: Callable[[Any], Any]


@dataclass(frozen=True)
class Options:
    """Formulation choices that change the work, not the result (the code generator tries them).

    rotations: "factored" applies Rz(q) then X; "combined" forms R = X Rz(q) once.
    u_matrix: U = [ω̇]× + [ω]×² once per link instead of two cross products.
    """
    rotations: str = "factored"
    u_matrix: bool = True


@dataclass
class Chain:
    """The exact joint-frame constants of a robot (SymPy expressions, nested lists)."""
    robot: Robot
    n: int
    revolute: tuple
    X_R: list          # n x 3 x 3
    X_p: list          # n x 3
    mass: list         # n
    com: list          # n x 3, centre of mass in J_i
    h: list            # n x 3, first moment m c in J_i
    inertia_o: list    # n x 3 x 3, about the origin of J_i
    armature: list
    viscous: list
    coulomb: list
    gravity: list      # 3, gravity acceleration in the base frame
    after: list        # n x 4 x 4, frame i in J_i
    tool: list         # 4 x 4, the tool frame in frame n

    @classmethod
    def from_robot(cls, robot: Robot) -> "Chain":
        def rows(m):
            m = sp.Matrix(m)
            return [[m[r, c] for c in range(m.shape[1])] for r in range(m.shape[0])]

        n = robot.n
        X_R, X_p, mass, com, h, Io, after_all = [], [], [], [], [], [], []
        after_prev = sp.eye(4)
        for joint in robot.joints:
            before, after = split_transform(joint, robot.convention)
            X = after_prev * before
            X_R.append(rows(X[:3, :3]))
            X_p.append([X[r, 3] for r in range(3)])
            after_all.append(rows(after))
            after_prev = after
            # link i is given in frame i = J_i · after_i: its COM and inertia move to J_i
            A = sp.Matrix(after)
            c = A[:3, :3] * sp.Matrix(joint.link.com) + A[:3, 3]
            I = A[:3, :3] * sp.Matrix(joint.link.inertia) * A[:3, :3].T
            m = sp.sympify(joint.link.mass)
            # (not expanded: each scalar kind does its own arithmetic on them, exactly)
            cl = list(c)
            com.append(cl)
            mass.append(m)
            h.append([m * x for x in cl])
            s2 = skew_squared(cl)
            Io.append([[I[r, k] - m * s2[r][k] for k in range(3)] for r in range(3)])
        return cls(robot=robot, n=n, revolute=tuple(j.type == REVOLUTE for j in robot.joints),
                   X_R=X_R, X_p=X_p, mass=mass, com=com, h=h, inertia_o=Io,
                   armature=[sp.sympify(j.armature) for j in robot.joints],
                   viscous=[sp.sympify(j.viscous) for j in robot.joints],
                   coulomb=[sp.sympify(j.coulomb) for j in robot.joints],
                   gravity=[sp.sympify(g) for g in robot.gravity], after=after_all,
                   tool=rows(tool_transform(robot.tool)))

    def cast(self, kind: ScalarKind, options: Options = Options()) -> "CastChain":
        return CastChain(self, kind, options)


class CastChain:
    """A Chain's constants as scalars of one kind, with that kind's joint transforms."""

    def __init__(self, chain: Chain, kind: ScalarKind, options: Options = Options()):
        memo: dict = {}

        def k(e):
            e = sp.sympify(e)
            if e not in memo:
                memo[e] = kind.constant(e)
            return memo[e]

        def mat(m):
            return [[k(x) for x in row] for row in m]

        self.exact = chain
        self.name = chain.robot.name
        self.kind = kind
        self.options = options
        self.n = chain.n
        self.revolute = chain.revolute
        self.XR = [mat(m) for m in chain.X_R]
        self.Xp = [[k(x) for x in p] for p in chain.X_p]
        self.mass = [k(m) for m in chain.mass]
        self.h = [[k(x) for x in v] for v in chain.h]
        self.I = [mat(m) for m in chain.inertia_o]
        self.com = [[k(x) for x in v] for v in chain.com]
        self.armature = [k(x) for x in chain.armature]
        self.viscous = [k(x) for x in chain.viscous]
        self.coulomb = [k(x) for x in chain.coulomb]
        self.gravity = [k(x) for x in chain.gravity]
        self.after = [mat(m) for m in chain.after]
        self.tool = mat(chain.tool)
        self.constant = k
        self.half = k(sp.Rational(1, 2))

    def replace(self, **fields) -> "CastChain":
        """A copy with some constants (or the kind, the options) replaced: the regressor's
        linear forms, the tracer's snapped numbers, a payload."""
        out = object.__new__(CastChain)
        out.__dict__.update(self.__dict__)
        for key, value in fields.items():
            if key not in self.__dict__:
                raise AttributeError(f"CastChain has no field {key!r}")
            setattr(out, key, value)
        return out

    def sincos(self, i: int, qi):
        return dual_sincos(lambda x: self.kind.sincos(i, x), qi)

    def transforms(self, q) -> list["JointTransform"]:
        return [JointTransform(self, i, q[i]) for i in range(self.n)]


class JointTransform:
    """R_i, p_i of J_i in J_{i-1} at one value of q_i, applied to vectors and tensors."""
    __slots__ = ("chain", "i", "q", "revolute", "s", "c", "_R", "_p")

    def __init__(self, chain: CastChain, i: int, qi):
        self.chain, self.i, self.q = chain, i, qi
        self.revolute = chain.revolute[i]
        self.s, self.c = chain.sincos(i, qi) if self.revolute else (0, 1)
        self._R = self._p = None

    @property
    def X(self):
        return self.chain.XR[self.i]

    @property
    def p(self):
        """Origin of J_i in J_{i-1}."""
        if self._p is None:
            Xp = self.chain.Xp[self.i]
            if self.revolute:
                self._p = list(Xp)
            else:
                X = self.X
                self._p = [add(Xp[k], mul(self.q, X[k][2])) for k in range(3)]
        return self._p

    @property
    def R(self):
        """R_i = X_R Rz(q_i) as a 3x3 list (formed once)."""
        if self._R is None:
            X = self.X
            if not self.revolute:
                self._R = X
            else:
                s, c = self.s, self.c
                self._R = [[add(mul(c, X[k][0]), mul(s, X[k][1])),
                            sub(mul(c, X[k][1]), mul(s, X[k][0])), X[k][2]] for k in range(3)]
        return self._R

    def _factored(self) -> bool:
        return self.revolute and self.chain.options.rotations == "factored"

    def rot(self, v):
        """R_i v: from J_i coordinates to J_{i-1}."""
        if not self._factored():
            return matvec(self.R, v)
        s, c = self.s, self.c
        w = [sub(mul(c, v[0]), mul(s, v[1])), add(mul(s, v[0]), mul(c, v[1])), v[2]]
        return matvec(self.X, w)

    def rot_t(self, v):
        """R_iᵀ v: from J_{i-1} coordinates to J_i."""
        if not self._factored():
            return mattvec(self.R, v)
        s, c = self.s, self.c
        w = mattvec(self.X, v)
        return [add(mul(c, w[0]), mul(s, w[1])), sub(mul(c, w[1]), mul(s, w[0])), w[2]]

    def rot_sym(self, I):
        """R_i I R_iᵀ for a symmetric I."""
        if not self._factored():
            return congruence(self.R, I)
        s, c = self.s, self.c
        # Rz I Rzᵀ: the xy block turns by the double angle
        c2 = sub(mul(c, c), mul(s, s))
        s2 = mul(2, mul(s, c))
        half = self.chain.half
        d = mul(half, sub(I[0][0], I[1][1]))
        m = mul(half, add(I[0][0], I[1][1]))
        d2 = sub(mul(c2, d), mul(s2, I[0][1]))
        xy = add(mul(s2, d), mul(c2, I[0][1]))
        xz = sub(mul(c, I[0][2]), mul(s, I[1][2]))
        yz = add(mul(s, I[0][2]), mul(c, I[1][2]))
        A = [[add(m, d2), xy, xz], [xy, sub(m, d2), yz], [xz, yz, I[2][2]]]
        return congruence(self.X, A)
