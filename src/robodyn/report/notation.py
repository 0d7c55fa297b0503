"""LaTeX in the textbook's notation (Bingül & Küçük, "Robot Dinamiği").

    cos(theta1)                 ->  c\\theta_{1}
    sin(theta1 + theta2)        ->  s\\theta_{12}
    cos(theta1)**2              ->  c^{2}\\theta_{1}
    theta1_d, theta1_dd, d3_d   ->  \\dot{\\theta}_{1}, \\ddot{\\theta}_{1}, \\dot{d}_{3}
    l1, m2, Izz1, Ix2           ->  l_{1}, m_{2}, I_{zz_{1}}, I_{x_{2}}

Products are written the way the book writes them: numeric factor first,
then gravity, masses and inertias, lengths, joint positions, sines and
cosines, and the joint velocities last (m_{2} l_{1} l_{2} s\\theta_{2} \\dot{\\theta}_{1}^{2}).

`latex(expr_or_matrix, robot=None)` prints one expression or matrix (matrices
as bmatrix); `model_latex(model)` gives the D, C, G and τ equations as one
`aligned` block, valid inside a single display-math environment.
"""
from __future__ import annotations

import re
from string import Template
from typing import Any, Iterable, Sequence

import sympy as sp
from sympy.printing.latex import LatexPrinter

GREEK = (
    "alpha", "beta", "gamma", "delta", "epsilon", "varepsilon", "zeta", "eta", "theta",
    "vartheta", "iota", "kappa", "lambda", "mu", "nu", "xi", "omicron", "pi", "varpi",
    "rho", "varrho", "sigma", "varsigma", "tau", "upsilon", "phi", "varphi", "chi", "psi",
    "omega",
)
_GREEK_UPPER = {"Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
                "Psi", "Omega"}
_NAME = re.compile(r"([A-Za-z]+?)(\d*)")
_INERTIA = re.compile(r"I([xyz]{1,2})(\d*)")
_INERTIA_FIRST = re.compile(r"I(\d+)([xyz]{1,2})")
_INDEXED = re.compile(r"([A-Za-z]+?)(\d+)")


def _stem_latex(stem: str) -> str:
    """A name without digits: Greek names become Greek letters."""
    if stem == "lamda":
        return r"\lambda"
    if stem in GREEK:
        return "\\" + stem
    if stem in _GREEK_UPPER:
        return "\\" + stem
    if len(stem) == 1:
        return stem
    return r"\mathrm{%s}" % stem


def name_latex(name: str) -> str:
    """The book's form of a symbol name (no dots): theta1 -> \\theta_{1}, Izz1 -> I_{zz_{1}}."""
    if "_" in name:
        head, _, tail = name.partition("_")
        if head and tail:
            return "%s_{%s}" % (name_latex(head), ",".join(name_latex(t) for t in tail.split("_")))
    m = _INERTIA.fullmatch(name)
    if m:
        axes, index = m.groups()
        return "I_{%s_{%s}}" % (axes, index) if index else "I_{%s}" % axes
    m = _INERTIA_FIRST.fullmatch(name)         # I6zz (Corke's names): I_{zz_{6}}
    if m:
        return "I_{%s_{%s}}" % (m.group(2), m.group(1))
    m = re.fullmatch(r"([a-z])(\d+)([a-z]+)", name)      # r6z, r2x: r_{6z}
    if m:
        return "%s_{%s%s}" % m.groups()
    m = _NAME.fullmatch(name)
    if m is None:
        return r"\mathrm{%s}" % name.replace("_", r"\_")
    stem, index = m.groups()
    if 2 <= len(stem) <= 3 and stem not in GREEK and stem not in _GREEK_UPPER \
            and stem != "lamda":
        # lc1 -> l_{c1}, bv2 -> b_{v2}, Jm1 -> J_{m1}: a letter with a subscript
        return "%s_{%s%s}" % (stem[0], stem[1:], index)
    out = _stem_latex(stem)
    return "%s_{%s}" % (out, index) if index else out


def symbol_name_latex(name: str) -> str:
    """Like name_latex, with the joint-velocity suffixes: theta1_d -> \\dot{\\theta}_{1}."""
    for suffix, accent in (("_dd", r"\ddot"), ("_d", r"\dot")):
        if name.endswith(suffix) and len(name) > len(suffix):
            base = name[: -len(suffix)]
            m = _INDEXED.fullmatch(base)
            if m:
                return r"%s{%s}_{%s}" % (accent, _stem_latex(m.group(1)), m.group(2))
            return r"%s{%s}" % (accent, name_latex(base))
    return name_latex(name)


