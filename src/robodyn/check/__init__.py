"""Check a student's derivation: each entry right or wrong, the expected form, why.

    >>> model = robodyn.load("rpp_cylindrical").derive()
    >>> result = model.check({"C1": "m3*(-l3 + 2*d3)*d3*theta1_d"})   # the book's misprint
    >>> result.entries["C1"].status, result.entries["C1"].hint.kind
    ('wrong', 'position_for_velocity')
    >>> print(result.text("tr")); result.to_json("en")

`robodyn check ROBOT ANSWERS [--lang tr|en] [--json]` prints the same.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import permutations

import sympy as sp

from ..derive.export import expr_text
from ..registry import provides
from .answers import AnswerError, Entry, is_scalar, parse_answers
from .diagnose import Algebra, Hint, diagnose
from .expected import Expected
from .texts import hint_text, texts


@dataclass
class EntryResult:
    key: str
    right: bool
    expected: object          # sp.Expr or sp.ImmutableMatrix
    given: object
    difference: object
    hint: Hint | None

    @property
    def status(self) -> str:
        return "right" if self.right else "wrong"

    def to_json(self, lang: str = "en") -> dict:
        return {"status": self.status, "expected": _text(self.expected),
                "given": _text(self.given), "difference": _text(self.difference),
                "hint": hint_text(self.hint, lang)}


@dataclass
class CheckResult:
    robot: object
    entries: dict[str, EntryResult]
    source: str = "<answers>"

    @property
    def right(self) -> int:
        return sum(e.right for e in self.entries.values())

    @property
    def wrong(self) -> int:
        return len(self.entries) - self.right

    @property
    def all_right(self) -> bool:
        return self.wrong == 0

    def to_json(self, lang: str = "en") -> dict:
        return {"robot": self.robot.display_name(lang),
                "entries": {k: e.to_json(lang) for k, e in self.entries.items()},
                "right": self.right, "wrong": self.wrong}

    def text(self, lang: str = "en") -> str:
        T = texts(lang)
        width = max(len(k) for k in self.entries)
        lines = [T["summary"] % {"robot": self.robot.display_name(lang), "right": self.right,
                                 "wrong": self.wrong}]
        for key, e in self.entries.items():
            lines.append(f"  {key:<{width}}  {T[e.status]}")
            if e.right:
                continue
            pad = " " * (width + 4)
            for label, value in (("expected", e.expected), ("given", e.given),
                                 ("difference", e.difference)):
                lines.append(f"{pad}{T[label]}: {_flat(value)}")
            hint = hint_text(e.hint, lang)
            if hint:
                lines.append(f"{pad}{T['hint']}: {hint}")
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.text()

    def _repr_html_(self) -> str:
        import html
        rows = []
        for key, e in self.entries.items():
            colour = "#1a7f37" if e.right else "#b42318"
            rows.append(f"<tr><td><b>{html.escape(key)}</b></td>"
                        f"<td style='color:{colour}'>{e.status}</td>"
                        f"<td><code>{html.escape(_flat(e.expected))}</code></td>"
                        f"<td>{html.escape(hint_text(e.hint, 'en') or '')}</td></tr>")
        return ("<table><tr><th>entry</th><th>verdict</th><th>expected</th><th>hint</th></tr>"
                + "".join(rows) + "</table>")


BOOK_FORM_LIMIT = 400        # operations: larger expected values are shown as derived (fast)


def _book(alg, value):
    """The expected value in the book's printed form (cθ1 cθ23, s²θ2), exact; as derived
    where it is too large to search for that form quickly."""
    from ..derive.textbook import textbook_form
    if sp.count_ops(value) > BOOK_FORM_LIMIT:
        return value
    try:
        return textbook_form(value, robot=alg.robot)
    except (TypeError, ValueError):
        return value


def _text(value):
    if isinstance(value, sp.MatrixBase):
        if value.shape[1] == 1:
            return [expr_text(x) for x in value]
        return [[expr_text(value[r, c]) for c in range(value.shape[1])]
                for r in range(value.shape[0])]
    return expr_text(value)


def _flat(value) -> str:
    t = _text(value)
    if isinstance(t, list):
        rows = ["[" + ", ".join(r) + "]" if isinstance(r, list) else r for r in t]
        return "[" + ", ".join(rows) + "]"
    return t


@provides("model.check")
def check(model, answers, lang: str = "en", shorthand: bool | None = None,
          source: str | None = None) -> CheckResult:
    """Check `answers` (mapping, YAML text or path) against `model` (a DynamicModel).

    Raises AnswerError (a ValueError) for bad input, naming the key."""
    texts(lang)
    robot = model.robot
    entries, source = parse_answers(robot, answers, source, shorthand)
    alg, expected = Algebra(robot), Expected(model)
    return CheckResult(robot, {e.key: _check_entry(alg, expected, e) for e in entries}, source)


def _check_entry(alg: Algebra, expected: Expected, entry: Entry) -> EntryResult:
    want = expected.value(entry.quantity, entry.index)
    if isinstance(want, sp.MatrixBase):
        return _check_matrix(alg, expected, entry, want)
    if alg.equal(entry.given, want):
        return EntryResult(entry.key, True, _book(alg, want), entry.given, sp.S.Zero, None)
    others = [(k, expected.value(entry.quantity, idx)) for k, idx in _other_keys(entry, alg.robot.n)]
    parts = expected.tau_parts(entry.index[0]) if entry.quantity == "tau" else ()
    hint = diagnose(alg, entry.quantity, entry.given, want, others, parts)
    return EntryResult(entry.key, False, _book(alg, want), entry.given,
                       _difference(alg, entry.given, want), hint)


def _check_matrix(alg, expected, entry, want) -> EntryResult:
    given = entry.given
    shape = want.shape
    if entry.quantity == "h" and given.shape != shape:
        given = sp.ImmutableMatrix([*given[:3], 1])
    cells = [(r, c) for r in range(shape[0]) for c in range(shape[1])]
    wrong = [rc for rc in cells if not alg.equal(given[rc], want[rc])]
    diff = sp.ImmutableMatrix(shape[0], shape[1],
                              [_difference(alg, given[rc], want[rc]) if rc in wrong else 0
                               for rc in cells])
    if not wrong:
        return EntryResult(entry.key, True, _book(alg, want), given, diff, None)
    return EntryResult(entry.key, False, _book(alg, want), given, diff,
                       _matrix_hint(alg, expected, entry, given, want, wrong))


def _matrix_hint(alg, expected, entry, given, want, wrong) -> Hint:
    if all(alg.equal(given[k], -want[k]) for k in range(len(want))):     # the whole matrix
        return Hint("potential_energy_sign" if entry.quantity == "G" else "sign")
    if want.shape[0] == want.shape[1] and want != want.T and \
            all(alg.equal(given[r, c], want[c, r]) for r in range(want.shape[0])
                for c in range(want.shape[1])):
        return Hint("swapped_indices", {"transposed": True})
    if entry.index and entry.quantity not in ("D", "N", "C", "G", "b", "tau"):
        for i in range(1, alg.robot.n + 1):
            if (i,) != entry.index:
                other = expected.value(entry.quantity, (i,))
                if other.shape == given.shape and all(alg.equal(given[k], other[k])
                                                      for k in range(len(other))):
                    return Hint("swapped_indices", {"entry": _key(entry.quantity, (i,), alg.robot.n)})
    hints = []
    for r, c in wrong:
        h = diagnose(alg, entry.quantity, given[r, c], want[r, c])
        hints.append(((r + 1, c + 1), h))
    kinds = {h.kind if h else None for _, h in hints}
    if len(kinds) == 1 and None not in kinds and len(hints) > 1 and \
            next(iter(kinds)) in ("sign", "potential_energy_sign"):
        return hints[0][1]
    return Hint("elements", {"elements": hints})


def _difference(alg: Algebra, given, want):
    g, e = alg.poly(given), alg.poly(want)
    if g is None or e is None:
        return sp.simplify(sp.sympify(given) - want)
    return (g - e).to_sympy(alg.group)


def _key(quantity: str, index: tuple, n: int) -> str:
    sep = "_" if n >= 10 else ""
    if quantity == "c" and len(index) == 3:
        return f"c{index[0]}_{index[1]}{sep}{index[2]}"
    if len(index) == 2:
        return f"{quantity}{index[0]}{sep}{index[1]}"
    return f"{quantity}{''.join(map(str, index))}"


def _other_keys(entry: Entry, n: int):
    """Keys of the same quantity whose value a slip of indices would give."""
    if not is_scalar(entry.quantity, entry.index):
        return []
    if len(entry.index) == 1:
        return [(_key(entry.quantity, (i,), n), (i,)) for i in range(1, n + 1)
                if (i,) != entry.index]
    return [(_key(entry.quantity, p, n), p) for p in sorted(set(permutations(entry.index)))
            if p != entry.index]


__all__ = ["check", "CheckResult", "EntryResult", "AnswerError", "Hint"]
