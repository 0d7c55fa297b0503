"""The textbook's form of a trigonometric polynomial, chosen from its exact Fourier form.

The engine (trigpoly.py) keeps every entry as Σ c·m(x)·cos/sin(k·θ). A person
writes the same entry with products and powers of sines and cosines of single
angles and of sums of consecutive joint angles (cθ1 cθ23, s²θ2, cθ2 sθ2),
grouped by inertial parameter, with perfect squares where they exist:

    Izz1 + Ixx2 s²θ2 + Iyy2 c²θ2 + m2 lc2² c²θ2 + m3 (L2 cθ2 + lc3 cθ23)²

How it is found, for each inertial-parameter group of an entry:

1. a basis of angles: each joint angle θ_j is replaced by a consecutive sum
   φ_j = θ_s + … + θ_j (s ≤ j; the book's θ23, θ123). The basis whose frequency
   vectors have the smallest total size is chosen (cos(2θ2 + θ3) is cos(φ2 + φ3)
   with φ3 = θ23);
2. each cos(k'·φ) becomes Re Π (cφ_j + i sφ_j)^{k'_j}, a polynomial in the
   cosines and sines of the basis angles; terms of one monomial of the other
   symbols and one parity class are brought to a common degree with
   (c² + s²)^p, which makes ½(1 − cos 2θ2) exactly s²θ2;
3. among that form and the forms reduced by s² = 1 − c² or c² = 1 − s², each
   collected or factored (perfect squares), the one with the fewest operations
   (sympy.count_ops) is kept.

Every step is an identity, so the result equals the polynomial exactly (the
tests convert it back and subtract). Large models use a cheaper rule
(`textbook_text`): the basis choice and step 2 only, written straight to text.
"""
from __future__ import annotations

import itertools
import re
from collections import defaultdict
from fractions import Fraction
from math import comb, gcd
from typing import Iterable

import numpy as np
import sympy as sp

from .trigpoly import Context, TrigPoly, _gen_names, _mono_expr, _mono_text, _to_sympy_number

# a group coefficient with more trig monomials than this is collected, not factored
FACTOR_LIMIT = 40
# relative size below which float coefficients made by the conversion are round-off
CHOP = 1e-13


# -- bases of consecutive sums ----------------------------------------------------

def _chain(ctx: Context) -> list[int]:
    """Positions (in ctx.angles) of the joint angles, in joint order."""
    return [i for i, a in enumerate(ctx.angles) if a in ctx.variables]


def _bases(r: int) -> list[tuple[int, ...]]:
    """Start indices s_j (φ_j = θ_{s_j} + … + θ_j) of the candidate bases of r joint angles."""
    if r <= 4:
        return list(itertools.product(*[range(j, -1, -1) for j in range(r)]))
    out = [()]
    for j in range(r):       # beyond 4 angles: runs only (s_j = j or s_{j-1})
        out = [b + (j,) for b in out] + [b + (b[-1],) for b in out if b]
    return out


def _inverse(starts: tuple[int, ...]) -> np.ndarray:
    """The integer matrix X with k' = k X (k the frequency in θ, k' in the basis φ)."""
    r = len(starts)
    T = np.zeros((r, r), dtype=np.int64)        # φ = T θ
    for j, s in enumerate(starts):
        T[j, s:j + 1] = 1
    # θ = T⁻¹ φ, so k·θ = (k T⁻¹)·φ; T is unit lower triangular: exact integer inverse
    return np.rint(np.linalg.inv(T.astype(float))).astype(np.int64)


_INVERSES: dict[tuple[int, ...], np.ndarray] = {}


def _ranked_bases(keys: list[tuple[int, ...]], chain: list[int]) -> list[tuple[int, ...]]:
    """Candidate bases, best first: total size of the frequencies, then the largest one."""
    r = len(chain)
    if r < 2 or not keys:
        return [tuple(range(r))]
    K = np.array([[k[i] for i in chain] for k in keys], dtype=np.int64)
    scored = []
    for n, starts in enumerate(_bases(r)):
        X = _INVERSES.get(starts)
        if X is None:
            X = _INVERSES[starts] = _inverse(starts)
        P = np.abs(K @ X)
        scored.append((int(P.sum()), int(P.max()), n, starts))
    scored.sort()
    return [s[-1] for s in scored]


