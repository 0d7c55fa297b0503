"""The step-by-step derivation as a Markdown, LaTeX or HTML report.

    >>> from robodyn.report import render, write
    >>> text = render(model, lang="tr", fmt="md")       # "md", "tex" or "html"
    >>> write(model, "rr.html", lang="en")              # format from the suffix

The report is built in two stages. First the recorded steps of the derivation
become a language-neutral list of blocks (headings, paragraphs, display
formulas, tables): every step kind has a renderer in `RENDERERS`, and a kind
without one falls back to `generic` (its heading from the language table, or
"kind (index)", and its value). The texts come from `lang/<code>.py`
(`KINDS[kind] = {"heading": ..., "text": ...}`), so a new kind needs one
entry per language and, optionally, a symbol in `notation.SYMBOLS`.
Then one writer per format turns the blocks into Markdown (GitHub math,
`markdown.py`), a standalone pdflatex document (`latex.py`), or a self-contained
HTML page with MathML (`html.py`); the blocks themselves are in `elements.py`.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Callable

import sympy as sp

from . import lang as _lang
from .elements import Block, Heading, Math, Para, Table
from .html import to_html
from .layout import WIDTH, fit
from .latex import to_latex
from .markdown import to_markdown
from .notation import (aligned, element_rows, index_fields, join_rows, latex, model_latex,
                       named_rows, signed_terms, step_symbol, torque_rows, velocity_monomials,
                       velocity_product, visible_width)

FORMATS = ("md", "tex", "html")


# -- where each kind goes ---------------------------------------------------------

SECTION_OF = {
    "link_transform": "kinematics", "base_transform": "kinematics", "tool_transform": "kinematics",
    "com_local": "links", "inertia_com": "links", "inertia_base": "links", "com_base": "links",
    "joint_axis": "links", "jacobian": "links", "mass_share": "links",
    "mass_matrix": "mass",
    "coupling": "coupling", "coupling_matrix": "coupling",
    "coriolis_vector": "coriolis", "coriolis_matrix": "coriolis",
    "gravity_axis": "gravity", "gravity": "gravity",
    "friction": "friction",
    "torque": "torque",
    # Newton-Euler
    "angular_velocity": "outward", "angular_acceleration": "outward",
    "linear_acceleration": "outward", "com_acceleration": "outward",
    "inertial_force": "outward", "inertial_moment": "outward",
    "force": "inward", "moment": "inward",
    # a model kept as shared subexpressions (method "recursive")
    "subexpressions": "subexpressions",
}
LINK_KINDS = {"com_local", "inertia_com", "inertia_base", "com_base", "joint_axis", "jacobian",
              "mass_share"}
# kinds whose explanation is given once, before the first of their steps
ONCE = {"link_transform", "base_transform", "torque"}
# subexpressions listed in a report of a model kept as shared subexpressions
MAX_SUBEXPRESSIONS = 30
NEWTON_EULER = ("newton-euler", "recursive")


class _Fields(dict):
    def __missing__(self, key):
        return "?"


def _zero(e) -> bool:
    """Exactly zero as recorded (the derivation stores simplified values)."""
    try:
        e = sp.sympify(e)
    except (sp.SympifyError, TypeError):
        return False
    if isinstance(e, sp.MatrixBase):
        return all(_zero(x) for x in e)
    return e == 0 or sp.expand(e) == 0


def _row_T(v, robot) -> str:
    """A column vector written as a transposed row, the book's [l1 0 0 1]^T."""
    entries = r" \;\; ".join(latex(x, robot) for x in v)
    return r"\left[ %s \right]^{T}" % entries


def _chain(lhs: str, parts: list[list[str]], width: int = 72) -> str:
    """lhs = part1 = part2 ..., each part a list of signed terms broken into rows."""
    rows: list[str] = []
    first = True
    for terms in parts:
        chunk = join_rows(terms, width)
        for r, text in enumerate(chunk):
            if r == 0:
                rows.append(("%s &= %s" % (lhs, text)) if first else ("&= %s" % text))
            else:
                rows.append(r"&\quad %s" % text)
            first = False
    if len(rows) == 1:
        return rows[0].replace(" &= ", " = ", 1)
    return r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"


