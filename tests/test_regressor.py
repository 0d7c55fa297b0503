"""The regressor τ = Y π in closed form: Y π equals the Lagrange-Euler τ exactly.

Reference: the book's Lagrange-Euler closed forms (tests/test_textbook.py checks them against
the printed results); Y comes from RNEA on linear forms, an independent computation.
"""
import pytest
import sympy as sp

import robodyn
from robodyn.derive.fourier import is_zero


@pytest.mark.parametrize("name", ["rr_planar", "rpp_cylindrical", "rrp_scara"])
def test_symbolic_regressor_times_parameters_is_tau(name):
    robot = robodyn.load(name)
    model = robot.derive(method="lagrange")
    names, pi = robot.standard_parameters(numeric=False)
    Y = model.regressor
    assert Y.shape == (robot.n, len(names))
    for d in Y * sp.Matrix(pi) - model.tau:
        assert is_zero(sp.expand(d))
    # τ is linear in π: no column of Y holds a parameter symbol of the robot's inertias
    inertial = set(robot.inertial_symbols)
    assert not any(e.free_symbols & inertial for e in Y)


def test_standard_parameters_of_point_masses():
    """The book's 1.5.1: point masses at the link ends, so m c = m l and I_zz = m l² about
    the frame origin (parallel axes from a zero inertia tensor)."""
    robot = robodyn.load("rr_planar")
    names, pi = robot.standard_parameters(numeric=False)
    value = dict(zip(names, pi))
    l1, l2, m1, m2 = sp.symbols("l1 l2 m1 m2")
    assert value["m1"] == m1 and value["mx1"] == m1 * l1 and value["my1"] == 0
    assert sp.expand(value["Izz1"] - m1 * l1 ** 2) == 0
    assert sp.expand(value["Iyy2"] - m2 * l2 ** 2) == 0 and value["Ixx2"] == 0
