"""The LaTeX writer: a standalone pdflatex document (amsmath, babel for Turkish)."""
from __future__ import annotations

from .elements import Block, Heading, Math, Para, Table
from .elements import split_inline as _split


_TEX_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "#": r"\#", "_": r"\_",
                "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
                "\uff04": r"\$"}


def _tex_text(text: str) -> str:
    out = []
    for is_math, piece in _split(text):
        if is_math:
            out.append("$%s$" % piece)
        else:
            out.append("".join(_TEX_SPECIAL.get(ch, ch) for ch in piece))
    return "".join(out)


def _tex_preamble(L, title: str) -> str:
    babel = ""
    if L.CODE == "tr":
        # babel's Turkish makes = : ! active; shorthands=off keeps \resizebox{..}{!} working
        babel = "\\IfFileExists{turkish.ldf}{\\usepackage[shorthands=off,turkish]{babel}}{}\n"
    return (
        "\\documentclass[a4paper,11pt]{article}\n"
        "\\usepackage[utf8]{inputenc}\n"
        "\\usepackage[T1]{fontenc}\n"
        "\\usepackage{lmodern}\n"      # vector (Type 1) fonts, not bitmap Type 3
        + babel +
        "\\usepackage{amsmath}\n"
        "\\usepackage{amssymb}\n"
        "\\usepackage{graphicx}\n"
        "\\IfFileExists{geometry.sty}{\\usepackage[margin=2cm]{geometry}}{}\n"
        "\\setlength{\\parindent}{0pt}\n"
        "\\setlength{\\parskip}{0.5em}\n"
        "\\allowdisplaybreaks\n"
        "% a display formula, shrunk to the line width when it is wider\n"
        "\\newsavebox{\\rdbox}\n"
        "\\newcommand{\\rdmath}[1]{\\par\\noindent"
        "\\sbox{\\rdbox}{$\\displaystyle #1$}%\n"
        "  \\ifdim\\wd\\rdbox>\\linewidth\\typeout{robodyn: display shrunk from \\the\\wd\\rdbox}%\n"
        "  \\resizebox{\\linewidth}{!}{\\usebox{\\rdbox}}%\n"
        "  \\else\\makebox[\\linewidth]{\\usebox{\\rdbox}}\\fi\\par}\n"
        "\\newcommand{\\rdfit}[1]{\\par\\noindent\\sbox{\\rdbox}{#1}%\n"
        "  \\ifdim\\wd\\rdbox>\\linewidth\\resizebox{\\linewidth}{!}{\\usebox{\\rdbox}}%\n"
        "  \\else\\makebox[\\linewidth]{\\usebox{\\rdbox}}\\fi\\par}\n"
        "\\begin{document}\n"
    )


def to_latex(bs: list[Block], L) -> str:
    title = next((b.text for b in bs if isinstance(b, Heading) and b.level == 1), "")
    parts = [_tex_preamble(L, title)]
    for b in bs:
        if isinstance(b, Heading):
            if b.level == 1:
                parts.append("\\begin{center}{\\LARGE\\bfseries %s}\\end{center}" % _tex_text(b.text))
            else:
                cmd = {2: "section", 3: "subsection"}.get(b.level, "subsubsection")
                parts.append("\\%s{%s}" % (cmd, _tex_text(b.text)))
        elif isinstance(b, Para):
            text = _tex_text(b.text)
            if b.style == "subtitle":
                parts.append("\\begin{center}{\\large %s}\\end{center}" % text)
                continue
            if b.style == "footer":
                parts.append("\\vfill{\\small\\itshape %s}" % text)
                continue
            if b.lead:
                text = ("\\textbf{%s.} %s" % (_tex_text(b.lead).rstrip("."), text)).rstrip()
            if text:
                parts.append(text + "\n")
        elif isinstance(b, Math):
            parts.append("\\rdmath{%s}" % " ".join(b.tex.split()))
        elif isinstance(b, Table):
            cols = "|" + "|".join("c" for _ in b.header) + "|"
            lines = []
            if b.caption:
                lines.append("\\textbf{%s}\n" % _tex_text(b.caption))
            lines.append("\\rdfit{\\begin{tabular}{%s}\\hline" % cols)
            lines.append(" & ".join(_tex_text(h) for h in b.header) + " \\\\ \\hline")
            for r in b.rows:
                lines.append(" & ".join(_tex_text(c) for c in r) + " \\\\ \\hline")
            lines.append("\\end{tabular}}")
            parts.append("\n".join(lines))
    parts.append("\\end{document}\n")
    return "\n\n".join(parts)


__all__ = ["to_latex"]
