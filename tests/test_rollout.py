"""robodyn.rollout against independent integrations of the same arm.

- MuJoCo's RK4 (`mujoco.rollout`) on the UR5 URDF of example-robot-data (visual and
  collision tags removed, contacts and limits disabled, damping zeroed), with
  per-step torques, against robodyn's RK4 on `ur5_urdf` (the same URDF converted
  to DH): 1000 steps of 1 ms, to 1e-8. Two engines that share nothing but the
  URDF's numbers and the RK4 formula; round-off over 1000 steps is ~1e-11.
- The built-in controllers (per-rollout gains and targets) and semi-implicit
  Euler against loops written here on Pinocchio's ABA / RNEA / gravity of the
  same URDF (the formulas of the module docstring, zero-order hold).
- Threads do not change a bit; the NumPy fallback gives the same numbers.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import robodyn

pin = pytest.importorskip("pinocchio")


def ur5_urdf() -> Path:
    import sysconfig
    path = (Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" /
            "example-robot-data" / "robots" / "ur_description" / "urdf" / "ur5_robot.urdf")
    if not path.exists():
        pytest.skip("example-robot-data (UR5 URDF) is not installed")
    return path


@pytest.fixture(scope="module")
def ur5():
    return robodyn.load("ur5_urdf")


@pytest.fixture(scope="module")
def pin_ur5():
    model = pin.buildModelFromUrdf(str(ur5_urdf()))
    return model, model.createData()


def test_rk4_agrees_with_mujoco_over_1000_steps(ur5):
    mujoco = pytest.importorskip("mujoco")
    from mujoco import rollout as mj_rollout
    text = ur5_urdf().read_text()
    text = re.sub(r"<visual>.*?</visual>|<collision>.*?</collision>", "", text, flags=re.S)
    m = mujoco.MjModel.from_xml_string(text)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    m.opt.disableflags |= (mujoco.mjtDisableBit.mjDSBL_CONTACT
                           | mujoco.mjtDisableBit.mjDSBL_LIMIT)
    m.dof_damping[:] = 0.0
    m.opt.timestep = 1e-3
    d = mujoco.MjData(m)
    N, steps = 4, 1000
    rng = np.random.default_rng(1)
    q0, qd0 = rng.uniform(-1, 1, (N, 6)), rng.uniform(-1, 1, (N, 6))
    tau = rng.uniform(-5, 5, (N, steps, 6))
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    init = np.zeros((N, mujoco.mj_stateSize(m, spec)))
    for i in range(N):
        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:] = q0[i], qd0[i]
        mujoco.mj_getState(m, d, init[i], spec)
    state, _ = mj_rollout.rollout(m, d, init, tau,
                                  control_spec=mujoco.mjtState.mjSTATE_QFRC_APPLIED)
    res = robodyn.rollout(ur5, q0, qd0, steps=steps, dt=1e-3, tau=tau)
    assert res.engine == "c" and res.q.shape == (N, steps + 1, 6) and res.t.shape == (steps + 1,)
    np.testing.assert_allclose(res.q[:, 1:], state[:, :, 1:7], atol=1e-8, rtol=0)
    np.testing.assert_allclose(res.qd[:, 1:], state[:, :, 7:13], atol=1e-8, rtol=0)
    np.testing.assert_array_equal(res.tau, tau)


def _pin_loop(model, data, q0, qd0, steps, dt, law, method):
    """Fixed-step loop on Pinocchio, one rollout: the torque held over each step."""
    q, qd = q0.copy(), qd0.copy()
    out = [q.copy()]
    taus = []
    for _ in range(steps):
        tau = law(q, qd)
        taus.append(tau)

        def acc(a, b):
            return pin.aba(model, data, a, b, tau)
        if method == "euler":
            qd = qd + dt * acc(q, qd)
            q = q + dt * qd
        else:
            k1v, k1a = qd, acc(q, qd)
            k2v, k2a = qd + dt / 2 * k1a, acc(q + dt / 2 * k1v, qd + dt / 2 * k1a)
            k3v, k3a = qd + dt / 2 * k2a, acc(q + dt / 2 * k2v, qd + dt / 2 * k2a)
            k4v, k4a = qd + dt * k3a, acc(q + dt * k3v, qd + dt * k3a)
            q = q + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            qd = qd + dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)
        out.append(q.copy())
    return np.array(out), np.array(taus)


@pytest.mark.parametrize("kind,method", [("pd", "euler"), ("pd-gravity", "rk4"),
                                         ("computed-torque", "rk4")])
def test_controllers_with_per_rollout_gains_against_pinocchio(ur5, pin_ur5, kind, method):
    model, data = pin_ur5
    N, steps, dt = 3, 200, 2e-3
    rng = np.random.default_rng(2)
    q0 = rng.uniform(-1, 1, (N, 6))
    target = rng.uniform(-1, 1, (N, 6))
    kp = rng.uniform(20, 80, (N, 6)) * (1 if kind == "computed-torque" else 5)
    kd = rng.uniform(5, 15, (N, 6))
    res = robodyn.rollout(ur5, q0, steps=steps, dt=dt, method=method,
                          controller={"kind": kind, "kp": kp, "kd": kd, "target": target},
                          torque_limits=120)
    for i in range(N):
        def law(q, qd, i=i):
            v = kp[i] * (target[i] - q) - kd[i] * qd
            if kind == "pd":
                tau = v
            elif kind == "pd-gravity":
                tau = v + pin.computeGeneralizedGravity(model, data, q)
            else:
                tau = pin.rnea(model, data, q, qd, v)
            return np.clip(tau, -120, 120)
        qs, taus = _pin_loop(model, data, q0[i], np.zeros(6), steps, dt, law, method)
        np.testing.assert_allclose(res.q[i], qs, atol=1e-9)
        np.testing.assert_allclose(res.tau[i], taus, atol=1e-7)


def test_threads_and_the_numpy_fallback(ur5):
    rng = np.random.default_rng(3)
    q0 = rng.uniform(-1, 1, (37, 6))
    ctl = {"kind": "pd-gravity", "kp": 200.0, "kd": 20.0, "target": np.zeros(6)}
    one = robodyn.rollout(ur5, q0, steps=50, dt=1e-3, controller=ctl, threads=1)
    two = robodyn.rollout(ur5, q0, steps=50, dt=1e-3, controller=ctl, threads=2)
    np.testing.assert_array_equal(one.q, two.q)
    kernels = robodyn.rollout(ur5.numeric(), q0, steps=50, dt=1e-3, controller=ctl)
    assert kernels.engine == "numpy"
    np.testing.assert_allclose(kernels.q, one.q, atol=1e-10)
    np.testing.assert_allclose(kernels.tau, one.tau, atol=1e-8)


def test_bad_input(ur5):
    with pytest.raises(ValueError, match="q0: expected shape"):
        robodyn.rollout(ur5, np.zeros((2, 5)), steps=10, dt=1e-3)
    with pytest.raises(ValueError, match="method"):
        robodyn.rollout(ur5, np.zeros(6), steps=10, dt=1e-3, method="rk45")
    with pytest.raises(ValueError, match="dt"):
        robodyn.rollout(ur5, np.zeros(6), steps=10, dt=0.0)
    with pytest.raises(ValueError, match="controller kind"):
        robodyn.rollout(ur5, np.zeros(6), steps=10, dt=1e-3, controller={"kind": "lqr"})
    with pytest.raises(ValueError, match="kp"):
        robodyn.rollout(ur5, np.zeros((2, 6)), steps=10, dt=1e-3,
                        controller={"kind": "pd", "kp": np.ones(5), "kd": 1.0})
