"""What a robot is: joints, links, frames and parameter values. No dynamics here.

A `Robot` is immutable. Every quantity is a SymPy expression, so one type
covers the textbook's fully symbolic arms and concrete numeric ones alike.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping

import sympy as sp

from ..registry import call

REVOLUTE = "revolute"
PRISMATIC = "prismatic"
JOINT_TYPES = (REVOLUTE, PRISMATIC)
CONVENTIONS = ("modified", "standard")


@dataclass(frozen=True)
class Link:
    """The rigid body a joint moves: mass, centre of mass and inertia about it.

    `com` and `inertia` are expressed in the link's own DH frame (frame i).
    """
    mass: sp.Expr
    com: sp.ImmutableMatrix          # 3x1
    inertia: sp.ImmutableMatrix      # 3x3, about the COM, link-frame axes


@dataclass(frozen=True)
class Joint:
    """One DH row plus the link it moves.

    The joint's own variable replaces `theta` (revolute) or `d` (prismatic);
    `offset` is added to the variable.
    """
    name: str
    type: str
    alpha: sp.Expr
    a: sp.Expr
    d: sp.Expr
    theta: sp.Expr
    offset: sp.Expr
    link: Link
    viscous: sp.Expr = sp.S.Zero
    coulomb: sp.Expr = sp.S.Zero
    armature: sp.Expr = sp.S.Zero

    @property
    def xi(self) -> int:
        """The book's joint-type variable: 1 revolute, 0 prismatic."""
        return 1 if self.type == REVOLUTE else 0


@dataclass(frozen=True)
class Tool:
    xyz: sp.ImmutableMatrix          # 3x1, in the last link frame
    rpy: sp.ImmutableMatrix          # 3x1, roll-pitch-yaw (X then Y then Z, fixed axes)


