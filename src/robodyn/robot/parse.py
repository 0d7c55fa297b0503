"""Robot file (YAML) -> Robot, with errors that name the file, the entry and the problem."""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import sympy as sp
import yaml

from .expr import RESERVED, ExpressionError, excerpt, is_valid_name, parse_scalar
from .model import CONVENTIONS, JOINT_TYPES, Joint, Link, Robot, Tool, joint_symbol
from .safe_yaml import MAX_FILE_BYTES, YAMLLimitError, safe_load

TOP_KEYS = {"name", "convention", "gravity", "joints", "tool", "values", "source", "description",
            "validate"}
VALIDATE_KEYS = {"triangle_inequality"}
NAME_LANGUAGES = ("en", "tr")
JOINT_KEYS = {"name", "type", "alpha", "a", "d", "theta", "offset", "link", "friction", "armature"}
LINK_KEYS = {"mass", "com", "inertia"}
FRICTION_KEYS = {"viscous", "coulomb"}
TOOL_KEYS = {"xyz", "rpy"}
INERTIA_KEYS = {"xx", "yy", "zz", "xy", "xz", "yz"}
MAX_JOINTS = 64
MAX_NAME = 200              # characters of the robot's name
TRIANGLE_HINT = ("; an identified parameter set may break it: add "
                 "'validate: {triangle_inequality: false}' to the file to accept it")


class RobotFileError(ValueError):
    """A bad robot description. `str()` is the whole message a user sees."""

    def __init__(self, file: str, entry: str, problem: str):
        problem = " ".join(str(problem).split())        # one line, whatever the input held
        self.file, self.entry, self.problem = file, entry, problem
        where = f"{file}: {entry}: " if entry else f"{file}: "
        super().__init__(where + problem)


