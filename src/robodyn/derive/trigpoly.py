"""A small exact algebra for robot kinematics: trigonometric polynomials.

Every entry of a DH chain, a link Jacobian or a mass matrix is a finite sum

    Σ  c · m(x) · cos(k·θ)   or   c · m(x) · sin(k·θ)

with θ the angles (revolute joint variables, symbolic DH angles), k an integer
frequency vector, m a monomial in the other symbols x (lengths, masses,
prismatic joint variables, velocities) and c a plain Python number
(int, Fraction or float). Keeping that form throughout

- multiplies by the product-to-sum identities, with no search and no SymPy
  expansion (SymPy's own arithmetic is 10-100x slower here);
- is canonical, so cancellation is exact and zero is decided exactly;
- gives the compact forms by itself (c1 c2 − s1 s2 is cos(θ1 + θ2)).

Terms are stored in a dict {(k, kind, monomial): c}; kind 0 is cos, 1 is sin;
a monomial is a sorted tuple of (generator index, exponent).
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction
from typing import Iterable

import sympy as sp

CHOP = 1e-13   # relative size below which float terms are round-off of exact cancellations
_budget: list = [None, 0]   # [most terms all products together may make (None: no limit), made so far]


class ExpressionTooLarge(Exception):
    """Expansion went past the term budget: use the recursive form instead."""


class term_budget:
    """with term_budget(1_500_000): ... raises ExpressionTooLarge once the products of the
    block have made more terms than that in all (a deterministic measure of work)."""

    def __init__(self, limit: int | None):
        self.limit = limit

    def __enter__(self):
        self.saved, _budget[:] = list(_budget), [self.limit, 0]

    def __exit__(self, *exc):
        _budget[:] = self.saved
        return False


class Context:
    """The angles and the generator symbols shared by the polynomials of one derivation."""

    def __init__(self, angles: Iterable[sp.Symbol], floats: bool = False,
                 variables: Iterable[sp.Symbol] | None = None):
        # floats: the robot has floating-point numbers, so exact rationals buy nothing and
        # Fraction-float arithmetic is slow; every coefficient is then a Python float
        self.floats = floats
        self.angles = tuple(angles)
        # the angles that are joint variables (differentiated); the others are constant
        # DH angles, which may also sit inside a phase as be/2 (then not a frequency)
        self.variables = set(self.angles if variables is None else variables)
        self.angle_index = {a: i for i, a in enumerate(self.angles)}
        self.gens: list[sp.Expr] = []
        self.gen_index: dict[sp.Expr, int] = {}
        self.zero_key = (0,) * len(self.angles)

    def gen(self, atom: sp.Expr) -> int:
        i = self.gen_index.get(atom)
        if i is None:
            i = self.gen_index[atom] = len(self.gens)
            self.gens.append(atom)
        return i

    # -- conversion ----------------------------------------------------------
    def poly(self, e) -> "TrigPoly":
        """SymPy expression -> TrigPoly (the expression must be a trig polynomial)."""
        e = sp.expand(sp.sympify(e))
        out = TrigPoly(self)
        for term in sp.Add.make_args(e):
            out._add_in_place(self._term(term))
        return out

    def _term(self, term: sp.Expr) -> "TrigPoly":
        number, rest = term.as_coeff_Mul()
        number = _number(number)
        if self.floats:
            number = float(number)
        result = TrigPoly(self, {(self.zero_key, 0, ()): number})
        mono: dict[int, int] = {}
        for f in sp.Mul.make_args(rest):
            if f is sp.S.One:                 # a plain number: no generator
                continue
            base, power = f.as_base_exp()
            if isinstance(base, (sp.sin, sp.cos)) and power.is_Integer and power > 0:
                factor = self._trig(base)
                if factor is not None:
                    for _ in range(int(power)):
                        result = result * factor
                    continue
            if isinstance(base, (sp.sin, sp.cos)) and base.free_symbols & self.variables:
                # would be treated as a constant and differentiated wrongly: refuse
                raise ValueError(f"cannot represent {f} exactly (a joint variable with a "
                                 "non-integer coefficient inside sin/cos)")
            if power.is_Integer:
                k = self.gen(base)
                mono[k] = mono.get(k, 0) + int(power)
            else:
                k = self.gen(f)
                mono[k] = mono.get(k, 0) + 1
        if mono:
            m = tuple(sorted((k, p) for k, p in mono.items() if p))
            result = TrigPoly(self, {(f, kind, _mono_mul(mm, m)): c
                                     for (f, kind, mm), c in result.terms.items()})
        return result

    def _trig(self, f) -> "TrigPoly | None":
        """sin/cos(k·θ + c0) as a TrigPoly, or None when the argument is not of that form."""
        key = [0] * len(self.angles)
        rest = []
        for t in sp.Add.make_args(sp.expand(f.args[0])):
            coeff, sym = t.as_coeff_Mul()
            if sym in self.angle_index and coeff.is_Integer:
                key[self.angle_index[sym]] += int(coeff)
            elif t.free_symbols & self.variables:
                return None
            else:
                rest.append(t)              # a constant phase, e.g. be/2 of an offset
        c0 = sp.Add(*rest)
        key, sign = _normalise(tuple(key))
        if not any(key):                       # an angle-free constant such as cos(pi/7)
            return TrigPoly(self, {(self.zero_key, 0, ((self.gen(f), 1),)): 1})
        # cos(kθ + c0) = cos c0 cos kθ − sin c0 sin kθ,  sin(kθ + c0) = sin c0 cos kθ + cos c0 sin kθ
        cc, sc = self.poly(sp.cos(c0)), self.poly(sp.sin(c0))
        if isinstance(f, sp.cos):
            a, b = cc, sc * (-sign)
        else:
            a, b = sc, cc * sign
        return a * TrigPoly(self, {(key, 0, ()): 1}) + b * TrigPoly(self, {(key, 1, ()): 1})

    def atom_of(self, k: int) -> sp.Expr:
        return self.gens[k]


def _number(x):
    if isinstance(x, sp.Integer):
        return int(x)
    if isinstance(x, sp.Rational):
        return Fraction(int(x.p), int(x.q))
    if isinstance(x, sp.Float):
        return float(x)
    raise TypeError(f"not a plain number: {x!r}")


def _normalise(key: tuple[int, ...]) -> tuple[tuple[int, ...], int]:
    for k in key:
        if k:
            return (key, 1) if k > 0 else (tuple(-x for x in key), -1)
    return key, 1


def _mono_mul(a: tuple, b: tuple) -> tuple:
    if not a:
        return b
    if not b:
        return a
    d = dict(a)
    for k, p in b:
        d[k] = d.get(k, 0) + p
    return tuple(sorted((k, p) for k, p in d.items() if p))


_OPERANDS = (int, float, Fraction, sp.Basic)      # and TrigPoly, added below


class TrigPoly:
    __slots__ = ("ctx", "terms")
    __array_ufunc__ = None

    def __init__(self, ctx: Context, terms: dict | None = None):
        self.ctx = ctx
        self.terms = terms if terms is not None else {}

    # -- arithmetic ------------------------------------------------------------
    def _add_in_place(self, other: "TrigPoly", scale=1):
        t = self.terms
        for key, c in other.terms.items():
            v = t.get(key, 0) + scale * c
            if v == 0:
                t.pop(key, None)
            else:
                t[key] = v
        return self

    def __add__(self, other):
        if not isinstance(other, _OPERANDS):
            return NotImplemented          # a Dual or LinearForm of polynomials does the work
        if not isinstance(other, TrigPoly):
            other = self.ctx.poly(other)
        return TrigPoly(self.ctx, dict(self.terms))._add_in_place(other)

    __radd__ = __add__

    def __sub__(self, other):
        if not isinstance(other, _OPERANDS):
            return NotImplemented
        if not isinstance(other, TrigPoly):
            other = self.ctx.poly(other)
        return TrigPoly(self.ctx, dict(self.terms))._add_in_place(other, -1)

    def __rsub__(self, other):
        if not isinstance(other, _OPERANDS):
            return NotImplemented
        return (-self) + other

    def __neg__(self):
        return TrigPoly(self.ctx, {k: -c for k, c in self.terms.items()})

    def __mul__(self, other):
        if not isinstance(other, _OPERANDS):
            return NotImplemented
        if isinstance(other, Fraction) and self.ctx.floats:
            other = float(other)
        if isinstance(other, (int, float, Fraction)):
            if other == 0:
                return TrigPoly(self.ctx)
            return TrigPoly(self.ctx, {k: c * other for k, c in self.terms.items()})
        if not isinstance(other, TrigPoly):
            other = self.ctx.poly(other)
        out: dict = defaultdict(int)
        half = 0.5 if self.ctx.floats else Fraction(1, 2)
        for (f1, s1, m1), c1 in self.terms.items():
            for (f2, s2, m2), c2 in other.terms.items():
                m = _mono_mul(m1, m2)
                c = c1 * c2
                if not any(f1) or not any(f2):
                    # one factor is constant: no product-to-sum needed
                    f, s = (f2, s2) if not any(f1) else (f1, s1)
                    out[(f, s, m)] += c
                    continue
                c = c * half
                fp, sp_ = _normalise(tuple(a + b for a, b in zip(f1, f2)))
                fm, sm = _normalise(tuple(a - b for a, b in zip(f1, f2)))
                if s1 == 0 and s2 == 0:      # cos A cos B = ½[cos(A+B) + cos(A−B)]
                    out[(fp, 0, m)] += c
                    out[(fm, 0, m)] += c
                elif s1 == 1 and s2 == 1:    # sin A sin B = ½[cos(A−B) − cos(A+B)]
                    out[(fm, 0, m)] += c
                    out[(fp, 0, m)] -= c
                else:                        # sin A cos B = ½[sin(A+B) + sin(A−B)]
                    sign_minus = 1 if s1 == 1 else -1   # cos A sin B = ½[sin(A+B) − sin(A−B)]
                    if any(fp):
                        out[(fp, 1, m)] += c * sp_
                    if any(fm):
                        out[(fm, 1, m)] += c * sm * sign_minus
        if _budget[0] is not None:
            _budget[1] += len(out)
            if _budget[1] > _budget[0]:
                raise ExpressionTooLarge(f"more than {_budget[0]} terms made")
        result = TrigPoly(self.ctx, {k: v for k, v in out.items() if v != 0})
        return result.chopped()

    __rmul__ = __mul__

    def chopped(self) -> "TrigPoly":
        floats = [abs(c) for c in self.terms.values() if isinstance(c, float)]
        if not floats:
            return self
        floor = CHOP * max(abs(float(c)) for c in self.terms.values())
        return TrigPoly(self.ctx, {k: c for k, c in self.terms.items()
                                   if not isinstance(c, float) or abs(c) > floor})

    def diff(self, sym: sp.Symbol) -> "TrigPoly":
        """∂/∂sym: an angle (frequency rule) or a generator (power rule)."""
        out: dict = defaultdict(int)
        ai = self.ctx.angle_index.get(sym)
        if ai is not None:
            for (f, s, m), c in self.terms.items():
                k = f[ai]
                if k:
                    # d cos(kθ)/dθ_i = −k_i sin(kθ),  d sin(kθ)/dθ_i = k_i cos(kθ)
                    out[(f, 1 - s, m)] += -k * c if s == 0 else k * c
        else:
            gi = self.ctx.gen_index.get(sym)
            if gi is None:
                return TrigPoly(self.ctx)
            for (f, s, m), c in self.terms.items():
                d = dict(m)
                p = d.get(gi, 0)
                if p:
                    d[gi] = p - 1
                    out[(f, s, tuple(sorted((k, e) for k, e in d.items() if e)))] += p * c
        return TrigPoly(self.ctx, {k: v for k, v in out.items() if v != 0})

    def is_zero(self) -> bool:
        return not self.terms

    # -- back to SymPy ---------------------------------------------------------
    def to_sympy(self, group: Iterable[sp.Symbol] = ()) -> sp.Expr:
        """Σ over monomials of `group` symbols of  monomial × (Fourier sum of the rest)."""
        ctx = self.ctx
        group_idx = {ctx.gen_index[g] for g in group if g in ctx.gen_index}
        # the terms are distinct by construction, so nothing is left for SymPy to combine:
        # for float models (tens of thousands of terms) skip its canonicalisation
        fast = ctx.floats and len(self.terms) > 50
        add = (lambda xs: sp.Add(*xs, evaluate=False)) if fast else (lambda xs: sp.Add(*xs))
        buckets: dict = defaultdict(lambda: defaultdict(list))
        for (f, s, m), c in self.terms.items():
            gm = tuple((k, p) for k, p in m if k in group_idx)
            rest = tuple((k, p) for k, p in m if k not in group_idx)
            buckets[gm][(f, s)].append(_to_sympy_number(c) * _mono_expr(ctx, rest))
        total = []
        for gm in sorted(buckets, key=lambda g: [ctx.gens[k].sort_key() for k, _ in g]):
            inner = []
            for (f, s) in sorted(buckets[gm], key=lambda fs: (sum(map(abs, fs[0])),
                                                              tuple(-x for x in fs[0]), fs[1])):
                inner.append(_tidy(add(buckets[gm][(f, s)])) * _trig_expr(ctx, f, s))
            total.append(_mono_expr(ctx, gm) * _tidy(add(inner)))
        return add(total)


    def count(self) -> int:
        return len(self.terms)

    def to_text(self, group: Iterable[sp.Symbol] = ()) -> str:
        """The same grouping as to_sympy, written straight to a string `sympify` reads.

        For large models: no SymPy objects are built. Floats keep all 17 digits.
        """
        ctx = self.ctx
        if not self.terms:
            return "0"
        group_idx = {ctx.gen_index[g] for g in group if g in ctx.gen_index}
        names = _gen_names(ctx)
        buckets: dict = defaultdict(lambda: defaultdict(list))
        for (f, s, m), c in self.terms.items():
            gm = tuple((k, p) for k, p in m if k in group_idx)
            rest = tuple((k, p) for k, p in m if k not in group_idx)
            buckets[gm][(f, s)].append(_term_text(c, _mono_text(names, rest)))
        parts = []
        for gm in sorted(buckets, key=lambda g: [names[k] for k, _ in g]):
            inner = []
            for (f, s), coeffs in sorted(buckets[gm].items()):
                trig = _trig_text(ctx, f, s)
                coeff = _join(coeffs)
                if trig is None:
                    inner.append(coeff)
                elif len(coeffs) == 1 and not coeff.startswith("-") and "+" not in coeff:
                    inner.append(f"{coeff}*{trig}" if coeff != "1" else trig)
                else:
                    inner.append(f"({coeff})*{trig}")
            body = _join(inner)
            mono = _mono_text(names, gm)
            parts.append(body if mono == "1" else f"{mono}*({body})")
        return _join(parts)


_OPERANDS = _OPERANDS + (TrigPoly,)


def _gen_names(ctx: Context) -> list[str]:
    out = []
    for g in ctx.gens:
        t = sp.sstr(g)
        out.append(t if isinstance(g, sp.Symbol) else f"({t})")
    return out


def _mono_text(names, m) -> str:
    if not m:
        return "1"
    return "*".join(names[k] if p == 1 else f"{names[k]}**{p}" if p > 0 else f"{names[k]}**({p})"
                    for k, p in m)


def _term_text(c, mono: str) -> str:
    if isinstance(c, Fraction):
        num = f"{c.numerator}/{c.denominator}" if c.denominator != 1 else str(c.numerator)
    else:
        num = repr(c) if isinstance(c, float) else str(c)
    if mono == "1":
        return num
    if num == "1":
        return mono
    if num == "-1":
        return "-" + mono
    return f"{num}*{mono}"


def _join(items: list[str]) -> str:
    text = " + ".join(items)
    return text.replace("+ -", "- ")


def _trig_text(ctx: Context, f: tuple, s: int) -> str | None:
    if not any(f):
        return None
    arg = _join([sp.sstr(a) if k == 1 else f"-{sp.sstr(a)}" if k == -1 else f"{k}*{sp.sstr(a)}"
                 for k, a in zip(f, ctx.angles) if k])
    return f"{'sin' if s else 'cos'}({arg})"


def _tidy(e: sp.Expr, limit: int = 16) -> sp.Expr:
    """Pull common factors out of a sum: worth it for symbols, not for float sums.

    (factor_terms was 80% of the conversion time of a numeric 6-joint model.)
    """
    terms = sp.Add.make_args(e)
    if len(terms) < 2 or len(terms) > limit or e.has(sp.Float):
        return e
    if not any(t.free_symbols for t in terms):
        return e
    return sp.factor_terms(e, clear=False)


def _to_sympy_number(c):
    if isinstance(c, Fraction):
        return sp.Rational(c.numerator, c.denominator)
    if isinstance(c, float):
        return sp.Float(c)
    return sp.Integer(c)


def _mono_expr(ctx: Context, m: tuple) -> sp.Expr:
    return sp.Mul(*[ctx.gens[k] ** p for k, p in m])


def _trig_expr(ctx: Context, f: tuple, s: int) -> sp.Expr:
    if not any(f):
        return sp.S.One
    ang = sp.Add(*[k * a for k, a in zip(f, ctx.angles)])
    return sp.sin(ang) if s else sp.cos(ang)


# -- matrices as nested lists ----------------------------------------------------
def matrix(ctx: Context, m: sp.Matrix) -> list[list[TrigPoly]]:
    return [[ctx.poly(m[i, j]) for j in range(m.shape[1])] for i in range(m.shape[0])]


def matmul(a, b):
    ctx = a[0][0].ctx
    n, k, p = len(a), len(b), len(b[0])
    out = []
    for i in range(n):
        row = []
        for j in range(p):
            acc = TrigPoly(ctx)
            for r in range(k):
                if a[i][r].terms and b[r][j].terms:
                    acc._add_in_place(a[i][r] * b[r][j])
            row.append(acc)
        out.append(row)
    return out


def transpose(a):
    return [list(col) for col in zip(*a)]


def to_sympy_matrix(a, group=()) -> sp.ImmutableMatrix:
    return sp.ImmutableMatrix([[x.to_sympy(group) for x in row] for row in a])