class Context:
    """What a step renderer needs: the model, its derivation, the robot and the language."""

    def __init__(self, model, derivation, robot, L, method: str = ""):
        self.model, self.derivation, self.robot, self.L = model, derivation, robot, L
        self.seen: set[str] = set()
        self.method = method
        # a model kept as shared subexpressions (robot.derive(method="recursive"))
        self.recursive = bool(getattr(model, "subexpressions", None)) or (
            derivation is not None and any(s.kind == "subexpressions" for s in derivation))
        # the method-specific texts: Newton-Euler replaces some Lagrange-Euler ones
        self.newton_euler = method in NEWTON_EULER or self.recursive
        self.kinds = dict(L.KINDS)
        self.section_text = dict(L.SECTION_TEXT)
        if self.newton_euler:
            self.kinds.update(getattr(L, "KINDS_NE", {}))
            self.section_text.update(getattr(L, "SECTION_TEXT_NE", {}))

    def intro(self) -> str:
        if self.recursive:
            return getattr(self.L, "INTRO_RECURSIVE", self.L.INTRO)
        if self.newton_euler:
            return getattr(self.L, "INTRO_NE", self.L.INTRO)
        return self.L.INTRO

    def tex(self, e) -> str:
        return latex(e, self.robot)

    def fmt(self, template: str | None, **extra) -> str:
        if not template:
            return ""
        return template % _Fields(extra)

    def word(self, key: str, **extra) -> str:
        return self.fmt(self.L.WORDS.get(key, key), **extra)

    def fields(self, step) -> dict[str, str]:
        f = index_fields(step.kind, step.index, self.robot, step.parts)
        if self.robot is not None and step.index and 1 <= step.index[0] <= self.robot.n:
            joint = self.robot.joints[step.index[0] - 1]
            f["type"] = self.word(joint.type)
            f["xi"] = str(joint.xi)
            f["xi_sfx"] = self.L.WORDS.get("xi_suffix_%d" % joint.xi, "")
        return f

    def lead(self, step, text: str | None = None) -> list[Block]:
        """The heading and sentence of a step's kind (given once for the ONCE kinds).

        `text`, when given, replaces the kind's sentence.
        """
        entry = self.kinds.get(step.kind)
        if entry is None:
            idx = ", ".join(str(i) for i in step.index)
            return [Para("", lead=f"{step.kind} ({idx})" if idx else step.kind)]
        if step.kind in ONCE:
            if step.kind in self.seen:
                return []
            self.seen.add(step.kind)
        f = self.fields(step)
        if text is None:
            text = self.fmt(entry.get("text"), **f)
        return [Para(text, lead=self.fmt(entry.get("heading"), **f))]

    def step(self, kind: str, *index: int):
        if self.derivation is None:
            return None
        try:
            return self.derivation.get(kind, *index)
        except KeyError:
            return None

    def q(self, i: int) -> str:
        """LaTeX of joint variable i (1-based)."""
        return self.tex(self.robot.q[i - 1])


RENDERERS: dict[str, Callable[[Context, Any], list[Block]]] = {}


def renders(*kinds: str):
    def register(fn):
        for k in kinds:
            RENDERERS[k] = fn
        return fn
    return register


def generic(ctx: Context, step) -> list[Block]:
    """Any kind: its heading (or 'kind (index)'), its sentence and `symbol = value`."""
    out = ctx.lead(step)
    sym = step_symbol(step.kind, step.index, ctx.robot, step.parts)
    try:
        value = ctx.tex(step.value)
    except Exception:  # noqa: BLE001 - a value the printer does not know
        value = r"\text{%s}" % re.sub(r"[^A-Za-z0-9 .,:;()=+-]", " ", str(step.value))[:200]
    out.append(Math(f"{sym} = {value}" if sym else value))
    return out


# -- kinematics -------------------------------------------------------------------

def _matrix(ctx, lhs: str, m, name, symmetric: bool = False) -> list[Block]:
    """lhs = m on one line when it fits; else with named elements, listed below.

    `name(r, c)` (0-based) names an element; `lhs` may be a chain (X = Y Z)."""
    return _named(ctx, lhs, m, name, symmetric=symmetric, elements=True)


def _fits(ctx, tex: str) -> bool:
    return visible_width(tex) <= WIDTH

