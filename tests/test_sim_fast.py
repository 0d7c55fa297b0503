"""robodyn.simulate's C loop (integrator.c) against independent integrations.

- Free PUMA 560: SciPy's solve_ivp on Pinocchio's ABA (the model built from the DH
  table by test_numeric_pinocchio.to_pinocchio) at a tight tolerance is the
  reference; the C loop at rtol 1e-8 must be within the tolerance's reach of it
  and no less accurate than Pinocchio + solve_ivp(RK45) at the same tolerances.
- Computed torque on the PUMA against the same law written with Pinocchio's RNEA
  and ABA, integrated by SciPy.
- Every built-in controller and trajectory kind in C against the Python
  controller classes integrated by SciPy (engine="scipy"): the same equations,
  written twice.
- Joint-limit stop events, the stiff methods (SciPy on the C right-hand side)
  and the NumPy fallback plant.

Tolerances: two integrations of the same equations at rtol 1e-10 (DOP853) agree
to ~1e-10 on O(1) states; 1e-7 leaves a wide margin while any wrong term is O(1).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import robodyn
from robodyn.sim import PD, PID, ComputedTorque, PDGravity, simulate, wrong_model_computed_torque
from robodyn.sim.trajectory import lspb, make_trajectory, quintic

pin = pytest.importorskip("pinocchio")
from test_numeric_pinocchio import to_pinocchio  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
Q0 = np.array([0.0, 0.5, -0.5, 0.0, 0.3, 0.0])


@pytest.fixture(scope="module")
def puma():
    robot = robodyn.load("puma560")
    model = to_pinocchio(robot)
    return robot, model, model.createData()


def pin_free(model, data):
    def rhs(t, y):
        q, qd = y[:6], y[6:]
        return np.concatenate((qd, pin.aba(model, data, q, qd, np.zeros(6))))
    return rhs


def test_free_puma_matches_pinocchio_and_is_no_less_accurate(puma):
    robot, model, data = puma
    res = simulate(robot, None, duration=2.0, rate=50, q0=Q0, rtol=1e-8, atol=1e-10,
                   friction=False)
    assert res.engine == "c" and res.status == "done"
    y0 = np.concatenate((Q0, np.zeros(6)))
    ref = solve_ivp(pin_free(model, data), (0, 2.0), y0, method="DOP853", t_eval=res.t,
                    rtol=1e-13, atol=1e-13)
    peer = solve_ivp(pin_free(model, data), (0, 2.0), y0, method="RK45", t_eval=res.t,
                     rtol=1e-8, atol=1e-10)
    ours = np.abs(res.q - ref.y[:6].T).max()
    theirs = np.abs(peer.y[:6].T - ref.y[:6].T).max()
    assert ours < 1e-5                                  # the tolerance's reach over 2 s
    assert ours <= 1.2 * theirs + 1e-12                 # no less accurate than the peer
    assert abs(res.nfev - peer.nfev) <= 0.05 * peer.nfev   # the same method, the same steps


def test_computed_torque_against_pinocchio(puma):
    robot, model, data = puma
    ref = quintic(Q0, [0.8, -0.2, 0.4, 1.0, -0.4, 0.9], 1.5)
    num = robot.compile()
    res = simulate(num, ComputedTorque(num, 100, 20, ref), duration=2.0, rate=50, q0=Q0,
                   rtol=1e-10, atol=1e-12, friction=False)
    assert res.engine == "c"
    # the model's own friction (exact sign) is in the controller but not in the plant
    fv = np.array([float(j.viscous) for j in robot.joints])
    fc = np.array([float(j.coulomb) for j in robot.joints])

    def rhs(t, y):
        q, qd = y[:6], y[6:]
        qr, qdr, qddr = ref.evaluate(t)
        v = qddr + 20 * (qdr - qd) + 100 * (qr - q)
        tau = pin.rnea(model, data, q, qd, v) + fv * qd + fc * np.sign(qd)
        return np.concatenate((qd, pin.aba(model, data, q, qd, tau)))
    sol = solve_ivp(rhs, (0, 2.0), np.concatenate((Q0, np.zeros(6))), method="DOP853",
                    t_eval=res.t, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(res.q, sol.y[:6].T, atol=1e-7)
    np.testing.assert_allclose(res.qd, sol.y[6:].T, atol=1e-6)


@pytest.fixture(scope="module")
def rr():
    return robodyn.load(ROOT / "examples" / "rr_planar.yaml")


def _controllers(robot, num):
    q0, goal = np.array([0.2, -0.3]), np.array([1.0, 0.4])
    via = make_trajectory("cubic", q0, goal, 1.2, via=[[0.7, 0.3]])
    five = make_trajectory("quintic", q0, goal, 1.2, via=[[0.7, 0.3]], via_times=[0.5])
    trap = make_trajectory("lspb", q0, goal, 1.2, via=[[0.7, 0.3]])
    return q0, {
        "pd, cubic via": PD([40, 10], [6, 2], via),
        "pd-gravity, lspb": PDGravity(num, [40, 10], [6, 2], lspb(q0, goal, 1.2)),
        "pid clamp, quintic via": PID([60, 20], [80, 30], [8, 2], five, torque_limits=[15, 4]),
        "pid back-calculation, lspb via": PID([60, 20], [80, 30], [8, 2], trap,
                                             anti_windup="back-calculation",
                                             torque_limits=[15, 4]),
        "computed torque, set-point": ComputedTorque(num, 100, 20, goal),
        "computed torque, wrong model": wrong_model_computed_torque(robot, 100, 20, five, 1.3),
    }


def test_every_controller_in_c_equals_its_python_class(rr):
    num = rr.compile()
    q0, ctls = _controllers(rr, num)
    for name, ctl in ctls.items():
        kw = dict(duration=1.5, rate=40, q0=q0, rtol=1e-10, atol=1e-12, method="DOP853",
                  torque_limits=[30, 8], friction_epsilon=0.05)
        fast = simulate(num, ctl, **kw)
        slow = simulate(num, ctl, engine="scipy", **kw)
        assert fast.engine == "c" and slow.engine == "scipy", name
        np.testing.assert_allclose(fast.q, slow.q, atol=1e-7, err_msg=name)
        np.testing.assert_allclose(fast.tau, slow.tau, atol=1e-6, err_msg=name)
        if fast.controller_state is not None:
            np.testing.assert_allclose(fast.controller_state, slow.controller_state, atol=1e-6)
        assert np.abs(fast.tau).max(axis=0).tolist() <= [30 + 1e-12, 8 + 1e-12]


def test_joint_limit_stop_event_in_c(rr):
    kw = dict(duration=2.0, rate=50, q0=[0.3, 0.2], rtol=1e-10, atol=1e-12,
              joint_limits=[[-1.0, 1.0], [-0.5, 0.5]])
    fast = simulate(rr, None, **kw)
    slow = simulate(rr, None, engine="scipy", **kw)
    assert fast.engine == "c" and fast.status == slow.status == "joint limit"
    assert fast.message == slow.message
    assert fast.events[0]["joint"] == slow.events[0]["joint"]
    assert fast.t[-1] == pytest.approx(slow.t[-1], abs=1e-9)
    k = [j.name for j in rr.joints].index(fast.events[0]["joint"])
    assert abs(abs(fast.q[-1, k]) - [1.0, 0.5][k]) < 1e-9


def test_stiff_methods_run_scipy_on_the_c_right_hand_side(rr):
    kw = dict(duration=0.6, rate=20, q0=[0.3, 0.2], qd0=[1.0, -1.0], rtol=1e-9, atol=1e-11,
              friction_epsilon=0.05)
    ctl = PD([40, 10], [6, 2], [0.5, 0.0])
    stiff = simulate(rr, ctl, method="Radau", **kw)
    explicit = simulate(rr, ctl, method="RK45", **kw)
    assert stiff.engine == "scipy+c" and explicit.engine == "c"
    np.testing.assert_allclose(stiff.q, explicit.q, atol=1e-6)


def test_numpy_plant_without_a_compiler_gives_the_same_motion(rr):
    kw = dict(duration=1.0, rate=20, q0=[0.3, 0.2], rtol=1e-10, atol=1e-12, method="DOP853",
              friction=False)
    fast = simulate(rr, None, **kw)
    kernels = simulate(rr.numeric(), None, **kw)
    assert fast.engine == "c" and kernels.engine == "scipy"
    np.testing.assert_allclose(fast.q, kernels.q, atol=1e-8)
    drift = np.abs(fast.energy - fast.energy[0]).max()
    assert drift < 1e-7 * max(1.0, abs(fast.energy[0]))     # free motion conserves E


def test_the_embedded_tableaux_are_scipys():
    """The C loop's RK45/RK23 numbers (kept in robodyn.sim.native) are SciPy's."""
    from scipy.integrate import RK23, RK45

    from robodyn.sim.native import _PAIRS
    for cls in (RK45, RK23):
        pair = _PAIRS[cls.__name__]
        assert pair["order"] == cls.error_estimator_order
        for key in "CABEP":
            np.testing.assert_array_equal(np.array(pair[key]), getattr(cls, key))