def load_file(path: str | Path) -> Robot:
    path = Path(path)
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise RobotFileError(str(path), "", f"file of {path.stat().st_size} bytes is too "
                                 f"large for a robot description (at most {MAX_FILE_BYTES})")
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RobotFileError(str(path), "", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise RobotFileError(str(path), "", f"cannot read: {exc}") from None
    return loads(text, source=str(path))


def loads(text: str, source: str = "<string>") -> Robot:
    if len(text) > MAX_FILE_BYTES:
        raise RobotFileError(source, "", f"text of {len(text)} characters is too large for a "
                             f"robot description (at most {MAX_FILE_BYTES})")
    try:
        data = safe_load(text)
    except YAMLLimitError as exc:
        mark = exc.problem_mark
        at = f"line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise RobotFileError(source, at, exc.problem) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "YAML"
        if isinstance(exc, yaml.reader.ReaderError):
            at = f"character {exc.position + 1}"
            problem = f"{exc.reason} (#x{exc.character:04x})" if isinstance(
                exc.character, int) else str(exc.reason)
        else:
            problem = str(getattr(exc, "problem", None) or exc)
        raise RobotFileError(source, at, f"invalid YAML: {problem}") from None
    return from_dict(data, source=source)


def from_dict(data: Any, source: str = "<dict>") -> Robot:
    return _Parser(source).robot(data)


class _Parser:
    def __init__(self, source: str):
        self.source = source

    def fail(self, entry: str, problem: str):
        raise RobotFileError(self.source, entry, problem)

    # -- small pieces ------------------------------------------------------
    def keys(self, entry: str, data: Any, allowed: set[str], what: str) -> dict:
        if not isinstance(data, dict):
            self.fail(entry, f"expected a mapping ({what}), got {_kind(data)}")
        unknown = sorted(str(k) for k in data if k not in allowed)
        if unknown:
            self.fail(entry, f"unknown key {excerpt(unknown[0])} "
                      f"(allowed: {', '.join(sorted(allowed))})")
        return data

    def scalar(self, entry: str, value: Any) -> sp.Expr:
        try:
            return parse_scalar(value, self.symbols)
        except ExpressionError as exc:
            self.fail(entry, str(exc))

    def vector(self, entry: str, value: Any, length: int = 3) -> sp.ImmutableMatrix:
        if not isinstance(value, (list, tuple)):
            self.fail(entry, f"expected a list of {length} values, got {_kind(value)}")
        if len(value) != length:
            self.fail(entry, f"expected {length} values, got {len(value)}")
        return sp.ImmutableMatrix([self.scalar(f"{entry}[{k}]", v) for k, v in enumerate(value)])

    # -- the file ----------------------------------------------------------
    def robot(self, data: Any) -> Robot:
        data = self.keys("", data, TOP_KEYS, "the robot description")
        joints_data = data.get("joints")
        if not isinstance(joints_data, list) or not joints_data:
            self.fail("joints", "expected a non-empty list of joints"
                      if "joints" in data else "missing key 'joints'")
        if len(joints_data) > MAX_JOINTS:
            self.fail("joints", f"{len(joints_data)} joints; robodyn handles at most {MAX_JOINTS}")

        # joint variable names first: they must win over parameter symbols
        names = []
        for k, jd in enumerate(joints_data):
            entry = f"joint {k + 1}"
            if not isinstance(jd, dict):
                self.fail(entry, f"expected a mapping, got {_kind(jd)}")
            name = jd.get("name", f"q{k + 1}")
            if isinstance(name, str) and len(name) > 64:
                self.fail(f"{entry}: key 'name'", f"{excerpt(name)} is too long (at most 64)")
            if not is_valid_name(name):
                why = (f"{name!r} is a function or constant of expressions"
                       if isinstance(name, str) and name in RESERVED
                       else f"{excerpt(name)} is not usable as a variable name (letters, digits "
                       "and _, not starting with a digit or _, not a Python keyword)")
                self.fail(f"{entry}: key 'name'", why)
            if name in names:
                self.fail(f"{entry} ({name}): key 'name'", f"duplicate joint name {name!r}")
            names.append(name)
        derived = {f"{m}{suffix}": (k, m) for k, m in enumerate(names) for suffix in ("_d", "_dd")}
        for k, name in enumerate(names):
            if name in derived:
                other, base = derived[name]
                kind = "velocity" if name == base + "_d" else "acceleration"
                self.fail(f"joint {k + 1} ({name}): key 'name'",
                          f"{name!r} is the {kind} of joint {other + 1} ({base}); rename the joint")
        self.symbols = {}
        for name in names:
            for suffix in ("", "_d", "_dd"):
                self.symbols[name + suffix] = joint_symbol(name + suffix)

        convention = data.get("convention", "modified")
        if not isinstance(convention, str) or convention not in CONVENTIONS:
            self.fail("convention", f"unknown convention {excerpt(convention)} "
                      f"(use {' or '.join(CONVENTIONS)})")
        gravity = self.vector("gravity", data.get("gravity", [0, 0, "-g"]))
        joints = tuple(self.joint(k, names[k], jd) for k, jd in enumerate(joints_data))
        tool = self.tool(data["tool"]) if data.get("tool") is not None else None
        values = self.values(data.get("values") or {}, names)
        name, by_language = self.name(data.get("name", Path(self.source).stem))
        robot = Robot(name=name, convention=convention, gravity=gravity, joints=joints,
                      tool=tool, values=values, source=self.source, symbols=dict(self.symbols),
                      names=by_language)
        self.check_constant(robot)
        self.check_reserved(robot)
        checks = self.keys("validate", data.get("validate") or {}, VALIDATE_KEYS,
                           "checks to switch off, e.g. triangle_inequality: false")
        triangle = checks.get("triangle_inequality", True)
        if not isinstance(triangle, bool):
            self.fail("validate: key 'triangle_inequality'", "expected true or false")
        robot = dataclasses.replace(robot, validate=dict(checks))
        self.check_values_used(robot)
        self.check_physical(robot)
        return robot

    def name(self, value: Any) -> tuple[str, dict[str, str]]:
        """`name: text` or `name: {tr: "Örnek 1.5.1", en: "Example 1.5.1"}` (English first)."""
        if isinstance(value, str):
            if len(value) > MAX_NAME:
                self.fail("name", f"{len(value)} characters; at most {MAX_NAME}")
            return value, {}
        if not isinstance(value, dict) or not value:
            self.fail("name", f"expected text or a mapping {{tr: ..., en: ...}}, got {_kind(value)}")
        for lang, text in value.items():
            if lang not in NAME_LANGUAGES:
                self.fail(f"name: key {excerpt(str(lang))}", f"unknown language (use {', '.join(NAME_LANGUAGES)})")
            if not isinstance(text, str) or not text.strip():
                self.fail(f"name: key {lang!r}", f"expected text, got {_kind(text)}")
            if len(text) > MAX_NAME:
                self.fail(f"name: key {lang!r}", f"{len(text)} characters; at most {MAX_NAME}")
        return value.get("en") or next(iter(value.values())), dict(value)

    def joint(self, k: int, name: str, jd: dict) -> Joint:
        entry = f"joint {k + 1} ({name})"
        self.keys(entry, jd, JOINT_KEYS, "a joint")
        jtype = jd.get("type")
        if jtype is None:
            self.fail(f"{entry}: key 'type'", "missing (revolute or prismatic)")
        if not isinstance(jtype, str) or jtype not in JOINT_TYPES:
            self.fail(f"{entry}: key 'type'", f"unknown joint type {excerpt(jtype)} "
                      "(use revolute or prismatic)")
        dh = {key: self.scalar(f"{entry}: key '{key}'", jd.get(key, 0))
              for key in ("alpha", "a", "d", "theta", "offset")}
        own = "theta" if jtype == "revolute" else "d"
        if dh[own] != 0:
            self.fail(f"{entry}: key '{own}'", f"a {jtype} joint's {own} is its variable "
                      f"{name}; use 'offset' for a constant part")
        for key, e in dh.items():
            used = sorted(s.name for s in set(self.symbols.values()) & e.free_symbols)
            if used:
                self.fail(f"{entry}: key '{key}'", f"DH constants cannot contain joint variables "
                          f"or their derivatives ({', '.join(used)})")
        link = self.link(entry, jd.get("link"))
        friction = self.keys(f"{entry}: key 'friction'", jd.get("friction") or {}, FRICTION_KEYS,
                             "friction: viscous, coulomb")
        viscous = self.scalar(f"{entry}: key 'friction.viscous'", friction.get("viscous", 0))
        coulomb = self.scalar(f"{entry}: key 'friction.coulomb'", friction.get("coulomb", 0))
        armature = self.scalar(f"{entry}: key 'armature'", jd.get("armature", 0))
        return Joint(name=name, type=jtype, link=link, viscous=viscous, coulomb=coulomb,
                     armature=armature, **dh)

    def link(self, entry: str, ld: Any) -> Link:
        if ld is None:
            self.fail(f"{entry}: key 'link'", "missing (mass, com, inertia of the moved body)")
        ld = self.keys(f"{entry}: key 'link'", ld, LINK_KEYS, "a link: mass, com, inertia")
        if "mass" not in ld:
            self.fail(f"{entry}: key 'link.mass'", "missing")
        mass = self.scalar(f"{entry}: key 'link.mass'", ld["mass"])
        com = self.vector(f"{entry}: key 'link.com'", ld.get("com", [0, 0, 0]))
        inertia = self.inertia(f"{entry}: key 'link.inertia'", ld.get("inertia", 0))
        return Link(mass, com, inertia)

    def inertia(self, entry: str, value: Any) -> sp.ImmutableMatrix:
        if isinstance(value, (int, float, str)) and not isinstance(value, bool):
            e = self.scalar(entry, value)
            if e != 0:
                self.fail(entry, "a single value must be 0; give [Ixx, Iyy, Izz], "
                          "a mapping or a 3x3 matrix")
            return sp.ImmutableMatrix(sp.zeros(3, 3))
        if isinstance(value, dict):
            self.keys(entry, value, INERTIA_KEYS, "inertia entries xx yy zz xy xz yz")
            e = {k: self.scalar(f"{entry}.{k}", value.get(k, 0)) for k in INERTIA_KEYS}
            return sp.ImmutableMatrix([[e["xx"], e["xy"], e["xz"]],
                                       [e["xy"], e["yy"], e["yz"]],
                                       [e["xz"], e["yz"], e["zz"]]])
        if isinstance(value, list) and value and all(isinstance(r, list) for r in value):
            if len(value) != 3 or any(len(r) != 3 for r in value):
                self.fail(entry, "a matrix inertia must be 3x3")
            m = sp.ImmutableMatrix([[self.scalar(f"{entry}[{r}][{c}]", value[r][c])
                                     for c in range(3)] for r in range(3)])
            scale = max([abs(float(x)) for x in m if x.is_number] or [0.0])
            for r, c in ((0, 1), (0, 2), (1, 2)):
                diff = sp.simplify(m[r, c] - m[c, r])
                # numbers written from a float computation may differ in the last bits
                if diff != 0 and not (diff.is_number and abs(float(diff)) <= 1e-9 * scale):
                    self.fail(entry, f"inertia is not symmetric: [{r}][{c}] = {m[r, c]} "
                              f"but [{c}][{r}] = {m[c, r]}")
            return sp.ImmutableMatrix(3, 3, lambda r, c: m[min(r, c), max(r, c)])
        if isinstance(value, list):
            v = self.vector(entry, value)
            return sp.ImmutableMatrix(sp.diag(*v))
        self.fail(entry, f"expected 0, [Ixx, Iyy, Izz], a mapping or a 3x3 matrix, got {_kind(value)}")

    def tool(self, td: Any) -> Tool:
        td = self.keys("tool", td, TOOL_KEYS, "a tool frame: xyz, rpy")
        return Tool(self.vector("tool: key 'xyz'", td.get("xyz", [0, 0, 0])),
                    self.vector("tool: key 'rpy'", td.get("rpy", [0, 0, 0])))

    def values(self, vd: Any, names: list[str]) -> dict[sp.Symbol, float]:
        if not isinstance(vd, dict):
            self.fail("values", f"expected a mapping of names to numbers, got {_kind(vd)}")
        out = {}
        for key, v in vd.items():
            entry = f"values: key {excerpt(key) if isinstance(key, str) else _kind(key)}"
            if not isinstance(key, str) or not key.isidentifier():
                self.fail(entry, "not a symbol name")
            if key in self.symbols:
                self.fail(entry, f"{key!r} is a joint variable, not a parameter")
            if key in RESERVED:
                self.fail(entry, f"{key!r} is a function or constant of expressions, "
                          "not a parameter")
            e = self.scalar(entry, v)
            if e.free_symbols:
                self.fail(entry, f"expected a number, got the expression {e}")
            out[self.symbols.get(key) or parse_scalar(key)] = float(e)
        return out

    # -- whole-robot checks ------------------------------------------------
    def check_constant(self, robot: Robot) -> None:
        """Links, friction, the tool and gravity are constants: no joint variables in them
        (a COM that moved with q would make the Lagrangian something else)."""
        variables = set(self.symbols.values())

        def check(entry, exprs):
            used = sorted({s.name for e in exprs for s in sp.sympify(e).free_symbols} &
                          {v.name for v in variables})
            if used:
                self.fail(entry, f"must be constant, but uses the joint variable(s) {', '.join(used)}")

        for k, j in enumerate(robot.joints):
            entry = f"joint {k + 1} ({j.name})"
            check(f"{entry}: key 'link.mass'", [j.link.mass])
            check(f"{entry}: key 'link.com'", j.link.com)
            check(f"{entry}: key 'link.inertia'", j.link.inertia)
            check(f"{entry}: key 'friction'", [j.viscous, j.coulomb])
            check(f"{entry}: key 'armature'", [j.armature])
        check("gravity", robot.gravity)
        if robot.tool is not None:
            check("tool", list(robot.tool.xyz) + list(robot.tool.rpy))

    def check_reserved(self, robot: Robot) -> None:
        """Parameters must not collide with the names robodyn gives velocities, with the
        function names it prints, or (keywords renamed `for` -> `for_`) with each other."""
        import keyword
        taken = {s.name for s in robot.qd + robot.qdd}
        params = {p.name for p in robot.parameters}
        every = params | taken | {s.name for s in robot.q}
        for name in sorted(params):
            if name in taken:
                self.fail("parameters", f"the name {name!r} is reserved for a joint velocity or "
                          "acceleration; rename the parameter")
            if name in RESERVED:
                self.fail("parameters", f"the name {name!r} is a function robodyn writes into "
                          "its output; rename the parameter")
            if name.startswith("_"):
                self.fail("parameters", f"the name {excerpt(name)} starts with an underscore: "
                          "those are robodyn's own names (and Python's); rename the parameter")
            if keyword.iskeyword(name) and name + "_" in every:
                self.fail("parameters", f"{name!r} is a Python keyword, written {name}_ in "
                          f"JSON, and {name}_ is also a name of this robot; rename one")
        if "E" in params and any(sp.sympify(e).has(sp.E) for e in robot.expressions()):
            self.fail("parameters", "the parameter 'E' and Euler's number e (exp(1)) both "
                      "appear; they would print alike: rename the parameter")

    def check_values_used(self, robot: Robot) -> None:
        """A value for a name the robot never uses is a typo (m3 for m2) or a stale entry."""
        used = set(robot.parameters)
        for sym in robot.values:
            if sym not in used:
                known = ", ".join(p.name for p in robot.parameters) or "none"
                self.fail(f"values: key {sym.name!r}", f"the robot uses no parameter "
                          f"{sym.name!r} (parameters: {known})")

    def check_physical(self, robot: Robot, overrides: dict | None = None) -> None:
        """Negative masses and impossible inertia tensors, where they are numbers.

        The file's `validate: {triangle_inequality: false}` accepts identified parameter
        sets that break the triangle inequality, as published PUMA 560 values do;
        positive semi-definiteness is still required. `overrides` (--set) are checked too.
        """
        triangle = robot.validate.get("triangle_inequality", True)
        numeric = robot.subs(overrides)
        for k, (j, jn) in enumerate(zip(robot.joints, numeric.joints)):
            entry = f"joint {k + 1} ({j.name})"
            m = jn.link.mass
            if m.is_number and float(m) < 0:
                self.fail(f"{entry}: key 'link.mass'", f"negative mass {m}")
            inertia = jn.link.inertia
            if all(x.is_number for x in inertia):
                # a massless link carrying only rotational inertia (a lumped rotor, as in
                # Corke's PUMA 560 link 1) need not satisfy the triangle inequality
                massless = m.is_number and float(m) == 0
                problem = inertia_problem(inertia, triangle=triangle and not massless)
                if problem:
                    hint = TRIANGLE_HINT if "triangle inequality" in problem else ""
                    self.fail(f"{entry}: key 'link.inertia'", problem + hint)
            for key in ("viscous", "coulomb", "armature"):
                val = getattr(jn, key)
                if val.is_number and float(val) < 0:
                    self.fail(f"{entry}: key '{key}'", f"negative {key} {val}")


def check_values(robot: Robot, overrides: dict) -> None:
    """Masses and inertias stay physical with `overrides` (e.g. --set m1=-1): RobotFileError."""
    parser = _Parser(robot.source)
    parser.check_physical(robot, overrides)


def inertia_problem(inertia: sp.Matrix, triangle: bool = True) -> str | None:
    """Why a numeric inertia tensor is not physical, or None."""
    import numpy as np
    a = np.array(inertia.tolist(), dtype=float)
    eig = np.linalg.eigvalsh(a)
    tol = 1e-12 * max(1.0, float(np.abs(eig).max()))
    if eig.min() < -tol:
        return f"inertia is not positive semi-definite (principal moments {', '.join(f'{e:g}' for e in eig)})"
    e1, e2, e3 = sorted(eig)
    if triangle and e1 + e2 < e3 - tol:
        return (f"principal moments {e1:g}, {e2:g}, {e3:g} violate the triangle inequality "
                f"({e1:g} + {e2:g} < {e3:g})")
    return None


def _kind(v: Any) -> str:
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if v is None:
        return "nothing"
    return f"{type(v).__name__} {excerpt(v) if isinstance(v, str) else excerpt(str(v))}"
