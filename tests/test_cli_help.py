"""The command line explains itself: help on every option, --version, one spelling per option,
negative numbers in scientific notation after list options."""
import argparse
import json
import re
from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.cli import build_parser, main
from robodyn.cli.helptext import DeprecatedAlias

ROOT = Path(__file__).resolve().parent.parent
RR = str(ROOT / "examples" / "rr_planar.yaml")


def commands(parser=None):
    """(name, parser) for every command (nested sub-commands included)."""
    parser = parser or build_parser()
    out = [("robodyn", parser)]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out += [(f"robodyn {name}" if n == "robodyn" else f"robodyn {name} {n[8:]}", p)
                        for n, p in commands(sub)]
    return out


def options(parser):
    return [a for a in parser._actions
            if not isinstance(a, (argparse._HelpAction, argparse._SubParsersAction))]


ALL = [(name, a) for name, p in commands() for a in options(p)]


def label(case):
    name, action = case
    return f"{name} {'/'.join(action.option_strings) or action.dest}"


@pytest.mark.parametrize("case", ALL, ids=[label(c) for c in ALL])
def test_every_option_and_argument_has_help(case):
    _, action = case
    if isinstance(action, DeprecatedAlias):          # hidden on purpose, still documented
        assert action.help == argparse.SUPPRESS and action.replacement.startswith("--")
        return
    assert action.help and action.help.strip() and action.help != argparse.SUPPRESS


def test_every_command_has_help_and_a_description():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    helps = {c.dest: c.help for c in sub._choices_actions}
    assert set(helps) == set(sub.choices)
    for name, p in sub.choices.items():
        assert helps[name], name
        assert p.description, f"robodyn {name} has no description"


def test_robot_argument_is_explained_the_same_everywhere():
    texts = {name: a.help for name, a in ALL if a.dest == "robot" and not a.option_strings}
    assert {"robodyn derive", "robodyn report", "robodyn eval", "robodyn wrench",
            "robodyn codegen", "robodyn simulate", "robodyn animate"} <= set(texts)
    for name, text in texts.items():
        assert "URDF" in text and "shipped model" in text and "robodyn models" in text, name


# units: the option name -> what its help must mention
UNITS = {"--q": ("rad", "m"), "--qd": ("rad/s", "m/s"), "--qdd": ("rad/s^2", "m/s^2"),
         "--tau": ("N·m", "N"), "--force": ("N·m", "N"), "--q0": ("rad", "m"),
         "--qd0": ("rad/s", "m/s"), "--target": ("rad", "m"), "--torque": ("N·m",),
         "--torque-limits": ("N·m",), "--lower": ("rad", "m"), "--upper": ("rad", "m"),
         "--duration": ("s",), "--rate": ("Hz",), "--move-time": ("s",),
         "--via-times": ("s",), "--to": ("rad", "m"), "--friction-eps": ("rad/s",)}


@pytest.mark.parametrize("case", [c for c in ALL if set(c[1].option_strings) & set(UNITS)],
                         ids=label)
def test_options_state_their_units(case):
    _, action = case
    option = next(o for o in action.option_strings if o in UNITS)
    words = set(re.findall(r"[^\s,;:()]+", action.help))
    for unit in UNITS[option]:
        assert unit in words or unit in action.help.split(), (option, unit, action.help)


def test_one_spelling_per_option():
    """Options that mean the same (the same help text) are spelled the same in every command;
    an old spelling lives on only as a hidden alias."""
    spellings = {}
    for _, a in ALL:
        if a.option_strings and not isinstance(a, DeprecatedAlias):
            spellings.setdefault(a.help, set()).add(tuple(a.option_strings))
    assert {h: s for h, s in spellings.items() if len(s) > 1} == {}
    # eval and wrench both take a tool wrench and its order
    force_orders = [(name, a.option_strings) for name, a in ALL if a.option_strings
                    and a.choices == ["book", "conventional"] and a.help != argparse.SUPPRESS]
    assert force_orders == [("robodyn eval", ["--force-order"]),
                            ("robodyn wrench", ["--force-order"])]


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"robodyn {robodyn.__version__}"
    assert re.fullmatch(r"\d+\.\d+\.\d+\S*", robodyn.__version__)