def _transform(k: tuple[int, ...], chain: list[int], starts: tuple[int, ...]) -> tuple[int, ...]:
    """k in the basis of `starts` (non-chain angles unchanged)."""
    kk = list(k)
    r = len(chain)
    new = [0] * r
    for j in range(r - 1, -1, -1):
        v = k[chain[j]]
        for jj in range(j + 1, r):
            if starts[jj] <= j:
                v -= new[jj]
        new[j] = v
    for j, pos in enumerate(chain):
        kk[pos] = new[j]
    return tuple(kk)


def _atoms(ctx: Context, chain: list[int], starts: tuple[int, ...]) -> list[sp.Expr]:
    """The basis angles as SymPy expressions (θ2 + θ3 for φ = θ23)."""
    out = list(ctx.angles)
    for j, pos in enumerate(chain):
        out[pos] = sp.Add(*[ctx.angles[chain[i]] for i in range(starts[j], j + 1)])
    return out


# -- Fourier terms to polynomials in cos and sin -------------------------------------

_FACTORS: dict[tuple[int, int], list] = {}


def _factor(k: int, d: int) -> list:
    """(c + i s)^k (c² + s²)^((d − |k|)/2) as [(a, b, re, im)] for c^a s^b (k may be < 0)."""
    key = (k, d)
    if key in _FACTORS:
        return _FACTORS[key]
    n = abs(k)
    sign = 1 if k >= 0 else -1
    poly: dict[tuple[int, int], list] = defaultdict(lambda: [0, 0])
    ipow = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    for j in range(n + 1):                     # C(n, j) c^{n-j} (i sign s)^j
        re_, im = ipow[j % 4]
        coeff = comb(n, j) * (sign ** j)
        poly[(n - j, j)][0] += coeff * re_
        poly[(n - j, j)][1] += coeff * im
    for _ in range((d - n) // 2):              # times (c² + s²)
        nxt: dict = defaultdict(lambda: [0, 0])
        for (a, b), (x, y) in poly.items():
            for da, db in ((2, 0), (0, 2)):
                nxt[(a + da, b + db)][0] += x
                nxt[(a + da, b + db)][1] += y
        poly = nxt
    out = [(a, b, x, y) for (a, b), (x, y) in poly.items() if x or y]
    _FACTORS[key] = out
    return out


_TERMS: dict = {}


def _term_poly(k: tuple[int, ...], kind: int, degrees: tuple[int, ...]) -> dict:
    """cos/sin(k'·φ) as {(a1, b1, a2, b2, …): integer} homogeneous of the given degrees."""
    key = (k, kind, degrees)
    hit = _TERMS.get(key)
    if hit is not None:
        return hit
    if len(_TERMS) > 200_000:
        _TERMS.clear()
    acc = {(): (1, 0)}
    for ki, di in zip(k, degrees):
        f = _factor(ki, di)
        nxt = {}
        for mono, (x, y) in acc.items():
            for a, b, u, v in f:
                nxt[mono + (a, b)] = (x * u - y * v, x * v + y * u)
        acc = nxt
    part = 1 if kind else 0
    out = _TERMS[key] = [(m, c[part]) for m, c in acc.items() if c[part]]
    return out


def _group_polynomial(terms, homogenise: bool) -> dict:
    """{(rest monomial, trig exponents): coefficient} of one group's terms in a basis."""
    classes: dict = defaultdict(list)
    for k, kind, rest, c in terms:
        parity = tuple(abs(x) % 2 for x in k)
        classes[(rest, parity if homogenise else k)].append((k, kind, c))
    # exact rationals on a common denominator: integer sums are 10x faster than Fraction ones
    scale = 1
    for _, _, _, c in terms:
        if isinstance(c, Fraction):
            scale = scale * c.denominator // gcd(scale, c.denominator)
    floats = any(isinstance(c, float) for _, _, _, c in terms)
    out: dict = defaultdict(int)
    for (rest, _), items in classes.items():
        degrees = tuple(max(abs(k[i]) for k, _, _ in items) for i in range(len(items[0][0])))
        for k, kind, c in items:
            d = degrees if homogenise else tuple(abs(x) for x in k)
            c = c if floats else int(c * scale)
            for mono, n in _term_poly(k, kind, d):
                out[(rest, mono)] += c * n
    if floats or scale == 1:
        return {key: v for key, v in out.items() if v != 0}
    return {key: Fraction(v, scale) for key, v in out.items() if v != 0}


def _reduce(poly: dict, drop: int) -> dict:
    """Apply s² = 1 − c² (drop = 1) or c² = 1 − s² (drop = 0) until no such square is left."""
    todo = list(poly.items())
    out: dict = defaultdict(int)
    while todo:
        (rest, mono), c = todo.pop()
        for v in range(len(mono) // 2):
            e = mono[2 * v + drop]
            if e >= 2:
                base = list(mono)
                base[2 * v + drop] = e - 2
                todo.append(((rest, tuple(base)), c))
                base[2 * v + 1 - drop] += 2
                todo.append(((rest, tuple(base)), -c))
                break
        else:
            out[(rest, mono)] += c
    return {key: v for key, v in out.items() if v != 0}


def _chop(poly: dict) -> dict:
    floats = [abs(c) for c in poly.values() if isinstance(c, float)]
    if not floats:
        return poly
    floor = CHOP * max(floats)
    return {k: c for k, c in poly.items() if not isinstance(c, float) or abs(c) > floor}


# -- to SymPy ---------------------------------------------------------------------

class _Symbols:
    """Placeholder symbols c_j, s_j of the basis angles, and their trig functions."""

    def __init__(self, atoms: list[sp.Expr]):
        self.c = [sp.Dummy("c%d" % i) for i in range(len(atoms))]
        self.s = [sp.Dummy("s%d" % i) for i in range(len(atoms))]
        self.back = {}
        for a, c, s in zip(atoms, self.c, self.s):
            self.back[c], self.back[s] = sp.cos(a), sp.sin(a)

    def mono(self, exps: tuple[int, ...]) -> sp.Expr:
        out = []
        for v in range(len(exps) // 2):
            a, b = exps[2 * v], exps[2 * v + 1]
            if a:
                out.append(self.c[v] ** a)
            if b:
                out.append(self.s[v] ** b)
        return sp.Mul(*out)


def _collected(ctx: Context, poly: dict, sym: _Symbols) -> list[sp.Expr]:
    """The polynomial collected by trig monomial, and by monomial of the other symbols."""
    by_trig: dict = defaultdict(list)
    by_rest: dict = defaultdict(list)
    for (rest, mono), c in poly.items():
        by_trig[mono].append(_to_sympy_number(c) * _mono_expr(ctx, rest))
        by_rest[rest].append(_to_sympy_number(c) * sym.mono(mono))
    out = [sp.Add(*[sp.factor_terms(sp.Add(*cs)) * sym.mono(m) for m, cs in by_trig.items()])]
    if len(by_rest) > 1 or len(by_trig) > 1:
        out.append(sp.Add(*[_mono_expr(ctx, rest) * sp.factor_terms(sp.Add(*ts))
                            for rest, ts in by_rest.items()]))
    # factors every term shares, pulled out: g (l1 cθ1 + l2 cθ12)
    return out + [f for f in (sp.factor_terms(e) for e in out) if f not in out]


def _factored(ctx: Context, poly: dict, sym: _Symbols) -> list[sp.Expr]:
    """Factored forms: the whole polynomial (products, perfect squares) and each trig
    monomial's coefficient ((d3 − lc3)² s²θ2)."""
    out = []
    by_trig: dict = defaultdict(list)
    for (rest, mono), c in poly.items():
        by_trig[mono].append(_to_sympy_number(c) * _mono_expr(ctx, rest))
    if len(poly) <= FACTOR_LIMIT:
        out.append(sp.factor(sp.Add(*[_to_sympy_number(c) * _mono_expr(ctx, rest) * sym.mono(mono)
                                      for (rest, mono), c in poly.items()])))
    if any(len(cs) >= 3 for cs in by_trig.values()):
        out.append(sp.Add(*[(sp.factor(sp.Add(*cs)) if len(cs) >= 3 else
                             sp.factor_terms(sp.Add(*cs))) * sym.mono(m)
                            for m, cs in by_trig.items()]))
    return out


def _split(p: TrigPoly, group_idx: set) -> dict:
    groups: dict = defaultdict(list)
    for (k, kind, m), c in p.terms.items():
        gm = tuple((g, e) for g, e in m if g in group_idx)
        rest = tuple((g, e) for g, e in m if g not in group_idx)
        groups[gm].append((k, kind, rest, c))
    return groups


def _in_basis(ctx: Context, terms, chain, starts) -> list[tuple[sp.Expr, dict, _Symbols]]:
    """(collected form, polynomial, symbols) of `terms` in the basis `starts`, for the
    homogeneous form and the two reduced ones."""
    moved = [(_transform(k, chain, starts), kind, rest, c) for k, kind, rest, c in terms]
    sym = _Symbols(_atoms(ctx, chain, starts))
    direct = _chop(_group_polynomial(moved, False))
    options = [_chop(_group_polynomial(moved, True)), _reduce(direct, 1), _reduce(direct, 0)]
    out, seen = [], []
    for opt in options:
        if opt not in seen:
            seen.append(opt)
            out += [(e, opt, sym) for e in _collected(ctx, opt, sym)]
    return out


def _smallest(ctx: Context, terms, chain, bases, factor: bool) -> sp.Expr:
    """The smallest form over the bases; the two best polynomials are also factored."""
    cands = []
    for b in bases:
        cands += _in_basis(ctx, terms, chain, b)
    cands.sort(key=lambda t: _size(t[0]))
    best = [(cands[0][0], cands[0][2])]
    if factor and not ctx.floats:
        done = []
        for e, poly, sym in cands:
            if any(poly is d for d in done):
                continue
            done.append(poly)
            if len(poly) >= 3:        # fewer terms: factor_terms has said it all
                best += [(f, sym) for f in _factored(ctx, poly, sym)]
            if len(done) == 1:
                break
    e, sym = min(best, key=lambda t: _size(t[0]))
    return e.xreplace(sym.back)


def _ops(e) -> int:
    """Operations in an expression, as sympy.count_ops counts them near enough (additions,
    multiplications, powers, functions) at a fraction of its cost."""
    if e.is_Atom:
        return 1 if (e.is_Number and e.is_negative) else 0
    n = sum(_ops(a) for a in e.args)
    if e.is_Add or e.is_Mul:
        return n + len(e.args) - 1
    return n + 1


def _size(e: sp.Expr):
    return (_ops(e), len(e.args))


def poly_textbook(p: TrigPoly, group: Iterable[sp.Symbol] = (), factor: bool = True,
                  tries: int = 2) -> sp.Expr:
    """The textbook form of an exact polynomial, as a SymPy expression (equal to it exactly).

    Per inertial group: the `tries` best bases for the whole group, and a split of the
    group by monomial of the other symbols, each part in its own best basis.
    """
    ctx = p.ctx
    if not p.terms:
        return sp.S.Zero
    key = (frozenset(p.terms.items()), ctx.angles, tuple(ctx.gens), tuple(group), factor)
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) > 20_000:
            _CACHE.clear()
        hit = _CACHE[key] = _poly_textbook(p, group, factor, tries)
    return hit


_CACHE: dict = {}


def _poly_textbook(p: TrigPoly, group, factor: bool, tries: int) -> sp.Expr:
    ctx = p.ctx
    group_idx = {ctx.gen_index[g] for g in group if g in ctx.gen_index}
    chain = _chain(ctx)
    parts = []
    for gm, terms in _split(p, group_idx).items():
        ranked = _ranked_bases([k for k, _, _, _ in terms], chain)
        cands = [_smallest(ctx, terms, chain, ranked[:tries], factor)]
        by_rest: dict = defaultdict(list)
        for t in terms:
            by_rest[t[2]].append(t)
        split: dict = defaultdict(list)
        for rest, ts in by_rest.items():
            split[_ranked_bases([k for k, _, _, _ in ts], chain)[0]] += ts
        if len(split) > 1:
            cands.append(sp.Add(*[_smallest(ctx, ts, chain, [b], factor)
                                  for b, ts in split.items()]))
        parts.append(_mono_expr(ctx, gm) * min(cands, key=_size))
    total = sp.Add(*parts)
    if len(parts) < 2:
        return total
    from .simplify import common_factor
    return min((total, common_factor(total), common_factor(_merge(parts, group_idx, ctx))),
               key=_size)


def _merge(parts: list[sp.Expr], group_idx: set, ctx: Context) -> sp.Expr:
    """Groups whose coefficients are one and the same product, written once:
    (Iyy2 − Ixx2 + m2 lc2²) θ̇1² sθ2 cθ2."""
    group = {ctx.gens[g] for g in group_idx}
    shared: dict = defaultdict(list)
    for part in parts:
        for term in sp.Add.make_args(sp.expand_mul(part) if False else part):
            num, rest = term.as_coeff_Mul()
            inertial = [f for f in sp.Mul.make_args(rest) if f.free_symbols <= group and not f.is_Add]
            other = [f for f in sp.Mul.make_args(rest) if f not in inertial]
            shared[sp.Mul(*other)].append(num * sp.Mul(*inertial))
    return sp.Add(*[sp.Add(*gs) * key for key, gs in shared.items()])


# -- the public entry ---------------------------------------------------------------

_NATURAL = re.compile(r"(\d+)")


def _natural_key(s: sp.Symbol):
    return [int(t) if t.isdigit() else t for t in _NATURAL.split(s.name)]


def _default_group(e: sp.Expr) -> list[sp.Symbol]:
    """Without a robot: masses m1, m2, … and inertia entries Ixx1, I2yy, Izz3 …"""
    return sorted((s for s in e.free_symbols if re.fullmatch(r"m\d+|I[xyz]{1,2}\d*|I\d+[xyz]{1,2}",
                                                              s.name)), key=_natural_key)


def textbook_form(x, group: Iterable[sp.Symbol] | None = None, robot=None, factor: bool = True):
    """The book's form of a trigonometric polynomial (TrigPoly or SymPy expression/matrix).

    group: the symbols to group by (default: the robot's inertial symbols, or names
    like m2, Ixx3). Angles: the robot's revolute joint variables (in joint order), else
    every symbol inside a sine or cosine, in natural order. An expression that is not a
    trigonometric polynomial (sign, sqrt of an angle, …) comes back unchanged.
    """
    if isinstance(x, TrigPoly):
        if group is None:
            group = getattr(robot, "inertial_symbols", ()) if robot is not None else ()
        return poly_textbook(x, group, factor)
    if isinstance(x, sp.MatrixBase):
        return sp.ImmutableMatrix(x.shape[0], x.shape[1],
                                  [textbook_form(e, group, robot, factor) for e in x])
    e = sp.sympify(x)
    ctx = _context(e, robot)
    if ctx is None:
        return e
    if group is None:
        group = (getattr(robot, "inertial_symbols", None) if robot is not None else None)
        if group is None:
            group = _default_group(e)
    try:
        p = ctx.poly(e)
    except (ValueError, TypeError):
        return e
    if not p.terms:
        return sp.S.Zero
    return poly_textbook(p, group, factor)


def _context(e: sp.Expr, robot) -> Context | None:
    found = set()
    for f in e.atoms(sp.sin, sp.cos):
        found |= f.args[0].free_symbols
    if robot is not None:
        joint_angles = [q for q, j in zip(robot.q, robot.joints) if j.type == "revolute"]
        variables = [a for a in joint_angles if a in found]
        others = sorted(found - set(joint_angles), key=_natural_key)
        angles = variables + others
        return Context(angles, floats=e.has(sp.Float), variables=variables)
    angles = sorted(found, key=_natural_key)
    return Context(angles, floats=e.has(sp.Float))


__all__ = ["textbook_form", "poly_textbook"]


# -- the cheap rule for large models: straight to text ---------------------------------

def textbook_text(p: TrigPoly, group: Iterable[sp.Symbol] = ()) -> str:
    """The textbook form written straight to a string `sympify` reads, without SymPy trees
    (for models of thousands of terms): per inertial group, the best basis and the
    homogeneous form, collected by trig monomial; no factoring."""
    ctx = p.ctx
    if not p.terms:
        return "0"
    group_idx = {ctx.gen_index[g] for g in group if g in ctx.gen_index}
    chain = _chain(ctx)
    names = _gen_names(ctx)
    parts = []
    for gm in sorted(_split(p, group_idx).items(), key=lambda kv: [names[g] for g, _ in kv[0]]):
        gm, terms = gm
        starts = _ranked_bases([k for k, _, _, _ in terms], chain)[0]
        moved = [(_transform(k, chain, starts), kind, rest, c) for k, kind, rest, c in terms]
        atoms = [sp.sstr(a) for a in _atoms(ctx, chain, starts)]
        poly = _chop(_group_polynomial(moved, True))
        by_trig: dict = defaultdict(list)
        for (rest, mono), c in poly.items():
            by_trig[mono].append((c, _mono_text(names, rest)))
        inner = []
        for mono in sorted(by_trig):
            trig = _trig_mono_text(atoms, mono)
            coeff = _sum_text(by_trig[mono])
            if trig is None:
                inner.append(coeff)
            elif len(by_trig[mono]) == 1:
                inner.append(_times(coeff, trig))
            else:
                inner.append(f"({coeff})*{trig}")
        body = _join(inner)
        mono = _mono_text(names, gm)
        if mono == "1":
            parts.append(body)
        elif body == "1":
            parts.append(mono)
        elif len(inner) == 1 and len(poly) == 1 and not body.startswith("-"):
            parts.append(f"{mono}*{body}")
        else:
            parts.append(f"{mono}*({body})")
    return _join(parts)


def number_text(c) -> str:
    """A coefficient as a person writes it: 1/2, 3, 0.108 (floats: shortest exact repr)."""
    if isinstance(c, Fraction):
        return f"{c.numerator}/{c.denominator}" if c.denominator != 1 else str(c.numerator)
    if isinstance(c, float):
        if c == int(c) and abs(c) < 1e15:
            return str(int(c))
        return repr(c)
    return str(c)


def _times(coeff: str, trig: str) -> str:
    if coeff == "1":
        return trig
    if coeff == "-1":
        return "-" + trig
    return f"{coeff}*{trig}"


def _sum_text(items) -> str:
    out = []
    for c, mono in items:
        num = number_text(c)
        if mono == "1":
            out.append(num)
        elif num == "1":
            out.append(mono)
        elif num == "-1":
            out.append("-" + mono)
        else:
            out.append(f"{num}*{mono}")
    return _join(out)


def _trig_mono_text(atoms: list[str], mono: tuple[int, ...]) -> str | None:
    out = []
    for v in range(len(mono) // 2):
        for e, fn in ((mono[2 * v], "cos"), (mono[2 * v + 1], "sin")):
            if e:
                out.append(f"{fn}({atoms[v]})" + (f"**{e}" if e > 1 else ""))
    return "*".join(out) or None


CHUNK = 64      # terms per bracketed sub-sum of a long text sum


def _join(items: list[str]) -> str:
    """a + b - c …; a sum of many terms is bracketed in chunks, (a + … ) + (…), so that
    parsers building one node per operation (Python's compile, sympify) never nest deeper
    than a few hundred levels."""
    if len(items) > 2 * CHUNK:
        items = ["(" + _join(items[k:k + CHUNK]) + ")" for k in range(0, len(items), CHUNK)]
        if len(items) > 2 * CHUNK:
            return _join(items)
    return " + ".join(items).replace("+ -", "- ") or "0"


# -- a model's printed forms --------------------------------------------------------

# above this many terms in D, C, N, G the cheap rule is used
LARGE_MODEL_TERMS = 1500


def model_terms(model) -> int:
    if model.polys is None:
        return 0
    return sum(p.count() for m in model.polys.values() for row in m for p in row)


def model_forms(model) -> dict | None:
    """{"D", "C", "N", "G"}: SymPy matrices of the textbook forms (made once per model), or
    None for a model without exact polynomials (the recursive form) or a large one."""
    cached = model.__dict__.get("_textbook_forms")
    if cached is not None or "_textbook_forms" in model.__dict__:
        return cached
    forms = None
    if model.polys is not None and model_terms(model) <= LARGE_MODEL_TERMS:
        group = model.robot.inertial_symbols
        P = model.polys
        conv = lambda m: sp.ImmutableMatrix([[poly_textbook(p, group) for p in row]  # noqa: E731
                                             for row in m])
        forms = {"D": conv(P["D"]), "C": conv(P["C"]), "N": conv(P["N"]), "G": conv(P["G"])}
    model.__dict__["_textbook_forms"] = forms
    return forms
