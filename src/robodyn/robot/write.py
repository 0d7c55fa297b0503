"""Robot -> robot file (YAML) that `parse.loads` reads back to the same Robot.

Numbers are written so that they come back bit for bit: integers as integers,
floats as their shortest round-trip decimal (always with a '.', which YAML 1.1
needs to see a float), exact constants and expressions as strings in the
parser's syntax (`pi/2`, `l1/2`, `abs(x)`, `exp(1)`). Strings are quoted
whenever YAML would read them as something else. A robot whose inertia
tensors break the triangle inequality (published sets such as Corke's PUMA 560
do) gets `validate: {triangle_inequality: false}`, without which the parser
would refuse it.

One limit: a float *inside* a symbolic expression (`0.1*l1`) is written with
its shortest round-trip digits; when those are more than 15 the parser reads
them at a higher precision than a double and the expression comes back equal
in value but not bit for bit. Plain numbers (every value of a numeric robot,
everything `load_urdf` produces) are not affected.
"""
from __future__ import annotations

import json
import math

import sympy as sp
import yaml
from sympy.printing.str import StrPrinter

from .expr import FUNCTIONS
from .model import PRISMATIC, REVOLUTE, Robot

SYMPY_FUNCTIONS = {"sin", "cos", "tan", "sqrt", "exp", "log", "asin", "acos", "atan", "atan2"}


class RobotWriteError(ValueError):
    """A Robot holding something the robot file format cannot say."""


def float_text(x: float) -> str:
    """Shortest round-trip decimal that YAML reads as a float."""
    if not math.isfinite(x):
        raise RobotWriteError(f"{x} cannot be written in a robot file")
    text = repr(float(x))
    if "e" in text and "." not in text.split("e")[0]:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}.0e{exponent}"
    return text


class _Printer(StrPrinter):
    """SymPy's str printer, in the parser's dialect, with round-trip floats."""

    def _print_Float(self, expr):
        return float_text(float(expr))

    def _print_Abs(self, expr):
        return f"abs({self._print(expr.args[0])})"

    def _print_Exp1(self, expr):
        return "exp(1)"

    def _print_Function(self, expr):
        name = expr.func.__name__
        if name not in SYMPY_FUNCTIONS or name not in FUNCTIONS:
            raise RobotWriteError(f"the function {name} cannot be written in a robot file "
                                  f"(known: {', '.join(sorted(FUNCTIONS))})")
        return super()._print_Function(expr)

    def _print_ImaginaryUnit(self, expr):
        raise RobotWriteError("complex numbers cannot be written in a robot file")


_PRINTER = _Printer({"order": "none"})


def scalar_text(e) -> str:
    """One scalar as YAML text: a number, or a quoted expression string."""
    e = sp.sympify(e)
    if e.is_Integer:
        return str(int(e))
    if e.is_Float:
        return float_text(float(e))
    return _text(_PRINTER.doprint(e))          # raises for what the parser cannot read


def _text(s: str) -> str:
    """A string as YAML: plain when YAML reads it back unchanged, else double-quoted."""
    try:
        plain = yaml.safe_load(s) == s and s == s.strip() and not any(ch in s for ch in ":#{}[],&*!|>'\"%@`")
    except yaml.YAMLError:
        plain = False
    return s if plain and s else json.dumps(s, ensure_ascii=False)


def _vector(v) -> str:
    return "[" + ", ".join(scalar_text(x) for x in v) + "]"


def _inertia(m) -> str:
    m = sp.Matrix(m)
    if all(x == 0 and x.is_Integer for x in m):
        return "0"
    symmetric = all(m[r, c] == m[c, r] for r in range(3) for c in range(3))
    if not symmetric:
        return "[" + ", ".join(_vector(m.row(r)) for r in range(3)) + "]"
    if all(m[r, c] == 0 and m[r, c].is_Integer for r in range(3) for c in range(3) if r != c):
        return _vector([m[0, 0], m[1, 1], m[2, 2]])
    entries = {"xx": m[0, 0], "yy": m[1, 1], "zz": m[2, 2],
               "xy": m[0, 1], "xz": m[0, 2], "yz": m[1, 2]}
    return "{" + ", ".join(f"{k}: {scalar_text(v)}" for k, v in entries.items()) + "}"


def breaks_triangle_inequality(robot: Robot) -> bool:
    """Whether a numeric inertia tensor of `robot` (file values substituted) is positive
    semi-definite but violates the triangle inequality, as some published sets do: the
    file then needs `validate: {triangle_inequality: false}` to be read back."""
    from .parse import inertia_problem
    numeric = robot.subs()
    for j in numeric.joints:
        inertia = j.link.inertia
        if all(sp.sympify(x).is_number for x in inertia):
            if inertia_problem(inertia) is not None and \
                    inertia_problem(inertia, triangle=False) is None:
                return True
    return False


def robot_to_yaml(robot: Robot, header: str | None = None) -> str:
    """The robot file of `robot`; `header` (lines of text) becomes a leading comment."""
    lines: list[str] = []
    if header:
        lines += [f"# {line}".rstrip() for line in header.splitlines()]
    if robot.names:
        lines.append("name: {" + ", ".join(f"{lang}: {_text(text)}"
                                          for lang, text in robot.names.items()) + "}")
    else:
        lines.append(f"name: {_text(robot.name)}")
    lines.append(f"convention: {robot.convention}")
    if breaks_triangle_inequality(robot):
        lines.append("validate: {triangle_inequality: false}")
    lines.append(f"gravity: {_vector(robot.gravity)}")
    lines.append("joints:")
    for j in robot.joints:
        if j.type not in (REVOLUTE, PRISMATIC):
            raise RobotWriteError(f"joint {j.name}: unknown type {j.type!r}")
        lines.append(f"  - name: {_text(j.name)}")
        lines.append(f"    type: {j.type}")
        own = "theta" if j.type == REVOLUTE else "d"
        for key in ("alpha", "a", "d", "theta", "offset"):
            value = getattr(j, key)
            if key == own:
                if value != 0:
                    raise RobotWriteError(f"joint {j.name}: {key} is the joint variable; a "
                                          "constant part belongs in offset")
                continue
            if not (value == 0 and sp.sympify(value).is_Integer):
                lines.append(f"    {key}: {scalar_text(value)}")
        lines.append("    link:")
        lines.append(f"      mass: {scalar_text(j.link.mass)}")
        lines.append(f"      com: {_vector(j.link.com)}")
        lines.append(f"      inertia: {_inertia(j.link.inertia)}")
        friction = [(k, getattr(j, k)) for k in ("viscous", "coulomb")]
        if any(not (v == 0 and sp.sympify(v).is_Integer) for _, v in friction):
            lines.append("    friction: {" + ", ".join(f"{k}: {scalar_text(v)}"
                                                      for k, v in friction) + "}")
        if not (j.armature == 0 and sp.sympify(j.armature).is_Integer):
            lines.append(f"    armature: {scalar_text(j.armature)}")
    if robot.tool is not None:
        lines.append(f"tool: {{xyz: {_vector(robot.tool.xyz)}, rpy: {_vector(robot.tool.rpy)}}}")
    if robot.values:
        lines.append("values:")
        for sym, value in sorted(robot.values.items(), key=lambda kv: kv[0].name):
            lines.append(f"  {_text(sym.name)}: {float_text(float(value))}")
    return "\n".join(lines) + "\n"


__all__ = ["robot_to_yaml", "scalar_text", "float_text", "breaks_triangle_inequality",
           "RobotWriteError"]
