"""Display formulas that fit the page: long sums broken over aligned rows.

`fit(tex)` takes one display formula (a plain `lhs = rhs`, or an `aligned` block)
and breaks every row wider than WIDTH characters shown at a top-level `+`, `−` or
`=` (never inside a matrix or a subscript). A break inside brackets is allowed:
that bracket pair is then written with fixed-size delimiters (\\bigl( … \\bigr)),
which LaTeX and MathML can split across rows, where \\left( … \\right) cannot.
Continuation rows start under the first row's right-hand side (`&\\quad + …`).
"""
from __future__ import annotations

import re

from .notation import visible_width as _flat_width


_MATRIX = re.compile(r"\\begin\{bmatrix\}(.*?)\\end\{bmatrix\}", re.S)


def visible_width(tex: str) -> int:
    """Characters shown on the widest line: a matrix counts as its widest row."""
    def row_width(m):
        rows = m.group(1).split(r"\\")
        w = max(sum(_flat_width(c) + 2 for c in r.split("&")) for r in rows)
        return "x" * w
    return _flat_width(_MATRIX.sub(row_width, tex))

# characters shown per row: an A4 page with 2 cm margins at 11 pt holds about 80, a
# 1000 px window about 100; the estimate (visible_width) is rough, hence the margin
WIDTH = 66

_BEGIN, _END = r"\begin{aligned}", r"\end{aligned}"
_COMMAND = re.compile(r"\\[A-Za-z]+")


def _scan(tex: str):
    """Top-level break candidates of `tex`: [(position, kind, open_lefts)] with kind '+' or
    '=' and the positions of the \\left delimiters open there."""
    out = []
    brace = env = 0
    lefts: list[int] = []
    i, n = 0, len(tex)
    while i < n:
        ch = tex[i]
        if ch == "\\":
            m = _COMMAND.match(tex, i)
            name = m.group() if m else tex[i:i + 2]
            if name == r"\begin":
                env += 1
            elif name == r"\end":
                env -= 1
            elif name == r"\left":
                lefts.append(i)
            elif name == r"\right" and lefts:
                lefts.pop()
            i += len(name)
            continue
        if ch == "{":
            brace += 1
        elif ch == "}":
            brace -= 1
        elif brace == 0 and env == 0 and ch in "+-=" and tex[i - 1:i] == " " \
                and tex[i + 1:i + 2] == " " and i > 0:
            out.append((i - 1, "=" if ch == "=" else "+", tuple(lefts)))
        i += 1
    return out


def _pairs(tex: str) -> dict[int, int]:
    """\\left position -> matching \\right position."""
    stack, out = [], {}
    for m in re.finditer(r"\\left(?![A-Za-z])|\\right(?![A-Za-z])", tex):
        if m.group().startswith(r"\left"):
            stack.append(m.start())
        elif stack:
            out[stack.pop()] = m.start()
    return out


def break_rhs(rhs: str, width: int = WIDTH, first: int | None = None) -> list[tuple[str, str]]:
    """[(op, text)] rows of a right-hand side: op '' for the first, '+' or '=' after a break."""
    if visible_width(rhs) <= (first or width):
        return [("", rhs)]
    cands = _scan(rhs)
    if not cands:
        return [("", rhs)]
    cuts, start, limit = [], 0, first or width
    fitting: list = []          # candidates after `start` that keep the row within the limit
    for pos, kind, lefts in cands + [(len(rhs), "", ())]:
        if visible_width(rhs[start:pos]) > limit and fitting:
            # the break least deep in brackets, the furthest of those, unless it is short
            best = fitting[-1]
            shallow = min(len(c[2]) for c in fitting)
            for c in reversed(fitting):
                if len(c[2]) == shallow:
                    if visible_width(rhs[start:c[0]]) >= 0.5 * limit:
                        best = c
                    break
            cuts.append(best)
            start, limit = best[0] + 1, width
            fitting = [c for c in fitting if c[0] > best[0]]
        fitting.append((pos, kind, lefts))
    if not cuts:
        return [("", rhs)]
    # brackets that a break falls inside become fixed-size ones
    pairs = _pairs(rhs)
    soften = {p for _, _, lefts in cuts for p in lefts}
    marks = {}
    for p in soften:
        marks[p] = (r"\left", r"\bigl")
        if p in pairs:
            marks[pairs[p]] = (r"\right", r"\bigr")
    pieces, last = [], 0
    bounds = [0] + [c[0] for c in cuts] + [len(rhs)]
    kinds = [""] + [c[1] for c in cuts]
    for (a, b), kind in zip(zip(bounds, bounds[1:]), kinds):
        text = rhs[a:b]
        for p in sorted((p for p in marks if a <= p < b), reverse=True):
            old, new = marks[p]
            q = p - a
            text = text[:q] + new + text[q + len(old):]
        text = text.strip()
        if kind == "=" and text.startswith("= "):
            text = text[2:]
        pieces.append((kind, text))
    return pieces


