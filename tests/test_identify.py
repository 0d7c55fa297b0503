"""Identification: base parameters against Pinocchio, estimation against a known truth.

- The base-parameter count equals the rank of Pinocchio's
  `computeJointTorqueRegressor` stacked over random states (an independent
  regressor: Pinocchio builds it from its own model, tests/test_numeric_pinocchio's
  DH -> Pinocchio construction); and the base regressor times Kπ gives
  Pinocchio's `rnea` torques.
- The exact coefficients of the textbook's RR arm are the hand-derived ones.
- Estimation: data from a known "true" robot (the UR5 with its URDF inertias and
  added viscous and Coulomb friction) by robodyn's inverse dynamics on Fourier
  trajectories; identification starts from a deliberately wrong robot file
  (masses x 1.3, moved COMs, other friction) so that nothing of the truth is
  given away; the identified file is written, read back with every check on,
  and asked to predict a validation trajectory it never saw.
"""
from __future__ import annotations

import dataclasses
import functools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import robodyn
from robodyn.identify import base_parameters, identify
from robodyn.identify.excitation import basis, design, sampled
from robodyn.robot.model import Link

from test_numeric_pinocchio import to_pinocchio

import pinocchio as pin

ROOT = Path(__file__).resolve().parents[1]
ARMS = ["rr_planar", "rrp_scara", "puma560", "stanford", "ur5", "ur5_urdf", "panda"]


# -- base parameters ---------------------------------------------------------------
def pinocchio_rank(robot, states=60, seed=3):
    model = to_pinocchio(robot)
    data = model.createData()
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(states):
        q, v, a = (rng.uniform(-3, 3, robot.n) for _ in range(3))
        rows.append(np.array(pin.computeJointTorqueRegressor(model, data, q, v, a)))
    W = np.vstack(rows)
    return np.linalg.matrix_rank(W), model


