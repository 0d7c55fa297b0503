"""`robodyn check`: hand-written answers with known mistakes, against values derived by hand.

Right answers are the book's printed results (examples 1.5.1, 1.5.2, with the errata found
by re-deriving them applied) and a spatial RRR arm whose energy was worked out by hand
(below); each wrong answer carries one known mistake and must get its diagnosis.
"""
import json
import subprocess
import sys

import pytest
import sympy as sp

import robodyn
from robodyn.check import AnswerError

# --- the book's example 1.5.1 (RR planar), printed results -------------------------------
RR_FULL = {
    "D11": "m1*l1**2 + m2*(l1**2 + l2**2 + 2*l1*l2*cos(theta2))",
    "D12": "m2*(l2**2 + l1*l2*cos(theta2))",
    "D21": "m2*(l2**2 + l1*l2*cos(theta2))",
    "D22": "m2*l2**2",
    "C1": "-m2*l1*l2*sin(theta2)*(2*theta1_d*theta2_d + theta2_d**2)",
    "C2": "m2*l1*l2*sin(theta2)*theta1_d**2",
    "G1": "g*(m1*l1*cos(theta1) + m2*l1*cos(theta1) + m2*l2*cos(theta1 + theta2))",
    "G2": "g*m2*l2*cos(theta1 + theta2)",
    # the book's steps: h_2, A_2, B_2, link 2's share of D, the coupling matrices
    "h2": ["l1*cos(theta1) + l2*cos(theta1 + theta2)", "l1*sin(theta1) + l2*sin(theta1 + theta2)",
           0, 1],
    "A2": [["-l1*sin(theta1) - l2*sin(theta1 + theta2)", "-l2*sin(theta1 + theta2)"],
           ["l1*cos(theta1) + l2*cos(theta1 + theta2)", "l2*cos(theta1 + theta2)"], [0, 0]],
    "B2": [[0, 0], [0, 0], [1, 1]],
    "D_1": [["m1*l1**2", 0], [0, 0]],
    "D_2": [["m2*(l1**2 + l2**2 + 2*l1*l2*cos(theta2))", "m2*(l2**2 + l1*l2*cos(theta2))"],
            ["m2*(l2**2 + l1*l2*cos(theta2))", "m2*l2**2"]],
    # c^1_kj = dD_1j/dq_k - 1/2 dD_kj/dq_1; D depends on theta2 only
    "c1": [[0, 0], ["-2*m2*l1*l2*sin(theta2)", "-m2*l1*l2*sin(theta2)"]],
    "c2": [["m2*l1*l2*sin(theta2)", "m2*l1*l2*sin(theta2)/2"],
           ["-m2*l1*l2*sin(theta2)/2", 0]],
}
RR_SHORT = {
    "shorthand": True,
    "D11": "m1*l1**2 + m2*(l1**2 + l2**2 + 2*l1*l2*c2)",
    "D12": "m2*(l2**2 + l1*l2*c2)",
    "D22": "m2*l2**2",
    "C1": "-m2*l1*l2*s2*(2*theta1_d*theta2_d + theta2_d**2)",
    "C2": "m2*l1*l2*s2*theta1_d**2",
    "G1": "g*(m1*l1*c1 + m2*l1*c1 + m2*l2*c12)",
    "G2": "g*m2*l2*c12",
    "J2": [["-l1*s1 - l2*s12", "-l2*s12"], ["l1*c1 + l2*c12", "l2*c12"], [0, 0],
           [0, 0], [0, 0], [1, 1]],
    "tau2": "m2*(l2**2 + l1*l2*c2)*theta1_dd + m2*l2**2*theta2_dd + m2*l1*l2*s2*theta1_d**2"
            " + g*m2*l2*c12",
}

# --- the book's example 1.5.2 (RPP cylindrical), errata applied --------------------------
RPP = {
    "D11": "Izz1 + Izz2 + Iyy3 + m2*l1**2/4 + m3*(l1**2 + l3**2/4 - l3*d3 + d3**2)",
    "D12": 0, "D13": "-m3*l1", "D22": "m2 + m3", "D23": 0, "D33": "m3",
    "C1": "m3*(2*d3 - l3)*theta1_d*d3_d",
    "G1": 0, "G2": "g*(m2 + m3)", "G3": 0,
    "tau3": "-m3*l1*theta1_dd + m3*d3_dd + m3*(l3/2 - d3)*theta1_d**2",
}

