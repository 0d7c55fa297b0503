"""The recursive Newton-Euler derivation (Luh, Walker & Paul 1980), exact, step by step.

The recursion is `robodyn.algorithms.rnea` itself, run on exact
trigonometric polynomials (trigpoly.py): the chain's constants cast to
polynomials, the joint velocities and accelerations generators of them. It
works in the joint frames J_i (z the axis of joint i; in the modified
convention J_i is the link frame {i} itself), with the forces about the
frame origins (see algorithms/rnea.py for the equations):

    outward  ω_i, ω̇_i, a_i;  F_i = m_i a_i + U_i h_i,  M_i = I_i ω̇_i + ω_i × I_i ω_i + h_i × a_i
    inward   f_i = F_i + R f_{i+1},  n_i = M_i + R n_{i+1} + p × R f_{i+1},  τ_i = n_i·z or f_i·z

and records each link's quantities as the derivation's steps. τ is linear in
q̈ and quadratic in q̇, so D, C and G are read off τ exactly: D_ij = ∂τ_i/∂q̈_j,
G = τ(q̇ = 0, q̈ = 0), C = τ(q̈ = 0) − G; and the Coriolis matrix is
N = ½ ∂C/∂q̇ (the Christoffel matrix, see algorithms/coriolis.py), by exact
differentiation of C.
"""
from __future__ import annotations

from fractions import Fraction

import sympy as sp

from ..algorithms.chain import Chain
from ..algorithms.rnea import rnea
from ..algorithms.vec3 import cross, vadd, vsub
from ..robot.frames import link_transform
from ..robot.model import REVOLUTE, Robot
from .kinematics import context_for, trigpoly_kind
from .model import DynamicModel, finish, sympy_forms
from .steps import Derivation, Lazy
from .trigpoly import Context, TrigPoly, matrix, to_sympy_matrix

HALF = Fraction(1, 2)


def _poly(ctx, x) -> TrigPoly:
    return x if isinstance(x, TrigPoly) else ctx.poly(x)


def newton_euler(robot: Robot, progress=None) -> DynamicModel:
    n, q, qd, qdd = robot.n, robot.q, robot.qd, robot.qdd
    group = robot.inertial_symbols
    rec = Derivation(robot, "newton-euler")
    tick = progress or (lambda *_: None)
    ctx = context_for(robot)

    def later(v):
        """Record a vector now, convert it to SymPy when a report reads it."""
        return Lazy(lambda: to_sympy_matrix([[_poly(ctx, x)] for x in v], group))

    with rec.timed("kinematics"):
        for i, joint in enumerate(robot.joints):
            rec.add("link_transform", i + 1,
                    Lazy(lambda j=joint, qi=q[i]: to_sympy_matrix(
                        matrix(ctx, link_transform(j, qi, robot.convention)), group)))
        chain = Chain.from_robot(robot).cast(trigpoly_kind(robot, ctx))
    tick("kinematics")

    # the recursion, outward then inward, with symbolic velocities and accelerations
    with rec.timed("recursion"):
        data: dict = {}
        # a revolute joint's variable enters only through the chain's sin and cos of it
        qs = [0 if j.type == REVOLUTE else ctx.poly(v) for v, j in zip(q, robot.joints)]
        tau = rnea(chain, qs, [ctx.poly(v) for v in qd], [ctx.poly(a) for a in qdd], data=data)
        tau = [_poly(ctx, t) for t in tau]
    # the book's (and Craig's) forms of the link quantities, for the report: the acceleration
    # of the centre of mass c_i and the moment about it, N_i = M_i − c_i × F_i
    for i in range(n):
        w, wd, a = data["angular_velocity"][i], data["angular_acceleration"][i], \
            data["linear_acceleration"][i]
        c = [chain.constant(x) for x in chain.exact.com[i]]
        F, M = data["inertial_force"][i], data["inertial_moment"][i]
        for kind, value in (("angular_velocity", w), ("angular_acceleration", wd),
                            ("linear_acceleration", a),
                            ("com_acceleration", vadd(a, cross(wd, c), cross(w, cross(w, c)))),
                            ("inertial_force", F), ("inertial_moment", vsub(M, cross(c, F)))):
            rec.add(kind, i + 1, later(value))
    for i in reversed(range(n)):                       # inward: from the tip to the base
        rec.add("force", i + 1, later(data["force"][i]))
        rec.add("moment", i + 1, later(data["moment"][i]))
    tick("recursion")

    # D, C, G read off τ: q̈ terms, q̇-only terms, the rest (SymPy forms made on first use)
    with rec.timed("mass matrix"):
        D, C, G = split_dynamics(ctx, tau, qd, qdd)
    with rec.timed("coriolis matrix"):
        N = [[C[j].diff(qd[k]) * HALF for k in range(n)] for j in range(n)]
    forms = sympy_forms(D, C, N, G, group)
    for kind, key in (("mass_matrix", "D"), ("coriolis_vector", "C"),
                      ("coriolis_matrix", "N"), ("gravity", "G")):
        rec.add(kind, (), forms[key])
    model = finish(robot, "newton-euler", rec, forms)
    tick("done")
    return model


# -- reading D, C, G off the torques ------------------------------------------------

def split_dynamics(ctx: Context, tau, qd, qdd):
    """(D, C, G) of τ_i = Σ_j D_ij q̈_j + C_i + G_i, τ linear in q̈, q̈ and q̇ not mixed.

    One pass over the terms: a term holding q̈_j goes (without q̈_j) to D_ij,
    one holding only velocities to C_i, the rest to G_i.
    """
    n = len(tau)
    acc = {ctx.gen_index[s]: j for j, s in enumerate(qdd) if s in ctx.gen_index}
    vel = {ctx.gen_index[s] for s in qd if s in ctx.gen_index}
    D = [[TrigPoly(ctx) for _ in range(n)] for _ in range(n)]
    C = [TrigPoly(ctx) for _ in range(n)]
    G = [TrigPoly(ctx) for _ in range(n)]
    for i, t in enumerate(tau):
        for (freq, kind, mono), c in t.terms.items():
            hits = [(k, e) for k, e in mono if k in acc]
            if hits:
                if len(hits) > 1 or hits[0][1] != 1 or any(g in vel for g, _ in mono):
                    raise ValueError(f"τ_{i + 1} is not linear in the accelerations")
                k = hits[0][0]
                rest = tuple((g, x) for g, x in mono if g != k)
                D[i][acc[k]].terms[(freq, kind, rest)] = c
            elif any(g in vel for g, _ in mono):
                C[i].terms[(freq, kind, mono)] = c
            else:
                G[i].terms[(freq, kind, mono)] = c
    return D, C, G


__all__ = ["newton_euler", "split_dynamics"]
