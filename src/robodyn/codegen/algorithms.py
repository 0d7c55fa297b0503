"""The algorithms of `robodyn.algorithms`, run once on traced values (`algorithms.trace.Graph`).

The code generator does not have algorithms of its own: it casts the robot's
numeric chain to the tracer's scalars — constants are the robot's numbers,
snapped where they are round-off of exact zeros and ones (cos(π/2) in floats),
so that a DH twist of 0, ±π/2 or π makes X_i a signed permutation whose
products cost nothing — and runs the same RNEA, CRBA, Coriolis matrix
(½ ∂C/∂q̇ by dual numbers), LDLᵀ and regressor as every other scalar kind.
Formulations that change the work but not the result (`Options`) are tried
by the generator, which keeps the cheapest trace.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import algorithms as alg
from ..algorithms import derivatives
from ..algorithms.regressor import regressor
from ..algorithms.chain import CastChain, ScalarKind
from ..algorithms.chain import Options as ChainOptions
from ..algorithms.forward_dynamics import SingularMassMatrix, ldlt_solve  # noqa: F401
from ..algorithms.trace import Graph

SNAP = 1e-15       # |x| below SNAP·scale is rounding of an exact zero (e.g. cos(π/2) in floats)


@dataclass(frozen=True)
class Options:
    """Choices of formulation; the generator traces several and keeps the cheapest."""
    u_matrix: bool = True          # U = [ω̇]× + [ω]×² once per link instead of cross products
    rotations: str = "factored"    # "factored": Rz(q) then X; "combined": R = X Rz(q) formed once
    factor: bool = True            # Graph(factor=...)
    assoc: bool = True             # Graph(assoc=...)
    mass_matrix: str = "crba"      # "crba" or "rnea" (n unit-acceleration passes)

    def chain_options(self) -> ChainOptions:
        return ChainOptions(rotations=self.rotations, u_matrix=self.u_matrix)


def _snap(a, scale: float | None = None, unit: bool = False) -> list:
    a = np.array(a, dtype=float)
    s = float(np.abs(a).max()) if scale is None else scale
    if s == 0.0:
        return a.tolist()
    a[np.abs(a) < SNAP * max(s, 1.0 if unit else s)] = 0.0
    if unit:
        for v in (1.0, -1.0):
            a[np.abs(a - v) < SNAP] = v
    return a.tolist()


def traced_chain(chain: CastChain, graph: Graph, options: Options = Options()) -> CastChain:
    """The float chain `chain` with snapped constants and the tracer's sin, cos and sign."""
    kind = ScalarKind("trace", float, lambda i, x: (graph.sin(x), graph.cos(x)), graph.sign)
    n = chain.n
    length = max(1.0, float(np.abs(np.array(chain.Xp, dtype=float)).max()) if n else 1.0)
    I = []
    for i in range(n):
        Io = np.array(_snap(chain.I[i]))
        I.append(((Io + Io.T) / 2).tolist())
    return chain.replace(kind=kind, options=options.chain_options(),
                         XR=[_snap(chain.XR[i], 1.0, unit=True) for i in range(n)],
                         Xp=[_snap(chain.Xp[i], length) for i in range(n)],
                         mass=[float(m) for m in chain.mass], h=[_snap(chain.h[i]) for i in range(n)],
                         I=I, armature=[float(x) for x in chain.armature],
                         viscous=[float(x) for x in chain.viscous],
                         coulomb=[float(x) for x in chain.coulomb],
                         gravity=_snap(chain.gravity), half=0.5)


def trace(chain: CastChain, graph: Graph, name: str, options: Options = Options()) -> list:
    """The flat outputs of function `name` (vectors, or matrices row-major) as traced values."""
    tc = traced_chain(chain, graph, options)
    n = tc.n
    inputs = lambda s: [graph.input(f"{s}{i}") for i in range(n)]  # noqa: E731
    q = inputs("q")
    if name == "inverse_dynamics":
        return alg.inverse_dynamics(tc, q, inputs("qd"), inputs("qdd"))
    if name == "mass_matrix":
        if options.mass_matrix == "rnea":
            z = [0.0] * n
            cols = [alg.rnea(tc, q, z, [1.0 if j == k else 0.0 for j in range(n)], gravity=False)
                    for k in range(n)]
            return [cols[max(i, j)][min(i, j)] for i in range(n) for j in range(n)]
        return [x for row in alg.crba(tc, q) for x in row]
    if name == "coriolis_matrix":
        return [x for row in alg.coriolis_matrix(tc, q, inputs("qd")) for x in row]
    if name == "coriolis":
        return alg.coriolis(tc, q, inputs("qd"))
    if name == "gravity":
        return alg.gravity(tc, q)
    if name == "friction":
        return alg.friction(tc, inputs("qd"))
    if name == "forward_dynamics":
        return alg.forward_dynamics(tc, q, inputs("qd"), inputs("tau"))
    if name == "inverse_dynamics_derivatives":
        blocks = derivatives.inverse_dynamics_derivatives(tc, q, inputs("qd"), inputs("qdd"))
        return [x for block in blocks for row in block for x in row]
    if name == "forward_dynamics_derivatives":
        blocks = derivatives.forward_dynamics_derivatives(tc, q, inputs("qd"), inputs("tau"))
        return [x for block in blocks for row in block for x in row]
    if name == "regressor":
        return [x for row in regressor(tc, q, inputs("qd"), inputs("qdd")) for x in row]
    raise KeyError(name)


__all__ = ["Options", "traced_chain", "trace", "ldlt_solve", "SingularMassMatrix"]