# --- a spatial RRR arm (vertical joint 1, joints 2 and 3 horizontal), point masses m2, m3 at
# the link ends. Kinetic energy in cylindrical coordinates, r = l2 c2 + l3 c23, z = l2 s2 + l3 s23:
# T = ½ m2 (l2² c2² θ̇1² + l2² θ̇2²) + ½ m3 (r² θ̇1² + ṙ² + ż²), P = g (m2 l2 s2 + m3 z);
# C_i = Σ_j Ḋ_ij q̇_j − ½ q̇ᵀ ∂D/∂q_i q̇, G_i = ∂P/∂q_i (worked out by hand)
SPATIAL = """
name: {en: "Spatial RRR arm", tr: "Uzaysal RRR kol"}
convention: modified
gravity: [0, 0, -g]
joints:
  - {name: theta1, type: revolute, link: {mass: m1, com: [0, 0, 0], inertia: 0}}
  - {name: theta2, type: revolute, alpha: pi/2, link: {mass: m2, com: [l2, 0, 0], inertia: 0}}
  - {name: theta3, type: revolute, a: l2, link: {mass: m3, com: [l3, 0, 0], inertia: 0}}
"""
SPATIAL_ANSWERS = {
    "shorthand": True,
    "D11": "m2*l2**2*c2**2 + m3*(l2*c2 + l3*c23)**2",
    "D12": 0, "D13": 0,
    "D22": "m2*l2**2 + m3*(l2**2 + l3**2 + 2*l2*l3*c3)",
    "D23": "m3*(l3**2 + l2*l3*c3)",
    "D33": "m3*l3**2",
    "C1": "theta1_d*(-2*m2*l2**2*s2*c2*theta2_d"
          " - 2*m3*(l2*c2 + l3*c23)*(l2*s2*theta2_d + l3*s23*(theta2_d + theta3_d)))",
    "C2": "theta1_d**2*(m2*l2**2*s2*c2 + m3*(l2*c2 + l3*c23)*(l2*s2 + l3*s23))"
          " - m3*l2*l3*s3*(2*theta2_d*theta3_d + theta3_d**2)",
    "C3": "m3*l3*s23*(l2*c2 + l3*c23)*theta1_d**2 + m3*l2*l3*s3*theta2_d**2",
    "G1": 0,
    "G2": "g*(m2*l2*c2 + m3*(l2*c2 + l3*c23))",
    "G3": "g*m3*l3*c23",
}


@pytest.fixture(scope="module")
def rr():
    return robodyn.load("rr_planar").derive()


@pytest.fixture(scope="module")
def rpp():
    return robodyn.load("rpp_cylindrical").derive()


@pytest.fixture(scope="module")
def spatial():
    return robodyn.loads(SPATIAL, "spatial.yaml").derive()


def _same(text, expected):
    """Two expression texts equal as SymPy expressions (the printed term order may vary)."""
    return sp.expand(sp.sympify(text) - sp.sympify(expected)) == 0


def _verdicts(result):
    return {k: e.status for k, e in result.entries.items()}


def test_book_example_1_5_1_full_and_shorthand(rr):
    for answers in (RR_FULL, RR_SHORT):
        result = rr.check(answers)
        assert _verdicts(result) == {k: "right" for k in answers if k != "shorthand"}
        assert result.all_right and result.wrong == 0


def test_book_example_1_5_2(rpp):
    result = rpp.check(RPP)
    assert result.all_right, result.text()


def test_spatial_arm(spatial):
    result = spatial.check(SPATIAL_ANSWERS)
    assert result.all_right, result.text()
    assert result.to_json("tr")["robot"] == "Uzaysal RRR kol"


def _hint(model, key, value, **extra):
    result = model.check({key: value, **extra})
    entry = result.entries[key]
    assert entry.status == "wrong"
    return entry.hint


def test_the_books_misprinted_C1_of_example_1_5_2(rpp):
    # eq. 1.5.46 prints C1 = m3(−l3 + 2d3) d3 θ̇1: the position d3 where ḋ3 belongs
    hint = _hint(rpp, "C1", "m3*(-l3 + 2*d3)*d3*theta1_d")
    assert hint.kind == "position_for_velocity"
    assert hint.args == {"position": "d3", "velocity": "d3_d"}
    entry = rpp.check({"C1": "m3*(-l3 + 2*d3)*d3*theta1_d"}).to_json("tr")["entries"]["C1"]
    assert entry["status"] == "wrong" and "hız yerine konum" in entry["hint"]


