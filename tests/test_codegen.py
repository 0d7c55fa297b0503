"""Generated code (robodyn.codegen) against RecursiveNumeric and Pinocchio.

What runs: the tracer's simplifications; the generated Python on every
library robot and on random robots (both DH conventions, R and P joints);
the compiled C library (`compile_model`) on every library robot and on
random robots, against RecursiveNumeric and Pinocchio; batches equal to
their states one by one (bit for bit) with leading axes and broadcasting;
forward dynamics against a NumPy solve with the same D; the Coriolis matrix's
properties; the standalone C file of `robodyn codegen` compiled with
-std=c99 -pedantic, scalar and vector kernels; the command line; the cache;
the fallback without a compiler. Octave: tests/test_codegen_octave.py.

Tolerance (`close`): relative 1e-12 with an absolute floor of 1e-12 times the
magnitude of the quantity over the states compared (entries that vanish by
cancellation are only accurate relative to the whole quantity). Observed
differences are ~1e-15. Forward dynamics is compared with Pinocchio's ABA
(agreement ~1e-15 relative); RecursiveNumeric's forward dynamics works in
base coordinates and is off by up to cond(D)·eps (2.6e-13 on the PUMA 560,
cond ≈ 1e5), so it is compared at 1e-10 only.

Compiling a 6-7 joint robot takes 1-3 s with a cold cache (the library is
kept under ~/.cache/robodyn, or $ROBODYN_CACHE); a warm run takes well under a second per robot.
"""
from __future__ import annotations

import functools
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import robodyn
from robodyn.codegen import compile_model, generate, sources
from robodyn.codegen.algorithms import Options
from robodyn.codegen.compile import CompiledDynamics, find_compiler
from robodyn.codegen.codemodel import ALL_FUNCTIONS, FUNCTIONS, trace_function
from robodyn.algorithms.trace import Graph, count_ops, evaluate
from robodyn.numeric import NumericError, RecursiveNumeric
from robodyn.robot.library import names as library_names

from robots_random import random_robot_dict, random_states

RTOL = 1e-12
ROOT = Path(__file__).resolve().parents[1]
HAVE_CC = find_compiler() is not None
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler")


def close(actual, expected, rtol=RTOL, scale=None, err_msg=""):
    expected = np.asarray(expected, dtype=float)
    if scale is None:
        scale = float(np.abs(expected).max()) if expected.size else 1.0
        scale = scale if scale > 0 else 1.0
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale, err_msg=err_msg)


# -- robots ------------------------------------------------------------------------
LIBRARY = library_names()
# compiled: every library robot and these (both conventions, R and P joints, full tensors);
# the generated Python runs on more (compiling costs 1-3 s per robot with a cold cache)
RANDOM = [(11, "modified", "RPRR"), (12, "standard", "PRRP"), (103, "standard", "PRPRPRP"),
          (13, "standard", "RPR")]         # 3 joints: the closed form competes (route auto)
RANDOM_PY = RANDOM + [(100, "modified", "RRRRRRR"), (7, "standard", None)] + [
    (s, c, None) for s in range(4) for c in ("modified", "standard")]


def rid(case):
    if isinstance(case, str):
        return case
    seed, conv, types = case
    return f"{conv[:3]}-{seed}" + (f"-{types}" if types else "")


@functools.lru_cache(maxsize=None)
def robot_of(case):
    if isinstance(case, str):
        return robodyn.load(case)
    seed, conv, types = case
    return robodyn.from_dict(random_robot_dict(seed, convention=conv, types=types),
                             source=f"<random {seed}>")


@functools.lru_cache(maxsize=None)
def recursive(case):
    return RecursiveNumeric(robot_of(case))


@functools.lru_cache(maxsize=None)
def compiled(case):
    return compile_model(robot_of(case))


@functools.lru_cache(maxsize=None)
def pinocchio(case):
    import pinocchio  # noqa: F401  (a test dependency: fail, do not skip, without it)
    from test_numeric_pinocchio import PinocchioRef
    return PinocchioRef(robot_of(case))


