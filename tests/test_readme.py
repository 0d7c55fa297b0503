"""The README's examples are what the program does.

- every `robodyn …` line of the Quick start block runs (in-process, in a fresh folder
  holding a copy of examples/) and exits 0, writing what its -o names;
- the Python block runs as printed;
- the "What it gives" block is what `robodyn derive examples/rr_planar.yaml` prints:
  its lines word for word in the program's order (the torques printed after D, C and G
  may be left out) and its entries equal as SymPy expressions (exactly: each difference
  expands to 0) and equal to the book's printed result;
- the bad-input example is the message the program gives for such a file.
"""
import json
import re
import runpy
import shlex
import shutil
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from robodyn.cli import main

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")

# a two-link arm standing in for the README's path/to/arm.urdf (hand-written here)
ARM_URDF = """<?xml version="1.0"?>
<robot name="two_link_arm">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.2 0 0"/><mass value="2.0"/>
      <inertia ixx="0.001" iyy="0.03" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="fore">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.2"/>
      <inertia ixx="0.0005" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
"""


def section(title: str) -> str:
    start = README.index(f"## {title}")
    end = README.find("\n## ", start + 3)
    return README[start:end if end > 0 else None]


def blocks(text: str, lang: str = "") -> list[str]:
    return re.findall(rf"^```{lang}\n(.*?)^```", text, flags=re.S | re.M)


def shell_commands() -> list[list[str]]:
    """argv of each `robodyn` line of the Quick start's shell block (continuations joined)."""
    text = blocks(section("Quick start"), "sh")[0].replace("\\\n", " ")
    out = []
    for line in text.splitlines():
        words = shlex.split(line, comments=True)
        if words and Path(words[0]).name == "robodyn":
            out.append(words[1:])
    return out


COMMANDS = shell_commands()
SLOW = {"panda", "simulate"}            # a 7-joint derivation (~4 s), a simulation with a GIF


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    (tmp_path / "path" / "to").mkdir(parents=True)
    (tmp_path / "path" / "to" / "arm.urdf").write_text(ARM_URDF, encoding="utf-8")
    (tmp_path / "out").mkdir()
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_quick_start_has_the_commands():
    assert len(COMMANDS) >= 10
    assert {argv[0] for argv in COMMANDS} >= {"derive", "eval", "report", "codegen", "simulate",
                                              "animate", "import-urdf", "models"}


@pytest.mark.parametrize("argv", [pytest.param(a, marks=pytest.mark.slow)
                                  if SLOW & set(a) else a for a in COMMANDS],
                         ids=[" ".join(a[:2]) for a in COMMANDS])