def test_one_of_each_diagnosis(rr, rpp, spatial):
    assert _hint(rr, "D12", "-m2*(l2**2 + l1*l2*cos(theta2))").kind == "sign"
    hint = _hint(rr, "D22", "m2*l2**2/2")
    assert hint.kind == "factor" and hint.args["factor"] == "1/2"
    hint = _hint(rr, "C1", "-2*m2*l1*l2*sin(theta2)*(2*theta1_d*theta2_d + theta2_d**2)")
    assert hint.kind == "factor" and hint.args["factor"] == "2"
    hint = _hint(rr, "D11", "m2*(l1**2 + l2**2 + 2*l1*l2*cos(theta2))")
    assert hint.kind == "terms" and set(hint.args) == {"missing"}
    assert _same(hint.args["missing"], "m1*l1**2")
    hint = _hint(rr, "G2", "g*m2*l2*cos(theta1 + theta2) + g*m2*l1*cos(theta1)")
    assert hint.kind == "terms" and set(hint.args) == {"extra"}
    assert _same(hint.args["extra"], "g*l1*m2*cos(theta1)")
    hint = _hint(rr, "D12", "m2*(l2**2 + 2*l1*l2*cos(theta2))")
    (expected, given), = hint.args["weighted"]
    assert hint.kind == "terms" and _same(expected, "l1*l2*m2*cos(theta2)")
    assert _same(given, "2*l1*l2*m2*cos(theta2)")
    # the potential-energy sign (the book prints P = Σ m gᵀh): G, and G's part of τ
    assert _hint(rr, "G1", "-g*(m1*l1*cos(theta1) + m2*l1*cos(theta1)"
                           " + m2*l2*cos(theta1 + theta2))").kind == "potential_energy_sign"
    assert _hint(spatial, "G", [0, "-g*(m2*l2*cos(theta2) + m3*(l2*cos(theta2)"
                                   " + l3*cos(theta2 + theta3)))",
                                "-g*m3*l3*cos(theta2 + theta3)"]).kind == "potential_energy_sign"
    hint = _hint(rpp, "tau2", "(m2 + m3)*d2_dd - g*(m2 + m3)")
    assert hint.kind == "potential_energy_sign" and hint.args == {"part": "G2"}
    # a position where a velocity belongs: θ2 written for θ̇2 in the spatial arm's C3
    hint = _hint(spatial, "C3", "m3*l3*sin(theta2 + theta3)*(l2*cos(theta2)"
                                " + l3*cos(theta2 + theta3))*theta1_d**2"
                                " + m3*l2*l3*sin(theta3)*theta2*theta2_d")
    assert hint.kind == "position_for_velocity" and hint.args["velocity"] == "theta2_d"
    # swapped indices: c^1_12 holds c^1_21's value, c_2 transposed, joints 1, 2 exchanged
    hint = _hint(rr, "c1_12", "-2*m2*l1*l2*sin(theta2)")
    assert hint.kind == "swapped_indices" and hint.args == {"entry": "c1_21"}
    hint = _hint(rr, "c2", [["m2*l1*l2*sin(theta2)", "-m2*l1*l2*sin(theta2)/2"],
                            ["m2*l1*l2*sin(theta2)/2", 0]])
    assert hint.kind == "swapped_indices" and hint.args == {"transposed": True}
    hint = _hint(rr, "G1", "g*(m2*l2*cos(theta2) + m1*l2*cos(theta2) + m1*l1*cos(theta1 + theta2))")
    assert hint.kind == "swapped_indices" and hint.args == {"indices": "1 and 2"}
    # a torque without its Coriolis part
    hint = _hint(rpp, "tau3", "-m3*l1*theta1_dd + m3*d3_dd")
    assert hint.kind == "missing_parts" and hint.args == {"parts": "C3"}


def test_wrong_matrix_elements_are_listed(rr):
    answers = {"A2": [["-l1*sin(theta1) - l2*sin(theta1 + theta2)", "l2*sin(theta1 + theta2)"],
                      ["l1*cos(theta1) + l2*cos(theta1 + theta2)", "l2*cos(theta1 + theta2)"],
                      [0, 0]]}
    entry = rr.check(answers).entries["A2"]
    assert entry.status == "wrong" and entry.hint.kind == "elements"
    (where, hint), = entry.hint.args["elements"]
    assert where == (1, 2) and hint.kind == "sign"
    difference = entry.to_json()["difference"]
    assert [[_same(x, y) for x, y in zip(row, want)] for row, want in zip(
        difference, [["0", "2*l2*sin(theta1 + theta2)"], ["0", "0"], ["0", "0"]])] == [[True] * 2] * 3


def test_turkish_and_english_verdicts(rpp):
    answers = {"D33": "m3", "D22": "m2"}
    tr = rpp.check(answers, lang="tr").text("tr")
    assert "doğru" in tr and "yanlış" in tr and "beklenen" in tr
    en = rpp.check(answers).text("en")
    assert "right" in en and "wrong" in en


