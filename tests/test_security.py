"""One regression test per attack of issue 8: nothing in a robot file ever runs.

Each case runs in-process (robodyn.cli.main) inside an empty folder and checks the
exit status, that the message is one line, and that no file appeared there (the
injected commands would `touch x`). pytest-timeout bounds each test: bombs must
fail in seconds, never hang.
"""
import json
import os
import signal
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import robodyn
from robodyn.cli import main
from robodyn.robot.expr import ExpressionError, parse_scalar

ROOT = Path(__file__).resolve().parents[1]
TOUCH = '__import__("os").system("touch x")'
RR = """\
name: {name}
convention: modified
gravity: [0, -g, 0]
joints:
  - name: theta1
    type: revolute
    link: {{mass: {mass}, com: [l1, 0, 0], inertia: [0.01, 0.01, 0.01]}}
  - name: theta2
    type: revolute
    a: l1
    link: {{mass: m2, com: [l2, 0, 0], inertia: [0.01, 0.01, 0.01]}}
values: {{l1: 1.0, l2: 0.8, m2: 1.5, g: 9.81{extra}}}
"""


def rr(name="RR", mass="2.0", extra=""):
    return RR.format(name=name, mass=mass, extra=extra)


@pytest.fixture
def cwd(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run(capsys, *argv):
    """(exit status, stdout, stderr) of the command, in-process."""
    capsys.readouterr()
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def refused(capsys, folder, *argv, needle=None):
    """The command exits 2 with one line naming the problem, and writes nothing."""
    before = set(os.listdir(folder))
    rc, out, err = run(capsys, *argv)
    assert rc == 2, (rc, out[:300], err[:300])
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("robodyn: error:"), err[:500]
    assert "Traceback" not in err and len(err) < 600
    if needle:
        assert needle in err, err
    assert set(os.listdir(folder)) == before, "a file appeared"
    return err


def robot_file(folder, text, name="arm.yaml"):
    path = Path(folder) / name
    path.write_text(text, encoding="utf-8")
    return path


# -- a robot file executes shell commands ---------------------------------------------
@pytest.mark.timeout(20)
@pytest.mark.parametrize("mass", [f">-\n        '{TOUCH}'", f'"{TOUCH}"',
                                  "\"'__import__(\\\"os\\\").system(\\\"touch x\\\")'\"",
                                  '"(lambda: 1)()"', '"m1.__class__"', '"m1[0]"',
                                  '"getattr(m1, \'x\')"', '"eval(\'1\')"'])
def test_expression_in_file_runs_nothing(cwd, capsys, mass):
    path = robot_file(cwd, rr(mass=mass))
    refused(capsys, cwd, "derive", path)
    assert not (cwd / "x").exists()


@pytest.mark.timeout(20)
@pytest.mark.parametrize("option", ["--q", "--set", "--force"])
def test_expression_in_options_runs_nothing(cwd, capsys, option):
    path = robot_file(cwd, rr())
    argv = ["eval", path, "--q", "0", "0"]
    if option == "--q":
        argv = ["eval", path, "--q", TOUCH, "0"]
    elif option == "--set":
        argv += ["--set", f"m2={TOUCH}"]
    else:
        argv += ["--force", TOUCH, "0", "0", "0", "0", "0"]
    refused(capsys, cwd, *argv, needle="can be called")
    assert not (cwd / "x").exists()


@pytest.mark.timeout(20)
def test_expression_in_values_and_api_runs_nothing(cwd, capsys):
    refused(capsys, cwd, "eval", robot_file(cwd, rr(extra=f", m9: '{TOUCH}'")), "--q", "0", "0")
    with pytest.raises(robodyn.RobotFileError, match="can be called"):
        robodyn.loads(rr(mass=f"'{TOUCH}'"))
    with pytest.raises(ExpressionError):
        parse_scalar(TOUCH)
    with pytest.raises(ExpressionError):                # values given to the API as text
        robodyn.load("rr_planar").subs({"m2": TOUCH})
    with pytest.raises((ValueError, TypeError)):
        robodyn.load("rr_planar").numeric({"m2": TOUCH})
    assert not (cwd / "x").exists()


def test_identifiers_stay_symbols():
    e = parse_scalar("E1 + I + N + S + Q + beta + gamma + zeta + lambda")
    assert e == sum(sp.Symbol(s) for s in "E1 I N S Q beta gamma zeta lambda".split())
    assert parse_scalar("2^3 + deg(180) - atan2(1, 1)") == 8 + sp.pi - sp.pi / 4


# -- a robot name becomes code -----------------------------------------------------------
HOSTILE_NAMES = [
    "x */ int injected(void) { return 42; } /*",
    'x """; import os; os.system("touch x"); """',
    "x $(run(`touch x`)) \\ \" ' ??/",
    "x\n%} system('touch x') %{\nend",
]


def _numeric_rr(name):
    return robodyn.loads(rr(name=json.dumps(name)).replace("[l1, 0, 0]", "[1.0, 0, 0]"))


@pytest.mark.timeout(120)
@pytest.mark.parametrize("name", HOSTILE_NAMES)
def test_hostile_name_is_only_data_in_generated_code(cwd, name):
    from robodyn.codegen import generate, sources
    cm = generate(_numeric_rr(name))
    c = sources(cm, "c", "arm_")
    for text in c.values():                 # the name stays inside its comment
        assert "x */" not in text and '"""' not in text
    for fname, text in c.items():
        (cwd / fname).write_text(text)
    cc = subprocess.run(["cc", "-c", "-std=c99", "-Werror=comment", "arm_dynamics.c", "-o", "a.o"],
                        capture_output=True, text=True)
    assert cc.returncode == 0, cc.stderr
    symbols = subprocess.run(["nm", "a.o"], capture_output=True, text=True).stdout
    assert "injected" not in symbols and "arm_inverse_dynamics" in symbols

    (py,) = sources(cm, "python", "arm_").values()
    ns: dict = {}
    exec(compile(py, "arm_dynamics.py", "exec"), ns)       # importing it runs nothing else
    assert sorted(k for k in ns if not k.startswith("_")) == sorted(
        ["cos", "sin"] + [f"{f}" for f in cm.functions])
    assert ns["__doc__"].startswith("Rigid-body dynamics of")

    (jl,) = sources(cm, "julia", "arm_").values()
    docstrings = jl.split('"""')[1::2]
    assert all("$" not in d and "\\" not in d for d in docstrings)
    for text in sources(cm, "octave", "arm_").values():
        for line in text.splitlines():
            if "Robot" in line:
                assert line.lstrip().startswith("%") and "%}" not in line and "%{" not in line
    assert not (cwd / "x").exists()


@pytest.mark.timeout(300)
def test_compile_with_hostile_name_does_not_fall_back(cwd):
    robot = _numeric_rr(HOSTILE_NAMES[0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")                  # a fallback warns: make it fail
        fast = robot.compile(cache_dir=cwd / "cache")
    from robodyn.codegen.compile import CompiledDynamics
    assert isinstance(fast, CompiledDynamics)
    q, qd, qdd = np.array([0.3, -0.4]), np.array([0.5, 1.0]), np.array([0.2, -0.1])
    np.testing.assert_allclose(fast.inverse_dynamics(q, qd, qdd),
                               robot.numeric().inverse_dynamics(q, qd, qdd), rtol=1e-9)


@pytest.mark.timeout(120)
def test_empty_prefix_macros_do_not_collide(cwd, capsys):
    path = robot_file(cwd, rr())
    rc, _, err = run(capsys, "codegen", path, "--lang", "c", "--prefix", "", "-o", cwd / "gen")
    assert rc == 0, err
    header = (cwd / "gen" / "dynamics.h").read_text()
    assert "#define N " not in header and "#define ROBODYN_N 2" in header
    main_c = textwrap.dedent("""\
        #include "dynamics.h"
        static const int N = 7;           /* a user's own N, as a parameter might be called */
        int main(void) { double q[ROBODYN_N] = {0}, g[ROBODYN_N]; gravity(q, g); return N - 7; }
        """)
    (cwd / "gen" / "main.c").write_text(main_c)
    cc = subprocess.run(["cc", "-std=c99", "main.c", "dynamics.c", "-lm", "-o", "m"],
                        cwd=cwd / "gen", capture_output=True, text=True)
    assert cc.returncode == 0, cc.stderr
    refused(capsys, cwd, "codegen", path, "--prefix", "a;b", "-o", cwd / "gen2")


# -- bombs ---------------------------------------------------------------------------------
LAUGHS = ("lol: &a [l, l, l, l, l, l, l, l, l]\n"
          + "".join(f"lol{k}: &{chr(98 + k)} [{', '.join(['*' + chr(97 + k)] * 9)}]\n"
                    for k in range(8)))


@pytest.mark.timeout(20)
@pytest.mark.parametrize("where", ["mass", "name", "type", "convention", "values"])
def test_billion_laughs(cwd, capsys, where):
    text = rr()
    if where == "mass":
        text = text.replace("mass: 2.0", "mass: *i")
    elif where == "name":
        text = text.replace("name: theta1", "name: *i")
    elif where == "type":
        text = text.replace("type: revolute", "type: *i", 1)
    elif where == "convention":
        text = text.replace("convention: modified", "convention: *i")
    else:
        text = text.replace("values: {", "values: {m7: *i, ")
    # the anchors must come first; a robot file refuses unknown top-level keys anyway,
    # but the expansion is refused before any key is looked at
    err = refused(capsys, cwd, "derive", robot_file(cwd, LAUGHS + text), needle="expands")
    assert len(err) < 300


@pytest.mark.timeout(20)
@pytest.mark.parametrize("text", ["9**9**9", "10**400", "(2**64)**(2**20)", "exp(800)",
                                  "acos(2)", "1/0", "log(0)", "sqrt(-1)", "1e400", "2**-2000",
                                  "abs(" * 100_000 + "m" + ")" * 100_000,
                                  "+".join(["a"] * 100_000), "-" * 5000 + "a",
                                  "(" * 300 + "a" + ")" * 300])
def test_expression_bombs_fail_fast(cwd, capsys, text):
    refused(capsys, cwd, "derive", robot_file(cwd, rr(mass=json.dumps(text))))
    if len(text) < 100:
        refused(capsys, cwd, "eval", robot_file(cwd, rr(), "b.yaml"), "--q", text, "0")
        refused(capsys, cwd, "eval", robot_file(cwd, rr(), "b.yaml"), "--q", "0", "0",
                "--set", f"m2={text}")


@pytest.mark.timeout(20)
def test_deeply_nested_lists(cwd, capsys):
    text = rr().replace("[l1, 0, 0]", "[" * 1000 + "]" * 1000)
    refused(capsys, cwd, "derive", robot_file(cwd, text), needle="nested")


@pytest.mark.timeout(60)
def test_simulation_that_blows_up_gives_up(cwd, capsys):
    refused(capsys, cwd, "simulate", "rr_planar", "--qd0", "1e200", "0", "-o", cwd / "d",
            needle="blew up")
    assert not (cwd / "d").exists()


# -- silently wrong --------------------------------------------------------------------
@pytest.mark.timeout(20)
@pytest.mark.parametrize("text,needle", [
    (rr() + "joints: []\n", "duplicate key 'joints'"),
    (rr(mass="-1, mass: 5"), "duplicate key 'mass'"),
    (rr().replace("name: theta2", "name: theta1_d"), "velocity of joint 1"),
    (rr(mass="for + for_"), "keyword"),
    (rr(mass="cos"), "is a function"),
    (rr(mass="sign"), "sign"),
    (rr(extra=", pi: 1"), "'pi'"),
    (rr(extra=", m3: 1"), "no parameter 'm3'"),
    (rr().replace("[0.01, 0.01, 0.01]", "[1, 1, 3]", 1), "validate: {triangle_inequality: false}"),
])
def test_collisions_and_typos_refused(cwd, capsys, text, needle):
    refused(capsys, cwd, "derive", robot_file(cwd, text), needle=needle)


@pytest.mark.timeout(120)
def test_parameter_x0_does_not_collide_with_subexpressions(cwd, capsys):
    """τ from the recursive form's JSON, read as the spec says, equals the NumPy RNEA's."""
    path = robot_file(cwd, rr(mass="x0", extra=", x0: 2.0"))
    rc, out, err = run(capsys, "derive", path, "--method", "recursive", "--json")
    assert rc == 0, err
    data = json.loads(out)
    assert data["form"] == "recursive" and "x0" in data["parameters"]
    assert all(name != "x0" for name, _ in data["subexpressions"])
    robot = robodyn.load(path)
    q, qd, qdd = [0.4, -0.7], [1.1, 0.3], [0.5, -0.2]
    tau = evaluate_json(data, robot, q, qd, qdd)
    np.testing.assert_allclose(tau, robot.numeric().inverse_dynamics(q, qd, qdd), rtol=1e-9)


def evaluate_json(data, robot, q, qd, qdd) -> np.ndarray:
    """The spec's reading: sympify with the listed names as Symbols, subexpressions in order."""
    names = data["q"] + data["qd"] + data["qdd"] + data["parameters"]
    names += [s for s, _ in data.get("subexpressions", [])]
    local = {n: sp.Symbol(n) for n in names}
    renamed = data.get("renamed", {})
    table = {sp.Symbol(n): v for n, v in zip(data["q"] + data["qd"] + data["qdd"], q + qd + qdd)}
    for p in data["parameters"]:
        table[sp.Symbol(p)] = float(robot.values[sp.Symbol(renamed.get(p, p))])
    for name, text in data.get("subexpressions", []):
        table[sp.Symbol(name)] = sp.sympify(text, locals=local).xreplace(table)
    return np.array([float(sp.sympify(t, locals=local).xreplace(table)) for t in data["tau"]])


# -- NaN instead of an error -------------------------------------------------------------
@pytest.mark.timeout(60)
@pytest.mark.parametrize("route", ["symbolic", "rnea"])
def test_singular_mass_matrix_is_an_error_on_every_route(cwd, capsys, route):
    refused(capsys, cwd, "eval", "rr_planar", "--set", "m2=0", "--q", "0", "0",
            "--tau", "1", "0.001", "--route", route, needle="singular")


@pytest.mark.timeout(60)
@pytest.mark.parametrize("command", ["animate", "simulate"])
def test_singular_mass_matrix_in_simulations(cwd, capsys, command):
    out = cwd / ("a.gif" if command == "animate" else "d")
    argv = ["--q", "0", "0"] if command == "animate" else ["--duration", "0.1"]
    refused(capsys, cwd, command, "rr_planar", "--set", "m2=0", *argv, "-o", out,
            needle="singular")


@pytest.mark.timeout(60)
def test_four_massless_links_forward_dynamics(cwd, capsys):
    joints = "".join(f"  - {{type: revolute, a: 1, link: {{mass: 0}}}}\n" for _ in range(4))
    path = robot_file(cwd, f"gravity: [0, 0, -9.81]\njoints:\n{joints}")
    refused(capsys, cwd, "eval", path, "--q", "0", "0", "0", "0", "--tau", "1", "1", "1", "1",
            needle="singular")
    with pytest.raises(robodyn.numeric.NumericError, match="singular"):
        robodyn.load(path).numeric().forward_dynamics(np.zeros(4), np.zeros(4), np.ones(4))


@pytest.mark.timeout(60)
def test_overflow_named(cwd, capsys):
    refused(capsys, cwd, "eval", "rr_planar", "--q", "0", "0", "--qd", "1e200", "0",
            needle="C overflows")
    with pytest.raises(robodyn.numeric.NumericError, match="overflows"):
        robodyn.load("rr_planar").numeric().inverse_dynamics([0, 0], [1e200, 0], [0, 0])


# -- half-written output ---------------------------------------------------------------
@pytest.mark.timeout(120)
def test_codegen_failure_leaves_nothing(cwd, capsys, monkeypatch):
    calls = []
    real = Path.write_text

    def second_fails(self, *a, **k):
        calls.append(self)
        if len(calls) == 2:
            raise OSError(27, "File too large", str(self))
        return real(self, *a, **k)
    monkeypatch.setattr(Path, "write_text", second_fails)
    err = refused(capsys, cwd, "codegen", "rr_planar", "--lang", "c", "-o", cwd / "gen",
                  needle="File too large")
    assert str(cwd / "gen" / "rr_planar_dynamics.c") in err
    assert not (cwd / "gen").exists()


@pytest.mark.timeout(120)
def test_simulate_failure_leaves_no_csv(cwd, capsys, monkeypatch):
    import robodyn.sim.plots as plots

    def broken(result, folder, **_):
        raise OSError(28, "No space left on device", str(Path(folder) / "positions.png"))
    monkeypatch.setattr(plots, "save_plots", broken)
    (cwd / "d").mkdir()
    err = refused(capsys, cwd / "d", "simulate", "rr_planar", "--duration", "0.05", "-o",
                  cwd / "d")
    assert str(cwd / "d" / "positions.png") in err
    assert os.listdir(cwd / "d") == []


@pytest.mark.timeout(120)
def test_file_too_large_names_the_file(tmp_path):
    """A real EFBIG: the report's process may write at most 1 kB."""
    code = ("import resource, signal, sys; signal.signal(signal.SIGXFSZ, signal.SIG_IGN); "
            "resource.setrlimit(resource.RLIMIT_FSIZE, (1024, 1024)); "
            "from robodyn.cli import main; sys.exit(main(sys.argv[1:]))")
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    out = tmp_path / "rr.html"
    p = subprocess.run([sys.executable, "-c", code, "report", "rr_planar", "--format", "html",
                        "-o", str(out)], capture_output=True, text=True, env=env, cwd=tmp_path,
                       timeout=100)
    assert p.returncode == 2, p.stderr
    assert f"cannot write {out}: File too large" in p.stderr
    assert os.listdir(tmp_path) == []


# -- every JSON the CLI writes reads back, by the spec's rules, to the same numbers ------
ODD_NAMES = """\
gravity: [0, -g, 0]
joints:
  - {name: beta, type: revolute, link: {mass: E1, com: [I, 0, 0], inertia: [0.1, 0.1, N]}}
  - {name: gamma, type: revolute, a: I, alpha: pi/2,
     link: {mass: S, com: [Q, x0, 0], inertia: [zeta, zeta, lambda]}}
  - {name: x1, type: prismatic, offset: x3,
     link: {mass: for, com: [0, 0, x0], inertia: [0.1, 0.1, 0.1]}}
values: {E1: 1.3, I: 0.7, N: 0.2, S: 0.9, Q: 0.4, x0: 0.25, zeta: 0.15, lambda: 0.3, g: 9.81,
         x3: 0.1, for: 0.8}
"""


@pytest.mark.timeout(300)
@pytest.mark.parametrize("source,method", [("rr_planar", "lagrange"),
                                           ("rpp_cylindrical", "newton-euler"),
                                           ("odd", "lagrange"), ("odd", "recursive")])
def test_json_reads_back_to_the_same_numbers(cwd, capsys, source, method):
    path = robot_file(cwd, ODD_NAMES) if source == "odd" else source
    rc, out, err = run(capsys, "derive", path, "--method", method, "--json")
    assert rc == 0, err
    data = json.loads(out)
    robot = robodyn.load(path)
    n = robot.n
    rng = np.random.default_rng(8)
    q, qd, qdd = (list(rng.uniform(-1, 1, n)) for _ in range(3))
    tau = evaluate_json(data, robot, q, qd, qdd)
    np.testing.assert_allclose(tau, robot.numeric().inverse_dynamics(q, qd, qdd), rtol=1e-9,
                               atol=1e-12)


def test_parameter_names_with_an_underscore_are_refused(tmp_path):
    """`__import__` would be a plain symbol, but a consumer evaluating robodyn's JSON text in
    Python would find the builtin: names starting with `_` are robodyn's and Python's own."""
    with pytest.raises(robodyn.RobotFileError, match="underscore"):
        robodyn.loads("joints: [{type: revolute, link: {mass: '__import__'}}]")
