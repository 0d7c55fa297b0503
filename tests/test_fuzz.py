"""Property-based tests: valid and mutated robot files, hostile expressions and options.

Every run of the command line must end in exit 0 with finite, correct numbers, or
exit 2 with one line on stderr: never a traceback, a hang, a NaN or a new file.
The budget is small by default (the whole file well under a minute);
ROBODYN_FUZZ_EXAMPLES=500 runs a longer campaign.
"""
import contextlib
import io
import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import robodyn
from robodyn.cli import main
from robodyn.robot.expr import ExpressionError, parse_scalar

EXAMPLES = int(os.environ.get("ROBODYN_FUZZ_EXAMPLES", "0") or 0)
FUZZ = settings(max_examples=EXAMPLES or 25, deadline=None, derandomize=not EXAMPLES,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
FEW = settings(FUZZ, max_examples=EXAMPLES or 5)      # examples that derive a model
TIMEOUT = 120 + 10 * EXAMPLES

HOSTILE = ['__import__("os").system("touch x")', "'touch x'", "9**9**9", "10**400",
           "(2**64)**(2**20)", "exp(800)", "acos(2)", "1/0", "x.__class__", "x[0]",
           "lambda: 1", "open('x', 'w')", "abs(" * 60 + "1" + ")" * 60, "1e400", "nan", "inf",
           "-inf", "sqrt(-1)", "log(0)", "*x", "x if y else z", "cos", "pi", "sign", "E",
           "for", "for_", "theta1_d", "x0", "&a", "*a", "!!python/object/apply:os.system [x]",
           "{a: 1}", "[1, 2]", "", "~", "null", "true", "0x1F", "1_000", "1j", "é", "\u202e",
           "'''", '"""', "$(x)", "*/", "%{"]


# -- expressions -----------------------------------------------------------------------
def arithmetic():
    """(text, exact value) of arithmetic on small numbers: the parser must agree."""
    leaf = st.one_of(st.integers(-50, 50).map(lambda k: (f"({k})", sp.Integer(k))),
                     st.sampled_from([("0.5", sp.Rational(1, 2)), ("1.25", sp.Rational(5, 4)),
                                      ("pi", sp.pi), ("deg(90)", sp.pi / 2)]))

    def combine(children):
        def op(pair):
            (a, x), (b, y), o = pair
            if o == "/" and y == 0:
                return (f"{a}+{b}", x + y)
            value = {"+": x + y, "-": x - y, "*": x * y, "/": x / y if y != 0 else None}[o]
            return (f"({a}{o}{b})", value)
        return st.tuples(children, children, st.sampled_from("+-*/")).map(op)
    return st.recursive(leaf, combine, max_leaves=12)


def expression_text():
    """Anything an attacker might write: tokens of every kind, well or badly formed."""
    token = st.one_of(st.sampled_from(HOSTILE), st.sampled_from(
        ["a", "b", "m1", "E1", "I", "N", "lambda", "beta", "1", "2.5", "1e308", "**", "^", "+",
         "-", "*", "/", "(", ")", ",", ".", "[", "]", "sin(", "atan2(", "foo(", "'", '"', " "]),
        st.text(max_size=5))
    return st.lists(token, max_size=25).map("".join)


@FUZZ
@given(arithmetic())
def test_parser_computes_arithmetic_exactly(pair):
    text, value = pair
    # exact where the text is exact; 0.5 and 1.25 are Floats, so double rounding applies
    got, want = float(parse_scalar(text)), float(value)
    assert abs(got - want) <= 1e-12 * max(1.0, abs(want)), (text, got, want)


@pytest.mark.timeout(TIMEOUT)
@FUZZ
@given(expression_text())
def test_parser_accepts_or_refuses_anything(text):
    try:
        e = parse_scalar(text)
    except ExpressionError as exc:
        assert len(str(exc)) < 400 and "\n" not in str(exc)
        return
    assert isinstance(e, sp.Expr) and not e.has(sp.I, sp.nan, sp.zoo, sp.oo, -sp.oo)
    if not e.free_symbols:
        assert math.isfinite(float(e))
    assert all(not s.name.startswith("_kw") for s in e.free_symbols)


# -- robot files through the command line ------------------------------------------------
@contextlib.contextmanager
def sandbox():
    """An empty working folder; yields it and checks that only `arm.yaml` was added."""
    old = os.getcwd()
    with tempfile.TemporaryDirectory() as folder:
        os.chdir(folder)
        try:
            yield Path(folder)
        finally:
            os.chdir(old)


def cli(folder: Path, *argv):
    """(status, stdout, stderr) in-process; nothing may appear in `folder` but arm.yaml."""
    before = set(os.listdir(folder))
    out, err = io.StringIO(), io.StringIO()
    usage = False
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as exc:              # argparse's own refusal: usage + one line
            rc, usage = exc.code, True
    out, err = out.getvalue(), err.getvalue()
    if usage:
        assert rc == 2 and err.startswith("usage:") and "Traceback" not in err, err
        return rc, out, err
    assert set(os.listdir(folder)) == before, f"files appeared: {set(os.listdir(folder)) - before}"
    assert rc in (0, 2), (rc, err)
    if rc == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("robodyn: error: "), err[:1000]
        assert len(err) < 800
    else:
        assert "Traceback" not in err
    return rc, out, err


def no_nan(text):
    def refuse(name):
        raise AssertionError(f"{name} in the output")
    return json.loads(text, parse_constant=refuse)


@st.composite
def numeric_robot(draw):
    """A valid, fully numeric serial arm of 1 to 3 joints (positive definite D)."""
    n = draw(st.integers(1, 3))
    convention = draw(st.sampled_from(["modified", "standard"]))
    num = st.floats(-1.0, 1.0, allow_nan=False).map(lambda x: round(x, 3))
    angle = st.sampled_from([0, "pi/2", "-pi/2", 0.3])
    joints = []
    for k in range(n):
        kind = draw(st.sampled_from(["revolute", "prismatic"]))
        a, b = round(draw(st.floats(0.05, 1.0)), 4), round(draw(st.floats(0.05, 1.0)), 4)
        c = round(draw(st.floats(abs(a - b) + 0.001, a + b - 0.001)), 4)   # a triangle
        joint = {"name": f"j{k + 1}", "type": kind, "alpha": draw(angle), "a": draw(num),
                 ("theta" if kind == "prismatic" else "d"): draw(num),
                 "link": {"mass": round(draw(st.floats(0.1, 5.0)), 3),
                          "com": [draw(num), draw(num), draw(num)],
                          "inertia": [a, b, c]},
                 "friction": {"viscous": round(draw(st.floats(0, 1)), 3)}}
        joints.append(joint)
    gravity = [0, 0, -9.81]
    return {"name": "fuzz arm", "convention": convention, "gravity": gravity, "joints": joints}


@pytest.mark.timeout(TIMEOUT)
@FEW
@given(numeric_robot(), st.data())
def test_valid_robots_give_the_same_numbers_on_both_routes(robot, data):
    """Lagrange-Euler closed form (symbolic route) and NumPy RNEA agree, through the CLI."""
    import yaml
    n = len(robot["joints"])
    state = st.lists(st.floats(-2, 2).map(lambda x: round(x, 3)), min_size=n, max_size=n)
    q, qd, qdd = data.draw(state), data.draw(state), data.draw(state)
    with sandbox() as folder:
        path = folder / "arm.yaml"
        path.write_text(yaml.safe_dump(robot))
        results = {}
        for route in ("symbolic", "rnea"):
            rc, out, err = cli(folder, "eval", path, "--q", *q, "--qd", *qd, "--qdd", *qdd,
                               "--route", route, "--json")
            assert rc == 0, err
            results[route] = no_nan(out)
    a, b = (np.array(results[r]["tau"]) for r in ("symbolic", "rnea"))
    scale = max(1.0, float(np.abs(b).max()))
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * scale)


