"""robodyn.sim.kinematics against independent references.

- Tool pose and geometric Jacobian against Pinocchio (forward kinematics and
  computeFrameJacobian in the LOCAL_WORLD_ALIGNED frame, i.e. [v; ω] of the tool
  point in base axes). The Pinocchio models are built here from the DH formulas
  multiplied out by hand, not through robodyn.robot.frames.
- The Jacobian and J̇ q̇ against central finite differences of the forward
  kinematics (needs no Pinocchio).
- The simulator's friction coefficients, read off a model or probed.
- Potential energy: ∂P/∂q = G(q), the book's gravity vector.

Tolerances: Pinocchio and RecursiveNumeric comparisons are exact algorithms in
double precision; 1e-10 of the quantity's magnitude leaves orders of magnitude
of margin over the ~1e-15 round-off while any frame or sign error is O(1).
Finite differences: central differences with h = 1e-6 have truncation error
~h²|f'''|/6 ≈ 1e-13 and round-off ~eps|f|/h ≈ 1e-10 for these O(1) arms; the
tolerance 1e-7 sits above both.
"""
from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.numeric import NumericError, RecursiveNumeric
from robodyn.sim.integrate import friction_coefficients
from robodyn.sim.kinematics import Kinematics, rotation_log

from robots_random import random_robot_dict, random_states

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def robot_with_tool(seed, convention, types=None):
    d = random_robot_dict(seed, convention=convention, types=types)
    rng = np.random.default_rng(1000 + seed)
    d["tool"] = {"xyz": rng.uniform(-0.2, 0.2, 3).tolist(), "rpy": rng.uniform(-1, 1, 3).tolist()}
    return robodyn.from_dict(d, source=f"<random {seed}>")


CASES = [(seed, conv, types) for seed, types in ((0, None), (1, None), (2, "RPRRPR"), (3, "PPR"))
         for conv in ("modified", "standard")]


# -- DH multiplied out by hand, and a Pinocchio model of it --------------------------
def dh(convention, alpha, a, theta, d):
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    if convention == "modified":          # Rx(alpha) Tx(a) Rz(theta) Tz(d)
        return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d],
                         [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1.0]])
    return np.array([[ct, -st * ca, st * sa, a * ct],          # Rz Tz Tx Rx
                     [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1.0]])


def dh_link(robot, j, q):
    """i-1_iT of joint j at its variable q (numbers from the robot's joint fields)."""
    jt = robot.joints[j]
    alpha, a, d, theta, off = (float(x) for x in (jt.alpha, jt.a, jt.d, jt.theta, jt.offset))
    if jt.type == "revolute":
        return dh(robot.convention, alpha, a, q + off, d)
    return dh(robot.convention, alpha, a, theta, q + off)


def tool_matrix(robot):
    T = np.eye(4)
    if robot.tool is not None:
        import pinocchio as pin
        xyz = np.array(robot.tool.xyz, dtype=float).reshape(3)
        r, p, y = (float(v) for v in robot.tool.rpy)
        T[:3, :3] = pin.rpy.rpyToMatrix(r, p, y)       # Rz(y) Ry(p) Rx(r)
        T[:3, 3] = xyz
    return T