def test_bad_answers_name_the_key(rr):
    cases = {
        "D11": ({"D11": "m1*l1**2 +"}, "D11: cannot parse"),
        "unknown": ({"D11": "m1*l1**2 + x7"}, "D11: unknown name 'x7'"),
        "key": ({"Q1": "0"}, "key 'Q1'"),
        "range": ({"D13": "0"}, "key 'D13': index 3 is outside 1..2"),
        "shape": ({"A2": [[0, 0]]}, "A2: expected 3 rows of 2 values"),
        "no shorthand": ({"D12": "m2*(l2**2 + l1*l2*c2)"}, "add 'shorthand: true'"),
        "dot": ({"C2": "m2*l1*l2*sin(theta2)*theta1_dot**2"},
                "unknown name 'theta1_dot': not a joint variable or parameter of "
                "RR planar arm (textbook example 1.5.1) (derivatives are written theta1_d"),
    }
    for name, (answers, message) in cases.items():
        with pytest.raises(AnswerError, match=None) as info:
            rr.check(answers)
        assert message in str(info.value), name


def test_shorthand_refused_where_it_clashes_with_a_parameter():
    model = robodyn.loads("""
name: clash
gravity: [0, -g, 0]
joints:
  - {name: theta1, type: revolute, link: {mass: c2, com: [l1, 0, 0], inertia: 0}}
  - {name: theta2, type: revolute, a: l1, link: {mass: m2, com: [l2, 0, 0], inertia: 0}}
""").derive()
    with pytest.raises(AnswerError, match="'c2' is a name of clash and also the book's shorthand"):
        model.check({"shorthand": True, "D11": "c2*l1**2 + m2*(l1**2 + l2**2 + 2*l1*l2*c2)"})
    # without the shorthand c2 is the parameter
    assert model.check({"D11": "c2*l1**2 + m2*(l1**2 + l2**2 + 2*l1*l2*cos(theta2))"}).all_right
    prismatic = robodyn.load("rpp_cylindrical").derive()
    with pytest.raises(AnswerError, match="joint 2 \\(d2\\) is prismatic"):
        prismatic.check({"shorthand": True, "D22": "m2 + m3*c2"})


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "robodyn.cli", *args],
                          capture_output=True, text=True, timeout=120)


def test_cli_exit_status_and_json(tmp_path):
    import yaml
    right = tmp_path / "right.yaml"
    right.write_text(yaml.safe_dump(RR_SHORT), encoding="utf-8")
    done = _cli("check", "rr_planar", str(right))
    assert done.returncode == 0, done.stderr
    assert "9 right, 0 wrong" in done.stdout

    wrong = tmp_path / "wrong.yaml"
    wrong.write_text("C1: m3*(-l3 + 2*d3)*d3*theta1_d\nD33: m3\n", encoding="utf-8")
    done = _cli("check", "rpp_cylindrical", str(wrong), "--json", "--lang", "tr")
    assert done.returncode == 1, done.stderr
    out = json.loads(done.stdout)
    assert set(out) == {"robot", "entries", "right", "wrong"}
    assert (out["right"], out["wrong"]) == (1, 1)
    c1 = out["entries"]["C1"]
    assert set(c1) == {"status", "expected", "given", "difference", "hint"}
    assert c1["status"] == "wrong" and "d3_d" in c1["hint"]
    assert out["entries"]["D33"] == {"status": "right", "expected": "m3", "given": "m3",
                                     "difference": "0", "hint": None}

    bad = tmp_path / "bad.yaml"
    bad.write_text("D11: 'm1*'\n", encoding="utf-8")
    done = _cli("check", "rr_planar", str(bad))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.startswith("robodyn: error: ") and "D11" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_transforms_inertia_and_a_three_vector_h(rpp):
    # example 1.5.2's frames: 1_2T = Tz(d2), 2_3T = Rx(90°) Tx(l1) Tz(d3) (eq. 1.5.20);
    # I_1 = R I_m1 Rᵀ with R = Rz(θ1) (eq. 1.5.23); h_3 = 0_3T Δh_3, Δh_3 = [0, 0, −l3/2]
    answers = {
        "shorthand": True,
        "T1_2": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, "d2"], [0, 0, 0, 1]],
        "T2_3": [[1, 0, 0, "l1"], [0, 0, -1, "-d3"], [0, 1, 0, 0], [0, 0, 0, 1]],
        "T0_1": [["c1", "-s1", 0, 0], ["s1", "c1", 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
        "I1": [["Ixx1*c1**2 + Iyy1*s1**2", "(Ixx1 - Iyy1)*s1*c1", 0],
               ["(Ixx1 - Iyy1)*s1*c1", "Ixx1*s1**2 + Iyy1*c1**2", 0], [0, 0, "Izz1"]],
        "h3": ["l1*c1 + (d3 - l3/2)*s1", "l1*s1 - (d3 - l3/2)*c1", "d2"],
    }
    result = rpp.check(answers)
    assert result.all_right, result.text()
    with pytest.raises(AnswerError, match="T1_3 is not a link transform"):
        rpp.check({"T1_3": [[0] * 4] * 4})