class BookLatexPrinter(LatexPrinter):
    """SymPy's LaTeX printer with the textbook's trigonometric and index notation."""

    def __init__(self, robot: Any = None, settings: dict | None = None):
        opts = {"mat_str": "bmatrix", "mat_delim": ""}
        opts.update(settings or {})
        super().__init__(opts)
        self.robot = robot
        if robot is not None:
            self._q = set(robot.q)
            self._qd = set(robot.qd)
            self._qdd = set(robot.qdd)
            self._gravity = set().union(*(sp.sympify(g).free_symbols for g in robot.gravity))
            self._inertial = set(getattr(robot, "inertial_symbols", ()))
        else:
            self._q = self._qd = self._qdd = None
            self._gravity = None
            self._inertial = None

    # -- symbols -----------------------------------------------------------
    def _print_Symbol(self, expr, style="plain"):
        # a report may number the subexpressions it shows afresh (x_1, x_2, … without gaps)
        name = self.renames.get(expr, expr.name) if self.renames else expr.name
        return symbol_name_latex(name)

    renames: dict = {}

    # -- the book's c\theta_{12} ---------------------------------------------
    def _joint_angle(self, arg) -> str | None:
        """\\theta_{12} for theta1 + theta2 (unit coefficients, one stem), else None."""
        terms = sp.Add.make_args(arg)
        stems, indices = set(), []
        for t in terms:
            if not t.is_Symbol:
                return None
            if self._q is not None and t not in self._q:
                return None
            m = _INDEXED.fullmatch(t.name)
            if m is None:
                return None
            if self._q is None and m.group(1) not in GREEK and m.group(1) != "q":
                return None     # without a robot only angles like theta1, q2 count
            stems.add(m.group(1))
            indices.append(m.group(2))
        if len(stems) != 1 or len(set(indices)) != len(indices):
            return None
        indices.sort(key=int)
        sep = "" if all(len(i) == 1 for i in indices) else ","
        return "%s_{%s}" % (_stem_latex(stems.pop()), sep.join(indices))

    def _trig(self, letter: str, expr, exp=None) -> str:
        head = letter if exp is None else "%s^{%s}" % (letter, exp)
        angle = self._joint_angle(expr.args[0])
        if angle is not None:
            return head + angle
        return r"%s\left(%s\right)" % (head, self._print(expr.args[0]))

    def _print_cos(self, expr, exp=None):
        return self._trig("c", expr, exp)

    def _print_sin(self, expr, exp=None):
        return self._trig("s", expr, exp)

    # -- products in the book's order ----------------------------------------
    def _has(self, expr, group) -> bool:
        if group is None:
            return False
        return bool(expr.free_symbols & group)

    def _velocity_like(self, s: sp.Symbol) -> int:
        if self._qdd is not None:
            return 2 if s in self._qdd else 1 if s in self._qd else 0
        return 2 if s.name.endswith("_dd") else 1 if s.name.endswith("_d") else 0

    def _rank(self, f) -> int:
        base = f.base if f.is_Pow else f
        if base.is_Add:
            syms = base.free_symbols
            if any(self._velocity_like(s) for s in syms):
                return 8
            if self._inertial is not None:
                return 2 if syms & self._inertial else 5
            return 2 if any(re.match(r"(m|I)", s.name) for s in syms) else 5
        if base.is_Symbol:
            v = self._velocity_like(base)
            if v:
                return 6 + v          # velocities 7, accelerations 8
            if self._gravity is not None and base in self._gravity:
                return 0
            if self._gravity is None and base.name == "g":
                return 0
            if self._q is not None and base in self._q:
                return 4
            if self._inertial is not None:
                if base in self._inertial:
                    return 1
            elif re.match(r"(m\d|I[xyz])", base.name):
                return 1
            return 3
        if isinstance(base, (sp.sin, sp.cos)):
            return 6
        return 5

    def _print_Float(self, expr):
        """Numbers as a person writes them: 0.108, 9.81, 2 (12 significant digits at most)."""
        x = float(expr)
        if x == int(x) and abs(x) < 1e15:
            return str(int(x))
        text = "%.12g" % x
        if "e" in text:
            mant, exp = text.split("e")
            return r"%s \cdot 10^{%d}" % (mant, int(exp))
        return text

    @staticmethod
    def _natural(f) -> tuple:
        base = f.base if f.is_Pow else f
        if isinstance(base, (sp.sin, sp.cos)):
            # cθ1 cθ23: by the angles' indices, then cosine before sine
            names = sorted(s.name for s in base.args[0].free_symbols)
            keys = [tuple(int(p) if p.isdigit() else p for p in re.split(r"(\d+)", n))
                    for n in names]
            return (min(keys) if keys else (), len(keys), isinstance(base, sp.sin))
        name = base.name if base.is_Symbol else sp.srepr(base)
        parts = re.split(r"(\d+)", name)
        return tuple(int(p) if p.isdigit() else p for p in parts)

    def _print_Mul(self, expr):
        if not expr.is_commutative:
            return super()._print_Mul(expr)
        coeff, rest = expr.as_coeff_Mul()
        factors = list(sp.Mul.make_args(rest))
        if rest == 1 or any(f.is_Pow and not (f.exp.is_Rational and f.exp.is_positive)
                            for f in factors) or any(f.is_Number for f in factors):
            return super()._print_Mul(expr)
        if coeff == -1 and len(factors) == 1 and factors[0].is_Add:
            # -(a + b) is written -a - b, as the book does
            return self._print_Add(sp.Add(*[-t for t in factors[0].args]))
        sign = ""
        if coeff.is_negative:
            sign, coeff = "- ", -coeff
        ordered = sorted(factors, key=lambda f: (self._rank(f), self._natural(f),
                                                 sp.default_sort_key(f)))
        parts = []
        for k, f in enumerate(ordered):
            tex = self._print(f)
            if self._needs_mul_brackets(f, first=(k == 0 and coeff == 1),
                                        last=(k == len(ordered) - 1)):
                tex = r"\left(%s\right)" % tex
            parts.append(tex)
        body = " ".join(parts)
        if coeff == 1:
            return sign + body
        if coeff.is_Rational and coeff.q != 1:
            single = len(ordered) == 1 and (ordered[0].is_Atom or
                                            (ordered[0].is_Pow and ordered[0].base.is_Atom))
            if single:
                num = body if coeff.p == 1 else "%d %s" % (coeff.p, body)
                return sign + r"\frac{%s}{%d}" % (num, coeff.q)
            return sign + r"\frac{%d}{%d} %s" % (coeff.p, coeff.q, body)
        return sign + self._print(coeff) + " " + body


