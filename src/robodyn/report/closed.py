"""Closed forms of an arm reported in its recursive form (beyond 3 joints).

A 6-joint arm's expanded D, G and τ run to thousands of terms, which is why its
report shows the recursion. Many entries are still short (D66 = I6zz, G6, the
wrist's D entries): those are printed here in the book's product form, and the
others are named with their size, so the reader knows where the recursive form
is the one to read.
"""
from __future__ import annotations

import sympy as sp

from .elements import Block, Heading, Math, Para
from .notation import aligned, latex

# an entry whose textbook text is at most this long is printed (about four rows)
READABLE_CHARS = 320


def closed_blocks(ctx) -> list[Block]:
    from ..derive import AUTO_RECURSIVE_MIN_JOINTS, AUTO_TERM_BUDGET
    from ..derive.newton_euler import newton_euler
    from ..derive.textbook import poly_textbook, textbook_text
    from ..derive.trigpoly import ExpressionTooLarge, TrigPoly, term_budget
    robot = ctx.robot
    out: list[Block] = [Heading(2, ctx.word("closed_heading"))]
    full = None
    if robot.n < AUTO_RECURSIVE_MIN_JOINTS:
        try:
            with term_budget(AUTO_TERM_BUDGET):
                full = newton_euler(robot)
        except ExpressionTooLarge:
            full = None
    if full is None or full.polys is None:
        out.append(Para(ctx.word("closed_none", budget=f"{AUTO_TERM_BUDGET:,}")))
        return out
    out.append(Para(ctx.word("closed_text")))
    P, group, n = full.polys, robot.inertial_symbols, robot.n
    ctx_ = P["D"][0][0].ctx
    rows, long = [], []

    def entry(name: str, poly: TrigPoly, extra=sp.S.Zero):
        if poly.is_zero() and extra == 0:
            return
        text = textbook_text(poly, group)
        if len(text) <= READABLE_CHARS:
            rows.append((name, latex(poly_textbook(poly, group) + extra, robot)))
        else:
            long.append("$%s$ (%d)" % (name, poly.count()))

    for i in range(n):
        for j in range(i, n):
            entry("D_{%d%d}" % (i + 1, j + 1), P["D"][i][j])
    for i in range(n):
        entry("G_{%d}" % (i + 1), P["G"][i][0])
    for i in range(n):
        tau = TrigPoly(ctx_)
        for j in range(n):
            if P["D"][i][j].terms:
                tau._add_in_place(P["D"][i][j] * ctx_.poly(robot.qdd[j]))
        tau._add_in_place(P["C"][i][0])
        tau._add_in_place(P["G"][i][0])
        entry(r"\tau_{%d}" % (i + 1), tau, full.b[i])
    if rows:
        out.append(Math(aligned(rows)))
    if long:
        out.append(Para(ctx.word("closed_long", names=", ".join(long))))
    return out