def test_quick_start_command_runs(workdir, capsys, argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert code == 0, f"robodyn {' '.join(argv)}: exit {code}\n{err}"
    if "--json" in argv:
        assert isinstance(json.loads(out), dict)
    for flag in ("-o", "--output"):
        if flag in argv:
            target = workdir / argv[argv.index(flag) + 1]
            assert target.exists(), f"robodyn {' '.join(argv)} did not write {target}"
            assert target.is_file() and target.stat().st_size > 0 or any(target.iterdir())


@pytest.mark.slow
def test_python_block_runs(workdir, capsys):
    code = blocks(section("Quick start"), "python")[0]
    (workdir / "readme_example.py").write_text(code, encoding="utf-8")
    ns = runpy.run_path(str(workdir / "readme_example.py"))
    # the block's three evaluators are independent implementations: generated C, NumPy
    # recursions, and the closed form (here with m2 = 1.5 instead of the file's 1.2)
    q, qd, qdd = ns["q"], ns["qd"], ns["qdd"]
    np.testing.assert_allclose(ns["fast"].inverse_dynamics(q, qd, qdd),
                               ns["kernels"].inverse_dynamics(q, qd, qdd), rtol=1e-9)
    heavier = ns["robot"].numeric({"m2": 1.5})
    np.testing.assert_allclose(ns["tau"], heavier.inverse_dynamics(q, qd, qdd), rtol=1e-9)
    assert ns["result"].status == "done" and ns["result"].t[-1] == pytest.approx(2.0)
    # a computed-torque controller with the exact model tracks the quintic move
    assert np.abs(ns["result"].error).max() < 1e-3


ENTRY = re.compile(r"^\s*((?:D|C|G|N|tau|τ|b)\d+)\s*=\s*(.+?)\s*$")


def equations(text: str) -> dict[str, sp.Expr]:
    """{name: expression} of the `NAME = expression` lines of a model printout."""
    out = {}
    for line in text.splitlines():
        m = ENTRY.match(line)
        if m:
            name, rhs = m.group(1).replace("τ", "tau"), m.group(2)
            symbols = {w: sp.Symbol(w) for w in re.findall(r"[A-Za-z_]\w*", rhs)
                       if w not in ("sin", "cos", "sign")}
            out[name] = sp.parse_expr(rhs, local_dict=symbols)
    return out


def test_what_it_gives_is_what_derive_prints(capsys):
    shown = blocks(section("What it gives"))[0]
    assert main(["derive", str(ROOT / "examples" / "rr_planar.yaml")]) == 0
    printed = capsys.readouterr().out
    readme, program = equations(shown), equations(printed)
    assert {"D11", "D12", "D22", "C1", "C2", "G1", "G2"} <= set(readme)
    model_terms = {k for k in program if not k.startswith("tau")}
    assert model_terms <= set(readme) <= set(program), (
        "README's 'What it gives' block and the output of `robodyn derive "
        f"examples/rr_planar.yaml` list different entries: {sorted(readme)} vs {sorted(program)}")
    for name, expr in readme.items():
        assert sp.expand(expr - program[name]) == 0, name
    # and word for word: the block's lines are the program's, in its order (the torques
    # that follow D, C and G may be left out)
    lines = lambda text: [x.rstrip() for x in text.splitlines() if x.strip()]  # noqa: E731
    rest = iter(lines(printed))
    missing = [x for x in lines(shown) if not any(x == y for y in rest)]
    assert missing == [], ("copy the output of `robodyn derive examples/rr_planar.yaml` "
                           f"into README's block; not printed as shown: {missing}")


def test_what_it_gives_is_the_books_result():
    """The same block against the book's printed result (errata applied), typed in here."""
    readme = equations(blocks(section("What it gives"))[0])
    m1, m2, l1, l2, g, t1, t2, t1d, t2d = sp.symbols("m1 m2 l1 l2 g theta1 theta2 "
                                                     "theta1_d theta2_d")
    c1, c2, s2, c12 = sp.cos(t1), sp.cos(t2), sp.sin(t2), sp.cos(t1 + t2)
    book = {"D11": m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c2),
            "D12": m2 * (l2**2 + l1 * l2 * c2), "D22": m2 * l2**2,
            "C1": -m2 * l1 * l2 * s2 * (2 * t1d * t2d + t2d**2),
            "C2": m2 * l1 * l2 * s2 * t1d**2,
            "G1": g * (m1 * l1 * c1 + m2 * l1 * c1 + m2 * l2 * c12), "G2": g * m2 * l2 * c12}
    for name, expr in book.items():
        assert sp.expand(readme[name] - expr) == 0, name
    # tau_i = sum_j D_ij qdd_j + C_i + G_i (no friction in example 1.5.1)
    qdd = sp.symbols("theta1_dd theta2_dd")
    D = [[book["D11"], book["D12"]], [book["D12"], book["D22"]]]
    for i in (0, 1):
        name = f"tau{i + 1}"
        if name in readme:
            expected = D[i][0] * qdd[0] + D[i][1] * qdd[1] + book[f"C{i + 1}"] + book[f"G{i + 1}"]
            assert sp.expand(readme[name] - expected) == 0, name


def test_bad_input_example_is_the_programs_message(tmp_path, monkeypatch, capsys):
    shown = blocks(section("Robot files"))[0].strip()
    m = re.fullmatch(r"robodyn: error: (\S+): joint 2 \((\w+)\): key 'link.inertia': "
                     r"principal moments (\S+), (\S+), (\S+) .*", shown)
    assert m, shown
    file, name, *moments = m.groups()
    monkeypatch.chdir(tmp_path)
    Path(file).write_text(
        "joints:\n"
        "  - {type: revolute, link: {mass: 1}}\n"
        f"  - {{name: {name}, type: revolute, link: {{mass: 1, "
        f"inertia: [{', '.join(moments)}]}}}}\n", encoding="utf-8")
    assert main(["derive", file]) == 2
    assert capsys.readouterr().err.strip() == shown
