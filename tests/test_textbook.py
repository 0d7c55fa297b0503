"""The book's worked examples, reproduced symbolically.

Expected values are the book's printed results (examples 1.5.1, 1.5.2), with
the errata (found by re-deriving the examples by hand) applied, typed in here.
Each difference must simplify to zero with SymPy's own simplifier.
"""
from pathlib import Path

import pytest
import sympy as sp

import robodyn

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
R = {}
sin, cos = sp.sin, sp.cos


def is_zero(e) -> bool:
    return sp.simplify(sp.expand_trig(sp.expand(e))) == 0


def assert_same(actual, expected):
    assert is_zero(actual - expected), f"\n  got      {actual}\n  expected {expected}"


@pytest.fixture(scope="module")
def rr():
    return robodyn.load(EXAMPLES / "rr_planar.yaml").derive()


@pytest.fixture(scope="module")
def rpp():
    return robodyn.load(EXAMPLES / "rpp_cylindrical.yaml").derive()


# -- example 1.5.1: RR planar arm -------------------------------------------
th1, th2, l1, l2, m1, m2, g = sp.symbols("theta1 theta2 l1 l2 m1 m2 g", **R)
th1d, th2d, th1dd, th2dd = sp.symbols("theta1_d theta2_d theta1_dd theta2_dd", **R)


def test_rr_mass_matrix(rr):
    assert_same(rr.D[0, 0], m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * cos(th2)))
    assert_same(rr.D[0, 1], m2 * (l2**2 + l1 * l2 * cos(th2)))
    assert_same(rr.D[1, 0], m2 * (l2**2 + l1 * l2 * cos(th2)))
    assert_same(rr.D[1, 1], m2 * l2**2)


def test_rr_coriolis_and_gravity(rr):
    assert_same(rr.C[0], -m2 * l1 * l2 * sin(th2) * (2 * th1d * th2d + th2d**2))
    assert_same(rr.C[1], m2 * l1 * l2 * sin(th2) * th1d**2)
    assert_same(rr.G[0], g * (m1 * l1 * cos(th1) + m2 * l1 * cos(th1) + m2 * l2 * cos(th1 + th2)))
    assert_same(rr.G[1], g * m2 * l2 * cos(th1 + th2))


def test_rr_torques_1_5_18_and_1_5_19(rr):
    s2, c2, c12 = sin(th2), cos(th2), cos(th1 + th2)
    tau1 = ((m1 * l1**2 + m2 * (l2**2 + l1**2 + 2 * l1 * l2 * c2)) * th1dd
            + m2 * (l2**2 + l1 * l2 * c2) * th2dd
            - 2 * m2 * l1 * l2 * s2 * th1d * th2d - m2 * l1 * l2 * s2 * th2d**2
            + g * (m1 * l1 * cos(th1) + m2 * l1 * cos(th1) + m2 * l2 * c12))
    tau2 = (m2 * (l2**2 + l1 * l2 * c2) * th1dd + m2 * l2**2 * th2dd
            + m2 * l1 * l2 * s2 * th1d**2 + g * m2 * l2 * c12)
    assert_same(rr.tau[0], tau1)
    assert_same(rr.tau[1], tau2)


def test_rr_coupling_matrices_1_5_13(rr):
    """c_1 and c_2 as printed (row k, column j)."""
    s = m2 * l1 * l2 * sin(th2)
    c1 = rr.derivation.get("coupling_matrix", 1).value
    c2 = rr.derivation.get("coupling_matrix", 2).value
    for actual, expected in zip(c1, [0, 0, -2 * s, -s]):
        assert_same(actual, expected)
    for actual, expected in zip(c2, [s, s / 2, -s / 2, 0]):
        assert_same(actual, expected)


def test_rr_intermediate_steps(rr):
    """h_2 (1.5.9), J_2 (1.5.10) and the link shares D(θ1), D(θ2) (1.5.11)."""
    d = rr.derivation
    h2 = d.get("com_base", 2).value
    assert_same(h2[0], l2 * cos(th1 + th2) + l1 * cos(th1))
    assert_same(h2[1], l2 * sin(th1 + th2) + l1 * sin(th1))
    A2 = d.get("jacobian", 2).parts["A"]
    assert_same(A2[0, 0], -l2 * sin(th1 + th2) - l1 * sin(th1))
    assert_same(A2[0, 1], -l2 * sin(th1 + th2))
    assert_same(A2[1, 1], l2 * cos(th1 + th2))
    B2 = d.get("jacobian", 2).parts["B"]
    assert list(B2) == [0, 0, 0, 0, 1, 1]
    share1 = d.get("mass_share", 1).value
    assert_same(share1[0, 0], m1 * l1**2)
    assert all(is_zero(x) for x in list(share1)[1:])
    share2 = d.get("mass_share", 2).value
    assert_same(share2[1, 1], m2 * l2**2)
    # link transform 1_2T is the link's own (translation (l1, 0, 0)), see erratum
    T12 = d.get("link_transform", 2).value
    assert list(T12[:3, 3]) == [l1, 0, 0]
    T02 = d.get("base_transform", 2).value
    assert_same(T02[0, 3], l1 * cos(th1))
    assert_same(T02[0, 0], cos(th1 + th2))


