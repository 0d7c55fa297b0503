"""The recursive form: Newton-Euler kept as named subexpressions, for models too large to expand.

A 7-joint arm with full inertia tensors expands to hundreds of thousands of
terms per torque; its recursion has a few thousand small steps. So the
algorithms of `robodyn.algorithms` are run once on the tracer
(`algorithms.trace.Graph`, exact constants), with the joint variables, their
velocities and the robot's symbols as inputs:

    G     = RNEA(q, q̇ = 0, q̈ = 0)       with gravity
    C     = RNEA(q, q̇, q̈ = 0)           without gravity
    D     = CRBA(q)                       (armature on the diagonal)
    N     = ½ ∂C/∂q̇                       (dual numbers through the same RNEA)

The trace shares equal work as it is built; a value used more than once
becomes a named subexpression (numbered in evaluation order, without gaps),
one used once is written into its user. That is the JSON contract's
"subexpressions" form and what code generation wants.
"""
from __future__ import annotations

from fractions import Fraction

import sympy as sp

from .. import algorithms as alg
from ..algorithms.chain import Chain, ScalarKind
from ..algorithms.trace import (ADD, COS, DIV, INPUT, MUL, NEG, SIGN, SIN, SUB, Graph, Node)
from ..robot.model import Robot
from .model import DynamicModel, friction_vector
from .steps import Derivation

_FUNCTIONS = {sp.sin: "sin", sp.cos: "cos"}


class _Lift:
    """A robot constant (exact SymPy) as a traced value: its symbols are inputs, numbers exact;
    any other constant (sqrt(3), cos(pi/7)) is an opaque input with its SymPy definition."""

    def __init__(self, graph: Graph):
        self.g = graph
        self.opaque: dict[str, sp.Expr] = {}
        self.memo: dict = {}

    def __call__(self, e):
        e = sp.sympify(e)
        hit = self.memo.get(e)
        if hit is None:
            hit = self.memo[e] = self._lift(e)
        return hit

    def _lift(self, e):
        g = self.g
        if e.is_Integer:
            return int(e)
        if e.is_Rational:
            return Fraction(int(e.p), int(e.q))
        if e.is_Float:
            return float(e)
        if e.is_Symbol:
            return g.input(e.name)
        if e.is_Add:
            out = 0
            for a in e.args:
                out = g.add(out, self(a))
            return out
        if e.is_Mul:
            out = 1
            for a in e.args:
                out = g.mul(out, self(a))
            return out
        if e.is_Pow and e.exp.is_Integer and e.exp != 0 and not e.base.is_number:
            k = abs(int(e.exp))
            out = 1
            for _ in range(k):
                out = g.mul(out, self(e.base))
            return g.div(1, out) if e.exp < 0 else out
        if isinstance(e, (sp.sin, sp.cos)) and not e.args[0].is_number:
            arg = self(e.args[0])
            return g.sin(arg) if isinstance(e, sp.sin) else g.cos(arg)
        # an exact irrational number or another function: kept whole, by name
        name = f"_k{len(self.opaque)}"
        self.opaque[name] = e
        return g.input(name)


def free_prefix(robot: Robot, base: str = "x") -> str:
    """A subexpression prefix that no name of the robot starts with followed by digits."""
    names = {p.name for p in robot.parameters} | {s.name for s in robot.q + robot.qd + robot.qdd}
    prefix = base
    while any(n.startswith(prefix) and n[len(prefix):].isdigit() for n in names):
        prefix += "_"
    return prefix


