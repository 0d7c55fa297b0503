"""The command line contract (docs/cli.md) and every bad input of the robot-file format."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from robodyn.cli import main

ROOT = Path(__file__).resolve().parent.parent
RR = str(ROOT / "examples" / "rr_planar.yaml")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# -- derive --------------------------------------------------------------------
def test_derive_json_shape_and_round_trip(capsys):
    code, out, err = run(capsys, "derive", RR, "--json")
    assert code == 0, err
    data = json.loads(out)
    for key in ("robot", "method", "q", "qd", "qdd", "parameters", "D", "C",
                "coriolis_matrix", "G", "friction", "tau"):
        assert key in data
    assert data["method"] == "lagrange"
    assert data["q"] == ["theta1", "theta2"]
    assert data["parameters"] == ["g", "l1", "l2", "m1", "m2"]
    names = {n: sp.Symbol(n) for n in data["q"] + data["qd"] + data["qdd"] + data["parameters"]}
    parse = lambda s: sp.sympify(s, locals=names)  # noqa: E731
    th1, th2, l1, l2, m1, m2, g = (names[k] for k in ("theta1", "theta2", "l1", "l2", "m1", "m2", "g"))
    # the book's G1 and D11, parsed back from the JSON strings (textbook-notes.md)
    assert sp.simplify(parse(data["G"][0]) - g * (m1 * l1 * sp.cos(th1) + m2 * l1 * sp.cos(th1)
                                                   + m2 * l2 * sp.cos(th1 + th2))) == 0
    assert sp.simplify(parse(data["D"][0][0]) - (m1 * l1**2 + m2 * (l1**2 + l2**2
                                                                     + 2 * l1 * l2 * sp.cos(th2)))) == 0
    # C = N qd, from the strings alone
    N = sp.Matrix([[parse(x) for x in row] for row in data["coriolis_matrix"]])
    qd = sp.Matrix([names[v] for v in data["qd"]])
    for c, nq in zip(data["C"], N * qd):
        assert sp.simplify(parse(c) - nq) == 0
    assert data["friction"] == ["0", "0"]
    # compact closed forms, no subexpressions for the textbook's small model
    assert "subexpressions" not in data
    assert len(data["D"][0][0]) < 60


def test_derive_text(capsys):
    code, out, _ = run(capsys, "derive", RR)
    assert code == 0
    assert "D11 =" in out and "G2 =" in out


def test_derive_numeric_substitutes_values(capsys):
    code, out, _ = run(capsys, "derive", RR, "--json", "--numeric", "--set", "m2=2")
    data = json.loads(out)
    assert data["parameters"] == []
    th1, th2 = sp.symbols("theta1 theta2")
    G2 = sp.sympify(data["G"][1], locals={"theta1": th1, "theta2": th2})
    # g m2 l2 c12 with g = 9.81, m2 = 2 (override), l2 = 0.3
    assert abs(float(G2.subs({th1: 0.1, th2: 0.2})) - 9.81 * 2 * 0.3 * np.cos(0.3)) < 1e-12


def test_models_list_and_library_name(capsys):
    code, out, _ = run(capsys, "models")
    assert code == 0 and "rr_planar" in out and "rrp_scara" in out
    code, out, _ = run(capsys, "derive", "rr_planar", "--json")
    assert code == 0 and json.loads(out)["q"] == ["theta1", "theta2"]


# -- eval ----------------------------------------------------------------------
def rr_closed_form(q, qd, qdd, l1=0.4, l2=0.3, m1=2.0, m2=1.2, g=9.81):
    """Example 1.5.1 as printed in the book (eqs. 1.5.18-19), typed in directly."""
    t1, t2 = q
    d1, d2 = qd
    a1, a2 = qdd
    c2, s2, c1, c12 = np.cos(t2), np.sin(t2), np.cos(t1), np.cos(t1 + t2)
    tau1 = ((m1 * l1**2 + m2 * (l2**2 + l1**2 + 2 * l1 * l2 * c2)) * a1
            + m2 * (l2**2 + l1 * l2 * c2) * a2 - 2 * m2 * l1 * l2 * s2 * d1 * d2
            - m2 * l1 * l2 * s2 * d2**2 + g * (m1 * l1 * c1 + m2 * l1 * c1 + m2 * l2 * c12))
    tau2 = (m2 * (l2**2 + l1 * l2 * c2) * a1 + m2 * l2**2 * a2
            + m2 * l1 * l2 * s2 * d1**2 + g * m2 * l2 * c12)
    return np.array([tau1, tau2])


@pytest.mark.parametrize("route", ["symbolic", "rnea"])
def test_eval_matches_book(capsys, route):
    code, out, err = run(capsys, "eval", RR, "--q", "0.3", "-0.5", "--qd", "1", "2",
                         "--qdd", "0.5", "-1", "--json", "--route", route)
    assert code == 0, err
    data = json.loads(out)
    for key in ("q", "qd", "qdd", "tau", "D", "C", "G", "friction"):
        assert key in data
    np.testing.assert_allclose(data["tau"], rr_closed_form([0.3, -0.5], [1, 2], [0.5, -1]),
                               rtol=1e-12)


def test_eval_forward_dynamics_and_set(capsys):
    tau = rr_closed_form([0.3, -0.5], [1, 2], [0.5, -1], m1=3.0)
    code, out, err = run(capsys, "eval", RR, "--q", "0.3", "-0.5", "--qd", "1", "2",
                         "--tau", *map(str, tau), "--set", "m1=3", "--json")
    assert code == 0, err
    np.testing.assert_allclose(json.loads(out)["qdd"], [0.5, -1], rtol=1e-9)


def test_eval_missing_value_names_it(capsys, tmp_path):
    text = Path(RR).read_text().replace("  m2: 1.2\n", "")
    f = tmp_path / "no_m2.yaml"
    f.write_text(text)
    code, out, err = run(capsys, "eval", str(f), "--q", "0", "0")
    assert code == 2 and "'m2'" in err and out == ""


@pytest.mark.parametrize("argv,needle", [
    (["eval", RR, "--q", "0"], "expected 2 values"),
    (["eval", RR, "--q", "0", "x"], "expected a number"),
    (["eval", RR, "--q", "0", "0", "--set", "nope=1"], "no parameter 'nope'"),
    (["eval", RR, "--q", "0", "0", "--set", "m1"], "NAME=VALUE"),
    (["derive", "no/such/file.yaml"], "no such file"),
    (["derive", "not_a_model"], "shipped models"),
])
def test_bad_arguments(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2 and needle in err and "Traceback" not in err


def test_report_written_atomically(capsys, tmp_path):
    out = tmp_path / "rr.md"
    code, _, err = run(capsys, "report", RR, "--lang", "tr", "-o", str(out))
    assert code == 0, err
    text = out.read_text()
    assert "Kütle" in text or "kütle" in text
    assert not list(tmp_path.glob("*.part"))
    # missing folders are made (the README writes to out/ in a fresh checkout)
    code, _, err = run(capsys, "report", RR, "-o", str(tmp_path / "missing" / "x.md"))
    assert code == 0 and (tmp_path / "missing" / "x.md").is_file()
    # never over a special file (as root, /dev/full would be replaced)
    code, _, err = run(capsys, "report", RR, "-o", "/dev/null")
    assert code == 2 and "not a regular file" in err
    # a path that cannot be written: exit 2, no traceback
    code, _, err = run(capsys, "report", RR, "-o", "/proc/robodyn-test.md")
    assert code == 2 and "cannot write" in err


# -- every bad robot file of the spec -------------------------------------------
GOOD_JOINT = "{name: theta1, type: revolute, link: {mass: m1, com: [l1, 0, 0], inertia: 0}}"
BAD_FILES = {
    "unknown top-level key": ("name: x\njoint: []\n", ["unknown key 'joint'"]),
    "unknown joint key": ("joints:\n  - {name: theta1, type: revolute, lenght: 2, link: {mass: 1}}\n",
                          ["joint 1 (theta1)", "unknown key 'lenght'"]),
    "unknown joint type": ("joints:\n  - " + GOOD_JOINT + "\n  - {name: q2, type: spherical, link: {mass: 1}}\n",
                           ["joint 2 (q2)", "key 'type'", "unknown joint type 'spherical'"]),
    "missing type": ("joints:\n  - {name: q1, link: {mass: 1}}\n", ["joint 1 (q1)", "key 'type'", "missing"]),
    "wrong vector length": ("joints:\n  - {name: q1, type: revolute, link: {mass: 1, com: [1, 2]}}\n",
                            ["joint 1 (q1)", "link.com", "expected 3 values, got 2"]),
    "wrong gravity length": ("gravity: [0, -9.81]\njoints:\n  - " + GOOD_JOINT + "\n",
                             ["gravity", "expected 3 values"]),
    "unparsable expression": ("joints:\n  - {name: q1, type: revolute, a: 'l1 +* 2', link: {mass: 1}}\n",
                              ["joint 1 (q1)", "key 'a'", "cannot parse"]),
    "unknown function": ("joints:\n  - {name: q1, type: revolute, a: 'foo(2)', link: {mass: 1}}\n",
                         ["joint 1 (q1)", "key 'a'", "unknown function 'foo'"]),
    "negative mass": ("joints:\n  - {name: q1, type: revolute, link: {mass: -2}}\n",
                      ["joint 1 (q1)", "link.mass", "negative mass"]),
    "negative mass from values": ("joints:\n  - {name: q1, type: revolute, link: {mass: m}}\nvalues: {m: -1}\n",
                                  ["joint 1 (q1)", "link.mass", "negative mass"]),
    "non-symmetric inertia": ("joints:\n  - {name: q1, type: revolute, link: {mass: 1, "
                              "inertia: [[1, 0.1, 0], [0.2, 1, 0], [0, 0, 1]]}}\n",
                              ["joint 1 (q1)", "link.inertia", "not symmetric"]),
    "triangle inequality": ("joints:\n  - {name: q1, type: revolute, link: {mass: 1, inertia: [1, 1, 3]}}\n",
                            ["joint 1 (q1)", "link.inertia", "triangle inequality"]),
    "negative principal moment": ("joints:\n  - {name: q1, type: revolute, link: {mass: 1, inertia: [1, -1, 1]}}\n",
                                  ["joint 1 (q1)", "link.inertia", "positive semi-definite"]),
    "bad inertia mapping key": ("joints:\n  - {name: q1, type: revolute, link: {mass: 1, inertia: {xx: 1, zx: 2}}}\n",
                                ["joint 1 (q1)", "link.inertia", "unknown key 'zx'"]),
    "unknown convention": ("convention: craig\njoints:\n  - " + GOOD_JOINT + "\n", ["convention", "craig"]),
    "duplicate joint names": ("joints:\n  - " + GOOD_JOINT + "\n  - " + GOOD_JOINT + "\n",
                              ["joint 2", "duplicate joint name"]),
    "variable given as constant": ("joints:\n  - {name: q1, type: revolute, theta: 0.3, link: {mass: 1}}\n",
                                   ["joint 1 (q1)", "key 'theta'", "use 'offset'"]),
    "no joints": ("name: empty\n", ["missing key 'joints'"]),
    "invalid YAML": ("joints: [\n  - {name: q1\n", ["invalid YAML", "line"]),
    "value not a number": ("joints:\n  - " + GOOD_JOINT + "\nvalues: {l1: abc}\n",
                           ["values: key 'l1'", "expected a number"]),
    "missing link": ("joints:\n  - {name: q1, type: revolute}\n", ["joint 1 (q1)", "key 'link'", "missing"]),
    "friction key": ("joints:\n  - {name: q1, type: revolute, friction: {viscos: 1}, link: {mass: 1}}\n",
                     ["joint 1 (q1)", "friction", "unknown key 'viscos'"]),
    "reserved velocity name": ("joints:\n  - {name: q1, type: revolute, a: q1_d, link: {mass: 1}}\n",
                               ["joint 1 (q1)", "key 'a'", "q1_d"]),
    "reserved name as parameter": ("joints:\n  - {name: q1, type: revolute, link: {mass: q1_dd}}\n",
                                   ["q1_dd", "reserved"]),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_robot_file(capsys, tmp_path, case):
    text, needles = BAD_FILES[case]
    f = tmp_path / "bad_robot.yaml"
    f.write_text(text)
    out_file = tmp_path / "report.md"
    code, out, err = run(capsys, "report", str(f), "-o", str(out_file))
    assert code == 2
    assert str(f) in err, err                     # names the file
    for needle in needles:                        # the entry, the key and the problem
        assert needle in err, err
    assert "Traceback" not in err and out == ""
    assert not out_file.exists()                  # nothing half-written


def test_exit_status_in_a_real_process(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text(BAD_FILES["negative mass"][0])
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    p = subprocess.run([sys.executable, "-m", "robodyn.cli", "derive", str(f)],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 2
    assert "negative mass" in p.stderr and "Traceback" not in p.stderr


# -- reserved words of SymPy are plain symbols in robot files -------------------
def test_sympy_names_are_plain_symbols(capsys, tmp_path):
    f = tmp_path / "names.yaml"
    f.write_text("""
