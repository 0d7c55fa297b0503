"""URDF import (robodyn.robot.urdf) against Pinocchio's own URDF parser.

The same file is read by `load_urdf` (which re-describes the chain as a
modified-DH robot: new frames, re-expressed inertias, rotated gravity) and by
`pin.buildModelFromUrdf` (which keeps the URDF's frames); τ, D and G must agree
at random states to rtol 1e-12 (absolute floor 1e-12 × the quantity's largest
entry). Every chain of every robot of example-robot-data is compared in
test_urdf_robots.py; this file holds UR5 and Panda, the options (tip, angle
tolerance, mimic joints, the triangle-inequality opt-out), random synthetic
chains that exercise what real robots do not (arbitrary axes, a first axis that
is not vertical, prismatic and continuous joints, parallel, intersecting and
coincident consecutive axes, fixed joints inside the chain and fixed side
branches) and bad files. Untrusted files: test_urdf_safety.py.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.cli import main
from robodyn.numeric import RecursiveNumeric, rnea
from robodyn.robot.parse import RobotFileError, loads
from robodyn.robot.urdf import load_urdf
from robodyn.robot.write import robot_to_yaml

from robots_random import random_states
from urdf_reference import erd_file

import pinocchio as pin

RTOL = 1e-12


def assert_close(actual, expected, rtol=RTOL, err_msg=""):
    expected = np.asarray(expected, dtype=float)
    scale = float(np.abs(expected).max()) or 1.0
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale, err_msg=err_msg)


# -- the example-robot-data files ------------------------------------------------
UR5 = "ur_description/urdf/ur5_robot.urdf"
PANDA = "panda_description/urdf/panda.urdf"
PANDA_HAND_LINKS = {"panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"}


def rewrite(src: Path, dst: Path, drop_links=(), massless_links=()) -> Path:
    """A copy of a URDF without some links (and their joints), or with some links' inertia zeroed."""
    tree = ET.parse(src)
    root = tree.getroot()
    for el in list(root):
        if el.tag == "link" and el.get("name") in drop_links:
            root.remove(el)
        elif el.tag == "joint" and (el.find("child").get("link") in drop_links
                                    or el.find("parent").get("link") in drop_links):
            root.remove(el)
        elif el.tag == "link" and el.get("name") in massless_links:
            el.find("inertial").find("mass").set("value", "0")
            for key in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
                el.find("inertial").find("inertia").set(key, "0")
    # mesh paths are relative to the original folder; the dynamics needs none of them
    for tag in ("visual", "collision"):
        for parent in root.iter():
            for child in list(parent):
                if child.tag == tag:
                    parent.remove(child)
    tree.write(dst)
    return dst


# -- Pinocchio's side ----------------------------------------------------------------
class PinUrdf:
    """Pinocchio's τ, D, G for a model, in robodyn's joint order and coordinates."""

    def __init__(self, model, robot):
        self.model, self.data = model, model.createData()
        self.ids = [model.getJointId(j.name) for j in robot.joints]
        assert all(i < model.njoints for i in self.ids), "joint names differ"
        assert model.nv == robot.n

    def q(self, q):
        out = pin.neutral(self.model)
        for jid, value in zip(self.ids, q):
            j = self.model.joints[jid]
            if j.nq == 2:                                   # continuous: (cos, sin)
                out[j.idx_q:j.idx_q + 2] = math.cos(value), math.sin(value)
            else:
                out[j.idx_q] = value
        return out

    def v(self, v):
        out = np.zeros(self.model.nv)
        for jid, value in zip(self.ids, v):
            out[self.model.joints[jid].idx_v] = value
        return out

    def back(self, x):
        idx = [self.model.joints[jid].idx_v for jid in self.ids]
        x = np.asarray(x)
        return x[idx] if x.ndim == 1 else x[np.ix_(idx, idx)]

    def terms(self, q, qd, qdd):
        tau, D, G = [], [], []
        for a, b, c in zip(q, qd, qdd):
            qq = self.q(a)
            tau.append(self.back(pin.rnea(self.model, self.data, qq, self.v(b), self.v(c))))
            M = pin.crba(self.model, self.data, qq).copy()
            D.append(self.back(np.triu(M) + np.triu(M, 1).T))
            G.append(self.back(pin.computeGeneralizedGravity(self.model, self.data, qq)))
        return np.array(tau), np.array(D), np.array(G)