@dataclass(frozen=True)
class Robot:
    name: str
    convention: str
    gravity: sp.ImmutableMatrix      # 3x1 gravity ACCELERATION in the base frame
    joints: tuple[Joint, ...]
    tool: Tool | None = None
    values: Mapping[sp.Symbol, float] = field(default_factory=dict)
    source: str = "<memory>"
    symbols: Mapping[str, sp.Symbol] = field(default_factory=dict)
    validate: Mapping[str, bool] = field(default_factory=dict)   # checks switched off by the file
    names: Mapping[str, str] = field(default_factory=dict)       # the name by language: {"tr": ..}

    def display_name(self, lang: str | None = None) -> str:
        """The robot's name in `lang` ("tr", "en") when the file gives one, else `name`."""
        return self.names.get(lang, self.name) if lang else self.name

    # -- variables ---------------------------------------------------------
    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def q(self) -> tuple[sp.Symbol, ...]:
        return tuple(joint_symbol(j.name) for j in self.joints)

    @property
    def qd(self) -> tuple[sp.Symbol, ...]:
        return tuple(joint_symbol(j.name + "_d") for j in self.joints)

    @property
    def qdd(self) -> tuple[sp.Symbol, ...]:
        return tuple(joint_symbol(j.name + "_dd") for j in self.joints)

    @property
    def xi(self) -> tuple[int, ...]:
        return tuple(j.xi for j in self.joints)

    # -- parameters --------------------------------------------------------
    def expressions(self):
        """Every constant expression of the description, for symbol discovery."""
        yield from self.gravity
        for j in self.joints:
            yield from (j.alpha, j.a, j.d, j.theta, j.offset,
                        j.viscous, j.coulomb, j.armature, j.link.mass)
            yield from j.link.com
            yield from j.link.inertia
        if self.tool is not None:
            yield from self.tool.xyz
            yield from self.tool.rpy

    @property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """Symbols that are not joint variables, sorted by name."""
        found: set[sp.Symbol] = set()
        for e in self.expressions():
            found |= sp.sympify(e).free_symbols
        found -= set(self.q)
        return tuple(sorted(found, key=lambda s: s.name))

    @property
    def is_numeric(self) -> bool:
        return not self.parameters

    @property
    def inertial_symbols(self) -> tuple[sp.Symbol, ...]:
        """Symbols of masses and inertia entries: what the dynamics is linear in."""
        found: set[sp.Symbol] = set()
        for j in self.joints:
            found |= sp.sympify(j.link.mass).free_symbols
            for e in j.link.inertia:
                found |= sp.sympify(e).free_symbols
            found |= sp.sympify(j.armature).free_symbols
        return tuple(sorted(found - set(self.q), key=lambda s: s.name))

    def subs(self, values: Mapping[sp.Symbol | str, float] | None = None,
             *, use_file_values: bool = True) -> "Robot":
        """A copy with symbols replaced by numbers (the file's `values`, then `values`)."""
        table: dict[sp.Symbol, sp.Expr] = {}
        if use_file_values:
            table.update({k: sp.sympify(v) for k, v in self.values.items()})
        for k, v in (values or {}).items():
            sym = self.symbol(k) if isinstance(k, str) else k
            table[sym] = value_expr(v)

        def s(e):
            return sp.sympify(e).xreplace(table) if table else e

        def sm(m):
            return sp.ImmutableMatrix(m.shape[0], m.shape[1], [s(x) for x in m])

        joints = tuple(
            replace(j, alpha=s(j.alpha), a=s(j.a), d=s(j.d), theta=s(j.theta),
                    offset=s(j.offset), viscous=s(j.viscous), coulomb=s(j.coulomb),
                    armature=s(j.armature),
                    link=Link(s(j.link.mass), sm(j.link.com), sm(j.link.inertia)))
            for j in self.joints)
        tool = None if self.tool is None else Tool(sm(self.tool.xyz), sm(self.tool.rpy))
        return replace(self, gravity=sm(self.gravity), joints=joints, tool=tool)

    def symbol(self, name: str) -> sp.Symbol:
        """The symbol this robot uses for `name` (a parameter or joint variable)."""
        if name in self.symbols:
            return self.symbols[name]
        return param_symbol(name)

    def missing_values(self) -> list[str]:
        """Parameters without a number in `values`."""
        known = set(self.values)
        return [p.name for p in self.parameters if p not in known]

    # -- algorithms: doors into the layers above (robodyn.registry) --------------
    def derive(self, method: str = "auto", **kwargs):
        """The closed-form model; 'auto' is the book's Lagrange-Euler up to 3 joints,
        the recursive Newton-Euler beyond (see robodyn.derive)."""
        return call("robot.derive", self, method=method, **kwargs)

    def numeric(self, values: Mapping[sp.Symbol | str, float] | None = None):
        """The recursive algorithms (RNEA, CRBA, LDLᵀ, regressor) on NumPy, batched."""
        return call("robot.numeric", self, values)

    def compile(self, values: Mapping[sp.Symbol | str, float] | None = None, **options):
        """Compiled C dynamics of this robot (no symbolic model needed); see robodyn.codegen."""
        return call("robot.compile", self, values, **options)

    def casadi(self, values: Mapping[sp.Symbol | str, float] | None = None):
        """casadi.Function's of the dynamics; symbols without a value become extra inputs."""
        return call("robot.casadi", self, values)

    def jax(self, values: Mapping[sp.Symbol | str, float] | None = None):
        """Pure JAX functions of the dynamics (jit, vmap, grad accept them)."""
        return call("robot.jax", self, values)

    def standard_parameters(self, values: Mapping[sp.Symbol | str, float] | None = None,
                            numeric: bool = True):
        """(names, π): the ten standard inertial parameters per link (m, m·c, inertia about
        the link frame's origin) plus armature and friction where present; τ = Y π."""
        return call("robot.standard_parameters", self, values, numeric=numeric)

    def base_parameters(self, values: Mapping[sp.Symbol | str, float] | None = None,
                        exact: bool = True):
        """The identifiable combinations π_b = K π of the standard parameters, with the base
        regressor Y P; exact coefficients in the robot's symbols where its numbers allow
        (see robodyn.identify.base)."""
        return call("robot.base_parameters", self, values, exact=exact)

    def __str__(self) -> str:
        kinds = "".join("R" if j.type == REVOLUTE else "P" for j in self.joints)
        return f"Robot {self.name!r}: {self.n} joints ({kinds}), {self.convention} DH"

    def __repr__(self) -> str:
        return f"<{self}>"

    def dh_table(self) -> str:
        rows = [f"{'joint':>8} {'type':>9} {'alpha':>10} {'a':>10} {'d':>10} {'theta':>10}"]
        for j, qi in zip(self.joints, self.q):
            d = qi + j.offset if j.type == PRISMATIC else j.d
            th = qi + j.offset if j.type == REVOLUTE else j.theta
            rows.append(f"{j.name:>8} {j.type:>9} {str(j.alpha):>10} {str(j.a):>10} "
                        f"{str(d):>10} {str(th):>10}")
        return "\n".join(rows)

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{h}</th>" for h in ("joint", "type", "α", "a", "d", "θ", "mass"))
        body = []
        for j, qi in zip(self.joints, self.q):
            d = qi + j.offset if j.type == PRISMATIC else j.d
            th = qi + j.offset if j.type == REVOLUTE else j.theta
            cells = (j.name, j.type, j.alpha, j.a, d, th, j.link.mass)
            body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
        return (f"<p><b>{self.name}</b> ({self.convention} DH)</p>"
                f"<table><tr>{head}</tr>{''.join(body)}</table>")


def value_expr(v) -> sp.Expr:
    """A value given for a parameter: a number, a SymPy expression, or text parsed by the
    robot-file parser (never `sympify`, which would evaluate it)."""
    import numbers
    if isinstance(v, str):
        from .expr import parse_scalar
        return parse_scalar(v)
    if isinstance(v, sp.Basic):
        return v
    if isinstance(v, numbers.Number) and not isinstance(v, bool):
        return sp.sympify(v)
    raise TypeError(f"a parameter value must be a number, got {type(v).__name__}")


def joint_symbol(name: str) -> sp.Symbol:
    """Joint variables and their derivatives: plain symbols (assumptions slow SymPy down 2-3x)."""
    return sp.Symbol(name)


def param_symbol(name: str) -> sp.Symbol:
    """Parameters are plain symbols too, equal to what `sympify` gives back from JSON."""
    return sp.Symbol(name)
