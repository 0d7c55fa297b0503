"""A robot's name in two languages: `name: {tr: ..., en: ...}` in the robot file."""
import pytest

import robodyn
from robodyn.robot.write import robot_to_yaml

ARM = """
name: {tr: "Örnek 1.5.1", en: "Example 1.5.1"}
gravity: [0, -g, 0]
joints:
  - {name: theta1, type: revolute, link: {mass: m1, com: [l1, 0, 0], inertia: 0}}
"""


def test_both_names_kept_and_chosen_by_language():
    robot = robodyn.loads(ARM)
    assert robot.name == "Example 1.5.1"
    assert robot.display_name("tr") == "Örnek 1.5.1" and robot.display_name("en") == "Example 1.5.1"
    assert robodyn.loads(robot_to_yaml(robot)).names == {"tr": "Örnek 1.5.1", "en": "Example 1.5.1"}
    model = robot.derive()
    assert model.to_json()["robot"] == "Example 1.5.1"             # a string, English by default
    assert model.to_json("tr")["robot"] == "Örnek 1.5.1"
    from robodyn.report.render import render
    assert render(model, lang="tr", fmt="md").startswith("# Örnek 1.5.1")
    assert render(model, lang="en", fmt="md").startswith("# Dynamic model of Example 1.5.1")
    assert model.check({"D11": "m1*l1**2"}).to_json("tr")["robot"] == "Örnek 1.5.1"


@pytest.mark.parametrize("name, message", [
    ("{de: Beispiel}", "name: key 'de': unknown language"),
    ("{tr: 3}", "name: key 'tr': expected text"),
    ("[a, b]", "name: expected text or a mapping"),
])
def test_bad_names_are_named(name, message):
    with pytest.raises(robodyn.RobotFileError, match=message):
        robodyn.loads(ARM.replace('{tr: "Örnek 1.5.1", en: "Example 1.5.1"}', name))


def test_derive_json_in_turkish(tmp_path):
    import json
    import subprocess
    import sys
    path = tmp_path / "arm.yaml"
    path.write_text(ARM, encoding="utf-8")
    run = lambda *a: subprocess.run([sys.executable, "-m", "robodyn.cli", "derive", str(path),  # noqa: E731
                                     "--json", *a], capture_output=True, text=True, timeout=120)
    assert json.loads(run("--lang", "tr").stdout)["robot"] == "Örnek 1.5.1"
    assert json.loads(run().stdout)["robot"] == "Example 1.5.1"
