"""The serial chain of a URDF tree: which joints, which rigid bodies, and their checks.

The chain runs from the root link to `tip` (or, without a tip, through the one
child that leads on to moving joints, as long as there is one). Its bodies are
the links between consecutive moving joints, with everything rigidly attached
to them merged in: links behind fixed joints on the path and side branches that
hold no moving joint (a sensor, a flange). Side branches that do hold moving
joints (the other fingers of a hand, the other legs) are dropped, and so is the
ground body (the root and what is fixed to it), which never moves.

Only what the imported model contains is checked for physics: the masses and
inertias of the chain's links, the axes and friction of its moving joints. A
dropped branch or the ground body may carry a placeholder inertia (many
published URDFs do) without consequence.

Mimic joints (`<mimic joint="j" multiplier="k" offset="c"/>`: q = k q_j + c)
couple two variables, which a robodyn model (one free variable per joint)
cannot express. A mimic joint on the chain is therefore accepted only when no
other joint of the chain is driven by the same joint (the joint it follows and
that joint's other followers are all off the chain): the chain then moves with
it exactly as with an ordinary joint, and its own position q is the variable.
Otherwise it is refused, naming the joint and its link.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from .parse import inertia_problem
from .urdf_xml import MAX_NAME, UrdfFile, UrdfJoint, excerpt

MOVING_TYPES = ("revolute", "continuous", "prismatic")
NOT_SERIAL = {
    "floating": "a floating joint (6 DOF) cannot be a DH joint; robodyn models fixed-base "
                "serial chains with revolute and prismatic joints",
    "planar": "a planar joint (3 DOF) cannot be a DH joint; robodyn models fixed-base "
              "serial chains with revolute and prismatic joints",
}


def _moves(j: UrdfJoint) -> bool:
    return j.type != "fixed"


def _q(name: str) -> str:
    return excerpt(name, MAX_NAME)


class Chain:
    """Root-to-tip path, rigid bodies between moving joints, poses at q = 0."""

    def __init__(self, urdf: UrdfFile, tip: str | None, triangle_inequality: bool = True):
        self.urdf = urdf
        links, joints, fail = urdf.links, urdf.joints, urdf.fail
        self.links = links
        self.children: dict[str, list[UrdfJoint]] = {name: [] for name in links}
        self.parent_joint: dict[str, UrdfJoint] = {}
        for j in joints:
            other = self.parent_joint.get(j.child)
            if other is not None:
                fail(f"link {_q(j.child)}", f"is the child of two joints ({_q(other.name)} and "
                     f"{_q(j.name)}): a closed chain, which URDF and robodyn cannot describe")
            self.parent_joint[j.child] = j
            self.children[j.parent].append(j)
        roots = [name for name in links if name not in self.parent_joint]
        if not roots:
            fail("", "no root link: every link is the child of a joint, so the joints form "
                 "a closed loop")
        if len(roots) > 1:
            shown = ", ".join(_q(r) for r in roots[:5]) + (", ..." if len(roots) > 5 else "")
            fail("", f"more than one root link ({shown}): the links are not one connected chain")
        self.root = roots[0]
        # poses at q = 0 and reachability (links on a loop of joints are never reached)
        self.pose = {self.root: np.eye(4)}
        order = [self.root]                     # every reached link, parents before children
        stack = [self.root]
        while stack:
            name = stack.pop()
            for j in self.children[name]:
                self.pose[j.child] = self.pose[name] @ j.T
                order.append(j.child)
                stack.append(j.child)
        lost = [name for name in links if name not in self.pose]
        if lost:
            j = self.parent_joint[lost[0]]
            fail(f"joint {_q(j.name)}", f"is part of a closed loop of joints (link {_q(lost[0])} "
                 "cannot be reached from the root): robodyn models serial chains")
        # whether a link has a moving joint anywhere below it (children before parents)
        self._moving_below: dict[str, bool] = {}
        for name in reversed(order):
            self._moving_below[name] = any(_moves(j) or self._moving_below[j.child]
                                           for j in self.children[name])
        self.path = self._path_to(tip) if tip is not None else self._serial_path()
        self.tip = self.path[-1].child if self.path else self.root
        for j in self.path:
            if j.type in NOT_SERIAL:
                fail(f"joint {_q(j.name)}", NOT_SERIAL[j.type])
        self.moving = [j for j in self.path if _moves(j)]
        if not self.moving:
            where = f" between the root {_q(self.root)} and {_q(self.tip)}" if tip else ""
            fail("", f"no moving joint{where}: nothing to model")
        self.bodies = self._bodies()
        self._check_mimic()
        self._check_physics(triangle_inequality)

    def moves(self, link: str) -> bool:
        """Whether any joint below `link` is not fixed."""
        return self._moving_below[link]

    def _path_to(self, tip: str) -> list[UrdfJoint]:
        if tip not in self.links:
            names = list(self.links)
            shown = ", ".join(_q(n) for n in names[:20]) + \
                (f", ... ({len(names)} links)" if len(names) > 20 else "")
            self.urdf.fail(f"tip link {_q(tip)}", f"not found in the file (links: {shown})")
        path = []
        link = tip
        while link != self.root:
            j = self.parent_joint[link]
            path.append(j)
            link = j.parent
        return path[::-1]

    def _serial_path(self) -> list[UrdfJoint]:
        path, link = [], self.root
        while True:
            kids = self.children[link]
            moving = [j for j in kids if _moves(j) or self.moves(j.child)]
            if len(moving) > 1:
                shown = moving[:6]
                names = ", ".join(_q(j.name) for j in shown) + (", ..." if len(moving) > 6 else "")
                self.urdf.fail(f"link {_q(link)}", f"has {len(moving)} child joints that lead to "
                               f"moving joints ({names}): a tree, not a serial chain; give the "
                               "link the chain ends at (load_urdf(path, tip=LINK), "
                               "robodyn import-urdf --tip LINK) to keep one branch")
            if moving:
                nxt = moving[0]
            elif len(kids) == 1:              # a unique fixed continuation: the tool side
                nxt = kids[0]
            else:
                return path
            path.append(nxt)
            link = nxt.child

    def _bodies(self) -> list[list[str]]:
        """The links of each moving body (index 0 is the ground), fixed-only branches merged."""
        on_path = {id(j) for j in self.path}
        groups: list[list[str]] = [[self.root]]
        for j in self.path:
            if _moves(j):
                groups.append([j.child])
            else:
                groups[-1].append(j.child)
        for group in groups:
            k = 0
            while k < len(group):                 # the group grows while it is walked
                for j in self.children[group[k]]:
                    if id(j) in on_path:
                        continue
                    if not _moves(j) and not self.moves(j.child):
                        group.append(j.child)     # rigidly attached: part of this body
                    # else: a branch with moving joints off the chosen path, dropped
                k += 1
        return groups

    # -- checks of what is imported ------------------------------------------------
    def _check_mimic(self) -> None:
        by_name = {j.name: j for j in self.urdf.joints}

        def driver(j: UrdfJoint) -> str:
            """The joint that finally drives `j` (mimic of a mimic ...), `j` itself if none."""
            seen = set()
            while j.mimic is not None:
                if j.name in seen:
                    self.urdf.fail(f"joint {_q(j.name)}: <mimic>", "mimic joints that follow "
                                   "each other in a loop")
                seen.add(j.name)
                leader = by_name.get(j.mimic.joint)
                if leader is None:            # not in the file, so not on the chain either
                    return j.mimic.joint
                j = leader
            return j.name

        drivers: dict[str, UrdfJoint] = {}
        for j in self.moving:
            d = driver(j)
            other = drivers.get(d)
            if other is not None:
                follower = j if j.mimic is not None else other
                m = follower.mimic
                self.urdf.fail(
                    f"joint {_q(follower.name)} (link {_q(follower.child)})",
                    f"is a mimic joint (q = {m.multiplier:g} * q({_q(m.joint)}) + {m.offset:g}) "
                    f"coupled to joint {_q((other if follower is j else j).name)} of the same "
                    "chain; a robodyn model has one free variable per joint and cannot express "
                    f"the coupling: choose a tip that leaves out link {_q(follower.child)}")
            drivers[d] = j

    def _check_physics(self, triangle_inequality: bool) -> None:
        fail = self.urdf.fail
        for j in self.moving:
            entry = f"joint {_q(j.name)}"
            if float(np.linalg.norm(j.axis)) < 1e-12:
                fail(f"{entry}: <axis xyz>", "the joint axis is the zero vector")
            for what in ("damping", "friction"):
                v = getattr(j, what)
                if v < 0:
                    fail(f"{entry}: <dynamics {what}>", f"negative {what} {v:g}")
        for group in self.bodies[1:]:
            for name in group:
                inertial = self.links[name]
                if inertial is None:
                    continue
                entry = f"link {_q(name)}"
                if inertial.mass < 0:
                    fail(f"{entry}: <mass value>", f"negative mass {inertial.mass:g}")
                # a massless link carrying only rotational inertia (a lumped rotor) need not
                # satisfy the triangle inequality (as in robot files)
                triangle = triangle_inequality and inertial.mass > 0
                problem = inertia_problem(sp.Matrix(inertial.inertia.tolist()), triangle=triangle)
                if problem:
                    hint = ("; identified parameters? accept them with load_urdf(..., "
                            "triangle_inequality=False) or import-urdf --no-triangle-inequality"
                            if "triangle" in problem else "")
                    fail(f"{entry}: <inertia>", problem + hint)

    # -- mass properties -------------------------------------------------------------
    def body_inertia(self, group: list[str]):
        """(mass, COM, inertia about the COM) of a body, in root-frame coordinates at q = 0."""
        parts = []
        for name in group:
            inertial = self.links[name]
            if inertial is None:
                continue
            T = self.pose[name] @ inertial.T
            R = T[:3, :3]
            parts.append((inertial.mass, T[:3, 3], R @ inertial.inertia @ R.T))
        mass = float(sum(p[0] for p in parts))
        com = sum(m * c for m, c, _ in parts) / mass if mass > 0 else None
        inertia = np.zeros((3, 3))
        for m, c, I in parts:
            r = c - com if com is not None else np.zeros(3)
            inertia += I + m * (r @ r * np.eye(3) - np.outer(r, r))
        return mass, com, (inertia + inertia.T) / 2