def test_rr_gravity_axis_terms_1_5_14(rr):
    """Gravity along -y: only Y_i terms, Y_1 = g(m1 l1 c1 + m2 l1 c1 + m2 l2 c12)."""
    axes = {s.index: s for s in rr.derivation.all("gravity_axis")}
    assert set(axes) == {(1, 2), (2, 2)}
    assert axes[(1, 2)].parts["axis"] == "Y"
    assert_same(axes[(1, 2)].value,
                g * (m1 * l1 * cos(th1) + m2 * l1 * cos(th1) + m2 * l2 * cos(th1 + th2)))
    assert_same(axes[(2, 2)].value, g * m2 * l2 * cos(th1 + th2))


def test_rr_compact_form(rr):
    """The closed forms stay compact: the book's D11 has a handful of terms."""
    assert sp.count_ops(rr.D[0, 0]) <= 14
    assert sp.count_ops(rr.G[0]) <= 16


# -- example 1.5.2: RPP cylindrical robot ------------------------------------
d2, d3, l3, m3 = sp.symbols("d2 d3 l3 m3", **R)
Izz1, Izz2, Iyy3 = sp.symbols("Izz1 Izz2 Iyy3", **R)
d2d, d3d, d2dd, d3dd = sp.symbols("d2_d d3_d d2_dd d3_dd", **R)


def test_rpp_mass_matrix(rpp):
    expected = sp.Matrix([
        [Izz1 + Izz2 + Iyy3 + m2 * l1**2 / 4 + m3 * (l1**2 + l3**2 / 4 - l3 * d3 + d3**2), 0, -m3 * l1],
        [0, m2 + m3, 0],
        [-m3 * l1, 0, m3]])
    for actual, exp in zip(rpp.D, expected):
        assert_same(actual, exp)


def test_rpp_coriolis_gravity_1_5_46(rpp):
    # erratum: the book prints d3 for the velocity d3_d in C1
    assert_same(rpp.C[0], m3 * (2 * d3 - l3) * th1d * d3d)
    assert_same(rpp.C[1], 0)
    assert_same(rpp.C[2], m3 * (l3 / 2 - d3) * th1d**2)
    assert_same(rpp.G[0], 0)
    assert_same(rpp.G[1], g * (m2 + m3))
    assert_same(rpp.G[2], 0)


def test_rpp_torques_including_tau3(rpp):
    c = Izz1 + Izz2 + Iyy3 + m2 * l1**2 / 4 + m3 * (l1**2 + l3**2 / 4 - l3 * d3 + d3**2)
    assert_same(rpp.tau[0], c * th1dd - m3 * l1 * d3dd + m3 * (2 * d3 - l3) * th1d * d3d)
    assert_same(rpp.tau[1], (m2 + m3) * d2dd + g * (m2 + m3))
    # τ3, which the book leaves out
    assert_same(rpp.tau[2], -m3 * l1 * th1dd + m3 * d3dd + m3 * (l3 / 2 - d3) * th1d**2)


def test_rpp_steps(rpp):
    d = rpp.derivation
    # eq. 1.5.34: h_3
    h3 = d.get("com_base", 3).value
    assert_same(h3[0], -l3 / 2 * sin(th1) + l1 * cos(th1) + d3 * sin(th1))
    assert_same(h3[1], l3 / 2 * cos(th1) + l1 * sin(th1) - d3 * cos(th1))
    assert_same(h3[2], d2)
    # eq. 1.5.20: 2_3T
    T23 = d.get("link_transform", 3).value
    assert T23 == sp.Matrix([[1, 0, 0, l1], [0, 0, -1, -d3], [0, 1, 0, 0], [0, 0, 0, 1]])
    # eq. 1.5.33: I_3 (3,3) entry is Iyy3
    assert_same(d.get("inertia_base", 3).value[2, 2], Iyy3)
    # ξ: revolute then two prismatic
    assert [s.parts["xi"] for s in d.all("joint_axis")] == [1, 0, 0]
    # eq. 1.5.38 and 1.5.42: c_1 and c_3
    c1 = d.get("coupling_matrix", 1).value
    assert_same(c1[2, 0], m3 * (2 * d3 - l3))
    assert sum(1 for x in c1 if not is_zero(x)) == 1
    c3 = d.get("coupling_matrix", 3).value
    assert_same(c3[0, 0], m3 * (l3 / 2 - d3))
    assert sum(1 for x in c3 if not is_zero(x)) == 1
    assert all(is_zero(x) for x in d.get("coupling_matrix", 2).value)
