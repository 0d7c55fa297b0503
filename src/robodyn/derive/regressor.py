"""The regressor in closed form: τ = Y(q, q̇, q̈) π with Y exact, for small arms.

`algorithms.regressor` (RNEA on linear forms in the standard parameters) run on
exact trigonometric polynomials, velocities and accelerations generators.
"""
from __future__ import annotations

import sympy as sp

from ..algorithms.chain import Chain
from ..algorithms.regressor import regressor, standard_parameters
from ..robot.model import REVOLUTE, Robot
from .kinematics import context_for, trigpoly_kind


def symbolic_regressor(robot: Robot):
    """(names, π, Y): the parameter names, π in the robot's symbols, and Y as a SymPy matrix."""
    ctx = context_for(robot)
    chain = Chain.from_robot(robot).cast(trigpoly_kind(robot, ctx))
    qs = [0 if j.type == REVOLUTE else ctx.poly(v) for v, j in zip(robot.q, robot.joints)]
    Y = regressor(chain, qs, [ctx.poly(v) for v in robot.qd], [ctx.poly(a) for a in robot.qdd])
    names, pi = standard_parameters(robot, numeric=False)
    rows = [[(y if hasattr(y, "to_sympy") else ctx.poly(y)).to_sympy() for y in row] for row in Y]
    return names, sp.ImmutableMatrix(pi), sp.ImmutableMatrix(rows)