def pinocchio_with_tool(robot):
    """pin.Model + the frame id of the tool (kinematics only)."""
    import pinocchio as pin
    robot = robot.subs()
    model = pin.Model()
    parent = 0
    prev_zero = np.eye(4)
    for j, jt in enumerate(robot.joints):
        T0 = dh_link(robot, j, 0.0)
        placement = T0 if robot.convention == "modified" else prev_zero
        joint = pin.JointModelRZ() if jt.type == "revolute" else pin.JointModelPZ()
        parent = model.addJoint(parent, joint, pin.SE3(placement[:3, :3].copy(),
                                                       placement[:3, 3].copy()), jt.name)
        prev_zero = T0
    # the tool in the last joint's frame: modified: n_toolT; standard: (n-1_nT(0)) n_toolT
    last = np.eye(4) if robot.convention == "modified" else prev_zero
    X = last @ tool_matrix(robot)
    fid = model.addFrame(pin.Frame("tool", parent, 0, pin.SE3(X[:3, :3].copy(), X[:3, 3].copy()),
                                   pin.FrameType.OP_FRAME))
    return model, fid


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[1][:3]}-{c[0]}")
def test_tool_pose_and_jacobian_against_pinocchio(case):
    import pinocchio as pin
    robot = robot_with_tool(*case)
    kin = Kinematics(robot)
    model, fid = pinocchio_with_tool(robot)
    data = model.createData()
    q, _, _ = random_states(5, robot.n, 8)
    T = kin.tool(q)
    Jc = kin.jacobian(q, "conventional")
    Jb = kin.jacobian(q)
    for k in range(len(q)):
        qk = np.ascontiguousarray(q[k])
        pin.framesForwardKinematics(model, data, qk)
        ref_T = data.oMf[fid].homogeneous
        ref_J = pin.computeFrameJacobian(model, data, qk, fid, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(T[k], ref_T, atol=1e-12)
        np.testing.assert_allclose(Jc[k], ref_J, atol=1e-12)
        np.testing.assert_allclose(Jb[k], np.vstack((ref_J[3:], ref_J[:3])), atol=1e-12)


def test_frames_are_the_products_of_the_dh_matrices():
    robot = robot_with_tool(7, "standard")
    kin = Kinematics(robot)
    q, _, _ = random_states(6, robot.n)
    frames = kin.frames(q)
    T = np.eye(4)
    np.testing.assert_allclose(frames[0], T)
    for j in range(robot.n):
        T = T @ dh_link(robot, j, q[j])
        np.testing.assert_allclose(frames[j + 1], T, atol=1e-12)
    np.testing.assert_allclose(kin.tool(q), T @ tool_matrix(robot), atol=1e-12)


def fd_jacobian(kin, q, h=1e-6):
    """[ω; v] columns from central differences of the tool pose (book order)."""
    cols = []
    for k in range(kin.n):
        e = np.zeros(kin.n)
        e[k] = h
        Tp, Tm = kin.tool(q + e), kin.tool(q - e)
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        w = rotation_log(Tp[:3, :3] @ Tm[:3, :3].T) / (2 * h)
        cols.append(np.concatenate((w, v)))
    return np.array(cols).T


@pytest.mark.parametrize("case", CASES[:4], ids=lambda c: f"{c[1][:3]}-{c[0]}")
def test_jacobian_against_finite_differences(case):
    robot = robot_with_tool(*case)
    kin = Kinematics(robot)
    q, _, _ = random_states(8, robot.n, 4)
    J = kin.jacobian(q)
    for k in range(len(q)):
        np.testing.assert_allclose(J[k], fd_jacobian(kin, q[k]), atol=1e-7)


@pytest.mark.parametrize("case", CASES[:4], ids=lambda c: f"{c[1][:3]}-{c[0]}")
def test_jacobian_dot_qd_against_finite_differences(case):
    """J̇ q̇ = d/dt (J(q + t q̇)) q̇ at t = 0, by a central difference along q̇."""
    robot = robot_with_tool(*case)
    kin = Kinematics(robot)
    q, qd, _ = random_states(9, robot.n, 4)
    h = 1e-6
    for order in ("book", "conventional"):
        got = kin.jacobian_dot_qd(q, qd, order)
        for k in range(len(q)):
            dJ = (kin.jacobian(q[k] + h * qd[k], order)
                  - kin.jacobian(q[k] - h * qd[k], order)) / (2 * h)
            np.testing.assert_allclose(got[k], dJ @ qd[k], atol=1e-6 * max(1, np.abs(dJ).max()))


def test_rr_arm_tool_and_jacobian_closed_form():
    """The textbook's RR arm: tool at (l1 c1 + l2 c12, l1 s1 + l2 s12, 0)."""
    robot = robodyn.load(EXAMPLES / "rr_planar.yaml")
    kin = Kinematics(robot)
    l1, l2 = 0.4, 0.3
    q = np.array([0.7, -1.1])
    c1, s1, c12, s12 = np.cos(q[0]), np.sin(q[0]), np.cos(q.sum()), np.sin(q.sum())
    np.testing.assert_allclose(kin.tool(q)[:3, 3], [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0],
                               atol=1e-15)
    J = kin.jacobian(q)                                   # [ω; v]
    expected = np.array([[0, 0], [0, 0], [1, 1],
                         [-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12], [0, 0]])
    np.testing.assert_allclose(J, expected, atol=1e-15)
    # centres of mass at the link ends (point masses)
    np.testing.assert_allclose(kin.com_positions(q)[:, :2],
                               [[l1 * c1, l1 * s1], [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12]],
                               atol=1e-15)


# -- the plant model ---------------------------------------------------------------------
def test_friction_coefficients_read_or_probed():
    """The simulator's friction law: read off the model's chain, or probed from b(1), b(2)."""
    a = RecursiveNumeric(robodyn.from_dict(random_robot_dict(2)))
    b = a
    Fv, Fc = friction_coefficients(b)
    np.testing.assert_array_equal(Fv, a.chain.viscous)
    np.testing.assert_array_equal(Fc, a.chain.coulomb)
    Fv2, Fc2 = friction_coefficients(NumericProbe(a))       # probing b(1), b(2)
    np.testing.assert_allclose(Fv2, a.chain.viscous, atol=1e-15)
    np.testing.assert_allclose(Fc2, a.chain.coulomb, atol=1e-15)


class NumericProbe:
    """Only n and friction(): what friction_coefficients falls back to."""

    def __init__(self, num):
        self.n, self.friction = num.n, num.friction


def test_potential_energy_gradient_is_the_gravity_vector():
    """P = −Σ m_i gᵀ h_i must satisfy ∂P/∂q = G (the book's sign; its errata)."""
    for robot in (robodyn.load("puma560"), robodyn.from_dict(random_robot_dict(4))):
        kin, num = Kinematics(robot), RecursiveNumeric(robot)
        q, _, _ = random_states(12, robot.n, 3)
        h = 1e-6
        for qk in q:
            grad = np.array([(kin.potential_energy(qk + h * e) - kin.potential_energy(qk - h * e))
                             / (2 * h) for e in np.eye(robot.n)])
            np.testing.assert_allclose(grad, num.gravity(qk),
                                       atol=1e-6 * max(1, np.abs(grad).max()))


def test_batches_and_bad_shapes():
    robot = robodyn.load("puma560")
    kin = Kinematics(robot)
    q, qd, _ = random_states(13, 6, 12)
    J = kin.jacobian(q.reshape(3, 4, 6))
    assert J.shape == (3, 4, 6, 6)
    np.testing.assert_array_equal(J.reshape(12, 6, 6), kin.jacobian(q))
    np.testing.assert_allclose(kin.jacobian(q[5]), kin.jacobian(q)[5], atol=1e-15)
    assert kin.frames(q).shape == (12, 7, 4, 4)
    assert kin.com_positions(q).shape == (12, 6, 3)
    assert kin.jacobian_dot_qd(q, qd).shape == (12, 6)
    with pytest.raises(NumericError, match="last axis 6"):
        kin.jacobian(np.zeros(5))
    with pytest.raises(ValueError, match="order"):
        kin.jacobian(q, order="spatial")


def test_missing_value_is_named():
    text = (EXAMPLES / "rr_planar.yaml").read_text().replace("  l2: 0.3\n", "")
    robot = robodyn.loads(text, source="rr_no_l2.yaml")
    with pytest.raises(NumericError, match="'l2'"):
        Kinematics(robot)
    kin = Kinematics(robot, values={"l2": 0.3})
    np.testing.assert_allclose(kin.tool([0.0, 0.0])[:3, 3], [0.7, 0, 0], atol=1e-15)


def test_rotation_log():
    rng = np.random.default_rng(3)
    for _ in range(5):
        w = rng.normal(size=3)
        w *= rng.uniform(0.01, 3.0) / np.linalg.norm(w)
        K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        from scipy.linalg import expm
        np.testing.assert_allclose(rotation_log(expm(K)), w, atol=1e-12)
    np.testing.assert_allclose(rotation_log(np.eye(3)), 0.0, atol=0)
