"""6- and 7-joint arms: the closed form derives in seconds and its JSON is right.

Large models are exported straight from the exact trigonometric polynomials.
The expected values come from the numeric recursive Newton-Euler kernels,
which tests/test_numeric_pinocchio.py checks against Pinocchio.
"""
import json

import numpy as np
import pytest
import sympy as sp

import robodyn
from robodyn.derive.export import LARGE_MODEL_TERMS
from robodyn.numeric import RecursiveNumeric
from robots_random import random_robot_dict


def parse_json_model(data):
    """Evaluators for the JSON strings (valid Python too), batched over states.

    SymPy would need minutes to parse megabytes of text; `sympify` parsing is
    checked on the small models below and in tests/test_cli.py.
    """
    def fn(strings, args):
        code = [compile(s, "<json>", "eval") for s in strings]

        def f(*values):
            env = {"cos": np.cos, "sin": np.sin, "sign": np.sign}
            for names, vals in zip(args, values):
                env.update(zip(names, vals))
            return np.array([eval(c, env) for c in code], dtype=float)
        return f

    q, qd, qdd = data["q"], data["qd"], data["qdd"]
    n = len(q)
    flat = lambda m: [x for row in m for x in row]  # noqa: E731
    D, N = fn(flat(data["D"]), [q]), fn(flat(data["coriolis_matrix"]), [q, qd])
    return {
        "D": lambda a: D(a).reshape(n, n), "N": lambda a, b: N(a, b).reshape(n, n),
        "C": fn(data["C"], [q, qd]), "G": fn(data["G"], [q]), "tau": fn(data["tau"], [q, qd, qdd]),
    }


@pytest.mark.parametrize("seed,types,convention", [(11, "RRRRRR", "standard"),
                                                   (12, "RRPRRR", "modified"),
                                                   (13, "RRRRRRR", "modified")])
def test_large_model_json_matches_recursive_newton_euler(seed, types, convention):
    data_in = random_robot_dict(seed, types=types, convention=convention, angles="special")
    robot = robodyn.from_dict(data_in)
    model = robot.derive(method="lagrange")      # expanded (auto keeps 7 joints recursive)
    data = model.to_json()
    total = sum(p.count() for m in model.polys.values() for row in m for p in row)
    assert total > LARGE_MODEL_TERMS                      # the text path is the one tested
    f = parse_json_model(json.loads(json.dumps(data)))
    assert data["parameters"] == []
    num = RecursiveNumeric(robot)
    rng = np.random.default_rng(seed)
    for _ in range(3):
        q, qd, qdd = (rng.uniform(-2, 2, robot.n) for _ in range(3))
        D = num.mass_matrix(q)
        scale = np.abs(D).max()
        # relative 1e-9 of the quantity's size: double-precision sums of O(1e3) terms
        np.testing.assert_allclose(f["D"](q), D, rtol=1e-9, atol=1e-9 * scale)
        np.testing.assert_allclose(f["G"](q), num.gravity(q),
                                   rtol=1e-9, atol=1e-9 * np.abs(num.gravity(q)).max())
        C = num.coriolis(q, qd)
        np.testing.assert_allclose(f["C"](q, qd), C,
                                   rtol=1e-9, atol=1e-9 * scale * np.dot(qd, qd))
        np.testing.assert_allclose(f["N"](q, qd), num.coriolis_matrix(q, qd),
                                   rtol=1e-9, atol=1e-9 * scale * np.abs(qd).max())
        tau = num.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(f["tau"](q, qd, qdd), tau,
                                   rtol=1e-9, atol=1e-9 * np.abs(tau).max())


def test_text_export_equals_sympy_form_on_small_models():
    """The fast writer and the SymPy printer give the same expressions (exactly)."""
    for name in ("rr_planar", "rpp_cylindrical", "rrp_scara"):
        model = robodyn.load(name).derive()
        group = model.robot.inertial_symbols
        names = {s.name: s for s in model.q + model.qd + model.parameters}
        for key, matrix in (("D", model.D), ("N", model.N)):
            for poly, expr in zip((p for row in model.polys[key] for p in row), matrix):
                assert sp.simplify(sp.sympify(poly.to_text(group), locals=names) - expr) == 0
        for key, vector in (("C", model.C), ("G", model.G)):
            for row, expr in zip(model.polys[key], vector):
                assert sp.simplify(sp.sympify(row[0].to_text(group), locals=names) - expr) == 0
