"""Cartesian (operational-space) dynamics: the textbook's D_x χ̈ + C_x + G_x = F.

The book (its chapter's last section, "Cartesian variables") writes the dynamics
of the tool in the Cartesian variables χ = [α β γ px py pz] (orientation
first) with the tool wrench F = [τx τy τz fx fy fz], and maps the wrench to the
joints with

    τ = Jᵀ(q) F.

Here J is the *geometric* Jacobian of the tool frame in base coordinates
(`Kinematics.jacobian`): its angular rows give the angular velocity ω of the
tool, so the orientation part of χ̇ is ω (the rates of small rotations about
the base axes, not the rates of any Euler angles), F's moment [τx τy τz] is
about the base axes and its force [fx fy fz] acts at the tool point. With that
J the mapping τ = Jᵀ F is exact: F's power Fᵀ [ω; v] equals τᵀ q̇ (virtual
work). `order="book"` (default) is [moment; force], `order="conventional"` the
[force; moment] order of most software (J rows [v; ω]).

The Cartesian terms are those of Khatib's operational-space formulation
(O. Khatib, "A unified approach for motion and force control of robot
manipulators: the operational space formulation", IEEE J. Robotics and
Automation, 1987). From D q̈ + C + G = τ = Jᵀ F and χ̈ = J q̈ + J̇ q̇:

    Λ(q)    = (J D⁻¹ Jᵀ)⁻¹                  Cartesian mass matrix      (book: D_x)
    J̄(q)    = D⁻¹ Jᵀ Λ                      dynamically consistent inverse of J
    μ(q, q̇) = J̄ᵀ C(q, q̇) − Λ J̇ q̇           Cartesian Coriolis/centrifugal (book: C_x)
    p(q)    = J̄ᵀ G(q)                      Cartesian gravity            (book: G_x)

so that F = Λ χ̈ + μ + p. Joint friction b(q̇) is not part of these terms (it
is a joint-space effect; add J̄ᵀ b if wanted). Λ exists when J D⁻¹ Jᵀ is
invertible, i.e. when J has full row rank: at a non-singular configuration of a
six-joint arm, or with `rows` picking a task the arm can realise (for the
planar RR arm, rows=["px", "py"]). Redundant arms (n > 6) are fine.
"""
from __future__ import annotations

import numpy as np

from ..numeric.base import NumericError
from .kinematics import Kinematics, check_order, as_kinematics

BOOK_ROWS = ("alpha", "beta", "gamma", "px", "py", "pz")        # χ, orientation first
CONVENTIONAL_ROWS = ("px", "py", "pz", "alpha", "beta", "gamma")
ROW_ALIASES = {"wx": "alpha", "wy": "beta", "wz": "gamma", "tx": "alpha", "ty": "beta",
               "tz": "gamma", "x": "px", "y": "py", "z": "pz", "fx": "px", "fy": "py",
               "fz": "pz"}


def reorder_wrench(F, order_from: str, order_to: str) -> np.ndarray:
    """A wrench (or a twist) (..., 6) from one row order to the other (swaps the halves)."""
    check_order(order_from)
    check_order(order_to)
    F = np.asarray(F, dtype=float)
    if order_from == order_to:
        return F
    return np.concatenate((F[..., 3:], F[..., :3]), axis=-1)


def joint_torques(robot_or_kinematics, q, force, order: str = "book", values=None) -> np.ndarray:
    """τ = Jᵀ(q) F: the joint torques that balance a tool wrench F (batched).

    F = [τx τy τz fx fy fz] (order="book") or [fx fy fz τx τy τz]
    (order="conventional"): moment about the base axes, force at the tool
    point, both in base coordinates. By virtual work (Fᵀ δχ = τᵀ δq) τ is the
    generalised force of a wrench F applied to the tool, and equally the torque
    the motors must add (on top of G) for the tool to press on its surroundings
    with F.
    """
    kin = as_kinematics(robot_or_kinematics, values)
    F = np.asarray(force, dtype=float)
    if F.ndim == 0 or F.shape[-1] != 6:
        names = "τx τy τz fx fy fz" if order == "book" else "fx fy fz τx τy τz"
        raise NumericError(f"a wrench has 6 components ({names}), got shape {F.shape}")
    J = kin.jacobian(q, order)
    return np.einsum("...xk,...x->...k", J, F)


