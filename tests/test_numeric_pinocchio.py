"""The numeric routes against Pinocchio, an independent rigid-body dynamics library.

RecursiveNumeric (RNEA, CRBA, Coriolis matrix, ABA) and SymbolicNumeric (the
compiled Lagrange-Euler model) are compared with Pinocchio on random robots
(tests/robots_random.py) and on the textbook examples. The Pinocchio model is
built here straight from the DH definitions, not through robodyn.robot.frames,
so a mistake in robodyn's frames would show up as a disagreement.

Tolerances: `assert_close` uses rtol = 1e-9 together with atol = 1e-9 * scale,
where scale is the largest magnitude of the expected quantity over the states
compared. A pure relative test is meaningless for entries that are near zero
by cancellation (an off-diagonal D_ij of 1e-14 next to D_11 = 3): every route
is only accurate to ~1e-16 of the quantity's size, not of the entry's, so the
absolute floor is tied to the quantity's own magnitude. When a quantity
vanishes identically (C of an arm whose prismatic joint slides along the first
axis) its natural size is used instead (`floor`): |D| |q̇|² for C, |D| |q̇| for
N. The observed differences are ~1e-15 relative (~3e-14 for q̈, D has
condition numbers up to ~2e3); 1e-9 leaves that margin many times over while
any modelling error (wrong frame, sign, lever arm) is O(1).
"""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.numeric import NumericDynamics, NumericError, RecursiveNumeric, rnea
from robodyn.numeric import numeric_chain
from robodyn.numeric.recursive import mass_matrix_rnea

from robots_random import random_robot_dict, random_states

import pinocchio as pin

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RTOL = 1e-9


def assert_close(actual, expected, rtol=RTOL, scale=None, floor=0.0, err_msg=""):
    """allclose with atol = rtol * (magnitude of the expected quantity); see the module doc."""
    expected = np.asarray(expected, dtype=float)
    if scale is None:
        scale = max(float(np.abs(expected).max()) if expected.size else 0.0, floor)
        scale = scale if scale > 0 else 1.0
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale, err_msg=err_msg)


# -- DH -> Pinocchio, written from the DH definitions ---------------------------
def dh_modified(alpha, a, theta, d):
    """Craig's i-1_iT = Rx(alpha) Tx(a) Rz(theta) Tz(d), multiplied out."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0.0, a],
                     [st * ca, ct * ca, -sa, -sa * d],
                     [st * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]])


def dh_standard(alpha, a, theta, d):
    """Classic i-1_iT = Rz(theta) Tz(d) Tx(a) Rx(alpha), multiplied out."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def joint_motion(revolute, q):
    """Pinocchio's JointModelRZ / JointModelPZ motion as a 4x4 matrix."""
    T = np.eye(4)
    if revolute:
        T[:2, :2] = [[np.cos(q), -np.sin(q)], [np.sin(q), np.cos(q)]]
    else:
        T[2, 3] = q
    return T


def dh_rows(robot):
    """Per joint: (revolute, function q -> i-1_iT) from the robot's numeric DH constants."""
    dh = dh_modified if robot.convention == "modified" else dh_standard
    rows = []
    for j in robot.joints:
        alpha, a, d, theta, off = (float(x) for x in (j.alpha, j.a, j.d, j.theta, j.offset))
        if j.type == "revolute":
            rows.append((True, lambda q, alpha=alpha, a=a, d=d, off=off: dh(alpha, a, q + off, d)))
        else:
            rows.append((False, lambda q, alpha=alpha, a=a, th=theta, off=off:
                         dh(alpha, a, th, q + off)))
    return rows