@functools.lru_cache(maxsize=None)
def python_module(case, search=False):
    cm = generate(robot_of(case), search=search)
    (text,) = sources(cm, "python", "").values()
    namespace: dict = {}
    exec(compile(text, f"<generated {rid(case)}>", "exec"), namespace)
    return cm, namespace


def singular(case) -> bool:
    return "forward_dynamics" in generate(robot_of(case), functions=["forward_dynamics"],
                                          search=False).unavailable


def expected_terms(case, q, qd, qdd):
    """Every function's expected value from RecursiveNumeric (forward dynamics: its ABA)."""
    ref = recursive(case)
    out = {"inverse_dynamics": ref.inverse_dynamics(q, qd, qdd), "mass_matrix": ref.mass_matrix(q),
           "coriolis_matrix": ref.coriolis_matrix(q, qd), "coriolis": ref.coriolis(q, qd),
           "gravity": ref.gravity(q), "friction": ref.friction(qd)}
    return out


def call(num, name, q, qd, qdd):
    args = {"q": q, "qd": qd, "qdd": qdd, "tau": qdd}
    return getattr(num, name)(*[args[a] for a in FUNCTIONS[name][0]])


# -- the tracer --------------------------------------------------------------------
def test_tracer_prunes_folds_and_shares():
    g = Graph()
    x, y = g.input("x"), g.input("y")
    assert 0.0 * x == 0.0 and x * 1.0 is x and x + 0.0 is x and x - x == 0.0
    assert -(-x) is x and (x * y) is (y * x) and (x + y) is (y + x)
    assert (2.0 * (3.0 * x)) is (6.0 * x)                   # constants meet and fold
    assert (x + (-y)) is (x - y) and -(x - y) is (y - x)
    assert (-1.0 * x) is -x and ((-x) * (-y)) is (x * y)
    assert 2.0 + 3.0 == 5.0 and g.sin(0.0) == 0.0
    e = x * y + g.sin(x) * 2.0 - y / x
    ops = count_ops(g.schedule([e]))
    assert ops == {"add": 2, "mul": 2, "div": 1, "neg": 0, "trig": 1, "sign": 0, "flops": 5}
    # forward-mode derivatives on the DAG
    dx, = g.derivatives([e], x)
    val = evaluate(g, [e, dx], {"x": 0.7, "y": -1.3})
    np.testing.assert_allclose(val[0], 0.7 * -1.3 + 2 * np.sin(0.7) + 1.3 / 0.7)
    np.testing.assert_allclose(val[1], -1.3 + 2 * np.cos(0.7) - 1.3 / 0.7 ** 2)


@needs_cc
def test_op_counts_of_the_library_robots_are_far_below_a_generic_rnea():
    for name in ("puma560", "ur5", "panda"):
        ops = compiled(name).ops
        flops = ops["inverse_dynamics"]["flops"]
        assert flops < 150 * robot_of(name).n, (name, flops)    # generic RNEA: ~150 per joint
        assert ops["gravity"]["flops"] < flops / 2
        assert ops["inverse_dynamics"]["div"] == 0 and ops["friction"]["trig"] == 0


@pytest.mark.parametrize("case", ["puma560", (103, "standard", "PRPRPRP")], ids=rid)
def test_every_formulation_agrees(case):
    """Each formulation the generator may pick, evaluated by the reference interpreter."""
    robot = robot_of(case)
    chain = recursive(case).chain
    q, qd, qdd = random_states(3, robot.n)
    exp = expected_terms(case, q, qd, qdd)
    inputs = {f"{a}{i}": v[i] for a, v in (("q", q), ("qd", qd), ("qdd", qdd), ("tau", qdd))
              for i in range(robot.n)}
    variants = [Options(u_matrix=u, rotations=r, factor=f, assoc=f)
                for u in (True, False) for r in ("factored", "combined") for f in (True, False)]
    variants += [Options(mass_matrix="rnea"), Options(factor=True, assoc=False),
                 Options(factor=False, assoc=True)]
    for name in FUNCTIONS:
        if name == "forward_dynamics":
            continue
        for opt in variants:
            if opt.mass_matrix == "rnea" and name != "mass_matrix":
                continue
            f = trace_function(chain, name, opt)
            got = np.array(evaluate(f.graph, f.values, inputs)).reshape(np.shape(exp[name]))
            close(got, exp[name], err_msg=f"{name} {opt}")