def compare(robot, model, seed=5, count=6):
    num = RecursiveNumeric(robot)
    ref = PinUrdf(model, robot)
    q, qd, qdd = random_states(seed, robot.n, count)
    tau, D, G = ref.terms(q, qd, qdd)
    assert_close(rnea(num.chain, q, qd, qdd), tau, err_msg="tau")
    assert_close(num.mass_matrix(q), D, err_msg="D")
    assert_close(num.gravity(q), G, err_msg="G")


def joint_numbers(robot):
    out = []
    for j in robot.joints:
        out += [float(j.alpha), float(j.a), float(j.d), float(j.theta), float(j.offset),
                float(j.link.mass)] + [float(x) for x in j.link.com] + [float(x) for x in j.link.inertia]
    return np.array(out)


def assert_same_joints(a, b):
    assert [(j.name, j.type) for j in a.joints] == [(j.name, j.type) for j in b.joints]
    np.testing.assert_allclose(joint_numbers(a), joint_numbers(b), rtol=1e-14, atol=1e-15)


# -- robodyn's kinematics, from the DH rows and the tool (independent of rnea) ----------
def dh_chain(robot, q):
    """4x4 pose of the tool frame in frame 0 (modified DH, numeric robot)."""
    T = np.eye(4)
    for j, qi in zip(robot.joints, q):
        alpha, a = float(j.alpha), float(j.a)
        theta = qi + float(j.offset) if j.type == "revolute" else float(j.theta)
        d = float(j.d) if j.type == "revolute" else qi + float(j.offset)
        ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
        T = T @ np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d],
                          [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])
    if robot.tool is not None:
        (x, y, z), (r, p, w) = ([float(v) for v in robot.tool.xyz], [float(v) for v in robot.tool.rpy])
        Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
        Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
        Rz = np.array([[math.cos(w), -math.sin(w), 0], [math.sin(w), math.cos(w), 0], [0, 0, 1]])
        E = np.eye(4)
        E[:3, :3], E[:3, 3] = Rz @ Ry @ Rx, (x, y, z)
        T = T @ E
    return T


def compare_tip_motion(robot, model, tip, seed=9):
    """The tool frame moves as Pinocchio's tip frame: T(q0)^-1 T(q) agree (no base frame needed)."""
    ref = PinUrdf(model, robot)
    data = model.createData()
    fid = model.getFrameId(tip)
    q0, q1, _ = random_states(seed, robot.n, 2)

    def pin_pose(q):
        pin.framesForwardKinematics(model, data, ref.q(q))
        return data.oMf[fid].homogeneous.copy()

    for a, b in ((q0[0], q1[0]), (q0[1], q1[1])):
        np.testing.assert_allclose(np.linalg.inv(dh_chain(robot, a)) @ dh_chain(robot, b),
                                   np.linalg.inv(pin_pose(a)) @ pin_pose(b), atol=1e-9)


# -- UR5 and Panda ---------------------------------------------------------------------
def test_ur5_urdf_against_pinocchio():
    path = erd_file(UR5)
    robot = load_urdf(path)
    assert robot.n == 6 and robot.convention == "modified" and robot.is_numeric
    assert [j.name for j in robot.joints] == ["shoulder_pan_joint", "shoulder_lift_joint",
                                              "elbow_joint", "wrist_1_joint", "wrist_2_joint",
                                              "wrist_3_joint"]
    assert [float(g) for g in robot.gravity] == [0, 0, -9.81]   # joint 1 turns about the root z
    model = pin.buildModelFromUrdf(str(path))
    compare(robot, model)
    compare_tip_motion(robot, model, "wrist_3_link")


def test_panda_urdf_is_a_tree():
    path = erd_file(PANDA)
    with pytest.raises(RobotFileError) as err:
        load_urdf(path)
    msg = str(err.value)
    assert str(path) in msg and "panda_hand" in msg
    assert "panda_finger_joint1" in msg and "panda_finger_joint2" in msg and "tip" in msg


