"""CasADi and JAX models, derivatives and the regressor against Pinocchio, on random robots.

Reference values: Pinocchio 4 (`pin`) on the same robots — rnea, crba, aba,
computeGeneralizedGravity, computeCoriolisMatrix, computeRNEADerivatives,
computeABADerivatives and computeJointTorqueRegressor (tests/test_numeric_pinocchio.py
builds Pinocchio's model from the DH table). Tolerance: relative 1e-9 of each
quantity's magnitude (double-precision algebra of different recursions).
"""
import numpy as np
import pinocchio as pin
import pytest

import robodyn
from robots_random import random_states
from test_numeric_pinocchio import PinocchioRef, assert_close, random_robot

jax = pytest.importorskip("jax")   # an installed test dependency: a missing one is an error below
import casadi as ca  # noqa: E402

# 3-7 joints, both conventions, revolute and prismatic joints, full inertia tensors
CASES = [(3, "modified", "RPR"), (4, "standard", "PRRR"), (5, "modified", None),
         (6, "standard", None), (7, "modified", "RRPRRRR")]


@pytest.fixture(scope="module", autouse=True)
def x64():
    old = jax.config.jax_enable_x64
    jax.config.update("jax_enable_x64", True)
    yield
    jax.config.update("jax_enable_x64", old)


@pytest.fixture(scope="module", params=CASES, ids=lambda c: f"{c[1][:3]}-{c[0]}")
def case(request):
    robot = random_robot(*request.param)
    return robot, PinocchioRef(robot), robot.casadi(), robot.jax()


def test_casadi_and_jax_match_pinocchio(case):
    robot, ref, cm, jm = case
    q, qd, qdd = random_states(3, robot.n, 3)
    tau = ref.tau(q, qd, qdd) + ref.friction(qd)
    expected = {"inverse_dynamics": tau, "mass_matrix": ref.D(q), "gravity": ref.G(q),
                "coriolis": ref.C(q, qd), "coriolis_matrix": ref.N(q, qd),
                "forward_dynamics": ref.qdd(q, qd, tau - ref.friction(qd))}
    args = {"inverse_dynamics": (q, qd, qdd), "mass_matrix": (q,), "gravity": (q,),
            "coriolis": (q, qd), "coriolis_matrix": (q, qd), "forward_dynamics": (q, qd, tau)}
    for name, want in expected.items():
        # CasADi per state; JAX on the whole batch by vmap (eager: jit is tested below)
        got = np.array([np.array(getattr(cm, name)(*(a[k] for a in args[name])).full()).squeeze()
                        for k in range(3)])
        assert_close(got.reshape(want.shape), want, err_msg=f"casadi {name}")
        got = np.asarray(jax.vmap(getattr(jm, name))(*args[name]))
        assert_close(got, want, err_msg=f"jax {name}")


def test_jax_vmap_and_grad(case):
    robot, ref, _, jm = case
    n = robot.n
    q, qd, qdd = random_states(4, n, 5)
    # XLA compiles big traces slowly (a 7-joint arm: tens of seconds): jit the small arms only
    vmapped = jax.vmap(jm.inverse_dynamics)
    batch = (jax.jit(vmapped) if n <= 4 else vmapped)(q, qd, qdd)
    expected = ref.tau(q, qd, qdd) + ref.friction(qd)
    assert_close(batch, expected)
    # ∂τ/∂q by JAX's forward mode against Pinocchio's analytical derivatives (no friction in q)
    dq = jax.jacfwd(jm.inverse_dynamics, argnums=0)(q[0], qd[0], qdd[0])
    pin.computeRNEADerivatives(ref.model, ref.data, q[0], qd[0], qdd[0])
    assert_close(dq, ref.data.dtau_dq)


def test_derivatives_match_pinocchio(case):
    robot, ref, _, _ = case
    num = robot.numeric()
    q, qd, qdd = random_states(5, robot.n, 3)
    viscous = np.diag(ref.viscous)
    for k in range(3):
        dq, dqd = num.inverse_dynamics_derivatives(q[k], qd[k], qdd[k])
        pin.computeRNEADerivatives(ref.model, ref.data, q[k], qd[k], qdd[k])
        assert_close(dq, ref.data.dtau_dq)
        assert_close(dqd - viscous, ref.data.dtau_dv)
        tau = ref.tau(q[k], qd[k], qdd[k])[0]
        a_q, a_v, Minv = num.forward_dynamics_derivatives(q[k], qd[k], tau + ref.friction(qd[k]))
        pin.computeABADerivatives(ref.model, ref.data, q[k], qd[k], tau)
        M = ref.data.Minv
        M = np.triu(M) + np.triu(M, 1).T
        assert_close(Minv, M)
        # Pinocchio's ABA has no friction: our ∂q̈/∂q̇ carries −D⁻¹ F_v beside its
        assert_close(a_q, ref.data.ddq_dq)
        assert_close(a_v + M @ viscous, ref.data.ddq_dv)
    # and finite differences of forward dynamics (central, step 1e-6: error ~1e-10 relative)
    a, b = q[0], qd[0]
    tau = num.inverse_dynamics(a, b, qdd[0])
    a_q, _, _ = num.forward_dynamics_derivatives(a, b, tau)
    h = 1e-6
    fd = np.stack([(num.forward_dynamics(a + h * e, b, tau) - num.forward_dynamics(a - h * e, b, tau))
                   / (2 * h) for e in np.eye(robot.n)], axis=-1)
    np.testing.assert_allclose(a_q, fd, rtol=1e-5, atol=1e-6 * np.abs(a_q).max())


