"""A student's answers file -> entries (key, quantity, indices, the given SymPy value).

Keys name the book's quantities: D11 (or D1_10 beyond nine joints), C1, N12, G1, b1,
tau1, whole D, N, C, G, b, tau; the intermediate steps h2 (4-vector), A1, B1, J1
(3×n, 3×n, 6×n), D_1 (link 1's share of D), c1 (the coupling matrix c_1), c1_23
(one c^1_23), I1 (I_1, base axes), T0_2 (0_2T) and T1_2 (1_2T). Values use the robot
file's expression syntax and the robot's own names (theta1_d, d3_dd), read only by
`robodyn.robot.expr.parse_scalar`. With `shorthand: true` the book's c1, s2, c12, s23
(cos θ1, sin θ2, cos(θ1 + θ2), sin(θ2 + θ3)) are read too.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import sympy as sp

from ..robot.model import REVOLUTE

MAX_TEXT = 1_000_000           # characters of an answers file
MAX_ENTRIES = 1000
MAX_EXPRESSION = 20_000        # characters of one value
MAX_TERMS = 200_000            # an upper bound of the expanded size of one value
OPTION_KEYS = {"shorthand", "robot"}       # robot: a note of which arm, not checked


class AnswerError(ValueError):
    """Bad answers input: one line naming the file, the key and the problem."""


@dataclass(frozen=True)
class Entry:
    key: str
    quantity: str                   # D, N, C, G, b, tau, D_, c, h, A, B, J, I, T0, T
    index: tuple[int, ...]          # 1-based, as in the book
    given: Any                      # sp.Expr or sp.ImmutableMatrix


# key pattern -> quantity; the groups are the indices (two spellings for two indices)
_PAIR = r"(?:(\d)(\d)|(\d+)_(\d+))"
KEY_FORMS = [
    (re.compile(rf"(D|N){_PAIR}"), "pair"),
    (re.compile(r"(C|G|b|tau)(\d+)"), "single"),
    (re.compile(r"(D|N|C|G|b|tau)"), "whole"),
    (re.compile(r"(D_)(\d+)"), "single"),
    (re.compile(r"(c)(\d+)_(\d)(\d)"), "coupling"),
    (re.compile(r"(c|h|A|B|J|I)(\d+)"), "single"),
    (re.compile(r"(T)(\d+)_(\d+)"), "transform"),
]
KEY_HELP = "D11, C1, N12, G1, b1, tau1, D, C, G, h2, A1, B1, J1, D_1, c1, c1_23, I1, T0_2, T1_2"


def parse_key(key: str, n: int) -> tuple[str, tuple[int, ...]]:
    """'D12' -> ('D', (1, 2)); raises AnswerError naming the key."""
    for pattern, form in KEY_FORMS:
        m = pattern.fullmatch(key)
        if not m:
            continue
        quantity, *groups = m.groups()
        index = tuple(int(g) for g in groups if g is not None)
        if form == "transform":
            a, b = index
            if a == 0:
                quantity, index = "T0", (b,)
            elif a == b - 1:
                index = (b,)
            else:
                raise AnswerError(f"key {key!r}: T{a}_{b} is not a link transform "
                                  "(T0_i for 0_iT, or T{i-1}_i for i-1_iT)")
        for i in index:
            if not 1 <= i <= n:
                raise AnswerError(f"key {key!r}: index {i} is outside 1..{n} (the robot has "
                                  f"{n} joints)")
        return quantity, index
    raise AnswerError(f"key {key!r}: not a quantity that can be checked (use {KEY_HELP})")


def read_answers(answers, source: str | None = None) -> tuple[dict, str]:
    """(the mapping, its source name) from a mapping, YAML text or a file path."""
    if isinstance(answers, Mapping):
        return dict(answers), source or "<answers>"
    if isinstance(answers, Path) or (isinstance(answers, str) and "\n" not in answers
                                     and ":" not in answers):
        path = Path(answers)
        try:
            if path.stat().st_size > MAX_TEXT:
                raise AnswerError(f"{path}: larger than {MAX_TEXT // 1000} kB")
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise AnswerError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}") from None
        return _yaml(text, source or str(path)), source or str(path)
    if isinstance(answers, str):
        return _yaml(answers, source or "<answers>"), source or "<answers>"
    raise AnswerError(f"answers: expected a mapping, YAML text or a file, got {type(answers).__name__}")


def _yaml(text: str, source: str) -> dict:
    import yaml
    if len(text) > MAX_TEXT:
        raise AnswerError(f"{source}: larger than {MAX_TEXT // 1000} kB")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        where = getattr(exc, "problem_mark", None)
        line = f" (line {where.line + 1})" if where is not None else ""
        raise AnswerError(f"{source}: not valid YAML{line}: {getattr(exc, 'problem', exc)}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise AnswerError(f"{source}: expected a mapping of keys (D11, C1, ...) to answers")
    return data


def parse_answers(robot, answers, source: str | None = None,
                  shorthand: bool | None = None) -> tuple[list[Entry], str]:
    """Every entry of the answers, parsed; AnswerError names the file and the key."""
    data, source = read_answers(answers, source)
    if shorthand is None:
        shorthand = data.get("shorthand", False)
    if not isinstance(shorthand, bool):
        raise AnswerError(f"{source}: key 'shorthand': expected true or false")
    entries = [(str(k), v) for k, v in data.items() if k not in OPTION_KEYS]
    if len(entries) > MAX_ENTRIES:
        raise AnswerError(f"{source}: more than {MAX_ENTRIES} entries")
    if not entries:
        raise AnswerError(f"{source}: no answers to check (keys such as {KEY_HELP})")
    reader = _Reader(robot, shorthand)
    out = []
    for key, value in entries:
        try:
            quantity, index = parse_key(key, robot.n)
            out.append(Entry(key, quantity, index, reader.value(key, quantity, index, value)))
        except AnswerError as exc:
            raise AnswerError(f"{source}: {exc}") from None
    return out, source


WHOLE = ("D", "N", "C", "G", "b", "tau")


def is_scalar(quantity: str, index: tuple) -> bool:
    """D12, C1, c1_23 are single expressions; D, C, c1, A1, h2 are matrices."""
    return (quantity in WHOLE and bool(index)) or (quantity == "c" and len(index) == 3)


def shape_of(quantity: str, n: int) -> tuple[int, int] | None:
    """(rows, columns) of a matrix quantity; None for a scalar; vectors are columns."""
    return {"D": (n, n), "N": (n, n), "C": (n, 1), "G": (n, 1), "b": (n, 1), "tau": (n, 1),
            "D_": (n, n), "c": (n, n), "h": (4, 1), "A": (3, n), "B": (3, n), "J": (6, n),
            "I": (3, 3), "T0": (4, 4), "T": (4, 4)}.get(quantity)


class _Reader:
    def __init__(self, robot, shorthand: bool):
        self.robot, self.shorthand = robot, shorthand
        self.known = {s.name: s for s in (*robot.q, *robot.qd, *robot.qdd, *robot.parameters)}

    def value(self, key: str, quantity: str, index: tuple, value):
        if is_scalar(quantity, index):
            return self.scalar(key, value)
        return self.matrix(key, quantity, shape_of(quantity, self.robot.n), value)

    def matrix(self, key: str, quantity: str, shape, value) -> sp.ImmutableMatrix:
        rows, cols = shape
        if not isinstance(value, list):
            raise AnswerError(f"{key}: expected a {rows}x{cols} matrix as a list of rows"
                              if cols > 1 else f"{key}: expected a list of {rows} values")
        if cols == 1:
            if quantity == "h" and len(value) == 3:       # h_i without its homogeneous 1
                value = [*value, 1]
            if len(value) != rows or any(isinstance(v, list) for v in value):
                raise AnswerError(f"{key}: expected a list of {rows} values"
                                  + (" (x, y, z, 1)" if quantity == "h" else ""))
            return sp.ImmutableMatrix([self.scalar(f"{key}[{r + 1}]", v)
                                       for r, v in enumerate(value)])
        if len(value) != rows or not all(isinstance(r, list) and len(r) == cols for r in value):
            raise AnswerError(f"{key}: expected {rows} rows of {cols} values")
        return sp.ImmutableMatrix([[self.scalar(f"{key}[{r + 1},{c + 1}]", v)
                                    for c, v in enumerate(row)] for r, row in enumerate(value)])

    def scalar(self, key: str, value) -> sp.Expr:
        from ..robot.expr import ExpressionError, parse_scalar
        if isinstance(value, list):
            raise AnswerError(f"{key}: expected one expression, got a list")
        if isinstance(value, str) and len(value) > MAX_EXPRESSION:
            raise AnswerError(f"{key}: longer than {MAX_EXPRESSION} characters")
        try:
            expr = parse_scalar(value, dict(self.robot.symbols))
        except ExpressionError as exc:
            raise AnswerError(f"{key}: {exc}") from None
        table = {}
        for s in sorted(expr.free_symbols, key=lambda s: s.name):
            if s.name in self.known:
                continue
            short = self.abbreviation(key, s.name) if self.shorthand else None
            if short is None:
                hint = self.name_hint(s.name)
                raise AnswerError(f"{key}: unknown name {s.name!r}: not a joint variable or "
                                  f"parameter of {self.robot.name}{hint}")
            table[s] = short
        if any(s.name in self.known and _SHORT.fullmatch(s.name) for s in expr.free_symbols) \
                and self.shorthand:
            clash = sorted(s.name for s in expr.free_symbols
                           if s.name in self.known and _SHORT.fullmatch(s.name))
            raise AnswerError(f"{key}: {clash[0]!r} is a name of {self.robot.name} and also the "
                              "book's shorthand; with 'shorthand: true' it is ambiguous "
                              "(write cos(...)/sin(...) instead, or drop the shorthand)")
        if table:
            expr = expr.xreplace(table)
        bound = expansion_bound(expr)
        if bound > MAX_TERMS:
            raise AnswerError(f"{key}: expands to more than {MAX_TERMS} terms")
        return expr

    def name_hint(self, name: str) -> str:
        """A likely meaning of an unknown name, as a note for the message."""
        if not self.shorthand and _SHORT.fullmatch(name):
            return " (the book's shorthand? add 'shorthand: true')"
        m = re.fullmatch(r"(.+?)_?(dot|ddot|d|dd)", name)
        if m and m.group(1) in {q.name for q in self.robot.q}:
            base = m.group(1)
            return f" (derivatives are written {base}_d and {base}_dd)"
        return ""

    def abbreviation(self, key: str, name: str):
        m = _SHORT.fullmatch(name)
        if not m:
            return None
        letter, digits = m.groups()
        angle = sp.S.Zero
        for d in digits:
            k = int(d)
            if not 1 <= k <= self.robot.n:
                raise AnswerError(f"{key}: shorthand {name!r}: joint {k} does not exist")
            joint = self.robot.joints[k - 1]
            if joint.type != REVOLUTE:
                raise AnswerError(f"{key}: shorthand {name!r}: joint {k} ({joint.name}) is "
                                  "prismatic; c/s abbreviate angles of revolute joints")
            angle += self.robot.q[k - 1]
        return sp.cos(angle) if letter == "c" else sp.sin(angle)


_SHORT = re.compile(r"([cs])([1-9]+)")


def expansion_bound(e) -> int:
    """An upper bound of the number of terms `expand` can make of `e` (bounded work)."""
    if e.is_Atom:
        return 1
    if e.is_Add:
        return sum(expansion_bound(a) for a in e.args)
    if e.is_Mul:
        total = 1
        for a in e.args:
            total *= expansion_bound(a)
            if total > MAX_TERMS:
                return total
        return total
    if e.is_Pow:
        base, exp = e.args
        b = expansion_bound(base)
        if exp.is_Integer and exp > 0:
            return b ** min(int(exp), 64) if b > 1 else 1
        return b
    # sin/cos of a sum become products of sines and cosines of its parts
    return 2 ** min(sum(expansion_bound(a) for a in e.args), 64)