@pytest.mark.parametrize("name", ARMS)
def test_base_parameter_count_is_pinocchios_rank(name):
    robot = robodyn.load(name)
    base = base_parameters(robot, exact=False)
    links = [j for j in base.independent if j < 10 * robot.n]      # Pinocchio has no friction
    rank, model = pinocchio_rank(robot)
    assert len(links) == rank
    if name == "puma560":
        assert base.count == 36                                       # the field notes' value
    # Y_b (K π) reproduces Pinocchio's inverse dynamics (no friction on these arms)
    data = model.createData()
    rng = np.random.default_rng(5)
    q, qd, qdd = (rng.uniform(-2, 2, (8, robot.n)) for _ in range(3))
    Yb = base.base_regressor(robot.numeric().regressor(q, qd, qdd))
    tau = np.einsum("sij,j->si", Yb, base.values)
    ref = np.array([pin.rnea(model, data, *(np.ascontiguousarray(x[k]) for x in (q, qd, qdd)))
                    + [float(j.viscous) * v + float(j.coulomb) * np.sign(v)
                       for j, v in zip(robot.subs().joints, qd[k])]
                    for k in range(len(q))])
    np.testing.assert_allclose(tau, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


def test_rr_planar_exact_base_parameters_by_hand():
    """Planar RR, gravity in the plane (hand derivation): m2 at the end of link 1 acts as
    mx1 += l1 m2 and Izz1 += l1² m2; m1, mz, Ixx.. of both links never show."""
    robot = robodyn.load("rr_planar")
    base = base_parameters(robot)
    assert base.exact and base.count == 6
    got = dict(zip(base.names, base.expressions()))
    S = sp.Symbol
    assert sp.simplify(got["mx1R"] - (S("mx1") + S("l1") * S("m2"))) == 0
    assert sp.simplify(got["Izz1R"] - (S("Izz1") + S("l1") ** 2 * S("m2"))) == 0
    assert set(got) == {"mx1R", "my1", "Izz1R", "mx2", "my2", "Izz2"}


def test_base_parameters_door_and_base_regressor_on_any_model():
    """Y P on NumPy, CasADi (numeric and symbolic) and JAX (under jit) regressors."""
    import casadi as ca
    import jax
    robot = robodyn.load("rrp_scara")
    base = robot.base_parameters()
    rng = np.random.default_rng(2)
    q, qd, qdd = (rng.normal(size=(4, robot.n)) for _ in range(3))
    Y = robot.numeric().regressor(q, qd, qdd)
    expected = Y @ base.P
    np.testing.assert_array_equal(base.base_regressor(Y), expected)
    cas = robot.casadi()
    np.testing.assert_allclose(np.array(base.base_regressor(cas.regressor(q[0], qd[0], qdd[0]))),
                               expected[0], rtol=1e-12, atol=1e-12)
    x = ca.SX.sym("x", robot.n)
    symbolic = ca.Function("Yb", [x], [base.base_regressor(cas.regressor(x, qd[0], qdd[0]))])
    np.testing.assert_allclose(np.array(symbolic(q[0])), expected[0], rtol=1e-12, atol=1e-12)
    jx = robot.jax()
    got = jax.jit(lambda a, b, c: base.base_regressor(jx.regressor(a, b, c)))(q[0], qd[0], qdd[0])
    # JAX computes in float32 unless x64 is switched on: single-precision tolerance
    np.testing.assert_allclose(np.asarray(got), expected[0], rtol=1e-5,
                               atol=1e-5 * np.abs(expected).max())


@pytest.mark.slow
def test_puma_exact_coefficients_agree_with_the_numeric_map():
    base = base_parameters(robodyn.load("puma560"))
    assert base.exact and base.count == 36
    W = np.random.default_rng(0)
    from robodyn.identify.base import numeric_map, regressor_stack
    Wn = regressor_stack(robodyn.load("puma560"), seed=int(W.integers(100)))
    np.testing.assert_allclose(numeric_map(Wn, base.independent), base.K, rtol=1e-7, atol=1e-9)


# -- estimation ------------------------------------------------------------------
VISCOUS = [1.2, 0.9, 0.6, 0.3, 0.2, 0.1]
COULOMB = [2.0, 1.5, 1.0, 0.5, 0.4, 0.3]


def with_friction(robot, viscous, coulomb, mass_scale=1.0, com_shift=0.0):
    joints = []
    for j, v, c in zip(robot.joints, viscous, coulomb):
        link = Link(j.link.mass * mass_scale,
                    sp.ImmutableMatrix([x + com_shift for x in j.link.com]), j.link.inertia)
        joints.append(dataclasses.replace(j, viscous=sp.Float(v), coulomb=sp.Float(c), link=link))
    return dataclasses.replace(robot, joints=tuple(joints))


@functools.lru_cache(maxsize=None)
def truth_and_nominal():
    ur5 = robodyn.load("ur5_urdf")
    truth = with_friction(ur5, VISCOUS, COULOMB)
    nominal = with_friction(ur5, [0.1] * 6, [0.1] * 6, mass_scale=1.3, com_shift=0.02)
    return truth, nominal


def fourier(n, seed, t, K=5, F=0.1, amplitude=0.9):
    rng = np.random.default_rng(seed)
    Aq, Av, Aa = basis(t, K, F)
    Z = np.hstack([rng.uniform(-0.5, 0.5, (n, 1)), rng.uniform(-amplitude, amplitude, (n, 2 * K))
                   / np.tile(np.arange(1, K + 1), 2)])
    return Aq @ Z.T, Av @ Z.T, Aa @ Z.T


def measure(robot, seed, rate=200.0, duration=10.0):
    t = np.arange(0.0, duration, 1.0 / rate)
    q, qd, qdd = fourier(robot.n, seed, t)
    return t, q, qd, qdd, robot.numeric().inverse_dynamics(q, qd, qdd)


def validation_error(identified, truth):
    _, q, qd, qdd, tau = measure(truth, seed=99, duration=5.0)
    predicted = identified.numeric().inverse_dynamics(q, qd, qdd)
    return float(np.linalg.norm(predicted - tau) / np.linalg.norm(tau))


def assert_physical(robot, com_bound):
    for j in robot.joints:
        m = float(j.link.mass)
        assert m > 0
        I = np.array(j.link.inertia, dtype=float)
        e = np.sort(np.linalg.eigvalsh(I))
        assert e[0] > 0 and e[0] + e[1] >= e[2]
        assert np.linalg.norm(np.array(j.link.com, dtype=float)) <= com_bound
        assert float(j.viscous) >= 0 and float(j.coulomb) >= 0


@pytest.fixture(scope="module")
def exact_identification(tmp_path_factory):
    truth, nominal = truth_and_nominal()
    t, q, qd, qdd, tau = measure(truth, seed=1)
    result = identify(nominal, {"t": t, "q": q, "qd": qd, "qdd": qdd, "tau": tau})
    from robodyn.identify.output import write_identification
    out = tmp_path_factory.mktemp("id") / "exact"
    write_identification(result, out, "<exact>", [j.name for j in nominal.joints])
    return result, robodyn.load(out / "identified.yaml")


def test_exact_data_predicts_an_unseen_trajectory(exact_identification):
    truth, _ = truth_and_nominal()
    result, loaded = exact_identification
    assert validation_error(loaded, truth) < 1e-6
    assert_physical(loaded, com_bound=2.0)
    np.testing.assert_allclose([float(j.viscous) for j in loaded.joints], VISCOUS, rtol=1e-6)
    np.testing.assert_allclose([float(j.coulomb) for j in loaded.joints], COULOMB, rtol=1e-6)


def test_identified_file_is_a_consistent_robot_file(exact_identification):
    result, loaded = exact_identification
    text = robodyn.robot.write.robot_to_yaml(result.robot)
    assert "triangle_inequality" not in text            # every check of the parser stays on
    assert loaded.is_numeric
    # the kinematics are the input's; D(q) of the identified arm is positive definite
    D = loaded.numeric().mass_matrix(np.random.default_rng(0).uniform(-2, 2, (20, 6)))
    assert np.all(np.linalg.eigvalsh(D) > 0)


def test_noisy_positions_and_torques_within_a_few_percent():
    """Encoder noise (a 17-bit encoder's quantisation plus 1e-4 rad of jitter) and 1 %
    torque noise; no velocities nor accelerations: they come from filtfilt."""
    truth, nominal = truth_and_nominal()
    t, q, _, _, tau = measure(truth, seed=1)
    rng = np.random.default_rng(7)
    step = 2 * np.pi / 2 ** 17
    q_meas = np.round((q + rng.normal(0, 1e-4, q.shape)) / step) * step
    tau_meas = tau + 0.01 * np.std(tau, axis=0) * rng.normal(size=tau.shape)
    result = identify(nominal, {"t": t, "q": q_meas, "tau": tau_meas})
    assert result.motion.differentiated and result.motion.cutoff > 0
    assert validation_error(result.robot, truth) < 0.03
    assert_physical(result.robot, com_bound=2.0)
    np.testing.assert_allclose([float(j.viscous) for j in result.robot.joints], VISCOUS,
                               rtol=0.1, atol=0.05)
    np.testing.assert_allclose([float(j.coulomb) for j in result.robot.joints], COULOMB,
                               rtol=0.1, atol=0.05)


def test_standard_deviations_are_calibrated_on_noisy_data():
    """WLS on filtered noisy data: about 95 % of the true base parameters within 2 std."""
    truth, nominal = truth_and_nominal()
    t, q, _, _, tau = measure(truth, seed=4)
    rng = np.random.default_rng(8)
    q_meas = q + rng.normal(0, 1e-4, q.shape)
    tau_meas = tau + 0.01 * np.std(tau, axis=0) * rng.normal(size=tau.shape)
    result = identify(nominal, {"t": t, "q": q_meas, "tau": tau_meas}, method="wls")
    z = np.abs(result.base_values - result.base.K @ truth.standard_parameters()[1]) \
        / result.base_std
    assert 0.8 <= np.mean(z <= 2) and np.mean(z <= 1) >= 0.4


def test_ols_recovers_the_true_base_parameters():
    truth, nominal = truth_and_nominal()
    t, q, qd, qdd, tau = measure(truth, seed=2)
    result = identify(nominal, {"t": t, "q": q, "qd": qd, "qdd": qdd, "tau": tau}, method="ols")
    true_base = result.base.K @ truth.standard_parameters()[1]
    np.testing.assert_allclose(result.base_values, true_base, rtol=1e-7,
                               atol=1e-9 * np.abs(true_base).max())
    assert result.robot is None and np.all(result.base_std < 1e-6 * np.abs(true_base).max())


# -- excitation -------------------------------------------------------------------
def test_excitation_respects_limits_and_improves_the_condition_number():
    robot = robodyn.load("rr_planar")
    lower, upper, vmax = np.array([-1.0, -2.0]), np.array([1.0, 2.0]), np.array([1.5, 2.0])
    base = base_parameters(robot, exact=False)
    start, cond_start = design(robot, 10, 3, 0.1, lower, upper, vmax, maxiter=0, base=base)
    traj, cond = design(robot, 10, 3, 0.1, lower, upper, vmax, maxiter=30, base=base)
    assert cond < 0.8 * cond_start
    result, qdd = sampled(robot, traj, 10, 200)
    assert np.all(result.q >= lower - 1e-9) and np.all(result.q <= upper + 1e-9)
    assert np.all(np.abs(result.qd) <= vmax + 1e-9)
    np.testing.assert_allclose(result.tau, robot.numeric().inverse_dynamics(result.q, result.qd,
                                                                            qdd), rtol=1e-12)


# -- the command line ---------------------------------------------------------------
def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "robodyn.cli", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=600)