def to_pinocchio(robot):
    """A pin.Model of a numeric robodyn Robot (file values substituted if needed).

    modified: i-1_iT(q) = i-1_iT(0) * motion(q), so joint i sits at i-1_iT(0) in
      joint i-1's frame and link i is rigid in joint i's frame;
    standard: i-1_iT(q) = motion(q) * i-1_iT(0), so joint i sits at the origin of
      frame i-1 (placement i-2_{i-1}T(0) in joint i-1's frame) and link i is at
      i-1_iT(0) in joint i's frame.
    Both factorisations are checked numerically here before use.
    """
    if not robot.is_numeric:
        robot = robot.subs()
    rows = dh_rows(robot)
    rng = np.random.default_rng(12345)
    for revolute, T in rows:                        # the factorisation the model relies on
        q = rng.uniform(-2, 2)
        fac = (T(0.0) @ joint_motion(revolute, q) if robot.convention == "modified"
               else joint_motion(revolute, q) @ T(0.0))
        np.testing.assert_allclose(T(q), fac, atol=1e-14)

    model = pin.Model()
    parent, previous_body = 0, np.eye(4)
    for (revolute, T), j in zip(rows, robot.joints):
        if robot.convention == "modified":
            placement, body = T(0.0), np.eye(4)
        else:
            placement, body = previous_body, T(0.0)
        joint = pin.JointModelRZ() if revolute else pin.JointModelPZ()
        jid = model.addJoint(parent, joint,
                             pin.SE3(placement[:3, :3].copy(), placement[:3, 3].copy()), j.name)
        link = j.link
        inertia = pin.Inertia(float(link.mass), np.array(link.com, dtype=float).reshape(3),
                              np.array(link.inertia, dtype=float).reshape(3, 3))
        model.appendBodyToJoint(jid, inertia, pin.SE3(body[:3, :3].copy(), body[:3, 3].copy()))
        parent, previous_body = jid, T(0.0)
    model.gravity = pin.Motion(np.array(robot.gravity, dtype=float).reshape(3), np.zeros(3))
    model.armature = np.array([float(j.armature) for j in robot.joints])
    return model


class PinocchioRef:
    """Pinocchio's answers for a batch of states, one call per state."""

    def __init__(self, robot):
        self.robot = robot.subs() if not robot.is_numeric else robot
        self.model = to_pinocchio(self.robot)
        self.data = self.model.createData()
        self.viscous = np.array([float(j.viscous) for j in self.robot.joints])
        self.coulomb = np.array([float(j.coulomb) for j in self.robot.joints])

    def _map(self, f, *arrays):
        arrays = [np.atleast_2d(a) for a in arrays]
        return np.array([np.array(f(*[np.ascontiguousarray(a[k]) for a in arrays]))
                         for k in range(len(arrays[0]))])

    def friction(self, qd):
        return self.viscous * qd + self.coulomb * np.sign(qd)

    def tau(self, q, qd, qdd):            # without friction
        return self._map(lambda a, b, c: pin.rnea(self.model, self.data, a, b, c), q, qd, qdd)

    def D(self, q):
        def f(a):
            M = pin.crba(self.model, self.data, a).copy()
            return np.triu(M) + np.triu(M, 1).T          # crba fills the upper triangle
        return self._map(f, q)

    def G(self, q):
        return self._map(lambda a: pin.computeGeneralizedGravity(self.model, self.data, a), q)

    def C(self, q, qd):
        return self._map(lambda a, b: pin.nonLinearEffects(self.model, self.data, a, b)
                         - pin.computeGeneralizedGravity(self.model, self.data, a), q, qd)

    def N(self, q, qd):
        return self._map(lambda a, b: pin.computeCoriolisMatrix(self.model, self.data, a, b).copy(),
                         q, qd)

    def qdd(self, q, qd, tau):            # tau without friction
        return self._map(lambda a, b, c: pin.aba(self.model, self.data, a, b, c), q, qd, tau)


def velocity_scales(D, qd):
    """Natural sizes of C and N where they vanish identically: |D| |q̇|², |D| |q̇|."""
    d, v = np.abs(D).max(), np.abs(qd).max()
    return d * v * v, d * v


# -- the robots ----------------------------------------------------------------
RANDOM_CASES = ([(seed, conv, None) for seed in range(12) for conv in ("modified", "standard")]
                + [(100, "modified", "RRRRRRR"), (101, "standard", "RRRRRRR"),
                   (102, "modified", "PPP"), (103, "standard", "PRPRPRP")])


def case_id(case):
    seed, conv, types = case
    return f"{conv[:3]}-{seed}" + (f"-{types}" if types else "")


@functools.lru_cache(maxsize=None)
def random_robot(seed, convention, types=None, **kw):
    return robodyn.from_dict(random_robot_dict(seed, convention=convention, types=types, **kw),
                             source=f"<random {seed}>")


@functools.lru_cache(maxsize=None)
def recursive_and_ref(case):
    robot = random_robot(*case)
    return robot, RecursiveNumeric(robot), PinocchioRef(robot)


def states(robot, seed=7, count=12):
    return random_states(seed, robot.n, count)


@pytest.fixture(params=RANDOM_CASES, ids=case_id)
def setup(request):
    return recursive_and_ref(request.param)


# -- RecursiveNumeric against Pinocchio ----------------------------------------
def test_random_robots_cover_both_conventions_and_joint_types():
    robots = [random_robot(*c) for c in RANDOM_CASES]
    kinds = {(r.convention, j.type) for r in robots for j in r.joints}
    assert len(kinds) == 4
    assert {r.n for r in robots} >= {2, 3, 7}
    assert any(r.joints[0].link.inertia[0, 1] != 0 for r in robots)      # full tensors