_PRINTERS: list[tuple[Any, BookLatexPrinter]] = []


def printer_for(robot: Any = None) -> BookLatexPrinter:
    """A printer for `robot` (the last few are kept: building one reads the robot's symbols)."""
    for r, p in _PRINTERS:
        if r is robot:
            return p
    p = BookLatexPrinter(robot)
    _PRINTERS.insert(0, (robot, p))
    del _PRINTERS[8:]
    return p


def latex(expr: Any, robot: Any = None) -> str:
    """One expression or matrix in the book's notation (matrices as bmatrix); with a robot,
    trigonometric polynomials in the book's product form (cθ1 cθ23, s²θ2)."""
    if isinstance(expr, str):
        return printer_for(robot).doprint(expr)
    return printer_for(robot).doprint(book(expr, robot))


_BOOK: dict = {}


def book(expr: Any, robot: Any = None):
    """`expr` (or each entry of a matrix) in the textbook form, when it has sines or cosines
    of the robot's angles; anything else as it is. Cached: reports print entries repeatedly."""
    if robot is None:
        return sp.sympify(expr)
    if isinstance(expr, sp.MatrixBase):
        return sp.ImmutableMatrix(expr.shape[0], expr.shape[1], [book(e, robot) for e in expr])
    e = sp.sympify(expr)
    if not isinstance(e, sp.Expr) or not e.has(sp.sin, sp.cos):
        return e
    key = (e, id(robot))
    hit = _BOOK.get(key)
    if hit is None or hit[0] is not robot:
        from ..derive.textbook import textbook_form
        if len(_BOOK) > 5000:
            _BOOK.clear()
        hit = _BOOK[key] = (robot, textbook_form(e, robot=robot))
    return hit[1]


# -- the book's symbols for each recorded step --------------------------------

