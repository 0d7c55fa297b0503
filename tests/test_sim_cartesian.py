"""Cartesian dynamics (robodyn.sim.cartesian): τ = Jᵀ F, Λ, μ, p.

References, each computed independently of the module under test:
- virtual work: for a small joint displacement δq, the tool displacement δχ
  = [δθ; δp] is taken from finite differences of the forward kinematics (δθ
  the rotation vector of R(q+δq) R(q)ᵀ), and Fᵀ δχ must equal τᵀ δq;
- Λ from its definition (J D⁻¹ Jᵀ)⁻¹ with D from RecursiveNumeric (RNEA/CRBA) and
  J from finite differences, and the kinetic-energy identity ½ χ̇ᵀ Λ χ̇ = ½ q̇ᵀ D q̇;
- F = Λ χ̈ + μ + p must map back, through τ = Jᵀ F, to the joint-space
  inverse dynamics τ = D q̈ + C + G (RecursiveNumeric);
- the RR arm's Λ = J⁻ᵀ D J⁻¹ with the book's closed-form D (example 1.5.1).
"""
from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.numeric import NumericError, RecursiveNumeric
from robodyn.sim.cartesian import CartesianDynamics, joint_torques, reorder_wrench
from robodyn.sim.kinematics import Kinematics, rotation_log

from robots_random import random_robot_dict, random_states

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
RR = ROOT / "examples" / "rr_planar.yaml"


def frictionless(robot_dict):
    for j in robot_dict["joints"]:
        j.pop("friction", None)
    return robot_dict


def random_arm(seed, types="RRRRRR", convention="standard"):
    d = frictionless(random_robot_dict(seed, convention=convention, types=types))
    d["tool"] = {"xyz": [0.05, -0.02, 0.1], "rpy": [0.3, -0.2, 0.5]}
    return robodyn.from_dict(d)


def nonsingular_states(kin, seed, count, min_sigma=0.05):
    """Random configurations whose Jacobian is well away from singularities."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        q = rng.uniform(-np.pi, np.pi, kin.n)
        if np.linalg.svd(kin.jacobian(q), compute_uv=False).min() > min_sigma:
            out.append(q)
    return np.array(out)


@pytest.mark.parametrize("robot_name", ["puma560", "random-std", "random-mod", "rrp_scara"])
def test_joint_torques_equal_virtual_work(robot_name):
    """δW = Fᵀ δχ = τᵀ δq, with δχ from finite differences of the forward kinematics.

    δχ is a central difference (x(q + δq) − x(q − δq))/2 with |δq| = 1e-6: the
    first-order part is J δq exactly, the error is O(|δq|³) ≈ 1e-18 plus round-off
    ≈ 1e-16 per component, against a δW of ~1e-6 |F|. rtol 1e-7 therefore
    leaves a wide margin while a wrong row order, sign or lever arm is O(1).
    """
    robot = {"puma560": lambda: robodyn.load("puma560"),
             "random-std": lambda: random_arm(1),
             "random-mod": lambda: random_arm(2, "RPRRR", "modified"),
             "rrp_scara": lambda: robodyn.load("rrp_scara")}[robot_name]()
    kin = Kinematics(robot)
    rng = np.random.default_rng(4)
    h = 1e-6
    for _ in range(5):
        q = rng.uniform(-2, 2, robot.n)
        dq = rng.normal(size=robot.n)
        dq *= h / np.linalg.norm(dq)
        Tp, Tm = kin.tool(q + dq), kin.tool(q - dq)
        dtheta = rotation_log(Tp[:3, :3] @ Tm[:3, :3].T) / 2
        dp = (Tp[:3, 3] - Tm[:3, 3]) / 2
        F = rng.normal(size=6) * np.array([2, 2, 2, 30, 30, 30])     # [τx τy τz fx fy fz]
        tau = joint_torques(kin, q, F)
        work = F @ np.concatenate((dtheta, dp))
        np.testing.assert_allclose(tau @ dq, work, rtol=1e-7, atol=1e-7 * np.abs(F).max() * h)
        # the conventional order [f; τ] gives the same torques for the same wrench
        Fc = np.concatenate((F[3:], F[:3]))
        np.testing.assert_allclose(joint_torques(kin, q, Fc, order="conventional"), tau,
                                   rtol=1e-13, atol=1e-13)
        np.testing.assert_array_equal(reorder_wrench(F, "book", "conventional"), Fc)


def test_joint_torques_batched_and_from_a_robot():
    robot = robodyn.load("puma560")
    q, _, _ = random_states(3, 6, 7)
    F = np.random.default_rng(5).normal(size=(7, 6))
    tau = joint_torques(robot, q, F)
    assert tau.shape == (7, 6)
    for k in range(7):
        np.testing.assert_allclose(tau[k], Kinematics(robot).jacobian(q[k]).T @ F[k], atol=1e-12)
    with pytest.raises(NumericError, match="6 components"):
        joint_torques(robot, q[0], np.ones(5))


def test_rr_arm_force_at_the_tool():
    """A vertical force f at the RR arm's tip: τ1 = f (l1 c1 + l2 c12), τ2 = f l2 c12."""
    robot = robodyn.load(RR)
    q = np.array([0.4, 0.9])
    f = 7.0
    tau = joint_torques(robot, q, [0, 0, 0, 0, f, 0])
    c1, c12 = np.cos(q[0]), np.cos(q.sum())
    np.testing.assert_allclose(tau, [f * (0.4 * c1 + 0.3 * c12), f * 0.3 * c12], atol=1e-14)
    # a pure moment about z turns both joints equally
    np.testing.assert_allclose(joint_torques(robot, q, [0, 0, 2.5, 0, 0, 0]), [2.5, 2.5])


