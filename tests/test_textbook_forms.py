"""The book's product forms of spatial arms, against forms derived by hand.

Two arms not in the book, written here as robot files:

- a 3R elbow arm (modified DH, α1 = π/2 on joint 2: a vertical waist, then a planar
  two-link arm), COMs at lc2, lc3 along x2, x3;
- a Stanford-type RRP arm (waist, shoulder with offset d2, radial prismatic joint),
  link 3's COM lc3 behind the frame 3 origin along z3.

The hand forms below come from the kinetic energy written in each link's frame
(derivation in the comments), not from the program; the tests check that the
printed forms equal them exactly, are no more than 1.5x their size
(sympy.count_ops), and use only sines and cosines of single joint angles and of
sums of consecutive ones (no double angles, no differences).
"""
import json
import re
import subprocess
import sys

import pytest
import sympy as sp

import robodyn
from robodyn.derive.textbook import textbook_form

ELBOW = """
name: 3R elbow arm
convention: modified
gravity: [0, 0, -g]
joints:
  - name: theta1
    type: revolute
    link: {mass: m1, com: [0, 0, 0], inertia: {xx: Ixx1, yy: Iyy1, zz: Izz1}}
  - name: theta2
    type: revolute
    alpha: pi/2
    link: {mass: m2, com: [lc2, 0, 0], inertia: {xx: Ixx2, yy: Iyy2, zz: Izz2}}
  - name: theta3
    type: revolute
    a: L2
    link: {mass: m3, com: [lc3, 0, 0], inertia: {xx: Ixx3, yy: Iyy3, zz: Izz3}}
"""

STANFORD_RRP = """
name: Stanford-type RRP arm
convention: modified
gravity: [0, 0, -g]
joints:
  - name: theta1
    type: revolute
    link: {mass: m1, com: [0, 0, 0], inertia: {xx: Ixx1, yy: Iyy1, zz: Izz1}}
  - name: theta2
    type: revolute
    alpha: -pi/2
    d: d2
    link: {mass: m2, com: [0, 0, 0], inertia: {xx: Ixx2, yy: Iyy2, zz: Izz2}}
  - name: d3
    type: prismatic
    alpha: pi/2
    link: {mass: m3, com: [0, 0, -lc3], inertia: {xx: Ixx3, yy: Iyy3, zz: Izz3}}
"""

S = sp.symbols
t1, t2, t3, d3 = S("theta1 theta2 theta3 d3")
t1d, t2d, t3d, d3d = S("theta1_d theta2_d theta3_d d3_d")
g, L2, lc2, lc3, d2 = S("g L2 lc2 lc3 d2")
m2, m3 = S("m2 m3")
Ixx2, Iyy2, Izz1, Izz2, Ixx3, Iyy3, Izz3 = S("Ixx2 Iyy2 Izz1 Izz2 Ixx3 Iyy3 Izz3")
c, s = sp.cos, sp.sin


def elbow_hand():
    """Elbow arm. x2 = [c1c2, s1c2, s2], x3 = [c1c23, s1c23, s23]; h3 = L2 x2 + lc3 x3 has
    radius r = L2 c2 + lc3 c23 from the waist axis and height z = L2 s2 + lc3 s23.
    z0 in frame 2 is [s2, c2, 0], in frame 3 [s23, c23, 0], so ω2 = θ̇1[s2, c2, 0] + θ̇2 ẑ,
    ω3 = θ̇1[s23, c23, 0] + (θ̇2 + θ̇3) ẑ; link 3's (r, z) move as a planar 2-link arm.
    P = g (m2 lc2 s2 + m3 z); C = Ḋ q̇ − ½ ∇(q̇ᵀ D q̇) with ∂r/∂θ2 = −z, ∂r/∂θ3 = −lc3 s23."""
    r = L2 * c(t2) + lc3 * c(t2 + t3)
    K2 = Ixx2 - Iyy2 - m2 * lc2**2          # the s2 c2 coefficient of ½ ∂D11/∂θ2 (link 2)
    K3 = Ixx3 - Iyy3                        # and of link 3's tensor
    D = sp.Matrix([
        [Izz1 + Ixx2 * s(t2)**2 + Iyy2 * c(t2)**2 + m2 * lc2**2 * c(t2)**2
         + Ixx3 * s(t2 + t3)**2 + Iyy3 * c(t2 + t3)**2 + m3 * r**2, 0, 0],
        [0, Izz2 + Izz3 + m2 * lc2**2 + m3 * (L2**2 + lc3**2 + 2 * L2 * lc3 * c(t3)),
         Izz3 + m3 * lc3 * (lc3 + L2 * c(t3))],
        [0, Izz3 + m3 * lc3 * (lc3 + L2 * c(t3)), Izz3 + m3 * lc3**2]])
    C = sp.Matrix([
        2 * t1d * (K2 * s(t2) * c(t2) * t2d + K3 * s(t2 + t3) * c(t2 + t3) * (t2d + t3d)
                   - m3 * r * (L2 * s(t2) * t2d + lc3 * s(t2 + t3) * (t2d + t3d))),
        -m3 * L2 * lc3 * s(t3) * (2 * t2d * t3d + t3d**2)
        - t1d**2 * (K2 * s(t2) * c(t2) + K3 * s(t2 + t3) * c(t2 + t3)
                    - m3 * r * (L2 * s(t2) + lc3 * s(t2 + t3))),
        t1d**2 * (m3 * lc3 * r - K3 * c(t2 + t3)) * s(t2 + t3) + m3 * L2 * lc3 * s(t3) * t2d**2])
    G = sp.Matrix([0, g * (m2 * lc2 * c(t2) + m3 * r), g * m3 * lc3 * c(t2 + t3)])
    return D, C, G