def test_regressor_on_every_backend(case):
    robot, ref, cm, jm = case
    num = robot.numeric()
    names, pi = robot.standard_parameters()
    q, qd, qdd = random_states(6, robot.n, 40)
    Y = num.regressor(q, qd, qdd)
    assert_close(Y @ pi, num.inverse_dynamics(q, qd, qdd))
    assert_close(np.array(cm.regressor(q[0], qd[0], qdd[0]).full()), Y[0])
    assert_close(np.asarray(jm.regressor(q[0], qd[0], qdd[0])), Y[0])
    # identifiable combinations: the same rank as Pinocchio's regressor (its columns are the
    # ten link parameters in joint frames; friction and armature add columns of their own)
    P = np.concatenate([pin.computeJointTorqueRegressor(ref.model, ref.data, q[k], qd[k], qdd[k])
                        for k in range(40)])
    link_columns = 10 * robot.n
    ours = Y[:, :, :link_columns].reshape(-1, link_columns)
    assert np.linalg.matrix_rank(ours) == np.linalg.matrix_rank(P)


def test_symbols_without_values_become_an_input():
    robot = robodyn.load("rr_planar")
    values = {k.name: v for k, v in robot.values.items()}
    m2 = values.pop("m2")
    cm = robodyn.from_dict({**_as_dict(robot), "values": values}).casadi()
    assert cm.parameters == ["m2"]
    jm = robodyn.from_dict({**_as_dict(robot), "values": values}).jax()
    q, qd, qdd = np.array([0.3, -0.4]), np.array([1.0, 0.5]), np.array([0.2, -1.0])
    expected = robot.numeric().inverse_dynamics(q, qd, qdd)
    got = np.array(cm.inverse_dynamics(q, qd, qdd, [m2]).full()).ravel()
    assert_close(got, expected)
    assert_close(np.asarray(jm.inverse_dynamics(q, qd, qdd, np.array([m2]))), expected)


def _as_dict(robot):
    import yaml
    from robodyn.robot.library import resolve
    return yaml.safe_load(resolve("rr_planar").read_text(encoding="utf-8"))


def test_casadi_opti_trajectory_optimisation():
    """A tiny version of examples/casadi_trajectory_optimisation.py: rr_planar from rest at
    q = 0 to rest at q = (π/2, 0) in 1 s, least squared torque; the optimum obeys the
    dynamics (checked against robodyn's own forward dynamics on the solution)."""
    from pathlib import Path
    import runpy
    here = Path(__file__).resolve().parent.parent / "examples" / "casadi_trajectory_optimisation.py"
    result = runpy.run_path(str(here), run_name="robodyn_test")["solve"](steps=20)
    q, qd, tau, dt = result["q"], result["qd"], result["tau"], result["dt"]
    np.testing.assert_allclose(q[-1], [np.pi / 2, 0.0], atol=1e-6)
    np.testing.assert_allclose(qd[-1], [0.0, 0.0], atol=1e-6)
    num = robodyn.load("rr_planar").numeric()
    # each step is one RK4 step of robodyn's forward dynamics with the step's torque
    for k in range(0, 20, 5):
        f = lambda x: np.concatenate([x[2:], num.forward_dynamics(x[:2], x[2:], tau[k])])  # noqa
        x = np.concatenate([q[k], qd[k]])
        k1 = f(x); k2 = f(x + dt / 2 * k1); k3 = f(x + dt / 2 * k2); k4 = f(x + dt * k3)
        x1 = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        np.testing.assert_allclose(x1, np.concatenate([q[k + 1], qd[k + 1]]), rtol=1e-6, atol=1e-8)


@pytest.mark.slow
@pytest.mark.parametrize("index", [0, 3])
def test_compiled_derivatives_and_regressor(index):
    """Generated C (robot.compile(), built on first use) against Pinocchio and NumPy, one state
    and a batch."""
    robot = random_robot(*CASES[index])
    ref, num, c = PinocchioRef(robot), robot.numeric(), robot.compile()
    q, qd, qdd = random_states(8, robot.n, 4)
    dq, dqd = c.inverse_dynamics_derivatives(q, qd, qdd)
    for k in range(4):
        pin.computeRNEADerivatives(ref.model, ref.data, q[k], qd[k], qdd[k])
        assert_close(dq[k], ref.data.dtau_dq)
        assert_close(dqd[k] - np.diag(ref.viscous), ref.data.dtau_dv)
    one = c.inverse_dynamics_derivatives(q[0], qd[0], qdd[0])
    assert_close(one[0], dq[0], rtol=1e-14)
    tau = num.inverse_dynamics(q, qd, qdd)
    for got, want in zip(c.forward_dynamics_derivatives(q, qd, tau),
                         num.forward_dynamics_derivatives(q, qd, tau)):
        assert_close(got, want)
    assert_close(c.regressor(q, qd, qdd), num.regressor(q, qd, qdd))
