"""Reports in the book's notation: the printer, the three formats, both languages.

The expected strings are written by hand from the textbook's printed forms
(Bingül & Küçük, examples 1.5.1 and 1.5.2), not produced by the printer.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
import sympy as sp

import robodyn
from test_textbook_forms import ELBOW, STANFORD_RRP
from tools import require
from robodyn.derive.model import DynamicModel
from robodyn.derive.steps import Derivation
from robodyn.report import render, write
from robodyn.report.notation import latex, model_latex

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ("rr_planar", "rpp_cylindrical", "rrp_scara")


@pytest.fixture(scope="module")
def models():
    """Each example derived once for the whole module."""
    return {name: robodyn.load(ROOT / "examples" / f"{name}.yaml").derive() for name in EXAMPLES}


@pytest.fixture(scope="module")
def reports(models):
    """render() of each example, language and format, computed on first use."""
    cache: dict = {}

    def get(name, lang, fmt):
        key = (name, lang, fmt)
        if key not in cache:
            cache[key] = render(models[name], lang=lang, fmt=fmt)
        return cache[key]
    return get


# -- the notation printer ---------------------------------------------------------

t1, t2, t3 = sp.symbols("theta1 theta2 theta3")
l1, l2, m2 = sp.symbols("l1 l2 m2")


@pytest.mark.parametrize("expr, expected", [
    (sp.cos(t1), r"c\theta_{1}"),
    (sp.sin(t1 + t2), r"s\theta_{12}"),
    (sp.cos(t1 + t2 + t3), r"c\theta_{123}"),
    (sp.cos(t1) ** 2, r"c^{2}\theta_{1}"),
    (sp.sin(t2) ** 2, r"s^{2}\theta_{2}"),
    (sp.cos(t1 - t2), r"c\left(\theta_{1} - \theta_{2}\right)"),
    (sp.Symbol("theta1_d"), r"\dot{\theta}_{1}"),
    (sp.Symbol("theta1_dd"), r"\ddot{\theta}_{1}"),
    (sp.Symbol("d3_d"), r"\dot{d}_{3}"),
    (sp.Symbol("d2_dd"), r"\ddot{d}_{2}"),
    (sp.Symbol("theta2_d") ** 2, r"\dot{\theta}_{2}^{2}"),
    (l1, "l_{1}"),
    (m2, "m_{2}"),
    (sp.Symbol("Izz1"), "I_{zz_{1}}"),
    (sp.Symbol("Iyy3"), "I_{yy_{3}}"),
    (sp.Symbol("Ixx2"), "I_{xx_{2}}"),
    (sp.Symbol("Iz1"), "I_{z_{1}}"),
    (sp.Symbol("alpha"), r"\alpha"),
    (sp.Symbol("beta"), r"\beta"),
    (sp.Symbol("lambda"), r"\lambda"),
    (sp.Symbol("alpha2"), r"\alpha_{2}"),
    (sp.Symbol("g"), "g"),
    (sp.Symbol("lc1"), "l_{c1}"),
    # products in the book's order: masses, lengths, trig, velocities
    (-l1 * l2 * m2 * sp.sin(t2) * sp.Symbol("theta1_d") ** 2,
     r"- m_{2} l_{1} l_{2} s\theta_{2} \dot{\theta}_{1}^{2}"),
    (l1 * l2 * m2 * sp.sin(t2) / 2, r"\frac{1}{2} m_{2} l_{1} l_{2} s\theta_{2}"),
    (l1 / 2, r"\frac{l_{1}}{2}"),
    (sp.pi / 2, r"\frac{\pi}{2}"),
    (-(l1 * sp.sin(t1) + l2 * sp.sin(t1 + t2)), r"- l_{1} s\theta_{1} - l_{2} s\theta_{12}"),
    (sp.Matrix([[sp.cos(t1), -sp.sin(t1)], [sp.sin(t1), sp.cos(t1)]]),
     r"\begin{bmatrix}c\theta_{1} & - s\theta_{1}\\s\theta_{1} & c\theta_{1}\end{bmatrix}"),
])
def test_book_notation(expr, expected):
    assert latex(expr) == expected


def test_joint_angles_come_from_the_robot(models):
    robot = models["rpp_cylindrical"].robot
    th1, d2 = robot.q[0], robot.q[1]
    assert latex(sp.cos(th1), robot) == r"c\theta_{1}"
    # a parameter is not a joint angle: no compact form
    assert latex(sp.cos(robot.symbol("l1")), robot) == r"c\left(l_{1}\right)"
    assert latex(robot.qd[1] * d2, robot) == r"d_{2} \dot{d}_{2}"


def test_model_latex_is_one_display_block(models):
    for name, model in models.items():
        tex = model_latex(model)
        assert tex.startswith(r"\begin{aligned}") and tex.endswith(r"\end{aligned}")
        assert tex.count(r"\begin{") == tex.count(r"\end{")
        assert "$" not in tex
        for i in range(model.n):
            assert r"\tau_{%d}" % (i + 1) in tex
        assert model._repr_latex_().startswith("$\\displaystyle \\begin{aligned}")


# -- Markdown ---------------------------------------------------------------------

HEADINGS = {
    "en": ["## Robot", "## Kinematics", "## Mass matrix", "## Velocity coupling matrices",
           "## Coriolis and centrifugal forces", "## Gravity", "## Friction",
           "## Joint torques", "## Summary", "### Link 1"],
    "tr": ["## Robot", "## Kinematik", "## Kütle matrisi", "## Hız bağlaşım matrisleri",
           "## Coriolis ve merkezkaç kuvvet vektörü", "## Yerçekimi vektörü", "## Sürtünme",
           "## Tork ifadeleri", "## Özet", "### 1. bağ"],
}
# the book's symbols, as the book prints them
BOOK_SYMBOLS = [r"{}^{0}_{1}T", r"{}^{1}_{2}T", r"{}^{0}_{2}T", r"\Delta h_{1}", r"I_{m1}",
                r"I_{1} &= {}^{0}_{1}R", r"h_{1} &= {}^{0}_{1}T", r"z^{1}", r"\xi_{1}",
                r"J_{1} = \begin{bmatrix} A_{1} \\ B_{1} \end{bmatrix}", r"A_{1} =", r"B_{1} =",
                r"D_{11}", r"c^{1}_{", r"c_{1} =", r"C(q,\dot{q})", r"G(q)",
                r"b(\dot{q})", r"\tau_{1}", r"\tau_{2}"]


@pytest.mark.parametrize("lang", ["en", "tr"])
@pytest.mark.parametrize("name", EXAMPLES)
def test_markdown_headings_and_symbols(reports, name, lang):
    md = reports(name, lang, "md")
    for h in HEADINGS[lang]:
        assert "\n" + h in md, h
    for sym in BOOK_SYMBOLS:
        assert sym in md, sym
    # math only in $$ blocks on their own lines, or inline $...$; balanced
    assert md.count("$$") % 2 == 0
    for block in re.findall(r"\$\$\n(.*?)\n\$\$", md, re.S):
        assert "\n" not in block
        assert block.count(r"\begin{") == block.count(r"\end{")
        assert block.count(r"\left") == block.count(r"\right")


def test_markdown_rr_planar_matches_example_1_5_1(reports):
    md = reports("rr_planar", "en", "md")
    # D(θ1) + D(θ2) and its elements (book eq. 1.5.12)
    assert r"D(q) = D(\theta_{1}) + D(\theta_{2})" in md
    assert (r"D_{11} &= m_{1} l_{1}^{2} + m_{2} \left(l_{1}^{2} + 2 l_{1} l_{2} c\theta_{2}"
            r" + l_{2}^{2}\right)") in md
    assert r"D_{22} &= m_{2} l_{2}^{2}" in md
    # velocity coupling (eq. 1.5.13 and c_2)
    assert (r"c^{1}_{21} &= \frac{\partial}{\partial \theta_{2}} D_{11} - \frac{1}{2} "
            r"\frac{\partial}{\partial \theta_{1}} D_{21} = - 2 m_{2} l_{1} l_{2} s\theta_{2}") in md
    assert r"c^{2}_{12} &= " in md and r"= \frac{1}{2} m_{2} l_{1} l_{2} s\theta_{2}" in md
    assert "The other elements are zero." in md
    # gravity along y (eq. 1.5.14, 1.5.16)
    assert r"Y_{1} &= -\left[- g \left(m_{1} A^{1}_{21} + m_{2} A^{2}_{21}\right)\right]" in md
    assert r"g \left(m_{1} l_{1} c\theta_{1} + m_{2} \left(l_{1} c\theta_{1} + l_{2} c\theta_{12}\right)\right)" in md
    assert r"Y_{2} &= " in md and r"g m_{2} l_{2} c\theta_{12}" in md
    # the torques (eq. 1.5.18, 1.5.19)
    assert r"- \left[2 m_{2} l_{1} l_{2} s\theta_{2}\right] \dot{\theta}_{1} \dot{\theta}_{2}" in md
    assert r"\left[m_{2} l_{2}^{2}\right] \ddot{\theta}_{2}" in md
    assert r"\left[m_{2} l_{1} l_{2} s\theta_{2}\right] \dot{\theta}_{1}^{2}" in md


def test_markdown_rpp_matches_example_1_5_2(reports):
    md = reports("rpp_cylindrical", "tr", "md")
    assert r"D(q) = D(\theta_{1}) + D(d_{2}) + D(d_{3})" in md
    for sym in (r"I_{zz_{1}}", r"I_{zz_{2}}", r"I_{yy_{3}}", r"\dot{d}_{3}", r"\ddot{d}_{3}"):
        assert sym in md
    assert r"D_{13} &= - m_{3} l_{1}" in md
    assert r"D_{22} &= m_{2} + m_{3}" in md
    # c^1_31 = m3(2 d3 - l3) (eq. 1.5.38), C1 = m3(2 d3 - l3) θ̇1 ḋ3 (erratum of 1.5.46)
    assert r"c^{1}_{31}" in md and r"m_{3} \left(2 d_{3} - l_{3}\right)" in md
    assert r"m_{3} \left(2 d_{3} - l_{3}\right) \dot{d}_{3} \dot{\theta}_{1}" in md
    assert r"Z_{2} &= " in md and r"g \left(m_{2} + m_{3}\right)" in md
    assert "Bütün elemanlar sıfırdır." in md            # c_2 = 0 (eq. 1.5.40)
    assert "Diğer elemanlar sıfırdır." in md
    # τ3 = -[m3 l1] θ̈1 + m3 d̈3 + ... (the book stops after τ2)
    assert r"\tau_{3} &= - \left[m_{3} l_{1}\right] \ddot{\theta}_{1} + m_{3} \ddot{d}_{3}" in md


TURKISH_TERMS = ["İleri yön kinematik matrisleri", "kütle merkezi", "atalet tensörü",
                 "ana koordinat sistemine göre", "Jakobiyen matrisi", "Kütle matrisi",
                 "manipülatör atalet tensörü", "hız bağlaşım matrisi",
                 "Coriolis ve merkezkaç kuvvet vektörü", "Yerçekimi vektörü", "yerçekimi ivmesi",
                 "sürtünme", "tork ifadesi", "dönel", "prizmatik", "eklem tip değişkeni",
                 "uç işlevcisi", "eyleyici", "doğrusal", "açısal hızlardan kaynaklanan"]


def test_turkish_report_uses_the_books_terms(reports):
    md = reports("rpp_cylindrical", "tr", "md") + reports("rr_planar", "tr", "md")
    for term in TURKISH_TERMS:
        assert term in md, term
    assert "The other elements" not in md and "Mass matrix" not in md


# -- LaTeX ------------------------------------------------------------------------

def _pdflatex():
    return require(("pdflatex",), "ROBODYN_ALLOW_NO_LATEX",
                   "texlive-latex-base texlive-latex-recommended texlive-lang-european")


@pytest.mark.parametrize("lang", ["en", "tr"])
@pytest.mark.parametrize("name", EXAMPLES)
def test_latex_compiles(reports, tmp_path, name, lang):
    tex = reports(name, lang, "tex")
    assert tex.startswith("\\documentclass")
    assert "\\usepackage[utf8]{inputenc}" in tex and "\\usepackage[T1]{fontenc}" in tex
    assert tex.rstrip().endswith("\\end{document}")
    exe = _pdflatex()
    src = tmp_path / f"{name}_{lang}.tex"
    src.write_text(tex, encoding="utf-8")
    run = subprocess.run([exe, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape",
                          src.name], cwd=tmp_path, capture_output=True, timeout=120)
    # pdflatex writes 8-bit (T1) bytes for non-ASCII text: read its log as Latin-1, never UTF-8
    log = (tmp_path / f"{name}_{lang}.log").read_text(encoding="latin-1")
    assert run.returncode == 0, log[-3000:]
    assert (tmp_path / f"{name}_{lang}.pdf").stat().st_size > 10_000
    assert "Undefined control sequence" not in log
    # nothing noticeably wider than the text (wide formulas are shrunk by \rdmath)
    for width in re.findall(r"Overfull \\hbox \(([\d.]+)pt too wide\)", log):
        assert float(width) < 10, width


# -- HTML -------------------------------------------------------------------------

@pytest.mark.parametrize("lang", ["en", "tr"])
@pytest.mark.parametrize("name", EXAMPLES)
def test_html_is_self_contained_mathml(reports, name, lang):
    page = reports(name, lang, "html")
    assert page.startswith("<!DOCTYPE html>")
    assert f'<html lang="{lang}">' in page
    assert "<math" in page and 'display="block"' in page
    for bad in ("<script", "http", "<link", "@import", "url(", "src="):
        assert bad not in page, bad
    # every formula converted: no LaTeX left over inside the MathML
    for m in re.findall(r"<math.*?</math>", page, re.S):
        assert "\\" not in m, m[:300]
        assert "<mi>&amp;</mi>" not in m
    assert "<mmultiscripts>" in page            # the book's {}^{0}_{1}T prescripts
    assert "<style>" in page


# -- formats, languages, files --------------------------------------------------------

def test_write_infers_the_format(models, tmp_path):
    model = models["rr_planar"]
    for suffix, marker in ((".md", "# "), (".tex", "\\documentclass"), (".html", "<!DOCTYPE")):
        path = write(model, tmp_path / f"report{suffix}", lang="tr")
        assert path.read_text(encoding="utf-8").startswith(marker)
    with pytest.raises(ValueError):
        render(model, fmt="docx")
    with pytest.raises(ValueError):
        render(model, lang="de")


def test_unknown_kinds_fall_back_to_a_generic_heading(models, monkeypatch):
    """A future method's steps (e.g. Newton-Euler's) render without special code."""
    real = models["rr_planar"]
    robot = real.robot
    rec = Derivation(robot, "newton-euler")
    w1 = sp.ImmutableMatrix([0, 0, robot.qd[0]])
    rec.add("spatial_twist", 1, w1)          # kinds no language table knows
    rec.add("contact_force", 2, sp.ImmutableMatrix([robot.symbol("m2") * robot.symbol("g"), 0, 0]))
    rec.add("mass_matrix", (), real.D)
    rec.add("coriolis_vector", (), real.C)
    rec.add("gravity", (), real.G)
    for i in range(robot.n):
        rec.add("torque", i + 1, real.tau[i])
    model = DynamicModel(robot, "newton-euler", real.D, real.C, real.N, real.G, real.b,
                         derivation=rec)
    md = render(model, "en", "md")
    assert "Newton-Euler method" in md
    assert "## Derivation steps" in md
    assert r"**spatial\_twist (1).**" in md and r"**contact\_force (2).**" in md   # _ escaped
    assert r"\dot{\theta}_{1}" in md and r"g m_{2}" in md
    assert r"D(q) = \begin{bmatrix}" in md               # no mass shares: just D
    assert r"\tau_{2} &=" in md
    assert r"\textbf{spatial\_twist (1).}" in render(model, "tr", "tex")
    assert "<strong>spatial_twist (1).</strong>" in render(model, "tr", "html")
    # one table entry per language gives the kind its own heading
    from robodyn.report.lang import en
    monkeypatch.setitem(en.KINDS, "spatial_twist",
                        {"heading": "Twist of link %(i)s",
                         "text": "The twist $\\nu_{%(i)s}$:"})
    md = render(model, "en", "md")
    assert "**Twist of link 1.** The twist $\\nu_{1}$:" in md


# -- Newton-Euler reports ------------------------------------------------------------

NE_SECTIONS = {
    "en": ["## Outward recursion", "## Inward recursion"],
    "tr": ["## Dışa doğru (ileri) yineleme", "## İçe doğru (geri) yineleme"],
}
# ω_i, ω̇_i, v̇_i, v̇_ci, F_i, N_i (outward) and f_i, n_i (inward), each before its vector
NE_SYMBOLS = [r"\omega_{1} = \begin{bmatrix}", r"\dot{\omega}_{1} = \begin{bmatrix}",
              r"\dot{v}_{1} = \begin{bmatrix}", r"\dot{v}_{c1} = \begin{bmatrix}",
              r"F_{1} = \begin{bmatrix}", r"N_{1} = \begin{bmatrix}",
              r"f_{2} = \begin{bmatrix}", r"n_{2} = \begin{bmatrix}",
              r"f_{1} = \begin{bmatrix}", r"n_{1} = \begin{bmatrix}"]
NE_TEXTS = {
    "en": ["with the recursive Newton-Euler method", "the coefficients of $\\ddot{q}$",
           "the terms of $\\tau$ with the joint velocities", "the rest of $\\tau$"],
    "tr": ["yinelemeli Newton-Euler yöntemiyle", "$\\ddot{q}$'nun katsayıları",
           "eklem hızlarını içeren", "geri kalan kısmıdır"],
}
LAGRANGE_ONLY = ["c^{i}_{kj}", "sum of the links", "A^{j}_{ki}", "Lagrange-Euler chapter",
                 "Lagrange-Euler yönteminin", "matrislerinin toplanmasıyla"]


@pytest.fixture(scope="module")
def ne_models():
    return {name: robodyn.load(ROOT / "examples" / f"{name}.yaml").derive(method="newton-euler")
            for name in ("rr_planar", "rpp_cylindrical")}


@pytest.mark.parametrize("lang", ["en", "tr"])
@pytest.mark.parametrize("name", ["rr_planar", "rpp_cylindrical"])
def test_newton_euler_report_symbols_sections_and_texts(ne_models, name, lang):
    md = render(ne_models[name], lang, "md")
    for sym in NE_SYMBOLS:
        assert sym in md, sym
    for h in NE_SECTIONS[lang]:
        assert "\n" + h + "\n" in md, h
    assert "## Derivation steps" not in md and "## Türetme adımları" not in md
    # outward before inward, both before the mass matrix
    out, inw = (md.index("\n" + h + "\n") for h in NE_SECTIONS[lang])
    assert out < md.index(r"\omega_{1} =") < inw < md.index(r"f_{1} =")
    assert inw < md.index("\n## " + ("Mass matrix" if lang == "en" else "Kütle matrisi"))
    for text in NE_TEXTS[lang]:
        assert text in md, text
    for text in LAGRANGE_ONLY:
        assert text not in md, text
    # the texts write joint velocities as the equations do
    assert r"\dot{\theta_{" not in md and r"\ddot{\theta_{" not in md and r"\dot{d_{" not in md
    assert r"\xi_{1} \dot{\theta}_{1} \hat{z}" in md
    assert r"\ddot{\theta}_{1} \hat{z}" in md
    if name == "rpp_cylindrical":
        assert r"\xi_{2} \dot{d}_{2} \hat{z}" in md


@pytest.mark.parametrize("lang", ["en", "tr"])
def test_newton_euler_report_other_formats(ne_models, lang):
    model = ne_models["rr_planar"]
    tex = render(model, lang, "tex")
    assert "\\section{%s}" % ("Outward recursion" if lang == "en"
                              else "Dışa doğru (ileri) yineleme") in tex
    assert r"\rdmath{\omega_{1} = \begin{bmatrix}" in tex
    page = render(model, lang, "html")
    assert "<h2>%s</h2>" % ("Inward recursion" if lang == "en"
                            else "İçe doğru (geri) yineleme") in page
    for m in re.findall(r"<math.*?</math>", page, re.S):
        assert "\\" not in m, m[:300]


def test_lagrange_report_keeps_its_texts(reports):
    md = reports("rr_planar", "en", "md")
    assert "Lagrange-Euler chapter" in md and "sum of the links' contributions" in md
    assert "## Outward recursion" not in md and "recursive Newton-Euler" not in md
    assert "Lagrange-Euler yönteminin" in reports("rr_planar", "tr", "md")


@pytest.fixture(scope="module")
def panda_recursive():
    return robodyn.load("panda").derive(method="recursive")


@pytest.mark.parametrize("lang", ["en", "tr"])
def test_recursive_form_report(panda_recursive, lang):
    import time
    model = panda_recursive
    n = len(model.subexpressions)
    assert n > 100
    start = time.perf_counter()
    md = render(model, lang, "md")
    assert time.perf_counter() - start < 5
    if lang == "en":
        assert "## Shared subexpressions" in md
        assert f"The model is kept as {n} shared subexpressions" in md
        assert "exported to JSON" in md
        assert f"… and {n - 30} more." in md
        assert "kept as shared subexpressions" in md.split("## Robot")[0]     # the intro
    else:
        assert "## Ortak alt ifadeler" in md
        assert f"Model {n} ortak alt ifade" in md
        assert f"… ve {n - 30} alt ifade daha." in md
    assert "**subexpressions.**" not in md and "\n3523\n" not in md
    # the first 30 listed, then a continuation mark; no more
    # numbered afresh in order, without the gaps of the subexpressions the model dropped
    listed = re.findall(r"(x_\{\d+\}) &= ", md)
    assert listed[:30] == ["x_{%d}" % k for k in range(1, 31)]
    assert "x_{31} &=" not in md
    assert r"\vdots" in md
    # the final matrices in terms of the subexpressions, under their shown names
    shown = {s: sp.Symbol("x%d" % (k + 1)) for k, (s, _) in enumerate(model.subexpressions)}
    assert r"D(q) = \begin{bmatrix}" + latex(model.D[0, 0].xreplace(shown)) in md
    # a 7-joint arm expanded is too large to read: the report says so
    assert ("recursive form above is the model" if lang == "en" else
            "model yukarıdaki özyinelemeli biçimdir") in " ".join(md.split())
    assert r"\tau_{7} &=" in md
    for text in LAGRANGE_ONLY:
        assert text not in md, text


def test_recursive_form_report_other_formats(panda_recursive):
    import time
    start = time.perf_counter()
    tex = render(panda_recursive, "tr", "tex")
    page = render(panda_recursive, "en", "html")
    assert time.perf_counter() - start < 10
    assert "\\section{Ortak alt ifadeler}" in tex and tex.rstrip().endswith("\\end{document}")
    assert "<h2>Shared subexpressions</h2>" in page


# -- reports that fit the page: every shipped model and two spatial arms --------------

# the two spatial arms of the textbook-form tests (their forms are derived by hand there)
SPATIAL = {"elbow": ELBOW, "stanford_rrp": STANFORD_RRP}
SHIPPED = ("rr_planar", "rpp_cylindrical", "rrp_scara", "puma560", "stanford", "ur5",
           "ur5_urdf", "panda")
_DERIVED: dict = {}


def _model(name, tmp_path_factory):
    if name not in _DERIVED:
        if name in SPATIAL:
            path = tmp_path_factory.mktemp("arm") / f"{name}.yaml"
            path.write_text(SPATIAL[name])
            robot = robodyn.load(str(path))
        else:
            robot = robodyn.load(name)
        # what `robodyn report` does: the book's steps up to 3 joints, the recursion beyond
        _DERIVED[name] = robot.derive(method="lagrange" if robot.n <= 3 else "recursive")
    return _DERIVED[name]


@pytest.mark.slow
@pytest.mark.parametrize("lang", ["en", "tr"])
@pytest.mark.parametrize("name", SHIPPED + tuple(SPATIAL))
def test_latex_fits_the_page(tmp_path_factory, tmp_path, name, lang):
    """No overfull box, no display shrunk to the line width, vector fonts only."""
    exe = _pdflatex()
    tex = render(_model(name, tmp_path_factory), lang, "tex")
    src = tmp_path / "report.tex"
    src.write_text(tex, encoding="utf-8")
    run = subprocess.run([exe, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape",
                          src.name], cwd=tmp_path, capture_output=True, timeout=300)
    log = (tmp_path / "report.log").read_text(encoding="latin-1")
    assert run.returncode == 0, log[-3000:]
    assert "Overfull" not in log, re.findall(r"Overfull.*", log)[:5]
    assert "display shrunk" not in log, re.findall(r"robodyn: display shrunk.*", log)[:5]
    # fonts embedded as Type 1 outlines (.pfb), none as bitmaps (.pk, PDF Type 3)
    fonts = " ".join(log.split("\n")).replace(" ", "")
    assert ".pfb>" in fonts and not re.search(r"\.\d+pk>", fonts)


def _browser(tmp_path):
    """Debian's chromium, headless, through Selenium and the system chromedriver."""
    import os
    import shutil
    require(("chromium",), "ROBODYN_ALLOW_NO_BROWSER", "chromium chromium-driver")
    os.environ["SE_AVOID_STATS"] = "true"
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    profile = tmp_path / "profile"
    profile.mkdir()
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run",
                f"--user-data-dir={profile}"):
        options.add_argument(arg)
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["elbow", "stanford_rrp", "rrp_scara", "puma560"])
def test_html_fits_a_1000px_window(tmp_path_factory, tmp_path, name):
    page = tmp_path / f"{name}.html"
    page.write_text(render(_model(name, tmp_path_factory), "en", "html"), encoding="utf-8")
    driver = _browser(tmp_path)
    try:
        driver.set_window_size(1000, 900)
        driver.get(page.as_uri())
        width, client = driver.execute_script(
            "return [document.documentElement.scrollWidth, document.documentElement.clientWidth]")
        # a formula box that scrolls inside itself counts too
        wide = driver.execute_script(
            "return Array.from(document.querySelectorAll('div.math, table'))"
            ".filter(e => e.scrollWidth > e.clientWidth + 1)"
            ".map(e => [e.scrollWidth, e.clientWidth, e.textContent.slice(0, 60)])")
        driver.save_screenshot(str(tmp_path / f"{name}.png"))
    finally:
        driver.quit()
    assert width <= client, (width, client)
    assert not wide, wide[:3]