def stanford_hand():
    """Stanford-type RRP. w = z2 = [−s1, c1, 0], u = z3 = [c1s2, s1s2, c2], x2 = x3; link 3's
    COM is h3 = d2 w + ρ u with ρ = d3 − lc3, and ḣ3 has components ḋ3 − d2 s2 θ̇1 (u),
    ρ θ̇2 − d2 c2 θ̇1 (x2), ρ s2 θ̇1 (w). z0 in frame 2 is [−s2, −c2, 0], in frame 3
    [−s2, 0, c2]. P = g m3 ρ c2. K = Ixx2 + Ixx3 − Iyy2 − Izz3."""
    rho = d3 - lc3
    K = S("Ixx2") + Ixx3 - Iyy2 - Izz3
    D = sp.Matrix([
        [Izz1 + S("m2") * d2**2 + (S("Ixx2") + Ixx3) * s(t2)**2 + (Iyy2 + Izz3) * c(t2)**2
         + m3 * (d2**2 + rho**2 * s(t2)**2), -m3 * d2 * rho * c(t2), -m3 * d2 * s(t2)],
        [-m3 * d2 * rho * c(t2), Izz2 + Iyy3 + m3 * rho**2, 0],
        [-m3 * d2 * s(t2), 0, m3]])
    C = sp.Matrix([
        2 * (K + m3 * rho**2) * s(t2) * c(t2) * t1d * t2d + 2 * m3 * rho * s(t2)**2 * t1d * d3d
        + m3 * d2 * rho * s(t2) * t2d**2 - 2 * m3 * d2 * c(t2) * t2d * d3d,
        2 * m3 * rho * t2d * d3d - (K + m3 * rho**2) * s(t2) * c(t2) * t1d**2,
        -m3 * rho * (s(t2)**2 * t1d**2 + t2d**2)])
    G = sp.Matrix([0, -g * m3 * rho * s(t2), g * m3 * c(t2)])
    return D, C, G


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    d = tmp_path_factory.mktemp("arms")
    out = {}
    for name, text in (("elbow", ELBOW), ("stanford_rrp", STANFORD_RRP)):
        (d / f"{name}.yaml").write_text(text)
        robot = robodyn.load(str(d / f"{name}.yaml"))
        out[name] = (d / f"{name}.yaml", robot, robot.derive())
    return out


HAND = {"elbow": elbow_hand, "stanford_rrp": stanford_hand}


def _trig_args_ok(e, robot) -> list[str]:
    """Sine/cosine arguments that are not a single joint angle or a consecutive sum."""
    revolute = [q for q, j in zip(robot.q, robot.joints) if j.type == "revolute"]
    bad = []
    for f in sp.sympify(e).atoms(sp.sin, sp.cos):
        terms = sp.Add.make_args(f.args[0])
        idx = sorted(revolute.index(t) if t in revolute else -99 for t in terms)
        if -99 in idx or idx != list(range(idx[0], idx[0] + len(idx))):
            bad.append(str(f))
    return bad


def _entries(model):
    n = model.n
    P = model.polys
    for i in range(n):
        for j in range(i, n):
            yield ("D", i, j), P["D"][i][j], model.D[i, j]
        yield ("C", i, 0), P["C"][i][0], model.C[i]
        yield ("G", i, 0), P["G"][i][0], model.G[i]


@pytest.mark.parametrize("name", ["elbow", "stanford_rrp"])
def test_textbook_forms_equal_the_hand_forms(models, name):
    _, robot, model = models[name]
    D, C, G = HAND[name]()
    hand = {"D": D, "C": C, "G": G}
    group = robot.inertial_symbols
    for (kind, i, j), poly, _ in _entries(model):
        form = textbook_form(poly, group)
        expected = hand[kind][i, j]
        # exact: the printed form converted back to the exact algebra minus the model is zero
        assert (poly.ctx.poly(form) - poly).is_zero(), (kind, i, j, form)
        assert (poly.ctx.poly(expected) - poly).is_zero(), ("hand form wrong", kind, i, j)
        assert sp.count_ops(form) <= 1.5 * sp.count_ops(expected) + 1, (kind, i, j, form)
        assert not _trig_args_ok(form, robot), (kind, i, j, form)


