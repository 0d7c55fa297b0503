"""Expression text -> SymPy, evaluating nothing.

Robot files and command-line options come from anyone, so their expressions
are never given to `eval`, `sympify` or `parse_expr`. The text is parsed by
Python's `ast` (a parser only) and the tree is turned into SymPy by hand from
a short whitelist: numbers, names, + - * / ** ^, unary + and -, calls of the
functions below and the constant `pi`. Everything else (text in quotes,
attribute access, subscripts, lambdas, comparisons, other calls) is refused
before anything is built.

Every identifier is a plain Symbol: `sympy.sympify("E1")` would be the
exponential integral and `"I"` the imaginary unit, but a robot file means
parameters. Python keywords (`lambda`, `for`) are parameters too: they are
renamed with `tokenize` before `ast.parse` and mapped back.

Work is bounded: the length of the text, the nesting depth, the size of
exponents and of every number built; results are real and finite.
"""
from __future__ import annotations

import ast
import io
import keyword
import math
import tokenize

import sympy as sp

from .model import param_symbol

FUNCTIONS = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "sqrt": sp.sqrt,
    "exp": sp.exp, "log": sp.log, "asin": sp.asin, "acos": sp.acos,
    "atan": sp.atan, "atan2": sp.atan2, "abs": sp.Abs,
    "deg": lambda x: x * sp.pi / 180,
}
ARITY = {"atan2": 2}
CONSTANTS = {"pi": sp.pi}
# names robodyn itself writes into expressions it prints (JSON, generated text):
# a parameter so named could not be read back
PRINTED_NAMES = {"sign", "Abs"}
RESERVED = set(FUNCTIONS) | set(CONSTANTS) | PRINTED_NAMES

MAX_LENGTH = 10_000        # characters of one expression
MAX_DEPTH = 50             # nested calls, powers, unary signs
MAX_EXPONENT = 100         # |n| of a numeric exponent
MAX_LOG10 = 308            # numbers beyond double precision's range are refused
EXCERPT = 40               # characters of the offending text quoted in a message


class ExpressionError(ValueError):
    pass


def excerpt(value, limit: int = EXCERPT) -> str:
    """A short quotation of a value for an error message (never its whole repr)."""
    text = value if isinstance(value, str) else _short_kind(value)
    if len(text) > limit:
        text = text[:limit] + "…"
    return repr(text) if isinstance(value, str) else text


def _short_kind(value) -> str:
    if isinstance(value, dict):
        return f"a mapping of {len(value)} entries"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)} items"
    if value is None:
        return "nothing"
    return f"{type(value).__name__} {str(value)[:EXCERPT]}"


