"""URDF import options and rules: the angle tolerance, `robodyn.load(path, tip=…)`, mimic
joints, checks of the chain only, the triangle-inequality opt-out. Small synthetic files,
each compared with Pinocchio reading the same text (or the chain cut out of it)."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

import robodyn
from robodyn.cli import main
from robodyn.numeric import RecursiveNumeric, rnea
from robodyn.robot.parse import RobotFileError
from robodyn.robot.urdf import load_urdf

from robots_random import random_states
from urdf_reference import PinChain, chain_to, erd_file, pin_chain

LIMIT = '<limit lower="-3" upper="3" effort="10" velocity="1"/>'


def link(name, mass=1.0, inertia=(0.1, 0.1, 0.1), xyz="0.1 0.02 -0.03"):
    ixx, iyy, izz = inertia
    return (f'<link name="{name}"><inertial><origin xyz="{xyz}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0" ixz="0" iyz="0"/>'
            '</inertial></link>')


def joint(name, parent, child, jtype="revolute", xyz="0 0 0", rpy="0 0 0", axis="0 0 1",
          extra=""):
    return (f'<joint name="{name}" type="{jtype}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'{LIMIT}{extra}</joint>')


def write(tmp_path, *parts, name="t"):
    path = tmp_path / f"{name}.urdf"
    path.write_text(f'<robot name="{name}">' + "".join(parts) + "</robot>", encoding="utf-8")
    return path


def assert_matches(robot, ref, rtol=1e-12, seed=2):
    num = RecursiveNumeric(robot)
    q, qd, qdd = random_states(seed, robot.n, 3)
    for k in range(3):
        for mine, theirs in ((rnea(num.chain, q[k], qd[k], qdd[k]), ref.rnea(q[k], qd[k], qdd[k])),
                             (num.mass_matrix(q[k]), ref.mass_matrix(q[k]))):
            scale = float(np.abs(theirs).max())
            np.testing.assert_allclose(mine, theirs, rtol=rtol, atol=rtol * scale)


# -- angle tolerance ------------------------------------------------------------------
def two_joints(tmp_path, roll: str, name="arm"):
    """Joint 2's frame rolled by `roll` about x: the two z axes are `roll` apart (alpha_2)."""
    return write(tmp_path, link("base"), link("a"), link("b"),
                 joint("j1", "base", "a"),
                 joint("j2", "a", "b", xyz="0.4 0 0.1", rpy=f"{roll} 0 0"), name=name)


def is_exact_multiple_of_pi_2(x) -> bool:
    return isinstance(x, sp.Expr) and (x / (sp.pi / 2)).is_Integer


@pytest.mark.parametrize("text, snapped", [("1.5707963267948966", True),
                                           ("1.570796326795", True),      # 1.0e-13 off
                                           ("1.57079632679", False),      # 4.9e-12 off
                                           ("1.5708", False)])
def test_default_tolerance_snaps_only_what_float_text_cannot_tell_from_pi_2(
        tmp_path, text, snapped):
    path = two_joints(tmp_path, text)
    robot = load_urdf(path)
    alpha = robot.joints[1].alpha
    assert is_exact_multiple_of_pi_2(alpha) == snapped, (text, alpha)
    assert abs(float(alpha)) == pytest.approx(float(text), abs=1e-12)
    ref = PinChain(pin.buildModelFromUrdf(str(path)))
    # Pinocchio reads the text as written: robodyn's snapping of 1.0e-13 shows below 1e-12
    assert_matches(robot, ref)


def test_zero_tolerance_reads_every_angle_as_written(tmp_path):
    path = two_joints(tmp_path, "1.570796326795")
    robot = load_urdf(path, angle_tolerance=0)
    assert not is_exact_multiple_of_pi_2(robot.joints[1].alpha)
    assert abs(float(robot.joints[1].alpha)) == pytest.approx(1.570796326795, abs=1e-15)
    assert_matches(robot, PinChain(pin.buildModelFromUrdf(str(path))), rtol=1e-14)
    with pytest.raises(ValueError, match="angle_tolerance"):
        load_urdf(path, angle_tolerance=-1)