gravity: [0, -g, 0]
joints:
  - {name: beta, type: revolute, link: {mass: E1, com: [I, 0, 0], inertia: [0, 0, N]}}
  - {name: gamma, type: revolute, a: I,
     link: {mass: S, com: [Q, 0, 0], inertia: [zeta, zeta, lambda]}}
""")
    code, out, err = run(capsys, "derive", str(f), "--json")
    assert code == 0, err
    data = json.loads(out)
    # `lambda` cannot be read back by sympify: the JSON writes it lambda_ and says so
    assert set(data["parameters"]) == {"E1", "I", "N", "S", "Q", "zeta", "lambda_", "g"}
    assert data["renamed"] == {"lambda_": "lambda"}
    assert data["q"] == ["beta", "gamma"]
    # D22 of an RR arm: lambda + S Q**2 (zeta does not enter: axes are parallel to z)
    names = {n: sp.Symbol(n) for n in data["parameters"] + data["q"]}
    expr = sp.sympify(data["D"][1][1], locals=names)
    assert sp.simplify(expr - (names["lambda_"] + names["S"] * names["Q"]**2)) == 0


def test_massless_link_may_carry_rotor_inertia(capsys, tmp_path):
    """Corke's PUMA 560 link 1: mass 0, inertia diag(0, 0.35, 0) -- a lumped rotational inertia."""
    f = tmp_path / "rotor.yaml"
    f.write_text("joints:\n  - {name: q1, type: revolute, link: {mass: 0, inertia: [0, 0.35, 0]}}\n")
    code, out, err = run(capsys, "derive", str(f), "--json")
    assert code == 0, err
    f.write_text("joints:\n  - {name: q1, type: revolute, link: {mass: 1, inertia: [0, 0.35, 0]}}\n")
    code, out, err = run(capsys, "derive", str(f))
    assert code == 2 and "triangle inequality" in err


