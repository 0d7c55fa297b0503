"""The dynamics as `casadi.Function`s: the algorithms of robodyn.algorithms run on casadi.SX.

    >>> m = robodyn.load("rr_planar").casadi()
    >>> m.inverse_dynamics(q, qd, qdd)         # a casadi.Function; also DM or MX arguments
    >>> m.forward_dynamics, m.mass_matrix, m.gravity, m.coriolis, m.coriolis_matrix, m.regressor

Parameters without a number (not in the file's `values` nor in `values`)
stay symbolic: every Function then takes one more input `p`, the vector of
`model.parameters` in that order. The functions are plain SX graphs, so
`casadi.Opti`, `jacobian`, code generation and IPOPT accept them.
"""
from __future__ import annotations

import types

import sympy as sp

from .. import algorithms as alg
from ..algorithms.chain import Chain, ScalarKind
from ..algorithms.regressor import regressor, standard_parameters
from ..registry import provides
from .lift import lift

SIGNATURES = {
    "inverse_dynamics": (("q", "qd", "qdd"), "tau"),
    "forward_dynamics": (("q", "qd", "tau"), "qdd"),
    "mass_matrix": (("q",), "D"),
    "gravity": (("q",), "G"),
    "coriolis": (("q", "qd"), "C"),
    "coriolis_matrix": (("q", "qd"), "N"),
    "regressor": (("q", "qd", "qdd"), "Y"),
}


def known_values(robot, values=None) -> dict:
    """{symbol: number} of the file's values overridden by `values` (missing ones stay free)."""
    table = {k: float(v) for k, v in robot.values.items()}
    for k, v in (values or {}).items():
        table[robot.symbol(k) if isinstance(k, str) else k] = float(v)
    return table


class CasadiModel:
    """casadi.Function's of τ = D q̈ + C + G + b and its parts, built once."""

    def __init__(self, robot, values=None):
        import casadi as ca
        self.robot, self.n = robot, robot.n
        table = known_values(robot, values)
        free = [p for p in robot.parameters if p not in table]
        self.parameters = [p.name for p in free]
        p = ca.SX.sym("p", len(free))
        symbols = {s: p[k] for k, s in enumerate(free)}
        numbers = {k: sp.Float(v) for k, v in table.items()}
        ops = types.SimpleNamespace(sin=ca.sin, cos=ca.cos, tan=ca.tan, sqrt=ca.sqrt, exp=ca.exp,
                                    log=ca.log, asin=ca.asin, acos=ca.acos, atan=ca.atan,
                                    atan2=ca.atan2, abs=ca.fabs, sign=ca.sign, pow=ca.power)
        kind = ScalarKind("casadi", lambda e: lift(sp.sympify(e).xreplace(numbers), symbols, ops),
                          lambda i, x: (ca.sin(x), ca.cos(x)), ca.sign)
        chain = Chain.from_robot(robot).cast(kind)
        n = self.n
        inputs = {name: ca.SX.sym(name, n) for name in ("q", "qd", "qdd", "tau")}
        split = {name: [x[i] for i in range(n)] for name, x in inputs.items()}
        extra = [p] if free else []
        extra_names = ["p"] if free else []

        def col(v):
            return ca.vertcat(*[ca.SX(x) if not isinstance(x, ca.SX) else x for x in v])

        def mat(rows):
            return ca.vertcat(*[col(r).T for r in rows])

        outputs = {
            "inverse_dynamics": lambda a: col(alg.inverse_dynamics(chain, a["q"], a["qd"], a["qdd"])),
            "forward_dynamics": lambda a: col(alg.forward_dynamics(chain, a["q"], a["qd"], a["tau"])),
            "mass_matrix": lambda a: mat(alg.crba(chain, a["q"])),
            "gravity": lambda a: col(alg.gravity(chain, a["q"])),
            "coriolis": lambda a: col(alg.coriolis(chain, a["q"], a["qd"])),
            "coriolis_matrix": lambda a: mat(alg.coriolis_matrix(chain, a["q"], a["qd"])),
            "regressor": lambda a: mat(regressor(chain, a["q"], a["qd"], a["qdd"])),
        }
        for name, (args, out) in SIGNATURES.items():
            fn = ca.Function(name, [inputs[a] for a in args] + extra, [outputs[name](split)],
                             list(args) + extra_names, [out])
            setattr(self, name, fn)

    def standard_parameters(self, values=None):
        """(names, π) of the regressor's columns (SymPy expressions where symbols remain)."""
        return standard_parameters(self.robot, values, numeric=not self.parameters)

    def __repr__(self):
        extra = f", parameters {self.parameters}" if self.parameters else ""
        return f"<CasadiModel of {self.robot.name!r}: {self.n} joints{extra}>"


@provides("robot.casadi")
def robot_casadi(robot, values=None) -> CasadiModel:
    return CasadiModel(robot, values)


__all__ = ["CasadiModel", "SIGNATURES", "known_values"]
