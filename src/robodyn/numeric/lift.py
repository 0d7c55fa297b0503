"""A robot constant (an exact SymPy expression) in another library's numbers: CasADi, JAX.

`lift(e, symbols, ops)` walks the expression: numbers become floats, symbols
the values in `symbols` (a parameter left symbolic: a CasADi symbol, a JAX
argument), and the functions a robot file may use are taken from `ops`
(a namespace with sin, cos, tan, sqrt, exp, log, asin, acos, atan, atan2, abs).
"""
from __future__ import annotations

import sympy as sp

_FUNCS = {sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.exp: "exp", sp.log: "log",
          sp.asin: "asin", sp.acos: "acos", sp.atan: "atan", sp.Abs: "abs", sp.sign: "sign"}


def lift(e, symbols: dict, ops):
    e = sp.sympify(e)
    if e.is_number:
        return float(e)
    if e.is_Symbol:
        if e not in symbols:
            raise KeyError(e.name)
        return symbols[e]
    if e.is_Add:
        out = 0.0
        for a in e.args:
            out = out + lift(a, symbols, ops)
        return out
    if e.is_Mul:
        out = 1.0
        for a in e.args:
            out = out * lift(a, symbols, ops)
        return out
    if e.is_Pow:
        base, ex = e.args
        if ex == sp.Rational(1, 2):
            return ops.sqrt(lift(base, symbols, ops))
        if ex.is_Integer:
            b, k = lift(base, symbols, ops), int(ex)
            out = 1.0
            for _ in range(abs(k)):
                out = out * b
            return 1.0 / out if k < 0 else out
        return ops.pow(lift(base, symbols, ops), lift(ex, symbols, ops))
    if isinstance(e, sp.atan2):
        return ops.atan2(*(lift(a, symbols, ops) for a in e.args))
    name = _FUNCS.get(type(e))
    if name is None:
        raise TypeError(f"cannot convert {e} ({type(e).__name__})")
    return getattr(ops, name)(lift(e.args[0], symbols, ops))


__all__ = ["lift"]