class CartesianDynamics:
    """Λ, μ, p of the tool frame (Khatib) for a numeric model; see the module docstring.

    numeric: any NumericDynamics (D, C, G); kinematics: a Kinematics of the same
    robot (default: built from `numeric.robot` with `numeric.values`).
    rows: the task rows kept, as names of χ ("alpha", "beta", "gamma", "px",
    "py", "pz"; aliases wx/tx.., x/fx..) or indices in the chosen order; default all 6.
    """

    def __init__(self, numeric, kinematics: Kinematics | None = None, order: str = "book",
                 rows=None, singular_tol: float = 1e-10):
        self.numeric = numeric
        if kinematics is None:
            kinematics = getattr(numeric, "kinematics", None)
        if kinematics is None:
            robot = getattr(numeric, "robot", None) or numeric.model.robot
            kinematics = Kinematics(robot, getattr(numeric, "values", None))
        self.kinematics = kinematics
        self.order = check_order(order)
        names = BOOK_ROWS if order == "book" else CONVENTIONAL_ROWS
        if rows is None:
            idx = list(range(6))
        else:
            idx = []
            for r in rows:
                if isinstance(r, str):
                    key = ROW_ALIASES.get(r, r)
                    if key not in names:
                        raise ValueError(f"unknown task row {r!r} (use {', '.join(BOOK_ROWS)})")
                    idx.append(names.index(key))
                else:
                    idx.append(int(r))
        self.rows = np.array(idx, dtype=int)
        self.row_names = [names[i] for i in self.rows]
        self.singular_tol = singular_tol

    # -- pieces --------------------------------------------------------------
    def jacobian(self, q) -> np.ndarray:
        return self.kinematics.jacobian(q, self.order)[..., self.rows, :]

    def jacobian_dot_qd(self, q, qd) -> np.ndarray:
        return self.kinematics.jacobian_dot_qd(q, qd, self.order)[..., self.rows]

    def _lambda_inverse(self, q):
        D = self.numeric.mass_matrix(q)
        J = self.jacobian(q)
        DinvJt = np.linalg.solve(D, np.swapaxes(J, -1, -2))
        return J @ DinvJt, DinvJt

    def _invert(self, M):
        eig = np.linalg.eigvalsh(M)
        if np.any(eig[..., 0] <= self.singular_tol * np.maximum(eig[..., -1], 1e-300)):
            raise NumericError(
                "J D⁻¹ Jᵀ is singular here: the tool cannot move along every task row "
                f"({', '.join(self.row_names)}) at this configuration; choose fewer rows "
                "(rows=...) or a non-singular configuration")
        Lam = np.linalg.inv(M)
        return (Lam + np.swapaxes(Lam, -1, -2)) / 2

    # -- the operational-space terms ------------------------------------------
    def mass_matrix(self, q) -> np.ndarray:
        """Λ = (J D⁻¹ Jᵀ)⁻¹, the Cartesian mass matrix (book: D_x)."""
        M, _ = self._lambda_inverse(q)
        return self._invert(M)

    def consistent_inverse(self, q) -> np.ndarray:
        """J̄ = D⁻¹ Jᵀ Λ (n × m), the dynamically consistent generalised inverse of J."""
        M, DinvJt = self._lambda_inverse(q)
        return DinvJt @ self._invert(M)

    def coriolis(self, q, qd) -> np.ndarray:
        """μ = J̄ᵀ C − Λ J̇ q̇ (book: C_x)."""
        M, DinvJt = self._lambda_inverse(q)
        Lam = self._invert(M)
        Jbar_t = np.swapaxes(DinvJt @ Lam, -1, -2)
        C = self.numeric.coriolis(q, qd)
        return (np.einsum("...ij,...j->...i", Jbar_t, C)
                - np.einsum("...ij,...j->...i", Lam, self.jacobian_dot_qd(q, qd)))

    def gravity(self, q) -> np.ndarray:
        """p = J̄ᵀ G (book: G_x)."""
        Jbar = self.consistent_inverse(q)
        return np.einsum("...ji,...j->...i", Jbar, self.numeric.gravity(q))

    def wrench(self, q, qd, xdd) -> np.ndarray:
        """F = Λ χ̈ + μ + p: the tool wrench that produces the Cartesian acceleration χ̈."""
        Lam = self.mass_matrix(q)
        return (np.einsum("...ij,...j->...i", Lam, np.asarray(xdd, dtype=float))
                + self.coriolis(q, qd) + self.gravity(q))

    def joint_torques(self, q, force) -> np.ndarray:
        """τ = Jᵀ F for a wrench over the selected rows."""
        return np.einsum("...xk,...x->...k", self.jacobian(q), np.asarray(force, dtype=float))

    def __repr__(self):
        return (f"<CartesianDynamics of {self.kinematics.robot.name!r}: rows "
                f"{', '.join(self.row_names)} ({self.order} order)>")


def wrench_report(robot, q, force, order: str = "book", values=None) -> dict:
    """τ = Jᵀ F at q for a tool wrench F, with the Jacobian and the tool pose (JSON-ready).

    `robodyn eval --force` and `robodyn wrench` print this: keys "force", "order", "tau",
    "jacobian" (6 x n, rows in `order`), "tool" (4 x 4 pose of the tool frame).
    """
    kin = Kinematics(robot, values)
    J = kin.jacobian(q, order)
    F = np.asarray(force, dtype=float)
    return {"q": np.asarray(q, dtype=float).tolist(), "force": F.tolist(), "order": order,
            "tau": (J.T @ F).tolist(), "jacobian": J.tolist(), "tool": kin.tool(q).tolist()}


__all__ = ["CartesianDynamics", "wrench_report", "joint_torques", "reorder_wrench", "BOOK_ROWS",
           "CONVENTIONAL_ROWS"]