SYMBOLS: dict[str, str] = {
    "link_transform": r"{}^{${im1}}_{${i}}T",
    "base_transform": r"{}^{0}_{${i}}T",
    "tool_transform": r"{}^{0}_{\text{tool}}T",
    "com_local": r"\Delta h_{${i}}",
    "inertia_com": r"I_{m${i}}",
    "inertia_base": r"I_{${i}}",
    "com_base": r"h_{${i}}",
    "joint_axis": r"z^{${i}}",
    "jacobian": r"J_{${i}}",
    "mass_share": r"D(${q})",
    "mass_matrix": r"D(q)",
    "coupling": r"c^{${i}}_{${k}${j}}",
    "coupling_matrix": r"c_{${i}}",
    "coriolis_vector": r"C(q,\dot{q})",
    "coriolis_matrix": r"N(q,\dot{q})",
    "gravity_axis": r"${axis}_{${i}}",
    "gravity": r"G(q)",
    "friction": r"b(\dot{q})",
    "torque": r"\tau_{${i}}",
    # Newton-Euler: outward recursion
    "angular_velocity": r"\omega_{${i}}",
    "angular_acceleration": r"\dot{\omega}_{${i}}",
    "linear_acceleration": r"\dot{v}_{${i}}",
    "com_acceleration": r"\dot{v}_{c${i}}",
    "inertial_force": r"F_{${i}}",
    "inertial_moment": r"N_{${i}}",
    # Newton-Euler: inward recursion
    "force": r"f_{${i}}",
    "moment": r"n_{${i}}",
}


def index_fields(kind: str, index: Sequence[int], robot: Any = None, parts: dict | None = None
                 ) -> dict[str, str]:
    """Placeholder values for a step: i, im1, k, j, q (the joint variable), qd and qdd
    (its first and second derivatives, \\dot{\\theta}_{1}), axis, n."""
    f: dict[str, str] = {"n": str(robot.n) if robot is not None else "n"}
    if len(index) >= 1:
        i = index[0]
        f["i"], f["im1"] = str(i), str(i - 1)
        if robot is not None and 1 <= i <= robot.n:
            f["q"] = latex(robot.q[i - 1], robot)
            f["qd"] = latex(robot.qd[i - 1], robot)
            f["qdd"] = latex(robot.qdd[i - 1], robot)
        else:
            f["q"] = "q_{%d}" % i
            f["qd"], f["qdd"] = r"\dot{q}_{%d}" % i, r"\ddot{q}_{%d}" % i
    if kind == "coupling" and len(index) == 3:
        f["k"], f["j"] = str(index[1]), str(index[2])
    elif len(index) >= 2:
        f["k"] = str(index[1])
        f["j"] = str(index[2]) if len(index) >= 3 else ""
    if parts and "axis" in parts:
        f["axis"] = str(parts["axis"])
    elif kind == "gravity_axis" and len(index) >= 2:
        f["axis"] = "XYZ"[index[1] - 1]
    return f


def step_symbol(kind: str, index: Sequence[int], robot: Any = None,
                parts: dict | None = None) -> str | None:
    """The book's symbol for a recorded step, or None for a kind without one."""
    template = SYMBOLS.get(kind)
    if template is None:
        return None
    try:
        return Template(template).substitute(index_fields(kind, index, robot, parts))
    except (KeyError, ValueError):
        return None


# -- model equations ------------------------------------------------------------

def visible_width(tex: str) -> int:
    """A rough count of the characters a formula shows (for line breaking)."""
    s = re.sub(r"\\(left|right|begin\{[a-z]+\}|end\{[a-z]+\}|dot|ddot|mathrm|text|"
               r"operatorname|quad|qquad|displaystyle)", "", tex)
    s = re.sub(r"\\frac\{([^{}]*)\}\{([^{}]*)\}", lambda m: "x" * max(len(m.group(1)),
                                                                  len(m.group(2))), s)
    s = re.sub(r"\\[A-Za-z]+", "x", s)
    s = re.sub(r"_\{([^{}]*)\}", lambda m: "x" * ((len(m.group(1)) + 1) // 2), s)
    s = re.sub(r"\^\{([^{}]*)\}", lambda m: "x" * ((len(m.group(1)) + 1) // 2), s)
    return len(re.sub(r"[{}\s&\\]", "", s))


def signed_terms(expr: sp.Expr, robot: Any = None) -> list[str]:
    """An expression as its printed terms, each starting with '+ ' or '- '."""
    expr = book(expr, robot)
    if expr == 0:
        return []
    printer = printer_for(robot)
    out = []
    for t in printer._as_ordered_terms(expr) if expr.is_Add else [expr]:
        if t.could_extract_minus_sign():
            out.append("- " + printer.doprint(-t))
        else:
            out.append("+ " + printer.doprint(t))
    return out


def bracketed(coeff: sp.Expr, factor_tex: str, robot: Any = None) -> str:
    """'+ [coeff] factor' or '- [coeff] factor', the book's form of a torque term."""
    coeff = sp.sympify(coeff)
    sign = "+ "
    if coeff.could_extract_minus_sign():
        sign, coeff = "- ", -coeff
    if coeff == 1:
        return sign + factor_tex
    if coeff.is_Atom or (coeff.is_Pow and coeff.base.is_Atom):
        return sign + "%s %s" % (latex(coeff, robot), factor_tex)      # m_{3} \ddot{d}_{3}
    return sign + r"\left[%s\right] %s" % (latex(coeff, robot), factor_tex)


def velocity_monomials(expr: sp.Expr, robot: Any) -> list[tuple[tuple[int, ...], sp.Expr]]:
    """C_i = Σ coeff · q̇_k q̇_j, grouped by the velocity product, in index order.

    Returns [((k, j), coeff), ...] with 1-based k <= j; terms free of velocities get ().
    """
    from ..derive.simplify import compact
    qd = list(robot.qd)
    groups: dict[tuple[int, ...], sp.Expr] = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        if term == 0:
            continue
        coeff, vel = term.as_independent(*qd, as_Add=False)
        key: list[int] = []
        for f in sp.Mul.make_args(vel):
            if f == 1:
                continue
            base, e = f.as_base_exp()
            if base not in qd or not e.is_Integer:
                key = None  # not a polynomial in the velocities
                break
            key += [qd.index(base) + 1] * int(e)
        if key is None:
            return [((), expr)]
        groups[tuple(sorted(key))] = groups.get(tuple(sorted(key)), sp.S.Zero) + coeff
    group = getattr(robot, "inertial_symbols", ())
    out = []
    for key in sorted(groups, key=lambda k: (len(k), k)):
        c = groups[key]
        c = book(c, robot) if c.has(sp.sin, sp.cos) else compact(c, group)
        if c != 0:
            out.append((key, c))
    return out


def velocity_product(key: Sequence[int], robot: Any) -> str:
    """\\dot{\\theta}_{1} \\dot{\\theta}_{2} or \\dot{\\theta}_{2}^{2} for 1-based indices."""
    out = []
    for k in sorted(set(key)):
        v = latex(robot.qd[k - 1], robot)
        e = list(key).count(k)
        out.append(v if e == 1 else "%s^{%d}" % (v, e))
    return " ".join(out)


def torque_terms(D, C, G, b, i: int, robot: Any) -> list[str]:
    """τ_i = Σ_j [D_ij] q̈_j + Σ [c] q̇_k q̇_j + G_i + b_i as signed term strings (0-based i)."""
    terms = []
    for j in range(robot.n):
        if D[i, j] != 0:
            terms.append(bracketed(D[i, j], latex(robot.qdd[j], robot), robot))
    for key, c in velocity_monomials(C[i], robot):
        if key:
            terms.append(bracketed(c, velocity_product(key, robot), robot))
        else:
            terms += signed_terms(c, robot)
    terms += signed_terms(G[i], robot)
    if b is not None:
        terms += signed_terms(b[i], robot)
    return terms


def join_rows(terms: Iterable[str], width: int = 70, first_width: int | None = None) -> list[str]:
    """Signed terms joined into rows no wider than about `width` characters shown."""
    rows: list[str] = []
    current, size = "", 0
    limit = first_width or width
    for t in terms:
        w = visible_width(t)
        if current and size + w > limit:
            rows.append(current)
            current, size, limit = "", 0, width
        if not current and not rows and t.startswith("+ "):
            t = t[2:]
        current = (current + " " + t).strip()
        size += w
    if current or not rows:
        rows.append(current or "0")
    return rows


def aligned(rows: Sequence[tuple[str, str]]) -> str:
    r"""\begin{aligned} lhs &= rhs \\ ... \end{aligned}; an empty lhs continues the line above."""
    body = []
    for lhs, rhs in rows:
        if lhs:
            body.append("%s &= %s" % (lhs, rhs))
        else:
            body.append(r"&\quad %s" % rhs)
    return r"\begin{aligned} " + r" \\ ".join(body) + r" \end{aligned}"


def torque_rows(model, i: int, width: int = 60) -> list[tuple[str, str]]:
    """τ_i (0-based i) as aligned rows, broken between terms."""
    robot = model.robot
    D, C, G = _forms(model)
    terms = torque_terms(D, C, G, model.b, i, robot)
    rows = join_rows(terms, width)
    out = [(r"\tau_{%d}" % (i + 1), rows[0])]
    out += [("", r) for r in rows[1:]]
    return out


WIDE = 66     # characters shown (with the left-hand side): wider matrices get named elements


def matrix_width(m, robot: Any = None) -> int:
    """Roughly how many characters the widest row of a printed matrix shows."""
    m = sp.Matrix(m)
    rows = [sum(visible_width(latex(x, robot)) for x in m.row(r)) + 2 * m.cols
            for r in range(m.rows)]
    return max(rows, default=0)


def element_rows(pairs: Iterable[tuple[str, Any]], robot: Any = None, width: int = 80
                 ) -> list[tuple[str, str]]:
    """[(lhs, expr)] as aligned rows, long expressions broken between their terms."""
    rows: list[tuple[str, str]] = []
    for lhs, e in pairs:
        chunks = join_rows(signed_terms(e, robot), width)
        rows.append((lhs, chunks[0]))
        rows += [("", c) for c in chunks[1:]]
    return rows


def named_rows(lhs: str, m, robot: Any, entry, symmetric: bool = False,
               width: int = WIDE, elements: bool = True, lhs_width: int | None = None
               ) -> list[tuple[str, str]]:
    """lhs = m; a matrix wider than `width` is written with its element names
    (the book writes D(q) with a placeholder 'c' the same way), followed by the nonzero
    elements themselves when `elements`. `entry(r, c)` names element (r, c), 0-based;
    a column vector's entry is called with c = 0."""
    m = sp.Matrix(m)
    if lhs_width is None:
        lhs_width = visible_width(lhs) + 2
    if matrix_width(m, robot) + lhs_width <= width:
        return [(lhs, latex(m, robot))]

    def name(r, c):
        return entry(min(r, c), max(r, c)) if symmetric else entry(r, c)
    body = r" \\ ".join(" & ".join("0" if m[r, c] == 0 else name(r, c) for c in range(m.cols))
                         for r in range(m.rows))
    rows = [(lhs, r"\begin{bmatrix} %s \end{bmatrix}" % body)]
    if elements:
        rows += element_rows(((entry(r, c), m[r, c]) for r in range(m.rows)
                              for c in range(r if symmetric else 0, m.cols) if m[r, c] != 0),
                             robot)
    return rows


def _forms(model):
    """D, C, G of a model in the textbook form (from its exact polynomials when it has them)."""
    from ..derive.textbook import model_forms
    forms = model_forms(model)
    if forms is None:
        return model.D, model.C, model.G
    return forms["D"], forms["C"], forms["G"]


def model_latex(model, torques: bool = True) -> str:
    """D, C, G (and b when there is friction) and each τ_i, as one aligned block."""
    robot = model.robot
    D, C, G = _forms(model)
    rows = named_rows("D(q)", D, robot, lambda r, c: "D_{%d%d}" % (r + 1, c + 1), True)
    rows += named_rows(r"C(q,\dot{q})", C, robot, lambda r, c: "C_{%d}" % (r + 1))
    rows += named_rows("G(q)", G, robot, lambda r, c: "G_{%d}" % (r + 1))
    if any(x != 0 for x in model.b):
        rows += named_rows(r"b(\dot{q})", model.b, robot, lambda r, c: "b_{%d}" % (r + 1))
    if torques:
        for i in range(model.n):
            rows += torque_rows(model, i)
    from .layout import fit          # long rows broken, as in the reports
    return fit(aligned(rows))


__all__ = ["BookLatexPrinter", "latex", "model_latex", "SYMBOLS", "step_symbol",
           "index_fields", "name_latex", "symbol_name_latex", "torque_rows", "torque_terms",
           "join_rows", "aligned", "velocity_monomials", "velocity_product", "visible_width",
           "named_rows", "element_rows", "matrix_width", "WIDE"]