def test_cli_angle_tolerance_default_is_the_library_default(tmp_path, capsys):
    from robodyn.cli.urdf import ANGLE_TOLERANCE_TEXT
    from robodyn.robot.urdf_xml import ANGLE_TOLERANCE
    assert float(ANGLE_TOLERANCE_TEXT) == ANGLE_TOLERANCE == 1e-12
    path = two_joints(tmp_path, "1.57079632679")
    out = tmp_path / "a.yaml"
    assert main(["import-urdf", str(path), "-o", str(out)]) == 0
    assert robodyn.load(str(out)).joints == load_urdf(path).joints
    assert main(["import-urdf", str(path), "--angle-tolerance", "0", "-o", str(out)]) == 0
    assert robodyn.load(str(out)).joints == load_urdf(path, angle_tolerance=0).joints
    assert main(["import-urdf", str(path), "--angle-tolerance", "nan"]) == 2


# -- robodyn.load(path, tip=...) ---------------------------------------------------------
def test_load_with_tip_is_load_urdf_with_tip():
    path = erd_file("panda_description/urdf/panda.urdf")
    robot = robodyn.load(str(path), tip="panda_link8")
    assert robot.joints == load_urdf(path, tip="panda_link8").joints and robot.n == 7
    assert robodyn.load(path, tip="panda_hand", angle_tolerance=0).n == 7
    with pytest.raises(RobotFileError, match="tree"):
        robodyn.load(str(path))
    with pytest.raises(TypeError, match="only apply to URDF"):
        robodyn.load("rr_planar", tip="x")
    assert "tip" in robodyn.load.__doc__


# -- mimic joints ---------------------------------------------------------------------
def gripper(tmp_path, leader_on_chain: bool, multiplier="-1.0", offset="0.1"):
    """An arm joint, then two fingers; finger 2 mimics finger 1 (or, on the chain, the arm)."""
    leader = "arm" if leader_on_chain else "finger1"
    return write(tmp_path, link("base"), link("hand"), link("f1"), link("f2"),
                 joint("arm", "base", "hand", axis="0 1 0"),
                 joint("finger1", "hand", "f1", jtype="prismatic", xyz="0 0.02 0.1",
                       axis="0 1 0"),
                 joint("finger2", "hand", "f2", jtype="prismatic", xyz="0 -0.02 0.1",
                       axis="0 -1 0",
                       extra=f'<mimic joint="{leader}" multiplier="{multiplier}" '
                             f'offset="{offset}"/>'), name="gripper")


def test_mimic_joint_whose_leader_is_off_the_chain_is_an_ordinary_joint(tmp_path):
    """tip f2: finger1 (the leader) is dropped with its branch, so finger2's own position is
    the chain's variable; Pinocchio (mimic=False) on the cut-out chain agrees exactly."""
    path = gripper(tmp_path, leader_on_chain=False)
    robot = load_urdf(path, tip="f2")
    assert [j.name for j in robot.joints] == ["arm", "finger2"]
    assert_matches(robot, pin_chain(chain_to(path, "f2")))


def test_mimic_joint_coupled_to_a_joint_of_the_chain_is_refused_by_name(tmp_path, capsys):
    path = gripper(tmp_path, leader_on_chain=True)
    with pytest.raises(RobotFileError) as err:
        load_urdf(path, tip="f2")
    msg = str(err.value)
    for part in (str(path), "joint 'finger2'", "link 'f2'", "mimic", "'arm'",
                 "q = -1 * q('arm') + 0.1"):
        assert part in msg, (part, msg)
    assert load_urdf(path, tip="f1").n == 2                 # the other finger is fine
    assert main(["import-urdf", str(path), "--tip", "f2"]) == 2
    err_text = capsys.readouterr().err
    assert err_text.count("\n") == 1 and "finger2" in err_text


def test_two_followers_of_one_leader_on_a_chain_are_coupled(tmp_path):
    path = write(tmp_path, link("base"), link("a"), link("b"), link("c"), link("d"),
                 joint("lead", "base", "a"),
                 joint("m1", "base", "b", extra='<mimic joint="lead"/>'),
                 joint("m2", "b", "c", xyz="0.3 0 0", extra='<mimic joint="lead"/>'),
                 joint("free", "c", "d", xyz="0.3 0 0"))
    with pytest.raises(RobotFileError, match="joint 'm2' .*coupled to joint 'm1'"):
        load_urdf(path, tip="d")
    # a mimic joint whose leader is not defined at all cannot be coupled to the chain
    path = write(tmp_path, link("base"), link("a"), link("b"),
                 joint("j1", "base", "a"), joint("j2", "a", "b", xyz="0.3 0 0",
                                                 extra='<mimic joint="ghost"/>'), name="ghost")
    assert load_urdf(path).n == 2