def test_inverse_dynamics(setup):
    robot, num, ref = setup
    q, qd, qdd = states(robot)
    expected = ref.tau(q, qd, qdd)
    assert_close(rnea(num.chain, q, qd, qdd), expected)
    assert_close(num.inverse_dynamics(q, qd, qdd), expected + ref.friction(qd))


def test_mass_matrix_crba_and_rnea_columns(setup):
    robot, num, ref = setup
    q, _, _ = states(robot)
    expected = ref.D(q)
    D = num.mass_matrix(q)
    assert_close(D, expected)
    assert_close(num.mass_matrix_rnea(q), expected)
    assert_close(mass_matrix_rnea(num.chain, q), D, scale=np.abs(D).max())


def test_gravity(setup):
    robot, num, ref = setup
    q, _, _ = states(robot)
    assert_close(num.gravity(q), ref.G(q))


def test_coriolis(setup):
    robot, num, ref = setup
    q, qd, _ = states(robot)
    assert_close(num.coriolis(q, qd), ref.C(q, qd), floor=velocity_scales(ref.D(q), qd)[0])


def test_coriolis_matrix(setup):
    robot, num, ref = setup
    q, qd, _ = states(robot)
    assert_close(num.coriolis_matrix(q, qd), ref.N(q, qd), floor=velocity_scales(ref.D(q), qd)[1])


def test_forward_dynamics(setup):
    robot, num, ref = setup
    q, qd, tau = states(robot)
    tau = 5.0 * tau
    expected = ref.qdd(q, qd, tau - ref.friction(qd))
    assert_close(num.forward_dynamics(q, qd, tau), expected)
    assert_close(NumericDynamics.forward_dynamics(num, q, qd, tau), expected)   # solve path
    # and back: RNEA of the ABA's answer returns the torque
    assert_close(num.inverse_dynamics(q, qd, num.forward_dynamics(q, qd, tau)), tau)


# -- properties ----------------------------------------------------------------
def test_mass_matrix_symmetric_positive_definite(setup):
    robot, num, _ = setup
    q, _, _ = random_states(21, robot.n, 50)
    D = num.mass_matrix(q)
    np.testing.assert_array_equal(D, np.swapaxes(D, -1, -2))
    assert np.linalg.eigvalsh(D).min() > 0


def test_coriolis_matrix_properties(setup):
    robot, num, ref = setup
    q, qd, _ = random_states(22, robot.n, 50)
    N = num.coriolis_matrix(q, qd)
    C = num.coriolis(q, qd)
    assert_close(np.einsum("...ij,...j->...i", N, qd), C)                   # N q̇ = C
    Ddot = num.mass_matrix_dot(q, qd)
    skew = Ddot - 2 * N
    assert_close(skew, -np.swapaxes(skew, -1, -2), scale=np.abs(Ddot).max())  # Ḋ − 2N skew
    # Ḋ exactly: Pinocchio's Coriolis matrix satisfies Ḋ = C + Cᵀ by construction
    Np = ref.N(q[:10], qd[:10])
    assert_close(Ddot[:10], Np + np.swapaxes(Np, -1, -2))


def test_mass_matrix_dot_against_finite_differences(setup):
    """The only finite difference here: a check of the exact Ḋ, with a loose tolerance.

    Central difference (D(q + h q̇) − D(q − h q̇)) / 2h with h = 1e-5: truncation
    error ~ h² |d³D/dt³| / 6 ≈ 1e-10 |D| for these O(1) arms and speeds, round-off
    ~ eps |D| / h ≈ 1e-11 |D|; 1e-6 of |Ḋ| is orders of magnitude above both.
    """
    robot, num, _ = setup
    q, qd, _ = random_states(23, robot.n, 10)
    h = 1e-5
    fd = (num.mass_matrix(q + h * qd) - num.mass_matrix(q - h * qd)) / (2 * h)
    assert_close(num.mass_matrix_dot(q, qd), fd, rtol=1e-6)


# -- batches -------------------------------------------------------------------
def test_batch_equals_per_state():
    robot, num, ref = recursive_and_ref((100, "modified", "RRRRRRR"))
    q, qd, qdd = random_states(31, robot.n, 1000)
    batch = {
        "D": num.mass_matrix(q), "C": num.coriolis(q, qd), "G": num.gravity(q),
        "b": num.friction(qd), "tau": num.inverse_dynamics(q, qd, qdd),
        "N": num.coriolis_matrix(q, qd), "qdd": num.forward_dynamics(q, qd, qdd),
        "Ddot": num.mass_matrix_dot(q, qd),
    }
    assert batch["D"].shape == (1000, 7, 7) and batch["tau"].shape == (1000, 7)
    # every state against one-state calls: every 20th for all terms, all 1000 for τ
    for k in range(0, 1000, 20):
        one = {
            "D": num.mass_matrix(q[k]), "C": num.coriolis(q[k], qd[k]), "G": num.gravity(q[k]),
            "b": num.friction(qd[k]), "tau": num.inverse_dynamics(q[k], qd[k], qdd[k]),
            "N": num.coriolis_matrix(q[k], qd[k]), "qdd": num.forward_dynamics(q[k], qd[k], qdd[k]),
            "Ddot": num.mass_matrix_dot(q[k], qd[k]),
        }
        for key, value in one.items():
            assert value.shape == batch[key].shape[1:]
            assert_close(batch[key][k], value, rtol=1e-12, scale=np.abs(batch[key]).max(),
                         err_msg=f"{key} at state {k}")
    tau_one = np.array([rnea(num.chain, q[k], qd[k], qdd[k]) for k in range(1000)])
    assert_close(rnea(num.chain, q, qd, qdd), tau_one, rtol=1e-12)
    # and the whole batch against Pinocchio
    assert_close(batch["tau"], ref.tau(q, qd, qdd) + ref.friction(qd))


def test_batch_leading_axes_and_broadcasting():
    robot, num, _ = recursive_and_ref((3, "standard", None))
    n = robot.n
    q, qd, qdd = random_states(32, n, 60)
    tau = num.inverse_dynamics(q, qd, qdd)
    shaped = num.inverse_dynamics(q.reshape(3, 4, 5, n), qd.reshape(3, 4, 5, n),
                                  qdd.reshape(3, 4, 5, n))
    assert shaped.shape == (3, 4, 5, n)
    np.testing.assert_array_equal(shaped.reshape(60, n), tau)
    D = num.mass_matrix(q.reshape(6, 10, n))
    assert D.shape == (6, 10, n, n)
    np.testing.assert_array_equal(D.reshape(60, n, n), num.mass_matrix(q))
    N = num.coriolis_matrix(q.reshape(6, 10, n), qd.reshape(6, 10, n))
    np.testing.assert_array_equal(N.reshape(60, n, n), num.coriolis_matrix(q, qd))
    # one configuration, many velocities
    C = num.coriolis(q[0], qd)
    assert_close(C, np.array([num.coriolis(q[0], v) for v in qd]), rtol=1e-12)


def test_bad_shapes_raise_numeric_error():
    _, num, _ = recursive_and_ref((0, "modified", None))
    with pytest.raises(NumericError, match="last axis"):
        num.mass_matrix(np.zeros(num.n + 1))
    with pytest.raises(NumericError, match="last axis"):
        rnea(num.chain, np.zeros((4, num.n + 1)), np.zeros(num.n + 1), np.zeros(num.n + 1))


# -- parameters ----------------------------------------------------------------
def test_missing_parameter_is_named():
    text = (EXAMPLES / "rr_planar.yaml").read_text().replace("  m2: 1.2\n", "")
    robot = robodyn.loads(text, source="rr_no_m2.yaml")
    with pytest.raises(NumericError, match="'m2'"):
        RecursiveNumeric(robot)
    num = RecursiveNumeric(robot, values={"m2": 1.2})
    full = RecursiveNumeric(robodyn.load(EXAMPLES / "rr_planar.yaml"))
    q = np.array([0.3, -0.7])
    np.testing.assert_array_equal(num.mass_matrix(q), full.mass_matrix(q))


def test_values_override_and_symbolic_parameters():
    robot = random_robot(5, "modified", None, symbolic_masses=True)
    assert not robot.is_numeric
    heavier = {f"m{k + 1}": 2.0 + k for k in range(robot.n)}
    num = RecursiveNumeric(robot, values=heavier)
    ref = PinocchioRef(robot.subs(heavier))
    q, qd, qdd = states(robot)
    assert_close(num.inverse_dynamics(q, qd, qdd), ref.tau(q, qd, qdd) + ref.friction(qd))
    assert num.chain.mass == list(heavier.values())


# -- the symbolic route against Pinocchio ----------------------------------------
# Deriving general 3-joint robots symbolically (full tensors AND angles other than
# 0, ±pi/2, pi) takes 20-100 s, so the fast set uses special angles or principal
# tensors for 3 joints; the fully general ones are marked slow.
SYMBOLIC_CASES = [
    (402, "standard", "RR", "special", "full"),
    (401, "modified", "RR", "special", "full"),
    (400, "standard", "PR", "random", "full"),
    (401, "standard", "RPR", "special", "principal"),
    (401, "standard", "PRR", "special", "principal"),
    (401, "modified", "RRP", "special", "principal"),
]
SLOW_SYMBOLIC_CASES = [
    (401, "modified", "RP", "random", "full"),
    (401, "modified", "RPR", "special", "full"),
    (401, "modified", "RRR", "special", "principal"),
    (104, "standard", "RPR", "random", "full"),
]


@functools.lru_cache(maxsize=None)
def symbolic_setup(case):
    seed, conv, types, angles, inertia = case
    robot = random_robot(seed, conv, types, angles=angles, inertia=inertia)
    return robot, robot.derive().numeric(), RecursiveNumeric(robot), PinocchioRef(robot)


def check_all_routes(robot, sym, rec, ref, seed=41, count=8):
    q, qd, qdd = random_states(seed, robot.n, count)
    D, C, G = ref.D(q), ref.C(q, qd), ref.G(q)
    b = ref.friction(qd)
    tau = ref.tau(q, qd, qdd) + b
    N = ref.N(q, qd)
    size_C, size_N = velocity_scales(D, qd)
    for route in (sym, rec):
        msg = f"route {route.route}"
        assert_close(route.mass_matrix(q), D, err_msg=msg)
        assert_close(route.coriolis(q, qd), C, floor=size_C, err_msg=msg)
        assert_close(route.gravity(q), G, floor=np.abs(tau).max(), err_msg=msg)
        assert_close(route.friction(qd), b, err_msg=msg)
        assert_close(route.inverse_dynamics(q, qd, qdd), tau, err_msg=msg)
        assert_close(route.coriolis_matrix(q, qd), N, floor=size_N, err_msg=msg)
        assert_close(route.forward_dynamics(q, qd, tau), qdd, err_msg=msg)


def symbolic_id(case):
    seed, conv, types, angles, inertia = case
    return f"{conv[:3]}-{types}-{angles}-{inertia}-{seed}"


@pytest.mark.parametrize("case", SYMBOLIC_CASES, ids=symbolic_id)
def test_symbolic_route_matches_pinocchio(case):
    check_all_routes(*symbolic_setup(case))


@pytest.mark.slow
@pytest.mark.parametrize("case", SLOW_SYMBOLIC_CASES, ids=symbolic_id)
def test_symbolic_route_matches_pinocchio_general(case):
    check_all_routes(*symbolic_setup(case))


# -- the textbook examples -----------------------------------------------------
@pytest.mark.parametrize("name", ["rr_planar", "rpp_cylindrical", "rrp_scara"])
def test_textbook_examples_all_routes_agree(name):
    robot = robodyn.load(EXAMPLES / f"{name}.yaml")
    sym, rec, ref = robot.derive().numeric(), RecursiveNumeric(robot), PinocchioRef(robot)
    check_all_routes(robot, sym, rec, ref, seed=51, count=20)
    q, qd, _ = random_states(52, robot.n, 20)
    assert_close(rec.coriolis_matrix(q, qd), sym.coriolis_matrix(q, qd))   # both Christoffel
    assert_close(rec.mass_matrix(q), sym.mass_matrix(q))


def test_chain_model_frames_match_robodyn_link_transforms():
    """The chain's joint frames J_i against the product of robodyn's unsplit i-1_iT."""
    from robodyn.robot.frames import link_transform
    for case in [(2, "modified", "RPR"), (3, "standard", "PRR"), (100, "standard", "RRRRRRR")]:
        robot = random_robot(*case)
        chain = numeric_chain(robot)
        q = random_states(61, robot.n)[0]
        frame = np.eye(4)                                        # base -> frame i-1
        joint_frame = np.eye(4)                                  # base -> J_i
        for i, joint in enumerate(robot.joints):
            J = chain.transforms(q.tolist())[i]
            R, p = np.array(J.R, dtype=float), np.array(J.p, dtype=float)
            step = np.eye(4)
            step[:3, :3], step[:3, 3] = R, p
            joint_frame = joint_frame @ step
            local = np.array(link_transform(joint, float(q[i]), robot.convention).evalf(),
                             dtype=float)
            if robot.convention == "modified":                   # J_i is frame i
                expected = frame @ local
            else:                                                # J_i = frame i-1 moved by q_i
                expected = frame @ joint_motion(chain.revolute[i], q[i])
            np.testing.assert_allclose(joint_frame, expected, atol=1e-12)
            frame = frame @ local
