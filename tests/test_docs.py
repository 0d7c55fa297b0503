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