def test_triangle_check_can_be_switched_off_for_identified_parameters(capsys, tmp_path):
    f = tmp_path / "identified.yaml"
    body = "joints:\n  - {name: q1, type: revolute, link: {mass: 1, inertia: [0.0125, 0.066, 0.086]}}\n"
    f.write_text(body)
    assert run(capsys, "derive", str(f))[0] == 2
    f.write_text("validate: {triangle_inequality: false}\n" + body)
    assert run(capsys, "derive", str(f))[0] == 0
    f.write_text("validate: {triangle_inequality: false}\n" + body.replace("0.0125", "-0.0125"))
    code, _, err = run(capsys, "derive", str(f))
    assert code == 2 and "positive semi-definite" in err        # never switched off


def test_eval_force_reports_joint_torques_of_a_tool_wrench(capsys):
    """RR arm, tool at the tip: a force fy at the tip needs tau_i = fy * (x distance of the tip
    from joint i), by statics (hand derivation: tau = r x F about each vertical axis)."""
    q1, q2, fx, fy = 0.3, -0.5, 2.0, 5.0
    code, out, err = run(capsys, "eval", RR, "--q", str(q1), str(q2), "--json",
                         "--force", "0", "0", "0", str(fx), str(fy), "0")
    assert code == 0, err
    data = json.loads(out)
    l1, l2 = 0.4, 0.3
    x2, y2 = l2 * np.cos(q1 + q2), l2 * np.sin(q1 + q2)        # tip relative to joint 2
    x1, y1 = l1 * np.cos(q1) + x2, l1 * np.sin(q1) + y2         # tip relative to joint 1
    np.testing.assert_allclose(data["tau_force"], [x1 * fy - y1 * fx, x2 * fy - y2 * fx], rtol=1e-12)
    code, out, _ = run(capsys, "eval", RR, "--q", str(q1), str(q2), "--json", "--force-order",
                       "conventional", "--force", str(fx), str(fy), "0", "0", "0", "0")
    np.testing.assert_allclose(json.loads(out)["tau_force"],
                               [x1 * fy - y1 * fx, x2 * fy - y2 * fx], rtol=1e-12)
    code, _, err = run(capsys, "eval", RR, "--q", "0", "0", "--force", "1", "2")
    assert code == 2 and "expected 6 values" in err