# -- only the chain is checked ----------------------------------------------------------
def test_impossible_inertias_off_the_chain_are_ignored(tmp_path):
    """The ground body and a dropped finger carry inertias that break the triangle
    inequality and positive semi-definiteness, as tiago's antenna and the placeholder bases
    of the quadrupeds do: the chain to the other finger loads; the same on the chain fails."""
    bad_psd, bad_triangle = (0.1, 0.1, -0.3), (0.01, 0.01, 0.5)
    path = write(tmp_path, link("world", inertia=bad_psd), link("base", inertia=bad_triangle),
                 link("hand"), link("f1", inertia=bad_psd), link("f2"),
                 joint("fix", "world", "base", jtype="fixed"),
                 joint("arm", "base", "hand", axis="0 1 0"),
                 joint("finger1", "hand", "f1", jtype="prismatic", axis="0 1 0",
                       extra='<dynamics damping="-1"/>'),
                 joint("finger2", "hand", "f2", jtype="prismatic", xyz="0 0 0.1",
                       axis="0 -1 0"))
    robot = load_urdf(path, tip="f2")
    assert robot.n == 2
    assert_matches(robot, pin_chain(chain_to(path, "f2")))
    with pytest.raises(RobotFileError, match="joint 'finger1': <dynamics damping>: negative"):
        load_urdf(path, tip="f1")


def test_triangle_inequality_opt_out_for_chain_links(tmp_path, capsys):
    path = write(tmp_path, link("base"), link("a", inertia=(0.01, 0.01, 0.5)),
                 joint("j1", "base", "a", axis="1 0 0"), name="identified")
    with pytest.raises(RobotFileError, match="link 'a'.*triangle.*triangle_inequality=False"):
        load_urdf(path)
    robot = load_urdf(path, triangle_inequality=False)
    assert robot.validate == {"triangle_inequality": False}
    assert_matches(robot, PinChain(pin.buildModelFromUrdf(str(path))))
    out = tmp_path / "identified.yaml"
    assert main(["import-urdf", str(path), "-o", str(out)]) == 2
    assert "--no-triangle-inequality" in capsys.readouterr().err and not out.exists()
    assert main(["import-urdf", str(path), "--no-triangle-inequality", "-o", str(out)]) == 0
    assert "triangle_inequality: false" in out.read_text()
    assert robodyn.load(str(out)).joints == robot.joints


def test_massless_rotor_link_needs_no_triangle_inequality(tmp_path):
    """As in robot files: a massless link may carry a pure rotor inertia."""
    path = write(tmp_path, link("base"), link("rotor", mass=0.0, inertia=(0.0, 0.0, 0.02)),
                 joint("j1", "base", "rotor"))
    assert load_urdf(path).n == 1


def test_zero_axis_matters_only_on_the_chain(tmp_path):
    path = write(tmp_path, link("base"), link("a"), link("b"),
                 joint("good", "base", "a"), joint("broken", "base", "b", axis="0 0 0"))
    assert load_urdf(path, tip="a").n == 1
    with pytest.raises(RobotFileError, match="joint 'broken': <axis xyz>: .*zero vector"):
        load_urdf(path, tip="b")


def test_joint_names_become_distinct_ascii_identifiers(tmp_path):
    """'θ-1' and 'θ-1_d' would be a variable and its velocity's name: both are renamed apart."""
    path = write(tmp_path, link("base"), link("a"), link("b"),
                 joint("θ-1", "base", "a", jtype="continuous"),
                 joint("θ-1_d", "a", "b", xyz="0.2 0 0", axis="0 1 0"))
    names = [j.name for j in load_urdf(path).joints]
    assert all(n.isascii() and n.isidentifier() for n in names)
    derived = names + [n + "_d" for n in names] + [n + "_dd" for n in names]
    assert len(set(derived)) == 3 * len(names), names
