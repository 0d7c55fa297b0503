"""Deciding right or wrong exactly, and saying why an entry is wrong.

Both sides become exact trigonometric polynomials (derive/trigpoly.py) in the robot's
angles: the form is canonical, so given − expected is zero exactly when the two are
equal (floating-point coefficients: to relative 1e-9 of the largest coefficient).
A diagnosis is a transformation that turns the given entry into the expected one:

    sign                  given = −expected
    potential_energy_sign the same for gravity (P = −Σ m gᵀh, the book's erratum)
    factor                given = k · expected
    position_for_velocity a joint variable q_j where q̇_j belongs (d3 for ḋ3)
    swapped_indices       indices of the joints exchanged in the names, or the value of
                          the entry with permuted indices (N21 for N12), or transposed
    missing_parts         τ_i without some of D_ij q̈_j, C_i, G_i, b_i
    terms                 named missing, extra and wrongly weighted terms
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction

import sympy as sp

from ..derive.export import expr_text
from ..derive.kinematics import context_for
from ..derive.trigpoly import TrigPoly

REL_TOL = 1e-9          # floats: relative to the largest coefficient of either side
MAX_LISTED_TERMS = 8    # more differing terms than this: no term-by-term diagnosis
_INDEXED = re.compile(r"(.*?[^\d_])(\d+)(_d|_dd)?")


@dataclass
class Hint:
    kind: str
    args: dict = field(default_factory=dict)


class Algebra:
    """Exact comparison in one robot's angles."""

    def __init__(self, robot):
        self.robot = robot
        self.ctx = context_for(robot)
        self.group = robot.inertial_symbols

    def poly(self, e) -> TrigPoly | None:
        """The trig polynomial of e, or None when e is not one (then SymPy decides)."""
        try:
            return self.ctx.poly(e)
        except (ValueError, TypeError):
            return None

    def zero(self, p: TrigPoly, *refs: TrigPoly) -> bool:
        if p.is_zero():
            return True
        if all(not isinstance(c, float) for c in p.terms.values()):
            return False
        scale = max((abs(float(c)) for r in refs for c in r.terms.values()), default=1.0)
        return all(abs(float(c)) <= REL_TOL * scale for c in p.terms.values())

    def equal(self, a, b) -> bool:
        pa, pb = self.poly(a), self.poly(b)
        if pa is None or pb is None:
            return _sympy_zero(sp.sympify(a) - sp.sympify(b))
        return self.zero(pa - pb, pa, pb)

    def text(self, p: TrigPoly) -> str:
        return expr_text(p.to_sympy(self.group))

    def readable(self, p: TrigPoly) -> str:
        """A few terms in power form where SymPy finds it (Iyy1/2 − Iyy1/2 cos 2θ1 -> Iyy1 s²θ1)."""
        e = p.to_sympy(self.group)
        if len(sp.Add.make_args(e)) <= 6:
            e = sp.factor_terms(sp.trigsimp(e))
        return expr_text(e)


def _sympy_zero(e) -> bool:
    return sp.simplify(e) == 0


# -- diagnoses of one expression --------------------------------------------------------
def diagnose(alg: Algebra, quantity: str, given, expected, others=(), tau_parts=()) -> Hint | None:
    """Why `given` is not `expected` (they differ), or None when no diagnosis fits.

    others: (key, expected value) of the same quantity with permuted indices;
    tau_parts: (name, value) of τ_i's parts, for τ entries.
    """
    g, e = alg.poly(given), alg.poly(expected)
    if g is None or e is None:
        return None
    if not e.is_zero() and alg.zero(g + e, g, e):
        gravity = quantity == "G"
        return Hint("potential_energy_sign" if gravity else "sign")
    factor = _factor(alg, g, e)
    if factor is not None:
        return Hint("factor", {"factor": factor})
    for pos, vel in _velocity_slips(alg, g, e):
        return Hint("position_for_velocity", {"position": pos, "velocity": vel})
    for key, value in others:
        if alg.equal(given, value):
            return Hint("swapped_indices", {"entry": key})
    swap = _index_swap(alg, given, e)
    if swap:
        return Hint("swapped_indices", {"indices": swap})
    if tau_parts:
        hint = _tau_parts(alg, g, e, tau_parts)
        if hint:
            return hint
    return _terms(alg, g, e)


def _factor(alg, g: TrigPoly, e: TrigPoly):
    if e.is_zero() or g.is_zero():
        return None
    key = max(e.terms, key=lambda k: abs(float(e.terms[k])))
    if key not in g.terms:
        return None
    cg, ce = g.terms[key], e.terms[key]
    k = (Fraction(cg) / Fraction(ce) if not isinstance(cg, float) and not isinstance(ce, float)
         else float(cg) / float(ce))
    if k in (1, -1) or not alg.zero(g - e * k, g, e):
        return None
    return _number_text(k)


