"""Floats and NumPy arrays as a scalar kind of the algorithms, and the numeric chain of a robot."""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from ..algorithms.chain import Chain, Options, ScalarKind
from .base import NumericError


def parameter_table(robot, values=None) -> dict:
    """{symbol: number} from the file's values and overrides; error naming what is missing."""
    table = dict(robot.values)
    for k, v in (values or {}).items():
        table[robot.symbol(k) if isinstance(k, str) else k] = float(v)
    missing = [p.name for p in robot.parameters if p not in table]
    if missing:
        raise NumericError(f"{robot.source}: no value for {', '.join(repr(m) for m in missing)} "
                           "(give it under 'values' in the file or with --set NAME=VALUE)")
    return {k: sp.Float(v) for k, v in table.items()}


def _sincos(i, x):
    t = type(x)
    if t is float or t is int:
        return math.sin(x), math.cos(x)
    return np.sin(x), np.cos(x)


def _sign(x):
    t = type(x)
    if t is float or t is int:
        return float((x > 0) - (x < 0))
    return np.sign(x)


def float_kind(robot, values=None) -> ScalarKind:
    """Python floats for one state, NumPy arrays (the batch axes) for many."""
    table = parameter_table(robot, values)

    def constant(e):
        e = sp.sympify(e).xreplace(table)
        try:
            return float(e)
        except TypeError:
            raise NumericError(f"{robot.source}: {e} is not a number") from None

    return ScalarKind("float", constant, _sincos, _sign)


def numeric_chain(robot, values=None, options: Options = Options()):
    """The robot's joint-frame constants as floats (a CastChain the algorithms run on)."""
    return Chain.from_robot(robot).cast(float_kind(robot, values), options)


__all__ = ["parameter_table", "float_kind", "numeric_chain"]