# -- generated Python ------------------------------------------------------------
@pytest.mark.parametrize("case", LIBRARY + RANDOM_PY, ids=rid)
def test_generated_python_matches_recursive_numeric(case):
    robot = robot_of(case)
    cm, mod = python_module(case)
    q, qd, qdd = random_states(5, robot.n, 2)
    for k in range(len(q)):
        exp = expected_terms(case, q[k], qd[k], qdd[k])
        for name, value in exp.items():
            got = np.array(call_py(mod, name, q[k], qd[k], qdd[k]))
            close(got, value, err_msg=f"{name} state {k}")
        if "forward_dynamics" in cm.functions:
            qdd_f = np.array(call_py(mod, "forward_dynamics", q[k], qd[k], 5 * qdd[k]))
            D = np.array(mod["mass_matrix"](list(q[k])))
            rhs = 5 * qdd[k] - np.array(mod["coriolis"](list(q[k]), list(qd[k]))) \
                - np.array(mod["gravity"](list(q[k]))) - np.array(mod["friction"](list(qd[k])))
            close(qdd_f, np.linalg.solve(D, rhs), err_msg=f"forward dynamics state {k}")


def call_py(mod, name, q, qd, qdd):
    args = {"q": list(q), "qd": list(qd), "qdd": list(qdd), "tau": list(qdd)}
    return mod[name](*[args[a] for a in FUNCTIONS[name][0]])


def test_generated_python_is_plain_python():
    cm, _ = python_module("panda")
    (text,) = sources(cm, "python", "").values()
    assert "import numpy" not in text and "from math import cos, sin" in text
    compile(text, "<generated>", "exec")


# -- compiled C ----------------------------------------------------------------------


@needs_cc
@pytest.mark.parametrize("case", LIBRARY + RANDOM, ids=rid)
def test_compiled_matches_recursive_numeric_and_pinocchio(case):
    robot = robot_of(case)
    num = compiled(case)
    assert isinstance(num, CompiledDynamics)
    q, qd, qdd = random_states(6, robot.n, 20)
    exp = expected_terms(case, q, qd, qdd)
    for name, value in exp.items():
        close(call(num, name, q, qd, qdd), value, err_msg=name)
    ref = pinocchio(case)
    close(num.inverse_dynamics(q, qd, qdd), ref.tau(q, qd, qdd) + ref.friction(qd))
    close(num.mass_matrix(q), ref.D(q))
    close(num.gravity(q), ref.G(q))
    close(num.coriolis(q, qd), ref.C(q, qd), scale=velocity_scale(num, q, qd, 2))
    close(num.coriolis_matrix(q, qd), ref.N(q, qd), scale=velocity_scale(num, q, qd, 1))
    tau = 5 * qdd
    if singular(case):
        with pytest.raises(NumericError, match="singular"):
            num.forward_dynamics(q, qd, tau)
        return
    qdd_f = num.forward_dynamics(q, qd, tau)
    close(qdd_f, ref.qdd(q, qd, tau - ref.friction(qd)))
    close(qdd_f, recursive(case).forward_dynamics(q, qd, tau), rtol=1e-10)
    # the same D and bias solved by LAPACK
    rhs = tau - num.coriolis(q, qd) - num.gravity(q) - num.friction(qd)
    close(qdd_f, np.linalg.solve(num.mass_matrix(q), rhs[..., None])[..., 0])


def velocity_scale(num, q, qd, power):
    """|D| |q̇|^power: the natural size of C (2) and N (1), which may vanish identically."""
    D = num.mass_matrix(q)
    return max(float(np.abs(D).max()) * float(np.abs(qd).max()) ** power, 1e-300)