def _number_text(k) -> str:
    if isinstance(k, Fraction):
        return str(k.numerator) if k.denominator == 1 else f"{k.numerator}/{k.denominator}"
    return f"{k:.6g}"


def _velocity_slips(alg, g: TrigPoly, e: TrigPoly):
    """(q_j, q̇_j) such that writing q̇_j for one q_j in each term of too low velocity
    degree turns the given into the expected."""
    robot, ctx = alg.robot, alg.ctx
    vel_gens = {ctx.gen(v) for v in robot.qd}
    degree = lambda mono: sum(p for k, p in mono if k in vel_gens)  # noqa: E731
    target = max((degree(m) for (_, _, m) in e.terms), default=0)
    if target == 0:
        return
    for q, qd in zip(robot.q, robot.qd):
        qi = ctx.gen_index.get(q)
        if qi is None:
            continue
        vi = ctx.gen(qd)
        changed, out = False, TrigPoly(ctx)
        for (f, s, m), c in g.terms.items():
            powers = dict(m)
            if degree(m) < target and powers.get(qi, 0) > 0:
                powers[qi] -= 1
                powers[vi] = powers.get(vi, 0) + 1
                m = tuple(sorted((k, p) for k, p in powers.items() if p))
                changed = True
            out._add_in_place(TrigPoly(ctx, {(f, s, m): c}))
        if changed and alg.zero(out - e, out, e):
            yield q.name, qd.name


def _index_swap(alg, given, e: TrigPoly):
    """'1 and 2' when exchanging the joint numbers 1 and 2 in every name gives the expected."""
    symbols = sorted(sp.sympify(given).free_symbols, key=lambda s: s.name)
    numbers = sorted({int(m.group(2)) for s in symbols if (m := _INDEXED.fullmatch(s.name))})
    for x in numbers:
        for y in range(1, alg.robot.n + 1):
            if y == x or (y in numbers and y < x):
                continue
            table = {}
            for s in symbols:
                m = _INDEXED.fullmatch(s.name)
                if m and int(m.group(2)) in (x, y):
                    other = y if int(m.group(2)) == x else x
                    table[s] = alg.robot.symbol(f"{m.group(1)}{other}{m.group(3) or ''}")
            swapped = alg.poly(sp.sympify(given).xreplace(table))
            if swapped is not None and alg.zero(swapped - e, swapped, e):
                return f"{x} and {y}"
    return None


def _tau_parts(alg, g: TrigPoly, e: TrigPoly, parts) -> Hint | None:
    d = g - e
    polys = [(name, alg.poly(value)) for name, value in parts]
    polys = [(name, p) for name, p in polys if p is not None and not p.is_zero()]
    for name, p in polys:                      # one part with the wrong sign
        if alg.zero(d + p * 2, g, e):
            kind = "potential_energy_sign" if name.startswith("G") else "part_sign"
            return Hint(kind, {"part": name})
    if len(polys) <= 10:
        for mask in range(1, 2 ** len(polys)):
            chosen = [polys[k] for k in range(len(polys)) if mask >> k & 1]
            total = TrigPoly(alg.ctx)
            for _, p in chosen:
                total._add_in_place(p)
            if alg.zero(d + total, g, e):
                return Hint("missing_parts", {"parts": ", ".join(n for n, _ in chosen)})
    return None


def _terms(alg, g: TrigPoly, e: TrigPoly) -> Hint | None:
    d = g - e
    if len(d.terms) > MAX_LISTED_TERMS:
        return None
    if g.terms and e.terms and not set(g.terms) & set(e.terms):
        return None              # nothing in common: a list of every term would say nothing
    missing, extra, weighted = TrigPoly(alg.ctx), TrigPoly(alg.ctx), []
    for key, c in d.terms.items():
        if key in e.terms and key not in g.terms:
            missing.terms[key] = e.terms[key]
        elif key not in e.terms:
            extra.terms[key] = c
        else:
            weighted.append((TrigPoly(alg.ctx, {key: e.terms[key]}),
                             TrigPoly(alg.ctx, {key: g.terms[key]})))
    args = {}
    if not missing.is_zero():
        args["missing"] = alg.readable(missing)
    if not extra.is_zero():
        args["extra"] = alg.readable(extra)
    if weighted:
        args["weighted"] = [(alg.text(ex), alg.text(gi)) for ex, gi in weighted]
    return Hint("terms", args) if args else None
