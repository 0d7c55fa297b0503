"""The expected value of each checkable quantity, from the model and the book's steps."""
from __future__ import annotations

import sympy as sp

from .answers import WHOLE, is_scalar

# quantity -> the derivation step that records it (Lagrange-Euler, lagrange.py)
STEP_OF = {"D_": "mass_share", "c": "coupling_matrix", "h": "com_base", "J": "jacobian",
           "A": "jacobian", "B": "jacobian", "I": "inertia_base", "T0": "base_transform",
           "T": "link_transform"}


class Expected:
    """Expected values of one model; the book's intermediate steps come from its
    Lagrange-Euler derivation (derived once more when the model came from another method)."""

    def __init__(self, model):
        self.model = model.inlined() if model.subexpressions else model
        self.robot = model.robot
        self._steps = model.derivation if model.method == "lagrange" else None

    @property
    def steps(self):
        if self._steps is None:
            from ..derive import derive
            self._steps = derive(self.robot, "lagrange").derivation
        return self._steps

    def value(self, quantity: str, index: tuple[int, ...]):
        m = self.model
        if quantity in WHOLE:
            whole = {"D": m.D, "N": m.N, "C": m.C, "G": m.G, "b": m.b, "tau": m.tau}[quantity]
            if not index:
                return sp.ImmutableMatrix(whole)
            return whole[index[0] - 1, index[1] - 1] if len(index) == 2 else whole[index[0] - 1]
        if quantity == "c" and is_scalar(quantity, index):
            i, k, j = index
            return self.steps.get("coupling_matrix", i).value[k - 1, j - 1]
        step = self.steps.get(STEP_OF[quantity], *index)
        if quantity in ("A", "B"):
            return sp.ImmutableMatrix(step.parts[quantity])
        return sp.ImmutableMatrix(step.value)

    def tau_parts(self, i: int) -> list[tuple[str, sp.Expr]]:
        """The parts of τ_i by name: D_ij q̈_j, C_i, G_i, b_i (the nonzero ones)."""
        m, n = self.model, self.model.n
        parts = [(f"D{i}{j + 1}*{m.qdd[j].name}", m.D[i - 1, j] * m.qdd[j]) for j in range(n)]
        parts += [(f"C{i}", m.C[i - 1]), (f"G{i}", m.G[i - 1]), (f"b{i}", m.b[i - 1])]
        return [(name, e) for name, e in parts if e != 0]
