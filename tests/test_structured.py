"""The recursive form (Newton-Euler as subexpressions) and the automatic choice of method.

Reference values: the Lagrange-Euler closed form (exact comparison on the
symbolic examples) and the numeric recursive kernels, which
tests/test_numeric_pinocchio.py checks against Pinocchio.
"""
import json

import numpy as np
import pytest

import robodyn
from robodyn.derive.fourier import is_zero
from robodyn.numeric import RecursiveNumeric


def evaluate_json(data, q, qd, qdd, values):
    """Evaluate the JSON's subexpressions in order, then its entries (plain Python)."""
    env = {"cos": np.cos, "sin": np.sin, "sign": np.sign, **values}
    env.update(zip(data["q"], q))
    env.update(zip(data["qd"], qd))
    env.update(zip(data["qdd"], qdd))
    for name, text in data.get("subexpressions", []):
        env[name] = eval(text, env)
    ev = lambda s: float(eval(s, env))  # noqa: E731
    return {"D": np.array([[ev(x) for x in row] for row in data["D"]]),
            "N": np.array([[ev(x) for x in row] for row in data["coriolis_matrix"]]),
            "C": np.array([ev(x) for x in data["C"]]), "G": np.array([ev(x) for x in data["G"]]),
            "tau": np.array([ev(x) for x in data["tau"]])}


@pytest.fixture(scope="module")
def panda():
    robot = robodyn.load("panda")
    return robot, robot.derive()


def test_seven_joints_take_the_recursive_form(panda):
    robot, model = panda
    assert model.method == "newton-euler" and model.subexpressions
    data = json.loads(json.dumps(model.to_json()))
    assert data["form"] == "recursive" and len(data["subexpressions"]) > 100
    num = RecursiveNumeric(robot)
    rng = np.random.default_rng(5)
    for _ in range(3):
        q, qd, qdd = (rng.uniform(-2, 2, 7) for _ in range(3))
        got = evaluate_json(data, q, qd, qdd, {k.name: v for k, v in robot.values.items()})
        D = num.mass_matrix(q)
        scale = np.abs(D).max()
        # relative 1e-9 of each quantity's size (double-precision recursion)
        np.testing.assert_allclose(got["D"], D, rtol=1e-9, atol=1e-9 * scale)
        np.testing.assert_allclose(got["G"], num.gravity(q), rtol=1e-9, atol=1e-9 * 10 * scale)
        np.testing.assert_allclose(got["C"], num.coriolis(q, qd), rtol=1e-9,
                                   atol=1e-9 * scale * qd @ qd)
        np.testing.assert_allclose(got["N"], num.coriolis_matrix(q, qd), rtol=1e-9,
                                   atol=1e-9 * scale * np.abs(qd).max())
        tau = num.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(got["tau"], tau, rtol=1e-9, atol=1e-9 * np.abs(tau).max())


def test_recursive_model_compiles_to_numpy_without_inlining(panda):
    robot, model = panda
    num, ref = model.numeric(), RecursiveNumeric(robot)
    rng = np.random.default_rng(6)
    q, qd, qdd = (rng.uniform(-2, 2, (50, 7)) for _ in range(3))
    np.testing.assert_allclose(num.inverse_dynamics(q, qd, qdd), ref.inverse_dynamics(q, qd, qdd),
                               rtol=1e-9, atol=1e-8)
    np.testing.assert_allclose(num.coriolis_matrix(q, qd), ref.coriolis_matrix(q, qd),
                               rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(num.forward_dynamics(q, qd, ref.inverse_dynamics(q, qd, qdd)), qdd,
                               rtol=1e-7, atol=1e-7)   # solve: conditioning of D enters


@pytest.mark.parametrize("name", ["rr_planar", "rpp_cylindrical", "rrp_scara"])
def test_recursive_equals_lagrange_exactly_on_symbolic_examples(name):
    robot = robodyn.load(name)
    le = robot.derive(method="lagrange")
    rec = robot.derive(method="recursive").inlined()
    for a, b in zip(list(le.D) + list(le.C) + list(le.N) + list(le.G),
                    list(rec.D) + list(rec.C) + list(rec.N) + list(rec.G)):
        assert is_zero(a - b)


def test_auto_method_choice():
    assert robodyn.load("rr_planar").derive().method == "lagrange"
    puma = robodyn.load("puma560").derive()
    assert puma.method == "newton-euler" and not puma.subexpressions