@renders("link_transform")
def _link_transform(ctx, step):
    i = step.index[0]
    return ctx.lead(step) + _matrix(ctx, r"{}^{%d}_{%d}T" % (i - 1, i), step.value,
                                    lambda r, c: r"{}^{%d}_{%d}T_{%d%d}" % (i - 1, i, r + 1, c + 1))


@renders("base_transform")
def _base_transform(ctx, step):
    i = step.index[0]
    if i == 1:      # the first link transform itself
        return []
    return ctx.lead(step) + _matrix(
        ctx, r"{}^{0}_{%d}T = {}^{0}_{%d}T \; {}^{%d}_{%d}T" % (i, i - 1, i - 1, i), step.value,
        lambda r, c: r"{}^{0}_{%d}T_{%d%d}" % (i, r + 1, c + 1))


@renders("tool_transform")
def _tool_transform(ctx, step):
    n = step.index[0] if step.index else ctx.robot.n
    return ctx.lead(step) + _matrix(
        ctx, r"{}^{0}_{\text{tool}}T = {}^{0}_{%d}T \; {}^{%d}_{\text{tool}}T" % (n, n),
        step.value, lambda r, c: r"{}^{0}_{\text{tool}}T_{%d%d}" % (r + 1, c + 1))


# -- links ------------------------------------------------------------------------

def _rotation(ctx, frame: int):
    if frame == 0:
        return sp.eye(3)
    s = ctx.step("base_transform", frame)
    return None if s is None else sp.Matrix(s.value)[:3, :3]


@renders("com_local")
def _com_local(ctx, step):
    i = step.index[0]
    return ctx.lead(step) + [Math(r"\Delta h_{%d} = %s" % (i, _row_T(step.value, ctx.robot)))]


@renders("inertia_com")
def _inertia_com(ctx, step):
    i = step.index[0]
    return ctx.lead(step) + [Math(r"I_{m%d} = %s" % (i, ctx.tex(step.value)))]


