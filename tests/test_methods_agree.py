"""Lagrange-Euler = Newton-Euler on the library robots, and batch kernels at scale.

Small arms are compared exactly (tests/test_newton_euler.py); here the 6-joint
library arms are compared numerically at random states (the expanded closed
forms have thousands of terms), and the NumPy recursive kernels evaluate
100,000 PUMA 560 states in one call, checked against Pinocchio.
"""
import numpy as np
import pytest

import robodyn
from robodyn.numeric import RecursiveNumeric


@pytest.mark.parametrize("name", ["puma560", "stanford", "ur5"])
def test_lagrange_equals_newton_euler_on_library_arms(name):
    robot = robodyn.load(name)
    le = robot.derive(method="lagrange").numeric()
    ne = robot.derive(method="newton-euler").numeric()
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-2, 2, (20, robot.n)) for _ in range(3))
    D = le.mass_matrix(q)
    scale = np.abs(D).max()
    # two exact derivations evaluated in double precision: relative 1e-9 of the size
    np.testing.assert_allclose(ne.mass_matrix(q), D, rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(ne.coriolis_matrix(q, qd), le.coriolis_matrix(q, qd),
                               rtol=1e-9, atol=1e-9 * scale * 2)
    tau = le.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(ne.inverse_dynamics(q, qd, qdd), tau, rtol=1e-9,
                               atol=1e-9 * np.abs(tau).max())


def test_hundred_thousand_puma_states_in_one_call():
    import pinocchio as pin
    from test_numeric_pinocchio import to_pinocchio    # the test's own DH -> Pinocchio build
    robot = robodyn.load("puma560")
    num = RecursiveNumeric(robot)
    rng = np.random.default_rng(9)
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (100_000, 6)) for _ in range(3))
    tau = num.inverse_dynamics(q, qd, qdd)
    D = num.mass_matrix(q)
    assert tau.shape == (100_000, 6) and D.shape == (100_000, 6, 6)
    model = to_pinocchio(robot)
    data = model.createData()
    for k in rng.choice(100_000, 25, replace=False):
        ref = pin.rnea(model, data, q[k], qd[k], qdd[k])
        np.testing.assert_allclose(tau[k], ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
        M = pin.crba(model, data, q[k])
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(D[k], M, rtol=1e-9, atol=1e-9 * np.abs(M).max())
