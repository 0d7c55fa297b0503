"""URDF -> Robot: a fixed-base serial chain as an equivalent modified-DH robot.

A URDF joint sits anywhere (origin xyz + rpy in its parent link) and turns about
or slides along any axis; a robodyn joint moves about/along the z axis of its
own DH frame. The chain is therefore re-described, not copied:

1. The file is read as untrusted data (`robodyn.robot.urdf_xml`) and the chain
   picked out of the tree (`robodyn.robot.urdf_chain`: which links form each
   moving body, what is dropped, mimic joints, physical checks of the chain).
2. Every link's pose in the URDF root frame is computed at q = 0. The links of
   a body are merged (masses added, centre of mass averaged, inertias moved to
   the common COM by the parallel-axis theorem).
3. Each moving joint i gives an axis line (point p_i, direction u_i) in the root
   frame. Modified-DH (Craig) frames are built on these lines: z_i = u_i (so q_i
   keeps the URDF's sign), x_i along the common normal from axis i to axis i+1,
   origin o_i where that normal meets axis i. Special cases, as in Craig 3.4:
   intersecting axes (x_i = ±z_i × z_{i+1}), parallel axes (the normal through
   the point where x_{i-1} meets axis i, so d_i = 0) and coincident axes
   (x_i = x_{i-1}). The sign of x_i is chosen to keep θ_i within ±90°.
4. Frame 0 has z_0 = u_1 through the point of axis 1 nearest the root origin,
   and x_0 along the root's x axis (or y) projected onto the plane normal to
   z_0; it is the URDF root frame itself whenever joint 1 turns about the root's
   z axis. Gravity, (0, 0, -9.81) in the URDF root frame, is expressed in frame 0.
   The last frame n has d_n = 0 and θ_n = 0 (Craig's choice).
5. alpha, a, theta, d of row i are read off frame_{i-1}^-1 frame_i and checked
   to reproduce it; each body's mass, COM and inertia are expressed in its DH
   frame; the remaining fixed offset from frame n to the tip link is the `tool`.

Angles of the file within `angle_tolerance` (default 1e-12 rad) of a multiple
of π/2 are taken as that multiple: 1.570796326795 is π/2, but 1.57079632679
(π/2 - 4.9e-12) and 1.5708 are read as written, as Pinocchio and every other
URDF reader do; the difference 4.9e-12 rad is far below any machining, yet it
moves the dynamics by ~1e-11 relative. Computed results are cleaned only of
float noise (1e-15 rad, 1e-14 m). `angle_tolerance=0` turns snapping off.
Consecutive axes within 1e-9 rad of parallel are taken as parallel (centauro's
legs are 2e-13 rad off: exact DH would put their common normal 1e12 m away,
where double precision keeps no digits); beyond that, nearly parallel axes are
represented exactly, with a far common normal (a huge d); see `load_urdf`.
`<dynamics damping friction>` become the joint's viscous and Coulomb friction.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import sympy as sp

from .expr import is_valid_name
from .model import PRISMATIC, REVOLUTE, Joint, Link, Robot, Tool, joint_symbol
from .urdf_chain import Chain
from .urdf_xml import ANGLE_TOLERANCE, MAX_NAME, UrdfFile, excerpt, read_urdf, rpy_matrix

GRAVITY = 9.81                      # m/s², along -z of the URDF root frame (ROS, Pinocchio)
JOINT_KINDS = {"revolute": REVOLUTE, "continuous": REVOLUTE, "prismatic": PRISMATIC}

GEOM_TOL = 1e-9          # m and rad: parallel / intersecting / coincident axes
ANGLE_NOISE = 1e-15      # rad: computed angles this close to k π/2 are k π/2
LENGTH_NOISE = 1e-14     # m: computed lengths below this are 0
INERTIA_NOISE = 1e-14    # relative to the link's largest inertia entry
GRAVITY_NOISE = 1e-13    # m/s²: gravity components below this are 0
LENGTH_TIDY = 1e-15      # m: float noise of frame changes, rounded away (see _tidy)
INERTIA_TIDY = 1e-15     # relative to the link's largest inertia entry


# -- URDF -> DH -----------------------------------------------------------------
def load_urdf(path: str | Path, tip: str | None = None, *,
              angle_tolerance: float = ANGLE_TOLERANCE,
              triangle_inequality: bool = True) -> Robot:
    """A Robot (modified DH) equivalent to the serial chain of a URDF file.

    `tip` names the link the chain ends at; without it the file must be a
    serial chain (fixed-only side branches allowed). Branches that leave the
    chain through moving joints are dropped; only the chain's links and joints
    are checked for physics. `angle_tolerance` (rad): origin angles this close
    to a multiple of π/2 are read as that multiple; the default 1e-12 only
    absorbs π/2 written with 12 or more digits, and 0 turns it off. A file that
    writes π/2 as 1.5708 describes axes 4e-6 rad from parallel, whose exact
    common normal lies ~1e5 m away (huge d, as DH always does for nearly
    parallel axes): pass angle_tolerance=1e-5 to read it as meant.
    `triangle_inequality=False` accepts link inertias that break the triangle
    inequality (some published URDFs do); the Robot then carries
    `validate: {triangle_inequality: false}`. Mimic joints: see
    `robodyn.robot.urdf_chain`. The file is untrusted data: see
    `robodyn.robot.urdf_xml`. Errors are RobotFileError naming the file, the
    link or joint and the attribute.
    """
    path = Path(path)
    if not (isinstance(angle_tolerance, (int, float)) and 0 <= angle_tolerance < 0.1):
        raise ValueError(f"angle_tolerance={angle_tolerance!r}: expected a small angle in "
                         "radians, 0 <= angle_tolerance < 0.1")
    return urdf_robot(read_urdf(path, angle_tolerance), tip,
                      triangle_inequality=triangle_inequality,
                      clean_angles=angle_tolerance > 0)


def urdf_robot(urdf: UrdfFile, tip: str | None = None, *, triangle_inequality: bool = True,
               clean_angles: bool = True) -> Robot:
    """The Robot of one chain of a URDF file already read (`read_urdf`); see `load_urdf`.

    `clean_angles`: computed DH angles float noise (1e-15 rad) away from k π/2 are k π/2.
    """
    chain = Chain(urdf, tip, triangle_inequality=triangle_inequality)
    moving = chain.moving
    n = len(moving)
    clean = clean_angles

    # axis lines in the root frame at q = 0
    points = [chain.pose[j.child][:3, 3] for j in moving]
    axes = []
    for j in moving:
        u = chain.pose[j.child][:3, :3] @ (j.axis / np.linalg.norm(j.axis))
        axes.append(_clean_unit(u / np.linalg.norm(u)))
    frames = dh_frames(points, axes)

    # rows
    rows = []
    for i in range(n):
        rel = np.linalg.inv(frames[i]) @ frames[i + 1]
        alpha, a, theta, d = _dh_from_transform(rel)
        check = _modified_dh(alpha, a, theta, d)
        scale = max(1.0, float(np.abs(rel[:3, 3]).max()))
        if not (np.allclose(check[:3, :3], rel[:3, :3], atol=1e-9)
                and np.allclose(check[:3, 3], rel[:3, 3], atol=1e-9 * scale)):
            # only reachable with extreme geometry (nearly parallel axes far apart)
            urdf.fail(f"joint {excerpt(moving[i].name, MAX_NAME)}",
                      f"its DH row (common normal {scale:.3g} m long) cannot be computed in "
                      "double precision: the joint axes are too close to parallel")
        rows.append((alpha, a, theta, d))

    # bodies in their DH frames
    robot_joints = []
    names = _joint_names([j.name for j in moving])
    for i, (j, (alpha, a, theta, d)) in enumerate(zip(moving, rows)):
        F = frames[i + 1]
        mass, com_w, inertia_w = chain.body_inertia(chain.bodies[i + 1])
        R, o = F[:3, :3], F[:3, 3]
        com = R.T @ (com_w - o) if com_w is not None else np.zeros(3)
        inertia = R.T @ inertia_w @ R
        kind = JOINT_KINDS[j.type]
        if kind == REVOLUTE:
            consts = dict(theta=sp.S.Zero, offset=_angle(theta, clean), d=_length(d))
        else:
            consts = dict(theta=_angle(theta, clean), offset=_length(d), d=sp.S.Zero)
        link = Link(mass=_number(mass),
                    com=sp.ImmutableMatrix([_length(c) for c in com]),
                    inertia=_inertia_matrix(inertia))
        robot_joints.append(Joint(name=names[i], type=kind, alpha=_angle(alpha, clean),
                                  a=_length(a), link=link, viscous=_number(j.damping),
                                  coulomb=_number(j.friction), **consts))

    # tool: the tip link's frame in frame n
    T_tool = np.linalg.inv(frames[n]) @ chain.pose[chain.tip]
    tool = _tool(T_tool, clean)

    R0 = frames[0][:3, :3]
    gravity = sp.ImmutableMatrix([_number(_snap_zero(g, GRAVITY_NOISE))
                                  for g in R0.T @ np.array([0.0, 0.0, -GRAVITY])])
    symbols = {}
    for name in names:
        for suffix in ("", "_d", "_dd"):
            symbols[name + suffix] = joint_symbol(name + suffix)
    validate = {} if triangle_inequality else {"triangle_inequality": False}
    return Robot(name=urdf.name, convention="modified", gravity=gravity,
                 joints=tuple(robot_joints), tool=tool, values={}, source=urdf.file,
                 symbols=symbols, validate=validate)


def dh_frames(points, axes) -> list[np.ndarray]:
    """Modified-DH frames 0..n (4x4, root frame, q = 0) on the joint axis lines (point, unit direction)."""
    n = len(axes)
    z0 = axes[0]
    o0 = points[0] - (points[0] @ z0) * z0          # axis 1's point nearest the root origin
    x0 = _perpendicular(np.array([1.0, 0.0, 0.0]), z0)
    if x0 is None:
        x0 = _perpendicular(np.array([0.0, 1.0, 0.0]), z0)
    frames = [_frame(x0, z0, o0)]
    foot, x_prev = o0, x0                           # where x_{i-1} meets axis i
    for i in range(n):
        z = axes[i]
        if i == n - 1:
            o, x = foot, x_prev                     # d_n = 0, theta_n = 0
        else:
            zn, pn = axes[i + 1], points[i + 1]
            w = np.cross(z, zn)
            if np.linalg.norm(w) > GEOM_TOL:        # skew or intersecting axes
                # closest points from the cross product, which keeps its relative precision
                # for nearly parallel axes (1 - (z.zn)^2 does not)
                r = pn - points[i]
                ww = w @ w
                s = np.cross(r, zn) @ w / ww
                t = np.cross(r, z) @ w / ww
                o = points[i] + s * z
                gap = (pn + t * zn) - o
                # the normal's direction from the cross product (exactly normal to both axes
                # even when the gap is tiny), pointing towards axis i+1
                x = w / np.linalg.norm(w)
                x = x if gap @ x >= 0 else -x
            else:                                   # parallel: the normal through the foot
                o = foot
                r = pn - o
                gap = r - (r @ z) * z
                x = gap / np.linalg.norm(gap) if np.linalg.norm(gap) > GEOM_TOL else x_prev
            x = _clean_unit(x - (x @ z) * z)
            if x @ x_prev < -GEOM_TOL:              # keep theta_i within ±90°
                x = -x
            foot = o + ((pn - o) @ x) * x
        frames.append(_frame(x, z, o))
        x_prev = x
    return frames


# -- small geometry -------------------------------------------------------------
def _perpendicular(v: np.ndarray, z: np.ndarray) -> np.ndarray | None:
    w = v - (v @ z) * z
    norm = np.linalg.norm(w)
    return _clean_unit(w / norm) if norm > 1e-6 else None


def _clean_unit(v: np.ndarray) -> np.ndarray:
    v = np.where(np.abs(v) < 1e-15, 0.0, v)
    return v / np.linalg.norm(v)


def _frame(x, z, o) -> np.ndarray:
    F = np.eye(4)
    F[:3, 0], F[:3, 1], F[:3, 2], F[:3, 3] = x, np.cross(z, x), z, o
    return F


def _dh_from_transform(T: np.ndarray) -> tuple[float, float, float, float]:
    """(alpha, a, theta, d) of T = Rx(alpha) Tx(a) Rz(theta) Tz(d)."""
    R, p = T[:3, :3], T[:3, 3]
    alpha = math.atan2(-R[1, 2], R[2, 2])
    theta = math.atan2(-R[0, 1], R[0, 0])
    a = p[0]
    d = -math.sin(alpha) * p[1] + math.cos(alpha) * p[2]
    return alpha, a, theta, d


def _modified_dh(alpha, a, theta, d) -> np.ndarray:
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0.0, a],
                     [st * ca, ct * ca, -sa, -sa * d],
                     [st * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]])


def _tool(T: np.ndarray, clean: bool) -> Tool | None:
    R, p = T[:3, :3], T[:3, 3]
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) > 1e-9:
        roll = math.atan2(R[2, 1], R[2, 2])
        yaw = math.atan2(R[1, 0], R[0, 0])
    else:                                            # gimbal lock: put the turn in yaw
        roll = 0.0
        yaw = math.atan2(-R[0, 1], R[1, 1])
    if not np.allclose(rpy_matrix(roll, pitch, yaw, tol=0.0), R, atol=1e-9):
        raise RuntimeError("internal error: the tool's roll-pitch-yaw do not reproduce it")   # a bug
    xyz = [_length(v) for v in p]
    rpy = [_angle(v, clean) for v in (roll, pitch, yaw)]
    if all(v == 0 for v in xyz + rpy):
        return None
    return Tool(sp.ImmutableMatrix(xyz), sp.ImmutableMatrix(rpy))


# -- numbers for the Robot --------------------------------------------------------
def _tidy(x: float, atol: float = 0.0) -> float:
    """The shortest decimal within max(2 ulp, atol) of x (0.08915900000000001 -> 0.089159).

    Frame changes leave noise of the size of the numbers they went through
    (a COM of 0.0665 m moved by 0.333 m and back comes out 6e-17 m off): `atol`
    is that size.
    """
    if x == 0 or not math.isfinite(x):
        return x
    tol = max(2 * math.ulp(x), atol)
    for digits in range(1, 18):
        y = float(f"{x:.{digits}g}")
        if abs(y - x) <= tol:
            return y
    return x


def _number(x: float, atol: float = 0.0) -> sp.Expr:
    x = _tidy(float(x), atol)
    return sp.S.Zero if x == 0 else sp.Float(x)


def _snap_zero(x: float, tol: float) -> float:
    return 0.0 if abs(x) < tol else float(x)


def _length(x: float) -> sp.Expr:
    return _number(_snap_zero(x, LENGTH_NOISE), LENGTH_TIDY)


def _angle(x: float, clean: bool = True) -> sp.Expr:
    """An angle for the Robot: k π/2 exactly if it is float noise away from it (and `clean`)."""
    k = round(x / (math.pi / 2))
    if abs(x - k * math.pi / 2) < (ANGLE_NOISE if clean else 0.0) or x == k * math.pi / 2:
        k = k % 4 if k % 4 != 3 else -1              # 0, pi/2, pi, -pi/2
        return sp.pi * sp.Rational(k, 2)
    return _number(x)


def _inertia_matrix(I: np.ndarray) -> sp.ImmutableMatrix:
    scale = float(np.abs(I).max())
    out = [[None] * 3 for _ in range(3)]
    for r in range(3):
        for c in range(r, 3):
            v = (I[r, c] + I[c, r]) / 2
            out[r][c] = out[c][r] = _number(_snap_zero(v, INERTIA_NOISE * scale),
                                            INERTIA_TIDY * scale)
    return sp.ImmutableMatrix(out)


def _joint_names(raw: list[str]) -> list[str]:
    """URDF joint names as robodyn variable names: identifiers, unique, not reserved."""
    names: list[str] = []
    for k, name in enumerate(raw):
        cand = re.sub(r"[^A-Za-z0-9_]", "_", name)
        if not is_valid_name(cand):
            cand = f"q{k + 1}_{cand}".replace("__", "_").rstrip("_")
            if not is_valid_name(cand):
                cand = f"q{k + 1}"
        base, m = cand, 2
        while cand in names or any(cand == other + s or other == cand + s
                                   for other in names for s in ("_d", "_dd")):
            cand, m = f"{base}_{m}", m + 1
        names.append(cand)
    return names


__all__ = ["load_urdf", "urdf_robot", "read_urdf", "dh_frames", "rpy_matrix"]