@renders("inertia_base")
def _inertia_base(ctx, step):
    i = step.index[0]
    formula = r"{}^{0}_{%d}R \, I_{m%d} \, {}^{0}_{%d}R^{T}" % (i, i, i)
    rows = [r"I_{%d} &= %s" % (i, formula)]
    im = ctx.step("inertia_com", i)
    r = _rotation(ctx, i)
    if im is not None and r is not None and not _zero(im.value):
        product = r"&= %s %s %s" % (ctx.tex(r), ctx.tex(im.value), ctx.tex(r.T))
        if _fits(ctx, product):      # the product written out, where the page holds it
            rows.append(product)
    value = r"&= %s" % ctx.tex(step.value)
    named = named_rows(r"I_{%d}" % i, step.value, ctx.robot,
                       lambda r, c: r"I^{%d}_{%d%d}" % (i, r + 1, c + 1), symmetric=True)
    rows.append(value if len(named) == 1 else r"&= %s" % named[0][1])
    out = ctx.lead(step) + [Math(r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}")]
    if len(named) > 1:
        out.append(Math(aligned(named[1:])))
    return out


@renders("com_base")
def _com_base(ctx, step):
    i = step.index[0]
    rows = [r"h_{%d} &= {}^{0}_{%d}T \, \Delta h_{%d}" % (i, i, i)]
    t, dh = ctx.step("base_transform", i), ctx.step("com_local", i)
    if t is not None and dh is not None:
        product = r"&= %s %s" % (ctx.tex(t.value), ctx.tex(dh.value))
        if _fits(ctx, product):
            rows.append(product)
    rows.append(r"&= %s" % ctx.tex(step.value))
    return ctx.lead(step) + [Math(r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}")]


@renders("joint_axis")
def _joint_axis(ctx, step):
    i = step.index[0]
    xi = step.parts.get("xi", ctx.robot.joints[i - 1].xi)
    frame = i if ctx.robot.convention == "modified" else i - 1
    r = _rotation(ctx, frame)
    z = r"{}^{0}_{%d}R \, i^{3}" % frame
    if r is not None:
        z += r" = %s %s" % (ctx.tex(r), r"\begin{bmatrix} 0 \\ 0 \\ 1 \end{bmatrix}")
    out = ctx.lead(step)
    out.append(Math(r"z^{%d} = %s = %s" % (i, z, ctx.tex(step.value))))
    out.append(Math(r"\xi_{%d} = %d, \quad \xi_{%d} z^{%d} = %s"
                    % (i, xi, i, i, ctx.tex(sp.Matrix(step.value) * xi))))
    return out


@renders("jacobian")
def _jacobian(ctx, step):
    i = step.index[0]
    out = ctx.lead(step)
    full = r"J_{%d} = \begin{bmatrix} A_{%d} \\ B_{%d} \end{bmatrix} = %s" % (
        i, i, i, ctx.tex(step.value))
    if _fits(ctx, full) or "A" not in step.parts:
        out.append(Math(full))
    else:
        out.append(Math(r"J_{%d} = \begin{bmatrix} A_{%d} \\ B_{%d} \end{bmatrix}" % (i, i, i)))
    if "A" in step.parts and "B" in step.parts:
        both = r"A_{%d} = %s \qquad B_{%d} = %s" % (i, ctx.tex(step.parts["A"]), i,
                                                     ctx.tex(step.parts["B"]))
        if _fits(ctx, both):
            out.append(Math(both))
        else:       # the book's A^j_{ki}: element (k, i) of link j's block
            out += _matrix(ctx, r"A_{%d}" % i, step.parts["A"],
                           lambda r, c: r"A^{%d}_{%d%d}" % (i, r + 1, c + 1))
            out += _matrix(ctx, r"B_{%d}" % i, step.parts["B"],
                           lambda r, c: r"B^{%d}_{%d%d}" % (i, r + 1, c + 1))
    return out


@renders("mass_share")
def _mass_share(ctx, step):
    i = step.index[0]
    m = ctx.tex(ctx.robot.joints[i - 1].link.mass)
    formula = r"%s A_{%d}^{T} A_{%d} + B_{%d}^{T} I_{%d} B_{%d}" % (m, i, i, i, i, i)
    return ctx.lead(step) + _matrix(ctx, r"D(%s) = %s" % (ctx.q(i), formula), step.value,
                                    lambda r, c: r"D_{%d%d}(%s)" % (r + 1, c + 1, ctx.q(i)),
                                    symmetric=True)


# -- mass matrix ------------------------------------------------------------------

@renders("mass_matrix")
def _mass_matrix(ctx, step):
    out = ctx.lead(step)
    shares = ctx.derivation.all("mass_share") if ctx.derivation is not None else []
    terms = [r"D(%s)" % ctx.q(s.index[0]) for s in shares]
    arm = [j.armature for j in ctx.robot.joints]
    if any(a != 0 for a in arm):
        terms.append(r"\operatorname{diag}\left(%s\right)" % ", ".join(ctx.tex(a) for a in arm))
        out.append(Para(ctx.word("armature")))
    lhs = "D(q) = " + (" + ".join(terms) + " = " if terms else "")
    D = sp.Matrix(step.value)
    rows = named_rows("D", D, ctx.robot, lambda r, c: "D_{%d%d}" % (r + 1, c + 1),
                      symmetric=True, elements=False, lhs_width=visible_width(lhs))
    out.append(Math(lhs + rows[0][1]))
    pairs = [(r"D_{%d%d}" % (r + 1, c + 1), D[r, c])
             for r in range(D.rows) for c in range(r, D.cols) if not _zero(D[r, c])]
    if pairs:
        out.append(Para(ctx.word("d_elements")))
        out.append(Math(aligned(element_rows(pairs, ctx.robot))))
    return out


def _named(ctx, lhs: str, m, entry, symmetric: bool = False, elements: bool = False
           ) -> list[Block]:
    """lhs = m, a wide matrix with named elements (listed below it when `elements`)."""
    rows = named_rows(lhs, m, ctx.robot, entry, symmetric=symmetric, elements=elements)
    if len(rows) == 1:
        return [Math("%s = %s" % rows[0])]
    out: list[Block] = [Math("%s = %s" % rows[0])]
    out.append(Math(aligned(rows[1:])))
    return out


# -- velocity coupling -------------------------------------------------------------

def _coupling_formula(ctx, i: int, k: int, j: int) -> str:
    qi, qk = ctx.q(i), ctx.q(k)
    if k == i:
        return r"\frac{1}{2} \frac{\partial}{\partial %s} D_{%d%d}" % (qi, i, j)
    return (r"\frac{\partial}{\partial %s} D_{%d%d} - \frac{1}{2} \frac{\partial}{\partial %s}"
            r" D_{%d%d}" % (qk, i, j, qi, k, j))


@renders("coupling")
def _coupling(ctx, step):
    if len(step.index) == 3 and ctx.step("coupling_matrix", step.index[0]) is not None:
        return []       # shown with its matrix
    return generic(ctx, step)


@renders("coupling_matrix")
def _coupling_matrix(ctx, step):
    i = step.index[0]
    elements = [s for s in (ctx.derivation.all("coupling") if ctx.derivation else [])
                if len(s.index) == 3 and s.index[0] == i]
    nonzero = [s for s in elements if not _zero(s.value)]
    entry = ctx.kinds.get("coupling_matrix", {})
    f = ctx.fields(step)
    out: list[Block] = []
    if nonzero:
        out.append(Para(ctx.fmt(entry.get("text"), **f), lead=ctx.fmt(entry.get("heading"), **f)))
        rows = [(r"c^{%d}_{%d%d}" % s.index,
                 "%s = %s" % (_coupling_formula(ctx, *s.index), ctx.tex(s.value)))
                for s in nonzero]
        out.append(Math(aligned(rows)))
        if len(nonzero) < len(elements):
            out.append(Para(ctx.word("others_zero")))
    else:
        out.append(Para(ctx.word("all_zero") if elements else "",
                        lead=ctx.fmt(entry.get("heading"), **f)))
    out += _named(ctx, r"c_{%d}" % i, step.value,
                  lambda k, j: r"c^{%d}_{%d%d}" % (i, k + 1, j + 1), elements=not nonzero)
    return out


# -- Coriolis and centrifugal vector ------------------------------------------------

@renders("coriolis_vector")
def _coriolis_vector(ctx, step):
    robot, n = ctx.robot, ctx.robot.n
    out = ctx.lead(step)
    C = step.value
    matrices = [ctx.step("coupling_matrix", i + 1) for i in range(n)]
    if all(m is not None for m in matrices):
        rows = [" & ".join(velocity_product((k + 1, j + 1), robot) for j in range(n))
                for k in range(n)]
        out.append(Para(ctx.word("velocity_products")))
        out.append(Math(r"\begin{bmatrix} %s \end{bmatrix}" % r" \\ ".join(rows)))
        for i in range(n):
            ci = matrices[i].value
            raw = []
            for k in range(n):
                for j in range(n):
                    if not _zero(ci[k, j]):
                        raw.append(r"+ \left(%s\right) %s" % (
                            ctx.tex(ci[k, j]), velocity_product((k + 1, j + 1), robot)))
            if not raw:
                out.append(Math(r"C_{%d} = 0" % (i + 1)))
                continue
            grouped = []
            for key, c in velocity_monomials(C[i], robot):
                if key:
                    coeff = ctx.tex(c)
                    sign = "+ "
                    if sp.sympify(c).could_extract_minus_sign():
                        sign, coeff = "- ", ctx.tex(-c)
                    grouped.append(r"%s\left[%s\right] %s" % (sign, coeff,
                                                              velocity_product(key, robot)))
                else:
                    grouped += signed_terms(c, robot)
            final = signed_terms(C[i], robot)
            parts = [raw]
            for p in (grouped, final):
                if p and " ".join(p) != " ".join(parts[-1]):
                    parts.append(p)
            out.append(Para(ctx.word("coriolis_element", i=i + 1)))
            out.append(Math(_chain(r"C_{%d}" % (i + 1), parts)))
    out += _named(ctx, r"C(q,\dot{q})", C, lambda r, c: "C_{%d}" % (r + 1),
                  elements=not all(m is not None for m in matrices))
    return out


@renders("coriolis_matrix")
def _coriolis_matrix(ctx, step):
    return ctx.lead(step) + _named(ctx, r"N(q,\dot{q})", step.value,
                                   lambda r, c: "N_{%d%d}" % (r + 1, c + 1), elements=True)


# -- gravity ----------------------------------------------------------------------

@renders("gravity_axis")
def _gravity_axis(ctx, step):
    robot = ctx.robot
    out: list[Block] = []
    if "gravity_axis" not in ctx.seen:
        ctx.seen.add("gravity_axis")
        out.append(Para(ctx.word("gravity_vector") + " $g = %s$" % _row_T(robot.gravity, robot)))
    i, axis = step.index[0], step.index[1]
    name = step.parts.get("axis", "XYZ"[axis - 1])
    g = step.parts.get("g", robot.gravity[axis - 1])
    out += ctx.lead(step)
    symbolic, substituted = [], []
    for j in range(i, robot.n + 1):
        m = ctx.tex(robot.joints[j - 1].link.mass)
        symbolic.append(r"%s A^{%d}_{%d%d}" % (m, j, axis, i))
        jac = ctx.step("jacobian", j)
        if jac is not None and "A" in jac.parts:
            a = sp.sympify(jac.parts["A"][axis - 1, i - 1])
            if a.is_Atom and not a.could_extract_minus_sign():
                substituted.append(r"%s \cdot %s" % (m, ctx.tex(a)))
            else:
                substituted.append(r"%s \left(%s\right)" % (m, ctx.tex(a)))
    gt = ctx.tex(g)
    parts = [r"-\left[%s \left(%s\right)\right]" % (gt, " + ".join(symbolic))]
    if len(substituted) == len(symbolic):
        parts.append(r"-\left[%s \left(%s\right)\right]" % (gt, " + ".join(substituted)))
    parts.append(ctx.tex(step.value))
    out.append(Math(_chain(r"%s_{%d}" % (name, i), [[p] for p in parts], width=200)))
    return out


@renders("gravity")
def _gravity(ctx, step):
    robot = ctx.robot
    axes = ctx.derivation.all("gravity_axis") if ctx.derivation is not None else []
    if all(g == 0 for g in robot.gravity):
        out = ctx.lead(step, text=ctx.word("no_gravity"))
    elif axes:
        out = ctx.lead(step, text=ctx.word("gravity_sum"))
        rows = []
        for i in range(robot.n):
            names = [s.parts.get("axis", "XYZ"[s.index[1] - 1]) + "_{%d}" % (i + 1)
                     for s in axes if s.index[0] == i + 1]
            rhs = " + ".join(names) if names else "0"
            rows.append((r"G_{%d}" % (i + 1), "%s = %s" % (rhs, ctx.tex(step.value[i]))))
        out.append(Math(aligned(rows)))
    else:
        out = ctx.lead(step)
    out += _named(ctx, "G(q)", step.value, lambda r, c: "G_{%d}" % (r + 1), elements=not axes)
    return out


# -- friction and torques -------------------------------------------------------------

@renders("friction")
def _friction(ctx, step):
    if _zero(step.value):
        return ctx.lead(step, text=ctx.word("friction_none"))
    entry = ctx.kinds.get("friction", {})
    out = ctx.lead(step, text=ctx.fmt(entry.get("text")) + " " + ctx.word("friction_law"))
    out += _named(ctx, r"b(\dot{q})", step.value, lambda r, c: "b_{%d}" % (r + 1),
                  elements=True)
    return out


@renders("torque")
def _torque(ctx, step):
    out: list[Block] = []
    if "torque" not in ctx.seen:
        out += ctx.lead(step)
        out.append(Math(r"\tau = D(q) \ddot{q} + C(q,\dot{q}) + G(q) + b(\dot{q})"))
    i = step.index[0]
    if ctx.model is not None:
        out.append(Math(aligned(torque_rows(ctx.model, i - 1))))
    else:
        out.append(Math(r"\tau_{%d} = %s" % (i, ctx.tex(step.value))))
    return out


# -- a model kept as shared subexpressions ---------------------------------------------

@renders("subexpressions")
def _subexpressions(ctx, step):
    subs = list(getattr(ctx.model, "subexpressions", None) or [])
    count = len(subs) if subs else step.value
    shown = subs[:MAX_SUBEXPRESSIONS]
    entry = ctx.kinds.get("subexpressions")
    if entry is None:
        return generic(ctx, step)
    f = ctx.fields(step)
    f.update(count=str(count), shown=str(len(shown)))
    out: list[Block] = [Para(ctx.fmt(entry.get("text"), **f),
                             lead=ctx.fmt(entry.get("heading"), **f))]
    if shown:
        # each subexpression is one small operation: printed as recorded, never simplified
        rows = ["%s &= %s" % (ctx.tex(sym), ctx.tex(e)) for sym, e in shown]
        if len(subs) > len(shown):
            rows.append(r"&\;\;\vdots")
        out.append(Math(r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"))
    if isinstance(count, int) and count > len(shown) and shown:
        out.append(Para(ctx.word("subexpressions_more", rest=count - len(shown))))
    return out


# -- the document -------------------------------------------------------------------

def _robot_section(ctx) -> list[Block]:
    robot, L = ctx.robot, ctx.L
    out: list[Block] = [Heading(2, L.SECTIONS["robot"])]
    kinds = "".join("R" if j.type == "revolute" else "P" for j in robot.joints)
    conv = ctx.word("convention_" + robot.convention)
    name = _safe(robot.display_name(L.CODE))           # the file may name it per language
    out.append(Para(ctx.word("summary_line", name=name, n=robot.n, kinds=kinds,
                             convention=conv)))
    modified = robot.convention == "modified"
    if modified:
        cols = [r"\alpha_{i-1}", r"a_{i-1}", r"d_{i}", r"\theta_{i}"]
    else:
        cols = [r"\theta_{i}", r"d_{i}", r"a_{i}", r"\alpha_{i}"]
    header = [ctx.word("col_joint"), ctx.word("col_variable"), ctx.word("col_type"), r"$\xi_{i}$"]
    header += ["$%s$" % c for c in cols]
    rows = []
    for k, (j, q) in enumerate(zip(robot.joints, robot.q), start=1):
        d = q + j.offset if j.type == "prismatic" else j.d
        th = q + j.offset if j.type == "revolute" else j.theta
        vals = [j.alpha, j.a, d, th] if modified else [th, d, j.a, j.alpha]
        rows.append([str(k), "$%s$" % ctx.tex(q), ctx.word(j.type), str(j.xi)]
                    + ["$%s$" % ctx.tex(v) for v in vals])
    out.append(Table(header, rows, caption=ctx.word("dh_table")))

    friction = any(j.viscous != 0 or j.coulomb != 0 for j in robot.joints)
    header = [ctx.word("col_joint"), ctx.word("col_mass"), ctx.word("col_com"),
              ctx.word("col_inertia")]
    if friction:
        header.append(ctx.word("col_friction") + r" $b_{vi}, f_{ci}$")
    rows = []
    for k, j in enumerate(robot.joints, start=1):
        inertia = sp.Matrix(j.link.inertia)
        if inertia.is_diagonal():
            it = r"\operatorname{diag}\left(%s\right)" % ", ".join(
                ctx.tex(inertia[r, r]) for r in range(3))
        else:
            it = ctx.tex(inertia)
        row = [str(k), "$%s$" % ctx.tex(j.link.mass), "$%s$" % _row_T(j.link.com, robot),
               "$%s$" % it]
        if friction:
            row.append("$%s, %s$" % (ctx.tex(j.viscous), ctx.tex(j.coulomb)))
        rows.append(row)
    out.append(Table(header, rows, caption=ctx.word("link_table")))
    out.append(Para(ctx.word("gravity_vector") + " $g = %s$" % _row_T(robot.gravity, robot)))
    if robot.tool is not None:
        out.append(Para(ctx.word("tool") + r" $p = %s$, $(\text{roll}, \text{pitch}, \text{yaw})"
                        r" = %s$" % (_row_T(robot.tool.xyz, robot), _row_T(robot.tool.rpy, robot))))
    if robot.values:
        vals = sorted(robot.values.items(), key=lambda kv: kv[0].name)
        listed = ", ".join("$%s = %s$" % (ctx.tex(s), "%g" % v) for s, v in vals)
        out.append(Para(ctx.word("values") + " " + listed + "."))
    return out


def _safe(text: str) -> str:
    """Plain text that may be placed among $...$ math: no dollar signs."""
    return str(text).replace("$", "\uff04")


def blocks(model, lang: str = "en") -> list[Block]:
    """The report as language-neutral blocks (written out by markdown.py, latex.py, html.py).

    Subexpressions are shown numbered x_1, x_2, … in order, without the gaps left by
    the ones the model does not need."""
    robot = model.robot if hasattr(model, "robot") else getattr(model, "robot", None)
    subs = getattr(model, "subexpressions", None) or []
    from .notation import printer_for
    printer = printer_for(robot)
    printer.renames = {s: "x%d" % (k + 1) for k, (s, _) in enumerate(subs)}
    try:
        return _blocks(model, lang)
    finally:
        printer.renames = {}


def _blocks(model, lang: str) -> list[Block]:
    L = _lang.get(lang)
    derivation = getattr(model, "derivation", None)
    if hasattr(model, "steps") and not hasattr(model, "D"):     # a bare Derivation
        derivation, model = model, None
    robot = model.robot if model is not None else derivation.robot
    method = getattr(model, "method", None) or getattr(derivation, "method", "")
    ctx = Context(model, derivation, robot, L, method)

    out: list[Block] = [Heading(1, ctx.fmt(L.TITLE, robot=_safe(robot.display_name(lang)))),
                        Para(ctx.fmt(L.SUBTITLE, method=L.METHODS.get(method, method)),
                             style="subtitle"),
                        Para(ctx.intro())]
    out += _robot_section(ctx)

    section, link = None, None
    for step in (derivation or []):
        key = SECTION_OF.get(step.kind, "steps")
        if key != section:
            section, link = key, None
            out.append(Heading(2, L.SECTIONS.get(key, key)))
            if ctx.section_text.get(key):
                out.append(Para(ctx.section_text[key]))
        if step.kind in LINK_KINDS and step.index and step.index[0] != link:
            link = step.index[0]
            joint = robot.joints[link - 1]
            out.append(Heading(3, ctx.word("link_heading", i=link, q=ctx.q(link),
                                           type=ctx.word(joint.type))))
        out += RENDERERS.get(step.kind, generic)(ctx, step)

    if model is not None and ctx.recursive and robot.n > 1:
        from .closed import closed_blocks
        out += closed_blocks(ctx)
    if model is not None:
        out.append(Heading(2, L.SECTIONS["summary"]))
        out.append(Para(ctx.word("summary_text")))
        out.append(Math(r"\tau = D(q) \ddot{q} + C(q,\dot{q}) + G(q) + b(\dot{q})"))
        out.append(Math(model_latex(model, torques=False)))
    # long sums broken over aligned rows: every format's page is about 80 characters wide
    out = [Math(fit(b.tex)) if isinstance(b, Math) else b for b in out]
    source = getattr(robot, "source", None)
    if source:
        out.append(Para(ctx.word("generated", source=_safe(Path(str(source)).name)),
                        style="footer"))
    return out


# -- public API -------------------------------------------------------------------------

def render(model, lang: str = "en", fmt: str = "md") -> str:
    """The whole step-by-step derivation of `model` as Markdown, LaTeX or HTML text.

    lang: "en" or "tr"; fmt: "md" (GitHub math), "tex" (standalone pdflatex
    document) or "html" (one self-contained page, formulas as MathML).
    """
    fmt = fmt.lower().lstrip(".")
    fmt = {"markdown": "md", "latex": "tex", "htm": "html"}.get(fmt, fmt)
    if fmt not in FORMATS:
        raise ValueError(f"unknown report format {fmt!r} (use {', '.join(FORMATS)})")
    L = _lang.get(lang)
    bs = blocks(model, lang)
    if fmt == "md":
        return to_markdown(bs)
    if fmt == "tex":
        return to_latex(bs, L)
    return to_html(bs, L)


def write(model, path, lang: str = "en", fmt: str | None = None) -> Path:
    """Render and write to `path` (UTF-8); the format defaults to the file's suffix."""
    path = Path(path)
    if fmt is None:
        fmt = path.suffix.lstrip(".") or "md"
    path.write_text(render(model, lang=lang, fmt=fmt), encoding="utf-8")
    return path


__all__ = ["render", "write", "blocks", "RENDERERS", "SECTION_OF", "generic", "renders",
           "Heading", "Para", "Math", "Table", "FORMATS", "to_markdown", "to_latex", "to_html"]
