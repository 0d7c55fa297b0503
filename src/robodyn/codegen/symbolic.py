"""A derived closed-form model (DynamicModel) traced into the same graphs as the recursions.

`generate(model)` traces both this and the recursive algorithms and keeps, per
function, whichever needs less arithmetic: for small arms the closed form can
win on D or G, the recursions win everywhere else.
"""
from __future__ import annotations

import sympy as sp

from ..numeric.base import NumericError
from ..numeric.symbolic import parameter_table
from .algorithms import SingularMassMatrix, ldlt_solve
from ..algorithms.trace import Graph, Value


class Unsupported(ValueError):
    """An expression the tracer has no operation for (e.g. a square root)."""


class _Converter:
    def __init__(self, graph: Graph, symbols: dict):
        self.g = graph
        self.symbols = symbols
        self.memo: dict = {}

    def __call__(self, e) -> Value:
        e = sp.sympify(e)
        hit = self.memo.get(e)
        if hit is not None:
            return hit
        g = self.g
        if e.is_Number:
            if not e.is_real:
                raise Unsupported(f"complex number {e}")
            r: Value = g.const(float(e))
        elif e.is_Symbol:
            if e not in self.symbols:
                raise NumericError(f"no value for {e.name!r}")
            r = self.symbols[e]
        elif e.is_Add:
            r = 0.0
            for a in e.args:
                r = g.add(r, self(a))
        elif e.is_Mul:
            r = 1.0
            for a in e.args:
                r = g.mul(r, self(a))
        elif e.is_Pow:
            base, ex = e.args
            if not (ex.is_Integer and ex != 0):
                raise Unsupported(f"power {e}")
            r = self._power(self(base), abs(int(ex)))
            if ex < 0:
                r = g.div(1.0, r)
        elif isinstance(e, sp.sin):
            r = g.sin(self(e.args[0]))
        elif isinstance(e, sp.cos):
            r = g.cos(self(e.args[0]))
        elif isinstance(e, sp.sign):
            r = g.sign(self(e.args[0]))
        elif e.is_number:                    # pi, sqrt(2), ... as plain numbers
            r = g.const(float(e))
        else:
            raise Unsupported(f"{type(e).__name__} in {e}")
        self.memo[e] = r
        return r

    def _power(self, x, k: int):
        result, base = 1.0, x
        while k:
            if k & 1:
                result = self.g.mul(result, base)
            k >>= 1
            if k:
                base = self.g.mul(base, base)
        return result


def trace_symbolic(model, values, name: str, graph: Graph):
    """The flat outputs of function `name` from the model's closed form, or None if unsupported."""
    robot = model.robot
    n = robot.n
    table = parameter_table(robot, values)
    symbols: dict = {}
    for i in range(n):
        symbols[robot.q[i]] = graph.input(f"q{i}")
        symbols[robot.qd[i]] = graph.input(f"qd{i}")
        symbols[robot.qdd[i]] = graph.input(f"qdd{i}")
    conv = _Converter(graph, symbols)
    for sym, value in table.items():
        symbols[sym] = graph.const(float(value))
    try:
        for sym, e in model.subexpressions:
            symbols[sym] = conv(e)

        def mat(m):
            return [[conv(m[i, j]) for j in range(m.shape[1])] for i in range(m.shape[0])]

        qdd = [symbols[s] for s in robot.qdd]
        if name == "mass_matrix":
            D = mat(model.D)
            return [D[i][j] if i <= j else D[j][i] for i in range(n) for j in range(n)]
        if name == "coriolis_matrix":
            return [x for row in mat(model.N) for x in row]
        if name == "coriolis":
            return [row[0] for row in mat(model.C)]
        if name == "gravity":
            return [row[0] for row in mat(model.G)]
        if name == "friction":
            return [row[0] for row in mat(model.b)]
        D = mat(model.D)
        bias = [c[0] + g_[0] + b[0] for c, g_, b in zip(mat(model.C), mat(model.G), mat(model.b))]
        if name == "inverse_dynamics":
            return [sum((D[i][j] * qdd[j] for j in range(n)), 0.0) + bias[i] for i in range(n)]
        if name == "forward_dynamics":
            tau = [graph.input(f"tau{i}") for i in range(n)]
            D = [[D[i][j] if i <= j else D[j][i] for j in range(n)] for i in range(n)]
            return ldlt_solve(D, [tau[i] - bias[i] for i in range(n)])
    except (Unsupported, SingularMassMatrix, RecursionError):
        return None
    raise KeyError(name)


__all__ = ["trace_symbolic", "Unsupported"]