@pytest.mark.parametrize("route", ["rnea", "symbolic"])
def test_singular_mass_matrix_is_a_clear_error(capsys, route):
    """UR5 as published (point masses): no inertia about joint 6's axis, D66 = 0."""
    code, out, err = run(capsys, "eval", "ur5", "--q", *["0.3"] * 6, "--tau", *["1"] * 6,
                         "--route", route)
    assert code == 2 and "singular" in err and out == ""



# -- regressions found in review -----------------------------------------------------
@pytest.mark.parametrize("method", ["lagrange", "newton-euler", "recursive"])
def test_offset_with_a_fraction_of_a_symbol(capsys, tmp_path, method):
    """offset be/2: a one-link pendulum, D = m l**2 = 1, G = g m l cos(q1 + be/2) (by hand)."""
    f = tmp_path / "half.yaml"
    f.write_text("gravity: [0, -g, 0]\njoints:\n  - {name: q1, type: revolute, offset: 'be/2', "
                 "link: {mass: 1, com: [1, 0, 0], inertia: 0}}\nvalues: {g: 10, be: 1}\n")
    code, out, err = run(capsys, "derive", str(f), "--json", "--method", method)
    assert code == 0, err
    data = json.loads(out)
    names = {n: sp.Symbol(n) for n in data["q"] + data["parameters"]}
    for sub in data.get("subexpressions", []):
        names[sub[0]] = sp.sympify(sub[1], locals=names)
    D = sp.sympify(data["D"][0][0], locals=names)
    G = sp.sympify(data["G"][0], locals=names)
    q1, g, be = names["q1"], names["g"], names["be"]
    assert sp.simplify(D - 1) == 0
    assert sp.simplify(G - g * sp.cos(q1 + be / 2)) == 0