BASE = (Path(__file__).resolve().parents[1] / "examples" / "rr_planar.yaml").read_text()


@st.composite
def mutated_file(draw):
    """rr_planar.yaml with one to three mutations of the kinds attackers and typos make."""
    text = BASE
    for _ in range(draw(st.integers(1, 3))):
        lines = text.splitlines()
        kind = draw(st.sampled_from(["value", "delete", "duplicate", "insert", "truncate",
                                     "alias", "key"]))
        k = draw(st.integers(0, max(0, len(lines) - 1)))
        if kind == "value" and ":" in lines[k]:
            head = lines[k].split(":")[0]
            value = draw(st.one_of(st.sampled_from(HOSTILE), expression_text()))
            lines[k] = f"{head}: {json.dumps(value)}"
        elif kind == "delete":
            del lines[k]
        elif kind == "duplicate":
            lines.insert(k, lines[k])
        elif kind == "insert":
            lines.insert(k, draw(st.text(max_size=30)))
        elif kind == "truncate":
            lines = lines[:k]
        elif kind == "alias":
            lines = ["bomb: &a [" + ",".join(["x"] * 9) + "]",
                     "big: &b [" + ",".join(["*a"] * 9) + "]",
                     "bigger: &c [" + ",".join(["*b"] * 9) + "]"] + lines
            lines = [ln.replace("m1", "*c") for ln in lines]
        elif kind == "key" and ":" in lines[k]:
            rest = lines[k].split(":", 1)[1]
            lines[k] = draw(st.sampled_from(["  mass", "  name", "joints", "  type", "values",
                                             "  - name", "convention"])) + ":" + rest
        text = "\n".join(lines) + "\n"
    return text


@pytest.mark.timeout(TIMEOUT)
@FUZZ
@given(mutated_file())
def test_mutated_files_exit_cleanly(text):
    with sandbox() as folder:
        path = folder / "arm.yaml"
        path.write_text(text, encoding="utf-8")
        rc, out, err = cli(folder, "eval", path, "--q", "0.3", "-0.2", "--qd", "1", "0.5",
                           "--route", "rnea", "--json")
        if rc == 0:
            data = no_nan(out)
            assert len(data["tau"]) == 2
    try:                                        # the Python API: a Robot or RobotFileError
        robodyn.loads(text)
    except robodyn.RobotFileError as exc:
        assert len(str(exc)) < 800


@pytest.mark.timeout(TIMEOUT)
@FUZZ
@given(st.lists(st.one_of(st.sampled_from(HOSTILE), expression_text(),
                          st.floats(allow_nan=True, allow_infinity=True).map(repr)),
                min_size=2, max_size=2),
       st.sampled_from(["--q", "--qd", "--tau", "--set"]))
def test_hostile_options_exit_cleanly(values, option):
    with sandbox() as folder:
        argv = ["eval", "rr_planar", "--q", "0.1", "0.2", "--route", "rnea", "--json"]
        if option == "--set":
            argv += ["--set", f"m2={values[0]}", "--set", f"{values[1]}=1"]
        elif option == "--q":
            argv[2:5] = ["--q", *values]
        else:
            argv += [option, *values]
        rc, out, _ = cli(folder, *argv)
        if rc == 0:
            assert all(math.isfinite(x) for x in no_nan(out)["tau"])