def _split_rows(body: str) -> list[str]:
    """Rows of an aligned body, split at top-level \\\\ (not those of a matrix inside)."""
    rows, depth, start, i = [], 0, 0, 0
    while i < len(body):
        if body.startswith(r"\begin{", i):
            depth += 1
        elif body.startswith(r"\end{", i):
            depth -= 1
        elif depth == 0 and body.startswith(r"\\", i):
            rows.append(body[start:i])
            start = i + 2
            i += 2
            continue
        i += 1
    rows.append(body[start:])
    return [r.strip() for r in rows]


def _top_amp(row: str) -> int:
    depth = brace = 0
    for i, ch in enumerate(row):
        if row.startswith(r"\begin{", i):
            depth += 1
        elif row.startswith(r"\end{", i):
            depth -= 1
        elif ch == "{" and row[i - 1:i] != "\\":
            brace += 1
        elif ch == "}" and row[i - 1:i] != "\\":
            brace -= 1
        elif ch == "&" and depth == 0 and brace == 0 and row[i - 1:i] != "\\":
            return i
    return -1


def _top_equals(tex: str) -> int:
    for pos, kind, _ in _scan(tex):
        if kind == "=":
            return pos
    return -1


def fit(tex: str, width: int = WIDTH) -> str:
    """The display formula with every row no wider than `width` where a break exists."""
    tex = tex.strip()
    if tex.startswith(_BEGIN) and tex.endswith(_END) and tex.count(_BEGIN) == 1:
        rows = _split_rows(tex[len(_BEGIN):-len(_END)])
    else:
        if visible_width(tex) <= width or r"\begin{aligned}" in tex:
            return tex
        eq = _top_equals(tex)
        if eq < 0:
            return tex
        rows = ["%s &= %s" % (tex[:eq].strip(), tex[eq + 3:].strip())]
    out = []
    changed = False
    lhs_w = 0
    for row in rows:
        amp = _top_amp(row)
        if amp < 0:
            out.append(row)
            continue
        lhs, rest = row[:amp].strip(), row[amp + 1:].strip()
        if rest.startswith("="):
            op, rhs = "&=", rest[1:].strip()
        elif rest.startswith(r"\quad"):
            op, rhs = r"&\quad", rest[len(r"\quad"):].strip()
        else:
            op, rhs = "&", rest
        if lhs:
            lhs_w = visible_width(lhs)
        pieces = break_rhs(rhs, width, first=max(width - lhs_w, 24))
        if len(pieces) > 1:
            changed = True
        for k, (kind, text) in enumerate(pieces):
            if k == 0:
                out.append(("%s %s %s" % (lhs, op, text)).strip())
            elif kind == "=":
                out.append("&= %s" % text)
            else:
                out.append(r"&\quad %s" % text)
    if not changed and not tex.startswith(_BEGIN):
        return tex
    return _BEGIN + " " + r" \\ ".join(out) + " " + _END


__all__ = ["fit", "break_rhs", "WIDTH"]