def test_old_order_spelling_still_works(capsys):
    args = ["wrench", RR, "--q", "0.3", "0.2", "--force", "0", "0", "0", "1", "2", "0", "--json"]
    assert main(args + ["--force-order", "conventional"]) == 0
    new = json.loads(capsys.readouterr().out)
    assert main(args + ["--order", "conventional"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out) == new and new["order"] == "conventional"
    assert "--order is deprecated; use --force-order" in err
    # the hidden alias is not in --help
    with pytest.raises(SystemExit):
        main(["wrench", "--help"])
    text = capsys.readouterr().out
    assert "--force-order" in text and "--order " not in text and "--order\n" not in text


def test_negative_numbers_in_scientific_notation(capsys):
    # rr_planar, l1 = 0.4, l2 = 0.3: the tool point is (l1 c1 + l2 c12, l1 s1 + l2 s12)
    q = np.array([-1e6, -2.5e-3])
    assert main(["wrench", RR, "--q", "-1e6", "-2.5E-3", "--force", "0", "0", "0", "0", "0",
                 "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["q"] == pytest.approx(q.tolist(), rel=1e-15)
    x = 0.4 * np.cos(q[0]) + 0.3 * np.cos(q.sum())
    y = 0.4 * np.sin(q[0]) + 0.3 * np.sin(q.sum())
    assert np.array(out["tool"])[:2, 3] == pytest.approx([x, y], rel=1e-9, abs=1e-12)
    # forward dynamics with tau = (-100, 0) at rest, q = 0: D qdd = tau - G, by hand
    assert main(["eval", RR, "--q", "0", "0", "--tau", "-1e+2", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["tau"] == [-100.0, 0.0]
    l1, l2, m1, m2, g = 0.4, 0.3, 2.0, 1.2, 9.81
    D = np.array([[m1 * l1**2 + m2 * (l1 + l2) ** 2, m2 * l2 * (l1 + l2)],
                  [m2 * l2 * (l1 + l2), m2 * l2**2]])
    G = np.array([g * (m1 * l1 + m2 * (l1 + l2)), g * m2 * l2])
    assert out["qdd"] == pytest.approx(np.linalg.solve(D, [-100.0, 0.0] - G), rel=1e-9)


@pytest.mark.parametrize("text, value", [("-.5", -0.5), ("-pi/2", -np.pi / 2),
                                         ("-sqrt(2)", -np.sqrt(2)), ("-(1+2)", -3.0)])
def test_negative_expressions_are_values(capsys, text, value):
    assert main(["wrench", RR, "--q", text, "0", "--force", *"000000", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["q"][0] == pytest.approx(value, rel=1e-15)


def test_unknown_dash_words_are_still_options(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["eval", RR, "--q", "0", "0", "--bogus"])
    assert exc.value.code == 2
    assert "--bogus" in capsys.readouterr().err


# -- the documentation follows the parser ------------------------------------------
DOCS = ROOT / "docs"


def cli_doc_sections() -> dict[str, str]:
    text = (DOCS / "cli.md").read_text(encoding="utf-8")
    parts = re.split(r"^## robodyn ([\w-]+)\s*$", text, flags=re.M)
    return dict(zip(parts[1::2], parts[2::2]))


def test_every_command_and_option_is_in_docs_cli():
    sections = cli_doc_sections()
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    missing = []
    for name, p in sub.choices.items():
        if name not in sections:
            missing.append(f"a section '## robodyn {name}'")
            continue
        for action in options(p):
            if isinstance(action, DeprecatedAlias) or not action.option_strings:
                continue
            if not any(f"`{o}" in sections[name] or f"{o} " in sections[name]
                       for o in action.option_strings):
                missing.append(f"robodyn {name} {action.option_strings[-1]}")
    assert missing == [], f"docs/cli.md does not describe: {', '.join(missing)}"
    assert "--version" in (DOCS / "cli.md").read_text(encoding="utf-8")


def test_nothing_points_outside_the_repository():
    """A clone has no ../shared: the documentation lives in docs/."""
    offenders = []
    files = [p for p in ROOT.iterdir() if p.is_file()]
    for folder in ("src", "tests", "docs", "examples", "bench"):
        files += (ROOT / folder).rglob("*")
    for path in files:
        if (path.is_dir() or path.suffix not in (".py", ".md", ".yaml", ".toml", ".txt", "")
                or path.name == "test_cli_help.py"
                or any(part.endswith(".egg-info") for part in path.parts)):   # pip's copies
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        if "../shared" in text or "shared/spec" in text or "shared/docs" in text:
            offenders.append(str(path.relative_to(ROOT)))
    assert offenders == [], f"these point to ../shared, which a clone does not have: {offenders}"
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for doc in ("docs/robot-file.md", "docs/cli.md", "docs/python-api.md"):
        assert f"]({doc})" in readme and (ROOT / doc).is_file()
