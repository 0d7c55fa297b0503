"""DynamicModel: τ = D(q) q̈ + C(q, q̇) + G(q) + b(q̇), the one type every method returns."""
from __future__ import annotations

from typing import Any, Mapping

import sympy as sp

from ..registry import call
from ..robot.model import Robot


def friction_vector(robot: Robot) -> sp.ImmutableMatrix:
    """b_i(q̇) = b_vi q̇_i + f_ci sign(q̇_i)."""
    return sp.ImmutableMatrix([j.viscous * v + j.coulomb * sp.sign(v)
                               for j, v in zip(robot.joints, robot.qd)])


def sympy_forms(D, C, N, G, group) -> dict:
    """SymPy forms of exact polynomials D, N (n×n) and C, G (n lists), made on first use."""
    from .simplify import common_factor
    from .steps import Lazy
    from .trigpoly import to_sympy_matrix
    return {
        "D": Lazy(lambda: to_sympy_matrix(D, group)),
        "C": Lazy(lambda: sp.ImmutableMatrix([c.to_sympy(group) for c in C])),
        "N": Lazy(lambda: to_sympy_matrix(N, group)),
        # the book's G1 = g(...): factors common to every term pulled out
        "G": Lazy(lambda: sp.ImmutableMatrix([common_factor(g.to_sympy(group)) for g in G])),
        "polys": {"D": D, "C": [[c] for c in C], "N": N, "G": [[g] for g in G]},
    }


def finish(robot: Robot, method: str, rec, forms: dict) -> "DynamicModel":
    """Record friction and each τ_i, and return the model (shared by every method)."""
    from .steps import Lazy
    b = friction_vector(robot)
    rec.add("friction", (), b)
    model = DynamicModel(robot, method, forms["D"], forms["C"], forms["N"], forms["G"], b,
                         derivation=rec, polys=forms["polys"])
    torques = Lazy(lambda: model.tau)
    for i in range(robot.n):
        rec.add("torque", i + 1, Lazy(lambda i=i: torques.get()[i]))
    return model


class DynamicModel:
    """τ = D q̈ + C + G + b, with the Coriolis matrix N (C = N q̇).

    D, C, N, G, b are SymPy matrices. A method may pass them as `Lazy` values
    (converted on first use) and keep its exact trigonometric polynomials in
    `polys` ({"D": n×n, "C": n×1, "N": n×n, "G": n×1} nested lists), from which
    large models are exported to text without building SymPy trees.
    """

    def __init__(self, robot: Robot, method: str, D, C, N, G, b, derivation: Any = None,
                 subexpressions: list | None = None, polys: dict | None = None):
        self.robot, self.method, self.derivation = robot, method, derivation
        self._terms = {"D": D, "C": C, "N": N, "G": G, "b": b}
        self.subexpressions: list[tuple[sp.Symbol, sp.Expr]] = subexpressions or []
        self.polys = polys

    def _term(self, name: str) -> sp.ImmutableMatrix:
        from .steps import Lazy
        value = self._terms[name]
        if isinstance(value, Lazy):
            value = self._terms[name] = value.get()
        return value

    D = property(lambda self: self._term("D"), doc="n x n mass matrix D(q)")
    C = property(lambda self: self._term("C"), doc="n x 1 Coriolis/centrifugal vector C(q, q̇)")
    N = property(lambda self: self._term("N"), doc="n x n Coriolis matrix, C = N q̇")
    G = property(lambda self: self._term("G"), doc="n x 1 gravity torques (holding torque)")
    b = property(lambda self: self._term("b"), doc="n x 1 friction b(q̇)")

    # -- variables ---------------------------------------------------------
    @property
    def n(self) -> int:
        return self.robot.n

    @property
    def q(self):
        return self.robot.q

    @property
    def qd(self):
        return self.robot.qd

    @property
    def qdd(self):
        return self.robot.qdd

    @property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        return self.robot.parameters

    @property
    def tau(self) -> sp.ImmutableMatrix:
        """τ_i = Σ_j D_ij q̈_j + C_i + G_i + b_i, each term kept as derived."""
        n = self.n
        return sp.ImmutableMatrix([
            sum((self.D[i, j] * self.qdd[j] for j in range(n)), sp.S.Zero)
            + self.C[i] + self.G[i] + self.b[i] for i in range(n)])

    @property
    def friction(self) -> sp.ImmutableMatrix:
        return self.b

    # -- derived views -----------------------------------------------------
    def inlined(self) -> "DynamicModel":
        """The same model with subexpressions substituted back (for small models)."""
        if not self.subexpressions:
            return self
        table: dict = {}
        for name, e in self.subexpressions:
            table[name] = e.xreplace(table)
        sub = lambda m: sp.ImmutableMatrix(m.xreplace(table))  # noqa: E731
        return DynamicModel(self.robot, self.method, sub(self.D), sub(self.C), sub(self.N),
                            sub(self.G), sub(self.b), self.derivation)

    @property
    def regressor(self) -> sp.ImmutableMatrix:
        """Y(q, q̇, q̈) with τ = Y π exactly, π = robot.standard_parameters(numeric=False)."""
        from .regressor import symbolic_regressor
        return symbolic_regressor(self.robot)[2]

    def kinetic_energy(self) -> sp.Expr:
        qd = sp.Matrix(self.qd)
        return (qd.T * self.D * qd)[0] / 2

    def numeric(self, values: Mapping[str | sp.Symbol, float] | None = None):
        """Compile to NumPy code (common subexpressions eliminated) with parameter values.

        `values` overrides the robot file's `values`; every parameter needs a number.
        """
        return call("model.numeric", self, values)

    def compile(self, values: Mapping[str | sp.Symbol, float] | None = None, **options):
        """Generated C, compiled and loaded: the NumericDynamics interface, batched in C.

        Falls back to the NumPy recursive kernels (with a warning) without a C compiler.
        """
        return call("model.compile", self, values, **options)

    def to_json(self, lang: str | None = None) -> dict:
        from .export import model_to_json
        return model_to_json(self, lang)

    def check(self, answers, lang: str = "en", shorthand: bool | None = None):
        """Check a student's answers (a mapping, YAML text or a path) against this model:
        a CheckResult with each entry right or wrong, the expected form and a diagnosis."""
        return call("model.check", self, answers, lang=lang, shorthand=shorthand)

    # -- printing ----------------------------------------------------------
    def __str__(self) -> str:
        return call("model.text", self)

    def __repr__(self) -> str:
        return f"<DynamicModel of {self.robot.name!r} by {self.method}, {self.n} joints>"

    def _repr_latex_(self) -> str:
        return "$\\displaystyle " + call("model.latex", self) + "$"
