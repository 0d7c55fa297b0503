"""Numeric forward kinematics and geometric Jacobians, batched over states.

Written from the DH definitions: every joint is split as in `robot.frames`,

    {i-1} -> {i}  =  before_i * motion_i(q_i) * after_i,

with `before`, `after` evaluated once to float 4x4 matrices. The *joint frame*
J_i = 0_{i-1}T * before_i * motion_i(q_i) is the frame right after the motion:
its z axis z^i is joint i's axis and its origin o_i lies on that axis (for
modified DH J_i is frame i itself, for standard DH it is frame i-1 turned by q_i).
Frame i is J_i * after_i; the tool frame is 0_nT * n_toolT.

Arrays have the joint axis last: q of shape (n,) or (..., n). Vectors are in
base (frame 0) coordinates throughout.

Jacobian row order. The textbook writes the Cartesian variables orientation
first, χ = [α β γ px py pz], and the wrench F = [τx τy τz fx fy fz]; so
`order="book"` (the default everywhere in `robodyn.sim`) stacks the geometric
Jacobian as [ω; v]: rows 0-2 the angular velocity, rows 3-5 the linear velocity
of the tool point. `order="conventional"` gives [v; ω] (Siciliano, Pinocchio's
LOCAL_WORLD_ALIGNED frame Jacobian, Corke's `jacob0`). Column k is

    revolute:  ω part z^k,  v part z^k × (p − o_k)
    prismatic: ω part 0,    v part z^k

The link Jacobians of the book (item 3 of its method), A_i = ∂h_i/∂q and B_i
(columns ξ_k z^k, zero beyond i), are `link_jacobians` (the book's mass matrix
D = Σ m_i A_iᵀA_i + B_iᵀ I_i B_i is built from them; the simulator's plant is the
compiled model, robodyn.sim.integrate.plant_model).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..numeric.base import NumericError
from ..algorithms import kinematics as fk
from ..numeric.kinds import numeric_chain, parameter_table
from ..numeric.recursive import as_scalars
from ..robot.frames import split_transform, tool_transform
from ..robot.model import REVOLUTE

ORDERS = ("book", "conventional")


_NEXT = np.array([1, 2, 0])
_PREV = np.array([2, 0, 1])


def cross(a, b):
    """a × b over the last axis, broadcasting (a few times faster than np.cross on small arrays)."""
    return a.take(_NEXT, -1) * b.take(_PREV, -1) - a.take(_PREV, -1) * b.take(_NEXT, -1)


def check_order(order: str) -> str:
    if order not in ORDERS:
        raise ValueError(f"order must be 'book' ([angular; linear], the textbook's "
                         f"F = [τx τy τz fx fy fz]) or 'conventional' ([linear; angular]), "
                         f"got {order!r}")
    return order


@dataclass
class Pose:
    """Forward kinematics at one state or a batch (leading axes like q's)."""
    joint_frames: np.ndarray   # (..., n, 4, 4): J_i, the frame whose z is joint i's axis
    frames: np.ndarray         # (..., n + 1, 4, 4): 0_iT for i = 0..n (0_0T = I)
    tool: np.ndarray           # (..., 4, 4): 0_toolT
    com: np.ndarray            # (..., n, 3): h_i, centre of mass of link i

    @property
    def axes(self) -> np.ndarray:
        """z^i, the joint axes (..., n, 3)."""
        return self.joint_frames[..., :3, 2]

    @property
    def origins(self) -> np.ndarray:
        """o_i, a point on each joint axis (..., n, 3)."""
        return self.joint_frames[..., :3, 3]


class Kinematics:
    """Numeric kinematics of a robot: frames, tool, centres of mass, Jacobians.

    `values` override the robot file's `values` (as in `RecursiveNumeric`);
    every parameter the description uses needs a number.
    """

    def __init__(self, robot, values=None):
        table = parameter_table(robot, values)
        self.robot = robot
        self.values = {k.name: float(v) for k, v in table.items()}

        def arr(m) -> np.ndarray:
            m = sp.Matrix(m).xreplace(table)
            try:
                return np.array(m.tolist(), dtype=float)
            except TypeError:
                raise NumericError(f"{robot.source}: {m} is not a number") from None

        def num(e) -> float:
            return float(arr(sp.Matrix([e]))[0, 0])

        n = robot.n
        self.n = n
        self.names = [j.name for j in robot.joints]
        self.convention = robot.convention
        self.revolute = np.array([j.type == REVOLUTE for j in robot.joints], dtype=bool)
        self.before = np.zeros((n, 4, 4))
        self.after = np.zeros((n, 4, 4))
        self.mass = np.zeros(n)
        self.com_local = np.zeros((n, 3))          # Δh_i in frame i
        self.inertia_local = np.zeros((n, 3, 3))   # I_mi about the COM, frame i axes
        self.armature = np.zeros(n)
        self.viscous = np.zeros(n)
        self.coulomb = np.zeros(n)
        for i, joint in enumerate(robot.joints):
            before, after = split_transform(joint, robot.convention)
            self.before[i], self.after[i] = arr(before), arr(after)
            self.mass[i] = num(joint.link.mass)
            self.com_local[i] = arr(joint.link.com)[:, 0]
            inertia = arr(joint.link.inertia)
            self.inertia_local[i] = (inertia + inertia.T) / 2
            self.armature[i] = num(joint.armature)
            self.viscous[i] = num(joint.viscous)
            self.coulomb[i] = num(joint.coulomb)
        self.tool_T = arr(tool_transform(robot.tool))
        self.gravity_vector = arr(robot.gravity)[:, 0]
        # J_i = J_{i-1} X_i motion_i with X_i = after_{i-1} before_i (after_0 = I): one
        # product per joint; frame i = J_i after_i afterwards, for all joints at once
        self.X = self.before.copy()
        self.X[1:] = self.after[:-1] @ self.before[1:]
        self._after_identity = bool(np.allclose(self.after, np.eye(4), atol=0, rtol=0))
        # COM in the joint frame J_i (link i is rigid in J_i): after_i Δh_i
        self.com_joint = (np.einsum("nij,nj->ni", self.after[:, :3, :3], self.com_local)
                          + self.after[:, :3, 3])
        self.chain = numeric_chain(robot, values)
        self._lower = np.tril(np.ones((n, n), dtype=bool))          # k <= i
        self._strict = np.tril(np.ones((n, n), dtype=bool), -1)     # k < i

    # -- input -------------------------------------------------------------
    def _q(self, q) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.ndim == 0 or q.shape[-1] != self.n:
            raise NumericError(f"expected arrays with last axis {self.n} (one value per "
                               f"joint: {', '.join(self.names)}), got shape {q.shape}")
        return q

    # -- forward kinematics --------------------------------------------------
    def pose(self, q) -> Pose:
        """Every frame, the tool and the centres of mass at q (batched)."""
        q = self._q(q)
        batch = q.shape[:-1]
        n = self.n
        # the joint frames by the one forward-kinematics recursion (robodyn.algorithms)
        Jf = np.zeros(batch + (n, 4, 4))
        for i, (R, p) in enumerate(fk.joint_frames(self.chain, as_scalars(q))):
            for r in range(3):
                for c in range(3):
                    Jf[..., i, r, c] = R[r][c]
                Jf[..., i, r, 3] = p[r]
        Jf[..., 3, 3] = 1.0
        frames = np.empty(batch + (n + 1, 4, 4))
        frames[..., 0, :, :] = np.eye(4)
        frames[..., 1:, :, :] = Jf if self._after_identity else Jf @ self.after
        com = np.einsum("...nij,nj->...ni", Jf[..., :3, :3], self.com_joint) + Jf[..., :3, 3]
        return Pose(joint_frames=Jf, frames=frames, tool=frames[..., -1, :, :] @ self.tool_T,
                    com=com)

    def frames(self, q) -> np.ndarray:
        """0_iT for i = 0..n, shape (..., n + 1, 4, 4)."""
        return self.pose(q).frames

    def tool(self, q) -> np.ndarray:
        """0_toolT, shape (..., 4, 4)."""
        return self.pose(q).tool

    def com_positions(self, q) -> np.ndarray:
        """h_i, the centres of mass in the base frame, shape (..., n, 3)."""
        return self.pose(q).com

    def potential_energy(self, q) -> np.ndarray:
        """P = −Σ m_i gᵀ h_i (g the gravity acceleration; the book's sign, see its errata)."""
        com = self.com_positions(q)
        return -np.einsum("i,...ix,x->...", self.mass, com, self.gravity_vector)

    # -- Jacobians -----------------------------------------------------------
    def _columns(self, pose: Pose, points, mask):
        """Linear-velocity Jacobians of points (..., m, 3): (..., m, n, 3) with mask (m, n)."""
        z, o = pose.axes, pose.origins
        lever = points[..., :, None, :] - o[..., None, :, :]
        zz = z[..., None, :, :]
        cols = np.where(self.revolute[:, None], cross(zz, lever), zz)
        return cols * mask[..., None]

    def link_jacobians(self, q, pose: Pose | None = None):
        """The book's A_i = ∂h_i/∂q and B_i (..., n, 3, n): link i, Cartesian row, joint column."""
        pose = pose or self.pose(q)
        A = self._columns(pose, pose.com, self._lower)
        B = pose.axes[..., None, :, :] * (self.revolute[None, :] * self._lower)[..., None]
        return np.swapaxes(A, -1, -2), np.swapaxes(B, -1, -2)

    def jacobian(self, q, order: str = "book", pose: Pose | None = None) -> np.ndarray:
        """Geometric Jacobian of the tool frame in base coordinates, (..., 6, n).

        order="book": rows [ω; v] (the textbook's χ = [α β γ px py pz] order),
        order="conventional": rows [v; ω]. v is the velocity of the tool point.
        """
        check_order(order)
        pose = pose or self.pose(q)
        p = pose.tool[..., None, :3, 3]
        Jv = self._columns(pose, p, np.ones((1, self.n), dtype=bool))[..., 0, :, :]
        Jw = pose.axes * self.revolute[:, None]
        Jv, Jw = np.swapaxes(Jv, -1, -2), np.swapaxes(Jw, -1, -2)
        return np.concatenate((Jw, Jv) if order == "book" else (Jv, Jw), axis=-2)

    def velocities(self, q, qd, pose: Pose | None = None):
        """Angular velocity ω_i of every link and velocity of every joint origin o_i."""
        q = self._q(q)
        qd = np.asarray(qd, dtype=float)
        pose = pose or self.pose(q)
        z = pose.axes
        omega = np.cumsum(z * (self.revolute * qd)[..., None], axis=-2)
        vo = np.einsum("...ikx,...k->...ix",
                       self._columns(pose, pose.origins, self._strict), qd)
        return omega, vo

    def _bias(self, pose, omega, vo, qd, points, vpoints, mask):
        """Σ_k (d/dt column_k(point)) q̇_k for the linear-velocity Jacobian of points."""
        z, o = pose.axes, pose.origins
        zdot = cross(omega, z)                                      # ż_k = ω_k × z^k
        lever = points[..., :, None, :] - o[..., None, :, :]
        dlever = vpoints[..., :, None, :] - vo[..., None, :, :]
        zz, zd = z[..., None, :, :], zdot[..., None, :, :]
        rev = cross(zd, lever) + cross(zz, dlever)
        cols = np.where(self.revolute[:, None], rev, zd) * mask[..., None]
        return np.einsum("...ikx,...k->...ix", cols, qd)

    def jacobian_dot_qd(self, q, qd, order: str = "book") -> np.ndarray:
        """J̇(q, q̇) q̇ of the tool Jacobian, (..., 6): the tool's acceleration when q̈ = 0."""
        check_order(order)
        q = self._q(q)
        qd = np.asarray(qd, dtype=float)
        pose = self.pose(q)
        omega, vo = self.velocities(q, qd, pose)
        J = self.jacobian(q, "conventional", pose)
        p = pose.tool[..., None, :3, 3]
        vp = np.einsum("...xk,...k->...x", J[..., :3, :], qd)[..., None, :]
        lin = self._bias(pose, omega, vo, qd, p, vp, np.ones((1, self.n), dtype=bool))[..., 0, :]
        ang = np.einsum("...kx,...k->...x", cross(omega, pose.axes), self.revolute * qd)
        return np.concatenate((ang, lin) if order == "book" else (lin, ang), axis=-1)

    def __repr__(self):
        kinds = "".join("R" if r else "P" for r in self.revolute)
        return f"<Kinematics of {self.robot.name!r}: {self.n} joints ({kinds})>"


def rotation_log(R) -> np.ndarray:
    """The rotation vector θ u of a rotation matrix (..., 3, 3) -> (..., 3), |θ| < π."""
    R = np.asarray(R, dtype=float)
    w = np.stack((R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                  R[..., 1, 0] - R[..., 0, 1]), axis=-1) / 2
    s = np.linalg.norm(w, axis=-1)
    c = (np.trace(R, axis1=-2, axis2=-1) - 1) / 2
    theta = np.arctan2(s, c)
    scale = np.where(s > 1e-12, theta / np.where(s > 1e-12, s, 1.0), 1.0 + theta ** 2 / 6)
    return w * scale[..., None]


__all__ = ["Kinematics", "Pose", "cross", "rotation_log", "ORDERS", "check_order"]


def as_kinematics(robot_or_kinematics, values=None) -> "Kinematics":
    """A Kinematics from a Robot, a Kinematics, or anything carrying `.kinematics`."""
    if isinstance(robot_or_kinematics, Kinematics):
        return robot_or_kinematics
    kin = getattr(robot_or_kinematics, "kinematics", None)
    if isinstance(kin, Kinematics):
        return kin
    return Kinematics(robot_or_kinematics, values)
