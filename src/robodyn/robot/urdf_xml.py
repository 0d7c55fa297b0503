"""Reading a URDF file as untrusted data: bounded XML, strict numbers, nothing evaluated.

The XML goes through expat with every DOCTYPE refused, so no entity is ever
declared (no "billion laughs", no external entity, no file or URL fetched);
the file size, the number of elements and their depth are bounded; every
number robodyn reads (origin, axis, mass, inertia, dynamics, limit, mimic) must
be a plain decimal (`-1.5e-3`; no `nan`, `inf`, `1_0`, `${pi/2}`) of at most
64 characters whose value is finite and, but for joint limits, at most 1e9 in
magnitude (so that no product in the conversion overflows). Each problem is a RobotFileError naming
the file, the element (`link 'x'`, `joint 'y'`) and the attribute.

Only syntax is checked here. Whether a link's inertia is physical or a joint's
axis is a direction matters only for the links and joints of the chain that is
imported, and is checked there (`robodyn.robot.urdf`).
"""
from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from xml.parsers import expat

import numpy as np

from .parse import RobotFileError

MAX_BYTES = 16 * 2**20         # the largest URDF of example-robot-data has 0.2 MB
MAX_ELEMENTS = 50_000          # ... and 2 700 elements
MAX_DEPTH = 64                 # URDF needs 4 levels
MAX_NAME = 256                 # characters of a link, joint or robot name
MAX_NUMBER = 64                # characters of one number
EXCERPT = 40                   # characters of a bad value quoted in a message
MAX_MAGNITUDE = 1e9            # m, kg, kg m², rad, N m s: beyond any robot (limits: finite only)

ANGLE_TOLERANCE = 1e-12        # rad: origin angles this close to k π/2 are k π/2 (see load_urdf)

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)


