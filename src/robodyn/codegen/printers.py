"""Print a `CodeModel` as C (source + header), plain Python, Octave/MATLAB or Julia.

Every printer writes straight-line code: one assignment per shared
subexpression of the traced graph (a node used once is written into the
expression that uses it, except in C, where the compiler does that), with the
robot's numbers as literals printed to round-trip (`repr` of the float). The
generated code needs nothing beyond the language's standard library.

Layout of the arguments and results (n joints):
  q, qd, qdd, tau   n values, joint order of the robot file
  matrices (D, N)   n x n; row-major in C (D[i*n + j]) and Python (list of rows)
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from .codemodel import ARG_DOC, CodeModel, Function
from ..algorithms.trace import ADD, COS, DIV, INPUT, MUL, NEG, SIGN, SIN, SUB, Node

GENERATOR = "robodyn.codegen"
LANGUAGES = ("c", "python", "octave", "julia")

_PREC = {ADD: 1, SUB: 1, MUL: 2, DIV: 2, NEG: 3}
_ATOM = 9


@dataclass
class _Style:
    mul: str = "*"
    div: str = "/"
    inline: bool = True
    sign: str = "sign({})"
    one_based: bool = False
    sincos: str | None = None      # "rd_sincos({x}, &{s}, &{c});": both at once, as statements


C_STYLE = _Style(inline=False, sign="((double)(({0}) > 0.0) - (double)(({0}) < 0.0))")
C_VECTOR_STYLE = _Style(inline=False, sign="rd_sign({0})",
                        sincos="rd_v {s}, {c}; rd_sincos({x}, &{s}, &{c});")
PY_STYLE = _Style(sign="(1.0 if {0} > 0.0 else -1.0 if {0} < 0.0 else 0.0)")
OCTAVE_STYLE = _Style(mul=".*", div="./", one_based=True)
JULIA_STYLE = _Style(one_based=True)


def literal(x: float) -> str:
    s = repr(float(x))
    if s in ("inf", "-inf", "nan"):
        raise ValueError(f"cannot print the constant {s}")
    return s


class _Body:
    """Names and expressions for one function's schedule."""

    def __init__(self, f: Function, style: _Style, input_name):
        self.f, self.style = f, style
        uses: dict[int, int] = {}
        for node in f.nodes:
            for x in (node.a, node.b):
                if isinstance(x, Node):
                    uses[x.i] = uses.get(x.i, 0) + 1
        for v in f.values:
            if isinstance(v, Node):
                uses[v.i] = uses.get(v.i, 0) + 2        # outputs are never inlined
        self.uses = uses
        self.input_name = input_name
        self.names: dict[int, str] = {}
        self.inline: dict[int, tuple[str, int]] = {}
        self.assignments: list[tuple[str | None, str]] = []     # (None, statement) for raw lines
        self.inputs_used: list[str] = []
        k = 0
        trig: dict[int, tuple[str, str]] = {}
        for node in f.nodes:        # trace order (a depth-first order spilled more in GCC)
            if style.sincos and node.op in (SIN, COS):
                arg = node.a
                if arg.i not in trig:
                    sname, cname = f"s{len(trig)}", f"c{len(trig)}"
                    trig[arg.i] = (sname, cname)
                    x = self.operand(arg, 0)
                    self.assignments.append((None, style.sincos.format(x=x, s=sname, c=cname)))
                self.names[node.i] = trig[arg.i][0 if node.op == SIN else 1]
                continue
            text, prec = self._expr(node)
            if style.inline and uses.get(node.i, 0) == 1:
                self.inline[node.i] = (text, prec)
                continue
            name = f"t{k}"
            k += 1
            self.names[node.i] = name
            self.assignments.append((name, text))

    def operand(self, x, min_prec: int, strict: bool = False) -> str:
        """x printed for a context that binds at min_prec (strict: the right side of − or /)."""
        if not isinstance(x, Node):
            s = literal(x)
            return f"({s})" if s.startswith("-") else s
        if x.op == INPUT:
            name = x.a
            if name not in self.inputs_used:
                self.inputs_used.append(name)
            return self.input_name(name)
        if x.i in self.names:
            return self.names[x.i]
        text, prec = self.inline[x.i]
        if prec < min_prec or (strict and prec == min_prec):
            return f"({text})"
        return text

    def _expr(self, node: Node) -> tuple[str, int]:
        op, st = node.op, self.style
        if op in (ADD, SUB):
            a = self.operand(node.a, 1)
            b = self.operand(node.b, 1, strict=(op == SUB))
            return f"{a} {op} {b}", 1
        if op == MUL:
            return f"{self.operand(node.a, 2)}{st.mul}{self.operand(node.b, 2, strict=True)}", 2
        if op == DIV:
            return f"{self.operand(node.a, 2)}{st.div}{self.operand(node.b, 2, strict=True)}", 2
        if op == NEG:
            return f"-{self.operand(node.a, 3, strict=True)}", 3
        if op in (SIN, COS):
            return f"{op}({self.operand(node.a, 0)})", _ATOM
        if op == SIGN:
            return st.sign.format(self.operand(node.a, 0)), _ATOM
        raise ValueError(op)

    def output(self, v) -> str:
        return self.operand(v, 0)


def _one_based(name: str) -> str:
    """q0 -> q1: joint numbers as Octave and Julia index them."""
    arg, i = _input_split(name)
    return f"{arg}{i + 1}"


def _input_split(name: str) -> tuple[str, int]:
    m = re.fullmatch(r"([a-z]+)(\d+)", name)
    return m.group(1), int(m.group(2))


def _op_comment(f: Function) -> str:
    o = f.ops
    return (f"{o['add']} add, {o['mul']} mul, {o['div']} div, {o['neg']} neg, "
            f"{o['trig']} sin/cos ({o['flops']} flops)")


def _arg_lines(f: Function, n: int, indexing: str, out_word: str = "returns") -> list[str]:
    lines = [f"{a}: {ARG_DOC[a]} [{n}]" for a in f.args]
    shape = f"[{f.rows}]" if f.cols is None else f"[{f.rows} x {f.cols}]{indexing}"
    lines.append(f"{out_word} {f.output}: {shape}")
    return lines


# characters of free text (the robot's name) that are inert in every target's comments and
# strings: no quote, backslash, '*' (C's */), '$' (Julia interpolation), '?' (C trigraphs),
# '%', '{', '}' (Octave block comments), no line breaks
_SAFE_PUNCTUATION = set(" -_.,:;()+#&=!@/[]<>|~^")
MAX_TEXT = 80


def safe_text(text: str) -> str:
    """Free text as it may appear inside any generated comment or docstring: letters and
    digits of any script, a few inert punctuation marks, everything else as '_'."""
    out = "".join(ch if (ch.isalnum() and ch.isprintable()) or ch in _SAFE_PUNCTUATION else "_"
                  for ch in str(text))
    return out if len(out) <= MAX_TEXT else out[:MAX_TEXT - 3] + "..."


def check_prefix(prefix: str) -> str:
    """Prefixes of generated identifiers and file names: C identifier characters only."""
    if prefix and not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", prefix):
        raise ValueError(f"prefix {prefix!r}: use letters, digits and underscores, "
                         "not starting with a digit")
    return prefix


def _macro(prefix: str) -> str:
    """Prefix of the header's macros: never empty, so `#define N` cannot appear."""
    return prefix.upper() if prefix else "ROBODYN_"


def _slug(text: str) -> str:
    s = re.sub(r"[^0-9a-zA-Z]+", "_", text).strip("_").lower()
    return s if s and not s[0].isdigit() else f"r_{s}"