def parse_scalar(value, symbols: dict[str, sp.Symbol] | None = None) -> sp.Expr:
    """A number or an expression string -> SymPy expression with plain symbols."""
    if isinstance(value, bool) or value is None:
        raise ExpressionError(f"expected a number or an expression, got {excerpt(value)}")
    if isinstance(value, int):
        if value.bit_length() > 1100:
            raise ExpressionError("a number beyond double precision's range")
        return _checked_number(sp.Integer(value), value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ExpressionError(f"{value!r} is not a finite number")
        return sp.Float(value)
    if not isinstance(value, str):
        raise ExpressionError(f"expected a number or an expression, got {excerpt(value)}")
    text = " ".join(value.split())       # one logical line; newlines of YAML folding are spaces
    if not text:
        raise ExpressionError("empty expression")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression of {len(text)} characters is too long "
                              f"(at most {MAX_LENGTH}): {excerpt(text)}")
    try:
        renamed, keywords = _rename_keywords(text)
        tree = ast.parse(renamed, mode="eval")
    except (SyntaxError, tokenize.TokenError, ValueError) as exc:
        why = getattr(exc, "msg", None) or (exc.args[0] if exc.args else str(exc))
        if "too many nested" in str(why) or "too complex" in str(why):
            raise ExpressionError(f"{excerpt(text)} is nested too deeply") from None
        raise ExpressionError(f"cannot parse {excerpt(text)}: {why}") from None
    except (RecursionError, MemoryError):
        raise ExpressionError(f"{excerpt(text)} is too complex (nested too deeply or "
                              "too many terms)") from None
    builder = _Builder(renamed, keywords, symbols or {})
    try:
        result = builder.build(tree.body, 0)
    except RecursionError:
        raise ExpressionError(f"{excerpt(text)} is nested too deeply") from None
    except ExpressionError as exc:
        raise ExpressionError(f"{excerpt(text)}: {exc}") from None
    if not isinstance(result, sp.Expr) or result.has(sp.I, sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise ExpressionError(f"{excerpt(text)} is not a real finite expression")
    return result


def _rename_keywords(text: str) -> tuple[str, dict[str, str]]:
    """Keywords (`lambda`) -> identifiers no other name of the text starts with; `^` ->
    `**` as a token, so that it keeps the power's precedence (2^3 + x is 8 + x)."""
    if "^" not in text and not any(keyword.iskeyword(w) for w in _words(text)):
        return text, {}
    tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    names = [t for t in tokens if t.type == tokenize.NAME]
    mark = "_kw"
    while any(t.string.startswith(mark) for t in names):
        mark += "_"
    out, pos, back = [], 0, {}
    for t in tokens:                       # one line: columns are offsets
        if t.type == tokenize.NAME and keyword.iskeyword(t.string):
            new = f"{mark}{t.string}"
            back[new] = t.string
        elif t.type == tokenize.OP and t.string == "^":
            new = "**"
        else:
            continue
        out.append(text[pos:t.start[1]])
        out.append(new)
        pos = t.end[1]
    out.append(text[pos:])
    return "".join(out), back


def _words(text: str):
    word = []
    for ch in text + " ":
        if ch.isalnum() or ch == "_":
            word.append(ch)
        elif word:
            yield "".join(word)
            word = []


_REFUSED = {
    ast.Attribute: "attribute access ('.')", ast.Subscript: "subscripts ('[...]')",
    ast.Lambda: "lambdas", ast.Compare: "comparisons", ast.BoolOp: "'and'/'or'",
    ast.IfExp: "'if ... else'", ast.List: "lists", ast.Tuple: "tuples", ast.Dict: "mappings",
    ast.Set: "sets", ast.Starred: "'*' unpacking", ast.NamedExpr: "':='",
    ast.JoinedStr: "f-strings", ast.ListComp: "comprehensions",
    ast.GeneratorExp: "comprehensions", ast.Await: "'await'", ast.Slice: "slices",
}


class _Builder:
    def __init__(self, text: str, keywords: dict[str, str], symbols: dict[str, sp.Symbol]):
        self.text, self.keywords, self.symbols = text, keywords, symbols

    def build(self, node: ast.AST, depth: int) -> sp.Expr:
        if depth > MAX_DEPTH:
            raise ExpressionError(f"nested more than {MAX_DEPTH} deep")
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node.id)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub):
                return -self.build(node.operand, depth + 1)
            if isinstance(node.op, ast.UAdd):
                return self.build(node.operand, depth + 1)
            raise ExpressionError(f"the operator {_unary_text(node.op)} is not allowed")
        if isinstance(node, ast.BinOp):
            op = type(node.op)
            if op in (ast.Add, ast.Sub):
                return self.chain(node, depth, (ast.Add, ast.Sub))
            if op in (ast.Mult, ast.Div):
                return self.chain(node, depth, (ast.Mult, ast.Div))
            if op is ast.Pow:
                return self.power(self.build(node.left, depth + 1),
                                  self.build(node.right, depth + 1))
            raise ExpressionError(f"the operator {_binary_text(node.op)} is not allowed")
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        what = _REFUSED.get(type(node), type(node).__name__)
        raise ExpressionError(f"{what} not allowed (numbers, names, + - * / ** and the "
                              f"functions {', '.join(sorted(FUNCTIONS))} only)")

    def chain(self, node: ast.BinOp, depth: int, ops) -> sp.Expr:
        """a + b - c + ... (or * /) as one flat Add (Mul): linear, no deep recursion."""
        parts = []
        while isinstance(node, ast.BinOp) and isinstance(node.op, ops):
            parts.append((node.op, node.right))
            node = node.left
        first = self.build(node, depth + 1)
        terms = [first]
        for op, right in reversed(parts):
            x = self.build(right, depth + 1)
            if isinstance(op, ast.Sub):
                x = -x
            elif isinstance(op, ast.Div):
                if x == 0:
                    raise ExpressionError("division by zero")
                x = sp.Pow(x, -1)
            terms.append(x)
        result = sp.Add(*terms) if ops[0] is ast.Add else sp.Mul(*terms)
        return self.checked(result)

    def power(self, base: sp.Expr, exponent: sp.Expr) -> sp.Expr:
        # decided before SymPy evaluates anything: 9**9**9 must not be computed
        if exponent.is_number:
            e = _float(exponent)
            if e is None or abs(e) > MAX_EXPONENT:
                raise ExpressionError(f"the exponent {_short(exponent)} is too large "
                                      f"(at most {MAX_EXPONENT} in size)")
            if base.is_number:
                b = _float(base)
                if b is None:
                    raise ExpressionError(f"the number {_short(base)} is too large")
                if b == 0 and e < 0:
                    raise ExpressionError("division by zero (0 to a negative power)")
                if b != 0 and abs(e * math.log10(abs(b))) > MAX_LOG10:
                    raise ExpressionError(f"{_short(base)}**{_short(exponent)} is beyond "
                                          "double precision's range")
        return self.checked(sp.Pow(base, exponent))

    def call(self, node: ast.Call, depth: int) -> sp.Expr:
        if not isinstance(node.func, ast.Name):
            raise ExpressionError("only the functions "
                                  f"{', '.join(sorted(FUNCTIONS))} can be called")
        name = self.keywords.get(node.func.id, node.func.id)
        if name not in FUNCTIONS:
            raise ExpressionError(f"unknown function {excerpt(name)} "
                                  f"(known: {', '.join(sorted(FUNCTIONS))})")
        if node.keywords or any(isinstance(a, ast.Starred) for a in node.args):
            raise ExpressionError(f"{name}() takes plain arguments")
        want = ARITY.get(name, 1)
        if len(node.args) != want:
            raise ExpressionError(f"{name}() takes {want} argument{'s' if want > 1 else ''}, "
                                  f"got {len(node.args)}")
        args = [self.build(a, depth + 1) for a in node.args]
        return self.checked(FUNCTIONS[name](*args), name)

    def constant(self, node: ast.Constant) -> sp.Expr:
        v = node.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            what = "text in quotes" if isinstance(v, (str, bytes)) else excerpt(str(v))
            raise ExpressionError(f"{what} not allowed (numbers, names and operators only)")
        if isinstance(v, float):
            if not math.isfinite(v):
                raise ExpressionError("a number beyond double precision's range")
            segment = ast.get_source_segment(self.text, node) or repr(v)
            return sp.Float(segment.replace("_", "")) if _plain_float(segment) else sp.Float(v)
        if v.bit_length() > 1100:
            raise ExpressionError("a number beyond double precision's range")
        return sp.Integer(v)

    def name(self, identifier: str) -> sp.Expr:
        name = self.keywords.get(identifier, identifier)
        if name in CONSTANTS:
            return CONSTANTS[name]
        if name in FUNCTIONS:
            raise ExpressionError(f"{name!r} is a function: call it, e.g. {name}(x)"
                                  if name != "deg" else "'deg' is a function: deg(90)")
        if name in self.symbols:
            return self.symbols[name]
        return param_symbol(name)

    def checked(self, result: sp.Expr, function: str | None = None) -> sp.Expr:
        """Numeric (symbol-free) results must be real and finite doubles."""
        if result.is_Number:
            if result.is_Rational and (abs(result.p).bit_length() > 1100
                                       or result.q.bit_length() > 1100):
                raise ExpressionError("a number beyond double precision's range")
            if _float(result) is None:
                raise ExpressionError("a number beyond double precision's range")
            return result
        if result.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
            raise ExpressionError("division by zero" if function is None
                                  else f"{function}() of this argument is infinite")
        if not result.free_symbols:
            value = result.evalf(20, chop=True)
            re_part, im_part = value.as_real_imag()
            if im_part != 0:
                where = f"{function}() of this argument" if function else "the result"
                raise ExpressionError(f"{where} is not a real number")
            if _float(re_part) is None:
                where = f"{function}() of this argument" if function else "a number"
                raise ExpressionError(f"{where} overflows double precision")
        return result