def newton_euler_structured(robot: Robot, progress=None) -> DynamicModel:
    n, q, qd = robot.n, robot.q, robot.qd
    tick = progress or (lambda *_: None)
    rec = Derivation(robot, "newton-euler")
    g = Graph(exact=True)
    lift = _Lift(g)
    with rec.timed("kinematics"):
        kind = ScalarKind("symbolic trace", lift, lambda i, x: (g.sin(x), g.cos(x)), g.sign)
        chain = Chain.from_robot(robot).cast(kind)
        qs = [g.input(s.name) for s in q]
        qds = [g.input(s.name) for s in qd]
    tick("kinematics")
    with rec.timed("gravity"):
        G = alg.gravity(chain, qs)
    with rec.timed("coriolis vector"):
        C = alg.coriolis(chain, qs, qds)
    tick("gravity and Coriolis")
    with rec.timed("mass matrix"):
        D = alg.crba(chain, qs)
    tick("mass matrix")
    with rec.timed("coriolis matrix"):
        N = alg.coriolis_matrix(chain, qs, qds)
    tick("coriolis matrix")

    with rec.timed("subexpressions"):
        outputs = [x for row in D for x in row] + list(C) + [x for row in N for x in row] + list(G)
        printer = _SympyPrinter(g, lift.opaque, free_prefix(robot))
        exprs = printer.print(outputs)
    k = 0
    D_m = sp.ImmutableMatrix(n, n, exprs[k:k + n * n]); k += n * n
    C_m = sp.ImmutableMatrix(exprs[k:k + n]); k += n
    N_m = sp.ImmutableMatrix(n, n, exprs[k:k + n * n]); k += n * n
    G_m = sp.ImmutableMatrix(exprs[k:k + n])
    b = friction_vector(robot)
    rec.add("subexpressions", (), len(printer.subexpressions))
    for kind_, value in (("mass_matrix", D_m), ("coriolis_vector", C_m),
                         ("coriolis_matrix", N_m), ("gravity", G_m), ("friction", b)):
        rec.add(kind_, (), value)
    model = DynamicModel(robot, "newton-euler", D_m, C_m, N_m, G_m, b, derivation=rec,
                         subexpressions=printer.subexpressions)
    for i in range(n):
        rec.add("torque", i + 1, model.tau[i])
    tick("done")
    return model


def _neg(e):
    return -e if e.is_Number else sp.Mul(sp.S.NegativeOne, e, evaluate=False)


class _SympyPrinter:
    """Traced values -> SymPy: values used twice or more are named, the rest written inline."""

    def __init__(self, graph: Graph, opaque: dict, prefix: str):
        self.g, self.opaque, self.prefix = graph, opaque, prefix
        self.subexpressions: list[tuple[sp.Symbol, sp.Expr]] = []

    def print(self, outputs) -> list[sp.Expr]:
        nodes = self.g.schedule(outputs)
        uses: dict[int, int] = {}
        for x in nodes:
            for y in (x.a, x.b):
                if isinstance(y, Node):
                    uses[y.i] = uses.get(y.i, 0) + 1
        for o in outputs:
            if isinstance(o, Node):
                uses[o.i] = uses.get(o.i, 0) + 2         # outputs are referenced by name
        expr: dict[int, sp.Expr] = {}

        def of(x):
            if not isinstance(x, Node):
                return sp.Rational(x.numerator, x.denominator) if isinstance(x, Fraction) \
                    else sp.sympify(x)
            if x.op == INPUT:
                return self.opaque.get(x.a) if x.a in self.opaque else sp.Symbol(x.a)
            return expr[x.i]

        for x in nodes:
            a = of(x.a)
            b = of(x.b) if x.b is not None else None
            op = x.op
            # unevaluated: the trace has already shared and folded all it could, and SymPy's
            # canonicalisation of every small sum would cost most of the derivation's time
            if op == ADD:
                e = sp.Add(a, b, evaluate=False)
            elif op == SUB:
                e = sp.Add(a, _neg(b), evaluate=False)
            elif op == MUL:
                e = sp.Mul(a, b, evaluate=False)
            elif op == DIV:
                e = sp.Mul(a, sp.Pow(b, -1, evaluate=False), evaluate=False)
            elif op == NEG:
                e = _neg(a)
            elif op == SIN:
                e = sp.sin(a)
            elif op == COS:
                e = sp.cos(a)
            elif op == SIGN:
                e = sp.sign(a)
            else:                      # pragma: no cover
                raise ValueError(op)
            if uses.get(x.i, 0) > 1 and not (e.is_Atom or (e.is_Mul and len(e.args) == 2
                                                             and e.args[0].is_Number
                                                             and e.args[1].is_Atom)):
                name = sp.Symbol(f"{self.prefix}{len(self.subexpressions)}")
                self.subexpressions.append((name, e))
                e = name
            expr[x.i] = e
        return [of(o) for o in outputs]
