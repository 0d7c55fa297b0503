"""A derived DynamicModel compiled to NumPy code, with parameter values substituted."""
from __future__ import annotations

import keyword

import numpy as np
import sympy as sp

from ..registry import provides
from .kinds import parameter_table  # noqa: F401  (re-exported: callers import it from here)
from .numpy_source import compile_numpy
from .base import NumericDynamics, NumericError


# what the exact text of a model may call (sp.sstr of numbers such as sqrt(3)/2, pi)
TEXT_FUNCTIONS = {"cos": np.cos, "sin": np.sin, "tan": np.tan, "sign": np.sign, "sqrt": np.sqrt,
                  "exp": np.exp, "log": np.log, "asin": np.arcsin, "acos": np.arccos,
                  "atan": np.arctan, "atan2": np.arctan2, "Abs": np.abs, "pi": np.pi, "E": np.e}


@provides("model.numeric")
def model_numeric(model, values=None):
    return SymbolicNumeric(model, values)


class SymbolicNumeric(NumericDynamics):
    """Evaluates the closed-form model; the route `robodyn eval` calls 'symbolic'."""
    route = "symbolic"

    def __init__(self, model, values=None):
        self.model = model
        self.n = model.n
        table = parameter_table(model.robot, values)
        if _is_large(model):
            self._compile_text(model, table)
            return
        m = model
        sub = lambda e: sp.ImmutableMatrix(e).xreplace(table)  # noqa: E731
        # subexpressions stay assignments (inlining a recursive model would blow it up)
        subs = [(s, sp.sympify(e).xreplace(table)) for s, e in model.subexpressions]
        q, qd = model.q, model.qd
        self.values = {k.name: float(v) for k, v in table.items()}
        self._D, self.source_D = compile_numpy("mass_matrix", [("q", q)], [sub(m.D)], subs)
        self._C, self.source_C = compile_numpy("coriolis", [("q", q), ("qd", qd)], [sub(m.C)], subs)
        self._N, self.source_N = compile_numpy("coriolis_matrix", [("q", q), ("qd", qd)],
                                               [sub(m.N)], subs)
        self._G, self.source_G = compile_numpy("gravity", [("q", q)], [sub(m.G)], subs)
        self._b, self.source_b = compile_numpy("friction", [("qd", qd)], [sub(m.b)], subs)

    def _compile_text(self, model, table):
        """Large expanded models: their exact text form compiled straight to NumPy.

        SymPy's CSE over tens of thousands of terms takes minutes; the text (the
        same as `derive --json` writes) compiles at once and evaluates batched.
        """
        data = model.to_json()
        self.values = {k.name: float(v) for k, v in table.items()}
        q, qd = data["q"], data["qd"]
        n = self.n

        def build(strings, names, shape):
            code = [compile(x, "<robodyn>", "eval") for x in strings]

            def f(*arrays):
                # our own text of the model (names the parser accepted), evaluated with no
                # builtins at all: nothing but the model's names and these functions exist
                env = {"__builtins__": {}, **TEXT_FUNCTIONS, **self.values}
                for group, a in zip(names, arrays):
                    env.update((name, a[..., k]) for k, name in enumerate(group))
                batch = np.broadcast_shapes(*(a.shape[:-1] for a in arrays))
                out = np.zeros(batch + (len(code),))
                for k, c in enumerate(code):
                    out[..., k] = eval(c, env)
                return (out.reshape(batch + shape),)
            return f, "\n".join(strings)

        flat = lambda m: [x for row in m for x in row]  # noqa: E731
        self._D, self.source_D = build(flat(data["D"]), [q], (n, n))
        self._C, self.source_C = build(data["C"], [q, qd], (n,))
        self._N, self.source_N = build(flat(data["coriolis_matrix"]), [q, qd], (n, n))
        self._G, self.source_G = build(data["G"], [q], (n,))
        self._b, self.source_b = build(data["friction"], [qd], (n,))

    def mass_matrix(self, q):
        (q,) = self._states(q)
        return self._D(q)[0].reshape(q.shape[:-1] + (self.n, self.n))   # n = 1: (1, 1)

    def coriolis(self, q, qd):
        q, qd = self._states(q, qd)
        return self._C(q, qd)[0]

    def coriolis_matrix(self, q, qd):
        q, qd = self._states(q, qd)
        return self._N(q, qd)[0].reshape(q.shape[:-1] + (self.n, self.n))

    def gravity(self, q):
        (q,) = self._states(q)
        return self._G(q)[0]

    def friction(self, qd):
        (qd,) = self._states(qd)
        return self._b(qd)[0]

    def __repr__(self):
        return f"<SymbolicNumeric of {self.model.robot.name!r}: {self.n} joints, NumPy>"


def _is_large(model) -> bool:
    from ..derive.export import LARGE_MODEL_TERMS
    if model.polys is None:
        return False
    if any(keyword.iskeyword(p.name) for p in model.parameters):
        return False          # `lambda` as a parameter name cannot be Python text
    return sum(p.count() for m in model.polys.values() for row in m for p in row) > LARGE_MODEL_TERMS


__all__ = ["SymbolicNumeric", "parameter_table"]
