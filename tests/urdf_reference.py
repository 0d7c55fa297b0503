"""Pinocchio as the reference for URDF import: the robots of example-robot-data,
their serial chains, and τ, D and q̈ computed by `pinocchio` on the same file.

The chains are found here from the XML alone, without robodyn: every path
from the root link to a leaf link is a serial chain; two leaves whose paths
hold the same moving joints (a sensor frame and a tool frame on the same last
link, say) give the same chain and are tested once, with the first such leaf
as the tip. For Pinocchio the file is cut down to that chain as the URDF
rules of `load_urdf(path, tip=…)` say: the links on the path stay, a side
branch stays (it is rigidly attached) when it holds no moving joint, and is
cut off otherwise.
"""
from __future__ import annotations

import functools
import importlib.metadata
import math
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

MOVING = ("revolute", "continuous", "prismatic")


@functools.lru_cache(maxsize=None)
def erd_robots_folder() -> Path:
    """example-robot-data's robots/ folder (6.x ships it under its cmeel prefix's share/)."""
    for dist in ("example-robot-data", "example-robot-data-loaders"):
        try:
            d = importlib.metadata.distribution(dist)
        except importlib.metadata.PackageNotFoundError:
            continue
        for f in d.files or []:
            text = str(f).replace("\\", "/")
            if text.endswith(".urdf") and "/example-robot-data/robots/" in text:
                path = Path(d.locate_file(f))
                while path.name != "robots" or path.parent.name != "example-robot-data":
                    path = path.parent
                return path
    for prefix in {sys.prefix, sys.base_prefix}:              # installed some other way
        for found in Path(prefix).glob("**/share/example-robot-data/robots"):
            return found
    pytest.fail("example-robot-data is not installed (a test dependency)")


def erd_file(relative: str) -> Path:
    matches = sorted(erd_robots_folder().glob(f"**/{relative}"))
    if not matches:
        pytest.fail(f"example-robot-data has no {relative}")
    return matches[0]


@functools.lru_cache(maxsize=None)
def erd_urdfs() -> tuple[Path, ...]:
    """Every URDF of example-robot-data that has at least one moving joint."""
    out = []
    for path in sorted(erd_robots_folder().glob("**/*.urdf")):
        root = ET.parse(path).getroot()
        if any(j.get("type") in MOVING for j in root.iter("joint")):
            out.append(path)
    return tuple(out)


# -- chains, from the XML alone ----------------------------------------------------
@dataclass
class Chain:
    path: Path
    tip: str
    joints: tuple[str, ...]              # the moving joints, root to tip
    xml: str                             # the file cut down to this chain (for Pinocchio)
    body_links: tuple[str, ...]          # links that move (below a moving joint), in the cut file
    coupled: tuple[str, str] | None      # two moving joints of the chain one joint drives (mimic)

    @property
    def id(self) -> str:
        return f"{self.path.stem}:{self.tip}"


class _Tree:
    def __init__(self, path: Path):
        self.root_el = ET.parse(path).getroot()
        self.joints = [el for el in self.root_el if el.tag == "joint"]
        self.links = [el.get("name") for el in self.root_el if el.tag == "link"]
        self.children: dict[str, list] = {name: [] for name in self.links}
        self.parent_joint = {}
        for j in self.joints:
            self.children[j.find("parent").get("link")].append(j)
            self.parent_joint[j.find("child").get("link")] = j
        self.root = next(name for name in self.links if name not in self.parent_joint)

    def subtree(self, joint) -> list:
        """The joint and every joint below it."""
        out, stack = [], [joint]
        while stack:
            j = stack.pop()
            out.append(j)
            stack += self.children[j.find("child").get("link")]
        return out

    def path_to(self, link: str) -> list:
        path = []
        while link != self.root:
            j = self.parent_joint[link]
            path.append(j)
            link = j.find("parent").get("link")
        return path[::-1]

    def driver(self, joint) -> str:
        """The joint that finally drives `joint` through <mimic> tags (itself if none)."""
        by_name = {j.get("name"): j for j in self.joints}
        for _ in range(len(self.joints) + 1):
            m = joint.find("mimic")
            if m is None:
                return joint.get("name")
            if m.get("joint") not in by_name:
                return m.get("joint")
            joint = by_name[m.get("joint")]
        raise AssertionError("mimic loop")

    def cut(self, path: list) -> tuple[str, tuple[str, ...]]:
        """The XML of the chain: the path, plus side branches without moving joints."""
        keep_joints = set(map(id, path))
        on_path = [self.root] + [j.find("child").get("link") for j in path]
        for link in on_path:
            for j in self.children[link]:
                if id(j) in keep_joints:
                    continue
                below = self.subtree(j)
                if not any(b.get("type") in MOVING for b in below):
                    keep_joints |= set(map(id, below))
        keep_links = {self.root} | {j.find("child").get("link") for j in self.joints
                                    if id(j) in keep_joints}
        robot = ET.Element("robot", self.root_el.attrib)
        for el in self.root_el:
            if el.tag == "link" and el.get("name") in keep_links:
                robot.append(_without_geometry(el))
            elif el.tag == "joint" and id(el) in keep_joints:
                robot.append(el)
        moving_links, stack = [], [(self.root, False)]
        while stack:
            link, below = stack.pop()
            if below:
                moving_links.append(link)
            for j in self.children[link]:
                if id(j) in keep_joints:
                    stack.append((j.find("child").get("link"), below or j.get("type") in MOVING))
        return ET.tostring(robot, encoding="unicode"), tuple(moving_links)


def _without_geometry(link):
    """A copy of a <link> with only its <inertial> (meshes are not needed and not shipped)."""
    out = ET.Element("link", link.attrib)
    for child in link:
        if child.tag == "inertial":
            out.append(child)
    return out


@functools.lru_cache(maxsize=None)
def serial_chains(path: Path) -> tuple[Chain, ...]:
    tree = _Tree(path)
    seen, chains = set(), []             # the moving joints of the chains found so far
    for leaf in tree.links:
        if tree.children[leaf]:
            continue
        chain = _chain(tree, path, leaf)
        if chain.joints and chain.joints not in seen:
            seen.add(chain.joints)
            chains.append(chain)
    return tuple(chains)


def chain_to(path: Path, tip: str) -> Chain:
    """The chain from the root to any link `tip`."""
    return _chain(_Tree(path), path, tip)


def _chain(tree: _Tree, path: Path, tip: str) -> Chain:
    joint_path = tree.path_to(tip)
    moving = tuple(j.get("name") for j in joint_path if j.get("type") in MOVING)
    drivers, coupled = {}, None
    for j in joint_path:
        if j.get("type") in MOVING:
            d = tree.driver(j)
            if d in drivers and coupled is None:
                coupled = (drivers[d], j.get("name"))
            drivers[d] = j.get("name")
    xml, body_links = tree.cut(joint_path)
    return Chain(path, tip, moving, xml, body_links, coupled)


# -- Pinocchio's numbers --------------------------------------------------------------
class PinChain:
    """Pinocchio's model of a serial chain (joint k of the chain is Pinocchio's joint k + 1)."""

    def __init__(self, model, names=None):
        self.model, self.data = model, model.createData()
        if names is not None:
            assert list(model.names)[1:] == list(names), "Pinocchio's joints are not the chain's"
        self.n = model.nv
        assert model.njoints == self.n + 1

    def q(self, q):
        out = np.empty(self.model.nq)
        for k, value in enumerate(q):
            j = self.model.joints[k + 1]
            if j.nq == 2:                                   # continuous: (cos, sin)
                out[j.idx_q:j.idx_q + 2] = math.cos(value), math.sin(value)
            else:
                out[j.idx_q] = value
        return out

    def rnea(self, q, qd, qdd):
        return pin.rnea(self.model, self.data, self.q(q), qd, qdd).copy()

    def mass_matrix(self, q):
        M = pin.crba(self.model, self.data, self.q(q))
        return np.triu(M) + np.triu(M, 1).T

    def gravity(self, q):
        return pin.computeGeneralizedGravity(self.model, self.data, self.q(q)).copy()

    def friction(self, qd):
        """The URDF's <dynamics damping friction>, which Pinocchio stores but its ABA ignores."""
        return self.model.damping * qd + self.model.friction * np.sign(qd)

    def forward_dynamics(self, q, qd, tau):
        return pin.aba(self.model, self.data, self.q(q), qd, tau - self.friction(qd)).copy()


def pin_chain(chain: Chain) -> PinChain:
    return PinChain(pin.buildModelFromXML(chain.xml), chain.joints)


def link_inertias(chain: Chain) -> dict:
    """name -> (mass, 3x3 inertia) of the chain's moving links, as the file writes them."""
    out = {}
    for el in ET.fromstring(chain.xml).iter("link"):
        name = el.get("name")
        inertial = el.find("inertial")
        if name not in chain.body_links or inertial is None:
            continue
        m = inertial.find("mass")
        i = inertial.find("inertia")
        get = (lambda k: float(i.get(k, 0))) if i is not None else (lambda k: 0.0)
        out[name] = (float(m.get("value", 0)) if m is not None else 0.0,
                     np.array([[get("ixx"), get("ixy"), get("ixz")],
                               [get("ixy"), get("iyy"), get("iyz")],
                               [get("ixz"), get("iyz"), get("izz")]]))
    return out