# -- C ------------------------------------------------------------------------------
def c_header(cm: CodeModel, prefix: str) -> str:
    guard = f"{_macro(prefix)}DYNAMICS_H"
    n = cm.n
    out = [f"/* {prefix}dynamics.h -- rigid-body dynamics of '{safe_text(cm.name)}' ({n} joints),",
           f" * generated by {GENERATOR}. Plain C99, no dependencies but <math.h>.",
           " *",
           " * tau = D(q) qdd + C(q, qd) + G(q) + b(qd). Arrays are double: q, qd, qdd, tau",
           f" * hold {n} values (the robot file's joint order); matrices are {n} x {n}, row-major",
           f" * (D[i*{n} + j]). Inputs and outputs may not overlap.",
           " *",
           " * Every function has a batch form: count states stored one after another",
           f" * (q[k*{n} + i]), results likewise; threads > 1 runs the loop on that many",
           " * OpenMP threads (batches of 1024 states or more) when the file is compiled with\n * -fopenmp; without it the argument is ignored.",
           " */",
           f"#ifndef {guard}", f"#define {guard}", "",
           "#ifdef __cplusplus", 'extern "C" {', "#endif", "",
           f"#define {_macro(prefix)}N {n}", ""]
    for f in cm.functions.values():
        args = ", ".join(f"const double *{a}" for a in f.args)
        out.append(f"/* {f.doc}.")
        for line in _arg_lines(f, n, ", row-major", "writes"):
            out.append(f" *   {line}")
        out.append(f" * Cost: {_op_comment(f)}. */")
        out.append(f"void {prefix}{f.name}({args}, double *{f.output});")
        out.append(f"void {prefix}{f.name}_batch(long count, {args}, double *{f.output}, "
                   "int threads);")
        out.append("")
    for name, why in cm.unavailable.items():
        out.append(f"/* {name}: not generated: {why}. */")
    out += ["#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]
    return "\n".join(out)


_SIMD_HELPERS = r"""
#if defined(__GNUC__) && !defined(ROBODYN_NO_SIMD)
/* Batches: RD_W states at a time in GCC/Clang vector types (AVX2 with -march=native,
 * else two SSE2 halves), so that every arithmetic operation serves RD_W states. */
#define RD_SIMD 1
#ifndef RD_W
#if defined(__AVX__)
#define RD_W 4
#else
#define RD_W 2
#endif
#endif
typedef double rd_v __attribute__((vector_size(8 * RD_W)));
typedef long long rd_l __attribute__((vector_size(8 * RD_W)));
typedef unsigned long long rd_u __attribute__((vector_size(8 * RD_W)));

static inline rd_v rd_sign(rd_v x)
{
    return __builtin_convertvector((x < 0.0) - (x > 0.0), rd_v);
}

/* sin and cos of every lane. x = k pi/2 + r with |r| <= pi/4: k by rounding with the
 * 1.5 * 2^52 shift, r by Cody-Waite with pi/2 split into parts of 33, 33 and 53 bits
 * (k P1 and k P2 are exact for |k| < 2^20); Taylor polynomials of degree 15 and 16 in
 * r, whose truncation error is below 1e-16 relative on |r| <= pi/4; then the quadrant
 * swaps and negates. Lanes with |x| > 1e5 take the C library's sin and cos. */
static inline void rd_sincos(rd_v x, rd_v *sp, rd_v *cp)
{
    const rd_v shift = (rd_v){0} + 6755399441055744.0;
    rd_v kd = (x * 0.6366197723675814 + shift) - shift;
    rd_v r = ((x - kd * 1.5707963267341256) - kd * 6.077100506303966e-11)
             - kd * 2.0222662487959506e-21;
    rd_v z = r * r;
    rd_v ps = r + (r * z) * (SIN_POLY);
    rd_v pc = 1.0 + z * (COS_POLY);
    rd_u k = (rd_u)__builtin_convertvector(kd, rd_l);
    rd_u swap = -(k & 1);
    rd_u sb = ((rd_u)pc & swap) | ((rd_u)ps & ~swap);
    rd_u cb = ((rd_u)ps & swap) | ((rd_u)pc & ~swap);
    rd_l big = (x > 1e5) | (x < -1e5);
    int l, any = 0;
    sb ^= (k & 2) << 62;
    cb ^= ((k + 1) & 2) << 62;
    *sp = (rd_v)sb;
    *cp = (rd_v)cb;
    for (l = 0; l < RD_W; ++l)
        any |= (int)(big[l] != 0);
    if (any)
        for (l = 0; l < RD_W; ++l)
            if (big[l] || x[l] != x[l]) {
                (*sp)[l] = sin(x[l]);
                (*cp)[l] = cos(x[l]);
            }
}
#endif
"""


def _horner(coefs: list[float]) -> str:
    """c0 + z*(c1 + z*(...)) as text."""
    text = literal(coefs[-1])
    for c in reversed(coefs[:-1]):
        text = f"{literal(c)} + z * ({text})"
    return text


def _simd_helpers() -> str:
    import math
    sin_c = [(-1.0) ** k / math.factorial(2 * k + 1) for k in range(1, 8)]     # r^3 .. r^15
    cos_c = [(-1.0) ** k / math.factorial(2 * k) for k in range(1, 9)]         # r^2 .. r^16
    return (_SIMD_HELPERS.replace("SIN_POLY", _horner(sin_c))
            .replace("COS_POLY", _horner(cos_c)))


def c_source(cm: CodeModel, prefix: str, header_name: str | None = None,
             simd: bool = True, functions=None) -> str:
    """The C file: per function a scalar kernel (C99 + libm) and, under GCC/Clang, a
    vector kernel for batches (`simd`); the public functions of the header.

    Compiled with -DROBODYN_BATCH_ONLY (as `compile_model` does) the scalar kernels are
    left out where the vector ones exist, and one state is a batch of one: the same
    instructions for every state, so a batch equals its states one by one bit for bit.
    `functions` restricts the file to some functions (for parallel compilation).
    """
    n = cm.n
    chosen = [f for f in cm.functions.values() if functions is None or f.name in functions]
    out = [f"/* {prefix}dynamics.c -- generated by {GENERATOR} for '{safe_text(cm.name)}'; "
           "see the header. */",
           "#include <math.h>"]
    if header_name:
        out.append(f'#include "{header_name}"')
    if simd:
        out.append(_simd_helpers())
    out.append("#if defined(RD_SIMD) && defined(ROBODYN_BATCH_ONLY)")
    out.append("#define RD_SCALAR 0")
    out.append("#else")
    out.append("#define RD_SCALAR 1")
    out.append("#endif")
    out.append("")
    for f in chosen:
        args = ", ".join(f"const double *{a}" for a in f.args)
        out.append(f"void {prefix}{f.name}({args}, double *{f.output});")
        out.append(f"void {prefix}{f.name}_batch(long count, {args}, double *{f.output}, int threads);")
    out.append("")
    for f in chosen:
        width = f.size
        out.append("#if RD_SCALAR")
        out += _c_kernel(f, n, vector=False)
        out.append("#endif")
        if simd:
            out.append("#ifdef RD_SIMD")
            out += _c_kernel(f, n, vector=True)
            out.append("#endif")
            out.append("")
        args = ", ".join(f"const double *{a}" for a in f.args)
        call = ", ".join(f.args)
        out += [f"void {prefix}{f.name}({args}, double *{f.output})",
                "{",
                "#if RD_SCALAR",
                f"    {f.name}_1({call}, {f.output});",
                "#else",
                f"    {prefix}{f.name}_batch(1, {call}, {f.output}, 1);",
                "#endif",
                "}", "",
                f"void {prefix}{f.name}_batch(long count, {args}, double *{f.output}, int threads)",
                "{",
                "    long k;",
                "    (void)threads;"]
        shifted = ", ".join(f"{a} + k * {n}" for a in f.args)
        scalar_loop = ["#ifdef _OPENMP",
                       "    if (threads > 1 && count >= 1024) {",
                       "#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)",
                       "        for (k = 0; k < count; ++k)",
                       f"            {f.name}_1({shifted}, {f.output} + k * {width});",
                       "        return;",
                       "    }",
                       "#endif",
                       "    for (k = 0; k < count; ++k)",
                       f"        {f.name}_1({shifted}, {f.output} + k * {width});"]
        if simd:
            vshift = ", ".join(f"{a} + k * RD_W * {n}" for a in f.args)
            pads = [f"        double p_{a}[RD_W * {n}];" for a in f.args]
            out += ["#ifdef RD_SIMD",
                    "    {",
                    "        long blocks = count / RD_W, rest = count - blocks * RD_W;",
                    "#ifdef _OPENMP",
                    "        if (threads > 1 && count >= 1024) {",
                    "#pragma omp parallel for schedule(dynamic, 16) num_threads(threads)",
                    "            for (k = 0; k < blocks; ++k)",
                    f"                {f.name}_v({vshift}, {f.output} + k * RD_W * {width});",
                    "        } else",
                    "#endif",
                    "        for (k = 0; k < blocks; ++k)",
                    f"            {f.name}_v({vshift}, {f.output} + k * RD_W * {width});",
                    "        if (rest > 0) {   /* the last states padded with zeros: same kernel */",
                    f"            double p_out[RD_W * {width}];",
                    "            long i, base = blocks * RD_W;"]
            out += ["    " + p for p in pads]
            for a in f.args:
                out += [f"            for (i = 0; i < RD_W * {n}; ++i)",
                        f"                p_{a}[i] = i < rest * {n} ? {a}[base * {n} + i] : 0.0;"]
            out += [f"            {f.name}_v({', '.join('p_' + a for a in f.args)}, p_out);",
                    f"            for (i = 0; i < rest * {width}; ++i)",
                    f"                {f.output}[base * {width} + i] = p_out[i];",
                    "        }",
                    "    }",
                    "#else"]
            out += scalar_loop
            out.append("#endif")
        else:
            out += scalar_loop
        out += ["}", ""]
    return "\n".join(out)


def _c_kernel(f: Function, n: int, vector: bool) -> list[str]:
    """`static void NAME_1(...)` (one state) or `NAME_v(...)` (RD_W states, rows of n)."""
    body = _Body(f, C_VECTOR_STYLE if vector else C_STYLE, lambda name: name)
    typ = "rd_v" if vector else "double"
    suffix = "_v" if vector else "_1"
    params = ", ".join(f"const double *restrict {a}" for a in f.args)
    out = [f"/* {f.doc}. {_op_comment(f)}{' -- RD_W states' if vector else ''} */",
           f"static void {f.name}{suffix}({params}, double *restrict {f.output})",
           "{"]
    results = [(k, body.output(v), isinstance(v, Node)) for k, v in enumerate(f.values)]
    code = []
    for name, text in body.assignments:
        code.append(f"    {text}" if name is None else f"    const {typ} {name} = {text};")
    loads = []
    for name in sorted(body.inputs_used, key=_input_split):
        arg, i = _input_split(name)
        if vector:
            lanes = ", ".join(f"{arg}[{i}]" if l == 0 else f"{arg}[{l} * {n} + {i}]"
                              for l in range(4))
            loads += ["#if RD_W == 4", f"    const rd_v {name} = {{{lanes}}};",
                      "#else", f"    const rd_v {name} = {{{arg}[{i}], {arg}[{n} + {i}]}};",
                      "#endif"]
        else:
            loads.append(f"    const double {name} = {arg}[{i}];")
    unused = [a for a in f.args if not any(_input_split(x)[0] == a for x in body.inputs_used)]
    out += [f"    (void){a};" for a in unused] + loads + code
    width = len(f.values)
    if vector:
        out += ["    int l;", "    for (l = 0; l < RD_W; ++l) {"]
        for k, text, is_node in results:
            value = f"{text}[l]" if is_node else text
            out.append(f"        {f.output}[l * {width} + {k}] = {value};")
        out.append("    }")
    else:
        out += [f"    {f.output}[{k}] = {text};" for k, text, _ in results]
    out += ["}", ""]
    return out


# -- Python -------------------------------------------------------------------------
def python_source(cm: CodeModel, prefix: str = "") -> str:
    n = cm.n
    out = [f'"""Rigid-body dynamics of \'{safe_text(cm.name)}\' ({n} joints), generated by {GENERATOR}.',
           "",
           "tau = D(q) qdd + C(q, qd) + G(q) + b(qd). Plain Python (the math module only):",
           f"arguments are sequences of {n} floats, vectors come back as lists, matrices as",
           "lists of rows.",
           '"""', "from math import cos, sin", "", ""]
    for f in cm.functions.values():
        body = _Body(f, PY_STYLE, lambda name: name)
        rets = [body.output(v) for v in f.values]
        out.append(f"def {prefix}{f.name}({', '.join(f.args)}):")
        doc = [f'    """{f.doc}.', ""]
        doc += [f"    {line}" for line in _arg_lines(f, n, ", a list of rows")]
        doc += [f"    Cost: {_op_comment(f)}.", '    """']
        out += doc
        used = set(_input_split(x)[0] for x in body.inputs_used)
        for a in f.args:
            if a in used:
                names = [f"{a}{i}" for i in range(n)]
                out.append(f"    {', '.join(names)}{',' if n == 1 else ''} = {a}")
        out += [f"    {name} = {text}" for name, text in body.assignments]
        if f.cols is None:
            out.append(f"    return [{', '.join(rets)}]")
        else:
            out.append("    return [")
            for i in range(f.rows):
                out.append(f"        [{', '.join(rets[i * f.cols:(i + 1) * f.cols])}],")
            out.append("    ]")
        out += ["", ""]
    for name, why in cm.unavailable.items():
        out.append(f"# {name}: not generated: {why}.")
    return "\n".join(out).rstrip() + "\n"


# -- Octave / MATLAB ---------------------------------------------------------------
def octave_sources(cm: CodeModel, prefix: str = "") -> dict[str, str]:
    """{file name: source}: one function file per function (Octave and MATLAB)."""
    n = cm.n
    files = {}
    for f in cm.functions.values():
        body = _Body(f, OCTAVE_STYLE, _one_based)
        fname = f"{prefix}{f.name}"
        rets = [body.output(v) for v in f.values]
        out = [f"function {f.output} = {fname}({', '.join(f.args)})"]
        out.append(f"  % {fname.upper()} {f.doc}.")
        out.append(f"  %   Robot '{safe_text(cm.name)}', {n} joints; generated by {GENERATOR}.")
        for line in _arg_lines(f, n, ""):
            out.append(f"  %   {line}")
        out.append(f"  %   Batches: each argument may be an m x {n} matrix (one state per row);")
        shape = f"m x {f.rows}" if f.cols is None else f"m x {f.rows} x {f.cols}"
        out.append(f"  %   then {f.output} is {shape}.")
        out.append(f"  %   Cost per state: {_op_comment(f)}.")
        first = f.args[0]
        out.append(f"  one = isvector({first});")
        out.append("  if one")
        for a in f.args:
            out.append(f"    {a} = reshape({a}, 1, []);")
        out.append("  end")
        used = set(body.inputs_used)
        for a in f.args:
            for i in range(n):
                if f"{a}{i}" in used:
                    out.append(f"  {a}{i + 1} = {a}(:, {i + 1});")
        out.append(f"  m = size({first}, 1);")
        out += [f"  {name} = {text};" for name, text in body.assignments]
        if f.cols is None:
            out.append(f"  {f.output} = zeros(m, {f.rows});")
            for i in range(f.rows):
                out.append(f"  {f.output}(:, {i + 1}) = {rets[i]};")
            out.append("  if one")
            out.append(f"    {f.output} = {f.output}.';")
            out.append("  end")
        else:
            out.append(f"  {f.output} = zeros(m, {f.rows}, {f.cols});")
            for i in range(f.rows):
                for j in range(f.cols):
                    out.append(f"  {f.output}(:, {i + 1}, {j + 1}) = {rets[i * f.cols + j]};")
            out.append("  if one")
            out.append(f"    {f.output} = reshape({f.output}, {f.rows}, {f.cols});")
            out.append("  end")
        out.append("end")
        out.append("")
        files[f"{fname}.m"] = "\n".join(out)
    return files


# -- Julia ---------------------------------------------------------------------------
def julia_source(cm: CodeModel, prefix: str = "", module: str | None = None) -> str:
    n = cm.n
    module = module or "".join(w.capitalize() for w in _slug(cm.name).split("_")) + "Dynamics"
    out = ['"""', f"Rigid-body dynamics of '{safe_text(cm.name)}' ({n} joints), generated by {GENERATOR}.",
           "", "tau = D(q) qdd + C(q, qd) + G(q) + b(qd). Base Julia only; arguments are",
           f"vectors of {n} numbers (any Real element type), matrices are {n} x {n}.", '"""',
           f"module {module}", "", f"export {', '.join(prefix + f.name for f in cm.functions.values())}",
           ""]
    for f in cm.functions.values():
        body = _Body(f, JULIA_STYLE, _one_based)
        rets = [body.output(v) for v in f.values]
        fname = f"{prefix}{f.name}"
        out.append('"""')
        out.append(f"    {fname}({', '.join(f.args)})")
        out.append("")
        out.append(f"{f.doc}.")
        out.append("")
        for line in _arg_lines(f, n, ""):
            out.append(f"- {line}")
        out.append(f"- cost: {_op_comment(f)}")
        out.append('"""')
        out.append(f"function {fname}({', '.join(f.args)})")
        elt = ", ".join(f"eltype({a})" for a in f.args)
        out.append(f"    T = promote_type({elt}, Float64)")
        used = set(body.inputs_used)
        out.append("    @inbounds begin")
        for a in f.args:
            for i in range(n):
                if f"{a}{i}" in used:
                    out.append(f"        {a}{i + 1} = {a}[{i + 1}]")
        out += [f"        {name} = {text}" for name, text in body.assignments]
        if f.cols is None:
            out.append(f"        {f.output} = Vector{{T}}(undef, {f.rows})")
            for i in range(f.rows):
                out.append(f"        {f.output}[{i + 1}] = {rets[i]}")
        else:
            out.append(f"        {f.output} = Matrix{{T}}(undef, {f.rows}, {f.cols})")
            for i in range(f.rows):
                for j in range(f.cols):
                    out.append(f"        {f.output}[{i + 1}, {j + 1}] = {rets[i * f.cols + j]}")
        out.append("    end")
        out.append(f"    return {f.output}")
        out.append("end")
        out.append("")
    for name, why in cm.unavailable.items():
        out.append(f"# {name}: not generated: {why}.")
    out.append(f"end # module {module}")
    out.append("")
    return "\n".join(out)


def sources(cm: CodeModel, lang: str, prefix: str) -> dict[str, str]:
    """{file name: text} for one language."""
    check_prefix(prefix)
    if lang == "c":
        header = f"{prefix}dynamics.h"
        return {header: c_header(cm, prefix), f"{prefix}dynamics.c": c_source(cm, prefix, header)}
    if lang == "python":
        return {f"{prefix}dynamics.py": python_source(cm)}
    if lang == "octave":
        return octave_sources(cm, prefix)
    if lang == "julia":
        module = "".join(w.capitalize() for w in prefix.split("_") if w) + "Dynamics" if prefix else None
        return {f"{prefix}dynamics.jl": julia_source(cm, module=module)}
    raise ValueError(f"unknown language {lang!r} (use {', '.join(LANGUAGES)})")


__all__ = ["LANGUAGES", "safe_text", "check_prefix", "c_header", "c_source", "python_source", "octave_sources",
           "julia_source", "sources", "literal"]