def test_one_joint_robot_evaluates(capsys, tmp_path):
    """A single link: D = m l**2 + Izz = 2*0.25 + 0.1 (by hand)."""
    f = tmp_path / "one.yaml"
    f.write_text("joints:\n  - {name: q1, type: revolute, link: {mass: m1, com: [l1, 0, 0], "
                 "inertia: [I1, I1, I1]}}\nvalues: {m1: 2, l1: 0.5, I1: 0.1, g: 9.81}\n")
    for route in ("symbolic", "rnea"):
        code, out, err = run(capsys, "eval", str(f), "--q", "0.3", "--tau", "1", "--json",
                             "--route", route)
        assert code == 0, err
        data = json.loads(out)
        assert data["D"] == [[pytest.approx(0.6, rel=1e-12)]]
        assert data["qdd"] == [pytest.approx(1 / 0.6, rel=1e-12)]


def test_exact_constants_in_large_models_evaluate(capsys, tmp_path):
    """alpha pi/3, offsets pi/5, theta -pi/7: sqrt(3)/2 etc. in the closed form's text."""
    f = tmp_path / "angles.yaml"
    f.write_text("""joints:
  - {name: q1, type: revolute, offset: pi/5, link: {mass: 1, com: [0.1, 0.2, 0.3], inertia: [0.1, 0.2, 0.25]}}
  - {name: q2, type: revolute, alpha: pi/3, a: 0.4, link: {mass: 2, com: [0.2, 0.1, 0], inertia: [0.1, 0.1, 0.1]}}
  - {name: q3, type: prismatic, alpha: -pi/3, a: 0.3, theta: -pi/7, link: {mass: 1, com: [0, 0.1, 0.2], inertia: [0.05, 0.05, 0.05]}}
values: {g: 9.81}
""")
    results = {}
    for route in ("symbolic", "rnea"):
        code, out, err = run(capsys, "eval", str(f), "--q", "0.1", "0.2", "0.3", "--qd", "1", "2", "3",
                             "--json", "--route", route)
        assert code == 0, err
        results[route] = json.loads(out)["tau"]
    np.testing.assert_allclose(results["symbolic"], results["rnea"], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("body,needle", [
    ("{name: q1, type: revolute, link: {mass: 1, com: [q1, 0, 0]}}", "uses the joint variable"),
    ("{name: q1, type: revolute, link: {mass: .inf}}", "not a finite number"),
    ("{name: q1, type: revolute, link: {mass: .nan}}", "not a finite number"),
])
def test_more_bad_robot_files(capsys, tmp_path, body, needle):
    f = tmp_path / "bad.yaml"
    f.write_text("joints:\n  - " + body + "\n")
    code, out, err = run(capsys, "derive", str(f))
    assert code == 2 and needle in err and "joint 1 (q1)" in err and "Traceback" not in err


def test_set_overrides_are_checked_like_file_values(capsys):
    code, out, err = run(capsys, "eval", RR, "--q", "0.1", "0.2", "--set", "m1=-1")
    assert code == 2 and "negative mass" in err and "joint 1 (theta1)" in err and out == ""


def test_a_missing_optional_extra_is_named(monkeypatch, capsys):
    """`make demo` installs the package alone: a command that needs an extra says which."""
    import sys as _sys
    monkeypatch.setitem(_sys.modules, "uvicorn", None)      # as if not installed
    assert main(["serve", "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'robodyn[web]'" in err
