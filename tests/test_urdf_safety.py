"""A URDF file is untrusted data: hostile files end in exit 2 with one line, quickly, and
nothing runs, is fetched or is written.

Through `robodyn import-urdf` and `robodyn derive file.urdf` (in-process, plus two real
subprocesses for the exit status and the absence of a traceback), and through the API.
"""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from robodyn.cli import main
from robodyn.robot.parse import RobotFileError
from robodyn.robot.urdf import load_urdf
from robodyn.robot.urdf_xml import MAX_BYTES, MAX_DEPTH, MAX_ELEMENTS, MAX_NAME

FAST = 5.0        # seconds: generous on a busy 2-core machine; the real times are milliseconds

GOOD_LINKS = ('<link name="base"/><link name="a"><inertial><mass value="1"/>'
              '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>')
GOOD_JOINT = ('<joint name="j1" type="revolute"><parent link="base"/><child link="a"/>'
              '<origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>')


def robot(body: str = GOOD_LINKS + GOOD_JOINT, prolog: str = "") -> str:
    return f'{prolog}<robot name="r">{body}</robot>'


LAUGHS = "".join(f'<!ENTITY l{k} "{("&l%d;" % (k - 1)) * 10}">' for k in range(1, 10))

ATTACKS = {
    "billion laughs": (robot(GOOD_LINKS.replace('value="1"', 'value="&l9;"') + GOOD_JOINT,
                             prolog=f'<!DOCTYPE robot [<!ENTITY l0 "ha">{LAUGHS}]>'),
                       "DOCTYPE"),
    "external entity": (robot(GOOD_LINKS.replace('name="a"', 'name="&x;"') + GOOD_JOINT,
                              prolog='<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>'),
                        "DOCTYPE"),
    "external DTD": (robot(prolog='<!DOCTYPE robot SYSTEM "http://192.0.2.1/robot.dtd">'),
                     "DOCTYPE"),
    "parameter entity": (robot(prolog='<!DOCTYPE robot [<!ENTITY % p SYSTEM "file:///etc/passwd">'
                                      '%p;]>'), "DOCTYPE"),
    "undeclared entity": (robot(GOOD_LINKS.replace('name="a"', 'name="&x;"') + GOOD_JOINT),
                          "malformed XML"),
    "python in a mass": (robot(GOOD_LINKS.replace(
        'value="1"', 'value="__import__(\'os\').system(\'touch {pwned}\')"') + GOOD_JOINT),
        "link 'a': <mass value>: expected a decimal number"),
    "xacro expression": (robot(GOOD_LINKS + GOOD_JOINT.replace('rpy="0 0 0"',
                                                               'rpy="0 ${pi/2} 0"')),
                         "joint 'j1': <origin rpy>: expected a decimal number"),
    "power tower": (robot(GOOD_LINKS.replace('ixx="0.1"', 'ixx="9**9**9"') + GOOD_JOINT),
                    "link 'a': <inertia ixx>: expected a decimal number"),
    "overflow": (robot(GOOD_LINKS + GOOD_JOINT.replace('xyz="0 0 0.1"', 'xyz="0 0 1e400"')),
                 "joint 'j1': <origin xyz>: '1e400' is out of the range"),
    "nan": (robot(GOOD_LINKS + GOOD_JOINT.replace('axis xyz="0 0 1"', 'axis xyz="0 0 nan"')),
            "joint 'j1': <axis xyz>: expected a decimal number, got 'nan'"),
    "infinity": (robot(GOOD_LINKS.replace('iyy="0.1"', 'iyy="inf"') + GOOD_JOINT),
                 "link 'a': <inertia iyy>"),
    "underscores": (robot(GOOD_LINKS.replace('value="1"', 'value="1_000"') + GOOD_JOINT),
                    "link 'a': <mass value>"),
    "unicode digits": (robot(GOOD_LINKS.replace('value="1"', 'value="١"') + GOOD_JOINT),
                       "link 'a': <mass value>"),
    "huge magnitude": (robot(GOOD_LINKS.replace('value="1"', 'value="1e300"') + GOOD_JOINT),
                       "link 'a': <mass value>: '1e300' is larger than 1e+09"),
    "a million digits": (robot(GOOD_LINKS + GOOD_JOINT.replace(
        '<axis', '<dynamics damping="' + "9" * 10**6 + '"/><axis')),
        "joint 'j1': <dynamics damping>: expected a decimal number, got '9999"),
    "bad limit": (robot(GOOD_LINKS + GOOD_JOINT.replace(
        '<axis', '<limit lower="-inf" upper="1" effort="1" velocity="1"/><axis')),
        "joint 'j1': <limit lower>"),
    "bad mimic": (robot(GOOD_LINKS + GOOD_JOINT.replace(
        '<axis', '<mimic joint="x" multiplier="eval(1)"/><axis')),
        "joint 'j1': <mimic multiplier>"),
    "long name": (robot(GOOD_LINKS.replace('name="a"', f'name="{"a" * 100_000}"')
                        + GOOD_JOINT.replace('link="a"', f'link="{"a" * 100_000}"')),
                  f"is longer than {MAX_NAME} characters"),
    "newline in a name": (robot(GOOD_LINKS + GOOD_JOINT.replace('name="j1"',
                                                                'name="j1&#10;robodyn: ok"')
                                .replace('xyz="0 0 0.1"', 'xyz="0 0 zz"')),
                          r"joint 'j1\nrobodyn: ok': <origin xyz>"),
    "deep nesting": (robot("<a>" * (MAX_DEPTH + 5) + "</a>" * (MAX_DEPTH + 5)),
                     f"nested more than {MAX_DEPTH} deep"),
    "too many elements": (robot("<x/>" * (MAX_ELEMENTS + 1)), f"more than {MAX_ELEMENTS} XML"),
}


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def write_attack(folder: Path, case: str) -> tuple[Path, str]:
    text, expected = ATTACKS[case]
    pwned = folder / "PWNED"
    path = folder / "attack.urdf"
    path.write_text(text.replace("{pwned}", str(pwned)), encoding="utf-8")
    return path, expected