def test_cli_base_parameters_json():
    out = run("identify", "rr_planar", "--base-parameters", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert len(data["base_parameters"]) == 6
    row = {r["name"]: r for r in data["base_parameters"]}["Izz1R"]
    assert set(row) >= {"name", "expression", "value"}
    robot = robodyn.load("rr_planar").subs()
    l1, m2 = float(robot.values[sp.Symbol("l1")]), float(robot.values[sp.Symbol("m2")])
    izz1 = float(robot.standard_parameters()[1][robot.standard_parameters()[0].index("Izz1")])
    assert row["value"] == pytest.approx(izz1 + l1 ** 2 * m2, rel=1e-12)


def test_cli_excite_then_identify(tmp_path):
    traj = tmp_path / "traj.csv"
    out = run("excite", "rr_planar", "-o", str(traj), "--duration", "10", "--harmonics", "3",
              "--maxiter", "10", "--lower", "-1", "-2", "--upper", "1", "2")
    assert out.returncode == 0, out.stderr
    header = traj.read_text().splitlines()[0].split(",")
    assert header[:7] == ["t", "q_theta1", "q_theta2", "qd_theta1", "qd_theta2",
                          "tau_theta1", "tau_theta2"] and "energy" in header
    assert traj.with_suffix(".png").exists()
    res = run("identify", "rr_planar", str(traj), "-o", str(tmp_path / "id"))
    assert res.returncode == 0, res.stderr
    for name in ("identified.yaml", "base_parameters.csv", "report.md", "torques.png",
                 "residuals.png"):
        assert (tmp_path / "id" / name).exists()
    robodyn.load(tmp_path / "id" / "identified.yaml")
    rows = (tmp_path / "id" / "base_parameters.csv").read_text().splitlines()
    assert rows[0] == "name,expression,value,std" and len(rows) == 7


def test_cli_bad_data_is_one_line_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,q_theta1,tau_theta1\n0,0,0\n")
    out = run("identify", "rr_planar", str(bad), "-o", str(tmp_path / "out"))
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0 and "q_theta2" in out.stderr
    assert "Traceback" not in out.stderr and not (tmp_path / "out").exists()
