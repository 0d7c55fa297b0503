"""Symbolic matrices -> one NumPy function, batched over a leading axis, CSE'd.

The generated function takes arrays whose last axis is the joint axis
(shape (n,) for one state, (..., n) for a batch) and returns arrays of
shape (..., rows[, cols]). Inputs are renamed to safe identifiers first, so
any user symbol name (even `lambda`) is fine.
"""
from __future__ import annotations

import numpy as np
import sympy as sp
from sympy.printing.numpy import NumPyPrinter


class _Printer(NumPyPrinter):
    def _print_sign(self, expr):
        return f"numpy.sign({self._print(expr.args[0])})"


def numpy_source(name: str, args: list[tuple[str, tuple[sp.Symbol, ...]]],
                 outputs: list[sp.Matrix], subexpressions=()) -> str:
    """Source of `def name(*args)` evaluating `outputs` (a list of matrices).

    `subexpressions` ([(name, expr)] in evaluation order) become assignments;
    only those the outputs need are written.
    """
    rename, lines = {}, []
    for argname, syms in args:
        for k, s in enumerate(syms):
            safe = sp.Symbol(f"_{argname}{k}")
            rename[s] = safe
            lines.append(f"    {safe} = {argname}[..., {k}]")
    printer = _Printer({"fully_qualified_modules": True})
    flat = [sp.sympify(e) for m in outputs for e in m]
    for k, (sym, e) in enumerate(_needed(subexpressions, flat)):
        rename[sym] = sp.Symbol(f"_s{k}")
        lines.append(f"    _s{k} = {printer.doprint(sp.sympify(e).xreplace(rename))}")
    flat = [e.xreplace(rename) for e in flat]
    replacements, reduced = sp.cse(flat, symbols=sp.numbered_symbols("_t"), order="none")
    for sym, e in replacements:
        lines.append(f"    {sym} = {printer.doprint(e)}")
    names = [a for a, _ in args]
    lines.append(f"    _shape = numpy.broadcast_shapes({', '.join(f'{a}.shape[:-1]' for a in names)})")
    pos = 0
    ret = []
    for k, m in enumerate(outputs):
        rows, cols = m.shape
        shape = f"({rows},)" if cols == 1 else f"({rows}, {cols})"
        lines.append(f"    _o{k} = numpy.zeros(_shape + {shape})")
        for r in range(rows):
            for c in range(cols):
                e = reduced[pos]
                pos += 1
                if e == 0:
                    continue
                idx = f"{r}" if cols == 1 else f"{r}, {c}"
                lines.append(f"    _o{k}[..., {idx}] = {printer.doprint(e)}")
        ret.append(f"_o{k}")
    lines.append(f"    return {', '.join(ret)}{',' if len(ret) == 1 else ''}")
    header = f"def {name}({', '.join(names)}):"
    return "\n".join([header, *lines]) + "\n"


def _needed(subexpressions, exprs):
    defs = dict(subexpressions)
    need, stack = set(), [s for e in exprs for s in e.free_symbols if s in defs]
    while stack:
        s = stack.pop()
        if s not in need:
            need.add(s)
            stack.extend(t for t in sp.sympify(defs[s]).free_symbols if t in defs)
    return [(s, e) for s, e in subexpressions if s in need]


def compile_numpy(name: str, args, outputs, subexpressions=()):
    """Compile `numpy_source` and return (function, source)."""
    src = numpy_source(name, args, outputs, subexpressions)
    namespace = {"numpy": np}
    exec(compile(src, f"<robodyn:{name}>", "exec"), namespace)
    return namespace[name], src


def count_ops(outputs) -> int:
    return sum(sp.count_ops(e) for m in outputs for e in m)
