"""The examples in docs/ are what the program does: the Python blocks run, the robot file of
docs/robot-file.md is the textbook's example, the JSON example of docs/cli.md is eval's output."""
import json
import re
import runpy
import shutil
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import robodyn
from robodyn.cli import main

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"


def blocks(path: Path, lang: str) -> list[str]:
    return re.findall(rf"^```{lang}\n(.*?)^```", path.read_text(encoding="utf-8"),
                      flags=re.S | re.M)


@pytest.mark.slow
def test_python_api_examples_run(tmp_path, monkeypatch):
    """Every ```python block of docs/python-api.md, in order, in one namespace."""
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    (tmp_path / "out").mkdir()
    monkeypatch.chdir(tmp_path)
    code = "\n".join(blocks(DOCS / "python-api.md", "python"))
    (tmp_path / "doc_example.py").write_text(code, encoding="utf-8")
    ns = runpy.run_path(str(tmp_path / "doc_example.py"))
    assert ns["result"].status == "done"
    assert (tmp_path / "out" / "trajectory.csv").stat().st_size > 0
    assert (tmp_path / "out" / "rr.tex").read_text(encoding="utf-8").startswith("\\document")
    assert set(ns["files"]) == {"rr_planar_dynamics.jl"}


def test_robot_file_example_is_the_textbook_arm():
    text = blocks(DOCS / "robot-file.md", "yaml")[0]
    doc = robodyn.loads(text, source="docs/robot-file.md").derive()
    example = robodyn.load(ROOT / "examples" / "rr_planar.yaml").derive()
    for a, b in ((doc.D, example.D), (doc.C, example.C), (doc.G, example.G)):
        assert sp.expand(sp.Matrix(a) - sp.Matrix(b)) == sp.zeros(*a.shape)
    assert doc.robot.values == example.robot.values


def test_eval_json_example_is_evals_output(capsys):
    shown = json.loads(blocks(DOCS / "cli.md", "json")[1])
    assert main(["eval", "rr_planar", "--q", *map(str, shown["q"]), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == set(shown)
    for key in ("tau", "D", "G"):                    # shown rounded to 3 decimals
        np.testing.assert_allclose(out[key], shown[key], atol=5e-4)
    assert out["route"] == shown["route"]


def test_derive_json_example_keys_are_derives(capsys):
    shown = json.loads(blocks(DOCS / "cli.md", "json")[0])
    assert main(["derive", "rr_planar", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == set(shown)
    for key in ("robot", "method", "convention", "q", "qd", "qdd", "parameters", "form",
                "friction"):
        assert out[key] == shown[key], key
    names = {k: sp.Symbol(k) for k in out["q"] + out["qd"] + out["parameters"]}
    for got, doc in ((out["D"][0][0], shown["D"][0][0]), (out["C"][0], shown["C"][0]),
                     (out["G"][0], shown["G"][0])):
        assert sp.expand(sp.sympify(got, locals=names) - sp.sympify(doc, locals=names)) == 0


# the robot file behind each error message docs/robot-file.md shows (as arm.yaml)
BAD_FILES = {
    "unknown key 'lenght'": "joints:\n  - {type: revolute, link: {mass: 1}, lenght: 2}\n",
    "unknown joint type": "joints:\n  - {type: spherical, link: {mass: 1}}\n",
    "expected 3 values": "joints:\n  - {type: revolute, link: {mass: 1, com: [1, 2]}}\n",
    "cannot parse": "joints:\n  - {type: revolute, a: 'l1 +', link: {mass: 1}}\n",
    "unknown function": "joints:\n  - {type: revolute, a: 'foo(2)', link: {mass: 1}}\n",
    "triangle inequality": "joints:\n  - {type: revolute, link: {mass: 1, inertia: [1, 1, 3]}}\n",
    "no parameter 'zz'": "joints:\n  - {type: revolute, link: {mass: m}}\nvalues: {m: 1, zz: 2}\n",
    "key 'pi'": "joints:\n  - {type: revolute, link: {mass: m}}\nvalues: {m: 1, pi: 3}\n",
    "duplicate key": "joints:\n  - {type: revolute, link: {mass: 1}}\n"
                     "joints:\n  - {type: revolute, link: {mass: 1}}\n",
    "negative mass": "joints:\n  - {type: revolute, link: {mass: -1}}\n",
    "not symmetric": "joints:\n  - {type: revolute, link: {mass: 1, inertia: "
                     "[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}}\n",
    "positive semi-definite": "joints:\n  - {type: revolute, link: {mass: 1, "
                              "inertia: [1, -1, 1]}}\n",
    "is its variable": "joints:\n  - {name: t1, type: revolute, theta: 0.3, link: {mass: 1}}\n",
    "DH constants": "joints:\n  - {name: t1, type: revolute, link: {mass: 1}}\n"
                    "  - {name: t2, type: revolute, a: t1, link: {mass: 1}}\n",
    "tool: must be constant": "joints:\n  - {type: revolute, link: {mass: 1}}\n"
                              "tool: {xyz: [q1, 0, 0]}\n",
    "duplicate joint name": "joints:\n  - {name: a, type: revolute, link: {mass: 1}}\n"
                            "  - {name: a, type: revolute, link: {mass: 1}}\n",
    "expected a number": "joints:\n  - {type: revolute, link: {mass: m}}\nvalues: {m: x}\n",
    "unknown convention": "convention: craig\njoints:\n  - {type: revolute, link: {mass: 1}}\n",
    "invalid YAML": "joints: [ {type: revolute\n",
}


def test_robot_file_error_examples_are_the_programs(tmp_path, monkeypatch, capsys):
    text = (DOCS / "robot-file.md").read_text(encoding="utf-8")
    section = text[text.index("## Checks and error messages"):]
    shown = [line for line in blocks_of(section)[1].splitlines() if line.strip()]
    monkeypatch.chdir(tmp_path)
    assert len(shown) == len(BAD_FILES)
    for line in shown:
        key = next(k for k in BAD_FILES if k in line)
        Path("arm.yaml").write_text(BAD_FILES[key], encoding="utf-8")
        assert main(["derive", "arm.yaml"]) == 2
        assert capsys.readouterr().err.strip() == line, "docs/robot-file.md shows a message " \
            "the program does not print; copy the program's"


def blocks_of(text: str) -> list[str]:
    return re.findall(r"^```\w*\n(.*?)^```", text, flags=re.S | re.M)