@needs_cc
@pytest.mark.parametrize("case", ["panda", (103, "standard", "PRPRPRP")], ids=rid)
def test_batch_equals_each_state_bit_for_bit(case):
    robot = robot_of(case)
    num = compiled(case)
    n = robot.n
    q, qd, qdd = random_states(8, n, 1001)          # 1001: a partial last vector block
    for name in FUNCTIONS:
        batch = call(num, name, q, qd, qdd)
        for k in list(range(0, 1001, 97)) + [1000]:
            np.testing.assert_array_equal(call(num, name, q[k], qd[k], qdd[k]), batch[k],
                                          err_msg=f"{name} state {k}")
    # leading axes, broadcasting, lists, non-contiguous and other dtypes take the general path
    tau = num.inverse_dynamics(q, qd, qdd)
    shaped = num.inverse_dynamics(q[:1000].reshape(10, 4, 25, n), qd[:1000].reshape(10, 4, 25, n),
                                  qdd[:1000].reshape(10, 4, 25, n))
    np.testing.assert_array_equal(shaped.reshape(1000, n), tau[:1000])
    D = num.mass_matrix(q[:60].reshape(6, 10, n))
    assert D.shape == (6, 10, n, n)
    np.testing.assert_array_equal(D.reshape(60, n, n), num.mass_matrix(q[:60]))
    np.testing.assert_array_equal(num.coriolis(q[0], qd[:5]),
                                  np.array([num.coriolis(q[0], v) for v in qd[:5]]))
    np.testing.assert_array_equal(num.gravity(list(q[3])), num.gravity(q[3]))
    np.testing.assert_array_equal(num.gravity(q[::2][:4]), num.gravity(q[:8:2].copy()))
    np.testing.assert_array_equal(num.gravity(q[:4].astype(np.float32)),
                                  num.gravity(q[:4].astype(np.float32).astype(float)))
    np.testing.assert_array_equal(num.inverse_dynamics(q[0]), num.inverse_dynamics(
        q[0], np.zeros(n), np.zeros(n)))
    assert num.mass_matrix(np.zeros((0, n))).shape == (0, n, n)
    with pytest.raises(NumericError, match="last axis"):
        num.gravity(np.zeros(n + 1))
    # into the caller's array, through both paths
    buf = np.empty((1001, n, n))
    assert num.coriolis_matrix(q, qd, out=buf) is buf
    np.testing.assert_array_equal(buf, num.coriolis_matrix(q, qd))
    one = np.empty(n)
    assert num.gravity(list(q[2]), out=one) is one
    np.testing.assert_array_equal(one, num.gravity(q[2]))
    with pytest.raises(NumericError, match="out"):
        num.gravity(q[2], out=np.empty(n + 1))
    # threads do not change a bit
    num2 = CompiledDynamics(num.library, num.meta, f"_robodyn_{num.library.parent.name}", threads=1)
    np.testing.assert_array_equal(num2.coriolis_matrix(q, qd), num.coriolis_matrix(q, qd))


@needs_cc
@pytest.mark.parametrize("case", ["puma560", "stanford", (12, "standard", "PRRP")], ids=rid)
def test_coriolis_matrix_properties(case):
    num = compiled(case)
    q, qd, _ = random_states(9, robot_of(case).n, 50)
    N, C, D = num.coriolis_matrix(q, qd), num.coriolis(q, qd), num.mass_matrix(q)
    np.testing.assert_array_equal(D, np.swapaxes(D, -1, -2))
    close(np.einsum("...ij,...j->...i", N, qd), C, scale=velocity_scale(num, q, qd, 2))
    Ddot = recursive(case).mass_matrix_dot(q, qd)                 # exact, independent
    skew = Ddot - 2 * N
    close(skew, -np.swapaxes(skew, -1, -2), scale=float(np.abs(Ddot).max()))
    close(num.mass_matrix_dot(q, qd), Ddot)


@needs_cc
def test_large_angles_use_the_c_library_trigonometry():
    num = compiled("puma560")
    q, qd, qdd = random_states(10, 6, 8)
    q[::2] += 1e7                                     # beyond the vector reduction's range
    close(num.inverse_dynamics(q, qd, qdd), recursive("puma560").inverse_dynamics(q, qd, qdd),
          rtol=1e-9)                                  # q itself carries 1e7 * eps of error


@needs_cc
def test_singular_model_reports_why():
    num = compiled("ur5")
    assert "forward_dynamics" in num.unavailable and "singular" in num.unavailable[
        "forward_dynamics"]