def test_panda_urdf_to_flange_against_pinocchio(tmp_path):
    """tip = panda_link8 (the flange): the hand and fingers are dropped on both sides."""
    path = erd_file(PANDA)
    robot = load_urdf(path, tip="panda_link8")
    assert robot.n == 7
    assert [float(v) for v in robot.tool.xyz] == [0, 0, 0.107]
    arm = rewrite(path, tmp_path / "panda_arm.urdf", drop_links=PANDA_HAND_LINKS)
    model = pin.buildModelFromUrdf(str(arm))
    assert model.nq == 7
    compare(robot, model)
    compare_tip_motion(robot, model, "panda_link8")
    # the URDF frames are Franka's modified-DH frames: the Gaz et al. numbers come out unchanged
    link2 = robot.joints[1].link
    assert [float(c) for c in link2.com] == [-0.003141, -0.02872, 0.003495]
    assert float(link2.inertia[0, 2]) == 0.010254


def test_panda_urdf_matches_the_library_panda_but_for_link_1_com():
    """franka_description's URDF carries Gaz et al.'s numbers in Franka's modified-DH frames,
    except link 1's COM z (-0.04762 in the URDF, 0 in the paper): see panda.yaml."""
    imported = load_urdf(erd_file(PANDA), tip="panda_link8")
    library = robodyn.load("panda").subs()
    for k, (a, b) in enumerate(zip(imported.joints, library.joints)):
        for key in ("alpha", "a", "d", "offset"):
            assert float(getattr(a, key)) == pytest.approx(float(getattr(b, key)), abs=1e-15)
        assert float(a.link.mass) == float(b.link.mass)
        assert np.array(a.link.inertia, dtype=float) == pytest.approx(
            np.array(b.link.inertia, dtype=float), abs=1e-15)
        com_a, com_b = (np.array(x.link.com, dtype=float).ravel() for x in (a, b))
        if k == 0:
            assert (com_a[2], com_b[2]) == (-0.04762, 0.0)
            com_a[2] = com_b[2]
        assert com_a == pytest.approx(com_b, abs=1e-15)
    assert [float(v) for v in imported.tool.xyz] == [float(v) for v in library.tool.xyz]


def test_panda_urdf_with_hand_against_pinocchio_reduced_model(tmp_path):
    """tip = panda_hand: the hand is merged into link 7 (fixed joints at -45°), and Pinocchio's
    full model with the finger joints locked (buildReducedModel) is the same arm once the
    fingers, which robodyn drops with `tip`, have no mass or inertia."""
    path = erd_file(PANDA)
    robot = load_urdf(path, tip="panda_hand")
    light = rewrite(path, tmp_path / "panda_light_fingers.urdf",
                    massless_links={"panda_leftfinger", "panda_rightfinger"})
    full = pin.buildModelFromUrdf(str(light))
    assert full.nq == 9
    locked = [full.getJointId(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    assert model.nq == 7
    compare(robot, model)
    compare_tip_motion(robot, model, "panda_hand")
    assert float(robot.joints[6].link.mass) == pytest.approx(0.735522 + 0.73, rel=1e-15)


# -- random synthetic chains --------------------------------------------------------------
AXES = ["1 0 0", "0 1 0", "0 0 1", "0 -1 0", "0 0 -1"]


def _box_inertia(rng):
    m = rng.uniform(0.2, 5.0)
    a, b, c = rng.uniform(0.02, 0.4, 3)
    return m, m / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])


def _inertial(rng, massless=False):
    m, (ix, iy, iz) = _box_inertia(rng)
    if massless:
        return ""
    xyz = " ".join(f"{v:.6f}" for v in rng.uniform(-0.2, 0.2, 3))
    rpy = " ".join(f"{v:.6f}" for v in rng.uniform(-3, 3, 3))
    return (f'<inertial><origin xyz="{xyz}" rpy="{rpy}"/><mass value="{m:.6f}"/>'
            f'<inertia ixx="{ix:.8f}" iyy="{iy:.8f}" izz="{iz:.8f}" ixy="0" ixz="0" iyz="0"/>'
            '</inertial>')