def _plain_float(segment: str) -> bool:
    try:
        float(segment)
        return True
    except ValueError:
        return False


def _float(x) -> float | None:
    """float(x), or None when x is no finite double."""
    try:
        v = float(x)
    except (TypeError, OverflowError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _short(x) -> str:
    s = str(x)
    return s if len(s) <= 20 else s[:20] + "…"


def _unary_text(op) -> str:
    return {ast.Not: "'not'", ast.Invert: "'~'"}.get(type(op), type(op).__name__)


def _binary_text(op) -> str:
    return {ast.Mod: "'%'", ast.FloorDiv: "'//'", ast.MatMult: "'@'", ast.LShift: "'<<'",
            ast.RShift: "'>>'", ast.BitOr: "'|'", ast.BitAnd: "'&'"}.get(type(op),
                                                                         type(op).__name__)


def _checked_number(x: sp.Expr, original) -> sp.Expr:
    if _float(x) is None:
        raise ExpressionError(f"the number {excerpt(str(original))} is beyond double "
                              "precision's range")
    return x


def is_valid_name(name: str) -> bool:
    """Joint names become variables: identifiers, not keywords, not reserved."""
    return (isinstance(name, str) and name.isidentifier() and not keyword.iskeyword(name)
            and not name.startswith("_") and name not in RESERVED)