@pytest.mark.parametrize("robot_name", ["puma560", "random-6R"])
def test_lambda_against_its_definition(robot_name):
    robot = robodyn.load("puma560") if robot_name == "puma560" else random_arm(7)
    kin = Kinematics(robot)
    ref = RecursiveNumeric(robot)
    cart = CartesianDynamics(RecursiveNumeric(robot))
    q = nonsingular_states(kin, 21, 6)
    rng = np.random.default_rng(22)
    from test_sim_kinematics import fd_jacobian
    Lam = cart.mass_matrix(q)
    for k in range(len(q)):
        D = ref.mass_matrix(q[k])
        J = fd_jacobian(kin, q[k])                       # independent of kin.jacobian
        expected = np.linalg.inv(J @ np.linalg.inv(D) @ J.T)
        # J from differences is good to ~1e-9 relative; Λ amplifies that by cond(J)²
        scale = np.abs(expected).max()
        np.testing.assert_allclose(Lam[k], expected, atol=1e-5 * scale)
        # exact identities with the module's own J
        Je = kin.jacobian(q[k])
        np.testing.assert_allclose(np.linalg.inv(Lam[k]), Je @ np.linalg.solve(D, Je.T),
                                   atol=1e-10 * np.abs(np.linalg.inv(Lam[k])).max())
        # kinetic energy is the same in both coordinates: ½ χ̇ᵀ Λ χ̇ = ½ q̇ᵀ D q̇
        qd = rng.normal(size=6)
        xd = Je @ qd
        np.testing.assert_allclose(xd @ Lam[k] @ xd, qd @ D @ qd, rtol=1e-9)
        np.testing.assert_allclose(Lam[k], Lam[k].T, atol=0)
        assert np.linalg.eigvalsh(Lam[k]).min() > 0


def test_cartesian_dynamics_reproduce_joint_space_dynamics():
    """F = Λ χ̈ + μ + p with χ̈ = J q̈ + J̇ q̇ gives back τ = Jᵀ F = D q̈ + C + G."""
    robot = robodyn.load("puma560")
    kin = Kinematics(robot)
    ref = RecursiveNumeric(robot)
    cart = CartesianDynamics(RecursiveNumeric(robot))
    q = nonsingular_states(kin, 31, 5)
    rng = np.random.default_rng(32)
    qd, qdd = rng.normal(size=(2, len(q), 6))
    h = 1e-6
    for k in range(len(q)):
        J = kin.jacobian(q[k])
        # J̇ q̇ by a central difference of J along q̇ (independent of jacobian_dot_qd)
        dJ = (kin.jacobian(q[k] + h * qd[k]) - kin.jacobian(q[k] - h * qd[k])) / (2 * h)
        Jdot_qd = dJ @ qd[k]
        xdd = J @ qdd[k] + Jdot_qd
        F = cart.wrench(q[k], qd[k], xdd)
        tau = ref.inverse_dynamics(q[k], qd[k], qdd[k])
        np.testing.assert_allclose(J.T @ F, tau, atol=1e-6 * np.abs(tau).max())
        # gravity alone: p = J⁻ᵀ G for a square Jacobian
        np.testing.assert_allclose(cart.gravity(q[k]), np.linalg.solve(J.T, ref.gravity(q[k])),
                                   atol=1e-9 * np.abs(cart.gravity(q[k])).max())


def test_rr_arm_task_rows_and_closed_form():
    """Position rows only (the planar arm has two joints): Λ = J⁻ᵀ D J⁻¹ with the book's D."""
    robot = robodyn.load(RR)
    cart = CartesianDynamics(RecursiveNumeric(robot), rows=["px", "py"])
    l1, l2, m1, m2 = 0.4, 0.3, 2.0, 1.2
    for q in ([0.3, 0.8], [-1.2, 2.0]):
        q = np.array(q)
        c2 = np.cos(q[1])
        D = np.array([[m1 * l1 ** 2 + m2 * (l1 ** 2 + l2 ** 2 + 2 * l1 * l2 * c2),
                       m2 * (l2 ** 2 + l1 * l2 * c2)],
                      [m2 * (l2 ** 2 + l1 * l2 * c2), m2 * l2 ** 2]])
        s1, c1, s12, c12 = np.sin(q[0]), np.cos(q[0]), np.sin(q.sum()), np.cos(q.sum())
        J = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])
        Jinv = np.linalg.inv(J)
        np.testing.assert_allclose(cart.mass_matrix(q), Jinv.T @ D @ Jinv, rtol=1e-12)
        np.testing.assert_allclose(cart.jacobian(q), J, atol=1e-15)
    assert cart.row_names == ["px", "py"]
    with pytest.raises(NumericError, match="singular"):
        CartesianDynamics(RecursiveNumeric(robot)).mass_matrix([0.3, 0.8])    # all 6 rows
    with pytest.raises(NumericError, match="singular"):
        cart.mass_matrix([0.3, 0.0])                                          # arm stretched
    with pytest.raises(ValueError, match="unknown task row"):
        CartesianDynamics(RecursiveNumeric(robot), rows=["qx"])


def test_cartesian_from_symbolic_numeric_model():
    """Any NumericDynamics works; its robot and values give the kinematics."""
    robot = robodyn.load(RR)
    sym = robot.derive().numeric()
    a = CartesianDynamics(sym, rows=["x", "y"])
    b = CartesianDynamics(RecursiveNumeric(robot), rows=["x", "y"])
    q, qd = np.array([0.3, 0.8]), np.array([0.5, -1.0])
    np.testing.assert_allclose(a.mass_matrix(q), b.mass_matrix(q), rtol=1e-12)
    np.testing.assert_allclose(a.coriolis(q, qd), b.coriolis(q, qd), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(a.gravity(q), b.gravity(q), rtol=1e-12)