def test_elbow_d11_reads_as_the_book_writes_it(models):
    _, robot, model = models["elbow"]
    form = textbook_form(model.polys["D"][0][0], robot.inertial_symbols)
    r = L2 * c(t2) + lc3 * c(t2 + t3)
    assert m3 * r**2 in sp.Add.make_args(form)           # the perfect square, not expanded
    assert Ixx2 * s(t2)**2 in sp.Add.make_args(form)
    assert sp.count_ops(form) <= 33


@pytest.mark.parametrize("name", ["elbow", "stanford_rrp"])
def test_every_printed_result_is_in_textbook_form(models, name):
    path, robot, model = models[name]
    data = model.to_json()
    texts = [x for row in data["D"] for x in row] + data["C"] + data["G"] + data["tau"]
    texts += [x for row in data["coriolis_matrix"] for x in row]
    locals_ = {s.name: s for s in robot.parameters + robot.q + robot.qd + robot.qdd}
    expected = list(model.tau)
    for k, text in enumerate(texts):
        e = sp.sympify(text, locals=locals_)
        assert not _trig_args_ok(e, robot), text
        assert "*(1)" not in text and "(1/2 + " not in text
    for i, text in enumerate(data["tau"]):
        e = sp.sympify(text, locals=locals_)
        ctx = model.polys["D"][0][0].ctx
        assert (ctx.poly(e) - ctx.poly(expected[i])).is_zero()
    # the terminal prints τ too, in the same forms
    term = str(model)
    assert "tau1 = " in term and "tau3 = " in term
    # step matrices: 0_3T of the elbow is cθ1 cθ23, never ½(c(−θ1+θ2+θ3) + cθ123)
    tex = robodyn.report.render(model, "en", "md") if hasattr(robodyn, "report") else None
    if tex is None:
        from robodyn.report import render
        tex = render(model, "en", "md")
    if name == "elbow":
        assert r"c\theta_{1} c\theta_{23}" in tex
    assert "2 \\theta" not in tex and r"\left(- \theta" not in tex


def test_operation_counts_shrink(models):
    """D + C + G in textbook form against the Fourier form the engine keeps."""
    for name in ("elbow", "stanford_rrp"):
        _, robot, model = models[name]
        before = after = 0
        for _, poly, engine in _entries(model):
            before += sp.count_ops(engine)
            after += sp.count_ops(textbook_form(poly, robot.inertial_symbols))
        assert after < before, (name, before, after)


def test_sympy_input_and_matrices():
    e = sp.Rational(1, 2) * (c(-t1 + t2 + t3) + c(t1 + t2 + t3))
    assert textbook_form(e) == c(t1) * c(t2 + t3)
    M = textbook_form(sp.Matrix([[1 - c(2 * t2), sp.sign(t1d)]]))
    assert M[0, 0] == 2 * s(t2)**2 and M[0, 1] == sp.sign(t1d)


def test_cli_terminal_and_json(models, tmp_path):
    path, robot, model = models["elbow"]
    run = subprocess.run([sys.executable, "-m", "robodyn.cli", "derive", str(path)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "tau1 = " in run.stdout and "cos(2*" not in run.stdout
    run = subprocess.run([sys.executable, "-m", "robodyn.cli", "derive", str(path), "--json"],
                         capture_output=True, text=True)
    data = json.loads(run.stdout)
    assert not re.search(r"(sin|cos)\(2\*", run.stdout)
    assert data["D"][0][0].count("cos") + data["D"][0][0].count("sin") <= 8


def test_eval_text_prints_numbers_as_written():
    from robodyn.cli.evaluate import eval_text, snap
    robot = robodyn.load("rr_planar")
    out = {"route": "symbolic", "q": [0.0, -0.0], "qd": [0.0, 0.0], "qdd": [0.0, 0.0],
           "tau": [16.0884, 7e-15], "C": [-0.0, 0.0], "G": [16.0884, 3.5316],
           "friction": [0.0, 0.0], "D": [[0.908, 0.252], [0.252, 0.108000000000000]]}
    text = eval_text(robot, out)
    assert "e-15" not in text and " -0 " not in text + " " and "0.108" in text
    assert "0.108000" not in text
    # the snap stays within 1e-13 of the row's size and leaves real numbers alone
    row = snap([3.0, 5e-13, -1e-14, -0.0], 1e-13)
    assert list(row) == [3.0, 5e-13, 0.0, 0.0] and str(row[3]) == "0.0"


@pytest.mark.slow
def test_six_joint_report_shows_readable_closed_forms():
    """PUMA 560 (recursive report): the wrist entries in closed form. By hand: joint 6 turns
    only link 6, about its own z axis through its COM, so D66 = I6zz; z4 · z6 = cθ5 for the
    wrist's α = ∓π/2, so D46 = I6zz cθ5."""
    from robodyn.report import render
    model = robodyn.load("puma560").derive(method="recursive")
    md = render(model, "en", "md")
    closed = md.split("## Closed forms")[1]
    assert r"D_{66} &= I_{zz_{6}}" in closed
    assert r"D_{46} &= I_{zz_{6}} c\theta_{5}" in closed
    assert "too long to read in closed form" in closed and r"$\tau_{1}$ (" in closed