def random_urdf(seed: int) -> tuple[str, str]:
    """(URDF text, tip link) of a random serial chain; see the module docstring."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    links = ['<link name="world"/>', f'<link name="base">{_inertial(rng)}</link>']
    joints = ['<joint name="fix_base" type="fixed"><parent link="world"/><child link="base"/>'
              '<origin xyz="0.1 -0.2 0.3" rpy="0.3 0 0"/></joint>']
    parent, prev_axis = "base", None
    for k in range(n):
        relation = rng.choice(["free", "parallel", "coaxial", "intersect"]) if prev_axis is not None \
            else "free"
        if relation == "free" and rng.random() < 0.4:            # a fixed joint inside the chain
            mid = f"mid{k}"
            links.append(f'<link name="{mid}">{_inertial(rng)}</link>')
            xyz = " ".join(repr(float(v)) for v in rng.uniform(-0.3, 0.3, 3))
            rpy = " ".join(repr(float(v)) for v in rng.uniform(-3, 3, 3))
            joints.append(f'<joint name="fix{k}" type="fixed"><parent link="{parent}"/>'
                          f'<child link="{mid}"/><origin xyz="{xyz}" rpy="{rpy}"/></joint>')
            parent = mid
        if relation == "free":
            xyz = rng.uniform(-0.3, 0.3, 3)
            rpy = rng.choice([0, math.pi / 2, -math.pi / 2], 3) if rng.random() < 0.5 \
                else rng.uniform(-3, 3, 3)
            axis = AXES[rng.integers(len(AXES))] if rng.random() < 0.5 else \
                " ".join(repr(float(v)) for v in rng.normal(size=3))
        else:
            along = np.array([float(v) for v in prev_axis.split()])
            along /= np.linalg.norm(along)
            if relation == "parallel":
                xyz, rpy, axis = rng.uniform(-0.3, 0.3, 3), np.zeros(3), prev_axis
            elif relation == "coaxial":
                xyz, rpy, axis = rng.uniform(-0.3, 0.3) * along, np.zeros(3), prev_axis
            else:
                xyz, rpy = rng.uniform(-0.3, 0.3) * along, rng.uniform(-3, 3, 3)
                axis = AXES[rng.integers(len(AXES))]
        jtype = rng.choice(["revolute", "continuous", "prismatic"], p=[0.5, 0.2, 0.3])
        child = f"link{k + 1}"
        links.append(f'<link name="{child}">{_inertial(rng, massless=rng.random() < 0.1)}</link>')
        limit = '<limit lower="-3" upper="3" effort="10" velocity="1"/>' if jtype != "continuous" \
            else ""
        joints.append(f'<joint name="j{k + 1}" type="{jtype}"><parent link="{parent}"/>'
                      f'<child link="{child}"/>'
                      f'<origin xyz="{" ".join(repr(float(v)) for v in xyz)}" '
                      f'rpy="{" ".join(repr(float(v)) for v in rpy)}"/>'
                      f'<axis xyz="{axis}"/>{limit}</joint>')
        parent, prev_axis = child, axis
        if rng.random() < 0.3:                                   # a fixed side branch (a sensor)
            links.append(f'<link name="sensor{k}">{_inertial(rng)}</link>')
            joints.append(f'<joint name="sensor_fix{k}" type="fixed"><parent link="{child}"/>'
                          f'<child link="sensor{k}"/><origin xyz="0.05 0.02 0.1" rpy="1 0.2 0"/>'
                          '</joint>')
    links.append(f'<link name="tool">{_inertial(rng)}</link>')
    joints.append(f'<joint name="tool_fix" type="fixed"><parent link="{parent}"/>'
                  '<child link="tool"/><origin xyz="0.03 0 0.12" rpy="0 0.4 -0.7"/></joint>')
    return f'<robot name="random{seed}">' + "".join(links + joints) + "</robot>", "tool"


SEEDS = range(16)


def test_random_chains_cover_all_joint_types():
    kinds = set()
    for seed in SEEDS:
        text, _ = random_urdf(seed)
        kinds |= {t for t in ("revolute", "continuous", "prismatic", "fixed") if f'"{t}"' in text}
    assert kinds == {"revolute", "continuous", "prismatic", "fixed"}


def _write(folder: Path, seed: int) -> Path:
    text, _ = random_urdf(seed)
    path = folder / f"random{seed}.urdf"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("seed", SEEDS)
def test_random_chain_against_pinocchio(seed, tmp_path):
    path = _write(tmp_path, seed)
    robot = load_urdf(path)
    model = pin.buildModelFromUrdf(str(path))
    compare(robot, model, seed=seed)
    # the tool frame is the tip link's; without `tip` the chain may end before "tool" (where a
    # sensor branch makes the end ambiguous), with it the bodies are the same
    tooled = load_urdf(path, tip="tool")
    assert_same_joints(tooled, robot)          # the same bodies, merged in another order
    compare_tip_motion(tooled, model, "tool", seed=seed)


def test_random_chains_hit_parallel_intersecting_and_coaxial_axes(tmp_path):
    """The DH rows show the special geometries: a = 0 (intersecting or coaxial) and alpha = 0."""
    seen = set()
    for seed in SEEDS:
        robot = load_urdf(_write(tmp_path, seed))
        for j in robot.joints[1:]:
            parallel = float(j.alpha) in (0.0, math.pi, -math.pi)
            meet = float(j.a) == 0.0
            seen.add(("parallel" if parallel else "skew") + ("+meet" if meet else ""))
    assert {"parallel", "parallel+meet", "skew+meet", "skew"} <= seen


def test_first_axis_not_vertical_rotates_gravity(tmp_path):
    path = tmp_path / "tilted.urdf"
    path.write_text(
        '<robot name="tilted"><link name="base"/>'
        '<link name="arm"><inertial><origin xyz="0.3 0 0"/><mass value="2"/>'
        '<inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>'
        '<joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>'
        '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        '</robot>', encoding="utf-8")
    robot = load_urdf(path)
    g = np.array([float(v) for v in robot.gravity])
    assert np.linalg.norm(g) == pytest.approx(9.81) and g[2] == 0     # horizontal joint axis
    compare(robot, pin.buildModelFromUrdf(str(path)))


def test_nearly_parallel_axes_and_the_angle_tolerance(tmp_path, capsys):
    """rpy 1.5708 is π/2 + 3.7e-6: read exactly, axes 1 and 2 are 4e-6 rad from parallel and
    their common normal is ~1e5 m away (DH's weakness), yet the dynamics is exact; with
    angle_tolerance=1e-5 the file is read as meant (parallel axes, a = 0.3)."""
    path = tmp_path / "rounded.urdf"
    path.write_text(urdf(
        LINK.format("base"), LINK.format("a"), LINK.format("b"),
        '<joint name="j1" type="revolute"><parent link="base"/><child link="a"/>'
        f'<axis xyz="0 1 0"/>{LIMIT}</joint>',
        '<joint name="j2" type="revolute"><parent link="a"/><child link="b"/>'
        f'<origin xyz="0.3 0 0" rpy="0 0 1.5708"/><axis xyz="1 0 0"/>{LIMIT}</joint>'),
        encoding="utf-8")
    model = pin.buildModelFromUrdf(str(path))
    exact = load_urdf(path)
    assert max(abs(float(j.d)) for j in exact.joints) > 1e3
    compare(exact, model)
    meant = load_urdf(path, angle_tolerance=1e-5)
    assert [float(j.a) for j in meant.joints] == [0, 0.3]
    assert float(meant.joints[1].alpha) == 0
    assert max(abs(float(j.d)) for j in meant.joints) < 1
    q, qd, qdd = random_states(3, 2, 4)
    assert_close(RecursiveNumeric(meant).mass_matrix(q), PinUrdf(model, meant).terms(q, qd, qdd)[1],
                 rtol=1e-4)
    out = tmp_path / "meant.yaml"
    assert main(["import-urdf", str(path), "--angle-tolerance", "1e-5", "-o", str(out)]) == 0
    assert robodyn.load(str(out)).joints == meant.joints
    assert main(["import-urdf", str(path), "--angle-tolerance", "1"]) == 2
    assert "--angle-tolerance" in capsys.readouterr().err


# -- files out and back in --------------------------------------------------------------
def test_robot_file_round_trip(tmp_path):
    for path in (erd_file(UR5), _write(tmp_path, 3), _write(tmp_path, 11)):
        robot = load_urdf(path)
        again = loads(robot_to_yaml(robot), source="<round trip>")
        assert again.joints == robot.joints
        assert again.gravity == robot.gravity and again.tool == robot.tool
        assert again.name == robot.name and again.convention == "modified"


def test_robot_to_yaml_round_trips_expressions_and_awkward_names():
    text = """
name: "odd: names, and [brackets]"
convention: standard
gravity: [0, "-g*cos(tilt)", "-g*sin(tilt)"]
joints:
  - name: "on"
    type: revolute
    alpha: pi/2
    d: sqrt(l1**2 + l2**2)
    offset: atan2(l2, l1)
    link: {mass: m1, com: ["l1/2", 0, 1.0e-05], inertia: {xx: abs(Ix), yy: 7/3, zz: exp(1), xy: -0.25}}
    friction: {viscous: 0.1, coulomb: 2}
    armature: 1.5e+20
  - name: yes_
    type: prismatic
    theta: -pi/2
    offset: 0.30000000000000004
    link: {mass: "null", com: [0, 0, 0], inertia: 0}
tool: {xyz: [0, 0, 0.1], rpy: [0, 0, pi]}
values: {l1: 0.4, l2: 0.3, m1: 1.5, Ix: -2.5, g: 9.81, tilt: 0.1, "null": 1.0}
"""
    robot = loads(text)
    again = loads(robot_to_yaml(robot))
    assert again.name == robot.name and again.joints == robot.joints
    assert again.gravity == robot.gravity and again.tool == robot.tool
    assert again.values == robot.values


def test_load_dispatches_on_the_urdf_suffix(tmp_path):
    path = _write(tmp_path, 4)
    robot = robodyn.load(str(path))
    assert robot.joints == load_urdf(path).joints


def test_cli_import_urdf_writes_a_robot_file(tmp_path, capsys):
    out = tmp_path / "ur5.yaml"
    assert main(["import-urdf", str(erd_file(UR5)), "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().err
    robot = robodyn.load(str(out))
    assert robot.joints == load_urdf(erd_file(UR5)).joints
    assert out.read_text().startswith("# Converted by robodyn import-urdf")


def test_cli_import_urdf_with_tip_to_stdout(capsys):
    assert main(["import-urdf", str(erd_file(PANDA)), "--tip", "panda_link8"]) == 0
    text = capsys.readouterr().out
    assert loads(text).n == 7 and "panda_joint7" in text


# -- bad files ----------------------------------------------------------------------------
LINK = ('<link name="{0}"><inertial><mass value="1"/>'
        '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>')
LIMIT = '<limit lower="-3" upper="3" effort="10" velocity="1"/>'


def joint(name, jtype, parent, child, extra=""):
    return (f'<joint name="{name}" type="{jtype}"><parent link="{parent}"/><child link="{child}"/>'
            f'<axis xyz="0 0 1"/>{LIMIT}{extra}</joint>')


def urdf(*parts, name="bad"):
    return f'<robot name="{name}">' + "".join(parts) + "</robot>"


BAD = {
    "tree": (urdf(LINK.format("base"), LINK.format("a"), LINK.format("b"),
                  joint("left", "revolute", "base", "a"), joint("right", "revolute", "base", "b")),
             ["link 'base'", "'left'", "'right'", "tree"]),
    "floating": (urdf(LINK.format("world"), LINK.format("a"), LINK.format("b"),
                      joint("free_base", "floating", "world", "a"), joint("j1", "revolute", "a", "b")),
                 ["joint 'free_base'", "floating"]),
    "planar": (urdf(LINK.format("base"), LINK.format("a"), joint("slide", "planar", "base", "a")),
               ["joint 'slide'", "planar"]),
    "closed chain": (urdf(LINK.format("base"), LINK.format("a"), LINK.format("b"),
                          joint("j1", "revolute", "base", "a"), joint("j2", "revolute", "a", "b"),
                          joint("j3", "revolute", "base", "b")),
                     ["link 'b'", "'j2'", "'j3'", "closed chain"]),
    "loop without root": (urdf(LINK.format("base"), LINK.format("a"), LINK.format("b"),
                               LINK.format("c"), joint("j1", "revolute", "base", "a"),
                               joint("j2", "revolute", "b", "c"), joint("j3", "revolute", "c", "b")),
                          ["closed loop"]),
    "unknown type": (urdf(LINK.format("base"), LINK.format("a"), joint("j1", "ball", "base", "a")),
                     ["joint 'j1'", "'ball'"]),
    "missing link": (urdf(LINK.format("base"), joint("j1", "revolute", "base", "ghost")),
                     ["joint 'j1'", "'ghost'"]),
    "bad number": (urdf(LINK.format("base"), LINK.format("a"),
                        joint("j1", "revolute", "base", "a", '<origin xyz="0 0 z"/>')),
                   ["joint 'j1'", "xyz"]),
    "zero axis": (urdf(LINK.format("base"), LINK.format("a"),
                       '<joint name="j1" type="revolute"><parent link="base"/><child link="a"/>'
                       '<axis xyz="0 0 0"/></joint>'),
                  ["joint 'j1'", "zero vector"]),
    "unphysical inertia": (urdf(LINK.format("base"),
                                '<link name="a"><inertial><mass value="1"/>'
                                '<inertia ixx="0.1" iyy="0.1" izz="0.5"/></inertial></link>',
                                joint("j1", "revolute", "base", "a")),
                           ["link 'a'", "triangle"]),
    "negative mass": (urdf(LINK.format("base"),
                           '<link name="a"><inertial><mass value="-1"/></inertial></link>',
                           joint("j1", "revolute", "base", "a")),
                      ["link 'a'", "negative mass"]),
    "mimic": (urdf(LINK.format("base"), LINK.format("a"), LINK.format("b"),
                   joint("j1", "revolute", "base", "a"),
                   joint("j2", "revolute", "a", "b", '<mimic joint="j1"/>')),
              ["joint 'j2'", "mimic"]),
    "no moving joint": (urdf(LINK.format("base"), LINK.format("a"), joint("j1", "fixed", "base", "a")),
                        ["no moving joint"]),
    "not a robot": ('<model name="x"/>', ["<model>"]),
    "malformed XML": ('<robot name="x">\n  <link name="a">\n</robot>', ["malformed XML", "line 3"]),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_bad_urdf_names_file_and_culprit(case, tmp_path, capsys):
    text, expected = BAD[case]
    path = tmp_path / f"{case.replace(' ', '_')}.urdf"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(RobotFileError) as err:
        load_urdf(path)
    msg = str(err.value)
    assert msg.startswith(str(path))
    for part in expected:
        assert part in msg, f"{part!r} not in {msg!r}"
    out = tmp_path / "out.yaml"
    assert main(["import-urdf", str(path), "-o", str(out)]) == 2
    stderr = capsys.readouterr().err
    assert str(path) in stderr and expected[0] in stderr and "Traceback" not in stderr
    assert not out.exists()


def test_tip_selects_one_branch_of_a_tree(tmp_path):
    text, _ = BAD["tree"]
    path = tmp_path / "tree.urdf"
    path.write_text(text, encoding="utf-8")
    robot = load_urdf(path, tip="b")
    assert [j.name for j in robot.joints] == ["right"]
    with pytest.raises(RobotFileError, match="tip link 'nowhere'"):
        load_urdf(path, tip="nowhere")


def test_missing_file(tmp_path, capsys):
    path = tmp_path / "nothing.urdf"
    with pytest.raises(RobotFileError, match="no such file") as err:
        load_urdf(path)
    assert str(path) in str(err.value)
    with pytest.raises(RobotFileError):
        robodyn.load(str(path))
    assert main(["import-urdf", str(path), "-o", str(tmp_path / "x.yaml")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_cli_output_folder_must_exist(tmp_path, capsys):
    path = _write(tmp_path, 1)
    assert main(["import-urdf", str(path), "-o", str(tmp_path / "no" / "x.yaml")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_shipped_ur5_urdf_model_matches_pinocchio_and_can_be_simulated():
    """The library's ur5_urdf (written by import-urdf, read back from YAML) against
    Pinocchio loading the URDF itself, forward dynamics included (D is regular)."""
    robot = robodyn.load("ur5_urdf")
    model = pin.buildModelFromUrdf(str(erd_file(UR5)))
    compare(robot, model)
    data = model.createData()
    num = RecursiveNumeric(robot)
    q, qd, tau = random_states(11, robot.n, 3)
    for k in range(3):
        ref = pin.aba(model, data, q[k], qd[k], tau[k])
        assert_close(num.forward_dynamics(q[k], qd[k], tau[k]), ref, err_msg="aba")
