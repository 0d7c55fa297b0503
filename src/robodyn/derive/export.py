"""DynamicModel -> the JSON object of `robodyn derive --json` (docs/cli.md)."""
from __future__ import annotations

import sympy as sp
from sympy.printing.str import StrPrinter

from .textbook import LARGE_MODEL_TERMS, model_forms, model_terms, textbook_text


class _Printer(StrPrinter):
    """sstr with numbers as a person writes them: 0.108, not 0.108000000000000
    (the shortest text that reads back as the same double)."""

    def _print_Float(self, expr):
        x = float(expr)
        return str(int(x)) if x == int(x) and abs(x) < 1e15 else repr(x)


_PRINTER = _Printer({"order": "none"})


def expr_text(e) -> str:
    """A string `sympy.sympify` parses back to the same expression."""
    return _PRINTER.doprint(sp.sympify(e))


def model_to_json(model, lang: str | None = None) -> dict:
    """The JSON object; `lang` ("tr", "en") picks the robot's name where the file gives both."""
    out = _rename_keywords(_model_to_json(model), model)
    out["robot"] = model.robot.display_name(lang)
    return out


def _rename_keywords(out: dict, model) -> dict:
    """A parameter named like a Python keyword (`lambda`) is a plain symbol in robot files,
    but `sympify` cannot read it back: write it as `lambda_` and say so under "renamed"."""
    import keyword
    import re
    names = [p.name for p in model.parameters if keyword.iskeyword(p.name)]
    if not names:
        return out
    pattern = re.compile(r"\b(" + "|".join(map(re.escape, names)) + r")\b")

    def fix(x):
        if isinstance(x, str):
            return pattern.sub(lambda m: m.group(1) + "_", x)
        if isinstance(x, list):
            return [fix(y) for y in x]
        return x
    for key, value in out.items():
        if key not in ("robot", "method", "convention", "form"):
            out[key] = fix(value)
    out["renamed"] = {n + "_": n for n in names}
    return out


def _model_to_json(model) -> dict:
    n = model.n
    if model_terms(model) > LARGE_MODEL_TERMS:
        return _json_from_polys(model)
    # the textbook's forms (cθ1 cθ23, s²θ2, squares) of the exact polynomials, when known
    forms = model_forms(model) or {"D": model.D, "C": model.C, "N": model.N, "G": model.G}
    D, C, N, G = forms["D"], forms["C"], forms["N"], forms["G"]
    out = {
        "robot": model.robot.name,
        "method": model.method,
        "convention": model.robot.convention,
        "q": [s.name for s in model.q],
        "qd": [s.name for s in model.qd],
        "qdd": [s.name for s in model.qdd],
        "parameters": [s.name for s in model.parameters],
        "form": "recursive" if model.subexpressions else "expanded",
    }
    if model.subexpressions:
        out["subexpressions"] = [[s.name, expr_text(e)] for s, e in model.subexpressions]
    out.update({
        "D": [[expr_text(D[i, j]) for j in range(n)] for i in range(n)],
        "C": [expr_text(c) for c in C],
        "coriolis_matrix": [[expr_text(N[i, j]) for j in range(n)] for i in range(n)],
        "G": [expr_text(g) for g in G],
        "friction": [expr_text(b) for b in model.b],
        "tau": [expr_text(sum((D[i, j] * model.qdd[j] for j in range(n)), sp.S.Zero)
                          + C[i] + G[i] + model.b[i]) for i in range(n)],
    })
    return out


def _json_from_polys(model) -> dict:
    n, group = model.n, model.robot.inertial_symbols
    P = model.polys
    text = lambda p: textbook_text(p, group)  # noqa: E731
    D = [[text(P["D"][i][j]) for j in range(n)] for i in range(n)]
    C = [text(P["C"][i][0]) for i in range(n)]
    G = [text(P["G"][i][0]) for i in range(n)]
    b = [expr_text(x) for x in model.b]
    tau = []
    for i in range(n):
        parts = [_times(D[i][j], model.qdd[j].name) for j in range(n) if D[i][j] != "0"]
        parts += [x for x in (C[i], G[i], b[i]) if x != "0"]
        tau.append(" + ".join(parts).replace("+ -", "- ") or "0")
    return {
        "robot": model.robot.name, "method": model.method, "convention": model.robot.convention,
        "q": [s.name for s in model.q], "qd": [s.name for s in model.qd],
        "qdd": [s.name for s in model.qdd], "parameters": [s.name for s in model.parameters],
        "form": "expanded", "D": D, "C": C,
        "coriolis_matrix": [[text(P["N"][i][j]) for j in range(n)] for i in range(n)],
        "G": G, "friction": b, "tau": tau,
    }


def _times(coeff: str, name: str) -> str:
    """coeff*qdd without brackets around a single factor (I1yy*theta1_dd, not (I1yy)*…)."""
    simple = all(ch.isalnum() or ch in "_*." for ch in coeff.lstrip("-"))
    return f"{coeff}*{name}" if simple else f"({coeff})*{name}"