def new_files(folder: Path, before: set) -> set:
    return {p.name for p in folder.iterdir()} - before


@pytest.mark.parametrize("case", ATTACKS, ids=list(ATTACKS))
def test_hostile_urdf_is_one_line_exit_2_fast_and_inert(case, in_tmp, capsys):
    path, expected = write_attack(in_tmp, case)
    before = {p.name for p in in_tmp.iterdir()}
    start = time.perf_counter()
    with pytest.raises(RobotFileError) as err:
        load_urdf(path)
    assert time.perf_counter() - start < FAST
    assert expected in str(err.value) and str(err.value).startswith(str(path))
    assert len(str(err.value)) < 400
    out = in_tmp / "out.yaml"
    for argv in (["import-urdf", str(path), "-o", str(out)], ["derive", str(path)]):
        start = time.perf_counter()
        assert main(argv) == 2, argv
        assert time.perf_counter() - start < FAST
        captured = capsys.readouterr()
        assert captured.out == ""
        lines = captured.err.splitlines()
        assert len(lines) == 1 and lines[0].startswith("robodyn: error: "), captured.err[:500]
        assert expected in lines[0] and "Traceback" not in captured.err
    assert new_files(in_tmp, before) == set(), "something was written"


def test_external_entity_and_python_in_a_real_process(tmp_path):
    """The installed command, as a user runs it: exit 2, one line, no traceback, nothing read."""
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1] / "src"))
    for case, command in (("external entity", "import-urdf"), ("python in a mass", "derive")):
        path, expected = write_attack(tmp_path, case)
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "robodyn.cli", command, str(path)],
                              capture_output=True, timeout=120, env=env, cwd=tmp_path)
        elapsed = time.perf_counter() - start
        err = proc.stderr.decode("utf-8", "replace")
        assert proc.returncode == 2 and proc.stdout == b"", err
        assert err.count("\n") == 1 and expected in err and "Traceback" not in err
        assert "root:" not in err                       # /etc/passwd never made it anywhere
        assert not (tmp_path / "PWNED").exists()
        assert elapsed < 60                             # interpreter start-up included


def test_file_size_is_bounded(tmp_path):
    path = tmp_path / "huge.urdf"
    with open(path, "wb") as fh:
        fh.write(robot().encode())
        fh.write(b"<!--" + b" " * (MAX_BYTES + 10) + b"-->")
    start = time.perf_counter()
    with pytest.raises(RobotFileError, match="larger than 16 MB"):
        load_urdf(path)
    assert time.perf_counter() - start < FAST


def test_a_long_serial_chain_is_no_recursion_problem(tmp_path):
    """5000 fixed joints in a row (no recursion over the tree) and one moving joint."""
    n = 5000
    links = "".join(f'<link name="l{k}"/>' for k in range(n + 1))
    fixed = "".join(f'<joint name="f{k}" type="fixed"><parent link="l{k}"/><child link="l{k + 1}"/>'
                    '<origin xyz="0.001 0 0"/></joint>' for k in range(n))
    body = links + GOOD_LINKS.replace('<link name="base"/>', "") + fixed + GOOD_JOINT.replace(
        'link="base"', f'link="l{n}"')
    path = tmp_path / "long.urdf"
    path.write_text(robot(body), encoding="utf-8")
    start = time.perf_counter()
    r = load_urdf(path)
    assert r.n == 1 and time.perf_counter() - start < 20


def test_comments_instructions_and_xinclude_are_inert(tmp_path):
    text = ('<?xml version="1.0"?><?xml-stylesheet href="http://192.0.2.1/x.xsl"?>'
            '<!-- comment --><robot name="r" xmlns:xi="http://www.w3.org/2001/XInclude">'
            '<xi:include href="/etc/passwd" parse="text"/>' + GOOD_LINKS + GOOD_JOINT
            + "</robot>")
    path = tmp_path / "inert.urdf"
    path.write_text(text, encoding="utf-8")
    assert load_urdf(path).n == 1


def test_derive_reads_a_good_urdf(tmp_path, capsys):
    path = tmp_path / "good.urdf"
    path.write_text(robot(), encoding="utf-8")
    assert main(["derive", str(path), "--json"]) == 0
    assert '"tau"' in capsys.readouterr().out


def test_robot_name_becomes_one_printable_line(tmp_path):
    path = tmp_path / "named.urdf"
    path.write_text(robot().replace('name="r"', 'name="arm&#10;robodyn: ok&#9;\u2028x"'),
                    encoding="utf-8")
    name = load_urdf(path).name
    assert name.isprintable() and "\n" not in name and name.startswith("arm robodyn: ok")
