"""Derivation -> Markdown / LaTeX / HTML / terminal text."""
from ..registry import provides
from .render import render, write


@provides("model.text")
def _model_text(model) -> str:
    from .terminal import model_text
    return model_text(model)


@provides("model.latex")
def _model_latex(model) -> str:
    from .notation import model_latex
    return model_latex(model)


__all__ = ["render", "write"]