# -- cache and fallback ------------------------------------------------------------
@needs_cc
def test_cache_hit_loads_without_compiling(tmp_path, monkeypatch):
    import robodyn.codegen.compile as C
    robot = robot_of("rr_planar")
    first = compile_model(robot, cache_dir=tmp_path)
    calls = []
    with monkeypatch.context() as m:
        m.setattr(C, "build_library", lambda *a, **k: calls.append(a))
        m.setattr(C, "generate", lambda *a, **k: calls.append(a))
        second = compile_model(robot, cache_dir=tmp_path)
    assert calls == [] and second.library == first.library
    assert second.library.is_relative_to(tmp_path)
    meta = json.loads((second.library.parent / "model.json").read_text())
    assert meta["functions"]["inverse_dynamics"]["ops"] == second.ops["inverse_dynamics"]
    # a damaged library is built again (replaced, not overwritten: this process maps it)
    bad = tmp_path / "bad.so"
    bad.write_bytes(b"not a shared library")
    bad.replace(first.library)
    again = compile_model(robot, cache_dir=tmp_path)
    np.testing.assert_array_equal(again.mass_matrix(np.array([0.1, 0.2])),
                                  second.mass_matrix(np.array([0.1, 0.2])))
    # a different parameter value is a different library
    other = compile_model(robot, values={"m2": 2.0}, cache_dir=tmp_path)
    assert other.library != first.library
    q = np.array([0.3, -0.2])
    assert not np.allclose(other.mass_matrix(q), first.mass_matrix(q))
    # the default folder follows XDG_CACHE_HOME / ROBODYN_CACHE
    monkeypatch.delenv("ROBODYN_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert C.cache_root() == tmp_path / "xdg" / "robodyn"
    monkeypatch.setenv("ROBODYN_CACHE", str(tmp_path / "mine"))
    assert C.cache_root() == tmp_path / "mine"


def test_no_compiler_falls_back_to_numpy_with_a_warning(tmp_path):
    robot = robot_of("rrp_scara")
    with pytest.warns(RuntimeWarning, match="no C compiler"):
        num = compile_model(robot, compiler="/nonexistent/cc", cache_dir=tmp_path)
    assert isinstance(num, RecursiveNumeric)
    q = np.array([0.1, 0.2, 0.05])
    np.testing.assert_array_equal(num.mass_matrix(q), recursive("rrp_scara").mass_matrix(q))


@needs_cc
def test_ctypes_path_without_the_python_entry(tmp_path):
    num = compile_model(robot_of("rrp_scara"), python_entry=False, cache_dir=tmp_path)
    assert num._py == {}
    q, qd, qdd = random_states(11, 3, 7)
    close(num.inverse_dynamics(q, qd, qdd), recursive("rrp_scara").inverse_dynamics(q, qd, qdd))
    close(num.coriolis_matrix(q[0], qd[0]), recursive("rrp_scara").coriolis_matrix(q[0], qd[0]))


@needs_cc
def test_compile_model_takes_names_and_models():
    num = compile_model("rr_planar")
    q, qd = np.array([0.4, 1.1]), np.array([-0.3, 0.8])
    close(num.mass_matrix(q), recursive("rr_planar").mass_matrix(q))
    model = robot_of("rr_planar").derive()                 # Lagrange's closed form
    from_model = compile_model(model)
    close(from_model.mass_matrix(q), num.mass_matrix(q))
    close(from_model.coriolis_matrix(q, qd), recursive("rr_planar").coriolis_matrix(q, qd))
    assert "symbolic" in {f["route"] for f in from_model.meta["functions"].values()}
    rec = compile_model("rr_planar", route="recursive")
    assert {f["route"] for f in rec.meta["functions"].values()} == {"recursive"}
    assert rec.library != num.library
    with pytest.raises(ValueError, match="route"):
        compile_model("rr_planar", route="fast")


def test_closed_form_competes_per_function():
    """generate(model): each function from the closed form or the recursions, whichever is cheaper."""
    for case in ("rrp_scara", "rpp_cylindrical", (13, "standard", "RPR")):
        robot = robot_of(case)
        model = robot.derive(method="newton-euler")
        both, rec = generate(model), generate(robot)
        for name, f in both.functions.items():
            assert f.ops["flops"] <= rec.functions[name].ops["flops"] + 10 * f.ops["trig"]
        assert any(f.route == "symbolic" for f in both.functions.values())
        (text,) = sources(both, "python", "").values()
        ns: dict = {}
        exec(text, ns)
        q, qd, qdd = random_states(14, robot.n)
        exp = expected_terms(case, q, qd, qdd)
        for name, value in exp.items():
            close(np.array(call_py(ns, name, q, qd, qdd)), value, err_msg=f"{case} {name}")


# -- the standalone C file ---------------------------------------------------------
C_MAIN = r"""
#include <stdio.h>
#include "puma560_dynamics.h"
#define N PUMA560_N
int main(void) {
    static double q[64 * N], qd[64 * N], qdd[64 * N], out[64 * N * N];
    int count = 0, i;
    while (count < 64 && scanf("%lf", &q[count * N]) == 1) {
        for (i = 1; i < N; ++i) scanf("%lf", &q[count * N + i]);
        for (i = 0; i < N; ++i) scanf("%lf", &qd[count * N + i]);
        for (i = 0; i < N; ++i) scanf("%lf", &qdd[count * N + i]);
        ++count;
    }
    for (i = 0; i < count; ++i) {
        puma560_inverse_dynamics(q + i * N, qd + i * N, qdd + i * N, out);
        for (int j = 0; j < N; ++j) printf("%.17g ", out[j]);
        puma560_mass_matrix(q + i * N, out);
        for (int j = 0; j < N * N; ++j) printf("%.17g ", out[j]);
        puma560_forward_dynamics(q + i * N, qd + i * N, qdd + i * N, out);
        for (int j = 0; j < N; ++j) printf("%.17g ", out[j]);
        printf("\n");
    }
    puma560_coriolis_matrix_batch(count, q, qd, out, 2);
    for (i = 0; i < count * N * N; ++i) printf("%.17g ", out[i]);
    printf("\n");
    return 0;
}
"""


@needs_cc
@pytest.mark.parametrize("simd", [False, True], ids=["c99-scalar", "vector"])
def test_standalone_c_compiles_pedantic_and_agrees(tmp_path, simd):
    out = tmp_path / "gen"
    run_cli("codegen", "puma560", "--lang", "c", "-o", str(out))
    (out / "main.c").write_text(C_MAIN)
    cc = find_compiler()
    flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O1"]
    flags += ["-march=native", "-fopenmp"] if simd else ["-pedantic", "-DROBODYN_NO_SIMD"]
    subprocess.run([cc, *flags, "-o", str(tmp_path / "main"), str(out / "main.c"),
                    str(out / "puma560_dynamics.c"), "-lm"], check=True, capture_output=True)
    q, qd, qdd = random_states(12, 6, 9)
    text = "\n".join(" ".join(repr(float(x)) for x in np.concatenate((a, b, c)))
                     for a, b, c in zip(q, qd, qdd))
    res = subprocess.run([str(tmp_path / "main")], input=text, capture_output=True, text=True,
                         check=True)
    lines = res.stdout.strip().splitlines()
    ref, pin = recursive("puma560"), pinocchio("puma560")
    rows = np.array([[float(x) for x in line.split()] for line in lines[:-1]])
    close(rows[:, :6], ref.inverse_dynamics(q, qd, qdd))
    close(rows[:, 6:42].reshape(-1, 6, 6), ref.mass_matrix(q))
    close(rows[:, 42:], pin.qdd(q, qd, qdd - pin.friction(qd)))
    N = np.array([float(x) for x in lines[-1].split()]).reshape(-1, 6, 6)
    close(N, ref.coriolis_matrix(q, qd))


# -- the command line ----------------------------------------------------------------
class _Result:
    def __init__(self, code, out, err):
        self.returncode, self.stdout, self.stderr = code, out, err


def run_cli(*args, expect=0):
    """`robodyn ARGS` in this process (a subprocess would spend seconds importing)."""
    import contextlib
    import io

    from robodyn.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as exc:          # argparse errors
            code = exc.code
    res = _Result(code, out.getvalue(), err.getvalue())
    assert res.returncode == expect, res.stderr
    return res


@pytest.mark.parametrize("lang,files", [
    ("c", ["rrp_scara_dynamics.h", "rrp_scara_dynamics.c"]),
    ("python", ["rrp_scara_dynamics.py"]),
    ("octave", [f"rrp_scara_{f}.m" for f in ALL_FUNCTIONS]),   # one file a function
    ("julia", ["rrp_scara_dynamics.jl"]),
])
def test_cli_codegen_writes_files_and_prints_op_counts(tmp_path, lang, files):
    res = run_cli("codegen", "rrp_scara", "--lang", lang, "-o", str(tmp_path / "out"))
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(files)
    for name in ALL_FUNCTIONS:            # the derivatives and the regressor too
        assert name in res.stdout
    assert "flops" in res.stdout and "wrote" in res.stderr


def test_cli_codegen_options_and_values(tmp_path):
    res = run_cli("codegen", "rr_planar", "--lang", "python", "-o", str(tmp_path),
                  "--prefix", "arm_", "--set", "m2=2.5", "--no-search")
    text = (tmp_path / "arm_dynamics.py").read_text()
    ns: dict = {}
    exec(text, ns)
    num = RecursiveNumeric(robot_of("rr_planar"), values={"m2": 2.5})
    q = [0.3, -0.4]
    close(np.array(ns["mass_matrix"](q)), num.mass_matrix(np.array(q)))
    assert "inverse dynamics:" in res.stdout
    res = run_cli("codegen", "ur5", "--lang", "c", "-o", str(tmp_path / "ur5"))
    assert "forward_dynamics" in res.stdout and "singular" in res.stdout
    header = (tmp_path / "ur5" / "ur5_dynamics.h").read_text()
    assert "ur5_forward_dynamics" not in header and "forward_dynamics: not generated" in header


def test_cli_codegen_bad_input_exits_2(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    for args, message in [
        (["no_such_robot", "-o", str(tmp_path / "o")], "no such file"),
        (["rr_planar", "-o", str(f)], "is a file"),
        (["rr_planar", "-o", "/proc/robodyn-codegen-test"], "cannot write"),
        (["rr_planar", "-o", str(tmp_path / "o"), "--set", "nope=1"], "no parameter"),
        (["rr_planar", "-o", str(tmp_path / "o"), "--prefix", "9bad"], "--prefix"),
    ]:
        res = run_cli("codegen", *args, expect=2)
        assert message in res.stderr and "Traceback" not in res.stderr
    res = run_cli("codegen", "rr_planar", "--lang", "fortran", "-o", str(tmp_path), expect=2)
    assert "invalid choice" in res.stderr
    text = (ROOT / "examples" / "rr_planar.yaml").read_text().replace("  m2: 1.2\n", "")
    (tmp_path / "rr.yaml").write_text(text)
    res = run_cli("codegen", str(tmp_path / "rr.yaml"), "-o", str(tmp_path / "o2"), expect=2)
    assert "m2" in res.stderr and not (tmp_path / "o2").exists()


# -- Julia: no interpreter here (not in Debian 12 nor on PyPI), so a structural check --------
def test_julia_source_is_well_formed():
    cm = generate(robot_of("stanford"))
    (text,) = sources(cm, "julia", "stanford_").values()
    lines = text.splitlines()
    opened = sum(1 for ln in lines if ln.lstrip().startswith(("function ", "module ", "@inbounds begin")))
    closed = sum(1 for ln in lines if ln.strip() == "end" or ln.startswith("end # module"))
    assert opened == closed == 2 * len(cm.functions) + 1
    assert text.count('"""') % 2 == 0
    body = [ln.strip() for ln in lines if ln.startswith("        ") and "=" in ln]
    assert body and all(
        (ln.split(" = ")[0].replace("[", "").replace("]", "").replace(",", "").replace(" ", "")
         .isidentifier() or ln.split(" = ")[0].split("[")[0].isidentifier()) for ln in body)
    for bad in ("**", "math.", "numpy", "//", ";;"):
        assert bad not in text
    assert text.count("(") == text.count(")") and text.count("[") == text.count("]")