def excerpt(text: str, limit: int = EXCERPT) -> str:
    """`text` quoted, cut to `limit` characters: messages never repeat a huge value."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} characters)"


# -- what the file says ---------------------------------------------------------
@dataclass
class Inertial:
    mass: float
    T: np.ndarray            # 4x4: the inertial frame in the link frame
    inertia: np.ndarray      # 3x3 about the COM, inertial-frame axes


@dataclass
class Mimic:
    joint: str               # the joint followed: q = multiplier * q_joint + offset
    multiplier: float
    offset: float


@dataclass
class UrdfJoint:
    name: str
    type: str
    parent: str
    child: str
    T: np.ndarray            # 4x4 origin: the child link frame in the parent link frame (q = 0)
    axis: np.ndarray         # as written (not normalised), in the child link frame
    damping: float
    friction: float
    mimic: Mimic | None


@dataclass
class UrdfFile:
    file: str
    name: str
    links: dict[str, Inertial | None]
    joints: list[UrdfJoint]

    def fail(self, entry: str, problem: str):
        raise RobotFileError(self.file, entry, problem)


# -- XML ------------------------------------------------------------------------
def parse_xml(path: Path) -> ET.Element:
    """The root element of a URDF file, through expat with DOCTYPEs refused and sizes bounded."""
    file = str(path)

    def fail(entry, problem):
        raise RobotFileError(file, entry, problem)

    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except FileNotFoundError:
        fail("", "no such file")
    except OSError as exc:
        fail("", f"cannot read: {exc.strerror or exc}")
    if len(data) > MAX_BYTES:
        fail("", f"larger than {MAX_BYTES // 2**20} MB: not a URDF robot robodyn reads")

    parser = expat.ParserCreate()
    builder = ET.TreeBuilder()
    state = {"elements": 0, "depth": 0}

    def where():
        return f"line {parser.CurrentLineNumber}"

    def refuse_doctype(*_):
        fail(where(), "a <!DOCTYPE> (with its entity declarations) is not accepted in a URDF "
             "file: robodyn reads plain XML only")

    def refuse_entity(*_):
        fail(where(), "entity declarations and external entities are not accepted")

    def start(tag, attrs):
        state["elements"] += 1
        state["depth"] += 1
        if state["elements"] > MAX_ELEMENTS:
            fail(where(), f"more than {MAX_ELEMENTS} XML elements")
        if state["depth"] > MAX_DEPTH:
            fail(where(), f"XML elements nested more than {MAX_DEPTH} deep")
        builder.start(tag, attrs)

    def end(tag):
        state["depth"] -= 1
        builder.end(tag)

    parser.StartDoctypeDeclHandler = refuse_doctype
    parser.EntityDeclHandler = refuse_entity
    parser.ExternalEntityRefHandler = refuse_entity
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.StartElementHandler = start
    parser.EndElementHandler = end                  # text, comments, instructions: ignored
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        fail(f"line {exc.lineno}, column {exc.offset + 1}",
             f"malformed XML: {expat.ErrorString(exc.code)}")
    return builder.close()


# -- numbers and names ------------------------------------------------------------
class _Reader:
    def __init__(self, path: Path, angle_tolerance: float):
        self.file = str(path)
        self.angle_tolerance = angle_tolerance

    def fail(self, entry: str, problem: str):
        raise RobotFileError(self.file, entry, problem)

    def number_text(self, entry: str, text: str, bound: float = MAX_MAGNITUDE) -> float:
        if len(text) > MAX_NUMBER or not _NUMBER.fullmatch(text):
            self.fail(entry, f"expected a decimal number, got {excerpt(text)}")
        value = float(text)
        if not math.isfinite(value):
            self.fail(entry, f"{excerpt(text)} is out of the range of double precision")
        if abs(value) > bound:
            self.fail(entry, f"{excerpt(text)} is larger than {bound:g} in magnitude: not a "
                      "robot's size (SI units)")
        return value

    def floats(self, entry: str, text: str | None, n: int, default: tuple) -> np.ndarray:
        if text is None:
            return np.array(default, dtype=float)
        parts = text.split()
        if len(parts) != n:
            self.fail(entry, f"expected {n} numbers, got {excerpt(text)}")
        return np.array([self.number_text(entry, p) for p in parts])

    def number(self, entry: str, text: str | None, default: float,
               bound: float = MAX_MAGNITUDE) -> float:
        return default if text is None else self.number_text(entry, text.strip(), bound)

    def name(self, entry: str, el) -> str:
        name = el.get("name")
        if not name:
            self.fail(entry, "missing attribute 'name'")
        if len(name) > MAX_NAME:
            self.fail(entry, f"name {excerpt(name)} is longer than {MAX_NAME} characters")
        return name

    def origin(self, entry: str, element) -> np.ndarray:
        o = element.find("origin")
        if o is None:
            return np.eye(4)
        xyz = self.floats(f"{entry}: <origin xyz>", o.get("xyz"), 3, (0, 0, 0))
        rpy = self.floats(f"{entry}: <origin rpy>", o.get("rpy"), 3, (0, 0, 0))
        T = np.eye(4)
        T[:3, :3] = rpy_matrix(*rpy, tol=self.angle_tolerance)
        T[:3, 3] = xyz
        return T

    def attr(self, entry: str, el, tag: str, key: str, default: float,
             bound: float = MAX_MAGNITUDE) -> float:
        sub = el.find(tag) if el is not None else None
        return self.number(f"{entry}: <{tag} {key}>", sub.get(key) if sub is not None else None,
                           default, bound)

    # -- elements ---------------------------------------------------------------
    def inertial(self, entry: str, link) -> Inertial | None:
        el = link.find("inertial")
        if el is None:
            return None
        mass = self.attr(entry, el, "mass", "value", 0.0)
        e = {k: self.attr(entry, el, "inertia", k, 0.0)
             for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
        inertia = np.array([[e["ixx"], e["ixy"], e["ixz"]],
                            [e["ixy"], e["iyy"], e["iyz"]],
                            [e["ixz"], e["iyz"], e["izz"]]])
        return Inertial(mass=mass, T=self.origin(entry, el), inertia=inertia)

    def joint(self, el, k: int, links) -> UrdfJoint:
        name = self.name(f"<joint> number {k + 1}", el)
        entry = f"joint {excerpt(name, MAX_NAME)}"
        jtype = el.get("type")
        if jtype is None:
            self.fail(entry, "missing attribute 'type'")
        if jtype not in JOINT_TYPES:
            self.fail(entry, f"unknown joint type {excerpt(jtype)} "
                      f"(URDF has {', '.join(sorted(JOINT_TYPES))})")
        ends = {}
        for tag in ("parent", "child"):
            e = el.find(tag)
            if e is None or not e.get("link"):
                self.fail(entry, f"missing <{tag} link=...>")
            if e.get("link") not in links:
                self.fail(entry, f"{tag} link {excerpt(e.get('link'))} is not defined in the file")
            ends[tag] = e.get("link")
        axis_el = el.find("axis")
        axis = self.floats(f"{entry}: <axis xyz>", axis_el.get("xyz") if axis_el is not None
                           else None, 3, (1, 0, 0))
        for key in ("lower", "upper", "effort", "velocity"):   # read for syntax only
            self.attr(entry, el, "limit", key, 0.0, bound=math.inf)
        mimic = None
        m = el.find("mimic")
        if m is not None:
            leader = m.get("joint")
            if not leader:
                self.fail(f"{entry}: <mimic>", "missing attribute 'joint'")
            mimic = Mimic(leader, self.attr(entry, el, "mimic", "multiplier", 1.0),
                          self.attr(entry, el, "mimic", "offset", 0.0))
        return UrdfJoint(name=name, type=jtype, parent=ends["parent"], child=ends["child"],
                         T=self.origin(entry, el), axis=axis,
                         damping=self.attr(entry, el, "dynamics", "damping", 0.0),
                         friction=self.attr(entry, el, "dynamics", "friction", 0.0),
                         mimic=mimic)


def read_urdf(path: str | Path, angle_tolerance: float = ANGLE_TOLERANCE) -> UrdfFile:
    """The links and joints of a URDF file (syntax checked, physics not yet)."""
    path = Path(path)
    root = parse_xml(path)
    reader = _Reader(path, angle_tolerance)
    if root.tag != "robot":
        reader.fail("", f"not a URDF file: the top element is <{root.tag[:EXCERPT]}>, "
                    "expected <robot>")
    name = root.get("name") or path.stem
    if len(name) > MAX_NAME:
        reader.fail("<robot name>", f"{excerpt(name)} is longer than {MAX_NAME} characters")
    # free text that reaches messages and files: one line, no control characters
    name = " ".join("".join(c if c.isprintable() else " " for c in name).split()) or path.stem
    links: dict[str, Inertial | None] = {}
    for k, el in enumerate(root.findall("link")):
        link = reader.name(f"<link> number {k + 1}", el)
        if link in links:
            reader.fail(f"link {excerpt(link, MAX_NAME)}", "defined twice")
        links[link] = reader.inertial(f"link {excerpt(link, MAX_NAME)}", el)
    joints: list[UrdfJoint] = []
    seen = set()
    for k, el in enumerate(root.findall("joint")):
        j = reader.joint(el, k, links)
        if j.name in seen:
            reader.fail(f"joint {excerpt(j.name, MAX_NAME)}", "defined twice")
        seen.add(j.name)
        joints.append(j)
    return UrdfFile(file=str(path), name=name, links=links, joints=joints)


# -- angles -------------------------------------------------------------------------
def snap_angle(a: float, tol: float) -> float:
    """k π/2 if `a` is within `tol` of it, else `a` (tol = 0: `a` unchanged)."""
    k = round(a / (math.pi / 2))
    return k * (math.pi / 2) if abs(a - k * math.pi / 2) < tol else a


def cos_sin(a: float, tol: float) -> tuple[float, float]:
    """cos and sin, exact at multiples of π/2: the double nearest k π/2 (after snapping) is k π/2."""
    a = snap_angle(a, tol)
    k = round(a / (math.pi / 2))
    if a == k * (math.pi / 2):
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[k % 4]
    return math.cos(a), math.sin(a)


def rpy_matrix(roll: float, pitch: float, yaw: float, tol: float = ANGLE_TOLERANCE) -> np.ndarray:
    """URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll); angles within `tol` of k π/2 taken as k π/2."""
    cr, sr = cos_sin(roll, tol)
    cp, sp_ = cos_sin(pitch, tol)
    cy, sy = cos_sin(yaw, tol)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp_], [0, 1, 0], [-sp_, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx
